//! Curves and the fluid cache (src/sweep.rs).
use tlp_surge::inputs::Inputs;
use tlp_surge::params::Dynamics;
use tlp_surge::sweep::{curve, Solver};

/// Relative tolerance of |S|/A against REFERENCE.md's converged table
/// (measured 3.0e-7 at T = 4 s, 1.2e-7 at 10 s).
const DRAG_TOL: f64 = 8e-7;

#[test]
fn dynamic_changes_reuse_the_fluid_solution_and_match_a_fresh_solve() {
    let (g, d, p) = Inputs { method: "plain".into(), ..Inputs::default() }.resolve().unwrap();
    let mut s = Solver::new();
    s.curve(&g, &d, &p).unwrap();
    assert_eq!(s.fluid_solves, 50);
    let variants = [
        Dynamics { mass: 3000.0, ..d },
        Dynamics { amplitude: 0.5, ..d },
        Dynamics { youngs: 7e9, tether_density: 2000.0, ..d },
        Dynamics { diameter: 0.1, ..d },
        Dynamics { cd: 0.7, cm: 1.5, ..d },
        Dynamics { damping: 100.0, ..d },
        Dynamics { inset: 0.5, ..d },
    ];
    for v in variants {
        let cached = s.curve(&g, &v, &p).unwrap();
        assert_eq!(s.fluid_solves, 50, "{v:?} re-solved the fluid problem");
        let fresh = curve(&g, &v, &p).unwrap();
        for (a, b) in cached.iter().zip(&fresh) {
            // Warm-started drag iteration: same fixed point to its tolerance.
            let (x, y) = (a.response.unwrap(), b.response.unwrap());
            assert!((x - y).abs() <= 1e-10 * y, "{x} vs {y}");
            assert_eq!(a.response_no_drag, b.response_no_drag);
        }
    }
    // A geometry change re-solves.
    let g2 = tlp_surge::params::Geometry { draft: 3.0, ..g };
    s.curve(&g2, &d, &p).unwrap();
    assert_eq!(s.fluid_solves, 100);
}

#[test]
fn profile_ends_at_the_seabed_and_the_platform() {
    let (g, d, p) = Inputs { method: "plain".into(), ..Inputs::default() }.resolve().unwrap();
    let mut s = Solver::new();
    let c = s.curve(&g, &d, &p).unwrap();
    let prof = s.profile(&g, &d, &p, p[20], 41).unwrap();
    assert_eq!(prof.z.len(), 41);
    assert_eq!((prof.z[0], prof.z[40]), (-20.0, -2.0));
    assert!(prof.tether1[0] < 1e-14 && prof.tether2[0] < 1e-14);
    let s_over_a = c[20].response.unwrap();
    assert!((prof.tether1[40] / d.amplitude - s_over_a).abs() < 1e-9 * s_over_a);
    assert!((prof.tether2[40] / d.amplitude - s_over_a).abs() < 1e-9 * s_over_a);
}

#[test]
fn galerkin_is_the_default_and_inset_changes_extend_gap_modes_without_a_fluid_solve() {
    let (g, d, p) = Inputs { periods: Some(vec![4.0, 10.0]), ..Inputs::default() }.resolve().unwrap();
    assert_eq!(g.method.name(), "galerkin");
    let mut s = Solver::new();
    let c = s.curve(&g, &d, &p).unwrap();
    // REFERENCE.md's converged table: |S|/A with drag at T = 4 and 10 s.
    let errors = [(c[0].response.unwrap() - 1.126829).abs() / 1.126829, (c[1].response.unwrap() - 12.270298).abs() / 12.270298];
    eprintln!("|S|/A against the converged reference at T = 4, 10 s: {:.1e}, {:.1e}", errors[0], errors[1]);
    assert!(errors.iter().all(|&e| e < DRAG_TOL), "{errors:?}: {:?} {:?}", c[0].response, c[1].response);
    let solves = s.fluid_solves;
    let c2 = s.curve(&g, &Dynamics { inset: 0.3, ..d }, &p).unwrap();
    assert_eq!(s.fluid_solves, solves, "an inset change must not re-solve the fluid problem");
    assert!(c2[1].response != c[1].response);
}

