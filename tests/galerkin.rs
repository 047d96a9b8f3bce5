//! The Galerkin fluid solver (src/fluid/galerkin/, docs/model.md §10): structural
//! identities for every basis size, agreement with plain matching
//! extrapolated in N, the converged docs/model.md §13 table, convergence in M,
//! and the gap flow at the tether. Tolerances are stated per test.
mod common;
use common::tanh_sinh;

use std::f64::consts::PI;
use tlp_surge::fluid::galerkin::{self, acb_basis, gegenbauer, hurwitz_zeta, BasisFunction, Family, GalerkinProblem};
use tlp_surge::fluid::{split, FluidSolution};
use tlp_surge::params::{Dynamics, Geometry};
use tlp_surge::platform::{respond, DynamicSetup};
use tlp_surge::tether::TetherGrid;

const RHO: f64 = 1025.0;

fn geo(h: f64, d: f64, b: f64) -> Geometry {
    Geometry { depth: h, draft: d, half_width: b, ..Geometry::default() }
}

fn base() -> Geometry {
    Geometry::default()
}

/// The five compared quantities: R, T (absolute), μ_a, λ_r, |F_exc| (relative).
fn quantities(f: &FluidSolution) -> [f64; 5] {
    [f.fixed_reflection(), f.fixed_transmission(), f.added_mass(RHO), f.radiation_damping(RHO), f.excitation_force(RHO).norm()]
}

/// Max error of `a` against `b`: absolute for R, T, relative for the rest.
fn max_error(a: &[f64; 5], b: &[f64; 5]) -> f64 {
    let mut e: f64 = 0.0;
    for i in 0..5 {
        let d = (a[i] - b[i]).abs();
        e = e.max(if i < 2 { d } else { d / b[i].abs() });
    }
    e
}

fn haskind_ratio(f: &FluidSolution, g: &Geometry) -> f64 {
    let lam = f.radiation_damping(RHO);
    let fe = f.excitation_force(RHO).norm();
    fe * fe / (2.0 * RHO * g.gravity * f.group_velocity) / lam
}


fn weight(f: &BasisFunction, t: f64, tc: f64) -> f64 {
    (tc * (1.0 + t)).powf(f.nu - 0.5) * gegenbauer(2 * f.degree, f.nu, t)
}

#[test]
fn basis_is_round_robin_acb() {
    let b = acb_basis(7);
    let fam: Vec<Family> = b.iter().map(|f| f.family).collect();
    assert_eq!(fam, vec![Family::A, Family::C, Family::B, Family::A, Family::C, Family::B, Family::A]);
    assert_eq!(b.iter().map(|f| f.degree).collect::<Vec<_>>(), vec![0, 0, 0, 1, 1, 1, 2]);
    let e = galerkin::even_basis(7);
    assert_eq!(e.len(), 8);
    assert_eq!((e[7].family, e[7].degree), (Family::A, 3));
}

#[test]
fn projections_match_quadrature() {
    // Closed-form cosine and scaled cosh transforms vs tanh-sinh quadrature
    // of the singular weights: 1e-13 relative to ∫|w|.
    for fam in [Family::A, Family::B, Family::C] {
        for j in 0..4 {
            let f = BasisFunction::new(fam, j);
            let size = tanh_sinh(|t, tc| weight(&f, t, tc).abs());
            for &kappa in &[0.0, 0.5, PI, 7.3, 3.0 * PI, 30.0, 60.0] {
                let q = tanh_sinh(|t, tc| weight(&f, t, tc) * (kappa * t).cos());
                let c = f.cos_transform(kappa);
                assert!((q - c).abs() < 1e-13 * size, "{fam:?}{j} κ={kappa}: closed {c} vs quadrature {q}");
            }
            for &y in &[0.01, 1.0, 9.0, 40.0] {
                let q = tanh_sinh(|t, tc| weight(&f, t, tc) * 0.5 * ((y * (t - 1.0)).exp() + (-y * (t + 1.0)).exp()));
                let c = f.cosh_transform_scaled(y);
                assert!((q - c).abs() < 1e-13 * size, "{fam:?}{j} y={y}: closed {c} vs quadrature {q}");
            }
        }
    }
}

