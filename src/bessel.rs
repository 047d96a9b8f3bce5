//! Bessel functions of fractional order for the Galerkin fluid solver
//! (docs/model.md §10.5): `J_{ν+k}(x)` and the exponentially scaled
//! `e^{-x} I_{ν+k}(x)` for real x ≥ 0 and a run of orders ν, ν+1, ν+2, …
//! (0 ≤ ν < 1), plus the Γ function and the Hankel coefficients a_k(μ).
//! Everything is dimensionless; pure Rust, no allocation in the hot paths;
//! elementary functions from the `libm` crate, the same bits on every target
//! (the Galerkin solve amplifies a last-bit difference to ~1e-10).
//!
//! Methods:
//! * `J`, x < [`HANKEL_MIN_X`] or orders reaching past x: Miller's backward
//!   recurrence normalised with the Neumann sum
//!   `(x/2)^ν = Σ_k (ν+2k) Γ(ν+k)/k! J_{ν+2k}(x)` (all terms of one sign up
//!   to the turning point, so no cancellation for moderate x);
//! * `J`, x ≥ [`HANKEL_MIN_X`]: the Hankel asymptotic expansion (P, Q series,
//!   summed to machine precision) for the two lowest orders, then forward
//!   recurrence, stable while the order stays below x;
//! * `e^{-x} I`: Miller's backward recurrence (always stable for I)
//!   normalised with the Gegenbauer sum
//!   `Σ_k (ν+k) Γ(2ν+k)/k! I_{ν+k}(x) = Γ(2ν)/Γ(ν) (x/2)^ν e^x`, whose terms
//!   are all positive, so the scaled values cannot overflow however large x.
//!
//! Accuracy: about 1e-15 relative where the function is not near a zero
//! (tests/bessel.rs checks closed forms at ν = 1/2, quadrature of the Poisson
//! integral at ν = 1/6, 5/6, Wronskians and recurrences).
//! Known failure modes: negative x or ν outside [0, 1) are refused by panic
//! (programming error); orders far above ~1e4 or x above ~1e7 are slow
//! (the backward recurrence starts past max(x, order)).

use std::f64::consts::PI;

/// Below this argument `J` uses Miller's algorithm, above it the Hankel
/// expansion seeds a forward recurrence.
pub const HANKEL_MIN_X: f64 = 25.0;

const LANCZOS_G: f64 = 7.0;
// The published Lanczos (g = 7, n = 9) coefficients, kept digit for digit.
#[allow(clippy::excessive_precision)]
const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_93,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_13,
    -176.615_029_162_140_59,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_571_6e-6,
    1.505_632_735_149_311_6e-7,
];

/// Γ(x) for real x (Lanczos, g = 7; about 1e-15 relative). Poles give ±inf.
pub fn gamma(x: f64) -> f64 {
    if x < 0.5 {
        let s = libm::sin(PI * x);
        if s == 0.0 {
            return f64::INFINITY;
        }
        return PI / (s * gamma(1.0 - x));
    }
    // Exact for small positive integers (avoids 1e-15 noise in factorials).
    if x == x.floor() && x <= 30.0 {
        let mut f = 1.0;
        let mut k = 2.0;
        while k < x {
            f *= k;
            k += 1.0;
        }
        return f;
    }
    let x = x - 1.0;
    let mut a = LANCZOS[0];
    let t = x + LANCZOS_G + 0.5;
    for (i, c) in LANCZOS.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * PI).sqrt() * libm::pow(t, x + 0.5) * libm::exp(-t) * a
}

/// Hankel coefficient `a_k(μ) = Π_{l=1}^{k} (4μ² - (2l-1)²) / (k! 8^k)`.
pub fn hankel_coefficient(mu: f64, k: usize) -> f64 {
    let m4 = 4.0 * mu * mu;
    let mut a = 1.0;
    for l in 1..=k {
        let o = (2 * l - 1) as f64;
        a *= (m4 - o * o) / (8.0 * l as f64);
    }
    a
}

/// Hankel P, Q series of `J_μ(x) = √(2/(πx)) (P cos χ - Q sin χ)`,
/// χ = x - μπ/2 - π/4, summed until the terms fall below round-off (or
/// start to grow: the series is asymptotic).
fn hankel_pq(mu: f64, x: f64) -> (f64, f64) {
    let m4 = 4.0 * mu * mu;
    let inv8x = 0.125 / x;
    let (mut p, mut q) = (1.0, 0.0);
    let mut term = 1.0f64;
    let mut last = f64::INFINITY;
    for k in 1..200 {
        let o = (2 * k - 1) as f64;
        term *= (m4 - o * o) * inv8x / k as f64;
        let a = term.abs();
        if a > last {
            break;
        }
        last = a;
        // t_k enters P (k even) or Q (k odd) with sign (-1)^{floor(k/2)}.
        let sign = if (k / 2) % 2 == 0 { 1.0 } else { -1.0 };
        if k % 2 == 0 {
            p += sign * term;
        } else {
            q += sign * term;
        }
        if a < 1e-18 * p.abs().max(q.abs()) {
            break;
        }
    }
    (p, q)
}

