//! One random-phase realisation of the sea state's linearised response
//! (docs/model.md §15, "The realisation"): the sum of `N` wave components
//! with random phases, each carried through the same transfer functions as
//! the statistics ([`crate::sweep::Solver::sea`]) with the sea's converged
//! β (Rd_j(ω) = β_j/ω), and its time series.
//!
//! Conventions: time factor `e^{-iσt}` as everywhere; a component of wave
//! amplitude a (m) and phase φ contributes `Re(a e^{iφ} H(ω) e^{-iωt})` to a
//! quantity whose complex response per unit wave amplitude is H (η, ζ, Z
//! all in m). Tether 1 sits at x = -b + ε, tether 2 at x = b - ε; their
//! mid-points at z = -(h + d)/2.
//!
//! **Components.** N ∈ [[`MIN_COMPONENTS`], [`MAX_COMPONENTS`]] (default
//! [`DEFAULT_COMPONENTS`]) frequencies over the span of the sea's
//! quadrature nodes, in bins of equal measure of the density
//! `w(ω) = S_η(ω)/m0_η + S_ζ(ω)/m0_ζ` (half the components resolve the wave
//! spectrum, half the surge response, so both a broad sea and a sharp surge
//! resonance get resolved), each at the median of its bin; amplitude
//! `a_i = √(2 ∫_bin S_η dω)` (the trapezoid rule on the fine grid of
//! [`BIN_GRID`] points), so `Σ a_i²/2` is m0 of η over the span (reported as
//! `m0_eta` beside the exact m0) and `Σ a_i² |ζ_i|²/2` a one-point rule per
//! bin for m0 of ζ (`m0_surge`). Measured at the defaults (N = 256):
//! 1.1e-5 and 4.8e-5 relative.
//! |ζ/A|² on the fine grid of w is interpolated linearly between the
//! statistics' nodes.
//! The frequencies are not commensurate, so the series does not repeat.
//!
//! **Phases** are uniform on [0, 2π) from [`SplitMix64`] seeded with the
//! seed (integer arithmetic only: the same seed gives the same bits
//! natively and in wasm).
//!
//! **Responses per component** come from the planner's spectral fit (the
//! sea's fluid table: no fluid solve where the fit holds), the gap flow
//! extended to the modes a tether at the inset needs, one coupled solve at
//! Rd_j = β_j/ω ([`crate::platform::coupled_at`]); η from the field's
//! outer amplitudes ([`crate::field::surface_elevation`]) and the tethers
//! from their strings, as `tlp field` samples them at one period. Plain
//! matching's interpolated fluid holds the propagating outer mode only, so
//! its η omits the evanescent terms (they decay like e^{-K|x∓b|}).
//!
//! **Series**: t = 0, Δt, …, up to the duration D; default Δt =
//! T_min/[`STEPS_PER_PERIOD`], T_min = 2π/ω_max of the highest component;
//! at most [`MAX_SAMPLES`] samples. Evaluated by rotating each component's
//! phasor, re-started from an exact e^{-iωt} every [`BLOCK`] steps.
//! Surge maxima: the largest ζ between successive zero up-crossings; the
//! sample's significant amplitude is the mean of their highest third,
//! compared with the narrow-band Rayleigh density [`rayleigh_density`].
//!
//! Failure modes: a β that did not converge, or a tether string resonance
//! at a component (undamped string), is a [`ParamError`] naming "sea";
//! seed, components and dt outside their rows of
//! [`crate::fields::SERIES_FIELDS`] are errors naming them; too many
//! samples names "dt" (or "duration" when dt is the default).

use super::frequencies::{fit_options, SeaTables};
use super::{fluid_cutoff, fluid_floor, Jonswap, SeaEcho, SeaState, SpectrumPoint, SurgeStats};
use crate::field::{outer_amplitudes, sample_points, surface_elevation, Complex, ComplexArray, FieldRequest};
use crate::params::{Dynamics, Geometry, ParamError};
use crate::platform::{coupled_at, DynamicSetup, TetherFlow};
use crate::sweep::Solver;
use num_complex::Complex64 as C64;
use serde::Serialize;
use std::f64::consts::PI;

