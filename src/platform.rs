//! Platform surge response at one period: the coupled surge equation
//! `(K* - σ² M) S = F_w + F_d1 + F_d2` (eqs 36, 51) with the Lorentz drag
//! coefficients Rd1, Rd2 found by a fixed-point iteration.
//!
//! Conventions: `ζ = Re[S e^{-iσt}]` (m); `F_w = A F_exc + S F_rad`; tether j
//! sits at x_j = ∓(b - ε) and sees the flow `U_j = A U_j^sc + S U_j^rad`.
//! Phase of S is reported relative to the incident elevation at x = 0,
//! `η_inc(0) = -iA`, in degrees.
//!
//! For fixed Rd every term is linear in S, so S is one division; the fluid
//! solution is reused unchanged for every iteration and every dynamic input.
//!
//! The drag fixed point Rd = G(Rd) (Rd = (Rd1, Rd2) ≥ 0, G the Lorentz map
//! of the coupled solution at fixed Rd) is found by [`crate::fixed_point`]
//! from the warm start when given (with the Jacobian estimate of the
//! previous solve at the same period, [`DragJacobian`]), else from the
//! Lorentz Rd of the *no-drag* tether flow (docs/model.md §6.2: the tethers
//! under the flow and top motion of the response without tether loads,
//! strings solved at Rd = 0), so the first step is not thrown off by a
//! near-resonant undamped string.
//!
//! One response path per period ([`respond_with`]): the map is evaluated on
//! tether tables with L exact gap modes and the rest expanded
//! ([`crate::tether::prepared`], exact to 1e-16 of the map), L the curve's
//! [`LOW_MODES`] when its tables are given, else as many as the strings
//! need, up to all of them. [`respond_reference`], the direct sum over all
//! modes at every evaluation, is the slow reference of the tests.
//!
//! Failure modes: no fixed point found ([`MAX_ITERATIONS`] +
//! [`RAY_EVALUATIONS`] evaluations of the map; reported as
//! [`DragOutcome::NotConverged`] with the relative residual of the best
//! iterate); an undamped tether string resonance is reported as
//! [`DragOutcome::TetherResonance`].

use crate::fixed_point::{self, Failure, MapError, Outcome, Problem};
pub use crate::fixed_point::Stages;
use crate::fluid::FluidSolution;
mod coupled;
pub use coupled::{coupled_at, surge_without_drag, tether_profile, Coupled, DynamicSetup, TetherFlow};
use crate::tether::prepared::{relative_velocity_of, FastString, TetherState, LOW_MODES, TAIL_RATIO};
pub use crate::tether::tables::PreparedTethers;
use crate::tether::{LorentzSums, StringResponse, TetherError, TetherGrid};
use num_complex::Complex64 as C64;

pub use crate::fixed_point::{MAX_ITERATIONS, RAY_EVALUATIONS, STALL_TOLERANCE as RD_STALL_TOLERANCE, TOLERANCE as RD_TOLERANCE};

/// ∂G_i/∂Rd_j of the drag map G (dimensionless), row i, column j.
pub type DragJacobian = crate::fixed_point::Jacobian;

/// Outcome of the drag iteration at one period, read by the sweep, the CLI
/// and the page. `residual` is the relative residual of the reported Rd,
/// `max_j |G_j(Rd) - Rd_j| / max_j |G_j(Rd)|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DragOutcome {
    /// Converged: residual ≤ [`RD_TOLERANCE`], or ≤ [`RD_STALL_TOLERANCE`]
    /// where the iteration stalled at the map's round-off floor.
    Converged {
        /// Relative residual at the reported Rd.
        residual: f64,
    },
    /// No fixed point found ([`crate::fixed_point`]); the
    /// iterate with the smallest residual is reported.
    NotConverged {
        /// Relative residual at the reported Rd.
        residual: f64,
    },
    /// The undamped tether string is resonant: no drag solution.
    TetherResonance,
}

