//! The platform in an irregular sea: a JONSWAP wave spectrum, tether drag
//! linearised for the whole spectrum (stochastic, Gaussian linearisation),
//! the surge response spectrum and its statistics (docs/model.md §15).
//!
//! Conventions: time factor `e^{-iσt}` as everywhere; ω (rad/s) is the wave
//! frequency σ of one spectral component; spectra are one-sided, per rad/s
//! (m²·s), `m_n = ∫₀^∞ ω^n S(ω) dω`.
//!
//! **Spectrum** (JONSWAP, γ = 1 is Pierson–Moskowitz):
//! `S_η(ω) = α g² ω⁻⁵ exp(-5/4 (ω_p/ω)⁴) γ^r`,
//! `r = exp(-(ω-ω_p)²/(2 s² ω_p²))`, s = 0.07 (ω ≤ ω_p), 0.09 (ω > ω_p),
//! ω_p = 2π/Tp, α fixed so that `4√m0 = Hs` over (0, ∞) exactly: with the
//! substitution x = 5/4 (ω_p/ω)⁴ the γ = 1 part integrates in closed form,
//! `∫ω⁻⁵ exp(-5/4(ω_p/ω)⁴) dω = 1/(5ω_p⁴)`, and the peak enhancement
//! `∫ω⁻⁵ exp(..)(γ^r - 1) dω` is a smooth bump of width ~0.1 ω_p, integrated
//! by Gauss–Legendre panels over ω_p(1 ± 12 s) (beyond, γ^r - 1 < 1e-31).
//!
//! **Stochastic linearisation** (the spectral Lorentz condition). Per tether
//! one equivalent drag velocity β_j (m/s), the same at every frequency:
//! the Morison drag ½ρw D Cd |v|v of a Gaussian relative velocity v with
//! standard deviation σ_V is replaced by ½ρw D Cd √(8/π) σ_V v (equal mean
//! work), weighted along the tether like the regular-wave Lorentz condition:
//! `β_j = (Cd/2) √(8/π) ∫σ_V³ dz / ∫σ_V² dz`,
//! `σ_V(z)² = ∫₀^∞ |V_j(z, ω)|² S_η(ω) dω`,
//! V_j = U_j + iωZ_j the relative velocity per unit wave amplitude solved
//! with `Rd_j(ω) = β_j/ω`. The regular-wave code's Rd (crate::tether,
//! `LorentzSums::rd`) is defined by `ρw D σ Rd = ½ρw D Cd (8/(3π)) ∫|V|³/∫|V|²`,
//! i.e. σ Rd is the equivalent drag velocity of a harmonic |V|: so β = σ Rd
//! with the harmonic average 8/(3π)·|V| replaced by the Gaussian √(8/π) σ_V.
//! For a narrow band at ω₀ (σ_V = √m0 |V̂|) β equals σ Rd of the regular wave
//! of amplitude `A = (3π/8) √(8/π) √m0 = (3√π/4) √(2 m0)`.
//! β = (β1, β2) is a fixed point of a map that couples all frequencies; it is
//! solved by the regular-wave safeguarded iteration
//! ([`crate::platform::iterate_drag_map`]: Anderson, relaxation, Newton,
//! relative tolerance [`crate::platform::RD_TOLERANCE`], the same budget)
//! started from β of the *no-drag tether flow* (the tethers at Rd = 0 under
//! the flow and top motion of the response without tether loads).
//!
//! **Response**: `S_ζ(ω) = |S(ω)/A|² S_η(ω)` with the sea's β, and without
//! tether loads (`surge_without_drag`); m0, m2, significant amplitude 2√m0,
//! mean zero-crossing period Tz = 2π√(m0/m2), most probable maximum in a
//! storm of duration D `√(2 m0 ln(D/Tz))` (D ≥ Tz, else an error "duration").
//!
//! **Frequencies.** The fluid problem does not depend on the sea, and here its
//! nodes do not either: per geometry (and tether inset) the fluid quantities
//! the dynamics needs (F_exc, F_rad and the gap-flow modes at both tethers)
//! are tabulated on Chebyshev–Lobatto panels in the wavenumber k over one
//! fixed range [k_a, k_b] ([`FluidTable`]): k_a below the spectrum of the
//! longest accepted Tp ([`TP_MAX`]), k_b with k_b·d = 24 (T_b clamped to
//! [0.3, 1] s, [`fluid_cutoff`]); panels are bisected until the last two
//! Chebyshev coefficients of every quantity are below 1e-11 of its size
//! (k, not ω: the wall phases e^{∓ikb} are exponentials of fixed frequency in
//! k). Between nodes the quantities are interpolated (barycentric); the cheap
//! dynamics (the narrow resonance, the strings) is evaluated exactly at any
//! ω. The solved periods are cached by their bits, so changing Hs, Tp, γ or
//! D never solves the fluid problem again. The Galerkin gap series here has
//! at most `fluid::galerkin::TRUNCATED_GAP_MODES` = 1200 modes (the table
//! holds every mode at every k node): at insets ε < 20ℓ/(1200π) (0.095 m
//! at ℓ = 18 m) it is truncated at the tether, and σ_V², β are off by the
//! truncation (about 2e-4 in Rd at ε = 0.01 m, h = 20 m) where the regular-wave
//! curve, which takes up to 50 000 modes, is converged.
//! The response integrals use composite 8-point Gauss–Legendre panels in ω
//! over the support of S_η (S_η > 1e-12 of its peak) up to ω_b, bisected where
//! a panel's estimate differs from that of its two halves by more than its
//! share of 1e-9 of m0 or m2 (with and without drag; β re-solved after every
//! refinement). Above ω_b (the wave's short-wave range, where the wall force
//! ∝ 1/k and |S/A|² decays like ω⁻⁸) the response is extrapolated as the
//! power law fitted at ω_b; the difference to the asymptotic ω⁻⁸ law is
//! counted in `accuracy`. σ_V² is truncated at ω_b (the tether flow decays
//! like e^{-kd} ≤ e^{-24} there; the top motion like ω⁻⁴).
//!
//! Failure modes: a β iteration that does not converge is reported
//! (`converged` false, `status` "not_converged", the residual); an undamped
//! tether string resonance inside the fluid range with Cd = 0 and C = 0 makes
//! σ_V² singular (reported as not converged / null transfer points). A Tp so
//! short that the spectrum lies above the tabulated range is refused ("tp").

