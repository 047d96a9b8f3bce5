//! Curves over many periods, with the fluid solutions cached.
//!
//! A [`Solver`] keeps the per-period [`FluidSolution`]s of the last geometry
//! and period list. A change of anything in [`Dynamics`] re-runs only the
//! cheap platform/tether dynamics; a change of [`Geometry`] or the periods
//! re-solves the fluid problem. `fluid_solves` counts the periods actually
//! solved, so callers (the page's debug state, tests) can see the cache work.
//! The drag iteration is warm-started at each period from the earlier
//! curves' Rd ([`WarmStart`]: extrapolated along a dragged slider, with the
//! drag map's Jacobian for a quasi-Newton first step).
//! The Solver owns every cache beneath it too (a [`FluidPlanner`]: the
//! Galerkin problem of the last geometry, keyed by the whole [`Geometry`],
//! and the gap-Bessel table); nothing is shared between two Solvers, and
//! [`crate::fluid::solve`] stays a pure function.
//!
//! Output records use the CLI's JSON field names. Quantities that do not
//! exist (drag response at a tether string resonance) are `None` → `null`.

mod period;

use crate::field::{Field, FieldRequest};
use crate::fluid::interp::{FrequencyFit, InterpOptions};
use crate::fluid::{FluidPlanner, FluidSolution};
use crate::params::FluidMethod;
use crate::params::{validate_periods, Dynamics, Geometry, ParamError};
use crate::platform::{respond, tether_profile, DragOutcome, DynamicSetup, PointResponse};
use crate::tether::tables::PreparedTethers;
use crate::tether::TetherGrid;
use crate::warm_start::WarmStart;
use serde::Serialize;

/// One point of `tlp curve` (response = |S|/A).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct CurvePoint {
    /// T (s).
    pub period: f64,
    /// σ (rad/s).
    pub omega: f64,
    /// k (1/m).
    pub k: f64,
    /// R with tether drag.
    pub reflection: Option<f64>,
    /// T with tether drag.
    pub transmission: Option<f64>,
    /// |S|/A with tether drag.
    pub response: Option<f64>,
    /// Phase of S relative to η_inc(0) = -iA, with drag (degrees).
    pub phase: Option<f64>,
    /// Re and Im of F_w/(-iA), the wave force on the walls with drag per
    /// unit incident amplitude in the phase reference of `phase` (N/m²):
    /// with s = (S/(-iA)) the work per period gives the absorbed fraction
    /// P_abs/P_inc = Re[f conj(-iσ s)]/(ρw g c_g) (docs/model.md §8).
    pub wave_force_re: Option<f64>,
    /// Im of F_w/(-iA) (N/m²; see `wave_force_re`).
    pub wave_force_im: Option<f64>,
    /// R without tether loads.
    pub reflection_no_drag: f64,
    /// T without tether loads.
    pub transmission_no_drag: f64,
    /// |S|/A without tether loads.
    pub response_no_drag: f64,
    /// Rd of tether 1 at x = -b + ε (m).
    pub rd1: Option<f64>,
    /// Rd of tether 2 at x = b - ε (m).
    pub rd2: Option<f64>,
    /// Drag fixed-point iterations.
    pub iterations: usize,
    /// Whether the drag iteration converged.
    pub converged: bool,
    /// "converged", "not_converged" or "tether_resonance".
    pub status: &'static str,
    /// Relative residual of the reported Rd, max|G(Rd) - Rd|/max|G(Rd)|
    /// (G the Lorentz map); null at a tether resonance.
    pub residual: Option<f64>,
    /// Whether the Galerkin gap series at the tethers is the truncated
    /// `fluid::galerkin::TRUNCATED_GAP_MODES` (inset below 20ℓ/(50 000π)):
    /// the drag results are then not converged in the mode count. Always
    /// false for plain matching (its N modes are the paper's truncation).
    pub gap_truncated: bool,
}

/// One point of `tlp hydro`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct HydroPoint {
    /// T (s).
    pub period: f64,
    /// σ (rad/s).
    pub omega: f64,
    /// k (1/m).
    pub k: f64,
    /// Added mass μa (kg/m).
    pub added_mass: f64,
    /// Radiation damping λr (N s/m²).
    pub radiation_damping: f64,
    /// |F_exc|/A (N/m²).
    pub excitation_force: f64,
    /// Fixed-body R.
    pub fixed_reflection: f64,
    /// Fixed-body T.
    pub fixed_transmission: f64,
}

