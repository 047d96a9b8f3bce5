//! Native benchmarks (criterion). Ratios, not absolute times, go in the
//! README: every group measures its alternatives side by side in one run.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use tlp_surge::fluid::{full, split};
use tlp_surge::monolithic;
use tlp_surge::params::{period_range, Dynamics, FluidMethod, Geometry};
use tlp_surge::platform::{respond, DynamicSetup};
use tlp_surge::sweep::Solver;
use tlp_surge::tether::TetherGrid;

fn curves(c: &mut Criterion) {
    let periods = period_range(2.0, 20.0, 200).unwrap();
    let d = Dynamics::default();
    let mut group = c.benchmark_group("curve_200_periods");
    group.sample_size(20);
    for n in [15usize, 40] {
        let g = Geometry { modes: n, method: FluidMethod::Plain, ..Geometry::default() };
        group.bench_function(format!("full_recompute_N{n}"), |b| {
            b.iter(|| Solver::new().curve(black_box(&g), &d, &periods).unwrap())
        });
        // Dynamics only: the fluid solutions are cached, mass changes.
        let mut s = Solver::new();
        s.curve(&g, &d, &periods).unwrap();
        let mut i = 0u32;
        group.bench_function(format!("dynamics_only_N{n}"), |b| {
            b.iter(|| {
                i += 1;
                let dd = Dynamics { mass: 900.0 + (i % 50) as f64, ..d };
                s.curve(&g, &dd, &periods).unwrap()
            })
        });
        group.bench_function(format!("hydro_only_N{n}"), |b| {
            b.iter(|| periods.iter().map(|&t| split::solve(&g, t)).collect::<Vec<_>>())
        });
    }
    // The converged default: Galerkin M = 9 (gap modes sized by the inset).
    let g = Geometry::default();
    group.bench_function("galerkin_full_recompute_M9", |b| b.iter(|| Solver::new().curve(black_box(&g), &d, &periods).unwrap()));
    // The same with every period solved exactly (no frequency interpolation):
    // what the interpolation saves, in the same run.
    group.bench_function("galerkin_full_recompute_M9_exact", |b| {
        b.iter(|| {
            let mut s = Solver::new();
            s.interpolation = tlp_surge::sweep::Interpolation::Exact;
            s.curve(black_box(&g), &d, &periods).unwrap()
        })
    });
    let mut s = Solver::new();
    s.curve(&g, &d, &periods).unwrap();
    let mut i = 0u32;
    group.bench_function("galerkin_dynamics_only_M9", |b| {
        b.iter(|| {
            i += 1;
            let dd = Dynamics { mass: 900.0 + (i % 50) as f64, ..d };
            s.curve(&g, &dd, &periods).unwrap()
        })
    });
    group.bench_function("galerkin_hydro_only_M9", |b| {
        // The problem built once per geometry, as the Solver does.
        let problem = tlp_surge::fluid::FluidProblem::new(&g);
        b.iter(|| periods.iter().map(|&t| problem.solve(t)).collect::<Vec<_>>())
    });
    group.finish();
}

fn fluid_paths(c: &mut Criterion) {
    let mut group = c.benchmark_group("one_period_paths");
    let d = Dynamics::default();
    for n in [15usize, 40] {
        let g = Geometry { modes: n, method: FluidMethod::Plain, ..Geometry::default() };
        let setup = DynamicSetup::new(&g, &d);
        let grid = TetherGrid::new(g.gap(), n);
        group.bench_function(format!("split_N{n}"), |b| b.iter(|| split::solve(black_box(&g), 8.0)));
        group.bench_function(format!("full4N_N{n}"), |b| b.iter(|| full::solve(black_box(&g), 8.0)));
        // Whole response at one period: split + superposition vs the paper's
        // (4N+1) system re-solved at every drag iteration.
        group.bench_function(format!("response_split_N{n}"), |b| {
            b.iter(|| {
                let f = split::solve(&g, 8.0);
                respond(&f, &setup, &grid, None)
            })
        });
        group.bench_function(format!("response_monolithic_N{n}"), |b| b.iter(|| monolithic::respond(&setup, &grid, 8.0)));
    }
    group.finish();
}

/// The harmonic balance of the exact drag (`Solver::nonlinear`, K = 15) on
/// the page view's 60-period curve of the converged default, beside the
/// Lorentz curve of the same periods, both from an empty Solver. The
/// balance runs on every 10th period (6 of the 60; ×10 for the whole curve)
/// so that one sample stays within seconds.
fn nonlinear(c: &mut Criterion) {
    let periods = period_range(2.0, 20.0, 60).unwrap();
    let tenth: Vec<f64> = periods.iter().step_by(10).copied().collect();
    let (g, d) = (Geometry::default(), Dynamics::default());
    let mut group = c.benchmark_group("nonlinear_60_periods");
    group.sample_size(10);
    group.bench_function("lorentz_curve_60", |b| b.iter(|| Solver::new().curve(black_box(&g), &d, &periods).unwrap()));
    group.bench_function("harmonic_balance_every_10th", |b| b.iter(|| Solver::new().nonlinear(black_box(&g), &d, &tenth, tlp_surge::nonlinear::DEFAULT_HARMONICS).unwrap()));
    group.finish();
}

criterion_group!(benches, curves, fluid_paths, nonlinear);
criterion_main!(benches);
