//! Sea states (docs/model.md §15): the JONSWAP normalisation, the
//! stochastic linearisation's fixed point (plain and Galerkin) and its
//! narrow-band limit, the response statistics against an independent
//! quadrature of `Solver::curve`, refinement, scaling, the fluid cache
//! shared with the curve, the converged gap series at the smallest inset,
//! and the validation.
#![allow(clippy::needless_range_loop)] // two tethers indexed in parallel arrays

use std::f64::consts::PI;
use tlp_surge::params::{Dynamics, FluidMethod, Geometry};
use tlp_surge::platform::{coupled_at, DynamicSetup, TetherFlow};
use tlp_surge::sea::{Jonswap, SeaEcho, SeaState, WaveSpectrum, QUADRATURE_TOLERANCE};
use tlp_surge::sweep::Solver;
use tlp_surge::tether::gauss_legendre;

fn plain() -> Geometry {
    Geometry { method: FluidMethod::Plain, ..Default::default() }
}

/// Simpson on a uniform grid of `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn jonswap_is_normalised_to_hs_over_the_whole_axis() {
    for gamma in [1.0, 3.3, 7.0] {
        let sea = SeaState { hs: 2.0, tp: 8.0, gamma, duration: 10800.0 };
        let j = Jonswap::new(&sea, 9.81);
        let wp = 2.0 * PI / sea.tp;
        // Independent quadrature: ω = ω_p e^u, Simpson in u over [-3, 8]
        // (S_η < 1e-40 of its peak below), the ω⁻⁵ tail above in closed form.
        let (u0, u1) = (-3.0f64, 8.0f64);
        let body = simpson(|u| {
            let om = wp * u.exp();
            j.density(om) * om
        }, u0, u1, 400_000);
        let big = wp * u1.exp();
        let tail = j.alpha * 9.81 * 9.81 / (4.0 * big.powi(4));
        let m0 = body + tail;
        let hs = 4.0 * m0.sqrt();
        assert!((hs - sea.hs).abs() < 1e-9 * sea.hs, "γ = {gamma}: 4√m0 = {hs}, Hs = {}", sea.hs);
        // The spectrum peaks at ω_p.
        assert!(j.density(wp) > j.density(0.99 * wp) && j.density(wp) > j.density(1.01 * wp));
    }
}

/// m_n of |H|² S_η from curve points (ω ascending), Simpson over uniform ω.
fn curve_moments(s: &mut Solver, g: &Geometry, d: &Dynamics, j: &Jonswap, lo: f64, hi: f64, n: usize) -> ([f64; 2], [f64; 2]) {
    let omegas: Vec<f64> = (0..=n).map(|i| lo + (hi - lo) * i as f64 / n as f64).collect();
    let periods: Vec<f64> = omegas.iter().map(|w| 2.0 * PI / w).collect();
    let c = s.curve(g, d, &periods).expect("curve solves");
    let h = (hi - lo) / n as f64;
    let (mut md, mut mnd) = ([0.0; 2], [0.0; 2]);
    for (i, (p, &om)) in c.iter().zip(&omegas).enumerate() {
        let w = h / 3.0 * if i == 0 || i == n { 1.0 } else if i % 2 == 1 { 4.0 } else { 2.0 };
        let se = j.density(om);
        let rd = p.response.expect("no resonance") .powi(2) * se;
        let rnd = p.response_no_drag.powi(2) * se;
        md[0] += w * rd;
        md[1] += w * rd * om * om;
        mnd[0] += w * rnd;
        mnd[1] += w * rnd * om * om;
    }
    (md, mnd)
}

#[test]
fn without_drag_the_statistics_equal_a_quadrature_of_the_curve() {
    without_drag_case(&plain(), 1.5e-7);
}

#[test]
fn without_drag_the_galerkin_statistics_equal_a_quadrature_of_the_curve() {
    without_drag_case(&Geometry::default(), 1.5e-7);
}