/// Fewest components accepted.
pub const MIN_COMPONENTS: usize = 200;
/// Most components accepted.
pub const MAX_COMPONENTS: usize = 4096;
/// Components when none are asked for.
pub const DEFAULT_COMPONENTS: usize = 256;
/// Largest seed: 2^53 - 1 (a JavaScript number holds it exactly).
pub const MAX_SEED: u64 = (1 << 53) - 1;
/// Most samples of a series.
pub const MAX_SAMPLES: usize = 2_000_000;
/// Default steps per period of the highest component.
pub const STEPS_PER_PERIOD: f64 = 10.0;
/// Steps between exact re-starts of the rotating phasors.
pub const BLOCK: usize = 256;
/// Points of the fine grid on which the bins are laid out.
const BIN_GRID: usize = 50_000;

/// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit counter through a
/// bijective mixer; integer operations only.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on [0, 1): the top 53 bits over 2^53.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The narrow-band (Rayleigh) density of the maxima of a Gaussian process
/// of variance `m0` (m²): `p(x) = x/m0 e^{-x²/(2 m0)}` (1/m), 0 for x < 0.
pub fn rayleigh_density(x: f64, m0: f64) -> f64 {
    if x < 0.0 { 0.0 } else { x / m0 * (-x * x / (2.0 * m0)).exp() }
}

/// One wave component and its responses per unit wave amplitude.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Component {
    /// ω (rad/s).
    pub omega: f64,
    /// Bin width Δω (rad/s).
    pub width: f64,
    /// Wave amplitude a = √(2 ∫_bin S_η dω) (m).
    pub amplitude: f64,
    /// Phase φ (rad), uniform on [0, 2π).
    pub phase: f64,
    /// ζ/a: surge.
    pub surge: Complex,
    /// η/a at x = -b.
    pub eta_left: Complex,
    /// η/a at x = +b.
    pub eta_right: Complex,
    /// Z_1/a at the tether's mid-point.
    pub tether1_mid: Complex,
    /// Z_2/a at the tether's mid-point.
    pub tether2_mid: Complex,
}

/// The scene's samples per component (per unit wave amplitude).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SceneSamples {
    /// Free-surface points (m), ascending, |x| ≥ b.
    pub x: Vec<f64>,
    /// Tether heights (m), ascending.
    pub z: Vec<f64>,
    /// η(x)/a, one array per component.
    pub eta: Vec<ComplexArray>,
    /// Z_1(z)/a per component.
    pub tether1: Vec<ComplexArray>,
    /// Z_2(z)/a per component.
    pub tether2: Vec<ComplexArray>,
}

/// One realisation: the components and the statistics they sample.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Realisation {
    /// "galerkin" or "plain".
    pub method: &'static str,
    /// The seed of the phases.
    pub seed: u64,
    /// The sea state.
    pub sea: SeaEcho,
    /// Surge statistics with drag (m0, significant amplitude, mpm, ...).
    pub surge: SurgeStats,
    /// [β1, β2] (m/s).
    pub beta: [f64; 2],
    /// Σ a_i²/2 (m²): the components' m0 of η (exact: `sea.m0`).
    pub m0_eta: f64,
    /// Σ a_i² |ζ_i|²/2 (m²): the components' m0 of ζ (quadrature: `surge.m0`).
    pub m0_surge: f64,
    /// The default series step T_min/[`STEPS_PER_PERIOD`] (s).
    pub dt: f64,
    /// b (m).
    pub half_width: f64,
    /// Tether positions [-b+ε, b-ε] (m).
    pub tether_x: [f64; 2],
    /// Height of the tethers' mid-points -(h+d)/2 (m).
    pub tether_mid_z: f64,
    /// The components, ascending in ω.
    pub components: Vec<Component>,
    /// The scene's samples (absent for a series).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scene: Option<SceneSamples>,
}

