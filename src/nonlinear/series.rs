//! One period of the exact and the Lorentz motion in time (`tlp nonlinear
//! --period T --series`, the page's time plots): ζ(t), the drag force at
//! the top, mid-length and anchor of tether 1, and V at tether 1's nodes.
//!
//! Units: t in s over [0, T), ζ in m, forces in N/m, V in m/s; time factor
//! e^{-inσt}, so a harmonic c contributes Re(c e^{-inσt}). The Lorentz
//! drag force is the linear ρw D σ Rd_1 V_L(t); the exact one is
//! ½ρw D Cd |V|V of the harmonic balance to K. Failure modes: as
//! [`Solver::balance_at`] (a resonance is an error naming `period`).

use super::{synthesize, PeriodBalance};
use crate::params::{Dynamics, Geometry, ParamError};
use crate::sweep::Solver;
use num_complex::Complex64 as C64;
use serde::Serialize;
use std::f64::consts::PI;

/// Time samples of one period in the series.
pub const SERIES_SAMPLES: usize = 64;

/// The drag force on tether 1 at one height over one period.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct DragSeries {
    /// z (m).
    pub z: f64,
    /// Exact ½ρw D Cd |V|V (N/m).
    pub exact: Vec<f64>,
    /// Lorentz ρw D σ Rd_1 V (N/m).
    pub lorentz: Vec<f64>,
}

/// V at tether 1's drag nodes over one period.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct NodeSeries {
    /// Node heights z (m), bottom to top.
    pub z: Vec<f64>,
    /// Exact V(t) per node (m/s).
    pub exact: Vec<Vec<f64>>,
    /// Lorentz V(t) per node (m/s).
    pub lorentz: Vec<Vec<f64>>,
}

/// `tlp nonlinear --period T --series`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct NonlinearSeries {
    /// T (s).
    pub period: f64,
    /// K.
    pub harmonics_used: usize,
    /// Whether the balance converged.
    pub converged: bool,
    /// Times (s).
    pub t: Vec<f64>,
    /// ζ(t), exact (m).
    pub surge_exact: Vec<f64>,
    /// ζ(t), Lorentz (m).
    pub surge_lorentz: Vec<f64>,
    /// The drag force at the top, mid-length and anchor of tether 1.
    pub drag: Vec<DragSeries>,
    /// V at tether 1's nodes.
    pub nodes: NodeSeries,
}

fn over_period(c: &[C64]) -> Vec<f64> {
    (0..SERIES_SAMPLES).map(|i| synthesize(c, 2.0 * PI * i as f64 / SERIES_SAMPLES as f64)).collect()
}

impl PeriodBalance {
    /// The series of this balance at `period` (s).
    pub fn series(&self, period: f64, harmonics: usize) -> NonlinearSeries {
        let b = &self.full;
        let kappa = self.kappa();
        let first = &self.operators[0];
        let drag_lorentz = first.tethers[0].reference_drag;
        let (h, l) = (self.setup.geometry.depth, self.grid.length);
        let amp = self.setup.dynamics.amplitude;
        let zero_loads = vec![C64::new(0.0, 0.0); first.velocity_free.len()];
        let drag = [l, 0.5 * l, 0.0]
            .iter()
            .map(|&s| {
                let exact = over_period(&self.velocity_at(b, 0, s)).iter().map(|v| kappa * v.abs() * v).collect();
                let v_l = first.state_at(&self.grid, 0, s, &zero_loads, amp).0;
                DragSeries { z: s - h, exact, lorentz: over_period(&[v_l]).iter().map(|v| drag_lorentz * v).collect() }
            })
            .collect();
        let nodes = self.grid.len();
        let node_exact = (0..nodes).map(|q| over_period(&b.velocity.iter().map(|v| v[q]).collect::<Vec<_>>())).collect();
        let node_lorentz = (0..nodes).map(|q| over_period(&[first.velocity_free[q]])).collect();
        NonlinearSeries {
            period,
            harmonics_used: harmonics,
            converged: b.converged,
            t: (0..SERIES_SAMPLES).map(|i| period * i as f64 / SERIES_SAMPLES as f64).collect(),
            surge_exact: over_period(&b.surge),
            surge_lorentz: over_period(&[first.surge_free]),
            drag,
            nodes: NodeSeries { z: self.grid.s.iter().map(|s| s - h).collect(), exact: node_exact, lorentz: node_lorentz },
        }
    }
}

impl Solver {
    /// One period of the exact and the Lorentz motion at `period` (the
    /// curve's Lorentz point there when `period` is one of `periods`).
    pub fn nonlinear_series(&mut self, geometry: &Geometry, dynamics: &Dynamics, periods: &[f64], period: f64, harmonics: usize) -> Result<NonlinearSeries, ParamError> {
        if !(period.is_finite() && period > 0.0 && period <= 1.0e4) {
            return Err(ParamError { parameter: "period", message: format!("{period} s is out of range; valid range is (0, 1e4] s") });
        }
        super::check_harmonics(harmonics)?;
        if periods.contains(&period) {
            self.curve(geometry, dynamics, periods)?;
        }
        match self.balance_at(geometry, dynamics, periods, period, harmonics)? {
            Some(pb) => Ok(pb.series(period, harmonics)),
            None => Err(ParamError { parameter: "period", message: format!("{period} s is a tether string resonance at one of its harmonics; the undamped tether has no bounded response there (add tether damping or pick another period)") }),
        }
    }
}
