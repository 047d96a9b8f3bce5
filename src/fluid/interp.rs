//! Frequency interpolation of the fluid solution over a sweep (docs/model.md §11.6).
//!
//! The fluid problem of a fixed geometry is linear with coefficients analytic
//! in the angular frequency σ on the real axis (the vertical-mode wavenumbers
//! K_n(σ) are analytic, and the matching systems are regular: there are no
//! irregular frequencies for this surface-piercing body); the resonances of
//! the curve come from the platform and the tethers, not from the fluid. So
//! every quantity the dynamics reads from a [`FluidSolution`] (excitation,
//! radiation force, far-field amplitudes a_1, c_1 of both problems, the gap
//! flow, and every table built linearly from them) is an analytic function
//! of σ. Its singularities nearest the real axis (complex resonances of the
//! open-water problem) sit about 0.5 rad/s from it in the base case, so a
//! polynomial in σ needs degree ≈ 48–64 for 1e-8 over 2–20 s (measured).
//!
//! The fit (one rational function for every quantity): the variable is
//! `x = ln k(σ)` (k the propagating wavenumber; σ = √(g k tanh kh) inverts it
//! in closed form), which spreads the short waves and halves the polynomial
//! degree against σ; the interpolant is a barycentric rational
//! `r(x) = Σ_j (w_j/(x-x_j)) f_j / Σ_j (w_j/(x-x_j))` over support nodes x_j
//! with real weights w_j chosen by the AAA algorithm (Nakatsukasa, Sète,
//! Trefethen 2018), vector-valued: one set of weights for the forces, the
//! far-field amplitudes and a few gap modes of both flows, each group scaled
//! by its largest modulus (the gap modes by `tol/gap_tol` more, their floor).
//! Greedy: the sample with the largest residual becomes a support node, the
//! weights are the smallest right singular vector of the Loewner matrix of
//! the other samples, until every sample is met to `tol/10` or three
//! quarters of them are support nodes. The interpolant is linear in the node
//! values (coefficients `c_j(σ)`, Σ c_j = 1), so tables built linearly from
//! the solutions combine with the same c_j ([`FrequencyFit::weights`]).
//!
//! Samples: the Chebyshev–Lobatto points of degree `first_degree` in x. The
//! a-posteriori check: [`CHECK_POINTS`] new points (Chebyshev points of the
//! first kind in x, rotated each round so no two rounds coincide) are solved
//! exactly and compared with the fit; it passes when every quantity group
//! (each complex scalar group; each gap flow, all its modes) agrees to `tol`
//! (gap flows `gap_tol`) relative to the group's largest modulus over the
//! nodes, and the fit has no pole in the range: finite nonzero weights and
//! the Lebesgue sum Σ|c_j| below 1e3 on [`PROBE_POINTS`] + 1 probe points
//! (a spike adds an exact sample at it: a sample next to a spurious pole
//! removes it). A failed check adds its points to the samples and the fit is
//! redone, until `max_solves`; then `converged` is false and the caller
//! solves every period exactly. Between probe points a pole can still sit
//! near a requested period: the Solver evaluates [`FrequencyFit::lebesgue`]
//! at each and solves a period exactly where it passes the bound.
//!
//! Nodes are solved lean ([`FluidProblem::solve_lean`]: Galerkin holds 16
//! gap modes), so the check compares the first 16 modes of each gap flow;
//! every mode is the same linear map of the interface coefficients, which an
//! interpolated Galerkin solution carries combined (below), and the tests
//! compare whole curves (the tether drag sums every mode) with exact solves.
//!
//! Interpolated solutions of the Galerkin solver carry a gap source with the
//! combined interface coefficients Σ c_j α_j (the gap flow is linear in them,
//! so the combined flow is exactly Σ c_j of the node flows), so the tether
//! tables come from the Galerkin basis tables as for exact solves; the outer
//! amplitudes projected from it are an approximation, so the near field of
//! [`crate::field`] is solved exactly at its period. k and c_g are computed
//! exactly at every σ (they are cheap).
//!
//! Cost (measured, tests/interp.rs, Galerkin M = 9): 2–20 s 45 exact solves
//! (checks included; 25 support nodes), 20–60 s 21, shallow 37, deep draft
//! 45, 2–60 s 89 (Chebyshev panels in σ would need 159 over 2–20 s); the AAA
//! steps, checks and probe cost about 20 solves.
//!
//! Wide ranges (a sea state's 0.3 s to past 100 s) are fitted piecewise
//! ([`PanelFit`], `interp/panels.rs`): checked fits on panels of x, a
//! failing panel bisected; the fluid planner keeps one per geometry
//! ([`super::FluidPlanner::spectral_fit`]).
//!
//! Known failure modes: a range with structure finer than the sample budget
//! (0.5–2 s on the base case, the thin body: the Galerkin noise floor)
//! makes the check fail until `max_solves` (93–94 solves); the fit then
//! reports `converged = false` and the caller solves every period exactly
//! (those solves are wasted). Plain matching's gap flows are smooth and
//! enter the drag directly: with the default `gap_tol` (3e-4) its drag curve
//! is off by ~5e-8, so a plain fit wants `gap_tol` 1e-8 (tests/interp.rs).
//! No panic path: an empty or degenerate Loewner matrix gives unit weights
//! (and a failed check), non-finite weights fail the pole check.