/// The surge maxima of a series.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SurgeMaxima {
    /// Number of maxima (zero up-crossing cycles).
    pub count: usize,
    /// The mean of the highest third (m): the sample's significant
    /// amplitude (null below three maxima).
    pub significant_amplitude: Option<f64>,
    /// The sample variance of ζ (m²).
    pub m0: f64,
    /// The largest ζ (m; 0 if none is positive).
    pub largest: f64,
    /// Every maximum (m), in time order.
    pub values: Vec<f64>,
}

/// A realisation's time series (`tlp sea --series`).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Series {
    /// "galerkin" or "plain".
    pub method: &'static str,
    /// The seed.
    pub seed: u64,
    /// Components summed.
    pub components: usize,
    /// Δt (s).
    pub dt: f64,
    /// D (s).
    pub duration: f64,
    /// Surge statistics with drag (the spectrum's).
    pub surge: SurgeStats,
    /// t (s).
    pub t: Vec<f64>,
    /// η(-b, t) (m).
    pub eta_left: Vec<f64>,
    /// η(+b, t) (m).
    pub eta_right: Vec<f64>,
    /// ζ(t) (m).
    pub zeta: Vec<f64>,
    /// Z_1 at the mid-point (m).
    pub tether1_mid: Vec<f64>,
    /// Z_2 at the mid-point (m).
    pub tether2_mid: Vec<f64>,
    /// The surge maxima of this series.
    pub surge_maxima: SurgeMaxima,
}

/// A whole number `value` of the row `name` of [`crate::fields::SERIES_FIELDS`]
/// (its default when None).
fn whole_field(name: &str, value: Option<f64>) -> Result<u64, ParamError> {
    let spec = crate::fields::SERIES_FIELDS.iter().find(|f| f.name == name).expect("a series field");
    let v = match value {
        Some(v) => v,
        None => spec.default_number().expect("a numeric default"),
    };
    spec.check(v)?;
    if v.fract() != 0.0 {
        return Err(ParamError { parameter: spec.name, message: format!("{v} is not a whole number; valid range is {}", spec.range) });
    }
    Ok(v as u64)
}

/// The seed and the component count, checked against their rows (None:
/// the row's default).
pub fn realisation_options(seed: Option<f64>, components: Option<f64>) -> Result<(u64, usize), ParamError> {
    Ok((whole_field("seed", seed)?, whole_field("components", components)? as usize))
}

/// One bin of the components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bin {
    /// The median of w in the bin (rad/s).
    pub omega: f64,
    /// Δω (rad/s).
    pub width: f64,
    /// ∫ S_η dω over the bin (m²).
    pub eta_m0: f64,
}

