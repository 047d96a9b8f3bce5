//! The exact quadratic drag: the periodic steady state of the coupled
//! platform and tethers with the Morison drag ½ρw D Cd |V|V kept quadratic,
//! by harmonic balance over the odd harmonics n = 1, 3, …, K (docs/model.md
//! §16), beside the paper's Lorentz linearisation.
//!
//! Conventions as in [`crate::platform`] and [`crate::tether`]: e^{-inσt}
//! per harmonic, S_n the platform's surge harmonic (m), V = U + iω_n Z the
//! relative velocity (m/s), s = z + h. Three answers per period
//! ([`NonlinearPoint`]): (a) the Lorentz curve point (one Rd per tether);
//! (b) the pointwise first-harmonic balance (K = 1: a drag coefficient
//! (4/(3π))ρw D Cd |V_1(z)| along the tether); (c) the balance to K, with
//! |S_1|(K) − |S_1|(K − 2) as its truncation estimate.
//!
//! The fluid at ω_n: n = 1 is the curve's own solution
//! ([`Solver::solution_at`]); n ≥ 3 is the exact solution at ω_n, kept by
//! the fluid planner per geometry and frequency ([`Solver::harmonic_fluid`]): a
//! 60-period curve needs 7 × 60 of them, and costs fewer instructions so
//! than through a frequency fit over their range (the sea's holds 227 nodes
//! in the base case, its weights cost an SVD per step, and the harmonics
//! past its top ω_b are solved anyway; docs/model.md §16.4), and a single
//! period needs 7. The fluid solver has no upper frequency bound: past ω_b (k_b d
//! = 24) the waves no longer reach under the platform (e^{-k d} ≤ e^{-24}),
//! but the surge radiation's gap flow and added mass still change with ω
//! (measured: 4 % from ω_b to 8ω_b), so no high-frequency limit is
//! substituted.
//!
//! The tether grid is the curve's ([`TetherGrid::for_inset`]) refined so
//! that every harmonic's string wavenumber is resolved on every panel
//! (|a_n| h ≤ 1) and at the ends ([`TetherGrid::refined`]).
//!
//! Failure modes: bad input → [`ParamError`] naming the field (as `tlp
//! curve`), `harmonics` outside odd 1..=[`MAX_HARMONICS`]; a Lorentz point
//! at a tether resonance or a harmonic whose undamped string is resonant:
//! the answers are null with `status` saying so; a balance that does not
//! converge says so (`converged: false`, its residual), never NaN.

pub mod balance;
pub mod harmonics;
pub mod series;
pub mod string;

use crate::fluid::FluidSolution;
use crate::params::{Dynamics, Geometry, ParamError};
use crate::platform::{DynamicSetup, PointResponse};
use crate::sweep::Solver;
use crate::tether::tables::RadiationNodeTables;
use crate::tether::{TetherGrid, LAYER_STEP};
use balance::{Balance, BalanceProblem};
use num_complex::Complex64 as C64;
use serde::Serialize;
use std::f64::consts::PI;
use std::sync::Arc;
use string::HarmonicOperator;

/// Highest harmonic accepted.
pub const MAX_HARMONICS: usize = 63;
/// Default highest harmonic K.
pub const DEFAULT_HARMONICS: usize = 15;
/// The drag grid has panels no longer than ℓ over this (the extra drag
/// P_n is interpolated on the target's panel; measured against the
/// independent integration of tests/nonlinear.rs: the curve's 2 coarse
/// panels leave 2e-8 of |S_1|, 8 panels 1e-11, 16 panels 1.3e-12).
const PANELS_AT_LEAST: usize = 16;
/// Newton steps of the K = 1 balance past the tolerance: cheap (one
/// harmonic), they take its residual from ≤ 1e-10 to about 1e-12
/// (tests/nonlinear.rs, against the independent integration).
const FIRST_HARMONIC_EXTRA_STEPS: usize = 1;
/// Largest change |ρ| of the fundamental at a node (either way) by which a
/// nearby period's balance is moved (`moved_loads`); past it the node keeps
/// the old values.
const MOVE_LIMIT: f64 = 100.0;
/// Time samples of one period for the peaks.
const PEAK_SAMPLES: usize = 720;
/// Sampled local maxima within this fraction of the largest sample are
/// refined for the peak (the refinement moves a sample by at most
/// (π/720)² of the curvature: 2e-5 relative for the 15th harmonic).
const PEAK_CANDIDATES: f64 = 1e-3;

