//! The fluid problem of one period: scattering by the fixed body and
//! radiation by unit surge, solved by eigenfunction matching (docs/model.md).
//!
//! Conventions: time factor `e^{-iσt}`, `u = -∇φ`, `p = ρw ∂φ/∂t`,
//! `φ = (g/σ) ψ`. Scattering quantities are per unit incident amplitude A
//! (incident `φ_inc = (g/σ) A Z_1 e^{ikx}`, elevation `η_inc = -iA e^{ikx}`),
//! radiation quantities per unit surge amplitude S (`ζ = S e^{-iσt}`).
//! Forces are stored per unit water density: multiply by ρw.
//!
//! The result, [`FluidSolution`], depends only on (h, d, b, g, N, period) and
//! is what every dynamic recompute (mass, amplitude, tether, ...) reuses.
//! Besides the far field, forces and gap flow it carries the outer-region
//! modal amplitudes ([`OuterAmplitudes`], regions I and III), from which
//! [`crate::field`] samples the free surface `η = -iψ(x, 0)`: plain matching
//! keeps its N solved a_n, c_n; Galerkin projects any number of them from
//! its solved interface velocity on demand ([`FluidSolution::outer_amplitudes`]),
//! so a curve pays nothing for them.
//!
//! Three solvers produce it:
//! * [`split`]: the fast path, even/odd halves reduced to N×N systems;
//! * [`full`]: the plain 4N system of the whole body (reference path);
//! * the paper's monolithic (4N+1) system with the platform row lives in
//!   [`crate::monolithic`] because it needs the tethers.
//!
//! Elementary functions come from the `libm` crate, as in the Galerkin
//! solver ([`galerkin`], "Arithmetic"), so every target computes the same bits
//! for one period (the frequency fits' weights in [`interp`] come from
//! nalgebra's SVD, which calls the platform's hypot: within the fit's
//! tolerance, not bitwise).
//!
//! Known failure modes: plain matching converges only like N^(-4/3) at the
//! corner singularities (x = ±b, z = -d); nothing here is singular for valid
//! inputs (K_n = λ_m is handled in closed form).

pub mod full;
pub mod galerkin;
pub mod interp;
pub mod split;

use crate::params::{FluidMethod, Geometry};
use std::sync::Arc;
use crate::waves;
use num_complex::Complex64 as C64;

/// Horizontal gap-flow field `∂ψ/∂x` in region II as a modal series:
/// mode 0 is uniform (`uniform`), mode m ≥ 1 is
/// `(left[m] e^{-λ_m(x+b)} + right[m] e^{λ_m(x-b)}) Y_m(z)`, |x| ≤ b.
/// Both exponentials are ≤ 1 inside the gap, so evaluation never overflows.
#[derive(Clone, Debug, PartialEq)]
pub struct GapFlow {
    /// ∂ψ/∂x of the uniform mode (1/m · m = dimensionless ψ per m).
    pub uniform: C64,
    /// Coefficients of e^{-λ_m(x+b)} (index 0 unused, zero).
    pub left: Vec<C64>,
    /// Coefficients of e^{λ_m(x-b)} (index 0 unused, zero).
    pub right: Vec<C64>,
}

/// The decay factors e^{-λ_m (x + b)} and e^{λ_m (x − b)} of the gap modes
/// at one horizontal position x: shared by every gap flow and frequency of
/// a geometry ([`GapFlow::dpsi_dx_at`]).
#[derive(Clone, Debug)]
pub struct GapDecay {
    x: f64,
    half_width: f64,
    gap_length: f64,
    left: Vec<f64>,
    right: Vec<f64>,
}

impl GapDecay {
    /// The factors of modes 0..`modes` at x (|x| ≤ b, m).
    pub fn new(x: f64, half_width: f64, gap_length: f64, modes: usize) -> Self {
        let lam = |m: usize| waves::gap_wavenumber(m, gap_length);
        let left = (0..modes).map(|m| libm::exp(-lam(m) * (x + half_width))).collect();
        let right = (0..modes).map(|m| libm::exp(lam(m) * (x - half_width))).collect();
        GapDecay { x, half_width, gap_length, left, right }
    }