impl DragOutcome {
    /// Short name used in JSON ("converged", "not_converged", "tether_resonance").
    pub fn as_str(&self) -> &'static str {
        match self {
            DragOutcome::Converged { .. } => "converged",
            DragOutcome::NotConverged { .. } => "not_converged",
            DragOutcome::TetherResonance => "tether_resonance",
        }
    }

    /// The relative residual of the reported Rd (`None` at a resonance).
    pub fn residual(&self) -> Option<f64> {
        match self {
            DragOutcome::Converged { residual } | DragOutcome::NotConverged { residual } => Some(*residual),
            DragOutcome::TetherResonance => None,
        }
    }

    /// Whether the fixed point converged.
    pub fn is_converged(&self) -> bool {
        matches!(self, DragOutcome::Converged { .. })
    }
}

/// The response at one period.
#[derive(Clone, Debug)]
pub struct PointResponse {
    /// Period T (s).
    pub period: f64,
    /// σ (rad/s).
    pub omega: f64,
    /// k (1/m).
    pub k: f64,
    /// Surge amplitude S with tether drag (m, complex).
    pub surge: C64,
    /// Surge amplitude without tether loads (m, complex).
    pub surge_no_drag: C64,
    /// Reflected amplitude a_1 with drag (m, complex).
    pub reflected: C64,
    /// Transmitted amplitude c_1 with drag (m, complex).
    pub transmitted: C64,
    /// Reflected amplitude without tether loads.
    pub reflected_no_drag: C64,
    /// Transmitted amplitude without tether loads.
    pub transmitted_no_drag: C64,
    /// Rd of tether 1 (x = -b + ε) and tether 2 (x = b - ε) (m).
    pub rd: [f64; 2],
    /// Fixed-point iterations used.
    pub iterations: usize,
    /// Outcome of the iteration.
    pub status: DragOutcome,
    /// Secant estimate of the drag map's Jacobian at the reported Rd (None
    /// when the iteration learnt none): the next solve at this period uses
    /// it for its first step ([`Reuse::jacobian`]).
    pub jacobian: Option<DragJacobian>,
    /// Tether loads F_d1, F_d2 (N/m).
    pub tether_loads: [C64; 2],
    /// Wave force on the walls F_w (N/m).
    pub wave_force: C64,
}

impl PointResponse {
    /// Whether the drag iteration converged.
    pub fn converged(&self) -> bool {
        self.status.is_converged()
    }
}

/// What one evaluation of the drag map reports besides Rd'.
#[derive(Clone, Copy)]
struct Eval {
    surge: C64,
    loads: [C64; 2],
}

/// One step of the fixed-point map Rd → Rd' (direct path, all modes).
fn lorentz_map(fluid: &FluidSolution, setup: &DynamicSetup, flow: &TetherFlow, grid: &TetherGrid, rd: [f64; 2]) -> Result<([f64; 2], Eval), TetherError> {
    let c = coupled_at(fluid, setup, flow, rd)?;
    let cd = setup.dynamics.cd;
    let next = [
        c.strings[0].lorentz_rd(cd, grid, &c.flow[0], &c.deflections[0]),
        c.strings[1].lorentz_rd(cd, grid, &c.flow[1], &c.deflections[1]),
    ];
    Ok((next, Eval { surge: c.surge, loads: c.loads }))
}

/// One step of the drag map on prepared tables; `Ok(None)` when the mode
/// expansion is not valid at this Rd (caller falls back to the direct path).
fn prepared_map(fluid: &FluidSolution, setup: &DynamicSetup, tables: &PreparedTethers, grid: &TetherGrid, rd: [f64; 2]) -> Result<Option<([f64; 2], Eval)>, TetherError> {
    let omega = fluid.omega;
    let rho = setup.dynamics.water_density;
    let a = C64::new(setup.dynamics.amplitude, 0.0);
    let zero = C64::new(0.0, 0.0);
    let one = C64::new(1.0, 0.0);
    let mut strings = Vec::with_capacity(2);
    let mut ends = Vec::with_capacity(2);
    let mut load_sc = [zero; 2];
    let mut load_rad = [zero; 2];
    for j in 0..2 {
        let [sc, rad] = &tables.flows[j];
        let Some(fs) = FastString::new(&setup.tether, omega, rd[j], sc)? else {
            return Ok(None);
        };
        let (es, er) = (fs.ends(sc), fs.ends(rad));
        load_sc[j] = fs.load(sc, &es, zero);
        load_rad[j] = fs.load(rad, &er, one);
        strings.push(fs);
        ends.push((es, er));
    }
    let lhs = setup.surge_operator(fluid) - load_rad[0] - load_rad[1];
    let surge = (fluid.excitation * rho * a + (load_sc[0] + load_sc[1]) * a) / lhs;
    // Both tethers' V in one pass over the mode rows, each summed into its
    // Lorentz integrals.
    let state = |j: usize| TetherState { string: &strings[j], sc: &tables.flows[j][0], ends_sc: &ends[j].0, rad: &tables.flows[j][1], ends_rad: &ends[j].1 };
    let mut sums = [LorentzSums::default(), LorentzSums::default()];
    relative_velocity_of([state(0), state(1)], grid, a, surge, surge, |j, q, v| sums[j].add(grid.weights[q], v));
    let next = [0, 1].map(|j| sums[j].rd(setup.dynamics.cd, omega));
    let loads = [load_sc[0] * a + load_rad[0] * surge, load_sc[1] * a + load_rad[1] * surge];
    Ok(Some((next, Eval { surge, loads })))
}

