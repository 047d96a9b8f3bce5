//! Reference path: the plain 4N matching system of the whole body.
//!
//! Unknowns, in order: a_n (region I), P_m, Q_m (region II), c_n (region III),
//! with (ψ = σφ/g)
//! * I:   `ψ = A e^{-ikb} Z̃_1 e^{ik(x+b)} + Σ a_n Z̃_n e^{K_n(x+b)}`
//! * II:  `ψ = P_1 x/b + Q_1 + Σ_{m≥2} (P_m e^{-λ_m(x+b)} + Q_m e^{λ_m(x-b)}) Y_m`
//! * III: `ψ = Σ c_n Z̃_n e^{-K_n(x-b)}`
//!
//! Rows: ψ continuity on the gap projected on Y_m at x = -b and x = +b, and
//! ψ_x continuity (gap) / wall velocity iνS (wall) projected on Z̃_n at both
//! interfaces. No symmetry is used: this is the obviously-correct path the
//! even/odd split is tested against. [`assemble`] is shared with the paper's
//! monolithic (4N+1) system.

use super::{FluidSolution, GapFlow, OuterAmplitudes, PeriodSetup};
use crate::params::Geometry;
use crate::waves;
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// Column offsets of the unknown blocks in the 4N system.
pub(crate) struct Layout {
    pub n: usize,
}

impl Layout {
    pub fn a(&self, i: usize) -> usize {
        i
    }
    pub fn p(&self, i: usize) -> usize {
        self.n + i
    }
    pub fn q(&self, i: usize) -> usize {
        2 * self.n + i
    }
    pub fn c(&self, i: usize) -> usize {
        3 * self.n + i
    }
}

/// Assembles the 4N×4N matching matrix into the top-left of `mat` and
/// returns the right-hand-side columns for unit incident amplitude and for
/// unit surge (the latter is the coefficient of S, moved to the right side).
pub(crate) fn assemble(setup: &PeriodSetup, geometry: &Geometry, mat: &mut DMatrix<C64>) -> (Vec<C64>, Vec<C64>) {
    let modes = &setup.modes;
    let n = modes.len();
    let lay = Layout { n };
    let b = geometry.half_width;
    let l = geometry.gap();
    let k = modes.k;
    let inc = waves::polar(1.0, -k * b); // A e^{-ikb}, A = 1
    let mut rhs_inc = vec![C64::new(0.0, 0.0); 4 * n];
    let mut rhs_surge = vec![C64::new(0.0, 0.0); 4 * n];
    let one = C64::new(1.0, 0.0);
    // Block 1: ψ continuity at x = -b, rows 0..n.
    // Block 2: ψ_x at x = -b, rows n..2n.
    // Block 3: ψ continuity at x = +b, rows 2n..3n.
    // Block 4: ψ_x at x = +b, rows 3n..4n.
    for m in 0..n {
        let lm = waves::gap_norm(m, l);
        let lam = waves::gap_wavenumber(m, l);
        let e2 = libm::exp(-2.0 * lam * b);
        let r1 = m;
        let r3 = 2 * n + m;
        for nn in 0..n {
            mat[(r1, lay.a(nn))] = C64::new(modes.g(nn, m), 0.0);
            mat[(r3, lay.c(nn))] = C64::new(modes.g(nn, m), 0.0);
        }
        if m == 0 {
            mat[(r1, lay.p(0))] = one * lm; // -L(-P_1 + Q_1)
            mat[(r1, lay.q(0))] = -one * lm;
            mat[(r3, lay.p(0))] = -one * lm; // -L(P_1 + Q_1)
            mat[(r3, lay.q(0))] = -one * lm;
        } else {
            mat[(r1, lay.p(m))] = -one * lm;
            mat[(r1, lay.q(m))] = -one * (lm * e2);
            mat[(r3, lay.p(m))] = -one * (lm * e2);
            mat[(r3, lay.q(m))] = -one * lm;
        }
        rhs_inc[r1] = -inc * modes.g(0, m);
    }
    for j in 0..n {
        let r2 = n + j;
        let r4 = 3 * n + j;
        let kn = setup.kx(j) * modes.norm[j];
        mat[(r2, lay.a(j))] = kn;
        mat[(r4, lay.c(j))] = -kn;
        for m in 0..n {
            let g = modes.g(j, m);
            if m == 0 {
                mat[(r2, lay.p(0))] = C64::new(-g / b, 0.0);
                mat[(r4, lay.p(0))] = C64::new(-g / b, 0.0);
            } else {
                let lam = waves::gap_wavenumber(m, l);
                let e2 = libm::exp(-2.0 * lam * b);
                mat[(r2, lay.p(m))] = C64::new(lam * g, 0.0);
                mat[(r2, lay.q(m))] = C64::new(-lam * e2 * g, 0.0);
                mat[(r4, lay.p(m))] = C64::new(lam * e2 * g, 0.0);
                mat[(r4, lay.q(m))] = C64::new(-lam * g, 0.0);
            }
        }
        if j == 0 {
            rhs_inc[r2] = setup.kx(0) * modes.norm[0] * inc;
        }
        let v = C64::new(0.0, setup.nu) * modes.wall[j];
        rhs_surge[r2] = v;
        rhs_surge[r4] = v;
    }
    (rhs_inc, rhs_surge)
}

