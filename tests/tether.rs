//! The taut-string tether (src/tether.rs): end conditions, ODE residual,
//! load integral, Lorentz work balance, quadrature, resonance.
mod common;
use common::*;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;
use tlp_surge::params::Dynamics;
use tlp_surge::tether::*;

fn model(d: &Dynamics) -> TetherModel {
    let g = geometry(20.0, 2.0, 4.0, 15);
    TetherModel::new(&g, d, &d.mooring(&g))
}

/// A representative flow: the base case's gap flow at tether 1, T = 8 s.
fn flow() -> (Vec<C64>, f64) {
    let g = geometry(20.0, 2.0, 4.0, 15);
    let f = tlp_surge::fluid::split::solve(&g, 8.0);
    let (s, r) = f.gap_velocity(-4.0 + 0.1);
    let surge = C64::new(0.3, -0.2);
    (s.iter().zip(&r).map(|(a, b)| a * 0.1 + b * surge).collect(), f.omega)
}

fn u_at(u: &[C64], s: f64, l: f64) -> C64 {
    u.iter().enumerate().map(|(m, um)| um * (m as f64 * PI * s / l).cos()).sum()
}

#[test]
fn end_conditions_and_ode_residual() {
    let d = Dynamics { damping: 40.0, ..nylon() };
    let m = model(&d);
    let (u, omega) = flow();
    for &rd in &[0.0, 0.05, 0.7] {
        let st = StringResponse::new(&m, omega, rd, u.len()).unwrap();
        let top = C64::new(0.31, 0.12);
        let defl = st.solve(&u, top);
        let l = m.length;
        assert!(st.deflection_at(&defl, 0.0).norm() < 1e-14, "Z(-h) = 0");
        assert!((st.deflection_at(&defl, l) - top).norm() < 1e-14, "Z(-d) = S");
        // T* Z'' + (σ² m_e + iσ c) Z = -f U, by central differences.
        let c = m.damping + m.water_density * m.diameter * omega * rd;
        let coef = C64::new(omega * omega * m.effective_mass, omega * c);
        let hstep = 1e-3;
        for i in 1..20 {
            let s = l * i as f64 / 20.0;
            let z0 = st.deflection_at(&defl, s);
            let zpp = (st.deflection_at(&defl, s + hstep) - 2.0 * z0 + st.deflection_at(&defl, s - hstep)) / (hstep * hstep);
            let lhs = zpp * m.pretension + coef * z0;
            let rhs = -st.forcing * u_at(&u, s, l);
            let scale = (zpp * m.pretension).norm() + rhs.norm();
            assert!((lhs - rhs).norm() < 1e-5 * scale, "rd={rd} s={s}: {lhs} vs {rhs}");
        }
    }
}

#[test]
fn load_equals_quadrature_of_the_distributed_load() {
    let m = model(&nylon());
    let (u, omega) = flow();
    let st = StringResponse::new(&m, omega, 0.2, u.len()).unwrap();
    let defl = st.solve(&u, C64::new(0.2, 0.05));
    let l = m.length;
    let (x, w) = gauss_legendre(40);
    let mut q = C64::new(0.0, 0.0);
    for p in 0..40 {
        let (a, b) = (l * p as f64 / 40.0, l * (p + 1) as f64 / 40.0);
        for (xi, wi) in x.iter().zip(&w) {
            let s = 0.5 * (a + b) + 0.5 * (b - a) * xi;
            q += (st.forcing * u_at(&u, s, l) + st.deflection_load * st.deflection_at(&defl, s)) * (0.5 * (b - a) * wi);
        }
    }
    let closed = st.load(&u, &defl);
    assert!((q - closed).norm() < 1e-11 * closed.norm(), "{q} vs {closed}");
}

