//! Fast tether evaluation for many gap modes, for the Rd fixed point.
//!
//! The particular solution `Z_p = f Σ_m γ_m u_m Y_m`, `γ_m = 1/(T*(λ_m² + a²))`,
//! depends on Rd through f and a², so summed directly it costs
//! nodes × modes per drag iteration. Here the first [`LOW_MODES`] modes are
//! kept exact and the rest expanded,
//! `γ_m = (1/T*) Σ_p (-a²)^p / λ_m^{2p+2}` (p < [`TAIL_TERMS`]),
//! with the mode sums `E_p(s) = Σ_{m ≥ L} u_m cos(λ_m s)/λ_m^{2p+2}` tabulated
//! once per (period, tether) at the quadrature nodes, with the flow itself
//! U(s) and the end values. A drag iteration then costs
//! nodes × (L + TAIL_TERMS), independent of the number of gap modes; the
//! platform's two tethers share one pass over the L mode rows
//! ([`relative_velocity_of`]).
//!
//! Validity: the expansion is used only while `|a²| / λ_L² ≤` [`TAIL_RATIO`]
//! (truncation ≤ ratio^TAIL_TERMS = 1e-16 relative); otherwise
//! [`FastString::new`] returns `Ok(None)` and the caller tabulates again
//! with more exact modes ([`PreparedFlow::with_low_modes`], L about
//! 200 |a| ℓ/π: twice the bound's 100 |a| ℓ/π), or, when that would be all
//! of them, uses the direct path
//! ([`super::StringResponse`]). Everything is linear in the flow, so tables are
//! built per unit incident amplitude (scattering) and per unit surge
//! (radiation) and scaled at use.

// Index loops over the node and mode arrays keep the SIMD-friendly layout explicit.
#![allow(clippy::needless_range_loop)]

use super::{LorentzSums, StringResponse, TetherError, TetherGrid, TetherModel};
use crate::waves;
use num_complex::Complex64 as C64;

/// Gap modes handled exactly at every drag iteration.
pub const LOW_MODES: usize = 16;
/// Terms of the 1/(λ² + a²) expansion for the other modes.
pub const TAIL_TERMS: usize = 4;
/// Largest |a²|/λ_L² for which the expansion is used.
pub const TAIL_RATIO: f64 = 1e-4;

/// One gap flow `U = Σ u_m Y_m` tabulated for fast tether evaluation.
/// Node arrays are stored as separate real and imaginary parts.
#[derive(Clone, Debug)]
pub struct PreparedFlow {
    /// u_m for m < L (m/s per unit amplitude).
    pub low: Vec<C64>,
    /// Re U(s_q), Im U(s_q) at the grid nodes.
    pub nodes: [Vec<f64>; 2],
    /// Re, Im E_p(s_q), p-major (p * nodes + q); empty without a tail.
    pub tail_nodes: [Vec<f64>; 2],
    /// E_p(0) = Σ_{m≥L} u_m / λ_m^{2p+2}.
    pub tail_bottom: [C64; TAIL_TERMS],
    /// E_p(ℓ) = Σ_{m≥L} (-1)^m u_m / λ_m^{2p+2}.
    pub tail_top: [C64; TAIL_TERMS],
    /// λ_L² (1/m²), +∞ without a tail.
    pub first_tail_lambda2: f64,
}

impl PreparedFlow {
    /// Tabulates `u` (all its modes, at most `grid.modes`) on `grid`, the
    /// first [`LOW_MODES`] exact.
    pub fn new(grid: &TetherGrid, u: &[C64]) -> Self {
        Self::with_low_modes(grid, u, LOW_MODES)
    }