    /// Whether these are the factors [`GapDecay::new`] gives for the same arguments.
    pub fn is_for(&self, x: f64, half_width: f64, gap_length: f64, modes: usize) -> bool {
        self.x == x && self.half_width == half_width && self.gap_length == gap_length && self.left.len() == modes
    }
}

impl GapFlow {
    /// `∂ψ/∂x` modal amplitudes at horizontal position x (|x| ≤ b).
    pub fn dpsi_dx(&self, x: f64, half_width: f64, gap_length: f64) -> Vec<C64> {
        self.dpsi_dx_at(&GapDecay::new(x, half_width, gap_length, self.left.len()))
    }

    /// [`GapFlow::dpsi_dx`] at the position of `decay` (its factors
    /// recomputed when it holds fewer modes than this flow).
    pub fn dpsi_dx_at(&self, decay: &GapDecay) -> Vec<C64> {
        let n = self.left.len();
        if decay.left.len() < n {
            return self.dpsi_dx_at(&GapDecay::new(decay.x, decay.half_width, decay.gap_length, n));
        }
        let mut out = Vec::with_capacity(n);
        out.push(self.uniform);
        for m in 1..n {
            out.push(self.left[m] * decay.left[m] + self.right[m] * decay.right[m]);
        }
        out
    }
}

/// A fluid solver whose gap flow (and outer-region amplitudes) can be
/// extended to any number of modes after the solve, cheaply and without
/// re-solving (the Galerkin solver: its gap and outer amplitudes are
/// projections of the solved interface velocity).
pub trait GapSource: Send + Sync + std::fmt::Debug {
    /// Gap flows (scattering per unit A, radiation per unit S) with `modes` modes.
    fn flows(&self, modes: usize) -> (GapFlow, GapFlow);
    /// How many gap modes a tether at inset ε (m) needs.
    fn wanted_modes(&self, inset: f64) -> usize;
    /// Outer-region amplitudes with `modes` vertical modes (the propagating
    /// one included), or None when the solver cannot extend them. The
    /// propagating entries (index 0) may be left zero: the caller fills
    /// them from the solution's a_1, c_1.
    fn outer(&self, _modes: usize) -> Option<OuterAmplitudes> {
        None
    }
    /// Period-independent basis flows `g_i` (`modes` modes each, depending
    /// on the geometry and basis only) such that the gap flows of
    /// [`Self::flows`] are `Σ_i s_i g_i` (scattering) and `Σ_i r_i g_i`
    /// (radiation), with (s, r) from [`Self::basis_coefficients`]; None
    /// when the solver has no such basis. Everything linear in the gap flow
    /// (the tether tables of [`crate::platform::PreparedTethers`]) can then be
    /// built once per geometry for each g_i and combined per period.
    fn basis_flows(&self, _modes: usize) -> Option<Vec<GapFlow>> {
        None
    }
    /// This period's coefficients (s_i, r_i) of [`Self::basis_flows`].
    fn basis_coefficients(&self) -> Option<(Vec<C64>, Vec<C64>)> {
        None
    }
    /// The Galerkin interface coefficients behind this source, when it is
    /// one (frequency interpolation combines them, [`interp::combine`]).
    fn as_galerkin(&self) -> Option<&galerkin::GalerkinGapFlow> {
        None
    }
}

/// Gap modes a lean solution holds ([`FluidProblem::solve_lean`]): the
/// sweep keeps Galerkin solutions lean (their tether tables come from the
/// basis tables and the interface coefficients) and extends a copy where a
/// direct path needs the whole flow.
pub const LEAN_GAP_MODES: usize = 16;

