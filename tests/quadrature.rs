//! The quadrature test: the Rd the Solver reports (its own tether grid,
//! `TetherGrid::for_inset`, refined for the end layers) against an
//! independent dense Gauss reference, over a fixed-seed set of inputs that
//! spans the inset ε from 1e-3 b to 0.99 b, Galerkin (converged series and
//! the 1200-mode cap) and plain matching (N = 15..100, 1200, and 1205: the fewest modes whose grid goes past the mode table), periods
//! 0.8 to 60 s, shallow and deep water, all three tether materials.
//!
//! Measure: the relative residual max_j |G_dense(Rd)_j − Rd_j| / max_j |G_dense(Rd)_j|
//! of the converged Rd in the dense Lorentz map G_dense. The Solver's Rd is
//! a fixed point of its own map to 1e-12, so this is the quadrature error of
//! one map evaluation at the converged point (the error model of
//! src/tether/grid.rs puts it below 1e-9: measured worst 5.7e-10; the test
//! asks for 1e-9).
//!
//! The reference shares nothing with the Solver's quadrature: 20-point
//! Gauss–Legendre on max(λ_max ℓ/2, 2|a|ℓ, 60) equal panels (λ_max h ≤ 2
//! and |a| h ≤ 0.5: the gap series is band-limited to λ_max, the string's
//! homogeneous part varies on 1/|a|), the end panels split geometrically down
//! to 1e-7 of their length, each panel bisected adaptively where |V|³ (branch
//! points at the complex zeros of |V|²) is not yet integrated to 1e-13 of
//! the panel's value, with V evaluated exactly at every node (not
//! interpolated as in `tether::LorentzSums`): cos λ_m s by a rotation
//! recurrence (resynchronised every 64 modes) instead of the grid's table,
//! the homogeneous part by `StringResponse::sinh_ratio`.

use num_complex::Complex64 as C64;
use std::f64::consts::PI;
#[path = "common/regression.rs"]
mod regression;
use regression::{quadrature_cases as cases, PAST_THE_TABLE};
use tlp_surge::fluid::FluidSolution;
use tlp_surge::inputs::Inputs;
use tlp_surge::platform::{coupled_at, DynamicSetup, TetherFlow};
use tlp_surge::tether::{gauss_legendre, TetherGrid};

/// Panels of the dense reference.
#[derive(Clone, Copy, PartialEq)]
enum Panels {
    /// Equal panels with λ_max h ≤ 2 (any gap series, truncated or not).
    Uniform,
    /// For a series converged at the tether (|u_m| ≤ e^{-λ_m ε}, analytic in
    /// a strip of half-width ~ε about the tether, singular only near the
    /// corner, ε above s = ℓ): panels geometrically graded towards s = ℓ,
    /// [ℓ − 2^{j+1} ε/4, ℓ − 2^j ε/4] (each at least its length from the
    /// corner) and [ℓ − ε/4, ℓ] in four, with the equal panels of |a| h ≤ 0.5.
    /// Cost nodes × modes independent of λ_max: used above
    /// [`UNIFORM_MAX_MODES`], checked against `Uniform` at 2865 modes.
    Graded,
}

/// Largest mode count for which the cases use the `Uniform` reference.
const UNIFORM_MAX_MODES: usize = 4000;

