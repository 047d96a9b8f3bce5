//! The fixed point x = G(x) of a map of two non-negative unknowns: the
//! platform's Lorentz drag coefficients Rd = (Rd1, Rd2) (m) and the sea
//! state's equivalent drag velocities β (m/s). No physics here: the map is
//! a trait object ([`Map`]), its unknowns are plain numbers ≥ 0 of a typical
//! size [`Problem::scale`].
//!
//! Convergence: the relative residual `max_i |G_i(x) - x_i| / max_i |G_i(x)|`
//! ≤ [`TOLERANCE`], or ≤ [`STALL_TOLERANCE`] where the iteration stalls at
//! the map's own round-off floor (extreme inputs: every further step is
//! lost in the map's rounding).
//!
//! Stages ([`solve`]):
//! 1. quasi-Newton steps `x + (I − J)⁻¹ (G(x) − x)` on a Jacobian estimate J
//!    carried from the previous solve of the same problem ([`Problem::jacobian`];
//!    refined by every evaluation, [`Secant`]) while each at least halves the
//!    residual (at most [`SECANT_STEPS`]);
//! 2. the safeguarded iteration: Anderson acceleration (depth 2) while it
//!    lowers the residual, else the relaxed step x + ω (G(x) − x) with ω
//!    halved on every rise and doubled back after four calm steps;
//! 3. Newton steps on r(x) = G(x) − x (forward-difference 2x2 Jacobian,
//!    backtracking line search on |r|, iterates kept ≥ 0) when ω falls below
//!    1/1024 (relaxation stalled);
//! 4. after [`MAX_ITERATIONS`] evaluations without a fixed point, a ray
//!    search: the map is scanned along the direction of G at the best
//!    iterate, each sign change bracketed by bisection and polished by the
//!    same Newton steps ([`RAY_EVALUATIONS`] evaluations more).
//!
//! What each stage earns, in map evaluations per period
//! (`examples/fixed_point_stages.rs`, each stage switched off alone by
//! [`Stages`], in brackets the points left unconverged): a mass-slider drag
//! of 40 steps on the 200-period base-case curve (warm starts, carried
//! Jacobians, the curve's tables), cold solves of the 185 points of the
//! regression set of extreme inputs, and of the 7 points where the 2-D
//! iteration stalls on the flank of a damped string resonance.
//!
//! | stages            | slider drag | 185 extreme | 7 stalled   |
//! |-------------------|-------------|-------------|-------------|
//! | all               | 2.05 (0)    | 2.68 (0)    | 524.4 (0)   |
//! | no quasi-Newton 1 | 2.25 (0)    | 2.68 (0)    | 524.4 (0)   |
//! | no Anderson 2     | 2.05 (0)    | 3.96 (0)    | 527.6 (0)   |
//! | no Newton 3       | 2.05 (0)    | 2.68 (0)    | 524.4 (0)   |
//! | no ray search 4   | 2.05 (0)    | 2.68 (0)    | 431.4 (6)   |
//!
//! Stage 1 saves 9 % of the slider drag's evaluations, stage 2 32 % of the
//! cold ones, stage 4 is the only one that converges the stalled points.
//! Stage 3 fires on none of these sets; it stays for maps whose relaxation
//! diverges outright (tests/fixed_point.rs: an expansive map, 24 evaluations
//! with it, 918 through the ray search without),
//! and its Newton steps are the ray search's polish.
//!
//! Failure modes: the map fails at the start ([`Failure::Map`]) or gives a
//! non-finite image there ([`Failure::NonFinite`]); the map declines an
//! evaluation ([`MapError::Declined`]: its caller must switch to another
//! map, e.g. a prepared table out of its range), [`Failure::Declined`];
//! no fixed point within the budget: [`Outcome::NotConverged`] with the
//! best iterate. A map error (not a decline) after the start is treated as
//! a wall: the step is shortened.

mod steps;
use steps::{anderson, Secant};

