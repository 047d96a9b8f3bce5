//! Ratios of the sea-state solve against the 200-period curves in one run
//! (interleaved, median of `reps` rounds): a sea-state move (Hs, Tp, γ
//! cycled; fluid fit and tables cached), the first sea state after a
//! geometry change (a fresh Solver: fit, tables, β), the plain N = 15 and
//! the converged (Galerkin) curve recompute after a geometry change.
//! `cargo run --profile ci --example sea_timing -- 7`
use std::time::Instant;
use tlp_surge::params::{period_range, Dynamics, FluidMethod, Geometry};
use tlp_surge::sea::SeaState;
use tlp_surge::sweep::Solver;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let reps: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(7);
    let inset: f64 = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(Dynamics::default().inset);
    let p = period_range(2.0, 20.0, 200).unwrap();
    let d = Dynamics { inset, ..Dynamics::default() };
    let g = Geometry::default();
    let gp = Geometry { modes: 15, method: FluidMethod::Plain, ..Geometry::default() };
    let seas = [SeaState { hs: 1.0, ..Default::default() }, SeaState { tp: 8.0, ..Default::default() }, SeaState { gamma: 1.0, ..Default::default() }, SeaState::default()];
    let names = ["sea_move", "sea_first", "plain_geometry_N15", "galerkin_geometry"];
    let mut t = vec![Vec::new(); names.len()];
    let mut warm = Solver::new();
    warm.sea(&g, &d, &SeaState::default(), &[]).unwrap();
    let (mut first_solves, mut nodes) = (0, 0);
    for r in 0..reps {
        for (i, v) in t.iter_mut().enumerate() {
            let t0 = Instant::now();
            match i {
                0 => {
                    let before = warm.fluid_solves;
                    let s = warm.sea(&g, &d, &seas[r % seas.len()], &[]).unwrap();
                    assert_eq!(warm.fluid_solves, before, "a sea move solved the fluid problem");
                    nodes = s.spectrum.len();
                }
                1 => {
                    let mut s = Solver::new();
                    s.sea(&g, &d, &SeaState::default(), &[]).unwrap();
                    first_solves = s.fluid_solves;
                }
                2 => {
                    Solver::new().curve(&gp, &d, &p).unwrap();
                }
                _ => {
                    Solver::new().curve(&g, &d, &p).unwrap();
                }
            }
            v.push(t0.elapsed().as_secs_f64() * 1e3);
        }
    }
    let m: Vec<f64> = t.iter_mut().map(|v| median(v)).collect();
    for (n, v) in names.iter().zip(&m) {
        println!("{n}_ms_median {v:.2}");
    }
    println!("inset {inset} m; first sea: {first_solves} fluid solves; move: {nodes} quadrature nodes");
    println!("ratio sea_move / plain_geometry_N15 {:.2}", m[0] / m[2]);
    println!("ratio sea_first / galerkin_geometry {:.2}", m[1] / m[3]);
}