use crate::fluid::{FluidPlanner, FluidSolution};
use crate::params::{Dynamics, Geometry, ParamError};
use crate::platform::{iterate_drag_map, DragOutcome, DynamicSetup};
use crate::tether::{gauss_legendre, Deflection, StringResponse, TetherError, TetherGrid};
use crate::waves;
use num_complex::Complex64 as C64;
use serde::Serialize;
use std::collections::HashMap;
use std::f64::consts::PI;

/// Longest accepted peak period Tp (s); fixes the low end of the fluid range
/// (defined with the `tp` row of [`crate::inputs::SEA_FIELDS`]).
pub use crate::inputs::TP_MAX;
/// Relative level of S_η (to its peak) that bounds its support.
pub const SUPPORT_LEVEL: f64 = 1e-12;
/// Relative tolerance of the response quadrature on m0 and m2 ([`crate::sweep::Solver::sea`]).
pub const QUADRATURE_TOLERANCE: f64 = 1e-9;
/// Chebyshev degree of the fluid panels.
const CHEB_DEGREE: usize = 16;
/// Chebyshev tail accepted, relative to a quantity's size.
const CHEB_TOLERANCE: f64 = 1e-9;
/// Chebyshev tail accepted for the Galerkin solver's tether flows (their
/// own non-smoothness in ω, see [`FluidTable`]).
const GALERKIN_FLOW_TOLERANCE: f64 = 1e-4;
/// Heights per tether flow at which the Chebyshev criterion looks.
const PROBES: usize = 9;

/// A sea state (JONSWAP) and the storm duration. Its defaults and valid
/// ranges are the rows of [`crate::inputs::SEA_FIELDS`] (the one table of
/// parameters; the fields here are in the table's order).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SeaState {
    /// Significant wave height Hs = 4√m0 (m).
    pub hs: f64,
    /// Peak period Tp (s).
    pub tp: f64,
    /// Peak enhancement γ (1 = Pierson–Moskowitz).
    pub gamma: f64,
    /// Storm duration D (s) for the most probable maximum.
    pub duration: f64,
}

impl Default for SeaState {
    /// The table's defaults: Hs = 0.2 m (the base case's A = 0.1 m as
    /// Hs/2), Tp = 9.6 s (near the base case's surge resonance), γ = 3.3,
    /// D = 3 h.
    fn default() -> Self {
        let mut sea = SeaState { hs: f64::NAN, tp: f64::NAN, gamma: f64::NAN, duration: f64::NAN };
        for f in crate::inputs::SEA_FIELDS {
            *sea.slot(f.name).expect("a sea field") = f.default_number().expect("a numeric default");
        }
        sea
    }
}

impl SeaState {
    /// The field called `name` (`hs`, `tp`, `gamma`, `duration`).
    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "hs" => &mut self.hs,
            "tp" => &mut self.tp,
            "gamma" => &mut self.gamma,
            "duration" => &mut self.duration,
            _ => return None,
        })
    }

    /// Sets the field `name` of [`crate::inputs::SEA_FIELDS`] to `value`
    /// (unchecked: [`SeaState::validate`] judges it); `None` if there is no
    /// such field.
    pub fn set(&mut self, name: &str, value: f64) -> Option<()> {
        *self.slot(name)? = value;
        Some(())
    }

    /// Checks every field against its row of [`crate::inputs::SEA_FIELDS`]:
    /// hs ∈ (0, 100] m, tp ∈ (0, [`TP_MAX`]] s, γ ∈ [1, 20], duration ∈
    /// (0, 1e7] s (D ≥ Tz is checked after the solve). The error names the
    /// field and quotes the table's range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let mut sea = *self;
        for f in crate::inputs::SEA_FIELDS {
            f.check(*sea.slot(f.name).expect("a sea field"))?;
        }
        Ok(())
    }
}

/// The JONSWAP spectrum of a sea state, normalised so that 4√m0 = Hs.
#[derive(Clone, Copy, Debug)]
pub struct Jonswap {
    /// α (dimensionless).
    pub alpha: f64,
    /// ω_p = 2π/Tp (rad/s).
    pub omega_p: f64,
    /// γ.
    pub gamma: f64,
    /// g (m/s²).
    pub gravity: f64,
}

/// `∫₀^∞ ω⁻⁵ exp(-5/4 (ω_p/ω)⁴) γ^r dω` (s⁴): the closed form of the γ = 1
/// part plus the enhancement bump by Gauss–Legendre panels.
fn jonswap_shape_integral(omega_p: f64, gamma: f64) -> f64 {
    let base = 1.0 / (5.0 * omega_p.powi(4));
    if gamma == 1.0 {
        return base;
    }
    let (x, w) = gauss_legendre(10);
    let mut bump = 0.0;
    for (lo, hi) in [(omega_p * (1.0 - 12.0 * 0.07), omega_p), (omega_p, omega_p * (1.0 + 12.0 * 0.09))] {
        let panels = 24;
        let h = (hi - lo) / panels as f64;
        for p in 0..panels {
            let a = lo + p as f64 * h;
            for (xi, wi) in x.iter().zip(&w) {
                let om = a + 0.5 * h * (xi + 1.0);
                let r = jonswap_r(om, omega_p);
                bump += 0.5 * h * wi * om.powi(-5) * (-1.25 * (omega_p / om).powi(4)).exp() * (gamma.powf(r) - 1.0);
            }
        }
    }
    base + bump
}

fn jonswap_r(omega: f64, omega_p: f64) -> f64 {
    let s = if omega <= omega_p { 0.07 } else { 0.09 };
    (-(omega - omega_p).powi(2) / (2.0 * s * s * omega_p * omega_p)).exp()
}

impl Jonswap {
    /// The spectrum of `sea` under gravity `g` (sea validated).
    pub fn new(sea: &SeaState, gravity: f64) -> Self {
        let omega_p = 2.0 * PI / sea.tp;
        let m0 = sea.hs * sea.hs / 16.0;
        let alpha = m0 / (gravity * gravity * jonswap_shape_integral(omega_p, sea.gamma));
        Jonswap { alpha, omega_p, gamma: sea.gamma, gravity }
    }

    /// S_η(ω) (m²·s).
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let wp = self.omega_p;
        let x = 1.25 * (wp / omega).powi(4);
        if x > 700.0 {
            return 0.0;
        }
        self.alpha * self.gravity * self.gravity * omega.powi(-5) * (-x).exp() * self.gamma.powf(jonswap_r(omega, wp))
    }
}

