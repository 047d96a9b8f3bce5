//! The platform in an irregular sea: a JONSWAP wave spectrum, tether drag
//! linearised for the whole spectrum (stochastic, Gaussian linearisation),
//! the surge response spectrum and its statistics (docs/model.md §15).
//!
//! Conventions: time factor `e^{-iσt}` as everywhere; ω (rad/s) is the wave
//! frequency σ of one spectral component; spectra are one-sided, per rad/s
//! (m²·s), `m_n = ∫₀^∞ ω^n S(ω) dω`.
//!
//! Parts: [`spectrum`] (JONSWAP normalised to 4√m0 = Hs, a Gaussian test
//! band), [`linearisation`] (β_j and its map), [`quadrature`] (the adaptive
//! response quadrature and its tail), [`frequencies`] (the fluid and tether
//! tables at any ω, from the curve's machinery), [`realisation`] (one
//! random-phase realisation and its time series). This module runs them:
//! [`crate::sweep::Solver::sea`], on the Solver's fluid planner (the sea
//! depends on the solver, not the reverse).
//!
//! **Stochastic linearisation.** The Morison drag ½ρw D Cd |v|v of a
//! Gaussian relative velocity v of standard deviation σ_V is replaced by
//! ½ρw D Cd √(8/π) σ_V v (equal mean work), weighted along the tether like
//! the regular-wave Lorentz condition:
//! `β_j = (Cd/2) √(8/π) ∫σ_V³ dz / ∫σ_V² dz`, `σ_V(z)² = ∫|V_j|² S_η dω`,
//! V_j solved with `Rd_j(ω) = β_j/ω`. The regular-wave Rd is defined by
//! `ρw D σ Rd = ½ρw D Cd (8/(3π)) ∫|V|³/∫|V|²`, so β = σ Rd with the
//! harmonic 8/(3π)|V| replaced by the Gaussian √(8/π) σ_V: for a narrow
//! band at ω₀, β is σ Rd of the regular wave of amplitude
//! `A = (3√π/4) √(2 m0)`. β is the fixed point of a map coupling all
//! frequencies, solved by the regular-wave safeguarded iteration
//! ([`crate::platform::iterate_drag_map`], relative tolerance
//! [`crate::platform::RD_TOLERANCE`]) from β of the no-drag tether flow.
//!
//! **Response**: `S_ζ(ω) = |S(ω)/A|² S_η(ω)` with the sea's β, and without
//! tether loads; m0, m2, significant amplitude 2√m0, mean zero-crossing
//! period Tz = 2π√(m0/m2), most probable maximum in a storm of duration D
//! `√(2 m0 ln(D/Tz))` (D ≥ Tz, else an error "duration").
//!
//! **Frequencies.** The fluid quantities come from the fluid planner's fit
//! over [ω_floor, ω_b] (per geometry: a sea-state, mass or tether move
//! solves no fluid problem), with the gap series a tether at the inset needs
//! (converged over the page's inset range) and the prepared tether tables.
//! The response integrals use composite 8-point Gauss–Legendre panels in ω
//! on a fixed lattice of the fluid range, bisected where a panel's estimate
//! differs from that of its halves by more than its share of the tolerance
//! (1e-9 of m0 and m2, with and without drag; β re-solved after every
//! refinement). Above ω_b (wall force ∝ 1/k, |S/A|² ∝ ω⁻⁸) the response is
//! extrapolated as the power law fitted at ω_b; the difference to the ω⁻⁸
//! law is counted in `accuracy`. σ_V² is truncated at ω_b (the tether flow
//! decays like e^{-kd} ≤ e^{-24} there; the top motion like ω⁻⁴).
//!
//! Failure modes: a β iteration that does not converge is reported
//! (`converged` false, `status` "not_converged", the residual); an undamped
//! tether string resonance inside the fluid range with Cd = 0 and C = 0 makes
//! σ_V² singular (reported as not converged / null transfer points). A Tp so
//! short that the spectral peak lies above half the fluid range is refused
//! ("tp") before any fluid solve.

pub mod frequencies;
pub mod linearisation;
pub mod quadrature;
pub mod realisation;
pub mod spectrum;

