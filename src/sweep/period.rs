//! The solution at one period of a [`Solver`]'s cached sweep: the tether
//! tables the sweep's periods are solved on ([`Solver::prepare_tables`]),
//! the curve's step at one period ([`Solver::solve_period`]), and the one
//! helper that profiles and fields take their response from
//! ([`Solver::solution_at`]), so theirs is the curve's by construction.

use super::{Solver, TABLE_CACHE_F64};
use crate::fluid::FluidSolution;
use crate::params::{validate_periods, Dynamics, Geometry, ParamError};
use crate::platform::{respond, respond_with, DynamicSetup, PointResponse, Reuse};
use crate::tether::tables::{combine_tables, table_len, tether_tables, BasisTables, PreparedTethers};
use crate::tether::TetherGrid;

/// Where [`Solver::solve_period`] takes each period's tether tables from
/// ([`Solver::prepare_tables`]).
pub(super) struct TablePlan {
    /// Gap modes of the whole solutions.
    modes: usize,
    /// The tethers' inset (m).
    inset: f64,
    /// Interpolated sweep past the cache: combine the nodes' tables per period.
    on_the_fly: bool,
    /// Exact sweep past the cache: each period's tables from the basis
    /// tables (or tabulated directly when `Some(None)`).
    fly_basis: Option<Option<BasisTables>>,
}

impl Solver {
    /// Readies the cached sweep for `dynamics` (inputs validated, fluid
    /// cached for `geometry`): the gap modes its inset wants, a grid that
    /// fits them, and the tether tables of every period (or how to build
    /// them on the fly past [`TABLE_CACHE_F64`]).
    pub(super) fn prepare_tables(&mut self, geometry: &Geometry, dynamics: &Dynamics) -> TablePlan {
        // Interpolated Galerkin solutions carry their combined interface
        // coefficients (a gap source), so they take the exact path below:
        // tables from the basis tables.
        let node_tables = self.fit.is_some() && self.fluid[0].gap_source.is_none();
        self.extend_gap_modes(dynamics.inset, node_tables);
        let modes = self.fluid[0].gap_modes();
        if !self.grid.as_ref().is_some_and(|g| g.fits(geometry.gap(), modes, dynamics.inset)) {
            self.grid = Some(TetherGrid::for_inset(geometry.gap(), modes, dynamics.inset));
            self.prepared.clear();
            self.node_prepared.clear();
        }
        let grid = self.grid.as_ref().expect("grid built above");
        let mut plan = TablePlan { modes, inset: dynamics.inset, on_the_fly: false, fly_basis: None };
        if let (Some(fit), true) = (&self.fit, node_tables) {
            // Interpolated sweeps: tables at the nodes, combined per period
            // (and cached while they fit in TABLE_CACHE_F64).
            if self.prepared_inset != Some(dynamics.inset) || self.node_prepared.len() != fit.nodes.len() {
                self.node_prepared = tether_tables(&fit.nodes, dynamics.inset, grid);
                self.prepared.clear();
                self.prepared_inset = Some(dynamics.inset);
            }
            plan.on_the_fly = table_len(&self.node_prepared[0]) * self.fluid.len() > TABLE_CACHE_F64;
            if !plan.on_the_fly && self.prepared.len() != self.fluid.len() {
                self.prepared = self.weights.iter().map(|w| combine_tables(&self.node_prepared, w)).collect();
            }
        } else if self.prepared_inset != Some(dynamics.inset) || self.prepared.len() != self.fluid.len() {
            // Galerkin: tables of the basis flows once, combined per period
            // (the same tables to rounding: they are linear in the flow).
            // Past TABLE_CACHE_F64 for the whole sweep (long sweeps on fine
            // grids: a capped-mode grid has up to ~6600 nodes, ~2 MB of
            // tables per period) no per-period table is kept: each period's
            // is built from the basis (or directly) in the loop below.
            self.prepared.clear();
            self.prepared_inset = None;
            let basis = self.fluid.first().and_then(|f| BasisTables::new(f, dynamics.inset, grid));
            let tables_of = |f: &FluidSolution| basis.as_ref().and_then(|t| t.tethers(f)).unwrap_or_else(|| PreparedTethers::new(f, dynamics.inset, grid));
            let first = tables_of(&self.fluid[0]);
            if table_len(&first) * self.fluid.len() > TABLE_CACHE_F64 {
                plan.fly_basis = Some(basis);
            } else {
                self.prepared = std::iter::once(first).chain(self.fluid[1..].iter().map(tables_of)).collect();
                self.prepared_inset = Some(dynamics.inset);
            }
        }
        plan
    }

