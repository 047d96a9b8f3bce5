//! Ratios of the 200-period curve paths in one run (interleaved, median of
//! `reps` rounds): Galerkin full recompute interpolated (the default) and
//! exact per period, plain N = 15 (exact, and interpolated as an option),
//! and the dynamics-only changes.
//! `cargo run --release --example interp_timing -- 15`
use std::time::Instant;
use tlp_surge::params::{period_range, Dynamics, FluidMethod, Geometry};
use tlp_surge::sweep::{Interpolation, Solver};

fn main() {
    let reps: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(15);
    let p = period_range(2.0, 20.0, 200).unwrap();
    let d = Dynamics::default();
    let g = Geometry::default();
    let gp = Geometry { modes: 15, method: FluidMethod::Plain, ..Geometry::default() };
    let names = ["galerkin_full_interp", "galerkin_full_exact", "plain_full_N15", "galerkin_dynamics", "plain_dynamics", "plain_full_N15_interp"];
    let mut t = vec![Vec::new(); names.len()];
    let (mut sg, mut sp) = (Solver::new(), Solver::new());
    sg.curve(&g, &d, &p).unwrap();
    sp.curve(&gp, &d, &p).unwrap();
    let mut solves = 0;
    for r in 0..reps {
        let dd = Dynamics { mass: 900.0 + (r % 50) as f64, ..d };
        for (i, v) in t.iter_mut().enumerate() {
            let t0 = Instant::now();
            match i {
                0 => {
                    let mut s = Solver::new();
                    s.curve(&g, &d, &p).unwrap();
                    solves = s.fluid_solves;
                }
                1 => {
                    let mut s = Solver::new();
                    s.interpolation = Interpolation::Exact;
                    s.curve(&g, &d, &p).unwrap();
                }
                2 => {
                    Solver::new().curve(&gp, &d, &p).unwrap();
                }
                3 => {
                    sg.curve(&g, &dd, &p).unwrap();
                }
                4 => {
                    sp.curve(&gp, &dd, &p).unwrap();
                }
                _ => {
                    // Plain matching interpolated (its gap flows held to 1e-8).
                    let mut s = Solver::new();
                    s.interpolation = Interpolation::With(tlp_surge::fluid::interp::InterpOptions { gap_tol: 1e-8, ..Default::default() });
                    s.curve(&gp, &d, &p).unwrap();
                }
            }
            v.push(t0.elapsed().as_secs_f64() * 1e3);
        }
    }
    let med: Vec<f64> = t
        .iter_mut()
        .map(|v| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        })
        .collect();
    for (n, m) in names.iter().zip(&med) {
        println!("{n:24} {m:8.2} ms (median of {reps})");
    }
    println!("interpolated sweep: {solves} exact solves for {} periods", p.len());
    println!("galerkin_full_interp / plain_full_N15 = {:.2}", med[0] / med[2]);
    println!("galerkin_full_exact / plain_full_N15  = {:.2}", med[1] / med[2]);
    println!("galerkin_dynamics / plain_full_N15    = {:.2}", med[3] / med[2]);
    println!("plain_dynamics / plain_full_N15       = {:.3}", med[4] / med[2]);
    println!("plain_full_N15_interp / plain_full_N15 = {:.2}", med[5] / med[2]);
}
