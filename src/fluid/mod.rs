//! The fluid problem of one period: scattering by the fixed body and
//! radiation by unit surge, solved by eigenfunction matching (MODEL.md).
//!
//! Conventions: time factor `e^{-iσt}`, `u = -∇φ`, `p = ρw ∂φ/∂t`,
//! `φ = (g/σ) ψ`. Scattering quantities are per unit incident amplitude A
//! (incident `φ_inc = (g/σ) A Z_1 e^{ikx}`, elevation `η_inc = -iA e^{ikx}`),
//! radiation quantities per unit surge amplitude S (`ζ = S e^{-iσt}`).
//! Forces are stored per unit water density: multiply by ρw.
//!
//! The result, [`FluidSolution`], depends only on (h, d, b, g, N, period) and
//! is what every dynamic recompute (mass, amplitude, tether, ...) reuses.
//!
//! Three solvers produce it:
//! * [`split`]: the fast path, even/odd halves reduced to N×N systems;
//! * [`full`]: the plain 4N system of the whole body (reference path);
//! * the paper's monolithic (4N+1) system with the platform row lives in
//!   [`crate::monolithic`] because it needs the tethers.
//!
//! Known failure modes: plain matching converges only like N^(-4/3) at the
//! corner singularities (x = ±b, z = -d); nothing here is singular for valid
//! inputs (K_n = λ_m is handled in closed form).

pub mod full;
pub mod galerkin;
pub mod split;

use crate::params::Geometry;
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

impl GapFlow {
    /// `∂ψ/∂x` modal amplitudes at horizontal position x (|x| ≤ b).
    pub fn dpsi_dx(&self, x: f64, half_width: f64, gap_length: f64) -> Vec<C64> {
        let n = self.left.len();
        let mut out = Vec::with_capacity(n);
        out.push(self.uniform);
        for m in 1..n {
            let lam = waves::gap_wavenumber(m, gap_length);
            let el = (-lam * (x + half_width)).exp();
            let er = (lam * (x - half_width)).exp();
            out.push(self.left[m] * el + self.right[m] * er);
        }
        out
    }
}

/// A fluid solver whose gap flow can be extended to any number of gap modes
/// after the solve, cheaply and without re-solving (the Galerkin solver: its
/// gap amplitudes are projections of the solved interface velocity).
pub trait GapSource: Send + Sync + std::fmt::Debug {
    /// Gap flows (scattering per unit A, radiation per unit S) with `modes` modes.
    fn flows(&self, modes: usize) -> (GapFlow, GapFlow);
    /// How many gap modes a tether at inset ε (m) needs.
    fn wanted_modes(&self, inset: f64) -> usize;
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
    /// Extension of the gap flow to more modes (None: the modes are fixed,
    /// as in plain matching where they are the N unknowns of region II).
    pub gap_source: Option<std::sync::Arc<dyn GapSource>>,
}

impl FluidSolution {
    /// Fixed-body reflection coefficient |a_1|/A.
    pub fn fixed_reflection(&self) -> f64 {
        self.scatter_reflected.norm()
    }

    /// Fixed-body transmission coefficient |c_1|/A.
    pub fn fixed_transmission(&self) -> f64 {
        self.scatter_transmitted.norm()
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

    /// Tether-flow modal amplitudes at x: `U(z) = -∂φ/∂x = Σ u_m Y_m(z)`
    /// (m/s), as (scattering per unit A, radiation per unit S).
    pub fn gap_velocity(&self, x: f64) -> (Vec<C64>, Vec<C64>) {
        let b = self.geometry.half_width;
        let l = self.geometry.gap();
        let scale = -self.geometry.gravity / self.omega;
        let s = self.gap_scatter.dpsi_dx(x, b, l).into_iter().map(|v| v * scale).collect();
        let r = self.gap_radiation.dpsi_dx(x, b, l).into_iter().map(|v| v * scale).collect();
        (s, r)
    }
}

/// Solves the fluid problem of one period with the geometry's method.
pub fn solve(geometry: &Geometry, period: f64) -> FluidSolution {
    match geometry.method {
        crate::params::FluidMethod::Plain => split::solve(geometry, period),
        crate::params::FluidMethod::Galerkin { basis } => galerkin::solve(geometry, basis, period),
    }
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
