//! The stochastic linearisation of the tether drag (docs/model.md §15):
//! per tether one equivalent drag velocity β_j (m/s), the same at every
//! frequency, `β_j = (Cd/2) √(8/π) ∫σ_V³ dz / ∫σ_V² dz` with
//! `σ_V(z)² = Σ_nodes w S_η |V_j(z, ω)|²`, V_j the relative velocity per
//! unit wave amplitude solved with `Rd_j(ω) = β_j/ω`.
//!
//! Per frequency the coupled response and V at the grid nodes come from the
//! prepared tether tables ([`crate::tether::prepared::FastString`]: nodes ×
//! (16 + 4) per evaluation whatever the gap modes); where the mode
//! expansion does not hold at this Rd (large string wavenumber |a|) the
//! direct path runs on the solution extended to every mode.
//! Failure modes: an undamped string resonance gives `Err` (the caller
//! reports β not converged).

use super::frequencies::{SeaPoint, SeaTables};
use crate::platform::{coupled_at, DynamicSetup, TetherFlow};
use crate::platform::PreparedTethers;
use crate::tether::prepared::{relative_velocity_of, FastString, TetherState, LOW_MODES, TAIL_RATIO};
use crate::tether::{StringResponse, TetherError, TetherGrid};
use num_complex::Complex64 as C64;
use std::sync::Arc;

/// √(8/π): the Gaussian mean of |v|v over σ_V v.
const GAUSS_FACTOR: f64 = 1.595_769_121_605_730_7;

/// One quadrature node: ω, weight, S_η, the fluid and tables there, S_nd/A.
pub struct Node {
    /// ω (rad/s).
    pub omega: f64,
    /// Quadrature weight (rad/s).
    pub weight: f64,
    /// S_η (m²·s).
    pub s_eta: f64,
    /// Fluid and tether tables.
    pub point: Arc<SeaPoint>,
    /// S/A without tether loads.
    pub surge_nd: C64,
}

/// S/A without tether loads from F_exc/ρw and F_rad/ρw at ω.
pub fn surge_nd_forces(omega: f64, excitation: C64, radiation: C64, setup: &DynamicSetup) -> C64 {
    let rho = setup.dynamics.water_density;
    excitation * rho / (setup.structural_operator(omega) - radiation * rho)
}

/// The tether response at one frequency per unit wave amplitude, at
/// Rd_j = β_j/ω: the surge S/A, and V(s_q) of both tethers passed to
/// `f(j, q, V)` when given. `fixed_surge`: the tethers under the flow and
/// top motion of that surge, strings at Rd = 0, loads ignored (the no-drag
/// tether flow) instead of the coupled solve. `modes`: the gap modes of the
/// full solution (for the direct path).
pub fn respond_node(point: &SeaPoint, setup: &DynamicSetup, source: &SeaTables, beta: [f64; 2], fixed_surge: Option<C64>, f: Option<&mut dyn FnMut(usize, usize, C64)>) -> Result<C64, TetherError> {
    let (fluid, grid) = (&point.fluid, &source.grid);
    let omega = fluid.omega;
    let rd = match fixed_surge {
        Some(_) => [0.0; 2],
        None => [beta[0] / omega, beta[1] / omega],
    };
    let one = C64::new(1.0, 0.0);
    let Some((strings, tables)) = strings_for(point, setup, source, rd)? else {
        return respond_direct(point, setup, source, rd, fixed_surge, f);
    };
    let tables: &PreparedTethers = &tables;
    let ends: Vec<_> = (0..2).map(|j| (strings[j].ends(&tables.flows[j][0]), strings[j].ends(&tables.flows[j][1]))).collect();
    let surge = match fixed_surge {
        Some(s) => s,
        None => {
            let rho = setup.dynamics.water_density;
            let zero = C64::new(0.0, 0.0);
            let (mut load_sc, mut load_rad) = (zero, zero);
            for j in 0..2 {
                let [sc, rad] = &tables.flows[j];
                load_sc += strings[j].load(sc, &ends[j].0, zero);
                load_rad += strings[j].load(rad, &ends[j].1, one);
            }
            (fluid.excitation * rho + load_sc) / (setup.surge_operator(fluid) - load_rad)
        }
    };
    if let Some(f) = f {
        let state = |j: usize| TetherState { string: &strings[j], sc: &tables.flows[j][0], ends_sc: &ends[j].0, rad: &tables.flows[j][1], ends_rad: &ends[j].1 };
        relative_velocity_of([state(0), state(1)], grid, one, surge, surge, f);
    }
    Ok(surge)
}

/// The tables a node's strings run on.
enum Held<'a> {
    Base(&'a PreparedTethers),
    Wide(Arc<PreparedTethers>),
}

impl std::ops::Deref for Held<'_> {
    type Target = PreparedTethers;
    fn deref(&self) -> &PreparedTethers {
        match self {
            Held::Base(t) => t,
            Held::Wide(t) => t,
        }
    }
}

/// Exact modes the expansion needs for a string of wavenumber `a` (1/m)
/// on a gap of length ℓ: λ_L ≥ |a|/√TAIL_RATIO (the caller rounds up to
/// a power of two, and multiplies by 4 while the expansion refuses).
fn low_modes_for(a: C64, length: f64) -> usize {
    let need = a.norm() * length / (std::f64::consts::PI * TAIL_RATIO.sqrt());
    if need.is_finite() { (need.ceil() as usize).max(LOW_MODES) } else { usize::MAX }
}