mod panels;

pub use panels::{PanelFit, MAX_BISECTIONS, NOISE_FLOOR, PANEL_MAX_SOLVES, PANEL_WIDTH};

use super::{propagating_outer, FluidProblem, FluidSolution, GapFlow};
use crate::waves;
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// Settings of the adaptive fit.
#[derive(Clone, Copy, Debug)]
pub struct InterpOptions {
    /// Relative accuracy required at the check points for the forces and
    /// far-field amplitudes (per group: excitation; radiation force; R and T
    /// together; the two radiated waves).
    pub tol: f64,
    /// The same for the gap flows (scattering; radiation), each against its
    /// largest modal coefficient. Looser: a Galerkin solve's gap amplitudes
    /// jitter by up to ~1e-4 of their largest from period to period (its
    /// forces are variational, so second order in that jitter, and smooth to
    /// ~3e-9); no interpolant can follow jitter.
    pub gap_tol: f64,
    /// Degree of the first Chebyshev–Lobatto sample set (degree + 1 solves).
    pub first_degree: usize,
    /// Most exact solves the fit may spend; past them it gives up
    /// (`converged` false) and the caller solves every period exactly.
    pub max_solves: usize,
    /// Whether the a-posteriori check runs (false: one fit of the first
    /// samples, unchecked; for tests).
    pub check: bool,
}

impl Default for InterpOptions {
    fn default() -> Self {
        InterpOptions { tol: 1e-8, gap_tol: 3e-4, first_degree: 12, max_solves: 96, check: true }
    }
}

/// New exact solves per a-posteriori check.
pub const CHECK_POINTS: usize = 8;

/// Largest Lebesgue sum Σ|c_j| the fit accepts on its probe of the range.
const MAX_LEBESGUE: f64 = 1e3;

/// The exact node solutions of one sweep and the rational fit over them.
#[derive(Clone, Debug)]
pub struct FrequencyFit {
    /// Support nodes: (index into `nodes`, x_j = ln k_j, weight w_j).
    support: Vec<(usize, f64, f64)>,
    /// Depth and gravity of the geometry (for x = ln k(σ)).
    depth: f64,
    gravity: f64,
    /// Exact solutions at the nodes (every σ solved: samples and checks).
    pub nodes: Vec<FluidSolution>,
    /// Whether the last check passed (false: gave up, or unchecked).
    pub converged: bool,
    /// Number of checks that failed (each added samples).
    pub failed_checks: usize,
    /// The last check's largest deviation over its tolerance (≤ 1: passed;
    /// NaN: no check ran).
    pub worst: f64,
}

/// The check points of round r: Chebyshev points of the first kind, the
/// angles rotated by the golden-ratio sequence (never a Lobatto point).
fn check_points(lo: f64, hi: f64, round: usize) -> Vec<f64> {
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let phase = (0.5 + 0.618_033_988_749_894_9 * round as f64).fract().clamp(0.05, 0.95);
    (0..CHECK_POINTS).map(|j| mid + half * libm::cos(std::f64::consts::PI * (j as f64 + phase) / CHECK_POINTS as f64)).collect()
}

