use tlp_surge::fluid::split;
use tlp_surge::params::{Dynamics, Geometry};
use tlp_surge::platform::{respond, DynamicSetup};
use tlp_surge::tether::TetherGrid;
fn main() {
    let g = Geometry::default();
    let d = Dynamics::default();
    let setup = DynamicSetup::new(&g, &d);
    let grid = TetherGrid::new(g.gap(), g.modes);
    for t in [4.0, 6.0, 8.0, 10.0] {
        let f = split::solve(&g, t);
        let ff = tlp_surge::fluid::full::solve(&g, t);
        let p = respond(&f, &setup, &grid, None);
        let a = d.amplitude;
        println!("T={t} R={:.6} T={:.6} S/A={:.6} nd={:.6} rd={:.6e} {:.6e} it={} {:?} ma={:.3} damp={:.3} Fexc={:.3} Rf={:.6} | full Rf={:.6} ma={:.3}",
            p.reflected.norm()/a, p.transmitted.norm()/a, p.surge.norm()/a, p.surge_no_drag.norm()/a, p.rd[0], p.rd[1], p.iterations, p.status,
            f.added_mass(1025.0), f.radiation_damping(1025.0), f.excitation_force(1025.0).norm(), f.fixed_reflection(), ff.fixed_reflection(), ff.added_mass(1025.0));
    }
}