/// The result of the drag iteration: the reported Rd, the map's evaluation
/// there, map evaluations used, the outcome and the Jacobian estimate.
struct Iteration {
    rd: [f64; 2],
    eval: Eval,
    evaluations: usize,
    outcome: DragOutcome,
    jacobian: Option<DragJacobian>,
}

/// One evaluation of a drag map: Rd → (G(Rd), what the evaluation
/// reports), `Ok(None)` when its tables do not hold at this Rd.
type DragMap<'a> = dyn FnMut([f64; 2]) -> Result<Option<([f64; 2], Eval)>, TetherError> + 'a;

/// `Ok(None)` when the map declined (prepared tables out of their range).
type Iterated = Result<Option<Iteration>, TetherError>;

/// The Rd fixed point of `map` ([`crate::fixed_point::solve`]) from `start`
/// (Rd = 0 when `None`; always 0 when Cd = 0, where the map is 0) with the
/// Jacobian estimate of the previous solve at this period. `map` gives
/// G(Rd) with what the evaluation reports, `Ok(None)` when its tables do
/// not hold at this Rd.
fn drag_iteration(setup: &DynamicSetup, start: Option<[f64; 2]>, jacobian: Option<DragJacobian>, stages: Stages, map: &mut DragMap) -> Iterated {
    let cd = setup.dynamics.cd;
    let problem = Problem {
        start: if cd == 0.0 { Some([0.0; 2]) } else { start },
        jacobian: if cd == 0.0 { None } else { jacobian },
        scale: setup.dynamics.diameter,
        nudge: cd > 0.0,
        stages,
    };
    // What each evaluation reported, by evaluation number.
    let mut evals: Vec<Option<Eval>> = Vec::with_capacity(16);
    let mut wrapped = |rd: [f64; 2]| -> Result<[f64; 2], MapError<TetherError>> {
        match map(rd) {
            Ok(Some((g, e))) => {
                evals.push(Some(e));
                Ok(g)
            }
            Ok(None) => {
                evals.push(None);
                Err(MapError::Declined)
            }
            Err(e) => {
                evals.push(None);
                Err(MapError::Failed(e))
            }
        }
    };
    match fixed_point::solve(&problem, &mut wrapped) {
        Ok(fp) => {
            let eval = evals[fp.evaluation - 1].expect("the reported point was evaluated");
            let outcome = match fp.outcome {
                Outcome::Converged { residual } => DragOutcome::Converged { residual },
                Outcome::NotConverged { residual } => DragOutcome::NotConverged { residual },
            };
            Ok(Some(Iteration { rd: fp.x, eval, evaluations: fp.evaluations, outcome, jacobian: fp.jacobian }))
        }
        Err(Failure::Declined) => Ok(None),
        Err(Failure::Map(e)) => Err(e),
        Err(Failure::NonFinite) => Err(TetherError::StringResonance { omega: 0.0 }),
    }
}