/// A wave spectrum the sea solver integrates over.
#[derive(Clone, Copy, Debug)]
pub enum WaveSpectrum {
    /// JONSWAP.
    Jonswap(Jonswap),
    /// A Gaussian band `m0/(√(2π) w) exp(-(ω-ω₀)²/(2w²))` (a test spectrum
    /// for the narrow-band limit): centre ω₀ (rad/s), width w (rad/s), m0 (m²).
    Gaussian {
        /// ω₀ (rad/s).
        omega: f64,
        /// w (rad/s).
        width: f64,
        /// m0 (m²).
        m0: f64,
    },
}

impl WaveSpectrum {
    /// S_η(ω) (m²·s).
    pub fn density(&self, omega: f64) -> f64 {
        match self {
            WaveSpectrum::Jonswap(j) => j.density(omega),
            WaveSpectrum::Gaussian { omega: w0, width, m0 } => {
                let u = (omega - w0) / width;
                m0 / ((2.0 * PI).sqrt() * width) * (-0.5 * u * u).exp()
            }
        }
    }

    /// The frequency of the peak (rad/s).
    pub fn peak(&self) -> f64 {
        match self {
            WaveSpectrum::Jonswap(j) => j.omega_p,
            WaveSpectrum::Gaussian { omega, .. } => *omega,
        }
    }

    /// Exact m0 (m²).
    pub fn m0(&self) -> f64 {
        match self {
            WaveSpectrum::Jonswap(j) => j.alpha * j.gravity * j.gravity * jonswap_shape_integral(j.omega_p, j.gamma),
            WaveSpectrum::Gaussian { m0, .. } => *m0,
        }
    }

    /// [ω_lo, ω_hi] where S_η ≥ [`SUPPORT_LEVEL`] of its peak value (rad/s).
    pub fn support(&self) -> (f64, f64) {
        match self {
            WaveSpectrum::Gaussian { omega, width, .. } => {
                let u = (-2.0 * SUPPORT_LEVEL.ln()).sqrt();
                ((omega - u * width).max(0.5 * omega), omega + u * width)
            }
            WaveSpectrum::Jonswap(j) => {
                let wp = j.omega_p;
                let level = SUPPORT_LEVEL * self.density(wp);
                let find = |mut inside: f64, mut outside: f64| {
                    for _ in 0..200 {
                        let mid = 0.5 * (inside + outside);
                        if self.density(mid) >= level {
                            inside = mid;
                        } else {
                            outside = mid;
                        }
                    }
                    inside
                };
                (find(wp, 0.05 * wp), find(wp, 1000.0 * wp))
            }
        }
    }
}

/// Upper end of the tabulated fluid range for `geometry`: ω_b with
/// k_b d = 24, the period clamped to [0.3, 1] s (rad/s).
pub fn fluid_cutoff(geometry: &Geometry) -> f64 {
    let g = geometry.gravity;
    let h = geometry.depth;
    let k = 24.0 / geometry.draft;
    let omega = (g * k * (k * h).tanh()).sqrt();
    let t = (2.0 * PI / omega).clamp(0.3, 1.0);
    2.0 * PI / t
}

/// Lower end of the tabulated fluid range: below the support of the
/// Pierson–Moskowitz spectrum at [`TP_MAX`] (rad/s).
pub fn fluid_floor() -> f64 {
    let pm = WaveSpectrum::Jonswap(Jonswap { alpha: 1.0, omega_p: 2.0 * PI / TP_MAX, gamma: 1.0, gravity: 9.81 });
    0.9 * pm.support().0
}

/// What the dynamics needs from the fluid at one frequency (per unit A or S).
#[derive(Clone, Debug)]
pub struct FluidAt {
    /// ω (rad/s).
    pub omega: f64,
    /// k (1/m).
    pub k: f64,
    /// F_exc/(ρw A) (m²/s²).
    pub excitation: C64,
    /// F_rad/(ρw S) (m/s²).
    pub radiation: C64,
    /// Gap-flow modes at tether 1, 2: [scattering per unit A, radiation per unit S] (1/s).
    pub flows: [[Vec<C64>; 2]; 2],
}

impl FluidAt {
    fn from_solution(f: &FluidSolution, positions: [f64; 2]) -> Self {
        let (s1, r1) = f.gap_velocity(positions[0]);
        let (s2, r2) = f.gap_velocity(positions[1]);
        FluidAt { omega: f.omega, k: f.k, excitation: f.excitation, radiation: f.radiation, flows: [[s1, r1], [s2, r2]] }
    }

    /// All complex values in one list (excitation, radiation, the flows).
    fn flatten(&self) -> Vec<C64> {
        let mut v = vec![self.excitation, self.radiation];
        for fl in &self.flows {
            for x in fl {
                v.extend_from_slice(x);
            }
        }
        v
    }

    fn unflatten(omega: f64, k: f64, v: &[C64], modes: usize) -> Self {
        let part = |i: usize| v[2 + i * modes..2 + (i + 1) * modes].to_vec();
        FluidAt { omega, k, excitation: v[0], radiation: v[1], flows: [[part(0), part(1)], [part(2), part(3)]] }
    }
}

/// One Chebyshev–Lobatto panel in k.
#[derive(Clone, Debug)]
struct Panel {
    k1: f64,
    /// Node wavenumbers (ascending).
    k: Vec<f64>,
    /// Flattened values at the nodes.
    values: Vec<Vec<C64>>,
}

/// The fluid quantities of one geometry and inset on Chebyshev panels in k
/// over [k_a, k_b] (see the module header).
#[derive(Clone, Debug)]
pub struct FluidTable {
    geometry: Geometry,
    inset: f64,
    modes: usize,
    panels: Vec<Panel>,
    /// ω range covered (rad/s).
    pub omega_range: (f64, f64),
}

fn omega_of_k(k: f64, g: &Geometry) -> f64 {
    (g.gravity * k * (k * g.depth).tanh()).sqrt()
}

/// Chebyshev–Lobatto nodes of [k0, k1], ascending.
fn lobatto(k0: f64, k1: f64) -> Vec<f64> {
    let n = CHEB_DEGREE;
    (0..=n).map(|j| 0.5 * (k0 + k1) - 0.5 * (k1 - k0) * (PI * j as f64 / n as f64).cos()).collect()
}

