//! Quadrature grids on the tether: composite Gauss–Legendre panels, equal
//! panels for a few gap modes, geometrically graded towards the platform
//! (s = ℓ) for many, with the gap modes tabulated at the nodes.
//!
//! s = z + h is the height above the seabed (m), 0 ≤ s ≤ ℓ. Panels are
//! listed bottom to top; each has a *level*, and all panels of one level have
//! the same length, so `e^{-a s}` at the nodes needs one exponential per
//! level and lower-half offset (the upper half by division; see
//! [`TetherGrid::for_each_node`]).
//!
//! [`TetherGrid::refined`] bisects panels until they resolve the strings' end
//! layers for a given wavenumber a (error model at [`LAYER_STEP`]); where
//! |e^{-a s}|² would underflow the node decays are taken per panel.
//!
//! Error model (which grid, from ℓ, the mode count N and the inset ε;
//! [`TetherGrid::for_inset`]). The flow at the tether, Σ_{m<N} u_m cos λ_m s,
//! is band-limited to λ_max = (N−1)π/ℓ and its modes carry e^{-λ_m ε}:
//! - converged at the tether (λ_N ε ≥ [`SMOOTH_TAIL_PHASE`]): the only
//!   non-smooth point is the platform's corner, ε above the top node; the
//!   smooth grid grades towards it ([`TetherGrid::smooth`]). A flow that
//!   varies on 1/k ≫ ε (deep water, short waves: the incident e^{kz}) is
//!   concentrated within 1/k of the top, where the graded panels are
//!   short, and weighs e^{-3kδ} on a panel at distance δ: no k-dependent
//!   panel bound is needed (measured up to kℓ = 1245: ≤ 2e-12);
//! - not converged: the truncation ripple of size r = e^{-λ_max ε}
//!   everywhere; equal panels with λ_max h bounded by r ([`TetherGrid::ripple`]);
//! - the string's wavenumber a (its end layers and, for an undamped string,
//!   its oscillation along the tether) is not known before the drag has
//!   converged: [`TetherGrid::refined`] after convergence (|a| h ≤
//!   [`LAYER_STEP`] near the ends, growing as e^{3 Re(a) δ/16} away).
//!
//! Measured (tests/quadrature.rs, relative residual of the Solver's Rd in an
//! independent dense map, 33 cases over ε = 1e-3 b..0.99 b, N up to 1200,
//! T = 0.8..60 s, h = 2 m..3 km): ≤ 5.7e-10. Memory: one mode table of at
//! most [`MAX_TABLE_ENTRIES`] f64 (or the first [`LOW_ROWS`] modes); the
//! rows past it are generated on the fly ([`TetherGrid::mode_rows`], with the
//! table and the mode sums at the nodes in `rows.rs`), so a grid's size is
//! bounded by time ([`MAX_PANELS`]), not memory.

use crate::waves;
use std::f64::consts::PI;

/// Composite Gauss–Legendre nodes on the tether, with the gap modes
/// tabulated at the nodes. Depends on ℓ, the mode count and (for
/// [`TetherGrid::for_inset`]) the inset.
#[derive(Clone, Debug)]
pub struct TetherGrid {
    /// Heights above the seabed s = z + h (m), panel by panel, bottom to top.
    pub s: Vec<f64>,
    /// Quadrature weights (m).
    pub weights: Vec<f64>,
    /// Gap modes tabulated.
    pub modes: usize,
    /// Tether length ℓ (m).
    pub length: f64,
    /// Panels bottom to top: (start s (m), level).
    pub panels: Vec<(f64, usize)>,
    /// Panel length of each level (m).
    pub level_length: Vec<f64>,
    /// Gauss offsets as fractions of a panel, (ξ + 1)/2, symmetric about ½.
    pub fractions: Vec<f64>,
    /// cos(λ_m s_q) mode-major (m * nodes + q) for the first
    /// `cos_by_mode.len() / nodes` modes, for loops over the nodes that carry
    /// no dependency and vectorise (the only mode table: at most
    /// [`MAX_TABLE_ENTRIES`] entries, or all modes below [`LOW_ROWS`]); the
    /// rows beyond are generated on the fly ([`TetherGrid::mode_rows`]).
    pub cos_by_mode: Vec<f64>,
    /// The inset ε (m) a smooth grid ([`TetherGrid::smooth`]) was graded
    /// for; `None` for the ripple-resolving grids.
    pub smooth_inset: Option<f64>,
}