/// A response with only the no-drag part filled (drag part NaN, resonance).
fn no_drag_response(fluid: &FluidSolution, setup: &DynamicSetup) -> PointResponse {
    let a = setup.dynamics.amplitude;
    let s_nd = surge_without_drag(fluid, setup);
    let nan = C64::new(f64::NAN, f64::NAN);
    PointResponse {
        period: fluid.period,
        omega: fluid.omega,
        k: fluid.k,
        surge: nan,
        surge_no_drag: s_nd,
        reflected: nan,
        transmitted: nan,
        reflected_no_drag: fluid.scatter_reflected * a + fluid.radiation_reflected * s_nd,
        transmitted_no_drag: fluid.scatter_transmitted * a + fluid.radiation_transmitted * s_nd,
        rd: [f64::NAN; 2],
        iterations: 0,
        status: DragOutcome::TetherResonance,
        jacobian: None,
        tether_loads: [nan; 2],
        wave_force: nan,
    }
}

fn finish(fluid: &FluidSolution, setup: &DynamicSetup, mut out: PointResponse, it: Iteration) -> PointResponse {
    let a = setup.dynamics.amplitude;
    let s = it.eval.surge;
    out.surge = s;
    out.reflected = fluid.scatter_reflected * a + fluid.radiation_reflected * s;
    out.transmitted = fluid.scatter_transmitted * a + fluid.radiation_transmitted * s;
    out.rd = it.rd;
    out.iterations = it.evaluations;
    out.status = it.outcome;
    out.jacobian = it.jacobian;
    out.tether_loads = it.eval.loads;
    out.wave_force = (fluid.excitation * a + fluid.radiation * s) * setup.dynamics.water_density;
    out
}

/// The cold start of the Rd iteration (docs/model.md §6.2): the Lorentz Rd of the
/// no-drag tether flow, i.e. the tethers under the flow `A U^sc + S0 U^rad`
/// and top motion S0 of the response without tether loads, the strings
/// solved at Rd = 0 (direct sum: the reference's start). `None` at an
/// undamped string resonance.
pub fn no_drag_start(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid) -> Option<[f64; 2]> {
    let flow = TetherFlow::new(fluid, setup);
    let s0 = surge_without_drag(fluid, setup);
    let mut rd = [0.0; 2];
    for (j, r) in rd.iter_mut().enumerate() {
        let string = StringResponse::new(&setup.tether, fluid.omega, 0.0, flow.scatter[j].len()).ok()?;
        let total = flow.total(j, setup.dynamics.amplitude, s0);
        let defl = string.solve(&total, s0);
        *r = string.lorentz_rd(setup.dynamics.cd, grid, &total, &defl);
    }
    rd.iter().all(|v| v.is_finite()).then_some(rd)
}

/// The no-drag start on prepared tables (see [`no_drag_start`]); `None` at
/// a resonance or where the tables' expansion does not hold at Rd = 0.
fn no_drag_start_prepared(fluid: &FluidSolution, setup: &DynamicSetup, tables: &PreparedTethers, grid: &TetherGrid) -> Option<[f64; 2]> {
    let s0 = surge_without_drag(fluid, setup);
    let a = C64::new(setup.dynamics.amplitude, 0.0);
    let mut rd = [0.0; 2];
    for (j, r) in rd.iter_mut().enumerate() {
        let [sc, rad] = &tables.flows[j];
        let fs = FastString::new(&setup.tether, fluid.omega, 0.0, sc).ok()??;
        let (es, er) = (fs.ends(sc), fs.ends(rad));
        *r = fs.lorentz_rd(setup.dynamics.cd, grid, sc, &es, a, rad, &er, s0, s0);
    }
    rd.iter().all(|v| v.is_finite()).then_some(rd)
}

/// The grid refined for the end layers of both strings at `rd`
/// ([`TetherGrid::resolves`]), or `None` when `grid` already resolves them.
pub fn layer_grid(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, rd: [f64; 2]) -> Option<TetherGrid> {
    let mut out: Option<TetherGrid> = None;
    for r in rd {
        let Ok(string) = StringResponse::new(&setup.tether, fluid.omega, r, 0) else { continue };
        let cur = out.as_ref().unwrap_or(grid);
        if !cur.resolves(string.a) {
            out = Some(cur.refined(string.a));
        }
    }
    out
}

/// A solve of one period on a given grid from a start (the re-solve of
/// [`with_resolved_layers`]).
type Resolver = fn(&FluidSolution, &DynamicSetup, &TetherGrid, Option<[f64; 2]>, Stages) -> PointResponse;