/// `n` bins of equal measure of w(ω) over the span of `nodes` (module
/// doc), with S_η from `density`; each bin's ∫S_η by the trapezoid rule on
/// the fine grid.
pub fn component_bins(nodes: &[SpectrumPoint], density: &dyn Fn(f64) -> f64, m0_eta: f64, m0_surge: f64, n: usize) -> Vec<Bin> {
    let mut pts: Vec<(f64, f64)> = nodes.iter().filter(|p| p.s_eta > 0.0 && p.s_surge.is_finite()).map(|p| (p.omega, p.s_surge / p.s_eta)).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (lo, hi) = (pts[0].0, pts[pts.len() - 1].0);
    let h = (hi - lo) / (BIN_GRID - 1) as f64;
    let mut j = 0;
    let s_eta: Vec<f64> = (0..BIN_GRID).map(|i| density(lo + h * i as f64)).collect();
    let w: Vec<f64> = (0..BIN_GRID)
        .map(|i| {
            let om = lo + h * i as f64;
            while j + 2 < pts.len() && pts[j + 1].0 < om {
                j += 1;
            }
            let (a, b) = (pts[j], pts[(j + 1).min(pts.len() - 1)]);
            let h2 = if b.0 > a.0 { a.1 + (b.1 - a.1) * ((om - a.0) / (b.0 - a.0)).clamp(0.0, 1.0) } else { a.1 };
            s_eta[i] / m0_eta + h2 * s_eta[i] / m0_surge
        })
        .collect();
    let cumulative = |f: &[f64]| {
        let mut c = vec![0.0; BIN_GRID];
        for i in 1..BIN_GRID {
            c[i] = c[i - 1] + 0.5 * h * (f[i - 1] + f[i]);
        }
        c
    };
    let (cum, cum_eta) = (cumulative(&w), cumulative(&s_eta));
    let total = cum[BIN_GRID - 1];
    // The grid position (fractional index) where the cumulative w reaches `level`.
    let at = |level: f64| -> f64 {
        let k = cum.partition_point(|&c| c < level).clamp(1, BIN_GRID - 1);
        let (c0, c1) = (cum[k - 1], cum[k]);
        (k - 1) as f64 + if c1 > c0 { (level - c0) / (c1 - c0) } else { 0.5 }
    };
    // ∫S_η from lo to the fractional index p (linear S_η in the cell: its exact trapezoid part).
    let eta_to = |p: f64| -> f64 {
        let k = (p.floor() as usize).min(BIN_GRID - 2);
        let f = p - k as f64;
        cum_eta[k] + h * f * (s_eta[k] + 0.5 * f * (s_eta[k + 1] - s_eta[k]))
    };
    (0..n)
        .map(|i| {
            let (a, b) = (at(total * i as f64 / n as f64), at(total * (i + 1) as f64 / n as f64));
            let mid = at(total * (i as f64 + 0.5) / n as f64);
            Bin { omega: lo + h * mid, width: h * (b - a), eta_m0: eta_to(b) - eta_to(a) }
        })
        .collect()
}

/// Responses per unit wave amplitude at one ω: ζ, η at `x`, Z_1 and Z_2 at `z`.
struct Responses {
    surge: C64,
    eta: Vec<C64>,
    tethers: [Vec<C64>; 2],
}

/// The responses at every ω of `omegas` from the sea's fluid table, with
/// Rd_j = β_j/ω; `x`, `z` validated sample points.
fn responses(solver: &mut Solver, setup: &DynamicSetup, beta: [f64; 2], omegas: &[f64], x: &[f64], z: &[f64]) -> Result<Vec<Responses>, ParamError> {
    let g = setup.geometry;
    let (floor, wb) = (fluid_floor(g.gravity), fluid_cutoff(&g));
    let (entry, mut solves) = solver.planner_mut().spectral_fit(&g, floor, wb, &fit_options(&g));
    let mut tables = SeaTables::new(entry, setup.dynamics.inset, None, None);
    let mut out = Vec::with_capacity(omegas.len());
    for &omega in omegas {
        let mut fluid = tables.point(entry, omega, &mut solves).fluid.clone();
        fluid.ensure_gap_modes(tables.modes);
        let flow = TetherFlow::new(&fluid, setup);
        let c = coupled_at(&fluid, setup, &flow, [beta[0] / omega, beta[1] / omega]).map_err(|e| ParamError {
            parameter: "sea",
            message: format!("no realisation: a tether string is resonant at the component ω = {omega:.6} rad/s ({e:?}); add tether damping or drag"),
        })?;
        let eta = surface_elevation(&outer_amplitudes(&fluid), &g, 1.0, c.surge, x);
        let h = g.depth;
        let tethers = [0, 1].map(|j| z.iter().map(|&zz| c.strings[j].deflection_at(&c.deflections[j], zz + h)).collect());
        out.push(Responses { surge: c.surge, eta, tethers });
    }
    solver.fluid_solves += solves;
    Ok(out)
}

fn complex(v: C64) -> Complex {
    Complex { re: v.re, im: v.im }
}

fn array(v: &[C64]) -> ComplexArray {
    ComplexArray { re: v.iter().map(|c| c.re).collect(), im: v.iter().map(|c| c.im).collect() }
}