/// Gauss–Legendre nodes and weights on [-1, 1] (Newton on P_n).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // After the recurrence p1 = P_n(z), p0 = P_{n-1}(z).
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

/// Gauss points per panel of the tether quadrature.
pub const GAUSS_ORDER: usize = 8;

/// Error model of the end layers: on a panel of length h, Gauss–Legendre
/// with n = [`GAUSS_ORDER`] points integrates `e^{κ s}` with relative error
/// about `2^{2n+1} (n!)^4 / ((2n+1) ((2n)!)^3) (κh/2)^{2n}` ≈ 2e-18 (κh/2)^16;
/// the Lorentz integrands |V|³ and |V|² carry the homogeneous string solution
/// with κ ≤ 3|a|, so panels of |a| h ≤ `LAYER_STEP` keep each panel's relative
/// error near 1e-13. A panel at distance δ from the nearer end carries the
/// layer with weight e^{-3 Re(a) δ}, so its allowed length grows as
/// `LAYER_STEP/|a| · e^{3 Re(a) δ / (2n)}` (geometric grading for a damped
/// string, uniform panels for an oscillating one).
pub const LAYER_STEP: f64 = 0.5;

/// Cap on the node × mode entries of a grid's mode table (memory: 8 bytes
/// each, 64 MB at the cap; the grid has one table, mode-major). Rows past
/// it are generated on the fly ([`TetherGrid::mode_rows`]). With Galerkin's
/// 1200-mode cap the ripple rule ([`TetherGrid::ripple`]) stops at the table
/// (≤ 825 coarse panels, λ_max h ≤ 4.57 ≤ [`RIPPLE_ACCEPT_STEP`]); plain
/// matching above about 1200 modes at an inset its modes do not resolve
/// goes past it (docs/model.md §11.5).
pub const MAX_TABLE_ENTRIES: usize = 8_000_000;

/// The most panels of a grid is the larger of the panels whose full mode
/// table fits [`MAX_TABLE_ENTRIES`] and the smaller of this and the panels
/// whose node × mode work fits [`MAX_WORK_ENTRIES`] (bounds on time, not
/// memory: past the table, the higher mode rows are evaluated on the fly).
/// Plain matching with 2000 modes at an inset its modes do not resolve
/// needs about 1850 panels (λ_max h ≈ 3.4); the end-layer refinement
/// ([`TetherGrid::refined`]) stops here too.
pub const MAX_PANELS: usize = 4096;

/// Node × mode entries one table of a grid past [`MAX_TABLE_ENTRIES`] may
/// cost (each evaluated on the fly once per flow table: about 0.1 s
/// natively per flow, and a Galerkin geometry has 2M + 1 = 19 basis flows).
/// Bounds the end-layer refinement of the many-mode converged series
/// (50 000 modes: at most 125 panels) so that no valid input hangs.
pub const MAX_WORK_ENTRIES: usize = 50_000_000;

/// Mode rows always tabulated (the prepared path reads the first
/// `tether::prepared::LOW_MODES` rows at every drag iteration).
pub const LOW_ROWS: usize = 32;
const _: () = assert!(super::prepared::LOW_MODES <= LOW_ROWS);

/// Largest number of panels for `modes` gap modes (see [`MAX_PANELS`]).
pub fn panel_budget(modes: usize) -> usize {
    let per_panel = modes.max(1) * GAUSS_ORDER;
    (MAX_TABLE_ENTRIES / per_panel).max(MAX_PANELS.min(MAX_WORK_ENTRIES / per_panel))
}

/// Above this many gap modes the grid is graded towards the platform.
pub const GRADED_ABOVE: usize = 48;