    /// [`PreparedFlow::new`] with the first `low` (≥ 1) modes exact: the
    /// expansion then holds up to |a| = √[`TAIL_RATIO`] λ_low, for strings
    /// whose a is beyond the reach of [`LOW_MODES`] (heavy damping or drag,
    /// short periods on long tethers), at nodes × (low + [`TAIL_TERMS`])
    /// per drag iteration.
    pub fn with_low_modes(grid: &TetherGrid, u: &[C64], low: usize) -> Self {
        let nm = u.len().min(grid.modes);
        let low_n = nm.min(low.max(1));
        let n = grid.len();
        let zero = C64::new(0.0, 0.0);
        let has_tail = nm > low_n;
        let mut nodes = [vec![0.0; n], vec![0.0; n]];
        let tail_len = if has_tail { n * TAIL_TERMS } else { 0 };
        let mut tail_nodes = [vec![0.0; tail_len], vec![0.0; tail_len]];
        let mut tail_bottom = [zero; TAIL_TERMS];
        let mut tail_top = [zero; TAIL_TERMS];
        // The end values and the tail coefficients u_m/λ_m^{2p+2} mode by
        // mode, then the node sums over the mode rows (all nodes at once).
        let mut coef = vec![[zero; TAIL_TERMS]; nm.saturating_sub(low_n)];
        for (m, c) in (low_n..nm).zip(coef.iter_mut()) {
            let inv = 1.0 / waves::gap_wavenumber(m, grid.length).powi(2);
            let mut w = u[m] * inv;
            for p in 0..TAIL_TERMS {
                tail_bottom[p] += w;
                if m % 2 == 0 {
                    tail_top[p] += w;
                } else {
                    tail_top[p] -= w;
                }
                c[p] = w;
                w *= inv;
            }
        }
        let [nr, ni] = &mut nodes;
        grid.add_mode_sums(&mut [(nr.as_mut_slice(), ni.as_mut_slice())], 0, [low_n], |_, m| u[m]);
        if has_tail {
            let [tr, ti] = &mut tail_nodes;
            let mut sums = std::iter::once((nr.as_mut_slice(), ni.as_mut_slice())).chain(tr.chunks_exact_mut(n.max(1)).zip(ti.chunks_exact_mut(n.max(1))));
            let mut v: [(&mut [f64], &mut [f64]); 1 + TAIL_TERMS] = std::array::from_fn(|_| sums.next().expect("U and TAIL_TERMS tables"));
            grid.add_mode_sums(&mut v, low_n, [nm; 1 + TAIL_TERMS], |k, m| if k == 0 { u[m] } else { coef[m - low_n][k - 1] });
        }
        let first_tail_lambda2 = if has_tail { waves::gap_wavenumber(low_n, grid.length).powi(2) } else { f64::INFINITY };
        PreparedFlow { low: u[..low_n].to_vec(), nodes, tail_nodes, tail_bottom, tail_top, first_tail_lambda2 }
    }
}

/// The string at one frequency and Rd, in the reduced form.
#[derive(Clone, Debug)]
pub struct FastString {
    /// The exact transfer for the low modes (a, f, loads, resonance checks).
    pub exact: StringResponse,
    /// f (-a²)^p / T* for the tail terms.
    pub tail_coef: [C64; TAIL_TERMS],
}

/// End values of the particular solution of one flow: (α_1, Z_p(0), Z_p(ℓ)).
#[derive(Clone, Copy, Debug)]
pub struct Ends {
    /// Amplitude of the uniform mode α_1 (m).
    pub alpha0: C64,
    /// Z_p at the seabed (m).
    pub bottom: C64,
    /// Z_p at the platform (m).
    pub top: C64,
}

impl FastString {
    /// `Ok(None)` when the expansion is not accurate for this a (use the
    /// direct path); errors on a string resonance of the low modes.
    pub fn new(model: &TetherModel, omega: f64, rd: f64, flow: &PreparedFlow) -> Result<Option<Self>, TetherError> {
        let exact = StringResponse::new(model, omega, rd, flow.low.len())?;
        let a2 = exact.a * exact.a;
        if a2.norm() > TAIL_RATIO * flow.first_tail_lambda2 {
            return Ok(None);
        }
        let mut tail_coef = [C64::new(0.0, 0.0); TAIL_TERMS];
        let mut c = exact.forcing / model.pretension;
        for t in tail_coef.iter_mut() {
            *t = c;
            c *= -a2;
        }
        Ok(Some(FastString { exact, tail_coef }))
    }

