//! Tether tables of a period's gap flow at both tethers ([`PreparedTethers`],
//! one [`PreparedFlow`] per tether and per flow: scattering per unit A,
//! radiation per unit S), and their arithmetic: every table field is linear
//! in the gap flow, so the tables of an interpolated period are the
//! interpolation's combination of the nodes' tables ([`combine_tables`]),
//! and a Galerkin period's are the combination of its basis flows' tables
//! ([`BasisTables`], built once per geometry and inset).
//!
//! Units: the tables hold the flow ∂ψ/∂x modes (1/s per unit amplitude)
//! and their mode sums on the grid's nodes. Failure modes: none (a
//! Galerkin solution without basis flows falls back to tabulating each
//! period, [`tether_tables`]).

use super::prepared::{PreparedFlow, LOW_MODES, TAIL_TERMS};
use super::TetherGrid;
use crate::fluid::FluidSolution;

/// Gap flows of both tethers tabulated on a grid: `flows[j] = [scattering
/// per unit A, radiation per unit S]`. Depends on the fluid solution, the
/// inset and the grid only, so a curve can cache it across mass, amplitude,
/// material, diameter, Cd, Cm and damping changes.
#[derive(Clone, Debug)]
pub struct PreparedTethers {
    /// Per tether: [scattering, radiation].
    pub flows: [[PreparedFlow; 2]; 2],
}

impl PreparedTethers {
    /// Tabulates the gap flow of `fluid` at both tethers.
    pub fn new(fluid: &FluidSolution, inset: f64, grid: &TetherGrid) -> Self {
        Self::with_low_modes(fluid, inset, grid, LOW_MODES)
    }

    /// [`PreparedTethers::new`] with the first `low` modes exact
    /// ([`PreparedFlow::with_low_modes`]).
    pub fn with_low_modes(fluid: &FluidSolution, inset: f64, grid: &TetherGrid, low: usize) -> Self {
        let b = fluid.geometry.half_width;
        let (s1, r1) = fluid.gap_velocity(-b + inset);
        let (s2, r2) = fluid.gap_velocity(b - inset);
        let rad1 = PreparedFlow::with_low_modes(grid, &r1, low);
        // Surge radiation is odd in x, so its flow ∂ψ/∂x is even: the same
        // at both tethers (bitwise, for solvers that store it symmetrically).
        let rad2 = if r1 == r2 { rad1.clone() } else { PreparedFlow::with_low_modes(grid, &r2, low) };
        PreparedTethers { flows: [[PreparedFlow::with_low_modes(grid, &s1, low), rad1], [PreparedFlow::with_low_modes(grid, &s2, low), rad2]] }
    }
}

/// Σ c_j tables[j] (every table field is linear in the gap flow).
pub fn combine_tables(tables: &[PreparedTethers], w: &[(usize, f64)]) -> PreparedTethers {
    let mix = |pick: &dyn Fn(&PreparedTethers) -> &PreparedFlow| -> PreparedFlow {
        let mut out = zeros_like(pick(&tables[w[0].0]));
        for &(j, c) in w {
            accumulate(&mut out, pick(&tables[j]), num_complex::Complex64::new(c, 0.0));
        }
        out
    };
    let rad = mix(&|t| &t.flows[0][1]);
    let shared = tables.iter().all(|t| t.flows[0][1].nodes == t.flows[1][1].nodes && t.flows[0][1].low == t.flows[1][1].low);
    let rad2 = if shared { rad.clone() } else { mix(&|t| &t.flows[1][1]) };
    PreparedTethers { flows: [[mix(&|t| &t.flows[0][0]), rad], [mix(&|t| &t.flows[1][0]), rad2]] }
}

/// Σ_i c_i tables[i] with complex c_i (zero terms skipped).
pub fn mix_flows(tables: &[PreparedFlow], c: &[num_complex::Complex64]) -> PreparedFlow {
    let mut out = zeros_like(&tables[0]);
    for (f, &w) in tables.iter().zip(c) {
        if w != num_complex::Complex64::new(0.0, 0.0) {
            accumulate(&mut out, f, w);
        }
    }
    out
}