/// Modal amplitudes of the outer regions, both problems (scattering per unit
/// A, radiation per unit S), in the vertical modes Z̃_n of [`waves`]:
/// * region I (x < -b): `ψ = A e^{ikx} + Σ_n a_n Z̃_n(z) e^{K_n(x+b)}`
///   (incident term in scattering only), with `K_1 = -ik`, so the n = 1 term
///   is the reflected wave `a_1 Z̃_1 e^{-ik(x+b)}`;
/// * region III (x > b): `ψ = Σ_n c_n Z̃_n(z) e^{-K_n(x-b)}`.
///
/// Index 0 is the propagating mode (a_1, c_1), index n ≥ 1 the evanescent
/// mode n + 1 with decay rate `wavenumbers[n]` = K_{n+1} (1/m). ψ is the
/// scaled potential (φ = (g/σ)ψ, m); the elevation is `η = -i ψ(x, 0)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OuterAmplitudes {
    /// k at index 0, then the evanescent K_n (1/m).
    pub wavenumbers: Vec<f64>,
    /// a_n of the fixed body, per unit A.
    pub scatter_left: Vec<C64>,
    /// c_n of the fixed body, per unit A.
    pub scatter_right: Vec<C64>,
    /// a_n of unit surge, per unit S.
    pub radiation_left: Vec<C64>,
    /// c_n of unit surge, per unit S.
    pub radiation_right: Vec<C64>,
}

impl OuterAmplitudes {
    /// Number of vertical modes held (propagating included).
    pub fn len(&self) -> usize {
        self.wavenumbers.len()
    }

    /// True when no mode is held.
    pub fn is_empty(&self) -> bool {
        self.wavenumbers.is_empty()
    }

    /// Z̃_n(z) for 0-based mode n (depth h, -h ≤ z ≤ 0).
    pub fn vertical_mode(&self, n: usize, z: f64, depth: f64) -> f64 {
        let kn = self.wavenumbers[n];
        if n == 0 {
            waves::cosh_over_cosh(kn, z + depth, depth)
        } else {
            libm::cos(kn * (z + depth))
        }
    }

    /// Z̃_n(z) of every held mode (depth h).
    pub fn vertical_modes_at(&self, z: f64, depth: f64) -> Vec<f64> {
        (0..self.len()).map(|n| self.vertical_mode(n, z, depth)).collect()
    }

    /// ψ(x, z) of (scattering per unit A, radiation per unit S) for |x| ≥ b,
    /// -h ≤ z ≤ 0; x = ±b gives the interface values of regions I and III.
    pub fn potential(&self, x: f64, z: f64, geometry: &Geometry) -> (C64, C64) {
        self.potential_with_modes(x, &self.vertical_modes_at(z, geometry.depth), geometry)
    }

    /// [`Self::potential`] with the Z̃_n(z) given (`modes_at_z`, from
    /// [`Self::vertical_modes_at`]), for many x at one z. Evanescent terms
    /// below e^{-39} ≈ 1e-17 of their amplitude are skipped (they decay
    /// monotonically in n), so far from the body the cost is one mode.
    pub fn potential_with_modes(&self, x: f64, modes_at_z: &[f64], geometry: &Geometry) -> (C64, C64) {
        let b = geometry.half_width;
        let zero = C64::new(0.0, 0.0);
        if self.is_empty() {
            return (zero, zero);
        }
        let k = self.wavenumbers[0];
        let left = x < 0.0;
        let dist = if left { -(x + b) } else { x - b }; // ≥ 0 outside the body
        let (sa, ra) = if left { (&self.scatter_left, &self.radiation_left) } else { (&self.scatter_right, &self.radiation_right) };
        let z1 = modes_at_z[0];
        // Outgoing propagating wave e^{ik·dist}.
        let out = waves::polar(1.0, k * dist) * z1;
        let mut s = sa[0] * out;
        let mut r = ra[0] * out;
        if left {
            s += waves::polar(z1, k * x); // incident A e^{ikx}, A = 1
        }
        for n in 1..self.len() {
            let decay = -self.wavenumbers[n] * dist;
            if decay < -39.0 {
                break;
            }
            let f = libm::exp(decay) * modes_at_z[n];
            s += sa[n] * f;
            r += ra[n] * f;
        }
        (s, r)
    }
}

