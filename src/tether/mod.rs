//! Pretensioned elastic tethers as taut strings under linearised Morison loads.
//!
//! Conventions: time factor `e^{-iσt}`; s = z + h ∈ [0, ℓ] is height above the
//! seabed; the tether deflection is `χ(z,t) = Re[Z(z) e^{-iσt}]` (m); the flow
//! at the tether is `U(z) = Σ u_m Y_m(z)` (m/s), Y_m = cos λ_m s.
//!
//! String equation (docs/model.md §5.1, paper eq 47 corrected):
//! `T* Z'' + (σ² m_e + iσ c) Z = -f U`, `c = C + ρw D σ Rd`,
//! `f = ρw D σ (Rd - i(π/4) D Cm)`, with `Z(-h) = 0`, `Z(-d) = S`.
//! Closed form: `Z = Σ α_m Y_m + B1 sinh(a s) + B2 sinh(a(ℓ - s))` with
//! `a² = -(σ² m_e + iσ c)/T*`, `α_m = f u_m / (T*(λ_m² + a²))`. The sinh
//! ratios are evaluated as exponentials with Re a ≥ 0 so nothing overflows.
//!
//! Load passed to the platform (eqs 40-42):
//! `F_d = ∫ [f U + ρw D σ² ((π/4) D (Cm-1) + i Rd) Z] dz`
//! `    = f u_1 ℓ + ρw D σ² (…) [α_1 ℓ + (S - Z_p(ℓ) - Z_p(0)) tanh(aℓ/2)/a]`.
//!
//! Lorentz equivalent linearisation (eq 41):
//! `Rd = (4 Cd/(3πσ)) ∫|V|³ dz / ∫|V|² dz`, `V = U + iσ Z` (relative velocity),
//! integrated by composite Gauss–Legendre (8 points per panel) on a grid
//! chosen from ℓ, the gap-mode count N and the inset ε
//! ([`TetherGrid::for_inset`]), refined after convergence where it does not
//! resolve the end layers of the homogeneous solution (`e^{-a s}`,
//! `e^{-a(ℓ-s)}`, width 1/|a|: stiff, heavily damped or long tethers) with
//! the error model of [`LAYER_STEP`] (`platform::layer_grid`).
//!
//! Error model of the quadrature (docs/model.md §11.5; target: Rd within
//! 1e-9 relative of a dense reference). The flow at the tether is the gap
//! series Σ_{m<N} u_m cos λ_m s, band-limited to λ_max = (N−1)π/ℓ; its
//! modes decay as e^{-λ_m ε} from the platform's corner, so wherever the
//! incident flow varies on a scale 1/k (deep water, short periods) the flow
//! at the tether varies on the larger of 1/k and ε, and only within that
//! distance of the top. Four rules:
//! (1) converged series (λ_N ε ≥ [`SMOOTH_TAIL_PHASE`] = 20, Galerkin's
//! default below its 1200-mode cap): V is analytic along the tether except
//! near the corner at distance ε from s = ℓ, so [`TetherGrid::smooth`]: 2
//! equal panels, the top one halved down to ε (each panel at least its own
//! length from the corner, ρ ≥ 5.8; an e^{k(s-ℓ)} profile weighs e^{-3kδ}
//! on a panel at distance δ, so no k-dependent rule is needed); 8 nodes per panel, 16–80 before any
//! end-layer refinement (72 in the base case).
//! (2) truncated series (plain matching; Galerkin at the cap): the
//! truncation ripple at λ_max of relative size r = e^{-λ_max ε} along the
//! whole tether, [`TetherGrid::ripple`]: λ_max h ≤ 2(τ/(2e-18 r))^{1/16},
//! τ = [`RIPPLE_TOLERANCE`] (3.41 at r = 1); where that grid's full mode
//! table would pass [`MAX_TABLE_ENTRIES`], the table's own step if it is
//! within [`RIPPLE_ACCEPT_STEP`] (N = 1200, r = 1: λ_max h = 4.57), else
//! the rule's grid with the higher mode rows evaluated on the fly (plain
//! matching above about 1200 modes).
//! (3) the end layers: [`LAYER_STEP`] (|a| h ≤ 0.5 near the ends).
//! (4) branch points of |V|³ at the complex zeros of |V|² (near-zeros of
//! V): adaptive per panel ([`LorentzSums`]).
//! Measured by tests/quadrature.rs (34 cases: ε from 1e-3 b to 0.99 b,
//! Galerkin smooth and at the cap, plain N = 15..100, 1200 and 2000,
//! T = 0.8 to 60 s, h = 2 m to 3 km): all within 1e-9, worst 5.7e-10.
//! Plain N = 2000 at ε = 1e-3 b (13 520 nodes, rows past 591 on the fly):
//! 4.8e-13, where stopping at the table left 2.3e-6.
//!
//! Failure mode: a string resonance (undamped, `sinh aℓ = 0` or
//! `λ_m² + a² = 0`) has no bounded solution; it is reported as
//! [`TetherError::StringResonance`], never divided by zero.

