//! Fast path: the symmetric body as even and odd halves in x.
//!
//! On x ≥ 0 each parity s (even +1, odd -1) has
//! * outer region x > b: `ψ = J Z̃_1 e^{K_1(x-b)} + Σ e_n Z̃_n e^{-K_n(x-b)}`
//!   with the incoming image `J = s (A/2) e^{-ikb}`;
//! * gap 0 < x < b: `ψ = β_1 f_1(x) + Σ_{m≥2} β_m f_m(x) Y_m`, with
//!   `f_m = cosh λ_m x / cosh λ_m b` (even, f_1 = 1) or
//!   `f_m = sinh λ_m x / sinh λ_m b` (odd, f_1 = x/b).
//!
//! Matching at x = b with docs/model.md's projections (ψ on Y_m over the gap,
//! ψ_x on Z̃_n over the depth) gives 2N equations; eliminating β
//! (`L_m β_m = J G_1m + Σ_n e_n G_nm`) leaves one complex symmetric N×N system
//! per parity: `[diag(K_n N_n) + G diag(f'_m/L_m) Gᵀ] e = rhs`.
//! Surge radiation is odd only, so the odd factorisation serves both the
//! scattering and radiation right-hand sides.
//!
//! Whole-body amplitudes: `a_n = e_n - o_n` (region I), `c_n = e_n + o_n`
//! (region III), all N kept in [`FluidSolution::outer`]; wall force `F_w/ρw = 2ig ∫_wall ψ_odd(b,z) dz`.

use super::{FluidSolution, GapFlow, OuterAmplitudes, PeriodSetup};
use crate::params::Geometry;
use crate::waves;
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// Parity of a half problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parity {
    /// ψ(-x) = ψ(x).
    Even,
    /// ψ(-x) = -ψ(x).
    Odd,
}

/// Solution coefficients of one half problem for several right-hand sides.
struct HalfSolution {
    /// e_n for each right-hand side (column-major: rhs index, mode).
    outer: Vec<Vec<C64>>,
    /// β_m for each right-hand side.
    gap: Vec<Vec<C64>>,
}

/// Derivative of the gap x-function at x = b, f'_m(b) (1/m).
fn gap_slope(parity: Parity, m: usize, half_width: f64, gap_length: f64) -> f64 {
    if m == 0 {
        return match parity {
            Parity::Even => 0.0,
            Parity::Odd => 1.0 / half_width,
        };
    }
    let lam = waves::gap_wavenumber(m, gap_length);
    let e = libm::exp(-2.0 * lam * half_width);
    let om = -libm::expm1(-2.0 * lam * half_width); // 1 - e, accurate for small λb
    match parity {
        Parity::Even => lam * om / (1.0 + e), // λ tanh λb
        Parity::Odd => lam * (1.0 + e) / om,  // λ coth λb
    }
}

/// Solves one parity with incident images `incident[r]` (the J of each
/// right-hand side) and surge amplitudes `surge[r]` (odd only).
fn solve_half(setup: &PeriodSetup, geometry: &Geometry, parity: Parity, incident: &[C64], surge: &[C64]) -> HalfSolution {
    let modes = &setup.modes;
    let n = modes.len();
    let b = geometry.half_width;
    let l = geometry.gap();
    let w: Vec<f64> = (0..n).map(|m| gap_slope(parity, m, b, l) / waves::gap_norm(m, l)).collect();
    // Real part G diag(w) Gᵀ, symmetric.
    let mut mat = DMatrix::<C64>::zeros(n, n);
    for j in 0..n {
        for i in j..n {
            let mut s = 0.0;
            for (m, wm) in w.iter().enumerate() {
                s += modes.g(j, m) * wm * modes.g(i, m);
            }
            mat[(j, i)] = C64::new(s, 0.0);
            mat[(i, j)] = C64::new(s, 0.0);
        }
    }
    for j in 0..n {
        mat[(j, j)] += setup.kx(j) * modes.norm[j];
    }
    let nr = incident.len();
    let mut rhs = DMatrix::<C64>::zeros(n, nr);
    for r in 0..nr {
        let jinc = incident[r];
        let s = surge[r];
        for j in 0..n {
            let mut v = C64::new(0.0, 0.0);
            if jinc != C64::new(0.0, 0.0) {
                let mut gwg = 0.0;
                for (m, wm) in w.iter().enumerate() {
                    gwg += modes.g(j, m) * wm * modes.g(0, m);
                }
                v -= jinc * gwg;
                if j == 0 {
                    v += jinc * setup.kx(0) * modes.norm[0];
                }
            }
            v -= C64::new(0.0, setup.nu) * s * modes.wall[j];
            rhs[(j, r)] = v;
        }
    }
    let lu = mat.lu();
    let sol = lu.solve(&rhs).unwrap_or_else(|| DMatrix::from_element(n, nr, C64::new(f64::NAN, f64::NAN)));
    let mut outer = Vec::with_capacity(nr);
    let mut gap = Vec::with_capacity(nr);
    for r in 0..nr {
        let e: Vec<C64> = (0..n).map(|j| sol[(j, r)]).collect();
        let beta: Vec<C64> = (0..n)
            .map(|m| {
                let mut v = incident[r] * modes.g(0, m);
                for (nn, en) in e.iter().enumerate() {
                    v += en * modes.g(nn, m);
                }
                v / waves::gap_norm(m, l)
            })
            .collect();
        outer.push(e);
        gap.push(beta);
    }
    HalfSolution { outer, gap }
}