/// a + sign·b for tables on the same grid (sign ±1).
pub fn add_flows(a: &PreparedFlow, b: &PreparedFlow, sign: f64) -> PreparedFlow {
    let mut out = a.clone();
    accumulate(&mut out, b, num_complex::Complex64::new(sign, 0.0));
    out
}

/// A table of zeros shaped like `first`.
fn zeros_like(first: &PreparedFlow) -> PreparedFlow {
    let zero = num_complex::Complex64::new(0.0, 0.0);
    PreparedFlow {
        low: vec![zero; first.low.len()],
        nodes: [vec![0.0; first.nodes[0].len()], vec![0.0; first.nodes[1].len()]],
        tail_nodes: [vec![0.0; first.tail_nodes[0].len()], vec![0.0; first.tail_nodes[1].len()]],
        tail_bottom: [zero; TAIL_TERMS],
        tail_top: [zero; TAIL_TERMS],
        first_tail_lambda2: first.first_tail_lambda2,
    }
}

/// out += w·f, the one arithmetic of the tables (the node arrays hold the
/// real and imaginary parts apart; a real w scales each alone).
fn accumulate(out: &mut PreparedFlow, f: &PreparedFlow, w: num_complex::Complex64) {
    let scale = |v: num_complex::Complex64| if w.im == 0.0 { v * w.re } else { v * w };
    for (o, v) in out.low.iter_mut().zip(&f.low) {
        *o += scale(*v);
    }
    for (src, dst) in [(&f.nodes, &mut out.nodes), (&f.tail_nodes, &mut out.tail_nodes)] {
        let [dr, di] = dst;
        if w.im == 0.0 {
            for (o, x) in dr.iter_mut().zip(&src[0]) {
                *o += w.re * x;
            }
            for (o, y) in di.iter_mut().zip(&src[1]) {
                *o += w.re * y;
            }
        } else {
            for (((r, i), x), y) in dr.iter_mut().zip(di.iter_mut()).zip(&src[0]).zip(&src[1]) {
                *r += w.re * x - w.im * y;
                *i += w.re * y + w.im * x;
            }
        }
    }
    for p in 0..TAIL_TERMS {
        out.tail_bottom[p] += scale(f.tail_bottom[p]);
        out.tail_top[p] += scale(f.tail_top[p]);
    }
}

/// -t (bitwise: tabulation is linear and rounding is symmetric).
pub fn negated(t: &PreparedFlow) -> PreparedFlow {
    let mut out = t.clone();
    out.low.iter_mut().for_each(|v| *v = -*v);
    for r in 0..2 {
        out.nodes[r].iter_mut().for_each(|v| *v = -*v);
        out.tail_nodes[r].iter_mut().for_each(|v| *v = -*v);
    }
    out.tail_bottom.iter_mut().chain(out.tail_top.iter_mut()).for_each(|v| *v = -*v);
    out
}

/// Tether tables of each basis flow of a Galerkin geometry
/// ([`crate::fluid::GapSource::basis_flows`]) at both tethers; per period
/// the tables are Σ (-g/σ) s_i (table i), radiation likewise with r_i.
///
/// The tethers sit symmetrically (x = ∓(b - ε)) and each basis flow is even
/// or odd in x, so its ∂ψ/∂x modes at the second tether are bitwise ± those
/// at the first (checked, `signs`): the second tether's basis tables are
/// then ± the first's, and per period the flows are P ± Q with P (Q) the
/// mix over the basis flows of sign + (-): one pass over the basis tables
/// for both tethers instead of two.
pub struct BasisTables {
    /// [tether][basis function].
    tables: [Vec<PreparedFlow>; 2],
    /// Whether the radiation tables agree bitwise at both tethers.
    radiation_shared: bool,
    /// Sign of each basis flow's tables at the second tether against the
    /// first, when every one is ±1 bitwise.
    signs: Option<Vec<f64>>,
}

impl BasisTables {
    pub fn new(f: &FluidSolution, inset: f64, grid: &TetherGrid) -> Option<Self> {
        Self::with_low_modes(f, inset, grid, crate::tether::prepared::LOW_MODES)
    }

