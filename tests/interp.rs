//! Frequency interpolation of the fluid solution (src/fluid/interp.rs,
//! docs/model.md §11.6): interpolated curves against exact per-period
//! solves, short and long sweeps, and the a-posteriori check.
use tlp_surge::fluid::interp::{FrequencyFit, InterpOptions};
use tlp_surge::fluid::FluidProblem;
use tlp_surge::params::{period_range, Dynamics, FluidMethod, Geometry};
use tlp_surge::sweep::{CurvePoint, Interpolation, Solver, INTERP_MIN_PERIODS};

fn geo(h: f64, d: f64, b: f64) -> Geometry {
    Geometry { depth: h, draft: d, half_width: b, ..Geometry::default() }
}

/// Largest differences of two curves: (|S|/A relative, with and without
/// drag; R and T against the incident wave, with and without drag).
fn worst(a: &[CurvePoint], b: &[CurvePoint]) -> (f64, f64) {
    let mut s = 0.0f64;
    let mut rt = 0.0f64;
    for (p, q) in a.iter().zip(b) {
        assert_eq!(p.period, q.period);
        assert_eq!(p.status, q.status, "T = {}", p.period);
        s = s.max((p.response_no_drag - q.response_no_drag).abs() / q.response_no_drag);
        rt = rt.max((p.reflection_no_drag - q.reflection_no_drag).abs()).max((p.transmission_no_drag - q.transmission_no_drag).abs());
        if let (Some(x), Some(y)) = (p.response, q.response) {
            s = s.max((x - y).abs() / y);
            rt = rt.max((p.reflection.unwrap() - q.reflection.unwrap()).abs()).max((p.transmission.unwrap() - q.transmission.unwrap()).abs());
        }
    }
    (s, rt)
}

fn exact(g: &Geometry, d: &Dynamics, periods: &[f64]) -> Vec<CurvePoint> {
    let mut s = Solver::new();
    s.interpolation = Interpolation::Exact;
    let c = s.curve(g, d, periods).unwrap();
    assert!(s.frequency_fit().is_none());
    assert_eq!(s.fluid_solves, periods.len() as u64);
    c
}

#[test]
fn interpolated_curves_match_exact_solves_on_the_documented_geometries() {
    let d = Dynamics::default();
    let cases = [
        ("base", Geometry::default(), 2.0, 20.0),
        ("base, long waves", Geometry::default(), 20.0, 60.0),
        ("base, short waves", Geometry::default(), 0.5, 2.0),
        ("shallow", geo(5.0, 1.0, 4.0), 2.0, 20.0),
        ("deep draft", geo(20.0, 6.0, 4.0), 2.0, 20.0),
        ("thin", geo(20.0, 2.0, 0.05), 2.0, 20.0),
    ];
    for (name, g, lo, hi) in cases {
        // The thin body: a tether inset inside it, a mass it can carry.
        let d = if g.half_width < 1.0 { Dynamics { inset: 0.02, mass: 150.0, ..d } } else { d };
        // 600 periods: the fit may spend up to 300 solves.
        let periods = period_range(lo, hi, 600).unwrap();
        let reference = exact(&g, &d, &periods);
        let mut s = Solver::new();
        s.interpolation = Interpolation::With(InterpOptions::default());
        let c = s.curve(&g, &d, &periods).unwrap();
        let (ds, drt) = worst(&c, &reference);
        // A fit that cannot meet the check within its panel budget (the
        // Galerkin noise floor of short waves) gives up: every period exact.
        match s.frequency_fit() {
            Some(fit) => {
                assert!(fit.converged, "{name}: an unconverged fit was used");
                eprintln!("{name} [{lo}, {hi}] s: {} solves, {} support nodes, |S|/A {ds:.1e}, R/T {drt:.1e}", fit.solves(), fit.support_nodes());
            }
            None => {
                let wasted = s.fluid_solves - periods.len() as u64;
                eprintln!("{name} [{lo}, {hi}] s: fit gave up after {wasted} solves, every period exact");
                assert!(wasted <= periods.len() as u64 / 2, "{name}: {wasted} solves wasted");
                assert_eq!(c, reference, "{name}: the fallback is the exact curve");
            }
        }
        assert!(ds <= 1e-8 && drt <= 1e-8, "{name}: |S|/A off by {ds:e}, R/T by {drt:e}");
    }
}