pub use frequencies::{fluid_cutoff, fluid_floor, TP_MAX};
pub use spectrum::{Jonswap, WaveSpectrum, SUPPORT_LEVEL};

use crate::fluid::SpectralEntry;
use crate::params::{Dynamics, FluidMethod, Geometry, ParamError};
use crate::platform::{iterate_drag_map, DragOutcome, DynamicSetup};
use crate::sweep::Solver;
use crate::tether::{StringResponse, TetherGrid};
use frequencies::SeaTables;
use linearisation::{beta_map, no_drag_beta, respond_node, surge_nd_forces, Node};
use quadrature::{quad_error, refine, tail, Quadrature};
use serde::Serialize;
use std::collections::HashMap;
use std::f64::consts::PI;

/// Relative tolerance of the response quadrature on m0 and m2 ([`Solver::sea`]).
pub const QUADRATURE_TOLERANCE: f64 = 1e-9;
/// Most refinement rounds (β re-solved after each).
const ROUNDS: usize = 5;

/// A sea state (JONSWAP) and the storm duration. Its defaults and valid
/// ranges are the rows of [`crate::inputs::SEA_FIELDS`] (the one table of
/// parameters; the fields here are in the table's order).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SeaState {
    /// Significant wave height Hs = 4√m0 (m).
    pub hs: f64,
    /// Peak period Tp (s).
    pub tp: f64,
    /// Peak enhancement γ (1 = Pierson–Moskowitz).
    pub gamma: f64,
    /// Storm duration D (s) for the most probable maximum.
    pub duration: f64,
}

impl Default for SeaState {
    /// The table's defaults: Hs = 0.2 m (the base case's A = 0.1 m as
    /// Hs/2), Tp = 9.6 s (near the base case's surge resonance), γ = 3.3,
    /// D = 3 h.
    fn default() -> Self {
        let mut sea = SeaState { hs: f64::NAN, tp: f64::NAN, gamma: f64::NAN, duration: f64::NAN };
        for f in crate::inputs::SEA_FIELDS {
            *sea.slot(f.name).expect("a sea field") = f.default_number().expect("a numeric default");
        }
        sea
    }
}

impl SeaState {
    /// The field called `name` (`hs`, `tp`, `gamma`, `duration`).
    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "hs" => &mut self.hs,
            "tp" => &mut self.tp,
            "gamma" => &mut self.gamma,
            "duration" => &mut self.duration,
            _ => return None,
        })
    }

    /// Sets the field `name` of [`crate::inputs::SEA_FIELDS`] to `value`
    /// (unchecked: [`SeaState::validate`] judges it); `None` if there is no
    /// such field.
    pub fn set(&mut self, name: &str, value: f64) -> Option<()> {
        *self.slot(name)? = value;
        Some(())
    }

    /// Checks every field against its row of [`crate::inputs::SEA_FIELDS`]:
    /// hs ∈ (0, 100] m, tp ∈ (0, [`TP_MAX`]] s, γ ∈ [1, 20], duration ∈
    /// (0, 1e7] s (D ≥ Tz is checked after the solve). The error names the
    /// field and quotes the table's range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let mut sea = *self;
        for f in crate::inputs::SEA_FIELDS {
            f.check(*sea.slot(f.name).expect("a sea field"))?;
        }
        Ok(())
    }
}

/// Spectral moments and statistics of the surge.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct SurgeStats {
    /// m0 (m²).
    pub m0: f64,
    /// m2 (m²/s²).
    pub m2: f64,
    /// 2√m0 (m).
    pub significant_amplitude: f64,
    /// Tz = 2π√(m0/m2) (s).
    pub tz: f64,
    /// √(2 m0 ln(D/Tz)) (m).
    pub mpm: f64,
}

impl SurgeStats {
    fn new(m0: f64, m2: f64, duration: f64) -> Self {
        let tz = 2.0 * PI * (m0 / m2).sqrt();
        SurgeStats { m0, m2, significant_amplitude: 2.0 * m0.sqrt(), tz, mpm: (2.0 * m0 * (duration / tz).ln()).sqrt() }
    }
}