/// Tether deflection amplitude profile at one period.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Profile {
    /// T (s).
    pub period: f64,
    /// Heights z (m), from the seabed -h to the platform bottom -d.
    pub z: Vec<f64>,
    /// |Z_1(z)| at x = -b + ε (m).
    pub tether1: Vec<f64>,
    /// |Z_2(z)| at x = b - ε (m).
    pub tether2: Vec<f64>,
    /// Re Z_1 (m): the deflection at t = 0 (time factor e^{-iσt}).
    pub tether1_re: Vec<f64>,
    /// Re Z_2 (m).
    pub tether2_re: Vec<f64>,
    /// |S| (m).
    pub surge: f64,
}

fn to_point(p: &PointResponse, a: f64, gap_truncated: bool) -> CurvePoint {
    let ok = p.status != DragOutcome::TetherResonance;
    let opt = |v: f64| if ok && v.is_finite() { Some(v) } else { None };
    let phase = (p.surge / num_complex::Complex64::new(0.0, -a)).arg().to_degrees();
    let wave_force = p.wave_force / num_complex::Complex64::new(0.0, -a);
    CurvePoint {
        period: p.period,
        omega: p.omega,
        k: p.k,
        reflection: opt(p.reflected.norm() / a),
        transmission: opt(p.transmitted.norm() / a),
        response: opt(p.surge.norm() / a),
        phase: opt(phase),
        wave_force_re: opt(wave_force.re),
        wave_force_im: opt(wave_force.im),
        reflection_no_drag: p.reflected_no_drag.norm() / a,
        transmission_no_drag: p.transmitted_no_drag.norm() / a,
        response_no_drag: p.surge_no_drag.norm() / a,
        rd1: opt(p.rd[0]),
        rd2: opt(p.rd[1]),
        iterations: p.iterations,
        converged: p.converged(),
        status: p.status.as_str(),
        residual: p.status.residual(),
        gap_truncated,
    }
}

/// Hydrodynamic point from a fluid solution.
pub fn hydro_point(f: &FluidSolution, water_density: f64) -> HydroPoint {
    HydroPoint {
        period: f.period,
        omega: f.omega,
        k: f.k,
        added_mass: f.added_mass(water_density),
        radiation_damping: f.radiation_damping(water_density),
        excitation_force: f.excitation_force(water_density).norm(),
        fixed_reflection: f.fixed_reflection(),
        fixed_transmission: f.fixed_transmission(),
    }
}

/// Which sweeps [`Solver`] interpolates in frequency ([`crate::fluid::interp`]).
#[derive(Clone, Copy, Debug, Default)]
pub enum Interpolation {
    /// Galerkin sweeps of at least [`INTERP_MIN_PERIODS`] periods, with the
    /// default [`InterpOptions`]; plain matching (the paper's truncation and
    /// the benches' baseline, 0.07 ms a period) and shorter sweeps are
    /// solved at every period.
    #[default]
    Auto,
    /// Every period solved exactly.
    Exact,
    /// Every sweep of at least 3 periods interpolated with these options,
    /// whatever the method (tests, benches).
    With(InterpOptions),
}

/// Fewest periods for which [`Interpolation::Auto`] interpolates. Measured
/// (docs/model.md §11.6): over 2-20 s the rational fit needs 45 exact solves
/// (checks included; 20-60 s 21, 2-60 s 89), and a fit may spend at most
/// half the periods (else every period is solved exactly), so sweeps from
/// about 100 periods gain (200 periods: 45 solves, the geometry change
/// 0.68-0.71 of the exact sweep's on the smooth tether grid,
/// examples/interp_timing.rs); shorter ones
/// are solved exactly. Plain matching is never interpolated by `Auto`: its
/// solves are cheap enough that the fit costs more than it saves (measured
/// 1.33-1.45x the exact plain curve at 200 periods).
pub const INTERP_MIN_PERIODS: usize = 100;

/// Largest number of f64 held by a sweep's cached tether tables (64 MB);
/// longer sweeps, or finer grids, build each period's tables on the fly
/// (no cache: a dynamics-only change then rebuilds them).
const TABLE_CACHE_F64: usize = 8_000_000;