/// Largest phase λ_max h (rad) of the highest gap mode across one panel of
/// the default grid above [`GRADED_ABOVE`] modes (error model in
/// [`TetherGrid::new`]).
pub const RIPPLE_STEP: f64 = 12.0;

/// Largest phase λ_max h (rad) across one equal panel of the default grid
/// for up to [`GRADED_ABOVE`] modes.
pub const FEW_MODES_STEP: f64 = 4.0;

/// Fewest equal panels of the default grid.
pub const MIN_PANELS: usize = 16;

/// Smallest λ_N ε (the phase e^{-λ_N ε} of the first omitted gap mode at the
/// tether) for which a gap series counts as converged at the tether and the
/// smooth grid [`TetherGrid::smooth`] is used. Galerkin's default mode count
/// (`fluid::galerkin::wanted_gap_modes`) meets it below its mode cap.
pub const SMOOTH_TAIL_PHASE: f64 = crate::fluid::galerkin::GAP_TAIL_PHASE;

/// Target relative error per panel of the ripple rule ([`TetherGrid::ripple`]).
pub const RIPPLE_TOLERANCE: f64 = 1e-14;

/// Longest ripple step λ_max h (rad) measured within 1e-9 of a dense
/// reference where the ripple is as large as the flow (r ≈ 1: λ_max h = 4.7
/// gave 3e-11..7e-10, see [`TetherGrid::ripple`]). Where the ripple rule's
/// panels would not fit the full mode table, grids whose table-limited step
/// is within this keep the table (cost); longer ones get the rule's panels
/// with the higher mode rows evaluated on the fly.
pub const RIPPLE_ACCEPT_STEP: f64 = 4.6;

/// Equal panels of the smooth grid before the top one is graded.
pub const SMOOTH_COARSE: usize = 2;

impl TetherGrid {
    /// The inset-blind grid for `modes` gap modes on a tether of length ℓ,
    /// independent of the inset (the Solver uses [`TetherGrid::for_inset`];
    /// this one is kept for tests and as the cost reference of
    /// tests/quadrature.rs).
    ///
    /// Error model. The truncated gap flow `U = Σ_{m<N} u_m cos λ_m s`
    /// carries, along the whole tether, a ripple at the highest wavenumbers
    /// λ ≈ λ_max = (N-1)π/ℓ. 8-point Gauss on a panel of length h
    /// integrates `e^{iλs}` with relative error about `2e-18 (λh/2)^16`
    /// while λh/2 < 8 and O(1) beyond (aliasing). With 16 equal panels for
    /// 230 modes (λ_max h ≈ 45, an earlier grid) that aliasing put Rd off
    /// by 2.6e-6..4.7e-6 against a dense reference (base case); with
    /// λ_max h ≤ [`RIPPLE_STEP`] = 12 it is 3e-10 there, but not where the
    /// ripple is as large as the flow ([`TetherGrid::ripple`] sizes the
    /// panels by the ripple's size).
    ///
    /// Grid: up to [`GRADED_ABOVE`] modes, equal panels with λ_max h ≤
    /// [`FEW_MODES_STEP`], at least [`MIN_PANELS`]. Above, equal panels
    /// with λ_max h ≤ [`RIPPLE_STEP`] (16 where that would exceed
    /// [`MAX_TABLE_ENTRIES`] node × mode entries), the top one graded
    /// geometrically towards the platform down to panels of 2ℓ/modes.
    pub fn new(gap_length: f64, modes: usize) -> Self {
        let phase = waves::gap_wavenumber(modes.saturating_sub(1), gap_length) * gap_length;
        if modes <= GRADED_ABOVE {
            let panels = ((phase / FEW_MODES_STEP).ceil() as usize).max(MIN_PANELS);
            Self::with_panels(gap_length, modes, panels)
        } else {
            let budget = MAX_TABLE_ENTRIES / modes.max(1) / GAUSS_ORDER;
            // (Inset-blind: its budget is the full table.)
            let wanted = ((phase / RIPPLE_STEP).ceil() as usize).max(MIN_PANELS);
            // Beyond the budget (plain matching above ~1950 modes) the rule
            // cannot be met: the ripple stays aliased whatever the panel
            // count, so take the fewest panels.
            let coarse = if wanted + 8 <= budget { wanted } else { MIN_PANELS };
            Self::graded(gap_length, modes, coarse, 2.0 * gap_length / modes as f64)
        }
    }

