//! Curves over many periods, with the fluid solutions cached.
//!
//! A [`Solver`] keeps the per-period [`FluidSolution`]s of the last geometry
//! and period list. A change of anything in [`Dynamics`] re-runs only the
//! cheap platform/tether dynamics; a change of [`Geometry`] or the periods
//! re-solves the fluid problem. `fluid_solves` counts the periods actually
//! solved, so callers (the page's debug state, tests) can see the cache work.
//! The drag iteration is warm-started from the previous Rd at each period.
//! The Solver owns every cache beneath it too (a [`FluidPlanner`]: the
//! Galerkin problem of the last geometry, keyed by the whole [`Geometry`],
//! and the gap-Bessel table); nothing is shared between two Solvers, and
//! [`crate::fluid::solve`] stays a pure function.
//!
//! Output records use the CLI's JSON field names. Quantities that do not
//! exist (drag response at a tether string resonance) are `None` → `null`.

use crate::field::{Field, FieldRequest};
use crate::fluid::{FluidPlanner, FluidSolution};
use crate::params::{validate_periods, Dynamics, Geometry, ParamError};
use crate::platform::{respond, respond_prepared, tether_profile, DragOutcome, DynamicSetup, PointResponse, PreparedTethers};
use crate::tether::TetherGrid;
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