/// The two highest Chebyshev coefficients (|c_{n-1}| + |c_n|) of values at
/// the Lobatto nodes (ascending order), per component.
fn cheb_tail(values: &[Vec<C64>], comp: usize) -> f64 {
    let n = CHEB_DEGREE;
    let mut tail = 0.0;
    for order in [n - 1, n] {
        let mut c = C64::new(0.0, 0.0);
        for (j, v) in values.iter().enumerate() {
            // node j ascending = x_j = -cos(πj/n); T_m(x_j) = (-1)^m cos(mπj/n)
            let w = if j == 0 || j == n { 0.5 } else { 1.0 };
            let t = (PI * (order * j) as f64 / n as f64).cos() * if order % 2 == 1 { -1.0 } else { 1.0 };
            c += v[comp] * (w * t);
        }
        let scale = if order == n { 1.0 / n as f64 } else { 2.0 / n as f64 };
        tail += c.norm() * scale;
    }
    tail
}

impl FluidTable {
    /// Builds the table, solving the fluid problem at every node not yet in
    /// `cache` (keyed by period bits); returns it and the solves done.
    fn build(geometry: &Geometry, dynamics: &Dynamics, planner: &mut FluidPlanner, cache: &mut HashMap<u64, FluidSolution>) -> (Self, u64) {
        let (wa, wb) = (fluid_floor(), fluid_cutoff(geometry));
        let ka = waves::propagating_wavenumber(wa, geometry.depth, geometry.gravity);
        let kb = waves::propagating_wavenumber(wb, geometry.depth, geometry.gravity);
        let b = geometry.half_width;
        let positions = [-b + dynamics.inset, b - dynamics.inset];
        let mut solves = 0u64;
        let mut modes = None;
        let mut at = |k: f64, solves: &mut u64, modes: &mut Option<usize>| -> FluidAt {
            let period = 2.0 * PI / omega_of_k(k, geometry);
            let f = cache.entry(period.to_bits()).or_insert_with(|| {
                *solves += 1;
                planner.problem(geometry).solve(period)
            });
            // Galerkin: at most TRUNCATED_GAP_MODES here (this table holds
            // the modal amplitudes at every k node; see the module header).
            let want = *modes.get_or_insert_with(|| {
                let w = f.wanted_gap_modes(dynamics.inset);
                if f.gap_source.is_some() { w.min(crate::fluid::galerkin::TRUNCATED_GAP_MODES) } else { w }
            });
            f.ensure_gap_modes(want);
            FluidAt::from_solution(f, positions)
        };
        // Initial panels: octaves in k.
        let mut edges = vec![ka];
        while *edges.last().expect("nonempty") * 2.0 < kb {
            let next = edges.last().expect("nonempty") * 2.0;
            edges.push(next);
        }
        edges.push(kb);
        // The Galerkin gap flows vary with ω non-smoothly at ~1e-7..1e-6 of
        // their size (measured: the Chebyshev tails stop falling there under
        // bisection), so their profiles are followed to 1e-6; plain matching's
        // are smooth to 1e-9.
        let flow_tolerance = match geometry.method {
            crate::params::FluidMethod::Plain => CHEB_TOLERANCE,
            crate::params::FluidMethod::Galerkin { .. } => GALERKIN_FLOW_TOLERANCE,
        };
        let mut stack: Vec<(f64, f64, usize)> = edges.windows(2).rev().map(|w| (w[0], w[1], 0)).collect();
        let mut panels = Vec::new();
        let mut global = Vec::<f64>::new();
        let mut nmodes = 0usize;
        while let Some((k0, k1, depth)) = stack.pop() {
            let k = lobatto(k0, k1);
            let fl: Vec<FluidAt> = k.iter().map(|&kk| at(kk, &mut solves, &mut modes)).collect();
            nmodes = fl[0].flows[0][0].len();
            let values: Vec<Vec<C64>> = fl.iter().map(|f| f.flatten()).collect();
            // The criterion: F_exc, F_rad and the four tether flows as
            // velocity profiles U(z) at 9 heights (what the dynamics uses;
            // single high modes carry the fluid solver's own noise).
            let gap = geometry.gap();
            let probes: Vec<Vec<C64>> = fl
                .iter()
                .map(|f| {
                    let mut p = vec![f.excitation, f.radiation];
                    for fj in &f.flows {
                        for u in fj {
                            for i in 0..PROBES {
                                let sz = gap * (i as f64 + 0.5) / PROBES as f64;
                                p.push(u.iter().enumerate().map(|(m, um)| um * (waves::gap_wavenumber(m, gap) * sz).cos()).sum());
                            }
                        }
                    }
                    p
                })
                .collect();
            let groups: Vec<(usize, usize)> = [(0, 1), (1, 2)].into_iter().chain((0..4).map(|i| (2 + i * PROBES, 2 + (i + 1) * PROBES))).collect();
            if global.is_empty() {
                global = vec![0.0; groups.len()];
            }
            let mut ok = true;
            for (gi, &(a, e)) in groups.iter().enumerate() {
                let size = probes.iter().flat_map(|v| v[a..e].iter().map(|c| c.norm())).fold(0.0, f64::max);
                global[gi] = global[gi].max(size);
                let scale = size.max(1e-3 * global[gi]);
                let tol = if gi < 2 { CHEB_TOLERANCE } else { flow_tolerance };
                if (a..e).any(|comp| cheb_tail(&probes, comp) > tol * scale) {
                    ok = false;
                    break;
                }
            }
            if ok || depth >= 4 {
                panels.push(Panel { k1, k, values });
            } else {
                let mid = 0.5 * (k0 + k1);
                stack.push((mid, k1, depth + 1));
                stack.push((k0, mid, depth + 1));
            }
        }
        (FluidTable { geometry: *geometry, inset: dynamics.inset, modes: nmodes, panels, omega_range: (wa, wb) }, solves)
    }

    /// Number of fluid nodes.
    pub fn nodes(&self) -> usize {
        self.panels.iter().map(|p| p.k.len()).sum()
    }

    /// Whether ω lies in the tabulated range.
    pub fn covers(&self, omega: f64) -> bool {
        omega >= self.omega_range.0 && omega <= self.omega_range.1
    }

    /// The interpolated fluid quantities at ω (inside [`FluidTable::covers`]).
    pub fn at(&self, omega: f64) -> FluidAt {
        let (k, v) = self.interpolate(omega, None);
        FluidAt::unflatten(omega, k, &v, self.modes)
    }