/// Re-solves a converged point on a grid refined (from `grid`) for the end
/// layers of its converged Rd, until the refined grid for the new Rd is the
/// one it was solved on (a depends on Rd), so the reported Rd is a fixed
/// point on `layer_grid(grid, rd)`. `fluid` holds the whole gap flow.
/// `solve` re-solves on the refined grid: [`respond_tabulated`] for the
/// response path, the direct sum for [`respond_reference`].
fn with_resolved_layers(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, (solve, stages): (Resolver, Stages), mut p: PointResponse) -> PointResponse {
    let mut used: Option<TetherGrid> = None;
    for _ in 0..6 {
        if !p.converged() {
            return p;
        }
        let next = layer_grid(fluid, setup, grid, p.rd);
        let same = match (&next, &used) {
            (None, None) => true,
            (Some(a), Some(b)) => a.panels == b.panels,
            _ => false,
        };
        if same {
            return p;
        }
        p = solve(fluid, setup, next.as_ref().unwrap_or(grid), Some(p.rd), stages);
        used = next;
    }
    p
}

/// What a solve at one period may reuse from earlier work (all optional).
#[derive(Clone, Copy, Debug, Default)]
pub struct Reuse<'a> {
    /// Tether tables of this period ([`PreparedTethers::new`], built on the
    /// same grid), e.g. the curve's cache.
    pub tables: Option<&'a PreparedTethers>,
    /// Gap modes of the whole solution when `fluid` is lean
    /// ([`crate::fluid::FluidProblem::solve_lean`]; `None`: all of
    /// `fluid`'s). The tables path reads only the tables and the solution's
    /// scalars; the other paths run on a copy extended to these modes, so
    /// the result is the one of the whole solution.
    pub modes: Option<usize>,
    /// Warm start of the Rd iteration (`None`: the no-drag start).
    pub start: Option<[f64; 2]>,
    /// The drag map's Jacobian estimate of the previous solve at this
    /// period ([`PointResponse::jacobian`]); the fixed point (and its
    /// tolerance) is the same with or without it, only the evaluations differ.
    pub jacobian: Option<DragJacobian>,
    /// The fixed point's stages (all by default; switched off only to
    /// measure what each earns, examples/fixed_point_stages.rs).
    pub stages: Stages,
}

/// The response at one period: the drag fixed point on tether tables
/// ([`PreparedTethers`]) with L exact gap modes and the rest in the
/// expansion of [`crate::tether::prepared`] (exact to 1e-16 of the map),
/// L = [`LOW_MODES`] on `reuse.tables` when given, else as many as the
/// strings' a needs ([`respond_tabulated`]), up to all of them. Where `grid`
/// does not resolve the end layers of the strings at the converged Rd, the
/// point is re-solved on a refined grid ([`layer_grid`]). The direct sum
/// over all modes is [`respond_reference`] (tests compare the two).
pub fn respond_with(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, reuse: Reuse) -> PointResponse {
    let modes = reuse.modes.unwrap_or(fluid.gap_modes());
    let whole = || -> std::borrow::Cow<'_, FluidSolution> {
        if fluid.gap_modes() == modes || fluid.gap_source.is_none() {
            std::borrow::Cow::Borrowed(fluid)
        } else {
            let mut f = fluid.clone();
            f.ensure_gap_modes(modes);
            std::borrow::Cow::Owned(f)
        }
    };
    let Some(tables) = reuse.tables else {
        let f = whole();
        return with_resolved_layers(&f, setup, grid, (respond_tabulated, reuse.stages), respond_tabulated(&f, setup, grid, reuse.start, reuse.stages));
    };
    let out = no_drag_response(fluid, setup);
    let start = reuse.start.or_else(|| no_drag_start_prepared(fluid, setup, tables, grid));
    match drag_iteration(setup, start, reuse.jacobian, reuse.stages, &mut |rd| prepared_map(fluid, setup, tables, grid, rd)) {
        Ok(Some(it)) => {
            let p = finish(fluid, setup, out, it);
            if !p.converged() || layer_grid(fluid, setup, grid, p.rd).is_none() {
                return p;
            }
            let f = whole();
            with_resolved_layers(&f, setup, grid, (respond_tabulated, reuse.stages), p)
        }
        Ok(None) => {
            let f = whole();
            with_resolved_layers(&f, setup, grid, (respond_tabulated, reuse.stages), respond_tabulated(&f, setup, grid, start, reuse.stages))
        }
        Err(_) => out,
    }
}

