//! Timing report (not a test): the base case's drag iteration on the
//! Solver's tether grid against the inset-blind ripple grid, and how far the
//! answers moved. `cargo run --release --example grid_cost`.
use tlp_surge::inputs::Inputs;
use std::f64::consts::PI;
use tlp_surge::fluid::FluidSolution;
use tlp_surge::platform::DynamicSetup;
use tlp_surge::tether::TetherGrid;

/// Cost of the base case's drag iteration on the Solver's grid against
/// the inset-blind one (230 gap modes, `TetherGrid::new`, 488 nodes), both in
/// this process, alternating, over a 200-period sweep 2–20 s: the prepared
/// tables are built outside the timing (a dynamics-only change). Prints
/// nodes, evaluations and the timed ratio; asserts nothing (a measurement). Also prints how far the base case's answers
/// moved (|S|/A, Rd) between the two.
fn main() {
    use tlp_surge::platform::{respond_with, PreparedTethers, Reuse};
    let (g, d, _) = Inputs::default().resolve().unwrap();
    let periods: Vec<f64> = (0..200).map(|i| 2.0 + 18.0 * i as f64 / 199.0).collect();
    let mut solver = tlp_surge::sweep::Solver::new();
    let fluid = solver.fluid(&g, &periods).unwrap().to_vec();
    let setup = DynamicSetup::new(&g, &d);
    let l = g.gap();
    let old_modes = (4.0 * l / (PI * d.inset)).ceil() as usize;
    let grid_old = TetherGrid::new(l, old_modes);
    let grid_new = TetherGrid::for_inset(l, fluid[0].gap_modes(), d.inset);
    let old: Vec<(FluidSolution, PreparedTethers)> = fluid
        .iter()
        .map(|f| {
            let mut fm = f.clone();
            fm.ensure_gap_modes(old_modes);
            let t = PreparedTethers::new(&fm, d.inset, &grid_old);
            (fm, t)
        })
        .collect();
    let new: Vec<PreparedTethers> = fluid.iter().map(|f| PreparedTethers::new(f, d.inset, &grid_new)).collect();
    let run_old = || -> (f64, usize, Vec<tlp_surge::platform::PointResponse>) {
        let t0 = std::time::Instant::now();
        let out: Vec<_> = old.iter().map(|(f, t)| respond_with(f, &setup, &grid_old, Reuse { tables: Some(t), ..Reuse::default() })).collect();
        (t0.elapsed().as_secs_f64(), out.iter().map(|p| p.iterations).sum(), out)
    };
    let run_new = || -> (f64, usize, Vec<tlp_surge::platform::PointResponse>) {
        let t0 = std::time::Instant::now();
        let out: Vec<_> = fluid.iter().zip(&new).map(|(f, t)| respond_with(f, &setup, &grid_new, Reuse { tables: Some(t), ..Reuse::default() })).collect();
        (t0.elapsed().as_secs_f64(), out.iter().map(|p| p.iterations).sum(), out)
    };
    let mut ratios = Vec::new();
    let (mut t_old, mut t_new) = (Vec::new(), Vec::new());
    let mut last = None;
    for _ in 0..7 {
        let (a, ea, pa) = run_old();
        let (b, eb, pb) = run_new();
        ratios.push(b / a);
        t_old.push(a);
        t_new.push(b);
        last = Some((ea, eb, pa, pb));
    }
    ratios.sort_by(f64::total_cmp);
    t_old.sort_by(f64::total_cmp);
    t_new.sort_by(f64::total_cmp);
    let (ea, eb, pa, pb) = last.unwrap();
    let refined = |grid: &TetherGrid, ps: &[tlp_surge::platform::PointResponse], fs: &dyn Fn(usize) -> FluidSolution| {
        ps.iter().enumerate().filter(|(i, p)| tlp_surge::platform::layer_grid(&fs(*i), &setup, grid, p.rd).is_some()).count()
    };
    eprintln!(
        "inset-blind grid: {old_modes} modes, {} nodes, {ea} evaluations, median {:.1} ms (layer-refined points {})",
        grid_old.len(),
        1e3 * t_old[3],
        refined(&grid_old, &pa, &|i| old[i].0.clone())
    );
    eprintln!(
        "this grid:   {} modes, {} nodes, {eb} evaluations, median {:.1} ms (layer-refined points {})",
        grid_new.modes,
        grid_new.len(),
        1e3 * t_new[3],
        refined(&grid_new, &pb, &|i| fluid[i].clone())
    );
    eprintln!("time ratio this/main: median {:.3} (min {:.3}, max {:.3}, 7 alternating runs)", ratios[3], ratios[0], ratios[6]);
    let (mut ds, mut dr) = (0.0f64, 0.0f64);
    for (a, b) in pa.iter().zip(&pb) {
        ds = ds.max((b.surge.norm() - a.surge.norm()).abs() / a.surge.norm());
        dr = dr.max((0..2).map(|j| ((b.rd[j] - a.rd[j]) / a.rd[j]).abs()).fold(0.0, f64::max));
    }
    eprintln!("answers moved (this vs the inset-blind modes and grid, base case, 200 periods): |S|/A by at most {ds:.2e} relative, Rd by at most {dr:.2e}");
}
