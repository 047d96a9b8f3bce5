//! The fixed-seed input sets of the drag fixed point and the quadrature,
//! shared by tests/robust.rs, tests/fixed_point.rs, tests/platform.rs,
//! tests/quadrature.rs and examples/fixed_point_stages.rs: one generator of
//! extreme but valid inputs (`extreme_inputs`, `vary_dynamics`), the
//! published-range example a plain relaxed iteration gives up on
//! (`slow_relaxation_inputs`), the points the ray search was built for
//! (`ray_inputs`), the regression set built from them with the heavy-damping
//! cases of tests/platform.rs, and the case list of tests/quadrature.rs.
// Each includer uses a part of the sets.
#![allow(dead_code)]
use tlp_surge::inputs::Inputs;
use tlp_surge::params::{Dynamics, Geometry};

/// Name of the quadrature case past the mode table (tests/quadrature.rs
/// asserts that its grid is).
pub const PAST_THE_TABLE: &str = "N = 1205, ε = 1e-3 b (past the table)";

/// splitmix64: a fixed-seed generator for reproducible draws.
pub struct Draw(pub u64);
impl Draw {
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn log(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp()
    }
}

const MATERIALS: [&str; 3] = ["nylon", "polyethylene", "gfrp"];

/// Extreme but valid inputs over these ranges: depth 0.3 m to 3 km, draft
/// 0.1 % to 99.9 % of the depth, half-width 1 mm to 300 m, diameter 0.3 mm
/// to 1 m, Cd up to 10, damping up to 1e4 N s/m², amplitude 1e-4 to 10 m,
/// `periods` periods 0.2 to 200 s. Draws the validation refuses are skipped.
pub fn extreme_inputs(seed: u64, count: usize, method: &str, periods: usize) -> Vec<Inputs> {
    let mut r = Draw(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let depth = r.log(0.3, 3000.0);
        let draft = depth * r.uniform(0.001, 0.999);
        let half_width = r.log(1e-3, 300.0);
        let mut ts: Vec<f64> = (0..periods).map(|_| r.log(0.2, 200.0)).collect();
        ts.sort_by(f64::total_cmp);
        let modes = (r.uniform(1.0, 30.0)).floor();
        let geometry = Inputs { method: method.into(), modes, depth, draft, half_width, periods: Some(ts), ..Inputs::default() };
        let inp = with_drawn_dynamics(geometry, &mut r);
        let inp = Inputs { inset: half_width * r.log(1e-3, 0.99), ..inp };
        if inp.resolve().is_ok() {
            out.push(inp);
        }
    }
    out
}

/// `base` with mass, amplitude, material, diameter, Cd, Cm and damping drawn
/// over the ranges of [`extreme_inputs`] (the mass up to the displaced one).
fn with_drawn_dynamics(base: Inputs, r: &mut Draw) -> Inputs {
    let displaced = 2.0 * 1025.0 * base.half_width * base.draft;
    Inputs {
        mass: displaced * r.uniform(0.001, 0.999),
        amplitude: r.log(1e-4, 10.0),
        material: MATERIALS[(r.unit() * 3.0) as usize % 3].into(),
        diameter: r.log(3e-4, 1.0),
        cd: r.uniform(0.0, 10.0),
        cm: r.uniform(0.0, 5.0),
        damping: if r.unit() < 0.25 { 0.0 } else { r.log(1e-2, 1e4) },
        ..base
    }
}

/// `inp` with new dynamic inputs (mass, amplitude, material, diameter, Cd,
/// Cm, damping, inset) drawn over the ranges of [`extreme_inputs`]; `None`
/// if refused.
pub fn vary_dynamics(inp: &Inputs, r: &mut Draw) -> Option<Inputs> {
    let out = with_drawn_dynamics(inp.clone(), r);
    // A new inset (new gap-mode count and tether tables) one draw in five.
    let inset = if r.unit() < 0.2 { inp.half_width * r.log(1e-3, 0.99) } else { inp.inset };
    let out = Inputs { inset, ..out };
    out.resolve().is_ok().then_some(out)
}

/// A published-range example that a plain relaxed iteration gives up on
/// (tests/robust.rs `slow_relaxation_example`; no periods).
pub fn slow_relaxation_inputs() -> Inputs {
    Inputs {
        method: "plain".into(),
        modes: 15.0,
        depth: 407.04,
        draft: 0.86606,
        half_width: 0.103845,
        mass: 39.6801,
        amplitude: 0.0554017,
        diameter: 0.392165,
        cd: 4.31094,
        cm: 4.33736,
        damping: 7113.64,
        inset: 0.00123136,
        ..Inputs::default()
    }
}

