//! The sea state's random-phase realisation (src/sea/realisation.rs,
//! docs/model.md §15): the components' m0 against the spectra's, the
//! sample variance of ζ against m0 within the sampling spread of a Gaussian
//! process of that spectrum, its Welch spectrum against S_ζ (from the
//! statistics' own transfer at the Welch frequencies) within the χ² band,
//! η and the tether mid-points against their components, the surge maxima
//! against the Rayleigh law, and the seed (same bits, different series).

use std::f64::consts::PI;
use std::sync::{Mutex, OnceLock};
use tlp_surge::inputs::Inputs;
use tlp_surge::params::{Dynamics, Geometry};
use tlp_surge::sea::realisation::{rayleigh_density, realisation_options, series, Realisation, Series, SplitMix64, DEFAULT_COMPONENTS, MIN_COMPONENTS};
use tlp_surge::sea::{Jonswap, SeaResponse, SeaState};
use tlp_surge::sweep::Solver;

/// Length of the long series (s): 4 h.
const LONG: f64 = 4.0 * 3600.0;

struct Case {
    geometry: Geometry,
    dynamics: Dynamics,
    sea: SeaState,
    stats: SeaResponse,
    realisation: Realisation,
    series: Series,
    /// The solver that holds the case's fluid fit.
    solver: Mutex<Solver>,
}

fn base() -> (Geometry, Dynamics) {
    let i = Inputs::default();
    let g = i.geometry().unwrap();
    let d = i.dynamics(&g).unwrap();
    (g, d)
}

/// The base case in the default sea, its statistics, realisation (seed 7)
/// and a 4 h series, solved once for every test.
fn case() -> &'static Case {
    static CASE: OnceLock<Case> = OnceLock::new();
    CASE.get_or_init(|| {
        let (g, d) = base();
        let sea = SeaState { duration: LONG, ..SeaState::default() };
        let mut solver = Solver::new();
        let stats = solver.sea(&g, &d, &sea, &[]).unwrap();
        let realisation = solver.sea_realisation(&g, &d, &sea, 7, DEFAULT_COMPONENTS, None).unwrap();
        let series = series(&realisation, LONG, None).unwrap();
        Case { geometry: g, dynamics: d, sea, stats, realisation, series, solver: Mutex::new(solver) }
    })
}

fn variance(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n
}

/// The standard deviation of the sample variance of a Gaussian process
/// with one-sided spectrum given at quadrature nodes (weight, S), over a
/// record of length D: `Var σ̂² = (2π/D) ∫₀^∞ S² dω` (from
/// `Var σ̂² ≈ (2/D)∫R(τ)²dτ` and Parseval).
fn variance_spread(nodes: impl Iterator<Item = (f64, f64)>, duration: f64) -> f64 {
    let s2: f64 = nodes.map(|(w, s)| w * s * s).sum();
    (2.0 * PI * s2 / duration).sqrt()
}

#[test]
fn the_components_reproduce_m0_of_the_waves_and_of_the_surge() {
    let c = case();
    let r = &c.realisation;
    assert!(r.components.len() >= MIN_COMPONENTS);
    assert!(r.components.windows(2).all(|w| w[0].omega < w[1].omega), "ascending frequencies");
    // The bins tile the quadrature's span.
    let span = r.components.iter().map(|c| c.width).sum::<f64>();
    let (lo, hi) = c.stats.spectrum.iter().fold((f64::MAX, 0.0f64), |(a, b), p| (a.min(p.omega), b.max(p.omega)));
    let e_span = (span / (hi - lo) - 1.0).abs();
    let e_eta = (r.m0_eta / c.stats.sea.m0 - 1.0).abs();
    let e_surge = (r.m0_surge / c.stats.surge.m0 - 1.0).abs();
    eprintln!("bins tile the span to {e_span:.2e}; Σa²/2 against m0 of η: {e_eta:.2e}; Σa²|ζ|²/2 against m0 of ζ: {e_surge:.2e}");
    assert!(e_span < 1e-6, "{e_span}");
    assert!(e_eta < 3e-5, "{e_eta}");
    assert!(e_surge < 1.5e-4, "{e_surge}");
    assert!((r.surge.m0 - c.stats.surge.m0).abs() < 1e-12 * c.stats.surge.m0, "the realisation reports the sea's statistics");
    // Tether tops move with the platform: the mid-points lie between 0 and
    // the surge (a taut string's deflection, not wildly larger).
    for k in &r.components {
        let (s, m) = (k.surge.re.hypot(k.surge.im), k.tether1_mid.re.hypot(k.tether1_mid.im));
        assert!(m < 3.0 * s + 1e-3, "ω = {}: |Z1(mid)| = {m} against |ζ| = {s}", k.omega);
    }
}