#[test]
fn hurwitz_zeta_values() {
    // ζ(2, 1) = π²/6, ζ(4, 1) = π⁴/90; ζ(7/3, 50) against a direct sum with
    // an integral tail estimate (1e-13 relative).
    assert!((hurwitz_zeta(2.0, 1.0) - PI * PI / 6.0).abs() < 1e-14);
    assert!((hurwitz_zeta(4.0, 1.0) - PI.powi(4) / 90.0).abs() < 1e-14);
    let s = 7.0 / 3.0;
    let direct: f64 = (50..200_000).map(|m| (m as f64).powf(-s)).sum::<f64>() + hurwitz_zeta(s, 200_000.0);
    let z = hurwitz_zeta(s, 50.0);
    assert!(((z - direct) / z).abs() < 1e-13, "{z} vs {direct}");
}

#[test]
fn energy_haskind_and_antisymmetry_for_every_basis_size() {
    // R² + T² = 1 (1e-12), Haskind λr = |F_exc|²/(2ρ g c_g) (1e-8),
    // a_1^r = -c_1^r (1e-13 relative), M = 1..12, five geometries, four periods.
    let geos = [base(), geo(5.0, 1.0, 4.0), geo(50.0, 2.0, 4.0), geo(20.0, 2.0, 0.05), geo(20.0, 6.0, 4.0)];
    let mut worst = [0.0f64; 3];
    for g in &geos {
        for m in 1..=12 {
            let p = GalerkinProblem::new(g, m);
            for &t in &[2.0, 5.0, 10.0, 20.0] {
                let f = p.solve(t);
                let (r, tr) = (f.fixed_reflection(), f.fixed_transmission());
                let energy = (r * r + tr * tr - 1.0).abs();
                let hask = (haskind_ratio(&f, g) - 1.0).abs();
                let anti = (f.radiation_reflected + f.radiation_transmitted).norm() / f.radiation_transmitted.norm();
                assert!(energy < 1e-12, "{g:?} M={m} T={t}: |R²+T²-1| = {energy:e}");
                assert!(hask < 1e-8, "{g:?} M={m} T={t}: Haskind off by {hask:e}");
                assert!(anti < 1e-13, "{g:?} M={m} T={t}: a^r + c^r = {anti:e}");
                worst = [worst[0].max(energy), worst[1].max(hask), worst[2].max(anti)];
            }
        }
    }
    eprintln!("worst energy {:e}, Haskind {:e}, antisymmetry {:e}", worst[0], worst[1], worst[2]);
}

#[test]
fn radiation_damping_matches_far_field() {
    // λr = 2ρ g c_g |a_1^rad|²/σ² (docs/model.md), 1e-8 relative (as Haskind:
    // the wall force and the far field are different projections).
    for g in [base(), geo(5.0, 1.0, 4.0), geo(20.0, 2.0, 0.05)] {
        for &t in &[2.0, 6.0, 15.0] {
            let f = galerkin::solve(&g, 9, t);
            let far = 2.0 * RHO * g.gravity * f.group_velocity * f.radiation_reflected.norm_sqr() / (f.omega * f.omega);
            let lam = f.radiation_damping(RHO);
            assert!(((far - lam) / lam).abs() < 1e-8, "{g:?} T={t}: far field {far} vs {lam}");
        }
    }
}

#[test]
fn deep_water_and_long_waves_stay_finite() {
    // kh up to ~4000 (ive scaling) and kh → 0: finite, energy to 1e-12.
    for (g, t) in [(geo(2000.0, 2.0, 4.0), 1.0), (geo(20.0, 2.0, 4.0), 500.0), (geo(20.0, 19.5, 4.0), 3.0)] {
        let f = galerkin::solve(&g, 9, t);
        let q = quantities(&f);
        assert!(q.iter().all(|v| v.is_finite()), "{g:?} T={t}: {q:?}");
        let e = (q[0] * q[0] + q[1] * q[1] - 1.0).abs();
        assert!(e < 1e-12, "{g:?} T={t}: energy {e:e}");
    }
}

