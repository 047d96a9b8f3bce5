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

use crate::field::{Field, FieldRequest};
use crate::fluid::interp::{FrequencyFit, InterpOptions};
use crate::fluid::{FluidPlanner, FluidSolution};
use crate::params::FluidMethod;
use crate::tether::prepared::PreparedFlow;
use crate::params::{validate_periods, Dynamics, Geometry, ParamError};
use crate::platform::{respond, respond_prepared, respond_prepared_warm, tether_profile, DragOutcome, DynamicSetup, PointResponse, PreparedTethers};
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
/// 0.68-0.71 of the exact sweep's on the smooth tether grid, 0.75-0.87 on
/// the former one, examples/interp_timing.rs); shorter ones
/// are solved exactly. Plain matching is never interpolated by `Auto`: its
/// solves are cheap enough that the fit costs more than it saves (measured
/// 1.33-1.45x the exact plain curve at 200 periods).
pub const INTERP_MIN_PERIODS: usize = 100;

/// Largest number of f64 held by a sweep's cached tether tables (64 MB);
/// longer sweeps, or finer grids, build each period's tables on the fly
/// (no cache: a dynamics-only change then rebuilds them).
const TABLE_CACHE_F64: usize = 8_000_000;

/// Σ c_j tables[j] (every table field is linear in the gap flow).
fn combine_tables(tables: &[PreparedTethers], w: &[(usize, f64)]) -> PreparedTethers {
    let mix = |pick: &dyn Fn(&PreparedTethers) -> &PreparedFlow| -> PreparedFlow {
        let first = pick(&tables[w[0].0]);
        let zero = num_complex::Complex64::new(0.0, 0.0);
        let mut out = PreparedFlow {
            low: vec![zero; first.low.len()],
            nodes: [vec![0.0; first.nodes[0].len()], vec![0.0; first.nodes[1].len()]],
            tail_nodes: [vec![0.0; first.tail_nodes[0].len()], vec![0.0; first.tail_nodes[1].len()]],
            tail_bottom: [zero; crate::tether::prepared::TAIL_TERMS],
            tail_top: [zero; crate::tether::prepared::TAIL_TERMS],
            first_tail_lambda2: first.first_tail_lambda2,
        };
        for &(j, c) in w {
            let f = pick(&tables[j]);
            for (o, v) in out.low.iter_mut().zip(&f.low) {
                *o += v * c;
            }
            for r in 0..2 {
                for (o, v) in out.nodes[r].iter_mut().zip(&f.nodes[r]) {
                    *o += v * c;
                }
                for (o, v) in out.tail_nodes[r].iter_mut().zip(&f.tail_nodes[r]) {
                    *o += v * c;
                }
            }
            for p in 0..crate::tether::prepared::TAIL_TERMS {
                out.tail_bottom[p] += f.tail_bottom[p] * c;
                out.tail_top[p] += f.tail_top[p] * c;
            }
        }
        out
    };
    let rad = mix(&|t| &t.flows[0][1]);
    let shared = tables.iter().all(|t| t.flows[0][1].nodes == t.flows[1][1].nodes && t.flows[0][1].low == t.flows[1][1].low);
    let rad2 = if shared { rad.clone() } else { mix(&|t| &t.flows[1][1]) };
    PreparedTethers { flows: [[mix(&|t| &t.flows[0][0]), rad], [mix(&|t| &t.flows[1][0]), rad2]] }
}

/// Σ_i c_i tables[i] with complex c_i (zero terms skipped).
fn mix_flows(tables: &[PreparedFlow], c: &[num_complex::Complex64]) -> PreparedFlow {
    use crate::tether::prepared::TAIL_TERMS;
    let first = &tables[0];
    let zero = num_complex::Complex64::new(0.0, 0.0);
    let mut out = PreparedFlow {
        low: vec![zero; first.low.len()],
        nodes: [vec![0.0; first.nodes[0].len()], vec![0.0; first.nodes[1].len()]],
        tail_nodes: [vec![0.0; first.tail_nodes[0].len()], vec![0.0; first.tail_nodes[1].len()]],
        tail_bottom: [zero; TAIL_TERMS],
        tail_top: [zero; TAIL_TERMS],
        first_tail_lambda2: first.first_tail_lambda2,
    };
    for (f, &w) in tables.iter().zip(c) {
        if w == zero {
            continue;
        }
        for (o, v) in out.low.iter_mut().zip(&f.low) {
            *o += v * w;
        }
        for (src, dst) in [(&f.nodes, &mut out.nodes), (&f.tail_nodes, &mut out.tail_nodes)] {
            let [dr, di] = dst;
            for (((r, i), x), y) in dr.iter_mut().zip(di.iter_mut()).zip(&src[0]).zip(&src[1]) {
                *r += w.re * x - w.im * y;
                *i += w.re * y + w.im * x;
            }
        }
        for p in 0..TAIL_TERMS {
            out.tail_bottom[p] += f.tail_bottom[p] * w;
            out.tail_top[p] += f.tail_top[p] * w;
        }
    }
    out
}