/// The fast strings of both tethers at Rd and the tables they run on: the
/// point's 16-mode tables, else tables with as many exact modes as the
/// strings' wavenumbers need (four times more while that is short), or
/// None when that would be every mode (the direct path).
fn strings_for<'a>(point: &'a SeaPoint, setup: &DynamicSetup, source: &SeaTables, rd: [f64; 2]) -> Result<Option<(Vec<FastString>, Held<'a>)>, TetherError> {
    let (omega, grid, modes) = (point.fluid.omega, &source.grid, source.modes);
    let try_on = |tables: &PreparedTethers| -> Result<Option<Vec<FastString>>, TetherError> {
        let mut out = Vec::with_capacity(2);
        for (r, flows) in rd.iter().zip(&tables.flows) {
            match FastString::new(&setup.tether, omega, *r, &flows[0])? {
                Some(s) => out.push(s),
                None => return Ok(None),
            }
        }
        Ok(Some(out))
    };
    if let Some(s) = try_on(&point.tables)? {
        return Ok(Some((s, Held::Base(&point.tables))));
    }
    let mut low = LOW_MODES;
    for r in rd {
        low = low.max(low_modes_for(StringResponse::new(&setup.tether, omega, r, 0)?.a, grid.length));
    }
    // A power of two: few distinct counts, so few basis tables to build.
    low = low.checked_next_power_of_two().unwrap_or(usize::MAX);
    while low < modes {
        let tables = point.tables_with_low_modes(source, low);
        if let Some(s) = try_on(&tables)? {
            return Ok(Some((s, Held::Wide(tables))));
        }
        low = low.saturating_mul(4);
    }
    Ok(None)
}

/// [`respond_node`] on the direct path (every gap mode).
fn respond_direct(point: &SeaPoint, setup: &DynamicSetup, source: &SeaTables, rd: [f64; 2], fixed_surge: Option<C64>, f: Option<&mut dyn FnMut(usize, usize, C64)>) -> Result<C64, TetherError> {
    let grid = &source.grid;
    let mut fluid = point.fluid.clone();
    fluid.ensure_gap_modes(source.modes);
    let flow = TetherFlow::new(&fluid, setup);
    match fixed_surge {
        Some(s0) => {
            let mut f = f;
            for j in 0..2 {
                let st = StringResponse::new(&setup.tether, fluid.omega, 0.0, flow.scatter[j].len())?;
                let total = flow.total(j, 1.0, s0);
                let defl = st.solve(&total, s0);
                if let Some(f) = f.as_mut() {
                    st.relative_velocity_nodes(grid, &total, &defl, |q, v| f(j, q, v));
                }
            }
            Ok(s0)
        }
        None => {
            let c = coupled_at(&fluid, setup, &flow, rd)?;
            if let Some(f) = f {
                for j in 0..2 {
                    c.strings[j].relative_velocity_nodes(grid, &c.flow[j], &c.deflections[j], |q, v| f(j, q, v));
                }
            }
            Ok(c.surge)
        }
    }
}

/// β from the per-node variances σ_V² of both tethers.
pub fn beta_of(cd: f64, grid: &TetherGrid, var: &[Vec<f64>; 2]) -> [f64; 2] {
    let mut out = [0.0; 2];
    for j in 0..2 {
        let (mut cubic, mut square) = (0.0, 0.0);
        for (w, v) in grid.weights.iter().zip(&var[j]) {
            square += w * v;
            cubic += w * v * v.sqrt();
        }
        out[j] = if square > 0.0 { 0.5 * cd * GAUSS_FACTOR * cubic / square } else { 0.0 };
    }
    out
}

/// The variances σ_V²(s_q) (m²/s²) on both tethers summed over `nodes`, at
/// fixed β, or (`no_drag`) under the no-drag tether flow.
pub fn tether_variances(nodes: &[Node], setup: &DynamicSetup, source: &SeaTables, beta: [f64; 2], no_drag: bool) -> Result<[Vec<f64>; 2], TetherError> {
    let grid = &source.grid;
    let mut var = [vec![0.0; grid.len()], vec![0.0; grid.len()]];
    for n in nodes {
        let ws = n.weight * n.s_eta;
        let mut add = |j: usize, q: usize, v: C64| var[j][q] += ws * v.norm_sqr();
        respond_node(&n.point, setup, source, beta, no_drag.then_some(n.surge_nd), Some(&mut add))?;
    }
    Ok(var)
}

/// β of the no-drag tether flow (the start of the iteration), None at a
/// string resonance.
pub fn no_drag_beta(nodes: &[Node], setup: &DynamicSetup, source: &SeaTables) -> Option<[f64; 2]> {
    let var = tether_variances(nodes, setup, source, [0.0; 2], true).ok()?;
    let b = beta_of(setup.dynamics.cd, &source.grid, &var);
    b.iter().all(|v| v.is_finite()).then_some(b)
}

/// The map β → β' of the linearisation over `nodes`.
pub fn beta_map(nodes: &[Node], setup: &DynamicSetup, source: &SeaTables, beta: [f64; 2]) -> Result<[f64; 2], TetherError> {
    let var = tether_variances(nodes, setup, source, beta, false)?;
    let g = beta_of(setup.dynamics.cd, &source.grid, &var);
    if g.iter().all(|v| v.is_finite()) {
        Ok(g)
    } else {
        Err(TetherError::StringResonance { omega: 0.0 })
    }
}