#[test]
fn tail_makes_results_independent_of_nsum() {
    // Nsum 25, 50, 100 against 400 (base case): 1e-9 at M = 6 and 12, where
    // truncating at Nsum without a tail would leave ~1e-3. At M = 9 the
    // eigen-truncated solve has a noise floor (an eigenvalue near the 1e-15
    // cut) of up to ~7e-8 in μ_a at T = 2 s, where μ_a is small
    // (the design study, docs/model.md §11.2, quotes 6e-9 for its numpy solve): 2e-7 there.
    let g = base();
    for (m, tol) in [(6usize, 1e-9), (9, 2e-7), (12, 1e-9)] {
        for &t in &[2.0, 4.0, 10.0] {
            let r = quantities(&GalerkinProblem::with_nsum(&g, m, 400).solve(t));
            for nsum in [25usize, 50, 100] {
                let q = quantities(&GalerkinProblem::with_nsum(&g, m, nsum).solve(t));
                let e = max_error(&q, &r);
                assert!(e < tol, "M={m} T={t} Nsum={nsum}: {e:e}");
            }
        }
    }
}

#[test]
fn error_falls_with_basis_size() {
    // Base case, max over T of the five quantities against M = 15:
    // monotone decrease M = 3 → 6 → 9, and M = 9 below 1e-6.
    let g = base();
    let periods = [2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 16.0];
    let reference = GalerkinProblem::new(&g, 15);
    let refs: Vec<[f64; 5]> = periods.iter().map(|&t| quantities(&reference.solve(t))).collect();
    let mut errs = Vec::new();
    for m in [3usize, 6, 9] {
        let p = GalerkinProblem::new(&g, m);
        let e = periods.iter().zip(&refs).map(|(&t, r)| max_error(&quantities(&p.solve(t)), r)).fold(0.0, f64::max);
        errs.push(e);
    }
    eprintln!("base-case max errors M = 3, 6, 9: {errs:?}");
    assert!(errs[0] > errs[1] && errs[1] > errs[2], "{errs:?}");
    assert!(errs[2] < 1e-6, "{errs:?}");
}

#[test]
fn documented_basis_sizes_reach_1e4() {
    // docs/model.md §11.2 "all 5 quantities: 1e-4": shallow M = 4, deep draft M = 4,
    // thin M = 7, deep water M = 8, base M = 6; reference M = 15 (thin: 18).
    let cases = [
        (geo(5.0, 1.0, 4.0), 4usize, 15usize),
        (geo(20.0, 6.0, 4.0), 4, 15),
        (geo(20.0, 2.0, 0.05), 7, 18),
        (geo(50.0, 2.0, 4.0), 8, 15),
        (base(), 6, 15),
    ];
    let periods = [2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 16.0, 20.0];
    for (g, m, mref) in cases {
        let p = GalerkinProblem::new(&g, m);
        let r = GalerkinProblem::new(&g, mref);
        let mut worst: f64 = 0.0;
        for &t in &periods {
            worst = worst.max(max_error(&quantities(&p.solve(t)), &quantities(&r.solve(t))));
        }
        eprintln!("{g:?} M={m}: max error {worst:e}");
        assert!(worst < 1e-4, "h={} d={} b={} M={m}: {worst:e}", g.depth, g.draft, g.half_width);
    }
}

/// Plain matching (split) at N = 400, 800, 1600.
fn plain_sequence(g: &Geometry, t: f64) -> [[f64; 5]; 3] {
    [400usize, 800, 1600].map(|n| quantities(&split::solve(&Geometry { modes: n, ..*g }, t)))
}

/// Richardson extrapolation with rate N^(-4/3) from N = 400 and 800:
/// X∞ = (X800·800^{4/3} - X400·400^{4/3})/(800^{4/3} - 400^{4/3}).
fn richardson(x: &[[f64; 5]; 3]) -> [f64; 5] {
    let (wa, wb) = (400f64.powf(4.0 / 3.0), 800f64.powf(4.0 / 3.0));
    let mut out = [0.0; 5];
    for i in 0..5 {
        out[i] = (x[1][i] * wb - x[0][i] * wa) / (wb - wa);
    }
    out
}

