//! Galerkin matching, part 3: the period-independent problem, the solve of
//! one period (rank-one reduced even and odd systems) and its outputs (far
//! field, forces). The solved gap flow is [`super::gap_flow`]. Uses parts 1
//! and 2.

use super::*;
use crate::fluid::{FluidSolution, GapSource};
use crate::params::Geometry;
use crate::waves;
use nalgebra::{DMatrix, SymmetricEigen};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;
use std::sync::Arc;

/// The period-independent part of the Galerkin problem of one geometry and
/// basis size: the gap-region Gram matrices (exact sums plus ζ tail), the
/// gap projections, the truncation parameters, the closed-form tail sums and
/// the Hankel combination coefficients. [`GalerkinProblem::solve`] then costs
/// one outer-mode sum per period.
#[derive(Debug)]
pub struct GalerkinProblem {
    pub(super) geometry: Geometry,
    pub(super) basis: usize,
    /// Even basis (M+1 functions); the odd basis is its first M.
    pub(super) funcs: Vec<BasisFunction>,
    pub(super) projector: Projector,
    /// Outer evanescent modes m = 1..=nsum summed term by term with exact
    /// Bessel values.
    pub(super) nsum: usize,
    /// N2: modes nsum < m ≤ N2 form the asymptotic band (scalar sums), the
    /// closed-form tail starts at N2 + 1. With exact sums nsum = N2.
    pub(super) outer_modes: usize,
    /// Gap modes m = 0..gap_exact-1 summed term by term.
    pub(super) gap_exact: usize,
    /// Σ_m (g_m/L_m) P_im P_jm, odd (g_1 = b, g_m = tanh λb/λ), (M+1)².
    pub(super) gap_gram_odd: DMatrix<f64>,
    /// Σ_{m≥2} (g_m/L_m) P_im P_jm, even (g_m = coth λb/λ), (M+1)².
    pub(super) gap_gram_even: DMatrix<f64>,
    /// Orthonormal null space ((M+1) × M) of the zero-flux constraint of
    /// the even part, m_i = ∫_gap w_i dz.
    pub(super) null_q: DMatrix<f64>,
    pub(super) tail: OuterTail,
    pub(super) pairs: Vec<PairCoef>,
    pub(super) vcoef: Vec<VCoef>,
    pub(super) band: BandData,
    pub(super) projections: Arc<GapProjections>,
}

/// Distance of θ from the nearest multiple of 2π.
pub(super) fn phase_distance(theta: f64) -> f64 {
    let t = theta.rem_euclid(2.0 * PI);
    t.min(2.0 * PI - t)
}