/// Everything the dynamics needs from the fluid at one period.
#[derive(Clone, Debug)]
pub struct FluidSolution {
    /// Wave period T (s).
    pub period: f64,
    /// Angular frequency σ = 2π/T (rad/s).
    pub omega: f64,
    /// Propagating wavenumber k (1/m).
    pub k: f64,
    /// Group velocity c_g (m/s).
    pub group_velocity: f64,
    /// Reflected far-field amplitude a_1 of the fixed body, per unit A.
    pub scatter_reflected: C64,
    /// Transmitted far-field amplitude c_1 of the fixed body, per unit A.
    pub scatter_transmitted: C64,
    /// Radiated amplitude towards -x (a_1), per unit S.
    pub radiation_reflected: C64,
    /// Radiated amplitude towards +x (c_1), per unit S.
    pub radiation_transmitted: C64,
    /// Wave force on the fixed body per unit A, divided by ρw (m²/s² per m).
    pub excitation: C64,
    /// Wave force per unit S from radiation, divided by ρw:
    /// `F_rad/ρw = (σ² μa + iσ λr)/ρw`.
    pub radiation: C64,
    /// Gap flow of the scattering problem, per unit A.
    pub gap_scatter: GapFlow,
    /// Gap flow of the radiation problem, per unit S.
    pub gap_radiation: GapFlow,
    /// The geometry solved.
    pub geometry: Geometry,
    /// Outer-region amplitudes of both problems as solved (plain matching:
    /// its N unknowns a_n, c_n; Galerkin: the propagating mode only, the
    /// evanescent ones come from [`FluidSolution::outer_amplitudes`]).
    pub outer: OuterAmplitudes,
    /// Extension of the gap flow to more modes (None: the modes are fixed,
    /// as in plain matching where they are the N unknowns of region II).
    pub gap_source: Option<std::sync::Arc<dyn GapSource>>,
}

impl FluidSolution {
    /// Fixed-body reflection coefficient |a_1|/A.
    pub fn fixed_reflection(&self) -> f64 {
        waves::modulus(self.scatter_reflected)
    }

    /// Fixed-body transmission coefficient |c_1|/A.
    pub fn fixed_transmission(&self) -> f64 {
        waves::modulus(self.scatter_transmitted)
    }

    /// Excitation force per unit wave amplitude, F_exc/A (N/m per m of
    /// amplitude, i.e. N/m²), complex.
    pub fn excitation_force(&self, water_density: f64) -> C64 {
        self.excitation * water_density
    }

    /// Added mass μa (kg/m).
    pub fn added_mass(&self, water_density: f64) -> f64 {
        water_density * self.radiation.re / (self.omega * self.omega)
    }

    /// Radiation damping λr (N s/m²).
    pub fn radiation_damping(&self, water_density: f64) -> f64 {
        water_density * self.radiation.im / self.omega
    }

    /// Number of gap modes currently held.
    pub fn gap_modes(&self) -> usize {
        self.gap_scatter.left.len()
    }

    /// Gap modes a tether at inset ε needs (plain matching: its N).
    pub fn wanted_gap_modes(&self, inset: f64) -> usize {
        match &self.gap_source {
            Some(src) => src.wanted_modes(inset),
            None => self.gap_modes(),
        }
    }

    /// Extends (or trims) the held gap flow to `modes` modes when the solver
    /// supports it; returns whether anything changed.
    pub fn ensure_gap_modes(&mut self, modes: usize) -> bool {
        match &self.gap_source {
            Some(src) if modes != self.gap_modes() => {
                let (s, r) = src.flows(modes);
                self.gap_scatter = s;
                self.gap_radiation = r;
                true
            }
            _ => false,
        }
    }

