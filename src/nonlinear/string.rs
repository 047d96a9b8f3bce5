//! One harmonic's linear problem: the tethers and the platform at ω_n = nσ
//! under a given extra distributed load P_n(s) on each tether (N/m), the
//! drag beyond the reference drag b_j V that the linear operator holds.
//!
//! Conventions as in [`crate::tether`]: e^{-iω_n t}, s = z + h ∈ [0, ℓ].
//! Each tether's string carries the Morison inertia, the structural damping
//! and the reference drag b_j = ρw D σ Rd_j (the Lorentz coefficient of the
//! fundamental, N s/m² per m/s) at every harmonic, i.e. a
//! [`StringResponse`] at rd = Rd_j σ/ω_n. P_n enters through the Dirichlet
//! Green's function of `T* Z'' + (ω² m_e + iω c) Z = −P`,
//! `K(s, s') = sinh(a s_<) sinh(a(ℓ − s_>)) / (a T* sinh aℓ)`
//! (as exponentials with Re a ≥ 0 when Re(a)ℓ > 30), by product integration
//! on the tether grid: on the panel holding the target the integral is
//! split at the target and P taken from the panel's Lagrange interpolant
//! (12-point Gauss on each side), elsewhere the panel's Gauss weights.
//! The platform at ω_n: `(K* − ω²M − ρw F_rad) S_n = (ρw F_exc A + F^sc) δ_n1
//! + Σ_j F_j`, `F_j = ∫ [f U + ρw D ω² ((π/4) D (Cm−1) + i rd) Z + P] ds`
//! (the paper's coupling, docs/model.md §16). Everything is affine in P:
//! `V_n = v_free + T_n P_n` at the nodes of both tethers ([`HarmonicOperator`]).
//!
//! Failure modes: an undamped string resonance at ω_n
//! ([`TetherError::StringResonance`]).

use super::harmonics::cdot;
use crate::fluid::{FluidSolution, GapDecay};
use crate::platform::{DynamicSetup, TetherFlow};
use crate::tether::{gauss_legendre, Deflection, StringResponse, TetherError, TetherGrid, GAUSS_ORDER};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// The string Green's function of one tether at one frequency (m per N/m per m).
#[derive(Clone, Copy, Debug)]
pub struct GreenKernel {
    a: C64,
    length: f64,
    /// 1/(a T* sinh aℓ) (sinh form) or 1/(2 a T* (1 − e^{-2aℓ})) (exponential form).
    scale: C64,
    sinh_form: bool,
}

impl GreenKernel {
    /// The kernel of a string with wavenumber `a` (Re a ≥ 0), tension `pretension` (N), length ℓ (m).
    pub fn new(a: C64, pretension: f64, length: f64) -> Self {
        let sinh_form = a.re * length <= 30.0;
        let scale = if sinh_form { 1.0 / (a * pretension * (a * length).sinh()) } else { 1.0 / (a * (2.0 * pretension) * (1.0 - (-2.0 * a * length).exp())) };
        GreenKernel { a, length, scale, sinh_form }
    }

    /// K(s, s') (m per N/m, per m of load length).
    #[inline]
    pub fn at(&self, s: f64, sp: f64) -> C64 {
        let (lo, hi) = if s < sp { (s, sp) } else { (sp, s) };
        let (a, l) = (self.a, self.length);
        if self.sinh_form {
            (a * lo).sinh() * (a * (l - hi)).sinh() * self.scale
        } else {
            ((-a * (hi - lo)).exp() - (-a * (2.0 * l - hi - lo)).exp() - (-a * (lo + hi)).exp() + (-a * (2.0 * l - hi + lo)).exp()) * self.scale
        }
    }
}

/// The split-panel rule: Gauss nodes on [0, 1] and their weights.
fn split_rule() -> &'static (Vec<f64>, Vec<f64>) {
    static RULE: std::sync::OnceLock<(Vec<f64>, Vec<f64>)> = std::sync::OnceLock::new();
    RULE.get_or_init(|| {
        let (x, w) = gauss_legendre(12);
        (x.iter().map(|v| 0.5 * (v + 1.0)).collect(), w.iter().map(|v| 0.5 * v).collect())
    })
}