    /// The grid for a gap flow of `modes` modes evaluated at a tether at
    /// inset ε = `inset` (m) from the wall: [`TetherGrid::smooth`] where the
    /// series has converged at the tether (λ_N ε ≥ [`SMOOTH_TAIL_PHASE`]:
    /// the omitted modes carry e^{-λ_m ε} ≤ 2e-9), else the ripple-resolving
    /// [`TetherGrid::new`] (plain matching's truncated series; Galerkin at
    /// the mode cap).
    pub fn for_inset(gap_length: f64, modes: usize, inset: f64) -> Self {
        if Self::converged_at(gap_length, modes, inset) {
            Self::smooth(gap_length, modes, inset)
        } else {
            Self::ripple(gap_length, modes, inset)
        }
    }

    /// Grid for a truncated gap series at inset ε (m): equal panels short
    /// enough for the truncation ripple, the top one graded down to 2ℓ/N.
    ///
    /// Error model. The ripple at λ ≤ λ_max = (N-1)π/ℓ has relative size
    /// r ≈ e^{-λ_max ε} at the tether (up to 1 when the modes do not resolve
    /// the inset: Galerkin at its 1200-mode cap, plain matching at a small
    /// inset). 8-point Gauss errs by about 2e-18 (κh/2)^16 on e^{iκs}, and
    /// |V|³, |V|² carry the ripple linearly, so the panel phase is
    /// λ_max h ≤ 2 (τ/(2e-18 r))^{1/16} with τ = [`RIPPLE_TOLERANCE`]
    /// (3.41 at r = 1, 5.9 at r = 2e-4), at most [`FEW_MODES_STEP`]
    /// (≤ 48 modes) or [`RIPPLE_STEP`]. Calibration (r ≈ 1, Galerkin at
    /// 1200 modes, ε = 1e-3 b; relative residual of Rd in a dense map):
    /// λ_max h = 9.2 → 3e-8..8e-7, 6.3 → 1e-9..4e-9, 4.7 → 3e-11..7e-10,
    /// 3.4 → 1e-13..4e-13 (the quadratic term at 2λ_max matters less than
    /// its bound: the ripple is largest near the top, where the graded
    /// panels are short); plain N = 100 at ε = 0.02 m (r = 0.7): 7.9e-10
    /// at τ = 1e-12 (λ_max h = 4.7); plain N = 43 on a 599 m tether (r = 0.95):
    /// 2.2e-9 at τ = 1e-13 (λ_max h = 3.9), hence τ = 1e-14. At most
    /// [`MAX_TABLE_ENTRIES`] node × mode entries: Galerkin at its
    /// 1200-mode cap with r ≈ 1 gets λ_max h = 4.57 (≤ 3.5e-10 measured);
    /// plain matching with more than 1200 modes at r ≈ 1 would get
    /// λ_max h = 12.8 from the table alone (N = 2000, ε = 1e-3 b: 3e-6
    /// measured), so past [`RIPPLE_ACCEPT_STEP`] it gets the rule's panels,
    /// up to [`MAX_PANELS`], with the mode rows past the table evaluated on
    /// the fly ([`TetherGrid::mode_rows`]).
    pub fn ripple(gap_length: f64, modes: usize, inset: f64) -> Self {
        let phase = waves::gap_wavenumber(modes.saturating_sub(1), gap_length) * gap_length;
        let r = if inset.is_finite() && inset > 0.0 { (-phase / gap_length * inset).exp() } else { 1.0 };
        let linear = 2.0 * (RIPPLE_TOLERANCE / (2e-18 * r)).powf(1.0 / 16.0);
        let cap = if modes <= GRADED_ABOVE { FEW_MODES_STEP } else { RIPPLE_STEP };
        let step = linear.min(cap);
        let wanted = ((phase / step).ceil() as usize).max(MIN_PANELS);
        // The rule's panels while the full mode table holds them; past the
        // table, stop at it where its step is still within RIPPLE_ACCEPT_STEP
        // (Galerkin at its 1200-mode cap), else go on with the higher rows
        // evaluated on the fly (plain matching above ~1200 modes).
        let table = (MAX_TABLE_ENTRIES / modes.max(1) / GAUSS_ORDER).saturating_sub(8).max(MIN_PANELS);
        let panels = if wanted <= table {
            wanted
        } else if phase / table as f64 <= RIPPLE_ACCEPT_STEP {
            table
        } else {
            wanted.min(panel_budget(modes).saturating_sub(8))
        };
        Self::graded(gap_length, modes, panels, 2.0 * gap_length / modes.max(1) as f64)
    }