/// a + sign·b for tables on the same grid (sign ±1).
fn add_flows(a: &PreparedFlow, b: &PreparedFlow, sign: f64) -> PreparedFlow {
    let mut out = a.clone();
    for (o, v) in out.low.iter_mut().zip(&b.low) {
        *o += v * sign;
    }
    for r in 0..2 {
        for (o, v) in out.nodes[r].iter_mut().zip(&b.nodes[r]) {
            *o += v * sign;
        }
        for (o, v) in out.tail_nodes[r].iter_mut().zip(&b.tail_nodes[r]) {
            *o += v * sign;
        }
    }
    for p in 0..crate::tether::prepared::TAIL_TERMS {
        out.tail_bottom[p] += b.tail_bottom[p] * sign;
        out.tail_top[p] += b.tail_top[p] * sign;
    }
    out
}

/// -t (bitwise: tabulation is linear and rounding is symmetric).
fn negated(t: &PreparedFlow) -> PreparedFlow {
    let mut out = t.clone();
    out.low.iter_mut().for_each(|v| *v = -*v);
    for r in 0..2 {
        out.nodes[r].iter_mut().for_each(|v| *v = -*v);
        out.tail_nodes[r].iter_mut().for_each(|v| *v = -*v);
    }
    out.tail_bottom.iter_mut().chain(out.tail_top.iter_mut()).for_each(|v| *v = -*v);
    out
}

/// Tether tables of each basis flow of a Galerkin geometry
/// ([`crate::fluid::GapSource::basis_flows`]) at both tethers; per period
/// the tables are Σ (-g/σ) s_i (table i), radiation likewise with r_i.
///
/// The tethers sit symmetrically (x = ∓(b - ε)) and each basis flow is even
/// or odd in x, so its ∂ψ/∂x modes at the second tether are bitwise ± those
/// at the first (checked, `signs`): the second tether's basis tables are
/// then ± the first's, and per period the flows are P ± Q with P (Q) the
/// mix over the basis flows of sign + (-): one pass over the basis tables
/// for both tethers instead of two.
struct BasisTables {
    /// [tether][basis function].
    tables: [Vec<PreparedFlow>; 2],
    /// Whether the radiation tables agree bitwise at both tethers.
    radiation_shared: bool,
    /// Sign of each basis flow's tables at the second tether against the
    /// first, when every one is ±1 bitwise.
    signs: Option<Vec<f64>>,
}

impl BasisTables {
    fn new(f: &FluidSolution, inset: f64, grid: &TetherGrid) -> Option<Self> {
        let basis = f.gap_source.as_ref()?.basis_flows(f.gap_modes())?;
        let (b, l) = (f.geometry.half_width, f.geometry.gap());
        let d1: Vec<Vec<num_complex::Complex64>> = basis.iter().map(|g| g.dpsi_dx(-b + inset, b, l)).collect();
        let d2: Vec<Vec<num_complex::Complex64>> = basis.iter().map(|g| g.dpsi_dx(b - inset, b, l)).collect();
        let signs: Option<Vec<f64>> = d1
            .iter()
            .zip(&d2)
            .map(|(p, q)| {
                if p == q {
                    Some(1.0)
                } else if p.iter().zip(q).all(|(x, y)| *x == -*y) {
                    Some(-1.0)
                } else {
                    None
                }
            })
            .collect();
        let t1: Vec<PreparedFlow> = d1.iter().map(|u| PreparedFlow::new(grid, u)).collect();
        let t2: Vec<PreparedFlow> = match &signs {
            Some(sg) => t1.iter().zip(sg).map(|(t, &s)| if s > 0.0 { t.clone() } else { negated(t) }).collect(),
            None => d2.iter().map(|u| PreparedFlow::new(grid, u)).collect(),
        };
        let tables = [t1, t2];
        let (_, r) = f.gap_source.as_ref()?.basis_coefficients()?;
        let radiation_shared = tables[0].iter().zip(&tables[1]).zip(&r).all(|((p, q), c)| c.norm() == 0.0 || (p.nodes == q.nodes && p.tail_nodes == q.tail_nodes && p.low == q.low));
        Some(BasisTables { tables, radiation_shared, signs })
    }