/// J_μ(x) from the Hankel expansion alone (x large compared with μ²),
/// given (sin x, cos x) and (sin, cos) of the phase (μ/2 + 1/4)π.
fn bessel_j_hankel(mu: f64, x: f64, (sx, cx): (f64, f64), (sp, cp): (f64, f64)) -> f64 {
    let (p, q) = hankel_pq(mu, x);
    let cos_chi = cx * cp + sx * sp;
    let sin_chi = sx * cp - cx * sp;
    (2.0 / (PI * x)).sqrt() * (p * cos_chi - q * sin_chi)
}

fn check_order(nu: f64, x: f64) {
    assert!((0.0..1.0).contains(&nu), "bessel: base order ν = {nu} must lie in [0, 1)");
    assert!(x >= 0.0 && x.is_finite(), "bessel: argument x = {x} must be finite and ≥ 0");
}

/// Checks (ν, x) and fills the runs that need no recurrence: none asked
/// for, or x = 0 (J and e^{-x}I alike: 1 for order 0, else 0). True when
/// `out` is done.
fn trivial_run(nu: f64, x: f64, out: &mut [f64]) -> bool {
    check_order(nu, x);
    if out.is_empty() {
        return true;
    }
    if x == 0.0 {
        out.iter_mut().for_each(|v| *v = 0.0);
        if nu == 0.0 {
            out[0] = 1.0;
        }
        return true;
    }
    false
}

/// Writes `J_{ν+k}(x)` for k = 0..out.len() (0 ≤ ν < 1, x ≥ 0).
pub fn bessel_j_orders(nu: f64, x: f64, out: &mut [f64]) {
    BesselJOrders::new(nu).eval_with(x, libm::sincos(x), out)
}

/// The runs `J_{ν+k}(x)`, k = 0, 1, …, of one base order ν (0 ≤ ν < 1) at
/// many x: what depends on ν alone (Γ(ν+1) of the Neumann sum, the Hankel
/// phase (ν/2 + 1/4)π) is computed once.
#[derive(Clone, Copy, Debug)]
pub struct BesselJOrders {
    nu: f64,
    /// Γ(ν+1).
    gamma_nu1: f64,
    /// (sin, cos) of (ν/2 + 1/4)π.
    phase: (f64, f64),
}

impl BesselJOrders {
    /// The run of base order ν (panics unless 0 ≤ ν < 1: a programming error).
    pub fn new(nu: f64) -> Self {
        check_order(nu, 0.0);
        BesselJOrders { nu, gamma_nu1: gamma(nu + 1.0), phase: libm::sincos((0.5 * nu + 0.25) * PI) }
    }

    /// Writes `J_{ν+k}(x)` for k = 0..out.len() (x ≥ 0), with
    /// `sin_cos = (sin x, cos x)` supplied by a caller that evaluates
    /// several base orders at the same x.
    pub fn eval_with(&self, x: f64, sin_cos: (f64, f64), out: &mut [f64]) {
        let nu = self.nu;
        if trivial_run(nu, x, out) {
            return;
        }
        let count = out.len();
        let top = nu + (count - 1) as f64;
        if x >= HANKEL_MIN_X && top + 1.0 < x {
            // Phase (ν/2 + 1/4)π; for ν + 1 it advances by π/2.
            let (sp, cp) = self.phase;
            out[0] = bessel_j_hankel(nu, x, sin_cos, (sp, cp));
            if count > 1 {
                out[1] = bessel_j_hankel(nu + 1.0, x, sin_cos, (cp, -sp));
            }
            for k in 2..count {
                let mu = nu + (k - 1) as f64;
                out[k] = 2.0 * mu / x * out[k - 1] - out[k - 2];
            }
            return;
        }
        miller_j(nu, self.gamma_nu1, x, out);
    }
}