/// The Solver owns the fluid caches: what it returns is
/// bit-identical to the pure one-shot `fluid::solve`, whatever geometries and
/// basis sizes it met before (a warm gap-Bessel table of another basis, the
/// problem of another geometry), two Solvers share nothing, and the
/// Galerkin problem is built once per geometry, keyed by every field
/// (changing only N rebuilds it and the solution carries the new N).
#[test]
fn solver_caches_are_its_own_and_match_the_pure_solve() {
    use tlp_surge::fluid;
    use tlp_surge::params::{FluidMethod, Geometry};
    use tlp_surge::sweep::hydro_point;
    let periods = [3.0, 6.5, 11.0];
    let base = Geometry::default();
    let same = |a: &fluid::FluidSolution, b: &fluid::FluidSolution| {
        assert_eq!(hydro_point(a, 1025.0), hydro_point(b, 1025.0));
        assert_eq!(a.gap_scatter, b.gap_scatter);
        assert_eq!(a.gap_radiation, b.gap_radiation);
        assert_eq!(a.geometry, b.geometry);
    };
    let mut s = Solver::new();
    // Warm the caches with another basis and another geometry first.
    s.fluid(&Geometry { method: FluidMethod::Galerkin { basis: 12 }, ..base }, &periods).unwrap();
    s.fluid(&Geometry { draft: 3.0, ..base }, &periods).unwrap();
    assert_eq!(s.problems_built(), 2);
    let cached = s.fluid(&base, &periods).unwrap().to_vec();
    assert_eq!(s.problems_built(), 3, "one problem per geometry, not per period");
    for (f, &t) in cached.iter().zip(&periods) {
        same(f, &fluid::solve(&base, t));
    }
    // Off-grid field and profile solves reuse the same problem.
    let d = Dynamics::default();
    s.profile(&base, &d, &periods, 7.25, 11).unwrap();
    assert_eq!(s.problems_built(), 3);
    // A fresh Solver gives the same numbers from cold caches.
    let mut fresh = Solver::new();
    for (a, b) in fresh.fluid(&base, &periods).unwrap().iter().zip(&cached) {
        same(a, b);
    }
    // N is no part of a Galerkin key (the solver does not read it): the
    // cached problem serves it, and equals a pure solve at that N.
    let other_n = Geometry { modes: base.modes + 5, ..base };
    let f = s.fluid(&other_n, &periods).unwrap()[0].clone();
    assert_eq!(s.problems_built(), 3);
    assert_eq!(f.geometry, other_n);
    same(&f, &fluid::solve(&other_n, periods[0]));
    // Under plain matching N is the truncation: a new problem.
    let plain = Geometry { method: FluidMethod::Plain, ..base };
    s.fluid(&plain, &periods).unwrap();
    let built = s.problems_built();
    s.fluid(&Geometry { modes: plain.modes + 5, ..plain }, &periods).unwrap();
    assert_eq!(s.problems_built(), built + 1);
}

/// A lean Galerkin solution (the sweep's cache holds its gap flow with
/// LEAN_GAP_MODES modes) extended to the full count is the full solve, and
/// its other fields are bitwise those of the full solve; the sweep's curve
/// (lean cache, tables from the basis) equals per-period direct responses on
/// full solutions.
#[test]
fn lean_galerkin_solutions_extend_to_the_full_solve_and_give_the_same_curve() {
    use tlp_surge::fluid::{FluidProblem, LEAN_GAP_MODES};
    use tlp_surge::params::Geometry;
    use tlp_surge::platform::{respond, DynamicSetup};
    use tlp_surge::sweep::Interpolation;
    use tlp_surge::tether::TetherGrid;
    let g = Geometry::default();
    let problem = FluidProblem::new(&g);
    for t in [2.5, 7.0, 19.0] {
        let full = problem.solve(t);
        let mut lean = problem.solve_lean(t);
        assert_eq!(lean.gap_modes(), LEAN_GAP_MODES);
        assert!(full.gap_modes() > LEAN_GAP_MODES);
        assert_eq!(lean.gap_scatter.left[..], full.gap_scatter.left[..LEAN_GAP_MODES]);
        assert_eq!((lean.excitation, lean.radiation, lean.scatter_reflected, lean.radiation_transmitted), (full.excitation, full.radiation, full.scatter_reflected, full.radiation_transmitted));
        assert!(lean.ensure_gap_modes(full.gap_modes()));
        assert_eq!(lean.gap_scatter, full.gap_scatter);
        assert_eq!(lean.gap_radiation, full.gap_radiation);
    }
    // The curve against the direct path (every gap mode summed at every
    // iteration) on full solutions: the same fixed points to the drag
    // iteration's tolerance.
    let d = Dynamics { inset: 0.3, ..Dynamics::default() };
    let periods: Vec<f64> = (0..12).map(|i| 2.0 + 1.5 * i as f64).collect();
    let mut s = Solver::new();
    s.interpolation = Interpolation::Exact;
    let c = s.curve(&g, &d, &periods).unwrap();
    let setup = DynamicSetup::new(&g, &d);
    for (p, &t) in c.iter().zip(&periods) {
        let mut f = problem.solve(t);
        f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
        let grid = TetherGrid::new(g.gap(), f.gap_modes());
        let r = respond(&f, &setup, &grid, None);
        assert!(r.converged(), "T = {t}");
        let (x, y) = (p.response.unwrap(), r.surge.norm() / d.amplitude);
        assert!((x - y).abs() <= 1e-8 * y, "T = {t}: {x} vs {y}");
    }
    // The public view holds the full flows.
    let view = s.fluid(&g, &periods).unwrap();
    assert!(view.iter().all(|f| f.gap_modes() == f.wanted_gap_modes(d.inset)));
}