#[test]
fn plain_matching_interpolates_to_the_same_accuracy() {
    let (g, d) = (Geometry { modes: 15, method: FluidMethod::Plain, ..Geometry::default() }, Dynamics::default());
    let periods = period_range(2.0, 20.0, 120).unwrap();
    let mut s = Solver::new();
    // Plain matching's gap flows are smooth in σ (no Galerkin jitter, see
    // InterpOptions::gap_tol) and enter the tether drag directly: the check
    // holds them to 1e-8 as well (with the default 3e-4 the drag curve is
    // off by ~5e-8).
    s.interpolation = Interpolation::With(InterpOptions { gap_tol: 1e-8, ..InterpOptions::default() });
    let (ds, drt) = worst(&s.curve(&g, &d, &periods).unwrap(), &exact(&g, &d, &periods));
    eprintln!("plain N = 15 over 2-20 s: {} solves, |S|/A {ds:.1e}, R/T {drt:.1e}", s.frequency_fit().unwrap().solves());
    assert!(ds <= 1e-8 && drt <= 1e-8, "plain N = 15: |S|/A off by {ds:e}, R/T by {drt:e}");
    // The default policy keeps the paper's truncation exact at every period.
    let mut auto = Solver::new();
    auto.curve(&g, &d, &period_range(2.0, 20.0, INTERP_MIN_PERIODS).unwrap()).unwrap();
    assert!(auto.frequency_fit().is_none());
}

#[test]
fn one_and_two_point_sweeps_are_solved_exactly() {
    let (g, d) = (Geometry::default(), Dynamics::default());
    for periods in [vec![9.5], vec![5.0, 9.0]] {
        for mode in [Interpolation::Auto, Interpolation::With(InterpOptions::default())] {
            let mut s = Solver::new();
            s.interpolation = mode;
            let c = s.curve(&g, &d, &periods).unwrap();
            assert!(s.frequency_fit().is_none(), "{periods:?}");
            assert_eq!(s.fluid_solves, periods.len() as u64);
            assert_eq!(c, exact(&g, &d, &periods));
        }
    }
}

#[test]
fn a_ten_thousand_point_sweep_is_interpolated_and_matches_exact_solves() {
    let (g, d) = (Geometry::default(), Dynamics::default());
    let periods = period_range(2.0, 60.0, 10_000).unwrap();
    let mut s = Solver::new();
    let c = s.curve(&g, &d, &periods).unwrap();
    assert_eq!(c.len(), 10_000);
    let fit = s.frequency_fit().expect("Auto interpolates a 10 000-point Galerkin sweep");
    assert!(fit.converged);
    assert_eq!(s.fluid_solves, fit.solves() as u64);
    assert!(fit.solves() < 1000, "{} solves", fit.solves());
    // Every 97th period against its own exact solve.
    let idx: Vec<usize> = (0..periods.len()).step_by(97).chain([periods.len() - 1]).collect();
    let sub: Vec<f64> = idx.iter().map(|&i| periods[i]).collect();
    let picked: Vec<CurvePoint> = idx.iter().map(|&i| c[i].clone()).collect();
    let (ds, drt) = worst(&picked, &exact(&g, &d, &sub));
    eprintln!("10 000 points over 2-60 s: {} solves, {} support nodes, |S|/A {ds:.1e}, R/T {drt:.1e}", fit.solves(), fit.support_nodes());
    assert!(ds <= 1e-8 && drt <= 1e-8, "|S|/A off by {ds:e}, R/T by {drt:e}");
    // A dynamics change reuses the fit: no new solve.
    s.curve(&g, &Dynamics { mass: 1200.0, inset: 0.3, ..d }, &periods).unwrap();
    assert_eq!(s.fluid_solves, fit_solves(&s));
}