/// Relative tolerance of the fixed point.
pub const TOLERANCE: f64 = 1e-12;
/// Relative residual accepted as converged when the iteration stalls at
/// the round-off floor of the map (it can sit just above [`TOLERANCE`]
/// for extreme inputs).
pub const STALL_TOLERANCE: f64 = 1e-10;
/// Evaluations of the map allowed to stages 1-3.
pub const MAX_ITERATIONS: usize = 500;
/// Evaluations of the map allowed to the ray search (stage 4) after that.
pub const RAY_EVALUATIONS: usize = 1500;
/// Quasi-Newton steps at most, on a carried Jacobian, before the
/// safeguarded iteration.
pub const SECANT_STEPS: usize = 6;

/// ∂G_i/∂x_j of the map (dimensionless), row i, column j.
pub type Jacobian = [[f64; 2]; 2];

/// Why one evaluation of the map gave no image.
#[derive(Clone, Debug, PartialEq)]
pub enum MapError<E> {
    /// The map has no value at this x (e.g. an undamped resonance at 0).
    Failed(E),
    /// The map is not valid here and its caller should use another one
    /// (the iteration stops at once, [`Failure::Declined`]).
    Declined,
}

/// One evaluation of the map: x → G(x). A trait object, so the iteration is
/// one function in the binary whatever the map.
pub type Map<'a, E> = dyn FnMut([f64; 2]) -> Result<[f64; 2], MapError<E>> + 'a;

/// Why [`solve`] gave no point at all.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure<E> {
    /// The map failed at the start (after the nudge off 0, [`Problem::nudge`]).
    Map(E),
    /// The map's image at the start is not finite.
    NonFinite,
    /// The map declined an evaluation ([`MapError::Declined`]).
    Declined,
}

/// Outcome of a solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// Converged with this relative residual.
    Converged {
        /// Relative residual at the reported x.
        residual: f64,
    },
    /// No fixed point found; the best iterate is reported.
    NotConverged {
        /// Relative residual at the reported x.
        residual: f64,
    },
}

/// Which stages run (all by default; switched off one by one only to
/// measure what each earns, `examples/fixed_point_stages.rs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stages {
    /// Stage 1, the quasi-Newton steps on a carried Jacobian.
    pub secant: bool,
    /// Anderson acceleration in stage 2 (off: plain relaxation).
    pub anderson: bool,
    /// Stage 3, Newton when relaxation stalls.
    pub newton: bool,
    /// Stage 4, the ray search.
    pub ray: bool,
}

impl Default for Stages {
    fn default() -> Self {
        Stages { secant: true, anderson: true, newton: true, ray: true }
    }
}

/// A fixed-point problem besides its map.
#[derive(Clone, Copy, Debug)]
pub struct Problem {
    /// Start (components finite and ≥ 0, else 0 is used).
    pub start: Option<[f64; 2]>,
    /// Jacobian estimate of an earlier solve of a nearby problem (stage 1).
    pub jacobian: Option<Jacobian>,
    /// Typical size of the unknowns: the ray search scans 1e-12 to 1e6 of it.
    pub scale: f64,
    /// Whether a failure of the map at x = 0 on the first evaluation is
    /// retried once at x = 1e-9 scale (an undamped resonance at 0 that any
    /// positive x damps).
    pub nudge: bool,
    /// Which stages run.
    pub stages: Stages,
}

/// The reported point of a [`solve`].
#[derive(Clone, Copy, Debug)]
pub struct FixedPoint {
    /// The reported x (the best iterate when not converged).
    pub x: [f64; 2],
    /// Which evaluation (1-based, counting every call of the map) was at x:
    /// the caller can look up what else that evaluation gave.
    pub evaluation: usize,
    /// Calls of the map.
    pub evaluations: usize,
    /// Outcome.
    pub outcome: Outcome,
    /// The secant estimate of the Jacobian at the end (stages 1-3), for
    /// the next solve of a nearby problem.
    pub jacobian: Option<Jacobian>,
}

