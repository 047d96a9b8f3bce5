//! What each stage of the drag fixed point earns (src/fixed_point.rs):
//! map evaluations per period with every stage on and with each switched
//! off alone, over (1) a steady mass-slider drag on the 200-period base-case
//! curve (warm starts and carried Jacobians, as the Solver runs them),
//! (2) cold solves of the regression set of extreme inputs and (3) of the
//! points the ray search was built for. A stage off that leaves points
//! unconverged is counted in `failed`.
//! `cargo run --profile ci --example fixed_point_stages [VARIANT...]`
//! (variants by their number 0-4, all by default).
#[path = "../tests/common/regression.rs"]
mod regression;

use tlp_surge::fluid::FluidSolution;
use tlp_surge::params::{period_range, Dynamics, Geometry};
use tlp_surge::platform::{respond_with, DynamicSetup, PreparedTethers, Reuse, Stages};
use tlp_surge::sweep::Solver;
use tlp_surge::tether::TetherGrid;
use tlp_surge::warm_start::WarmStart;

/// (evaluations per period, points not converged).
type Tally = (f64, usize);

fn slider_drag(fluid: &[FluidSolution], g: &Geometry, stages: Stages) -> Tally {
    let d0 = Dynamics::default();
    let modes = fluid[0].gap_modes();
    let grid = TetherGrid::for_inset(g.gap(), modes, d0.inset);
    let tables: Vec<PreparedTethers> = fluid.iter().map(|f| PreparedTethers::new(f, d0.inset, &grid)).collect();
    let mut warm = vec![WarmStart::default(); fluid.len()];
    let (mut evals, mut failed, mut n) = (0usize, 0usize, 0usize);
    for step in 0..40 {
        let d = Dynamics { mass: 900.0 + step as f64, ..d0 };
        let setup = DynamicSetup::new(g, &d);
        for (i, f) in fluid.iter().enumerate() {
            let p = respond_with(f, &setup, &grid, Reuse { tables: Some(&tables[i]), modes: Some(modes), start: warm[i].predict(&d), jacobian: warm[i].jacobian, stages });
            if p.converged() {
                warm[i].record(&d, p.rd, p.jacobian);
            } else {
                failed += 1;
            }
            // The first curve is the cold start of the drag.
            if step > 0 {
                evals += p.iterations;
                n += 1;
            }
        }
    }
    (evals as f64 / n as f64, failed)
}

fn cold(points: &[(Geometry, Dynamics, FluidSolution)], stages: Stages) -> Tally {
    let (mut evals, mut failed) = (0usize, 0usize);
    for (g, d, f) in points {
        let setup = DynamicSetup::new(g, d);
        let grid = TetherGrid::for_inset(g.gap(), f.gap_modes(), d.inset);
        let p = respond_with(f, &setup, &grid, Reuse { stages, ..Reuse::default() });
        evals += p.iterations;
        if !p.converged() && p.status.as_str() != "tether_resonance" {
            failed += 1;
        }
    }
    (evals as f64 / points.len() as f64, failed)
}

fn solved(set: Vec<(Geometry, Dynamics, f64)>) -> Vec<(Geometry, Dynamics, FluidSolution)> {
    set.into_iter()
        .map(|(g, d, t)| {
            let mut f = Solver::new().fluid(&g, &[t]).unwrap()[0].clone();
            f.ensure_gap_modes(f.wanted_gap_modes(d.inset));
            (g, d, f)
        })
        .collect()
}

fn main() {
    let g = Geometry::default();
    let periods = period_range(2.0, 20.0, 200).unwrap();
    let mut base = Solver::new().fluid(&g, &periods).unwrap().to_vec();
    for f in base.iter_mut() {
        f.ensure_gap_modes(f.wanted_gap_modes(Dynamics::default().inset));
    }
    let extreme = solved(regression::regression_set());
    let ray = solved(regression::ray_cases());
    let all = Stages::default();
    let variants = [
        ("all stages", all),
        ("no quasi-Newton (1)", Stages { secant: false, ..all }),
        ("no Anderson (2)", Stages { anderson: false, ..all }),
        ("no Newton (3)", Stages { newton: false, ..all }),
        ("no ray search (4)", Stages { ray: false, ..all }),
    ];
    println!("| stages | slider drag: evals/period (failed) | {} extreme points, cold | {} ray points, cold |", extreme.len(), ray.len());
    println!("|---|---|---|---|");
    let chosen: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    for (k, (name, stages)) in variants.into_iter().enumerate() {
        if !chosen.is_empty() && !chosen.contains(&k) {
            continue;
        }
        let s = slider_drag(&base, &g, stages);
        let e = cold(&extreme, stages);
        let r = cold(&ray, stages);
        println!("| {name} | {:.2} ({}) | {:.2} ({}) | {:.1} ({}) |", s.0, s.1, e.0, e.1, r.0, r.1);
    }
}