/// Gap flow ∂ψ/∂x from the region II unknowns of a 4N solution vector.
pub(crate) fn gap_flow_from(x: &[C64], n: usize, geometry: &Geometry) -> GapFlow {
    let lay = Layout { n };
    let l = geometry.gap();
    let mut left = vec![C64::new(0.0, 0.0); n];
    let mut right = vec![C64::new(0.0, 0.0); n];
    for m in 1..n {
        let lam = waves::gap_wavenumber(m, l);
        left[m] = -x[lay.p(m)] * lam;
        right[m] = x[lay.q(m)] * lam;
    }
    GapFlow { uniform: x[lay.p(0)] / geometry.half_width, left, right }
}

/// Wall force per ρw, `-ig[A e^{-ikb} W_1 + Σ (a_n - c_n) W_n]`, from a 4N
/// solution vector (`incident` is A e^{-ikb}).
pub(crate) fn wall_force_from(x: &[C64], setup: &PeriodSetup, gravity: f64, incident: C64) -> C64 {
    let n = setup.modes.len();
    let lay = Layout { n };
    let mut s = incident * setup.modes.wall[0];
    for j in 0..n {
        s += (x[lay.a(j)] - x[lay.c(j)]) * setup.modes.wall[j];
    }
    C64::new(0.0, -gravity) * s
}

/// Solves the fluid problem of one period with the plain 4N system.
pub fn solve(geometry: &Geometry, period: f64) -> FluidSolution {
    let setup = PeriodSetup::new(geometry, period);
    let n = setup.modes.len();
    let mut mat = DMatrix::<C64>::zeros(4 * n, 4 * n);
    let (rhs_inc, rhs_surge) = assemble(&setup, geometry, &mut mat);
    let mut rhs = DMatrix::<C64>::zeros(4 * n, 2);
    for i in 0..4 * n {
        rhs[(i, 0)] = rhs_inc[i];
        rhs[(i, 1)] = rhs_surge[i];
    }
    let sol = mat
        .lu()
        .solve(&rhs)
        .unwrap_or_else(|| DMatrix::from_element(4 * n, 2, C64::new(f64::NAN, f64::NAN)));
    let xs: Vec<C64> = sol.column(0).iter().copied().collect();
    let xr: Vec<C64> = sol.column(1).iter().copied().collect();
    let lay = Layout { n };
    let k = setup.modes.k;
    let inc = waves::polar(1.0, -k * geometry.half_width);
    FluidSolution {
        period,
        omega: setup.omega,
        k,
        group_velocity: waves::group_velocity(setup.omega, k, geometry.depth),
        scatter_reflected: xs[lay.a(0)],
        scatter_transmitted: xs[lay.c(0)],
        radiation_reflected: xr[lay.a(0)],
        radiation_transmitted: xr[lay.c(0)],
        excitation: wall_force_from(&xs, &setup, geometry.gravity, inc),
        radiation: wall_force_from(&xr, &setup, geometry.gravity, C64::new(0.0, 0.0)),
        gap_scatter: gap_flow_from(&xs, n, geometry),
        gap_radiation: gap_flow_from(&xr, n, geometry),
        outer: OuterAmplitudes {
            wavenumbers: setup.modes.kx.clone(),
            scatter_left: (0..n).map(|j| xs[lay.a(j)]).collect(),
            scatter_right: (0..n).map(|j| xs[lay.c(j)]).collect(),
            radiation_left: (0..n).map(|j| xr[lay.a(j)]).collect(),
            radiation_right: (0..n).map(|j| xr[lay.c(j)]).collect(),
        },
        geometry: *geometry,
        gap_source: None,
    }
}