/// One evaluated iterate: x, G(x) and which evaluation it was.
#[derive(Clone, Copy)]
struct Point {
    x: [f64; 2],
    g: [f64; 2],
    n: usize,
}

impl Point {
    /// Euclidean norm of the residual G(x) - x.
    fn norm(&self) -> f64 {
        (self.g[0] - self.x[0]).hypot(self.g[1] - self.x[1])
    }

    /// Relative residual max|G - x| / max|G|.
    fn relative(&self) -> f64 {
        let scale = self.g[0].abs().max(self.g[1].abs()).max(1e-300);
        (self.g[0] - self.x[0]).abs().max((self.g[1] - self.x[1]).abs()) / scale
    }

    fn report(&self, evaluations: usize, outcome: Outcome, jacobian: Option<Jacobian>) -> FixedPoint {
        FixedPoint { x: self.x, evaluation: self.n, evaluations, outcome, jacobian }
    }

    fn converged(&self, evaluations: usize, jacobian: Option<Jacobian>) -> FixedPoint {
        self.report(evaluations, Outcome::Converged { residual: self.relative() }, jacobian)
    }
}

/// x ≥ 0, componentwise.
fn clamp(x: [f64; 2]) -> [f64; 2] {
    [x[0].max(0.0), x[1].max(0.0)]
}

/// Evaluates the map at y (counting the call): `Ok(None)` when the map
/// failed there or gave a non-finite image, `Err(())` when it declined.
type Eval<'e> = dyn FnMut([f64; 2], &mut usize) -> Result<Option<Point>, ()> + 'e;

/// Newton steps on r(x) = G(x) - x from `best` (forward-difference 2x2
/// Jacobian, backtracking line search on |r|, iterates kept ≥ 0) until the
/// line search fails or the budget runs out; `Ok(true)` when converged to
/// [`TOLERANCE`] (`best` is then the converged point; otherwise it is the
/// last accepted iterate). `Err` when the map declined.
fn newton(best: &mut Point, eval_at: &mut Eval, evaluations: &mut usize, budget: usize) -> Result<bool, ()> {
    while *evaluations + 3 <= budget {
        let r = [best.g[0] - best.x[0], best.g[1] - best.x[1]];
        let scale = best.x[0].abs().max(best.x[1].abs()).max(best.g[0].abs()).max(best.g[1].abs()).max(1e-300);
        let mut jac = [[0.0; 2]; 2];
        for j in 0..2 {
            let h = 1e-7 * best.x[j].abs().max(1e-3 * scale);
            let mut y = best.x;
            y[j] += h;
            match eval_at(y, evaluations)? {
                Some(p) => {
                    for i in 0..2 {
                        jac[i][j] = ((p.g[i] - p.x[i]) - r[i]) / h;
                    }
                }
                None => return Ok(false),
            }
        }
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        if !det.is_finite() || det == 0.0 {
            return Ok(false);
        }
        let step = [(-r[0] * jac[1][1] + r[1] * jac[0][1]) / det, (-r[1] * jac[0][0] + r[0] * jac[1][0]) / det];
        let mut t = 1.0;
        let mut accepted = false;
        while t > 1e-6 && *evaluations < budget {
            let y = clamp([best.x[0] + t * step[0], best.x[1] + t * step[1]]);
            if let Some(p) = eval_at(y, evaluations)? {
                if p.relative() <= TOLERANCE {
                    *best = p;
                    return Ok(true);
                }
                if p.norm() < (1.0 - 1e-4 * t) * best.norm() {
                    *best = p;
                    accepted = true;
                    break;
                }
            }
            t *= 0.5;
        }
        if !accepted {
            return Ok(false);
        }
    }
    Ok(false)
}

