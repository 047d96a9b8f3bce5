//! The two accelerated steps of the fixed-point iteration ([`super`]):
//! Anderson's (depth 2, from the last iterates and their images) and the
//! quasi-Newton step on a secant (Broyden) estimate of the Jacobian.

use super::{clamp, Jacobian, Point};

/// Anderson step from the last iterates `x` and their images `g` (depth
/// ≤ 2): minimises |Σ θ_i f_i| with Σ θ_i = 1, f = g - x, and returns
/// Σ θ_i g_i, or None when fewer than two iterates or the step is unusable.
pub(super) fn anderson(x: &[[f64; 2]], g: &[[f64; 2]]) -> Option<[f64; 2]> {
    let k = x.len();
    if k < 2 {
        return None;
    }
    let f: Vec<[f64; 2]> = (0..k).map(|i| [g[i][0] - x[i][0], g[i][1] - x[i][1]]).collect();
    let last = k - 1;
    // Differences Δf_i = f_last - f_i, i < last; solve min |f_last - Σ γ_i Δf_i|.
    let d: Vec<[f64; 2]> = (0..last).map(|i| [f[last][0] - f[i][0], f[last][1] - f[i][1]]).collect();
    let dot = |a: &[f64; 2], b: &[f64; 2]| a[0] * b[0] + a[1] * b[1];
    let gamma: Vec<f64> = if d.len() == 1 {
        let den = dot(&d[0], &d[0]);
        if den <= 0.0 {
            return None;
        }
        vec![dot(&d[0], &f[last]) / den]
    } else {
        let (a11, a12, a22) = (dot(&d[0], &d[0]), dot(&d[0], &d[1]), dot(&d[1], &d[1]));
        let (b1, b2) = (dot(&d[0], &f[last]), dot(&d[1], &f[last]));
        let det = a11 * a22 - a12 * a12;
        if det.abs() <= 1e-14 * a11 * a22 {
            if a22 <= 0.0 {
                return None;
            }
            vec![0.0, b2 / a22]
        } else {
            vec![(b1 * a22 - b2 * a12) / det, (a11 * b2 - a12 * b1) / det]
        }
    };
    let mut out = g[last];
    for (i, gi) in gamma.iter().enumerate() {
        out[0] -= gi * (g[last][0] - g[i][0]);
        out[1] -= gi * (g[last][1] - g[i][1]);
    }
    if out.iter().all(|v| v.is_finite() && *v >= 0.0) {
        Some(out)
    } else {
        None
    }
}

/// The secant (Broyden) estimate of the map's Jacobian, refined by every
/// pair of successive evaluations: J += (Δg − J Δx) Δxᵀ / |Δx|², so it is
/// exact along each observed step and unchanged across it. A step shorter
/// than 1e-10 of |x| is skipped (its Δg would be mostly the map's
/// round-off, about 1e-16 of |G|).
#[derive(Clone, Copy)]
pub(super) struct Secant {
    jacobian: Jacobian,
    learnt: bool,
}

impl Secant {
    pub(super) fn new(start: Option<Jacobian>) -> Self {
        Secant { jacobian: start.unwrap_or([[0.0; 2]; 2]), learnt: start.is_some() }
    }

    pub(super) fn learn(&mut self, a: &Point, b: &Point) {
        let dx = [b.x[0] - a.x[0], b.x[1] - a.x[1]];
        let dg = [b.g[0] - a.g[0], b.g[1] - a.g[1]];
        let n2 = dx[0] * dx[0] + dx[1] * dx[1];
        let scale = a.x[0].abs().max(a.x[1].abs()).max(b.x[0].abs()).max(b.x[1].abs());
        if !n2.is_finite() || n2.sqrt() <= 1e-10 * scale || !dg.iter().all(|v| v.is_finite()) {
            return;
        }
        let j = &mut self.jacobian;
        for i in 0..2 {
            let miss = dg[i] - (j[i][0] * dx[0] + j[i][1] * dx[1]);
            j[i][0] += miss * dx[0] / n2;
            j[i][1] += miss * dx[1] / n2;
        }
        self.learnt = self.jacobian.iter().flatten().all(|v| v.is_finite());
        if !self.learnt {
            self.jacobian = [[0.0; 2]; 2];
        }
    }

    pub(super) fn estimate(&self) -> Option<Jacobian> {
        self.learnt.then_some(self.jacobian)
    }

    /// The quasi-Newton step x + (I − J)⁻¹ (G(x) − x) from `p` (kept ≥ 0),
    /// or None when I − J is near singular (|det| < 0.1: the map is not
    /// the contraction the step assumes).
    pub(super) fn step(&self, p: &Point) -> Option<[f64; 2]> {
        let j = &self.jacobian;
        let (a, b, c, d) = (1.0 - j[0][0], -j[0][1], -j[1][0], 1.0 - j[1][1]);
        let det = a * d - b * c;
        if !det.is_finite() || det.abs() < 0.1 {
            return None;
        }
        let r = [p.g[0] - p.x[0], p.g[1] - p.x[1]];
        let y = clamp([p.x[0] + (d * r[0] - b * r[1]) / det, p.x[1] + (a * r[1] - c * r[0]) / det]);
        y.iter().all(|v| v.is_finite()).then_some(y)
    }
}