/// A stateful solver that caches the fluid solutions of the last geometry.
#[derive(Default)]
pub struct Solver {
    geometry: Option<Geometry>,
    periods: Vec<f64>,
    fluid: Vec<FluidSolution>,
    grid: Option<TetherGrid>,
    /// Per period: the last converged Rd, with their inputs, and the drag
    /// map's Jacobian estimate ([`WarmStart`]).
    warm: Vec<WarmStart>,
    /// Tether tables per period and the inset they were built for.
    prepared: Vec<PreparedTethers>,
    prepared_inset: Option<f64>,
    last: Vec<PointResponse>,
    /// The inputs of the last curve (`last`), for [`Solver::solution_at`].
    last_inputs: Option<(Geometry, Dynamics)>,
    /// Which periods are interpolated in frequency ([`Interpolation`]).
    pub interpolation: Interpolation,
    /// The frequency fit of the cached sweep, when it is interpolated; then
    /// `fluid` holds interpolated solutions, `weights` their coefficients.
    fit: Option<FrequencyFit>,
    weights: Vec<Vec<(usize, f64)>>,
    /// Tether tables at the fit's nodes (for `prepared_inset` and `grid`).
    node_prepared: Vec<PreparedTethers>,
    /// The fluid problem of the last geometry and the gap-Bessel table: every
    /// cache under the fluid solutions lives here, none in a `static`.
    planner: FluidPlanner,
    /// Gap modes the public [`Solver::fluid`] view holds (lean Galerkin
    /// solutions are extended to it there).
    full_modes: usize,
    /// Number of single-period fluid problems solved so far.
    pub fluid_solves: u64,
    /// Number of curve evaluations that reused the cached fluid solutions.
    pub cache_hits: u64,
}

impl Solver {
    /// An empty solver.
    pub fn new() -> Self {
        Self::default()
    }

    /// The lean exact fluid solution of `geometry` at ω (rad/s), solved
    /// once per geometry and frequency (the planner's
    /// [`crate::fluid::FluidPlanner::exact_at`]), counted in `fluid_solves`.
    pub fn exact_lean_at(&mut self, geometry: &Geometry, omega: f64) -> FluidSolution {
        let mut solves = 0;
        let f = self.planner.exact_at(geometry, omega, &mut solves).clone();
        self.fluid_solves += solves;
        f
    }

    /// Solves (or reuses) the fluid problem for `geometry` at `periods`.
    /// Galerkin solutions hold the gap modes of the last curve's inset
    /// (before any curve: those of [`crate::fluid::FluidProblem::solve`]).
    pub fn fluid(&mut self, geometry: &Geometry, periods: &[f64]) -> Result<&[FluidSolution], ParamError> {
        self.fluid_lean(geometry, periods)?;
        let modes = self.full_modes;
        for f in self.fluid.iter_mut() {
            f.ensure_gap_modes(modes);
        }
        Ok(&self.fluid)
    }

