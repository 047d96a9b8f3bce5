//! The surge equation at fixed drag coefficients (Rd1, Rd2): the
//! frequency-independent constants of one dynamic configuration
//! ([`DynamicSetup`]), the gap flow at the tethers ([`TetherFlow`]), and the
//! coupled solution by the direct sum over all gap modes ([`coupled_at`]:
//! for fixed Rd every term is linear in S, so S is one division). The
//! direct sum is the reference of the response path and gives the tether
//! deflection profiles ([`tether_profile`]).
//!
//! Units as in [`crate::platform`]. Failure modes: an undamped tether string
//! resonance at the given Rd ([`crate::tether::TetherError`]).

use crate::fluid::FluidSolution;
use super::PointResponse;
use crate::params::{Dynamics, Geometry, Mooring};
use crate::tether::{Deflection, StringResponse, TetherModel};
use num_complex::Complex64 as C64;

/// Frequency-independent constants of one dynamic configuration.
#[derive(Clone, Debug)]
pub struct DynamicSetup {
    /// Geometry.
    pub geometry: Geometry,
    /// Dynamic inputs.
    pub dynamics: Dynamics,
    /// Derived K*, T*, ...
    pub mooring: Mooring,
    /// Tether constants.
    pub tether: TetherModel,
}

impl DynamicSetup {
    /// Collects the constants (inputs must be validated).
    pub fn new(geometry: &Geometry, dynamics: &Dynamics) -> Self {
        let mooring = dynamics.mooring(geometry);
        DynamicSetup { geometry: *geometry, dynamics: *dynamics, mooring, tether: TetherModel::new(geometry, dynamics, &mooring) }
    }

    /// The structural part of the surge operator, K* − σ²M (N/m² per m of
    /// surge, i.e. N/m per m), at σ = `omega` (rad/s).
    pub fn structural_operator(&self, omega: f64) -> C64 {
        C64::new(self.mooring.stiffness - omega * omega * self.dynamics.mass, 0.0)
    }

    /// The surge operator without tether loads, K* − σ²M − ρw F_rad/ρw
    /// (N/m per m of surge): `surge_operator · S = F_exc A + tether loads`
    /// (docs/model.md §7).
    pub fn surge_operator(&self, fluid: &FluidSolution) -> C64 {
        self.structural_operator(fluid.omega) - fluid.radiation * self.dynamics.water_density
    }

    /// Tether x positions (m).
    pub fn tether_positions(&self) -> [f64; 2] {
        let b = self.geometry.half_width;
        [-b + self.dynamics.inset, b - self.dynamics.inset]
    }
}

/// Flow at both tethers, as (scattering per unit A, radiation per unit S).
#[derive(Clone, Debug)]
pub struct TetherFlow {
    /// Per tether: scattering modal amplitudes per unit A (1/s).
    pub scatter: [Vec<C64>; 2],
    /// Per tether: radiation modal amplitudes per unit S (1/s).
    pub radiation: [Vec<C64>; 2],
}

impl TetherFlow {
    /// Evaluates the gap flow of `fluid` at the tether positions.
    pub fn new(fluid: &FluidSolution, setup: &DynamicSetup) -> Self {
        let [x1, x2] = setup.tether_positions();
        let (s1, r1) = fluid.gap_velocity(x1);
        let (s2, r2) = fluid.gap_velocity(x2);
        TetherFlow { scatter: [s1, s2], radiation: [r1, r2] }
    }

    /// The total flow modes at tether `j` (0 or 1), `A U^sc + S U^rad` (m/s),
    /// for wave amplitude `amplitude` (m) and surge `surge` (m).
    pub fn total(&self, j: usize, amplitude: f64, surge: C64) -> Vec<C64> {
        self.scatter[j].iter().zip(&self.radiation[j]).map(|(s, r)| s * amplitude + r * surge).collect()
    }
}