    /// F_exc/ρw and F_rad/ρw alone at ω (what the no-drag response needs).
    pub fn forces_at(&self, omega: f64) -> (C64, C64) {
        let (_, v) = self.interpolate(omega, Some(2));
        (v[0], v[1])
    }

    /// k and the first `count` (all when None) flattened values at ω.
    fn interpolate(&self, omega: f64, count: Option<usize>) -> (f64, Vec<C64>) {
        let k = waves::propagating_wavenumber(omega, self.geometry.depth, self.geometry.gravity);
        let i = self.panels.partition_point(|p| p.k1 < k).min(self.panels.len() - 1);
        let p = &self.panels[i];
        let n = CHEB_DEGREE;
        let len = count.unwrap_or(p.values[0].len()).min(p.values[0].len());
        if let Some(j) = p.k.iter().position(|&kj| kj == k) {
            return (k, p.values[j][..len].to_vec());
        }
        let mut num = vec![C64::new(0.0, 0.0); len];
        let mut den = 0.0;
        for (j, (kj, v)) in p.k.iter().zip(&p.values).enumerate() {
            let mut w = if j % 2 == 0 { 1.0 } else { -1.0 };
            if j == 0 || j == n {
                w *= 0.5;
            }
            let c = w / (k - kj);
            den += c;
            for (a, b) in num.iter_mut().zip(&v[..len]) {
                *a += b * c;
            }
        }
        for a in num.iter_mut() {
            *a /= den;
        }
        (k, num)
    }
}

/// The fluid cache of the sea solver: solutions keyed by period bits for one
/// geometry, and the table of the last (geometry, inset). Owned by
/// [`crate::sweep::Solver`]; separate from the curve's cache.
#[derive(Default)]
pub struct SeaCache {
    geometry: Option<Geometry>,
    solutions: HashMap<u64, FluidSolution>,
    table: Option<FluidTable>,
}

impl SeaCache {
    /// The table for `geometry` and `dynamics.inset`, built if needed;
    /// `solves` is increased by the fluid problems solved.
    pub fn table(&mut self, geometry: &Geometry, dynamics: &Dynamics, planner: &mut FluidPlanner, solves: &mut u64) -> &FluidTable {
        if self.geometry.as_ref() != Some(geometry) {
            self.solutions.clear();
            self.table = None;
            self.geometry = Some(*geometry);
        }
        let fresh = matches!(&self.table, Some(t) if t.inset == dynamics.inset);
        if !fresh {
            let (t, n) = FluidTable::build(geometry, dynamics, planner, &mut self.solutions);
            *solves += n;
            self.table = Some(t);
        }
        self.table.as_ref().expect("built above")
    }
}

/// Spectral moments and statistics of the surge.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct SurgeStats {
    /// m0 (m²).
    pub m0: f64,
    /// m2 (m²/s²).
    pub m2: f64,
    /// 2√m0 (m).
    pub significant_amplitude: f64,
    /// Tz = 2π√(m0/m2) (s).
    pub tz: f64,
    /// √(2 m0 ln(D/Tz)) (m).
    pub mpm: f64,
}

impl SurgeStats {
    fn new(m0: f64, m2: f64, duration: f64) -> Self {
        let tz = 2.0 * PI * (m0 / m2).sqrt();
        SurgeStats { m0, m2, significant_amplitude: 2.0 * m0.sqrt(), tz, mpm: (2.0 * m0 * (duration / tz).ln()).sqrt() }
    }
}

/// The sea state as solved.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct SeaEcho {
    /// Hs (m).
    pub hs: f64,
    /// Tp (s).
    pub tp: f64,
    /// γ (null for a test spectrum).
    pub gamma: f64,
    /// m0 of S_η (m²).
    pub m0: f64,
    /// D (s).
    pub duration: f64,
}

/// One node of the response spectrum.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct SpectrumPoint {
    /// ω (rad/s).
    pub omega: f64,
    /// Quadrature weight of this node (rad/s): m_n = Σ weight ω^n S.
    pub weight: f64,
    /// S_η (m²·s).
    pub s_eta: f64,
    /// S_ζ with the sea's β (m²·s).
    pub s_surge: f64,
    /// S_ζ without tether loads (m²·s).
    pub s_surge_no_drag: f64,
}

/// The sea state's linearised transfer at one period.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct TransferPoint {
    /// T (s).
    pub period: f64,
    /// ω (rad/s).
    pub omega: f64,
    /// |S|/A with Rd_j = β_j/ω (null at a tether string resonance).
    pub surge_over_a: Option<f64>,
    /// |S|/A without tether loads.
    pub surge_over_a_no_drag: f64,
}

/// `tlp sea` / `Solver::sea`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SeaResponse {
    /// "galerkin" or "plain".
    pub method: &'static str,
    /// The sea state.
    pub sea: SeaEcho,
    /// Surge statistics with drag.
    pub surge: SurgeStats,
    /// Surge statistics without tether loads.
    pub surge_no_drag: SurgeStats,
    /// [β1, β2] (m/s).
    pub beta: [f64; 2],
    /// Map evaluations of the β iteration (all refinement rounds).
    pub iterations: usize,
    /// Whether β converged.
    pub converged: bool,
    /// "converged" or "not_converged".
    pub status: &'static str,
    /// Relative residual of β, max|G(β) - β|/max|G(β)|.
    pub residual: f64,
    /// Estimated relative error of the significant amplitudes (quadrature
    /// and high-frequency tail; not the fluid interpolation, ≤ 1e-10).
    pub accuracy: f64,
    /// Whether the Galerkin gap series at the tethers is truncated: this
    /// table keeps at most `fluid::galerkin::TRUNCATED_GAP_MODES` modes, so
    /// at insets below 20ℓ/(1200π) (0.095 m at ℓ = 18 m) β and the drag
    /// statistics are not converged in the mode count (see the module
    /// header). Always false for plain matching.
    pub gap_truncated: bool,
    /// The response spectrum at the quadrature nodes.
    pub spectrum: Vec<SpectrumPoint>,
    /// The transfer at the requested periods (absent when none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub transfer: Vec<TransferPoint>,
}

/// One quadrature node: ω, weight × S_η, the fluid there, S_nd/A.
struct Node {
    omega: f64,
    /// Quadrature weight (rad/s).
    weight: f64,
    s_eta: f64,
    fluid: FluidAt,
    surge_nd: C64,
}