/// Checks the highest harmonic K: odd, 1..=[`MAX_HARMONICS`].
pub fn check_harmonics(k: usize) -> Result<(), ParamError> {
    if k % 2 == 1 && k <= MAX_HARMONICS {
        Ok(())
    } else {
        Err(ParamError { parameter: "harmonics", message: format!("{k} is out of range; valid range is odd 1 to {MAX_HARMONICS}") })
    }
}

/// The paper's answer at one period.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct LorentzAnswer {
    /// |S|/A.
    pub surge_over_a: Option<f64>,
    /// [Rd1, Rd2] (m).
    pub rd: Option<[f64; 2]>,
}

/// The pointwise first-harmonic balance (K = 1).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct FirstHarmonicAnswer {
    /// |S_1|/A.
    pub surge_over_a: Option<f64>,
    /// Newton steps.
    pub iterations: usize,
    /// Whether the residual met 1e-10.
    pub converged: bool,
}

/// One surge harmonic S_n (m).
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct SurgeHarmonic {
    /// n.
    pub n: usize,
    /// Re S_n (m).
    pub re: f64,
    /// Im S_n (m).
    pub im: f64,
}

/// The harmonic balance to K.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct HarmonicBalanceAnswer {
    /// |S_1|/A.
    pub surge_over_a: Option<f64>,
    /// S_n, n = 1, 3, …, K (m).
    pub harmonics: Vec<SurgeHarmonic>,
    /// max over t of |ζ(t)|/A.
    pub peak_over_a: Option<f64>,
    /// max over t of the drag force |½ρw D Cd |V|V| at the top and at mid-length of tether 1 (N/m).
    pub drag_peak: Option<[f64; 2]>,
    /// K.
    pub harmonics_used: usize,
    /// Newton steps.
    pub iterations: usize,
    /// ‖R‖/‖½ρw D Cd (|V|V)‖.
    pub residual: Option<f64>,
    /// Whether the residual met 1e-10.
    pub converged: bool,
    /// |S_1|(K) − |S_1|(K − 2), divided by A (null at K = 1).
    pub truncation_estimate: Option<f64>,
}

/// One period of `tlp nonlinear`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct NonlinearPoint {
    /// T (s).
    pub period: f64,
    /// "converged", "not_converged" or "tether_resonance".
    pub status: &'static str,
    /// (a) Lorentz.
    pub lorentz: LorentzAnswer,
    /// (b) K = 1.
    pub first_harmonic: FirstHarmonicAnswer,
    /// (c) K.
    pub harmonic_balance: HarmonicBalanceAnswer,
}

/// `tlp nonlinear`'s JSON.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct NonlinearCurve {
    /// Fluid method name.
    pub method: &'static str,
    /// K.
    pub harmonics: usize,
    /// One entry per period.
    pub points: Vec<NonlinearPoint>,
}

/// One row of `tlp nonlinear --format csv` (a [`NonlinearPoint`] flattened).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct NonlinearRow {
    /// T (s).
    pub period: f64,
    /// Status.
    pub status: &'static str,
    /// (a) |S|/A.
    pub lorentz_surge_over_a: Option<f64>,
    /// Rd1 (m).
    pub rd1: Option<f64>,
    /// Rd2 (m).
    pub rd2: Option<f64>,
    /// (b) |S_1|/A.
    pub first_harmonic_surge_over_a: Option<f64>,
    /// (c) |S_1|/A.
    pub surge_over_a: Option<f64>,
    /// (c) max_t |ζ|/A.
    pub peak_over_a: Option<f64>,
    /// (c) drag peak at the top of tether 1 (N/m).
    pub drag_peak_top: Option<f64>,
    /// (c) drag peak at mid-length of tether 1 (N/m).
    pub drag_peak_mid: Option<f64>,
    /// K.
    pub harmonics_used: usize,
    /// (c) Newton steps.
    pub iterations: usize,
    /// (c) relative residual.
    pub residual: Option<f64>,
    /// (c) converged.
    pub converged: bool,
    /// (c) (|S_1|(K) − |S_1|(K−2))/A.
    pub truncation_estimate: Option<f64>,
}