/// `tol`: the curve quadrature's own error (Simpson, 6000 intervals)
/// dominates; measured 4.4e-8 on m2 for both methods.
fn without_drag_case(g: &Geometry, tol: f64) {
    let g = *g;
    let d = Dynamics { cd: 0.0, ..Default::default() };
    let sea = SeaState { hs: 0.2, tp: 8.0, gamma: 3.3, duration: 10800.0 };
    let mut s = Solver::new();
    let r = s.sea(&g, &d, &sea, &[]).expect("sea solves");
    assert_eq!(r.beta, [0.0, 0.0], "Cd = 0: no drag velocity");
    assert!(r.converged);
    let j = Jonswap::new(&sea, g.gravity);
    // Independent: the regular-wave curve on a fine ω grid (Cd = 0, so its
    // `response` is the Rd = 0 response: tether inertia loads only).
    let (md, mnd) = curve_moments(&mut s, &g, &Dynamics { amplitude: 0.1, ..d }, &j, 0.3, 12.0, 6000);
    for (name, sea_m, q) in [("with tether loads", [r.surge.m0, r.surge.m2], md), ("no drag", [r.surge_no_drag.m0, r.surge_no_drag.m2], mnd)] {
        for i in 0..2 {
            let rel = (sea_m[i] - q[i]).abs() / q[i];
            eprintln!("{name} m{}: rel {rel:e}", 2 * i);
            assert!(rel < tol, "{name} m{}: sea {} vs curve quadrature {} (rel {rel:e})", 2 * i, sea_m[i], q[i]);
        }
    }
    // Cd = 0 leaves only the tethers' inertia (Cm) loads: the statistics are
    // the no-drag ones to the size of those loads.
    let rel = (r.surge.significant_amplitude - r.surge_no_drag.significant_amplitude).abs() / r.surge_no_drag.significant_amplitude;
    eprintln!("Cd = 0: significant amplitude with tether inertia loads vs no drag: rel {rel:e}");
    assert!(rel < 2e-2, "Cd = 0: {} vs no drag {}", r.surge.significant_amplitude, r.surge_no_drag.significant_amplitude);
    // The statistics against the curve quadrature's moments (independent
    // of the solver's moments): Hs/2-type amplitude 2√m0, Tz = 2π√(m0/m2)
    // and the most probable maximum √(2 m0 ln(D/Tz)) follow the moments'
    // error (half of it for the square roots).
    for (stats, q) in [(r.surge, md), (r.surge_no_drag, mnd)] {
        let tz = 2.0 * PI * (q[0] / q[1]).sqrt();
        let checks = [(stats.significant_amplitude, 2.0 * q[0].sqrt()), (stats.tz, tz), (stats.mpm, (2.0 * q[0] * (sea.duration / tz).ln()).sqrt())];
        for (name, (a, b)) in ["significant amplitude", "Tz", "mpm"].iter().zip(checks) {
            let rel = (a - b).abs() / b;
            eprintln!("{name}: rel {rel:e} against the curve quadrature");
            assert!(rel < tol, "{name}: {a} vs {b} from the curve quadrature (rel {rel:e})");
        }
    }
}

/// β from its definition, recomputed on the result's own frequency nodes
/// with a direct fluid solve at each (no interpolation table), the coupled
/// response of `platform::coupled_at`, the deflection from
/// `StringResponse::deflection_at` and a 400-point Gauss rule along the tether.
fn beta_from_definition(g: &Geometry, d: &Dynamics, r: &tlp_surge::sea::SeaResponse) -> [f64; 2] {
    let setup = DynamicSetup::new(g, &Dynamics { amplitude: 1.0, ..*d });
    let l = g.gap();
    let (x, w) = gauss_legendre(400);
    let zs: Vec<(f64, f64)> = x.iter().zip(&w).map(|(xi, wi)| (0.5 * l * (xi + 1.0), 0.5 * l * wi)).collect();
    let mut var = [vec![0.0; zs.len()], vec![0.0; zs.len()]];
    let problem = tlp_surge::fluid::FluidProblem::new(g);
    for p in &r.spectrum {
        let mut f = problem.solve(2.0 * PI / p.omega);
        f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
        let flow = TetherFlow::new(&f, &setup);
        let c = coupled_at(&f, &setup, &flow, [r.beta[0] / p.omega, r.beta[1] / p.omega]).expect("no resonance");
        for j in 0..2 {
            for (q, &(sq, _)) in zs.iter().enumerate() {
                let u: tlp_surge::Complex64 = c.flow[j].iter().enumerate().map(|(m, um)| um * (tlp_surge::waves::gap_wavenumber(m, l) * sq).cos()).sum();
                let z = c.strings[j].deflection_at(&c.deflections[j], sq);
                let v = u + tlp_surge::Complex64::new(0.0, p.omega) * z;
                var[j][q] += p.weight * p.s_eta * v.norm_sqr();
            }
        }
    }
    let mut out = [0.0; 2];
    for j in 0..2 {
        let (mut cubic, mut square) = (0.0, 0.0);
        for (q, &(_, wq)) in zs.iter().enumerate() {
            square += wq * var[j][q];
            cubic += wq * var[j][q].powf(1.5);
        }
        out[j] = 0.5 * d.cd * (8.0 / PI).sqrt() * cubic / square;
    }
    out
}

