//! Galerkin matching, part 1: the basis and its closed-form projections.
//!
//! The interface-velocity basis (Gegenbauer families with the corner
//! singularity built in), its cosine/cosh transforms, and the gap-mode
//! projections P_m with the gap-Bessel table. Uses nothing else of the
//! Galerkin module but its constants (conventions: the `galerkin` header).

use super::*;
use crate::bessel;
use crate::waves;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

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

    pub(super) fn index(self) -> usize {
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
        libm::pow(one_minus, self.nu - 0.5) * gegenbauer(2 * self.degree, self.nu, t)
    }

    /// `∫_0^1 w(t) cos κt dt = a (2κ)^{-ν} J_μ(κ)` given J_μ(κ).
    pub(super) fn cos_transform_with(&self, kappa: f64, j_mu: f64) -> f64 {
        if kappa == 0.0 {
            return self.cos_transform_at_zero();
        }
        self.scale * libm::pow(2.0 * kappa, -self.nu) * j_mu
    }

    /// κ = 0 limit: δ_{j0} a 2^{-2ν}/Γ(ν+1) (= ∫_0^1 w dt).
    pub(super) fn cos_transform_at_zero(&self) -> f64 {
        if self.degree == 0 {
            self.scale * libm::pow(2.0, -2.0 * self.nu) / bessel::gamma(self.nu + 1.0)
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
        sign * self.scale * libm::pow(2.0 * y, -self.nu) * bessel::bessel_i_scaled(self.order, y)
    }

    /// Hankel coefficients β_k = e^{-i(μπ/2+π/4)} i^k a_k(μ) of
    /// `J_μ(x) = √(2/(πx)) Re[e^{ix} Σ β_k x^{-k}]`.
    pub(super) fn hankel_betas(&self) -> [C64; HANKEL_TERMS] {
        let base = waves::polar(1.0, -(0.5 * self.order + 0.25) * PI);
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
pub(super) struct Projector {
    pub(super) funcs: Vec<BasisFunction>,
    /// Orders needed per family (0: family unused).
    pub(super) orders: [usize; 3],
    /// The J runs of the families' base orders.
    pub(super) bessel: [bessel::BesselJOrders; 3],
}

impl Projector {
    pub(super) fn new(funcs: &[BasisFunction]) -> Self {
        let mut orders = [0usize; 3];
        for f in funcs {
            let i = f.family.index();
            orders[i] = orders[i].max(2 * f.degree + 1);
        }
        let bessel = [Family::A, Family::B, Family::C].map(|f| bessel::BesselJOrders::new(f.nu()));
        Projector { funcs: funcs.to_vec(), orders, bessel }
    }

    pub(super) fn max_order(&self) -> f64 {
        self.funcs.iter().map(|f| f.order).fold(0.0, f64::max)
    }

    /// out[i] = ∫_0^1 w_i cos κt dt; `buf` is scratch.
    pub(super) fn cos_transforms(&self, kappa: f64, buf: &mut [Vec<f64>; 3], out: &mut [f64]) {
        if kappa == 0.0 {
            for (o, f) in out.iter_mut().zip(&self.funcs) {
                *o = f.cos_transform_at_zero();
            }
            return;
        }
        let nus = [Family::A.nu(), Family::B.nu(), Family::C.nu()];
        let sc = libm::sincos(kappa);
        let ln2k = libm::log(2.0 * kappa);
        let mut pow = [0.0; 3]; // (2κ)^{-ν} per family
        for fam in 0..3 {
            if self.orders[fam] > 0 {
                buf[fam].resize(self.orders[fam], 0.0);
                self.bessel[fam].eval_with(kappa, sc, &mut buf[fam]);
                pow[fam] = libm::exp(-nus[fam] * ln2k);
            }
        }
        for (o, f) in out.iter_mut().zip(&self.funcs) {
            let fam = f.family.index();
            *o = f.scale * pow[fam] * buf[fam][2 * f.degree];
        }
    }

    /// `factor × e^{-y} ∫_0^1 w_i cosh yt dt` for every function, one scaled-I
    /// run per family.
    pub(super) fn cosh_transforms_scaled(&self, y: f64, factor: f64) -> Vec<f64> {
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
                pow[fam] = libm::pow(2.0 * y, -nus[fam]);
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
    pub(super) orders: [usize; 3],
    pub(super) rows: [usize; 3],
    pub(super) values: [Vec<f64>; 3],
}

/// Gap projections `P_{i m} = ℓ ∫_0^1 w_i cos(mπ t) dt` for 0-based gap
/// mode m, rows 0..rows, row-major m * nfuncs + i.
pub(super) fn gap_projection_table(proj: &Projector, gap_length: f64, rows: usize, t: &mut GapBesselTable) -> Vec<f64> {
    let nf = proj.funcs.len();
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
                let x = m as f64 * PI;
                proj.bessel[fam].eval_with(x, libm::sincos(x), &mut buf);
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
pub(super) struct GapProjections {
    pub(super) projector: Projector,
    pub(super) gap_length: f64,
    pub(super) rows: usize,
    pub(super) table: Vec<f64>,
    /// [`gap_mode_ratios`] of the modes m < rows (period independent).
    pub(super) ratios: Vec<[f64; 2]>,
    pub(super) half_width: f64,
}

/// `[1/(1 + e^{-2λb}), 1/(1 - e^{-2λb})]`: cosh λx/cosh λb and sinh λx/sinh λb
/// of a gap mode of wavenumber λ > 0 are these times e^{-λ(b-x)} ± e^{-λ(b+x)}.
pub(super) fn gap_mode_ratios(lam: f64, half_width: f64) -> [f64; 2] {
    let e = libm::exp(-2.0 * lam * half_width);
    let om = -libm::expm1(-2.0 * lam * half_width);
    [1.0 / (1.0 + e), 1.0 / om]
}

impl GapProjections {
    pub(super) fn new(projector: Projector, gap_length: f64, half_width: f64, table: Vec<f64>) -> Self {
        let rows = table.len() / projector.funcs.len();
        let ratios = (0..rows).map(|m| if m == 0 { [1.0, 0.0] } else { gap_mode_ratios(waves::gap_wavenumber(m, gap_length), half_width) }).collect();
        GapProjections { projector, gap_length, rows, table, ratios, half_width }
    }

    /// [`gap_mode_ratios`] of mode m ≥ 1 (0-based).
    pub(super) fn ratios(&self, m: usize) -> [f64; 2] {
        if m < self.rows {
            self.ratios[m]
        } else {
            gap_mode_ratios(waves::gap_wavenumber(m, self.gap_length), self.half_width)
        }
    }

    pub(super) fn nfuncs(&self) -> usize {
        self.projector.funcs.len()
    }

    /// P_{i m} for i < out.len() (m 0-based).
    pub(super) fn row(&self, m: usize, buf: &mut [Vec<f64>; 3], out: &mut [f64]) {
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
