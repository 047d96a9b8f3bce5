//! The `tlp` command-line tool (src/bin/tlp.rs).
use std::process::Command;

fn tlp(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tlp")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

#[test]
fn curve_json_has_the_documented_fields_and_reference_values() {
    let (code, out, _) = tlp(&["curve", "--periods", "4,10", "--method", "plain"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["method"], "plain");
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 2);
    for f in ["period", "omega", "k", "reflection", "transmission", "response", "reflection_no_drag", "transmission_no_drag", "response_no_drag", "rd1", "rd2", "iterations", "converged"] {
        assert!(pts[0].get(f).is_some(), "missing {f}");
    }
    // REFERENCE.md N = 15 at T = 10 s: |S|/A = 11.623619.
    assert!((pts[1]["response"].as_f64().unwrap() - 11.623619).abs() < 1e-6);
}

#[test]
fn default_method_is_the_converged_galerkin_solver() {
    let (code, out, _) = tlp(&["curve", "--periods", "10"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["method"], "galerkin");
    // REFERENCE.md converged table at T = 10 s: |S|/A = 12.270298, R = 0.705827.
    let p = &v["points"][0];
    assert!((p["response"].as_f64().unwrap() - 12.270298).abs() < 1e-4 * 12.270298);
    assert!((p["reflection"].as_f64().unwrap() - 0.705827).abs() < 1e-5);
    let (code, out, _) = tlp(&["hydro", "--periods", "4", "--basis", "12"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v["points"][0]["added_mass"].as_f64().unwrap() - 5795.334).abs() < 1e-5 * 5795.334);
}

#[test]
fn range_csv_and_hydro() {
    let (code, out, _) = tlp(&["curve", "--period-min", "2", "--period-max", "20", "--points", "10", "--format", "csv", "--material", "gfrp"]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 11);
    assert!(lines[0].starts_with("period,omega,k,reflection,transmission,response"));
    assert!(lines[10].starts_with("20.0,") || lines[10].starts_with("20,"));
    let (code, out, _) = tlp(&["hydro", "--periods", "4", "--modes", "15", "--method", "plain"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v["points"][0]["added_mass"].as_f64().unwrap() - 5655.965).abs() < 1e-3);
}

#[test]
fn invalid_input_exits_2_with_one_line_naming_the_parameter() {
    for (args, name) in [
        (vec!["curve", "--mass", "20000"], "mass"),
        (vec!["curve", "--draft", "20"], "draft"),
        (vec!["curve", "--modes", "0"], "modes"),
        (vec!["curve", "--periods", ""], "periods"),
        (vec!["curve", "--material", "steel"], "material"),
        (vec!["curve", "--inset", "nan"], "inset"),
        (vec!["curve", "--depth", "abc"], "depth"),
        (vec!["hydro", "--mass", "10"], "mass"),
        (vec!["curve", "--bogus", "1"], "arguments"),
        (vec!["curve", "--method", "fem"], "method"),
        (vec!["curve", "--basis", "0"], "basis"),
    ] {
        let (code, out, err) = tlp(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(out.is_empty());
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(&format!("{name}:")), "{args:?}: {err}");
    }
}

#[test]
fn help_documents_every_flag_with_units() {
    let (code, out, _) = tlp(&["--help"]);
    assert_eq!(code, 0);
    for f in ["--depth", "--draft", "--half-width", "--mass", "--amplitude", "--material", "--youngs", "--tether-density", "--diameter", "--cd", "--cm", "--damping", "--inset", "--modes", "--water-density", "--gravity", "--periods", "--period-min", "--period-max", "--points", "--format", "--method", "--basis"] {
        assert!(out.contains(f), "help lacks {f}");
    }
    assert!(out.contains("kg/m") && out.contains("Pa") && out.contains("N s/m^2"));
}
