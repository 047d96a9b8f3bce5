//! The fixed-point solver of two non-negative unknowns (src/fixed_point.rs):
//! synthetic maps with known fixed points (a contraction, an expansive map
//! that relaxation cannot follow, a fixed point on the steep flank of a
//! peak), and the drag map of the regression set of extreme inputs
//! (tests/robust.rs, tests/platform.rs), where the solver must converge and
//! equal plain relaxation run to convergence.
use tlp_surge::fixed_point::{solve, Failure, MapError, Outcome, Problem, Stages, TOLERANCE};
use tlp_surge::fluid::FluidSolution;
use tlp_surge::platform::{coupled_at, no_drag_start, DynamicSetup, TetherFlow};
use tlp_surge::tether::{TetherError, TetherGrid};

#[path = "common/regression.rs"]
mod regression;
use regression::{ray_cases, regression_set};

fn problem(start: [f64; 2], scale: f64) -> Problem {
    Problem { start: Some(start), jacobian: None, scale, nudge: false, stages: Stages::default() }
}

fn rel2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).abs().max((a[1] - b[1]).abs()) / b[0].abs().max(b[1].abs())
}

fn converged(o: &Outcome) -> bool {
    matches!(o, Outcome::Converged { .. })
}

/// A coupled linear contraction G(x) = A x + c: the fixed point solves
/// (I − A) x = c (Cramer), found to the tolerance from 0, with and without
/// Anderson.
#[test]
fn finds_the_fixed_point_of_a_contraction() {
    let a = [[0.6, 0.25], [-0.3, 0.7]];
    let c = [0.4, 1.3];
    let (m00, m01, m10, m11) = (1.0 - a[0][0], -a[0][1], -a[1][0], 1.0 - a[1][1]);
    let det = m00 * m11 - m01 * m10;
    let exact = [(c[0] * m11 - m01 * c[1]) / det, (m00 * c[1] - m10 * c[0]) / det];
    for stages in [Stages::default(), Stages { anderson: false, ..Stages::default() }] {
        let mut map = |x: [f64; 2]| -> Result<[f64; 2], MapError<()>> { Ok([a[0][0] * x[0] + a[0][1] * x[1] + c[0], a[1][0] * x[0] + a[1][1] * x[1] + c[1]]) };
        let fp = solve(&Problem { stages, ..problem([0.0; 2], 1.0) }, &mut map).unwrap();
        let err = rel2(fp.x, exact);
        eprintln!("contraction, {stages:?}: {} evaluations, error {err:.2e}", fp.evaluations);
        assert!(converged(&fp.outcome), "{:?}", fp.outcome);
        // The stopping residual 1e-12 over 1 − ρ(A) = 0.3 bounds the error.
        assert!(err < 5e-12, "{:?} vs {exact:?}: {err:e}", fp.x);
    }
}

/// G(x) = x* + 2 (x − x*) + 0.3 |x − x*|² e: every relaxed step moves away
/// from x*, so only the accelerated or Newton stages find it; with Anderson
/// off, Newton (stage 3) must.
#[test]
fn finds_the_fixed_point_of_an_expansive_map() {
    let star = [0.7, 1.9];
    let map_at = |x: [f64; 2]| {
        let d = [x[0] - star[0], x[1] - star[1]];
        let q = 0.3 * (d[0] * d[0] + d[1] * d[1]);
        [star[0] + 2.0 * d[0] + 0.5 * d[1] + q, star[1] - 0.4 * d[0] + 2.0 * d[1] + q]
    };
    for stages in [Stages::default(), Stages { anderson: false, ..Stages::default() }] {
        let mut map = |x: [f64; 2]| -> Result<[f64; 2], MapError<()>> { Ok(map_at(x)) };
        let fp = solve(&Problem { stages, ..problem([0.9, 1.6], 1.0) }, &mut map).unwrap();
        let err = rel2(fp.x, star);
        eprintln!("expansive, {stages:?}: {} evaluations, error {err:.2e}", fp.evaluations);
        assert!(converged(&fp.outcome), "{stages:?}: {:?} at {:?}", fp.outcome, fp.x);
        assert!(err < 2e-13, "{:?}: {err:e}", fp.x);
    }
    // Without stage 3 the ray search (stage 4) finds it, at many more evaluations.
    let mut map = |x: [f64; 2]| -> Result<[f64; 2], MapError<()>> { Ok(map_at(x)) };
    let no_newton = solve(&Problem { stages: Stages { newton: false, ..Stages::default() }, ..problem([0.9, 1.6], 1.0) }, &mut map).unwrap();
    eprintln!("expansive without Newton: {:?} after {} evaluations", no_newton.outcome, no_newton.evaluations);
    // Plain relaxation alone cannot: the iteration gives up, honestly.
    let mut map = |x: [f64; 2]| -> Result<[f64; 2], MapError<()>> { Ok(map_at(x)) };
    let none = Stages { secant: false, anderson: false, newton: false, ray: false };
    let fp = solve(&Problem { stages: none, ..problem([0.9, 1.6], 1.0) }, &mut map).unwrap();
    assert!(!converged(&fp.outcome), "{:?} at {:?}", fp.outcome, fp.x);
}