/// Lagrange basis of the panel's Gauss fractions at fraction `t`.
fn lagrange(fractions: &[f64], t: f64) -> [f64; GAUSS_ORDER] {
    let mut out = [1.0; GAUSS_ORDER];
    for (r, o) in out.iter_mut().enumerate() {
        for (k, &xk) in fractions.iter().enumerate() {
            if k != r {
                *o *= (t - xk) / (fractions[r] - xk);
            }
        }
    }
    out
}

/// The split-panel rule's Lagrange bases for a target at a panel's own
/// node r: [r][side * 12 + g] for the points t = x_g f_r (side 0) and
/// f_r + x_g (1 − f_r) (side 1), as fractions of the panel.
fn node_split_bases(fractions: &[f64]) -> std::sync::Arc<Vec<Vec<[f64; GAUSS_ORDER]>>> {
    type Bases = std::sync::Arc<Vec<Vec<[f64; GAUSS_ORDER]>>>;
    // Every grid has the same Gauss fractions: the bases of the first are kept.
    static KEPT: std::sync::OnceLock<(Vec<f64>, Bases)> = std::sync::OnceLock::new();
    let build = || -> Bases {
        let (x, _) = split_rule();
        std::sync::Arc::new(fractions.iter().map(|&f| [(0.0, f), (f, 1.0)].iter().flat_map(|&(lo, hi)| x.iter().map(move |xg| lagrange(fractions, lo + (hi - lo) * xg))).collect()).collect())
    };
    let (kept_fractions, kept) = KEPT.get_or_init(|| (fractions.to_vec(), build()));
    if kept_fractions == fractions {
        kept.clone()
    } else {
        build()
    }
}

/// Weights g_q with Z_P(s) = Σ_q g_q P_q on `grid` (module header).
pub fn green_row(grid: &TetherGrid, kernel: &GreenKernel, s: f64, out: &mut [C64]) {
    green_row_with(grid, kernel, s, out, |q| kernel.at(s, grid.s[q]));
}

/// [`green_row`] with the kernel K(s, s_q) off the target's panel from `off`.
fn green_row_with(grid: &TetherGrid, kernel: &GreenKernel, s: f64, out: &mut [C64], off: impl Fn(usize) -> C64) {
    let (x, w) = split_rule();
    for (p, &(start, level)) in grid.panels.iter().enumerate() {
        let len = grid.level_length[level];
        let q0 = p * GAUSS_ORDER;
        if s <= start || s >= start + len {
            for (q, o) in out[q0..q0 + GAUSS_ORDER].iter_mut().enumerate() {
                *o = off(q0 + q) * grid.weights[q0 + q];
            }
            continue;
        }
        out[q0..q0 + GAUSS_ORDER].iter_mut().for_each(|o| *o = C64::new(0.0, 0.0));
        for (lo, hi) in [(start, s), (s, start + len)] {
            for (xg, wg) in x.iter().zip(w) {
                let t = lo + (hi - lo) * xg;
                let k = kernel.at(s, t) * (wg * (hi - lo));
                let basis = lagrange(&grid.fractions, (t - start) / len);
                for (o, b) in out[q0..q0 + GAUSS_ORDER].iter_mut().zip(basis) {
                    *o += k * b;
                }
            }
        }
    }
}