/// Converts even and odd gap coefficients β into the left/right exponential
/// form of `∂ψ/∂x` (see [`GapFlow`]).
fn gap_flow(even: Option<&[C64]>, odd: &[C64], half_width: f64, gap_length: f64) -> GapFlow {
    let n = odd.len();
    let mut left = vec![C64::new(0.0, 0.0); n];
    let mut right = vec![C64::new(0.0, 0.0); n];
    for m in 1..n {
        let lam = waves::gap_wavenumber(m, gap_length);
        let e = libm::exp(-2.0 * lam * half_width);
        let om = -libm::expm1(-2.0 * lam * half_width);
        let o = odd[m] * (lam / om); // cosh λx / sinh λb
        left[m] += o;
        right[m] += o;
        if let Some(ev) = even {
            let v = ev[m] * (lam / (1.0 + e)); // sinh λx / cosh λb
            left[m] -= v;
            right[m] += v;
        }
    }
    GapFlow { uniform: odd[0] / half_width, left, right }
}

/// Solves the fluid problem of one period by the even/odd split.
pub fn solve(geometry: &Geometry, period: f64) -> FluidSolution {
    let setup = PeriodSetup::new(geometry, period);
    solve_with(&setup, geometry, period)
}

pub(crate) fn solve_with(setup: &PeriodSetup, geometry: &Geometry, period: f64) -> FluidSolution {
    let k = setup.modes.k;
    let b = geometry.half_width;
    let l = geometry.gap();
    let g = geometry.gravity;
    let zero = C64::new(0.0, 0.0);
    let phase = waves::polar(0.5, -k * b); // ½ e^{-ikb}
    let even = solve_half(setup, geometry, Parity::Even, &[phase], &[zero]);
    let odd = solve_half(setup, geometry, Parity::Odd, &[-phase, zero], &[zero, C64::new(1.0, 0.0)]);
    let (e_s, o_s, o_r) = (&even.outer[0], &odd.outer[0], &odd.outer[1]);
    let wall = &setup.modes.wall;
    let i2g = C64::new(0.0, 2.0 * g);
    let mut exc = -phase * wall[0];
    let mut rad = zero;
    for n in 0..wall.len() {
        exc += o_s[n] * wall[n];
        rad += o_r[n] * wall[n];
    }
    FluidSolution {
        period,
        omega: setup.omega,
        k,
        group_velocity: waves::group_velocity(setup.omega, k, geometry.depth),
        scatter_reflected: e_s[0] - o_s[0],
        scatter_transmitted: e_s[0] + o_s[0],
        radiation_reflected: -o_r[0],
        radiation_transmitted: o_r[0],
        excitation: i2g * exc,
        radiation: i2g * rad,
        gap_scatter: gap_flow(Some(&even.gap[0]), &odd.gap[0], b, l),
        gap_radiation: gap_flow(None, &odd.gap[1], b, l),
        outer: OuterAmplitudes {
            wavenumbers: setup.modes.kx.clone(),
            scatter_left: e_s.iter().zip(o_s).map(|(e, o)| e - o).collect(),
            scatter_right: e_s.iter().zip(o_s).map(|(e, o)| e + o).collect(),
            radiation_left: o_r.iter().map(|o| -o).collect(),
            radiation_right: o_r.clone(),
        },
        geometry: *geometry,
        gap_source: None,
    }
}
