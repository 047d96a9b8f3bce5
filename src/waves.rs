//! Linear water waves over a flat bed: dispersion roots and vertical modes.
//!
//! Conventions (docs/model.md): time factor `e^{-iσt}`, z up from the still water
//! line, seabed at z = -h. σ in rad/s, wavenumbers in 1/m, lengths in m.
//!
//! * Propagating root k > 0 of `σ² = g k tanh(kh)`, and its inverse σ(k)
//!   ([`omega_of_k`]).
//! * Evanescent roots K_n, n = 2..N, of `σ² = -g K_n tan(K_n h)` with
//!   `(n - 3/2)π < K_n h < (n - 1)π`, found as the offset ε = (n-1)π - K_n h
//!   solving `ε = atan(νh/((n-1)π - ε))` (ν = σ²/g) by safeguarded Newton
//!   in ε ([`evanescent_root_offsets`], the crate's one root finder: the
//!   Galerkin solver needs ε itself to full relative precision).
//!
//! Vertical modes are kept in *scaled* form so nothing overflows in deep water
//! (kh up to several hundred) and nothing vanishes at high frequency:
//! `Z̃_1 = cosh k(z+h)/cosh kh` (equal to 1 at the surface, the paper's Z_1)
//! and `Z̃_n = cos K_n(z+h)` for n ≥ 2 (not divided by cos K_n h, which tends
//! to 0 as σ → ∞). Gap modes are `Y_m = cos λ_m(z+h)`, `λ_m = (m-1)π/(h-d)`.
//!
//! * Chebyshev–Lobatto nodes on an interval ([`chebyshev_lobatto`]), the
//!   samples of the frequency fits.
//! * `r e^{iθ}` and |z| ([`polar`], [`modulus`]) from libm.
//!
//! Elementary functions come from the `libm` crate, the same bits on every
//! target (the Galerkin solve amplifies a last-bit difference to ~1e-10).
//!
//! Failure modes: none for finite positive σ, h, g; callers validate inputs.

use num_complex::Complex64;

/// σ (rad/s) of the propagating wavenumber k (1/m): `σ = √(g k tanh kh)`,
/// the inverse of [`propagating_wavenumber`].
pub fn omega_of_k(k: f64, depth: f64, gravity: f64) -> f64 {
    (gravity * k * libm::tanh(k * depth)).sqrt()
}

/// Chebyshev–Lobatto points of degree `n` (≥ 1) on [lo, hi],
/// `x_j = mid + half cos(πj/n)`, j = 0..=n: from `hi` down to `lo`, the
/// ends exact.
pub fn chebyshev_lobatto(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    (0..=n)
        .map(|j| match j {
            0 => hi,
            _ if j == n => lo,
            _ => mid + half * libm::cos(std::f64::consts::PI * j as f64 / n as f64),
        })
        .collect()
}

/// Propagating wavenumber k (1/m) solving `σ² = g k tanh(kh)`.
pub fn propagating_wavenumber(omega: f64, depth: f64, gravity: f64) -> f64 {
    let c = omega * omega * depth / gravity; // = x tanh x, x = kh
    // Bracket: x > max(c, sqrt c) (tanh x < min(1, x)) and
    // x < (c + sqrt(c² + 4c))/2 (tanh x > x/(1+x)).
    let mut lo = c.max(c.sqrt());
    let mut hi = 0.5 * (c + (c * c + 4.0 * c).sqrt());
    if hi <= lo {
        hi = lo * (1.0 + 1e-15) + 1e-300;
    }
    let f = |x: f64| x * libm::tanh(x) - c;
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let t = libm::tanh(x);
        let fx = x * t - c;
        if fx == 0.0 {
            break;
        }
        if fx > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let dfx = t + x * (1.0 - t * t);
        let mut xn = x - fx / dfx;
        if !(xn > lo && xn < hi) {
            xn = 0.5 * (lo + hi);
        }
        if (xn - x).abs() <= 1e-16 * x {
            x = xn;
            break;
        }
        x = xn;
    }
    // One polishing step, kept only if it reduces the residual.
    let t = libm::tanh(x);
    let xp = x - f(x) / (t + x * (1.0 - t * t));
    if f(xp).abs() < f(x).abs() {
        x = xp;
    }
    x / depth
}