#[test]
fn beta_is_a_fixed_point_of_its_definition() {
    beta_definition_case(&plain(), 1e-10);
}

#[test]
fn galerkin_beta_is_a_fixed_point_of_its_definition() {
    beta_definition_case(&Geometry::default(), GALERKIN_BETA_TOL);
}

/// β against its definition on exact Galerkin solves (measured 2.8e-9: the
/// fit's gap flows follow the Galerkin jitter to `gap_tol`, fluid::interp).
const GALERKIN_BETA_TOL: f64 = 7e-9;

fn beta_definition_case(g: &Geometry, tol: f64) {
    let g = *g;
    let d = Dynamics::default();
    let r = Solver::new().sea(&g, &d, &SeaState::default(), &[]).expect("sea solves");
    assert!(r.converged && r.status == "converged" && r.residual <= 1e-10, "{} {}", r.status, r.residual);
    let b = beta_from_definition(&g, &d, &r);
    for j in 0..2 {
        let rel = (b[j] - r.beta[j]).abs() / r.beta[j];
        eprintln!("β{}: {} definition {} rel {rel:e}", j + 1, r.beta[j], b[j]);
        // The independent path differs by the fluid fit's interpolation and
        // the tether quadrature.
        assert!(rel < tol, "β{} = {} vs its definition {} (rel {rel:e})", j + 1, r.beta[j], b[j]);
    }
    assert!(r.beta[0] > 0.0 && r.beta[1] > 0.0);
}

#[test]
fn the_iteration_converges_for_the_base_case_and_heavy_drag() {
    for (g, d) in [
        (Geometry::default(), Dynamics::default()),
        (plain(), Dynamics { diameter: 0.2, cd: 2.0, ..Default::default() }),
    ] {
        let r = Solver::new().sea(&g, &d, &SeaState::default(), &[]).expect("sea solves");
        assert!(r.converged, "D = {}, Cd = {}: {} residual {}", d.diameter, d.cd, r.status, r.residual);
        assert!(r.residual <= 1e-10);
        assert!(r.accuracy < 1e-6, "accuracy {}", r.accuracy);
        assert!(r.surge.significant_amplitude < r.surge_no_drag.significant_amplitude, "drag damps the resonant sea");
    }
}

#[test]
fn narrow_band_limit_is_the_regular_wave_lorentz_solution() {
    let g = plain();
    let d = Dynamics::default();
    let t0 = 6.0;
    let w0 = 2.0 * PI / t0;
    let a = 0.1;
    // A = (3√π/4) √(2 m0).
    let m0 = (a / (0.75 * PI.sqrt())).powi(2) / 2.0;
    let c = Solver::new().curve(&g, &Dynamics { amplitude: a, ..d }, &[t0]).expect("curve");
    let regular = [w0 * c[0].rd1.expect("rd1"), w0 * c[0].rd2.expect("rd2")];
    let mut s = Solver::new();
    let mut errors = Vec::new();
    for width in [0.04, 0.02, 0.01] {
        let spectrum = WaveSpectrum::Gaussian { omega: w0, width: width * w0, m0 };
        let echo = SeaEcho { hs: 4.0 * m0.sqrt(), tp: t0, gamma: f64::NAN, m0, duration: 10800.0 };
        let r = s.sea_spectrum(&g, &d, &spectrum, echo, &[], QUADRATURE_TOLERANCE).expect("narrow band solves");
        assert!(r.converged);
        let e = (0..2).map(|j| (r.beta[j] - regular[j]).abs() / regular[j]).fold(0.0, f64::max);
        errors.push(e);
    }
    eprintln!("narrow band: β vs regular-wave σRd, relative errors at widths 0.04, 0.02, 0.01 ω₀: {errors:?}");
    assert!(errors[2] < 1e-3, "β vs σ Rd of the regular wave: {errors:?}");
    // Measured: the error falls 4.15x and 4.03x per halving of the width
    // (second order in the width).
    assert!(errors[1] < errors[0] / 3.5 && errors[2] < errors[1] / 3.5, "the error falls about 4x per halving of the band: {errors:?}");
}