/// The coupled solve at one frequency for fixed β, per unit wave amplitude:
/// S/A, and per tether (string, total flow modes, deflection).
fn coupled_unit(f: &FluidAt, setup: &DynamicSetup, beta: [f64; 2]) -> Result<(C64, [TetherState; 2]), TetherError> {
    let omega = f.omega;
    let rho = setup.dynamics.water_density;
    let nm = f.flows[0][0].len();
    let zero = C64::new(0.0, 0.0);
    let one = C64::new(1.0, 0.0);
    let s0 = StringResponse::new(&setup.tether, omega, beta[0] / omega, nm)?;
    let s1 = StringResponse::new(&setup.tether, omega, beta[1] / omega, nm)?;
    let strings = [s0, s1];
    let d_sc = [strings[0].solve(&f.flows[0][0], zero), strings[1].solve(&f.flows[1][0], zero)];
    let d_rad = [strings[0].solve(&f.flows[0][1], one), strings[1].solve(&f.flows[1][1], one)];
    let f0 = [strings[0].load(&f.flows[0][0], &d_sc[0]), strings[1].load(&f.flows[1][0], &d_sc[1])];
    let f1 = [strings[0].load(&f.flows[0][1], &d_rad[0]), strings[1].load(&f.flows[1][1], &d_rad[1])];
    let lhs = setup.structural_operator(omega) - f.radiation * rho - f1[0] - f1[1];
    let surge = (f.excitation * rho + f0[0] + f0[1]) / lhs;
    let [st0, st1] = strings;
    let mk = |j: usize, st: StringResponse| {
        let flow: Vec<C64> = f.flows[j][0].iter().zip(&f.flows[j][1]).map(|(s, r)| s + r * surge).collect();
        let alpha = d_sc[j].alpha.iter().zip(&d_rad[j].alpha).map(|(s, r)| s + r * surge).collect();
        let defl = Deflection { alpha, top: surge, zp_bottom: d_sc[j].zp_bottom + d_rad[j].zp_bottom * surge, zp_top: d_sc[j].zp_top + d_rad[j].zp_top * surge };
        (st, flow, defl)
    };
    Ok((surge, [mk(0, st0), mk(1, st1)]))
}

/// One tether at one frequency: its string, total flow modes (m/s per m of
/// wave amplitude) and deflection.
type TetherState = (StringResponse, Vec<C64>, Deflection);

/// S/A without tether loads (`platform::surge_without_drag` per unit A).
fn surge_nd_unit(f: &FluidAt, setup: &DynamicSetup) -> C64 {
    surge_nd_forces(f.omega, f.excitation, f.radiation, setup)
}

/// S/A without tether loads from F_exc/ρw and F_rad/ρw at ω.
fn surge_nd_forces(omega: f64, excitation: C64, radiation: C64, setup: &DynamicSetup) -> C64 {
    let rho = setup.dynamics.water_density;
    excitation * rho / (setup.structural_operator(omega) - radiation * rho)
}

/// √(8/π): the Gaussian mean of |v|v over σ_V v.
const GAUSS_FACTOR: f64 = 1.595_769_121_605_730_7;

/// β from the per-node variances σ_V² of both tethers.
fn beta_of(cd: f64, grid: &TetherGrid, var: &[Vec<f64>; 2]) -> [f64; 2] {
    let mut out = [0.0; 2];
    for j in 0..2 {
        let (mut cubic, mut square) = (0.0, 0.0);
        for (w, v) in grid.weights.iter().zip(&var[j]) {
            square += w * v;
            cubic += w * v * v.sqrt();
        }
        out[j] = if square > 0.0 { 0.5 * cd * GAUSS_FACTOR * cubic / square } else { 0.0 };
    }
    out
}

/// The variances σ_V²(z_q) (m²/s²) on both tethers at fixed β, summed over
/// `nodes`; `Err` at a string resonance.
pub fn tether_variances(nodes_fluid: &[(f64, f64, &FluidAt)], setup: &DynamicSetup, grid: &TetherGrid, beta: [f64; 2]) -> Result<[Vec<f64>; 2], TetherError> {
    let mut var = [vec![0.0; grid.len()], vec![0.0; grid.len()]];
    for &(w, s_eta, f) in nodes_fluid {
        let (_, tethers) = coupled_unit(f, setup, beta)?;
        let ws = w * s_eta;
        for (j, (st, flow, defl)) in tethers.iter().enumerate() {
            let v = &mut var[j];
            st.relative_velocity_nodes(grid, flow, defl, |q, vq| v[q] += ws * vq.norm_sqr());
        }
    }
    Ok(var)
}

/// β of the no-drag tether flow (tethers at Rd = 0 under the flow and top
/// motion of the response without tether loads).
fn no_drag_beta(nodes: &[Node], setup: &DynamicSetup, grid: &TetherGrid) -> Option<[f64; 2]> {
    let mut var = [vec![0.0; grid.len()], vec![0.0; grid.len()]];
    for n in nodes {
        let s0 = n.surge_nd;
        for (j, v) in var.iter_mut().enumerate() {
            let st = StringResponse::new(&setup.tether, n.omega, 0.0, n.fluid.flows[j][0].len()).ok()?;
            let flow: Vec<C64> = n.fluid.flows[j][0].iter().zip(&n.fluid.flows[j][1]).map(|(s, r)| s + r * s0).collect();
            let defl = st.solve(&flow, s0);
            let ws = n.weight * n.s_eta;
            st.relative_velocity_nodes(grid, &flow, &defl, |q, vq| v[q] += ws * vq.norm_sqr());
        }
    }
    let b = beta_of(setup.dynamics.cd, grid, &var);
    b.iter().all(|v| v.is_finite()).then_some(b)
}

/// Composite Gauss–Legendre panels of the response quadrature.
struct Quadrature {
    panels: Vec<(f64, f64)>,
    x: Vec<f64>,
    w: Vec<f64>,
}

impl Quadrature {
    fn nodes_of(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let h = b - a;
        self.x.iter().zip(&self.w).map(move |(x, w)| (a + 0.5 * h * (x + 1.0), 0.5 * h * w))
    }
}

/// Integrals (m0, m2) of the surge spectrum on one panel, with the transfer
/// `h2(ω) = |S/A|²`.
fn panel_moments(q: &Quadrature, a: f64, b: f64, mut h2s: impl FnMut(f64) -> f64) -> [f64; 2] {
    let mut m = [0.0; 2];
    for (om, w) in q.nodes_of(a, b) {
        let v = h2s(om) * w;
        m[0] += v;
        m[1] += v * om * om;
    }
    m
}