mod grid;
mod lorentz;
pub mod prepared;
mod rows;
pub mod tables;

pub use grid::{gauss_legendre, TetherGrid, FEW_MODES_STEP, GAUSS_ORDER, GRADED_ABOVE, LAYER_STEP, MAX_PANELS, MAX_TABLE_ENTRIES, MAX_WORK_ENTRIES, MIN_PANELS, RIPPLE_ACCEPT_STEP, RIPPLE_STEP, RIPPLE_TOLERANCE, SMOOTH_COARSE, SMOOTH_TAIL_PHASE};
pub use rows::{ModeRows, COS_RESYNC};
pub use lorentz::{LorentzSums, KINK_DEPTH, KINK_TOLERANCE, SKIP_VARIATION};

use crate::params::{Dynamics, Geometry, Mooring};
use crate::waves;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Why a tether could not be solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TetherError {
    /// Undamped string resonance at this frequency (rad/s).
    StringResonance {
        /// Angular frequency σ (rad/s).
        omega: f64,
    },
}

impl std::fmt::Display for TetherError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TetherError::StringResonance { omega } => write!(
                f,
                "tether string resonance at σ = {omega} rad/s (T = {} s): the undamped string has no bounded response; add tether damping or change the period",
                2.0 * PI / omega
            ),
        }
    }
}

/// `e^z - 1` without cancellation for small |z|.
pub fn expm1c(z: C64) -> C64 {
    let (s, c) = z.im.sin_cos();
    let h = (0.5 * z.im).sin();
    C64::new(z.re.exp_m1() * c - 2.0 * h * h, z.re.exp() * s)
}

/// Tether constants that do not depend on frequency.
#[derive(Clone, Copy, Debug)]
pub struct TetherModel {
    /// Pretension T* (N).
    pub pretension: f64,
    /// m_e = ρt At + ρw At (Cm - 1) (kg/m).
    pub effective_mass: f64,
    /// Diameter D (m).
    pub diameter: f64,
    /// Cd.
    pub cd: f64,
    /// Cm.
    pub cm: f64,
    /// Structural damping C (N s/m²).
    pub damping: f64,
    /// Water density ρw (kg/m³).
    pub water_density: f64,
    /// Length ℓ = h - d (m).
    pub length: f64,
}

impl TetherModel {
    /// Collects the constants from validated inputs.
    pub fn new(geometry: &Geometry, dynamics: &Dynamics, mooring: &Mooring) -> Self {
        TetherModel {
            pretension: mooring.pretension,
            effective_mass: mooring.effective_mass,
            diameter: dynamics.diameter,
            cd: dynamics.cd,
            cm: dynamics.cm,
            damping: dynamics.damping,
            water_density: dynamics.water_density,
            length: geometry.gap(),
        }
    }
}

/// The string's transfer from (flow modes, top motion) to deflection and
/// load, at one frequency and one drag coefficient Rd. Linear in (u, S).
#[derive(Clone, Debug)]
pub struct StringResponse {
    /// σ (rad/s).
    pub omega: f64,
    /// Rd (m).
    pub rd: f64,
    /// a with Re a ≥ 0 (1/m).
    pub a: C64,
    /// f = ρw D σ (Rd - i(π/4) D Cm) (kg/m² ... N s/m² per m/s).
    pub forcing: C64,
    /// 1/(T*(λ_m² + a²)) per mode.
    pub modal_gain: Vec<C64>,
    /// ρw D σ² ((π/4) D (Cm-1) + i Rd): load per unit deflection (N/m²).
    pub deflection_load: C64,
    /// tanh(aℓ/2)/a (m).
    pub half_tanh: C64,
    /// 1 - e^{-2aℓ} (nonzero away from resonance).
    pub denom: C64,
    length: f64,
}

/// A solved tether: particular amplitudes and homogeneous coefficients.
#[derive(Clone, Debug)]
pub struct Deflection {
    /// α_m (m).
    pub alpha: Vec<C64>,
    /// Top displacement S (m).
    pub top: C64,
    /// Z_p at the seabed, Σ α_m (m).
    pub zp_bottom: C64,
    /// Z_p at the top, Σ α_m (-1)^(m-1) (m).
    pub zp_top: C64,
}