impl Solver {
    /// One realisation of `sea` ([`crate::sea::realisation`]): `seed` and
    /// `components` from [`realisation_options`]; `scene` (the points of
    /// [`crate::field::sample_points`], x defaulting to three wavelengths
    /// of the spectral peak) adds the scene's samples per component.
    pub fn sea_realisation(&mut self, geometry: &Geometry, dynamics: &Dynamics, sea: &SeaState, seed: u64, components: usize, scene: Option<&FieldRequest>) -> Result<Realisation, ParamError> {
        let r = self.sea(geometry, dynamics, sea, &[])?;
        if !r.converged {
            return Err(ParamError { parameter: "sea", message: format!("no realisation: the sea state's drag linearisation did not converge (relative residual {:.3e})", r.residual) });
        }
        let spectrum = Jonswap::new(sea, geometry.gravity);
        let density = |om: f64| spectrum.density(om);
        let bins = component_bins(&r.spectrum, &density, r.sea.m0, r.surge.m0, components);
        let mut d = *dynamics;
        d.amplitude = 1.0;
        let setup = DynamicSetup::new(geometry, &d);
        let (h, dr, b) = (geometry.depth, geometry.draft, geometry.half_width);
        let mid = -0.5 * (h + dr);
        let (sx, sz) = match scene {
            Some(req) => sample_points(geometry, crate::waves::propagating_wavenumber(spectrum.omega_p, h, geometry.gravity), req)?,
            None => (Vec::new(), Vec::new()),
        };
        let x: Vec<f64> = [-b, b].into_iter().chain(sx.iter().copied()).collect();
        let z: Vec<f64> = std::iter::once(mid).chain(sz.iter().copied()).collect();
        let omegas: Vec<f64> = bins.iter().map(|bin| bin.omega).collect();
        let resp = responses(self, &setup, r.beta, &omegas, &x, &z)?;
        let mut rng = SplitMix64::new(seed);
        let mut comps = Vec::with_capacity(bins.len());
        for (bin, q) in bins.iter().zip(&resp) {
            let (omega, width, amplitude) = (bin.omega, bin.width, (2.0 * bin.eta_m0).sqrt());
            let phase = 2.0 * PI * rng.next_f64();
            let (eta_left, eta_right) = (complex(q.eta[0]), complex(q.eta[1]));
            let (tether1_mid, tether2_mid) = (complex(q.tethers[0][0]), complex(q.tethers[1][0]));
            comps.push(Component { omega, width, amplitude, phase, surge: complex(q.surge), eta_left, eta_right, tether1_mid, tether2_mid });
        }
        let scene = scene.map(|_| SceneSamples {
            eta: resp.iter().map(|q| array(&q.eta[2..])).collect(),
            tether1: resp.iter().map(|q| array(&q.tethers[0][1..])).collect(),
            tether2: resp.iter().map(|q| array(&q.tethers[1][1..])).collect(),
            x: sx,
            z: sz,
        });
        let m0_eta = comps.iter().map(|c| 0.5 * c.amplitude * c.amplitude).sum();
        let m0_surge = comps.iter().map(|c| 0.5 * c.amplitude * c.amplitude * (c.surge.re * c.surge.re + c.surge.im * c.surge.im)).sum();
        let top = comps.last().map_or(1.0, |c| c.omega);
        let (method, tether_x) = (geometry.method.name(), setup.tether_positions());
        Ok(Realisation { method, seed, sea: r.sea, surge: r.surge, beta: r.beta, m0_eta, m0_surge, dt: 2.0 * PI / top / STEPS_PER_PERIOD, half_width: b, tether_x, tether_mid_z: mid, components: comps, scene })
    }

    /// The time series of one realisation over the storm duration
    /// `sea.duration` with step `dt` (None: the realisation's default).
    pub fn sea_series(&mut self, geometry: &Geometry, dynamics: &Dynamics, sea: &SeaState, seed: u64, components: usize, dt: Option<f64>) -> Result<Series, ParamError> {
        check_dt(dt)?;
        let r = self.sea_realisation(geometry, dynamics, sea, seed, components, None)?;
        series(&r, sea.duration, dt)
    }
}