    /// Outer-region amplitudes with up to `modes` vertical modes: projected
    /// afresh from the solved interface velocity when the solver supports
    /// it (Galerkin; exact projections, cost ≈ `modes` Bessel runs), else
    /// the solved ones ([`FluidSolution::outer`], N modes for plain
    /// matching, whatever `modes` is).
    pub fn outer_amplitudes(&self, modes: usize) -> OuterAmplitudes {
        let extended = self.gap_source.as_ref().and_then(|src| src.outer(modes.max(1)));
        match extended {
            Some(mut o) => {
                o.wavenumbers[0] = self.k;
                o.scatter_left[0] = self.scatter_reflected;
                o.scatter_right[0] = self.scatter_transmitted;
                o.radiation_left[0] = self.radiation_reflected;
                o.radiation_right[0] = self.radiation_transmitted;
                o
            }
            None => self.outer.clone(),
        }
    }

    /// Tether-flow modal amplitudes at x: `U(z) = -∂φ/∂x = Σ u_m Y_m(z)`
    /// (m/s), as (scattering per unit A, radiation per unit S).
    pub fn gap_velocity(&self, x: f64) -> (Vec<C64>, Vec<C64>) {
        let modes = self.gap_scatter.left.len().max(self.gap_radiation.left.len());
        let decay = GapDecay::new(x, self.geometry.half_width, self.geometry.gap(), modes);
        let scale = -self.geometry.gravity / self.omega;
        let s = self.gap_scatter.dpsi_dx_at(&decay).into_iter().map(|v| v * scale).collect();
        (s, self.gap_radiation_velocity(&decay))
    }

    /// The radiation part of [`FluidSolution::gap_velocity`] at the
    /// position of `decay` (per unit S, m/s per m).
    pub fn gap_radiation_velocity(&self, decay: &GapDecay) -> Vec<C64> {
        let scale = -self.geometry.gravity / self.omega;
        self.gap_radiation.dpsi_dx_at(decay).into_iter().map(|v| v * scale).collect()
    }
}

/// The period-independent part of the fluid problem of one geometry, with
/// the geometry's method: nothing for plain matching, the
/// [`galerkin::GalerkinProblem`] (gap sums, tail tables; ≈ 1 ms to build)
/// for Galerkin. Immutable once built; clones share the Galerkin problem.
#[derive(Clone, Debug)]
pub enum FluidProblem {
    /// Plain split matching: every period is solved from the geometry alone.
    Plain(Geometry),
    /// Galerkin matching: the built problem of this geometry and basis.
    Galerkin(Arc<galerkin::GalerkinProblem>),
}

impl FluidProblem {
    /// Builds the problem of `geometry` (with its method).
    pub fn new(geometry: &Geometry) -> Self {
        Self::build(geometry, &mut galerkin::GapBesselTable::default())
    }

    fn build(geometry: &Geometry, table: &mut galerkin::GapBesselTable) -> Self {
        match geometry.method {
            FluidMethod::Plain => FluidProblem::Plain(*geometry),
            FluidMethod::Galerkin { basis } => FluidProblem::Galerkin(Arc::new(galerkin::GalerkinProblem::with_table(geometry, basis, table))),
        }
    }

    /// The geometry (all of it, method included) this problem was built for.
    pub fn geometry(&self) -> &Geometry {
        match self {
            FluidProblem::Plain(g) => g,
            FluidProblem::Galerkin(p) => p.geometry(),
        }
    }

    /// Solves one period (s).
    pub fn solve(&self, period: f64) -> FluidSolution {
        match self {
            FluidProblem::Plain(g) => split::solve(g, period),
            FluidProblem::Galerkin(p) => p.solve(period),
        }
    }

    /// [`FluidProblem::solve`] with a lean gap flow where the solver can
    /// extend it later ([`FluidSolution::ensure_gap_modes`]): Galerkin holds
    /// [`LEAN_GAP_MODES`] modes (the rest of the solution is bitwise the
    /// same); plain matching is unchanged (its N modes are its unknowns).
    pub fn solve_lean(&self, period: f64) -> FluidSolution {
        match self {
            FluidProblem::Plain(g) => split::solve(g, period),
            FluidProblem::Galerkin(p) => p.solve_with_gap_modes(period, Some(LEAN_GAP_MODES)),
        }
    }
}