#[test]
fn lorentz_coefficient_balances_the_work_of_the_cubic_drag() {
    // Time-domain check of eq 41: over one cycle, the linear drag
    // ρw D σ Rd v does the same work as ½ ρw D Cd |v| v.
    let d = nylon();
    let m = model(&d);
    let (u, omega) = flow();
    let st = StringResponse::new(&m, omega, 0.2, u.len()).unwrap();
    let defl = st.solve(&u, C64::new(0.2, 0.05));
    let grid = TetherGrid::new(m.length, u.len());
    let rd = st.lorentz_rd(d.cd, &grid, &u, &defl);
    let (mut cubic, mut linear) = (0.0, 0.0);
    let nt = 256;
    for (q, (&s, &wq)) in grid.s.iter().zip(&grid.weights).enumerate() {
        let _ = q;
        let v = u_at(&u, s, m.length) + C64::new(0.0, omega) * st.deflection_at(&defl, s);
        for it in 0..nt {
            let t = 2.0 * PI * it as f64 / (omega * nt as f64);
            let vt = (v * C64::from_polar(1.0, -omega * t)).re;
            cubic += wq * 0.5 * m.water_density * m.diameter * d.cd * vt.abs() * vt * vt;
            linear += wq * m.water_density * m.diameter * omega * rd * vt * vt;
        }
    }
    assert!(rel(linear, cubic) < 1e-6, "work: linear {linear} vs cubic {cubic}");
    // Uniform relative velocity: Rd = 4 Cd |V| / (3πσ) (the definition of docs/model.md §6.1).
    let st0 = StringResponse::new(&m, omega, 0.0, 1).unwrap();
    let vel = 0.37;
    // U uniform and Z chosen zero: top = 0 and no forcing (Rd=0 gives f ≠ 0 via Cm; build by hand).
    let defl0 = Deflection { alpha: vec![C64::new(0.0, 0.0)], top: C64::new(0.0, 0.0), zp_bottom: C64::new(0.0, 0.0), zp_top: C64::new(0.0, 0.0) };
    let grid1 = TetherGrid::new(m.length, 1);
    let rd0 = st0.lorentz_rd(1.0, &grid1, &[C64::new(vel, 0.0)], &defl0);
    assert!(rel(rd0, 4.0 * vel / (3.0 * PI * omega)) < 1e-14);
}

#[test]
fn tether_quadrature_is_converged() {
    let d = nylon();
    let m = model(&d);
    let (u, omega) = flow();
    let st = StringResponse::new(&m, omega, 0.2, u.len()).unwrap();
    let defl = st.solve(&u, C64::new(0.2, 0.05));
    let a = st.lorentz_rd(d.cd, &TetherGrid::new(m.length, u.len()), &u, &defl);
    let b = st.lorentz_rd(d.cd, &TetherGrid::with_panels(m.length, u.len(), 200), &u, &defl);
    // The default grid (8 Gauss points per panel, 16 panels for 15 modes:
    // λ_max h ≤ FEW_MODES_STEP) agrees with 200 panels to 1e-9.
    assert!(rel(a, b) < 1e-9, "Rd {a} vs refined {b}");
}

#[test]
fn string_resonance_is_reported_not_divided_by_zero() {
    let m = model(&nylon());
    // Undamped, Rd = 0: κ = σ √(m_e/T*), resonance at κℓ = π.
    let omega = PI / m.length * (m.pretension / m.effective_mass).sqrt();
    let e = StringResponse::new(&m, omega, 0.0, 15).unwrap_err();
    assert!(matches!(e, TetherError::StringResonance { .. }));
    assert!(e.to_string().contains("resonance"));
    // Any damping removes it.
    assert!(StringResponse::new(&m, omega, 1e-3, 15).is_ok());
}

#[test]
fn complex_expm1_is_accurate_for_small_arguments() {
    for &z in &[C64::new(1e-10, 2e-10), C64::new(-3e-9, 1e-12), C64::new(0.5, -2.0)] {
        let series = z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
        let reference = if z.norm() < 1e-3 { series } else { z.exp() - 1.0 };
        assert!((expm1c(z) - reference).norm() < 1e-15 * reference.norm().max(1e-300) + 1e-30);
    }
}

#[test]
fn gauss_legendre_integrates_polynomials_exactly() {
    let (x, w) = gauss_legendre(8);
    for p in 0..16 {
        let q: f64 = x.iter().zip(&w).map(|(xi, wi)| wi * xi.powi(p)).sum();
        let exact = if p % 2 == 1 { 0.0 } else { 2.0 / (p as f64 + 1.0) };
        assert!((q - exact).abs() < 1e-14, "x^{p}: {q}");
    }
}

#[test]
fn fast_lorentz_quadrature_equals_the_direct_one() {
    let d = nylon();
    let m = model(&d);
    let (u, omega) = flow();
    for &rd in &[0.0, 0.03, 0.6, 5.0] {
        for &damping in &[0.0, 500.0] {
            let mm = TetherModel { damping, ..m };
            let st = StringResponse::new(&mm, omega, rd, u.len()).unwrap();
            let defl = st.solve(&u, C64::new(0.2, 0.05));
            for panels in [8, 10, 31] {
                let grid = TetherGrid::with_panels(m.length, u.len(), panels);
                let fast = st.lorentz_rd(d.cd, &grid, &u, &defl);
                let direct = st.lorentz_rd_direct(d.cd, &grid, &u, &defl);
                assert!(rel(fast, direct) < 1e-13, "rd={rd} C={damping} panels={panels}: {fast} vs {direct}");
            }
        }
    }
}

