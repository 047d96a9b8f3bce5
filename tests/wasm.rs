//! wasm-bindgen-test tests of the JS bindings (`TlpSolver`), run under node by
//! `./build.sh test`:
//! `CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner cargo test --target wasm32-unknown-unknown --test wasm`.
#![cfg(target_arch = "wasm32")]

use js_sys::{Array, Reflect, JSON};
use tlp_surge::bindings::{validate_inputs, TlpSolver};
use wasm_bindgen::prelude::*;
use wasm_bindgen_test::*;

fn obj(json: &str) -> JsValue {
    JSON::parse(json).expect("test JSON")
}

fn get(v: &JsValue, key: &str) -> JsValue {
    Reflect::get(v, &JsValue::from_str(key)).expect("property")
}

fn num(v: &JsValue, key: &str) -> f64 {
    get(v, key).as_f64().unwrap_or_else(|| panic!("{key} is not a number"))
}

fn points(v: &JsValue) -> Array {
    get(v, "points").dyn_into::<Array>().expect("points array")
}

/// REFERENCE.md (/work/shared), the base case: T, R, T, |S|/A with and
/// without drag, Rd1, Rd2; plain matching N = 15, then the converged model.
const REFERENCE_N15: [[f64; 7]; 4] = [
    [4.0, 0.124993, 0.989777, 1.137797, 1.141532, 3.425274e-02, 3.603551e-02],
    [6.0, 0.078078, 0.993766, 2.149030, 2.159664, 7.532237e-02, 7.776305e-02],
    [8.0, 0.154776, 0.967200, 5.383602, 5.533757, 2.348598e-01, 2.264472e-01],
    [10.0, 0.691242, 0.501399, 11.623619, 13.870137, 6.178035e-01, 5.777972e-01],
];
const REFERENCE_CONVERGED: [[f64; 7]; 4] = [
    [4.0, 0.133292, 0.988806, 1.126829, 1.130388, 3.335668e-02, 3.519349e-02],
    [6.0, 0.085574, 0.993395, 2.112112, 2.121862, 7.244411e-02, 7.514770e-02],
    [8.0, 0.135050, 0.973074, 5.177098, 5.302660, 2.210639e-01, 2.136414e-01],
    [10.0, 0.705827, 0.440283, 12.270298, 15.178339, 6.394268e-01, 5.978337e-01],
];