impl StringResponse {
    /// Prepares the transfer for `modes` gap modes.
    pub fn new(model: &TetherModel, omega: f64, rd: f64, modes: usize) -> Result<Self, TetherError> {
        let t = model.pretension;
        let c = model.damping + model.water_density * model.diameter * omega * rd;
        let a2 = -C64::new(omega * omega * model.effective_mass, omega * c) / t;
        let mut a = a2.sqrt();
        if a.re < 0.0 {
            a = -a;
        }
        let l = model.length;
        let denom = -expm1c(-2.0 * a * l);
        // 1 - e^{-2aℓ} ≈ 2aℓ as a → 0 (a static string, not a resonance).
        if denom.norm() < 1e-10 * (2.0 * (a * l).norm()).min(1.0) {
            return Err(TetherError::StringResonance { omega });
        }
        let mut modal_gain = Vec::with_capacity(modes);
        let a2_norm = a2.norm();
        for m in 0..modes {
            let lam = waves::gap_wavenumber(m, l);
            let d = (a2 + lam * lam) * t;
            // |d| < 1e-11 T* (λ² + |a²|), squared (no hypot per mode).
            if d.norm_sqr() < (1e-11 * t * (lam * lam + a2_norm)).powi(2) {
                return Err(TetherError::StringResonance { omega });
            }
            modal_gain.push(1.0 / d);
        }
        let rho = model.water_density;
        let dia = model.diameter;
        let forcing = C64::new(rho * dia * omega * rd, -rho * dia * omega * 0.25 * PI * dia * model.cm);
        let deflection_load = C64::new(0.25 * PI * dia * (model.cm - 1.0), rd) * (rho * dia * omega * omega);
        let x = a * (0.5 * l);
        let half_tanh = if x.norm() < 1e-3 {
            // tanh x / x ≈ 1 - x²/3 + 2x⁴/15
            let x2 = x * x;
            (C64::new(1.0, 0.0) - x2 / 3.0 + x2 * x2 * (2.0 / 15.0)) * (0.5 * l)
        } else {
            let e = expm1c(-2.0 * x);
            (-e / (e + 2.0)) / a
        };
        Ok(StringResponse { omega, rd, a, forcing, modal_gain, deflection_load, half_tanh, denom, length: l })
    }

    /// Tether length ℓ (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Solves the string for flow modes `u` (m/s) and top motion `top` (m).
    pub fn solve(&self, u: &[C64], top: C64) -> Deflection {
        let mut alpha = Vec::with_capacity(u.len());
        let mut zb = C64::new(0.0, 0.0);
        let mut zt = C64::new(0.0, 0.0);
        for (m, (um, gm)) in u.iter().zip(&self.modal_gain).enumerate() {
            let am = self.forcing * um * gm;
            zb += am;
            if m % 2 == 0 {
                zt += am;
            } else {
                zt -= am;
            }
            alpha.push(am);
        }
        Deflection { alpha, top, zp_bottom: zb, zp_top: zt }
    }

    /// Load F_d on the platform (N/m) from the tether with flow `u` and the
    /// solved deflection.
    pub fn load(&self, u: &[C64], defl: &Deflection) -> C64 {
        let l = self.length;
        let integral = defl.alpha[0] * l + (defl.top - defl.zp_top - defl.zp_bottom) * self.half_tanh;
        self.forcing * u[0] * l + self.deflection_load * integral
    }

    /// sinh(a s)/sinh(a ℓ) for 0 ≤ s ≤ ℓ.
    #[inline]
    pub fn sinh_ratio(&self, s: f64) -> C64 {
        let num = -expm1c(-2.0 * self.a * s);
        (self.a * (s - self.length)).exp() * num / self.denom
    }

    /// Deflection Z at height s above the seabed (m).
    pub fn deflection_at(&self, defl: &Deflection, s: f64) -> C64 {
        self.deflection_with(defl, s, &mode_cosines(self.length, s, defl.alpha.len()))
    }

    /// [`StringResponse::deflection_at`] with the modes' cos(λ_m s) given
    /// ([`mode_cosines`], at least as many as `defl` has modes).
    pub fn deflection_with(&self, defl: &Deflection, s: f64, cos_modes: &[f64]) -> C64 {
        debug_assert!(cos_modes.len() >= defl.alpha.len());
        let z: C64 = defl.alpha.iter().zip(cos_modes).map(|(am, c)| am * c).sum();
        z + (defl.top - defl.zp_top) * self.sinh_ratio(s) - defl.zp_bottom * self.sinh_ratio(self.length - s)
    }