/// The regression set, (geometry, dynamics, period) per point: the
/// example of tests/robust.rs, the heavy
/// damping cases of tests/platform.rs, and extreme draws (tests/robust.rs).
pub fn regression_set() -> Vec<(Geometry, Dynamics, f64)> {
    let example = Inputs { periods: Some(vec![6.5463]), ..slow_relaxation_inputs() };
    let plain15 = Inputs { method: "plain".into(), modes: 15.0, ..Inputs::default() };
    let mut inputs = vec![example, Inputs { damping: 2e4, periods: Some(vec![2.0, 9.5]), ..plain15.clone() }, Inputs { damping: 2e6, periods: Some(vec![5.0, 16.0]), ..plain15 }];
    inputs.extend(extreme_inputs(9, 60, "plain", 3));
    let mut out = Vec::new();
    for inp in inputs {
        let (g, d, periods) = inp.resolve().unwrap();
        out.extend(periods.into_iter().map(|t| (g, d, t)));
    }
    out
}

/// The points of tests/robust.rs `stalled_points_converge_by_the_ray_search`
/// (fixed points on the flank of a damped string resonance, where the 2-D
/// iteration stalls).
pub fn ray_cases() -> Vec<(Geometry, Dynamics, f64)> {
    ray_inputs()
        .into_iter()
        .map(|(t, inp)| {
            let (g, d, _) = inp.resolve().unwrap();
            (g, d, t)
        })
        .collect()
}

/// The inputs and periods of [`ray_cases`].
pub fn ray_inputs() -> Vec<(f64, Inputs)> {
    vec![
        (2.4652115196524735, Inputs { depth: 2.059831456675379, draft: 0.030927855338186594, half_width: 0.005383191004811478, mass: 0.24128010298294017, amplitude: 0.00021666342048255234, diameter: 0.15118421337273116, cd: 8.44833666433716, cm: 0.17993346886036377, damping: 276.10287149444036, inset: 8.014868939599543e-5, modes: 7.0, material: "nylon".into(), method: "plain".into(), ..Inputs::default() }),
        (7.976142098736121, Inputs { depth: 46.35503287438101, draft: 2.5403813986822206, half_width: 0.0054729648337634735, mass: 6.190482963082307, amplitude: 1.6769343316063645, diameter: 0.041076585997576014, cd: 9.389760313241899, cm: 2.372695366702686, damping: 1537.1378666205928, inset: 7.150194405528073e-6, modes: 29.0, material: "gfrp".into(), method: "galerkin".into(), ..Inputs::default() }),
        (7.976142098736121, Inputs { depth: 46.35503287438101, draft: 2.5403813986822206, half_width: 0.0054729648337634735, mass: 4.0379185334281, amplitude: 1.2815914042386465, diameter: 0.06416215457942427, cd: 5.70155031046035, cm: 1.7189249611426178, damping: 586.2096303407832, inset: 9.665257991769397e-5, modes: 29.0, material: "gfrp".into(), method: "galerkin".into(), ..Inputs::default() }),
        (7.976142098736121, Inputs { depth: 46.35503287438101, draft: 2.5403813986822206, half_width: 0.0054729648337634735, mass: 8.749191378098734, amplitude: 3.969894326809192, diameter: 0.1459410931550651, cd: 1.295080861140755, cm: 0.7808110612027069, damping: 422.53126695085115, inset: 7.150194405528073e-6, modes: 29.0, material: "nylon".into(), method: "galerkin".into(), ..Inputs::default() }),
        (7.976142098736121, Inputs { depth: 46.35503287438101, draft: 2.5403813986822206, half_width: 0.0054729648337634735, mass: 15.598515558041667, amplitude: 0.6464340808434919, diameter: 0.1892617806248685, cd: 3.57361762777773, cm: 0.7739188230380445, damping: 3003.9324752467373, inset: 7.150194405528073e-6, modes: 29.0, material: "polyethylene".into(), method: "galerkin".into(), ..Inputs::default() }),
        (76.7768272808362, Inputs { depth: 63.47285831977887, draft: 0.8795284977260014, half_width: 0.003781468833450432, mass: 5.408244310689021, amplitude: 0.32653682659632605, diameter: 0.003964315446937687, cd: 8.441748326887817, cm: 4.552295937114769, damping: 5.000245587971674, inset: 0.0012591683313762112, modes: 4.0, material: "gfrp".into(), method: "galerkin".into(), ..Inputs::default() }),
        (99.83656458162545, Inputs { depth: 272.9580484800354, draft: 86.17228471429226, half_width: 0.00901253947761705, mass: 93.26897606793793, amplitude: 1.189775772936173, diameter: 0.7813162752163654, cd: 6.340905858567639, cm: 3.028844429439732, damping: 3113.080483251954, inset: 0.006028014897044888, modes: 23.0, material: "nylon".into(), method: "galerkin".into(), ..Inputs::default() }),
    ]
}