impl From<&NonlinearPoint> for NonlinearRow {
    fn from(p: &NonlinearPoint) -> Self {
        let hb = &p.harmonic_balance;
        NonlinearRow {
            period: p.period,
            status: p.status,
            lorentz_surge_over_a: p.lorentz.surge_over_a,
            rd1: p.lorentz.rd.map(|r| r[0]),
            rd2: p.lorentz.rd.map(|r| r[1]),
            first_harmonic_surge_over_a: p.first_harmonic.surge_over_a,
            surge_over_a: hb.surge_over_a,
            peak_over_a: hb.peak_over_a,
            drag_peak_top: hb.drag_peak.map(|d| d[0]),
            drag_peak_mid: hb.drag_peak.map(|d| d[1]),
            harmonics_used: hb.harmonics_used,
            iterations: hb.iterations,
            residual: hb.residual,
            converged: hb.converged,
            truncation_estimate: hb.truncation_estimate,
        }
    }
}

/// One period's solved balance: the operators, the grid and the answers.
pub struct PeriodBalance {
    /// The Lorentz curve point.
    pub lorentz: PointResponse,
    /// The drag grid (shared with the neighbouring periods that have the same).
    pub grid: Arc<TetherGrid>,
    /// The curve's grid it refines ([`TetherGrid::for_inset`]).
    pub base_grid: Arc<TetherGrid>,
    /// The radiation's Galerkin basis flows tabulated at the nodes of
    /// `grid`, for the geometry (the harmonics' radiation flows there; kept
    /// along a period range). None for one period alone, the first period
    /// of a range or the one after a resonance or a balance that did not
    /// converge, and without a Galerkin basis (plain matching).
    pub node_flows: Option<(Geometry, Arc<RadiationNodeTables>)>,
    /// The gap modes' decay factors at the two tethers.
    pub decay: Arc<[crate::fluid::GapDecay; 2]>,
    /// One operator per odd harmonic up to K.
    pub operators: Vec<HarmonicOperator>,
    /// K = 1.
    pub first: Balance,
    /// K − 2 (None at K = 1).
    pub lower: Option<Balance>,
    /// K.
    pub full: Balance,
    /// The setup.
    pub setup: DynamicSetup,
}

impl PeriodBalance {
    /// κ = ½ρw D Cd.
    pub fn kappa(&self) -> f64 {
        0.5 * self.setup.dynamics.water_density * self.setup.dynamics.diameter * self.setup.dynamics.cd
    }

    /// V_n at height s of tether j for the balance `b` (per harmonic, m/s).
    pub fn velocity_at(&self, b: &Balance, j: usize, s: f64) -> Vec<C64> {
        let amp = self.setup.dynamics.amplitude;
        let modes = self.operators.iter().map(HarmonicOperator::modes).max().unwrap_or(0);
        let cos_modes = crate::tether::mode_cosines(self.operators[0].tethers[j].string.length(), s, modes);
        self.operators.iter().zip(&b.loads).map(|(op, p)| op.state_with(&self.grid, j, s, &cos_modes, p, amp).0).collect()
    }
}

/// The start of this period's balance from a nearby period's converged
/// one (`old`, its balance `b`, on the same grid and K), moved by the
/// change of the fundamental at each node: with ρ = V_1/V_1^old (`v1`,
/// `v1_old`: this period's and the old one's fundamental at the nodes, from
/// a balance already solved), V is taken as the old V scaled by |ρ| and
/// shifted in time by arg ρ, so its harmonic n moves by |ρ| u^n (u =
/// ρ/|ρ|) and that of the drag force Q = κ(|V|V) by |ρ|² u^n (|V|V is
/// quadratic); the extra loads are then P_n = Q_n − b_j V_n with this
/// period's reference drag b_j (`operators`). The old period's force is
/// Q_n = P_n + b_j^old V_n. Where ρ is not a modest change (|ρ| outside
/// [`MOVE_LIMIT`]⁻¹..[`MOVE_LIMIT`], or not finite: V_1 or V_1^old at a
/// zero) the old values are kept at that node.
fn moved_loads(old: &PeriodBalance, b: &Balance, v1: &[C64], v1_old: &[C64], operators: &[HarmonicOperator]) -> Vec<Vec<C64>> {
    let half = old.grid.len();
    // Per node: |ρ| and u = ρ/|ρ|.
    let moves: Vec<(f64, C64)> = v1
        .iter()
        .zip(v1_old)
        .map(|(new, was)| {
            let rho = new / was;
            let r = rho.norm_sqr().sqrt();
            if r.is_finite() && (1.0 / MOVE_LIMIT..=MOVE_LIMIT).contains(&r) { (r, rho / r) } else { (1.0, C64::new(1.0, 0.0)) }
        })
        .collect();
    b.loads
        .iter()
        .zip(&b.velocity)
        .enumerate()
        .map(|(h, (loads, velocity))| {
            let (new, was) = (&operators[h].tethers, &old.operators[h].tethers);
            let n = (2 * h + 1) as i32;
            loads
                .iter()
                .zip(velocity)
                .zip(&moves)
                .enumerate()
                .map(|(q, ((p, v), &(r, u)))| {
                    let t = q / half;
                    let un = u.powi(n);
                    let force = (p + v * was[t].reference_drag) * (r * r);
                    (force - v * (r * new[t].reference_drag)) * un
                })
                .collect()
        })
        .collect()
}

