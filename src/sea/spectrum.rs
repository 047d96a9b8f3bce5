//! Wave spectra the sea solver integrates over: JONSWAP (γ = 1 is
//! Pierson–Moskowitz) normalised so that 4√m0 = Hs over (0, ∞) exactly, and
//! a narrow Gaussian band for tests (docs/model.md §15).
//!
//! Conventions: one-sided spectra per rad/s (m²·s), ω in rad/s,
//! `m_n = ∫₀^∞ ω^n S(ω) dω`. The γ = 1 part of the JONSWAP normalisation
//! integrates in closed form (x = 5/4 (ω_p/ω)⁴):
//! `∫ω⁻⁵ exp(-5/4(ω_p/ω)⁴) dω = 1/(5ω_p⁴)`; the peak enhancement
//! `∫ω⁻⁵ exp(..)(γ^r - 1) dω` is a bump of width ~0.1 ω_p, integrated by
//! Gauss–Legendre panels over ω_p(1 ± 12 s) (beyond, γ^r - 1 < 1e-31).
//! Failure modes: none for a validated [`super::SeaState`] (ω ≤ 0 has
//! density 0).

use super::SeaState;
use crate::tether::gauss_legendre;
use std::f64::consts::PI;

/// Relative level of S_η (to its peak) that bounds its support.
pub const SUPPORT_LEVEL: f64 = 1e-12;

/// The JONSWAP spectrum of a sea state, normalised so that 4√m0 = Hs.
#[derive(Clone, Copy, Debug, PartialEq)]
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
#[derive(Clone, Copy, Debug, PartialEq)]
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