#[test]
fn the_sample_variance_of_the_surge_is_m0_within_the_sampling_spread() {
    let c = case();
    let s = &c.series;
    let var = variance(&s.zeta);
    let m0 = c.stats.surge.m0;
    let spread = variance_spread(c.stats.spectrum.iter().map(|p| (p.weight, p.s_surge)), s.duration);
    let z = (var - m0) / spread;
    eprintln!("{} samples over {} s: var ζ = {var:.5e}, m0 = {m0:.5e}, Gaussian spread of the sample variance {spread:.3e} ({:.2}% of m0): {z:.2} spreads", s.t.len(), s.duration, 100.0 * spread / m0);
    assert!(z.abs() < 4.0, "{z}");
    assert!(spread / m0 < 0.2, "the series is long enough to test: {}", spread / m0);
    // The series reports the same variance.
    assert!((s.surge_maxima.m0 - var).abs() <= 1e-12 * var);
}

/// Welch (Hann, 50 % overlap) at bins `ks` of segments of `len` samples:
/// the one-sided estimate per rad/s, `dt/(π Σw²) |Σ w x e^{-iωt}|²`, and
/// the number of segments.
fn welch(x: &[f64], dt: f64, len: usize, ks: &[usize]) -> (Vec<f64>, usize) {
    let w: Vec<f64> = (0..len).map(|n| 0.5 - 0.5 * (2.0 * PI * n as f64 / len as f64).cos()).collect();
    let sw2: f64 = w.iter().map(|v| v * v).sum();
    let mut out = vec![0.0; ks.len()];
    let mut segments = 0;
    let mut start = 0;
    while start + len <= x.len() {
        let seg = &x[start..start + len];
        let mean = seg.iter().sum::<f64>() / len as f64;
        for (o, &k) in out.iter_mut().zip(ks) {
            let (mut re, mut im) = (0.0, 0.0);
            for n in 0..len {
                let a = -2.0 * PI * (k * n) as f64 / len as f64;
                let v = w[n] * (seg[n] - mean);
                re += v * a.cos();
                im += v * a.sin();
            }
            *o += dt / (PI * sw2) * (re * re + im * im);
        }
        segments += 1;
        start += len / 2;
    }
    (out.into_iter().map(|v| v / segments as f64).collect(), segments)
}

/// The Hann window's spectral kernel normalised to unit integral:
/// `K(ν) = dt/(2π Σw²) |Σ w_n e^{-iνn dt}|²` (1/(rad/s)).
fn hann_kernel(nu: f64, dt: f64, len: usize) -> f64 {
    let (mut re, mut im, mut sw2) = (0.0, 0.0, 0.0);
    for n in 0..len {
        let w = 0.5 - 0.5 * (2.0 * PI * n as f64 / len as f64).cos();
        re += w * (nu * n as f64 * dt).cos();
        im += w * (nu * n as f64 * dt).sin();
        sw2 += w * w;
    }
    dt / (2.0 * PI * sw2) * (re * re + im * im)
}

/// χ²_ν/ν quantile at the standard normal deviate `z` (Wilson–Hilferty).
fn chi2_ratio(nu: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * nu);
    (1.0 - a + z * a.sqrt()).powi(3)
}