/// The matrix G with Z_P(s_p) = Σ_q G_pq P_q at the nodes of `grid`: the
/// rows of [`green_row`], with the kernel's factors sinh(a s_q) and
/// sinh(a(ℓ − s_q)) tabulated once per node in the sinh form (the same
/// floating-point products as [`GreenKernel::at`]).
pub fn green_matrix(grid: &TetherGrid, kernel: &GreenKernel) -> DMatrix<C64> {
    let nodes = grid.len();
    let mut g = DMatrix::from_element(nodes, nodes, C64::new(0.0, 0.0));
    let mut row = vec![C64::new(0.0, 0.0); nodes];
    if !kernel.sinh_form {
        for p in 0..nodes {
            green_row(grid, kernel, grid.s[p], &mut row);
            g.row_mut(p).iter_mut().zip(&row).for_each(|(o, r)| *o = *r);
        }
        return g;
    }
    let (a, l) = (kernel.a, kernel.length);
    let lower: Vec<C64> = grid.s.iter().map(|&s| (a * s).sinh()).collect();
    let upper: Vec<C64> = grid.s.iter().map(|&s| (a * (l - s)).sinh()).collect();
    let (x, w) = split_rule();
    let bases = node_split_bases(&grid.fractions);
    for p in 0..nodes {
        let own = p / GAUSS_ORDER;
        let s = grid.s[p];
        for q in 0..nodes {
            if q / GAUSS_ORDER == own {
                continue;
            }
            let (lo, hi) = if s < grid.s[q] { (p, q) } else { (q, p) };
            g[(p, q)] = lower[lo] * upper[hi] * kernel.scale * grid.weights[q];
        }
        let (start, level) = grid.panels[own];
        let len = grid.level_length[level];
        let q0 = own * GAUSS_ORDER;
        for (side, (lo, hi)) in [(start, s), (s, start + len)].into_iter().enumerate() {
            for (gi, (xg, wg)) in x.iter().zip(w).enumerate() {
                let t = lo + (hi - lo) * xg;
                let k = kernel.at(s, t) * (wg * (hi - lo));
                let basis = &bases[p % GAUSS_ORDER][side * x.len() + gi];
                for (r, b) in basis.iter().enumerate() {
                    g[(p, q0 + r)] += k * b;
                }
            }
        }
    }
    g
}

/// The own-panel rule of one panel level in the sinh form, by the addition
/// theorem: on a panel [s_0, s_0 + h] the split-panel points t = s_0 + hφ
/// below a target node r (side 0) need sinh(a t) = sinh(a s_0) cosh(a hφ) +
/// cosh(a s_0) sinh(a hφ), those above it (side 1) sinh(a(ℓ − t)) with
/// ℓ − t = e + h(1 − φ), e = ℓ − s_0 − h; so the panel's 8 × 8 block is
/// `upper_r (sinh(a s_0) C0 + cosh(a s_0) S0) + lower_r (sinh(a e) C1 +
/// cosh(a e) S1)` with the level's C, S (the rule's weights times the
/// Lagrange bases times cosh and sinh of a hφ or a h(1 − φ)).
struct LevelRule {
    /// [side][r * GAUSS_ORDER + r'] (cosh part, sinh part).
    rule: [Vec<(C64, C64)>; 2],
    /// (cosh, sinh) of a h f_r and of a h (1 − f_r) at the panel's nodes.
    nodes: [Vec<(C64, C64)>; 2],
}

impl LevelRule {
    fn new(a: C64, len: f64, fractions: &[f64], bases: &[Vec<[f64; GAUSS_ORDER]>]) -> Self {
        let (x, w) = split_rule();
        let ch_sh = |v: f64| cosh_sinh(a * v);
        let zero = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        let mut rule = [vec![zero; GAUSS_ORDER * GAUSS_ORDER], vec![zero; GAUSS_ORDER * GAUSS_ORDER]];
        for (r, &f) in fractions.iter().enumerate() {
            for (side, (width, rule_side)) in [f, 1.0 - f].into_iter().zip(rule.iter_mut()).enumerate() {
                for (g, (xg, wg)) in x.iter().zip(w).enumerate() {
                    // Side 0: hφ = h f x_g; side 1: h(1 − φ) = h(1 − f)(1 − x_g).
                    let (c, s) = ch_sh(len * width * if side == 0 { *xg } else { 1.0 - xg });
                    let weight = wg * len * width;
                    for (o, b) in rule_side[r * GAUSS_ORDER..(r + 1) * GAUSS_ORDER].iter_mut().zip(&bases[r][side * x.len() + g]) {
                        o.0 += c * (weight * b);
                        o.1 += s * (weight * b);
                    }
                }
            }
        }
        let nodes = [fractions.iter().map(|&f| ch_sh(len * f)).collect(), fractions.iter().map(|&f| ch_sh(len * (1.0 - f))).collect()];
        LevelRule { rule, nodes }
    }
}