    /// (α_1, Z_p(0), Z_p(ℓ)) of `flow` (per its unit amplitude).
    pub fn ends(&self, flow: &PreparedFlow) -> Ends {
        let f = self.exact.forcing;
        let mut bottom = C64::new(0.0, 0.0);
        let mut top = C64::new(0.0, 0.0);
        for (m, (um, gm)) in flow.low.iter().zip(&self.exact.modal_gain).enumerate() {
            let am = f * um * gm;
            bottom += am;
            if m % 2 == 0 {
                top += am;
            } else {
                top -= am;
            }
        }
        for p in 0..TAIL_TERMS {
            bottom += self.tail_coef[p] * flow.tail_bottom[p];
            top += self.tail_coef[p] * flow.tail_top[p];
        }
        Ends { alpha0: f * flow.low[0] * self.exact.modal_gain[0], bottom, top }
    }

    /// Load on the platform (N/m) of `flow` with top motion `top` (m).
    pub fn load(&self, flow: &PreparedFlow, ends: &Ends, top: C64) -> C64 {
        let s = &self.exact;
        let l = s.length();
        let integral = ends.alpha0 * l + (top - ends.top - ends.bottom) * s.half_tanh;
        s.forcing * flow.low[0] * l + s.deflection_load * integral
    }

    /// Lorentz Rd (m) of the total flow `ks·sc + kr·rad` with top motion
    /// `top`; `ends_*` are [`FastString::ends`] of each flow.
    #[allow(clippy::too_many_arguments)]
    pub fn lorentz_rd(&self, cd: f64, grid: &TetherGrid, sc: &PreparedFlow, ends_sc: &Ends, ks: C64, rad: &PreparedFlow, ends_rad: &Ends, kr: C64, top: C64) -> f64 {
        let mut sums = LorentzSums::default();
        self.relative_velocity_nodes(grid, sc, ends_sc, ks, rad, ends_rad, kr, top, |q, v| sums.add(grid.weights[q], v));
        sums.rd(cd, self.exact.omega)
    }

    /// The relative velocity V(s_q) = U + iσZ (m/s) of the total flow
    /// `ks·sc + kr·rad` with top motion `top` at every grid node, passed
    /// to `f(q, V)` in node order (what [`FastString::lorentz_rd`] sums).
    #[allow(clippy::too_many_arguments)]
    pub fn relative_velocity_nodes(&self, grid: &TetherGrid, sc: &PreparedFlow, ends_sc: &Ends, ks: C64, rad: &PreparedFlow, ends_rad: &Ends, kr: C64, top: C64, mut f: impl FnMut(usize, C64)) {
        relative_velocity_of([TetherState { string: self, sc, ends_sc, rad, ends_rad }], grid, ks, kr, top, |_, q, v| f(q, v));
    }
}

/// One tether's part of [`relative_velocity_of`]: its string and its two
/// prepared flows with their [`FastString::ends`].
#[derive(Clone, Copy)]
pub struct TetherState<'a> {
    pub string: &'a FastString,
    pub sc: &'a PreparedFlow,
    pub ends_sc: &'a Ends,
    pub rad: &'a PreparedFlow,
    pub ends_rad: &'a Ends,
}