    /// Both tethers' flows for coefficients `c` (see the type's header).
    fn pair(&self, c: &[num_complex::Complex64], shared: bool) -> (PreparedFlow, PreparedFlow) {
        let zero = num_complex::Complex64::new(0.0, 0.0);
        match &self.signs {
            Some(sg) if !shared => {
                let plus: Vec<_> = c.iter().zip(sg).map(|(&v, &s)| if s > 0.0 { v } else { zero }).collect();
                let minus: Vec<_> = c.iter().zip(sg).map(|(&v, &s)| if s < 0.0 { v } else { zero }).collect();
                let (any_p, any_m) = (plus.iter().any(|v| *v != zero), minus.iter().any(|v| *v != zero));
                match (any_p, any_m) {
                    (_, false) => {
                        let p = mix_flows(&self.tables[0], &plus);
                        (p.clone(), p)
                    }
                    (false, true) => {
                        let q = mix_flows(&self.tables[0], &minus);
                        let n = negated(&q);
                        (q, n)
                    }
                    (true, true) => {
                        let p = mix_flows(&self.tables[0], &plus);
                        let q = mix_flows(&self.tables[0], &minus);
                        (add_flows(&p, &q, 1.0), add_flows(&p, &q, -1.0))
                    }
                }
            }
            _ => {
                let one = mix_flows(&self.tables[0], c);
                let two = if shared { one.clone() } else { mix_flows(&self.tables[1], c) };
                (one, two)
            }
        }
    }

    fn tethers(&self, f: &FluidSolution) -> Option<PreparedTethers> {
        let (s, r) = f.gap_source.as_ref()?.basis_coefficients()?;
        let scale = -f.geometry.gravity / f.omega;
        let s: Vec<_> = s.iter().map(|c| c * scale).collect();
        let r: Vec<_> = r.iter().map(|c| c * scale).collect();
        let (rad1, rad2) = self.pair(&r, self.radiation_shared);
        let (sc1, sc2) = self.pair(&s, false);
        Some(PreparedTethers { flows: [[sc1, rad1], [sc2, rad2]] })
    }
}

/// Tether tables of every solution in `fluid`: from the Galerkin basis
/// tables when the solutions have them (built once, combined per solution),
/// else tabulated per solution.
fn tether_tables(fluid: &[FluidSolution], inset: f64, grid: &TetherGrid) -> Vec<PreparedTethers> {
    let basis = fluid.first().and_then(|f| BasisTables::new(f, inset, grid));
    fluid.iter().map(|f| basis.as_ref().and_then(|t| t.tethers(f)).unwrap_or_else(|| PreparedTethers::new(f, inset, grid))).collect()
}

