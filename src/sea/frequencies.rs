//! The sea state's fluid and tether tables at any frequency, on the curve's
//! machinery: the fluid planner's wide-range frequency fit
//! ([`crate::fluid::FluidPlanner::spectral_fit`], checked rational fits on
//! panels of ln k, lean node solutions) and the curve's tether tables (the
//! Galerkin basis tables combined per frequency; for plain matching, the
//! tables of the fit's nodes combined with the interpolation weights).
//!
//! The fluid range is [ω_floor, ω_b]: ω_floor below the support of the
//! Pierson–Moskowitz spectrum at the longest accepted Tp ([`TP_MAX`]), ω_b
//! with k_b d = 24, its period clamped to [0.3, 1] s ([`fluid_cutoff`]).
//! The fit depends on the geometry only, so a sea-state, mass or tether
//! move solves no fluid problem; the tables ([`SeaTables`], kept with the
//! planner's fit) depend on the inset and the tether grid too. A frequency
//! whose panel failed its check, or where the rational's Lebesgue sum
//! passes [`FrequencyFit::MAX_LEBESGUE`], is solved exactly (once: the
//! planner keeps it). The gap series holds the modes a tether at the inset
//! needs ([`FluidSolution::wanted_gap_modes`], up to
//! `fluid::galerkin::MAX_CONVERGED_GAP_MODES`): the tables make a drag
//! evaluation cost nodes × (16 + 4) whatever the mode count.
//!
//! Failure modes: none beyond the fit's (a panel that fails is solved
//! exactly); the per-frequency table cache stops growing past
//! [`TABLE_CACHE_F64`] (tables are then rebuilt when asked again).

use crate::fluid::interp::{combine, FrequencyFit, InterpOptions};
use crate::fluid::{FluidSolution, SpectralEntry};
use crate::params::{FluidMethod, Geometry};
use crate::platform::PreparedTethers;
use crate::tether::tables::{combine_tables, table_len, BasisTables};
use crate::tether::TetherGrid;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

/// Longest accepted peak period Tp (s) (the `tp` row of [`crate::inputs::SEA_FIELDS`]).
pub use crate::inputs::TP_MAX;

/// Largest number of f64 the per-frequency tables of one sea geometry hold (64 MB).
pub const TABLE_CACHE_F64: usize = 8_000_000;

/// Upper end of the fluid range for `geometry`: ω_b with k_b d = 24, the
/// period clamped to [0.3, 1] s (rad/s).
pub fn fluid_cutoff(geometry: &Geometry) -> f64 {
    let k = 24.0 / geometry.draft;
    let omega = crate::waves::omega_of_k(k, geometry.depth, geometry.gravity);
    let t = (2.0 * PI / omega).clamp(0.3, 1.0);
    2.0 * PI / t
}

/// Lower end of the fluid range under gravity g (m/s²): below the support
/// of the Pierson–Moskowitz spectrum at [`TP_MAX`] (rad/s).
pub fn fluid_floor(gravity: f64) -> f64 {
    let pm = super::WaveSpectrum::Jonswap(super::Jonswap { alpha: 1.0, omega_p: 2.0 * PI / TP_MAX, gamma: 1.0, gravity });
    0.9 * pm.support().0
}

/// The fit's settings for the sea: the curve's defaults; plain matching's
/// gap flows enter the drag directly and are smooth, so they are fitted to
/// 1e-8 like the forces (module header of [`crate::fluid::interp`]).
pub fn fit_options(geometry: &Geometry) -> InterpOptions {
    match geometry.method {
        FluidMethod::Plain => InterpOptions { tol: 1e-10, gap_tol: 1e-10, ..InterpOptions::default() },
        FluidMethod::Galerkin { .. } => InterpOptions::default(),
    }
}

/// The fluid and tether tables at one frequency.
#[derive(Debug)]
pub struct SeaPoint {
    /// The lean (interpolated or exact) fluid solution.
    pub fluid: FluidSolution,
    /// Its tether tables on the sea's grid (16 exact modes).
    pub tables: PreparedTethers,
    /// Tables with more exact modes, for strings whose wavenumber the
    /// 16-mode expansion does not reach (built from the whole solution).
    wide: Mutex<Option<Arc<PreparedTethers>>>,
}

impl SeaPoint {
    fn new(fluid: FluidSolution, tables: PreparedTethers) -> Self {
        SeaPoint { fluid, tables, wide: Mutex::new(None) }
    }

    /// Tables with at least `low` exact modes on the grid of `source`
    /// (kept: the largest asked for so far): from its basis tables with
    /// `low` exact modes (Galerkin), else from the whole solution.
    pub fn tables_with_low_modes(&self, source: &SeaTables, low: usize) -> Arc<PreparedTethers> {
        let mut wide = self.wide.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(t) = wide.as_ref().filter(|t| t.flows[0][0].low.len() >= low.min(source.modes)) {
            return t.clone();
        }
        let t = Arc::new(match source.basis_with_low_modes(low).and_then(|b| b.tethers(&self.fluid)) {
            Some(t) => t,
            None => {
                let mut full = self.fluid.clone();
                full.ensure_gap_modes(source.modes);
                PreparedTethers::with_low_modes(&full, source.inset, &source.grid, low)
            }
        });
        *wide = Some(t.clone());
        t
    }
}