/// The cases of tests/quadrature.rs: named corners of the input ranges,
/// then fixed-seed draws, (name, inputs, period).
pub fn quadrature_cases() -> Vec<(String, Inputs, f64)> {
    let plain = |n: f64, inp: Inputs| Inputs { method: "plain".into(), modes: n, ..inp };
    let base = Inputs::default;
    let mut out: Vec<(String, Inputs, f64)> = vec![
        // The base case (Galerkin, 1146 modes, smooth grid), short and long.
        ("base".into(), base(), 0.8),
        ("base".into(), base(), 8.0),
        ("base".into(), base(), 60.0),
        // ε = 0.99 b (29 modes) and ε = 1e-3 b (the 1200-mode cap, modes
        // that do not resolve ε: r = e^{-λ_max ε} ≈ 0.45).
        ("ε = 0.99 b".into(), Inputs { inset: 3.96, ..base() }, 2.5),
        ("ε = 1e-3 b".into(), Inputs { inset: 0.004, ..base() }, 8.0),
        // The cap with a resolved inset (r = 2e-4).
        ("ε = 1e-2 b".into(), Inputs { inset: 0.04, ..base() }, 14.0),
        // Deep water: 3 km (kℓ = 1900 at 2.5 s), the cap, ε = 1e-3 b.
        ("h = 3000 m, ε = 1e-3 b".into(), Inputs { depth: 3000.0, inset: 0.004, ..base() }, 8.0),
        // A small body: b = 5 mm, ε = 1 mm, h = 200 m (|a|ℓ = 134).
        ("b = 5 mm, ε = 1 mm".into(), Inputs { depth: 200.0, half_width: 0.005, inset: 0.001, mass: 8.0, ..base() }, 2.5),
        ("b = 5 mm, ε = 1 mm, N = 150".into(), plain(150.0, Inputs { depth: 200.0, half_width: 0.005, inset: 0.001, mass: 8.0, ..base() }), 2.5),
        // Plain matching with few modes at a small inset (ripple ≈ flow).
        ("N = 100, ε = 0.02 m".into(), plain(100.0, Inputs { inset: 0.02, ..base() }), 8.0),
        ("N = 15".into(), plain(15.0, base()), 2.0),
        // Plain at 1200 modes, ε = 1e-3 b (r ≈ 0.45) on a small geometry.
        ("N = 1200, ε = 1e-3 b".into(), plain(1200.0, Inputs { depth: 5.0, draft: 0.5, half_width: 1.0, inset: 0.001, mass: 500.0, ..base() }), 3.0),
        // Plain matching past the mode table, ε = 1e-3 b in the base
        // geometry (r ≈ 0.43): at N = 1205, the fewest modes for which the
        // ripple rule's grid goes past the table (its table-limited step
        // would exceed RIPPLE_ACCEPT_STEP), the higher rows are evaluated on
        // the fly (asserted below; 3e-6 at N = 2000 when the grid stopped
        // at the table).
        (PAST_THE_TABLE.into(), plain(1205.0, Inputs { inset: 0.004, ..base() }), 8.0),
        // Soft, thin, heavily dragged tethers in deep water (end layers).
        ("polyethylene, Cd = 10, h = 200 m".into(), Inputs { material: "polyethylene".into(), depth: 200.0, half_width: 40.0, inset: 2.0, mass: 10000.0, diameter: 0.3, cd: 10.0, ..base() }, 1.2),
    ];
    let mut r = Draw(0x5eed_0009);
    let mut i = 0usize;
    while out.iter().filter(|c| c.0.starts_with("draw")).count() < 20 {
        i += 1;
        let depth = r.log(2.0, 3000.0);
        let draft = depth * r.uniform(0.02, 0.5);
        let half_width = r.log(0.005, 50.0);
        let inset = half_width * r.log(1e-3, 0.99);
        let mass = 2.0 * 1025.0 * half_width * draft * r.uniform(0.2, 0.9);
        let galerkin = i.is_multiple_of(2);
        let modes = if galerkin { 15.0 } else { r.log(15.0, 100.0).round() };
        let damping = if r.unit() < 0.5 { 0.0 } else { r.log(1.0, 1e4) };
        let inp = Inputs {
            depth,
            draft,
            half_width,
            inset,
            mass,
            method: if galerkin { "galerkin" } else { "plain" }.into(),
            modes,
            material: MATERIALS[i % 3].into(),
            diameter: r.log(0.005, 0.3),
            cd: r.uniform(0.3, 5.0),
            damping,
            amplitude: r.log(0.01, 2.0),
            ..base()
        };
        let period = r.log(0.8, 60.0);
        if inp.resolve().is_ok() {
            out.push((format!("draw {i}"), inp, period));
        }
    }
    out
}