/// Σ Re(c_n e^{-inθ}) over the odd harmonics c.
pub fn synthesize(c: &[C64], theta: f64) -> f64 {
    // e^{-inθ} by powers of e^{-iθ} (one sincos per call).
    let w1 = C64::from_polar(1.0, -theta);
    let w2 = w1 * w1;
    let mut p = w1;
    let mut sum = 0.0;
    for v in c {
        sum += (v * p).re;
        p *= w2;
    }
    sum
}

/// max over one period of |Σ Re(c_n e^{-inθ})|: every local maximum of
/// [`PEAK_SAMPLES`] samples within [`PEAK_CANDIDATES`] of the largest,
/// refined by golden-section search between its neighbours, and the largest
/// of those (refining the largest sample alone would pick between two
/// nearly equal maxima by the last bits of the samples).
fn peak(c: &[C64]) -> f64 {
    let step = 2.0 * PI / PEAK_SAMPLES as f64;
    let f = |th: f64| synthesize(c, th).abs();
    let samples: Vec<f64> = (0..PEAK_SAMPLES).map(|i| f(i as f64 * step)).collect();
    let largest = samples.iter().copied().fold(0.0, f64::max);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let refine = |best: f64| {
        let (mut lo, mut hi) = (best - step, best + step);
        for _ in 0..60 {
            let (x1, x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
            if f(x1) < f(x2) {
                lo = x1;
            } else {
                hi = x2;
            }
        }
        f(0.5 * (lo + hi))
    };
    let n = PEAK_SAMPLES;
    (0..n)
        .filter(|&i| samples[i] >= (1.0 - PEAK_CANDIDATES) * largest && samples[i] >= samples[(i + n - 1) % n] && samples[i] >= samples[(i + 1) % n])
        .map(|i| refine(i as f64 * step))
        .fold(largest, f64::max)
}

/// max over one period of κ V(t)² (the drag force's magnitude).
fn drag_peak(kappa: f64, v: &[C64]) -> f64 {
    kappa * peak(v).powi(2)
}

impl Solver {
    /// The fluid solution at ω (rad/s) for a harmonic above the
    /// fundamental (module header): the exact solution, kept per geometry
    /// and frequency ([`Solver::exact_lean_at`]), with `modes` gap modes.
    pub fn harmonic_fluid(&mut self, geometry: &Geometry, omega: f64, modes: usize) -> FluidSolution {
        let mut f = self.exact_lean_at(geometry, omega);
        f.ensure_gap_modes(modes);
        f
    }

    /// The balance at `period` to K = `harmonics` (after [`Solver::curve`]
    /// on the same inputs, on the curve's Lorentz point there). `Ok(None)`
    /// at a tether resonance (of the Lorentz point or of a harmonic).
    pub fn balance_at(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64], period: f64, harmonics: usize) -> Result<Option<PeriodBalance>, ParamError> {
        self.balance_from(geometry, dynamics, periods, period, harmonics, None)
    }

    /// [`Solver::balance_at`] with the balances started from a nearby
    /// period's converged ones (`warm`) moved to this period by the change
    /// of the fundamental at each node (`moved_loads`: K = 1 by the
    /// Lorentz velocities' change, K by that of the K = 1 balances), when
    /// it is on the same grid and K; otherwise from the Lorentz solution as
    /// there.
    pub fn balance_from(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64], period: f64, harmonics: usize, warm: Option<&PeriodBalance>) -> Result<Option<PeriodBalance>, ParamError> {
        check_harmonics(harmonics)?;
        let (fluid, lorentz) = self.solution_at(geometry, dynamics, periods, period)?;
        if !lorentz.rd.iter().all(|r| r.is_finite()) {
            return Ok(None);
        }
        let setup = DynamicSetup::new(geometry, dynamics);
        let modes = fluid.gap_modes();
        let count = harmonics.div_ceil(2);
        let mut fluids = vec![fluid];
        for h in 1..count {
            let omega = (2 * h + 1) as f64 * fluids[0].omega;
            fluids.push(self.harmonic_fluid(geometry, omega, modes));
        }
        // The panel length, then every harmonic's string wavenumber and its
        // end layers, in one refinement of the curve's grid; the grids of
        // the latest warm period where they are the same (no new table).
        let previous = warm.filter(|p| p.setup.dynamics.inset == dynamics.inset);
        let base = match previous {
            Some(p) if p.base_grid.fits(geometry.gap(), modes, dynamics.inset) => p.base_grid.clone(),
            _ => Arc::new(TetherGrid::for_inset(geometry.gap(), modes, dynamics.inset)),
        };
        let grid = &base;
        let mut wavenumbers = vec![C64::new(0.0, LAYER_STEP * PANELS_AT_LEAST as f64 / geometry.gap())];
        for (h, f) in fluids.iter().enumerate() {
            for r in lorentz.rd {
                let Ok(s) = crate::tether::StringResponse::new(&setup.tether, f.omega, r / (2 * h + 1) as f64, 0) else { return Ok(None) };
                wavenumbers.extend([s.a, C64::new(0.0, 0.5 * s.a.norm())]);
            }
        }
        wavenumbers.retain(|&a| !grid.resolves(a));
        let grid = if wavenumbers.is_empty() {
            base.clone()
        } else {
            let (panels, levels) = base.refined_panels(&wavenumbers);
            match previous {
                Some(p) if p.grid.has_layout(&base, &panels, &levels) => p.grid.clone(),
                _ => Arc::new(base.with_layout(panels, levels)),
            }
        };
        // The gap modes' decay factors at the tethers: the previous period's when they are for the same.
        let positions = setup.tether_positions();
        let decay = match previous {
            Some(p) if p.decay.iter().zip(positions).all(|(d, x)| d.is_for(x, geometry.half_width, geometry.gap(), modes)) => p.decay.clone(),
            _ => Arc::new(positions.map(|x| crate::fluid::GapDecay::new(x, geometry.half_width, geometry.gap(), modes))),
        };
        // The radiation flows at the nodes from the radiation's basis flows
        // tabulated on this grid (one mode sum per basis flow, then a
        // combination per harmonic): the previous period's on the same
        // geometry and grid, built anew from the second period of a range
        // on; a single period sums its radiation flow over the gap modes per
        // harmonic instead (fewer sums than the tables' one per basis flow).
        let node_flows = match previous {
            Some(p) => match &p.node_flows {
                Some((g, t)) if g == geometry && Arc::ptr_eq(&p.grid, &grid) => Some((*g, t.clone())),
                _ => RadiationNodeTables::new(&fluids[0], &grid, &decay).map(|t| (*geometry, Arc::new(t))),
            },
            None => None,
        };
        let mut operators = Vec::with_capacity(count);
        for (h, f) in fluids.iter().enumerate() {
            let radiation = node_flows.as_ref().and_then(|(_, t)| t.at(f));
            match HarmonicOperator::new(2 * h + 1, f, &setup, lorentz.rd, &grid, &decay, radiation) {
                Ok(op) => operators.push(op),
                Err(_) => return Ok(None),
            }
        }
        let kappa = 0.5 * dynamics.water_density * dynamics.diameter * dynamics.cd;
        // K = 1 from the Lorentz solution (one step past the tolerance), K
        // from K = 1 (padded with zero loads at the new harmonics), or both
        // from `warm`; K − 2 from K truncated (a close start: one Newton
        // step, whose residual is checked as any other).
        let warm = warm.filter(|w| w.grid.s == grid.s && w.operators.len() == count);
        let first = BalanceProblem { harmonics: &operators[..1], kappa }.solve_past(warm.map(|w| moved_loads(w, &w.first, &operators[0].velocity_free, &w.operators[0].velocity_free, &operators)), FIRST_HARMONIC_EXTRA_STEPS);
        let full = if count > 1 {
            let p = warm.map(|w| moved_loads(w, &w.full, &first.velocity[0], &w.first.velocity[0], &operators)).unwrap_or_else(|| {
                let mut p = first.loads.clone();
                p.resize(count, vec![C64::new(0.0, 0.0); first.loads[0].len()]);
                p
            });
            BalanceProblem { harmonics: &operators, kappa }.solve(Some(p))
        } else {
            first.clone()
        };
        let lower = (count > 1).then(|| BalanceProblem { harmonics: &operators[..count - 1], kappa }.solve(Some(full.loads[..count - 1].to_vec())));
        Ok(Some(PeriodBalance { lorentz, grid, base_grid: base, node_flows, decay, operators, first, lower, full, setup }))
    }

    /// `tlp nonlinear`: the three answers at every period, in order, each
    /// period's balances started from the last converged period
    /// ([`Solver::balance_from`]; the answers agree with each period alone
    /// to the tolerance).
    pub fn nonlinear(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64], harmonics: usize) -> Result<NonlinearCurve, ParamError> {
        let all: Vec<usize> = (0..periods.len()).collect();
        self.nonlinear_at(geometry, dynamics, periods, harmonics, &all)
    }

    /// [`Solver::nonlinear`] at the periods `periods[i]` for i in `indices`
    /// only (ascending), in that order: the Lorentz curve is solved over all
    /// `periods`, so each point equals the whole curve's to the balance's
    /// tolerance (the page's workers each take a share of the periods).
    pub fn nonlinear_at(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64], harmonics: usize, indices: &[usize]) -> Result<NonlinearCurve, ParamError> {
        check_harmonics(harmonics)?;
        let curve = self.curve(geometry, dynamics, periods)?;
        let amp = dynamics.amplitude;
        let mut points = Vec::with_capacity(indices.len());
        // The last converged period, for the start.
        let mut previous: Option<PeriodBalance> = None;
        for &i in indices.iter().filter(|&&i| i < periods.len()) {
            let t = periods[i];
            let lorentz = LorentzAnswer { surge_over_a: curve[i].response, rd: curve[i].rd1.zip(curve[i].rd2).map(|(a, b)| [a, b]) };
            let Some(pb) = self.balance_from(geometry, dynamics, periods, t, harmonics, previous.as_ref())? else {
                previous = None;
                points.push(NonlinearPoint {
                    period: t,
                    status: "tether_resonance",
                    lorentz,
                    first_harmonic: FirstHarmonicAnswer { surge_over_a: None, iterations: 0, converged: false },
                    harmonic_balance: HarmonicBalanceAnswer { surge_over_a: None, harmonics: vec![], peak_over_a: None, drag_peak: None, harmonics_used: harmonics, iterations: 0, residual: None, converged: false, truncation_estimate: None },
                });
                continue;
            };
            let b = &pb.full;
            let top = pb.velocity_at(b, 0, pb.grid.length);
            let mid = pb.velocity_at(b, 0, 0.5 * pb.grid.length);
            let kappa = pb.kappa();
            points.push(NonlinearPoint {
                period: t,
                status: if b.converged && pb.first.converged { "converged" } else { "not_converged" },
                lorentz,
                first_harmonic: FirstHarmonicAnswer { surge_over_a: Some(pb.first.surge[0].norm() / amp), iterations: pb.first.iterations, converged: pb.first.converged },
                harmonic_balance: HarmonicBalanceAnswer {
                    surge_over_a: Some(b.surge[0].norm() / amp),
                    harmonics: b.surge.iter().enumerate().map(|(h, s)| SurgeHarmonic { n: 2 * h + 1, re: s.re, im: s.im }).collect(),
                    peak_over_a: Some(peak(&b.surge) / amp),
                    drag_peak: Some([drag_peak(kappa, &top), drag_peak(kappa, &mid)]),
                    harmonics_used: harmonics,
                    iterations: b.iterations,
                    residual: Some(b.residual),
                    converged: b.converged,
                    truncation_estimate: pb.lower.as_ref().map(|l| (b.surge[0].norm() - l.surge[0].norm()) / amp),
                },
            });
            previous = (pb.full.converged && pb.first.converged).then_some(pb);
        }
        Ok(NonlinearCurve { method: geometry.method.name(), harmonics, points })
    }
}