/// Evanescent wavenumbers K_2..K_{count+1} (1/m), `σ² = -g K tan(K h)`.
/// Returns `count` values, the n-th in `((n-3/2)π, (n-1)π)/h`, as
/// K_n h = (n-1)π - ε from [`evanescent_root_offsets`].
pub fn evanescent_wavenumbers(omega: f64, depth: f64, gravity: f64, count: usize) -> Vec<f64> {
    let c = omega * omega * depth / gravity;
    let mut eps = vec![0.0; count];
    evanescent_root_offsets(c, 1, &mut eps);
    // (n-1)π in double-double (the f64 π is 1.2e-16 short), so K_n h is the
    // true root rounded once: tan(K_n h) near its pole (νh ≫ (n-1)π) is
    // sensitive to the last ulp.
    const PI_LO: f64 = 1.2246467991473532e-16;
    eps.iter()
        .enumerate()
        .map(|(i, &e)| {
            let m = (i + 1) as f64;
            let hi = m * std::f64::consts::PI;
            let lo = m.mul_add(std::f64::consts::PI, -hi) + m * PI_LO;
            ((hi - e) + lo) / depth
        })
        .collect()
}

/// Root offsets ε_m = mπ - K_{m+1} h (m = m0, m0+1, …, written to `out`;
/// m ≥ 1, c ≥ 0) of x + arctan(c/x) = mπ, c = νh, i.e. of the dispersion
/// relation c = (mπ - ε) tan ε, by Newton (docs/model.md §3) on
/// F(ε) = arctan(c/(mπ - ε)) - ε. For c < mπ/5 the start is the large-m
/// series ε ≈ c/M + α/M³ + (2cα - c²α + c⁴/3 - 2c⁵/15)/M⁵ (M = mπ,
/// α = c² - c³/3), good to O((c/M)^7), so one step is enough; otherwise
/// ε0 = arctan(c/M), from which Newton converges monotonically. For
/// c < M/10 and M > 100 exactly one step is taken; otherwise iteration
/// stops when the quadratic estimate of the remaining error, Δ² f''/(2f'),
/// is below 1e-17 ε (it was 1e-17 M, which left ε only ~1e-14 relative
/// for c ≳ M/10; one more step at most). Working in ε keeps its full
/// relative precision (tests/waves.rs checks 1e-15) (the
/// Galerkin band sums need ε itself, not only K). The one root finder of
/// the crate: [`evanescent_wavenumbers`] and the Galerkin solver use it.
pub fn evanescent_root_offsets(c: f64, m0: usize, out: &mut [f64]) {
    for (idx, o) in out.iter_mut().enumerate() {
        let big = (m0 + idx) as f64 * std::f64::consts::PI;
        let mut eps = if c < 0.2 * big {
            let inv = 1.0 / big;
            let inv2 = inv * inv;
            let c2 = c * c;
            let alpha = c2 - c2 * c / 3.0;
            let beta = 2.0 * c * alpha - c2 * alpha + c2 * c2 / 3.0 - 2.0 * c2 * c2 * c / 15.0;
            inv * (c + inv2 * (alpha + inv2 * beta))
        } else {
            libm::atan(c / big)
        };
        if c < 0.1 * big && big > 100.0 {
            // Start error ≲ (c/M)^7 ≤ 1e-7: after one step (c/x³)·1e-14, far
            // below round-off, so no convergence test is needed.
            let x = big - eps;
            let f = libm::atan(c / x) - eps;
            *o = eps + f / (1.0 - c / (x * x + c * c));
            continue;
        }
        // Bracket of ε: (0, π/2).
        let (mut lo, mut hi) = (0.0f64, 0.5 * std::f64::consts::PI);
        for _ in 0..100 {
            let x = big - eps;
            let r2 = x * x + c * c;
            let f = libm::atan(c / x) - eps; // decreasing in ε
            if f > 0.0 {
                lo = lo.max(eps);
            } else if f < 0.0 {
                hi = hi.min(eps);
            } else {
                break;
            }
            let df = 1.0 - c / r2; // -dF/dε
            let step = f / df;
            let mut en = eps + step;
            if !(en > lo && en < hi) {
                en = 0.5 * (lo + hi);
            }
            let curv = c * x / (r2 * r2 * df); // f''/(2f')
            eps = en;
            if step * step * curv <= 1e-17 * eps || step.abs() <= 1e-17 * eps {
                break;
            }
        }
        *o = eps;
    }
}

