//! Platform response (src/platform.rs) and the monolithic reference
//! (src/monolithic.rs): reference values, energy with drag, the fixed point,
//! superposition == (4N+1) system, limits, and the paper's trends.
mod common;
use common::*;
#[path = "common/regression.rs"]
mod regression;
use tlp_surge::monolithic;
use tlp_surge::inputs::Inputs;
use tlp_surge::params::{material, Dynamics};
use tlp_surge::platform::*;
use tlp_surge::tether::TetherGrid;

const G: f64 = 9.81;

#[test]
fn reproduces_reference_response_at_n15() {
    // docs/model.md §13.1, plain matching N = 15: T, R, T, |S|/A drag, no drag, Rd1, Rd2.
    let rows = [
        (4.0, 0.124993, 0.989777, 1.137797, 1.141532, 3.425274e-02, 3.603551e-02),
        (6.0, 0.078078, 0.993766, 2.149030, 2.159664, 7.532237e-02, 7.776305e-02),
        (8.0, 0.154776, 0.967200, 5.383602, 5.533757, 2.348598e-01, 2.264472e-01),
        (10.0, 0.691242, 0.501399, 11.623619, 13.870137, 6.178035e-01, 5.777972e-01),
    ];
    let g = geometry(20.0, 2.0, 4.0, 15);
    let d = nylon();
    for (t, r, tr, s, snd, rd1, rd2) in rows {
        let (_, p) = point(&g, &d, t);
        assert!(p.converged());
        assert!((p.reflected.norm() / d.amplitude - r).abs() < 1e-6, "T={t} R");
        assert!((p.transmitted.norm() / d.amplitude - tr).abs() < 1e-6, "T={t} T");
        assert!(rel(p.surge.norm() / d.amplitude, s) < 1e-6, "T={t} |S|/A");
        assert!(rel(p.surge_no_drag.norm() / d.amplitude, snd) < 1e-6, "T={t} |S|/A no drag");
        assert!(rel(p.rd[0], rd1) < 2e-6 && rel(p.rd[1], rd2) < 2e-6, "T={t} Rd {:?}", p.rd);
    }
    // Resonance: no-drag peak ≈ 18.20 at T ≈ 9.53 s; with drag ≈ 13.05 at ≈ 9.57 s.
    let (tn, pn) = response_peak(&g, &d, false);
    let (td, pd) = response_peak(&g, &d, true);
    assert!((tn - 9.53).abs() < 0.01 && (pn - 18.20).abs() < 0.01, "no drag peak {pn} at {tn}");
    assert!((td - 9.57).abs() < 0.01 && (pd - 13.05).abs() < 0.01, "drag peak {pd} at {td}");
}

#[test]
fn energy_identity_with_drag() {
    // 1 - R² - T² = P_abs/P_inc, P_abs = ½ Re[F_w conj(-iσS)], P_inc = ½ρ g A² c_g.
    for &(h, dr, b) in &[(20.0, 2.0, 4.0), (10.0, 1.0, 2.0), (30.0, 4.0, 6.0)] {
        for &n in &[3usize, 15, 30] {
            for &t in &[3.0, 6.0, 9.5, 12.0, 18.0] {
                let g = geometry(h, dr, b, n);
                let d = Dynamics { amplitude: 0.25, ..nylon() };
                let (f, p) = point(&g, &d, t);
                let a = d.amplitude;
                let lhs = 1.0 - (p.reflected.norm() / a).powi(2) - (p.transmitted.norm() / a).powi(2);
                let vel = num_complex::Complex64::new(0.0, -p.omega) * p.surge;
                let pabs = 0.5 * (p.wave_force * vel.conj()).re;
                let pinc = 0.5 * RHO * G * a * a * f.group_velocity;
                assert!((lhs - pabs / pinc).abs() < 1e-10, "h={h} d={dr} b={b} N={n} T={t}: {lhs} vs {}", pabs / pinc);
            }
        }
    }
}

