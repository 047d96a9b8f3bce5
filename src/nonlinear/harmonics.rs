//! Fourier coefficients of the quadratic drag |V|V and of its derivative
//! 2|V| for one periodic relative velocity with odd harmonics only.
//!
//! Conventions: θ = σt; `V(θ) = Σ_h Re(v_h e^{-i n_h θ})`, n_h = 2h + 1 (m/s).
//! The n-th coefficient of a T-periodic f is `f_n = (2/T)∫_0^T f e^{inσt} dt`,
//! so `f(t) = Σ_{n>0} Re(f_n e^{-inσt})` (+ the mean f_0/2 for even n).
//! V is half-wave antisymmetric, V(θ + π) = −V(θ), so |V|V is too (odd
//! harmonics) and |V| is half-wave symmetric (even harmonics); both
//! integrals run over [0, π]: `(|V|V)_n = (2/π)∫_0^π |V|V e^{inθ} dθ`
//! (n odd) and `c_k = (2/π)∫_0^π |V| e^{ikθ} dθ` (k even), the complex
//! coefficients of 2|V| = Σ_{k∈ℤ} c_k e^{-ikθ}, c_{-k} = conj(c_k).
//!
//! Quadrature ([`drag_coefficients`]): |V|V has a kink at every zero of V,
//! so its harmonics fall only like n⁻³ and equally spaced samples alias
//! them with an error of order M⁻³ ([`drag_coefficients_sampled`], the
//! tests' reference). Here the zeros of V in [0, π) are found by
//! safeguarded Newton: where the fundamental dominates, in the one window
//! about V_1's zero that can hold a zero and holds exactly one
//! (`dominant_zero`, bounds there), otherwise bracketed on
//! [`SAMPLES_PER_HARMONIC`]·K + 16 equal samples; between two zeros the integrands ±V² e^{inθ} and ±V e^{ikθ} are
//! trig polynomials, integrated in closed form from V's exponential
//! coefficients (`coefficients_closed`). The independent reference
//! ([`drag_coefficients_refined`]) is 24-point Gauss–Legendre on
//! sub-intervals over which the highest harmonic 3K turns by at most 32 rad
//! (the rule's error for e^{iωx} on [−1, 1], 2^{2n+1}(n!)^4 ω^{2n}/((2n+1)((2n)!)^3)
//! at n = 24, ω = 16: 6e-18 of the sub-interval's length). Two zeros closer than the sample spacing
//! (a near-tangency of V) may be missed; the integrand's error there is of
//! the order of the cube of their distance. Failure modes: none (V ≡ 0
//! gives zero coefficients).

use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Most harmonics of V ([`crate::nonlinear::MAX_HARMONICS`] = 63: 32 odd ones).
pub const MAX_VELOCITY_HARMONICS: usize = 32;

/// Samples per harmonic of the zero bracketing (see the module header).
pub const SAMPLES_PER_HARMONIC: usize = 4;

/// A Newton step of the zero search shorter than this (rad) ends it ([`refine_zero`]).
const ZERO_STEP: f64 = 1e-8;

/// Gauss–Legendre points per sub-interval of the drag quadrature.
const GAUSS_POINTS: usize = 24;
/// Largest turn (rad) of the integrand's highest harmonic over one sub-interval.
const SUB_INTERVAL_TURN: f64 = 32.0;

/// [`GAUSS_POINTS`]-point Gauss–Legendre on [-1, 1].
fn gauss_rule() -> &'static (Vec<f64>, Vec<f64>) {
    static RULE: std::sync::OnceLock<(Vec<f64>, Vec<f64>)> = std::sync::OnceLock::new();
    RULE.get_or_init(|| crate::tether::gauss_legendre(GAUSS_POINTS))
}

