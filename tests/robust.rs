//! Robustness of the drag fixed point (src/platform.rs) far from the base
//! case: a published-range example that a plain relaxed iteration gives up on, and a
//! regression set of extreme but valid inputs drawn with a fixed seed, all of
//! which must converge. The fixed point is checked against an independent
//! relaxed iteration on the direct path (halving its relaxation when the step
//! grows), and as a fixed point of the map itself.
use tlp_surge::fluid::{self, FluidSolution};
use tlp_surge::inputs::Inputs;
use tlp_surge::params::{Dynamics, Geometry};
use tlp_surge::platform::*;
use tlp_surge::sweep::Solver;
use tlp_surge::tether::TetherGrid;
#[path = "common/regression.rs"]
mod regression;
use regression::{extreme_inputs, ray_inputs, slow_relaxation_inputs, vary_dynamics, Draw};

/// The Lorentz map Rd → G(Rd) on the direct path, written out from the
/// public pieces (coupled solution at fixed Rd, Lorentz integral with every
/// cos(λ_m s) from libm at every node).
fn lorentz_map(f: &FluidSolution, setup: &DynamicSetup, flow: &TetherFlow, grid: &TetherGrid, rd: [f64; 2]) -> [f64; 2] {
    let c = coupled_at(f, setup, flow, rd).expect("no resonance at Rd > 0");
    [0, 1].map(|j| c.strings[j].lorentz_rd_direct(setup.dynamics.cd, grid, &c.flow[j], &c.deflections[j]))
}

/// The same map with the full mode sum on the grid's cos(λ_m s) table
/// (`StringResponse::lorentz_rd`: every gap mode summed exactly, none of the
/// tail expansion of the solver's prepared tables); equals [`lorentz_map`]
/// to rounding (tests/tether.rs), at a fraction of its cost.
fn lorentz_map_tabulated(f: &FluidSolution, setup: &DynamicSetup, flow: &TetherFlow, grid: &TetherGrid, rd: [f64; 2]) -> [f64; 2] {
    let c = coupled_at(f, setup, flow, rd).expect("no resonance at Rd > 0");
    [0, 1].map(|j| c.strings[j].lorentz_rd(setup.dynamics.cd, grid, &c.flow[j], &c.deflections[j]))
}