/// The solver's Rd is a fixed point of the drag map evaluated
/// independently of the response path: the coupled solution at fixed Rd by
/// the direct sum over all modes ([`coupled_at`], not the prepared tables
/// the path iterates on) and the Lorentz integral node by node
/// (`lorentz_rd_direct`, not the decays and mode table of `lorentz_rd`), on
/// the grid the solver ended on (`for_inset`, refined for the end layers).
#[test]
fn drag_coefficients_are_a_true_fixed_point() {
    let g = geometry(20.0, 2.0, 4.0, 15);
    let d = nylon();
    let mut worst = (0.0f64, 0.0f64);
    for &t in &[3.0, 8.0, 9.5, 15.0] {
        let (f, p) = point(&g, &d, t);
        assert!(p.converged(), "T={t}: {:?}", p.status);
        let setup = DynamicSetup::new(&g, &d);
        let base = TetherGrid::for_inset(g.gap(), f.gap_modes(), d.inset);
        let grid = layer_grid(&f, &setup, &base, p.rd).unwrap_or(base);
        let c = coupled_at(&f, &setup, &TetherFlow::new(&f, &setup), p.rd).unwrap();
        let image = [0, 1].map(|j| c.strings[j].lorentz_rd_direct(d.cd, &grid, &c.flow[j], &c.deflections[j]));
        let res = (image[0] - p.rd[0]).abs().max((image[1] - p.rd[1]).abs()) / image[0].max(image[1]);
        let ds = (c.surge - p.surge).norm() / p.surge.norm();
        eprintln!("T={t}: residual in the independent map {res:.2e}, |ΔS|/|S| {ds:.2e}");
        worst = (worst.0.max(res), worst.1.max(ds));
        assert!(res < 1.5e-12, "T={t}: Rd {:?}, independent image {image:?}: {res:e}", p.rd);
        assert!(ds < 1e-15, "T={t}: S {} vs {}: {ds:e}", c.surge, p.surge);
    }
    eprintln!("worst: residual {:.2e}, |ΔS|/|S| {:.2e}", worst.0, worst.1);
}

#[test]
fn superposition_equals_the_papers_monolithic_system() {
    for &(h, dr, b, n) in &[(20.0, 2.0, 4.0, 15usize), (10.0, 1.0, 2.0, 8), (30.0, 4.0, 6.0, 20)] {
        let g = geometry(h, dr, b, n);
        let d = Dynamics { damping: 5.0, ..nylon() };
        let setup = DynamicSetup::new(&g, &d);
        for &t in &[2.5, 7.0, 11.0] {
            let (f, p) = point(&g, &d, t);
            let m = monolithic::solve_fixed_rd(&setup, t, p.rd).unwrap();
            assert!((m.surge - p.surge).norm() < 1e-10 * p.surge.norm(), "S: {} vs {}", m.surge, p.surge);
            assert!((m.reflected - p.reflected).norm() < 1e-10 * d.amplitude);
            assert!((m.transmitted - p.transmitted).norm() < 1e-10 * d.amplitude);
            // And the paper's way of iterating (re-solving the big system) lands on the same Rd.
            let grid = TetherGrid::new(g.gap(), f.gap_modes());
            let (sol, rd, _, status) = monolithic::respond(&setup, &grid, t);
            assert!(status.is_converged(), "{status:?}");
            assert!(rel(rd[0], p.rd[0]) < 1e-9 && rel(rd[1], p.rd[1]) < 1e-9, "Rd {rd:?} vs {:?}", p.rd);
            assert!((sol.unwrap().surge - p.surge).norm() < 1e-9 * p.surge.norm());
        }
    }
}