/// Σ a_i b_i over two complex slices (the shorter's length), in four
/// partial sums: independent add chains, so the products pipeline.
#[inline]
pub fn cdot(a: &[C64], b: &[C64]) -> C64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let zero = C64::new(0.0, 0.0);
    let mut acc = [zero; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: C64 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// V(θ) and V'(θ) for harmonics `v` (n = 1, 3, …).
fn velocity(v: &[C64], theta: f64) -> (f64, f64) {
    let (mut f, mut df) = (0.0, 0.0);
    let w1 = C64::from_polar(1.0, theta);
    let w2 = w1 * w1;
    let mut p = w1;
    for (h, c) in v.iter().enumerate() {
        let n = (2 * h + 1) as f64;
        f += c.re * p.re + c.im * p.im;
        df += n * (c.im * p.re - c.re * p.im);
        p *= w2;
    }
    (f, df)
}

/// The zero of V in the bracket [lo, hi] (V(lo) V(hi) < 0, `lo_negative`
/// the sign at lo) from `start`: Newton steps kept inside the shrinking
/// bracket, bisection when one leaves it; done after a Newton step shorter
/// than [`ZERO_STEP`] (quadratic convergence: the zero is then within
/// about |V''/2V'| · 1e-16 of exact, and the coefficients are stationary in
/// the zeros' positions: at a zero V = 0, so an error δ there moves
/// (|V|V)_n by O(|V'|² δ³) and c_k by O(|V'| δ²)).
fn refine_zero(v: &[C64], mut lo: f64, mut hi: f64, start: f64, lo_negative: bool) -> f64 {
    let mut x = if start > lo && start < hi { start } else { 0.5 * (lo + hi) };
    for _ in 0..60 {
        let (f, df) = velocity(v, x);
        if f == 0.0 {
            return x;
        }
        if (f < 0.0) == lo_negative {
            lo = x;
        } else {
            hi = x;
        }
        let step = x - f / df;
        let newton = df != 0.0 && step > lo && step < hi;
        let next = if newton { step } else { 0.5 * (lo + hi) };
        if (newton && (next - x).abs() <= ZERO_STEP * (1.0 + x.abs())) || hi - lo <= 1e-15 {
            return next;
        }
        x = next;
    }
    x
}

/// The one zero of V in [0, π) when the fundamental dominates, without
/// sampling: with V_1(θ) = A cos(θ − φ) (A = |v_1|), the rest bounded by
/// ρ = Σ_{n>1} |v_n| and its slope by ρ' = Σ_{n>1} n |v_n|, V can vanish
/// only where |cos(θ − φ)| ≤ ρ/A, within a half-width w ≥ asin(ρ/A)
/// of the zero θ_0 of V_1; there |V'| ≥ A cos w − ρ' > 0, so when that
/// holds (and ρ ≤ A/2) V has exactly one zero per half period, found by
/// the safeguarded Newton of [`refine_zero`] in the window and taken mod π.
/// `None` when the bounds do not hold (then the samples decide).
fn dominant_zero(v: &[C64]) -> Option<f64> {
    // |v| as √(re² + im²): no overflow at velocities, and cheaper than hypot.
    let a = v.first()?.norm_sqr().sqrt();
    let (mut rho, mut slope) = (0.0, 0.0);
    for (h, c) in v.iter().enumerate().skip(1) {
        let r = c.norm_sqr().sqrt();
        rho += r;
        slope += (2 * h + 1) as f64 * r;
    }
    // Half-width of the window (a hair wider than the bound, so that the
    // window's ends are strictly signed).
    let sin_w = rho / a * (1.0 + 1e-9);
    if !(a > 0.0 && sin_w <= 0.5) {
        return None;
    }
    // V_1 falls through its zero at φ + π/2 and rises through φ + 3π/2.
    let first = (v[0].arg() + 0.5 * PI).rem_euclid(2.0 * PI);
    let (theta0, rising) = if first < PI { (first, false) } else { (first - PI, true) };
    if rho == 0.0 {
        return Some(theta0);
    }
    // A half-width w ≥ asin(sin_w) (asin x − x ≤ 0.19 x³ for x ≤ 1/2), so
    // that the window holds the zero; on it cos θ' ≥ 1 − w²/2.
    let w = sin_w * (1.0 + 0.25 * sin_w * sin_w);
    if slope >= a * (1.0 - 0.5 * w * w) * (1.0 - 1e-9) {
        return None;
    }
    // At the window's ends |V_1| = A sin w > ρ ≥ |V − V_1|: V has V_1's sign.
    Some(refine_zero(v, theta0 - w, theta0 + w, theta0, rising).rem_euclid(PI))
}

/// The bracketing samples of V for a given harmonic count: cos and sin of
/// nθ_i on the equal grid θ_i = iπ/m, i = 0..=m (built once per balance,
/// shared by every node).
#[derive(Clone, Debug)]
pub struct SampleTable {
    m: usize,
    /// Component-major: [(2h) * (m + 1) + i] = cos n_h θ_i, [(2h + 1) * (m + 1) + i]
    /// = sin n_h θ_i (V at all samples is a sum of scaled rows: the loop
    /// over the samples vectorises).
    trig: Vec<f64>,
}

impl SampleTable {
    /// The table for `harmonics` odd harmonics (n = 1, 3, …).
    pub fn new(harmonics: usize) -> Self {
        let m = SAMPLES_PER_HARMONIC * (2 * harmonics.max(1) - 1) + 16;
        let mut trig = vec![0.0; 2 * harmonics * (m + 1)];
        for h in 0..harmonics {
            for i in 0..=m {
                let (s, c) = (((2 * h + 1) as f64) * PI * i as f64 / m as f64).sin_cos();
                trig[2 * h * (m + 1) + i] = c;
                trig[(2 * h + 1) * (m + 1) + i] = s;
            }
        }
        SampleTable { m, trig }
    }

    /// The points where V changes sign in (0, π), ascending, into `zeros`
    /// (`v` has this table's harmonic count; `values`: a buffer for V at
    /// the samples).
    pub fn sign_changes_into(&self, v: &[C64], zeros: &mut Vec<f64>, values: &mut Vec<f64>) {
        zeros.clear();
        if let Some(z) = dominant_zero(v) {
            zeros.push(z);
            return;
        }
        let m = self.m;
        values.clear();
        values.resize(m + 1, 0.0);
        for (row, x) in self.trig.chunks_exact(2 * (m + 1)).zip(v) {
            let (cos, sin) = row.split_at(m + 1);
            for ((o, c), s) in values.iter_mut().zip(cos).zip(sin) {
                *o += x.re * c + x.im * s;
            }
        }
        zeros.clear();
        let mut prev = values[0];
        for (i, &cur) in values.iter().enumerate().skip(1) {
            let th = PI * i as f64 / m as f64;
            if i < m && cur == 0.0 {
                zeros.push(th);
            } else if (prev < 0.0 && cur > 0.0) || (prev > 0.0 && cur < 0.0) {
                let lo = PI * (i - 1) as f64 / m as f64;
                // Newton from the secant of the bracketing samples.
                let start = lo + (th - lo) * prev / (prev - cur);
                zeros.push(refine_zero(v, lo, th, start, prev < 0.0));
            }
            if cur != 0.0 {
                prev = cur;
            }
        }
    }

    /// [`SampleTable::sign_changes_into`] into a new vector.
    pub fn sign_changes(&self, v: &[C64]) -> Vec<f64> {
        let mut zeros = Vec::new();
        self.sign_changes_into(v, &mut zeros, &mut Vec::new());
        zeros
    }
}

/// The points where V changes sign in (0, π), ascending.
pub fn sign_changes(v: &[C64]) -> Vec<f64> {
    SampleTable::new(v.len()).sign_changes(v)
}

/// Adds `weight`·(|V|V e^{inθ}, |V| e^{ikθ}) at θ, given `w1` = e^{iθ}, to
/// the sums (n odd up to 2·force.len() − 1, k even from 0 up to
/// 2(slope.len() − 1)).
#[inline]
fn accumulate(v: &[C64], w1: C64, weight: f64, force: &mut [C64], slope: &mut [C64]) {
    let w2 = w1 * w1;
    let mut p = w1;
    let mut val = 0.0;
    for c in v {
        val += c.re * p.re + c.im * p.im;
        p *= w2;
    }
    let a = val.abs() * weight;
    let av = a * val;
    let mut p = w1;
    for f in force.iter_mut() {
        *f += p * av;
        p *= w2;
    }
    let mut q = C64::new(1.0, 0.0);
    for s in slope.iter_mut() {
        *s += q * a;
        q *= w2;
    }
}

/// The coefficients (|V|V)_n, n = 1, 3, …, 2·force.len() − 1, into `force`
/// and c_k of 2|V|, k = 0, 2, …, 2(slope.len() − 1), into `slope`, exact
/// between the zeros of V (module header). `v` holds at most 32
/// harmonics, `force.len()` ≤ `v.len()`.
pub fn drag_coefficients(v: &[C64], force: &mut [C64], slope: &mut [C64]) {
    drag_coefficients_with(&SampleTable::new(v.len()), &mut ClosedFormScratch::default(), v, force, slope);
}

/// Reusable buffers of the closed form (one per balance state, shared by
/// its nodes).
#[derive(Clone, Debug, Default)]
pub struct ClosedFormScratch {
    zeros: Vec<f64>,
    samples: Vec<f64>,
    u_even: Vec<C64>,
    d_even: Vec<C64>,
    inv: Vec<f64>,
    pw: Vec<C64>,
    e: Vec<C64>,
    ends: Vec<f64>,
    sigma: Vec<f64>,
}

/// [`drag_coefficients`] bracketing the zeros on a prepared `table`, with
/// reusable buffers.
pub fn drag_coefficients_with(table: &SampleTable, scratch: &mut ClosedFormScratch, v: &[C64], force: &mut [C64], slope: &mut [C64]) {
    let mut zeros = std::mem::take(&mut scratch.zeros);
    table.sign_changes_into(v, &mut zeros, &mut scratch.samples);
    coefficients_closed(v, &zeros, force, slope, scratch);
    scratch.zeros = zeros;
}

/// The coefficients in closed form: with V = Σ_j u_j e^{ijθ} (j odd, |j| ≤
/// K, u_{−n} = v_n/2, u_n = conj(v_n)/2) and V² = Σ_m d_m e^{imθ}, each
/// piece between zeros contributes its sign σ times Σ_m d_m E_{m+n} and
/// Σ_j u_j E_{j+k} between its ends, E_p(θ) = e^{ipθ}/(ip) (p is odd in
/// both, never 0); summed by breakpoint: −σ_0 at 0, σ_{i−1} − σ_i at the
/// i-th zero, σ_last at π.
fn coefficients_closed(v: &[C64], zeros: &[f64], force: &mut [C64], slope: &mut [C64], scratch: &mut ClosedFormScratch) {
    force.iter_mut().chain(slope.iter_mut()).for_each(|c| *c = C64::new(0.0, 0.0));
    if v.is_empty() {
        return;
    }
    let zero = C64::new(0.0, 0.0);
    let k = 2 * v.len() - 1;
    // u at the even indices k − n and k + n (n odd), u_even[i] = u[2i].
    let u_even = &mut scratch.u_even;
    u_even.clear();
    u_even.resize(k + 1, zero);
    for (h, c) in v.iter().enumerate() {
        let n = 2 * h + 1;
        u_even[(k - n) / 2] = c * 0.5;
        u_even[(k + n) / 2] = c.conj() * 0.5;
    }
    // d_even[i] = d[2i], d = u * u.
    // (symmetric in j, l: the pairs j < l twice, then the squares).
    let d_even = &mut scratch.d_even;
    d_even.clear();
    d_even.resize(2 * k + 1, zero);
    for (j, uj) in u_even.iter().enumerate() {
        let twice = uj * 2.0;
        for (l, ul) in u_even.iter().enumerate().skip(j + 1) {
            d_even[j + l] += twice * ul;
        }
        d_even[2 * j] += uj * uj;
    }
    // Powers e^{ipθ}, p in [−2K, 2K + 2(slope.len() − 1)] (and 3K for the force).
    let top = (3 * k).max(k + 2 * slope.len()) + 1;
    let bottom = 2 * k;
    let inv = &mut scratch.inv;
    if inv.len() != top.max(bottom) + 1 {
        inv.clear();
        inv.extend((0..=top.max(bottom)).map(|p| if p == 0 { 0.0 } else { 1.0 / p as f64 }));
    }
    // Odd powers only (the exponents p of E_p are odd): pw[j] = e^{i(2j+1)θ}.
    let odd_powers = top.max(bottom).div_ceil(2) + 1;
    let pw = &mut scratch.pw;
    pw.clear();
    pw.resize(odd_powers, zero);
    let e = &mut scratch.e;
    e.clear();
    e.resize((bottom + top) / 2, zero);
    let ends = &mut scratch.ends;
    ends.clear();
    ends.push(0.0);
    ends.extend_from_slice(zeros);
    ends.push(PI);
    let sign = |a: f64, b: f64| velocity(v, 0.5 * (a + b)).0.signum();
    let sigma = &mut scratch.sigma;
    sigma.clear();
    sigma.extend(ends.windows(2).map(|w| if w[1] > w[0] { sign(w[0], w[1]) } else { 0.0 }));
    let jump_at = |i: usize| (if i == 0 { 0.0 } else { sigma[i - 1] }) - sigma.get(i).copied().unwrap_or(0.0);
    // E_p(π) = −E_p(0) for odd p: the ends 0 and π act as one breakpoint at 0.
    let last = ends.len() - 1;
    let breakpoints = std::iter::once((0.0, jump_at(0) - jump_at(last))).chain((1..last).map(|i| (ends[i], jump_at(i))));
    for (t, jump) in breakpoints {
        if jump == 0.0 {
            continue;
        }
        let w = C64::from_polar(1.0, t);
        let w2 = w * w;
        pw[0] = w;
        for j in 1..odd_powers {
            pw[j] = pw[j - 1] * w2;
        }
        // jump · E_p = −i jump e^{ipθ}/p for the odd p only (index bottom + p
        // odd): e[t] at bottom + p = 2t + 1; e^{ipθ} = conj e^{i|p|θ} for p < 0.
        for (t, z) in e.iter_mut().enumerate() {
            let idx = 2 * t + 1;
            let (power, r) = if idx >= bottom { (pw[(idx - bottom) / 2], jump * inv[idx - bottom]) } else { (pw[(bottom - idx) / 2].conj(), -jump * inv[bottom - idx]) };
            *z = C64::new(power.im * r, -power.re * r);
        }
        // Force: p = m + n, m = 2i − 2K (d_even[i] = d[2i]), so bottom + p = 2(h + i) + 1.
        for (h, f) in force.iter_mut().enumerate() {
            *f += cdot(d_even, &e[h..]);
        }
        // Slope: p = j + 2h, j = 2i − K (u_even[i] = u[2i]), so bottom + p = 2((K − 1)/2 + h + i) + 1.
        for (h, c) in slope.iter_mut().enumerate() {
            *c += cdot(u_even, &e[(k - 1) / 2 + h..]);
        }
    }
    let scale = 2.0 / PI;
    force.iter_mut().chain(slope.iter_mut()).for_each(|c| *c *= scale);
}

/// The same coefficients by Gauss–Legendre between the zeros, `refine`
/// times the sub-intervals of the module header's rule (the tests'
/// independent reference of the closed form).
pub fn drag_coefficients_refined(v: &[C64], force: &mut [C64], slope: &mut [C64], refine: usize) {
    coefficients_between(v, &sign_changes(v), force, slope, refine);
}

/// The quadrature between the given zeros of V in (0, π).
fn coefficients_between(v: &[C64], zeros: &[f64], force: &mut [C64], slope: &mut [C64], refine: usize) {
    force.iter_mut().chain(slope.iter_mut()).for_each(|c| *c = C64::new(0.0, 0.0));
    let k = (2 * v.len() - 1).max(2 * force.len() - 1);
    let top = (k + 2 * (slope.len().max(1) - 1)).max(3 * (2 * v.len() - 1)) as f64;
    let (x, w) = gauss_rule();
    let mut ends = vec![0.0];
    ends.extend_from_slice(zeros);
    ends.push(PI);
    for piece in ends.windows(2) {
        let (lo, hi) = (piece[0], piece[1]);
        if hi <= lo {
            continue;
        }
        let subs = ((hi - lo) * top / SUB_INTERVAL_TURN).ceil().max(1.0) as usize * refine.max(1);
        let h = (hi - lo) / subs as f64;
        // e^{iθ} at the Gauss points: e^{i mid} (advanced by e^{ih} from
        // one sub-interval to the next) times the shared offsets e^{i h x/2}.
        let offsets: Vec<C64> = x.iter().map(|xg| C64::from_polar(1.0, 0.5 * h * xg)).collect();
        let advance = C64::from_polar(1.0, h);
        let mut mid = C64::from_polar(1.0, lo + 0.5 * h);
        for _ in 0..subs {
            for (off, wg) in offsets.iter().zip(w) {
                accumulate(v, mid * off, 0.5 * h * wg, force, slope);
            }
            mid *= advance;
        }
    }
    let scale = 2.0 / PI;
    force.iter_mut().chain(slope.iter_mut()).for_each(|c| *c *= scale);
}

/// Reference of [`drag_coefficients`]: the same coefficients from `m`
/// equally spaced samples of [0, π) (aliasing error of order m⁻³).
pub fn drag_coefficients_sampled(v: &[C64], force: &mut [C64], slope: &mut [C64], m: usize) {
    force.iter_mut().chain(slope.iter_mut()).for_each(|c| *c = C64::new(0.0, 0.0));
    let w = PI / m as f64;
    for i in 0..m {
        accumulate(v, C64::from_polar(1.0, (i as f64 + 0.5) * w), w, force, slope);
    }
    let scale = 2.0 / PI;
    force.iter_mut().chain(slope.iter_mut()).for_each(|c| *c *= scale);
}
