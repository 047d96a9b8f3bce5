//! The exact quadratic drag by harmonic balance (src/nonlinear): the
//! Fourier coefficients of |V|V, the limits Cd → 0, K = 1 against an
//! independent integration of the string with a z-dependent drag
//! coefficient, the convergence in K, the harmonics past the fit's range.
use num_complex::Complex64 as C64;
use std::f64::consts::PI;
use tlp_surge::inputs::Inputs;
use tlp_surge::nonlinear::harmonics::{drag_coefficients, drag_coefficients_refined, drag_coefficients_sampled};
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
    let v: Vec<C64> = (0..8).map(|h| C64::from_polar(0.6f64.powi(h as i32) * if h == 1 { 3.0 } else { 1.0 }, 0.7 * h as f64 + 0.3)).collect();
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
    assert!(e_f < 1e-10, "K = 1 differs from the independent path");
    assert!(e_f < e_c || e_c < 1e-12, "the independent path is not converging");
}
