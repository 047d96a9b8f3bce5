//! Singularity-aware Galerkin matching (docs/model.md §10): the second fluid
//! solver behind [`FluidSolution`], converging spectrally in the basis size M
//! where plain matching converges like N^(-4/3).
//!
//! Conventions (as in [`super::split`] and docs/model.md): time factor `e^{-iσt}`,
//! `u = -∇φ`, `φ = (g/σ) ψ`, `ν = σ²/g` (1/m), ℓ = h - d (m), t = (z+h)/ℓ.
//! SI units; forces per unit water density (multiply by ρw). Scattering per
//! unit incident amplitude A (`φ_inc = (g/σ) A Z_1 e^{ikx}`), radiation per
//! unit surge S.
//!
//! Method. The unknown of each half problem (even / odd in x, solved on
//! x ≥ 0) is the horizontal velocity `u(z) = ψ_x(b, z)` over the gap,
//! expanded in Gegenbauer functions `w(t) = (1-t²)^{ν-1/2} C_{2j}^ν(t)` of
//! three families carrying the corner behaviour r^{-1/3}, r^{1/3}, r^0:
//! A (ν = 1/6), B (ν = 5/6), C (ν = 1/2, Legendre), taken round-robin
//! A0 C0 B0 A1 C1 B1 … ([`acb_basis`]). The even part has one extra A
//! function and the zero-flux constraint `∫u dz = 0` (null space, QR by a
//! Householder reflection). All projections are closed-form Bessel values
//! (scaled I for the propagating mode, so deep water cannot overflow); there
//! is no gap/outer inner product, so K_n = λ_m is not special.
//!
//! Mode sums (§1.7). Terms decay like n^{-7/3}, so:
//! * exact, m ≤ Nsum (outer modes, per period) and m ≤ N2g (gap modes,
//!   period independent, cached per geometry): term by term with the exact
//!   K_n, N_n, W_n and J_μ ([`crate::bessel`]). Nsum = 50 (the design study, docs/model.md §10.5 and §11.2,
//!   suggests 100 and measures every Nsum from 25 to 800 within 6e-9 of
//!   Nsum = 3000 at M = 9; 50 halves the per-period cost) raised to
//!   2μ_max² h/(πℓ)+1 and 2μ_max²/π+1, exactly as §1.7;
//! * asymptotic band, Nsum < m ≤ N2 = max(16 Nsum, 40/θ_min): exact K_n, D_n,
//!   W_n, and J_μ by its Hankel expansion (β_k, k ≤ 5), so that the mode
//!   dependence collapses into the scalar sums `Σ D_n K_n^{-r/3} e^{iK_n y}`
//!   (y = 0, 2ℓ for the kernel, h+ℓ, d for V; W_self summed directly),
//!   combined per pair with cached coefficients: O(N2) scalar work plus
//!   O(M² p) per period, no Bessel calls. Hankel orders whose relative size
//!   falls below 1e-12 are dropped where x = K_nℓ is large enough (the top
//!   orders are summed only near the band start). Per mode there is one
//!   arctan (one Newton step from the large-m series of the root offset ε)
//!   and no other transcendental call (cached e^{imπℓ/h}, (mπ/h)^{-1/3},
//!   Taylor series in ε);
//! * beyond N2: closed form. J_μ by its Hankel expansion, K_n and
//!   D_n K_n^{-q} by their large-n expansions with the c_K/m² terms, the
//!   phases `e^{iK y} = z^m e^{-iνy/(mπ)}` expanded to (1/m)^4;
//!   non-oscillating sums by the Hurwitz ζ (Euler–Maclaurin), oscillating ones
//!   by 8-fold summation by parts (differences of m^{-s} from their exact
//!   Stirling/derivative series, so no cancellation). The E(s, θ) sums are
//!   period independent and cached. The W_self term cos 2K_n h → 1 - 2ε²
//!   (the 2(νh/π)² ζ(5) term) falls out of the same phase expansion at y = 2h.
//!
//! [`GalerkinProblem::with_exact_sums`] keeps the reference path: every outer
//! mode to N2 term by term with exact Bessel values, same tail. The band
//! agrees with it to the solve's noise floor (tests/galerkin.rs
//! `fast_band_agrees_with_exact_sums`: ≤ 3e-11 at M = 6, 12 in the base case,
//! 6e-9 at M = 9, ≤ 6e-7 thin/deep, where the exact path itself moves by
//! 2e-6 with Nsum).
//!
//! Linear algebra (§1.8): K^R (real symmetric) is Jacobi-scaled, eigen-
//! decomposed, eigenvalues below 1e-15 λ_max dropped, and the rank-one
//! propagating term i c_1 F_1 F_1ᵀ added by Sherman–Morrison.
//!
//! Outputs: far-field amplitudes, wall forces (variational, errors quadratic
//! in the basis error), and the gap flow as exact projections of the solved u
//! on any number of gap modes ([`GalerkinGapFlow`], a [`GapSource`]).
//!
//! Known failure modes and limits:
//! * thin bodies (b ≪ d) and short waves in deep water over a shallow draft
//!   converge slowly in M (docs/model.md §11.2, §12): the polynomial basis is
//!   global;
//! * M above ~15–20 reaches the precision floor (cond(K^R) ~ 1e17–1e19);
//!   results stay finite but stop improving;
//! * d ≪ h or ℓ ≪ h makes N2 grow like h/d or h/ℓ (capped at
//!   [`MAX_EXACT_MODES`]: beyond the cap the summation-by-parts tail loses
//!   accuracy); b → 0 makes the cached gap sum grow like ℓ/b (same cap);
//! * the gap flow is a projection, not variational: 1–3 orders less accurate
//!   than μ_a at equal M.
//!
//! * at M = 9 the eigen-truncated solve has a noise floor of up to ~7e-8 in
//!   μ_a at T = 2 s in the base case (an eigenvalue sits near the 1e-15 cut;
//!   the design study, docs/model.md §11.2, quotes 6e-9 for numpy), ~1e-6 for the thin body; M = 6 and
//!   12 are quieter (≤ 1e-10 base).
//!
//! Cost (release, native, shared 2-core machine, base case, 200-period
//! sweep): ≈ 1 ms per geometry for the cached gap sums and tail tables;
//! per period ≈ 0.10 ms (M = 3), 0.12–0.13 ms (M = 6, 9), 0.17–0.25 ms
//! (M = 12, 15), against 0.014 ms (N = 15) and 0.07 ms (N = 30) for plain
//! split matching; the exact-sum reference path costs ≈ 0.47 ms at M = 9.
//! At M = 9 about 40 % of it is the band sums, 15 % the Bessel values of the
//! first Nsum modes, 15 % the 1600 root solves (examples/galerkin_check.rs).
//!
//! Not done: the basis is ACB only (no "A alone" option in the public API);
//! N2 stays at docs/model.md §10's 16 Nsum (a longer closed-form tail expansion,
//! e.g. the (c²-c³/3)/M³ phase and the O(1/m⁴) D_n terms, would allow a
//! shorter band).

// Index loops over several parallel arrays mirror the formulas of docs/model.md §10.
#![allow(clippy::needless_range_loop)]

use super::{FluidSolution, GapFlow, GapSource, OuterAmplitudes};
use crate::bessel;
use crate::params::Geometry;
use crate::waves;
use nalgebra::{DMatrix, SymmetricEigen};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;
use std::sync::Arc;

