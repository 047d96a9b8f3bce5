//! The sampled fields behind the page's animated scene, from the
//! same fluid solution and drag fixed point the curves come from: the free
//! surface η(x) on both sides of the body, both tethers' deflections
//! Z_1(z), Z_2(z) and the surge S, with and without tether drag.
//!
//! Conventions: time factor `e^{-iσt}` (the physical value at time t is
//! `Re(X e^{-iσt}) = re·cos σt + im·sin σt`), lengths in m, z up from the
//! still-water line, seabed at z = -h, platform bottom at z = -d, tether 1 at
//! x = -b + ε, tether 2 at x = b - ε, waves incident from x = -∞.
//!
//! * Free surface (|x| ≥ b only: no free surface under the platform): with
//!   `φ = (g/σ)ψ`, `p = ρw ∂φ/∂t` and `u = -∇φ`, the dynamic surface
//!   condition gives `η = (1/g) ∂φ/∂t = -i ψ(x, 0)`, so
//!   `η(x) = -i [A ψ_sc(x, 0) + S ψ_rad(x, 0)]` with ψ the outer-region modal
//!   series of [`crate::fluid::OuterAmplitudes`] (incident + reflected +
//!   evanescent on the left, transmitted + evanescent on the right). The
//!   incident wave alone is `η_inc = -iA e^{ikx}`, as in `fluid`.
//!   With drag, S is the dragged surge; the fluid field is the fixed-body
//!   scattering plus the radiation of that S (the tether loads act on the
//!   platform, not on the wave field: the paper's coupling), so the far
//!   field has the curve's R and T exactly.
//! * Outer modes kept: plain matching, its own N (the unknowns it solved);
//!   Galerkin, [`GALERKIN_OUTER_MODES`] modes projected exactly from the
//!   solved interface velocity (see that constant for the convergence
//!   measured at the wall, where the series converges slowest).
//! * Tethers with drag: the string solution at the converged (Rd1, Rd2)
//!   ([`crate::platform::tether_profile`]): zero at the anchor, S at the top.
//! * Tethers without drag: the no-drag surge S₀ (`F_d1 = F_d2 = 0` in the
//!   platform equation) is what the platform does; the tethers, which move
//!   with it, are the same strings solved at Rd = 0 (Morison inertia Cm and
//!   the structural damping C kept, no drag) under the flow `A U^sc + S₀ U^rad`
//!   with S₀ as their top motion. This is the deflection consistent with the
//!   no-drag model, where tether loads do not feed back on the platform.
//!
//! Failure modes: at a tether string resonance (undamped string, Rd = 0 or
//! the drag iteration failing) the quantities that do not exist are `None`
//! (JSON null) and `status` says "tether_resonance"; a drag iteration that
//! hit its cap reports its last iterate with "not_converged". Bad sample
//! points are a [`ParamError`] naming "x", "z" or "period", never a NaN.

use crate::fluid::{FluidSolution, OuterAmplitudes};
use crate::params::{Geometry, ParamError};
use crate::platform::{tether_profile, DragOutcome, DynamicSetup, PointResponse, TetherFlow};
use crate::tether::StringResponse;
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};

/// Most sample points accepted in `x` and in `z` each.
pub const MAX_POINTS: usize = 10_000;
/// Default free-surface points on each side of the body (walls included).
pub const DEFAULT_SIDE_POINTS: usize = 161;
/// Default extent of the free surface on each side, in wavelengths.
pub const DEFAULT_WAVELENGTHS: f64 = 3.0;
/// Default tether heights (anchor and platform bottom included).
pub const DEFAULT_Z_POINTS: usize = 41;
/// Outer vertical modes (propagating included) projected from the Galerkin
/// interface velocity for η. Away from the walls the evanescent terms decay
/// like e^{-K_n|x∓b|}, so only the wall points need many: there the series
/// converges like n^{-1.6} (the r^{2/3} behaviour at the corner z = -d).
/// Measured against 12 800 modes (T = 2-20 s, M = 9): |Δη| at the wall
/// ≤ 7.5e-5 A (base case h = 20, d = 2, b = 4), ≤ 2e-5 A (h = 5),
/// ≤ 1.4e-4 A (b = 0.05), ≤ 3.6e-4 A (h = 50, T = 3-5 s); 2 cm from the
/// wall ≤ 3e-5 A (base), ≤ 2.5e-4 A (h = 50); 200 modes would double these,
/// 1600 divide them by ~10. Cost: one Bessel run per mode, ≈ 0.1-0.2 ms
/// for 400, paid only when a field is requested.
pub const GALERKIN_OUTER_MODES: usize = 400;

