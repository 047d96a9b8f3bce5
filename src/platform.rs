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
//! of the coupled solution at fixed Rd) is solved by a safeguarded
//! iteration (see [`iterate`]): it starts from the warm start when given
//! (with a secant estimate of the map's Jacobian carried from the previous
//! solve at the same period, [`DragJacobian`], for a quasi-Newton first step),
//! else from the Lorentz Rd of the *no-drag* tether flow (docs/model.md §6.2: the
//! tethers under the flow and top motion of the response without tether
//! loads, strings solved at Rd = 0), so the first step is not thrown off by a
//! near-resonant undamped string; Anderson acceleration (depth 2) is used
//! while the residual |G(Rd) - Rd| falls, a relaxed step
//! Rd + ω (G(Rd) - Rd) with ω halved on every rise when it does not, and a
//! Newton step on G(Rd) - Rd = 0 with a finite-difference 2x2 Jacobian and a
//! backtracking line search (iterates kept ≥ 0) when relaxation stalls.
//! Should that find no fixed point in [`MAX_ITERATIONS`] evaluations (the
//! fixed point on the flank of a sharp damped string resonance, far from
//! where the iteration stalled), a ray search follows: the map is scanned
//! along the direction of G at the best iterate, each sign change is
//! bisected and polished by Newton steps (see [`iterate`]).
//!
//! Failure modes: no fixed point found by the iteration and the ray search
//! ([`MAX_ITERATIONS`] + [`RAY_EVALUATIONS`] evaluations of the map;
//! reported as [`DragOutcome::NotConverged`] with the relative residual of
//! the best iterate); an undamped tether string resonance is
//! reported as [`DragOutcome::TetherResonance`].

use crate::fluid::FluidSolution;
use crate::params::{Dynamics, Geometry, Mooring};
use crate::tether::prepared::{FastString, PreparedFlow, LOW_MODES, TAIL_RATIO};
use crate::tether::{Deflection, StringResponse, TetherError, TetherGrid, TetherModel};
use num_complex::Complex64 as C64;

/// Relative tolerance of the Rd fixed point.
pub const RD_TOLERANCE: f64 = 1e-12;
/// Relative residual accepted as converged when the iteration stalls at the
/// round-off floor of the map (which can sit just above [`RD_TOLERANCE`] for
/// extreme inputs: every further step is lost in the map's own rounding).
pub const RD_STALL_TOLERANCE: f64 = 1e-10;
/// Iteration cap of the Rd fixed point (evaluations of the map).
pub const MAX_ITERATIONS: usize = 500;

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
    /// No fixed point found by the iteration and the ray search ([`iterate`]); the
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
    /// it for its first step ([`respond_prepared_warm`]).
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

/// Frequency-independent constants of one dynamic configuration.
#[derive(Clone, Debug)]
pub struct DynamicSetup {
    /// Geometry.
    pub geometry: Geometry,
    /// Dynamic inputs.
    pub dynamics: Dynamics,
    /// Derived K*, T*, ...
    pub mooring: Mooring,
    /// Tether constants.
    pub tether: TetherModel,
}

impl DynamicSetup {
    /// Collects the constants (inputs must be validated).
    pub fn new(geometry: &Geometry, dynamics: &Dynamics) -> Self {
        let mooring = dynamics.mooring(geometry);
        DynamicSetup { geometry: *geometry, dynamics: *dynamics, mooring, tether: TetherModel::new(geometry, dynamics, &mooring) }
    }

    /// The structural part of the surge operator, K* − σ²M (N/m² per m of
    /// surge, i.e. N/m per m), at σ = `omega` (rad/s).
    pub fn structural_operator(&self, omega: f64) -> C64 {
        C64::new(self.mooring.stiffness - omega * omega * self.dynamics.mass, 0.0)
    }

    /// The surge operator without tether loads, K* − σ²M − ρw F_rad/ρw
    /// (N/m per m of surge): `surge_operator · S = F_exc A + tether loads`
    /// (docs/model.md §7).
    pub fn surge_operator(&self, fluid: &FluidSolution) -> C64 {
        self.structural_operator(fluid.omega) - fluid.radiation * self.dynamics.water_density
    }

    /// Tether x positions (m).
    pub fn tether_positions(&self) -> [f64; 2] {
        let b = self.geometry.half_width;
        [-b + self.dynamics.inset, b - self.dynamics.inset]
    }
}

/// Flow at both tethers, as (scattering per unit A, radiation per unit S).
#[derive(Clone, Debug)]
pub struct TetherFlow {
    /// Per tether: scattering modal amplitudes per unit A (1/s).
    pub scatter: [Vec<C64>; 2],
    /// Per tether: radiation modal amplitudes per unit S (1/s).
    pub radiation: [Vec<C64>; 2],
}

impl TetherFlow {
    /// Evaluates the gap flow of `fluid` at the tether positions.
    pub fn new(fluid: &FluidSolution, setup: &DynamicSetup) -> Self {
        let [x1, x2] = setup.tether_positions();
        let (s1, r1) = fluid.gap_velocity(x1);
        let (s2, r2) = fluid.gap_velocity(x2);
        TetherFlow { scatter: [s1, s2], radiation: [r1, r2] }
    }