/// G(x) = e s(e·x) with s(t) = 1 + 0.9 tanh((1 − t)/0.004): the one fixed
/// point x* = e (t = 1) sits on a flank of slope −225, where relaxation
/// overshoots by two orders of magnitude at every step. From either side
/// and from 0 the solver must find it.
#[test]
fn finds_a_fixed_point_on_a_steep_flank() {
    let e = [0.6, 0.8];
    let s = |t: f64| 1.0 + 0.9 * ((1.0 - t) / 0.004).tanh();
    let mut map = |x: [f64; 2]| -> Result<[f64; 2], MapError<()>> {
        let v = s(e[0] * x[0] + e[1] * x[1]);
        Ok([e[0] * v, e[1] * v])
    };
    for start in [[0.0, 0.0], [0.5, 0.7], [3.0, 0.1], [0.62, 0.81]] {
        let fp = solve(&problem(start, 1.0), &mut map).unwrap();
        assert!(converged(&fp.outcome), "from {start:?}: {:?} at {:?}", fp.outcome, fp.x);
        let err = rel2(fp.x, e);
        eprintln!("flank, from {start:?}: {} evaluations, error {err:.2e}", fp.evaluations);
        assert!(err < 1e-13, "from {start:?}: {:?}: {err:e}", fp.x);
    }
}

/// A map that fails at its start reports the failure; one that declines
/// reports the decline; a nudge off 0 recovers from a failure at 0 only.
#[test]
fn reports_map_failures_and_declines() {
    let mut fails = |_: [f64; 2]| -> Result<[f64; 2], MapError<&str>> { Err(MapError::Failed("no value")) };
    assert_eq!(solve(&problem([1.0, 1.0], 1.0), &mut fails).unwrap_err(), Failure::Map("no value"));
    let mut declines = |_: [f64; 2]| -> Result<[f64; 2], MapError<&str>> { Err(MapError::Declined) };
    assert_eq!(solve(&problem([1.0, 1.0], 1.0), &mut declines).unwrap_err(), Failure::Declined);
    let mut nan = |_: [f64; 2]| -> Result<[f64; 2], MapError<&str>> { Ok([f64::NAN, 0.0]) };
    assert_eq!(solve(&problem([1.0, 1.0], 1.0), &mut nan).unwrap_err(), Failure::NonFinite);
    let mut singular_at_zero = |x: [f64; 2]| -> Result<[f64; 2], MapError<&str>> { if x == [0.0, 0.0] { Err(MapError::Failed("resonance")) } else { Ok([0.5 + 0.1 * x[1], 0.25]) } };
    let fp = solve(&Problem { nudge: true, ..problem([0.0, 0.0], 1.0) }, &mut singular_at_zero).unwrap();
    assert!(converged(&fp.outcome) && rel2(fp.x, [0.525, 0.25]) < 1e-12, "{fp:?}");
}

/// The direct drag map Rd → G(Rd) of one period (coupled solution at fixed
/// Rd, Lorentz integral on `grid`).
fn drag_map<'a>(f: &'a FluidSolution, setup: &'a DynamicSetup, grid: &'a TetherGrid) -> impl FnMut([f64; 2]) -> Result<[f64; 2], MapError<TetherError>> + 'a {
    let flow = TetherFlow::new(f, setup);
    move |rd| {
        let c = coupled_at(f, setup, &flow, rd).map_err(MapError::Failed)?;
        Ok([0, 1].map(|j| c.strings[j].lorentz_rd(setup.dynamics.cd, grid, &c.flow[j], &c.deflections[j])))
    }
}

/// Plain relaxation x ← x + ω (G(x) − x), ω halved whenever the step
/// grows, until the step is 1e-14 of |G|; `None` after 20 000 steps.
fn relaxed(map: &mut impl FnMut([f64; 2]) -> Result<[f64; 2], MapError<TetherError>>, start: [f64; 2]) -> Option<[f64; 2]> {
    let mut x = start;
    let mut w = 1.0;
    let mut last_step = f64::INFINITY;
    for _ in 0..20_000 {
        let g = map(x).ok()?;
        let step = (g[0] - x[0]).abs().max((g[1] - x[1]).abs());
        if step <= 1e-14 * g[0].abs().max(g[1].abs()) {
            return Some(g);
        }
        if step > last_step {
            w *= 0.5;
        }
        last_step = step;
        x = [(x[0] + w * (g[0] - x[0])).max(0.0), (x[1] + w * (g[1] - x[1])).max(0.0)];
    }
    None
}