#[test]
fn refining_the_frequency_grid_changes_the_significant_amplitude_by_less_than_1e6() {
    let g = plain();
    let d = Dynamics::default();
    let sea = SeaState::default();
    let spectrum = WaveSpectrum::Jonswap(Jonswap::new(&sea, g.gravity));
    let echo = SeaEcho { hs: sea.hs, tp: sea.tp, gamma: sea.gamma, m0: spectrum.m0(), duration: sea.duration };
    let mut s = Solver::new();
    let coarse = s.sea_spectrum(&g, &d, &spectrum, echo, &[], QUADRATURE_TOLERANCE).expect("solves");
    let fine = s.sea_spectrum(&g, &d, &spectrum, echo, &[], 1e-13).expect("solves");
    assert!(fine.spectrum.len() > coarse.spectrum.len(), "the finer tolerance refines");
    for (a, b) in [(coarse.surge, fine.surge), (coarse.surge_no_drag, fine.surge_no_drag)] {
        let rel = (a.significant_amplitude - b.significant_amplitude).abs() / b.significant_amplitude;
        eprintln!("refinement: {} → {} nodes, significant amplitude rel change {rel:e}, reported accuracy {:e}", coarse.spectrum.len(), fine.spectrum.len(), coarse.accuracy);
        assert!(rel < 1e-6, "significant amplitude {} vs refined {} (rel {rel:e})", a.significant_amplitude, b.significant_amplitude);
        assert!(rel <= coarse.accuracy.max(1e-12) * 10.0, "the reported accuracy {} bounds the change {rel:e}", coarse.accuracy);
    }
}

#[test]
fn scaling_with_hs() {
    let g = plain();
    let d = Dynamics::default();
    let mut s = Solver::new();
    let small = s.sea(&g, &d, &SeaState { hs: 0.2, ..Default::default() }, &[]).expect("solves");
    let big = s.sea(&g, &d, &SeaState { hs: 0.4, ..Default::default() }, &[]).expect("solves");
    let ratio = big.surge_no_drag.m0 / small.surge_no_drag.m0;
    assert!((ratio - 4.0).abs() < 1e-12, "without drag m0 ∝ Hs²: ratio {ratio}");
    let sig = big.surge.significant_amplitude / small.surge.significant_amplitude;
    assert!(sig < 2.0 - 1e-3, "with drag the surge grows more slowly than Hs: ratio {sig}");
    assert!(big.beta[0] > small.beta[0], "drag grows with the sea");
}

#[test]
fn changing_the_sea_state_solves_no_fluid_problem() {
    let g = Geometry::default();
    let d = Dynamics::default();
    let mut s = Solver::new();
    let first = s.sea(&g, &d, &SeaState::default(), &[]).expect("solves");
    let (solves, built) = (s.fluid_solves, s.problems_built());
    assert!(solves > 0);
    for sea in [
        SeaState { hs: 1.0, ..Default::default() },
        SeaState { tp: 5.0, ..Default::default() },
        SeaState { tp: 40.0, ..Default::default() },
        SeaState { gamma: 1.0, ..Default::default() },
        SeaState { gamma: 20.0, ..Default::default() },
        SeaState { duration: 3600.0, ..Default::default() },
    ] {
        let r = s.sea(&g, &d, &sea, &[]).expect("solves");
        assert!(r.converged);
        assert_eq!(s.fluid_solves, solves, "{sea:?} solved the fluid problem again");
        assert_eq!(s.problems_built(), built);
    }
    // Mass and tether changes reuse it too; a geometry change does not.
    s.sea(&g, &Dynamics { mass: 800.0, cd: 2.0, ..d }, &SeaState::default(), &[]).expect("solves");
    assert_eq!(s.fluid_solves, solves);
    // The transfer at the curve's periods inside the table needs no solve.
    let t = s.sea(&g, &d, &SeaState::default(), &[4.0, 8.0, 12.0]).expect("solves");
    assert_eq!(s.fluid_solves, solves);
    assert_eq!(t.transfer.len(), 3);
    assert_eq!(t.surge, first.surge);
    s.sea(&Geometry { draft: 2.5, ..g }, &d, &SeaState::default(), &[]).expect("solves");
    assert!(s.fluid_solves > solves);
}

