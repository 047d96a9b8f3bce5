use std::time::Instant;
use tlp_surge::params::{Dynamics, Geometry};
use tlp_surge::sea::SeaState;
use tlp_surge::sweep::Solver;
fn main() {
    let g = Geometry::default();
    let d = Dynamics::default();
    let mut s = Solver::new();
    for sea in [SeaState::default(), SeaState { hs: 1.0, ..Default::default() }, SeaState::default()] {
        let t0 = Instant::now();
        let r = s.sea(&g, &d, &sea, &[]).unwrap();
        println!("{:.1} ms, iterations {}, nodes {}, solves {}", t0.elapsed().as_secs_f64() * 1e3, r.iterations, r.spectrum.len(), s.fluid_solves);
    }
    let grid = tlp_surge::tether::TetherGrid::for_inset(g.gap(), tlp_surge::fluid::galerkin::wanted_gap_modes(g.gap(), d.inset), d.inset);
    println!("grid nodes {}", grid.len());
}