    /// [`Solver::fluid`] with Galerkin solutions left lean
    /// ([`crate::fluid::LEAN_GAP_MODES`] gap modes; [`Solver::curve`] takes
    /// their tether tables from the basis tables and extends a copy only
    /// where a direct path needs the flow).
    fn fluid_lean(&mut self, geometry: &Geometry, periods: &[f64]) -> Result<(), ParamError> {
        geometry.validate()?;
        validate_periods(periods)?;
        if self.geometry.as_ref() == Some(geometry) && self.periods == periods {
            self.cache_hits += 1;
        } else {
            let problem = self.planner.problem(geometry);
            let opts = match self.interpolation {
                Interpolation::Auto if matches!(geometry.method, FluidMethod::Galerkin { .. }) && periods.len() >= INTERP_MIN_PERIODS => Some(InterpOptions::default()),
                Interpolation::With(o) if periods.len() >= 3 => Some(o),
                _ => None,
            };
            let two_pi = 2.0 * std::f64::consts::PI;
            let (lo, hi) = periods.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &t| (a.min(two_pi / t), b.max(two_pi / t)));
            self.fit = None;
            self.weights.clear();
            self.node_prepared.clear();
            if let Some(o) = opts.filter(|_| lo < hi) {
                // The fit must save at least half the solves, else exact.
                let o = InterpOptions { max_solves: o.max_solves.min(periods.len() / 2), ..o };
                let mut fit = FrequencyFit::new(&problem, lo, hi, &o, &|_| {});
                self.fluid_solves += fit.solves() as u64;
                // A check that gave up (`converged` false with the check on):
                // every period exactly.
                // (An empty fit, possible only with the check off and a
                // tiny budget, interpolates nothing: exact too.)
                if (fit.converged || !o.check) && !fit.nodes.is_empty() {
                    // A period where the rational is near a pole (its
                    // Lebesgue sum past the bound, between the fit's probe
                    // points) is solved exactly and becomes a node.
                    self.weights = Vec::with_capacity(periods.len());
                    for &t in periods {
                        let omega = two_pi / t;
                        let lebesgue = fit.lebesgue(omega);
                        if o.check && (lebesgue.is_nan() || lebesgue > FrequencyFit::MAX_LEBESGUE) {
                            fit.nodes.push(problem.solve(t));
                            self.fluid_solves += 1;
                            self.weights.push(vec![(fit.nodes.len() - 1, 1.0)]);
                        } else {
                            self.weights.push(fit.weights(omega));
                        }
                    }
                    self.fluid = periods.iter().zip(&self.weights).map(|(&t, w)| crate::fluid::interp::combine(&fit.nodes, w, t, two_pi / t)).collect();
                    self.fit = Some(fit);
                }
            }
            if self.fit.is_none() {
                self.fluid = periods.iter().map(|&t| problem.solve_lean(t)).collect();
                self.fluid_solves += periods.len() as u64;
            }
            // What FluidProblem::solve would hold (the public view).
            self.full_modes = self.fluid[0].wanted_gap_modes(0.1).max(self.fluid[0].gap_modes());
            if self.fluid[0].gap_source.is_none() {
                self.full_modes = self.fluid[0].gap_modes();
            }
            self.geometry = Some(*geometry);
            self.periods = periods.to_vec();
            self.warm = vec![WarmStart::default(); periods.len()];
            self.prepared.clear();
            self.prepared_inset = None;
        }
        Ok(())
    }

    /// Hydrodynamic coefficients at `periods`.
    pub fn hydro(&mut self, geometry: &Geometry, periods: &[f64], water_density: f64) -> Result<Vec<HydroPoint>, ParamError> {
        // The range is the table's row (the one place it is written).
        crate::fields::field("water_density").expect("FIELDS has a row `water_density`").check(water_density)?;
        self.fluid_lean(geometry, periods)?;
        Ok(self.fluid.iter().map(|f| hydro_point(f, water_density)).collect())
    }

    /// The response curve at `periods`, with and without tether drag.
    pub fn curve(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64]) -> Result<Vec<CurvePoint>, ParamError> {
        geometry.validate()?;
        dynamics.validate(geometry)?;
        self.fluid_lean(geometry, periods)?;
        let setup = DynamicSetup::new(geometry, dynamics);
        let plan = self.prepare_tables(geometry, dynamics);
        let gap_truncated = self.fluid[0].gap_source.is_some() && !crate::fluid::galerkin::gap_series_converged(geometry.gap(), dynamics.inset);
        let mut out = Vec::with_capacity(periods.len());
        self.last.clear();
        self.last_inputs = None;
        for i in 0..self.fluid.len() {
            let p = self.solve_period(i, &setup, &plan);
            if p.converged() {
                self.warm[i].record(dynamics, p.rd, p.jacobian);
            }
            out.push(to_point(&p, dynamics.amplitude, gap_truncated));
            self.last.push(p);
        }
        self.last_inputs = Some((*geometry, *dynamics));
        Ok(out)
    }

    /// Tether deflection profiles at `period` ([`Solver::solution_at`]:
    /// after [`Solver::curve`] with the same inputs, the curve's response
    /// there); `points` heights.
    pub fn profile(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64], period: f64, points: usize) -> Result<Profile, ParamError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(ParamError { parameter: "period", message: format!("{period} s is out of range; valid range is (0, 1e4] s") });
        }
        let (fluid, p) = self.solution_at(geometry, dynamics, periods, period)?;
        profile_of(&fluid, &DynamicSetup::new(geometry, dynamics), &p, period, points)
    }

    /// The scene's fields at `period` ([`crate::field`]): η(x), Z_1(z),
    /// Z_2(z) and S with and without drag, at the solution of
    /// [`Solver::solution_at`] (after [`Solver::curve`] with the same
    /// inputs, the curve's S and Rd there; reusing the cached fluid solution
    /// when `period` is one of `periods`). At a period the sweep
    /// interpolated in frequency, S and Rd are solved again on the exact
    /// fluid solution the near field needs.
    pub fn field(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64], period: f64, request: &FieldRequest) -> Result<Field, ParamError> {
        if !(period.is_finite() && period > 0.0 && period <= 1.0e4) {
            return Err(ParamError { parameter: "period", message: format!("{period} s is out of range; valid range is (0, 1e4] s") });
        }
        geometry.validate()?;
        dynamics.validate(geometry)?;
        validate_periods(periods)?;
        let omega = 2.0 * std::f64::consts::PI / period;
        let k = crate::waves::propagating_wavenumber(omega, geometry.depth, geometry.gravity);
        let (x, z) = crate::field::sample_points(geometry, k, request)?;
        let (fluid, mut p) = self.solution_at(geometry, dynamics, periods, period)?;
        let setup = DynamicSetup::new(geometry, dynamics);
        if self.fit.is_some() && periods.contains(&period) {
            // An interpolated period: the near field comes from the exact
            // fluid solution (its outer amplitudes), so S and Rd are solved
            // on that solution too (warm from the curve's Rd), and the field
            // is one solution rather than the curve's interpolated S under an
            // exact near field (they differ at the fit's 1e-8 level).
            let grid = TetherGrid::for_inset(geometry.gap(), fluid.gap_modes(), dynamics.inset);
            p = respond(&fluid, &setup, &grid, Some(p.rd));
        }
        Ok(crate::field::evaluate(&fluid, &setup, &p, x, z))
    }

    /// The cached solution at index `i` when it is exact (not interpolated).
    fn exact_cached(&self, i: usize) -> Option<FluidSolution> {
        match &self.fit {
            None => self.fluid.get(i).cloned(),
            Some(_) => None,
        }
    }

    /// The fluid planner (its problems and its wide-range frequency fit,
    /// shared by every view of this Solver: [`crate::sea`]).
    pub(crate) fn planner_mut(&mut self) -> &mut FluidPlanner {
        &mut self.planner
    }

    /// The frequency fit of the cached sweep (None: every period exact).
    pub fn frequency_fit(&self) -> Option<&FrequencyFit> {
        self.fit.as_ref()
    }

    /// Number of period-independent fluid problems (Galerkin gap sums and
    /// tail tables) built so far: one per geometry met in a row.
    pub fn problems_built(&self) -> u64 {
        self.planner.problems_built
    }

    /// Number of per-period tether tables the Solver holds for the cached
    /// sweep (0 when a long sweep on a fine grid builds them on the fly).
    pub fn cached_tether_tables(&self) -> usize {
        self.prepared.len()
    }

    /// The full responses of the last [`Solver::curve`] call.
    pub fn last_responses(&self) -> &[PointResponse] {
        &self.last
    }
}