/// Group velocity c_g = (σ/2k)(1 + 2kh/sinh 2kh) in m/s, overflow-free.
pub fn group_velocity(omega: f64, k: f64, depth: f64) -> f64 {
    let x = 2.0 * k * depth;
    // 2kh / sinh 2kh = 2x e^{-x} / (1 - e^{-2x}); series for tiny x.
    let ratio = if x < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        2.0 * x * libm::exp(-x) / (-libm::expm1(-2.0 * x))
    };
    omega / (2.0 * k) * (1.0 + ratio)
}

/// `r e^{iθ}` from libm's cos and sin, the same bits on every target
/// (`Complex64::from_polar` would use the platform's).
pub fn polar(r: f64, theta: f64) -> Complex64 {
    let (s, c) = libm::sincos(theta);
    Complex64::new(r * c, r * s)
}

/// |z| by libm's hypot, the same bits on every target (`Complex64::norm`
/// would use the platform's).
pub fn modulus(z: Complex64) -> f64 {
    libm::hypot(z.re, z.im)
}

/// `sinh(k a) / cosh(k h)` for 0 ≤ a ≤ h, without overflow.
pub fn sinh_over_cosh(k: f64, a: f64, h: f64) -> f64 {
    // e^{k(a-h)} (1 - e^{-2ka}) / (1 + e^{-2kh})
    libm::exp(k * (a - h)) * (-libm::expm1(-2.0 * k * a)) / (1.0 + libm::exp(-2.0 * k * h))
}

/// `cosh(k a) / cosh(k h)` for 0 ≤ a ≤ h, without overflow.
pub fn cosh_over_cosh(k: f64, a: f64, h: f64) -> f64 {
    libm::exp(k * (a - h)) * (1.0 + libm::exp(-2.0 * k * a)) / (1.0 + libm::exp(-2.0 * k * h))
}

/// sin(x)/x with the limit 1 at x = 0.
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0 * (1.0 - x * x / 20.0)
    } else {
        libm::sin(x) / x
    }
}

/// The vertical eigenfunctions of one frequency and their integrals.
///
/// Index 0 is the propagating mode (the paper's n = 1), index n ≥ 1 the
/// evanescent mode n + 1. `kx[n]` is the horizontal decay rate K_n used in
/// `e^{±K_n x}`; for the propagating mode K_1 = -ik is kept as `k` and the
/// caller applies the factor -i.
#[derive(Clone, Debug)]
pub struct VerticalModes {
    /// Propagating wavenumber k (1/m).
    pub k: f64,
    /// K_n (1/m) for every mode; `kx[0] = k` (meaning K_1 = -ik).
    pub kx: Vec<f64>,
    /// N_n = ∫_{-h}^0 Z̃_n² dz (m).
    pub norm: Vec<f64>,
    /// W_n = ∫_{-d}^0 Z̃_n dz (m): projection on the wetted wall.
    pub wall: Vec<f64>,
    /// G[n][m] = ∫_{-h}^{-d} Z̃_n Y_m dz (m), stored row-major n * gap + m.
    pub gap_inner: Vec<f64>,
    /// Number of gap modes (columns of `gap_inner`).
    pub gap_count: usize,
}