#[test]
fn closed_form_limits() {
    let g = geometry(20.0, 2.0, 4.0, 15);
    // μ → ∞: Lee & Lee's rigid-tether stiffness 2ρ g b (d - d0)/ℓ.
    let d = Dynamics { youngs: 1e13, ..nylon() };
    let m = d.mooring(&g);
    let rigid = 2.0 * RHO * G * 4.0 * (2.0 - m.d0) / g.gap();
    assert!(rel(m.stiffness, rigid) < 1e-4, "K* {} vs {rigid}", m.stiffness);
    assert!(((rigid - m.stiffness) / rigid - 1.0 / (m.mu + 1.0)).abs() < 1e-12);
    let soft = Dynamics { youngs: 1e11, ..nylon() }.mooring(&g);
    assert!(rigid - m.stiffness < 0.011 * (rigid - soft.stiffness), "approach to the rigid limit ∝ 1/E");
    // Cd = 0: no drag iteration, Rd = 0 exactly, one step.
    let d = Dynamics { cd: 0.0, ..nylon() };
    let (_, p) = point(&g, &d, 8.0);
    assert_eq!(p.rd, [0.0, 0.0]);
    assert_eq!(p.iterations, 1);
    assert!(p.converged());
    // No-drag response is linear: |S|/A independent of A; the dragged one is not.
    let (_, p1) = point(&g, &Dynamics { amplitude: 0.1, ..nylon() }, 9.5);
    let (_, p2) = point(&g, &Dynamics { amplitude: 0.5, ..nylon() }, 9.5);
    assert!(rel(p1.surge_no_drag.norm() / 0.1, p2.surge_no_drag.norm() / 0.5) < 1e-13);
    assert!(p2.surge.norm() / 0.5 < 0.9 * p1.surge.norm() / 0.1);
}

fn with_material(name: &str) -> Dynamics {
    let m = material(name).unwrap();
    Dynamics { youngs: m.youngs, tether_density: m.density, ..nylon() }
}

#[test]
fn papers_trends_in_the_base_case() {
    let base = geometry(20.0, 2.0, 4.0, 15);
    let d = nylon();
    // Tether drag lowers the peak.
    let (_, p_drag) = response_peak(&base, &d, true);
    let (_, p_free) = response_peak(&base, &d, false);
    assert!(p_drag < p_free);
    // With drag the peak falls as A grows.
    let peaks: Vec<f64> = [0.1, 0.25, 0.5].iter().map(|&a| response_peak(&base, &Dynamics { amplitude: a, ..d }, true).1).collect();
    assert!(peaks[0] > peaks[1] && peaks[1] > peaks[2], "A: {peaks:?}");
    // Resonant period falls as b grows; the drag reduction is largest for small b.
    let mut last_t = f64::INFINITY;
    let mut last_ratio = 0.0;
    for b in [2.0, 4.0, 6.0, 8.0] {
        let g = geometry(20.0, 2.0, b, 15);
        let (t, pd) = response_peak(&g, &d, true);
        let (_, pf) = response_peak(&g, &d, false);
        assert!(t < last_t, "b={b}: resonance {t} not below {last_t}");
        assert!(pd / pf > last_ratio, "b={b}: drag ratio {} not above {last_ratio}", pd / pf);
        last_t = t;
        last_ratio = pd / pf;
    }
    // Resonant period rises with d; drag reduction largest for small d;
    // the dragged peak is not monotonic in d.
    let mut last_t = 0.0;
    let mut last_ratio = 0.0;
    let mut dragged = Vec::new();
    for dr in [1.0, 2.0, 4.0, 6.0] {
        let g = geometry(20.0, dr, 4.0, 15);
        let (t, pd) = response_peak(&g, &d, true);
        let (_, pf) = response_peak(&g, &d, false);
        assert!(t > last_t, "d={dr}: resonance {t}");
        assert!(pd / pf > last_ratio, "d={dr}: ratio");
        last_t = t;
        last_ratio = pd / pf;
        dragged.push(pd);
    }
    let rises = dragged.windows(2).any(|w| w[1] > w[0]);
    let falls = dragged.windows(2).any(|w| w[1] < w[0]);
    assert!(rises && falls, "dragged peak vs d should rise then fall: {dragged:?}");
    // Resonant period rises with M.
    let mut last_t = 0.0;
    for m in [500.0, 1000.0, 3000.0, 5000.0] {
        let (t, _) = response_peak(&base, &Dynamics { mass: m, ..d }, true);
        assert!(t > last_t, "M={m}: resonance {t}");
        last_t = t;
    }
    // Resonant period falls as E grows (polyethylene, nylon, GFRP).
    let mut last_t = f64::INFINITY;
    for name in ["polyethylene", "nylon", "gfrp"] {
        let (t, _) = response_peak(&base, &with_material(name), true);
        assert!(t < last_t, "{name}: resonance {t}");
        last_t = t;
    }
}