#[test]
fn the_welch_spectrum_of_the_surge_matches_s_zeta_within_its_chi2_band() {
    let c = case();
    let s = &c.series;
    let (dt, len) = (s.dt, 2048usize);
    let dw = 2.0 * PI / (len as f64 * dt);
    // The energetic band: S_ζ above a tenth of its peak (from the statistics' nodes).
    let peak = c.stats.spectrum.iter().map(|p| p.s_surge).fold(0.0, f64::max);
    let band: Vec<f64> = c.stats.spectrum.iter().filter(|p| p.s_surge > 0.1 * peak).map(|p| p.omega).collect();
    let (lo, hi) = (band.iter().copied().fold(f64::MAX, f64::min), band.iter().copied().fold(0.0, f64::max));
    let ks: Vec<usize> = ((lo / dw).ceil() as usize..=(hi / dw).floor() as usize).collect();
    assert!(ks.len() >= 5, "{} Welch bins in the band [{lo}, {hi}] rad/s", ks.len());
    let (est, segments) = welch(&s.zeta, dt, len, &ks);
    // The expected estimate: S_ζ (|S/A|² of the sea's transfer times S_η)
    // smoothed by the window's kernel, on a grid of Δω/8 over ±6 bins.
    let fine: Vec<f64> = (0..).map(|i| (ks[0] as f64 - 6.0) * dw + i as f64 * dw / 8.0).take_while(|&w| w <= (ks[ks.len() - 1] as f64 + 6.0) * dw).filter(|&w| w > 0.0).collect();
    let periods: Vec<f64> = fine.iter().map(|w| 2.0 * PI / w).collect();
    let transfer = c.solver.lock().unwrap().sea(&c.geometry, &c.dynamics, &c.sea, &periods).unwrap().transfer;
    let jonswap = Jonswap::new(&c.sea, c.geometry.gravity);
    let s_zeta: Vec<f64> = transfer.iter().map(|t| t.surge_over_a.unwrap().powi(2) * jonswap.density(t.omega)).collect();
    let expected: Vec<f64> = ks.iter().map(|&k| fine.iter().zip(&s_zeta).map(|(w, sz)| sz * hann_kernel(k as f64 * dw - w, dt, len) * dw / 8.0).sum()).collect();
    // Hann, 50 % overlap: ν ≈ 2K/(1 + 2·0.167²) degrees of freedom per bin.
    let nu = 2.0 * segments as f64 / (1.0 + 2.0 * 0.167f64.powi(2));
    let z = 3.9; // two-sided 1e-4 per bin
    let (low, high) = (chi2_ratio(nu, -z), chi2_ratio(nu, z));
    let ratios: Vec<f64> = est.iter().zip(&expected).map(|(e, x)| e / x).collect();
    eprintln!("{segments} segments of {len} samples, ν = {nu:.0}, band [{lo:.4}, {hi:.4}] rad/s, {} bins; χ² band [{low:.3}, {high:.3}]; Welch/S_ζ: {:?}", ks.len(), ratios.iter().map(|r| (r * 1000.0).round() / 1000.0).collect::<Vec<_>>());
    for (k, r) in ks.iter().zip(&ratios) {
        assert!(*r > low && *r < high, "ω = {}: Welch/S_ζ = {r}", *k as f64 * dw);
    }
    // The band's mean ratio, its bins treated as independent.
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let sd = (2.0 / (nu * ratios.len() as f64)).sqrt();
    eprintln!("mean Welch/S_ζ over the band {mean:.4} (spread {sd:.4})");
    assert!((mean - 1.0).abs() < 4.0 * sd, "{mean}");
}

#[test]
fn eta_and_the_tether_mid_points_sample_their_own_spectra() {
    let c = case();
    let (r, s) = (&c.realisation, &c.series);
    let col = |name: &str| -> (&[f64], Box<dyn Fn(&tlp_surge::sea::realisation::Component) -> f64>) {
        match name {
            "eta_left" => (&s.eta_left, Box::new(|k| k.eta_left.re.hypot(k.eta_left.im))),
            "eta_right" => (&s.eta_right, Box::new(|k| k.eta_right.re.hypot(k.eta_right.im))),
            "tether1_mid" => (&s.tether1_mid, Box::new(|k| k.tether1_mid.re.hypot(k.tether1_mid.im))),
            _ => (&s.tether2_mid, Box::new(|k| k.tether2_mid.re.hypot(k.tether2_mid.im))),
        }
    };
    for name in ["eta_left", "eta_right", "tether1_mid", "tether2_mid"] {
        let (x, h) = col(name);
        // The line spectrum's m0 and, as a continuous density per bin, the spread.
        let m0: f64 = r.components.iter().map(|k| 0.5 * (k.amplitude * h(k)).powi(2)).sum();
        let spread = variance_spread(r.components.iter().map(|k| (k.width, 0.5 * (k.amplitude * h(k)).powi(2) / k.width)), s.duration);
        let var = variance(x);
        let z = (var - m0) / spread;
        eprintln!("{name}: var {var:.5e}, components' m0 {m0:.5e}, spread {spread:.2e}: {z:.2} spreads");
        assert!(z.abs() < 4.0, "{name}: {z}");
    }
}