    /// [`BasisTables::new`] with the first `low` modes exact ([`PreparedFlow::with_low_modes`]).
    pub fn with_low_modes(f: &FluidSolution, inset: f64, grid: &TetherGrid, low: usize) -> Option<Self> {
        let basis = f.gap_source.as_ref()?.basis_flows(f.gap_modes())?;
        let (b, l) = (f.geometry.half_width, f.geometry.gap());
        // The decay factors at each tether once for all the basis flows.
        let modes = basis.iter().map(|g| g.left.len()).max().unwrap_or(0);
        let (e1, e2) = (crate::fluid::GapDecay::new(-b + inset, b, l, modes), crate::fluid::GapDecay::new(b - inset, b, l, modes));
        let d1: Vec<Vec<num_complex::Complex64>> = basis.iter().map(|g| g.dpsi_dx_at(&e1)).collect();
        let d2: Vec<Vec<num_complex::Complex64>> = basis.iter().map(|g| g.dpsi_dx_at(&e2)).collect();
        let signs: Option<Vec<f64>> = d1
            .iter()
            .zip(&d2)
            .map(|(p, q)| {
                if p == q {
                    Some(1.0)
                } else if p.iter().zip(q).all(|(x, y)| *x == -*y) {
                    Some(-1.0)
                } else {
                    None
                }
            })
            .collect();
        let t1: Vec<PreparedFlow> = d1.iter().map(|u| PreparedFlow::with_low_modes(grid, u, low)).collect();
        let t2: Vec<PreparedFlow> = match &signs {
            Some(sg) => t1.iter().zip(sg).map(|(t, &s)| if s > 0.0 { t.clone() } else { negated(t) }).collect(),
            None => d2.iter().map(|u| PreparedFlow::with_low_modes(grid, u, low)).collect(),
        };
        let tables = [t1, t2];
        let (_, r) = f.gap_source.as_ref()?.basis_coefficients()?;
        let radiation_shared = tables[0].iter().zip(&tables[1]).zip(&r).all(|((p, q), c)| c.norm() == 0.0 || (p.nodes == q.nodes && p.tail_nodes == q.tail_nodes && p.low == q.low));
        Some(BasisTables { tables, radiation_shared, signs })
    }

    /// Both tethers' flows for coefficients `c` (see the type's header).
    pub fn pair(&self, c: &[num_complex::Complex64], shared: bool) -> (PreparedFlow, PreparedFlow) {
        let zero = num_complex::Complex64::new(0.0, 0.0);
        match &self.signs {
            Some(sg) if !shared => {
                let plus: Vec<_> = c.iter().zip(sg).map(|(&v, &s)| if s > 0.0 { v } else { zero }).collect();
                let minus: Vec<_> = c.iter().zip(sg).map(|(&v, &s)| if s < 0.0 { v } else { zero }).collect();
                let (any_p, any_m) = (plus.iter().any(|v| *v != zero), minus.iter().any(|v| *v != zero));
                match (any_p, any_m) {
                    (_, false) => {
                        let p = mix_flows(&self.tables[0], &plus);
                        (p.clone(), p)
                    }
                    (false, true) => {
                        let q = mix_flows(&self.tables[0], &minus);
                        let n = negated(&q);
                        (q, n)
                    }
                    (true, true) => {
                        let p = mix_flows(&self.tables[0], &plus);
                        let q = mix_flows(&self.tables[0], &minus);
                        (add_flows(&p, &q, 1.0), add_flows(&p, &q, -1.0))
                    }
                }
            }
            _ => {
                let one = mix_flows(&self.tables[0], c);
                let two = if shared { one.clone() } else { mix_flows(&self.tables[1], c) };
                (one, two)
            }
        }
    }

    pub fn tethers(&self, f: &FluidSolution) -> Option<PreparedTethers> {
        let (s, r) = f.gap_source.as_ref()?.basis_coefficients()?;
        let scale = -f.geometry.gravity / f.omega;
        let s: Vec<_> = s.iter().map(|c| c * scale).collect();
        let r: Vec<_> = r.iter().map(|c| c * scale).collect();
        let (rad1, rad2) = self.pair(&r, self.radiation_shared);
        let (sc1, sc2) = self.pair(&s, false);
        Some(PreparedTethers { flows: [[sc1, rad1], [sc2, rad2]] })
    }
}

