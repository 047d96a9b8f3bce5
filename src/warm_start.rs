//! Warm starts of the Rd fixed point across the curves of one fluid sweep.
//!
//! While a slider is dragged, the [`crate::sweep::Solver`] solves the drag
//! iteration at every period again for dynamic inputs a little away from the
//! last ones. Per period, a [`WarmStart`] keeps the converged Rd (m) of the
//! last [`HISTORY`] solves with the inputs they were solved for, and the
//! drag map's Jacobian estimate of the last solve ([`DragJacobian`], used
//! by the iteration's first quasi-Newton step).
//!
//! The predictor: the inputs of earlier solves that lie on one straight
//! line through the new inputs (a drag of one slider, or of several in a
//! fixed ratio; steps of any length) are placed on that line by their
//! signed distance t (the new inputs at t = 0, the last at t = 1), and Rd is
//! extrapolated to t = 0 by the Lagrange polynomial through them (quadratic
//! with three, linear with two, the last Rd alone otherwise). The error of a
//! quadratic predictor over uniform steps h is O(h³) against O(h²) for the
//! linear one, so the iteration's first step lands closer.
//!
//! Failure modes: none that reach a result. A prediction is only the start
//! of the certified iteration; one that is not finite and positive, or whose
//! Lagrange weights exceed [`MAX_WEIGHT`] in sum (extrapolating far beyond
//! closely spaced history), falls back to a lower degree, then to the last
//! Rd.

use crate::params::Dynamics;
use crate::platform::DragJacobian;

/// Converged solves kept per period.
pub const HISTORY: usize = 3;
/// Largest Σ|Lagrange weight| accepted for a prediction.
pub const MAX_WEIGHT: f64 = 8.0;

/// The dynamic inputs as one vector (every field of [`Dynamics`]).
fn inputs_vector(d: &Dynamics) -> [f64; 10] {
    let Dynamics { mass, amplitude, youngs, tether_density, diameter, cd, cm, damping, inset, water_density } = *d;
    [mass, amplitude, youngs, tether_density, diameter, cd, cm, damping, inset, water_density]
}

/// What earlier solves at one period left for the next.
#[derive(Clone, Debug, Default)]
pub struct WarmStart {
    /// (inputs, converged Rd), oldest first, at most [`HISTORY`].
    history: Vec<([f64; 10], [f64; 2])>,
    /// The drag map's Jacobian estimate of the last converged solve.
    pub jacobian: Option<DragJacobian>,
}

impl WarmStart {
    /// The Rd of the last converged solve.
    pub fn last(&self) -> Option<[f64; 2]> {
        self.history.last().map(|h| h.1)
    }

    /// Records a converged solve at `dynamics`.
    pub fn record(&mut self, dynamics: &Dynamics, rd: [f64; 2], jacobian: Option<DragJacobian>) {
        if self.history.len() == HISTORY {
            self.history.remove(0);
        }
        self.history.push((inputs_vector(dynamics), rd));
        self.jacobian = jacobian;
    }

    /// The predicted Rd at `dynamics` (see the module notes), or None
    /// without history.
    pub fn predict(&self, dynamics: &Dynamics) -> Option<[f64; 2]> {
        let (last_inputs, last_rd) = *self.history.last()?;
        let new = inputs_vector(dynamics);
        let e: Vec<f64> = last_inputs.iter().zip(&new).map(|(a, b)| a - b).collect();
        let lead = (0..e.len()).max_by(|&i, &j| e[i].abs().total_cmp(&e[j].abs()))?;
        if e[lead] == 0.0 {
            return Some(last_rd);
        }
        // Points on the line through the new inputs along e, newest first.
        let mut t = vec![1.0];
        let mut rd = vec![last_rd];
        for (inputs, r) in self.history.iter().rev().skip(1) {
            let c = (inputs[lead] - new[lead]) / e[lead];
            let on_line = inputs.iter().zip(&new).zip(&e).all(|((x, n), ek)| ((x - n) - c * ek).abs() <= 1e-12 * (x.abs() + n.abs()));
            if !on_line || t.iter().any(|&s: &f64| (s - c).abs() <= 1e-9 * s.abs().max(c.abs())) {
                break;
            }
            t.push(c);
            rd.push(*r);
        }
        (1..=t.len()).rev().find_map(|n| lagrange_at_zero(&t[..n], &rd[..n])).or(Some(last_rd))
    }
}

/// The Lagrange polynomial through (t_i, rd_i) at t = 0; None when not
/// finite and positive or when Σ|w_i| > [`MAX_WEIGHT`].
fn lagrange_at_zero(t: &[f64], rd: &[[f64; 2]]) -> Option<[f64; 2]> {
    let mut out = [0.0; 2];
    let mut total = 0.0;
    for (i, ti) in t.iter().enumerate() {
        let w: f64 = t.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, tj)| tj / (tj - ti)).product();
        total += w.abs();
        out[0] += w * rd[i][0];
        out[1] += w * rd[i][1];
    }
    (total <= MAX_WEIGHT && out.iter().all(|v| v.is_finite() && *v > 0.0)).then_some(out)
}