/// The quantities the check compares, as groups of complex values.
fn groups(f: &FluidSolution) -> Vec<Vec<C64>> {
    let flow = |g: &GapFlow| {
        let mut v = Vec::with_capacity(2 * g.left.len() + 1);
        v.push(g.uniform);
        v.extend_from_slice(&g.left[1..]);
        v.extend_from_slice(&g.right[1..]);
        v
    };
    vec![
        vec![f.excitation],
        vec![f.radiation],
        // R and T together (R² + T² = 1: each is measured against the
        // incident wave), and the two radiated waves (equal moduli).
        vec![f.scatter_reflected, f.scatter_transmitted],
        vec![f.radiation_reflected, f.radiation_transmitted],
        flow(&f.gap_scatter),
        flow(&f.gap_radiation),
    ]
}

/// Groups 4 and 5 are the gap flows.
const FIRST_GAP_GROUP: usize = 4;
/// Gap modes of each side (left, right) entering the AAA rows.
const FIT_GAP_MODES: usize = 4;

/// The real rows of one solution that the AAA weights are fitted to: every
/// scalar group and a few gap modes, divided by the group's scale (gap
/// modes also by gap_tol/tol).
fn fit_rows(g: &[Vec<C64>], scale: &[f64], tol: f64, gap_tol: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for (gi, grp) in g.iter().enumerate() {
        if scale[gi] == 0.0 {
            continue;
        }
        let mut push = |z: C64, w: f64| {
            out.push(z.re * w);
            out.push(z.im * w);
        };
        if gi < FIRST_GAP_GROUP {
            for z in grp {
                push(*z, 1.0 / scale[gi]);
            }
        } else {
            let w = tol / gap_tol / scale[gi];
            let modes = (grp.len() - 1) / 2;
            let take = FIT_GAP_MODES.min(modes);
            push(grp[0], w);
            for m in 0..take {
                push(grp[1 + m], w);
                push(grp[1 + modes + m], w);
            }
        }
    }
    out
}

/// Barycentric coefficients c_j (Σ c_j = 1) of the support at x.
fn rational_coefficients(support: &[(usize, f64, f64)], x: f64) -> Vec<f64> {
    if let Some(j) = support.iter().position(|s| s.1 == x) {
        let mut c = vec![0.0; support.len()];
        c[j] = 1.0;
        return c;
    }
    let mut c: Vec<f64> = support.iter().map(|&(_, xj, wj)| wj / (x - xj)).collect();
    let s: f64 = c.iter().sum();
    for v in c.iter_mut() {
        *v /= s;
    }
    c
}

/// Most QR sweeps of the Loewner SVD before it counts as failed.
const SVD_MAX_SWEEPS: usize = 1000;

/// Smallest right singular vector of the Loewner matrix of support `sup`
/// over the other samples (thin QR, then the SVD of its triangle).
fn loewner_weights(x: &[f64], f: &[Vec<f64>], sup: &[usize]) -> Vec<f64> {
    let m = sup.len();
    let q = f[0].len();
    let rest: Vec<usize> = (0..x.len()).filter(|s| !sup.contains(s)).collect();
    if m <= 1 || rest.len() * q < m {
        return vec![1.0; m];
    }
    let mut a = DMatrix::<f64>::zeros(rest.len() * q, m);
    for (ri, &s) in rest.iter().enumerate() {
        for (jj, &j) in sup.iter().enumerate() {
            let c = 1.0 / (x[s] - x[j]);
            for k in 0..q {
                a[(ri * q + k, jj)] = (f[s][k] - f[j][k]) * c;
            }
        }
    }
    // A non-finite entry (coincident samples) or an SVD that does not
    // converge (nalgebra's `svd` would iterate forever; `try_svd` caps the
    // sweeps): unit weights, and the check fails.
    if a.iter().any(|v| !v.is_finite()) {
        return vec![1.0; m];
    }
    let r = if a.nrows() > m { a.qr().r() } else { a };
    let Some(svd) = r.try_svd(false, true, f64::EPSILON, SVD_MAX_SWEEPS) else {
        return vec![1.0; m];
    };
    match (svd.v_t, svd.singular_values.len() == m) {
        (Some(vt), true) => {
            let imin = (0..m).min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j])).unwrap_or(0);
            (0..m).map(|jj| vt[(imin, jj)]).collect()
        }
        _ => vec![1.0; m],
    }
}