/// (cosh z, sinh z) from sinh x, one sincos of y and cosh x = √(1 + sinh² x)
/// (three elementary functions instead of four; √ is correctly rounded,
/// so cosh x is within an ulp or two).
#[inline]
fn cosh_sinh(z: C64) -> (C64, C64) {
    let (sy, cy) = libm::sincos(z.im);
    let shx = libm::sinh(z.re);
    let chx = (1.0 + shx * shx).sqrt();
    (C64::new(chx * cy, shx * sy), C64::new(shx * cy, chx * sy))
}

/// iω_n G of one tether in the sinh form as a semiseparable operator:
/// off the target's own panel G_pq = sinh(a s_<) sinh(a(ℓ − s_>)) c w_q
/// (c the kernel's scale), so `G P` costs O(N) by running sums over the
/// panels below and above the target; the own panel's 8 × 8 block is kept
/// (built by [`LevelRule`], without the dense matrix).
#[derive(Clone, Debug)]
pub struct SemiSeparableGreen {
    /// sinh(a s_p) (at the target).
    lower: Vec<C64>,
    /// sinh(a(ℓ − s_p)) (at the target).
    upper: Vec<C64>,
    /// iω c w_q sinh(a s_q) (at the source).
    lower_source: Vec<C64>,
    /// iω c w_q sinh(a(ℓ − s_q)) (at the source).
    upper_source: Vec<C64>,
    /// iω G on the own panel, row-major per node ([p * GAUSS_ORDER + r]).
    block: Vec<C64>,
}

impl SemiSeparableGreen {
    /// From the kernel (sinh form only) and iω.
    fn new(grid: &TetherGrid, kernel: &GreenKernel, iw: C64) -> Option<Self> {
        if !kernel.sinh_form {
            return None;
        }
        let (a, l) = (kernel.a, kernel.length);
        let bases = node_split_bases(&grid.fractions);
        let mut levels: Vec<Option<LevelRule>> = grid.level_length.iter().map(|_| None).collect();
        for &(_, level) in &grid.panels {
            if levels[level].is_none() {
                levels[level] = Some(LevelRule::new(a, grid.level_length[level], &grid.fractions, &bases));
            }
        }
        let nodes = grid.len();
        let zero = C64::new(0.0, 0.0);
        let (mut lower, mut upper) = (vec![zero; nodes], vec![zero; nodes]);
        let mut block = vec![zero; nodes * GAUSS_ORDER];
        let c = iw * kernel.scale;
        for (panel, &(start, level)) in grid.panels.iter().enumerate() {
            let Some(rule) = &levels[level] else { continue };
            let len = grid.level_length[level];
            let ((c0, s0), (c1, s1)) = (cosh_sinh(a * start), cosh_sinh(a * (l - start - len)));
            let q0 = panel * GAUSS_ORDER;
            for r in 0..GAUSS_ORDER {
                let i = q0 + r;
                let ((ch, sh), (chc, shc)) = (rule.nodes[0][r], rule.nodes[1][r]);
                lower[i] = s0 * ch + c0 * sh;
                upper[i] = s1 * chc + c1 * shc;
                let (below, above) = (upper[i] * c, lower[i] * c);
                let row = r * GAUSS_ORDER..(r + 1) * GAUSS_ORDER;
                for ((o, r0), r1) in block[i * GAUSS_ORDER..(i + 1) * GAUSS_ORDER].iter_mut().zip(&rule.rule[0][row.clone()]).zip(&rule.rule[1][row]) {
                    *o = below * (s0 * r0.0 + c0 * r0.1) + above * (s1 * r1.0 + c1 * r1.1);
                }
            }
        }
        let lower_source = lower.iter().zip(&grid.weights).map(|(v, w)| v * c * w).collect();
        let upper_source = upper.iter().zip(&grid.weights).map(|(v, w)| v * c * w).collect();
        Some(SemiSeparableGreen { lower, upper, lower_source, upper_source, block })
    }