/// Which points to sample; `None` takes the defaults.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldRequest {
    /// Free-surface points (m), each with |x| ≥ b.
    pub x: Option<Vec<f64>>,
    /// Tether heights (m), each in [-h, -d].
    pub z: Option<Vec<f64>>,
}

/// A complex amplitude (time factor e^{-iσt}).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Complex {
    /// Real part: the value at t = 0.
    pub re: f64,
    /// Imaginary part: the value at a quarter period, σt = π/2.
    pub im: f64,
}

/// Complex amplitudes at sample points.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComplexArray {
    /// Real parts.
    pub re: Vec<f64>,
    /// Imaginary parts.
    pub im: Vec<f64>,
}

impl ComplexArray {
    /// From values; None if any is not finite.
    fn from(v: &[C64]) -> Option<Self> {
        if v.iter().all(|c| c.re.is_finite() && c.im.is_finite()) {
            Some(ComplexArray { re: v.iter().map(|c| c.re).collect(), im: v.iter().map(|c| c.im).collect() })
        } else {
            None
        }
    }
}

fn complex(v: C64) -> Option<Complex> {
    (v.re.is_finite() && v.im.is_finite()).then_some(Complex { re: v.re, im: v.im })
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The response with tether drag.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DragField {
    /// "converged", "not_converged" or "tether_resonance".
    pub status: &'static str,
    /// S (m).
    pub surge: Option<Complex>,
    /// η(x) at the field's x (m).
    pub eta: Option<ComplexArray>,
    /// Z_1(z) at x = -b + ε (m).
    pub tether1: Option<ComplexArray>,
    /// Z_2(z) at x = b - ε (m).
    pub tether2: Option<ComplexArray>,
    /// R = |a_1 A + a_1^r S|/A.
    pub reflection: Option<f64>,
    /// T = |c_1 A + c_1^r S|/A.
    pub transmission: Option<f64>,
    /// [Rd1, Rd2] (m).
    pub rd: Option<[f64; 2]>,
}

/// The response without tether loads (F_d1 = F_d2 = 0).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NoDragField {
    /// "converged", or "tether_resonance" when the undamped string at Rd = 0
    /// is resonant (then only the tethers are null).
    pub status: &'static str,
    /// S₀ (m).
    pub surge: Option<Complex>,
    /// η(x) (m).
    pub eta: Option<ComplexArray>,
    /// Z_1(z) (m).
    pub tether1: Option<ComplexArray>,
    /// Z_2(z) (m).
    pub tether2: Option<ComplexArray>,
    /// R without tether loads.
    pub reflection: Option<f64>,
    /// T without tether loads.
    pub transmission: Option<f64>,
}

/// Everything the scene draws at one period (the JSON of `tlp field`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Field {
    /// "galerkin" or "plain".
    pub method: &'static str,
    /// T (s).
    pub period: f64,
    /// σ (rad/s).
    pub omega: f64,
    /// k (1/m).
    pub k: f64,
    /// 2π/k (m).
    pub wavelength: f64,
    /// h (m).
    pub depth: f64,
    /// d (m).
    pub draft: f64,
    /// b (m).
    pub half_width: f64,
    /// Tether positions [-b+ε, b-ε] (m).
    pub tether_x: [f64; 2],
    /// Free-surface sample points (m), ascending, |x| ≥ b.
    pub x: Vec<f64>,
    /// Tether heights (m), ascending.
    pub z: Vec<f64>,
    /// With tether drag.
    pub drag: DragField,
    /// Without tether loads.
    pub no_drag: NoDragField,
}