    /// Whether `modes` gap modes have converged at inset ε (see
    /// [`TetherGrid::for_inset`]).
    pub fn converged_at(gap_length: f64, modes: usize, inset: f64) -> bool {
        inset.is_finite() && inset > 0.0 && waves::gap_wavenumber(modes, gap_length) * inset >= SMOOTH_TAIL_PHASE
    }

    /// Grid for a converged gap flow at inset ε (m): the flow is analytic
    /// along the tether except at the platform's corner, a distance ε from
    /// the top node, so [`SMOOTH_COARSE`] equal panels with the top one
    /// halved geometrically down to panels of ≤ ε (each panel at least its
    /// own length from the corner: 8-point Gauss then errs by about ρ^{-16}
    /// with ρ ≥ 5.8, ≈ 2e-12 of the panel's share).
    pub fn smooth(gap_length: f64, modes: usize, inset: f64) -> Self {
        let mut g = Self::graded(gap_length, modes, SMOOTH_COARSE, inset.min(gap_length));
        g.smooth_inset = Some(inset);
        g
    }

    /// Whether this grid is the one [`TetherGrid::for_inset`] builds for
    /// these arguments (for caches).
    pub fn fits(&self, gap_length: f64, modes: usize, inset: f64) -> bool {
        self.length == gap_length
            && self.modes == modes
            && if Self::converged_at(gap_length, modes, inset) { self.smooth_inset == Some(inset) } else { self.smooth_inset.is_none() }
    }

    /// Equal panels (used by convergence tests).
    pub fn with_panels(gap_length: f64, modes: usize, panels: usize) -> Self {
        let h = gap_length / panels as f64;
        let list = (0..panels).map(|p| (p as f64 * h, 0)).collect();
        Self::build(gap_length, modes, list, vec![h])
    }

    /// `coarse` equal panels, the top one split into panels of halving
    /// length H/2, H/4, …, H/2^K, H/2^K with H/2^K ≤ `finest`.
    pub fn graded(gap_length: f64, modes: usize, coarse: usize, finest: f64) -> Self {
        let h = gap_length / coarse as f64;
        let mut k = 0usize;
        while h / 2f64.powi(k as i32) > finest && k < 40 {
            k += 1;
        }
        let mut level_length = vec![h];
        let mut list: Vec<(f64, usize)> = (0..coarse - 1).map(|p| (p as f64 * h, 0)).collect();
        let mut start = (coarse - 1) as f64 * h;
        for lev in 1..=k {
            let len = h / 2f64.powi(lev as i32);
            level_length.push(len);
            list.push((start, lev));
            start += len;
        }
        if k > 0 {
            list.push((start, k));
        } else {
            list.push((start, 0));
        }
        Self::build(gap_length, modes, list, level_length)
    }