    /// Extends the cached solutions to the gap modes the inset wants.
    /// Galerkin (exact or interpolated): the solutions stay lean; the
    /// first one holds the wanted modes (the basis tables and the grid are
    /// sized by it), the others are extended only where a solve needs the
    /// whole flow ([`Reuse::modes`]).
    fn extend_gap_modes(&mut self, inset: f64, node_tables: bool) {
        let lean = self.fluid[0].gap_source.is_some();
        if let (Some(fit), true) = (&mut self.fit, node_tables) {
            // Extend the nodes, then interpolate again (the weights stay).
            let wanted = fit.nodes[0].wanted_gap_modes(inset);
            if fit.nodes[0].gap_modes() != wanted {
                for f in fit.nodes.iter_mut() {
                    f.ensure_gap_modes(wanted);
                }
                self.fluid = self.fluid.iter().zip(&self.weights).map(|(f, w)| crate::fluid::interp::combine(&fit.nodes, w, f.period, f.omega)).collect();
                self.prepared.clear();
                self.node_prepared.clear();
            }
        } else if lean {
            let wanted = self.fluid[0].wanted_gap_modes(inset);
            self.fluid[0].ensure_gap_modes(wanted);
            self.full_modes = wanted;
        } else {
            let wanted = self.fluid[0].wanted_gap_modes(inset);
            for f in self.fluid.iter_mut() {
                f.ensure_gap_modes(wanted);
            }
        }
    }

    /// The solution at the cached period `i` ([`Solver::prepare_tables`]
    /// done for `setup`): the curve's step, on the period's tether tables,
    /// warm-started from the earlier curves' Rd (extrapolated along the
    /// inputs' line when they move on one, a dragged slider) with the drag
    /// map's Jacobian estimate.
    pub(super) fn solve_period(&self, i: usize, setup: &DynamicSetup, plan: &TablePlan) -> PointResponse {
        let f = &self.fluid[i];
        let grid = self.grid.as_ref().expect("prepare_tables builds the grid");
        let fly;
        let tables = if plan.on_the_fly {
            fly = combine_tables(&self.node_prepared, &self.weights[i]);
            &fly
        } else if let Some(basis) = &plan.fly_basis {
            fly = basis.as_ref().and_then(|t| t.tethers(f)).unwrap_or_else(|| PreparedTethers::new(f, plan.inset, grid));
            &fly
        } else {
            &self.prepared[i]
        };
        let warm = &self.warm[i];
        respond_with(f, setup, grid, Reuse { tables: Some(tables), modes: Some(plan.modes), start: warm.predict(&setup.dynamics), jacobian: warm.jacobian, ..Reuse::default() })
    }

    /// The solution at `period` for these inputs, and the exact fluid
    /// solution there with the gap modes the inset wants (for profiles and
    /// fields): at a period of the cached sweep the last curve's response
    /// when it was for the same inputs (so it is the curve's by
    /// construction), else the curve's step there ([`Solver::solve_period`]);
    /// off the sweep, one period solved from scratch, the cache left intact.
    /// An interpolated period's fluid is solved exactly (its near field needs
    /// the solver's outer amplitudes).
    pub(crate) fn solution_at(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64], period: f64) -> Result<(FluidSolution, PointResponse), ParamError> {
        geometry.validate()?;
        dynamics.validate(geometry)?;
        validate_periods(periods)?;
        validate_periods(&[period])?;
        let setup = DynamicSetup::new(geometry, dynamics);
        let Some(i) = periods.iter().position(|&t| t == period) else {
            self.fluid_solves += 1;
            let mut fluid = self.planner.problem(geometry).solve(period);
            fluid.ensure_gap_modes(fluid.wanted_gap_modes(dynamics.inset));
            let grid = TetherGrid::for_inset(geometry.gap(), fluid.gap_modes(), dynamics.inset);
            let p = respond(&fluid, &setup, &grid, None);
            return Ok((fluid, p));
        };
        self.fluid_lean(geometry, periods)?;
        let p = match (&self.last_inputs, self.last.get(i)) {
            (Some(inputs), Some(p)) if *inputs == (*geometry, *dynamics) => p.clone(),
            _ => {
                let plan = self.prepare_tables(geometry, dynamics);
                self.solve_period(i, &setup, &plan)
            }
        };
        let mut fluid = match self.exact_cached(i) {
            Some(f) => f,
            None => {
                self.fluid_solves += 1;
                self.planner.problem(geometry).solve(period)
            }
        };
        fluid.ensure_gap_modes(fluid.wanted_gap_modes(dynamics.inset));
        Ok((fluid, p))
    }
}
