//! A frequency fit over a wide range: [`FrequencyFit`]s on panels of
//! x = ln k, bisected where one rational does not hold.
//!
//! One rational over the whole range of a sea state (periods from 0.3 s to
//! past 100 s) would need more support nodes than the AAA step handles well,
//! and the Galerkin gap flows' jitter at short periods fails the check of a
//! wide fit. So the range is cut into [`PANEL_WIDTH`]-wide panels in x; each
//! panel gets its own checked fit ([`FrequencyFit::new`], at most
//! [`PANEL_MAX_SOLVES`] exact solves), and a panel whose check fails is
//! bisected, at most [`MAX_BISECTIONS`] times. A panel still failing then
//! keeps its last fit and is reported (`converged` false): the caller
//! solves there exactly ([`PanelFit::panel_converged`]). A panel whose
//! last check missed by less than [`NOISE_FLOOR`] times its tolerance is
//! not bisected: it sits at the solver's own noise floor (the Galerkin gap
//! flows' period-to-period jitter below about 1.3 s on the base case),
//! which no narrower panel gets under (measured on the sea's range of the
//! base case: the four quarter panels of [1.33, 0.58] s missed by 0.6-14x
//! after the halves' 1.4x and 2.2x, 173 exact solves for no fit).
//!
//! Every quantity is linear in the node solutions within a panel, as for
//! one fit: [`PanelFit::weights`] gives the panel and its coefficients.
//! The cost is bounded: at most `panels × (2^(MAX_BISECTIONS+1) - 1) ×
//! PANEL_MAX_SOLVES` exact solves (measured in tests/interp.rs).

use super::{combine, log_k, FrequencyFit, InterpOptions};
use crate::fluid::{FluidProblem, FluidSolution};
use crate::waves;

/// Width of the first panels in x = ln k.
pub const PANEL_WIDTH: f64 = 2.0;
/// Most bisections of a panel whose fit fails its check.
pub const MAX_BISECTIONS: usize = 2;
/// Most exact solves of one panel's fit.
pub const PANEL_MAX_SOLVES: usize = 45;
/// A failed check that missed by less than this factor of its tolerance
/// is the solver's noise floor: the panel is not bisected.
pub const NOISE_FLOOR: f64 = 10.0;

/// Checked rational fits on adjacent panels of one frequency range.
#[derive(Clone, Debug)]
pub struct PanelFit {
    /// Panels ascending in σ: (σ_lo, σ_hi, fit).
    panels: Vec<(f64, f64, FrequencyFit)>,
    /// Exact solves made, those of bisected panels' discarded fits included.
    spent: usize,
}

impl PanelFit {
    /// Fits `problem` over σ ∈ [lo, hi] (rad/s, 0 < lo < hi) with `opts`
    /// (its `max_solves` replaced by [`PANEL_MAX_SOLVES`]) on each panel.
    pub fn new(problem: &FluidProblem, lo: f64, hi: f64, opts: &InterpOptions) -> Self {
        let geo = problem.geometry();
        let (h, g) = (geo.depth, geo.gravity);
        let (xa, xb) = (log_k(lo, h, g), log_k(hi, h, g));
        let count = ((xb - xa) / PANEL_WIDTH).ceil().max(1.0) as usize;
        let edge = |i: usize| xa + (xb - xa) * i as f64 / count as f64;
        let omega = |x: f64| if x == xa { lo } else if x == xb { hi } else { waves::omega_of_k(libm::exp(x), h, g) };
        let opts = InterpOptions { max_solves: PANEL_MAX_SOLVES, ..*opts };
        // Depth-first, left to right: the panels come out ascending.
        let mut stack: Vec<(f64, f64, usize)> = (0..count).rev().map(|i| (edge(i), edge(i + 1), 0)).collect();
        let mut panels = Vec::new();
        let mut spent = 0;
        while let Some((x0, x1, depth)) = stack.pop() {
            let (w0, w1) = (omega(x0), omega(x1));
            let fit = FrequencyFit::new(problem, w0, w1, &opts, &|_| {});
            spent += fit.solves();
            let at_noise_floor = fit.worst > 1.0 && fit.worst < NOISE_FLOOR;
            if fit.converged || depth >= MAX_BISECTIONS || at_noise_floor {
                panels.push((w0, w1, fit));
            } else {
                let mid = 0.5 * (x0 + x1);
                stack.push((mid, x1, depth + 1));
                stack.push((x0, mid, depth + 1));
            }
        }
        PanelFit { panels, spent }
    }

    /// Exact solves the fit made (bisected panels' discarded fits included).
    pub fn solves(&self) -> usize {
        self.spent
    }

    /// Number of panels.
    pub fn panels(&self) -> usize {
        self.panels.len()
    }

    /// Whether every panel's fit passed its check.
    pub fn converged(&self) -> bool {
        self.panels.iter().all(|p| p.2.converged)
    }

    /// The σ range covered (rad/s).
    pub fn range(&self) -> (f64, f64) {
        (self.panels[0].0, self.panels[self.panels.len() - 1].1)
    }

    /// Whether σ lies in the range.
    pub fn covers(&self, omega: f64) -> bool {
        let (lo, hi) = self.range();
        omega >= lo && omega <= hi
    }

    /// The panel holding σ (the nearest end one outside the range).
    pub fn panel_of(&self, omega: f64) -> usize {
        self.panels.partition_point(|p| p.1 < omega).min(self.panels.len() - 1)
    }

    /// Whether the fit of panel `p` passed its check.
    pub fn panel_converged(&self, p: usize) -> bool {
        self.panels[p].2.converged
    }

    /// The exact node solutions of panel `p`.
    pub fn nodes(&self, p: usize) -> &[FluidSolution] {
        &self.panels[p].2.nodes
    }

    /// The panel of σ and its interpolation weights (node index in
    /// [`PanelFit::nodes`], coefficient; the coefficients sum to 1), and
    /// the Lebesgue sum Σ|c_j| there ([`FrequencyFit::lebesgue`]).
    pub fn weights(&self, omega: f64) -> (usize, Vec<(usize, f64)>, f64) {
        let p = self.panel_of(omega);
        let w = self.panels[p].2.weights(omega);
        let lebesgue = w.iter().map(|c| c.1.abs()).sum();
        (p, w, lebesgue)
    }

    /// The interpolated (lean) solution at σ ([`combine`] of its panel's nodes).
    pub fn solution_at(&self, omega: f64) -> FluidSolution {
        let (p, w, _) = self.weights(omega);
        combine(self.nodes(p), &w, 2.0 * std::f64::consts::PI / omega, omega)
    }
}
