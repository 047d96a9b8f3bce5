//! The scene's fields (src/field.rs): free surface, tether deflections and
//! surge at one period, under both fluid methods, with and without drag.
use num_complex::Complex64 as C64;
use tlp_surge::field::{Field, FieldRequest, GALERKIN_OUTER_MODES};
use tlp_surge::fluid::{self, FluidSolution, OuterAmplitudes};
use tlp_surge::params::{Dynamics, FluidMethod, Geometry};
use tlp_surge::sweep::Solver;
use tlp_surge::waves;

fn galerkin() -> Geometry {
    Geometry::default()
}

fn plain(modes: usize) -> Geometry {
    Geometry { method: FluidMethod::Plain, modes, ..Geometry::default() }
}

fn field_at(g: &Geometry, period: f64, request: &FieldRequest) -> Field {
    Solver::new().field(g, &Dynamics::default(), &[period], period, request).expect("valid inputs")
}

fn values(a: &tlp_surge::field::ComplexArray) -> Vec<C64> {
    a.re.iter().zip(&a.im).map(|(r, i)| C64::new(*r, *i)).collect()
}

/// (case name, η, tether1, tether2, S, R, T).
type Case = (&'static str, Vec<C64>, Vec<C64>, Vec<C64>, C64, f64, f64);

/// The drag and no-drag cases.
fn cases(f: &Field) -> Vec<Case> {
    let d = &f.drag;
    let n = &f.no_drag;
    let s = |c: &tlp_surge::field::Complex| C64::new(c.re, c.im);
    vec![
        ("drag", values(d.eta.as_ref().unwrap()), values(d.tether1.as_ref().unwrap()), values(d.tether2.as_ref().unwrap()), s(d.surge.as_ref().unwrap()), d.reflection.unwrap(), d.transmission.unwrap()),
        ("no_drag", values(n.eta.as_ref().unwrap()), values(n.tether1.as_ref().unwrap()), values(n.tether2.as_ref().unwrap()), s(n.surge.as_ref().unwrap()), n.reflection.unwrap(), n.transmission.unwrap()),
    ]
}

#[test]
fn far_field_envelopes_are_one_plus_and_minus_r_left_and_t_right() {
    let a = Dynamics::default().amplitude;
    for g in [galerkin(), plain(15)] {
        for period in [3.0, 6.0, 9.5, 14.0] {
            let omega = 2.0 * std::f64::consts::PI / period;
            let k = waves::propagating_wavenumber(omega, g.depth, g.gravity);
            let k2 = waves::evanescent_wavenumbers(omega, g.depth, g.gravity, 1)[0];
            // 25 decay lengths of the first evanescent mode: e^{-25} ≈ 1e-11.
            let far = g.half_width + 25.0 / k2;
            let lam = 2.0 * std::f64::consts::PI / k;
            let n = 5000;
            let mut x: Vec<f64> = (0..n).map(|i| -far - lam * i as f64 / (n - 1) as f64).collect();
            x.extend((0..n).map(|i| far + lam * i as f64 / (n - 1) as f64));
            let f = field_at(&g, period, &FieldRequest { x: Some(x), z: None });
            assert!(f.x[..n].iter().all(|v| *v < 0.0) && f.x[n..].iter().all(|v| *v > 0.0));
            // The sampled extremes, refined on a second grid of ±1 spacing
            // around each (so the sampling error is (1/5000)² smaller).
            let refine = |xc: f64, case: usize, pick: fn(f64, f64) -> f64, start: f64| {
                let dx = lam / (n - 1) as f64;
                let xs: Vec<f64> = (0..n).map(|i| xc - dx + 2.0 * dx * i as f64 / (n - 1) as f64).collect();
                let fr = field_at(&g, period, &FieldRequest { x: Some(xs), z: None });
                cases(&fr)[case].1.iter().map(|e| e.norm()).fold(start, pick)
            };
            for (ci, (case, eta, _, _, _, r, t)) in cases(&f).into_iter().enumerate() {
                let left: Vec<f64> = eta[..n].iter().map(|e| e.norm()).collect();
                let right: Vec<f64> = eta[n..].iter().map(|e| e.norm()).collect();
                let imax = (0..n).max_by(|&i, &j| left[i].total_cmp(&left[j])).unwrap();
                let imin = (0..n).min_by(|&i, &j| left[i].total_cmp(&left[j])).unwrap();
                let max = refine(f.x[imax], ci, f64::max, 0.0);
                let min = refine(f.x[imin], ci, f64::min, f64::INFINITY);
                let what = format!("{} T={period} {case}", g.method.name());
                assert!((max / ((1.0 + r) * a) - 1.0).abs() < 1e-6, "{what}: max {max} vs (1+R)A = {}", (1.0 + r) * a);
                assert!((min / ((1.0 - r) * a) - 1.0).abs() < 1e-6, "{what}: min {min} vs (1-R)A = {}", (1.0 - r) * a);
                for v in &right {
                    assert!((v / (t * a) - 1.0).abs() < 1e-6, "{what}: right |η| {v} vs TA = {}", t * a);
                }
            }
        }
    }
}

/// `-iρg ∫_wall [ψ_I(-b, z) - ψ_III(b, z)] dz`, the force of the field's
/// pressure p = ρ∂φ/∂t = -iρgψ on both walls, per ρ, from the outer series
/// evaluated pointwise (graded Gauss–Legendre in z, z = -d + d t³ to absorb
/// the r^{2/3} corner behaviour).
fn wall_force_from_field(outer: &OuterAmplitudes, g: &Geometry) -> (C64, C64) {
    let (b, d) = (g.half_width, g.draft);
    let panels = 40;
    let (xg, wg) = tlp_surge::tether::gauss_legendre(8);
    let mut sum_s = C64::new(0.0, 0.0);
    let mut sum_r = C64::new(0.0, 0.0);
    for p in 0..panels {
        for (xi, wi) in xg.iter().zip(&wg) {
            let t = (p as f64 + 0.5 * (xi + 1.0)) / panels as f64;
            let w = wi * 0.5 / panels as f64 * 3.0 * d * t * t;
            let z = -d + d * t * t * t;
            let (sl, rl) = outer.potential(-b, z, g);
            let (sr, rr) = outer.potential(b, z, g);
            sum_s += (sl - sr) * w;
            sum_r += (rl - rr) * w;
        }
    }
    let f = C64::new(0.0, -g.gravity);
    (f * sum_s, f * sum_r)
}

#[test]
fn wall_pressure_of_the_field_integrates_to_the_solvers_wave_forces() {
    // Galerkin: the forces are variational (V·α with the infinite mode
    // tails), the field a 400-mode projection: independent paths. Plain:
    // the force is Σ(a_n - c_n)W_n with exact W_n, the field sums modes
    // pointwise.
    for (g, tol) in [(galerkin(), 2e-4), (plain(30), 1e-6)] {
        for period in [3.0, 6.0, 10.0, 16.0] {
            let f = fluid::solve(&g, period);
            let outer = f.outer_amplitudes(GALERKIN_OUTER_MODES);
            let (fs, fr) = wall_force_from_field(&outer, &g);
            let what = format!("{} T={period}", g.method.name());
            assert!((fs - f.excitation).norm() < tol * f.excitation.norm(), "{what}: excitation {fs} vs {}", f.excitation);
            assert!((fr - f.radiation).norm() < tol * f.radiation.norm(), "{what}: radiation {fr} vs {}", f.radiation);
        }
    }
}

/// ψ_II(-b, z) of the gap modes m ≥ 1 from the gap flow ∂ψ/∂x =
/// Σ (L_m e^{-λ(x+b)} + R_m e^{λ(x-b)}) Y_m: ψ_m(-b) = -L_m/λ + R_m e^{-2λb}/λ.
fn gap_potential(gap: &fluid::GapFlow, g: &Geometry, z: f64) -> C64 {
    let (b, l, h) = (g.half_width, g.gap(), g.depth);
    let mut s = C64::new(0.0, 0.0);
    for m in 1..gap.left.len() {
        let lam = waves::gap_wavenumber(m, l);
        s += (-gap.left[m] + gap.right[m] * (-2.0 * lam * b).exp()) / lam * (lam * (z + h)).cos();
    }
    s
}

/// The z-varying part of ψ on the gap interface x = -b, from the outer
/// series (region I) and from the gap flow (region II), for both problems:
/// returns max_z |Δ| (per unit A, per unit S) over the gap heights from
/// the seabed to 1 m below the corner.
fn interface_mismatch(f: &FluidSolution, outer: &OuterAmplitudes, g: &Geometry) -> [f64; 2] {
    let (h, d, b) = (g.depth, g.draft, g.half_width);
    // Gap mean of ψ_I by Gauss–Legendre on a graded map (corner at z = -d).
    let (xg, wg) = tlp_surge::tether::gauss_legendre(8);
    let (l, panels) = (h - d, 60);
    let mut mean = [C64::new(0.0, 0.0); 2];
    for p in 0..panels {
        for (xi, wi) in xg.iter().zip(&wg) {
            let t = (p as f64 + 0.5 * (xi + 1.0)) / panels as f64;
            let z = -d - l * t * t * t;
            let w = wi * 0.5 / panels as f64 * 3.0 * t * t;
            let (s, r) = outer.potential(-b, z, g);
            mean[0] += s * w;
            mean[1] += r * w;
        }
    }
    let mut worst = [0.0f64; 2];
    for i in 0..=40 {
        let z = -h + (l - 1.0) * i as f64 / 40.0; // stop 1 m below the corner
        let (s, r) = outer.potential(-b, z, g);
        let gap = [gap_potential(&f.gap_scatter, g, z), gap_potential(&f.gap_radiation, g, z)];
        for (j, v) in [s, r].iter().enumerate() {
            worst[j] = worst[j].max((v - mean[j] - gap[j]).norm());
        }
    }
    worst
}

#[test]
fn outer_series_and_gap_potential_agree_on_the_gap_interface() {
    for period in [4.0, 8.0, 12.0] {
        // Galerkin: ψ continuity is its (weakly imposed) matching condition;
        // the outer amplitudes are projections of the same solved velocity.
        // Measured at M = 9 (T = 4, 8 s): 7e-5 with the field's 400 outer
        // modes, 2e-5 with 1600 (the outer series' own truncation near the
        // corner dominates; M = 6 stalls at 2e-4, the basis error).
        let mut f = fluid::solve(&galerkin(), period);
        f.ensure_gap_modes(1200);
        let m = interface_mismatch(&f, &f.outer_amplitudes(GALERKIN_OUTER_MODES), &galerkin());
        assert!(m[0] < 1.5e-4 && m[1] < 1.5e-4, "galerkin T={period}, {GALERKIN_OUTER_MODES} modes: {m:?}");
        let fine = interface_mismatch(&f, &f.outer_amplitudes(1600), &galerkin());
        assert!(fine[0] < 0.5 * m[0] && fine[1] < 0.5 * m[1] && fine[0] < 4e-5 && fine[1] < 4e-5, "galerkin T={period}, 1600 modes: {fine:?}");
        // Plain matching: exact Y_m projections, pointwise to truncation
        // (measured 3e-4 at 4 s, 6e-5 at 12 s).
        let f = fluid::solve(&plain(200), period);
        let m = interface_mismatch(&f, &f.outer, &plain(200));
        assert!(m[0] < 1e-3 && m[1] < 1e-3, "plain N=200 T={period}: {m:?}");
    }
}

#[test]
fn eta_at_the_wall_is_the_wall_potential_and_continuous() {
    let a = Dynamics::default().amplitude;
    for g in [galerkin(), plain(15)] {
        let b = g.half_width;
        let x = vec![-b - 1e-3, -b, b, b + 1e-3];
        let f = field_at(&g, 7.0, &FieldRequest { x: Some(x.clone()), z: None });
        let fl = fluid::solve(&g, 7.0);
        let outer = tlp_surge::field::outer_amplitudes(&fl);
        for (case, eta, _, _, s, _, _) in cases(&f) {
            for (i, &xx) in x.iter().enumerate() {
                let (ps, pr) = outer.potential(xx, 0.0, &g);
                let want = C64::new(0.0, -1.0) * (ps * a + pr * s);
                assert!((eta[i] - want).norm() < 1e-12 * want.norm(), "{case} x={xx}");
            }
            // 1 mm from the wall η moves by O(1 mm × slope), not by a jump.
            assert!((eta[0] - eta[1]).norm() < 2e-3 * a && (eta[3] - eta[2]).norm() < 2e-3 * a, "{case}: {eta:?}");
        }
    }
}

#[test]
fn tethers_are_anchored_and_move_with_the_platform() {
    for g in [galerkin(), plain(15)] {
        for period in [4.0, 9.5, 16.0] {
            let f = field_at(&g, period, &FieldRequest::default());
            assert_eq!(f.z[0], -g.depth);
            assert_eq!(*f.z.last().unwrap(), -g.draft);
            assert!(f.z.windows(2).all(|w| w[0] < w[1]));
            for (case, _, t1, t2, s, _, _) in cases(&f) {
                for (j, t) in [t1, t2].iter().enumerate() {
                    assert!(t[0].norm() < 1e-12 * s.norm(), "{case} tether {} bottom {}", j + 1, t[0]);
                    let top = t[t.len() - 1];
                    assert!((top - s).norm() < 1e-10 * s.norm(), "{case} tether {} top {top} vs S {s}", j + 1);
                    // The flow bends the tether between its ends.
                    let mid = t[t.len() / 2];
                    assert!((mid - s * 0.5).norm() > 1e-6 * s.norm(), "{case}: tether is not a straight line");
                }
            }
            assert_eq!(f.drag.status, "converged");
            assert_eq!(f.no_drag.status, "converged");
        }
    }
}

#[test]
fn plain_matching_at_large_n_agrees_with_galerkin_away_from_the_corners() {
    let a = Dynamics::default().amplitude;
    let b = galerkin().half_width;
    let mut x: Vec<f64> = (0..60).map(|i| -b - 0.5 - 2.0 * i as f64).collect();
    x.extend((0..60).map(|i| b + 0.5 + 2.0 * i as f64));
    let z: Vec<f64> = (0..=20).map(|i| -20.0 + 17.0 * i as f64 / 20.0).collect(); // up to 1 m below the bottom
    let req = FieldRequest { x: Some(x), z: Some(z) };
    for period in [4.0, 10.0] {
        let fg = field_at(&galerkin(), period, &req);
        let fp = field_at(&plain(400), period, &req);
        // The fluid fields alone, per unit A and per unit S: measured
        // ≤ 5.2e-5 (T = 4 s) and ≤ 1.1e-5 (T = 10 s) at N = 400.
        let og = tlp_surge::field::outer_amplitudes(&fluid::solve(&galerkin(), period));
        let op = tlp_surge::field::outer_amplitudes(&fluid::solve(&plain(400), period));
        for &xx in req.x.as_ref().unwrap() {
            let ((s1, r1), (s2, r2)) = (og.potential(xx, 0.0, &galerkin()), op.potential(xx, 0.0, &galerkin()));
            assert!((s1 - s2).norm() < 1e-4 && (r1 - r2).norm() < 1e-4, "T={period} x={xx}: ψ_sc {s1} vs {s2}, ψ_rad {r1} vs {r2}");
        }
        // η and Z also carry plain matching's error in S: measured at N = 400
        // |Δη|/A, |ΔS|/|S|, |ΔZ|/|S| ≈ 5e-5 at 4 s and 0.9-1.4e-3, 5-7e-4,
        // 5-6e-4 at 10 s (near the surge resonance).
        for ((case, eg, g1, g2, sg, _, _), (_, ep, p1, p2, sp, _, _)) in cases(&fg).into_iter().zip(cases(&fp)) {
            let d_eta = eg.iter().zip(&ep).map(|(u, v)| (u - v).norm()).fold(0.0, f64::max);
            assert!(d_eta < 2e-3 * a, "T={period} {case}: max |Δη| = {d_eta:e}");
            assert!((sg - sp).norm() < 1e-3 * sg.norm(), "T={period} {case}: S {sg} vs {sp}");
            let d_t = g1.iter().zip(&p1).chain(g2.iter().zip(&p2)).map(|(u, v)| (u - v).norm()).fold(0.0, f64::max);
            assert!(d_t < 2e-3 * sg.norm(), "T={period} {case}: max |ΔZ| = {d_t:e}");
        }
    }
}

#[test]
fn field_reuses_the_curve_cache_and_agrees_with_a_fresh_solve() {
    let (g, d) = (galerkin(), Dynamics::default());
    let periods = [5.0, 9.5, 12.0];
    let mut s = Solver::new();
    let curve = s.curve(&g, &d, &periods).unwrap();
    let solves = s.fluid_solves;
    let f = s.field(&g, &d, &periods, 9.5, &FieldRequest::default()).unwrap();
    assert_eq!(s.fluid_solves, solves, "a grid period reuses the cached fluid solution");
    let p = &curve[1];
    assert!((f.drag.reflection.unwrap() - p.reflection.unwrap()).abs() < 1e-9);
    let surge = f.drag.surge.unwrap();
    // The curve's own path (prepared tables, warm Rd): the scene's S is the curve's.
    assert!((C64::new(surge.re, surge.im).norm() / d.amplitude - p.response.unwrap()).abs() < 1e-10 * p.response.unwrap());
    assert!((f.drag.rd.unwrap()[0] - p.rd1.unwrap()).abs() < 1e-10 * p.rd1.unwrap());
    let phase = (C64::new(surge.re, surge.im) / C64::new(0.0, -d.amplitude)).arg().to_degrees();
    assert!((phase - p.phase.unwrap()).abs() < 1e-8);
    let fresh = Solver::new().field(&g, &d, &[9.5], 9.5, &FieldRequest::default()).unwrap();
    let (e1, e2) = (values(f.drag.eta.as_ref().unwrap()), values(fresh.drag.eta.as_ref().unwrap()));
    assert!(e1.iter().zip(&e2).all(|(u, v)| (u - v).norm() < 1e-9 * d.amplitude));
    s.field(&g, &d, &periods, 7.25, &FieldRequest::default()).unwrap();
    assert_eq!(s.fluid_solves, solves + 1, "an off-grid period solves one period");
    // Defaults: 3 wavelengths each side, walls included, graded towards them.
    let x = &f.x;
    let lam = f.wavelength;
    assert!((x[0] + g.half_width + 3.0 * lam).abs() < 1e-9 && (x[x.len() - 1] - g.half_width - 3.0 * lam).abs() < 1e-9);
    let wall = x.iter().position(|v| *v == -g.half_width).unwrap();
    assert_eq!(x[wall + 1], g.half_width);
    assert!(x[wall] - x[wall - 1] < 0.01 * (x[1] - x[0]), "denser near the walls");
}

#[test]
fn bad_requests_name_the_parameter_and_its_range() {
    let (g, d) = (galerkin(), Dynamics::default());
    let mut s = Solver::new();
    let many = vec![5.0; 10_001];
    for (period, req, param) in [
        (0.0, FieldRequest::default(), "period"),
        (-2.0, FieldRequest::default(), "period"),
        (f64::NAN, FieldRequest::default(), "period"),
        (f64::INFINITY, FieldRequest::default(), "period"),
        (8.0, FieldRequest { x: Some(vec![-5.0, 3.99]), z: None }, "x"),
        (8.0, FieldRequest { x: Some(vec![f64::NAN]), z: None }, "x"),
        (8.0, FieldRequest { x: Some(vec![]), z: None }, "x"),
        (8.0, FieldRequest { x: Some(many.clone()), z: None }, "x"),
        (8.0, FieldRequest { x: None, z: Some(vec![-1.0]) }, "z"),
        (8.0, FieldRequest { x: None, z: Some(vec![-20.5]) }, "z"),
        (8.0, FieldRequest { x: None, z: Some(many.iter().map(|v| -v).collect()) }, "z"),
    ] {
        let e = s.field(&g, &d, &[8.0], period, &req).expect_err(param);
        assert_eq!(e.parameter, param);
        assert!(e.message.contains("valid range"), "{e}");
    }
    assert_eq!(s.fluid_solves, 0, "no invalid request reached the fluid solver");
    // Exactly the cap is accepted.
    let ok = FieldRequest { x: Some(vec![5.0; 10_000]), z: Some(vec![-3.0; 10_000]) };
    assert_eq!(s.field(&g, &d, &[8.0], 8.0, &ok).unwrap().x.len(), 10_000);
}

#[test]
fn at_a_string_resonance_the_missing_fields_are_null_and_the_status_says_why() {
    // First undamped string resonance σ = (π/ℓ)√(T*/m_e) (C = 0): the
    // no-drag tethers (strings at Rd = 0) have no bounded deflection there.
    let (g, d) = (plain(15), Dynamics::default());
    let model = tlp_surge::platform::DynamicSetup::new(&g, &d).tether;
    let sigma = std::f64::consts::PI / g.gap() * (model.pretension / model.effective_mass).sqrt();
    let period = 2.0 * std::f64::consts::PI / sigma;
    let f = field_at(&g, period, &FieldRequest::default());
    assert_eq!(f.no_drag.status, "tether_resonance");
    assert!(f.no_drag.tether1.is_none() && f.no_drag.tether2.is_none());
    assert!(f.no_drag.surge.is_some() && f.no_drag.eta.is_some() && f.no_drag.reflection.is_some(), "the platform's no-drag response exists");
    let json = serde_json::to_value(&f).unwrap();
    assert!(json["no_drag"]["tether1"].is_null() && json["no_drag"].get("rd").is_none());
    // With drag (Cd > 0) the iteration damps the string: a bounded answer.
    match f.drag.status {
        "tether_resonance" => assert!(f.drag.surge.is_none() && f.drag.eta.is_none() && json["drag"]["rd"].is_null()),
        _ => assert!(f.drag.tether1.is_some() && f.drag.rd.is_some()),
    }
    // A period a little away is regular.
    let f = field_at(&g, period * 1.01, &FieldRequest::default());
    assert_eq!(f.no_drag.status, "converged");
    assert!(f.no_drag.tether1.is_some());
}

/// Profile, field and curve share one solution at a period
/// (`Solver::solution_at`): after a curve, the profile's |S| and the
/// field's S and Rd at a period of the curve are the curve's, bit for bit,
/// on an exact Galerkin sweep and on plain matching; on an interpolated
/// (200-period) sweep the profile is the curve's bit for bit and the field
/// is the solution on the exact fluid (that of a Solver that interpolates
/// nothing, 1e-12), within the fit's accuracy of the curve's; with other
/// dynamics the profile re-solves that period.
#[test]
fn profile_and_field_are_the_curves_solution_bit_for_bit() {
    let long = tlp_surge::params::period_range(2.0, 20.0, 200).unwrap();
    for (g, periods) in [(galerkin(), vec![5.0, 9.5, 12.0]), (galerkin(), long), (plain(15), vec![4.0, 9.5])] {
        let d = Dynamics::default();
        let mut s = Solver::new();
        s.curve(&g, &d, &periods).unwrap();
        let i = periods.len() / 2;
        let t = periods[i];
        let p = s.last_responses()[i].clone();
        let profile = s.profile(&g, &d, &periods, t, 20).unwrap();
        assert_eq!(profile.surge.to_bits(), p.surge.norm().to_bits(), "{:?} T={t}: profile |S|", g.method);
        let f = s.field(&g, &d, &periods, t, &FieldRequest::default()).unwrap();
        let surge = f.drag.surge.unwrap();
        if s.frequency_fit().is_some() {
            let mut exact = Solver::new();
            exact.interpolation = tlp_surge::sweep::Interpolation::Exact;
            let e = exact.field(&g, &d, &periods, t, &FieldRequest::default()).unwrap().drag.surge.unwrap();
            let (fs, es) = (tlp_surge::Complex64::new(surge.re, surge.im), tlp_surge::Complex64::new(e.re, e.im));
            let to_exact = (fs - es).norm() / es.norm();
            let to_curve = (fs - p.surge).norm() / p.surge.norm();
            eprintln!("{:?} T={t}: interpolated sweep: field S vs the exact-fluid solution {to_exact:.1e}, vs the curve's S {to_curve:.1e}", g.method);
            assert!(to_exact < 1e-12 && to_curve < 1e-7, "field S {fs} vs exact {es} vs curve {}", p.surge);
        } else {
            assert_eq!((surge.re.to_bits(), surge.im.to_bits()), (p.surge.re.to_bits(), p.surge.im.to_bits()), "{:?} T={t}: field S", g.method);
            assert_eq!(f.drag.rd.unwrap().map(f64::to_bits), p.rd.map(f64::to_bits), "{:?} T={t}: field Rd", g.method);
        }
        // Other dynamics than the last curve's: the period is solved again.
        let heavier = Dynamics { mass: d.mass * 1.2, ..d };
        let other = s.profile(&g, &heavier, &periods, t, 20).unwrap();
        let fresh = Solver::new().profile(&g, &heavier, &periods, t, 20).unwrap();
        let diff = (other.surge - fresh.surge).abs() / fresh.surge;
        eprintln!("{:?} T={t}: profile with other dynamics vs a fresh Solver: {diff:.2e}", g.method);
        assert!(other.surge != profile.surge && diff < 1e-12, "{} vs {}", other.surge, fresh.surge);
    }
}