/// [`respond_with`] from `start` with nothing else reused.
pub fn respond(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, start: Option<[f64; 2]>) -> PointResponse {
    respond_with(fluid, setup, grid, Reuse { start, ..Reuse::default() })
}

/// Exact modes the mode expansion needs for a string of wavenumber `a`
/// (1/m) on a gap of length `length` (m): λ_L ≥ |a| / √[`TAIL_RATIO`],
/// with a factor 2 of margin for the Rd still to come.
fn low_modes_for(a: C64, length: f64) -> usize {
    let need = 2.0 * a.norm() * length / (std::f64::consts::PI * TAIL_RATIO.sqrt());
    if need.is_finite() { (need.ceil() as usize).max(LOW_MODES) } else { usize::MAX }
}

/// Solves one period on tables tabulated for it (`fluid` holds all its gap
/// modes) with as many exact modes L as the strings' a needs
/// ([`low_modes_for`], from the start's Rd, four times more whenever the
/// iteration's Rd carries a beyond them; at most all the modes, where the
/// tables have no tail and the expansion always holds), so a drag
/// evaluation costs nodes × (L + tail) instead of nodes × modes.
fn respond_tabulated(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, start: Option<[f64; 2]>, stages: Stages) -> PointResponse {
    let modes = fluid.gap_modes().min(grid.modes);
    let mut low = LOW_MODES;
    for r in start.unwrap_or([0.0; 2]) {
        if let Ok(string) = StringResponse::new(&setup.tether, fluid.omega, r, 0) {
            low = low.max(low_modes_for(string.a, grid.length));
        }
    }
    let out = no_drag_response(fluid, setup);
    loop {
        let tables = PreparedTethers::with_low_modes(fluid, setup.dynamics.inset, grid, low.min(modes));
        let start = start.or_else(|| no_drag_start_prepared(fluid, setup, &tables, grid));
        let declined = match drag_iteration(setup, start, None, stages, &mut |rd| prepared_map(fluid, setup, &tables, grid, rd)) {
            Ok(Some(it)) => return finish(fluid, setup, out, it),
            Ok(None) => true,
            Err(_) => false,
        };
        if !declined || low >= modes {
            return out;
        }
        low = low.saturating_mul(4);
    }
}

/// The direct sum over all gap modes at every evaluation of the drag map
/// ([`coupled_at`]): the slow reference the tests hold [`respond_with`] to.
#[doc(hidden)]
pub fn respond_reference(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, start: Option<[f64; 2]>) -> PointResponse {
    fn direct(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, start: Option<[f64; 2]>, stages: Stages) -> PointResponse {
        let flow = TetherFlow::new(fluid, setup);
        let out = no_drag_response(fluid, setup);
        let start = start.or_else(|| no_drag_start(fluid, setup, grid));
        match drag_iteration(setup, start, None, stages, &mut |rd| lorentz_map(fluid, setup, &flow, grid, rd).map(Some)) {
            Ok(Some(it)) => finish(fluid, setup, out, it),
            _ => out,
        }
    }
    let stages = Stages::default();
    with_resolved_layers(fluid, setup, grid, (direct, stages), direct(fluid, setup, grid, start, stages))
}

/// The fixed point ([`crate::fixed_point`], the drag's tolerances, budget
/// and stages) of another map of two non-negative unknowns, such as the sea
/// state's equivalent drag velocities β_j = σ Rd_j (`crate::sea`), with the
/// drag's start rules (0 when Cd = 0; a failure at 0 nudged once). Returns
/// the reported point, the map evaluations used and the outcome.
pub fn iterate_drag_map(setup: &DynamicSetup, start: Option<[f64; 2]>, mut map: impl FnMut([f64; 2]) -> Result<[f64; 2], TetherError>) -> Result<([f64; 2], usize, DragOutcome), TetherError> {
    let zero = C64::new(0.0, 0.0);
    let it = drag_iteration(setup, start, None, Stages::default(), &mut |x| map(x).map(|g| Some((g, Eval { surge: zero, loads: [zero; 2] }))))?;
    match it {
        Some(it) => Ok((it.rd, it.evaluations, it.outcome)),
        None => Err(TetherError::StringResonance { omega: 0.0 }),
    }
}
