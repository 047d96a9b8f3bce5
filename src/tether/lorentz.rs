//! The Lorentz sums `∫|V|³ ds`, `∫|V|² ds` over a composite Gauss grid, with
//! the near-zeros of |V| resolved inside the panels.
//!
//! V (m/s) is smooth (analytic) wherever the grid resolves the flow, so
//! `|V|² = V V̄` is integrated to the grid's accuracy by the panel's Gauss
//! rule. `|V|³ = (|V|²)^{3/2}` is not: where |V| passes close to zero
//! (|V| ≥ δ|V'| near s₀) it has branch points at s₀ ± iδ, and a panel much
//! longer than δ integrates it with an error of order δ/h of the panel's
//! share (2.4e-7 in Rd at T = 8 s in the base case on 9 m panels,
//! where |V| dips to 0.7 % of its top value 1 m above the seabed).
//!
//! Error control (per panel, every evaluation, no new flow evaluations): the
//! n = [`GAUSS_ORDER`] node values define the interpolating polynomial
//! p (degree n−1) of V on the panel, accurate to the grid's resolution of
//! V. The panel's rule integrates `|p|³` exactly at the nodes (p = V there),
//! so comparing it with the same rule on the two halves, with p evaluated
//! between the nodes, measures only the non-smoothness of `|p|³` (the
//! near-zeros), not the resolution of V. Where the two differ by more than
//! [`KINK_TOLERANCE`] of the panel's share, `∫|p|³` is computed by adaptive
//! bisection (the same test on each half, at most [`KINK_DEPTH`] levels) and
//! replaces the panel's Gauss value. The branch points of |V|³ need not
//! sit near a near-zero on the real axis: with |V|² ≈ m² + c (t − t₀)² on
//! the reference panel t ∈ [-1, 1] its zeros are at t₀ ± i m/√c, and the
//! relative variation of |V|² across the panel is about c/m², so a panel
//! is tested unless |V|² varies by at most [`SKIP_VARIATION`] across its
//! nodes (zeros ≥ 3 half-panels away: Gauss errs by ≤ 4e-16 there).
//!
//! Cost: the adaptive integration runs at every drag evaluation on the
//! panels with a near-zero (plain N = 15 in the base case: one per tether
//! at most periods); it makes a plain N = 15 200-period curve about 1.5x to
//! 1.8x as long as without it (CLI, shared machine). The bisection
//! evaluates p by Horner's rule on its monomial form (built once per kinked
//! panel) instead of the barycentric formula: a 200-period dynamics-only
//! change then takes 0.79 (plain N = 15) and 0.90 (Galerkin) of the
//! instruction count of the barycentric evaluation (callgrind, base case). Nodes must arrive panel by panel, n per panel, in
//! order (as [`super::TetherGrid`] lists them).

use super::grid::{gauss_legendre, GAUSS_ORDER};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Relative difference between a panel's Gauss value of ∫|V|³ and the value
/// on its two halves above which the panel is integrated adaptively.
pub const KINK_TOLERANCE: f64 = 1e-12;

/// Largest relative variation (max − min)/min of |V|² across a panel's
/// nodes for which the panel is not tested for branch points of |V|³.
pub const SKIP_VARIATION: f64 = 0.1;

/// Deepest bisection of a panel in the adaptive ∫|p|³.
pub const KINK_DEPTH: usize = 40;

const N: usize = GAUSS_ORDER;

/// Gauss nodes and weights on [-1, 1], the interpolation matrix from the
/// nodes to the nodes of the two halves, and the map from node values to
/// monomial coefficients.
struct Rule {
    x: [f64; N],
    w: [f64; N],
    /// halves[k][j]: Lagrange basis j at node k of the halves (k < N left).
    halves: [[f64; N]; 2 * N],
    /// monomial[k][j]: coefficient of t^k in Lagrange basis j (the inverse
    /// Vandermonde matrix of the nodes; its entries are below 40 in size for
    /// n = 8, so the interpolant evaluated by Horner's rule loses at most
    /// about 1e-14 of max |V| on the panel, against the 1e-12 tolerances).
    monomial: [[f64; N]; N],
}