/// One evaluation of the coupled equation at fixed (Rd1, Rd2).
pub struct Coupled {
    /// S (m).
    pub surge: C64,
    /// String transfers of both tethers.
    pub strings: [StringResponse; 2],
    /// Total flow modes at each tether, A U^sc + S U^rad (m/s).
    pub flow: [Vec<C64>; 2],
    /// Deflections of both tethers.
    pub deflections: [Deflection; 2],
    /// Tether loads (N/m).
    pub loads: [C64; 2],
}

/// Solves the platform equation for fixed Rd (one division).
pub fn coupled_at(fluid: &FluidSolution, setup: &DynamicSetup, flow: &TetherFlow, rd: [f64; 2]) -> Result<Coupled, crate::tether::TetherError> {
    let omega = fluid.omega;
    let rho = setup.dynamics.water_density;
    let a = setup.dynamics.amplitude;
    let nm = flow.scatter[0].len();
    let s0 = StringResponse::new(&setup.tether, omega, rd[0], nm)?;
    let s1 = StringResponse::new(&setup.tether, omega, rd[1], nm)?;
    let strings = [s0, s1];
    let zero = C64::new(0.0, 0.0);
    let one = C64::new(1.0, 0.0);
    // Everything is linear in A and S at fixed Rd: solve each tether for the
    // scattering flow per unit A (S = 0) and for unit surge, then combine.
    let d_sc = [strings[0].solve(&flow.scatter[0], zero), strings[1].solve(&flow.scatter[1], zero)];
    let d_rad = [strings[0].solve(&flow.radiation[0], one), strings[1].solve(&flow.radiation[1], one)];
    let f0 = [strings[0].load(&flow.scatter[0], &d_sc[0]), strings[1].load(&flow.scatter[1], &d_sc[1])];
    let f1 = [strings[0].load(&flow.radiation[0], &d_rad[0]), strings[1].load(&flow.radiation[1], &d_rad[1])];
    let lhs = setup.surge_operator(fluid) - f1[0] - f1[1];
    let surge = (fluid.excitation * rho + f0[0] + f0[1]) * a / lhs;
    let combine = |j: usize| -> (Vec<C64>, Deflection) {
        let flow_j = flow.total(j, a, surge);
        let alpha = d_sc[j].alpha.iter().zip(&d_rad[j].alpha).map(|(s, r)| s * a + r * surge).collect();
        let defl = Deflection {
            alpha,
            top: surge,
            zp_bottom: d_sc[j].zp_bottom * a + d_rad[j].zp_bottom * surge,
            zp_top: d_sc[j].zp_top * a + d_rad[j].zp_top * surge,
        };
        (flow_j, defl)
    };
    let (fl0, de0) = combine(0);
    let (fl1, de1) = combine(1);
    let flows = [fl0, fl1];
    let d = [de0, de1];
    let loads = [f0[0] * a + f1[0] * surge, f0[1] * a + f1[1] * surge];
    Ok(Coupled { surge, strings, flow: flows, deflections: d, loads })
}

/// Platform response without tether loads (Lee & Lee's model with the
/// elastic K*): `S = A F_exc / (K* - σ²M - F_rad)`.
pub fn surge_without_drag(fluid: &FluidSolution, setup: &DynamicSetup) -> C64 {
    let rho = setup.dynamics.water_density;
    fluid.excitation * (rho * setup.dynamics.amplitude) / setup.surge_operator(fluid)
}

/// Tether deflection Z_j(z) (m, complex) at heights `z` (m, -h ≤ z ≤ -d) for
/// the converged response `point`; `tether` is 0 (x = -b + ε) or 1 (x = b - ε).
pub fn tether_profile(fluid: &FluidSolution, setup: &DynamicSetup, point: &PointResponse, tether: usize, z: &[f64]) -> Result<Vec<C64>, crate::tether::TetherError> {
    let flow = TetherFlow::new(fluid, setup);
    let c = coupled_at(fluid, setup, &flow, point.rd)?;
    let h = setup.geometry.depth;
    Ok(z.iter().map(|&zz| c.strings[tether].deflection_at(&c.deflections[tether], zz + h)).collect())
}

