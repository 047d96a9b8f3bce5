//! The exact quadratic drag by harmonic balance (src/nonlinear): the
//! Fourier coefficients of |V|V, the limits Cd → 0, K = 1 against an
//! independent integration of the string with a z-dependent drag
//! coefficient, the convergence in K, the harmonics past the fit's range.
use num_complex::Complex64 as C64;
use std::f64::consts::PI;
use tlp_surge::inputs::Inputs;
use tlp_surge::nonlinear::harmonics::{drag_coefficients, drag_coefficients_refined, drag_coefficients_sampled};
use tlp_surge::nonlinear::string::{green_matrix, TetherGreen};
use tlp_surge::params::{Dynamics, Geometry};
use tlp_surge::platform::{DynamicSetup, TetherFlow};
use tlp_surge::sweep::Solver;

fn case(pairs: &[(&str, &str)]) -> (Geometry, Dynamics, Vec<f64>) {
    let mut i = Inputs::default();
    for (k, v) in pairs {
        i.set_text(k, v).unwrap();
    }
    i.resolve().unwrap()
}

fn max_rel(a: &[C64], b: &[C64]) -> f64 {
    let scale = a.iter().map(|v| v.norm()).fold(0.0, f64::max);
    a.iter().zip(b).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max) / scale
}

#[test]
fn drag_harmonics_of_a_cosine_are_the_closed_form_and_the_quadrature_is_converged() {
    // V = cos θ: |V|V = (8/3π) cos θ + (8/15π) cos 3θ − …, 2|V| = 4/π + (8/3π) cos 2θ + …
    let mut f = vec![C64::new(0.0, 0.0); 2];
    let mut c = vec![C64::new(0.0, 0.0); 2];
    drag_coefficients(&[C64::new(1.0, 0.0)], &mut f, &mut c);
    let e = [(f[0] - 8.0 / (3.0 * PI)).norm(), (f[1] - 8.0 / (15.0 * PI)).norm(), (c[0] - 4.0 / PI).norm(), (c[1] - 4.0 / (3.0 * PI)).norm()];
    eprintln!("cos θ: errors of (|V|V)_1, (|V|V)_3, c_0, c_2: {e:?}");
    assert!(e.iter().all(|&x| x < 1e-14));
    // A velocity with 8 harmonics and several zeros per half period: the
    // exact quadrature against itself with 4× the Gauss points, and the
    // equally spaced samples, whose aliasing error falls like M⁻³.
    let v: Vec<C64> = (0..8).map(|h| C64::from_polar(0.6f64.powi(h) * if h == 1 { 3.0 } else { 1.0 }, 0.7 * h as f64 + 0.3)).collect();
    let (mut f1, mut c1) = (vec![C64::new(0.0, 0.0); 8], vec![C64::new(0.0, 0.0); 16]);
    let (mut f2, mut c2) = (f1.clone(), c1.clone());
    drag_coefficients(&v, &mut f1, &mut c1);
    drag_coefficients_refined(&v, &mut f2, &mut c2, 4);
    let refined = max_rel(&f1, &f2).max(max_rel(&c1, &c2));
    let zeros = tlp_surge::nonlinear::harmonics::sign_changes(&v).len();
    let mut sampled = Vec::new();
    for m in [1024, 2048, 4096, 1 << 16] {
        drag_coefficients_sampled(&v, &mut f2, &mut c2, m);
        sampled.push(max_rel(&f1, &f2));
    }
    eprintln!("{zeros} zeros in [0, π): exact vs 4× Gauss {refined:.1e}; vs M = 1024, 2048, 4096, 65536 samples {sampled:?}");
    assert!(zeros >= 3);
    assert!(refined < 1e-13);
    assert!(sampled[3] < 1e-10, "the samples do not reach the exact quadrature");
    assert!(sampled[0] / sampled[1] > 5.0 && sampled[1] / sampled[2] > 5.0, "aliasing is not M⁻³");
}