    fn build(gap_length: f64, modes: usize, panels: Vec<(f64, usize)>, level_length: Vec<f64>) -> Self {
        let (gx, gw) = gauss_legendre(GAUSS_ORDER);
        let fractions: Vec<f64> = gx.iter().map(|x| 0.5 * (x + 1.0)).collect();
        let mut s = Vec::with_capacity(panels.len() * GAUSS_ORDER);
        let mut weights = Vec::with_capacity(panels.len() * GAUSS_ORDER);
        for &(a, lev) in &panels {
            let len = level_length[lev];
            for (f, wi) in fractions.iter().zip(&gw) {
                s.push(a + f * len);
                weights.push(0.5 * len * wi);
            }
        }
        let rows = modes.min((MAX_TABLE_ENTRIES / s.len().max(1)).max(LOW_ROWS));
        let cos_by_mode = super::rows::cos_table(&s, gap_length, rows);
        TetherGrid { s, weights, modes, length: gap_length, panels, level_length, fractions, cos_by_mode, smooth_inset: None }
    }

    /// Largest panel length allowed at distance `dist` (m) from the nearer
    /// end for the homogeneous string solution with wavenumber `a` (see
    /// [`LAYER_STEP`]).
    fn layer_allowed(a: num_complex::Complex64, dist: f64) -> f64 {
        let na = a.norm();
        if na == 0.0 {
            return f64::INFINITY;
        }
        let growth = (3.0 * a.re.max(0.0) / (2.0 * GAUSS_ORDER as f64)) * dist;
        LAYER_STEP / na * growth.min(700.0).exp()
    }

    /// Whether every panel is short enough for the end layers
    /// `e^{-a s}`, `e^{-a(ℓ-s)}` of wavenumber `a` (the error model of
    /// [`LAYER_STEP`]).
    pub fn resolves(&self, a: num_complex::Complex64) -> bool {
        if self.level_length.iter().copied().fold(0.0, f64::max) * a.norm() <= LAYER_STEP {
            return true;
        }
        self.panels.iter().all(|&(start, lev)| {
            let len = self.level_length[lev];
            let dist = start.min(self.length - start - len).max(0.0);
            len <= Self::layer_allowed(a, dist) * (1.0 + 1e-12)
        })
    }

    /// This grid with its panels bisected until they resolve the end layers
    /// of wavenumber `a` ([`TetherGrid::resolves`]), at most
    /// [`MAX_TABLE_ENTRIES`] node × mode entries.
    pub fn refined(&self, a: num_complex::Complex64) -> TetherGrid {
        self.refined_for(&[a])
    }

    /// [`TetherGrid::refined`] for several wavenumbers at once (a panel is
    /// bisected while it fails any of them; one build of the grid).
    pub fn refined_for(&self, wavenumbers: &[num_complex::Complex64]) -> TetherGrid {
        let (panels, level_length) = self.refined_panels(wavenumbers);
        self.with_layout(panels, level_length)
    }

    /// The panels and level lengths of [`TetherGrid::refined_for`], without
    /// building its nodes and table (to tell whether a grid built before
    /// is the same, [`TetherGrid::has_layout`]).
    pub fn refined_panels(&self, wavenumbers: &[num_complex::Complex64]) -> (Vec<(f64, usize)>, Vec<f64>) {
        let mut level_length = self.level_length.clone();
        let mut panels = Vec::new();
        let budget = panel_budget(self.modes).max(self.panels.len());
        let mut stack: Vec<(f64, usize)> = self.panels.iter().rev().copied().collect();
        while let Some((start, lev)) = stack.pop() {
            let len = level_length[lev];
            let dist = start.min(self.length - start - len).max(0.0);
            if wavenumbers.iter().any(|&a| len > Self::layer_allowed(a, dist)) && lev < 60 && panels.len() + stack.len() + 2 <= budget {
                if level_length.len() <= lev + 1 {
                    level_length.push(level_length[lev] * 0.5);
                }
                stack.push((start + 0.5 * len, lev + 1));
                stack.push((start, lev + 1));
            } else {
                panels.push((start, lev));
            }
        }
        (panels, level_length)
    }

    /// This grid's length, modes and inset on the given panels.
    pub fn with_layout(&self, panels: Vec<(f64, usize)>, level_length: Vec<f64>) -> TetherGrid {
        let mut g = Self::build(self.length, self.modes, panels, level_length);
        g.smooth_inset = self.smooth_inset;
        g
    }

