//! Timings and reference comparison of the Galerkin solver (not a test).
//! Per-period times over the page's default 200-period sweep (T = 2..20 s),
//! side by side in one run: plain split matching N = 15 / 30, the Galerkin
//! solver with the asymptotic band (default) and with exact sums to N2.
use std::time::Instant;
use tlp_surge::fluid::{galerkin, split, FluidSolution};
use tlp_surge::params::{Dynamics, FluidMethod, Geometry};
use tlp_surge::platform::{respond, DynamicSetup};
use tlp_surge::tether::TetherGrid;

fn quantities(f: &FluidSolution) -> [f64; 5] {
    [f.fixed_reflection(), f.fixed_transmission(), f.added_mass(1025.0), f.radiation_damping(1025.0), f.excitation_force(1025.0).norm()]
}

/// Absolute in R, T; relative in μ_a, λ_r, |F_exc| (as tests/galerkin.rs).
fn rel(a: &[f64; 5], b: &[f64; 5]) -> f64 {
    (0..5).map(|i| if i < 2 { (a[i] - b[i]).abs() } else { ((a[i] - b[i]) / b[i]).abs() }).fold(0.0, f64::max)
}

/// Best of `reps` runs of the sweep, ms per period.
fn time_sweep(periods: &[f64], reps: usize, mut f: impl FnMut(f64)) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t0 = Instant::now();
        for &t in periods {
            f(t);
        }
        best = best.min(t0.elapsed().as_secs_f64() * 1e3 / periods.len() as f64);
    }
    best
}

fn main() {
    let g = Geometry::default();
    let d = Dynamics::default();
    let periods: Vec<f64> = (0..200).map(|i| 2.0 + 18.0 * i as f64 / 199.0).collect();
    let reps = 5;
    let mut plain = [0.0; 2];
    for (k, n) in [15usize, 30].into_iter().enumerate() {
        let gg = Geometry { modes: n, method: FluidMethod::Plain, ..g };
        plain[k] = time_sweep(&periods, reps, |t| {
            std::hint::black_box(split::solve(&gg, t));
        });
        println!("plain split N={n}: {:.4} ms/period", plain[k]);
    }
    for m in [3usize, 6, 9, 12, 15] {
        let t0 = Instant::now();
        let fast = galerkin::GalerkinProblem::new(&g, m);
        let setup = t0.elapsed().as_secs_f64() * 1e3;
        let exact = galerkin::GalerkinProblem::with_exact_sums(&g, m);
        let tf = time_sweep(&periods, reps, |t| {
            std::hint::black_box(fast.solve(t));
        });
        let te = time_sweep(&periods, 2, |t| {
            std::hint::black_box(exact.solve(t));
        });
        let dev = periods.iter().step_by(10).map(|&t| rel(&quantities(&fast.solve(t)), &quantities(&exact.solve(t)))).fold(0.0, f64::max);
        println!(
            "galerkin M={m}: setup {setup:.2} ms; fast {tf:.4} ms/period ({:.1}x plain N=15), exact sums {te:.4} ms/period ({:.1}x), speed-up {:.1}x; Nsum {} N2 {}; max dev. fast-exact {dev:.1e}",
            tf / plain[0],
            te / plain[0],
            te / tf,
            fast.exact_modes().0,
            fast.outer_modes()
        );
    }
    // Reference table (converged).
    let setup = DynamicSetup::new(&g, &d);
    for t in [4.0, 6.0, 8.0, 10.0] {
        let t0 = Instant::now();
        let mut f = galerkin::solve(&g, 9, t);
        f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
        let grid = TetherGrid::new(g.gap(), f.gap_modes());
        let p = respond(&f, &setup, &grid, None);
        let el = t0.elapsed().as_secs_f64() * 1e3;
        let a = d.amplitude;
        println!(
            "T={t} R={:.6} T={:.6} S/A={:.6} nd={:.6} rd={:.6e} {:.6e} ma={:.3} damp={:.3} F={:.3} Rf={:.6} modes={} it={} {:.1} ms",
            p.reflected.norm() / a,
            p.transmitted.norm() / a,
            p.surge.norm() / a,
            p.surge_no_drag.norm() / a,
            p.rd[0],
            p.rd[1],
            f.added_mass(1025.0),
            f.radiation_damping(1025.0),
            f.excitation_force(1025.0).norm(),
            f.fixed_reflection(),
            f.gap_modes(),
            p.iterations,
            el
        );
    }
    for nsum in [25usize, 100, 200, 800] {
        let p = galerkin::GalerkinProblem::with_nsum(&g, 9, nsum);
        let f = p.solve(4.0);
        println!("nsum={nsum} ma={:.10} lam={:.10} R={:.12}", f.added_mass(1025.0), f.radiation_damping(1025.0), f.fixed_reflection());
    }
}