/// Miller's backward recurrence for J with the Neumann-sum normalisation
/// (`g1` = Γ(ν+1)).
fn miller_j(nu: f64, g1: f64, x: f64, out: &mut [f64]) {
    let count = out.len();
    let reach = (count as f64).max(x);
    // Start well past the turning point: the minimal solution then
    // dominates by a factor ~ e^{-30} before reaching order max(x, count).
    let mut start = (reach + 30.0 + (40.0 * reach).sqrt()).ceil() as usize;
    if start % 2 == 1 {
        start += 1;
    }
    // Neumann coefficients c_k = (ν+2k) Γ(ν+k)/k! of the even orders 2k
    // (c_0 = νΓ(ν) = Γ(ν+1)), from g_k = Γ(ν+k)/k!, g_1 = Γ(ν+1).
    let kmax = start / 2;
    let mut coef = Vec::with_capacity(kmax + 1);
    coef.push(g1);
    let mut g = g1;
    for k in 1..=kmax {
        coef.push((nu + 2.0 * k as f64) * g);
        g *= (nu + k as f64) / (k + 1) as f64;
    }
    let mut f_next = 0.0; // f_{L+1}
    let mut f = 1e-280; // f_L
    let mut sum = 0.0;
    for idx in (0..=start).rev() {
        if idx % 2 == 0 {
            sum += coef[idx / 2] * f;
        }
        if idx < count {
            out[idx] = f;
        }
        if idx == 0 {
            break;
        }
        let mu = nu + idx as f64;
        let f_prev = 2.0 * mu / x * f - f_next;
        f_next = f;
        f = f_prev;
        if f.abs() > 1e250 {
            // Rescale everything accumulated so far.
            let s = 1e-250;
            f *= s;
            f_next *= s;
            sum *= s;
            for v in out.iter_mut().take(count).skip(idx.min(count)) {
                *v *= s;
            }
        }
    }
    let norm = libm::pow(0.5 * x, nu) / sum;
    out.iter_mut().for_each(|v| *v *= norm);
}

/// Writes `e^{-x} I_{ν+k}(x)` for k = 0..out.len() (0 ≤ ν < 1, x ≥ 0).
pub fn bessel_i_scaled_orders(nu: f64, x: f64, out: &mut [f64]) {
    if trivial_run(nu, x, out) {
        return;
    }
    let count = out.len();
    // I_{ν+k}(x) e^{-x} ~ e^{-k²/(2x)}/√(2πx) for k ≪ x, and decays like
    // (x/2)^k/k! for k ≫ x: start where both are below e^{-45}.
    let start = count + 40 + (90.0 * x).sqrt().ceil() as usize;
    // Normalisation coefficients (ν+k) p_k, p_k = Γ(2ν+k)/k! (ν > 0), or the
    // plain e^x = I_0 + 2 Σ I_k for ν = 0.
    let mut p = if nu > 0.0 { gamma(2.0 * nu) } else { 1.0 };
    let mut coef = Vec::with_capacity(start + 1);
    for k in 0..=start {
        let c = if nu > 0.0 {
            (nu + k as f64) * p
        } else if k == 0 {
            1.0
        } else {
            2.0
        };
        coef.push(c);
        if nu > 0.0 {
            p *= (2.0 * nu + k as f64) / (k + 1) as f64;
        }
    }
    let mut f_next = 0.0;
    let mut f = 1e-280;
    let mut sum = 0.0;
    for idx in (0..=start).rev() {
        sum += coef[idx] * f;
        if idx < count {
            out[idx] = f;
        }
        if idx == 0 {
            break;
        }
        let mu = nu + idx as f64;
        let f_prev = 2.0 * mu / x * f + f_next;
        f_next = f;
        f = f_prev;
        if f.abs() > 1e250 {
            let s = 1e-250;
            f *= s;
            f_next *= s;
            sum *= s;
            for v in out.iter_mut().take(count).skip(idx.min(count)) {
                *v *= s;
            }
        }
    }
    let rhs = if nu > 0.0 { gamma(2.0 * nu) / gamma(nu) * libm::pow(0.5 * x, nu) } else { 1.0 };
    let norm = rhs / sum;
    out.iter_mut().for_each(|v| *v *= norm);
}

/// J_μ(x) for μ ≥ 0, x ≥ 0.
pub fn bessel_j(mu: f64, x: f64) -> f64 {
    let n = mu.floor();
    let mut out = vec![0.0; n as usize + 1];
    bessel_j_orders(mu - n, x, &mut out);
    out[n as usize]
}

/// e^{-x} I_μ(x) for μ ≥ 0, x ≥ 0.
pub fn bessel_i_scaled(mu: f64, x: f64) -> f64 {
    let n = mu.floor();
    let mut out = vec![0.0; n as usize + 1];
    bessel_i_scaled_orders(mu - n, x, &mut out);
    out[n as usize]
}