/// On the drag map of every regression point the solver converges (but at
/// an undamped string resonance, where the map has no value at Rd = 0), its
/// point is a fixed point of the map, and it equals plain relaxation run to
/// convergence to 1e-10 wherever that converges (most points; counted).
#[test]
fn converges_on_the_regression_set_and_equals_relaxation() {
    let (mut points, mut resonances, mut compared) = (0usize, 0usize, 0usize);
    let mut worst = 0.0f64;
    let mut evaluations = 0usize;
    let mut worst_residual = 0.0f64;
    for (g, d, t) in regression_set() {
        let f = tlp_surge::fluid::solve(&g, t);
        let setup = DynamicSetup::new(&g, &d);
        let grid = TetherGrid::for_inset(g.gap(), f.gap_modes(), d.inset);
        let start = no_drag_start(&f, &setup, &grid);
        let mut map = drag_map(&f, &setup, &grid);
        let cold = if d.cd == 0.0 { [0.0; 2] } else { start.unwrap_or([0.0; 2]) };
        let prob = Problem { start: Some(cold), jacobian: None, scale: d.diameter, nudge: d.cd > 0.0, stages: Stages::default() };
        let fp = match solve(&prob, &mut map) {
            Ok(fp) => fp,
            Err(Failure::Map(TetherError::StringResonance { .. })) if d.damping == 0.0 => {
                resonances += 1;
                continue;
            }
            Err(e) => panic!("T = {t} s: {e:?}\n{g:?}\n{d:?}"),
        };
        points += 1;
        evaluations += fp.evaluations;
        assert!(converged(&fp.outcome), "T = {t} s: {:?} at {:?}\n{g:?}\n{d:?}", fp.outcome, fp.x);
        let image = map(fp.x).expect("the map has a value at its fixed point");
        let res = (image[0] - fp.x[0]).abs().max((image[1] - fp.x[1]).abs()) / image[0].abs().max(image[1].abs()).max(1e-300);
        assert!(res <= 1e-10, "T = {t} s: residual {res:e}");
        worst_residual = worst_residual.max(res);
        if let Some(r) = relaxed(&mut map, cold) {
            let diff = if r == [0.0; 2] { fp.x[0].abs().max(fp.x[1].abs()) } else { rel2(fp.x, r) };
            worst = worst.max(diff);
            compared += 1;
            assert!(diff <= 3e-12, "T = {t} s: {:?} vs relaxed {r:?}: {diff:e}\n{g:?}\n{d:?}", fp.x);
        }
    }
    eprintln!("{points} points converged ({resonances} undamped resonances), {:.2} evaluations a point; {compared} compared with relaxation, worst difference {worst:.2e}; worst residual {worst_residual:.2e}", evaluations as f64 / points as f64);
    assert!(points >= 150, "only {points} points solved");
    assert!(compared * 10 >= points * 8, "relaxation converged on only {compared} of {points} points");
}

/// The points where the 2-D iteration stalls on the flank of a damped
/// string resonance (tests/robust.rs): the solver converges on their drag
/// map to the tolerance, after the ray search where stages 1-3 give up,
/// and its point is a fixed point of the map. Here on the direct map of
/// the points with at most 100 gap modes (the plain N = 7 one; the
/// Galerkin ones hold 1200, which take minutes on the direct map: they are
/// solved through the Solver in tests/robust.rs).
#[test]
fn converges_where_the_iteration_stalls() {
    let mut solved = 0;
    for (g, d, t) in ray_cases() {
        let mut f = tlp_surge::sweep::Solver::new().fluid(&g, &[t]).unwrap()[0].clone();
        f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
        if f.gap_modes() > 100 {
            eprintln!("T = {t} s: {} gap modes, left to tests/robust.rs", f.gap_modes());
            continue;
        }
        solved += 1;
        let setup = DynamicSetup::new(&g, &d);
        let grid = TetherGrid::for_inset(g.gap(), f.gap_modes(), d.inset);
        let mut map = drag_map(&f, &setup, &grid);
        let prob = Problem { start: no_drag_start(&f, &setup, &grid), jacobian: None, scale: d.diameter, nudge: true, stages: Stages::default() };
        let fp = solve(&prob, &mut map).unwrap();
        let no_ray = solve(&Problem { stages: Stages { ray: false, ..Stages::default() }, ..prob }, &mut map).unwrap();
        let image = map(fp.x).unwrap();
        let res = (image[0] - fp.x[0]).abs().max((image[1] - fp.x[1]).abs()) / image[0].max(image[1]);
        eprintln!("T = {t} s: {:?} after {} evaluations (without the ray search {:?} after {}), residual {res:.2e}", fp.outcome, fp.evaluations, no_ray.outcome, no_ray.evaluations);
        assert!(converged(&fp.outcome), "T = {t} s: {:?}", fp.outcome);
        assert!(res <= 2.0 * TOLERANCE || matches!(fp.outcome, Outcome::Converged { residual } if residual <= 1e-10 && res <= 1e-10), "T = {t} s: {res:e}");
    }
    assert!(solved >= 1, "{solved} points solved");
}