/// The exact part (m < `gap_exact`) of the gap Gram matrices, lower
/// triangle: odd Σ_m (g_m/L_m) P_im P_jm with g_1 = b, g_m = tanh λb/λ
/// (m = 0 included, g_1/L_1 = b/ℓ), even Σ_{m≥1} with g_m = coth λb/λ;
/// `table` holds P_im row by row (nf per mode).
fn gap_gram_sums(table: &[f64], nf: usize, b: f64, l: f64, gap_exact: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut odd = DMatrix::<f64>::zeros(nf, nf);
    let mut even = DMatrix::<f64>::zeros(nf, nf);
    let p0 = &table[0..nf];
    for i in 0..nf {
        for j in 0..nf {
            odd[(i, j)] += b / l * p0[i] * p0[j];
        }
    }
    for m in 1..gap_exact {
        let lam = waves::gap_wavenumber(m, l);
        let e = libm::exp(-2.0 * lam * b);
        let om = -libm::expm1(-2.0 * lam * b);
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
    (odd, even)
}

/// The asymptotic band of outer modes nsum_outer < m ≤ outer_modes: per
/// exponent r/3, how many band modes still matter (`reach`: the largest
/// x = K_m ℓ at which that term is above BAND_TOL), and the mode factors.
fn band_data(reach: &[f64], h: f64, l: f64, nsum_outer: usize, outer_modes: usize) -> BandData {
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
    let t0 = ms.clone().map(|m| libm::pow(m as f64 * PI / h, -1.0 / 3.0)).collect();
    let (zs, zc) = ms.map(|m| libm::sincos(m as f64 * PI * l / h)).unzip();
    BandData { t0, zc, zs, counts }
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
        let gap_exact = (16 * nsum_gap).max((20.0 * l / (PI * b)).ceil() as usize + 1).clamp(TRUNCATED_GAP_MODES + 1, MAX_EXACT_MODES);
        let nf = funcs.len();
        let table = gap_projection_table(&projector, l, gap_exact, bessel_table);
        let (mut odd, mut even) = gap_gram_sums(&table, nf, b, l, gap_exact);
        let p0 = &table[0..nf];
        // ζ tail, tanh = coth = 1: (g/L) P_i P_j = ℓ² a_i a_j 2^{-σ}/π Re Σ_p (CO_p + CS_p) 2 x^{-σ-2-p}, x = mπ.
        let mut pairs = Vec::with_capacity(nf * (nf + 1) / 2);
        // Largest x = Kℓ at which the term of exponent r/3 still matters
        // (relative size BAND_TOL against the leading Hankel term).
        let mut reach = vec![0.0f64; NR];
        // Every exponent is a multiple of 1/3: 2π^{-q} ζ(q, gap_exact) and
        // ℓ^{-q} once per q = r/3, not once per pair.
        let mut zeta_tail = vec![None; NR + 3];
        let mut zeta_of = |r: usize| *zeta_tail[r].get_or_insert_with(|| 2.0 * libm::pow(PI, -(r as f64) / 3.0) * hurwitz_zeta(r as f64 / 3.0, gap_exact as f64));
        let l_pow: Vec<f64> = (0..NR + 3).map(|r| libm::pow(l, -(r as f64) / 3.0)).collect();
        let mut need = |r: usize, p: usize, mag: f64| {
            let x = if p == 0 { f64::INFINITY } else { libm::pow(mag / BAND_TOL, 1.0 / p as f64) };
            reach[r] = reach[r].max(x);
        };
        for j in 0..nf {
            for i in j..nf {
                let (fi, fj) = (&funcs[i], &funcs[j]);
                let sig = fi.nu + fj.nu;
                let (co, cs) = hankel_products(&hankel[i], &hankel[j]);
                // q = σ+1+p is r/3 with r = r0 + 3p.
                let r0 = (3.0 * (sig + 1.0)).round() as usize;
                let mut s = 0.0;
                for p in 0..NP {
                    s += (co[p] + cs[p]).re * zeta_of(r0 + 3 + 3 * p);
                }
                let pre = l * l * fi.scale * fj.scale * libm::pow(2.0, -sig) / PI;
                let tail = pre * s;
                odd[(i, j)] += tail;
                even[(i, j)] += tail;
                // Outer asymptotic kernel coefficients.
                let mut pc = PairCoef { i, j, r0, co: [C64::new(0.0, 0.0); NP], cs: [C64::new(0.0, 0.0); NP] };
                for p in 0..NP {
                    need(r0 + 3 * p, p, waves::modulus(co[p]).max(waves::modulus(cs[p])));
                    let lq = l_pow[r0 + 3 * p];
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
                let pre = l * f.scale * libm::pow(2.0, -f.nu) * (2.0 / PI).sqrt() * 0.5;
                for (k, bk) in beta.iter().enumerate() {
                    need((3.0 * (f.nu + 1.5)).round() as usize + 3 * k, k, waves::modulus(*bk));
                }
                let mut vc = VCoef { r0: (3.0 * (f.nu + 1.5)).round() as usize, b1: [C64::new(0.0, 0.0); HANKEL_TERMS], b2: [C64::new(0.0, 0.0); HANKEL_TERMS] };
                for k in 0..HANKEL_TERMS {
                    let lq = libm::pow(l, -(f.nu + 0.5 + k as f64));
                    vc.b1[k] = beta[k] * (pre * lq);
                    vc.b2[k] = beta[k].conj() * (pre * lq);
                }
                vc
            })
            .collect();
        let null_q = null_space(p0);
        let band = if exact { BandData::default() } else { band_data(&reach, h, l, nsum_outer, outer_modes) };
        let tail = OuterTail::new(h, [0.0, 2.0 * l, h + l, d, 2.0 * h], outer_modes + 1);
        let projections = Arc::new(GapProjections::new(projector.clone(), l, b, table));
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
            let wn = (eh.im - libm::sin(kk * l)) / kk;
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

    /// Solves the fluid problem at `period` (s); the gap flow is held with
    /// the modes a tether at 0.1 m inset needs ([`wanted_gap_modes`]).
    pub fn solve(&self, period: f64) -> FluidSolution {
        self.solve_with_gap_modes(period, None)
    }

    /// [`GalerkinProblem::solve`] holding `modes` gap modes (None: as
    /// `solve`). Every mode is a projection of the same interface
    /// coefficients, so fewer modes change nothing else; a lean solution
    /// ([`crate::fluid::LEAN_GAP_MODES`]) saves the projections (≈ 0.15 ms
    /// per period at 1000 modes) where tether tables come from the basis.
    pub fn solve_with_gap_modes(&self, period: f64, modes: Option<usize>) -> FluidSolution {
        let geo = &self.geometry;
        let (h, d, b, l, g) = (geo.depth, geo.draft, geo.half_width, geo.gap(), geo.gravity);
        let nf = self.funcs.len();
        let m_odd = self.basis;
        let omega = 2.0 * PI / period;
        let nu = omega * omega / g;
        let k = waves::propagating_wavenumber(omega, h, g);
        // Propagating mode: N_1, W_1, F_i1 (scaled I: no overflow).
        let e2 = libm::exp(-2.0 * k * h);
        let sech2 = 4.0 * e2 / ((1.0 + e2) * (1.0 + e2));
        let tanh = (-libm::expm1(-2.0 * k * h)) / (1.0 + e2);
        let norm1 = 0.5 * h * sech2 + tanh / (2.0 * k);
        let wall1 = (tanh - waves::sinh_over_cosh(k, l, h)) / k;
        let c1 = 1.0 / (k * norm1);
        let shift = 2.0 * libm::exp(-k * d) / (1.0 + e2);
        let f1 = self.projector.cosh_transforms_scaled(k * l, l * shift);
        let (outer, vsum, wself) = self.outer_sums(nu);
        let i1 = C64::new(0.0, 1.0);
        let v: Vec<C64> = (0..nf).map(|i| C64::new(vsum[i], 0.0) + i1 * c1 * f1[i] * wall1).collect();
        let w_self = C64::new(wself, 0.0) + i1 * c1 * wall1 * wall1;
        let phase = waves::polar(1.0, -k * b); // e^{-ikb}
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
        let kr_e = congruence(q, &kr_even);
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
        let source = GalerkinGapFlow { projections: self.projections.clone(), gap_length: l, depth: h, nu, even_scatter: alpha_e, odd_scatter: alpha_o, odd_radiation: alpha_r };
        let count = modes.unwrap_or_else(|| source.wanted_modes(0.1)).max(1);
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
            outer: crate::fluid::propagating_outer(k, e1 - o1, e1 + o1, -o1r, o1r),
            geometry: *geo,
            gap_source: Some(Arc::new(source)),
        }
    }
}


/// Orthonormal basis (n × (n-1)) of the null space of cᵀ, from the
/// Householder reflection that maps c to a multiple of e_0.
pub(super) fn null_space(c: &[f64]) -> DMatrix<f64> {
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

/// `Qᵀ K Q` by plain loops in a fixed order: nalgebra's `*` for dynamic
/// f64 matrices calls matrixmultiply, whose native kernels fuse
/// multiply-adds (FMA) where the wasm build does not, and the even solve
/// amplifies that last-bit difference to ~1e-9 (cond(K^R) ~ 1e15).
pub(super) fn congruence(q: &DMatrix<f64>, k: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, m) = q.shape();
    let mut kq = DMatrix::<f64>::zeros(n, m);
    for c in 0..m {
        for i in 0..n {
            let mut s = 0.0;
            for j in 0..n {
                s += k[(i, j)] * q[(j, c)];
            }
            kq[(i, c)] = s;
        }
    }
    DMatrix::from_fn(m, m, |a, c| {
        let mut s = 0.0;
        for i in 0..n {
            s += q[(i, a)] * kq[(i, c)];
        }
        s
    })
}

/// Solution of `(K^R + i c_1 f fᵀ) α = r` for r = f and for extra
/// right-hand sides (see [`solve_rank_one`]).
pub(super) struct RankOneSolution {
    /// g = fᵀ K⁺ f (real, ≥ 0).
    pub(super) g: f64,
    /// α for r = f: K⁺f / (1 + i c_1 g); then fᵀα = g / (1 + i c_1 g).
    pub(super) unit: Vec<C64>,
    /// (α, fᵀα) for each extra right-hand side.
    pub(super) extras: Vec<(Vec<C64>, C64)>,
}

/// Solves `(K^R + i c_1 f fᵀ) α = r`: Jacobi scaling, truncated eigen-
/// decomposition of K^R (eigenvalues below 1e-15 λ_max dropped),
/// Sherman–Morrison for the rank-one term. The scalars fᵀK⁺f and fᵀK⁺r are
/// formed in eigen-coordinates (g as a sum of positive terms), and r = f is
/// solved as such, so that for scattering |e_1| = |o_1| = 1/2 — i.e.
/// R² + T² = 1 — holds to round-off however ill-conditioned K^R is.
pub(super) fn solve_rank_one(kr: &DMatrix<f64>, f: &[f64], c1: f64, extra: &[Vec<C64>]) -> RankOneSolution {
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

/// Solves one period with M = `basis` functions per half problem, building
/// the period-independent [`GalerkinProblem`] for this call alone (≈ 1 ms):
/// a pure function. Curves go through [`crate::sweep::Solver`], which keeps
/// the problem per geometry, or build a [`GalerkinProblem`] and call
/// [`GalerkinProblem::solve`] per period.
pub fn solve(geometry: &Geometry, basis: usize, period: f64) -> FluidSolution {
    GalerkinProblem::new(geometry, basis).solve(period)
}