    /// The total flow modes at tether `j` (0 or 1), `A U^sc + S U^rad` (m/s),
    /// for wave amplitude `amplitude` (m) and surge `surge` (m).
    pub fn total(&self, j: usize, amplitude: f64, surge: C64) -> Vec<C64> {
        self.scatter[j].iter().zip(&self.radiation[j]).map(|(s, r)| s * amplitude + r * surge).collect()
    }
}

/// One evaluation of the coupled equation at fixed (Rd1, Rd2).
pub struct Coupled {
    /// S (m).
    pub surge: C64,
    /// String transfers of both tethers.
    pub strings: [StringResponse; 2],
    /// Total flow modes at each tether, A U^sc + S U^rad (m/s).
    pub flow: [Vec<C64>; 2],
    /// Deflections of both tethers.
    pub deflections: [Deflection; 2],
    /// Tether loads (N/m).
    pub loads: [C64; 2],
}

/// Solves the platform equation for fixed Rd (one division).
pub fn coupled_at(fluid: &FluidSolution, setup: &DynamicSetup, flow: &TetherFlow, rd: [f64; 2]) -> Result<Coupled, crate::tether::TetherError> {
    let omega = fluid.omega;
    let rho = setup.dynamics.water_density;
    let a = setup.dynamics.amplitude;
    let nm = flow.scatter[0].len();
    let s0 = StringResponse::new(&setup.tether, omega, rd[0], nm)?;
    let s1 = StringResponse::new(&setup.tether, omega, rd[1], nm)?;
    let strings = [s0, s1];
    let zero = C64::new(0.0, 0.0);
    let one = C64::new(1.0, 0.0);
    // Everything is linear in A and S at fixed Rd: solve each tether for the
    // scattering flow per unit A (S = 0) and for unit surge, then combine.
    let d_sc = [strings[0].solve(&flow.scatter[0], zero), strings[1].solve(&flow.scatter[1], zero)];
    let d_rad = [strings[0].solve(&flow.radiation[0], one), strings[1].solve(&flow.radiation[1], one)];
    let f0 = [strings[0].load(&flow.scatter[0], &d_sc[0]), strings[1].load(&flow.scatter[1], &d_sc[1])];
    let f1 = [strings[0].load(&flow.radiation[0], &d_rad[0]), strings[1].load(&flow.radiation[1], &d_rad[1])];
    let lhs = setup.surge_operator(fluid) - f1[0] - f1[1];
    let surge = (fluid.excitation * rho + f0[0] + f0[1]) * a / lhs;
    let combine = |j: usize| -> (Vec<C64>, Deflection) {
        let flow_j = flow.total(j, a, surge);
        let alpha = d_sc[j].alpha.iter().zip(&d_rad[j].alpha).map(|(s, r)| s * a + r * surge).collect();
        let defl = Deflection {
            alpha,
            top: surge,
            zp_bottom: d_sc[j].zp_bottom * a + d_rad[j].zp_bottom * surge,
            zp_top: d_sc[j].zp_top * a + d_rad[j].zp_top * surge,
        };
        (flow_j, defl)
    };
    let (fl0, de0) = combine(0);
    let (fl1, de1) = combine(1);
    let flows = [fl0, fl1];
    let d = [de0, de1];
    let loads = [f0[0] * a + f1[0] * surge, f0[1] * a + f1[1] * surge];
    Ok(Coupled { surge, strings, flow: flows, deflections: d, loads })
}