impl VerticalModes {
    /// Builds `count` full-depth modes and their inner products with
    /// `gap_count` gap modes for depth h, draft d.
    pub fn new(omega: f64, depth: f64, draft: f64, gravity: f64, count: usize, gap_count: usize) -> Self {
        let h = depth;
        let l = depth - draft;
        let k = propagating_wavenumber(omega, h, gravity);
        let mut kx = Vec::with_capacity(count);
        kx.push(k);
        kx.extend(evanescent_wavenumbers(omega, h, gravity, count.saturating_sub(1)));
        let pi = std::f64::consts::PI;
        let mut norm = Vec::with_capacity(count);
        let mut wall = Vec::with_capacity(count);
        let mut gap_inner = vec![0.0; count * gap_count];
        for (n, &kn) in kx.iter().enumerate() {
            if n == 0 {
                // (h/2)/cosh²kh + tanh(kh)/(2k)
                let e = libm::exp(-2.0 * kn * h);
                let sech2 = 4.0 * e / ((1.0 + e) * (1.0 + e));
                let tanh = (-libm::expm1(-2.0 * kn * h)) / (1.0 + e);
                norm.push(0.5 * h * sech2 + tanh / (2.0 * kn));
                wall.push((tanh - sinh_over_cosh(kn, l, h)) / kn);
                let s = sinh_over_cosh(kn, l, h);
                for m in 0..gap_count {
                    let lam = m as f64 * pi / l;
                    let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
                    gap_inner[n * gap_count + m] = sign * kn * s / (kn * kn + lam * lam);
                }
            } else {
                norm.push(0.5 * h + libm::sin(2.0 * kn * h) / (4.0 * kn));
                wall.push((libm::sin(kn * h) - libm::sin(kn * l)) / kn);
                for m in 0..gap_count {
                    let lam = m as f64 * pi / l;
                    // ∫_0^ℓ cos K s cos λ s ds = K ℓ sinc((K-λ)ℓ)/(K+λ), exact
                    // because λℓ is a multiple of π; no 0/0 at K = λ.
                    gap_inner[n * gap_count + m] = kn * l * sinc((kn - lam) * l) / (kn + lam);
                }
            }
        }
        VerticalModes { k, kx, norm, wall, gap_inner, gap_count }
    }

    /// G_nm (0-based indices).
    #[inline]
    pub fn g(&self, n: usize, m: usize) -> f64 {
        self.gap_inner[n * self.gap_count + m]
    }

    /// Number of full-depth modes.
    pub fn len(&self) -> usize {
        self.kx.len()
    }

    /// True when no modes are kept.
    pub fn is_empty(&self) -> bool {
        self.kx.is_empty()
    }
}

/// Gap-mode wavenumber λ_m = (m-1)π/ℓ for 0-based index m (1/m).
#[inline]
pub fn gap_wavenumber(m: usize, gap_length: f64) -> f64 {
    m as f64 * std::f64::consts::PI / gap_length
}

/// ∫_{-h}^{-d} Y_m² dz: ℓ for the uniform mode, ℓ/2 otherwise (0-based m).
#[inline]
pub fn gap_norm(m: usize, gap_length: f64) -> f64 {
    if m == 0 {
        gap_length
    } else {
        0.5 * gap_length
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// σ(k(σ)) = σ to round-off from shallow to deep water (two independent
    /// paths: a closed form and a root finder).
    #[test]
    fn omega_of_k_inverts_the_dispersion_root() {
        let mut worst = 0.0f64;
        for &h in &[0.3, 20.0, 3000.0] {
            for &omega in &[0.1, 0.7, 3.1, 12.0] {
                let k = propagating_wavenumber(omega, h, 9.81);
                worst = worst.max((omega_of_k(k, h, 9.81) - omega).abs() / omega);
            }
        }
        eprintln!("worst relative error of σ(k(σ)): {worst:.2e}");
        assert!(worst < 3e-15, "{worst:e}");
    }

    /// The nodes are the extrema of T_n: cos(n acos(t)) = ±1 alternately.
    #[test]
    fn lobatto_nodes_are_the_extrema_of_the_chebyshev_polynomial() {
        let n = 9;
        let x = chebyshev_lobatto(2.0, 6.0, n);
        assert_eq!((x[0], x[n]), (6.0, 2.0));
        for (j, v) in x.iter().enumerate() {
            let t = (v - 4.0) / 2.0;
            let tn = libm::cos(n as f64 * libm::acos(t.clamp(-1.0, 1.0)));
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            assert!((tn - sign).abs() < 1e-13, "j = {j}: T_n = {tn}");
        }
    }
}