/// The dense Lorentz map at `rd` (see the module header).
fn dense_rd(f: &FluidSolution, setup: &DynamicSetup, rd: [f64; 2], kind: Panels) -> [f64; 2] {
    let flow = TetherFlow::new(f, setup);
    let c = coupled_at(f, setup, &flow, rd).unwrap();
    let l = setup.geometry.gap();
    let (gx, gw) = gauss_legendre(20);
    let iw = C64::new(0.0, f.omega);
    [0, 1].map(|j| {
        let st = &c.strings[j];
        let defl = &c.deflections[j];
        let nm = c.flow[j].len();
        let lam_max = tlp_surge::waves::gap_wavenumber(nm.saturating_sub(1), l);
        let ripple = if kind == Panels::Uniform { 0.5 * lam_max * l } else { 0.0 };
        let panels = (ripple.max(2.0 * st.a.norm() * l).ceil() as usize).clamp(60, 400_000);
        let h = l / panels as f64;
        let mut edges: Vec<f64> = (0..=panels).map(|p| l * p as f64 / panels as f64).collect();
        if kind == Panels::Graded {
            let q = 0.25 * setup.dynamics.inset;
            edges.extend((1..4).map(|i| l - 0.25 * q * i as f64));
            let mut w = q;
            while w < l {
                edges.push(l - w);
                w *= 2.0;
            }
        }
        let mut w = h;
        while w > 1e-7 * h {
            w *= 0.5;
            edges.push(w);
            edges.push(l - w);
        }
        edges.sort_by(f64::total_cmp);
        let v_modal: Vec<C64> = (0..nm).map(|m| c.flow[j][m] + iw * defl.alpha[m]).collect();
        let v_at = |s: f64| -> C64 {
            let th = PI * s / l;
            let rot = C64::new(th.cos(), th.sin());
            let mut z = C64::new(1.0, 0.0);
            let mut acc = C64::new(0.0, 0.0);
            for (m, vm) in v_modal.iter().enumerate() {
                if m % 64 == 0 {
                    let t = m as f64 * th;
                    z = C64::new(t.cos(), t.sin());
                }
                acc += vm * z.re;
                z *= rot;
            }
            acc + iw * ((defl.top - defl.zp_top) * st.sinh_ratio(s) - defl.zp_bottom * st.sinh_ratio(l - s))
        };
        // (∫|V|³, ∫|V|²) on [a, b] by the 20-point rule.
        let rule = |a: f64, b: f64| -> (f64, f64) {
            let (mut cube, mut square) = (0.0, 0.0);
            for (x, wt) in gx.iter().zip(&gw) {
                let v2 = v_at(0.5 * (a + b) + 0.5 * (b - a) * x).norm_sqr();
                square += 0.5 * (b - a) * wt * v2;
                cube += 0.5 * (b - a) * wt * v2 * v2.sqrt();
            }
            (cube, square)
        };
        // |V|³ has branch points at the complex zeros of |V|²: where a
        // panel's value and its halves' differ by more than 1e-13 of the
        // halves plus 1e-14 of the panel's share of the total (the floor
        // keeps the rounding of V, summed over the modes, from driving the
        // bisection), bisect (exact V at every node; at most 30 levels).
        fn adapt(rule: &dyn Fn(f64, f64) -> (f64, f64), a: f64, b: f64, whole: (f64, f64), floor: f64, depth: usize) -> (f64, f64) {
            let m = 0.5 * (a + b);
            let (l, r) = (rule(a, m), rule(m, b));
            let halves = (l.0 + r.0, l.1 + r.1);
            if (halves.0 - whole.0).abs() <= 1e-13 * halves.0.abs() + floor * (b - a) || depth >= 30 {
                return halves;
            }
            let (x, y) = (adapt(rule, a, m, l, floor, depth + 1), adapt(rule, m, b, r, floor, depth + 1));
            (x.0 + y.0, x.1 + y.1)
        }
        let wholes: Vec<(f64, f64)> = edges.windows(2).map(|e| rule(e[0], e[1])).collect();
        let floor = 1e-14 * wholes.iter().map(|w| w.0).sum::<f64>() / l;
        let (mut cube, mut square) = (0.0, 0.0);
        for (e, whole) in edges.windows(2).zip(&wholes) {
            let (c3, c2) = adapt(&rule, e[0], e[1], *whole, floor, 0);
            cube += c3;
            square += c2;
        }
        4.0 * setup.dynamics.cd / (3.0 * PI * f.omega) * cube / square
    })
}

