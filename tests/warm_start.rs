//! The warm-start predictor of the drag iteration (src/warm_start.rs).
use tlp_surge::params::Dynamics;
use tlp_surge::sweep::Solver;
use tlp_surge::warm_start::WarmStart;

/// A smooth stand-in for Rd(mass), quadratic: the Lagrange predictor through
/// three points on one line reproduces it exactly, at any spacing.
fn rd_of(m: f64) -> [f64; 2] {
    [0.01 + 2e-5 * m + 3e-9 * m * m, 0.02 - 1e-6 * m + 5e-10 * m * m]
}

/// A history of converged solves at these masses (the rest the defaults).
fn along_mass(masses: &[f64]) -> WarmStart {
    let mut w = WarmStart::default();
    for &m in masses {
        w.record(&Dynamics { mass: m, ..Dynamics::default() }, rd_of(m), None);
    }
    w
}

fn close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    (0..2).all(|j| (a[j] - b[j]).abs() <= tol * b[j].abs())
}

#[test]
fn three_points_on_a_line_predict_a_quadratic_exactly_at_any_spacing() {
    let d = Dynamics::default();
    for masses in [[900.0, 910.0, 920.0, 930.0], [900.0, 905.0, 930.0, 940.0], [1000.0, 990.0, 960.0, 950.0]] {
        let w = along_mass(&masses[..3]);
        let want = rd_of(masses[3]);
        let got = w.predict(&Dynamics { mass: masses[3], ..d }).unwrap();
        assert!(close(got, want, 1e-12), "{masses:?}: {got:?} vs {want:?}");
        // The last Rd alone (what the iteration would otherwise start from) is worse.
        assert!(!close(rd_of(masses[2]), want, 1e-6));
    }
}

#[test]
fn a_move_off_the_line_starts_from_the_last_rd() {
    let d = Dynamics::default();
    let w = along_mass(&[900.0, 910.0, 920.0]);
    // Another slider: the history is not on the new line.
    let other = Dynamics { mass: 920.0, amplitude: d.amplitude * 1.1, ..d };
    assert_eq!(w.predict(&other), Some(rd_of(920.0)));
    // Two sliders in a fixed ratio are one line.
    let mut w = WarmStart::default();
    for k in 0..3 {
        let s = k as f64;
        w.record(&Dynamics { mass: 900.0 + 10.0 * s, cd: d.cd + 0.01 * s, ..d }, rd_of(900.0 + 10.0 * s), None);
    }
    let got = w.predict(&Dynamics { mass: 930.0, cd: d.cd + 0.03, ..d }).unwrap();
    assert!(close(got, rd_of(930.0), 1e-12), "{got:?}");
    // The same inputs again: the last Rd.
    assert_eq!(w.predict(&Dynamics { mass: 920.0, cd: d.cd + 0.02, ..d }), Some(rd_of(920.0)));
}

#[test]
fn far_extrapolation_from_close_history_drops_to_a_lower_degree() {
    let d = Dynamics::default();
    let w = along_mass(&[900.0, 900.1, 900.2]);
    // 100 steps beyond: quadratic weights sum to ~2e4 and linear to ~2e3 (> 8),
    // so the last Rd is used.
    assert_eq!(w.predict(&Dynamics { mass: 910.2, ..d }), Some(rd_of(900.2)));
    // One step beyond: the quadratic (Σ|w| = 7).
    let got = w.predict(&Dynamics { mass: 900.3, ..d }).unwrap();
    assert!(close(got, rd_of(900.3), 1e-10), "{got:?}");
    assert_eq!(WarmStart::default().predict(&d), None);
}

#[test]
fn a_steady_slider_drag_converges_every_curve_in_fewer_evaluations() {
    use tlp_surge::params::{period_range, FluidMethod, Geometry};
    // The mass slider dragged in steps of 1 % on a 200-period curve (plain
    // N = 15 and the converged default): every curve equals a cold solve of
    // the same inputs, and after three steps (a full history) the warm
    // iteration needs at most 2.5 map evaluations per period on average
    // (the linear predictor without the Jacobian needed 3.55 at these steps,
    // examples/dyn_profile.rs; two is the least any certified start needs).
    let periods = period_range(2.0, 20.0, 200).unwrap();
    for g in [Geometry { modes: 15, method: FluidMethod::Plain, ..Geometry::default() }, Geometry::default()] {
        let d = Dynamics::default();
        let mut s = Solver::new();
        s.curve(&g, &d, &periods).unwrap();
        let mut late = Vec::new();
        for k in 1..=8 {
            let dk = Dynamics { mass: d.mass * (1.0 + 0.01 * k as f64), ..d };
            let warm = s.curve(&g, &dk, &periods).unwrap();
            let evals: usize = s.last_responses().iter().map(|p| p.iterations).sum();
            if k > 3 {
                late.push(evals as f64 / periods.len() as f64);
            }
            if k % 4 == 0 {
                let cold = Solver::new().curve(&g, &dk, &periods).unwrap();
                for (a, b) in warm.iter().zip(&cold) {
                    assert_eq!(a.status, "converged");
                    let (x, y) = (a.response.unwrap(), b.response.unwrap());
                    assert!((x - y).abs() <= 1e-10 * y, "{:?} T={}: {x} vs {y}", g.method, a.period);
                }
            }
        }
        let mean = late.iter().sum::<f64>() / late.len() as f64;
        assert!(mean <= 2.5, "{:?}: {mean} evaluations per period ({late:?})", g.method);
    }
}