fn rule() -> &'static Rule {
    static RULE: OnceLock<Rule> = OnceLock::new();
    RULE.get_or_init(|| {
        let (gx, gw) = gauss_legendre(N);
        let mut x = [0.0; N];
        let mut w = [0.0; N];
        x.copy_from_slice(&gx);
        w.copy_from_slice(&gw);
        let mut bary = [0.0; N];
        for j in 0..N {
            let mut p = 1.0;
            for k in 0..N {
                if k != j {
                    p *= x[j] - x[k];
                }
            }
            bary[j] = 1.0 / p;
        }
        let mut halves = [[0.0; N]; 2 * N];
        for (k, row) in halves.iter_mut().enumerate() {
            let t = if k < N { 0.5 * (x[k] - 1.0) } else { 0.5 * (x[k - N] + 1.0) };
            lagrange(&x, &bary, t, row);
        }
        // Basis j = Π_{k≠j} (t − x_k) · bary_j, expanded product by product.
        let mut monomial = [[0.0; N]; N];
        for j in 0..N {
            let mut c = [0.0; N];
            c[0] = bary[j];
            let mut deg = 0;
            for (k, &xk) in x.iter().enumerate() {
                if k == j {
                    continue;
                }
                // c(t) ← c(t) (t − x_k)
                deg += 1;
                for i in (1..=deg).rev() {
                    c[i] = c[i - 1] - xk * c[i];
                }
                c[0] *= -xk;
            }
            for (k, ck) in c.iter().enumerate() {
                monomial[k][j] = *ck;
            }
        }
        Rule { x, w, halves, monomial }
    })
}

/// Lagrange basis of the nodes `x` at t (second barycentric form).
fn lagrange(x: &[f64; N], bary: &[f64; N], t: f64, out: &mut [f64; N]) {
    for j in 0..N {
        if t == x[j] {
            out.fill(0.0);
            out[j] = 1.0;
            return;
        }
    }
    let mut sum = 0.0;
    for j in 0..N {
        out[j] = bary[j] / (t - x[j]);
        sum += out[j];
    }
    for o in out.iter_mut() {
        *o /= sum;
    }
}

/// Running sums of the Lorentz linearisation, `∫|V|³ dz` and `∫|V|² dz`.
#[derive(Clone, Copy, Debug, Default)]
pub struct LorentzSums {
    cubic: f64,
    square: f64,
    /// The current panel's nodes: weight (m) and V (m/s).
    weights: [f64; N],
    values: [C64; N],
    fill: usize,
    /// Panels integrated adaptively so far.
    kinked: usize,
}

impl LorentzSums {
    /// Adds a node with weight `w` (m) and relative velocity `v` (m/s).
    #[inline]
    pub fn add(&mut self, w: f64, v: C64) {
        let v2 = v.norm_sqr();
        self.square += w * v2;
        self.weights[self.fill] = w;
        self.values[self.fill] = v;
        self.fill += 1;
        if self.fill == N {
            self.fill = 0;
            self.panel();
        }
    }

