//! The response quadrature of the sea state: composite 8-point
//! Gauss–Legendre panels in ω, bisected until the moments m0 and m2 of a
//! spectral density agree with those of the halves to a relative
//! tolerance, and the power-law tail above the fluid range.
//!
//! The first panels are a fixed geometric lattice of the fluid range
//! ([`LATTICE_PANELS`] over [ω_floor, ω_b], those meeting the spectrum's
//! support kept), so bisection produces the same nodes for every sea state
//! of one geometry: the per-frequency tables of [`super::frequencies`] are
//! reused across Hs, Tp and γ moves.
//! Failure modes: a density that is NaN or ≤ 0 stops the refinement (the
//! caller reports it); at most 20 000 panels.

use super::spectrum::WaveSpectrum;
use crate::tether::gauss_legendre;

/// Geometric panels of the lattice over the fluid range.
pub const LATTICE_PANELS: i32 = 64;

/// Composite Gauss–Legendre panels of the response quadrature.
pub(crate) struct Quadrature {
    pub(crate) panels: Vec<(f64, f64)>,
    pub(crate) x: Vec<f64>,
    pub(crate) w: Vec<f64>,
}

impl Quadrature {
    /// The lattice panels of [ω_floor, ω_b] that meet [lo, top] (rad/s).
    pub(crate) fn on_lattice(floor: f64, wb: f64, lo: f64, top: f64) -> Self {
        let (x, w) = gauss_legendre(8);
        let ratio = (wb / floor).powf(1.0 / f64::from(LATTICE_PANELS));
        let edge = |i: i32| if i == LATTICE_PANELS { wb } else { floor * ratio.powi(i) };
        let panels = (0..LATTICE_PANELS).map(|i| (edge(i), edge(i + 1))).filter(|&(a, b)| b > lo && a < top).collect();
        Quadrature { panels, x, w }
    }

    /// (ω, weight) of the nodes of panel [a, b].
    pub(crate) fn nodes_of(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let h = b - a;
        self.x.iter().zip(&self.w).map(move |(x, w)| (a + 0.5 * h * (x + 1.0), 0.5 * h * w))
    }
}

/// Integrals (m0, m2) of the surge spectrum on one panel, with the transfer
/// `h2(ω) = |S/A|²`.
pub(crate) fn panel_moments(q: &Quadrature, a: f64, b: f64, mut h2s: impl FnMut(f64) -> f64) -> [f64; 2] {
    let mut m = [0.0; 2];
    for (om, w) in q.nodes_of(a, b) {
        let v = h2s(om) * w;
        m[0] += v;
        m[1] += v * om * om;
    }
    m
}

/// Per-panel |I(panel) - I(halves)| summed, for (m0, m2).
pub(crate) fn quad_error(quad: &Quadrature, f: &mut dyn FnMut(f64) -> f64) -> [f64; 2] {
    let mut e = [0.0; 2];
    for &(a, b) in &quad.panels {
        let whole = panel_moments(quad, a, b, &mut *f);
        let m = 0.5 * (a + b);
        let l = panel_moments(quad, a, m, &mut *f);
        let r = panel_moments(quad, m, b, &mut *f);
        for i in 0..2 {
            e[i] += (whole[i] - l[i] - r[i]).abs();
        }
    }
    e
}

/// Bisects panels until Σ|I(panel) - I(halves)| ≤ tolerance × total for m0
/// and m2 of `f` (the spectral density of the response).
pub(crate) fn refine(quad: &mut Quadrature, f: &mut dyn FnMut(f64) -> f64, tolerance: f64) {
    for _ in 0..30 {
        let ests: Vec<([f64; 2], [f64; 2])> = quad
            .panels
            .iter()
            .map(|&(a, b)| {
                let whole = panel_moments(quad, a, b, &mut *f);
                let m = 0.5 * (a + b);
                let l = panel_moments(quad, a, m, &mut *f);
                let r = panel_moments(quad, m, b, &mut *f);
                ([(whole[0] - l[0] - r[0]).abs(), (whole[1] - l[1] - r[1]).abs()], [l[0] + r[0], l[1] + r[1]])
            })
            .collect();
        let total = ests.iter().fold([0.0; 2], |t, e| [t[0] + e.1[0], t[1] + e.1[1]]);
        let err = ests.iter().fold([0.0; 2], |t, e| [t[0] + e.0[0], t[1] + e.0[1]]);
        if (0..2).all(|i| err[i] <= tolerance * total[i]) || quad.panels.len() > 20000 || total[0].is_nan() || total[0] <= 0.0 {
            return;
        }
        let n = quad.panels.len() as f64;
        let mut next = Vec::with_capacity(quad.panels.len() * 2);
        for (&(a, b), e) in quad.panels.iter().zip(&ests) {
            if (0..2).any(|i| e.0[i] > 0.25 * tolerance * total[i] / n) {
                let m = 0.5 * (a + b);
                next.push((a, m));
                next.push((m, b));
            } else {
                next.push((a, b));
            }
        }
        quad.panels = next;
    }
}

/// (m0, m2) of the response above ω_b to ω_hi with |S/A|² extrapolated as
/// the power law fitted between 0.9 ω_b and ω_b, and the difference to the
/// asymptotic ω⁻⁸ law (the uncertainty on m0).
pub(crate) fn tail(h2: &mut dyn FnMut(f64) -> f64, spectrum: &WaveSpectrum, wb: f64, hi: f64) -> ([f64; 2], f64) {
    let (a, b) = (h2(0.9 * wb), h2(wb));
    let p = (a / b).ln() / (1.0f64 / 0.9).ln();
    let (x, w) = gauss_legendre(8);
    let moments = |p: f64| {
        let mut m = [0.0; 2];
        let u_end = (hi / wb).ln();
        let panels = 8;
        let h = u_end / panels as f64;
        for i in 0..panels {
            for (xi, wi) in x.iter().zip(&w) {
                let u = (i as f64 + 0.5 * (xi + 1.0)) * h;
                let om = wb * u.exp();
                let v = b * (-p * u).exp() * spectrum.density(om) * om * 0.5 * h * wi;
                m[0] += v;
                m[1] += v * om * om;
            }
        }
        m
    };
    let m = moments(p);
    let m8 = moments(8.0);
    (m, (m[0] - m8[0]).abs())
}