#[test]
fn the_expansion_with_more_exact_modes_equals_the_direct_sum() {
    // Where the string's a is beyond the reach of LOW_MODES (heavy damping),
    // the flow tabulated with more exact modes (PreparedFlow::with_low_modes)
    // gives the direct path's Rd: the same sum up to the expansion's 1e-16.
    use tlp_surge::params::Geometry;
    use tlp_surge::tether::prepared::{FastString, PreparedFlow};
    let g = Geometry::default();
    let d = Dynamics { damping: 2e4, ..nylon() };
    let m = TetherModel::new(&g, &d, &d.mooring(&g));
    for &t in &[3.0, 8.0, 15.0] {
        let mut f = tlp_surge::fluid::solve(&g, t);
        f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
        let grid = TetherGrid::for_inset(g.gap(), f.gap_modes(), d.inset);
        let (s1, r1) = f.gap_velocity(-g.half_width + d.inset);
        let (amp, surge) = (C64::new(0.5, 0.0), C64::new(0.3, -0.2));
        for &rd in &[0.0, 0.05, 0.5] {
            let default = PreparedFlow::new(&grid, &s1);
            assert!(FastString::new(&m, f.omega, rd, &default).unwrap().is_none(), "T={t} rd={rd}: the default tables should not reach this a");
            let low = f.gap_modes() / 2;
            let (sc, rad) = (PreparedFlow::with_low_modes(&grid, &s1, low), PreparedFlow::with_low_modes(&grid, &r1, low));
            let fs = FastString::new(&m, f.omega, rd, &sc).unwrap().expect("half the modes exact reach this a");
            let (es, er) = (fs.ends(&sc), fs.ends(&rad));
            let fast = fs.lorentz_rd(d.cd, &grid, &sc, &es, amp, &rad, &er, surge, surge);
            let st = StringResponse::new(&m, f.omega, rd, s1.len()).unwrap();
            let total: Vec<C64> = s1.iter().zip(&r1).map(|(a, b)| a * amp + b * surge).collect();
            let defl = st.solve(&total, surge);
            let direct = st.lorentz_rd(d.cd, &grid, &total, &defl);
            assert!(rel(fast, direct) < 1e-12, "T={t} rd={rd} L={low}: {fast} vs {direct}");
        }
    }
}

/// Rd = (4 Cd/(3πσ)) ∫|V|³/∫|V|² of both tethers at fixed `rd` by an
/// independent dense quadrature: 20-point Gauss–Legendre on max(λ_max ℓ/2,
/// ℓ |a|, 60) equal panels (λ_max h ≤ 2: 20 points integrate e^{iλs} to
/// ~1e-20 there), the end
/// panels split geometrically down to 1e-6 of their length, V summed mode by
/// mode with `deflection_at` at every node.
fn dense_rd(f: &tlp_surge::fluid::FluidSolution, setup: &tlp_surge::platform::DynamicSetup, rd: [f64; 2]) -> [f64; 2] {
    use tlp_surge::platform::{coupled_at, TetherFlow};
    let flow = TetherFlow::new(f, setup);
    let c = coupled_at(f, setup, &flow, rd).unwrap();
    let l = setup.geometry.gap();
    let (gx, gw) = gauss_legendre(20);
    [0, 1].map(|j| {
        let st = &c.strings[j];
        let nm = c.flow[j].len();
        let lam_max = tlp_surge::waves::gap_wavenumber(nm - 1, l);
        let panels = ((0.5 * lam_max * l).max(st.a.norm() * l).ceil() as usize).max(60);
        let h = l / panels as f64;
        let mut edges: Vec<f64> = (0..=panels).map(|p| l * p as f64 / panels as f64).collect();
        let mut w = h;
        while w > 1e-6 * h {
            w *= 0.5;
            edges.push(w);
            edges.push(l - w);
        }
        edges.sort_by(f64::total_cmp);
        let iw = C64::new(0.0, f.omega);
        let (mut cube, mut square) = (0.0, 0.0);
        for e in edges.windows(2) {
            for (x, wt) in gx.iter().zip(&gw) {
                let s = 0.5 * (e[0] + e[1]) + 0.5 * (e[1] - e[0]) * x;
                let v = u_at(&c.flow[j], s, l) + iw * st.deflection_at(&c.deflections[j], s);
                let v2 = v.norm_sqr();
                square += 0.5 * (e[1] - e[0]) * wt * v2;
                cube += 0.5 * (e[1] - e[0]) * wt * v2 * v2.sqrt();
            }
        }
        4.0 * setup.dynamics.cd / (3.0 * PI * f.omega) * cube / square
    })
}