fn check_dt(dt: Option<f64>) -> Result<(), ParamError> {
    let spec = crate::fields::SERIES_FIELDS.iter().find(|f| f.name == "dt").expect("a dt row");
    dt.map_or(Ok(()), |v| spec.check(v))
}

/// The time series of the realisation `r` over [0, `duration`] (s) with
/// step `dt` (None: `r.dt`); `duration` as validated by the sea state.
pub fn series(r: &Realisation, duration: f64, dt: Option<f64>) -> Result<Series, ParamError> {
    check_dt(dt)?;
    crate::fields::SEA_FIELDS.iter().find(|f| f.name == "duration").expect("a duration row").check(duration)?;
    let step = dt.unwrap_or(r.dt);
    let seed = r.seed;
    let samples = (duration / step + 1e-9).floor() + 1.0;
    if samples > MAX_SAMPLES as f64 {
        let parameter = if dt.is_some() { "dt" } else { "duration" };
        return Err(ParamError { parameter, message: format!("{duration} s at dt = {step} s is {samples} samples; at most {MAX_SAMPLES} (a longer step, at least {:.6} s, or a shorter duration)", duration / (MAX_SAMPLES - 1) as f64) });
    }
    let n = samples as usize;
    let [eta_left, eta_right, zeta, tether1_mid, tether2_mid] = superpose(&r.components, n, step);
    let surge_maxima = maxima(&zeta);
    let t = (0..n).map(|k| k as f64 * step).collect();
    Ok(Series { method: r.method, seed, components: r.components.len(), dt: step, duration, surge: r.surge, t, eta_left, eta_right, zeta, tether1_mid, tether2_mid, surge_maxima })
}

/// The five series (η(-b), η(+b), ζ, Z_1 mid, Z_2 mid) at t = kΔt,
/// k < n: each component's phasor a e^{iφ} e^{-iωt} rotated by e^{-iωΔt},
/// re-started exactly every [`BLOCK`] steps.
fn superpose(comps: &[Component], n: usize, dt: f64) -> [Vec<f64>; 5] {
    let mut out: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; n]);
    let c64 = |c: &Complex| C64::new(c.re, c.im);
    for start in (0..n).step_by(BLOCK) {
        let end = (start + BLOCK).min(n);
        let t0 = start as f64 * dt;
        for c in comps {
            let a = C64::from_polar(c.amplitude, c.phase);
            let h = [c64(&c.eta_left), c64(&c.eta_right), c64(&c.surge), c64(&c.tether1_mid), c64(&c.tether2_mid)].map(|v| v * a);
            let (s0, c0) = (c.omega * t0).sin_cos();
            let mut rot = C64::new(c0, -s0);
            let (s1, c1) = (c.omega * dt).sin_cos();
            let step = C64::new(c1, -s1);
            for k in start..end {
                for (o, hk) in out.iter_mut().zip(&h) {
                    o[k] += hk.re * rot.re - hk.im * rot.im;
                }
                rot *= step;
            }
        }
    }
    out
}

/// The maxima of ζ between successive zero up-crossings, their count, the
/// mean of the highest third, the sample variance and the largest value.
pub fn maxima(zeta: &[f64]) -> SurgeMaxima {
    let mut values = Vec::new();
    let mut current: Option<f64> = None;
    for w in zeta.windows(2) {
        if w[0] < 0.0 && w[1] >= 0.0 {
            if let Some(m) = current.take() {
                values.push(m);
            }
            current = Some(w[1]);
        } else if let Some(m) = current.as_mut() {
            *m = m.max(w[1]);
        }
    }
    let mut sorted = values.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let third = sorted.len() / 3;
    let significant_amplitude = (third > 0).then(|| sorted[..third].iter().sum::<f64>() / third as f64);
    let n = zeta.len().max(1) as f64;
    let mean = zeta.iter().sum::<f64>() / n;
    let m0 = zeta.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    let largest = zeta.iter().copied().fold(0.0, f64::max);
    SurgeMaxima { count: values.len(), significant_amplitude, m0, largest, values }
}