#[test]
fn prepared_fast_path_equals_the_direct_path() {
    use tlp_surge::params::Geometry;
    // Plain N = 15 (no mode expansion) and the Galerkin default (hundreds of
    // gap modes, expansion in use), several insets, damping and materials.
    let cases = [
        (geometry(20.0, 2.0, 4.0, 15), nylon()),
        (Geometry::default(), nylon()),
        (Geometry::default(), Dynamics { inset: 0.4, damping: 20.0, ..with_material("gfrp") }),
        (Geometry { depth: 10.0, draft: 1.0, half_width: 2.0, ..Geometry::default() }, Dynamics { amplitude: 0.5, ..with_material("polyethylene") }),
        // Heavy structural damping: |a²| beyond the expansion's range of
        // the default tables, so the prepared path must tabulate again with
        // more exact modes (2e4: about 500 of the 1146 gap modes) or fall
        // back to the direct one (2e6: more than all of them).
        (Geometry::default(), Dynamics { damping: 2e4, ..nylon() }),
        (Geometry::default(), Dynamics { damping: 2e6, ..nylon() }),
    ];
    for (g, d) in cases {
        let setup = DynamicSetup::new(&g, &d);
        for &t in &[2.0, 5.0, 9.5, 16.0] {
            let mut f = tlp_surge::fluid::solve(&g, t);
            f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
            let grid = TetherGrid::new(g.gap(), f.gap_modes());
            let tables = PreparedTethers::new(&f, d.inset, &grid);
            if d.damping > 1e4 {
                let fs = tlp_surge::tether::prepared::FastString::new(&setup.tether, f.omega, 0.0, &tables.flows[0][0]).unwrap();
                assert!(fs.is_none(), "expansion should be refused at T={t}");
            }
            let fast = respond_with(&f, &setup, &grid, Reuse { tables: Some(&tables), ..Reuse::default() });
            let direct = respond_reference(&f, &setup, &grid, None);
            assert!(fast.converged() && direct.converged());
            assert!((fast.surge - direct.surge).norm() < 1e-10 * direct.surge.norm(), "{:?} T={t}: {} vs {}", g.method, fast.surge, direct.surge);
            assert!(rel(fast.rd[0], direct.rd[0]) < 1e-10 && rel(fast.rd[1], direct.rd[1]) < 1e-10, "Rd {:?} vs {:?}", fast.rd, direct.rd);
        }
    }
}