fn table_len(t: &PreparedTethers) -> usize {
    t.flows.iter().flatten().map(|f| 2 * f.nodes[0].len() + 2 * f.tail_nodes[0].len() + 2 * f.low.len()).sum()
}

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
        crate::inputs::field("water_density").expect("FIELDS has a row `water_density`").check(water_density)?;
        self.fluid_lean(geometry, periods)?;
        Ok(self.fluid.iter().map(|f| hydro_point(f, water_density)).collect())
    }

    /// The response curve at `periods`, with and without tether drag.
    pub fn curve(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64]) -> Result<Vec<CurvePoint>, ParamError> {
        geometry.validate()?;
        dynamics.validate(geometry)?;
        self.fluid_lean(geometry, periods)?;
        let setup = DynamicSetup::new(geometry, dynamics);
        // Interpolated Galerkin solutions carry their combined interface
        // coefficients (a gap source), so they take the exact path below:
        // tables from the basis tables.
        let node_tables = self.fit.is_some() && self.fluid[0].gap_source.is_none();
        // Galerkin (exact or interpolated): the solutions stay lean; the
        // first one holds the wanted modes (the basis tables and the grid
        // are sized by it), the others are extended only where a direct
        // path needs them (respond_prepared_warm).
        let lean = self.fluid[0].gap_source.is_some();
        if let (Some(fit), true) = (&mut self.fit, node_tables) {
            // Extend the nodes, then interpolate again (the weights stay).
            let wanted = fit.nodes[0].wanted_gap_modes(dynamics.inset);
            if fit.nodes[0].gap_modes() != wanted {
                for f in fit.nodes.iter_mut() {
                    f.ensure_gap_modes(wanted);
                }
                self.fluid = self.fluid.iter().zip(&self.weights).map(|(f, w)| crate::fluid::interp::combine(&fit.nodes, w, f.period, f.omega)).collect();
                self.prepared.clear();
                self.node_prepared.clear();
            }
        } else if lean {
            let wanted = self.fluid[0].wanted_gap_modes(dynamics.inset);
            self.fluid[0].ensure_gap_modes(wanted);
            self.full_modes = wanted;
        } else {
            let wanted = self.fluid[0].wanted_gap_modes(dynamics.inset);
            for f in self.fluid.iter_mut() {
                f.ensure_gap_modes(wanted);
            }
        }
        let modes = self.fluid[0].gap_modes();
        if !self.grid.as_ref().is_some_and(|g| g.fits(geometry.gap(), modes, dynamics.inset)) {
            self.grid = Some(TetherGrid::for_inset(geometry.gap(), modes, dynamics.inset));
            self.prepared.clear();
            self.node_prepared.clear();
        }
        let grid = self.grid.as_ref().expect("grid built above");
        // Interpolated sweeps: tables at the nodes, combined per period (and
        // cached while they fit in TABLE_CACHE_F64).
        let mut on_the_fly = false;
        // Some(basis) when the exact path builds each period's tables in the
        // loop (the sweep's tables would pass TABLE_CACHE_F64).
        let mut fly_basis: Option<Option<BasisTables>> = None;
        if let (Some(fit), true) = (&self.fit, node_tables) {
            if self.prepared_inset != Some(dynamics.inset) || self.node_prepared.len() != fit.nodes.len() {
                self.node_prepared = tether_tables(&fit.nodes, dynamics.inset, grid);
                self.prepared.clear();
                self.prepared_inset = Some(dynamics.inset);
            }
            on_the_fly = table_len(&self.node_prepared[0]) * self.fluid.len() > TABLE_CACHE_F64;
            if !on_the_fly && self.prepared.len() != self.fluid.len() {
                self.prepared = self.weights.iter().map(|w| combine_tables(&self.node_prepared, w)).collect();
            }
        } else if self.prepared_inset != Some(dynamics.inset) || self.prepared.len() != self.fluid.len() {
            // Galerkin: tables of the basis flows once, combined per period
            // (the same tables to rounding: they are linear in the flow).
            // Past TABLE_CACHE_F64 for the whole sweep (long sweeps on fine
            // grids: a capped-mode grid has up to ~6600 nodes, ~2 MB of
            // tables per period) no per-period table is kept: each period's
            // is built from the basis (or directly) in the loop below.
            self.prepared.clear();
            self.prepared_inset = None;
            let basis = self.fluid.first().and_then(|f| BasisTables::new(f, dynamics.inset, grid));
            let first = basis.as_ref().and_then(|t| t.tethers(&self.fluid[0])).unwrap_or_else(|| PreparedTethers::new(&self.fluid[0], dynamics.inset, grid));
            if table_len(&first) * self.fluid.len() > TABLE_CACHE_F64 {
                fly_basis = Some(basis);
            } else {
                self.prepared = std::iter::once(first).chain(self.fluid[1..].iter().map(|f| basis.as_ref().and_then(|t| t.tethers(f)).unwrap_or_else(|| PreparedTethers::new(f, dynamics.inset, grid)))).collect();
                self.prepared_inset = Some(dynamics.inset);
            }
        }
        let gap_truncated = self.fluid[0].gap_source.is_some() && !crate::fluid::galerkin::gap_series_converged(geometry.gap(), dynamics.inset);
        let mut out = Vec::with_capacity(periods.len());
        self.last.clear();
        for (i, f) in self.fluid.iter().enumerate() {
            // Warm start: the previous Rd, extrapolated along the inputs'
            // line when they move on one (a dragged slider).
            let start = self.warm[i].predict(dynamics);
            let fly;
            let tables = if on_the_fly {
                fly = combine_tables(&self.node_prepared, &self.weights[i]);
                &fly
            } else if let Some(basis) = &fly_basis {
                fly = basis.as_ref().and_then(|t| t.tethers(f)).unwrap_or_else(|| PreparedTethers::new(f, dynamics.inset, grid));
                &fly
            } else {
                &self.prepared[i]
            };
            let p = respond_prepared_warm(f, modes, &setup, grid, tables, start, self.warm[i].jacobian);
            if p.converged() {
                self.warm[i].record(dynamics, p.rd, p.jacobian);
            }
            out.push(to_point(&p, dynamics.amplitude, gap_truncated));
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
            self.fluid_lean(geometry, periods)?;
            match self.exact_cached(idx) {
                Some(f) => f,
                None => {
                    // An interpolated period: its own exact solve.
                    self.fluid_solves += 1;
                    self.planner.problem(geometry).solve(period)
                }
            }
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
            Some(g) if g.fits(geometry.gap(), fluid.gap_modes(), dynamics.inset) => g,
            _ => {
                own = TetherGrid::for_inset(geometry.gap(), fluid.gap_modes(), dynamics.inset);
                &own
            }
        };
        let start = if idx < periods.len() { self.warm.get(idx).and_then(WarmStart::last) } else { None };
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
        // An interpolated period is solved exactly (its near field needs the
        // solver's outer amplitudes), warm-started from the curve's Rd.
        let exact = idx.and_then(|i| self.exact_cached(i));
        let (mut fluid, start) = match (idx, exact) {
            (Some(i), Some(f)) => (f, self.warm.get(i).and_then(WarmStart::last)),
            (Some(i), None) => {
                self.fluid_solves += 1;
                (self.planner.problem(geometry).solve(period), self.warm.get(i).and_then(WarmStart::last))
            }
            (None, _) => {
                self.fluid_solves += 1;
                (self.planner.problem(geometry).solve(period), None)
            }
        };
        fluid.ensure_gap_modes(fluid.wanted_gap_modes(dynamics.inset));
        let setup = DynamicSetup::new(geometry, dynamics);
        let curve_grid = matches!(&self.grid, Some(g) if g.fits(geometry.gap(), fluid.gap_modes(), dynamics.inset));
        let own;
        let grid = match &self.grid {
            Some(g) if curve_grid => g,
            _ => {
                own = TetherGrid::for_inset(geometry.gap(), fluid.gap_modes(), dynamics.inset);
                &own
            }
        };
        // The curve's own path (prepared tether tables, warm Rd) when this
        // period's tables are cached for this inset and grid, so the scene's
        // S is the curve's; else the direct path.
        let tables = match idx {
            Some(i) if self.fit.is_none() && curve_grid && self.prepared_inset == Some(dynamics.inset) && self.prepared.len() == self.fluid.len() => self.prepared.get(i),
            _ => None,
        };
        let p = match tables {
            Some(t) => respond_prepared(&fluid, &setup, grid, t, start),
            None => respond(&fluid, &setup, grid, start),
        };
        Ok(crate::field::evaluate(&fluid, &setup, &p, x, z))
    }

    /// The cached solution at index `i` when it is exact (not interpolated).
    fn exact_cached(&self, i: usize) -> Option<FluidSolution> {
        match &self.fit {
            None => self.fluid.get(i).cloned(),
            Some(_) => None,
        }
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
        self.sea_spectrum(geometry, dynamics, &spectrum, echo, periods, crate::sea::QUADRATURE_TOLERANCE)
    }

    /// [`Solver::sea`] for any [`crate::sea::WaveSpectrum`] (tests use a
    /// narrow Gaussian band); `echo` is reported as the sea, `tolerance` is
    /// the relative quadrature tolerance on m0 and m2.
    pub fn sea_spectrum(&mut self, geometry: &Geometry, dynamics: &Dynamics, spectrum: &crate::sea::WaveSpectrum, echo: crate::sea::SeaEcho, periods: &[f64], tolerance: f64) -> Result<crate::sea::SeaResponse, ParamError> {
        geometry.validate()?;
        let mut d = *dynamics;
        d.amplitude = 1.0;
        d.validate(geometry)?;
        if !periods.is_empty() {
            validate_periods(periods)?;
        }
        crate::sea::solve(&mut self.sea_cache, &mut self.planner, &mut self.fluid_solves, geometry, &d, spectrum, echo, periods, tolerance)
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