    /// Whether `self` is what [`TetherGrid::with_layout`] of `base` on these
    /// panels builds (the same nodes, weights and table).
    pub fn has_layout(&self, base: &TetherGrid, panels: &[(f64, usize)], level_length: &[f64]) -> bool {
        self.length == base.length && self.modes == base.modes && self.smooth_inset == base.smooth_inset && self.panels == panels && self.level_length == level_length
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// True when the grid has no nodes.
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// Calls `f(q, e^{-a s_q}, e^{-a(ℓ - s_q)})` for every node q in order,
    /// with one exponential per level and per offset of the lower half (the
    /// mirrored offsets by division) and products along the panels
    /// (|·| ≤ 1 for Re a ≥ 0); no allocation for up to 16 levels.
    #[inline]
    pub fn for_each_node(&self, a: num_complex::Complex64, mut f: impl FnMut(usize, num_complex::Complex64, num_complex::Complex64)) {
        use num_complex::Complex64 as C64;
        const NF: usize = GAUSS_ORDER;
        const STACK_LEVELS: usize = 16;
        let levels = self.level_length.len();
        let zero = C64::new(0.0, 0.0);
        let mut local_stack = [zero; NF * STACK_LEVELS];
        let mut step_stack = [zero; STACK_LEVELS];
        let mut local_heap = Vec::new();
        let mut step_heap = Vec::new();
        let (local, step): (&mut [C64], &mut [C64]) = if levels <= STACK_LEVELS {
            (&mut local_stack[..NF * levels], &mut step_stack[..levels])
        } else {
            local_heap.resize(NF * levels, zero);
            step_heap.resize(levels, zero);
            (&mut local_heap, &mut step_heap)
        };
        for (lev, &len) in self.level_length.iter().enumerate() {
            let whole = (-a * len).exp();
            step[lev] = whole;
            // The offsets are symmetric (f_{n-1-i} = 1 - f_i): the upper half
            // as e^{-a len}/e^{-a f_i len}, one division instead of an
            // exponential, while neither underflows (Re(a) len ≤ 600).
            let mirror = a.re * len <= 600.0;
            for i in 0..NF.div_ceil(2) {
                let lower = (-a * (self.fractions[i] * len)).exp();
                local[lev * NF + i] = lower;
                let j = NF - 1 - i;
                if j != i {
                    local[lev * NF + j] = if mirror { whole / lower } else { (-a * (self.fractions[j] * len)).exp() };
                }
            }
        }
        let e_l = (-a * self.length).exp();
        // e^{-aℓ}/e^{-a end} is 0/0 once |e^{-a end}|² underflows (a stiff string
        // on a long tether): then e^{-a(ℓ - end)} is taken directly per panel.
        let direct_top = a.re * self.length > 300.0;
        let mut base = C64::new(1.0, 0.0); // e^{-a start}
        for (p, &(start, lev)) in self.panels.iter().enumerate() {
            let end = base * step[lev]; // e^{-a end}
            // e^{-a(ℓ - end)}
            let top = if direct_top { (-a * (self.length - start - self.level_length[lev]).max(0.0)).exp() } else { e_l / end };
            let loc = &local[lev * NF..(lev + 1) * NF];
            for i in 0..NF {
                // ℓ - s = (ℓ - end) + (1 - f_i) len, and 1 - f_i = f_{NF-1-i}.
                f(p * NF + i, base * loc[i], top * loc[NF - 1 - i]);
            }
            base = end;
        }
    }

    /// `(e^{-a s_q}, e^{-a(ℓ - s_q)})` at every node (see
    /// [`TetherGrid::for_each_node`]).
    pub fn decays(&self, a: num_complex::Complex64) -> (Vec<num_complex::Complex64>, Vec<num_complex::Complex64>) {
        let mut x = Vec::with_capacity(self.len());
        let mut y = Vec::with_capacity(self.len());
        self.for_each_node(a, |_, xq, yq| {
            x.push(xq);
            y.push(yq);
        });
        (x, y)
    }
}
