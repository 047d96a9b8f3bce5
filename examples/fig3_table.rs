//! Prints the Fig. 3 convergence table (R vs N) for the README.
#[path = "../tests/common/mod.rs"]
mod common;
use common::*;
fn main() {
    let mut d = nylon();
    d.mass = 100.0;
    println!("| T (s) | N=10 | N=15 | N=20 | N=30 | N=40 | N=80 |");
    println!("|---|---|---|---|---|---|---|");
    for t in [2.0, 4.0, 6.0, 8.0, 10.0, 14.0, 20.0] {
        let mut row = format!("| {t} |");
        for n in [10, 15, 20, 30, 40, 80] {
            let (_, p) = point(&geometry(20.0, 2.0, 4.0, n), &d, t);
            row += &format!(" {:.4} |", p.reflected.norm() / d.amplitude);
        }
        println!("{row}");
    }
}