fn to_point(p: &PointResponse, a: f64) -> CurvePoint {
    let ok = p.status != DragOutcome::TetherResonance;
    let opt = |v: f64| if ok && v.is_finite() { Some(v) } else { None };
    let phase = (p.surge / num_complex::Complex64::new(0.0, -a)).arg().to_degrees();
    CurvePoint {
        period: p.period,
        omega: p.omega,
        k: p.k,
        reflection: opt(p.reflected.norm() / a),
        transmission: opt(p.transmitted.norm() / a),
        response: opt(p.surge.norm() / a),
        phase: opt(phase),
        reflection_no_drag: p.reflected_no_drag.norm() / a,
        transmission_no_drag: p.transmitted_no_drag.norm() / a,
        response_no_drag: p.surge_no_drag.norm() / a,
        rd1: opt(p.rd[0]),
        rd2: opt(p.rd[1]),
        iterations: p.iterations,
        converged: p.converged(),
        status: p.status.as_str(),
        residual: p.status.residual(),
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

/// A stateful solver that caches the fluid solutions of the last geometry.
#[derive(Default)]
pub struct Solver {
    geometry: Option<Geometry>,
    periods: Vec<f64>,
    fluid: Vec<FluidSolution>,
    grid: Option<TetherGrid>,
    warm: Vec<Option<[f64; 2]>>,
    /// The Rd before `warm` at each period (for a linear predictor).
    warm_prev: Vec<Option<[f64; 2]>>,
    /// Tether tables per period and the inset they were built for.
    prepared: Vec<PreparedTethers>,
    prepared_inset: Option<f64>,
    last: Vec<PointResponse>,
    /// The fluid problem of the last geometry and the gap-Bessel table: every
    /// cache under the fluid solutions lives here, none in a `static`.
    planner: FluidPlanner,
    /// Number of single-period fluid problems solved so far.
    pub fluid_solves: u64,
    /// Number of curve evaluations that reused the cached fluid solutions.
    pub cache_hits: u64,
    /// The sea-state solver's own fluid cache (crate::sea): solutions keyed
    /// by period for one geometry, independent of the sea state.
    sea_cache: crate::sea::SeaCache,
}

impl Solver {
    /// An empty solver.
    pub fn new() -> Self {
        Self::default()
    }

    /// Solves (or reuses) the fluid problem for `geometry` at `periods`.
    pub fn fluid(&mut self, geometry: &Geometry, periods: &[f64]) -> Result<&[FluidSolution], ParamError> {
        geometry.validate()?;
        validate_periods(periods)?;
        if self.geometry.as_ref() == Some(geometry) && self.periods == periods {
            self.cache_hits += 1;
        } else {
            let problem = self.planner.problem(geometry);
            self.fluid = periods.iter().map(|&t| problem.solve(t)).collect();
            self.fluid_solves += periods.len() as u64;
            self.geometry = Some(*geometry);
            self.periods = periods.to_vec();
            self.warm = vec![None; periods.len()];
            self.warm_prev = vec![None; periods.len()];
            self.prepared.clear();
            self.prepared_inset = None;
        }
        Ok(&self.fluid)
    }

    /// Hydrodynamic coefficients at `periods`.
    pub fn hydro(&mut self, geometry: &Geometry, periods: &[f64], water_density: f64) -> Result<Vec<HydroPoint>, ParamError> {
        if !(water_density.is_finite() && water_density > 0.0 && water_density <= 1e5) {
            return Err(ParamError { parameter: "water_density", message: format!("{water_density} kg/m³ is out of range; valid range is (0, 100000] kg/m³") });
        }
        Ok(self.fluid(geometry, periods)?.iter().map(|f| hydro_point(f, water_density)).collect())
    }

    /// The response curve at `periods`, with and without tether drag.
    pub fn curve(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64]) -> Result<Vec<CurvePoint>, ParamError> {
        geometry.validate()?;
        dynamics.validate(geometry)?;
        self.fluid(geometry, periods)?;
        let setup = DynamicSetup::new(geometry, dynamics);
        let wanted = self.fluid[0].wanted_gap_modes(dynamics.inset);
        for f in self.fluid.iter_mut() {
            f.ensure_gap_modes(wanted);
        }
        let modes = self.fluid[0].gap_modes();
        if self.grid.as_ref().map(|g| (g.length, g.modes)) != Some((geometry.gap(), modes)) {
            self.grid = Some(TetherGrid::new(geometry.gap(), modes));
            self.prepared.clear();
        }
        let grid = self.grid.as_ref().expect("grid built above");
        if self.prepared_inset != Some(dynamics.inset) || self.prepared.len() != self.fluid.len() {
            self.prepared = self.fluid.iter().map(|f| PreparedTethers::new(f, dynamics.inset, grid)).collect();
            self.prepared_inset = Some(dynamics.inset);
        }
        let mut out = Vec::with_capacity(periods.len());
        self.last.clear();
        for (i, f) in self.fluid.iter().enumerate() {
            // Warm start: the previous Rd, or the linear extrapolation of the
            // last two when the inputs move steadily (a dragged slider).
            let start = match (self.warm[i], self.warm_prev[i]) {
                (Some(a), Some(b)) => {
                    let x = [2.0 * a[0] - b[0], 2.0 * a[1] - b[1]];
                    Some(if x[0] > 0.0 && x[1] > 0.0 { x } else { a })
                }
                (a, _) => a,
            };
            let p = respond_prepared(f, &setup, grid, &self.prepared[i], start);
            if p.converged() {
                self.warm_prev[i] = self.warm[i];
                self.warm[i] = Some(p.rd);
            }
            out.push(to_point(&p, dynamics.amplitude));
            self.last.push(p);
        }
        Ok(out)
    }

    /// Tether deflection profiles at the cached period nearest `period`,
    /// after [`Solver::curve`] with the same inputs; `points` heights.
    pub fn profile(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64], period: f64, points: usize) -> Result<Profile, ParamError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(ParamError { parameter: "period", message: format!("{period} s is out of range; valid range is (0, 1e4] s") });
        }
        let mut all = periods.to_vec();
        let idx = match periods.iter().position(|&t| t == period) {
            Some(i) => i,
            None => {
                all.push(period);
                all.len() - 1
            }
        };
        geometry.validate()?;
        dynamics.validate(geometry)?;
        validate_periods(&all)?;
        // A single-period fluid solve for an off-grid period keeps the cache of
        // the curve intact.
        let mut fluid = if idx < periods.len() {
            self.fluid(geometry, periods)?;
            self.fluid[idx].clone()
        } else {
            self.fluid_solves += 1;
            self.planner.problem(geometry).solve(period)
        };
        fluid.ensure_gap_modes(fluid.wanted_gap_modes(dynamics.inset));
        let setup = DynamicSetup::new(geometry, dynamics);
        // The curve's grid when it fits (the profile is redrawn with every
        // curve on the page), else one for this solution.
        let own;
        let grid = match &self.grid {
            Some(g) if g.length == geometry.gap() && g.modes == fluid.gap_modes() => g,
            _ => {
                own = TetherGrid::new(geometry.gap(), fluid.gap_modes());
                &own
            }
        };
        let start = if idx < periods.len() { self.warm.get(idx).copied().flatten() } else { None };
        let p = respond(&fluid, &setup, grid, start);
        let n = points.clamp(2, 10_000);
        let (h, d) = (geometry.depth, geometry.draft);
        let z: Vec<f64> = (0..n).map(|i| -h + (h - d) * i as f64 / (n - 1) as f64).collect();
        let (z1, z2) = match (tether_profile(&fluid, &setup, &p, 0, &z), tether_profile(&fluid, &setup, &p, 1, &z)) {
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

    /// The scene's fields at `period` ([`crate::field`]): η(x), Z_1(z),
    /// Z_2(z) and S with and without drag. Reuses the cached fluid solution
    /// (and warm Rd) when `period` is exactly one of `periods` and the cache
    /// holds this geometry and period list (after [`Solver::curve`]); else
    /// solves that one period, leaving the cache intact.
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
        let cached = self.geometry.as_ref() == Some(geometry) && self.periods == periods && self.fluid.len() == periods.len();
        let idx = if cached { periods.iter().position(|&t| t == period) } else { None };
        let (mut fluid, start) = match idx {
            Some(i) => (self.fluid[i].clone(), self.warm.get(i).copied().flatten()),
            None => {
                self.fluid_solves += 1;
                (self.planner.problem(geometry).solve(period), None)
            }
        };
        fluid.ensure_gap_modes(fluid.wanted_gap_modes(dynamics.inset));
        let setup = DynamicSetup::new(geometry, dynamics);
        let curve_grid = matches!(&self.grid, Some(g) if g.length == geometry.gap() && g.modes == fluid.gap_modes());
        let own;
        let grid = match &self.grid {
            Some(g) if curve_grid => g,
            _ => {
                own = TetherGrid::new(geometry.gap(), fluid.gap_modes());
                &own
            }
        };
        // The curve's own path (prepared tether tables, warm Rd) when this
        // period's tables are cached for this inset and grid, so the scene's
        // S is the curve's; else the direct path.
        let tables = match idx {
            Some(i) if curve_grid && self.prepared_inset == Some(dynamics.inset) && self.prepared.len() == self.fluid.len() => self.prepared.get(i),
            _ => None,
        };
        let p = match tables {
            Some(t) => respond_prepared(&fluid, &setup, grid, t, start),
            None => respond(&fluid, &setup, grid, start),
        };
        Ok(crate::field::evaluate(&fluid, &setup, &p, x, z))
    }

    /// Number of period-independent fluid problems (Galerkin gap sums and
    /// tail tables) built so far: one per geometry met in a row.
    pub fn problems_built(&self) -> u64 {
        self.planner.problems_built
    }

    /// The full responses of the last [`Solver::curve`] call.
    pub fn last_responses(&self) -> &[PointResponse] {
        &self.last
    }
}