#[test]
fn the_transfer_matches_the_regular_wave_curve_at_the_same_rd() {
    let g = plain();
    let d = Dynamics::default();
    let periods = [5.0, 9.0, 13.0];
    let r = Solver::new().sea(&g, &d, &SeaState::default(), &periods).expect("solves");
    let c = Solver::new().curve(&g, &d, &periods).expect("curve");
    for (t, p) in r.transfer.iter().zip(&c) {
        let rel = (t.surge_over_a_no_drag - p.response_no_drag).abs() / p.response_no_drag;
        assert!(rel < 1e-8, "T = {}: no-drag transfer {} vs curve {}", t.period, t.surge_over_a_no_drag, p.response_no_drag);
        assert!(t.surge_over_a.expect("finite") < t.surge_over_a_no_drag * 1.5);
    }
}

#[test]
fn invalid_sea_states_name_the_field() {
    let g = plain();
    let d = Dynamics::default();
    let mut s = Solver::new();
    for (sea, field) in [
        (SeaState { hs: 0.0, ..Default::default() }, "hs"),
        (SeaState { hs: -1.0, ..Default::default() }, "hs"),
        (SeaState { hs: f64::NAN, ..Default::default() }, "hs"),
        (SeaState { tp: 0.0, ..Default::default() }, "tp"),
        (SeaState { tp: -3.0, ..Default::default() }, "tp"),
        (SeaState { tp: 61.0, ..Default::default() }, "tp"),
        (SeaState { gamma: 0.99, ..Default::default() }, "gamma"),
        (SeaState { gamma: 20.5, ..Default::default() }, "gamma"),
        (SeaState { gamma: f64::INFINITY, ..Default::default() }, "gamma"),
        (SeaState { duration: 0.0, ..Default::default() }, "duration"),
    ] {
        let e = s.sea(&g, &d, &sea, &[]).expect_err("refused");
        assert_eq!(e.parameter, field, "{sea:?}: {e}");
        assert!(e.message.contains("valid range"), "{e}");
    }
    let e = s.sea(&g, &Dynamics { cd: -1.0, ..d }, &SeaState::default(), &[]).expect_err("refused");
    assert_eq!(e.parameter, "cd");
    let e = s.sea(&g, &d, &SeaState::default(), &[-1.0]).expect_err("refused");
    assert_eq!(e.parameter, "periods");
    assert_eq!(s.fluid_solves, 0, "validation before any fluid solve");
    // Checked after the solve: D ≥ Tz, and a Tp whose spectrum lies above the table.
    for (sea, field) in [(SeaState { duration: 5.0, ..Default::default() }, "duration"), (SeaState { tp: 0.5, ..Default::default() }, "tp")] {
        let e = s.sea(&g, &d, &sea, &[]).expect_err("refused");
        assert_eq!(e.parameter, field, "{sea:?}: {e}");
        assert!(e.message.contains("valid range"), "{e}");
    }
}

#[test]
fn a_sea_state_after_a_curve_builds_no_fluid_problem_and_a_move_solves_none() {
    let g = Geometry::default();
    let d = Dynamics::default();
    let mut s = Solver::new();
    let periods: Vec<f64> = (0..200).map(|i| 2.0 + 18.0 * i as f64 / 199.0).collect();
    s.curve(&g, &d, &periods).expect("curve");
    let (built, before) = (s.problems_built(), s.fluid_solves);
    let first = s.sea(&g, &d, &SeaState::default(), &[]).expect("sea");
    let cost = s.fluid_solves - before;
    eprintln!("first sea after the curve: {cost} fluid solves, {} problems built", s.problems_built() - built);
    assert_eq!(s.problems_built(), built, "the curve's fluid problem is reused");
    let bound = 6 * (1 << tlp_surge::fluid::interp::MAX_BISECTIONS) * tlp_surge::fluid::interp::PANEL_MAX_SOLVES as u64;
    assert!(cost > 0 && cost <= bound, "{cost} solves, bound {bound}");
    assert!(first.converged && !first.gap_truncated);
    let after = s.fluid_solves;
    for sea in [SeaState { hs: 1.0, ..Default::default() }, SeaState { tp: 7.0, ..Default::default() }, SeaState { gamma: 1.0, ..Default::default() }] {
        s.sea(&g, &d, &sea, &[]).expect("sea");
        assert_eq!(s.fluid_solves, after, "{sea:?} solved a fluid problem");
        assert_eq!(s.problems_built(), built);
    }
    // The curve again: its own cache, no solve.
    s.curve(&g, &d, &periods).expect("curve");
    assert_eq!(s.fluid_solves, after);
}