/// The fixed point of `map` for `problem`: stages 1-3 ([`iterate`]) and, if
/// they find none in [`MAX_ITERATIONS`] evaluations, the ray search
/// ([`ray_search`]). See the module header.
pub fn solve<E>(problem: &Problem, map: &mut Map<E>) -> Result<FixedPoint, Failure<E>> {
    let first = iterate(problem, MAX_ITERATIONS, map)?;
    if matches!(first.outcome, Outcome::Converged { .. }) || !problem.stages.ray {
        return Ok(first);
    }
    ray_search(problem, first, map)
}

/// Evaluates the map once at the start (the nudge off 0 included).
fn first_point<E>(problem: &Problem, map: &mut Map<E>, evaluations: &mut usize) -> Result<Point, Failure<E>> {
    let mut x0 = problem.start.filter(|r| r.iter().all(|v| v.is_finite() && *v >= 0.0)).unwrap_or([0.0, 0.0]);
    loop {
        *evaluations += 1;
        match map(x0) {
            Ok(g) if g.iter().all(|v| v.is_finite()) => return Ok(Point { x: x0, g, n: *evaluations }),
            Ok(_) => return Err(Failure::NonFinite),
            Err(MapError::Declined) => return Err(Failure::Declined),
            Err(MapError::Failed(e)) => {
                if *evaluations == 1 && x0 == [0.0, 0.0] && problem.nudge {
                    x0 = [1e-9 * problem.scale; 2];
                    continue;
                }
                return Err(Failure::Map(e));
            }
        }
    }
}

/// Stages 1-3 within `budget` evaluations.
///
/// Stage 2 is safeguarded: Anderson (depth 2 on the relaxed images, exact
/// after three steps for a linear 2-D map) is used while it lowers the
/// residual |G(x) - x|; a candidate that does not is dropped and the relaxed
/// step x + ω (G(x) - x) is taken instead. The relaxed iteration always
/// moves on (the residual may grow on the way to the fixed point: where G
/// pushes x up faster than x, |G(x) - x| grows before it falls, so no
/// monotone descent works there); ω is halved whenever the step grows and
/// doubled back after four calm steps. Should ω fall below 1/1024, Newton
/// steps (stage 3) take over from the best iterate. Not converged only when
/// the budget runs out; the best iterate is then reported.
///
/// With a carried Jacobian the first moves are quasi-Newton steps (stage
/// 1): on a warm start during a slider drag the first lands within
/// round-off where the relaxed step gains only the map's contraction (about
/// 1e-3 on the base case). Every evaluation refines the estimate returned.
fn iterate<E>(problem: &Problem, budget: usize, map: &mut Map<E>) -> Result<FixedPoint, Failure<E>> {
    let mut evaluations = 0usize;
    let mut best = first_point(problem, map, &mut evaluations)?;
    let secant = std::cell::Cell::new(Secant::new(problem.jacobian));
    let last = std::cell::Cell::new(best);
    if best.relative() <= TOLERANCE {
        return Ok(best.converged(evaluations, secant.get().estimate()));
    }
    let mut eval_at = |y: [f64; 2], evaluations: &mut usize| -> Result<Option<Point>, ()> {
        *evaluations += 1;
        match map(y) {
            Ok(g) if g.iter().all(|v| v.is_finite()) => {
                let p = Point { x: y, g, n: *evaluations };
                let mut s = secant.get();
                s.learn(&last.get(), &p);
                secant.set(s);
                last.set(p);
                Ok(Some(p))
            }
            Ok(_) | Err(MapError::Failed(_)) => Ok(None),
            Err(MapError::Declined) => Err(()),
        }
    };
    if problem.jacobian.is_some() && problem.stages.secant {
        for _ in 0..SECANT_STEPS {
            let Some(y) = secant.get().step(&best) else { break };
            match eval_at(y, &mut evaluations) {
                Err(()) => return Err(Failure::Declined),
                Ok(Some(p)) if p.relative() <= TOLERANCE => return Ok(p.converged(evaluations, secant.get().estimate())),
                Ok(Some(p)) => {
                    let fast = p.norm() < 0.5 * best.norm();
                    if p.norm() < best.norm() {
                        best = p;
                    }
                    if !fast {
                        break;
                    }
                }
                Ok(None) => break,
            }
        }
    }
    let found = relax(problem, &mut best, &mut eval_at, &mut evaluations, budget).map_err(|()| Failure::Declined)?;
    let jacobian = secant.get().estimate();
    if found {
        return Ok(best.converged(evaluations, jacobian));
    }
    let residual = best.relative();
    let outcome = if residual <= STALL_TOLERANCE { Outcome::Converged { residual } } else { Outcome::NotConverged { residual } };
    Ok(best.report(evaluations, outcome, jacobian))
}