/// Vector AAA with real weights on samples (x_s, rows f_s): the support
/// (sample index, weight), greedy from the support `start` until every
/// non-support sample is met to `tol` (max norm) or `max_support` nodes
/// are used; the weights are the smallest right singular vector of the
/// Loewner matrix ([`loewner_weights`]).
fn aaa(x: &[f64], f: &[Vec<f64>], tol: f64, max_support: usize, start: &[usize]) -> Vec<(usize, f64)> {
    let ns = x.len();
    let q = f[0].len();
    let mut sup: Vec<usize> = start.to_vec();
    let mut w: Vec<f64> = loewner_weights(x, f, &sup);
    let mean: Vec<f64> = (0..q).map(|k| f.iter().map(|v| v[k]).sum::<f64>() / ns as f64).collect();
    let mut approx: Vec<Vec<f64>> = vec![mean; ns];
    loop {
        if !sup.is_empty() {
            for s in 0..ns {
                if sup.contains(&s) {
                    approx[s].clone_from(&f[s]);
                    continue;
                }
                let c: Vec<f64> = sup.iter().zip(&w).map(|(&j, &wj)| wj / (x[s] - x[j])).collect();
                let den: f64 = c.iter().sum();
                for (k, a) in approx[s].iter_mut().enumerate() {
                    *a = sup.iter().zip(&c).map(|(&j, cj)| cj * f[j][k]).sum::<f64>() / den;
                }
            }
        }
        let mut best = (usize::MAX, -1.0f64);
        for s in 0..ns {
            if sup.contains(&s) {
                continue;
            }
            let e = f[s].iter().zip(&approx[s]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            if e > best.1 {
                best = (s, e);
            }
        }
        if best.0 == usize::MAX || (best.1 <= tol && !sup.is_empty()) || sup.len() >= max_support {
            break;
        }
        sup.push(best.0);
        w = loewner_weights(x, f, &sup);
    }
    sup.into_iter().zip(w).collect()
}

/// Whether the rational of `support` stays bounded on [lo, hi]: finite
/// weights, and the Lebesgue sum Σ|c_j| below [`MAX_LEBESGUE`] on a probe of
/// [`PROBE_POINTS`] points (a pole in the range makes it blow up nearby).
/// [`FrequencyFit::lebesgue`] measures it at any σ (the Solver checks every
/// period of its sweep).
/// None when bounded, else the probe point where the sum is largest (the
/// fit solves there and refits: a sample next to a spurious pole removes it).
fn pole_free(support: &[(usize, f64, f64)], lo: f64, hi: f64) -> Option<f64> {
    if support.iter().any(|s| !s.2.is_finite() || s.2 == 0.0) {
        return Some(0.5 * (lo + hi));
    }
    let mut worst = (0.0f64, lo);
    for i in 0..=PROBE_POINTS {
        let x = lo + (hi - lo) * i as f64 / PROBE_POINTS as f64;
        let l = rational_coefficients(support, x).iter().map(|c| c.abs()).sum::<f64>();
        // A non-finite sum counts as a pole.
        let l = if l.is_nan() { f64::INFINITY } else { l };
        if l > worst.0 {
            worst = (l, x);
        }
    }
    (worst.0 > MAX_LEBESGUE).then_some(worst.1)
}

/// Points of the pole probe over the range (uniform in x).
pub const PROBE_POINTS: usize = 8192;

/// x = ln k(σ) of the fit.
fn log_k(omega: f64, depth: f64, gravity: f64) -> f64 {
    libm::log(waves::propagating_wavenumber(omega, depth, gravity))
}

impl FrequencyFit {
    /// Fits `problem` over σ ∈ [lo, hi] (rad/s, lo < hi). `prepare` is run on
    /// every node solution before it is compared or stored (e.g. extending
    /// the gap flow to the modes a tether needs).
    pub fn new(problem: &FluidProblem, lo: f64, hi: f64, opts: &InterpOptions, prepare: &dyn Fn(&mut FluidSolution)) -> Self {
        let geo = *problem.geometry();
        let (h, g) = (geo.depth, geo.gravity);
        let two_pi = 2.0 * std::f64::consts::PI;
        let (xa, xb) = (log_k(lo, h, g), log_k(hi, h, g));
        let mut nodes: Vec<FluidSolution> = Vec::new();
        let mut xs: Vec<f64> = Vec::new();
        let solve = |x: f64, nodes: &mut Vec<FluidSolution>, xs: &mut Vec<f64>| {
            // The range ends exactly as given.
            let omega = if x == xa { lo } else if x == xb { hi } else { waves::omega_of_k(libm::exp(x), h, g) };
            let mut f = problem.solve_lean(two_pi / omega);
            prepare(&mut f);
            nodes.push(f);
            xs.push(x);
        };
        let first = waves::chebyshev_lobatto(xa, xb, opts.first_degree.max(1));
        let mut fit = FrequencyFit { support: Vec::new(), depth: h, gravity: g, nodes: Vec::new(), converged: false, failed_checks: 0, worst: f64::NAN };
        if first.len() > opts.max_solves {
            return fit;
        }
        for &x in &first {
            solve(x, &mut nodes, &mut xs);
        }
        let mut round = 0usize;
        // Groups of every node (computed once per node) and the squared
        // largest modulus of each group over the nodes so far.
        let mut gs: Vec<Vec<Vec<C64>>> = Vec::new();
        let mut scale2: Vec<f64> = Vec::new();
        let add_groups = |nodes: &[FluidSolution], gs: &mut Vec<Vec<Vec<C64>>>, scale2: &mut Vec<f64>| {
            for f in &nodes[gs.len()..] {
                let g = groups(f);
                scale2.resize(g.len(), 0.0);
                for (sc, v) in scale2.iter_mut().zip(&g) {
                    *sc = v.iter().map(|z| z.norm_sqr()).fold(*sc, f64::max);
                }
                gs.push(g);
            }
        };
        loop {
            add_groups(&nodes, &mut gs, &mut scale2);
            let scale: Vec<f64> = scale2.iter().map(|s| s.sqrt()).collect();
            let rows: Vec<Vec<f64>> = gs.iter().map(|gr| fit_rows(gr, &scale, opts.tol, opts.gap_tol)).collect();
            let start: Vec<usize> = fit.support.iter().map(|s| s.0).collect();
            let sup = aaa(&xs, &rows, 0.1 * opts.tol, (3 * xs.len() / 4).max(1), &start);
            fit.support = sup.iter().map(|&(j, w)| (j, xs[j], w)).collect();
            if !opts.check {
                break;
            }
            if nodes.len() + CHECK_POINTS > opts.max_solves {
                break;
            }
            let checks = check_points(xa, xb, round);
            round += 1;
            let from = nodes.len();
            for &x in &checks {
                solve(x, &mut nodes, &mut xs);
            }
            // Compare at the checks (scales including them).
            add_groups(&nodes, &mut gs, &mut scale2);
            let mut worst2 = 0.0f64;
            for (ci, &x) in checks.iter().enumerate() {
                let exact = &gs[from + ci];
                let c = rational_coefficients(&fit.support, x);
                for (gi, grp) in exact.iter().enumerate() {
                    if scale2[gi] == 0.0 {
                        continue;
                    }
                    let t = if gi >= FIRST_GAP_GROUP { opts.gap_tol } else { opts.tol };
                    let inv = 1.0 / (scale2[gi] * t * t);
                    for (vi, v) in grp.iter().enumerate() {
                        let p: C64 = fit.support.iter().zip(&c).map(|(s, w)| gs[s.0][gi][vi] * *w).sum();
                        worst2 = worst2.max((p - v).norm_sqr() * inv);
                    }
                }
            }
            let worst = worst2.sqrt();
            fit.worst = worst;
            if worst <= 1.0 {
                match pole_free(&fit.support, xa.min(xb), xa.max(xb)) {
                    None => {
                        fit.converged = true;
                        break;
                    }
                    Some(x) if nodes.len() < opts.max_solves => solve(x, &mut nodes, &mut xs),
                    Some(_) => {}
                }
            }
            fit.failed_checks += 1;
        }
        fit.nodes = nodes;
        fit
    }

    /// Number of exact solves the fit made.
    pub fn solves(&self) -> usize {
        self.nodes.len()
    }

    /// Lebesgue sum Σ|c_j| of the interpolation weights at σ (1 at a node;
    /// large near a pole of the rational).
    pub fn lebesgue(&self, omega: f64) -> f64 {
        self.weights(omega).iter().map(|w| w.1.abs()).sum()
    }

    /// Largest Lebesgue sum a Solver accepts at a period of its sweep.
    pub const MAX_LEBESGUE: f64 = MAX_LEBESGUE;

    /// Number of support nodes of the rational.
    pub fn support_nodes(&self) -> usize {
        self.support.len()
    }

    /// The node σ of the fit exactly equal to `omega`, if any.
    pub fn node_at(&self, omega: f64) -> Option<usize> {
        self.nodes.iter().position(|f| f.omega == omega)
    }

    /// Interpolation weights at σ: (node index, coefficient) pairs whose
    /// coefficients sum to 1; any quantity linear in the node solutions
    /// (their tether tables too) interpolates as Σ c_j q_j. A σ solved
    /// exactly (a node) gets that node alone.
    pub fn weights(&self, omega: f64) -> Vec<(usize, f64)> {
        if let Some(j) = self.node_at(omega) {
            return vec![(j, 1.0)];
        }
        let c = rational_coefficients(&self.support, log_k(omega, self.depth, self.gravity));
        self.support.iter().map(|s| s.0).zip(c).filter(|(_, w)| *w != 0.0).collect()
    }

    /// The interpolated solution at `period` (s): σ, k, c_g exact, the rest
    /// Σ c_j (node j) (see the module header).
    pub fn solution(&self, period: f64) -> FluidSolution {
        let omega = 2.0 * std::f64::consts::PI / period;
        let w = self.weights(omega);
        combine(&self.nodes, &w, period, omega)
    }
}

/// `Σ c_j nodes[j]` for the fields the dynamics reads (see [`FrequencyFit::solution`]).
pub fn combine(nodes: &[FluidSolution], w: &[(usize, f64)], period: f64, omega: f64) -> FluidSolution {
    let first = &nodes[w[0].0];
    let g = first.geometry;
    let k = waves::propagating_wavenumber(omega, g.depth, g.gravity);
    let zero = C64::new(0.0, 0.0);
    let sum = |f: &dyn Fn(&FluidSolution) -> C64| -> C64 { w.iter().map(|&(j, c)| f(&nodes[j]) * c).sum() };
    let source = super::galerkin::GalerkinGapFlow::combination(nodes, w, omega).map(|g| std::sync::Arc::new(g) as std::sync::Arc<dyn super::GapSource>);
    // With a gap source the combined flow is held lean (it extends from
    // the combined coefficients, `FluidSolution::ensure_gap_modes`).
    let modes = if source.is_some() { first.gap_modes().min(super::LEAN_GAP_MODES) } else { first.gap_modes() };
    let flow = |pick: &dyn Fn(&FluidSolution) -> &GapFlow| -> GapFlow {
        let mut out = GapFlow { uniform: zero, left: vec![zero; modes], right: vec![zero; modes] };
        for &(j, c) in w {
            let src = pick(&nodes[j]);
            out.uniform += src.uniform * c;
            for (o, s) in out.left.iter_mut().zip(&src.left) {
                *o += s * c;
            }
            for (o, s) in out.right.iter_mut().zip(&src.right) {
                *o += s * c;
            }
        }
        out
    };
    let (sr, st) = (sum(&|f| f.scatter_reflected), sum(&|f| f.scatter_transmitted));
    let (rr, rt) = (sum(&|f| f.radiation_reflected), sum(&|f| f.radiation_transmitted));
    FluidSolution {
        period,
        omega,
        k,
        group_velocity: waves::group_velocity(omega, k, g.depth),
        scatter_reflected: sr,
        scatter_transmitted: st,
        radiation_reflected: rr,
        radiation_transmitted: rt,
        excitation: sum(&|f| f.excitation),
        radiation: sum(&|f| f.radiation),
        gap_scatter: flow(&|f| &f.gap_scatter),
        gap_radiation: flow(&|f| &f.gap_radiation),
        geometry: g,
        outer: propagating_outer(k, sr, st, rr, rt),
        gap_source: source,
    }
}