#[test]
fn at_the_smallest_inset_the_gap_series_is_converged_at_both_depths() {
    for depth in [20.0, 60.0] {
        let g = Geometry { depth, ..Default::default() };
        let d = Dynamics { inset: 0.01, ..Default::default() };
        let r = Solver::new().sea(&g, &d, &SeaState { hs: 2.0, tp: 8.0, ..Default::default() }, &[]).expect("sea");
        eprintln!("h = {depth} m, inset 0.01 m: Hs/2 with drag {} m, β {:?}, {} nodes, gap_truncated {}", r.surge.significant_amplitude, r.beta, r.spectrum.len(), r.gap_truncated);
        assert!(r.converged && !r.gap_truncated, "h = {depth}: {} truncated {}", r.status, r.gap_truncated);
    }
}

#[test]
fn at_the_smallest_inset_the_statistics_are_stable_under_doubling_the_gap_modes() {
    let g = Geometry::default();
    let d = Dynamics { inset: 0.01, ..Default::default() };
    let sea = SeaState { hs: 2.0, tp: 8.0, ..Default::default() };
    let spectrum = WaveSpectrum::Jonswap(Jonswap::new(&sea, g.gravity));
    let echo = SeaEcho { hs: sea.hs, tp: sea.tp, gamma: sea.gamma, m0: spectrum.m0(), duration: sea.duration };
    let mut s = Solver::new();
    let wanted = tlp_surge::fluid::galerkin::wanted_gap_modes(g.gap(), d.inset);
    let base = s.sea_with_gap_modes(&g, &d, &spectrum, echo, &[], QUADRATURE_TOLERANCE, None).expect("sea");
    let doubled = s.sea_with_gap_modes(&g, &d, &spectrum, echo, &[], QUADRATURE_TOLERANCE, Some(2 * wanted)).expect("sea");
    assert!(base.converged && doubled.converged && !base.gap_truncated);
    let change = |a: &tlp_surge::sea::SeaResponse, b: &tlp_surge::sea::SeaResponse| {
        [(a.surge.significant_amplitude, b.surge.significant_amplitude), (a.surge.tz, b.surge.tz), (a.beta[0], b.beta[0]), (a.beta[1], b.beta[1])].iter().map(|(x, y)| (x - y).abs() / y.abs()).fold(0.0f64, f64::max)
    };
    let worst = change(&base, &doubled);
    eprintln!("inset 0.01 m: {wanted} -> {} gap modes, statistics and β change by {worst:e}", 2 * wanted);
    // Measured 5.2e-12 (the property asked for is 1e-8); an eighth of the
    // modes (1432) moves them by 6.6e-5.
    assert!(worst < 1.5e-11, "not gap-converged: {worst:e}");
}

#[test]
fn a_warm_started_sea_move_equals_a_cold_solve() {
    // A sea-state move starts β from the last solve of the same dynamics
    // and on the grid it ended on; a fresh Solver starts from the no-drag
    // tether flow on the inset's grid. Both must reach the same fixed point
    // on the same frequencies.
    let g = Geometry::default();
    let d = Dynamics::default();
    let mut warm = Solver::new();
    warm.sea(&g, &d, &SeaState::default(), &[]).expect("sea");
    let mut worst = 0.0f64;
    for sea in [SeaState { hs: 0.4, ..Default::default() }, SeaState { hs: 0.41, tp: 8.0, ..Default::default() }, SeaState { gamma: 1.5, tp: 12.0, ..Default::default() }, SeaState { hs: 0.1, ..Default::default() }] {
        let w = warm.sea(&g, &d, &sea, &[]).expect("warm");
        let c = Solver::new().sea(&g, &d, &sea, &[]).expect("cold");
        assert!(w.converged && c.converged);
        assert_eq!(w.spectrum.len(), c.spectrum.len(), "{sea:?}: the same adaptive frequencies");
        for (x, y) in [(w.surge.significant_amplitude, c.surge.significant_amplitude), (w.surge.tz, c.surge.tz), (w.beta[0], c.beta[0]), (w.beta[1], c.beta[1]), (w.surge_no_drag.m0, c.surge_no_drag.m0)] {
            worst = worst.max((x - y).abs() / y.abs());
        }
    }
    eprintln!("warm-started sea moves vs cold solves: largest relative difference {worst:e}");
    // Measured 1.9e-13: the fixed point's own tolerance (1e-12) bounds it.
    assert!(worst < 1e-12, "warm {worst:e}");
}