/// Every documented field finite, converged, energy conserved without drag
/// (R² + T² = 1; with drag the tether loads may add or absorb energy, so no
/// bound holds there), and the reference values of the base case at the
/// tolerances of the native tests: plain N = 15 (tests/platform.rs: 1e-6 in
/// R, T and |S|/A, 2e-6 in Rd) and the converged default (tests/galerkin.rs,
/// relative: NO_DRAG_TOL in |S|/A without drag, DRAG_TOL in the drag columns).
#[wasm_bindgen_test]
fn curve_has_the_documented_fields_and_the_reference_values() {
    const NO_DRAG_TOL: f64 = 2e-6;
    const DRAG_TOL: f64 = 7e-6;
    let mut s = TlpSolver::new();
    for (method, table) in [("plain", &REFERENCE_N15), ("galerkin", &REFERENCE_CONVERGED)] {
        let r = s.curve(obj(&format!(r#"{{"method":"{method}","periods":[4,6,8,10]}}"#))).expect("base case solves");
        let pts = points(&r);
        assert_eq!(pts.length(), 4);
        let mut worst: f64 = 0.0;
        for (p, row) in pts.iter().zip(table.iter()) {
            for key in ["period", "omega", "k", "reflection", "transmission", "response", "phase", "reflection_no_drag",
                "transmission_no_drag", "response_no_drag", "rd1", "rd2", "iterations"] {
                let v = num(&p, key);
                assert!(v.is_finite(), "{key} = {v}");
            }
            assert_eq!(get(&p, "status").as_string().as_deref(), Some("converged"));
            assert_eq!(get(&p, "converged").as_bool(), Some(true));
            assert_eq!(num(&p, "period"), row[0]);
            let (r0, t0) = (num(&p, "reflection_no_drag"), num(&p, "transmission_no_drag"));
            assert!((r0 * r0 + t0 * t0 - 1.0).abs() < 1e-8, "energy without drag: R²+T² = {}", r0 * r0 + t0 * t0);
            let got = [num(&p, "reflection"), num(&p, "transmission"), num(&p, "response"), num(&p, "response_no_drag"), num(&p, "rd1"), num(&p, "rd2")];
            for (i, (g, want)) in got.iter().zip(&row[1..]).enumerate() {
                let (e, tol) = match (method, i) {
                    ("plain", 0 | 1) => ((g - want).abs(), 1e-6),
                    ("plain", 2 | 3) => ((g - want).abs() / want, 1e-6),
                    ("plain", _) => ((g - want).abs() / want, 2e-6),
                    (_, 3) => ((g - want).abs() / want, NO_DRAG_TOL),
                    _ => ((g - want).abs() / want, DRAG_TOL),
                };
                worst = worst.max(e / tol);
                assert!(e < tol, "{method} T = {}: column {i} {g} vs {want} ({e:e})", row[0]);
            }
        }
        log_line(&format!("{method}: worst error against REFERENCE.md {worst:.2} of the tolerance"));
    }
    assert_eq!(s.fluid_solves(), 8.0);
}

fn log_line(msg: &str) {
    wasm_bindgen_test::console_log!("{}", msg);
}

#[wasm_bindgen_test]
fn period_range_defaults_to_50_points_from_2_to_20_s() {
    let mut s = TlpSolver::new();
    let pts = points(&s.curve(obj("{}")).expect("defaults solve"));
    assert_eq!(pts.length(), 50);
    assert_eq!(num(&pts.get(0), "period"), 2.0);
    assert_eq!(num(&pts.get(49), "period"), 20.0);
}

#[wasm_bindgen_test]
fn dynamics_changes_reuse_the_fluid_cache_geometry_changes_do_not() {
    let mut s = TlpSolver::new();
    s.curve(obj(r#"{"periods":[5,9]}"#)).unwrap();
    assert_eq!(s.fluid_solves(), 2.0);
    for extra in [r#""mass":2000"#, r#""amplitude":0.5"#, r#""material":"gfrp""#, r#""youngs":3e9"#, r#""tether_density":1500"#,
        r#""diameter":0.08"#, r#""cd":0.5"#, r#""cm":1.5"#, r#""damping":100"#, r#""inset":0.3"#] {
        s.curve(obj(&format!(r#"{{"periods":[5,9],{extra}}}"#))).unwrap();
        assert_eq!(s.fluid_solves(), 2.0, "{extra} re-solved the fluid problem");
    }
    let mut n = 2.0;
    for extra in [r#""depth":25"#, r#""draft":3"#, r#""half_width":5"#, r#""modes":10"#, r#""gravity":9.8"#] {
        s.curve(obj(&format!(r#"{{"periods":[5,9],{extra}}}"#))).unwrap();
        n += 2.0;
        assert_eq!(s.fluid_solves(), n, "{extra} must re-solve");
    }
    s.curve(obj(r#"{"periods":[5,9,11]}"#)).unwrap();
    assert_eq!(s.fluid_solves(), n + 3.0, "a new period list re-solves");
}

#[wasm_bindgen_test]
fn slack_tethers_throw_an_error_naming_mass() {
    let mut s = TlpSolver::new();
    let e = s.curve(obj(r#"{"mass":20000,"draft":2,"half_width":4,"periods":[8]}"#)).expect_err("slack tethers");
    assert!(e.is_instance_of::<js_sys::Error>());
    assert_eq!(get(&e, "parameter").as_string().as_deref(), Some("mass"));
    let msg = get(&e, "message").as_string().unwrap();
    assert!(msg.starts_with("mass:"), "{msg}");
    assert!(msg.contains("valid range"), "{msg}");
}

#[wasm_bindgen_test]
fn bad_inputs_are_errors_with_their_parameter() {
    let mut s = TlpSolver::new();
    for (json, param) in [
        (r#"{"draft":25,"periods":[8]}"#, "draft"),
        (r#"{"half_width":-1,"periods":[8]}"#, "half_width"),
        (r#"{"diameter":0,"periods":[8]}"#, "diameter"),
        (r#"{"modes":0,"periods":[8]}"#, "modes"),
        (r#"{"inset":5,"periods":[8]}"#, "inset"),
        (r#"{"material":"steel","periods":[8]}"#, "material"),
        (r#"{"periods":[]}"#, "periods"),
        (r#"{"period_min":10,"period_max":5}"#, "period_max"),
    ] {
        let e = s.curve(obj(json)).expect_err(json);
        assert_eq!(get(&e, "parameter").as_string().as_deref(), Some(param), "{json}");
        let range = tlp_surge::inputs::field(param).unwrap().range;
        assert_eq!(get(&e, "range").as_string().as_deref(), Some(range), "{json}: the table's range as data");
    }
    let e = s.curve(obj(r#"{"colour":"red"}"#)).expect_err("unknown field");
    assert_eq!(get(&e, "parameter").as_string().as_deref(), Some("inputs"));
    assert_eq!(s.fluid_solves(), 0.0, "no invalid input reached the fluid solver");
}

#[wasm_bindgen_test]
fn hydro_and_profile() {
    let mut s = TlpSolver::new();
    let h = s.hydro(obj(r#"{"periods":[6,10]}"#)).unwrap();
    let hp = points(&h);
    assert_eq!(hp.length(), 2);
    for p in hp.iter() {
        assert!(num(&p, "added_mass") > 0.0);
        assert!(num(&p, "radiation_damping") >= 0.0);
        let (r, t) = (num(&p, "fixed_reflection"), num(&p, "fixed_transmission"));
        assert!((r * r + t * t - 1.0).abs() < 1e-8);
    }
    let inputs = r#"{"periods":[6,10]}"#;
    s.curve(obj(inputs)).unwrap();
    let before = s.fluid_solves();
    let pr = s.profile(obj(inputs), 10.0, 21).unwrap();
    assert_eq!(s.fluid_solves(), before, "a grid period reuses the cache");
    let z = get(&pr, "z").dyn_into::<Array>().unwrap();
    let t1 = get(&pr, "tether1").dyn_into::<Array>().unwrap();
    assert_eq!(z.length(), 21);
    assert_eq!(t1.length(), 21);
    assert_eq!(z.get(0).as_f64(), Some(-20.0));
    assert!((z.get(20).as_f64().unwrap() + 2.0).abs() < 1e-12);
    assert!(t1.get(0).as_f64().unwrap().abs() < 1e-12, "tether fixed at the seabed");
    let surge = num(&pr, "surge");
    assert!((t1.get(20).as_f64().unwrap() - surge).abs() < 1e-9 * surge.max(1.0), "tether top moves with the platform");
}

#[wasm_bindgen_test]
fn validate_inputs_returns_the_period_list_without_solving() {
    let v = validate_inputs(obj(r#"{"period_min":2,"period_max":20,"points":10}"#), 10_000.0).expect("valid");
    let p = get(&v, "periods").dyn_into::<Array>().unwrap();
    assert_eq!(p.length(), 10);
    assert_eq!(p.get(0).as_f64(), Some(2.0));
    assert_eq!(p.get(9).as_f64(), Some(20.0));
    let v = validate_inputs(obj(r#"{"periods":[3,5,7]}"#), 3.0).expect("a list at the cap is valid");
    assert_eq!(get(&v, "periods").dyn_into::<Array>().unwrap().length(), 3);
    assert_eq!(get(&validate_inputs(JsValue::UNDEFINED, 100.0).unwrap(), "periods").dyn_into::<Array>().unwrap().length(), 50);
}

#[wasm_bindgen_test]
fn validate_inputs_names_the_field_and_its_range() {
    for (json, field, cap) in [
        (r#"{"points":100000000}"#, "points", 10_000.0),
        (r#"{"points":10001}"#, "points", 10_000.0),
        (r#"{"points":2.5}"#, "points", 10_000.0),
        (r#"{"periods":[1,2,3,4]}"#, "periods", 3.0),
        (r#"{"periods":[1,-2]}"#, "periods", 10.0),
        (r#"{"periods":[1,"2"]}"#, "periods", 10.0),
        (r#"{"half_width":-1}"#, "half_width", 100.0),
        (r#"{"period_min":10,"period_max":5}"#, "period_max", 100.0),
        (r#"{"water_density":0}"#, "water_density", 100.0),
        (r#"{"draft":"2"}"#, "draft", 100.0),
        (r#"{"draft":{"a":1}}"#, "draft", 100.0),
        (r#"{"material":7}"#, "material", 100.0),
        (r#"{"mass":20000}"#, "mass", 100.0),
        (r#"{"__proto__":{"depth":5}}"#, "inputs", 100.0),
        (r#"{"colour":"red"}"#, "inputs", 100.0),
        (r#"[1,2]"#, "inputs", 100.0),
        ("\"depth\"", "inputs", 100.0),
    ] {
        let e = validate_inputs(obj(json), cap).expect_err(json);
        assert!(e.is_instance_of::<js_sys::Error>(), "{json}");
        assert_eq!(get(&e, "parameter").as_string().as_deref(), Some(field), "{json}");
        let msg = get(&e, "message").as_string().unwrap();
        assert!(msg.starts_with(field), "{json}: {msg}");
        if field != "inputs" && !msg.contains("expected") {
            assert!(msg.contains("valid"), "{json}: {msg}");
        }
    }
    let e = validate_inputs(obj(r#"{"points":100000000}"#), 10_000.0).unwrap_err();
    assert!(get(&e, "message").as_string().unwrap().contains("10000"), "the message states the cap");
    let e = validate_inputs(obj("{}"), f64::NAN).unwrap_err();
    assert_eq!(get(&e, "parameter").as_string().as_deref(), Some("max_periods"));
}

#[wasm_bindgen_test]
fn field_returns_the_contract_fields_and_reuses_the_cache() {
    let mut s = TlpSolver::new();
    let inputs = r#"{"periods":[6,10]}"#;
    s.curve(obj(inputs)).unwrap();
    let before = s.fluid_solves();
    let f = s.field(obj(inputs), 10.0, JsValue::UNDEFINED).expect("default request");
    assert_eq!(s.fluid_solves(), before, "a grid period reuses the cache");
    assert_eq!(num(&f, "fluid_solves"), before);
    assert_eq!(get(&f, "method").as_string().as_deref(), Some("galerkin"));
    for key in ["period", "omega", "k", "wavelength", "depth", "draft", "half_width"] {
        assert!(num(&f, key).is_finite(), "{key}");
    }
    let x = get(&f, "x").dyn_into::<Array>().unwrap();
    let z = get(&f, "z").dyn_into::<Array>().unwrap();
    assert!(x.iter().any(|v| v.as_f64() == Some(-4.0)) && x.iter().any(|v| v.as_f64() == Some(4.0)), "both walls");
    assert_eq!(z.get(0).as_f64(), Some(-20.0));
    assert_eq!(get(&f, "tether_x").dyn_into::<Array>().unwrap().length(), 2);
    for case in ["drag", "no_drag"] {
        let c = get(&f, case);
        assert_eq!(get(&c, "status").as_string().as_deref(), Some("converged"), "{case}");
        let surge = get(&c, "surge");
        let (sr, si) = (num(&surge, "re"), num(&surge, "im"));
        for arr in ["eta", "tether1", "tether2"] {
            let a = get(&c, arr);
            let re = get(&a, "re").dyn_into::<Array>().unwrap();
            let im = get(&a, "im").dyn_into::<Array>().unwrap();
            let n = if arr == "eta" { x.length() } else { z.length() };
            assert_eq!((re.length(), im.length()), (n, n), "{case}.{arr}");
            if arr != "eta" {
                assert!(re.get(0).as_f64().unwrap().abs() < 1e-12, "{case}.{arr} anchored");
                assert!((re.get(n - 1).as_f64().unwrap() - sr).abs() < 1e-9 && (im.get(n - 1).as_f64().unwrap() - si).abs() < 1e-9, "{case}.{arr} top = S");
            }
        }
        assert!(num(&c, "reflection") > 0.0 && num(&c, "transmission") > 0.0);
        assert_eq!(case == "drag", !get(&c, "rd").is_undefined(), "rd with drag only");
    }
    let g = s.field(obj(inputs), 7.3, obj(r#"{"x":[-50,-4,9],"z":[-2]}"#)).expect("explicit points");
    assert_eq!(s.fluid_solves(), before + 1.0, "an off-grid period solves one period");
    assert_eq!(get(&get(&get(&g, "drag"), "eta"), "re").dyn_into::<Array>().unwrap().length(), 3);
    for (req, param) in [(r#"{"x":[0]}"#, "x"), (r#"{"z":[1]}"#, "z"), (r#"{"y":[1]}"#, "request")] {
        let e = s.field(obj(inputs), 10.0, obj(req)).expect_err(req);
        assert_eq!(get(&e, "parameter").as_string().as_deref(), Some(param), "{req}");
    }
    let e = s.field(obj(inputs), -1.0, JsValue::UNDEFINED).expect_err("negative period");
    assert_eq!(get(&e, "parameter").as_string().as_deref(), Some("period"));
}

/// splitmix64, for reproducible random JS values.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

const HOSTILE_NUMBERS: [f64; 12] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0, 1e308, -1e308, 5e-324, 1e9, 2.5, 4294967296.0];
const EXTRA_KEYS: [&str; 7] = ["__proto__", "constructor", "prototype", "toString", "colour", "", "hasOwnProperty"];

/// A random hostile JS value: numbers (NaN, ±Infinity, huge, negative),
/// strings, booleans, null, undefined, arrays and nested objects.
fn hostile(r: &mut Rng, depth: usize) -> JsValue {
    match r.below(if depth > 1 { 6 } else { 9 }) {
        0 => JsValue::from_f64(HOSTILE_NUMBERS[r.below(HOSTILE_NUMBERS.len())]),
        1 => JsValue::from_f64((r.unit() - 0.3) * 10f64.powi(r.below(12) as i32 - 4)),
        2 => JsValue::from_str(["", "20", "NaN", "nylon", "plain", "galerkin", "1e8", "<script>"][r.below(8)]),
        3 => JsValue::from_bool(r.below(2) == 0),
        4 => JsValue::NULL,
        5 => JsValue::UNDEFINED,
        6 => {
            let a = Array::new();
            for _ in 0..r.below(5) {
                a.push(&hostile(r, depth + 1));
            }
            a.into()
        }
        _ => random_inputs(r, depth + 1),
    }
}

/// A plausible (often valid) value for field `key`, small enough to solve fast.
fn plausible(r: &mut Rng, key: &str) -> JsValue {
    let u = r.unit();
    JsValue::from_f64(match key {
        "depth" => 5.0 + 40.0 * u,
        "draft" => 0.5 + 4.0 * u,
        "half_width" => 0.5 + 8.0 * u,
        "mass" => 100.0 + 3000.0 * u,
        "amplitude" => 0.01 + u,
        "youngs" => 1e8 + 1e10 * u,
        "tether_density" => 500.0 + 2000.0 * u,
        "diameter" => 0.01 + 0.2 * u,
        "cd" | "cm" => 3.0 * u,
        "damping" => 100.0 * u,
        "inset" => 0.01 + 0.5 * u,
        "modes" => (1 + r.below(20)) as f64,
        "basis" => (1 + r.below(12)) as f64,
        "water_density" => 900.0 + 200.0 * u,
        "gravity" => 9.0 + u,
        "period_min" => 1.0 + 5.0 * u,
        "period_max" => 3.0 + 20.0 * u,
        "points" => (1 + r.below(4)) as f64,
        "material" => return JsValue::from_str(["nylon", "gfrp", "polyethylene", "NYLON", "steel"][r.below(5)]),
        "method" => return JsValue::from_str(["plain", "galerkin", "Plain", "fem"][r.below(4)]),
        "periods" => {
            let a = Array::new();
            for _ in 0..r.below(4) {
                a.push(&JsValue::from_f64(if r.below(8) == 0 { HOSTILE_NUMBERS[r.below(12)] } else { 1.0 + 20.0 * r.unit() }));
            }
            return a.into();
        }
        _ => u,
    })
}

/// A random inputs object: known fields with plausible or hostile values,
/// sometimes extra or prototype-polluting keys (own properties, as
/// `JSON.parse` makes them).
fn random_inputs(r: &mut Rng, depth: usize) -> JsValue {
    let o: JsValue = if r.below(6) == 0 { obj(r#"{"__proto__":{"depth":-1,"points":1e8}}"#) } else { js_sys::Object::new().into() };
    for key in tlp_surge::inputs::FIELDS.iter().map(|f| f.name) {
        match r.below(6) {
            0 | 1 => {}
            2 => {
                Reflect::set(&o, &JsValue::from_str(key), &hostile(r, depth + 1)).unwrap();
            }
            _ => {
                Reflect::set(&o, &JsValue::from_str(key), &plausible(r, key)).unwrap();
            }
        }
    }
    if r.below(8) == 0 {
        let key = EXTRA_KEYS[r.below(EXTRA_KEYS.len())];
        if key != "__proto__" {
            Reflect::set(&o, &JsValue::from_str(key), &hostile(r, depth + 1)).unwrap();
        }
    }
    o
}

/// Every call returns a value or a JS Error with a string `parameter` and a message.
fn check(what: &str, v: &JsValue, res: Result<JsValue, JsValue>) {
    match res {
        Ok(out) => assert!(out.is_object(), "{what}: result is not an object"),
        Err(e) => {
            let desc = || JSON::stringify(v).ok().and_then(|s| s.as_string()).unwrap_or_default();
            assert!(e.is_instance_of::<js_sys::Error>(), "{what}({}): thrown value is not an Error", desc());
            let p = get(&e, "parameter").as_string();
            assert!(p.as_deref().is_some_and(|p| !p.is_empty()), "{what}({}): no parameter", desc());
            let msg = get(&e, "message").as_string().unwrap_or_default();
            assert!(msg.starts_with(p.as_deref().unwrap()), "{what}({}): message `{msg}` does not name `{p:?}`", desc());
            // The range as data: the table's words for a field, nothing for a call's own argument.
            assert_eq!(get(&e, "range").as_string().as_deref(), tlp_surge::inputs::range_of(p.as_deref().unwrap()), "{what}({}): range of {p:?}", desc());
        }
    }
}

#[wasm_bindgen_test]
fn ten_thousand_hostile_values_never_panic_any_entry_point() {
    let mut r = Rng(12);
    let mut s = TlpSolver::new();
    let (mut solved, mut refused) = (0, 0);
    for case in 0..10_000 {
        let v = if r.below(5) == 0 { hostile(&mut r, 0) } else { random_inputs(&mut r, 0) };
        let max = [0.0, -1.0, f64::NAN, 1.0, 8.0, 1e12, 2.5][r.below(7)];
        let valid = validate_inputs(v.clone(), max);
        let small = validate_inputs(v.clone(), 8.0).map(|p| get(&p, "periods").dyn_into::<Array>().unwrap().length());
        check("validate_inputs", &v, valid);
        // The solvers are called on every value that cannot cost much: refused
        // ones, or valid ones with few periods and modes.
        let modes = Reflect::get(&v, &JsValue::from_str("modes")).ok().and_then(|m| m.as_f64()).unwrap_or(15.0);
        let cheap = match &small {
            Ok(n) => *n <= 8 && modes <= 40.0,
            Err(e) => get(e, "parameter").as_string().as_deref() != Some("points") && get(e, "parameter").as_string().as_deref() != Some("periods"),
        };
        if !cheap {
            continue;
        }
        if small.is_ok() {
            solved += 1;
        } else {
            refused += 1;
        }
        let period = [f64::NAN, -3.0, 0.0, 7.0, 1e300, f64::INFINITY, 5.0 + r.unit()][r.below(7)];
        match case % 4 {
            0 => check("curve", &v, s.curve(v.clone())),
            1 => check("hydro", &v, s.hydro(v.clone())),
            2 => {
                let points = [0usize, 1, 2, 21, 1 << 31, usize::MAX][r.below(6)];
                check("profile", &v, s.profile(v.clone(), period, points));
            }
            _ => {
                // The scene's request: absent, hostile, or x / z lists that may
                // lie inside the body, below the seabed or be of the wrong type.
                let request = match r.below(4) {
                    0 => JsValue::UNDEFINED,
                    1 => hostile(&mut r, 0),
                    _ => {
                        let key = if r.below(2) == 0 { "x" } else { "z" };
                        let list = Array::new();
                        for _ in 0..r.below(5) {
                            list.push(&[JsValue::from_f64(-30.0 + 60.0 * r.unit()), JsValue::from_f64(f64::NAN), JsValue::from_str("1"), hostile(&mut r, 1)][r.below(4)]);
                        }
                        let o = js_sys::Object::new();
                        Reflect::set(&o, &JsValue::from_str(key), &list).unwrap();
                        o.into()
                    }
                };
                check("field", &v, s.field(v.clone(), period, request));
            }
        }
    }
    assert!(solved > 50 && refused > 1000, "the mix exercises both paths: {solved} solved, {refused} refused");
}

#[wasm_bindgen_test]
fn fields_and_defaults_come_from_the_table() {
    let f = tlp_surge::bindings::fields().unwrap().dyn_into::<Array>().unwrap();
    assert_eq!(f.length() as usize, tlp_surge::inputs::FIELDS.len() + tlp_surge::inputs::SEA_FIELDS.len() + tlp_surge::fields::SERIES_FIELDS.len());
    let d = tlp_surge::bindings::defaults().unwrap();
    let sea = serde_json::to_value(tlp_surge::sea::SeaState::default()).unwrap();
    let mut sea_rows = Vec::new();
    for row in f.iter() {
        let name = get(&row, "name").as_string().unwrap();
        let default = get(&row, "default");
        if get(&row, "section").as_string().as_deref() == Some("series") {
            // The realisation's arguments (seed, components, dt): neither inputs nor the sea state.
            assert!(get(&d, &name).is_undefined(), "{name} is not an input field");
            continue;
        }
        if get(&row, "section").as_string().as_deref() == Some("sea") {
            // The sea group: SeaState's defaults, not fields of the inputs.
            assert_eq!(default.as_f64(), sea[&name].as_f64(), "{name}");
            assert!(get(&d, &name).is_undefined(), "{name} is not an input field");
            sea_rows.push(name);
            continue;
        }
        assert_eq!(get(&d, &name).as_f64(), default.as_f64(), "{name}");
        assert_eq!(get(&d, &name).as_string(), default.as_string(), "{name}");
    }
    assert_eq!(sea_rows, ["hs", "tp", "gamma", "duration"]);
    // The defaults are valid inputs whose periods the solver lists.
    let v = tlp_surge::bindings::validate_inputs(d, 1000.0).unwrap();
    assert_eq!(get(&v, "periods").dyn_into::<Array>().unwrap().length(), 50);
}

#[wasm_bindgen_test]
fn sea_returns_the_contract_fields_and_reuses_the_fluid_cache() {
    let mut s = TlpSolver::new();
    let inputs = obj(r#"{"method":"plain"}"#);
    let periods: JsValue = Array::of3(&JsValue::from_f64(6.0), &JsValue::from_f64(9.0), &JsValue::from_f64(12.0)).into();
    let r = s.sea(inputs.clone(), obj(r#"{"hs":0.2,"tp":9.6,"gamma":3.3}"#), periods.clone()).expect("sea solves");
    let solves = num(&r, "fluid_solves");
    assert!(solves > 0.0);
    assert_eq!(get(&r, "status").as_string().as_deref(), Some("converged"));
    assert_eq!(num(&get(&r, "sea"), "duration"), 10800.0, "duration defaults to 3 h");
    // (The statistics from m0, such as the significant amplitude 2√m0, are
    // definitions the code evaluates; re-evaluating them here would check
    // nothing. What they are computed from is checked instead.)
    // Checked against an independent JONSWAP (not the code's formulas):
    // S_η(ω) = α g² ω⁻⁵ exp(-5/4 (ω_p/ω)⁴) γ^r, σ = 0.07 / 0.09, α from
    // 4√m0 = Hs with m0 integrated here by Simpson's rule in x = ω_p/ω.
    let (hs, tp, gamma, g): (f64, f64, f64, f64) = (0.2, 9.6, 3.3, 9.81);
    let wp = 2.0 * std::f64::consts::PI / tp;
    let shape = |om: f64| -> f64 {
        let sig = if om <= wp { 0.07 } else { 0.09 };
        let r = (-(om - wp).powi(2) / (2.0 * sig * sig * wp * wp)).exp();
        om.powi(-5) * (-1.25 * (wp / om).powi(4)).exp() * gamma.powf(r)
    };
    // ∫₀^∞ shape dω = ∫₀^∞ shape(ω_p/x) ω_p/x² dx; negligible past x = 4.
    let n = 40_000;
    let h = 4.0 / n as f64;
    let integral: f64 = (1..n)
        .map(|i| {
            let x = i as f64 * h;
            (if i % 2 == 1 { 4.0 } else { 2.0 }) * shape(wp / x) * wp / (x * x)
        })
        .sum::<f64>()
        * h
        / 3.0;
    let alpha = hs * hs / 16.0 / (g * g * integral);
    let spec = get(&r, "spectrum").dyn_into::<Array>().expect("spectrum");
    let (mut worst_eta, mut m0_eta): (f64, f64) = (0.0, 0.0);
    for p in spec.iter() {
        let (om, s_eta) = (num(&p, "omega"), num(&p, "s_eta"));
        let want = alpha * g * g * shape(om);
        worst_eta = worst_eta.max((s_eta - want).abs() / want.max(1e-12 * alpha * g * g * shape(wp)));
        m0_eta += num(&p, "weight") * s_eta;
    }
    // The weights integrate the spectrum: Σ w S_η against Hs²/16 (measured
    // 1.1e-5: the energy outside the quadrature's frequency range).
    let e_m0 = (m0_eta - hs * hs / 16.0).abs() / (hs * hs / 16.0);
    log_line(&format!("sea: S_η against an independent JONSWAP {worst_eta:.1e}; Σ w S_η against Hs²/16 {e_m0:.1e}"));
    // Measured 1.2e-14 (rounding) and 1.1e-5.
    assert!(worst_eta < 3e-14, "S_η off by {worst_eta:e}");
    assert!(e_m0 < 3e-5, "Σ w S_η off by {e_m0:e}");
    // The no-drag response spectrum is |S/A|² S_η with |S/A| of the
    // regular-wave curve at the same period (another code path), at eight
    // nodes across the spectrum.
    let step = (spec.length() / 8).max(1);
    let nodes: Vec<JsValue> = (0..spec.length()).step_by(step as usize).map(|i| spec.get(i)).collect();
    let list = Array::new();
    for p in &nodes {
        list.push(&JsValue::from_f64(2.0 * std::f64::consts::PI / num(p, "omega")));
    }
    let mut check_curve = TlpSolver::new();
    let regular = points(&check_curve.curve(obj(&format!(r#"{{"method":"plain","periods":{}}}"#, JSON::stringify(&list).unwrap().as_string().unwrap()))).expect("curve at the nodes"));
    let mut worst_h: f64 = 0.0;
    for (p, c) in nodes.iter().zip(regular.iter()) {
        let h2 = num(p, "s_surge_no_drag") / num(p, "s_eta");
        let want = num(&c, "response_no_drag").powi(2);
        worst_h = worst_h.max((h2 - want).abs() / want);
    }
    log_line(&format!("sea: |S/A|² without drag against the curve at {} nodes {worst_h:.1e}", nodes.len()));
    // Measured 1.1e-11: the sea's fluid values come from its frequency fit
    // (plain matching fitted to 1e-10, src/sea/frequencies.rs), the
    // curve's from exact solves.
    assert!(worst_h < 3e-11, "no-drag transfer off by {worst_h:e}");
    let transfer = get(&r, "transfer").dyn_into::<Array>().expect("transfer");
    assert_eq!(transfer.length(), 3);
    // The no-drag transfer equals the regular-wave curve's (same model, no drag).
    let c = points(&s.curve(obj(r#"{"method":"plain","periods":[6,9,12]}"#)).expect("curve"));
    for i in 0..3 {
        let (a, b) = (num(&transfer.get(i), "surge_over_a_no_drag"), num(&c.get(i), "response_no_drag"));
        assert!((a - b).abs() < 1e-8 * b, "T index {i}: {a} vs {b}");
    }
    let after_curve = s.fluid_solves();
    // A new sea state: no fluid solve.
    let r2 = s.sea(inputs, obj(r#"{"hs":0.5,"tp":7,"gamma":1,"duration":3600}"#), JsValue::UNDEFINED).expect("sea solves");
    assert_eq!(num(&r2, "fluid_solves"), after_curve, "a sea-state change solved the fluid problem");
    assert!(get(&r2, "transfer").is_undefined(), "no periods, no transfer");
}

#[wasm_bindgen_test]
fn sea_hostile_values_never_panic() {
    let mut r = Rng(31);
    let mut s = TlpSolver::new();
    let mut valid = 0;
    for _ in 0..1500 {
        // Inputs: hostile ones (called only when refused: a valid random
        // geometry would build a fluid table per case), or the cheap base case.
        let base = r.below(3) == 0;
        let inputs = if base { obj(r#"{"method":"plain"}"#) } else { random_inputs(&mut r, 0) };
        if !base && inputs.is_object() {
            // The sea ignores the period fields: check the rest.
            let rest = js_sys::Object::assign(&js_sys::Object::new(), &js_sys::Object::from(inputs.clone()));
            for key in ["periods", "period_min", "period_max", "points"] {
                let _ = Reflect::delete_property(&rest, &JsValue::from_str(key));
            }
            if validate_inputs(rest.into(), 8.0).is_ok() {
                continue;
            }
        }
        let sea = match r.below(4) {
            0 => hostile(&mut r, 0),
            _ => {
                let o = js_sys::Object::new();
                for key in ["hs", "tp", "gamma", "duration", "height", "__proto__"] {
                    if r.below(2) == 0 && key != "__proto__" {
                        let v = match (key, r.below(3)) {
                            ("hs", 0) => JsValue::from_f64(0.05 + r.unit()),
                            ("tp", 0) => JsValue::from_f64(4.0 + 10.0 * r.unit()),
                            ("gamma", 0) => JsValue::from_f64(1.0 + 10.0 * r.unit()),
                            ("duration", 0) => JsValue::from_f64(100.0 + 1e4 * r.unit()),
                            _ => hostile(&mut r, 1),
                        };
                        Reflect::set(&o, &JsValue::from_str(key), &v).unwrap();
                    }
                }
                o.into()
            }
        };
        let periods = match r.below(4) {
            0 => JsValue::UNDEFINED,
            1 => hostile(&mut r, 0),
            _ => {
                let list = Array::new();
                for _ in 0..r.below(4) {
                    list.push(&[JsValue::from_f64(1.0 + 15.0 * r.unit()), JsValue::from_f64(f64::NAN), JsValue::from_str("8"), hostile(&mut r, 1)][r.below(4)]);
                }
                list.into()
            }
        };
        let res = s.sea(inputs.clone(), sea.clone(), periods);
        if res.is_ok() {
            valid += 1;
        }
        check("sea", &sea, res);
    }
    assert!(valid > 3, "some sea states solve: {valid}");
}

#[wasm_bindgen_test]
fn materials_are_the_presets_of_params() {
    let list = tlp_surge::bindings::materials().unwrap().dyn_into::<Array>().unwrap();
    assert_eq!(list.length() as usize, tlp_surge::params::MATERIALS.len());
    for row in list.iter() {
        let name = get(&row, "name").as_string().unwrap();
        let m = tlp_surge::params::material(&name).unwrap();
        assert_eq!(num(&row, "youngs"), m.youngs, "{name}");
        assert_eq!(num(&row, "density"), m.density, "{name}");
        assert_eq!(get(&row, "label").as_string().as_deref(), Some(m.label), "{name}");
        // And the solver uses exactly these values for the preset.
        let mut s = TlpSolver::new();
        let a = s.curve(obj(&format!(r#"{{"method":"plain","periods":[9],"material":"{name}"}}"#))).unwrap();
        let b = s.curve(obj(&format!(r#"{{"method":"plain","periods":[9],"youngs":{},"tether_density":{}}}"#, num(&row, "youngs"), num(&row, "density")))).unwrap();
        assert_eq!(num(&points(&a).get(0), "response"), num(&points(&b).get(0), "response"), "{name}");
    }
}

#[wasm_bindgen_test]
fn sea_errors_carry_the_tables_range() {
    let mut s = TlpSolver::new();
    for f in tlp_surge::inputs::SEA_FIELDS {
        let (lo, _, lo_included) = f.bounds.unwrap();
        let bad = if lo_included { lo - 0.5 } else { lo };
        let sea = js_sys::Object::new();
        Reflect::set(&sea, &JsValue::from_str(f.name), &JsValue::from_f64(bad)).unwrap();
        let e = s.sea(obj(r#"{"method":"plain"}"#), sea.into(), JsValue::UNDEFINED).expect_err(f.name);
        assert_eq!(get(&e, "parameter").as_string().as_deref(), Some(f.name));
        assert_eq!(get(&e, "range").as_string().as_deref(), Some(f.range));
        let msg = get(&e, "message").as_string().unwrap();
        assert!(msg.ends_with(&format!("valid range is {}", f.range)), "{msg}");
    }
    assert_eq!(s.fluid_solves(), 0.0, "refused before any solve");
}

/// A period list longer than the sea's cap (`params::MAX_POINTS`) is refused
/// with an error naming `periods` and the cap, before any fluid solve.
#[wasm_bindgen_test]
fn sea_with_more_periods_than_its_cap_is_a_named_error() {
    let cap = tlp_surge::params::MAX_POINTS;
    let mut s = TlpSolver::new();
    let over = Array::new();
    for i in 0..=cap {
        over.push(&JsValue::from_f64(2.0 + 18.0 * i as f64 / cap as f64));
    }
    let e = s.sea(obj(r#"{"method":"plain"}"#), obj(r#"{"hs":0.2,"tp":9.6}"#), over.into()).expect_err("more periods than the cap");
    assert!(e.is_instance_of::<js_sys::Error>());
    assert_eq!(get(&e, "parameter").as_string().as_deref(), Some("periods"));
    let msg = get(&e, "message").as_string().unwrap();
    assert!(msg.contains(&format!("{} periods exceed the cap of {cap}", cap + 1)) && msg.contains("valid range"), "{msg}");
    assert_eq!(s.fluid_solves(), 0.0, "refused before any solve");
}