/// Platform response without tether loads (Lee & Lee's model with the
/// elastic K*): `S = A F_exc / (K* - σ²M - F_rad)`.
pub fn surge_without_drag(fluid: &FluidSolution, setup: &DynamicSetup) -> C64 {
    let rho = setup.dynamics.water_density;
    fluid.excitation * (rho * setup.dynamics.amplitude) / setup.surge_operator(fluid)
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

/// Gap flows of both tethers tabulated on a grid: `flows[j] = [scattering
/// per unit A, radiation per unit S]`. Depends on the fluid solution, the
/// inset and the grid only, so a curve can cache it across mass, amplitude,
/// material, diameter, Cd, Cm and damping changes.
#[derive(Clone, Debug)]
pub struct PreparedTethers {
    /// Per tether: [scattering, radiation].
    pub flows: [[PreparedFlow; 2]; 2],
}

impl PreparedTethers {
    /// Tabulates the gap flow of `fluid` at both tethers.
    pub fn new(fluid: &FluidSolution, inset: f64, grid: &TetherGrid) -> Self {
        Self::with_low_modes(fluid, inset, grid, LOW_MODES)
    }

    /// [`PreparedTethers::new`] with the first `low` modes exact
    /// ([`PreparedFlow::with_low_modes`]).
    pub fn with_low_modes(fluid: &FluidSolution, inset: f64, grid: &TetherGrid, low: usize) -> Self {
        let b = fluid.geometry.half_width;
        let (s1, r1) = fluid.gap_velocity(-b + inset);
        let (s2, r2) = fluid.gap_velocity(b - inset);
        let rad1 = PreparedFlow::with_low_modes(grid, &r1, low);
        // Surge radiation is odd in x, so its flow ∂ψ/∂x is even: the same
        // at both tethers (bitwise, for solvers that store it symmetrically).
        let rad2 = if r1 == r2 { rad1.clone() } else { PreparedFlow::with_low_modes(grid, &r2, low) };
        PreparedTethers { flows: [[PreparedFlow::with_low_modes(grid, &s1, low), rad1], [PreparedFlow::with_low_modes(grid, &s2, low), rad2]] }
    }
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
    let cd = setup.dynamics.cd;
    let mut next = [0.0; 2];
    for j in 0..2 {
        let [sc, rad] = &tables.flows[j];
        let (es, er) = &ends[j];
        next[j] = strings[j].lorentz_rd(cd, grid, sc, es, a, rad, er, surge, surge);
    }
    let loads = [load_sc[0] * a + load_rad[0] * surge, load_sc[1] * a + load_rad[1] * surge];
    Ok(Some((next, Eval { surge, loads })))
}

/// Anderson step from the last iterates `x` and their images `g` (depth
/// ≤ 2): minimises |Σ θ_i f_i| with Σ θ_i = 1, f = g - x, and returns
/// Σ θ_i g_i, or None when fewer than two iterates or the step is unusable.
fn anderson(x: &[[f64; 2]], g: &[[f64; 2]]) -> Option<[f64; 2]> {
    let k = x.len();
    if k < 2 {
        return None;
    }
    let f: Vec<[f64; 2]> = (0..k).map(|i| [g[i][0] - x[i][0], g[i][1] - x[i][1]]).collect();
    let last = k - 1;
    // Differences Δf_i = f_last - f_i, i < last; solve min |f_last - Σ γ_i Δf_i|.
    let d: Vec<[f64; 2]> = (0..last).map(|i| [f[last][0] - f[i][0], f[last][1] - f[i][1]]).collect();
    let dot = |a: &[f64; 2], b: &[f64; 2]| a[0] * b[0] + a[1] * b[1];
    let gamma: Vec<f64> = if d.len() == 1 {
        let den = dot(&d[0], &d[0]);
        if den <= 0.0 {
            return None;
        }
        vec![dot(&d[0], &f[last]) / den]
    } else {
        let (a11, a12, a22) = (dot(&d[0], &d[0]), dot(&d[0], &d[1]), dot(&d[1], &d[1]));
        let (b1, b2) = (dot(&d[0], &f[last]), dot(&d[1], &f[last]));
        let det = a11 * a22 - a12 * a12;
        if det.abs() <= 1e-14 * a11 * a22 {
            if a22 <= 0.0 {
                return None;
            }
            vec![0.0, b2 / a22]
        } else {
            vec![(b1 * a22 - b2 * a12) / det, (a11 * b2 - a12 * b1) / det]
        }
    };
    let mut out = g[last];
    for (i, gi) in gamma.iter().enumerate() {
        out[0] -= gi * (g[last][0] - g[i][0]);
        out[1] -= gi * (g[last][1] - g[i][1]);
    }
    if out.iter().all(|v| v.is_finite() && *v >= 0.0) {
        Some(out)
    } else {
        None
    }
}

/// The result of [`iterate`]: the reported Rd, the map's evaluation there,
/// map evaluations used and the outcome.
struct Iteration {
    rd: [f64; 2],
    eval: Eval,
    evaluations: usize,
    outcome: DragOutcome,
    jacobian: Option<DragJacobian>,
}

/// Quasi-Newton steps at most, on a carried Jacobian, before the
/// safeguarded iteration ([`iterate_once`]).
const SECANT_STEPS: usize = 6;

/// ∂G_i/∂Rd_j of the drag map G (dimensionless), row i, column j.
pub type DragJacobian = [[f64; 2]; 2];

/// The secant (Broyden) estimate of the drag map's Jacobian, refined by
/// every pair of successive evaluations: J += (Δg − J Δx) Δxᵀ / |Δx|², so
/// it is exact along each observed step and unchanged across it. A step
/// shorter than 1e-10 of |x| is skipped (its Δg would be mostly the map's
/// round-off, about 1e-16 of |G|).
#[derive(Clone, Copy)]
struct Secant {
    jacobian: DragJacobian,
    learnt: bool,
}

impl Secant {
    fn new(start: Option<DragJacobian>) -> Self {
        Secant { jacobian: start.unwrap_or([[0.0; 2]; 2]), learnt: start.is_some() }
    }

    fn learn(&mut self, a: &Point, b: &Point) {
        let dx = [b.x[0] - a.x[0], b.x[1] - a.x[1]];
        let dg = [b.g[0] - a.g[0], b.g[1] - a.g[1]];
        let n2 = dx[0] * dx[0] + dx[1] * dx[1];
        let scale = a.x[0].abs().max(a.x[1].abs()).max(b.x[0].abs()).max(b.x[1].abs());
        if !n2.is_finite() || n2.sqrt() <= 1e-10 * scale || !dg.iter().all(|v| v.is_finite()) {
            return;
        }
        let j = &mut self.jacobian;
        for i in 0..2 {
            let miss = dg[i] - (j[i][0] * dx[0] + j[i][1] * dx[1]);
            j[i][0] += miss * dx[0] / n2;
            j[i][1] += miss * dx[1] / n2;
        }
        self.learnt = self.jacobian.iter().flatten().all(|v| v.is_finite());
        if !self.learnt {
            self.jacobian = [[0.0; 2]; 2];
        }
    }

    fn estimate(&self) -> Option<DragJacobian> {
        self.learnt.then_some(self.jacobian)
    }

    /// The quasi-Newton step x + (I − J)⁻¹ (G(x) − x) from `p` (kept ≥ 0),
    /// or None when I − J is near singular (|det| < 0.1: the map is not
    /// the contraction the step assumes).
    fn step(&self, p: &Point) -> Option<[f64; 2]> {
        let j = &self.jacobian;
        let (a, b, c, d) = (1.0 - j[0][0], -j[0][1], -j[1][0], 1.0 - j[1][1]);
        let det = a * d - b * c;
        if !det.is_finite() || det.abs() < 0.1 {
            return None;
        }
        let r = [p.g[0] - p.x[0], p.g[1] - p.x[1]];
        let y = clamp([p.x[0] + (d * r[0] - b * r[1]) / det, p.x[1] + (a * r[1] - c * r[0]) / det]);
        y.iter().all(|v| v.is_finite()).then_some(y)
    }
}

/// `Ok(None)` when the map asked for a fallback (prepared path only).
type Iterated = Result<Option<Iteration>, TetherError>;

/// One evaluation of a drag map: Rd → (G(Rd), what the evaluation
/// reports), `Ok(None)` when the prepared tables do not hold at this Rd.
/// Passed as a trait object: the iteration is one function in the binary
/// whatever the map (the wasm module carries one copy, not one per caller;
/// the indirect call is nothing beside an evaluation).
type DragMap<'a> = dyn FnMut([f64; 2]) -> Result<Option<([f64; 2], Eval)>, TetherError> + 'a;

/// One evaluated iterate: x, G(x) and the evaluation.
#[derive(Clone, Copy)]
struct Point {
    x: [f64; 2],
    g: [f64; 2],
    eval: Eval,
}

impl Point {
    /// Euclidean norm of the residual G(x) - x (m).
    fn norm(&self) -> f64 {
        (self.g[0] - self.x[0]).hypot(self.g[1] - self.x[1])
    }

    /// Relative residual max|G - x| / max|G|.
    fn relative(&self) -> f64 {
        let scale = self.g[0].abs().max(self.g[1].abs()).max(1e-300);
        (self.g[0] - self.x[0]).abs().max((self.g[1] - self.x[1]).abs()) / scale
    }
}

/// Rd ≥ 0, componentwise.
fn clamp(x: [f64; 2]) -> [f64; 2] {
    [x[0].max(0.0), x[1].max(0.0)]
}

/// Map evaluations allowed to the ray search ([`iterate`]) after the
/// safeguarded iteration gave up.
pub const RAY_EVALUATIONS: usize = 1500;

/// The Rd fixed point: the safeguarded iteration ([`iterate_once`]) and, if
/// that finds none in [`MAX_ITERATIONS`] evaluations, a search along a ray.
///
/// Where the fixed point sits on the flank of a sharp peak of the map (a
/// damped tether-string resonance), the 2-D iteration can stall far from it;
/// the two tethers' Rd are then nearly equal or in a fixed ratio, so the
/// fixed point lies close to the ray Rd = r e, e the direction of G at the
/// best iterate. The search scans ψ(r) = e·G(r e) − r on a logarithmic grid
/// (20 points per decade, r from 1e-12 to 1e6 times the tether diameter),
/// brackets each sign change by bisection, and polishes the point with
/// Newton steps on the 2-D residual (forward-difference Jacobian,
/// backtracking); the first bracket whose polish converges is taken.
/// Not converged when no bracket polishes to a fixed point within
/// [`RAY_EVALUATIONS`]: then the best iterate of the first attempt is
/// reported.
fn iterate(setup: &DynamicSetup, start: Option<[f64; 2]>, jacobian: Option<DragJacobian>, map: &mut DragMap) -> Iterated {
    let first = iterate_once(setup, start, jacobian, MAX_ITERATIONS, map)?;
    let Some(first) = first else { return Ok(None) };
    if !matches!(first.outcome, DragOutcome::NotConverged { .. }) {
        return Ok(Some(first));
    }
    let mut used = first.evaluations;
    // `wants_direct` is set when the map asks for the direct path (prepared
    // tables invalid at some Rd on the ray): the caller then re-solves there.
    let mut wants_direct = false;
    let mut eval = |y: [f64; 2], used: &mut usize| -> Option<Point> {
        *used += 1;
        match map(y) {
            Ok(Some((g, e))) if g.iter().all(|v| v.is_finite()) => Some(Point { x: y, g, eval: e }),
            Ok(None) => {
                wants_direct = true;
                None
            }
            _ => None,
        }
    };
    let Some(at_best) = eval(first.rd, &mut used) else { return Ok(Some(first)) };
    let gn = at_best.g[0].hypot(at_best.g[1]);
    let e = if gn > 0.0 { [at_best.g[0] / gn, at_best.g[1] / gn] } else { [std::f64::consts::FRAC_1_SQRT_2; 2] };
    let psi = |p: &Point| p.g[0] * e[0] + p.g[1] * e[1] - (p.x[0] * e[0] + p.x[1] * e[1]);
    let scale = setup.dynamics.diameter;
    let mut prev: Option<(f64, f64)> = None;
    let mut brackets = Vec::new();
    for k in 0..=360 {
        let r = scale * 1e-12 * 10f64.powf(k as f64 / 20.0);
        let Some(p) = eval([r * e[0], r * e[1]], &mut used) else {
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
    let r_best = first.rd[0] * e[0] + first.rd[1] * e[1];
    brackets.sort_by(|a, b| (a.0.ln() - r_best.max(1e-300).ln()).abs().total_cmp(&(b.0.ln() - r_best.max(1e-300).ln()).abs()));
    for (mut lo, mut vlo, mut hi, _) in brackets {
        let mut mid_point = None;
        for _ in 0..60 {
            if used >= MAX_ITERATIONS + RAY_EVALUATIONS {
                return Ok(Some(first));
            }
            let mid = 0.5 * (lo + hi);
            let Some(p) = eval([mid * e[0], mid * e[1]], &mut used) else { break };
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
        // Newton polish on the 2-D residual from the ray point.
        for _ in 0..40 {
            if p.relative() <= RD_TOLERANCE {
                return Ok(Some(Iteration { rd: p.x, eval: p.eval, evaluations: used, outcome: DragOutcome::Converged { residual: p.relative() }, jacobian: None }));
            }
            if used + 3 >= MAX_ITERATIONS + RAY_EVALUATIONS {
                return Ok(Some(first));
            }
            let r = [p.g[0] - p.x[0], p.g[1] - p.x[1]];
            let sc = p.x[0].abs().max(p.x[1].abs()).max(1e-300);
            let mut jac = [[0.0; 2]; 2];
            let mut ok = true;
            for j in 0..2 {
                let h = 1e-7 * p.x[j].abs().max(1e-3 * sc);
                let mut y = p.x;
                y[j] += h;
                match eval(y, &mut used) {
                    Some(q) => {
                        for i in 0..2 {
                            jac[i][j] = ((q.g[i] - q.x[i]) - r[i]) / h;
                        }
                    }
                    None => ok = false,
                }
            }
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            if !ok || !det.is_finite() || det == 0.0 {
                break;
            }
            let step = [(-r[0] * jac[1][1] + r[1] * jac[0][1]) / det, (-r[1] * jac[0][0] + r[0] * jac[1][0]) / det];
            let mut t = 1.0;
            let mut next = None;
            while t > 1e-6 {
                if let Some(q) = eval(clamp([p.x[0] + t * step[0], p.x[1] + t * step[1]]), &mut used) {
                    if q.norm() < (1.0 - 1e-4 * t) * p.norm() || q.relative() <= RD_TOLERANCE {
                        next = Some(q);
                        break;
                    }
                }
                t *= 0.5;
            }
            match next {
                Some(q) => p = q,
                None => break,
            }
        }
        if p.relative() <= RD_STALL_TOLERANCE {
            return Ok(Some(Iteration { rd: p.x, eval: p.eval, evaluations: used, outcome: DragOutcome::Converged { residual: p.relative() }, jacobian: None }));
        }
    }
    if wants_direct {
        return Ok(None);
    }
    Ok(Some(first))
}

/// Drives the Rd fixed point for any implementation of the map, from `start`
/// (the warm start or the no-drag start; Rd = 0 when `None`).
///
/// Safeguarded: Anderson (depth 2 on the relaxed images, exact after three
/// steps for a linear 2-D map) is used while it lowers the residual
/// |G(x) - x|; a candidate that does not is dropped and the relaxed step
/// x + ω (G(x) - x) is taken instead. The relaxed iteration always moves on
/// (the residual may grow on the way to the fixed point: where G pushes Rd
/// up faster than Rd, |G(x) - x| grows before it falls, so no monotone
/// descent works there), ω is halved whenever the step grows and doubled back
/// after four calm steps. Should ω fall below 1/1024, Newton steps on
/// r(x) = G(x) - x with a forward-difference Jacobian and a backtracking line
/// search on |r| take over from the best iterate. Not converged only when the
/// evaluation budget runs out; the best iterate is then reported.
///
/// With `jacobian` (the estimate [`Secant`] learnt by the previous solve at
/// this period), the first moves from the start are quasi-Newton steps
/// x + (I − J)⁻¹ (G(x) − x), J refined by each: on a warm start during a
/// slider drag the first lands within round-off where the relaxed step
/// gains only the map's contraction (about 1e-3 on the base case), saving
/// one evaluation. They go on while each at least halves the residual (at
/// most [`SECANT_STEPS`]); the safeguarded iteration then starts from the
/// best point. Every evaluation refines the estimate returned with the
/// result.
fn iterate_once(setup: &DynamicSetup, start: Option<[f64; 2]>, jacobian: Option<DragJacobian>, budget: usize, map: &mut DragMap) -> Iterated {
    let cd = setup.dynamics.cd;
    let mut x0 = start.filter(|r| r.iter().all(|v| v.is_finite() && *v >= 0.0)).unwrap_or([0.0, 0.0]);
    if cd == 0.0 {
        x0 = [0.0, 0.0];
    }
    let mut evaluations = 0usize;
    // The first evaluation: an undamped resonance exactly at Rd = 0 with no
    // structural damping is nudged once, the drag damps it.
    let mut best = loop {
        evaluations += 1;
        match map(x0) {
            Ok(Some((g, eval))) if g.iter().all(|v| v.is_finite()) => break Point { x: x0, g, eval },
            Ok(Some(_)) => return Err(TetherError::StringResonance { omega: 0.0 }),
            Ok(None) => return Ok(None),
            Err(e) => {
                if evaluations == 1 && x0 == [0.0, 0.0] && cd > 0.0 {
                    x0 = [1e-9 * setup.dynamics.diameter; 2];
                    continue;
                }
                return Err(e);
            }
        }
    };
    if cd == 0.0 {
        return Ok(Some(Iteration { rd: best.g, eval: best.eval, evaluations, outcome: DragOutcome::Converged { residual: 0.0 }, jacobian: None }));
    }
    // The secant estimate, refined by each evaluation against the one before.
    let secant = std::cell::Cell::new(Secant::new(jacobian));
    let last = std::cell::Cell::new(best);
    let done = |p: Point, evaluations: usize| {
        let residual = p.relative();
        Ok(Some(Iteration { rd: p.x, eval: p.eval, evaluations, outcome: DragOutcome::Converged { residual }, jacobian: secant.get().estimate() }))
    };
    if best.relative() <= RD_TOLERANCE {
        return done(best, evaluations);
    }
    // Evaluates y; None when the map fails there (a resonance at Rd = 0 on
    // the way) or gives a non-finite image.
    let mut eval_at = |y: [f64; 2], evaluations: &mut usize| -> Result<Option<Point>, ()> {
        *evaluations += 1;
        match map(y) {
            Ok(Some((g, eval))) if g.iter().all(|v| v.is_finite()) => {
                let p = Point { x: y, g, eval };
                let mut s = secant.get();
                s.learn(&last.get(), &p);
                secant.set(s);
                last.set(p);
                Ok(Some(p))
            }
            Ok(Some(_)) | Err(_) => Ok(None),
            Ok(None) => Err(()),
        }
    };
    // Quasi-Newton steps on the carried Jacobian (refined by each step), while
    // each at least halves the residual; then the safeguarded iteration.
    if jacobian.is_some() {
        for _ in 0..SECANT_STEPS {
            let Some(y) = secant.get().step(&best) else { break };
            match eval_at(y, &mut evaluations) {
                Err(()) => return Ok(None),
                Ok(Some(p)) if p.relative() <= RD_TOLERANCE => return done(p, evaluations),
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
    let mut omega = 1.0f64;
    let mut hist_x: Vec<[f64; 2]> = Vec::with_capacity(4);
    let mut hist_g: Vec<[f64; 2]> = Vec::with_capacity(4);
    let mut anderson_pause = 0usize;
    let mut calm = 0usize;
    // `cur` is the current iterate of the relaxed iteration, `best` the one
    // with the smallest residual so far (what is reported if nothing converges).
    let mut cur = best;
    while evaluations < budget {
        if omega < 1.0 / 1024.0 {
            // Relaxation stalled: Newton steps from the best iterate.
            match newton(&mut best, &mut eval_at, &mut evaluations, budget) {
                Err(()) => return Ok(None),
                Ok(true) => return done(best, evaluations),
                Ok(false) => {}
            }
            omega = 0.125;
            cur = best;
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
        anderson_pause = anderson_pause.saturating_sub(1);
        let y = accelerated.unwrap_or(relaxed);
        let p = match eval_at(y, &mut evaluations) {
            Ok(p) => p,
            Err(()) => return Ok(None),
        };
        let Some(p) = p else {
            // The map failed at y (a resonance at Rd = 0 on the way): smaller steps.
            omega *= 0.5;
            anderson_pause = 3;
            hist_x.clear();
            hist_g.clear();
            continue;
        };
        if p.relative() <= RD_TOLERANCE {
            return done(p, evaluations);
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
            best = p;
        }
        cur = p;
    }
    let residual = best.relative();
    let outcome = if residual <= RD_STALL_TOLERANCE { DragOutcome::Converged { residual } } else { DragOutcome::NotConverged { residual } };
    Ok(Some(Iteration { rd: best.x, eval: best.eval, evaluations, outcome, jacobian: secant.get().estimate() }))
}

/// Newton steps on r(x) = G(x) - x from `best` (forward-difference 2x2
/// Jacobian, backtracking line search on |r|, iterates kept ≥ 0) until the
/// line search fails or the budget runs out; `Ok(true)` when converged
/// (`best` is then the converged point). `Err` when the map asked for the
/// fallback path.
fn newton(best: &mut Point, eval_at: &mut impl FnMut([f64; 2], &mut usize) -> Result<Option<Point>, ()>, evaluations: &mut usize, budget: usize) -> Result<bool, ()> {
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
                if p.relative() <= RD_TOLERANCE {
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
/// solved at Rd = 0 (direct path). `None` at an undamped string resonance.
pub fn no_drag_start(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid) -> Option<[f64; 2]> {
    no_drag_start_direct(fluid, setup, &TetherFlow::new(fluid, setup), grid)
}

fn no_drag_start_direct(fluid: &FluidSolution, setup: &DynamicSetup, flow: &TetherFlow, grid: &TetherGrid) -> Option<[f64; 2]> {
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

/// The no-drag start on prepared tables (see [`no_drag_start`]).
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

/// Re-solves a converged point on a grid refined (from `grid`) for the end
/// layers of its converged Rd, until the refined grid for the new Rd is the
/// one it was solved on (a depends on Rd), so the reported Rd is a fixed
/// point on `layer_grid(grid, rd)`.
/// `full` gives the solution with its whole gap flow (`fluid` may be lean,
/// [`respond_prepared_warm`]; only `fluid.omega` is read from it).
/// `solve` re-solves on the refined grid: [`respond_direct`] for the
/// reference path, [`respond_tabulated`] for the fast one.
fn with_resolved_layers<'a>(fluid: &'a FluidSolution, full: &dyn Fn() -> std::borrow::Cow<'a, FluidSolution>, setup: &DynamicSetup, grid: &TetherGrid, solve: Resolver, mut p: PointResponse) -> PointResponse {
    let mut used: Option<TetherGrid> = None;
    let mut whole: Option<std::borrow::Cow<'a, FluidSolution>> = None;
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
        let f = whole.get_or_insert_with(full);
        p = solve(f, setup, next.as_ref().unwrap_or(grid), Some(p.rd));
        used = next;
    }
    p
}

/// Solves the response at one period by the direct path (all gap modes
/// summed at every iteration): the reference for [`respond_prepared`].
/// `start` warm-starts the Rd iteration; `None` starts from the no-drag
/// tether flow ([`no_drag_start`]). Where `grid` does not resolve the end
/// layers of the strings at the converged Rd, the point is re-solved on a
/// refined grid ([`layer_grid`]).
pub fn respond(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, start: Option<[f64; 2]>) -> PointResponse {
    with_resolved_layers(fluid, &|| std::borrow::Cow::Borrowed(fluid), setup, grid, respond_direct, respond_direct(fluid, setup, grid, start))
}

fn respond_direct(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, start: Option<[f64; 2]>) -> PointResponse {
    let flow = TetherFlow::new(fluid, setup);
    let out = no_drag_response(fluid, setup);
    let start = start.or_else(|| no_drag_start_direct(fluid, setup, &flow, grid));
    match iterate(setup, start, None, &mut |rd| lorentz_map(fluid, setup, &flow, grid, rd).map(Some)) {
        Ok(Some(it)) => finish(fluid, setup, out, it),
        _ => out,
    }
}

/// Solves the response at one period on prepared tether tables (fast path;
/// falls back to [`respond`] where the mode expansion is not valid).
pub fn respond_prepared(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, tables: &PreparedTethers, start: Option<[f64; 2]>) -> PointResponse {
    respond_prepared_warm(fluid, fluid.gap_modes(), setup, grid, tables, start, None)
}

/// [`respond_prepared`] for a solution that may hold fewer gap modes than
/// the `modes` its tables were built with (a lean Galerkin solution,
/// [`crate::fluid::FluidProblem::solve_lean`]), and with the drag map's
/// Jacobian estimate of the previous solve at this period
/// ([`PointResponse::jacobian`]) for the iteration's first steps. The
/// prepared path reads only the tables and the solution's scalars; the
/// fallbacks (mode expansion invalid, end layers unresolved) run on a copy
/// extended to `modes` ([`FluidSolution::ensure_gap_modes`]), so the result
/// is the one of the whole solution. The fixed point (and its tolerance) is
/// the same with or without `jacobian`; only the evaluations needed differ.
pub fn respond_prepared_warm(fluid: &FluidSolution, modes: usize, setup: &DynamicSetup, grid: &TetherGrid, tables: &PreparedTethers, start: Option<[f64; 2]>, jacobian: Option<DragJacobian>) -> PointResponse {
    let full = || -> std::borrow::Cow<'_, FluidSolution> {
        if fluid.gap_modes() == modes || fluid.gap_source.is_none() {
            std::borrow::Cow::Borrowed(fluid)
        } else {
            let mut f = fluid.clone();
            f.ensure_gap_modes(modes);
            std::borrow::Cow::Owned(f)
        }
    };
    let out = no_drag_response(fluid, setup);
    let start = start.or_else(|| no_drag_start_prepared(fluid, setup, tables, grid));
    match iterate(setup, start, jacobian, &mut |rd| prepared_map(fluid, setup, tables, grid, rd)) {
        Ok(Some(it)) => with_resolved_layers(fluid, &full, setup, grid, respond_tabulated, finish(fluid, setup, out, it)),
        Ok(None) => {
            let f = full();
            with_resolved_layers(&f, &|| std::borrow::Cow::Borrowed(&*f), setup, grid, respond_tabulated, respond_tabulated(&f, setup, grid, start))
        }
        Err(_) => out,
    }
}

/// A solve of one period on a given grid from a start (the re-solve of
/// [`with_resolved_layers`]).
type Resolver = fn(&FluidSolution, &DynamicSetup, &TetherGrid, Option<[f64; 2]>) -> PointResponse;

/// Exact modes the mode expansion needs for a string of wavenumber `a`
/// (1/m) on a gap of length `length` (m): λ_L ≥ |a| / √[`TAIL_RATIO`],
/// with a factor 2 of margin for the Rd still to come.
fn low_modes_for(a: C64, length: f64) -> usize {
    let need = 2.0 * a.norm() * length / (std::f64::consts::PI * TAIL_RATIO.sqrt());
    if need.is_finite() { (need.ceil() as usize).max(LOW_MODES) } else { usize::MAX }
}

/// Solves one period on tables tabulated for it (`fluid` must hold all its
/// gap modes) with as many exact modes as the strings' a needs
/// ([`low_modes_for`], from the start's Rd, four times more whenever the
/// iteration's Rd carries a beyond them), so a drag evaluation costs
/// nodes × (L + tail) instead of the direct path's nodes × modes; the direct
/// path ([`respond`] without its layer refinement) once L would reach the
/// gap modes. The same map to the expansion's 1e-16, hence the same fixed
/// point (tests/platform.rs `prepared_fast_path_equals_the_direct_path`).
fn respond_tabulated(fluid: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, start: Option<[f64; 2]>) -> PointResponse {
    let modes = fluid.gap_modes().min(grid.modes);
    let start = start.or_else(|| no_drag_start_direct(fluid, setup, &TetherFlow::new(fluid, setup), grid));
    let mut low = LOW_MODES;
    for r in start.unwrap_or([0.0; 2]) {
        if let Ok(string) = StringResponse::new(&setup.tether, fluid.omega, r, 0) {
            low = low.max(low_modes_for(string.a, grid.length));
        }
    }
    loop {
        if low >= modes {
            return respond_direct(fluid, setup, grid, start);
        }
        let tables = PreparedTethers::with_low_modes(fluid, setup.dynamics.inset, grid, low);
        let out = no_drag_response(fluid, setup);
        match iterate(setup, start, None, &mut |rd| prepared_map(fluid, setup, &tables, grid, rd)) {
            Ok(Some(it)) => return finish(fluid, setup, out, it),
            Ok(None) => low = low.saturating_mul(4),
            Err(_) => return out,
        }
    }
}

/// Tether deflection Z_j(z) (m, complex) at heights `z` (m, -h ≤ z ≤ -d) for
/// the converged response `point`; `tether` is 0 (x = -b + ε) or 1 (x = b - ε).
pub fn tether_profile(fluid: &FluidSolution, setup: &DynamicSetup, point: &PointResponse, tether: usize, z: &[f64]) -> Result<Vec<C64>, crate::tether::TetherError> {
    let flow = TetherFlow::new(fluid, setup);
    let c = coupled_at(fluid, setup, &flow, point.rd)?;
    let h = setup.geometry.depth;
    Ok(z.iter().map(|&zz| c.strings[tether].deflection_at(&c.deflections[tether], zz + h)).collect())
}

/// The safeguarded fixed-point iteration of the regular-wave drag ([`iterate`]:
/// Anderson, relaxation, Newton fallback, the same tolerances and budget)
/// for another map of two non-negative unknowns, such as the sea state's
/// equivalent drag velocities β_j = σ Rd_j (`crate::sea`). Returns the
/// reported point, the map evaluations used and the outcome; a map error at
/// the first evaluation from 0 is nudged once as in [`iterate`].
pub fn iterate_drag_map(setup: &DynamicSetup, start: Option<[f64; 2]>, mut map: impl FnMut([f64; 2]) -> Result<[f64; 2], TetherError>) -> Result<([f64; 2], usize, DragOutcome), TetherError> {
    let zero = C64::new(0.0, 0.0);
    let it = iterate(setup, start, None, &mut |x| map(x).map(|g| Some((g, Eval { surge: zero, loads: [zero; 2] }))))?;
    match it {
        Some(it) => Ok((it.rd, it.evaluations, it.outcome)),
        None => Err(TetherError::StringResonance { omega: 0.0 }),
    }
}