/// The sea-state solve behind [`crate::sweep::Solver::sea`], for any
/// spectrum: `echo` is what the JSON reports as the sea.
#[allow(clippy::too_many_arguments)]
pub fn solve(
    cache: &mut SeaCache,
    planner: &mut FluidPlanner,
    fluid_solves: &mut u64,
    geometry: &Geometry,
    dynamics: &Dynamics,
    spectrum: &WaveSpectrum,
    echo: SeaEcho,
    periods: &[f64],
    tolerance: f64,
) -> Result<SeaResponse, ParamError> {
    let setup = DynamicSetup::new(geometry, dynamics);
    let table = cache.table(geometry, dynamics, planner, fluid_solves).clone();
    let (w_floor, w_b) = table.omega_range;
    let (mut lo, hi) = spectrum.support();
    let peak = spectrum.peak();
    if peak > 0.5 * w_b {
        return Err(ParamError {
            parameter: "tp",
            message: format!(
                "{} s puts the spectral peak above half the highest tabulated frequency ({w_b:.4} rad/s) for this draft; valid range is [{:.4}, {TP_MAX}] s",
                2.0 * PI / peak,
                2.0 * 2.0 * PI / w_b
            ),
        });
    }
    lo = lo.max(w_floor);
    let top = hi.min(w_b);
    let (gx, gw) = gauss_legendre(8);
    let mut quad = Quadrature { panels: Vec::new(), x: gx, w: gw };
    // Initial panels: 48 geometric in ω.
    let n0: i32 = 48;
    let ratio = (top / lo).powf(1.0 / n0 as f64);
    quad.panels = (0..n0).map(|i| (lo * ratio.powi(i), if i + 1 == n0 { top } else { lo * ratio.powi(i + 1) })).collect();
    let nd_at = |om: f64| -> C64 {
        let (e, r) = table.forces_at(om);
        surge_nd_forces(om, e, r, &setup)
    };
    let h2_nd = |om: f64| -> f64 { nd_at(om).norm_sqr() * spectrum.density(om) };
    // Refinement on the no-drag spectrum.
    refine(&mut quad, &h2_nd, tolerance);
    let gap_modes = table.modes;
    let mut grid = TetherGrid::for_inset(geometry.gap(), gap_modes, dynamics.inset);
    let cd = dynamics.cd;
    let mut beta_start: Option<[f64; 2]> = None;
    let mut iterations = 0usize;
    let mut result: Option<([f64; 2], DragOutcome)> = None;
    for _round in 0..5 {
        let nodes = build_nodes(&quad, &table, &setup, spectrum);
        if beta_start.is_none() {
            beta_start = no_drag_beta(&nodes, &setup, &grid);
        }
        let nf: Vec<(f64, f64, &FluidAt)> = nodes.iter().map(|n| (n.weight, n.s_eta, &n.fluid)).collect();
        let it = iterate_drag_map(&setup, beta_start, |b| {
            let var = tether_variances(&nf, &setup, &grid, b)?;
            let g = beta_of(cd, &grid, &var);
            if g.iter().all(|v| v.is_finite()) {
                Ok(g)
            } else {
                Err(TetherError::StringResonance { omega: 0.0 })
            }
        });
        let (beta, evals, outcome) = match it {
            Ok(x) => x,
            Err(_) => ([f64::NAN; 2], 0, DragOutcome::NotConverged { residual: f64::NAN }),
        };
        iterations += evals;
        result = Some((beta, outcome));
        if !outcome.is_converged() {
            break;
        }
        // End layers of the strings at the highest frequency.
        let mut changed = false;
        for n in nodes.iter().rev().take(1).chain(nodes.iter().take(1)) {
            for b in beta {
                if let Ok(st) = StringResponse::new(&setup.tether, n.omega, b / n.omega, 0) {
                    if !grid.resolves(st.a) {
                        grid = grid.refined(st.a);
                        changed = true;
                    }
                }
            }
        }
        let h2_d = |om: f64| -> f64 {
            match coupled_unit(&table.at(om), &setup, beta) {
                Ok((s, _)) => s.norm_sqr() * spectrum.density(om),
                Err(_) => f64::INFINITY,
            }
        };
        let before = quad.panels.len();
        refine(&mut quad, &h2_d, tolerance);
        if quad.panels.len() == before && !changed {
            break;
        }
        beta_start = Some(beta);
    }
    let (beta, outcome) = result.expect("one round ran");
    let nodes = build_nodes(&quad, &table, &setup, spectrum);
    let mut spec = Vec::with_capacity(nodes.len());
    let (mut m_d, mut m_nd) = ([0.0; 2], [0.0; 2]);
    for n in &nodes {
        let s_d = match coupled_unit(&n.fluid, &setup, beta) {
            Ok((s, _)) if beta.iter().all(|b| b.is_finite()) => s.norm_sqr() * n.s_eta,
            _ => f64::NAN,
        };
        let s_nd = n.surge_nd.norm_sqr() * n.s_eta;
        m_d[0] += n.weight * s_d;
        m_d[1] += n.weight * s_d * n.omega * n.omega;
        m_nd[0] += n.weight * s_nd;
        m_nd[1] += n.weight * s_nd * n.omega * n.omega;
        spec.push(SpectrumPoint { omega: n.omega, weight: n.weight, s_eta: n.s_eta, s_surge: s_d, s_surge_no_drag: s_nd });
    }
    // Quadrature error estimates (panel vs halves) at the final β.
    let err_nd = quad_error(&quad, &h2_nd);
    let err_d = quad_error(&quad, &|om: f64| match coupled_unit(&table.at(om), &setup, beta) {
        Ok((s, _)) => s.norm_sqr() * spectrum.density(om),
        Err(_) => f64::NAN,
    });
    // High-frequency tail above ω_b.
    let mut tail_err = [0.0f64; 2];
    if hi > w_b {
        let tails = [
            tail(&|om| nd_at(om).norm_sqr(), spectrum, w_b, hi),
            tail(
                &|om| match coupled_unit(&table.at(om), &setup, beta) {
                    Ok((s, _)) => s.norm_sqr(),
                    Err(_) => f64::NAN,
                },
                spectrum,
                w_b,
                hi,
            ),
        ];
        for i in 0..2 {
            m_nd[i] += tails[0].0[i];
            m_d[i] += tails[1].0[i];
        }
        tail_err = [tails[0].1, tails[1].1];
    }
    let accuracy = (0.5 * (err_nd[0] + tail_err[0]) / m_nd[0]).max(0.5 * (err_d[0] + tail_err[1]) / m_d[0]);
    let duration = echo.duration;
    let surge = SurgeStats::new(m_d[0], m_d[1], duration);
    let surge_no_drag = SurgeStats::new(m_nd[0], m_nd[1], duration);
    for tz in [surge.tz, surge_no_drag.tz] {
        if duration < tz {
            return Err(ParamError { parameter: "duration", message: format!("{duration} s is shorter than the surge's mean zero-crossing period Tz = {tz:.4} s; valid range is [Tz, 1e7] s") });
        }
    }
    let mut transfer = Vec::with_capacity(periods.len());
    if !periods.is_empty() {
        crate::params::validate_periods(periods)?;
        for &t in periods {
            let om = 2.0 * PI / t;
            let f = if table.covers(om) {
                table.at(om)
            } else {
                *fluid_solves += 1;
                let mut s = planner.problem(geometry).solve(t);
                s.ensure_gap_modes(gap_modes);
                FluidAt::from_solution(&s, setup.tether_positions())
            };
            let s_d = if beta.iter().all(|b| b.is_finite()) { coupled_unit(&f, &setup, beta).ok().map(|(s, _)| s.norm()) } else { None };
            transfer.push(TransferPoint { period: t, omega: om, surge_over_a: s_d.filter(|v| v.is_finite()), surge_over_a_no_drag: surge_nd_unit(&f, &setup).norm() });
        }
    }
    Ok(SeaResponse {
        method: geometry.method.name(),
        sea: echo,
        surge,
        surge_no_drag,
        beta,
        iterations,
        converged: outcome.is_converged(),
        status: outcome.as_str(),
        residual: outcome.residual().unwrap_or(f64::NAN),
        accuracy,
        gap_truncated: matches!(geometry.method, crate::params::FluidMethod::Galerkin { .. }) && {
            let (l, eps) = (geometry.gap(), setup.dynamics.inset);
            !crate::fluid::galerkin::gap_series_converged(l, eps) || crate::fluid::galerkin::wanted_gap_modes(l, eps) > crate::fluid::galerkin::TRUNCATED_GAP_MODES
        },
        spectrum: spec,
        transfer,
    })
}