#[test]
fn a_carried_jacobian_changes_the_evaluations_not_the_fixed_point() {
    use tlp_surge::params::Geometry;
    // A solve at mass M leaves Rd and the drag map's Jacobian estimate; the
    // solve at M + 1 % from that Rd with that Jacobian must reach the same
    // fixed point as the one without it (and as a cold start), to the
    // iteration's tolerance, in no more evaluations. A wrong Jacobian
    // (a far-off guess) must still reach it: the quasi-Newton steps are
    // kept only while they halve the residual.
    let mut saved = 0i64;
    for g in [geometry(20.0, 2.0, 4.0, 15), Geometry::default()] {
        let d0 = nylon();
        let d1 = Dynamics { mass: d0.mass * 1.01, ..d0 };
        for &t in &[2.0, 5.0, 9.5, 16.0] {
            let mut f = tlp_surge::fluid::solve(&g, t);
            f.ensure_gap_modes(f.wanted_gap_modes(d0.inset));
            let grid = TetherGrid::for_inset(g.gap(), f.gap_modes(), d0.inset);
            let tables = PreparedTethers::new(&f, d0.inset, &grid);
            let modes = f.gap_modes();
            let on_tables = |setup: &DynamicSetup, start, jacobian| respond_with(&f, setup, &grid, Reuse { tables: Some(&tables), modes: Some(modes), start, jacobian, ..Reuse::default() });
            let first = on_tables(&DynamicSetup::new(&g, &d0), None, None);
            assert!(first.converged());
            let jac = first.jacobian.expect("a converged solve learns a Jacobian");
            assert!(jac.iter().flatten().all(|v| v.is_finite()));
            let setup = DynamicSetup::new(&g, &d1);
            let cold = on_tables(&setup, None, None);
            let plain = on_tables(&setup, Some(first.rd), None);
            let carried = on_tables(&setup, Some(first.rd), Some(jac));
            let wrong = on_tables(&setup, Some(first.rd), Some([[0.9, -0.5], [0.7, 0.8]]));
            for (name, p) in [("plain warm", &plain), ("carried", &carried), ("wrong", &wrong)] {
                assert!(p.converged(), "{name} T={t}");
                for j in 0..2 {
                    assert!(rel(p.rd[j], cold.rd[j]) < 1e-11, "{name} T={t}: Rd {:?} vs {:?}", p.rd, cold.rd);
                }
                assert!((p.surge - cold.surge).norm() < 1e-10 * cold.surge.norm(), "{name} T={t}");
            }
            assert!(carried.iterations <= plain.iterations, "T={t}: {} > {}", carried.iterations, plain.iterations);
            saved += plain.iterations as i64 - carried.iterations as i64;
        }
    }
    assert!(saved >= 4, "the carried Jacobian saved only {saved} evaluations over 8 points");
}

/// The one response path ([`respond`]: tables with as many exact modes as
/// the strings need; [`respond_with`] on the curve's tables with
/// `LOW_MODES` exact) equals the direct sum over all modes
/// ([`respond_reference`]) over the quadrature test's cases: Rd and S to
/// 1e-12 relative, both converged, on the Solver's own fluid solution and grid.
#[test]
fn the_response_path_equals_the_direct_sum_over_the_quadrature_cases() {
    let mut worst = [0.0f64; 2];
    for (name, inp, period) in regression::quadrature_cases() {
        let inp = Inputs { periods: Some(vec![period]), ..inp };
        let (g, d, periods) = inp.resolve().unwrap();
        let f = tlp_surge::sweep::Solver::new().fluid(&g, &periods).unwrap()[0].clone();
        let mut f = f;
        f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
        let setup = DynamicSetup::new(&g, &d);
        let grid = TetherGrid::for_inset(g.gap(), f.gap_modes(), d.inset);
        let tables = PreparedTethers::new(&f, d.inset, &grid);
        let reference = respond_reference(&f, &setup, &grid, None);
        let single = respond(&f, &setup, &grid, None);
        let on_tables = respond_with(&f, &setup, &grid, Reuse { tables: Some(&tables), ..Reuse::default() });
        assert!(reference.converged(), "{name}: reference {:?}", reference.status);
        for (path, p) in [("respond", &single), ("on tables", &on_tables)] {
            assert!(p.converged(), "{name} {path}: {:?}", p.status);
            let drd = (0..2).map(|j| rel(p.rd[j], reference.rd[j])).fold(0.0, f64::max);
            let ds = (p.surge - reference.surge).norm() / reference.surge.norm();
            eprintln!("{name:<34} {path:<9} T = {period:<7.3} modes {:<5} ΔRd {drd:.2e} ΔS {ds:.2e}", f.gap_modes());
            worst = [worst[0].max(drd), worst[1].max(ds)];
            assert!(drd < 1e-12 && ds < 1e-12, "{name} {path}: Rd {:?} vs {:?}, S {} vs {}", p.rd, reference.rd, p.surge, reference.surge);
        }
    }
    eprintln!("worst relative difference: Rd {:.2e}, S {:.2e}", worst[0], worst[1]);
}
