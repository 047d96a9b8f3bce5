//! Galerkin Rd against the gap-mode count at a small inset: a
//! 1200-mode cap against the converged count ceil(20ℓ/(πε)) (the Solver's
//! default below 50 000 modes), each on its own tether grid, direct map.
//! `cargo run --release --example gap_mode_convergence -- INSET PERIOD [DEPTH]`
//! (e.g. `0.01 8 20`, `0.01 4 60`: Rd 2e-4 and 2e-3 apart).
use tlp_surge::params::{Dynamics, Geometry};
use tlp_surge::platform::{respond, DynamicSetup};
use tlp_surge::tether::TetherGrid;
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let (inset, period) = (args[0], args[1]);
    let g = Geometry { depth: args.get(2).copied().unwrap_or(20.0), ..Geometry::default() };
    let d = Dynamics { inset, ..Dynamics::default() };
    let setup = DynamicSetup::new(&g, &d);
    let mut f = tlp_surge::fluid::solve(&g, period);
    for modes in [1200usize, (20.0 * g.gap() / (std::f64::consts::PI * inset)).ceil() as usize] {
        let t0 = std::time::Instant::now();
        f.ensure_gap_modes(modes);
        let tf = t0.elapsed().as_secs_f64();
        let grid = TetherGrid::for_inset(g.gap(), modes, inset);
        let t = std::time::Instant::now();
        let p = respond(&f, &setup, &grid, None);
        println!("{modes:5} {:6} nodes  Rd {:.10e} {:.10e}  |S| {:.10e}  {:?} {:.2}s flows {tf:.3}s", grid.len(), p.rd[0], p.rd[1], p.surge.norm(), p.status.as_str(), t.elapsed().as_secs_f64());
    }
}