    /// out += iω G p. Both running sums are accumulated from the target's
    /// side outwards (no total minus a prefix: their terms grow like e^{Re a ℓ}
    /// away from the target and would cancel).
    fn apply(&self, p: &[C64], out: &mut [C64]) {
        let zero = C64::new(0.0, 0.0);
        let panels = p.len() / GAUSS_ORDER;
        let panel_sum = |src: &[C64], k: usize| -> C64 { cdot(&src[k * GAUSS_ORDER..(k + 1) * GAUSS_ORDER], &p[k * GAUSS_ORDER..(k + 1) * GAUSS_ORDER]) };
        // above[k]: the panels above panel k.
        let mut above = vec![zero; panels];
        for k in (0..panels.saturating_sub(1)).rev() {
            above[k] = above[k + 1] + panel_sum(&self.upper_source, k + 1);
        }
        let mut below = zero;
        for (panel, (panel_p, panel_out)) in p.chunks(GAUSS_ORDER).zip(out.chunks_mut(GAUSS_ORDER)).enumerate() {
            let q0 = panel * GAUSS_ORDER;
            for (r, o) in panel_out.iter_mut().enumerate() {
                let i = q0 + r;
                let own = cdot(&self.block[i * GAUSS_ORDER..(i + 1) * GAUSS_ORDER], panel_p);
                *o += self.upper[i] * below + self.lower[i] * above[panel] + own;
            }
            below += panel_sum(&self.lower_source, panel);
        }
    }

    /// Σ_p w_p (iω G)_pq for every source q (the transposed running sums).
    fn weighted_columns(&self, w: &[f64]) -> Vec<C64> {
        let zero = C64::new(0.0, 0.0);
        let nodes = w.len();
        let panels = nodes / GAUSS_ORDER;
        let panel_sum = |v: &[C64], k: usize| -> C64 { v[k * GAUSS_ORDER..(k + 1) * GAUSS_ORDER].iter().zip(&w[k * GAUSS_ORDER..]).map(|(u, x)| u * x).sum() };
        let mut above = vec![zero; panels];
        for k in (0..panels.saturating_sub(1)).rev() {
            above[k] = above[k + 1] + panel_sum(&self.upper, k + 1);
        }
        let mut out = vec![zero; nodes];
        let mut below = zero;
        for (panel, above_panel) in above.iter().enumerate() {
            let q0 = panel * GAUSS_ORDER;
            for r in 0..GAUSS_ORDER {
                let q = q0 + r;
                let own: C64 = (0..GAUSS_ORDER).map(|k| self.block[(q0 + k) * GAUSS_ORDER + r] * w[q0 + k]).sum();
                out[q] = self.upper_source[q] * below + self.lower_source[q] * above_panel + own;
            }
            below += panel_sum(&self.lower, panel);
        }
        out
    }
}

/// iω_n G of one tether: semiseparable in the sinh form, dense (from
/// [`green_matrix`]) in the exponential form.
#[derive(Clone, Debug)]
pub enum TetherGreen {
    /// The O(N) running sums.
    SemiSeparable(SemiSeparableGreen),
    /// The N × N matrix.
    Dense(DMatrix<C64>),
}

impl TetherGreen {
    fn new(grid: &TetherGrid, kernel: &GreenKernel, iw: C64) -> Self {
        match SemiSeparableGreen::new(grid, kernel, iw) {
            Some(s) => TetherGreen::SemiSeparable(s),
            None => TetherGreen::Dense(green_matrix(grid, kernel) * iw),
        }
    }

    /// out += iω G p.
    pub fn apply(&self, p: &[C64], out: &mut [C64]) {
        match self {
            TetherGreen::SemiSeparable(s) => s.apply(p, out),
            TetherGreen::Dense(g) => {
                for (q, pq) in p.iter().enumerate() {
                    for (oi, gi) in out.iter_mut().zip(g.column(q).iter()) {
                        *oi += gi * pq;
                    }
                }
            }
        }
    }