impl Solver {
    /// The platform in the irregular sea `sea` (JONSWAP), tether drag
    /// linearised stochastically for the whole spectrum ([`crate::sea`]);
    /// `dynamics.amplitude` is ignored. Non-empty `periods` add the sea's
    /// linearised transfer at those periods. Changing only the sea state
    /// solves no fluid problem (the sea cache's nodes depend on the geometry
    /// and the inset only).
    pub fn sea(&mut self, geometry: &Geometry, dynamics: &Dynamics, sea: &crate::sea::SeaState, periods: &[f64]) -> Result<crate::sea::SeaResponse, ParamError> {
        sea.validate()?;
        let spectrum = crate::sea::WaveSpectrum::Jonswap(crate::sea::Jonswap::new(sea, geometry.gravity));
        let echo = crate::sea::SeaEcho { hs: sea.hs, tp: sea.tp, gamma: sea.gamma, m0: spectrum.m0(), duration: sea.duration };
        self.sea_spectrum(geometry, dynamics, &spectrum, echo, periods)
    }

    /// [`Solver::sea`] for any [`crate::sea::WaveSpectrum`] (tests use a
    /// narrow Gaussian band); `echo` is reported as the sea.
    pub fn sea_spectrum(&mut self, geometry: &Geometry, dynamics: &Dynamics, spectrum: &crate::sea::WaveSpectrum, echo: crate::sea::SeaEcho, periods: &[f64]) -> Result<crate::sea::SeaResponse, ParamError> {
        geometry.validate()?;
        let mut d = *dynamics;
        d.amplitude = 1.0;
        d.validate(geometry)?;
        if !periods.is_empty() {
            validate_periods(periods)?;
        }
        crate::sea::solve(&mut self.sea_cache, &mut self.planner, &mut self.fluid_solves, geometry, &d, spectrum, echo, periods)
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