#[test]
fn the_surge_maxima_follow_the_rayleigh_law_of_the_same_m0() {
    let c = case();
    let s = &c.series;
    let m = &s.surge_maxima;
    let m0 = c.stats.surge.m0;
    // Rice: zero up-crossings at the rate 1/Tz.
    let expected = s.duration / c.stats.surge.tz;
    let z_count = (m.count as f64 - expected) / expected.sqrt();
    // The mean of the highest third of a Rayleigh law (the shared density),
    // by the trapezoid rule above its 2/3 quantile x₃ = √(2 m0 ln 3).
    let x3 = (2.0 * m0 * 3f64.ln()).sqrt();
    let n = 20_000;
    let top = 12.0 * m0.sqrt();
    let h = (top - x3) / n as f64;
    let mut mean_top = 0.0;
    for i in 0..=n {
        let x = x3 + i as f64 * h;
        let w = if i == 0 || i == n { 0.5 } else { 1.0 };
        mean_top += w * h * x * rayleigh_density(x, m0);
    }
    mean_top *= 3.0;
    let sample = m.significant_amplitude.unwrap();
    let e = sample / mean_top - 1.0;
    eprintln!("{} maxima (Rice: {expected:.0}, {z_count:.2} √n), sample significant amplitude {sample:.4} m, Rayleigh's {mean_top:.4} m (2√m0 = {:.4} m): {:.2}%", m.count, 2.0 * m0.sqrt(), 100.0 * e);
    assert!((mean_top / (2.0 * m0.sqrt()) - 1.0).abs() < 0.01, "the Rayleigh top third is ≈ 2√m0");
    assert!(z_count.abs() < 4.0, "{z_count}");
    assert!(e.abs() < 0.05, "{e}");
    assert!(m.values.iter().all(|v| *v > 0.0) && m.values.len() == m.count);
}

#[test]
fn the_same_seed_gives_the_same_bits_and_another_seed_another_series() {
    let c = case();
    // A fresh solver (the sea's fit solved again, no cache shared), the
    // same seed: the first half hour of the case's 4 h series, bit for bit.
    let mut solver = Solver::new();
    let sea = SeaState { duration: 1800.0, ..c.sea };
    let a = solver.sea_series(&c.geometry, &c.dynamics, &sea, 7, DEFAULT_COMPONENTS, None).unwrap();
    let other = series(&solver.sea_realisation(&c.geometry, &c.dynamics, &sea, 8, DEFAULT_COMPONENTS, None).unwrap(), 1800.0, None).unwrap();
    let n = a.zeta.len();
    let head = |v: &[f64]| v[..n].iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (x, y) in [(&a.zeta, &c.series.zeta), (&a.eta_left, &c.series.eta_left), (&a.eta_right, &c.series.eta_right), (&a.tether1_mid, &c.series.tether1_mid), (&a.tether2_mid, &c.series.tether2_mid)] {
        assert_eq!(head(x), head(y), "the same seed: the same bits");
    }
    let diff = a.zeta.iter().zip(&other.zeta).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n as f64;
    eprintln!("same seed from a fresh solver: {n} samples bit for bit; seeds 7 and 8: mean (Δζ)² / m0 = {:.3}", diff / c.stats.surge.m0);
    // Independent phases: E(Δζ)² = 2 m0.
    assert!(diff > 0.5 * c.stats.surge.m0, "{diff}");
    // The generator: SplitMix64's published first output for seed 0.
    assert_eq!(SplitMix64::new(0).next_u64(), 0xE220_A839_7B1D_CDAF);
}

#[test]
fn bad_seeds_components_and_steps_are_named_errors() {
    for (seed, comps, name) in [(Some(-1.0), None, "seed"), (Some(0.5), None, "seed"), (Some(1e300), None, "seed"), (None, Some(100.0), "components"), (None, Some(f64::NAN), "components"), (None, Some(256.5), "components")] {
        let e = realisation_options(seed, comps).unwrap_err();
        assert_eq!(e.parameter, name, "{e}");
        assert!(e.message.contains("valid range"), "{e}");
    }
    let (g, d) = base();
    let sea = SeaState { duration: 600.0, ..SeaState::default() };
    for dt in [0.0, -1.0, f64::NAN, 11.0] {
        let e = Solver::new().sea_series(&g, &d, &sea, 1, DEFAULT_COMPONENTS, Some(dt)).unwrap_err();
        assert_eq!(e.parameter, "dt", "{e}");
        assert!(e.message.contains("valid range"), "{e}");
    }
    // Too many samples: named by the step when given, else by the duration.
    let r = &case().realisation;
    assert_eq!(series(r, 600.0, Some(1e-6)).unwrap_err().parameter, "dt");
    assert_eq!(series(r, 1e7, None).unwrap_err().parameter, "duration");
    assert_eq!(series(r, f64::NAN, None).unwrap_err().parameter, "duration");
}