fn build_nodes(quad: &Quadrature, table: &FluidTable, setup: &DynamicSetup, spectrum: &WaveSpectrum) -> Vec<Node> {
    let mut nodes = Vec::with_capacity(quad.panels.len() * quad.x.len());
    for &(a, b) in &quad.panels {
        for (om, w) in quad.nodes_of(a, b) {
            let fluid = table.at(om);
            let surge_nd = surge_nd_unit(&fluid, setup);
            nodes.push(Node { omega: om, weight: w, s_eta: spectrum.density(om), fluid, surge_nd });
        }
    }
    nodes
}

/// Per-panel |I(panel) - I(halves)| summed, for (m0, m2).
fn quad_error(quad: &Quadrature, f: &dyn Fn(f64) -> f64) -> [f64; 2] {
    let mut e = [0.0; 2];
    for &(a, b) in &quad.panels {
        let whole = panel_moments(quad, a, b, f);
        let m = 0.5 * (a + b);
        let l = panel_moments(quad, a, m, f);
        let r = panel_moments(quad, m, b, f);
        for i in 0..2 {
            e[i] += (whole[i] - l[i] - r[i]).abs();
        }
    }
    e
}

/// Bisects panels until Σ|I(panel) - I(halves)| ≤ tolerance × total for m0
/// and m2 of `f` (the spectral density of the response).
fn refine(quad: &mut Quadrature, f: &dyn Fn(f64) -> f64, tolerance: f64) {
    for _ in 0..30 {
        let ests: Vec<([f64; 2], [f64; 2])> = quad
            .panels
            .iter()
            .map(|&(a, b)| {
                let whole = panel_moments(quad, a, b, f);
                let m = 0.5 * (a + b);
                let l = panel_moments(quad, a, m, f);
                let r = panel_moments(quad, m, b, f);
                ([(whole[0] - l[0] - r[0]).abs(), (whole[1] - l[1] - r[1]).abs()], [l[0] + r[0], l[1] + r[1]])
            })
            .collect();
        let total = ests.iter().fold([0.0; 2], |t, e| [t[0] + e.1[0], t[1] + e.1[1]]);
        let err = ests.iter().fold([0.0; 2], |t, e| [t[0] + e.0[0], t[1] + e.0[1]]);
        if (0..2).all(|i| err[i] <= tolerance * total[i]) || quad.panels.len() > 20000 || total[0].is_nan() || total[0] <= 0.0 {
            return;
        }
        let n = quad.panels.len() as f64;
        let mut next = Vec::with_capacity(quad.panels.len() * 2);
        for (&(a, b), e) in quad.panels.iter().zip(&ests) {
            if (0..2).any(|i| e.0[i] > 0.25 * tolerance * total[i] / n) {
                let m = 0.5 * (a + b);
                next.push((a, m));
                next.push((m, b));
            } else {
                next.push((a, b));
            }
        }
        quad.panels = next;
    }
}

/// (m0, m2) of the response above ω_b to ω_hi with |S/A|² extrapolated as
/// the power law fitted between 0.9 ω_b and ω_b, and the difference to the
/// asymptotic ω⁻⁸ law (the uncertainty on m0).
fn tail(h2: &dyn Fn(f64) -> f64, spectrum: &WaveSpectrum, wb: f64, hi: f64) -> ([f64; 2], f64) {
    let (a, b) = (h2(0.9 * wb), h2(wb));
    let p = (a / b).ln() / (1.0f64 / 0.9).ln();
    let (x, w) = gauss_legendre(8);
    let moments = |p: f64| {
        let mut m = [0.0; 2];
        let u_end = (hi / wb).ln();
        let panels = 8;
        let h = u_end / panels as f64;
        for i in 0..panels {
            for (xi, wi) in x.iter().zip(&w) {
                let u = (i as f64 + 0.5 * (xi + 1.0)) * h;
                let om = wb * u.exp();
                let v = b * (-p * u).exp() * spectrum.density(om) * om * 0.5 * h * wi;
                m[0] += v;
                m[1] += v * om * om;
            }
        }
        m
    };
    let m = moments(p);
    let m8 = moments(8.0);
    (m, (m[0] - m8[0]).abs())
}