/// The sea state as solved.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct SeaEcho {
    /// Hs (m).
    pub hs: f64,
    /// Tp (s).
    pub tp: f64,
    /// γ (null for a test spectrum).
    pub gamma: f64,
    /// m0 of S_η (m²).
    pub m0: f64,
    /// D (s).
    pub duration: f64,
}

/// One node of the response spectrum.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct SpectrumPoint {
    /// ω (rad/s).
    pub omega: f64,
    /// Quadrature weight of this node (rad/s): m_n = Σ weight ω^n S.
    pub weight: f64,
    /// S_η (m²·s).
    pub s_eta: f64,
    /// S_ζ with the sea's β (m²·s).
    pub s_surge: f64,
    /// S_ζ without tether loads (m²·s).
    pub s_surge_no_drag: f64,
}

/// The sea state's linearised transfer at one period.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct TransferPoint {
    /// T (s).
    pub period: f64,
    /// ω (rad/s).
    pub omega: f64,
    /// |S|/A with Rd_j = β_j/ω (null at a tether string resonance).
    pub surge_over_a: Option<f64>,
    /// |S|/A without tether loads.
    pub surge_over_a_no_drag: f64,
}

/// `tlp sea` / `Solver::sea`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SeaResponse {
    /// "galerkin" or "plain".
    pub method: &'static str,
    /// The sea state.
    pub sea: SeaEcho,
    /// Surge statistics with drag.
    pub surge: SurgeStats,
    /// Surge statistics without tether loads.
    pub surge_no_drag: SurgeStats,
    /// [β1, β2] (m/s).
    pub beta: [f64; 2],
    /// Map evaluations of the β iteration (all refinement rounds).
    pub iterations: usize,
    /// Whether β converged.
    pub converged: bool,
    /// "converged" or "not_converged".
    pub status: &'static str,
    /// Relative residual of β, max|G(β) - β|/max|G(β)|.
    pub residual: f64,
    /// Estimated relative error of the significant amplitudes (quadrature
    /// and high-frequency tail; not the fluid interpolation, ≤ 1e-10).
    pub accuracy: f64,
    /// Whether the Galerkin gap series at the tethers is truncated, as for
    /// the curve (`fluid::galerkin::gap_series_converged`): only at insets
    /// below 20ℓ/(50 000π) (2.3 mm at ℓ = 18 m) are β and the drag
    /// statistics not converged in the mode count. Always false for plain
    /// matching.
    pub gap_truncated: bool,
    /// The response spectrum at the quadrature nodes.
    pub spectrum: Vec<SpectrumPoint>,
    /// The transfer at the requested periods (absent when none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub transfer: Vec<TransferPoint>,
}


impl Solver {
    /// The platform in the irregular sea `sea` (JONSWAP), tether drag
    /// linearised stochastically for the whole spectrum ([`crate::sea`]);
    /// `dynamics.amplitude` is ignored. Non-empty `periods` add the sea's
    /// linearised transfer at those periods. Changing only the sea state
    /// (or the dynamics) solves no fluid problem: the fluid fit depends on
    /// the geometry only.
    pub fn sea(&mut self, geometry: &Geometry, dynamics: &Dynamics, sea: &SeaState, periods: &[f64]) -> Result<SeaResponse, ParamError> {
        sea.validate()?;
        let spectrum = WaveSpectrum::Jonswap(Jonswap::new(sea, geometry.gravity));
        let echo = SeaEcho { hs: sea.hs, tp: sea.tp, gamma: sea.gamma, m0: spectrum.m0(), duration: sea.duration };
        self.sea_spectrum(geometry, dynamics, &spectrum, echo, periods, QUADRATURE_TOLERANCE)
    }

    /// [`Solver::sea`] for any [`WaveSpectrum`] (tests use a narrow
    /// Gaussian band); `echo` is reported as the sea, `tolerance` is the
    /// relative quadrature tolerance on m0 and m2.
    pub fn sea_spectrum(&mut self, geometry: &Geometry, dynamics: &Dynamics, spectrum: &WaveSpectrum, echo: SeaEcho, periods: &[f64], tolerance: f64) -> Result<SeaResponse, ParamError> {
        self.sea_with_gap_modes(geometry, dynamics, spectrum, echo, periods, tolerance, None)
    }