/// Three-point extrapolation X = X∞ + a N^(-4/3) + c N^(-2) from N = 400, 800, 1600.
fn richardson2(x: &[[f64; 5]; 3]) -> [f64; 5] {
    let n = [400f64, 800.0, 1600.0];
    let mut out = [0.0; 5];
    for i in 0..5 {
        // Solve the 3×3 system by Cramer's rule.
        let row = |k: usize| [1.0, n[k].powf(-4.0 / 3.0), n[k].powf(-2.0)];
        let m = [row(0), row(1), row(2)];
        let det3 = |m: [[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let mut m0 = m;
        for k in 0..3 {
            m0[k][0] = x[k][i];
        }
        out[i] = det3(m0) / det3(m);
    }
    out
}

#[test]
#[ignore = "plain matching at N = 400, 800, 1600: about 45 s in release on a shared 2-core machine"]
fn agrees_with_plain_matching_extrapolated_in_n() {
    // Base case, T = 2, 4, 8, 10 s, Galerkin M = 9; errors absolute in R, T,
    // relative in μ_a, λ_r, |F_exc|.
    // (a) Richardson(400, 800) with the rate N^(-4/3): 1e-5, except μ_a at
    //     T = 2 s (small, 534 kg/m): there plain matching is still
    //     pre-asymptotic at N = 400-800 (successive-difference ratios 2.9,
    //     2.8 instead of 2^{4/3} = 2.52) and the two-point rule is 3.4e-5 off:
    //     5e-5 for that entry.
    // (b) Three points (400, 800, 1600) with N^(-4/3) and N^(-2): 1e-5 for
    //     everything (measured ≤ 4e-7).
    let g = base();
    for &t in &[2.0, 4.0, 8.0, 10.0] {
        let seq = plain_sequence(&g, t);
        let q = quantities(&galerkin::solve(&g, 9, t));
        let x1 = richardson(&seq);
        let x2 = richardson2(&seq);
        let e2 = max_error(&q, &x2);
        eprintln!("T={t}: Galerkin {q:?}\n  Richardson(400,800) {x1:?} error {:e}\n  three-point {x2:?} error {e2:e}", max_error(&q, &x1));
        for i in 0..5 {
            let e = if i < 2 { (q[i] - x1[i]).abs() } else { ((q[i] - x1[i]) / x1[i]).abs() };
            let tol = if t == 2.0 && i == 2 { 5e-5 } else { 1e-5 };
            assert!(e < tol, "T={t} quantity {i}: Galerkin {} vs Richardson {} ({e:e})", q[i], x1[i]);
        }
        assert!(e2 < 1e-5, "T={t}: three-point extrapolation off by {e2:e}");
    }
}

#[test]
fn converged_reference_table() {
    // REFERENCE.md's converged table (docs/model.md §13), Galerkin M = 9 with
    // the tether gap modes wanted at ε = 0.1 m, the Solver's grid. Relative
    // tolerances about 2-3x the worst measured errors (printed).
    const HYDRO_TOL: f64 = 2e-6;
    // Measured 7.7e-7 (|F_exc| at T = 8 s) and 2.8e-6 (R at T = 6 s).
    const DRAG_TOL: f64 = 7e-6;
    // Columns: T, R, T, |S|/A drag, no drag, Rd1, Rd2, μa, λr, |F_exc|/A, fixed R.
    let table = [
        [4.0, 0.133292, 0.988806, 1.126829, 1.130388, 3.335668e-02, 3.519349e-02, 5795.334, 17311.545, 32984.266, 0.971465],
        [6.0, 0.085574, 0.993395, 2.112112, 2.121862, 7.244411e-02, 7.514770e-02, 14079.814, 7598.855, 27706.534, 0.674223],
        [8.0, 0.135050, 0.973074, 5.177098, 5.302660, 2.210639e-01, 2.136414e-01, 13910.940, 2365.271, 18772.955, 0.400138],
        [10.0, 0.705827, 0.440283, 12.270298, 15.178339, 6.394268e-01, 5.978337e-01, 13032.755, 1042.711, 13945.649, 0.275223],
    ];
    let g = base();
    let d = Dynamics::default();
    let setup = DynamicSetup::new(&g, &d);
    let a = d.amplitude;
    let mut worst_hydro: f64 = 0.0;
    let mut worst_drag: f64 = 0.0;
    for row in table {
        let mut f = galerkin::solve(&g, 9, row[0]);
        f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
        let grid = TetherGrid::for_inset(g.gap(), f.gap_modes(), d.inset);
        let p = respond(&f, &setup, &grid, None);
        assert!(p.converged(), "T={}: drag iteration {:?}", row[0], p.status);
        let hydro = [
            (row[4], p.surge_no_drag.norm() / a),
            (row[7], f.added_mass(RHO)),
            (row[8], f.radiation_damping(RHO)),
            (row[9], f.excitation_force(RHO).norm()),
            (row[10], f.fixed_reflection()),
        ];
        for (i, (want, got)) in hydro.iter().enumerate() {
            let e = ((got - want) / want).abs();
            worst_hydro = worst_hydro.max(e);
            eprintln!("T={} hydro column {i}: {e:.1e}", row[0]);
            assert!(e < HYDRO_TOL, "T={} hydro column {i}: {got} vs {want} ({e:e})", row[0]);
        }
        let drag = [(row[1], p.reflected.norm() / a), (row[2], p.transmitted.norm() / a), (row[3], p.surge.norm() / a), (row[5], p.rd[0]), (row[6], p.rd[1])];
        for (i, (want, got)) in drag.iter().enumerate() {
            let e = ((got - want) / want).abs();
            worst_drag = worst_drag.max(e);
            eprintln!("T={} drag column {i}: {e:.1e}", row[0]);
            assert!(e < DRAG_TOL, "T={} drag column {i}: {got} vs {want} ({e:e})", row[0]);
        }
    }
    eprintln!("worst relative error: hydrodynamic {worst_hydro:e}, with drag {worst_drag:e}");
}

/// U(z) = Σ u_m cos(λ_m s) at the tether x = -b + ε on `n` heights.
fn profile(f: &FluidSolution, inset: f64, n: usize) -> (Vec<f64>, f64) {
    let g = &f.geometry;
    let x = -g.half_width + inset;
    let l = g.gap();
    let (us, ur) = f.gap_velocity(x);
    let mut out = Vec::with_capacity(2 * n);
    for q in 0..n {
        let s = l * (q as f64 + 0.5) / n as f64;
        let (mut a, mut b) = (num_complex::Complex64::new(0.0, 0.0), num_complex::Complex64::new(0.0, 0.0));
        for m in 0..us.len() {
            let c = (m as f64 * PI * s / l).cos();
            a += us[m] * c;
            b += ur[m] * c;
        }
        out.push(a.norm());
        out.push(b.norm());
    }
    let scale = out.iter().copied().fold(0.0, f64::max);
    (out, scale)
}

fn profile_error(a: &FluidSolution, b: &FluidSolution, inset: f64) -> f64 {
    let (pa, _) = profile(a, inset, 400);
    let (pb, sb) = profile(b, inset, 400);
    pa.iter().zip(&pb).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / sb
}

#[test]
fn tether_flow_profile_converges_in_basis_and_modes() {
    // Base case, tether at ε = 0.1 m, T = 4, 8, 12 s. Reference M = 15 with
    // 800 gap modes. (a) 400 modes: the profile error falls M = 6 → 9 → 12
    // and M = 9 is below 1e-3 (docs/model.md §11.4: 3e-5); (b) M = 12: the error
    // falls with the gap-mode count 100 → 200 → 400 (§5: 0.05, 6e-3, 1.3e-4).
    let g = base();
    let inset = 0.1;
    let reference = GalerkinProblem::new(&g, 15);
    for &t in &[4.0, 8.0, 12.0] {
        let mut r = reference.solve(t);
        r.ensure_gap_modes(800);
        let mut by_m = Vec::new();
        for m in [6usize, 9, 12] {
            let mut f = GalerkinProblem::new(&g, m).solve(t);
            f.ensure_gap_modes(400);
            by_m.push(profile_error(&f, &r, inset));
        }
        let mut by_n = Vec::new();
        let f12 = GalerkinProblem::new(&g, 12).solve(t);
        for n in [100usize, 200, 400] {
            let mut f = f12.clone();
            f.ensure_gap_modes(n);
            by_n.push(profile_error(&f, &r, inset));
        }
        eprintln!("T={t}: profile error by M (6, 9, 12) {by_m:?}; by modes (100, 200, 400) {by_n:?}");
        assert!(by_m[0] > by_m[1] && by_m[1] > by_m[2], "T={t}: {by_m:?}");
        assert!(by_m[1] < 1e-3, "T={t}: {by_m:?}");
        assert!(by_n[0] > by_n[1] && by_n[1] > by_n[2], "T={t}: {by_n:?}");
        // Mean flow u_1 is a flux: converges like the integrated quantities.
        let (u9, _) = GalerkinProblem::new(&g, 9).solve(t).gap_velocity(0.0);
        let (u15, _) = r.gap_velocity(0.0);
        let (_, scale) = profile(&r, inset, 50);
        assert!((u9[0] - u15[0]).norm() < 1e-6 * scale, "T={t}: mean flow {} vs {}", u9[0], u15[0]);
    }
}

#[test]
fn gap_flow_extension_is_consistent() {
    // flows(n) is a prefix of flows(n') for n < n', including past the cached
    // projection table (1e-15 relative); the default count is wanted_modes(0.1).
    let g = base();
    let f = galerkin::solve(&g, 9, 6.0);
    assert_eq!(f.gap_modes(), f.wanted_gap_modes(0.1));
    // ceil(20 ℓ/(π ε)) with ℓ = 18 m, ε = 0.1 m (docs/model.md §10): 1145.9 → 1146.
    assert_eq!(f.wanted_gap_modes(0.1), 1146);
    assert_eq!(galerkin::GAP_TAIL_PHASE, 20.0);
    // ε = 0.01 m (the page's smallest inset): 11 459.2 → 11 460, converged;
    // below 20ℓ/(50 000π) = 2.3 mm the truncated 1200.
    assert_eq!(f.wanted_gap_modes(0.01), 11460);
    assert!(galerkin::gap_series_converged(g.gap(), 0.01));
    assert_eq!(f.wanted_gap_modes(1e-6), galerkin::TRUNCATED_GAP_MODES);
    assert!(!galerkin::gap_series_converged(g.gap(), 1e-6));
    assert_eq!(f.wanted_gap_modes(100.0), 16);
    let src = f.gap_source.clone().expect("Galerkin provides a gap source");
    let (s1, r1) = src.flows(50);
    let (s2, r2) = src.flows(5000);
    assert_eq!(s1.uniform, s2.uniform);
    for m in 1..50 {
        assert_eq!(s1.left[m], s2.left[m]);
        assert_eq!(r1.right[m], r2.right[m]);
    }
    // The tail of flows(5000) is computed directly; compare a mode near the
    // table end with its direct projection.
    let p = GalerkinProblem::new(&g, 9);
    let (table_rows, _) = (p.exact_modes().1, 0);
    assert!(table_rows < 5000);
    let m = table_rows + 10;
    assert!(s2.left[m].norm() > 0.0 && s2.left[m].norm() < s2.left[100].norm());
    // Zero net flux of the even (scattering) part: the uniform mode of the
    // scattering flow equals the odd part's, i.e. both tethers see the same
    // mean flow.
    let b = g.half_width;
    let (ua, _) = f.gap_velocity(-b + 0.1);
    let (ub, _) = f.gap_velocity(b - 0.1);
    assert!((ua[0] - ub[0]).norm() <= 1e-15 * ua[0].norm());
}

#[test]
fn fast_band_agrees_with_exact_sums() {
    // The default asymptotic band (docs/model.md §10.5: Hankel expansion, mode
    // dependence in scalar sums, Nsum < m ≤ N2) against the reference path
    // that sums every outer mode to the same N2 term by term with exact
    // Bessel values (same closed-form tail). Errors absolute in R, T,
    // relative in μ_a, λ_r, |F_exc|; T = 2..20 s. Tolerances are the solve's
    // noise floors, not the band's error:
    // * base M = 6, 12; shallow, deep draft M = 9: 1e-9 (measured ≤ 3e-11);
    // * base M = 9: 2e-8 (measured 6e-9, μ_a at T = 2.5 s: the eigenvalue
    //   near the 1e-15 cut, see tail_makes_results_independent_of_nsum);
    // * thin b = 0.05 and deep h = 50, M = 9: 1e-6 (measured ≤ 6e-7; the
    //   exact path itself moves by up to 2e-6 between Nsum = 100 and 400).
    let cases = [
        (base(), 6usize, 1e-9),
        (base(), 12, 1e-9),
        (geo(5.0, 1.0, 4.0), 9, 1e-9),
        (geo(20.0, 6.0, 4.0), 9, 1e-9),
        (base(), 9, 2e-8),
        (geo(20.0, 2.0, 0.05), 9, 1e-6),
        (geo(50.0, 2.0, 4.0), 9, 1e-6),
    ];
    let periods = [2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 16.0, 20.0];
    for (g, m, tol) in cases {
        let fast = GalerkinProblem::new(&g, m);
        let exact = GalerkinProblem::with_exact_sums(&g, m);
        assert_eq!(exact.exact_modes().0, exact.outer_modes());
        assert_eq!(fast.outer_modes(), exact.outer_modes());
        assert!(fast.exact_modes().0 < fast.outer_modes());
        let mut worst: f64 = 0.0;
        for &t in &periods {
            let e = max_error(&quantities(&fast.solve(t)), &quantities(&exact.solve(t)));
            assert!(e < tol, "h={} d={} b={} M={m} T={t}: fast vs exact sums {e:e}", g.depth, g.draft, g.half_width);
            worst = worst.max(e);
        }
        eprintln!("h={} d={} b={} M={m}: fast vs exact sums {worst:e}", g.depth, g.draft, g.half_width);
    }
}

/// The converged default's Rd does not move when the gap series is doubled,
/// down to the page's smallest inset (ε = 0.01 m) at h = 20 and 60 m, where
/// ceil(20ℓ/(πε)) is 11 460 and 36 924 modes (with a 1200-mode cap
/// Rd was off by 2e-4 and 2e-3 relative there). Solver (its own grid and
/// tables) against the direct map with twice the modes on its own grid;
/// tolerance 1e-9 relative.
#[test]
fn rd_is_converged_in_the_gap_mode_count_at_small_insets() {
    use tlp_surge::sweep::Solver;
    for (depth, period) in [(20.0, 8.0), (60.0, 4.0)] {
        let g = Geometry { depth, ..base() };
        let d = Dynamics { inset: 0.01, ..Dynamics::default() };
        let mut solver = Solver::new();
        solver.curve(&g, &d, &[period]).unwrap();
        let p = solver.last_responses()[0].clone();
        assert!(p.converged(), "{:?}", p.status);
        let mut f = galerkin::solve(&g, 9, period);
        let wanted = f.wanted_gap_modes(d.inset);
        assert!(wanted > 10_000 && galerkin::gap_series_converged(g.gap(), d.inset));
        f.ensure_gap_modes(2 * wanted);
        let grid = TetherGrid::for_inset(g.gap(), 2 * wanted, d.inset);
        let q = respond(&f, &DynamicSetup::new(&g, &d), &grid, None);
        let rel = (p.rd[0] - q.rd[0]).abs().max((p.rd[1] - q.rd[1]).abs()) / q.rd[0].max(q.rd[1]);
        eprintln!("h = {depth}: {wanted} modes, Rd {:?} vs {:?} with {}: {rel:.2e}", p.rd, q.rd, 2 * wanted);
        assert!(rel < 1e-9, "h = {depth}: {rel:e}");
    }
}

/// `with_nsum_exact` (the exact-sum reference at an explicit Nsum): at the
/// default Nsum it is `with_exact_sums`; at Nsum = 25 and 100 it sums every
/// outer mode exactly and agrees with the fast band at the same Nsum, and
/// (with the closed-form tail) with itself across Nsum (base case, M = 6,
/// T = 2, 4, 10 s; errors as in `max_error`). Tolerances about 2.5x the
/// measured errors (printed).
#[test]
fn exact_sums_at_an_explicit_nsum_agree_with_the_fast_band() {
    let g = base();
    let m = 6;
    let periods = [2.0, 4.0, 10.0];
    let default = GalerkinProblem::with_nsum_exact(&g, m, galerkin::DEFAULT_NSUM);
    let named = GalerkinProblem::with_exact_sums(&g, m);
    for &t in &periods {
        assert_eq!(quantities(&default.solve(t)), quantities(&named.solve(t)), "T = {t}");
    }
    let (mut band, mut across): (f64, f64) = (0.0, 0.0);
    let reference = GalerkinProblem::with_nsum_exact(&g, m, 100);
    for nsum in [25usize, 100] {
        let exact = GalerkinProblem::with_nsum_exact(&g, m, nsum);
        let fast = GalerkinProblem::with_nsum(&g, m, nsum);
        assert_eq!(exact.exact_modes().0, exact.outer_modes(), "Nsum = {nsum}: every outer mode summed exactly");
        assert!(fast.exact_modes().0 < fast.outer_modes());
        for &t in &periods {
            let q = quantities(&exact.solve(t));
            band = band.max(max_error(&quantities(&fast.solve(t)), &q));
            across = across.max(max_error(&q, &quantities(&reference.solve(t))));
        }
    }
    eprintln!("exact sums at explicit Nsum: fast band vs exact {band:.1e}; exact Nsum = 25 vs 100 {across:.1e}");
    // Measured 2.0e-11 and 5.0e-12.
    assert!(band < 5e-11, "fast band vs exact sums {band:e}");
    assert!(across < 1.5e-11, "exact sums across Nsum {across:e}");
}

/// Source lines of the fluid solvers and their special functions, comments
/// removed: (file, line number, code).
fn solver_code_lines() -> Vec<(String, usize, String)> {
    fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for e in std::fs::read_dir(dir).expect("src/fluid is readable") {
            let p = e.expect("directory entry").path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("src/bessel.rs"), root.join("src/waves.rs")];
    walk(&root.join("src/fluid"), &mut files);
    let mut lines = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).expect("source file is readable");
        let name = f.strip_prefix(root).unwrap_or(&f).display().to_string();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("").to_string();
            lines.push((name.clone(), n + 1, code));
        }
    }
    lines
}

