//! Frequency interpolation of the fluid solution over a sweep (docs/model.md §11.6).
//!
//! The fluid problem of a fixed geometry is linear with coefficients analytic
//! in the angular frequency σ on the real axis (the vertical-mode wavenumbers
//! K_n(σ) are analytic, and the matching systems are regular: there are no
//! irregular frequencies for this surface-piercing body); the resonances of
//! the curve come from the platform and the tethers, not from the fluid. So
//! every quantity the dynamics reads from a [`FluidSolution`] (excitation,
//! radiation force, far-field amplitudes a_1, c_1 of both problems, the gap
//! flow coefficients, and every table built linearly from them) is an
//! analytic function of σ, and polynomial interpolation at Chebyshev points
//! converges geometrically in the degree.
//!
//! The fit: the σ range is covered by panels; on each panel the solution is
//! solved exactly at the n + 1 Chebyshev–Lobatto points
//! `σ_j = mid + half·cos(jπ/n)` and interpolated by the barycentric formula
//! (weights (-1)^j, halved at the ends), which is stable for any degree.
//! The a-posteriori check: the n new points of degree 2n (they lie between
//! the old ones, the old ones are kept) are solved exactly and compared
//! with the degree-n interpolant there; the panel is accepted at degree 2n
//! when every quantity group (each complex scalar; each gap flow) agrees to
//! `tol` relative to the group's largest modulus on the panel, else the
//! degree doubles again, and past `max_degree` the panel is halved. The
//! accepted degree-2n interpolant is then at least as accurate as the
//! checked degree-n one (geometric convergence), so `tol` bounds the error
//! at every σ of the panel up to that one assumption, which the tests check
//! against exact per-period solves.
//!
//! Interpolated solutions carry no [`GapSource`](super::GapSource): their gap
//! flow has the node solutions' mode count (the caller extends the nodes
//! first) and their outer amplitudes are the propagating ones only, so the
//! near field of [`crate::field`] needs an exact solve of that period.
//! k and c_g are computed exactly at every σ (they are cheap).
//!
//! Cost (measured, base case, Galerkin M = 9): 2-20 s needs degree 64 on one
//! panel or two (≈ 160 solves with the checks), 0.5-60 s five panels (≈ 540
//! solves): the solution has structure at the 1e-3 level that degree 16-32
//! does not resolve over a wide range, so only long sweeps gain.
//!
//! Known failure modes: a σ range that includes a singularity of the fluid
//! problem (none are known for valid inputs) would make the panels halve
//! until `max_panels`; the fit then reports `converged = false` and the
//! caller solves every period exactly.

use super::{propagating_outer, FluidProblem, FluidSolution, GapFlow};
use crate::waves;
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
    /// Degree of a new panel (its first check doubles it).
    pub first_degree: usize,
    /// Largest degree of a panel before it is halved.
    pub max_degree: usize,
    /// Largest number of panels; more means the fit gave up.
    pub max_panels: usize,
    /// Most exact solves the fit may spend; past them it gives up
    /// (`converged` false) and the caller solves every period exactly.
    pub max_solves: usize,
    /// Whether the a-posteriori check runs (false: one panel of
    /// `first_degree` over the whole range, unchecked; for tests).
    pub check: bool,
}

impl Default for InterpOptions {
    fn default() -> Self {
        InterpOptions { tol: 1e-8, gap_tol: 3e-4, first_degree: 16, max_degree: 64, max_panels: 64, max_solves: usize::MAX, check: true }
    }
}

/// One accepted panel [lo, hi] in σ (rad/s) with its Lobatto nodes.
#[derive(Clone, Debug)]
struct Panel {
    lo: f64,
    hi: f64,
    /// σ of each node, in the Lobatto order j = 0..=n (σ_0 = hi).
    omegas: Vec<f64>,
    /// Index of each node's solution in [`FrequencyFit::nodes`].
    index: Vec<usize>,
}

/// The accepted panels and the exact node solutions of one sweep.
#[derive(Clone, Debug)]
pub struct FrequencyFit {
    panels: Vec<Panel>,
    /// Exact solutions at the nodes (every σ solved, checks included).
    pub nodes: Vec<FluidSolution>,
    /// Whether every panel passed its check (false: gave up, or unchecked).
    pub converged: bool,
    /// Number of checks that failed (each added nodes or halved a panel).
    pub failed_checks: usize,
}