/// U at a grid's nodes of the Galerkin basis flows the surge radiation is
/// made of, at both tethers: a period's radiation flow there is their
/// combination with its coefficients ([`RadiationNodeTables::at`]), one
/// mode sum per basis flow for a whole period range instead of one per
/// period (the nonlinear balance's harmonics). The basis flows without a
/// radiation coefficient (the scattering's) are not tabulated. Measured
/// against the sum over the gap modes: 4e-12 relative (tests/nonlinear.rs);
/// the scattering flow, combined from more basis flows, lost 3e-11 at
/// T = 2 s, so it is not tabulated.
pub struct RadiationNodeTables {
    /// [tether][basis flow]: U at the nodes per unit coefficient (None:
    /// no radiation coefficient at the solution the tables were built from).
    nodes: [Vec<Option<Vec<num_complex::Complex64>>>; 2],
    /// The grid's node count.
    len: usize,
}

impl RadiationNodeTables {
    /// The tables of `f`'s basis flows on `grid`, with `decay` the gap
    /// modes' factors at the two tethers (None without a Galerkin basis).
    pub fn new(f: &FluidSolution, grid: &TetherGrid, decay: &[crate::fluid::GapDecay; 2]) -> Option<Self> {
        let source = f.gap_source.as_ref()?;
        let basis = source.basis_flows(f.gap_modes())?;
        let (_, r) = source.basis_coefficients()?;
        let zero = num_complex::Complex64::new(0.0, 0.0);
        let (mut one, mut two) = (Vec::with_capacity(basis.len()), Vec::with_capacity(basis.len()));
        for (g, &c) in basis.iter().zip(&r) {
            if c == zero {
                one.push(None);
                two.push(None);
                continue;
            }
            let (u1, u2) = (g.dpsi_dx_at(&decay[0]), g.dpsi_dx_at(&decay[1]));
            let n1 = grid.mode_sum_at_nodes(&u1);
            // The radiation's flow is even in x: the same modes at both
            // tethers, then one node sum for both.
            two.push(Some(if u2 == u1 { n1.clone() } else { grid.mode_sum_at_nodes(&u2) }));
            one.push(Some(n1));
        }
        Some(RadiationNodeTables { nodes: [one, two], len: grid.len() })
    }

    /// U at the nodes of `f`'s radiation flow per unit S (m/s), per tether;
    /// None when `f` has no Galerkin basis or a radiation coefficient on a
    /// basis flow these tables left out.
    pub fn at(&self, f: &FluidSolution) -> Option<[Vec<num_complex::Complex64>; 2]> {
        let (_, r) = f.gap_source.as_ref()?.basis_coefficients()?;
        let scale = -f.geometry.gravity / f.omega;
        let zero = num_complex::Complex64::new(0.0, 0.0);
        let mix = |tables: &[Option<Vec<num_complex::Complex64>>]| -> Option<Vec<num_complex::Complex64>> {
            let mut out = vec![zero; self.len];
            for (t, &c) in tables.iter().zip(&r) {
                if c == zero {
                    continue;
                }
                let t = t.as_ref()?;
                let w = c * scale;
                for (o, x) in out.iter_mut().zip(t) {
                    *o += w * x;
                }
            }
            Some(out)
        };
        Some([mix(&self.nodes[0])?, mix(&self.nodes[1])?])
    }
}

/// Tether tables of every solution in `fluid`: from the Galerkin basis
/// tables when the solutions have them (built once, combined per solution),
/// else tabulated per solution.
pub fn tether_tables(fluid: &[FluidSolution], inset: f64, grid: &TetherGrid) -> Vec<PreparedTethers> {
    let basis = fluid.first().and_then(|f| BasisTables::new(f, inset, grid));
    fluid.iter().map(|f| basis.as_ref().and_then(|t| t.tethers(f)).unwrap_or_else(|| PreparedTethers::new(f, inset, grid))).collect()
}

/// Number of f64 the tables hold.
pub fn table_len(t: &PreparedTethers) -> usize {
    t.flows.iter().flatten().map(|f| 2 * f.nodes[0].len() + 2 * f.tail_nodes[0].len() + 2 * f.low.len()).sum()
}