    /// Σ_p w_p (iω G)_pq for every q.
    fn weighted_columns(&self, w: &[f64]) -> Vec<C64> {
        match self {
            TetherGreen::SemiSeparable(s) => s.weighted_columns(w),
            TetherGreen::Dense(g) => (0..w.len()).map(|q| g.column(q).iter().zip(w).map(|(x, wp)| x * wp).sum()).collect(),
        }
    }
}

/// V = U + iω Z at the nodes for the flow `u_nodes` (U at the nodes) and
/// the top motion `top` (m): Z = G[f U] + top sinh(a s)/sinh(aℓ), the
/// string's particular solution by the Green's product on the grid (f the
/// string's flow forcing, [`StringResponse::forcing`]) instead of the modal
/// sum of its deflection (the same to 3.9e-12 relative, tests/nonlinear.rs:
/// the flow is resolved on the drag grid as the drag loads are).
fn relative_velocity_nodes(string: &StringResponse, grid: &TetherGrid, green: &TetherGreen, u_nodes: Vec<C64>, top: C64) -> Vec<C64> {
    let load: Vec<C64> = u_nodes.iter().map(|u| u * string.forcing).collect();
    let mut v = u_nodes;
    green.apply(&load, &mut v);
    if top != C64::new(0.0, 0.0) {
        // sinh(a s)/sinh(aℓ) = (e^{-a(ℓ-s)} − e^{-as} e^{-aℓ})/(1 − e^{-2aℓ}).
        let c = C64::new(0.0, string.omega) * top / string.denom;
        let e_l = (-string.a * grid.length).exp();
        grid.for_each_node(string.a, |q, xq, yq| v[q] += c * (yq - xq * e_l));
    }
    v
}

/// One tether's part of a harmonic (module header).
#[derive(Clone, Debug)]
pub struct TetherPart {
    /// The string at ω_n with the reference drag.
    pub string: StringResponse,
    /// Its Green's function.
    pub kernel: GreenKernel,
    /// Flow modes per unit A (zero above n = 1) and per unit S_n (m/s).
    pub flow: [Vec<C64>; 2],
    /// Deflections of those flows (top 0 and top 1).
    pub deflections: [Deflection; 2],
    /// V at the nodes of each flow (m/s per unit A, per unit S_n).
    pub velocity: [Vec<C64>; 2],
    /// Reference drag b_j (N s/m² per m/s).
    pub reference_drag: f64,
}

/// The affine map P_n → V_n, S_n of one harmonic at the nodes of both tethers.
#[derive(Clone, Debug)]
pub struct HarmonicOperator {
    /// Harmonic number n (odd).
    pub n: usize,
    /// ω_n (rad/s).
    pub omega: f64,
    /// Both tethers.
    pub tethers: [TetherPart; 2],
    /// S_n at P = 0 (m).
    pub surge_free: C64,
    /// ∂S_n/∂P at the nodes of tether 1 then 2 (m per N/m).
    pub surge_row: Vec<C64>,
    /// V_n at P = 0, tether 1 then 2 (m/s).
    pub velocity_free: Vec<C64>,
    /// Per tether, iω_n G: the string's own part of ∂V_n/∂P.
    pub green: [TetherGreen; 2],
    /// V per unit S_n at the nodes, tether 1 then 2: with `surge_row` the
    /// platform's rank-one part of ∂V_n/∂P.
    pub radiation_velocity: Vec<C64>,
}