    /// Adds the finished panel's ∫|V|³.
    fn panel(&mut self) {
        let mut gauss = 0.0;
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for (w, v) in self.weights.iter().zip(&self.values) {
            let v2 = v.norm_sqr();
            gauss += w * v2 * v2.sqrt();
            lo = lo.min(v2);
            hi = hi.max(v2);
        }
        // Skip test (see the module header): |V|² varying by at most
        // SKIP_VARIATION across the nodes puts its complex zeros ≥ 3
        // half-panels from the panel (quadratic model), where 8-point Gauss
        // errs by ≤ 4e-16 on |V|³ (≤ 5e-13 at 2, 4e-9 at 1 half-panel). A
        // skip at a factor 4 in |V|² left Rd off by 2e-8 on an 805 m tether
        // with 16 panels (plain N = 17, deep water).
        // A non-finite node value: no bisection (its tests would never
        // pass); the non-finite sum reaches the caller's checks.
        if !gauss.is_finite() || hi - lo <= SKIP_VARIATION * lo {
            self.cubic += gauss;
            return;
        }
        let r = rule();
        // In units of the reference panel [-1, 1]: ∫_panel = (len/2) ∫_{-1}^{1}.
        let half_len = 0.5 * self.weights.iter().sum::<f64>();
        let whole = gauss / half_len;
        let (left, right) = halves_cubic(r, &self.values);
        if (left + right - whole).abs() <= KINK_TOLERANCE * whole {
            self.cubic += gauss;
            return;
        }
        self.kinked += 1;
        // p in monomial form once per panel, then Horner's rule at each
        // point of the bisection (no divisions).
        let mut coef = [C64::new(0.0, 0.0); N];
        for (c, row) in coef.iter_mut().zip(&r.monomial) {
            *c = self.values.iter().zip(row).map(|(v, m)| v * m).sum();
        }
        let eval = |t: f64| -> f64 {
            let mut p = coef[N - 1];
            for c in coef[..N - 1].iter().rev() {
                p = p * t + c;
            }
            let p2 = p.norm_sqr();
            p2 * p2.sqrt()
        };
        // Absolute tolerance per unit length of the reference panel.
        let tol = 0.5 * KINK_TOLERANCE * whole.max(hi * hi.sqrt() * 1e-3);
        let total = adaptive(r, &eval, -1.0, 0.0, left, tol, 1) + adaptive(r, &eval, 0.0, 1.0, right, tol, 1);
        self.cubic += half_len * total;
    }

    /// `Rd = (4 Cd/(3πσ)) ∫|V|³/∫|V|²` (m); 0 for a tether at rest.
    pub fn rd(&self, cd: f64, omega: f64) -> f64 {
        let mut cubic = self.cubic;
        // A partial panel (not from a grid) is summed by its weights.
        for (w, v) in self.weights.iter().zip(&self.values).take(self.fill) {
            let v2 = v.norm_sqr();
            cubic += w * v2 * v2.sqrt();
        }
        if self.square == 0.0 {
            return 0.0;
        }
        4.0 * cd / (3.0 * PI * omega) * cubic / self.square
    }

    /// Panels whose ∫|V|³ needed the adaptive integration.
    pub fn kinked_panels(&self) -> usize {
        self.kinked
    }
}

/// The Gauss values of ∫|p|³ dt on [-1, 0] and [0, 1] (reference panel),
/// p interpolated from the node values.
fn halves_cubic(r: &Rule, vals: &[C64; N]) -> (f64, f64) {
    let mut sums = [0.0; 2];
    for (k, l) in r.halves.iter().enumerate() {
        let mut p = C64::new(0.0, 0.0);
        for j in 0..N {
            p += vals[j] * l[j];
        }
        let p2 = p.norm_sqr();
        sums[k / N] += 0.5 * r.w[k % N] * p2 * p2.sqrt();
    }
    (sums[0], sums[1])
}

/// ∫_a^b f on [a, b] ⊂ [-1, 1] by bisection: `coarse` is the Gauss value on
/// [a, b]; accepted when the halves agree with it to `tol` (scaled by the
/// interval length).
fn adaptive(r: &Rule, f: &impl Fn(f64) -> f64, a: f64, b: f64, coarse: f64, tol: f64, depth: usize) -> f64 {
    let m = 0.5 * (a + b);
    let q = |lo: f64, hi: f64| -> f64 {
        let (c, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        r.x.iter().zip(&r.w).map(|(x, w)| w * h * f(c + h * x)).sum()
    };
    let left = q(a, m);
    let right = q(m, b);
    if (left + right - coarse).abs() <= tol * (b - a) || depth >= KINK_DEPTH {
        return left + right;
    }
    adaptive(r, f, a, m, left, tol, depth + 1) + adaptive(r, f, m, b, right, tol, depth + 1)
}