/// Default number of basis functions per half problem (docs/model.md §10.2);
/// defined once, in [`crate::params`].
pub use crate::params::DEFAULT_BASIS;
/// Default Nsum of docs/model.md §10.5 (sets N2 = 16 Nsum). 50 rather than the
/// suggested 100: the same results to the solver's noise floor (tested in
/// `tail_makes_results_independent_of_nsum`) at about half the cost.
pub const DEFAULT_NSUM: usize = 50;
/// Cap on the outer modes summed term by term per period and on the gap
/// modes summed per geometry.
pub const MAX_EXACT_MODES: usize = 200_000;
/// Range of [`GapSource::wanted_modes`]: ceil(4ℓ/(πε)) clamped to this.
pub const GAP_MODES_RANGE: (usize, usize) = (16, 1200);
/// Hankel terms β_0..β_{HANKEL_TERMS-1} used in the closed-form tails.
const HANKEL_TERMS: usize = 6;
/// Relative size (against the leading Hankel term) below which a higher
/// Hankel order is dropped from the asymptotic band sums.
const BAND_TOL: f64 = 1e-12;
/// Relative eigenvalue cut of the truncated solve.
const EIGEN_CUT: f64 = 1e-15;

/// A Gegenbauer family of the interface basis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// ν = 1/6, weight (1-t²)^{-1/3}: the r^{-1/3} corner velocity.
    A,
    /// ν = 5/6, weight (1-t²)^{1/3}: the r^{1/3} terms.
    B,
    /// ν = 1/2, Legendre: the regular part.
    C,
}

impl Family {
    /// Gegenbauer index ν.
    pub fn nu(self) -> f64 {
        match self {
            Family::A => 1.0 / 6.0,
            Family::B => 5.0 / 6.0,
            Family::C => 0.5,
        }
    }

    fn index(self) -> usize {
        match self {
            Family::A => 0,
            Family::B => 1,
            Family::C => 2,
        }
    }
}

/// One interface function `w(t) = (1-t²)^{ν-1/2} C_{2j}^ν(t)`, t = (z+h)/ℓ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BasisFunction {
    /// Family (sets ν).
    pub family: Family,
    /// j: the Gegenbauer degree is 2j (w is even in t).
    pub degree: usize,
    /// ν of the family.
    pub nu: f64,
    /// Bessel order μ = 2j + ν of its cosine transform.
    pub order: f64,
    /// a = (-1)^j π Γ(2j+2ν) / ((2j)! Γ(ν)).
    pub scale: f64,
}

impl BasisFunction {
    /// The function of `family` with Gegenbauer degree 2j.
    pub fn new(family: Family, j: usize) -> Self {
        let nu = family.nu();
        // Γ(2j+2ν)/(2j)! = Γ(2ν) Π_{l=0}^{2j-1} (2ν+l)/(l+1).
        let mut r = bessel::gamma(2.0 * nu);
        for l in 0..2 * j {
            r *= (2.0 * nu + l as f64) / (l + 1) as f64;
        }
        let sign = if j.is_multiple_of(2) { 1.0 } else { -1.0 };
        BasisFunction { family, degree: j, nu, order: 2.0 * j as f64 + nu, scale: sign * PI * r / bessel::gamma(nu) }
    }

    /// w(t) for 0 ≤ t < 1 (dimensionless; singular at t = 1 for family A).
    pub fn value(&self, t: f64) -> f64 {
        let one_minus = (1.0 - t) * (1.0 + t);
        one_minus.powf(self.nu - 0.5) * gegenbauer(2 * self.degree, self.nu, t)
    }

    /// `∫_0^1 w(t) cos κt dt = a (2κ)^{-ν} J_μ(κ)` given J_μ(κ).
    fn cos_transform_with(&self, kappa: f64, j_mu: f64) -> f64 {
        if kappa == 0.0 {
            return self.cos_transform_at_zero();
        }
        self.scale * (2.0 * kappa).powf(-self.nu) * j_mu
    }

    /// κ = 0 limit: δ_{j0} a 2^{-2ν}/Γ(ν+1) (= ∫_0^1 w dt).
    fn cos_transform_at_zero(&self) -> f64 {
        if self.degree == 0 {
            self.scale * 2f64.powf(-2.0 * self.nu) / bessel::gamma(self.nu + 1.0)
        } else {
            0.0
        }
    }

    /// `∫_0^1 w(t) cos κt dt` (dimensionless), closed form.
    pub fn cos_transform(&self, kappa: f64) -> f64 {
        self.cos_transform_with(kappa, bessel::bessel_j(self.order, kappa))
    }

    /// `e^{-y} ∫_0^1 w(t) cosh yt dt = (-1)^j a (2y)^{-ν} e^{-y} I_μ(y)`.
    pub fn cosh_transform_scaled(&self, y: f64) -> f64 {
        if y == 0.0 {
            return self.cos_transform_at_zero();
        }
        let sign = if self.degree.is_multiple_of(2) { 1.0 } else { -1.0 };
        sign * self.scale * (2.0 * y).powf(-self.nu) * bessel::bessel_i_scaled(self.order, y)
    }

    /// Hankel coefficients β_k = e^{-i(μπ/2+π/4)} i^k a_k(μ) of
    /// `J_μ(x) = √(2/(πx)) Re[e^{ix} Σ β_k x^{-k}]`.
    fn hankel_betas(&self) -> [C64; HANKEL_TERMS] {
        let base = C64::from_polar(1.0, -(0.5 * self.order + 0.25) * PI);
        let mut out = [C64::new(0.0, 0.0); HANKEL_TERMS];
        let mut ik = C64::new(1.0, 0.0);
        for (k, o) in out.iter_mut().enumerate() {
            *o = base * ik * bessel::hankel_coefficient(self.order, k);
            ik *= C64::new(0.0, 1.0);
        }
        out
    }
}

/// Gegenbauer polynomial C_n^ν(t) by its three-term recurrence.
pub fn gegenbauer(n: usize, nu: f64, t: f64) -> f64 {
    let mut c0 = 1.0;
    if n == 0 {
        return c0;
    }
    let mut c1 = 2.0 * nu * t;
    for k in 2..=n {
        let kf = k as f64;
        let c2 = (2.0 * t * (kf + nu - 1.0) * c1 - (kf + 2.0 * nu - 2.0) * c0) / kf;
        c0 = c1;
        c1 = c2;
    }
    c1
}

/// The first M functions of the round-robin A0 C0 B0 A1 C1 B1 … basis.
pub fn acb_basis(m: usize) -> Vec<BasisFunction> {
    let order = [Family::A, Family::C, Family::B];
    (0..m).map(|i| BasisFunction::new(order[i % 3], i / 3)).collect()
}

/// The even-part basis: [`acb_basis`]`(m)` plus the next A function.
pub fn even_basis(m: usize) -> Vec<BasisFunction> {
    let mut v = acb_basis(m);
    let next_a = v.iter().filter(|f| f.family == Family::A).count();
    v.push(BasisFunction::new(Family::A, next_a));
    v
}

/// Evaluates the cosine transforms of a basis at many κ, computing each
/// family's Bessel orders ν, ν+1, …, ν+2j_max once per κ.
#[derive(Clone, Debug)]
struct Projector {
    funcs: Vec<BasisFunction>,
    /// Orders needed per family (0: family unused).
    orders: [usize; 3],
}