impl HarmonicOperator {
    /// Builds harmonic `n` from its fluid solution (all the gap modes the
    /// grid holds), the Lorentz Rd of the fundamental and the grid;
    /// `decay`: the gap modes' factors at the two tethers
    /// ([`DynamicSetup::tether_positions`]), shared by the harmonics.
    /// `radiation_nodes`: this harmonic's radiation flow U at the nodes of
    /// each tether (from the Galerkin basis tables,
    /// [`crate::tether::tables::RadiationNodeTables`]), else
    /// summed over the gap modes here, as the scattering flow always is.
    pub fn new(n: usize, fluid: &FluidSolution, setup: &DynamicSetup, rd: [f64; 2], grid: &TetherGrid, decay: &[GapDecay; 2], radiation_nodes: Option<[Vec<C64>; 2]>) -> Result<Self, TetherError> {
        let omega = fluid.omega;
        let amp = setup.dynamics.amplitude;
        // The scattered flow only at n = 1 (no incident wave above).
        let flow = if n == 1 { TetherFlow::new(fluid, setup) } else { TetherFlow { scatter: [vec![], vec![]], radiation: decay.each_ref().map(|d| fluid.gap_radiation_velocity(d)) } };
        let nodes = grid.len();
        let zero = C64::new(0.0, 0.0);
        let one = C64::new(1.0, 0.0);
        let iw = C64::new(0.0, omega);
        let mut parts = Vec::with_capacity(2);
        let mut greens = Vec::with_capacity(2);
        let (mut load_sc, mut load_rad) = (zero, zero);
        let mut coupling = vec![zero; 2 * nodes];
        // The flows at the nodes: the radiation flow once when it is the
        // same at both tethers (surge radiation is odd in x, so ∂ψ/∂x is even).
        let mut rad_nodes = match radiation_nodes {
            Some(t) => t,
            None => {
                let first = grid.mode_sum_at_nodes(&flow.radiation[0]);
                let second = if flow.radiation[1] == flow.radiation[0] { first.clone() } else { grid.mode_sum_at_nodes(&flow.radiation[1]) };
                [first, second]
            }
        };
        for j in 0..2 {
            // No incident wave above n = 1: the scattered flow, its
            // deflection and its velocity are zero there.
            let rad = flow.radiation[j].clone();
            let sc: Vec<C64> = if n == 1 { flow.scatter[j].clone() } else { vec![zero; rad.len()] };
            let string = StringResponse::new(&setup.tether, omega, rd[j] / n as f64, rad.len())?;
            // (Above n = 1 the zero flow's deflection is zero: no solve.)
            let d_sc = if n == 1 { string.solve(&sc, zero) } else { Deflection { alpha: vec![zero; sc.len()], top: zero, zp_bottom: zero, zp_top: zero } };
            let d_rad = string.solve(&rad, one);
            let kernel = GreenKernel::new(string.a, setup.tether.pretension, string.length());
            let green = TetherGreen::new(grid, &kernel, iw);
            let mut v_sc = vec![zero; nodes];
            if n == 1 {
                load_sc += string.load(&sc, &d_sc);
                v_sc = relative_velocity_nodes(&string, grid, &green, grid.mode_sum_at_nodes(&sc), zero);
            }
            load_rad += string.load(&rad, &d_rad);
            let v_rad = relative_velocity_nodes(&string, grid, &green, std::mem::take(&mut rad_nodes[j]), one);
            // ∂F_j/∂P_q = w_q + deflection_load Σ_p w_p G_pq.
            let dl = string.deflection_load;
            for (c, (col, w)) in coupling[j * nodes..(j + 1) * nodes].iter_mut().zip(green.weighted_columns(&grid.weights).iter().zip(&grid.weights)) {
                *c = dl * col / iw + w;
            }
            let reference_drag = setup.dynamics.water_density * setup.dynamics.diameter * omega * string.rd;
            parts.push(TetherPart { string, kernel, flow: [sc, rad], deflections: [d_sc, d_rad], velocity: [v_sc, v_rad], reference_drag });
            greens.push(green);
        }
        let rho = setup.dynamics.water_density;
        let denom = setup.surge_operator(fluid) - load_rad;
        let surge_free = if n == 1 { (fluid.excitation * rho + load_sc) * amp / denom } else { zero };
        let surge_row: Vec<C64> = coupling.iter().map(|c| c / denom).collect();
        let velocity_free = parts.iter().flat_map(|part| part.velocity[0].iter().zip(&part.velocity[1]).map(|(a, r)| a * amp + r * surge_free)).collect();
        let radiation_velocity = parts.iter().flat_map(|part| part.velocity[1].iter().copied()).collect();
        let green = [greens.remove(0), greens.remove(0)];
        let tethers = [parts.remove(0), parts.remove(0)];
        Ok(HarmonicOperator { n, omega, tethers, surge_free, surge_row, velocity_free, green, radiation_velocity })
    }