/// Stages 2-3 from `best` (updated to the best iterate); `Ok(true)` when
/// converged to [`TOLERANCE`] at `best`.
fn relax(problem: &Problem, best: &mut Point, eval_at: &mut Eval, evaluations: &mut usize, budget: usize) -> Result<bool, ()> {
    let mut omega = 1.0f64;
    let mut hist_x: Vec<[f64; 2]> = Vec::with_capacity(4);
    let mut hist_g: Vec<[f64; 2]> = Vec::with_capacity(4);
    let mut anderson_pause = if problem.stages.anderson { 0 } else { usize::MAX };
    let mut calm = 0usize;
    // `cur` is the current iterate of the relaxed iteration, `best` the one
    // with the smallest residual so far (what is reported if nothing converges).
    let mut cur = *best;
    while *evaluations < budget {
        if omega < 1.0 / 1024.0 && problem.stages.newton {
            if newton(best, eval_at, evaluations, budget)? {
                return Ok(true);
            }
            omega = 0.125;
            cur = *best;
            hist_x.clear();
            hist_g.clear();
            continue;
        }
        // The relaxed image of the current iterate, and the history of (x, relaxed image).
        let relaxed = clamp([cur.x[0] + omega * (cur.g[0] - cur.x[0]), cur.x[1] + omega * (cur.g[1] - cur.x[1])]);
        hist_x.push(cur.x);
        hist_g.push(relaxed);
        if hist_x.len() > 3 {
            hist_x.remove(0);
            hist_g.remove(0);
        }
        let accelerated = if anderson_pause == 0 { anderson(&hist_x, &hist_g) } else { None };
        if problem.stages.anderson {
            anderson_pause = anderson_pause.saturating_sub(1);
        }
        let y = accelerated.unwrap_or(relaxed);
        let Some(p) = eval_at(y, evaluations)? else {
            // The map failed at y (a resonance at 0 on the way): smaller steps.
            omega *= 0.5;
            if problem.stages.anderson {
                anderson_pause = 3;
            }
            hist_x.clear();
            hist_g.clear();
            continue;
        };
        if p.relative() <= TOLERANCE {
            *best = p;
            return Ok(true);
        }
        let grew = p.norm() >= cur.norm();
        if accelerated.is_some() && grew {
            // Anderson did not lower the residual: drop it for a few steps.
            anderson_pause = 3;
            hist_x.clear();
            hist_g.clear();
            continue;
        }
        if accelerated.is_none() {
            // The relaxed iteration always moves on; its relaxation is halved
            // whenever the step grows and doubled again after calm steps.
            if grew {
                omega *= 0.5;
                calm = 0;
                hist_x.clear();
                hist_g.clear();
            } else {
                calm += 1;
                if calm >= 4 && omega < 1.0 {
                    omega = (2.0 * omega).min(1.0);
                    calm = 0;
                    hist_x.clear();
                    hist_g.clear();
                }
            }
        }
        if p.norm() < best.norm() {
            *best = p;
        }
        cur = p;
    }
    Ok(false)
}

