//! README table: plain N = 15 vs converged Galerkin (M = 9) for the base case.
use tlp_surge::params::*;
use tlp_surge::sweep::Solver;
fn main() {
    let p = vec![2.0, 4.0, 8.0, 10.0];
    let d = Dynamics::default();
    let plain = Geometry { method: FluidMethod::Plain, ..Geometry::default() };
    let gal = Geometry::default();
    let cp = Solver::new().curve(&plain, &d, &p).unwrap();
    let cg = Solver::new().curve(&gal, &d, &p).unwrap();
    let hp = Solver::new().hydro(&plain, &p, 1025.0).unwrap();
    let hg = Solver::new().hydro(&gal, &p, 1025.0).unwrap();
    println!("| T (s) | R: N=15 | R: converged | added mass: N=15 | converged | abs(S)/A drag: N=15 | converged | abs(S)/A no drag: N=15 | converged |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for i in 0..p.len() {
        println!("| {} | {:.6} | {:.6} | {:.1} | {:.1} | {:.5} | {:.5} | {:.5} | {:.5} |", p[i],
            cp[i].reflection.unwrap(), cg[i].reflection.unwrap(), hp[i].added_mass, hg[i].added_mass,
            cp[i].response.unwrap(), cg[i].response.unwrap(), cp[i].response_no_drag, cg[i].response_no_drag);
    }
}