/// What the sea derives from the planner's fit for one inset and tether
/// grid: the tables' sources and the per-frequency points (keyed by ω bits).
pub struct SeaTables {
    /// The inset ε (m) and the grid the tables are built on.
    pub inset: f64,
    /// The grid.
    pub grid: TetherGrid,
    /// Gap modes of the tables (what a tether at ε needs).
    pub modes: usize,
    /// Galerkin: the basis tables of the geometry.
    basis: Option<BasisTables>,
    /// Galerkin: basis tables with more exact modes, by their count, and
    /// the solution they are built from (every wanted gap mode).
    wide_basis: Mutex<HashMap<usize, Arc<BasisTables>>>,
    first: FluidSolution,
    /// Plain: the tables of each panel's nodes (built when first needed).
    node_tables: HashMap<usize, Vec<PreparedTethers>>,
    points: HashMap<u64, Arc<SeaPoint>>,
    held_f64: usize,
}

impl SeaTables {
    /// Empty tables for `inset` on the grid of the wanted gap modes (or
    /// `grid` when given: a grid refined for the strings' end layers).
    /// `modes`: the gap modes of the tables (None: what a tether at the
    /// inset needs, [`wanted_modes`]).
    pub fn new(entry: &SpectralEntry, inset: f64, grid: Option<TetherGrid>, modes: Option<usize>) -> Self {
        let mut first = entry.fit.nodes(0)[0].clone();
        first.ensure_gap_modes(modes.unwrap_or_else(|| wanted_modes(entry, inset)));
        let modes = first.gap_modes();
        let gap = entry.geometry.gap();
        let grid = grid.unwrap_or_else(|| TetherGrid::for_inset(gap, modes, inset));
        let basis = BasisTables::new(&first, inset, &grid);
        SeaTables { inset, grid, modes, basis, wide_basis: Mutex::new(HashMap::new()), first, node_tables: HashMap::new(), points: HashMap::new(), held_f64: 0 }
    }

    /// The basis tables with `low` exact modes (Galerkin; None for plain).
    fn basis_with_low_modes(&self, low: usize) -> Option<Arc<BasisTables>> {
        self.basis.as_ref()?;
        let mut wide = self.wide_basis.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(b) = wide.get(&low) {
            return Some(b.clone());
        }
        let b = Arc::new(BasisTables::with_low_modes(&self.first, self.inset, &self.grid, low)?);
        wide.insert(low, b.clone());
        Some(b)
    }

    /// Whether these tables are for `inset` (and, if given, `grid`).
    pub fn fits(&self, inset: f64, grid: Option<&TetherGrid>) -> bool {
        self.inset == inset && grid.is_none_or(|g| g.s == self.grid.s && g.modes == self.grid.modes)
    }

    /// F_exc/ρw and F_rad/ρw at ω (interpolated where the fit holds, else
    /// from the exact solution), for the no-drag response.
    pub fn forces(&self, entry: &mut SpectralEntry, omega: f64, solves: &mut u64) -> (num_complex::Complex64, num_complex::Complex64) {
        if let Some(p) = self.points.get(&omega.to_bits()) {
            return (p.fluid.excitation, p.fluid.radiation);
        }
        match interpolation(entry, omega) {
            Some((p, w)) => {
                let nodes = entry.fit.nodes(p);
                w.iter().fold(Default::default(), |(e, r): (num_complex::Complex64, num_complex::Complex64), &(j, c)| (e + nodes[j].excitation * c, r + nodes[j].radiation * c))
            }
            None => {
                let f = entry.exact_at(omega, solves);
                (f.excitation, f.radiation)
            }
        }
    }

    /// The fluid and tables at ω (built once, while the cache has room).
    pub fn point(&mut self, entry: &mut SpectralEntry, omega: f64, solves: &mut u64) -> Arc<SeaPoint> {
        if let Some(p) = self.points.get(&omega.to_bits()) {
            return p.clone();
        }
        let point = Arc::new(match interpolation(entry, omega) {
            Some((p, w)) => {
                let fluid = combine(entry.fit.nodes(p), &w, 2.0 * PI / omega, omega);
                let tables = match self.basis.as_ref().and_then(|b| b.tethers(&fluid)) {
                    Some(t) => t,
                    None => {
                        let (inset, grid) = (self.inset, &self.grid);
                        let nodes = self.node_tables.entry(p).or_insert_with(|| entry.fit.nodes(p).iter().map(|f| PreparedTethers::new(f, inset, grid)).collect());
                        combine_tables(nodes, &w)
                    }
                };
                SeaPoint::new(fluid, tables)
            }
            None => {
                let fluid = entry.exact_at(omega, solves).clone();
                let tables = self.basis.as_ref().and_then(|b| b.tethers(&fluid)).unwrap_or_else(|| PreparedTethers::new(&fluid, self.inset, &self.grid));
                SeaPoint::new(fluid, tables)
            }
        });
        let len = table_len(&point.tables);
        if self.held_f64 + len <= TABLE_CACHE_F64 {
            self.held_f64 += len;
            self.points.insert(omega.to_bits(), point.clone());
        }
        point
    }
}

/// The gap modes a tether at `inset` needs in this entry's geometry
/// (plain matching: its N).
pub fn wanted_modes(entry: &SpectralEntry, inset: f64) -> usize {
    let first = &entry.fit.nodes(0)[0];
    if first.gap_source.is_some() { first.wanted_gap_modes(inset) } else { first.gap_modes() }
}

/// The panel and weights of ω when the fit holds there (its panel passed
/// its check and the Lebesgue sum is below the bound), else None.
pub(crate) fn interpolation(entry: &SpectralEntry, omega: f64) -> Option<(usize, Vec<(usize, f64)>)> {
    if !entry.fit.covers(omega) {
        return None;
    }
    let (p, w, lebesgue) = entry.fit.weights(omega);
    (entry.fit.panel_converged(p) && lebesgue <= FrequencyFit::MAX_LEBESGUE).then_some((p, w))
}