/// Every case within 1e-9 of the dense reference. Measured at
/// commit time: worst 5.7e-10 (a random draw, plain N = 17); 3.5e-10 at
/// b = 5 mm, ε = 1 mm, Galerkin at the cap;
/// before the ripple rule's table was widened 8.2e-7 there, and 1e-7 at
/// ε = 1e-3 b in the base geometry.
#[test]
fn rd_matches_a_dense_gauss_reference_over_insets_modes_and_periods() {
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for (name, inp, period) in cases() {
        let inp = Inputs { periods: Some(vec![period]), ..inp };
        let (g, d, periods) = inp.resolve().unwrap();
        let mut solver = tlp_surge::sweep::Solver::new();
        solver.curve(&g, &d, &periods).unwrap();
        let p = solver.last_responses()[0].clone();
        let f = solver.fluid(&g, &periods).unwrap()[0].clone();
        let setup = DynamicSetup::new(&g, &d);
        let l = g.gap();
        let modes = f.gap_modes();
        let grid = TetherGrid::for_inset(l, modes, d.inset);
        let kind = if TetherGrid::converged_at(l, modes, d.inset) { "smooth" } else { "ripple" };
        if name == PAST_THE_TABLE {
            // The fewest modes past the table: one mode less stops at it.
            assert!(grid.tabulated_modes() < modes, "{name}: {} of {modes} rows tabulated", grid.tabulated_modes());
            let fewer = TetherGrid::for_inset(l, modes - 1, d.inset);
            assert_eq!(fewer.tabulated_modes(), modes - 1, "{name}: one mode less is within the table");
        }
        let nodes = tlp_surge::platform::layer_grid(&f, &setup, &grid, p.rd).map_or(grid.len(), |g| g.len());
        if !p.converged() {
            failures.push(format!("{name}: {:?} ({inp:?})", p.status));
            continue;
        }
        let reference = if modes > UNIFORM_MAX_MODES { Panels::Graded } else { Panels::Uniform };
        let image = dense_rd(&f, &setup, p.rd, reference);
        let res = (image[0] - p.rd[0]).abs().max((image[1] - p.rd[1]).abs()) / image[0].abs().max(image[1].abs());
        let line = format!(
            "{name:<34} {:<8} T = {period:<7.3} h = {:<8.3} b = {:<7.4} ε/b = {:<8.2e} N = {modes:<5} {kind} {nodes:>5} nodes: {res:.2e}",
            g.method.name(),
            g.depth,
            g.half_width,
            d.inset / g.half_width
        );
        eprintln!("{line}");
        if res.is_nan() || res >= 1e-9 {
            failures.push(format!("{line}\n  Rd {:?} dense {image:?}\n  {inp:?}", p.rd));
        }
        rows.push(res);
    }
    let worst = rows.iter().copied().fold(0.0, f64::max);
    eprintln!("{} cases, worst relative residual {worst:.2e}", rows.len());
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The two references agree where both apply: a series converged at the
/// tether with few enough modes for the uniform one (ε = 1e-2 b in the base
/// geometry: 2865 modes, T = 14 s).
#[test]
fn graded_reference_matches_the_uniform_one() {
    let inp = Inputs { inset: 0.04, periods: Some(vec![14.0]), ..Inputs::default() };
    let (g, d, periods) = inp.resolve().unwrap();
    let mut solver = tlp_surge::sweep::Solver::new();
    solver.curve(&g, &d, &periods).unwrap();
    let p = solver.last_responses()[0].clone();
    let f = solver.fluid(&g, &periods).unwrap()[0].clone();
    assert!(f.gap_modes() > 2000 && TetherGrid::converged_at(g.gap(), f.gap_modes(), d.inset), "{} modes", f.gap_modes());
    let setup = DynamicSetup::new(&g, &d);
    let u = dense_rd(&f, &setup, p.rd, Panels::Uniform);
    let gr = dense_rd(&f, &setup, p.rd, Panels::Graded);
    let diff = (u[0] - gr[0]).abs().max((u[1] - gr[1]).abs()) / u[0].abs().max(u[1].abs());
    eprintln!("uniform {u:?} graded {gr:?}: {diff:.2e}");
    assert!(diff < 1e-11, "{diff:e}");
}

/// `LorentzSums` integrates |V|³ across a zero of V inside a panel
/// adaptively and counts the panel (`kinked_panels`): V(s) = s − s₀ on one
/// 8-point panel [0, 1] (Gauss alone errs by ~1e-4 on the kink of |s − s₀|³;
/// ∫|V|³ = (s₀⁴ + (1 − s₀)⁴)/4, ∫|V|² = (s₀³ + (1 − s₀)³)/3 in closed
/// form), then a panel [1, 2] with no zero (not counted).
#[test]
fn lorentz_sums_integrate_a_kink_adaptively_and_count_it() {
    use tlp_surge::tether::LorentzSums;
    let (x, w) = gauss_legendre(tlp_surge::tether::GAUSS_ORDER);
    let s0: f64 = 0.3;
    let add_panel = |sums: &mut LorentzSums, a: f64| {
        for (xi, wi) in x.iter().zip(&w) {
            let s = a + 0.5 * (xi + 1.0);
            sums.add(0.5 * wi, C64::new(s - s0, 0.0));
        }
    };
    // cd = 3π/4 and σ = 1 make Rd = ∫|V|³ / ∫|V|².
    let rd = |sums: &LorentzSums| sums.rd(0.75 * PI, 1.0);
    let mut sums = LorentzSums::default();
    add_panel(&mut sums, 0.0);
    let want = ((s0.powi(4) + (1.0 - s0).powi(4)) / 4.0) / ((s0.powi(3) + (1.0 - s0).powi(3)) / 3.0);
    let gauss_only: f64 = x.iter().zip(&w).map(|(xi, wi)| 0.5 * wi * (0.5 * (xi + 1.0) - s0).abs().powi(3)).sum::<f64>() / ((s0.powi(3) + (1.0 - s0).powi(3)) / 3.0);
    let e = (rd(&sums) - want).abs() / want;
    eprintln!("kinked panel: Rd error {e:.1e} (Gauss alone {:.1e}), {} kinked", (gauss_only - want).abs() / want, sums.kinked_panels());
    assert_eq!(sums.kinked_panels(), 1);
    // Measured 1.5e-15 and 1.7e-16 (rounding).
    assert!(e < 5e-15, "{e:e}");
    assert!((gauss_only - want).abs() / want > 1e-6, "the kink is visible to the plain rule");
    // A second panel, V from 0.7 to 1.7: no zero, not counted.
    add_panel(&mut sums, 1.0);
    let want2 = ((s0.powi(4) + (2.0 - s0).powi(4)) / 4.0) / ((s0.powi(3) + (2.0 - s0).powi(3)) / 3.0);
    let e2 = (rd(&sums) - want2).abs() / want2;
    eprintln!("with a smooth panel: Rd error {e2:.1e}, {} kinked", sums.kinked_panels());
    assert_eq!(sums.kinked_panels(), 1);
    assert!(e2 < 5e-15, "{e2:e}");
}

/// `MAX_WORK_ENTRIES` bounds the end-layer refinement of a many-mode grid:
/// a 50 000-mode smooth grid refined for an oscillating string of |a| =
/// 1000/m (which would want ~36 000 panels) keeps node × mode work within
/// the bound, no more panels than `panel_budget` and a quadrature of the
/// whole tether (weights summing to ℓ). Where the budget allows (15 modes),
/// the refinement resolves the layer: ∫ e^{-2αs} cos²(βs) ds on the refined
/// grid matches its closed form to 1e-14 (the unrefined grid does not).
#[test]
fn refinement_stays_within_max_work_entries_and_resolves_within_budget() {
    use tlp_surge::tether::{GAUSS_ORDER, MAX_PANELS, MAX_TABLE_ENTRIES, MAX_WORK_ENTRIES};
    let l = 18.0;
    let many = 50_000;
    let grid = TetherGrid::smooth(l, many, 0.01);
    let a = C64::new(0.0, 1000.0);
    assert!(!grid.resolves(a));
    let refined = grid.refined(a);
    let panels = refined.panels.len();
    let work = refined.len() * many;
    // The documented budget (MAX_PANELS): the panels whose full table fits,
    // or up to MAX_PANELS whose work fits MAX_WORK_ENTRIES.
    let per_panel = many * GAUSS_ORDER;
    let budget = (MAX_TABLE_ENTRIES / per_panel).max(MAX_PANELS.min(MAX_WORK_ENTRIES / per_panel));
    eprintln!("{many} modes: {} -> {panels} panels (budget {budget}), {work} node-mode entries (bound {MAX_WORK_ENTRIES})", grid.panels.len());
    assert!(panels > grid.panels.len(), "the refinement refines");
    assert!(panels <= budget && work <= MAX_WORK_ENTRIES.max(MAX_TABLE_ENTRIES), "{panels} panels, {work} entries");
    let total: f64 = refined.weights.iter().sum();
    assert!((total - l).abs() < 1e-12 * l, "weights sum to {total}");
    // Within the budget the layer is resolved.
    let (alpha, beta) = (50.0, 30.0);
    let a = C64::new(alpha, beta);
    let few = TetherGrid::smooth(l, 15, 0.1);
    let fine = few.refined(a);
    assert!(fine.resolves(a) && !few.resolves(a));
    let c = C64::new(2.0 * alpha, -2.0 * beta);
    let exact = (1.0 - (-2.0 * alpha * l).exp()) / (4.0 * alpha) + 0.5 * ((1.0 - (-c * l).exp()) / c).re;
    let integral = |g: &TetherGrid| g.s.iter().zip(&g.weights).map(|(&s, &w)| w * (-2.0 * alpha * s).exp() * (beta * s).cos().powi(2)).sum::<f64>();
    let (e_fine, e_coarse) = ((integral(&fine) - exact).abs() / exact, (integral(&few) - exact).abs() / exact);
    eprintln!("end layer |a| = {:.1}/m: refined grid ({} panels) error {e_fine:.1e}, unrefined ({} panels) {e_coarse:.1e}", a.norm(), fine.panels.len(), few.panels.len());
    // Measured 0 (to the last bit): the rounding floor.
    assert!(e_fine < 1e-14, "{e_fine:e}");
    assert!(e_coarse > 1e-6, "{e_coarse:e}");
}