    /// ∂V_n/∂P · p into `out` (both tethers' nodes).
    pub fn transfer(&self, p: &[C64], out: &mut [C64]) {
        let nodes = p.len() / 2;
        let ds: C64 = self.surge_row.iter().zip(p).map(|(r, v)| r * v).sum();
        for (o, v) in out.iter_mut().zip(&self.radiation_velocity) {
            *o = v * ds;
        }
        for (j, g) in self.green.iter().enumerate() {
            g.apply(&p[j * nodes..(j + 1) * nodes], &mut out[j * nodes..(j + 1) * nodes]);
        }
    }

    /// S_n for the extra loads `p` (tether 1 then 2, N/m).
    pub fn surge(&self, p: &[C64]) -> C64 {
        self.surge_free + self.surge_row.iter().zip(p).map(|(r, v)| r * v).sum::<C64>()
    }

    /// V_n (m/s) and Z_n (m) at height `s` of tether `j` for the extra loads
    /// `p` on `grid` (any s in [0, ℓ], not only nodes).
    pub fn state_at(&self, grid: &TetherGrid, j: usize, s: f64, p: &[C64], amplitude: f64) -> (C64, C64) {
        self.state_with(grid, j, s, &crate::tether::mode_cosines(self.tethers[j].string.length(), s, self.modes()), p, amplitude)
    }

    /// Gap modes of this harmonic's flows and deflections (the length of
    /// the cos row [`HarmonicOperator::state_with`] needs).
    pub fn modes(&self) -> usize {
        self.tethers.iter().flat_map(|t| t.flow.iter().map(Vec::len).chain(t.deflections.iter().map(|d| d.alpha.len()))).max().unwrap_or(0)
    }

    /// [`HarmonicOperator::state_at`] with the modes' cos(λ_m s) given
    /// ([`crate::tether::mode_cosines`], at least [`HarmonicOperator::modes`]
    /// long; shared by the harmonics at one height).
    pub fn state_with(&self, grid: &TetherGrid, j: usize, s: f64, cos_modes: &[f64], p: &[C64], amplitude: f64) -> (C64, C64) {
        let part = &self.tethers[j];
        let surge = self.surge(p);
        let nodes = grid.len();
        let [d_sc, d_rad] = &part.deflections;
        let defl = Deflection {
            alpha: d_sc.alpha.iter().zip(&d_rad.alpha).map(|(x, y)| x * amplitude + y * surge).collect(),
            top: surge,
            zp_bottom: d_sc.zp_bottom * amplitude + d_rad.zp_bottom * surge,
            zp_top: d_sc.zp_top * amplitude + d_rad.zp_top * surge,
        };
        let l = part.string.length();
        let u: C64 = part.flow[0].iter().zip(&part.flow[1]).zip(cos_modes).map(|((a, b), c)| (a * amplitude + b * surge) * c).sum();
        let mut row = vec![C64::new(0.0, 0.0); nodes];
        match &self.green[j] {
            // Off the target's panel K(s, s_q) from the tabulated sinh(a s_q), sinh(a(ℓ − s_q)).
            TetherGreen::SemiSeparable(ss) => {
                let k = &part.kernel;
                let (below, above) = ((k.a * (l - s)).sinh() * k.scale, (k.a * s).sinh() * k.scale);
                green_row_with(grid, k, s, &mut row, |q| if grid.s[q] < s { ss.lower[q] * below } else { ss.upper[q] * above });
            }
            TetherGreen::Dense(_) => green_row(grid, &part.kernel, s, &mut row),
        }
        let zp: C64 = row.iter().zip(&p[j * nodes..(j + 1) * nodes]).map(|(g, v)| g * v).sum();
        let z = part.string.deflection_with(&defl, s, cos_modes) + zp;
        (u + C64::new(0.0, self.omega) * z, z)
    }
}