/// The sign changes of V = Σ Re(v_h e^{-i(2h+1)θ}) in (0, π) by a dense
/// scan (2^16 samples) and bisection to 1e-15: the independent reference of
/// the zero search.
fn zeros_by_scan(v: &[C64]) -> Vec<f64> {
    let f = |t: f64| -> f64 { v.iter().enumerate().map(|(h, c)| (c * C64::from_polar(1.0, -((2 * h + 1) as f64) * t)).re).sum() };
    let n = 1 << 16;
    let mut out = Vec::new();
    for i in 0..n {
        let (mut a, mut b) = (PI * i as f64 / n as f64, PI * (i + 1) as f64 / n as f64);
        let (fa, fb) = (f(a), f(b));
        if fa == 0.0 || fa * fb > 0.0 {
            continue;
        }
        while b - a > 1e-15 {
            let m = 0.5 * (a + b);
            if (f(m) < 0.0) == (fa < 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        out.push(0.5 * (a + b));
    }
    out
}

#[test]
fn the_zeros_of_the_velocity_are_those_of_a_dense_scan_with_and_without_a_dominant_fundamental() {
    // Fundamentals at every phase (the window about V_1's zero crosses 0
    // and π), higher harmonics from 1e-6 of it (the dominant window) to
    // comparable (two or more zeros: the sampled brackets).
    let mut worst: f64 = 0.0;
    let mut counts = [0usize; 4];
    for scale in [1e-6, 1e-2, 0.08, 0.3, 0.9] {
        for k in 0..24 {
            let phase = 2.0 * PI * k as f64 / 24.0 + 0.01;
            let v: Vec<C64> = (0..8).map(|h| if h == 0 { C64::from_polar(1.0, phase) } else { C64::from_polar(scale * 0.7f64.powi(h), 1.3 * h as f64 + 0.2 * k as f64) }).collect();
            let (got, want) = (tlp_surge::nonlinear::harmonics::sign_changes(&v), zeros_by_scan(&v));
            assert_eq!(got.len(), want.len(), "scale {scale}, phase {phase}: zeros {got:?} against {want:?}");
            counts[got.len().min(3)] += 1;
            for (a, b) in got.iter().zip(&want) {
                worst = worst.max((a - b).abs());
            }
        }
    }
    eprintln!("zeros against a dense scan: worst {worst:.1e} rad; cases with 0, 1, 2, 3+ zeros: {counts:?}");
    assert!(counts[1] > 0 && counts[2] + counts[3] > 0, "the cases do not cover one and several zeros");
    assert!(worst < 1e-12);
}

#[test]
fn without_drag_all_three_answers_are_the_response_at_rd_zero_and_converge_linearly_in_cd() {
    let mut solver = Solver::new();
    let (g, d, periods) = case(&[("periods", "8"), ("cd", "0")]);
    let c = solver.nonlinear(&g, &d, &periods, 7).unwrap();
    let p = &c.points[0];
    let setup = DynamicSetup::new(&g, &d);
    let mut fluid = tlp_surge::fluid::solve(&g, 8.0);
    fluid.ensure_gap_modes(fluid.wanted_gap_modes(d.inset));
    let flow = TetherFlow::new(&fluid, &setup);
    let rd0 = tlp_surge::platform::coupled_at(&fluid, &setup, &flow, [0.0, 0.0]).unwrap().surge.norm() / d.amplitude;
    let hb = p.harmonic_balance.surge_over_a.unwrap();
    let errs = [p.lorentz.surge_over_a.unwrap() - rd0, p.first_harmonic.surge_over_a.unwrap() - rd0, hb - rd0];
    let higher = p.harmonic_balance.harmonics[1..].iter().map(|h| h.re.hypot(h.im)).fold(0.0, f64::max);
    eprintln!("Cd = 0: Lorentz, K = 1, K = 7 minus the Rd = 0 response: {errs:?} (|S|/A = {rd0}); largest |S_n>1| {higher:.1e}");
    assert!(errs.iter().all(|e| e.abs() < 1e-13 * rd0));
    assert_eq!(higher, 0.0);
    // |S_1|(Cd) − |S_1|(0) ∝ Cd: the ratios of successive differences at halved Cd tend to 2.
    let diffs: Vec<f64> = [0.04, 0.02, 0.01]
        .iter()
        .map(|cd| {
            let (g, d, periods) = case(&[("periods", "8"), ("cd", &cd.to_string())]);
            solver.nonlinear(&g, &d, &periods, 7).unwrap().points[0].harmonic_balance.surge_over_a.unwrap() - rd0
        })
        .collect();
    let ratios = [diffs[0] / diffs[1], diffs[1] / diffs[2]];
    eprintln!("Cd = 0.04, 0.02, 0.01: |S_1|/A − Rd=0 response {diffs:?}, ratios {ratios:.4?}");
    assert!(ratios.iter().all(|r| (r - 2.0).abs() < 0.05), "not linear in Cd");
    assert!((ratios[1] - 2.0).abs() < (ratios[0] - 2.0).abs(), "the ratio does not approach 2");
}

/// The K = 1 answer by an independent path: both strings integrated by
/// RK4 (steps ℓ/`steps`) with the pointwise drag coefficient
/// β(s) = (4/(3π)) ρw D Cd |V_1(s)| of the previous iterate, top load by
/// Simpson, the platform equation, and the fixed point on (S, β(s)).
fn first_harmonic_by_rk4(g: &Geometry, d: &Dynamics, period: f64, steps: usize) -> C64 {
    let setup = DynamicSetup::new(g, d);
    let mut fluid = tlp_surge::fluid::solve(g, period);
    fluid.ensure_gap_modes(fluid.wanted_gap_modes(d.inset));
    let flow = TetherFlow::new(&fluid, &setup);
    let w = fluid.omega;
    let t = &setup.tether;
    let (rho, dia, l) = (d.water_density, d.diameter, t.length);
    let f0 = C64::new(0.0, -rho * dia * w * 0.25 * PI * dia * t.cm);
    let stiff = C64::new(w * w * t.effective_mass, w * t.damping);
    let added = rho * 0.25 * PI * dia * dia * (t.cm - 1.0) * w * w;
    let n = 2 * steps + 1;
    let hh = l / (2 * steps) as f64;
    let u = |modes: &[C64]| -> Vec<C64> { (0..n).map(|i| modes.iter().enumerate().map(|(m, c)| c * (tlp_surge::waves::gap_wavenumber(m, l) * (i as f64 * hh)).cos()).sum()).collect() };
    let flows: Vec<[Vec<C64>; 2]> = (0..2).map(|j| [u(&flow.scatter[j]), u(&flow.radiation[j])]).collect();
    let integrate = |beta: &[f64], forcing: Option<&[C64]>, slope: C64| -> Vec<C64> {
        let rhs = |i: usize, z: C64| -> C64 { -((stiff + C64::new(0.0, w * beta[i])) * z + forcing.map_or(C64::new(0.0, 0.0), |uu| (f0 + beta[i]) * uu[i])) / t.pretension };
        let (mut z, mut dz) = (C64::new(0.0, 0.0), slope);
        let mut out = vec![z];
        let h = 2.0 * hh;
        for k in 0..steps {
            let (i0, i1, i2) = (2 * k, 2 * k + 1, 2 * k + 2);
            let (k1z, k1v) = (dz, rhs(i0, z));
            let (k2z, k2v) = (dz + 0.5 * h * k1v, rhs(i1, z + 0.5 * h * k1z));
            let (k3z, k3v) = (dz + 0.5 * h * k2v, rhs(i1, z + 0.5 * h * k2z));
            let (k4z, k4v) = (dz + h * k3v, rhs(i2, z + h * k3z));
            let (z0, dz0) = (z, dz);
            z += h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
            dz += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            // Z at the step's midpoint (the mid stages' grid point) by cubic Hermite.
            let zm = 0.5 * (z0 + z) + h * (dz0 - dz) / 8.0;
            out.push(zm);
            out.push(z);
        }
        out
    };
    let simpson = |f: &dyn Fn(usize) -> C64| -> C64 { (0..steps).map(|k| (f(2 * k) + 4.0 * f(2 * k + 1) + f(2 * k + 2)) * (hh / 3.0)).sum() };
    let mut beta = [vec![0.0; n], vec![0.0; n]];
    let mut surge = C64::new(0.0, 0.0);
    for _ in 0..300 {
        let mut parts = Vec::new();
        let (mut load_a, mut load_s) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        for j in 0..2 {
            let hom = integrate(&beta[j], None, C64::new(1.0, 0.0));
            let pa = integrate(&beta[j], Some(&flows[j][0]), C64::new(0.0, 0.0));
            let ps = integrate(&beta[j], Some(&flows[j][1]), C64::new(0.0, 0.0));
            let top = hom[n - 1];
            let za: Vec<C64> = pa.iter().zip(&hom).map(|(p, h)| p - h * (pa[n - 1] / top)).collect();
            let zs: Vec<C64> = ps.iter().zip(&hom).map(|(p, h)| p + h * ((1.0 - ps[n - 1]) / top)).collect();
            let load = |z: &[C64], uu: &[C64]| simpson(&|i| f0 * uu[i] + beta[j][i] * (uu[i] + C64::new(0.0, w) * z[i]) + added * z[i]);
            load_a += load(&za, &flows[j][0]);
            load_s += load(&zs, &flows[j][1]);
            parts.push((za, zs));
        }
        let next = (fluid.excitation * rho + load_a) * d.amplitude / (setup.surge_operator(&fluid) - load_s);
        let change = (next - surge).norm() / next.norm();
        surge = next;
        for j in 0..2 {
            let (za, zs) = &parts[j];
            for i in 0..n {
                let v = flows[j][0][i] * d.amplitude + flows[j][1][i] * surge + C64::new(0.0, w) * (za[i] * d.amplitude + zs[i] * surge);
                beta[j][i] = 0.5 * beta[j][i] + 0.5 * 4.0 / (3.0 * PI) * rho * dia * d.cd * v.norm();
            }
        }
        if change < 1e-15 {
            break;
        }
    }
    surge
}

#[test]
fn first_harmonic_balance_equals_an_independent_integration_with_a_pointwise_drag_coefficient() {
    let (g, d, periods) = case(&[("periods", "8"), ("cd", "3"), ("amplitude", "2")]);
    let mut solver = Solver::new();
    let pb = solver.balance_at(&g, &d, &periods, 8.0, 1).unwrap().unwrap();
    let s_hb = pb.first.surge[0];
    let coarse = first_harmonic_by_rk4(&g, &d, 8.0, 1500);
    let fine = first_harmonic_by_rk4(&g, &d, 8.0, 3000);
    let (e_c, e_f) = ((coarse - s_hb).norm() / s_hb.norm(), (fine - s_hb).norm() / s_hb.norm());
    let lorentz = (pb.lorentz.surge - s_hb).norm() / s_hb.norm();
    eprintln!("K = 1 against RK4 with 1500, 3000 steps: {e_c:.2e}, {e_f:.2e} (Lorentz differs by {lorentz:.2e}); Newton steps {}, residual {:.1e}", pb.first.iterations, pb.first.residual);
    assert!(pb.first.converged);
    assert!(lorentz > 1e-3, "the case does not separate K = 1 from Lorentz");
    assert!(e_f < 3e-12, "K = 1 differs from the independent path");
    assert!(e_f < e_c || e_c < 1e-12, "the independent path is not converging");
}

#[test]
fn harmonics_fall_with_n_and_the_fundamental_settles_as_k_grows() {
    let mut solver = Solver::new();
    for (name, pairs, period) in [("base", vec![("periods", "8")], 8.0), ("heavy drag", vec![("periods", "11"), ("cd", "3"), ("amplitude", "3")], 11.0)] {
        let (g, d, periods) = case(&pairs);
        let s1: Vec<f64> = [7, 11, 15]
            .iter()
            .map(|&k| {
                let pb = solver.balance_at(&g, &d, &periods, period, k).unwrap().unwrap();
                assert!(pb.full.converged && pb.full.residual <= 1e-10, "{name}: K = {k} residual {:.1e}", pb.full.residual);
                if k == 15 {
                    let mags: Vec<f64> = pb.full.surge.iter().map(|s| s.norm()).collect();
                    eprintln!("{name}: |S_n|, n = 1..15: {mags:?}; Newton steps {}, GMRES vectors {}, residual {:.1e}", pb.full.iterations, pb.full.krylov, pb.full.residual);
                    assert!(mags.windows(2).all(|w| w[1] < w[0]), "{name}: |S_n| does not fall monotonically");
                }
                pb.full.surge[0].norm()
            })
            .collect();
        let (c1, c2) = ((s1[1] - s1[0]).abs() / s1[2], (s1[2] - s1[1]).abs() / s1[2]);
        eprintln!("{name}: relative change of |S_1| from K = 7 to 11: {c1:.2e}, 11 to 15: {c2:.2e}");
        assert!(c2 < c1, "{name}: |S_1| does not settle");
    }
}

#[test]
fn the_converged_residual_holds_with_the_drag_harmonics_recomputed_finer() {
    // The balance's V at the nodes; its drag harmonics with 4× the Gauss
    // points of the exact quadrature reproduce the residual's drag to 1e-12.
    let (g, d, periods) = case(&[("periods", "11"), ("cd", "3"), ("amplitude", "3")]);
    let mut solver = Solver::new();
    let pb = solver.balance_at(&g, &d, &periods, 11.0, 15).unwrap().unwrap();
    let hn = pb.full.surge.len();
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    let (mut f1, mut c1) = (vec![C64::new(0.0, 0.0); hn], vec![C64::new(0.0, 0.0); 2 * hn]);
    let (mut f2, mut c2) = (f1.clone(), c1.clone());
    for q in 0..pb.full.velocity[0].len() {
        let v: Vec<C64> = pb.full.velocity.iter().map(|h| h[q]).collect();
        drag_coefficients(&v, &mut f1, &mut c1);
        drag_coefficients_refined(&v, &mut f2, &mut c2, 4);
        for (a, b) in f1.iter().zip(&f2) {
            worst = worst.max((a - b).norm());
            scale = scale.max(a.norm());
        }
    }
    eprintln!("residual {:.1e} after {} Newton steps; drag harmonics exact vs 4× Gauss: {:.1e} relative", pb.full.residual, pb.full.iterations, worst / scale);
    assert!(pb.full.residual <= 1e-10);
    assert!(worst / scale < 1e-12);
}

#[test]
fn bad_input_is_named_as_by_the_curve() {
    let (g, d, periods) = case(&[("periods", "8")]);
    let mut solver = Solver::new();
    for k in [0, 4, 65] {
        let e = solver.nonlinear(&g, &d, &periods, k).unwrap_err();
        eprintln!("harmonics {k}: {}", e.message);
        assert_eq!(e.parameter, "harmonics");
        assert!(e.message.contains("odd 1 to 63"));
    }
    let mut bad = d;
    bad.mass = -1.0;
    let (e_c, e_n) = (solver.curve(&g, &bad, &periods).unwrap_err(), solver.nonlinear(&g, &bad, &periods, 15).unwrap_err());
    assert_eq!((e_c.parameter, &e_c.message), (e_n.parameter, &e_n.message));
    let e = solver.nonlinear_series(&g, &d, &periods, -1.0, 15).unwrap_err();
    assert_eq!(e.parameter, "period");
}

#[test]
fn the_harmonics_fluid_is_the_exact_solution_at_n_sigma_solved_once() {
    // T = 2 s: n = 3 lies below ω_b (k_b d = 24, 10.85 rad/s), n = 5 and 15
    // past it; each is the fluid solver's own solution at ω_n, and asking
    // again solves nothing.
    let (g, d, _) = case(&[("periods", "2")]);
    let mut solver = Solver::new();
    let omega_b = tlp_surge::sea::fluid_cutoff(&g);
    let sigma = PI;
    let modes = 200;
    for n in [3usize, 5, 15] {
        let w = n as f64 * sigma;
        let f = solver.harmonic_fluid(&g, w, modes);
        let solves = solver.fluid_solves;
        let again = solver.harmonic_fluid(&g, w, modes);
        let mut exact = tlp_surge::fluid::solve(&g, 2.0 * PI / w);
        exact.ensure_gap_modes(modes);
        let x = -g.half_width + d.inset;
        let (_, r) = f.gap_velocity(x);
        let (_, re) = exact.gap_velocity(x);
        let e_flow = max_rel(&re, &r);
        let e_force = (f.radiation - exact.radiation).norm() / exact.radiation.norm();
        eprintln!("n = {n}: ω_n = {w:.2} rad/s ({} ω_b), radiation force {e_force:.1e}, gap flow {e_flow:.1e} against fluid::solve", if w > omega_b { "past" } else { "below" });
        assert!(e_force < 1e-13 && e_flow < 1e-13);
        assert_eq!(solver.fluid_solves, solves, "n = {n}: the second call solved again");
        assert_eq!(again.radiation, f.radiation);
    }
    // The balance at T = 2 s uses them and converges.
    let c = solver.nonlinear(&g, &d, &[2.0], 15).unwrap();
    let hb = &c.points[0].harmonic_balance;
    eprintln!("T = 2 s: residual {:?}, |S_1|/A {:?} (Lorentz {:?})", hb.residual, hb.surge_over_a, c.points[0].lorentz.surge_over_a);
    assert!(hb.converged);
}

/// The string alone in time: tether 1 under the balance's top motion ζ(t)
/// and flow U(s, t), from rest (both ramped in over one period), by
/// central differences on `intervals` intervals in s and steps of half
/// the wave's CFL limit in t (the drag velocity at the step implicit, one
/// Newton solve per node), four periods; returns χ(ℓ/2, t) − ζ(t)/2 over
/// the last period at `samples` times and the same from the balance.
fn marched_mid_deflection(pb: &tlp_surge::nonlinear::PeriodBalance, intervals: usize, samples: usize) -> (Vec<f64>, Vec<f64>) {
    let setup = &pb.setup;
    let t_model = &setup.tether;
    let (amp, l) = (setup.dynamics.amplitude, t_model.length);
    let omega = pb.operators[0].omega;
    let period = 2.0 * PI / omega;
    let kappa = pb.kappa();
    let inertia = setup.dynamics.water_density * 0.25 * PI * t_model.diameter.powi(2) * t_model.cm;
    let surge = &pb.full.surge;
    let dx = l / intervals as f64;
    let (hn, nodes) = (pb.operators.len(), intervals + 1);
    // U_n(s_i) (m/s) per harmonic.
    let flows: Vec<Vec<C64>> = pb
        .operators
        .iter()
        .zip(surge)
        .map(|(op, s)| {
            let [sc, rad] = &op.tethers[0].flow;
            (0..nodes).map(|i| sc.iter().zip(rad).enumerate().map(|(m, (a, b))| (a * amp + b * s) * (tlp_surge::waves::gap_wavenumber(m, l) * (i as f64 * dx)).cos()).sum()).collect()
        })
        .collect();
    let c = (t_model.pretension / t_model.effective_mass).sqrt();
    let per_period = ((period / (0.5 * dx / c)).ceil() as usize).div_ceil(samples) * samples;
    let dt = period / per_period as f64;
    let ramp = |t: f64| if t < period { (0.5 * (1.0 - (PI * t / period).cos()), 0.5 * PI / period * (PI * t / period).sin()) } else { (1.0, 0.0) };
    let series = |c: &[C64], t: f64| -> (f64, f64) {
        c.iter().enumerate().fold((0.0, 0.0), |(v, dv), (h, x)| {
            let w = (2 * h + 1) as f64 * omega;
            let e = C64::from_polar(1.0, -w * t);
            (v + (x * e).re, dv + (x * e * C64::new(0.0, -w)).re)
        })
    };
    let (mut prev, mut cur) = (vec![0.0; nodes], vec![0.0; nodes]);
    let mut next = vec![0.0; nodes];
    let mut coeff = vec![C64::new(0.0, 0.0); hn];
    let mut out = Vec::new();
    let mid = intervals / 2;
    let (me, tstar) = (t_model.effective_mass, t_model.pretension);
    for step in 0..4 * per_period {
        let t = step as f64 * dt;
        let (r, dr) = ramp(t);
        if step >= 3 * per_period && (step - 3 * per_period).is_multiple_of(per_period / samples) {
            out.push(cur[mid] - 0.5 * r * series(surge, t).0);
        }
        for i in 1..intervals {
            for h in 0..hn {
                coeff[h] = flows[h][i];
            }
            let (u0, du0) = series(&coeff, t);
            let (u, du) = (r * u0, r * du0 + dr * u0);
            let known = inertia * du + tstar * (cur[i + 1] - 2.0 * cur[i] + cur[i - 1]) / (dx * dx) - 2.0 * me * (prev[i] - cur[i]) / (dt * dt);
            let lin = 2.0 * me / dt + t_model.damping;
            let mut w = (cur[i] - prev[i]) / dt;
            for _ in 0..20 {
                let rel = u - w;
                let g = lin * w - kappa * rel.abs() * rel - known;
                let dw = g / (lin + 2.0 * kappa * rel.abs());
                w -= dw;
                if dw.abs() <= 1e-15 * (1.0 + w.abs()) {
                    break;
                }
            }
            next[i] = prev[i] + 2.0 * dt * w;
        }
        let (rn, _) = ramp(t + dt);
        next[0] = 0.0;
        next[intervals] = rn * series(surge, t + dt).0;
        std::mem::swap(&mut prev, &mut cur);
        std::mem::swap(&mut cur, &mut next);
    }
    let z_mid: Vec<C64> = pb.operators.iter().zip(&pb.full.loads).map(|(op, p)| op.state_at(&pb.grid, 0, 0.5 * l, p, amp).1).collect();
    let reference = (0..samples).map(|k| {
        let t = 3.0 * period + k as f64 * period / samples as f64;
        series(&z_mid, t).0 - 0.5 * series(surge, t).0
    });
    (out, reference.collect())
}

#[test]
fn the_string_part_equals_a_time_marching_of_the_string_with_quadratic_drag() {
    // Heavy drag, with structural damping so that the ramp's free string
    // vibrations die out within the run; K = 31 keeps the balance's own
    // truncation (the drag force's harmonics past K, about 1e-3 of the
    // deflection at K = 15) below the time-marching's error.
    let (g, d, periods) = case(&[("periods", "8"), ("cd", "3"), ("amplitude", "1"), ("damping", "100")]);
    let mut solver = Solver::new();
    let pb = solver.balance_at(&g, &d, &periods, 8.0, 31).unwrap().unwrap();
    let errs: Vec<f64> = [32, 64, 128]
        .iter()
        .map(|&j| {
            let (marched, hb) = marched_mid_deflection(&pb, j, 32);
            let scale = hb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            marched.iter().zip(&hb).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale
        })
        .collect();
    eprintln!("χ(ℓ/2) − ζ/2 over the last of 4 periods, time-marched on 32, 64, 128 intervals against the balance: {errs:?} relative (ratios {:.2}, {:.2})", errs[0] / errs[1], errs[1] / errs[2]);
    assert!(errs[2] < 1e-3, "the time-marching does not approach the balance");
    assert!(errs[0] / errs[1] > 2.5 && errs[1] / errs[2] > 2.5, "the difference is not the time-marching's second-order error");
}

#[test]
fn the_semiseparable_green_products_equal_the_dense_ones() {
    // ∂V_n/∂P · p by the O(N) running sums against the dense N × N product
    // of the same Green's matrices plus the platform's rank one, every
    // harmonic of a K = 15 case, for an arbitrary load p.
    let (g, d, periods) = case(&[("periods", "11"), ("cd", "3"), ("amplitude", "3")]);
    let mut solver = Solver::new();
    let pb = solver.balance_at(&g, &d, &periods, 11.0, 15).unwrap().unwrap();
    let (mut worst, mut coupling) = (0.0f64, 0.0f64);
    for op in &pb.operators {
        let nodes = pb.grid.len();
        let iw = C64::new(0.0, op.omega);
        let dense_green: Vec<_> = op.tethers.iter().map(|t| green_matrix(&pb.grid, &t.kernel) * iw).collect();
        let p: Vec<C64> = (0..2 * nodes).map(|q| C64::new((0.37 * q as f64).sin(), (1.3 * q as f64).cos())).collect();
        let mut fast = vec![C64::new(0.0, 0.0); 2 * nodes];
        op.transfer(&p, &mut fast);
        let ds: C64 = op.surge_row.iter().zip(&p).map(|(r, v)| r * v).sum();
        let dense: Vec<C64> = (0..2 * nodes)
            .map(|i| {
                let j = i / nodes;
                let row: C64 = (0..nodes).map(|q| dense_green[j][(i % nodes, q)] * p[j * nodes + q]).sum();
                op.radiation_velocity[i] * ds + row
            })
            .collect();
        assert!(op.green.iter().all(|g| matches!(g, TetherGreen::SemiSeparable(_))), "n = {}: not in the sinh form", op.n);
        worst = worst.max(max_rel(&fast, &dense));
        // The platform coupling's column sums Σ_p w_p G_pq by the transposed running sums.
        for (j, t) in op.tethers.iter().enumerate() {
            let dl = t.string.deflection_load;
            let denom = op.surge_row[j * nodes] / (dl * (0..nodes).map(|p| dense_green[j][(p, 0)] * pb.grid.weights[p]).sum::<C64>() / iw + pb.grid.weights[0]);
            let reference: Vec<C64> = (0..nodes).map(|q| (dl * (0..nodes).map(|p| dense_green[j][(p, q)] * pb.grid.weights[p]).sum::<C64>() / iw + pb.grid.weights[q]) * denom).collect();
            coupling = coupling.max(max_rel(&reference, &op.surge_row[j * nodes..(j + 1) * nodes]));
        }
    }
    eprintln!("semiseparable against dense Green's products, n = 1..15: {worst:.1e} relative; the coupling's column sums {coupling:.1e}");
    assert!(worst < 2e-14, "{worst:e}");
    assert!(coupling < 2e-14, "{coupling:e}");
}

#[test]
fn the_flows_velocities_at_the_nodes_equal_the_modal_sums() {
    // Each operator's V at the nodes per unit A (scattering, n = 1) and per
    // unit S_n (radiation), built as U + iω(G[f U] + S sinh(as)/sinh(aℓ)),
    // against the modal reference Σ_m (u_m + iω α_m) cos λ_m s plus the
    // homogeneous part (`StringResponse::relative_velocity_nodes`), every
    // harmonic of K = 15, short, resonant and long periods, base case and
    // heavy drag; the radiation flow U summed over the gap modes (one period
    // alone) and from the Galerkin basis tables (a period started from a
    // neighbour).
    let mut worst = 0.0f64;
    for pairs in [&[][..], &[("cd", "3"), ("amplitude", "3")][..]] {
        let (g, d, _) = case(pairs);
        let periods: Vec<f64> = (0..60).map(|i| 2.0 + 18.0 * i as f64 / 59.0).collect();
        let mut solver = Solver::new();
        for t in [2.0, periods[25], 19.9] {
            let alone = solver.balance_at(&g, &d, &periods, t, 15).unwrap().unwrap();
            assert!(alone.node_flows.is_none());
            let next = solver.balance_from(&g, &d, &periods, t + 0.1, 15, Some(&alone)).unwrap().unwrap();
            // Along a range every harmonic's radiation flow comes from the tables.
            let (_, tables) = next.node_flows.clone().expect("basis tables along a range");
            for op in &next.operators[1..] {
                let f = solver.harmonic_fluid(&g, op.omega, next.grid.modes);
                assert!(tables.at(&f).is_some(), "T = {t}, n = {}: no radiation flow from the tables", op.n);
            }
            for pb in [alone, next] {
                for op in &pb.operators {
                    for part in &op.tethers {
                        for k in 0..2 {
                            if op.n > 1 && k == 0 {
                                continue;
                            }
                            let mut modal = vec![C64::new(0.0, 0.0); pb.grid.len()];
                            part.string.relative_velocity_nodes(&pb.grid, &part.flow[k], &part.deflections[k], |q, v| modal[q] = v);
                            worst = worst.max(max_rel(&modal, &part.velocity[k]));
                        }
                    }
                }
            }
        }
    }
    eprintln!("V at the nodes by the Green's product against the modal sums: {worst:.1e} relative");
    assert!(worst < 1e-11, "{worst:e}");
}

#[test]
fn a_period_range_started_from_its_neighbours_equals_each_period_solved_alone() {
    // `Solver::nonlinear` starts each period from the last converged one
    // (moved by the change of the fundamental); every period solved alone
    // from its Lorentz solution must give the same answers to the balance's
    // tolerance (a relative residual of 1e-10; measured 1.6e-12 here and
    // 2.2e-11 for the interleaved shares below, asserted with a margin of
    // about 3), in fewer Newton steps.
    let (g, d, periods) = case(&[("periods", "9,9.3,9.6,9.9,10.2,10.5"), ("cd", "3"), ("amplitude", "3")]);
    let curve = Solver::new().nonlinear(&g, &d, &periods, 15).unwrap();
    let (mut worst, mut steps_range, mut steps_alone) = (0.0f64, 0, 0);
    for (p, &t) in curve.points.iter().zip(&periods) {
        let pb = Solver::new().balance_at(&g, &d, &periods, t, 15).unwrap().unwrap();
        let (hb, fh) = (&p.harmonic_balance, &p.first_harmonic);
        assert!(hb.converged && fh.converged && pb.full.converged && pb.first.converged, "T = {t}: not converged");
        let alone: Vec<C64> = pb.full.surge.clone();
        let range: Vec<C64> = hb.harmonics.iter().map(|s| C64::new(s.re, s.im)).collect();
        worst = worst.max(max_rel(&alone, &range));
        worst = worst.max((fh.surge_over_a.unwrap() * d.amplitude / pb.first.surge[0].norm() - 1.0).abs());
        steps_range += hb.iterations + fh.iterations;
        steps_alone += pb.full.iterations + pb.first.iterations;
    }
    eprintln!("range against each period alone: {worst:.1e} relative (S_n of K = 15 and |S_1| of K = 1); Newton steps {steps_range} against {steps_alone}");
    assert!(worst < 5e-12);
    assert!(steps_range < steps_alone, "the neighbour's start saves no Newton step");
    // The page's workers each solve an interleaved share of the periods
    // (`Solver::nonlinear_at`): together they are the whole curve, each point
    // at its own period, with the same Lorentz answer, to the same tolerance.
    let mut share_worst = 0.0f64;
    for part in 0..2 {
        let indices: Vec<usize> = (part..periods.len()).step_by(2).collect();
        let share = Solver::new().nonlinear_at(&g, &d, &periods, 15, &indices).unwrap();
        assert_eq!(share.points.len(), indices.len());
        for (p, &i) in share.points.iter().zip(&indices) {
            let whole = &curve.points[i];
            assert_eq!(p.period, whole.period);
            assert_eq!(p.lorentz, whole.lorentz, "T = {}: the Lorentz answer differs", p.period);
            let a: Vec<C64> = p.harmonic_balance.harmonics.iter().map(|s| C64::new(s.re, s.im)).collect();
            let b: Vec<C64> = whole.harmonic_balance.harmonics.iter().map(|s| C64::new(s.re, s.im)).collect();
            share_worst = share_worst.max(max_rel(&b, &a));
        }
    }
    eprintln!("interleaved shares against the whole curve: {share_worst:.1e} relative (S_n of K = 15)");
    assert!(share_worst < 7e-11);
}