/// Default free-surface points: [`DEFAULT_SIDE_POINTS`] on each side over
/// [`DEFAULT_WAVELENGTHS`] wavelengths, graded quadratically towards the
/// walls (x = ∓b - L ξ², ξ uniform: spacing L/n² at the wall, 2L/n far
/// out), both walls included; ascending.
pub fn default_x(geometry: &Geometry, k: f64) -> Vec<f64> {
    let b = geometry.half_width;
    let len = DEFAULT_WAVELENGTHS * 2.0 * std::f64::consts::PI / k;
    let n = DEFAULT_SIDE_POINTS;
    let offset = |i: usize| {
        let xi = i as f64 / (n - 1) as f64;
        len * xi * xi
    };
    let mut x: Vec<f64> = (0..n).rev().map(|i| -b - offset(i)).collect();
    x.extend((0..n).map(|i| b + offset(i)));
    x
}

/// Default tether heights: [`DEFAULT_Z_POINTS`] evenly from -h to -d.
pub fn default_z(geometry: &Geometry) -> Vec<f64> {
    let (h, d) = (geometry.depth, geometry.draft);
    let n = DEFAULT_Z_POINTS;
    let mut z: Vec<f64> = (0..n).map(|i| -h + (h - d) * i as f64 / (n - 1) as f64).collect();
    z[n - 1] = -d;
    z
}

fn count_ok(parameter: &'static str, n: usize) -> Result<(), ParamError> {
    if n == 0 || n > MAX_POINTS {
        return Err(ParamError { parameter, message: format!("{n} points is out of range; valid range is 1 to {MAX_POINTS} points") });
    }
    Ok(())
}

/// Validates the request against the (validated) geometry and returns the
/// sample points (x sorted ascending, z sorted ascending); `k` sets the
/// default x extent.
pub fn sample_points(geometry: &Geometry, k: f64, request: &FieldRequest) -> Result<(Vec<f64>, Vec<f64>), ParamError> {
    let b = geometry.half_width;
    let (h, d) = (geometry.depth, geometry.draft);
    let x = match &request.x {
        None => default_x(geometry, k),
        Some(x) => {
            count_ok("x", x.len())?;
            if let Some(&bad) = x.iter().find(|v| !(v.is_finite() && v.abs() >= b)) {
                return Err(ParamError {
                    parameter: "x",
                    message: format!("{bad} m is out of range; valid range is x ≤ -{b} m or x ≥ {b} m (the free surface outside the body, |x| ≥ b)"),
                });
            }
            let mut x = x.clone();
            x.sort_by(f64::total_cmp);
            x
        }
    };
    let z = match &request.z {
        None => default_z(geometry),
        Some(z) => {
            count_ok("z", z.len())?;
            if let Some(&bad) = z.iter().find(|v| !(v.is_finite() && **v >= -h && **v <= -d)) {
                return Err(ParamError { parameter: "z", message: format!("{bad} m is out of range; valid range is [-{h}, -{d}] m (seabed to platform bottom)") });
            }
            let mut z = z.clone();
            z.sort_by(f64::total_cmp);
            z
        }
    };
    Ok((x, z))
}

/// The outer amplitudes the field uses for `fluid` (see [`GALERKIN_OUTER_MODES`]).
pub fn outer_amplitudes(fluid: &FluidSolution) -> OuterAmplitudes {
    fluid.outer_amplitudes(GALERKIN_OUTER_MODES)
}

