//! Timings and reference comparison of the Galerkin solver (not a test).
use std::time::Instant;
use tlp_surge::fluid::{galerkin, split};
use tlp_surge::params::{Dynamics, Geometry};
use tlp_surge::platform::{respond, DynamicSetup};
use tlp_surge::tether::TetherGrid;
fn main() {
    let g = Geometry::default();
    let d = Dynamics::default();
    let periods: Vec<f64> = (0..200).map(|i| 2.0 + 18.0 * i as f64 / 199.0).collect();
    for n in [15usize, 30] {
        let gg = Geometry { modes: n, ..g };
        let t0 = Instant::now();
        for &t in &periods { std::hint::black_box(split::solve(&gg, t)); }
        println!("plain split N={n}: {:.3} ms/period", t0.elapsed().as_secs_f64() * 1e3 / periods.len() as f64);
    }
    for m in [3usize, 6, 9, 12, 15] {
        let t0 = Instant::now();
        let p = galerkin::GalerkinProblem::new(&g, m);
        let setup = t0.elapsed().as_secs_f64() * 1e3;
        let t0 = Instant::now();
        for &t in &periods { std::hint::black_box(p.solve(t)); }
        println!("galerkin M={m}: setup {setup:.2} ms, {:.3} ms/period (exact modes {:?})", t0.elapsed().as_secs_f64() * 1e3 / periods.len() as f64, p.exact_modes());
    }
    // Cost components of one period (1600 outer modes).
    let t0 = Instant::now();
    for &t in &periods { std::hint::black_box(tlp_surge::waves::evanescent_wavenumbers(2.0 * std::f64::consts::PI / t, 20.0, 9.81, 1600)); }
    println!("  of which 1600 evanescent roots: {:.3} ms/period", t0.elapsed().as_secs_f64() * 1e3 / periods.len() as f64);
    let t0 = Instant::now();
    let mut buf = vec![0.0; 7];
    for &t in &periods { for n in 1..1600 { let x = n as f64 * 2.83 + t; for nu in [1.0/6.0, 0.5, 5.0/6.0] { tlp_surge::bessel::bessel_j_orders(nu, x, &mut buf); std::hint::black_box(&buf); } } }
    println!("  of which 3 x 1600 Bessel runs (7 orders): {:.3} ms/period", t0.elapsed().as_secs_f64() * 1e3 / periods.len() as f64);
    // Reference table (converged).
    let setup = DynamicSetup::new(&g, &d);
    for t in [4.0, 6.0, 8.0, 10.0] {
        let t0 = Instant::now();
        let mut f = galerkin::solve(&g, 9, t);
        f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
        let grid = TetherGrid::new(g.gap(), f.gap_modes());
        let p = respond(&f, &setup, &grid, None);
        let el = t0.elapsed().as_secs_f64() * 1e3;
        let a = d.amplitude;
        println!("T={t} R={:.6} T={:.6} S/A={:.6} nd={:.6} rd={:.6e} {:.6e} ma={:.3} damp={:.3} F={:.3} Rf={:.6} modes={} it={} {:.1} ms",
            p.reflected.norm()/a, p.transmitted.norm()/a, p.surge.norm()/a, p.surge_no_drag.norm()/a, p.rd[0], p.rd[1],
            f.added_mass(1025.0), f.radiation_damping(1025.0), f.excitation_force(1025.0).norm(), f.fixed_reflection(), f.gap_modes(), p.iterations, el);
    }
    for nsum in [25usize, 100, 200, 800] {
        let p = galerkin::GalerkinProblem::with_nsum(&g, 9, nsum);
        let f = p.solve(4.0);
        println!("nsum={nsum} ma={:.10} lam={:.10} R={:.12}", f.added_mass(1025.0), f.radiation_damping(1025.0), f.fixed_reflection());
    }
}