impl Projector {
    fn new(funcs: &[BasisFunction]) -> Self {
        let mut orders = [0usize; 3];
        for f in funcs {
            let i = f.family.index();
            orders[i] = orders[i].max(2 * f.degree + 1);
        }
        Projector { funcs: funcs.to_vec(), orders }
    }

    fn max_order(&self) -> f64 {
        self.funcs.iter().map(|f| f.order).fold(0.0, f64::max)
    }

    /// out[i] = ∫_0^1 w_i cos κt dt; `buf` is scratch.
    fn cos_transforms(&self, kappa: f64, buf: &mut [Vec<f64>; 3], out: &mut [f64]) {
        if kappa == 0.0 {
            for (o, f) in out.iter_mut().zip(&self.funcs) {
                *o = f.cos_transform_at_zero();
            }
            return;
        }
        let nus = [Family::A.nu(), Family::B.nu(), Family::C.nu()];
        let sc = kappa.sin_cos();
        let ln2k = (2.0 * kappa).ln();
        let mut pow = [0.0; 3]; // (2κ)^{-ν} per family
        for fam in 0..3 {
            if self.orders[fam] > 0 {
                buf[fam].resize(self.orders[fam], 0.0);
                bessel::bessel_j_orders_with(nus[fam], kappa, sc, &mut buf[fam]);
                pow[fam] = (-nus[fam] * ln2k).exp();
            }
        }
        for (o, f) in out.iter_mut().zip(&self.funcs) {
            let fam = f.family.index();
            *o = f.scale * pow[fam] * buf[fam][2 * f.degree];
        }
    }

    /// `factor × e^{-y} ∫_0^1 w_i cosh yt dt` for every function, one scaled-I
    /// run per family.
    fn cosh_transforms_scaled(&self, y: f64, factor: f64) -> Vec<f64> {
        if y == 0.0 {
            return self.funcs.iter().map(|f| factor * f.cos_transform_at_zero()).collect();
        }
        let nus = [Family::A.nu(), Family::B.nu(), Family::C.nu()];
        let mut buf = [[0.0f64; 64]; 3];
        let mut pow = [0.0; 3];
        let mut long: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        for fam in 0..3 {
            let n = self.orders[fam];
            if n > 0 {
                if n <= 64 {
                    bessel::bessel_i_scaled_orders(nus[fam], y, &mut buf[fam][..n]);
                } else {
                    long[fam] = vec![0.0; n];
                    bessel::bessel_i_scaled_orders(nus[fam], y, &mut long[fam]);
                }
                pow[fam] = (2.0 * y).powf(-nus[fam]);
            }
        }
        self.funcs
            .iter()
            .map(|f| {
                let fam = f.family.index();
                let v = if self.orders[fam] <= 64 { buf[fam][2 * f.degree] } else { long[fam][2 * f.degree] };
                let sign = if f.degree % 2 == 0 { 1.0 } else { -1.0 };
                factor * sign * f.scale * pow[fam] * v
            })
            .collect()
    }
}

/// Table of `J_{ν+k}(mπ)` (k < orders) per family, grown on demand in m:
/// the gap projections depend only on m and the basis function, not on the
/// geometry or the period. Owned by its caller (a [`crate::fluid::FluidPlanner`],
/// itself owned by [`crate::sweep::Solver`]), never shared between callers. A
/// family's rows are kept only while its order count is the one asked for, so
/// a problem built from a warm table is bit-identical to one built from an
/// empty table.
#[derive(Debug, Default)]
pub struct GapBesselTable {
    orders: [usize; 3],
    rows: [usize; 3],
    values: [Vec<f64>; 3],
}

/// Gap projections `P_{i m} = ℓ ∫_0^1 w_i cos(mπ t) dt` for 0-based gap
/// mode m, rows 0..rows, row-major m * nfuncs + i.
fn gap_projection_table(proj: &Projector, gap_length: f64, rows: usize, t: &mut GapBesselTable) -> Vec<f64> {
    let nf = proj.funcs.len();
    let nus = [Family::A.nu(), Family::B.nu(), Family::C.nu()];
    for fam in 0..3 {
        let need = proj.orders[fam];
        if need == 0 {
            continue;
        }
        if need != t.orders[fam] {
            t.orders[fam] = need;
            t.rows[fam] = 0;
            t.values[fam].clear();
        }
        let ord = t.orders[fam];
        if rows > t.rows[fam] {
            let mut buf = vec![0.0; ord];
            for m in t.rows[fam]..rows {
                bessel::bessel_j_orders(nus[fam], m as f64 * PI, &mut buf);
                t.values[fam].extend_from_slice(&buf);
            }
            t.rows[fam] = rows;
        }
    }
    let mut out = vec![0.0; rows * nf];
    for m in 0..rows {
        let kappa = m as f64 * PI;
        for (i, f) in proj.funcs.iter().enumerate() {
            let fam = f.family.index();
            let j = t.values[fam][m * t.orders[fam] + 2 * f.degree];
            out[m * nf + i] = gap_length * f.cos_transform_with(kappa, j);
        }
    }
    out
}

/// Gap projections of one geometry's basis, extendable past the table.
#[derive(Debug)]
struct GapProjections {
    projector: Projector,
    gap_length: f64,
    rows: usize,
    table: Vec<f64>,
}

impl GapProjections {
    fn nfuncs(&self) -> usize {
        self.projector.funcs.len()
    }

    /// P_{i m} for i < out.len() (m 0-based).
    fn row(&self, m: usize, buf: &mut [Vec<f64>; 3], out: &mut [f64]) {
        let nf = self.nfuncs();
        if m < self.rows {
            out.copy_from_slice(&self.table[m * nf..m * nf + out.len()]);
        } else {
            let mut full = vec![0.0; nf];
            self.projector.cos_transforms(m as f64 * PI, buf, &mut full);
            for (o, v) in out.iter_mut().zip(&full) {
                *o = self.gap_length * v;
            }
        }
    }
}