/// The caches of the fluid solver, owned by whoever plans the solves
/// ([`crate::sweep::Solver`] owns one; two planners never share data, like
/// RustFFT's planners): the [`FluidProblem`] of the last geometry, keyed by
/// the whole [`Geometry`] (every field, method and basis included), and the
/// geometry-independent gap-Bessel table the Galerkin problems are built
/// from, and the wide-range frequency fit of the last geometry with its
/// exact single-frequency solves ([`FluidPlanner::spectral_fit`]: the node
/// cache the sea state runs on). Results are bit-identical to [`solve`]'s;
/// only the cost differs.
#[derive(Debug, Default)]
pub struct FluidPlanner {
    last: Option<FluidProblem>,
    gap_bessel: galerkin::GapBesselTable,
    /// Number of [`FluidProblem`]s built (cache misses).
    pub problems_built: u64,
    /// The wide-range frequency fit of the last geometry ([`FluidPlanner::spectral_fit`]).
    spectral: Option<SpectralEntry>,
    /// Exact solutions of the last geometry at single frequencies
    /// ([`FluidPlanner::exact_at`]).
    single: Option<(Geometry, ExactSolutions)>,
}

/// Most single-frequency solutions an [`ExactSolutions`] keeps (the
/// harmonics of a few 60-period nonlinear views; then it starts again).
pub const EXACT_KEPT: usize = 4096;

/// Lean exact solutions of one problem at single σ, each solved once,
/// keyed by the bits of σ (at most [`EXACT_KEPT`]).
#[derive(Debug, Default)]
pub struct ExactSolutions {
    by_omega: std::collections::HashMap<u64, FluidSolution>,
}

impl ExactSolutions {
    /// The lean exact solution of `problem` at σ (rad/s), solved once
    /// (`solves` counts it).
    pub fn at(&mut self, problem: &FluidProblem, omega: f64, solves: &mut u64) -> &FluidSolution {
        if self.by_omega.len() >= EXACT_KEPT && !self.by_omega.contains_key(&omega.to_bits()) {
            self.by_omega.clear();
        }
        self.by_omega.entry(omega.to_bits()).or_insert_with(|| {
            *solves += 1;
            problem.solve_lean(2.0 * std::f64::consts::PI / omega)
        })
    }

    /// Frequencies held.
    pub fn len(&self) -> usize {
        self.by_omega.len()
    }

    /// Whether none is held.
    pub fn is_empty(&self) -> bool {
        self.by_omega.is_empty()
    }
}

/// The frequency fit of one geometry over one σ range
/// ([`interp::PanelFit`], lean node solutions), the exact solves made at
/// single frequencies of that range, and what a caller derived from them
/// (`derived`: e.g. tether tables; dropped with the fit). Kept by the
/// [`FluidPlanner`] while the geometry and the range stay.
pub struct SpectralEntry {
    /// The geometry fitted (every field).
    pub geometry: Geometry,
    /// The σ range asked for (rad/s).
    pub range: (f64, f64),
    /// The problem the nodes were solved from.
    pub problem: FluidProblem,
    /// The fit.
    pub fit: interp::PanelFit,
    /// Lean exact solutions at single σ.
    pub exact: ExactSolutions,
    /// Data a caller builds from this entry, reset with it.
    pub derived: Option<Box<dyn std::any::Any + Send>>,
}

impl std::fmt::Debug for SpectralEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpectralEntry").field("range", &self.range).field("panels", &self.fit.panels()).field("solves", &self.fit.solves()).field("exact", &self.exact.len()).finish()
    }
}

impl SpectralEntry {
    /// The lean exact solution at σ, solved once (`solves` counts it).
    pub fn exact_at(&mut self, omega: f64, solves: &mut u64) -> &FluidSolution {
        self.exact.at(&self.problem, omega, solves)
    }
}

