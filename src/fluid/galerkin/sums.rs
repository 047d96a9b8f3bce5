//! Galerkin matching, part 2: the outer-region mode sums, their asymptotic
//! band and closed-form tails (Hurwitz zeta, oscillating sums, Hankel
//! products), from which the kernel K^R and the vector V are assembled per
//! period. Uses the constants of the module only (conventions: the
//! `galerkin` header).

use super::*;
use crate::waves;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Hurwitz ζ(s, a) = Σ_{m≥0} (m+a)^{-s}, s > 1, a ≥ 1 (Euler–Maclaurin
/// after ten explicit terms).
pub fn hurwitz_zeta(s: f64, a: f64) -> f64 {
    let mut sum = 0.0;
    let mut x = a;
    for _ in 0..10 {
        sum += libm::pow(x, -s);
        x += 1.0;
    }
    // Bernoulli B_{2j}/(2j)!
    const B: [f64; 7] = [
        1.0 / 12.0,
        -1.0 / 720.0,
        1.0 / 30240.0,
        -1.0 / 1209600.0,
        1.0 / 47900160.0,
        -691.0 / 1307674368000.0,
        1.0 / 74724249600.0,
    ];
    sum += libm::pow(x, 1.0 - s) / (s - 1.0) + 0.5 * libm::pow(x, -s);
    // (s)_{2j-1} x^{-s-2j+1}
    let mut poch = s; // (s)_1
    let mut xp = libm::pow(x, -s - 1.0);
    for (j, b) in B.iter().enumerate() {
        let term = b * poch * xp;
        sum += term;
        if term.abs() < 1e-18 * sum.abs() {
            break;
        }
        let k = 2.0 * (j + 1) as f64; // next (s)_{2j+1} = (s)_{2j-1} (s+2j-1)(s+2j)
        poch *= (s + k - 1.0) * (s + k);
        xp /= x * x;
    }
    sum
}

/// Stirling-derivative coefficients `k! S(r,k) / r!` for r, k ≤ 24: a
/// constant of the summation-by-parts tail, computed at compile time (no
/// input enters it).
pub(super) const STIRLING: [[f64; 25]; 25] = stirling_table();

pub(super) const fn stirling_table() -> [[f64; 25]; 25] {
    const N: usize = 25;
    // S(r,k) as f64 (exact up to 2^53, more than enough here).
    let mut s = [[0.0f64; N]; N];
    s[0][0] = 1.0;
    let mut r = 1;
    while r < N {
        let mut k = 1;
        while k <= r {
            s[r][k] = k as f64 * s[r - 1][k] + s[r - 1][k - 1];
            k += 1;
        }
        r += 1;
    }
    let mut fact = [1.0f64; N];
    let mut i = 1;
    while i < N {
        fact[i] = fact[i - 1] * i as f64;
        i += 1;
    }
    let mut out = [[0.0f64; N]; N];
    let mut r = 0;
    while r < N {
        let mut k = 0;
        while k < N {
            out[r][k] = fact[k] * s[r][k] / fact[r];
            k += 1;
        }
        r += 1;
    }
    out
}

/// `E(s, θ) = Σ_{m≥n0} m^{-s} e^{iθm}` (θ not a multiple of 2π: summation by
/// parts of order 8; θ ≡ 0: Hurwitz ζ).
pub(super) fn oscillating_sum(s: f64, theta: f64, n0: usize) -> C64 {
    let th = theta.rem_euclid(2.0 * PI);
    let n = n0 as f64;
    if th.min(2.0 * PI - th) < 1e-12 {
        return C64::new(hurwitz_zeta(s, n), 0.0);
    }
    let z = waves::polar(1.0, th);
    let one_minus = C64::new(1.0, 0.0) - z;
    let w = z / one_minus;
    let zn = waves::polar(1.0, (n * th).rem_euclid(2.0 * PI));
    let st = &STIRLING;
    // f^{(r)}(n) = (-1)^r (s)_r n^{-s-r}
    let nr = 20;
    let mut deriv = vec![0.0; nr + 1];
    let mut d = libm::pow(n, -s);
    for (r, dv) in deriv.iter_mut().enumerate() {
        *dv = d;
        d *= -(s + r as f64) / n;
    }
    let mut total = C64::new(0.0, 0.0);
    let mut wk = C64::new(1.0, 0.0);
    for k in 0..=8usize {
        // Δ^k f(n) = Σ_{r≥k} k! S(r,k)/r! f^{(r)}(n)
        let mut delta = 0.0;
        for r in k..=(k + 12).min(nr) {
            delta += st[r][k] * deriv[r];
        }
        total += wk * delta;
        wk *= w;
    }
    zn / one_minus * total
}

/// Phases y of the outer-mode sums `Σ D_n K_n^{-q} e^{iK_n y}`: 0, 2ℓ, h+ℓ,
/// d, 2h (indices into [`ModeSums`]).
pub(super) const NY: usize = 5;
pub(super) const Y_0: usize = 0;
pub(super) const Y_2L: usize = 1;
pub(super) const Y_HL: usize = 2;
pub(super) const Y_D: usize = 3;
pub(super) const Y_2H: usize = 4;
/// Hankel products CO_p, CS_p for p < NP.
pub(super) const NP: usize = 2 * HANKEL_TERMS - 1;
/// Every exponent is q = r/3. Kernel: q = σ+1+p with σ = ν_i+ν_j ∈
/// {1/3, …, 5/3}, so r ∈ [R_MIN, R_MAX].
pub(super) const R_MIN: usize = 4;
pub(super) const R_MAX: usize = 8 + 3 * (NP - 1);
/// V_i: q = ν+3/2+k, ν ∈ {1/6, 1/2, 5/6}, so r ∈ [RV_MIN, RV_MAX].
pub(super) const RV_MIN: usize = 5;
pub(super) const RV_MAX: usize = 7 + 3 * (HANKEL_TERMS - 1);
/// W_self: q = 2.
pub(super) const R_WSELF: usize = 6;
pub(super) const NR: usize = R_MAX + 1;
/// Largest 3s of the E(s, θ) sums of the closed-form tail (s = 1+q+t, t ≤ 4).
pub(super) const S3_MAX: usize = R_MAX + 3 + 12;

/// Whether the sum at (phase y, exponent r/3) is used.
pub(super) fn needed(y: usize, r: usize) -> bool {
    match y {
        Y_0 | Y_2L => (R_MIN..=R_MAX).contains(&r),
        Y_HL | Y_D => (RV_MIN..=RV_MAX).contains(&r),
        _ => r == R_WSELF,
    }
}

/// `Σ D_n K_n^{-r/3} e^{i K_n y}` over a range of outer modes, [y][r].
pub(super) type ModeSums = [[C64; NR]; NY];

/// Closed-form tails of the outer-mode sums:
/// `T(q, y) = Σ_{m ≥ n0} D_n K_n^{-q} e^{i K_n y}` (n = m + 1 the mode,
/// K_n h ≈ mπ - νh/(mπ)), from the large-m expansion
/// `D_n K_n^{-q} ≈ (2/h)(mπ/h)^{-1-q}(1 + (2+q) c_K/m²)`, c_K = νh/π², and
/// `e^{iK y} ≈ e^{imπy/h} e^{-iνy/(mπ)}` expanded to (1/m)^4. The sums
/// `E(s, πy/h) = Σ_{m≥n0} m^{-s} e^{iπym/h}` do not depend on the period and
/// are cached; per period only the (1/m)^t coefficients change.
#[derive(Debug)]
pub(super) struct OuterTail {
    pub(super) depth: f64,
    pub(super) ys: [f64; NY],
    /// E(s3/3, πy/h), [y][s3] (zero where unused).
    pub(super) e: Vec<Vec<C64>>,
    /// (2/h)(π/h)^{-1-r/3}.
    pub(super) pref: Vec<f64>,
}

impl OuterTail {
    pub(super) fn new(depth: f64, ys: [f64; NY], n0: usize) -> Self {
        let zero = C64::new(0.0, 0.0);
        let mut e = vec![vec![zero; S3_MAX + 1]; NY];
        let mut done = vec![vec![false; S3_MAX + 1]; NY];
        for y in 0..NY {
            for r in R_MIN..=R_MAX {
                if !needed(y, r) {
                    continue;
                }
                for t in 0..5 {
                    let s3 = 3 + r + 3 * t;
                    if !done[y][s3] {
                        e[y][s3] = oscillating_sum(s3 as f64 / 3.0, PI * ys[y] / depth, n0);
                        done[y][s3] = true;
                    }
                }
            }
        }
        let pref = (0..NR).map(|r| (2.0 / depth) * libm::pow(PI / depth, -1.0 - r as f64 / 3.0)).collect();
        OuterTail { depth, ys, e, pref }
    }

    /// Adds T(r/3, y) for every needed (y, r) at ν = σ²/g.
    pub(super) fn add_to(&self, nu: f64, out: &mut ModeSums) {
        let ck = nu * self.depth / (PI * PI);
        for (y, row) in out.iter_mut().enumerate() {
            let delta = nu * self.ys[y] / PI;
            // (-iδu)^t / t!, u = 1/m
            let mut ph = [C64::new(0.0, 0.0); 5];
            let mut term = C64::new(1.0, 0.0);
            for (t, p) in ph.iter_mut().enumerate() {
                *p = term;
                term *= C64::new(0.0, -delta) / (t + 1) as f64;
            }
            let ey = &self.e[y];
            for (r, v) in row.iter_mut().enumerate() {
                if !needed(y, r) {
                    continue;
                }
                let c2 = (2.0 + r as f64 / 3.0) * ck;
                let mut sum = ph[0] * ey[3 + r] + ph[1] * ey[6 + r];
                for t in 2..5 {
                    sum += (ph[t] + c2 * ph[t - 2]) * ey[3 + r + 3 * t];
                }
                *v += self.pref[r] * sum;
            }
        }
    }
}

/// Products of Hankel coefficient series: CO_p = Σ_{k+l=p} β_ik β_jl and
/// CS_p = Σ_{k+l=p} β_ik conj(β_jl).
pub(super) fn hankel_products(bi: &[C64; HANKEL_TERMS], bj: &[C64; HANKEL_TERMS]) -> ([C64; NP], [C64; NP]) {
    let mut co = [C64::new(0.0, 0.0); NP];
    let mut cs = [C64::new(0.0, 0.0); NP];
    for k in 0..HANKEL_TERMS {
        for l in 0..HANKEL_TERMS {
            co[k + l] += bi[k] * bj[l];
            cs[k + l] += bi[k] * bj[l].conj();
        }
    }
    (co, cs)
}

/// Asymptotic kernel element of the pair (i, j), i ≥ j:
/// `Σ D_n F_in F_jn = Re Σ_p [co_p A(2ℓ, r0+3p) + cs_p A(0, r0+3p)]` with the
/// mode sums A of [`ModeSums`] and the prefactor ℓ² a_i a_j 2^{-σ}/π ℓ^{-q}
/// folded into co, cs.
#[derive(Debug)]
pub(super) struct PairCoef {
    pub(super) i: usize,
    pub(super) j: usize,
    pub(super) r0: usize,
    pub(super) co: [C64; NP],
    pub(super) cs: [C64; NP],
}

/// Asymptotic V_i: `Im Σ_k [b1_k (A(h+ℓ) - A(2ℓ)) + b2_k (A(d) - A(0))]` at
/// r = r0 + 3k.
#[derive(Debug)]
pub(super) struct VCoef {
    pub(super) r0: usize,
    pub(super) b1: [C64; HANKEL_TERMS],
    pub(super) b2: [C64; HANKEL_TERMS],
}

/// Per-mode quantities of outer mode m at x = K_m h (c = νh), with the
/// phase e^{iK h} = (-1)^m (x - ic)/√(x² + c²) taken from the root equation:
/// (K, D = 1/(K N), sin Kh, e^{iKh}), using N = (h/2)(1 - c/(x² + c²)).
#[inline]
pub(super) fn outer_mode(h: f64, c: f64, m: usize, x: f64) -> (f64, f64, C64) {
    let kk = x / h;
    let r2 = x * x + c * c;
    let inv = 1.0 / r2.sqrt();
    let sgn = if m.is_multiple_of(2) { 1.0 } else { -1.0 };
    let eh = C64::new(sgn * x * inv, -sgn * c * inv);
    let nn = 0.5 * h * (1.0 - c / r2);
    let dn = 1.0 / (kk * nn);
    (kk, dn, eh)
}

/// cos φ, sin φ for |φ| ≤ 0.2 by their Taylor series (to φ^15, error below
/// 1e-23), else by `sin_cos`.
#[inline]
pub(super) fn small_cos_sin(phi: f64) -> (f64, f64) {
    if phi.abs() > 0.2 {
        let (s, c) = libm::sincos(phi);
        return (c, s);
    }
    let p2 = phi * phi;
    // Horner in φ²: cos = Σ (-1)^k φ^{2k}/(2k)!, sin = φ Σ (-1)^k φ^{2k}/(2k+1)!
    const C: [f64; 8] = [1.0, -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0, -1.0 / 3628800.0, 1.0 / 479001600.0, -1.0 / 87178291200.0];
    const S: [f64; 8] = [1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0, -1.0 / 39916800.0, 1.0 / 6227020800.0, -1.0 / 1307674368000.0];
    let mut c = C[7];
    let mut s = S[7];
    for k in (0..7).rev() {
        c = c * p2 + C[k];
        s = s * p2 + S[k];
    }
    (c, phi * s)
}

/// Period-independent data of the asymptotic band nsum < m ≤ N2:
/// (mπ/h)^{-1/3} and e^{imπℓ/h} per mode, and per exponent r the number of
/// band modes over which the sums of exponent r/3 are needed.
#[derive(Debug, Default)]
pub(super) struct BandData {
    /// (mπ/h)^{-1/3}.
    pub(super) t0: Vec<f64>,
    /// cos, sin (mπℓ/h).
    pub(super) zc: Vec<f64>,
    pub(super) zs: Vec<f64>,
    /// Modes (from the band start) carrying exponent r; non-increasing in r.
    pub(super) counts: Vec<usize>,
}


/// Asymptotic band of the outer-mode sums (docs/model.md §10.5): adds
/// `Σ_m D_m K_m^{-r/3} e^{iK_m y}` over the modes m = m0, m0+1, … with root
/// offsets `eps` (K h = mπ - ε) to `sums` for y = 0, 2ℓ (kernel) and h+ℓ, d
/// (V), and returns Σ D_m W_m². No transcendental calls for the usual
/// |ε| ℓ/h ≤ 0.2: e^{iKℓ} = e^{imπℓ/h} e^{-iεℓ/h} with the first factor
/// cached and the second by Taylor series, e^{iKh} algebraic, K^{-1/3} from
/// the cached (mπ/h)^{-1/3} times the binomial series of (1-ε/(mπ))^{-1/3}.
/// The powers K^{-r/3} are stepped in place, each r one pass over the first
/// `band.counts[r]` modes (the higher Hankel orders are needed only near the
/// band start).
pub(super) fn band_sums(h: f64, l: f64, c: f64, m0: usize, eps: &[f64], band: &BandData, sums: &mut ModeSums) -> f64 {
    let n = eps.len();
    if n == 0 {
        return 0.0;
    }
    // Column arrays: p (D K^{-r/3}), k3 = K^{-1/3}, then the phases.
    let mut cols = vec![0.0; 8 * n];
    let (p, rest) = cols.split_at_mut(n);
    let (k3, rest) = rest.split_at_mut(n);
    let (c2l, rest) = rest.split_at_mut(n);
    let (s2l, rest) = rest.split_at_mut(n);
    let (chl, rest) = rest.split_at_mut(n);
    let (shl, rest) = rest.split_at_mut(n);
    let (cd, sd) = rest.split_at_mut(n);
    let mut wself = 0.0;
    let lh = l / h;
    // (1-δ)^{-1/3} = Σ_k Π_{j<k}(1/3+j)/k! δ^k
    const B: [f64; 8] = [1.0, 1.0 / 3.0, 2.0 / 9.0, 14.0 / 81.0, 35.0 / 243.0, 91.0 / 729.0, 728.0 / 6561.0, 1976.0 / 19683.0];
    for idx in 0..n {
        let m = m0 + idx;
        let big = m as f64 * PI;
        let e = eps[idx];
        let x = big - e;
        let (kk, dn, eh) = outer_mode(h, c, m, x);
        let (cf, sf) = small_cos_sin(e * lh);
        // e^{iKℓ} = z_m e^{-iεℓ/h}
        let (zc, zs) = (band.zc[idx], band.zs[idx]);
        let el = C64::new(zc * cf + zs * sf, zs * cf - zc * sf);
        let wn = (eh.im - el.im) / kk;
        wself += dn * wn * wn;
        let e2l = el * el;
        let ehl = eh * el;
        let ed = eh * el.conj();
        let delta = e / big;
        let t = if delta.abs() < 5e-3 {
            let mut ser = B[7];
            for k in (0..7).rev() {
                ser = ser * delta + B[k];
            }
            band.t0[idx] * ser
        } else {
            1.0 / libm::cbrt(kk)
        };
        let t2 = t * t;
        p[idx] = dn * t2 * t2; // r = 4
        k3[idx] = t;
        c2l[idx] = e2l.re;
        s2l[idx] = e2l.im;
        chl[idx] = ehl.re;
        shl[idx] = ehl.im;
        cd[idx] = ed.re;
        sd[idx] = ed.im;
    }
    for r in R_MIN..=R_MAX {
        let nr = band.counts[r].min(n);
        if nr == 0 {
            break;
        }
        let step = r > R_MIN;
        if (RV_MIN..=RV_MAX).contains(&r) {
            let a = sums7(&mut p[..nr], &k3[..nr], step, [&c2l[..nr], &s2l[..nr], &chl[..nr], &shl[..nr], &cd[..nr], &sd[..nr]]);
            sums[Y_0][r] += a[0];
            sums[Y_2L][r] += C64::new(a[1], a[2]);
            sums[Y_HL][r] += C64::new(a[3], a[4]);
            sums[Y_D][r] += C64::new(a[5], a[6]);
        } else {
            let a = sums7(&mut p[..nr], &k3[..nr], step, [&c2l[..nr], &s2l[..nr]]);
            sums[Y_0][r] += a[0];
            sums[Y_2L][r] += C64::new(a[1], a[2]);
        }
    }
    wself
}

/// [Σ p, Σ p w_1, …, Σ p w_W] with two interleaved partial sums per column,
/// after stepping p *= k3 in place if `step`.
#[inline(always)]
pub(super) fn sums7<const W: usize>(p: &mut [f64], k3: &[f64], step: bool, w: [&[f64]; W]) -> [f64; 7] {
    let n = p.len();
    let mut a = [[0.0f64; 2]; 7];
    let pairs = n / 2;
    for q in 0..pairs {
        let i = 2 * q;
        if step {
            p[i] *= k3[i];
            p[i + 1] *= k3[i + 1];
        }
        let (v0, v1) = (p[i], p[i + 1]);
        a[0][0] += v0;
        a[0][1] += v1;
        for (k, wk) in w.iter().enumerate() {
            a[k + 1][0] += v0 * wk[i];
            a[k + 1][1] += v1 * wk[i + 1];
        }
    }
    if n % 2 == 1 {
        let i = n - 1;
        if step {
            p[i] *= k3[i];
        }
        a[0][0] += p[i];
        for (k, wk) in w.iter().enumerate() {
            a[k + 1][0] += p[i] * wk[i];
        }
    }
    let mut out = [0.0; 7];
    for k in 0..=W {
        out[k] = a[k][0] + a[k][1];
    }
    out
}