/// Plain relaxed iteration from `start`, relaxation halved whenever the step
/// grows; returns (Rd, steps) or None after 20000 steps.
fn relaxed(f: &FluidSolution, setup: &DynamicSetup, grid: &TetherGrid, start: [f64; 2]) -> Option<([f64; 2], usize)> {
    let flow = TetherFlow::new(f, setup);
    let mut x = start;
    let mut w = 1.0;
    let mut last_step = f64::INFINITY;
    for it in 1..20_000 {
        let g = lorentz_map(f, setup, &flow, grid, x);
        let step = (g[0] - x[0]).abs().max((g[1] - x[1]).abs());
        if step <= 1e-14 * g[0].abs().max(g[1].abs()) {
            return Some((g, it));
        }
        if step > last_step {
            w *= 0.5;
        }
        last_step = step;
        x = [(x[0] + w * (g[0] - x[0])).max(0.0), (x[1] + w * (g[1] - x[1])).max(0.0)];
    }
    None
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn slow_relaxation_example() -> (Geometry, Dynamics) {
    let inp = slow_relaxation_inputs();
    let g = inp.geometry().unwrap();
    let d = inp.dynamics(&g).unwrap();
    (g, d)
}

#[test]
fn slow_relaxation_example_converges_and_matches_a_relaxed_iteration() {
    let (g, d) = slow_relaxation_example();
    let t = 6.5463;
    let points = Solver::new().curve(&g, &d, &[t]).unwrap();
    let p = &points[0];
    assert_eq!(p.status, "converged", "{p:?}");
    assert!(p.residual.unwrap() <= RD_TOLERANCE);
    let f = fluid::solve(&g, t);
    let setup = DynamicSetup::new(&g, &d);
    let base = TetherGrid::new(g.gap(), f.gap_modes());
    let direct = respond(&f, &setup, &base, None);
    // The end layers (|a| ≈ 3/m on a 406 m tether) need the refined grid.
    let grid = layer_grid(&f, &setup, &base, direct.rd).expect("the default grid does not resolve the end layers");
    assert!(layer_grid(&f, &setup, &grid, direct.rd).is_none());
    // Independent: the relaxed iteration on the direct path, from the no-drag start.
    let start = no_drag_start(&f, &setup, &grid).expect("damped string");
    let (rd, _) = relaxed(&f, &setup, &grid, start).expect("relaxed iteration converges");
    // The relaxed iteration, run long enough, gives |S|/A = 7.1602, Rd ≈ 0.465 m.
    assert!((p.response.unwrap() - 7.1602).abs() < 1e-4, "|S|/A = {:?}", p.response);
    assert!(direct.converged());
    for j in 0..2 {
        assert!(rel(direct.rd[j], rd[j]) < 1e-9, "Rd{j}: {} vs relaxed {}", direct.rd[j], rd[j]);
        assert!(rel(p.rd1.unwrap().max(p.rd2.unwrap()), rd[0].max(rd[1])) < 1e-9, "curve Rd vs relaxed");
    }
    // From a cold Rd = 0 and from a far warm start it lands on the same point.
    for start in [[0.0, 0.0], [50.0, 1e-6]] {
        let q = respond(&f, &setup, &grid, Some(start));
        assert!(q.converged(), "from {start:?}: {:?}", q.status);
        assert!(rel(q.rd[0], rd[0]) < 1e-9 && rel(q.rd[1], rd[1]) < 1e-9, "from {start:?}");
    }
}

#[test]
fn extreme_inputs_all_converge() {
    let mut solver = Solver::new();
    let mut worst = 0.0f64;
    for inp in extreme_inputs(9, 300, "plain", 3) {
        let (g, d, p) = inp.resolve().unwrap();
        for c in solver.curve(&g, &d, &p).unwrap() {
            if c.status == "tether_resonance" {
                assert!(d.damping == 0.0, "resonance only without structural damping: {inp:?}");
                continue;
            }
            assert_eq!(c.status, "converged", "T = {} s: {c:?}\n{inp:?}", c.period);
            worst = worst.max(c.iterations as f64);
        }
    }
    eprintln!("most map evaluations at one point: {worst}");
}


/// How often the scale test evaluates the fixed point's map with libm's
/// cos at every node and mode ([`lorentz_map`]) besides the tabulated full
/// sum ([`lorentz_map_tabulated`]) that every point gets: one point in
/// `DIRECT_EVERY`, and every point of the other tests.
const DIRECT_EVERY: usize = 8;

/// The check grid of [`check_point`]: the Solver's rule
/// (`TetherGrid::for_inset`) for the last gap-mode count and inset,
/// rebuilt only when those change.
#[derive(Default)]
struct CheckGrid {
    base: Option<TetherGrid>,
    /// Seconds spent in grid building, layer refinement, the tabulated map,
    /// the libm map (the scale test prints them).
    seconds: [f64; 4],
}

/// One point's checks; returns a description of the first violation.
/// `direct`: also the libm map ([`lorentz_map`]), to the same 1e-10.
fn check_point(g: &Geometry, d: &Dynamics, f: &FluidSolution, p: &PointResponse, grids: &mut CheckGrid, direct: bool) -> Result<(), String> {
    let a = d.amplitude;
    let (r0, t0) = (p.reflected_no_drag.norm() / a, p.transmitted_no_drag.norm() / a);
    let finite = [r0, t0, p.surge_no_drag.norm()].iter().all(|v| v.is_finite());
    if !finite {
        return Err(format!("non-finite no-drag values: R {r0} T {t0} S {}", p.surge_no_drag));
    }
    if (r0 * r0 + t0 * t0 - 1.0).abs() > 1e-8 {
        return Err(format!("R² + T² = {} without drag", r0 * r0 + t0 * t0));
    }
    if p.status == DragOutcome::TetherResonance && d.damping == 0.0 {
        return Ok(());
    }
    if !p.converged() {
        return Err(format!("drag iteration {:?} after {} evaluations", p.status, p.iterations));
    }
    let vals = [p.surge.re, p.surge.im, p.reflected.re, p.reflected.im, p.transmitted.re, p.transmitted.im, p.rd[0], p.rd[1], p.wave_force.re, p.wave_force.im];
    if !vals.iter().all(|v| v.is_finite()) {
        return Err(format!("non-finite drag values {vals:?}"));
    }
    // Energy: 1 - R² - T² = P_abs / P_inc, P_abs = ½ Re[F_w conj(-iσS)], P_inc = ½ ρ g A² c_g.
    let lhs = 1.0 - (p.reflected.norm() / a).powi(2) - (p.transmitted.norm() / a).powi(2);
    let vel = tlp_surge::Complex64::new(0.0, -p.omega) * p.surge;
    let pabs = 0.5 * (p.wave_force * vel.conj()).re;
    let pinc = 0.5 * d.water_density * g.gravity * a * a * f.group_velocity;
    if (lhs - pabs / pinc).abs() > 1e-10 {
        return Err(format!("energy with drag: 1 - R² - T² = {lhs} vs P_abs/P_inc = {}", pabs / pinc));
    }
    // Rd is a fixed point of the map (all gap modes summed, the solver's grid).
    let setup = DynamicSetup::new(g, d);
    let clock = std::time::Instant::now();
    if !grids.base.as_ref().is_some_and(|q| q.fits(g.gap(), f.gap_modes(), d.inset)) {
        grids.base = Some(TetherGrid::for_inset(g.gap(), f.gap_modes(), d.inset));
    }
    let base = grids.base.as_ref().unwrap();
    let t1 = clock.elapsed().as_secs_f64();
    let refined = layer_grid(f, &setup, base, p.rd);
    let grid = refined.as_ref().unwrap_or(base);
    let t2 = clock.elapsed().as_secs_f64();
    let flow = TetherFlow::new(f, &setup);
    let mut maps = vec![("tabulated", lorentz_map_tabulated(f, &setup, &flow, grid, p.rd))];
    let t3 = clock.elapsed().as_secs_f64();
    if direct {
        maps.push(("libm", lorentz_map(f, &setup, &flow, grid, p.rd)));
    }
    let t4 = clock.elapsed().as_secs_f64();
    for (s, t) in grids.seconds.iter_mut().zip([t1, t2 - t1, t3 - t2, t4 - t3]) {
        *s += t;
    }
    for (name, image) in maps {
        let scale = image[0].abs().max(image[1].abs());
        let res = (image[0] - p.rd[0]).abs().max((image[1] - p.rd[1]).abs()) / scale;
        if res.is_nan() || res > 1e-10 {
            return Err(format!("Rd {:?} maps to {image:?} ({name} map): relative residual {res}", p.rd));
        }
    }
    Ok(())
}

/// CPU seconds (user + system) of this process so far, from /proc/self/stat
/// (Linux; None elsewhere): the scale test's cost on a shared machine.
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are the
    // 14th and 15th fields of the line, in clock ticks (100 per second).
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// 10⁴ random valid inputs over the extreme ranges, half plain matching (two
/// periods each) and half Galerkin (one period each): every point finite,
/// energy-conserving without drag (1e-8), energy-consistent with drag
/// (1e-10), Rd a fixed point to 1e-10, and every point converged. Slow (run by `./build.sh test`); the count can
/// be lowered with TLP_PROPERTY_CASES for a quick look.
#[test]
#[ignore]
fn ten_thousand_extreme_inputs_hold_the_physics() {
    let cases: usize = std::env::var("TLP_PROPERTY_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(10_000);
    let mut failures = Vec::new();
    // Plain matching: every input a new geometry. Galerkin (whose per-geometry
    // set-up dominates): 1 geometry in 100, each with 100 dynamic inputs.
    let mut not_converged = Vec::new();
    let mut points_checked = 0usize;
    for (method, seed, per_geometry, periods) in [("plain", 101u64, 1usize, 2usize), ("galerkin", 202, 100, 1)] {
        let started = std::time::Instant::now();
        let cpu_started = process_cpu_seconds();
        let mut r = Draw(seed + 1);
        let mut inputs = Vec::new();
        for base in extreme_inputs(seed, (cases / 2).div_ceil(per_geometry), method, periods) {
            let mut group = vec![base.clone()];
            while group.len() < per_geometry {
                if let Some(v) = vary_dynamics(&base, &mut r) {
                    group.push(v);
                }
            }
            // The inputs of one geometry in the order of their insets, so the
            // Solver builds each inset's tether tables once (every input is
            // still a dynamics change from the one before, warm-started).
            group.sort_by(|a, b| a.inset.total_cmp(&b.inset));
            inputs.extend(group);
        }
        inputs.truncate(cases / 2);
        // Shared over the machine's cores: each thread takes the next whole
        // geometry (its `per_geometry` inputs) from a common counter, so a
        // thread that drew cheap geometries does not sit idle while another
        // works through expensive ones. Each thread keeps one Solver and
        // grid, and the inputs of a geometry run in order on one thread, so
        // the per-geometry caches are reused as in one sequential pass: the
        // same inputs and checks. The libm map runs at every
        // `DIRECT_EVERY`-th point by its place in the input list, whichever
        // thread solves it.
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 8);
        let groups: Vec<(usize, &[Inputs])> = inputs.chunks(per_geometry).enumerate().map(|(k, c)| (k * per_geometry, c)).collect();
        let next = std::sync::atomic::AtomicUsize::new(0);
        let parts: Vec<_> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..threads)
                .map(|_| {
                    let (groups, next) = (&groups, &next);
                    scope.spawn(move || {
                        let mut solver = Solver::new();
                        let (mut failures, mut not_converged, mut points_checked, mut in_check) = (Vec::new(), Vec::new(), 0usize, 0.0);
                        let mut grid = CheckGrid::default();
                        while let Some(&(first, group)) = groups.get(next.fetch_add(1, std::sync::atomic::Ordering::Relaxed)) {
                            for (j, inp) in group.iter().enumerate() {
                                let (g, d, periods) = inp.resolve().unwrap();
                                let points = solver.curve(&g, &d, &periods).unwrap();
                                let t0 = std::time::Instant::now();
                                assert_eq!(points.len(), periods.len());
                                let responses = solver.last_responses().to_vec();
                                let fluid = solver.fluid(&g, &periods).unwrap().to_vec();
                                for (k, (f, p)) in fluid.iter().zip(&responses).enumerate() {
                                    points_checked += 1;
                                    if let DragOutcome::NotConverged { residual } = p.status {
                                        not_converged.push(format!("{method} T = {} s: residual {residual:e} after {} evaluations\n  {inp:?}", p.period, p.iterations));
                                        continue;
                                    }
                                    let place = (first + j) * periods.len() + k;
                                    if let Err(e) = check_point(&g, &d, f, p, &mut grid, place % DIRECT_EVERY == 0) {
                                        failures.push(format!("{method} T = {} s: {e}\n  {inp:?}", p.period));
                                    }
                                }
                                in_check += t0.elapsed().as_secs_f64();
                            }
                        }
                        (failures, not_converged, points_checked, in_check, grid.seconds)
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().expect("a scale-test thread panicked")).collect()
        });
        let mut in_check = 0.0;
        let mut check_parts = [0.0; 4];
        for (f, n, c, t, parts) in parts {
            for (a, b) in check_parts.iter_mut().zip(parts) {
                *a += b;
            }
            failures.extend(f);
            not_converged.extend(n);
            points_checked += c;
            in_check += t;
        }
        let cpu = match (cpu_started, process_cpu_seconds()) {
            (Some(a), Some(b)) => format!(", {:.1} s CPU", b - a),
            _ => String::new(),
        };
        eprintln!("{method}: {} inputs in {:.1} s wall{cpu} ({in_check:.1} s wall in the checks, summed over the threads: grids {:.1} s, layer refinement {:.1} s, tabulated map {:.1} s, libm map {:.1} s)", inputs.len(), started.elapsed().as_secs_f64(), check_parts[0], check_parts[1], check_parts[2], check_parts[3]);
    }
    let shown: Vec<&String> = failures.iter().take(8).collect();
    assert!(failures.is_empty(), "{} of {points_checked} points fail:\n{shown:#?}", failures.len());
    // Every point converged (without the ray search of fixed_point::solve,
    // 7 of 15 000 at these seeds are not: the fixed point on the flank of a
    // sharp damped string resonance).
    eprintln!("{} of {points_checked} points not converged", not_converged.len());
    assert!(not_converged.is_empty(), "{} of {points_checked} points not converged:\n{not_converged:#?}", not_converged.len());
}

/// The points the scale test (`ten_thousand_extreme_inputs_hold_the_physics`)
/// leaves `not_converged` (7 of 15 000 with the ripple-resolving grid)
/// without the ray search of `fixed_point::solve`: tiny half-widths and insets, the
/// fixed point on the flank of a sharp damped string resonance, far from
/// where the 2-D iteration stalled (a scan of the map along Rd1 = Rd2 shows
/// the sign change at 0.045 m where it stalled at 0.016 m; at 22-40 m where
/// it stalled at 0.6-2.5 m). Each must converge and pass the scale test's
/// checks (energy with drag to 1e-10, Rd a fixed point of the direct map to
/// 1e-10). Continuation in Cd from a converged small-Cd start was tried
/// first and converged none of them.
#[test]
fn stalled_points_converge_by_the_ray_search() {
    let cases = ray_inputs();
    let mut failures = Vec::new();
    for (t, inp) in cases {
        let inp = Inputs { periods: Some(vec![t]), ..inp };
        let (g, d, periods) = inp.resolve().unwrap();
        let mut solver = Solver::new();
        solver.curve(&g, &d, &periods).unwrap();
        let p = solver.last_responses()[0].clone();
        let f = solver.fluid(&g, &periods).unwrap()[0].clone();
        eprintln!("T = {t} s: {:?} after {} evaluations, Rd {:?}", p.status, p.iterations, p.rd);
        if let Err(e) = check_point(&g, &d, &f, &p, &mut CheckGrid::default(), true) {
            failures.push(format!("T = {t} s: {e}\n  {inp:?}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The Lorentz map at `rd` with an independent dense quadrature: 20-point
/// Gauss–Legendre on panels graded geometrically (ratio 1.1) from both ends
/// down to 0.02/|a|, at most ℓ/400 and 0.5/λ_max long, and 0.5/|a| where the
/// string solution oscillates along the tether (Re a < 0.3 |a|); V summed
/// mode by mode with `deflection_at` at every node.
fn dense_map(f: &FluidSolution, setup: &DynamicSetup, rd: [f64; 2]) -> [f64; 2] {
    let flow = TetherFlow::new(f, setup);
    let c = coupled_at(f, setup, &flow, rd).unwrap();
    let l = setup.geometry.gap();
    let (gx, gw) = tlp_surge::tether::gauss_legendre(20);
    [0, 1].map(|j| {
        let st = &c.strings[j];
        let na = st.a.norm().max(1e-300);
        let nm = c.flow[j].len();
        let lam_max = tlp_surge::waves::gap_wavenumber(nm.saturating_sub(1), l).max(1e-300);
        let mut hmax = (l / 400.0).min(0.5 / lam_max);
        if st.a.re < 0.3 * na {
            hmax = hmax.min(0.5 / na);
        }
        let hmin = (0.02 / na).min(hmax);
        // Panel edges from s = 0 to ℓ/2 mirrored to the top.
        let mut edges = vec![0.0];
        let mut s = 0.0;
        while s < 0.5 * l {
            let h = (0.1 * s).clamp(hmin, hmax);
            s = (s + h).min(0.5 * l);
            edges.push(s);
        }
        let half: Vec<f64> = edges.clone();
        for &e in half.iter().rev().skip(1) {
            edges.push(l - e);
        }
        let (mut cube, mut square) = (0.0, 0.0);
        let iw = tlp_surge::Complex64::new(0.0, f.omega);
        for w in edges.windows(2) {
            let (s0, s1) = (w[0], w[1]);
            for (x, wt) in gx.iter().zip(&gw) {
                let s = 0.5 * (s0 + s1) + 0.5 * (s1 - s0) * x;
                let mut u = tlp_surge::Complex64::new(0.0, 0.0);
                for (m, um) in c.flow[j].iter().enumerate() {
                    u += um * (tlp_surge::waves::gap_wavenumber(m, l) * s).cos();
                }
                let v = u + iw * st.deflection_at(&c.deflections[j], s);
                let v2 = v.norm_sqr();
                square += 0.5 * (s1 - s0) * wt * v2;
                cube += 0.5 * (s1 - s0) * wt * v2 * v2.sqrt();
            }
        }
        4.0 * setup.dynamics.cd / (3.0 * std::f64::consts::PI * f.omega) * cube / square
    })
}

/// The Solver's Rd (its own grid, `TetherGrid::for_inset` refined for the
/// end layers, and its own tables) is a fixed point of the dense-quadrature
/// map where the strings have thin end layers: the relaxed-iteration example (|a| ≈ 3/m
/// on a 406 m tether, which the unrefined grid does not resolve) and stiff,
/// long or heavily damped tethers under the base case's flow. Every point
/// must converge and be compared (19 points); the tolerance is about 2-3x the
/// measured worst residual (printed).
#[test]
fn rd_matches_a_dense_quadrature_reference() {
    let (g, d) = slow_relaxation_example();
    let mut cases: Vec<(Geometry, Dynamics, Vec<f64>)> = vec![(g, d, vec![0.5, 6.5463, 30.0])];
    // Stiff, long or heavily damped strings (thin end layers) under the base
    // case's smooth gap flow (N = 15, inset 0.1 m from a 4 m half-width).
    for (depth, damping, diameter, cd) in [(3000.0, 1e4, 0.5, 5.0), (400.0, 7000.0, 0.4, 4.0), (20.0, 1e4, 1.0, 10.0), (1000.0, 0.0, 0.05, 1.0)] {
        let inp = Inputs { method: "plain".into(), modes: 15.0, depth, damping, diameter, cd, ..Inputs::default() };
        let (g, d, _) = inp.resolve().unwrap();
        cases.push((g, d, vec![2.0, 6.0, 12.0, 20.0]));
    }
    let expected: usize = cases.iter().map(|c| c.2.len()).sum();
    let mut worst = (0.0f64, String::new());
    let mut compared = 0usize;
    let mut failures = Vec::new();
    for (g, d, periods) in &cases {
        assert!(d.cd > 0.0, "every case has drag");
        let setup = DynamicSetup::new(g, d);
        let mut solver = Solver::new();
        solver.curve(g, d, periods).unwrap();
        let responses = solver.last_responses().to_vec();
        let fluid = solver.fluid(g, periods).unwrap().to_vec();
        assert_eq!(responses.len(), periods.len());
        for (f, p) in fluid.iter().zip(&responses) {
            if !p.converged() {
                failures.push(format!("T = {}: {:?} ({g:?} {d:?})", p.period, p.status));
                continue;
            }
            compared += 1;
            let image = dense_map(f, &setup, p.rd);
            let res = (image[0] - p.rd[0]).abs().max((image[1] - p.rd[1]).abs()) / image[0].abs().max(image[1].abs());
            eprintln!("h = {:<7} C = {:<6} D = {:<5} Cd = {:<7.4} T = {:<7.4}: relative residual {res:.2e}", g.depth, d.damping, d.diameter, d.cd, p.period);
            if res.is_nan() || res > worst.0 {
                let a: Vec<_> = p.rd.iter().map(|&r| tlp_surge::tether::StringResponse::new(&setup.tether, f.omega, r, 0).unwrap().a).collect();
                worst = (if res.is_nan() { f64::INFINITY } else { res }, format!("T = {}: Rd {:?} dense image {image:?}; a = {a:?}; {g:?} {d:?}", p.period, p.rd));
            }
        }
    }
    eprintln!("{compared} of {expected} points compared; largest relative residual against the dense map: {:.2e}", worst.0);
    assert!(failures.is_empty(), "points not converged: {failures:#?}");
    assert_eq!(compared, expected, "every point is compared");
    // Measured worst 1.25e-12 (the relaxed-iteration example at T = 6.5463 s; the
    // inset-blind `TetherGrid::new` gives 2.4e-7 there).
    assert!(worst.0 < 3e-12, "{}", worst.1);
}