    /// [`Solver::sea_spectrum`] with the Galerkin gap series held to
    /// `gap_modes` modes at the tethers (None: what a tether at the inset
    /// needs; the convergence tests double it). Plain matching keeps its N.
    #[allow(clippy::too_many_arguments)]
    pub fn sea_with_gap_modes(&mut self, geometry: &Geometry, dynamics: &Dynamics, spectrum: &WaveSpectrum, echo: SeaEcho, periods: &[f64], tolerance: f64, gap_modes: Option<usize>) -> Result<SeaResponse, ParamError> {
        geometry.validate()?;
        let mut d = *dynamics;
        d.amplitude = 1.0;
        d.validate(geometry)?;
        if !periods.is_empty() {
            crate::params::validate_periods(periods)?;
        }
        let range = (fluid_floor(geometry.gravity), fluid_cutoff(geometry));
        check_peak(spectrum, range.1)?;
        let (entry, mut solves) = self.planner_mut().spectral_fit(geometry, range.0, range.1, &frequencies::fit_options(geometry));
        let modes = match geometry.method {
            FluidMethod::Galerkin { .. } => gap_modes,
            FluidMethod::Plain => None,
        };
        let want = modes.unwrap_or_else(|| frequencies::wanted_modes(entry, d.inset));
        let mut held: Vec<SeaTables> = match entry.derived.take().map(|b| b.downcast::<Vec<SeaTables>>()) {
            Some(Ok(v)) if v.first().is_some_and(|t| t.fits(d.inset, None) && t.modes == want) => *v,
            _ => vec![SeaTables::new(entry, d.inset, None, modes)],
        };
        let mut run = SeaRun { entry, held: &mut held, current: 0, setup: DynamicSetup::new(geometry, &d), spectrum, solves: &mut solves, range, memo: (([f64::NAN; 2], 0), HashMap::new()) };
        let out = run.solve(echo, periods, tolerance);
        held.truncate(2);
        entry.derived = Some(Box::new(held));
        self.fluid_solves += solves;
        out
    }
}

/// Refuses a spectral peak above half the fluid range ("tp").
fn check_peak(spectrum: &WaveSpectrum, wb: f64) -> Result<(), ParamError> {
    let peak = spectrum.peak();
    if peak <= 0.5 * wb {
        return Ok(());
    }
    Err(ParamError {
        parameter: "tp",
        message: format!("{} s puts the spectral peak above half the highest tabulated frequency ({wb:.4} rad/s) for this draft; valid range is [{:.4}, {TP_MAX}] s", 2.0 * PI / peak, 2.0 * 2.0 * PI / wb),
    })
}

/// One sea-state solve: the planner's fit entry, the tether tables (the
/// first on the inset's grid, a second on a grid refined for the strings'
/// end layers), the setup and the spectrum.
struct SeaRun<'a> {
    entry: &'a mut SpectralEntry,
    held: &'a mut Vec<SeaTables>,
    /// Index of the tables in use.
    current: usize,
    setup: DynamicSetup,
    spectrum: &'a WaveSpectrum,
    solves: &'a mut u64,
    range: (f64, f64),
    /// |S/A|² by ω bits for one (β, tables) ([`SeaRun::h2_drag`]).
    memo: (([f64; 2], usize), HashMap<u64, f64>),
}

/// β, its outcome and the map evaluations of all rounds.
struct BetaSolve {
    beta: [f64; 2],
    outcome: DragOutcome,
    iterations: usize,
}