/// η(x) = -i [A ψ_sc(x, 0) + S ψ_rad(x, 0)] (m) for |x| ≥ b.
pub fn surface_elevation(outer: &OuterAmplitudes, geometry: &Geometry, amplitude: f64, surge: C64, x: &[f64]) -> Vec<C64> {
    let mi = C64::new(0.0, -1.0);
    let surface = outer.vertical_modes_at(0.0, geometry.depth);
    x.iter()
        .map(|&xx| {
            let (s, r) = outer.potential_with_modes(xx, &surface, geometry);
            mi * (s * amplitude + r * surge)
        })
        .collect()
}

/// Tether deflections without drag: strings at Rd = 0 under the flow
/// `A U^sc + S₀ U^rad` with top motion S₀; None at a string resonance.
pub fn no_drag_tethers(fluid: &FluidSolution, setup: &DynamicSetup, surge: C64, z: &[f64]) -> Option<[Vec<C64>; 2]> {
    let flow = TetherFlow::new(fluid, setup);
    let h = setup.geometry.depth;
    let mut out: [Vec<C64>; 2] = [Vec::new(), Vec::new()];
    for (j, o) in out.iter_mut().enumerate() {
        let u = flow.total(j, setup.dynamics.amplitude, surge);
        let string = StringResponse::new(&setup.tether, fluid.omega, 0.0, u.len()).ok()?;
        let defl = string.solve(&u, surge);
        *o = z.iter().map(|&zz| string.deflection_at(&defl, zz + h)).collect();
    }
    Some(out)
}

/// Samples every field of the scene from a fluid solution (with its gap
/// flow extended as the curve uses it) and the drag response `point` at the
/// same period. `x`, `z` must come from [`sample_points`].
pub fn evaluate(fluid: &FluidSolution, setup: &DynamicSetup, point: &PointResponse, x: Vec<f64>, z: Vec<f64>) -> Field {
    let g = &setup.geometry;
    let a = setup.dynamics.amplitude;
    let outer = outer_amplitudes(fluid);
    let arrays = |v: Option<Vec<C64>>| v.as_deref().and_then(ComplexArray::from);
    // With drag.
    let resonant = matches!(point.status, DragOutcome::TetherResonance) || !(point.surge.re.is_finite() && point.surge.im.is_finite());
    let drag = if resonant {
        DragField { status: DragOutcome::TetherResonance.as_str(), surge: None, eta: None, tether1: None, tether2: None, reflection: None, transmission: None, rd: None }
    } else {
        let s = point.surge;
        let t1 = tether_profile(fluid, setup, point, 0, &z).ok();
        let t2 = tether_profile(fluid, setup, point, 1, &z).ok();
        DragField {
            status: point.status.as_str(),
            surge: complex(s),
            eta: arrays(Some(surface_elevation(&outer, g, a, s, &x))),
            tether1: arrays(t1),
            tether2: arrays(t2),
            reflection: finite(point.reflected.norm() / a),
            transmission: finite(point.transmitted.norm() / a),
            rd: (point.rd.iter().all(|v| v.is_finite())).then_some(point.rd),
        }
    };
    // Without tether loads.
    let s0 = point.surge_no_drag;
    let tethers = no_drag_tethers(fluid, setup, s0, &z);
    let status = if tethers.is_some() { "converged" } else { DragOutcome::TetherResonance.as_str() };
    let [t1, t2] = match tethers {
        Some([t1, t2]) => [Some(t1), Some(t2)],
        None => [None, None],
    };
    let no_drag = NoDragField {
        status,
        surge: complex(s0),
        eta: arrays(Some(surface_elevation(&outer, g, a, s0, &x))),
        tether1: arrays(t1),
        tether2: arrays(t2),
        reflection: finite(point.reflected_no_drag.norm() / a),
        transmission: finite(point.transmitted_no_drag.norm() / a),
    };
    Field {
        method: g.method.name(),
        period: fluid.period,
        omega: fluid.omega,
        k: fluid.k,
        wavelength: 2.0 * std::f64::consts::PI / fluid.k,
        depth: g.depth,
        draft: g.draft,
        half_width: g.half_width,
        tether_x: setup.tether_positions(),
        x,
        z,
        drag,
        no_drag,
    }
}