/// Chebyshev–Lobatto points of degree n on [lo, hi], j = 0..=n.
fn lobatto(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    (0..=n)
        .map(|j| match j {
            0 => hi,
            _ if j == n => lo,
            _ => mid + half * (std::f64::consts::PI * j as f64 / n as f64).cos(),
        })
        .collect()
}

/// Barycentric coefficients c_j (Σ c_j = 1) of the Lobatto interpolant on
/// `omegas` (Lobatto order) at σ: value(σ) = Σ c_j value_j.
fn barycentric(omegas: &[f64], omega: f64) -> Vec<f64> {
    let n = omegas.len() - 1;
    if let Some(j) = omegas.iter().position(|&x| x == omega) {
        let mut c = vec![0.0; n + 1];
        c[j] = 1.0;
        return c;
    }
    let mut c: Vec<f64> = omegas
        .iter()
        .enumerate()
        .map(|(j, &x)| {
            let w = if j % 2 == 0 { 1.0 } else { -1.0 } * if j == 0 || j == n { 0.5 } else { 1.0 };
            w / (omega - x)
        })
        .collect();
    let s: f64 = c.iter().sum();
    for v in c.iter_mut() {
        *v /= s;
    }
    c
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

/// Largest group error of `coarse`'s interpolant at the `checks`, relative to
/// each group's largest modulus over every node of the panel, in units of
/// `tol` (gap flows: `tol` × error / `gap_tol`), so ≤ `tol` passes.
fn check_error(coarse: &[f64], coarse_sol: &[&FluidSolution], checks: &[f64], check_sol: &[&FluidSolution], tol: f64, gap_tol: f64) -> f64 {
    let cg: Vec<Vec<Vec<C64>>> = coarse_sol.iter().map(|f| groups(f)).collect();
    let kg: Vec<Vec<Vec<C64>>> = check_sol.iter().map(|f| groups(f)).collect();
    let ng = cg[0].len();
    let mut scale = vec![0.0f64; ng];
    for g in cg.iter().chain(&kg) {
        for (s, grp) in scale.iter_mut().zip(g) {
            *s = grp.iter().map(|v| v.norm()).fold(*s, f64::max);
        }
    }
    let mut worst = 0.0f64;
    for (x, exact) in checks.iter().zip(&kg) {
        let c = barycentric(coarse, *x);
        for (gi, grp) in exact.iter().enumerate() {
            if scale[gi] == 0.0 {
                continue;
            }
            // The gap flows (groups 4, 5) against their own floor.
            let tol = if gi >= 4 { gap_tol / tol } else { 1.0 };
            for (vi, v) in grp.iter().enumerate() {
                let p: C64 = c.iter().zip(&cg).map(|(w, g)| g[gi][vi] * *w).sum();
                worst = worst.max((p - v).norm() / scale[gi] / tol);
            }
        }
    }
    worst
}

impl FrequencyFit {
    /// Fits `problem` over σ ∈ [lo, hi] (rad/s, lo < hi). `prepare` is run on
    /// every node solution before it is compared or stored (e.g. extending
    /// the gap flow to the modes a tether needs).
    pub fn new(problem: &FluidProblem, lo: f64, hi: f64, opts: &InterpOptions, prepare: &dyn Fn(&mut FluidSolution)) -> Self {
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut nodes: Vec<FluidSolution> = Vec::new();
        let mut xs: Vec<f64> = Vec::new();
        let solve = |x: f64, nodes: &mut Vec<FluidSolution>, xs: &mut Vec<f64>| -> usize {
            // Panels share their ends: solve each node once.
            if let Some(i) = xs.iter().rposition(|&v| v == x) {
                return i;
            }
            let mut f = problem.solve(two_pi / x);
            prepare(&mut f);
            nodes.push(f);
            xs.push(x);
            nodes.len() - 1
        };
        let mut panels = Vec::new();
        let mut failed = 0usize;
        let mut converged = true;
        // Panels still to fit, in order of σ (a stack, high σ first).
        let mut todo = vec![(lo, hi)];
        while let Some((a, b)) = todo.pop() {
            let mut n = opts.first_degree.max(1);
            if nodes.len() + n + 1 > opts.max_solves {
                converged = false;
                break;
            }
            let mut om = lobatto(a, b, n);
            let mut idx: Vec<usize> = om.iter().map(|&w| solve(w, &mut nodes, &mut xs)).collect();
            if !opts.check {
                panels.push(Panel { lo: a, hi: b, omegas: om, index: idx });
                converged = false;
                continue;
            }
            loop {
                if nodes.len() + n > opts.max_solves {
                    converged = false;
                    panels.push(Panel { lo: a, hi: b, omegas: om, index: idx });
                    break;
                }
                let fine = lobatto(a, b, 2 * n);
                let checks: Vec<f64> = fine.iter().skip(1).step_by(2).copied().collect();
                let cidx: Vec<usize> = checks.iter().map(|&w| solve(w, &mut nodes, &mut xs)).collect();
                let coarse_sol: Vec<&FluidSolution> = idx.iter().map(|&i| &nodes[i]).collect();
                let check_sol: Vec<&FluidSolution> = cidx.iter().map(|&i| &nodes[i]).collect();
                let err = check_error(&om, &coarse_sol, &checks, &check_sol, opts.tol, opts.gap_tol);
                // The fine panel: coarse nodes at even j, checks at odd j.
                let fidx: Vec<usize> = (0..=2 * n).map(|j| if j % 2 == 0 { idx[j / 2] } else { cidx[j / 2] }).collect();
                if err <= opts.tol {
                    panels.push(Panel { lo: a, hi: b, omegas: fine, index: fidx });
                    break;
                }
                failed += 1;
                if 2 * n < opts.max_degree {
                    n *= 2;
                    om = fine;
                    idx = fidx;
                    continue;
                }
                if panels.len() + todo.len() + 2 > opts.max_panels {
                    // Give up: keep the finest panel, report not converged.
                    converged = false;
                    panels.push(Panel { lo: a, hi: b, omegas: fine, index: fidx });
                    break;
                }
                let m = 0.5 * (a + b);
                todo.push((a, m));
                todo.push((m, b));
                break;
            }
        }
        panels.sort_by(|p, q| p.lo.total_cmp(&q.lo));
        FrequencyFit { panels, nodes, converged, failed_checks: failed }
    }

    /// Number of exact solves the fit made.
    pub fn solves(&self) -> usize {
        self.nodes.len()
    }

    /// Number of panels.
    pub fn panels(&self) -> usize {
        self.panels.len()
    }

    /// The node σ of the fit exactly equal to `omega`, if any.
    pub fn node_at(&self, omega: f64) -> Option<usize> {
        self.nodes.iter().position(|f| f.omega == omega)
    }

    /// Interpolation weights at σ: (node index, coefficient) pairs whose
    /// coefficients sum to 1; any quantity linear in the node solutions
    /// (their tether tables too) interpolates as Σ c_j q_j.
    pub fn weights(&self, omega: f64) -> Vec<(usize, f64)> {
        let p = self
            .panels
            .iter()
            .find(|p| omega >= p.lo && omega <= p.hi)
            .unwrap_or_else(|| if omega < self.panels[0].lo { &self.panels[0] } else { self.panels.last().expect("a fit has a panel") });
        let c = barycentric(&p.omegas, omega);
        p.index.iter().copied().zip(c).filter(|(_, w)| *w != 0.0).collect()
    }

    /// The interpolated solution at `period` (s): σ, k, c_g exact, the rest
    /// Σ c_j (node j). No gap source (see the module header).
    pub fn solution(&self, period: f64) -> FluidSolution {
        let omega = 2.0 * std::f64::consts::PI / period;
        let w = self.weights(omega);
        combine(&self.nodes, &w, period, omega)
    }
}

/// Σ c_j nodes[j] for the fields the dynamics reads (see [`FrequencyFit::solution`]).
pub fn combine(nodes: &[FluidSolution], w: &[(usize, f64)], period: f64, omega: f64) -> FluidSolution {
    let first = &nodes[w[0].0];
    let g = first.geometry;
    let k = waves::propagating_wavenumber(omega, g.depth, g.gravity);
    let zero = C64::new(0.0, 0.0);
    let sum = |f: &dyn Fn(&FluidSolution) -> C64| -> C64 { w.iter().map(|&(j, c)| f(&nodes[j]) * c).sum() };
    let modes = first.gap_modes();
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
        gap_source: None,
    }
}