impl SeaRun<'_> {
    /// |S_nd/A|² at ω.
    fn h2_nd(&mut self, omega: f64) -> f64 {
        let (e, r) = self.held[self.current].forces(self.entry, omega, self.solves);
        surge_nd_forces(omega, e, r, &self.setup).norm_sqr()
    }

    /// |S/A|² at ω with β (NaN at a string resonance, or if β is not
    /// finite), remembered for this β and grid (the refinement asks for
    /// every panel's nodes again in each of its passes).
    fn h2_drag(&mut self, omega: f64, beta: [f64; 2]) -> f64 {
        if !beta.iter().all(|b| b.is_finite()) {
            return f64::NAN;
        }
        if self.memo.0 != (beta, self.current) {
            self.memo = ((beta, self.current), HashMap::new());
        }
        if let Some(v) = self.memo.1.get(&omega.to_bits()) {
            return *v;
        }
        let t = &mut self.held[self.current];
        let p = t.point(self.entry, omega, self.solves);
        let v = match respond_node(&p, &self.setup, t, beta, None, None) {
            Ok(s) => s.norm_sqr(),
            Err(_) => f64::NAN,
        };
        self.memo.1.insert(omega.to_bits(), v);
        v
    }

    fn nodes(&mut self, quad: &Quadrature) -> Vec<Node> {
        let mut nodes = Vec::with_capacity(quad.panels.len() * quad.x.len());
        for &(a, b) in &quad.panels {
            for (omega, weight) in quad.nodes_of(a, b) {
                let point = self.held[self.current].point(self.entry, omega, self.solves);
                let surge_nd = surge_nd_forces(omega, point.fluid.excitation, point.fluid.radiation, &self.setup);
                nodes.push(Node { omega, weight, s_eta: self.spectrum.density(omega), point, surge_nd });
            }
        }
        nodes
    }

    /// Switches to tables on a grid that resolves the strings' end layers
    /// at the ends of the quadrature for β; whether it changed.
    fn resolve_layers(&mut self, nodes: &[Node], beta: [f64; 2]) -> bool {
        let mut grid: Option<TetherGrid> = None;
        for n in nodes.iter().rev().take(1).chain(nodes.iter().take(1)) {
            for b in beta {
                if let Ok(st) = StringResponse::new(&self.setup.tether, n.omega, b / n.omega, 0) {
                    let cur = grid.as_ref().unwrap_or(&self.held[self.current].grid);
                    if !cur.resolves(st.a) {
                        grid = Some(cur.refined(st.a));
                    }
                }
            }
        }
        let Some(grid) = grid else { return false };
        let inset = self.setup.dynamics.inset;
        self.current = match self.held.iter().position(|t| t.fits(inset, Some(&grid))) {
            Some(i) => i,
            None => {
                self.held.truncate(1);
                let modes = self.held[0].modes;
                self.held.push(SeaTables::new(self.entry, inset, Some(grid), Some(modes)));
                1
            }
        };
        true
    }

    /// β by rounds: nodes, the fixed point, the end layers, refinement on
    /// the drag response, until the quadrature and the grid stay.
    fn solve_beta(&mut self, quad: &mut Quadrature, tolerance: f64) -> BetaSolve {
        let mut start: Option<[f64; 2]> = None;
        let mut out = BetaSolve { beta: [f64::NAN; 2], outcome: DragOutcome::NotConverged { residual: f64::NAN }, iterations: 0 };
        for _ in 0..ROUNDS {
            let nodes = self.nodes(quad);
            let source = &self.held[self.current];
            if start.is_none() {
                start = no_drag_beta(&nodes, &self.setup, source);
            }
            let (beta, evals, outcome) = iterate_drag_map(&self.setup, start, |b| beta_map(&nodes, &self.setup, source, b)).unwrap_or(([f64::NAN; 2], 0, DragOutcome::NotConverged { residual: f64::NAN }));
            out = BetaSolve { beta, outcome, iterations: out.iterations + evals };
            if !outcome.is_converged() {
                break;
            }
            let changed = self.resolve_layers(&nodes, beta);
            let before = quad.panels.len();
            let spectrum = self.spectrum;
            refine(quad, &mut |om| self.h2_drag(om, beta) * spectrum.density(om), tolerance);
            if quad.panels.len() == before && !changed {
                break;
            }
            start = Some(beta);
        }
        out
    }

    fn solve(&mut self, echo: SeaEcho, periods: &[f64], tolerance: f64) -> Result<SeaResponse, ParamError> {
        let (floor, wb) = self.range;
        let (lo, hi) = self.spectrum.support();
        let mut quad = Quadrature::on_lattice(floor, wb, lo.max(floor), hi.min(wb));
        let spectrum = self.spectrum;
        refine(&mut quad, &mut |om| self.h2_nd(om) * spectrum.density(om), tolerance);
        let b = self.solve_beta(&mut quad, tolerance);
        let (moments, spec) = self.moments(&quad, b.beta, hi);
        let (m_d, m_nd, accuracy) = moments;
        let duration = echo.duration;
        let surge = SurgeStats::new(m_d[0], m_d[1], duration);
        let surge_no_drag = SurgeStats::new(m_nd[0], m_nd[1], duration);
        for tz in [surge.tz, surge_no_drag.tz] {
            if duration < tz {
                return Err(ParamError { parameter: "duration", message: format!("{duration} s is shorter than the surge's mean zero-crossing period Tz = {tz:.4} s; valid range is [Tz, 1e7] s") });
            }
        }
        let transfer = periods.iter().map(|&t| self.transfer(t, b.beta)).collect();
        let geometry = &self.setup.geometry;
        Ok(SeaResponse {
            method: geometry.method.name(),
            sea: echo,
            surge,
            surge_no_drag,
            beta: b.beta,
            iterations: b.iterations,
            converged: b.outcome.is_converged(),
            status: b.outcome.as_str(),
            residual: b.outcome.residual().unwrap_or(f64::NAN),
            accuracy,
            gap_truncated: matches!(geometry.method, FluidMethod::Galerkin { .. }) && !crate::fluid::galerkin::gap_series_converged(geometry.gap(), self.setup.dynamics.inset),
            spectrum: spec,
            transfer,
        })
    }

    /// (m0, m2) with and without drag (tails included), the estimated
    /// relative accuracy, and the spectrum at the nodes.
    #[allow(clippy::type_complexity)]
    fn moments(&mut self, quad: &Quadrature, beta: [f64; 2], hi: f64) -> (([f64; 2], [f64; 2], f64), Vec<SpectrumPoint>) {
        let nodes = self.nodes(quad);
        let mut spec = Vec::with_capacity(nodes.len());
        let (mut m_d, mut m_nd) = ([0.0; 2], [0.0; 2]);
        for n in &nodes {
            let s_d = self.h2_drag(n.omega, beta) * n.s_eta;
            let s_nd = n.surge_nd.norm_sqr() * n.s_eta;
            for (m, s) in [(&mut m_d, s_d), (&mut m_nd, s_nd)] {
                m[0] += n.weight * s;
                m[1] += n.weight * s * n.omega * n.omega;
            }
            spec.push(SpectrumPoint { omega: n.omega, weight: n.weight, s_eta: n.s_eta, s_surge: s_d, s_surge_no_drag: s_nd });
        }
        let spectrum = self.spectrum;
        let err_nd = quad_error(quad, &mut |om| self.h2_nd(om) * spectrum.density(om));
        let err_d = quad_error(quad, &mut |om| self.h2_drag(om, beta) * spectrum.density(om));
        let wb = self.range.1;
        let mut tail_err = [0.0f64; 2];
        if hi > wb {
            let t_nd = tail(&mut |om| self.h2_nd(om), spectrum, wb, hi);
            let t_d = tail(&mut |om| self.h2_drag(om, beta), spectrum, wb, hi);
            for i in 0..2 {
                m_nd[i] += t_nd.0[i];
                m_d[i] += t_d.0[i];
            }
            tail_err = [t_nd.1, t_d.1];
        }
        let accuracy = (0.5 * (err_nd[0] + tail_err[0]) / m_nd[0]).max(0.5 * (err_d[0] + tail_err[1]) / m_d[0]);
        ((m_d, m_nd, accuracy), spec)
    }

    /// The linearised transfer at period t (s) with β.
    fn transfer(&mut self, t: f64, beta: [f64; 2]) -> TransferPoint {
        let omega = 2.0 * PI / t;
        let h2 = self.h2_drag(omega, beta);
        let t_ = &mut self.held[self.current];
        let p = t_.point(self.entry, omega, self.solves);
        let nd = surge_nd_forces(omega, p.fluid.excitation, p.fluid.radiation, &self.setup);
        TransferPoint { period: t, omega, surge_over_a: Some(h2.sqrt()).filter(|v| v.is_finite()), surge_over_a_no_drag: nd.norm() }
    }
}