/// Worst relative residual, over `periods`, of the solver's converged Rd
/// (the curve's prepared path on its default grid) in the dense map, and the
/// gap-mode count.
fn dense_residual(inp: &tlp_surge::inputs::Inputs, periods: &[f64]) -> (f64, usize, String) {
    let (g, d, _) = inp.resolve().unwrap();
    let mut solver = tlp_surge::sweep::Solver::new();
    solver.curve(&g, &d, periods).unwrap();
    let responses = solver.last_responses().to_vec();
    let fluid = solver.fluid(&g, periods).unwrap().to_vec();
    let setup = tlp_surge::platform::DynamicSetup::new(&g, &d);
    let mut worst = (0.0f64, 0, String::new());
    for (f, p) in fluid.iter().zip(&responses) {
        assert!(p.converged(), "T = {}: {:?}", p.period, p.status);
        let image = dense_rd(f, &setup, p.rd);
        let res = (image[0] - p.rd[0]).abs().max((image[1] - p.rd[1]).abs()) / image[0].abs().max(image[1].abs());
        if res >= worst.0 {
            worst = (res, f.gap_modes(), format!("T = {} s: Rd {:?}, dense image {image:?}", p.period, p.rd));
        }
    }
    worst
}

/// The quadrature target: Rd within 1e-9 (relative) of a dense quadrature for the
/// converged default (Galerkin M = 9: 1146 gap modes at ε = 0.1 m on the
/// smooth grid, 287 at ε = 0.4 m), plain matching with 15 and 40 modes,
/// short and long periods (1.2 to 60 s). The full range (ε from 1e-3 b to
/// 0.99 b, the mode cap, deep water, random inputs) is tests/quadrature.rs.
/// Before the ripple rule of `TetherGrid::new` the base case was
/// off by 2.6e-6..4.7e-6 and plain N = 15 at T = 2 s by 1.2e-9.
#[test]
fn rd_matches_a_dense_reference_over_insets_modes_and_periods() {
    use tlp_surge::inputs::Inputs;
    let periods = [1.2, 2.0, 8.0, 14.0, 60.0];
    let cases = [
        ("galerkin base", Inputs::default()),
        ("galerkin inset 0.4 m", Inputs { inset: 0.4, ..Inputs::default() }),
        ("plain N = 15", Inputs { method: "plain".into(), modes: 15.0, ..Inputs::default() }),
        ("plain N = 40", Inputs { method: "plain".into(), modes: 40.0, ..Inputs::default() }),
    ];
    let mut report = Vec::new();
    for (name, inp) in cases {
        let (res, modes, what) = dense_residual(&inp, &periods);
        eprintln!("{name}: {modes} gap modes, worst relative residual in the dense map {res:.2e} ({what})");
        report.push((name, res, what));
    }
    for (name, res, what) in report {
        assert!(res < 1e-9, "{name}: {res:e} at {what}");
    }
}

/// The mode rows in mode order (`TetherGrid::mode_rows`) are cos(λ_m s_q)
/// from libm at every node to 1e-14 + 1e-15 λ_m s_q (libm's cos of the
/// rounded argument is itself off by up to about 4e-16 λ_m s), inside the grid's
/// table and past it,
/// where they come from the rotation (re-evaluated every `COS_RESYNC`
/// rows); a grid with modes past its table (ε = 1e-3 b at N = 1205, as in
/// tests/quadrature.rs, with 4000 gap modes).
#[test]
fn mode_rows_past_the_table_equal_libm_cos() {
    let (l, modes) = (18.0, 4000);
    let grid = TetherGrid::for_inset(l, modes, 0.004);
    assert!(grid.tabulated_modes() < modes / 2, "{} of {modes} rows tabulated: not past the table", grid.tabulated_modes());
    let mut rows = grid.mode_rows();
    let mut worst = (0.0f64, 0usize);
    for m in 0..modes {
        let lam = tlp_surge::waves::gap_wavenumber(m, l);
        let row = rows.next_row();
        assert_eq!(row.len(), grid.len());
        for (&c, &s) in row.iter().zip(&grid.s) {
            let e = (c - (lam * s).cos()).abs() / (1e-14 + 1e-15 * lam * s);
            if e > worst.0 {
                worst = (e, m);
            }
        }
    }
    eprintln!("{} nodes, {} rows tabulated: largest |row - cos| / (1e-14 + 1e-15 λ_m s) {:.2} at m = {}", grid.len(), grid.tabulated_modes(), worst.0, worst.1);
    assert!(worst.0 <= 1.0, "row of mode {} off by {:.2} of the bound", worst.1, worst.0);
}