/// One-shot curve (no caching across calls).
pub fn curve(geometry: &Geometry, dynamics: &Dynamics, periods: &[f64]) -> Result<Vec<CurvePoint>, ParamError> {
    Solver::new().curve(geometry, dynamics, periods)
}

/// One-shot hydrodynamic coefficients.
pub fn hydro(geometry: &Geometry, periods: &[f64], water_density: f64) -> Result<Vec<HydroPoint>, ParamError> {
    Solver::new().hydro(geometry, periods, water_density)
}

/// The tether deflection profiles of the solution `p` at `period` on
/// `points` heights from the seabed to the platform bottom (clamped to
/// 2..=10 000); a tether string resonance is an error naming `period`.
pub(crate) fn profile_of(fluid: &FluidSolution, setup: &DynamicSetup, p: &PointResponse, period: f64, points: usize) -> Result<Profile, ParamError> {
    let n = points.clamp(2, 10_000);
    let (h, d) = (setup.geometry.depth, setup.geometry.draft);
    let z: Vec<f64> = (0..n).map(|i| -h + (h - d) * i as f64 / (n - 1) as f64).collect();
    let (z1, z2) = match (tether_profile(fluid, setup, p, 0, &z), tether_profile(fluid, setup, p, 1, &z)) {
        (Ok(a), Ok(b)) => (a, b),
        _ => {
            return Err(ParamError { parameter: "period", message: format!("{period} s is a tether string resonance; the undamped tether has no bounded deflection there (add tether damping or pick another period)") })
        }
    };
    Ok(Profile {
        period,
        tether1: z1.iter().map(|v| v.norm()).collect(),
        tether2: z2.iter().map(|v| v.norm()).collect(),
        tether1_re: z1.iter().map(|v| v.re).collect(),
        tether2_re: z2.iter().map(|v| v.re).collect(),
        surge: p.surge.norm(),
        z,
    })
}