fn fit_solves(s: &Solver) -> u64 {
    s.frequency_fit().unwrap().solves() as u64
}

#[test]
fn the_check_adds_nodes_where_a_wide_range_needs_them_and_without_it_the_fit_fails() {
    let g = Geometry::default();
    let problem = FluidProblem::new(&g);
    let two_pi = 2.0 * std::f64::consts::PI;
    let (lo, hi) = (two_pi / 20.0, two_pi / 2.0);
    let checked = FrequencyFit::new(&problem, lo, hi, &InterpOptions::default(), &|_| {});
    assert!(checked.converged);
    let first = InterpOptions::default().first_degree + 1;
    assert!(checked.failed_checks > 0, "a 2-20 s range must fail the first check on {first} samples");
    assert!(checked.solves() > first + tlp_surge::fluid::interp::CHECK_POINTS);
    let unchecked = FrequencyFit::new(&problem, lo, hi, &InterpOptions { check: false, ..InterpOptions::default() }, &|_| {});
    assert_eq!(unchecked.solves(), first);
    // Both against exact solves between the nodes.
    let mut err = [0.0f64; 2];
    for i in 0..60 {
        let t = 2.0 + 18.0 * (i as f64 + 0.37) / 60.0;
        let e = problem.solve(t);
        for (k, fit) in [&checked, &unchecked].iter().enumerate() {
            let f = fit.solution(t);
            let scale = e.excitation.norm();
            err[k] = err[k].max((f.excitation - e.excitation).norm() / scale).max((f.scatter_reflected - e.scatter_reflected).norm()).max((f.scatter_transmitted - e.scatter_transmitted).norm());
        }
    }
    eprintln!("checked fit: {:.1e}, unchecked first fit: {:.1e}", err[0], err[1]);
    assert!(err[0] <= 1e-8, "checked fit off by {:e}", err[0]);
    assert!(err[1] > 1e-6, "the unchecked fit should be far off, is {:e}", err[1]);
}

/// A sample set whose Loewner SVD does not converge (16 + 1 first samples
/// over 2-20 s met it; nalgebra's `svd` then iterated forever): the fit
/// returns within its budget, and a fit it reports converged is accurate.
#[test]
fn a_loewner_svd_that_does_not_converge_ends_the_fit_within_its_budget() {
    let g = Geometry::default();
    let problem = FluidProblem::new(&g);
    let two_pi = 2.0 * std::f64::consts::PI;
    let opts = InterpOptions { first_degree: 16, ..InterpOptions::default() };
    let fit = FrequencyFit::new(&problem, two_pi / 20.0, two_pi / 2.0, &opts, &|_| {});
    assert!(fit.solves() <= opts.max_solves);
    eprintln!("first_degree 16: converged {}, {} solves", fit.converged, fit.solves());
    // Measured: this sample set does not converge in one rational (89
    // solves); the report must say so, and the panel fit over the same
    // range (default options) must converge and hold 1e-8.
    assert!(!fit.converged, "one fit of 16 + 1 samples over 2-20 s is reported converged");
    let panels = tlp_surge::fluid::interp::PanelFit::new(&problem, two_pi / 20.0, two_pi / 2.0, &InterpOptions::default());
    assert!(panels.converged(), "the panel fit over 2-20 s does not converge");
    let mut worst = 0.0f64;
    for i in 0..40 {
        let t = 2.0 + 18.0 * (i as f64 + 0.37) / 40.0;
        let (e, f) = (problem.solve(t), panels.solution_at(two_pi / t));
        worst = worst.max((f.excitation - e.excitation).norm() / e.excitation.norm());
    }
    eprintln!("panel fit over 2-20 s: {} panels, {} solves, excitation off by {worst:.1e}", panels.panels(), panels.solves());
    assert!(worst <= 1e-8, "panel fit off by {worst:e}");
}