    /// The Lorentz drag coefficient implied by flow `u` and deflection,
    /// `(4 Cd/(3πσ)) ∫|V|³/∫|V|²` (m), integrated on `grid`.
    ///
    /// Fast path: `e^{-a s}` and `e^{-a(ℓ-s)}` at the nodes come from
    /// [`TetherGrid::decays`] (one exponential per panel level and offset).
    /// Tested against [`StringResponse::lorentz_rd_direct`].
    pub fn lorentz_rd(&self, cd: f64, grid: &TetherGrid, u: &[C64], defl: &Deflection) -> f64 {
        let mut sums = LorentzSums::default();
        self.relative_velocity_nodes(grid, u, defl, |q, v| sums.add(grid.weights[q], v));
        sums.rd(cd, self.omega)
    }

    /// The relative velocity `V = U + iσZ` (m/s) at every node of `grid`:
    /// calls `f(q, V_q)` in node order (the integrand of
    /// [`StringResponse::lorentz_rd`], evaluated the same way). Used by the
    /// sea-state linearisation, which sums |V|² over frequencies per node.
    pub fn relative_velocity_nodes(&self, grid: &TetherGrid, u: &[C64], defl: &Deflection, mut f: impl FnMut(usize, C64)) {
        let nm = u.len().min(grid.modes);
        let n = grid.len();
        let iw = C64::new(0.0, self.omega);
        // Σ_m (u_m + iσα_m) cos λ_m s at all nodes, over the mode-major
        // table ([`TetherGrid::add_mode_sums`]; the loop over nodes vectorises).
        let mut stack_re = [0.0f64; 256];
        let mut stack_im = [0.0f64; 256];
        let mut heap_re = Vec::new();
        let mut heap_im = Vec::new();
        let (vre, vim): (&mut [f64], &mut [f64]) = if n <= 256 {
            (&mut stack_re[..n], &mut stack_im[..n])
        } else {
            heap_re.resize(n, 0.0);
            heap_im.resize(n, 0.0);
            (&mut heap_re, &mut heap_im)
        };
        let nm = nm.min(u.len()).min(defl.alpha.len());
        grid.add_mode_sums(&mut [(&mut *vre, &mut *vim)], 0, [nm], |_, m| u[m] + iw * defl.alpha[m]);
        let inv_d = 1.0 / self.denom;
        let top = iw * (defl.top - defl.zp_top) * inv_d;
        let bottom = iw * defl.zp_bottom * inv_d;
        let e_l = (-self.a * grid.length).exp();
        grid.for_each_node(self.a, |q, xq, yq| {
            // xq = e^{-a s_q}, yq = e^{-a(ℓ - s_q)}
            // sinh(a s)/sinh(aℓ) = (y - x e^{-aℓ})/D, sinh(a(ℓ-s))/sinh(aℓ) = (x - y e^{-aℓ})/D
            f(q, C64::new(vre[q], vim[q]) + top * (yq - xq * e_l) - bottom * (xq - yq * e_l));
        });
    }

    /// Reference path of [`StringResponse::lorentz_rd`]: every node evaluated
    /// directly with [`StringResponse::sinh_ratio`].
    pub fn lorentz_rd_direct(&self, cd: f64, grid: &TetherGrid, u: &[C64], defl: &Deflection) -> f64 {
        let nm = u.len().min(grid.modes);
        let iw = C64::new(0.0, self.omega);
        let v_modal: Vec<C64> = (0..nm).map(|m| u[m] + iw * defl.alpha[m]).collect();
        let top = iw * (defl.top - defl.zp_top);
        let bottom = iw * defl.zp_bottom;
        let mut sums = LorentzSums::default();
        for (&s, &w) in grid.s.iter().zip(&grid.weights) {
            let mut v = C64::new(0.0, 0.0);
            for (m, vm) in v_modal.iter().enumerate() {
                v += vm * (waves::gap_wavenumber(m, self.length) * s).cos();
            }
            v += top * self.sinh_ratio(s) - bottom * self.sinh_ratio(self.length - s);
            sums.add(w, v);
        }
        sums.rd(cd, self.omega)
    }
}

/// cos(λ_m s) for the first `modes` gap modes of a tether of length ℓ
/// (λ_m = mπ/ℓ), at one height s (m): the row that point evaluations of
/// several flows at s share.
pub fn mode_cosines(length: f64, s: f64, modes: usize) -> Vec<f64> {
    (0..modes).map(|m| (waves::gap_wavenumber(m, length) * s).cos()).collect()
}