/// [`FastString::relative_velocity_nodes`] of `K` tethers on one grid
/// (the platform's two), passed to `f(j, q, V)`: tether by tether, each in
/// node order. The low modes' rows are read once for all of them: on a
/// long table (thousands of nodes by hundreds of modes) the drag
/// iteration is bound by reading the rows from memory.
pub fn relative_velocity_of<const K: usize>(tethers: [TetherState; K], grid: &TetherGrid, ks: C64, kr: C64, top: C64, mut f: impl FnMut(usize, usize, C64)) {
    let n = grid.len();
    // V without the homogeneous part, as separate re/im arrays per tether:
    // the flow tables and tails per node, then the low modes mode by mode
    // (the inner loop over nodes carries no dependency and vectorises).
    // On the stack up to 256 nodes (the usual grids), else on the heap.
    let mut stack = [([0.0f64; 256], [0.0f64; 256]); K];
    let mut heap: Vec<(Vec<f64>, Vec<f64>)>;
    let mut v: [(&mut [f64], &mut [f64]); K] = if n <= 256 {
        stack.each_mut().map(|(a, b)| (&mut a[..n], &mut b[..n]))
    } else {
        heap = (0..K).map(|_| (vec![0.0; n], vec![0.0; n])).collect();
        let mut it = heap.iter_mut();
        std::array::from_fn(|_| it.next().map(|(a, b)| (a.as_mut_slice(), b.as_mut_slice())).expect("K arrays"))
    };
    for (t, (vre, vim)) in tethers.iter().zip(v.iter_mut()) {
        let s = &t.string.exact;
        let iw = C64::new(0.0, s.omega);
        let has_tail = [t.sc, t.rad].iter().all(|fl| !fl.tail_nodes[0].is_empty() && fl.tail_nodes[0].len() == n * TAIL_TERMS);
        // U = ks U_sc + kr U_rad, then the tails Σ_p (cs_p E_sc,p + cr_p E_rad,p).
        for (flow, k) in [(t.sc, ks), (t.rad, kr)] {
            let (fr, fi) = (&flow.nodes[0], &flow.nodes[1]);
            for q in 0..n {
                vre[q] += k.re * fr[q] - k.im * fi[q];
                vim[q] += k.re * fi[q] + k.im * fr[q];
            }
            if has_tail {
                for p in 0..TAIL_TERMS {
                    let (er, ei) = (&flow.tail_nodes[0][p * n..(p + 1) * n], &flow.tail_nodes[1][p * n..(p + 1) * n]);
                    let cp = iw * t.string.tail_coef[p] * k;
                    for q in 0..n {
                        vre[q] += cp.re * er[q] - cp.im * ei[q];
                        vim[q] += cp.re * ei[q] + cp.im * er[q];
                    }
                }
            }
        }
    }
    // The exact low modes: α_m = iσ f g_m (u_sc,m ks + u_rad,m kr), each
    // row added to every tether that holds mode m.
    // The exact low modes: α_m = iσ f g_m (u_sc,m ks + u_rad,m kr).
    let nl: [usize; K] = std::array::from_fn(|j| tethers[j].sc.low.len().min(tethers[j].rad.low.len()));
    grid.add_mode_sums(&mut v, 0, nl, |j, m| {
        let (t, s) = (&tethers[j], &tethers[j].string.exact);
        C64::new(0.0, s.omega) * s.forcing * s.modal_gain[m] * (t.sc.low[m] * ks + t.rad.low[m] * kr)
    });
    for (j, (t, (vre, vim))) in tethers.iter().zip(&v).enumerate() {
        let s = &t.string.exact;
        let iw = C64::new(0.0, s.omega);
        let zb = t.ends_sc.bottom * ks + t.ends_rad.bottom * kr;
        let zt = t.ends_sc.top * ks + t.ends_rad.top * kr;
        let inv_d = 1.0 / s.denom;
        let top_c = iw * (top - zt) * inv_d;
        let bottom_c = iw * zb * inv_d;
        let e_l = (-s.a * grid.length).exp();
        // top_c (y - x e^{-aℓ}) - bottom_c (x - y e^{-aℓ}) = y P - x Q.
        let hp = top_c + bottom_c * e_l;
        let hq = top_c * e_l + bottom_c;
        grid.for_each_node(s.a, |q, xq, yq| f(j, q, C64::new(vre[q], vim[q]) + yq * hp - xq * hq));
    }
}