/// A sweep whose tether tables would pass the Solver's 64 MB cache (a tiny
/// inset, ε = 2 mm < 20ℓ/(50 000π): Galerkin's truncated 1200-mode series
/// on a fine ripple grid, 264 128 f64 of tables per period, so 31 periods
/// are the fewest that pass the 8e6-f64 cache) builds each
/// period's tables on the fly and keeps none; its curve equals the same
/// periods solved in short sweeps, whose tables are cached (the tables are
/// the same, so only the rounding of the fixed point may differ: 1e-9).
#[test]
fn long_sweeps_on_fine_grids_build_tables_on_the_fly_with_the_same_curve() {
    let inp = Inputs { inset: 0.002, points: 31.0, ..Inputs::default() };
    let (g, d, periods) = inp.resolve().unwrap();
    let mut long = Solver::new();
    let all = long.curve(&g, &d, &periods).unwrap();
    assert_eq!(long.cached_tether_tables(), 0, "31 periods at ε = 2 mm should pass the table cache");
    // A second call (a dynamics-only change) takes the same path.
    let heavier = Dynamics { mass: d.mass * 1.1, ..d };
    let all_heavier = long.curve(&g, &heavier, &periods).unwrap();
    assert_eq!(long.cached_tether_tables(), 0);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
    let mut worst = 0.0f64;
    for (dyn_, curve) in [(d, &all), (heavier, &all_heavier)] {
        for (chunk, got) in periods.chunks(3).zip(curve.chunks(3)) {
            let mut short = Solver::new();
            let want = short.curve(&g, &dyn_, chunk).unwrap();
            assert_eq!(short.cached_tether_tables(), chunk.len(), "3 periods fit the cache");
            for (a, b) in got.iter().zip(&want) {
                assert!(a.response.is_some() && b.response.is_some(), "T = {} s did not converge", a.period);
                for (x, y) in [(a.response.unwrap(), b.response.unwrap()), (a.reflection.unwrap(), b.reflection.unwrap()), (a.transmission.unwrap(), b.transmission.unwrap()), (a.response_no_drag, b.response_no_drag)] {
                    worst = worst.max(rel(x, y));
                }
            }
        }
    }
    eprintln!("on the fly vs cached tables: worst relative difference {worst:e}");
    assert!(worst <= 1e-9, "on-the-fly tables differ from cached ones by {worst:e}");
}

#[test]
fn under_galerkin_n_is_no_part_of_the_fluid_cache_key_and_under_plain_it_is() {
    // The Galerkin solver does not read N: a curve at another N must hit
    // the fluid cache and give the same numbers as a fresh solve at that N;
    // under plain matching N is the truncation and re-solves every period.
    let (g, d, p) = Inputs::default().resolve().unwrap();
    let mut s = Solver::new();
    s.curve(&g, &d, &p).unwrap();
    let solves = s.fluid_solves;
    let other = tlp_surge::params::Geometry { modes: g.modes + 7, ..g };
    let cached = s.curve(&other, &d, &p).unwrap();
    assert_eq!(s.fluid_solves, solves, "a Galerkin N change solved the fluid problem");
    let fresh = curve(&other, &d, &p).unwrap();
    let worst = cached.iter().zip(&fresh).map(|(a, b)| (a.response.unwrap() - b.response.unwrap()).abs() / b.response.unwrap()).fold(0.0f64, f64::max);
    eprintln!("Galerkin N {} -> {}: cached vs fresh |S|/A differ by {worst:e}", g.modes, other.modes);
    assert!(worst < 1e-12, "{worst:e}");
    let plain = tlp_surge::params::Geometry { method: tlp_surge::params::FluidMethod::Plain, ..g };
    s.curve(&plain, &d, &p).unwrap();
    let before = s.fluid_solves;
    s.curve(&tlp_surge::params::Geometry { modes: plain.modes + 1, ..plain }, &d, &p).unwrap();
    assert_eq!(s.fluid_solves - before, p.len() as u64, "a plain N change re-solves every period");
}