/// Hurwitz ζ(s, a) = Σ_{m≥0} (m+a)^{-s}, s > 1, a ≥ 1 (Euler–Maclaurin
/// after ten explicit terms).
pub fn hurwitz_zeta(s: f64, a: f64) -> f64 {
    let mut sum = 0.0;
    let mut x = a;
    for _ in 0..10 {
        sum += x.powf(-s);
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
    sum += x.powf(1.0 - s) / (s - 1.0) + 0.5 * x.powf(-s);
    // (s)_{2j-1} x^{-s-2j+1}
    let mut poch = s; // (s)_1
    let mut xp = x.powf(-s - 1.0);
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
const STIRLING: [[f64; 25]; 25] = stirling_table();

const fn stirling_table() -> [[f64; 25]; 25] {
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
fn oscillating_sum(s: f64, theta: f64, n0: usize) -> C64 {
    let th = theta.rem_euclid(2.0 * PI);
    let n = n0 as f64;
    if th.min(2.0 * PI - th) < 1e-12 {
        return C64::new(hurwitz_zeta(s, n), 0.0);
    }
    let z = C64::from_polar(1.0, th);
    let one_minus = C64::new(1.0, 0.0) - z;
    let w = z / one_minus;
    let zn = C64::from_polar(1.0, (n * th).rem_euclid(2.0 * PI));
    let st = &STIRLING;
    // f^{(r)}(n) = (-1)^r (s)_r n^{-s-r}
    let nr = 20;
    let mut deriv = vec![0.0; nr + 1];
    let mut d = n.powf(-s);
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
const NY: usize = 5;
const Y_0: usize = 0;
const Y_2L: usize = 1;
const Y_HL: usize = 2;
const Y_D: usize = 3;
const Y_2H: usize = 4;
/// Hankel products CO_p, CS_p for p < NP.
const NP: usize = 2 * HANKEL_TERMS - 1;
/// Every exponent is q = r/3. Kernel: q = σ+1+p with σ = ν_i+ν_j ∈
/// {1/3, …, 5/3}, so r ∈ [R_MIN, R_MAX].
const R_MIN: usize = 4;
const R_MAX: usize = 8 + 3 * (NP - 1);
/// V_i: q = ν+3/2+k, ν ∈ {1/6, 1/2, 5/6}, so r ∈ [RV_MIN, RV_MAX].
const RV_MIN: usize = 5;
const RV_MAX: usize = 7 + 3 * (HANKEL_TERMS - 1);
/// W_self: q = 2.
const R_WSELF: usize = 6;
const NR: usize = R_MAX + 1;
/// Largest 3s of the E(s, θ) sums of the closed-form tail (s = 1+q+t, t ≤ 4).
const S3_MAX: usize = R_MAX + 3 + 12;

/// Whether the sum at (phase y, exponent r/3) is used.
fn needed(y: usize, r: usize) -> bool {
    match y {
        Y_0 | Y_2L => (R_MIN..=R_MAX).contains(&r),
        Y_HL | Y_D => (RV_MIN..=RV_MAX).contains(&r),
        _ => r == R_WSELF,
    }
}

/// `Σ D_n K_n^{-r/3} e^{i K_n y}` over a range of outer modes, [y][r].
type ModeSums = [[C64; NR]; NY];

/// Closed-form tails of the outer-mode sums:
/// `T(q, y) = Σ_{m ≥ n0} D_n K_n^{-q} e^{i K_n y}` (n = m + 1 the mode,
/// K_n h ≈ mπ - νh/(mπ)), from the large-m expansion
/// `D_n K_n^{-q} ≈ (2/h)(mπ/h)^{-1-q}(1 + (2+q) c_K/m²)`, c_K = νh/π², and
/// `e^{iK y} ≈ e^{imπy/h} e^{-iνy/(mπ)}` expanded to (1/m)^4. The sums
/// `E(s, πy/h) = Σ_{m≥n0} m^{-s} e^{iπym/h}` do not depend on the period and
/// are cached; per period only the (1/m)^t coefficients change.
#[derive(Debug)]
struct OuterTail {
    depth: f64,
    ys: [f64; NY],
    /// E(s3/3, πy/h), [y][s3] (zero where unused).
    e: Vec<Vec<C64>>,
    /// (2/h)(π/h)^{-1-r/3}.
    pref: Vec<f64>,
}

impl OuterTail {
    fn new(depth: f64, ys: [f64; NY], n0: usize) -> Self {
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
        let pref = (0..NR).map(|r| (2.0 / depth) * (PI / depth).powf(-1.0 - r as f64 / 3.0)).collect();
        OuterTail { depth, ys, e, pref }
    }

    /// Adds T(r/3, y) for every needed (y, r) at ν = σ²/g.
    fn add_to(&self, nu: f64, out: &mut ModeSums) {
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
fn hankel_products(bi: &[C64; HANKEL_TERMS], bj: &[C64; HANKEL_TERMS]) -> ([C64; NP], [C64; NP]) {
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
struct PairCoef {
    i: usize,
    j: usize,
    r0: usize,
    co: [C64; NP],
    cs: [C64; NP],
}

/// Asymptotic V_i: `Im Σ_k [b1_k (A(h+ℓ) - A(2ℓ)) + b2_k (A(d) - A(0))]` at
/// r = r0 + 3k.
#[derive(Debug)]
struct VCoef {
    r0: usize,
    b1: [C64; HANKEL_TERMS],
    b2: [C64; HANKEL_TERMS],
}

/// Per-mode quantities of outer mode m at x = K_m h (c = νh), with the
/// phase e^{iK h} = (-1)^m (x - ic)/√(x² + c²) taken from the root equation:
/// (K, D = 1/(K N), sin Kh, e^{iKh}), using N = (h/2)(1 - c/(x² + c²)).
#[inline]
fn outer_mode(h: f64, c: f64, m: usize, x: f64) -> (f64, f64, C64) {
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
fn small_cos_sin(phi: f64) -> (f64, f64) {
    if phi.abs() > 0.2 {
        let (s, c) = phi.sin_cos();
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
struct BandData {
    /// (mπ/h)^{-1/3}.
    t0: Vec<f64>,
    /// cos, sin (mπℓ/h).
    zc: Vec<f64>,
    zs: Vec<f64>,
    /// Modes (from the band start) carrying exponent r; non-increasing in r.
    counts: Vec<usize>,
}

/// The period-independent part of the Galerkin problem of one geometry and
/// basis size: the gap-region Gram matrices (exact sums plus ζ tail), the
/// gap projections, the truncation parameters, the closed-form tail sums and
/// the Hankel combination coefficients. [`GalerkinProblem::solve`] then costs
/// one outer-mode sum per period.
#[derive(Debug)]
pub struct GalerkinProblem {
    geometry: Geometry,
    basis: usize,
    /// Even basis (M+1 functions); the odd basis is its first M.
    funcs: Vec<BasisFunction>,
    projector: Projector,
    /// Outer evanescent modes m = 1..=nsum summed term by term with exact
    /// Bessel values.
    nsum: usize,
    /// N2: modes nsum < m ≤ N2 form the asymptotic band (scalar sums), the
    /// closed-form tail starts at N2 + 1. With exact sums nsum = N2.
    outer_modes: usize,
    /// Gap modes m = 0..gap_exact-1 summed term by term.
    gap_exact: usize,
    /// Σ_m (g_m/L_m) P_im P_jm, odd (g_1 = b, g_m = tanh λb/λ), (M+1)².
    gap_gram_odd: DMatrix<f64>,
    /// Σ_{m≥2} (g_m/L_m) P_im P_jm, even (g_m = coth λb/λ), (M+1)².
    gap_gram_even: DMatrix<f64>,
    /// Orthonormal null space ((M+1) × M) of the zero-flux constraint of
    /// the even part, m_i = ∫_gap w_i dz.
    null_q: DMatrix<f64>,
    tail: OuterTail,
    pairs: Vec<PairCoef>,
    vcoef: Vec<VCoef>,
    band: BandData,
    projections: Arc<GapProjections>,
}

/// Distance of θ from the nearest multiple of 2π.
fn phase_distance(theta: f64) -> f64 {
    let t = theta.rem_euclid(2.0 * PI);
    t.min(2.0 * PI - t)
}

impl GalerkinProblem {
    /// Problem with M = `basis` functions per half problem, Nsum = [`DEFAULT_NSUM`].
    pub fn new(geometry: &Geometry, basis: usize) -> Self {
        Self::with_nsum(geometry, basis, DEFAULT_NSUM)
    }

    /// [`Self::new`] reading and growing the caller's gap-Bessel table (the
    /// result is bit-identical to [`Self::new`]'s; only the cost differs).
    pub fn with_table(geometry: &Geometry, basis: usize, table: &mut GapBesselTable) -> Self {
        Self::build(geometry, basis, DEFAULT_NSUM, false, table)
    }

    /// Problem with an explicit Nsum (docs/model.md §10.5; N2 = 16 Nsum or more).
    pub fn with_nsum(geometry: &Geometry, basis: usize, nsum: usize) -> Self {
        Self::build(geometry, basis, nsum, false, &mut GapBesselTable::default())
    }

    /// Reference problem that sums every outer mode up to N2 term by term
    /// with exact Bessel values (no asymptotic band): slower (≈ 0.6 ms per
    /// period at M = 9), same N2 and closed-form tail as [`Self::new`].
    pub fn with_exact_sums(geometry: &Geometry, basis: usize) -> Self {
        Self::build(geometry, basis, DEFAULT_NSUM, true, &mut GapBesselTable::default())
    }

    /// [`Self::with_exact_sums`] with an explicit Nsum (which sets N2).
    pub fn with_nsum_exact(geometry: &Geometry, basis: usize, nsum: usize) -> Self {
        Self::build(geometry, basis, nsum, true, &mut GapBesselTable::default())
    }

    fn build(geometry: &Geometry, basis: usize, nsum: usize, exact: bool, bessel_table: &mut GapBesselTable) -> Self {
        assert!(basis >= 1, "galerkin: basis size must be at least 1");
        let h = geometry.depth;
        let d = geometry.draft;
        let b = geometry.half_width;
        let l = geometry.gap();
        let funcs = even_basis(basis);
        let projector = Projector::new(&funcs);
        let mu = projector.max_order();
        let hankel: Vec<_> = funcs.iter().map(|f| f.hankel_betas()).collect();
        let nsum_outer = nsum.max((2.0 * mu * mu * h / (PI * l)).ceil() as usize + 1).max((2.0 * mu * mu / PI).ceil() as usize + 1);
        let theta_min = phase_distance(PI * d / h).min(phase_distance(2.0 * PI * l / h)).min(phase_distance(PI * (h + l) / h));
        let outer_modes = (16 * nsum_outer).max((40.0 / theta_min).ceil() as usize).min(MAX_EXACT_MODES);
        let nsum_outer = if exact { outer_modes } else { nsum_outer.min(outer_modes) };
        let nsum_gap = nsum.max((2.0 * mu * mu / PI).ceil() as usize + 1);
        let gap_exact = (16 * nsum_gap).max((20.0 * l / (PI * b)).ceil() as usize + 1).max(GAP_MODES_RANGE.1 + 1).min(MAX_EXACT_MODES);
        let nf = funcs.len();
        let table = gap_projection_table(&projector, l, gap_exact, bessel_table);
        let mut odd = DMatrix::<f64>::zeros(nf, nf);
        let mut even = DMatrix::<f64>::zeros(nf, nf);
        // m = 0: odd only, g_1/L_1 = b/ℓ.
        let p0 = &table[0..nf];
        for i in 0..nf {
            for j in 0..nf {
                odd[(i, j)] += b / l * p0[i] * p0[j];
            }
        }
        for m in 1..gap_exact {
            let lam = waves::gap_wavenumber(m, l);
            let e = (-2.0 * lam * b).exp();
            let om = -(-2.0 * lam * b).exp_m1();
            let wo = 2.0 / l * (om / (1.0 + e)) / lam; // (g/L) odd
            let we = 2.0 / l * ((1.0 + e) / om) / lam; // (g/L) even
            let p = &table[m * nf..(m + 1) * nf];
            for j in 0..nf {
                for i in j..nf {
                    let pp = p[i] * p[j];
                    odd[(i, j)] += wo * pp;
                    even[(i, j)] += we * pp;
                }
            }
        }
        // ζ tail, tanh = coth = 1: (g/L) P_i P_j = ℓ² a_i a_j 2^{-σ}/π Re Σ_p (CO_p + CS_p) 2 x^{-σ-2-p}, x = mπ.
        let mut pairs = Vec::with_capacity(nf * (nf + 1) / 2);
        // Largest x = Kℓ at which the term of exponent r/3 still matters
        // (relative size BAND_TOL against the leading Hankel term).
        let mut reach = vec![0.0f64; NR];
        let mut need = |r: usize, p: usize, mag: f64| {
            let x = if p == 0 { f64::INFINITY } else { (mag / BAND_TOL).powf(1.0 / p as f64) };
            reach[r] = reach[r].max(x);
        };
        for j in 0..nf {
            for i in j..nf {
                let (fi, fj) = (&funcs[i], &funcs[j]);
                let sig = fi.nu + fj.nu;
                let (co, cs) = hankel_products(&hankel[i], &hankel[j]);
                let mut s = 0.0;
                for p in 0..NP {
                    let q = sig + 2.0 + p as f64;
                    s += (co[p] + cs[p]).re * 2.0 * PI.powf(-q) * hurwitz_zeta(q, gap_exact as f64);
                }
                let pre = l * l * fi.scale * fj.scale * 2f64.powf(-sig) / PI;
                let tail = pre * s;
                odd[(i, j)] += tail;
                even[(i, j)] += tail;
                // Outer asymptotic kernel coefficients.
                let r0 = (3.0 * (sig + 1.0)).round() as usize;
                let mut pc = PairCoef { i, j, r0, co: [C64::new(0.0, 0.0); NP], cs: [C64::new(0.0, 0.0); NP] };
                for p in 0..NP {
                    need(r0 + 3 * p, p, co[p].norm().max(cs[p].norm()));
                    let lq = l.powf(-(sig + 1.0 + p as f64));
                    pc.co[p] = co[p] * (pre * lq);
                    pc.cs[p] = cs[p] * (pre * lq);
                }
                pairs.push(pc);
            }
        }
        for j in 0..nf {
            for i in j..nf {
                odd[(j, i)] = odd[(i, j)];
                even[(j, i)] = even[(i, j)];
            }
        }
        let vcoef = funcs
            .iter()
            .zip(&hankel)
            .map(|(f, beta)| {
                let pre = l * f.scale * 2f64.powf(-f.nu) * (2.0 / PI).sqrt() * 0.5;
                for (k, bk) in beta.iter().enumerate() {
                    need((3.0 * (f.nu + 1.5)).round() as usize + 3 * k, k, bk.norm());
                }
                let mut vc = VCoef { r0: (3.0 * (f.nu + 1.5)).round() as usize, b1: [C64::new(0.0, 0.0); HANKEL_TERMS], b2: [C64::new(0.0, 0.0); HANKEL_TERMS] };
                for k in 0..HANKEL_TERMS {
                    let lq = l.powf(-(f.nu + 0.5 + k as f64));
                    vc.b1[k] = beta[k] * (pre * lq);
                    vc.b2[k] = beta[k].conj() * (pre * lq);
                }
                vc
            })
            .collect();
        let null_q = null_space(p0);
        let band = if exact {
            BandData::default()
        } else {
            let nb = outer_modes - nsum_outer;
            // K_m ℓ > (m - 1/2)πℓ/h: modes past m_end never reach below `reach`.
            let mut counts: Vec<usize> = reach
                .iter()
                .map(|&x| if x.is_finite() { ((x * h / (PI * l) + 1.5).floor() as usize).saturating_sub(nsum_outer).min(nb) } else { nb })
                .collect();
            for r in (0..NR - 1).rev() {
                counts[r] = counts[r].max(counts[r + 1]);
            }
            let ms = nsum_outer + 1..=outer_modes;
            let t0 = ms.clone().map(|m| (m as f64 * PI / h).powf(-1.0 / 3.0)).collect();
            let (zs, zc) = ms.map(|m| (m as f64 * PI * l / h).sin_cos()).unzip();
            BandData { t0, zc, zs, counts }
        };
        let tail = OuterTail::new(h, [0.0, 2.0 * l, h + l, d, 2.0 * h], outer_modes + 1);
        let projections = Arc::new(GapProjections { projector: projector.clone(), gap_length: l, rows: gap_exact, table });
        GalerkinProblem {
            geometry: *geometry,
            basis,
            funcs,
            projector,
            nsum: nsum_outer,
            outer_modes,
            gap_exact,
            gap_gram_odd: odd,
            gap_gram_even: even,
            null_q,
            tail,
            pairs,
            vcoef,
            band,
            projections,
        }
    }

    /// The geometry solved.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// M, the functions per half problem.
    pub fn basis(&self) -> usize {
        self.basis
    }

    /// (outer modes summed per period with exact Bessel values, gap modes
    /// summed once) term by term.
    pub fn exact_modes(&self) -> (usize, usize) {
        (self.nsum, self.gap_exact)
    }

    /// N2: the last outer mode of the asymptotic band (the closed-form tail
    /// starts after it). Equal to `exact_modes().0` for [`Self::with_exact_sums`].
    pub fn outer_modes(&self) -> usize {
        self.outer_modes
    }

    /// Outer-mode sums of one period: K^R's outer part (nf × nf, lower
    /// triangle filled and mirrored), the real part of V (Σ_{n≥2}) and of W_self.
    fn outer_sums(&self, nu: f64) -> (DMatrix<f64>, Vec<f64>, f64) {
        let geo = &self.geometry;
        let (h, d, l) = (geo.depth, geo.draft, geo.gap());
        let _ = d;
        let nf = self.funcs.len();
        let c = nu * h;
        let mut eps = vec![0.0; self.outer_modes];
        waves::evanescent_root_offsets(c, 1, &mut eps);
        let mut outer = DMatrix::<f64>::zeros(nf, nf);
        let mut vsum = vec![0.0; nf];
        let mut wself = 0.0;
        // Exact part m = 1..=nsum.
        let mut buf: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        let mut fin = vec![0.0; nf];
        for (idx, &e) in eps[..self.nsum].iter().enumerate() {
            let m = idx + 1;
            let (kk, dn, eh) = outer_mode(h, c, m, m as f64 * PI - e);
            let wn = (eh.im - (kk * l).sin()) / kk;
            self.projector.cos_transforms(kk * l, &mut buf, &mut fin);
            for (i, fv) in fin.iter_mut().enumerate() {
                *fv *= l;
                vsum[i] += dn * *fv * wn;
            }
            for j in 0..nf {
                let dfj = dn * fin[j];
                for i in j..nf {
                    outer[(i, j)] += dfj * fin[i];
                }
            }
            wself += dn * wn * wn;
        }
        // Asymptotic sums: closed-form tail (m > N2), W_self's part of it,
        // then the band nsum < m ≤ N2.
        let zero = C64::new(0.0, 0.0);
        let mut sums: ModeSums = [[zero; NR]; NY];
        self.tail.add_to(nu, &mut sums);
        let r = R_WSELF;
        wself += (sums[Y_0][r] - 0.5 * sums[Y_2H][r] - sums[Y_D][r] + sums[Y_HL][r] - 0.5 * sums[Y_2L][r]).re;
        wself += band_sums(h, l, c, self.nsum + 1, &eps[self.nsum..], &self.band, &mut sums);
        for pc in &self.pairs {
            let mut s = 0.0;
            for p in 0..NP {
                let r = pc.r0 + 3 * p;
                s += (pc.co[p] * sums[Y_2L][r] + pc.cs[p] * sums[Y_0][r]).re;
            }
            outer[(pc.i, pc.j)] += s;
        }
        for (vs, vc) in vsum.iter_mut().zip(&self.vcoef) {
            let mut s = 0.0;
            for k in 0..HANKEL_TERMS {
                let r = vc.r0 + 3 * k;
                s += (vc.b1[k] * (sums[Y_HL][r] - sums[Y_2L][r]) + vc.b2[k] * (sums[Y_D][r] - sums[Y_0][r])).im;
            }
            *vs += s;
        }
        for j in 0..nf {
            for i in j..nf {
                outer[(j, i)] = outer[(i, j)];
            }
        }
        (outer, vsum, wself)
    }

    /// Solves the fluid problem at `period` (s).
    pub fn solve(&self, period: f64) -> FluidSolution {
        let geo = &self.geometry;
        let (h, d, b, l, g) = (geo.depth, geo.draft, geo.half_width, geo.gap(), geo.gravity);
        let nf = self.funcs.len();
        let m_odd = self.basis;
        let omega = 2.0 * PI / period;
        let nu = omega * omega / g;
        let k = waves::propagating_wavenumber(omega, h, g);
        // Propagating mode: N_1, W_1, F_i1 (scaled I: no overflow).
        let e2 = (-2.0 * k * h).exp();
        let sech2 = 4.0 * e2 / ((1.0 + e2) * (1.0 + e2));
        let tanh = (-(-2.0 * k * h).exp_m1()) / (1.0 + e2);
        let norm1 = 0.5 * h * sech2 + tanh / (2.0 * k);
        let wall1 = (tanh - waves::sinh_over_cosh(k, l, h)) / k;
        let c1 = 1.0 / (k * norm1);
        let shift = 2.0 * (-k * d).exp() / (1.0 + e2);
        let f1 = self.projector.cosh_transforms_scaled(k * l, l * shift);
        let (outer, vsum, wself) = self.outer_sums(nu);
        let i1 = C64::new(0.0, 1.0);
        let v: Vec<C64> = (0..nf).map(|i| C64::new(vsum[i], 0.0) + i1 * c1 * f1[i] * wall1).collect();
        let w_self = C64::new(wself, 0.0) + i1 * c1 * wall1 * wall1;
        let phase = C64::from_polar(1.0, -k * b); // e^{-ikb}
        // Odd part: M functions, scattering and radiation.
        let kr_odd = DMatrix::from_fn(m_odd, m_odd, |i, j| outer[(i, j)] + self.gap_gram_odd[(i, j)]);
        let f1o = &f1[..m_odd];
        let rhs_r: Vec<C64> = v[..m_odd].iter().map(|&vi| -i1 * nu * vi).collect();
        let mut odd = solve_rank_one(&kr_odd, f1o, c1, &[rhs_r]);
        let (alpha_r, f_alpha_r) = odd.extras.pop().expect("one extra right-hand side");
        // Scattering, odd: r = -e^{-ikb} F_1, so α^o = -e^{-ikb} × (solution for F_1).
        let alpha_o: Vec<C64> = odd.unit.iter().map(|a| -phase * a).collect();
        let f_alpha_o = -phase * odd.g / (C64::new(1.0, 0.0) + i1 * c1 * odd.g);
        // Even part: M+1 functions restricted to flux·α = 0; r = +e^{-ikb} F_1.
        let kr_even = outer + &self.gap_gram_even;
        let q = &self.null_q;
        let kr_e = q.tr_mul(&(kr_even * q));
        let f1e: Vec<f64> = (0..nf - 1).map(|c| (0..nf).map(|i| q[(i, c)] * f1[i]).sum()).collect();
        let even = solve_rank_one(&kr_e, &f1e, c1, &[]);
        let f_alpha_e = phase * even.g / (C64::new(1.0, 0.0) + i1 * c1 * even.g);
        let alpha_e: Vec<C64> = (0..nf).map(|i| (0..nf - 1).map(|c| phase * even.unit[c] * q[(i, c)]).sum()).collect();
        // Far field (§1.5).
        let ikn1 = C64::new(0.0, k * norm1);
        let e1 = f_alpha_e / ikn1 + 0.5 * phase;
        let o1 = f_alpha_o / ikn1 - 0.5 * phase;
        let o1r = (f_alpha_r + i1 * nu * wall1) / ikn1;
        // Wall force /ρw = 2ig[-A e^{-ikb} W_1 - V·α^o - iνS W_self].
        let i2g = C64::new(0.0, 2.0 * g);
        let v_dot = |x: &[C64]| -> C64 { v[..m_odd].iter().zip(x).map(|(a, b)| a * b).sum() };
        let excitation = i2g * (-phase * wall1 - v_dot(&alpha_o));
        let radiation = i2g * (-v_dot(&alpha_r) - i1 * nu * w_self);
        let source = GalerkinGapFlow { projections: self.projections.clone(), half_width: b, gap_length: l, depth: h, nu, even_scatter: alpha_e, odd_scatter: alpha_o, odd_radiation: alpha_r };
        let count = source.wanted_modes(0.1);
        let (gs, gr) = source.flows(count);
        FluidSolution {
            period,
            omega,
            k,
            group_velocity: waves::group_velocity(omega, k, h),
            scatter_reflected: e1 - o1,
            scatter_transmitted: e1 + o1,
            radiation_reflected: -o1r,
            radiation_transmitted: o1r,
            excitation,
            radiation,
            gap_scatter: gs,
            gap_radiation: gr,
            outer: super::propagating_outer(k, e1 - o1, e1 + o1, -o1r, o1r),
            geometry: *geo,
            gap_source: Some(Arc::new(source)),
        }
    }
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
fn band_sums(h: f64, l: f64, c: f64, m0: usize, eps: &[f64], band: &BandData, sums: &mut ModeSums) -> f64 {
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
            1.0 / kk.cbrt()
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
fn sums7<const W: usize>(p: &mut [f64], k3: &[f64], step: bool, w: [&[f64]; W]) -> [f64; 7] {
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

/// Orthonormal basis (n × (n-1)) of the null space of cᵀ, from the
/// Householder reflection that maps c to a multiple of e_0.
fn null_space(c: &[f64]) -> DMatrix<f64> {
    let n = c.len();
    let norm = c.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut v = c.to_vec();
    v[0] += if c[0] >= 0.0 { norm } else { -norm };
    let vv: f64 = v.iter().map(|x| x * x).sum();
    let mut q = DMatrix::<f64>::zeros(n, n - 1);
    for col in 1..n {
        for row in 0..n {
            let id = if row == col { 1.0 } else { 0.0 };
            q[(row, col - 1)] = id - 2.0 * v[row] * v[col] / vv;
        }
    }
    q
}

/// Solution of `(K^R + i c_1 f fᵀ) α = r` for r = f and for extra
/// right-hand sides (see [`solve_rank_one`]).
struct RankOneSolution {
    /// g = fᵀ K⁺ f (real, ≥ 0).
    g: f64,
    /// α for r = f: K⁺f / (1 + i c_1 g); then fᵀα = g / (1 + i c_1 g).
    unit: Vec<C64>,
    /// (α, fᵀα) for each extra right-hand side.
    extras: Vec<(Vec<C64>, C64)>,
}

/// Solves `(K^R + i c_1 f fᵀ) α = r`: Jacobi scaling, truncated eigen-
/// decomposition of K^R (eigenvalues below 1e-15 λ_max dropped),
/// Sherman–Morrison for the rank-one term. The scalars fᵀK⁺f and fᵀK⁺r are
/// formed in eigen-coordinates (g as a sum of positive terms), and r = f is
/// solved as such, so that for scattering |e_1| = |o_1| = 1/2 — i.e.
/// R² + T² = 1 — holds to round-off however ill-conditioned K^R is.
fn solve_rank_one(kr: &DMatrix<f64>, f: &[f64], c1: f64, extra: &[Vec<C64>]) -> RankOneSolution {
    let n = kr.nrows();
    let scale: Vec<f64> = (0..n).map(|i| if kr[(i, i)] > 0.0 { 1.0 / kr[(i, i)].sqrt() } else { 1.0 }).collect();
    let a = DMatrix::from_fn(n, n, |i, j| scale[i] * kr[(i, j)] * scale[j]);
    let eig = SymmetricEigen::new(a);
    let lam_max = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
    let cut = EIGEN_CUT;
    let keep: Vec<usize> = (0..n).filter(|&c| eig.eigenvalues[c] > cut * lam_max).collect();
    let vec_of = |c: usize| eig.eigenvectors.column(c);
    // Eigen-coordinates ŝ_c(v) = Σ_i V_ic D_i v_i.
    let coords_real = |v: &[f64]| -> Vec<f64> { keep.iter().map(|&c| (0..n).map(|i| vec_of(c)[i] * scale[i] * v[i]).sum()).collect() };
    let coords = |v: &[C64]| -> Vec<C64> { keep.iter().map(|&c| (0..n).map(|i| v[i] * (vec_of(c)[i] * scale[i])).sum()).collect() };
    // K⁺ v = D V (ŝ/λ)
    let back = |s: &[C64]| -> Vec<C64> {
        let mut out = vec![C64::new(0.0, 0.0); n];
        for (k, &c) in keep.iter().enumerate() {
            let p = s[k] / eig.eigenvalues[c];
            for i in 0..n {
                out[i] += p * (vec_of(c)[i] * scale[i]);
            }
        }
        out
    };
    let sf = coords_real(f);
    let g: f64 = keep.iter().zip(&sf).map(|(&c, s)| s * s / eig.eigenvalues[c]).sum();
    let ic1 = C64::new(0.0, c1);
    let denom = C64::new(1.0, 0.0) + ic1 * g;
    let sfc: Vec<C64> = sf.iter().map(|&x| C64::new(x, 0.0)).collect();
    let pf = back(&sfc);
    let unit: Vec<C64> = pf.iter().map(|v| v / denom).collect();
    let extras = extra
        .iter()
        .map(|r| {
            let sr = coords(r);
            let fpr: C64 = keep.iter().enumerate().map(|(k, &c)| sr[k] * sf[k] / eig.eigenvalues[c]).sum();
            let coef = ic1 * fpr / denom;
            let pr = back(&sr);
            (pr.iter().zip(&pf).map(|(x, y)| x - y * coef).collect(), fpr / denom)
        })
        .collect();
    RankOneSolution { g, unit, extras }
}

/// The solved interface velocities of one period, as a [`GapSource`]:
/// gap amplitudes for any number of modes are projections `P_m·α`.
#[derive(Debug)]
pub struct GalerkinGapFlow {
    projections: Arc<GapProjections>,
    half_width: f64,
    gap_length: f64,
    /// h (m).
    depth: f64,
    /// ν = σ²/g (1/m).
    nu: f64,
    /// α^e (M+1), scattering per unit A.
    even_scatter: Vec<C64>,
    /// α^o (M), scattering per unit A.
    odd_scatter: Vec<C64>,
    /// α^r (M), radiation per unit S.
    odd_radiation: Vec<C64>,
}

impl GapSource for GalerkinGapFlow {
    fn flows(&self, modes: usize) -> (GapFlow, GapFlow) {
        let modes = modes.max(1);
        let b = self.half_width;
        let l = self.gap_length;
        let nf = self.projections.nfuncs();
        let mo = self.odd_scatter.len();
        let zero = C64::new(0.0, 0.0);
        let mut sc = GapFlow { uniform: zero, left: vec![zero; modes], right: vec![zero; modes] };
        let mut ra = GapFlow { uniform: zero, left: vec![zero; modes], right: vec![zero; modes] };
        let mut buf: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        let mut p = vec![0.0; nf];
        let dot = |p: &[f64], a: &[C64]| -> C64 { a.iter().zip(p).map(|(x, y)| x * y).sum() };
        for m in 0..modes {
            self.projections.row(m, &mut buf, &mut p);
            let lm = waves::gap_norm(m, l);
            let o = dot(&p[..mo], &self.odd_scatter) / lm;
            let r = dot(&p[..mo], &self.odd_radiation) / lm;
            if m == 0 {
                sc.uniform = o;
                ra.uniform = r;
                continue;
            }
            let ev = dot(&p, &self.even_scatter) / lm;
            let lam = waves::gap_wavenumber(m, l);
            let e = (-2.0 * lam * b).exp();
            let om = -(-2.0 * lam * b).exp_m1();
            // cosh λx/cosh λb and sinh λx/sinh λb in e^{-λ(x+b)}, e^{λ(x-b)}.
            let co = 1.0 / (1.0 + e);
            let si = 1.0 / om;
            sc.left[m] = o * co - ev * si;
            sc.right[m] = o * co + ev * si;
            ra.left[m] = r * co;
            ra.right[m] = r * co;
        }
        (sc, ra)
    }

    fn wanted_modes(&self, inset: f64) -> usize {
        wanted_gap_modes(self.gap_length, inset)
    }

    /// Basis i < M+1: the even function i (antisymmetric flow); i ≥ M+1:
    /// the odd function i - (M+1) (symmetric flow): the same terms as
    /// [`Self::flows`], one function at a time.
    fn basis_flows(&self, modes: usize) -> Option<Vec<GapFlow>> {
        let modes = modes.max(1);
        let (b, l) = (self.half_width, self.gap_length);
        let nf = self.projections.nfuncs();
        let mo = self.odd_scatter.len();
        let zero = C64::new(0.0, 0.0);
        let mut out = vec![GapFlow { uniform: zero, left: vec![zero; modes], right: vec![zero; modes] }; nf + mo];
        let mut buf: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        let mut p = vec![0.0; nf];
        for m in 0..modes {
            self.projections.row(m, &mut buf, &mut p);
            let lm = waves::gap_norm(m, l);
            if m == 0 {
                for i in 0..mo {
                    out[nf + i].uniform = C64::new(p[i] / lm, 0.0);
                }
                continue;
            }
            let lam = waves::gap_wavenumber(m, l);
            let e = (-2.0 * lam * b).exp();
            let om = -(-2.0 * lam * b).exp_m1();
            let co = 1.0 / (1.0 + e);
            let si = 1.0 / om;
            for i in 0..nf {
                let v = p[i] / lm * si;
                out[i].left[m] = C64::new(-v, 0.0);
                out[i].right[m] = C64::new(v, 0.0);
            }
            for i in 0..mo {
                let v = C64::new(p[i] / lm * co, 0.0);
                out[nf + i].left[m] = v;
                out[nf + i].right[m] = v;
            }
        }
        Some(out)
    }

    fn basis_coefficients(&self) -> Option<(Vec<C64>, Vec<C64>)> {
        let nf = self.even_scatter.len();
        let zero = C64::new(0.0, 0.0);
        let sc = self.even_scatter.iter().chain(&self.odd_scatter).copied().collect();
        let ra = std::iter::repeat_n(zero, nf).chain(self.odd_radiation.iter().copied()).collect();
        Some((sc, ra))
    }

    /// Outer amplitudes as exact projections of the solved u (docs/model.md
    /// §10.4): `e_n = -D_n F_n·α^e`, `o_n = -D_n F_n·α^o`,
    /// `o_n^r = -D_n (F_n·α^r + iν W_n)`; `a_n = e_n - o_n`, `c_n = e_n + o_n`,
    /// `a_n^r = -o_n^r`, `c_n^r = o_n^r` (n ≥ 2). One Bessel run per mode.
    fn outer(&self, modes: usize) -> Option<OuterAmplitudes> {
        let (h, l) = (self.depth, self.gap_length);
        let c = self.nu * h;
        let modes = modes.clamp(1, MAX_EXACT_MODES);
        let nf = self.projections.nfuncs();
        let mo = self.odd_scatter.len();
        let zero = C64::new(0.0, 0.0);
        let mut out = OuterAmplitudes {
            wavenumbers: vec![0.0; modes],
            scatter_left: vec![zero; modes],
            scatter_right: vec![zero; modes],
            radiation_left: vec![zero; modes],
            radiation_right: vec![zero; modes],
        };
        let mut eps = vec![0.0; modes - 1];
        waves::evanescent_root_offsets(c, 1, &mut eps);
        let mut buf: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        let mut fin = vec![0.0; nf];
        let dot = |p: &[f64], a: &[C64]| -> C64 { a.iter().zip(p).map(|(x, y)| x * y).sum() };
        let inu = C64::new(0.0, self.nu);
        for (idx, &e) in eps.iter().enumerate() {
            let m = idx + 1;
            let (kk, dn, eh) = outer_mode(h, c, m, m as f64 * PI - e);
            let wn = (eh.im - (kk * l).sin()) / kk;
            self.projections.projector.cos_transforms(kk * l, &mut buf, &mut fin);
            let ev = -dn * l * dot(&fin, &self.even_scatter);
            let od = -dn * l * dot(&fin[..mo], &self.odd_scatter);
            let ra = -dn * (l * dot(&fin[..mo], &self.odd_radiation) + inu * wn);
            out.wavenumbers[m] = kk;
            out.scatter_left[m] = ev - od;
            out.scatter_right[m] = ev + od;
            out.radiation_left[m] = -ra;
            out.radiation_right[m] = ra;
        }
        Some(out)
    }
}

/// Gap modes for a tether at inset ε: ceil(4ℓ/(πε)) in [16, 1200].
pub fn wanted_gap_modes(gap_length: f64, inset: f64) -> usize {
    let n = if inset > 0.0 && inset.is_finite() { (4.0 * gap_length / (PI * inset)).ceil() } else { GAP_MODES_RANGE.1 as f64 };
    (n as usize).clamp(GAP_MODES_RANGE.0, GAP_MODES_RANGE.1)
}

/// Solves one period with M = `basis` functions per half problem, building
/// the period-independent [`GalerkinProblem`] for this call alone (≈ 1 ms):
/// a pure function. Curves go through [`crate::sweep::Solver`], which keeps
/// the problem per geometry, or build a [`GalerkinProblem`] and call
/// [`GalerkinProblem::solve`] per period.
pub fn solve(geometry: &Geometry, basis: usize, period: f64) -> FluidSolution {
    GalerkinProblem::new(geometry, basis).solve(period)
}
