//! Galerkin matching, part 4: the solved interface velocities of one period
//! as a [`GapSource`] (gap-mode amplitudes of any count as projections
//! `P_m·α`, the basis flows and coefficients the tether tables combine),
//! and the gap-mode count a tether at inset ε needs.
//!
//! Conventions as in [`super`]: time factor e^{-iσt}; amplitudes per unit
//! incident amplitude A (scattering) or surge S (radiation).

use super::*;
use crate::fluid::{FluidSolution, GapFlow, GapSource, OuterAmplitudes};
use crate::waves;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;
use std::sync::Arc;
/// The solved interface velocities of one period, as a [`GapSource`]:
/// gap amplitudes for any number of modes are projections `P_m·α`.
#[derive(Debug)]
pub struct GalerkinGapFlow {
    pub(super) projections: Arc<GapProjections>,
    pub(super) gap_length: f64,
    /// h (m).
    pub(super) depth: f64,
    /// ν = σ²/g (1/m).
    pub(super) nu: f64,
    /// α^e (M+1), scattering per unit A.
    pub(super) even_scatter: Vec<C64>,
    /// α^o (M), scattering per unit A.
    pub(super) odd_scatter: Vec<C64>,
    /// α^r (M), radiation per unit S.
    pub(super) odd_radiation: Vec<C64>,
}

impl GalerkinGapFlow {
    /// Σ_j c_j (α of node j) for the weights `w` = (node index, c_j) over
    /// Galerkin solutions of one problem, at σ = `omega` (rad/s): the source
    /// of an interpolated solution ([`crate::fluid::interp::combine`]). Its
    /// gap flows are Σ c_j (flow of node j) exactly (they are linear in α);
    /// None unless every weighted node has a Galerkin source.
    pub fn combination(nodes: &[FluidSolution], w: &[(usize, f64)], omega: f64) -> Option<Self> {
        let srcs: Vec<(&GalerkinGapFlow, f64)> = w.iter().map(|&(j, c)| nodes[j].gap_source.as_ref().and_then(|s| s.as_galerkin()).map(|g| (g, c))).collect::<Option<_>>()?;
        let (first, _) = *srcs.first()?;
        let mix = |pick: &dyn Fn(&GalerkinGapFlow) -> &Vec<C64>| -> Vec<C64> {
            let mut out = vec![C64::new(0.0, 0.0); pick(first).len()];
            for &(g, c) in &srcs {
                for (o, v) in out.iter_mut().zip(pick(g)) {
                    *o += v * c;
                }
            }
            out
        };
        let gravity = nodes[w[0].0].geometry.gravity;
        Some(GalerkinGapFlow {
            projections: first.projections.clone(),
            gap_length: first.gap_length,
            depth: first.depth,
            nu: omega * omega / gravity,
            even_scatter: mix(&|g| &g.even_scatter),
            odd_scatter: mix(&|g| &g.odd_scatter),
            odd_radiation: mix(&|g| &g.odd_radiation),
        })
    }
}

impl GapSource for GalerkinGapFlow {
    fn flows(&self, modes: usize) -> (GapFlow, GapFlow) {
        let modes = modes.max(1);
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
            // cosh λx/cosh λb and sinh λx/sinh λb in e^{-λ(x+b)}, e^{λ(x-b)}.
            let [co, si] = self.projections.ratios(m);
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
        let l = self.gap_length;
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
            let [co, si] = self.projections.ratios(m);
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

    fn as_galerkin(&self) -> Option<&GalerkinGapFlow> {
        Some(self)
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
            let wn = (eh.im - libm::sin(kk * l)) / kk;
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

/// Gap modes for a tether at inset ε: ceil(20ℓ/(πε)) ([`GAP_TAIL_PHASE`]),
/// at least [`MIN_GAP_MODES`], while that is at most
/// [`MAX_CONVERGED_GAP_MODES`]; beyond, the truncated
/// [`TRUNCATED_GAP_MODES`] ([`gap_series_converged`] is then false).
/// (Fewer modes leave the top flow's tail in the omitted modes: 4ℓ/(πε)
/// leaves e^{-4} of it and Rd off by 1e-6..1e-5 relative; 1200 modes at the
/// page's smallest inset, 0.01 m, at h = 20..60 m leave Rd off by
/// 2e-4..2e-3 relative.)
pub fn wanted_gap_modes(gap_length: f64, inset: f64) -> usize {
    match converged_gap_modes(gap_length, inset) {
        Some(n) => n.max(MIN_GAP_MODES),
        None => TRUNCATED_GAP_MODES,
    }
}

/// ceil(20ℓ/(πε)) when it is at most [`MAX_CONVERGED_GAP_MODES`].
fn converged_gap_modes(gap_length: f64, inset: f64) -> Option<usize> {
    let n = GAP_TAIL_PHASE * gap_length / (PI * inset);
    (inset > 0.0 && n.is_finite() && n <= MAX_CONVERGED_GAP_MODES as f64).then(|| n.ceil() as usize)
}

/// Whether [`wanted_gap_modes`] gives a Galerkin gap series converged at a
/// tether at inset ε (the omitted modes carry at most e^{-20} there).
pub fn gap_series_converged(gap_length: f64, inset: f64) -> bool {
    converged_gap_modes(gap_length, inset).is_some()
}

