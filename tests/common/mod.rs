//! Helpers shared by the integration tests.
#![allow(dead_code)]

use tlp_surge::fluid::{split, FluidSolution};
use tlp_surge::params::{Dynamics, Geometry};
use tlp_surge::platform::{respond, DynamicSetup, PointResponse};
use tlp_surge::tether::TetherGrid;

pub const RHO: f64 = 1025.0;

/// Plain matching with N modes (the paper's method).
pub fn geometry(h: f64, d: f64, b: f64, n: usize) -> Geometry {
    Geometry { depth: h, draft: d, half_width: b, modes: n, method: tlp_surge::params::FluidMethod::Plain, ..Geometry::default() }
}

pub fn nylon() -> Dynamics {
    Dynamics::default()
}

/// Response at one period (fluid by the split path).
pub fn point(g: &Geometry, d: &Dynamics, t: f64) -> (FluidSolution, PointResponse) {
    let f = split::solve(g, t);
    let setup = DynamicSetup::new(g, d);
    let grid = TetherGrid::for_inset(g.gap(), f.gap_modes(), d.inset);
    let p = respond(&f, &setup, &grid, None);
    (f, p)
}

/// Maximises `f` over [a, b]: a coarse scan with `n` points, then golden
/// section around the best sample. Returns (argmax, max).
pub fn peak(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, n: usize) -> (f64, f64) {
    let step = (b - a) / (n - 1) as f64;
    let (mut best, mut bv) = (a, f64::NEG_INFINITY);
    for i in 0..n {
        let x = a + step * i as f64;
        let v = f(x);
        if v > bv {
            bv = v;
            best = x;
        }
    }
    let (mut lo, mut hi) = ((best - step).max(a), (best + step).min(b));
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - r * (hi - lo);
    let mut x2 = lo + r * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..40 {
        if f1 > f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - r * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + r * (hi - lo);
            f2 = f(x2);
        }
    }
    let x = 0.5 * (lo + hi);
    let v = f(x);
    if v >= bv { (x, v) } else { (best, bv) }
}

/// Peak of |S|/A with drag (`drag`) or without, over T in [2, 20] s.
pub fn response_peak(g: &Geometry, d: &Dynamics, drag: bool) -> (f64, f64) {
    let setup = DynamicSetup::new(g, d);
    peak(
        |t| {
            let f = split::solve(g, t);
            if drag {
                let grid = TetherGrid::new(g.gap(), f.gap_modes());
                respond(&f, &setup, &grid, None).surge.norm() / d.amplitude
            } else {
                tlp_surge::platform::surge_without_drag(&f, &setup).norm() / d.amplitude
            }
        },
        2.0,
        20.0,
        73,
    )
}

/// Relative difference.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Tanh-sinh quadrature of f over [0, 1]; f gets (t, 1 - t), both accurate.
pub fn tanh_sinh(f: impl Fn(f64, f64) -> f64) -> f64 {
    let h = 1.0 / 128.0;
    let mut sum = 0.0;
    let kmax = (4.5 / h) as i64;
    for k in -kmax..=kmax {
        let u = k as f64 * h;
        let v = 0.5 * std::f64::consts::PI * u.sinh();
        let t = 1.0 / (1.0 + (-2.0 * v).exp());
        let tc = 1.0 / (1.0 + (2.0 * v).exp());
        let w = 0.5 * std::f64::consts::PI * u.cosh() * 2.0 / (v.exp() + (-v).exp()).powi(2);
        if t > 0.0 && tc > 0.0 {
            sum += w * f(t, tc);
        }
    }
    sum * h
}