/// Stage 4: a search along a ray after stages 1-3 gave up (`first`).
///
/// Where the fixed point sits on the flank of a sharp peak of the map (a
/// damped tether-string resonance), the 2-D iteration can stall far from
/// it; the two unknowns are then nearly equal or in a fixed ratio, so the
/// fixed point lies close to the ray x = r e, e the direction of G at the
/// best iterate. The search scans ψ(r) = e·G(r e) − r on a logarithmic grid
/// (20 points per decade, r from 1e-12 to 1e6 times [`Problem::scale`]),
/// brackets each sign change by bisection, and polishes the point with the
/// Newton steps of stage 3; the first bracket, nearest the stalled iterate,
/// whose polish converges is taken. Not converged when none polishes to a
/// fixed point within [`RAY_EVALUATIONS`]: then `first` is reported.
fn ray_search<E>(problem: &Problem, first: FixedPoint, map: &mut Map<E>) -> Result<FixedPoint, Failure<E>> {
    let budget = MAX_ITERATIONS + RAY_EVALUATIONS;
    let mut used = first.evaluations;
    // Set when the map declines somewhere on the ray: the caller then
    // switches maps, which may find the point.
    let mut declined = false;
    let mut eval = |y: [f64; 2], used: &mut usize| -> Result<Option<Point>, ()> {
        *used += 1;
        match map(y) {
            Ok(g) if g.iter().all(|v| v.is_finite()) => Ok(Some(Point { x: y, g, n: *used })),
            Err(MapError::Declined) => {
                declined = true;
                Ok(None)
            }
            _ => Ok(None),
        }
    };
    let Ok(Some(at_best)) = eval(first.x, &mut used) else { return Ok(first) };
    let gn = at_best.g[0].hypot(at_best.g[1]);
    let e = if gn > 0.0 { [at_best.g[0] / gn, at_best.g[1] / gn] } else { [std::f64::consts::FRAC_1_SQRT_2; 2] };
    let psi = |p: &Point| p.g[0] * e[0] + p.g[1] * e[1] - (p.x[0] * e[0] + p.x[1] * e[1]);
    let mut prev: Option<(f64, f64)> = None;
    let mut brackets = Vec::new();
    for k in 0..=360 {
        let r = problem.scale * 1e-12 * 10f64.powf(k as f64 / 20.0);
        let Ok(Some(p)) = eval([r * e[0], r * e[1]], &mut used) else {
            prev = None;
            continue;
        };
        let v = psi(&p);
        if let Some((r0, v0)) = prev {
            if (v0 > 0.0) != (v > 0.0) {
                brackets.push((r0, v0, r, v));
            }
        }
        prev = Some((r, v));
    }
    // Nearest to the stalled iterate first.
    let r_best = (first.x[0] * e[0] + first.x[1] * e[1]).max(1e-300).ln();
    brackets.sort_by(|a, b| (a.0.ln() - r_best).abs().total_cmp(&(b.0.ln() - r_best).abs()));
    for (mut lo, mut vlo, mut hi, _) in brackets {
        let mut mid_point = None;
        for _ in 0..60 {
            if used >= budget {
                return Ok(first);
            }
            let mid = 0.5 * (lo + hi);
            let Ok(Some(p)) = eval([mid * e[0], mid * e[1]], &mut used) else { break };
            let v = psi(&p);
            if (v > 0.0) == (vlo > 0.0) {
                lo = mid;
                vlo = v;
            } else {
                hi = mid;
            }
            mid_point = Some(p);
            if hi - lo <= 1e-13 * hi {
                break;
            }
        }
        let Some(mut p) = mid_point else { continue };
        if p.relative() <= TOLERANCE || matches!(newton(&mut p, &mut eval, &mut used, budget), Ok(true)) {
            return Ok(p.converged(used, None));
        }
        if used + 3 > budget {
            return Ok(first);
        }
        if p.relative() <= STALL_TOLERANCE {
            return Ok(p.converged(used, None));
        }
    }
    if declined {
        return Err(Failure::Declined);
    }
    Ok(first)
}
