#[path = "../tests/common/mod.rs"]
mod common;
use common::*;
use tlp_surge::params::material;
fn main() {
    let base = geometry(20.0, 2.0, 4.0, 15);
    let d = nylon();
    println!("base drag {:?} nodrag {:?}", response_peak(&base, &d, true), response_peak(&base, &d, false));
    for a in [0.1, 0.25, 0.5] { let mut dd = d; dd.amplitude = a; println!("A={a} drag {:?}", response_peak(&base, &dd, true)); }
    for b in [2.0, 4.0, 6.0, 8.0] { let g = geometry(20.0, 2.0, b, 15); println!("b={b} drag {:?} nd {:?}", response_peak(&g, &d, true), response_peak(&g, &d, false)); }
    for dr in [1.0, 2.0, 4.0, 6.0] { let g = geometry(20.0, dr, 4.0, 15); println!("d={dr} drag {:?} nd {:?}", response_peak(&g, &d, true), response_peak(&g, &d, false)); }
    for m in [500.0, 1000.0, 3000.0, 5000.0] { let mut dd = d; dd.mass = m; println!("M={m} drag {:?} nd {:?}", response_peak(&base, &dd, true), response_peak(&base, &dd, false)); }
    for name in ["polyethylene", "nylon", "gfrp"] { let mt = material(name).unwrap(); let mut dd = d; dd.youngs = mt.youngs; dd.tether_density = mt.density; println!("{name} drag {:?} nd {:?}", response_peak(&base, &dd, true), response_peak(&base, &dd, false)); }
}