/// The Galerkin solve is ill-conditioned (cond K^R ~ 1e15 at M = 9): a
/// last-bit difference in any matrix entry moves μ_a, λ_r, |F_exc| and T by
/// ~1e-10 relative. Native and wasm builds give the same bits only if every
/// operation that is not exactly rounded by IEEE 754 runs the same code on
/// both: the transcendental functions from the libm crate (glibc's and
/// wasm32's std differ by an ulp at many arguments), e^{iθ} and |z| through
/// `waves::polar`/`waves::modulus` (num-complex's call the platform's), and
/// no nalgebra matrix-matrix product (matrixmultiply's native kernels fuse
/// multiply-adds). Fails on any platform call (as a method or as `f64::f(x)`)
/// left in the source of src/fluid, bessel.rs, waves.rs; the dependencies'
/// own code is outside the scan (nalgebra's SVD in the frequency fits'
/// weights calls the platform's hypot: a fit may differ by target within its
/// tolerance).
#[test]
fn the_fluid_solver_source_calls_no_platform_math() {
    let functions = [
        "sin", "cos", "tan", "sin_cos", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh", "exp", "exp2", "exp_m1", "ln", "log", "log2", "log10", "ln_1p", "powf", "powi",
        "cbrt", "hypot",
    ];
    let mut platform_calls: Vec<String> = functions.iter().flat_map(|f| [format!(".{f}("), format!("f64::{f}(")]).collect();
    platform_calls.extend(["from_polar(", "to_polar(", ".norm()", ".arg()", ".tr_mul(", ".mul_to(", ".gemm("].map(String::from));
    let lines = solver_code_lines();
    let mut found = Vec::new();
    let mut libm_calls = 0;
    for (file, n, code) in &lines {
        libm_calls += code.matches("libm::").count();
        for pat in &platform_calls {
            if code.contains(pat.as_str()) {
                found.push(format!("{file}:{n}: {pat} in `{}`", code.trim()));
            }
        }
    }
    eprintln!("{} source lines, {libm_calls} libm calls, {} platform-dependent calls", lines.len(), found.len());
    assert!(found.is_empty(), "platform-dependent arithmetic in the fluid solver:\n{}", found.join("\n"));
    assert!(libm_calls > 50, "the scan found the solver's libm calls ({libm_calls})");
}