impl FluidPlanner {
    /// The lean exact solution of `geometry` at σ (rad/s), solved once per
    /// geometry and frequency (a new geometry drops the others; `solves`
    /// counts a solve).
    pub fn exact_at(&mut self, geometry: &Geometry, omega: f64, solves: &mut u64) -> &FluidSolution {
        let problem = self.problem(geometry);
        if !matches!(&self.single, Some((g, _)) if g == geometry) {
            self.single = Some((*geometry, ExactSolutions::default()));
        }
        let (_, cache) = self.single.as_mut().expect("set above");
        cache.at(&problem, omega, solves)
    }

    /// An empty planner.
    pub fn new() -> Self {
        Self::default()
    }

    /// The problem of `geometry`, reused when the last one has the same
    /// geometry, else built (and kept).
    pub fn problem(&mut self, geometry: &Geometry) -> FluidProblem {
        if let Some(p) = &self.last {
            if p.geometry() == geometry {
                return p.clone();
            }
        }
        let p = FluidProblem::build(geometry, &mut self.gap_bessel);
        self.problems_built += 1;
        self.last = Some(p.clone());
        p
    }

    /// The fit of `geometry` over σ ∈ [lo, hi] with `opts`
    /// ([`interp::PanelFit`]), reused while the geometry and the range stay
    /// (one entry: a new geometry or range replaces it); the second value is
    /// the exact solves this call made (0 on reuse).
    pub fn spectral_fit(&mut self, geometry: &Geometry, lo: f64, hi: f64, opts: &interp::InterpOptions) -> (&mut SpectralEntry, u64) {
        let fresh = matches!(&self.spectral, Some(e) if e.geometry == *geometry && e.range == (lo, hi));
        let mut solves = 0;
        if !fresh {
            let problem = self.problem(geometry);
            let fit = interp::PanelFit::new(&problem, lo, hi, opts);
            solves = fit.solves() as u64;
            self.spectral = Some(SpectralEntry { geometry: *geometry, range: (lo, hi), problem, fit, exact: Default::default(), derived: None });
        }
        (self.spectral.as_mut().expect("set above"), solves)
    }
}

/// Solves the fluid problem of one period with the geometry's method: a pure
/// function that builds the period-independent problem for this call alone
/// (≈ 1 ms extra for Galerkin). Many periods of one geometry: build a
/// [`FluidProblem`] (or use a [`FluidPlanner`] / [`crate::sweep::Solver`]) and
/// call [`solve_with`].
pub fn solve(geometry: &Geometry, period: f64) -> FluidSolution {
    FluidProblem::new(geometry).solve(period)
}

/// Solves one period of an already built problem.
pub fn solve_with(problem: &FluidProblem, period: f64) -> FluidSolution {
    problem.solve(period)
}

/// The propagating-mode-only [`OuterAmplitudes`] of a solution's far field.
pub(crate) fn propagating_outer(k: f64, sr: C64, st: C64, rr: C64, rt: C64) -> OuterAmplitudes {
    OuterAmplitudes { wavenumbers: vec![k], scatter_left: vec![sr], scatter_right: vec![st], radiation_left: vec![rr], radiation_right: vec![rt] }
}

/// Frequency-dependent quantities common to the solvers of one period.
pub(crate) struct PeriodSetup {
    pub omega: f64,
    /// ν = σ²/g (1/m).
    pub nu: f64,
    pub modes: waves::VerticalModes,
}

impl PeriodSetup {
    pub fn new(geometry: &Geometry, period: f64) -> Self {
        let omega = 2.0 * std::f64::consts::PI / period;
        let nu = omega * omega / geometry.gravity;
        let n = geometry.modes;
        let modes = waves::VerticalModes::new(omega, geometry.depth, geometry.draft, geometry.gravity, n, n);
        PeriodSetup { omega, nu, modes }
    }

    /// Complex horizontal wavenumber K_n (K_1 = -ik).
    #[inline]
    pub fn kx(&self, n: usize) -> C64 {
        if n == 0 {
            C64::new(0.0, -self.modes.kx[0])
        } else {
            C64::new(self.modes.kx[n], 0.0)
        }
    }
}
