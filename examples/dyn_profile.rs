//! Dynamics-only changes (the mass slider) on a 200-period base-case curve,
//! for profiling the Rd iteration: `cargo run --release --example
//! dyn_profile -- REPS [plain|galerkin] [nofull|full] [STEP]` prints the mean
//! time of a dynamics-only change (mass steps of STEP kg/m, default 1, from
//! 900 kg/m), of a full recompute (unless `nofull`), their ratio
//! and the map evaluations per period. Under `valgrind --tool=callgrind`
//! (with `nofull`) it gives the instruction counts quoted in
//! src/tether/lorentz.rs.
use tlp_surge::params::{period_range, Dynamics, FluidMethod, Geometry};
use tlp_surge::sweep::Solver;
fn main() {
    let reps: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    let p = period_range(2.0, 20.0, 200).unwrap();
    let d = Dynamics::default();
    let plain = std::env::args().nth(2).is_none_or(|s| s == "plain");
    let gp = if plain { Geometry { modes: 15, method: FluidMethod::Plain, ..Geometry::default() } } else { Geometry::default() };
    let full = std::env::args().nth(3).is_none_or(|s| s != "nofull");
    let step: f64 = std::env::args().nth(4).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let mut sp = Solver::new();
    sp.curve(&gp, &d, &p).unwrap();
    let t0 = std::time::Instant::now();
    let mut evals = 0usize;
    for r in 0..reps {
        let dd = Dynamics { mass: 900.0 + step * (r % 50) as f64, ..d };
        sp.curve(&gp, &dd, &p).unwrap();
        evals += sp.last_responses().iter().map(|x| x.iterations).sum::<usize>();
    }
    let t1 = t0.elapsed().as_secs_f64() / reps as f64;
    let t2 = std::time::Instant::now();
    for _ in 0..if full { reps } else { 0 } { Solver::new().curve(&gp, &d, &p).unwrap(); }
    let t3 = t2.elapsed().as_secs_f64() / reps as f64;
    println!("dynamics {:.2} ms, full {:.2} ms, ratio {:.3}, evals/period {:.2}", t1 * 1e3, t3 * 1e3, t1 / t3, evals as f64 / (reps * 200) as f64);
}
