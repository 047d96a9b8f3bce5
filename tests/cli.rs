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
    // docs/model.md §13 N = 15 at T = 10 s: |S|/A = 11.623619.
    assert!((pts[1]["response"].as_f64().unwrap() - 11.623619).abs() < 1e-6);
}

#[test]
fn default_method_is_the_converged_galerkin_solver() {
    let (code, out, _) = tlp(&["curve", "--periods", "10"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["method"], "galerkin");
    // REFERENCE.md's converged table at T = 10 s: |S|/A = 12.270298, R =
    // 0.705827, and the added mass 5795.334 at T = 4 s (M = 12); measured
    // 1.2e-7, 1.0e-7 and 6.5e-8 relative.
    let p = &v["points"][0];
    let e_s = (p["response"].as_f64().unwrap() - 12.270298).abs() / 12.270298;
    let e_r = (p["reflection"].as_f64().unwrap() - 0.705827).abs() / 0.705827;
    let (code, out, _) = tlp(&["hydro", "--periods", "4", "--basis", "12"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let e_mu = (v["points"][0]["added_mass"].as_f64().unwrap() - 5795.334).abs() / 5795.334;
    eprintln!("against REFERENCE.md: |S|/A {e_s:.1e}, R {e_r:.1e}, added mass (M = 12) {e_mu:.1e}");
    assert!(e_s < 3e-7 && e_r < 3e-7, "|S|/A {e_s:e}, R {e_r:e}");
    assert!(e_mu < 2e-7, "added mass {e_mu:e}");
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

/// Equal JSON up to the last-digit rounding of serde_json's float parser
/// (1e-14 relative).
fn assert_same(a: &serde_json::Value, b: &serde_json::Value, path: &str) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-14 * x.abs().max(y.abs()), "{path}: {x} vs {y}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                assert_same(u, v, &format!("{path}[{i}]"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.keys().collect::<Vec<_>>(), y.keys().collect::<Vec<_>>(), "{path}");
            for (k, u) in x {
                assert_same(u, &y[k], &format!("{path}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

#[test]
fn field_json_equals_solver_field_for_both_methods() {
    use tlp_surge::field::FieldRequest;
    use tlp_surge::inputs::Inputs;
    use tlp_surge::sweep::Solver;
    for (method, extra) in [("plain", vec!["--modes", "20"]), ("galerkin", vec![])] {
        let mut args = vec!["field", "--period", "9.5", "--method", method, "--z", "-20,-11,-2", "--x", "-30,-4,4,12.5"];
        args.extend(extra.iter().copied());
        let (code, out, err) = tlp(&args);
        assert_eq!(code, 0, "{err}");
        let cli: serde_json::Value = serde_json::from_str(&out).unwrap();
        let inp = Inputs { method: method.into(), modes: if method == "plain" { 20.0 } else { 15.0 }, ..Inputs::default() };
        let (g, d, p) = inp.resolve().unwrap();
        let req = FieldRequest { x: Some(vec![-30.0, -4.0, 4.0, 12.5]), z: Some(vec![-20.0, -11.0, -2.0]) };
        let lib = serde_json::to_value(Solver::new().field(&g, &d, &p, 9.5, &req).unwrap()).unwrap();
        assert_same(&cli, &lib, method);
        assert_eq!(cli["method"], method);
        for key in ["period", "omega", "k", "wavelength", "depth", "draft", "half_width", "tether_x", "x", "z", "drag", "no_drag"] {
            assert!(cli.get(key).is_some(), "missing {key}");
        }
        for case in ["drag", "no_drag"] {
            for key in ["status", "surge", "eta", "tether1", "tether2", "reflection", "transmission"] {
                assert!(cli[case].get(key).is_some(), "{case} lacks {key}");
            }
        }
        assert!(cli["drag"]["rd"].is_array());
        assert!(cli["no_drag"].get("rd").is_none(), "no_drag has no rd");
        assert_eq!(cli["drag"]["eta"]["re"].as_array().unwrap().len(), 4);
        assert_eq!(cli["drag"]["tether1"]["im"].as_array().unwrap().len(), 3);
    }
    // Defaults: both walls included, ascending, 3 wavelengths each side.
    let (code, out, _) = tlp(&["field", "--period", "6"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let x: Vec<f64> = v["x"].as_array().unwrap().iter().map(|a| a.as_f64().unwrap()).collect();
    let lam = v["wavelength"].as_f64().unwrap();
    assert!(x.windows(2).all(|w| w[0] <= w[1]));
    assert!(x.contains(&-4.0) && x.contains(&4.0));
    assert!((x[0] + 4.0 + 3.0 * lam).abs() < 1e-9 && (x[x.len() - 1] - 4.0 - 3.0 * lam).abs() < 1e-9);
    assert!(x.iter().all(|xx| xx.abs() >= 4.0));
}

#[test]
fn help_documents_the_field_command() {
    let (code, out, _) = tlp(&["--help"]);
    assert_eq!(code, 0);
    for f in ["tlp field --period T", "--x LIST", "--z LIST", "\"eta\"", "\"tether1\"", "\"no_drag\"", "e^{-i sigma t}"] {
        assert!(out.contains(f), "help lacks {f}");
    }
}

#[test]
fn field_bad_input_exits_2_with_one_line_naming_the_parameter() {
    let many = vec!["5"; 10_001].join(",");
    for (args, name) in [
        (vec!["field"], "period"),
        (vec!["field", "--period", "0"], "period"),
        (vec!["field", "--period", "-3"], "period"),
        (vec!["field", "--period", "inf"], "period"),
        (vec!["field", "--period", "nan"], "period"),
        (vec!["field", "--period", "8", "--x", "-3.9"], "x"),
        (vec!["field", "--period", "8", "--x", "nan"], "x"),
        (vec!["field", "--period", "8", "--z", "0"], "z"),
        (vec!["field", "--period", "8", "--z", "-21"], "z"),
        (vec!["field", "--period", "8", "--z", many.as_str()], "z"),
        (vec!["field", "--period", "8", "--x", many.as_str()], "x"),
        (vec!["field", "--period", "8", "--format", "csv"], "format"),
        (vec!["field", "--period", "8", "--mass", "20000"], "mass"),
        (vec!["curve", "--period", "8"], "period"),
    ] {
        let (code, out, err) = tlp(&args);
        assert_eq!(code, 2, "{:?}", &args[..args.len().min(4)]);
        assert!(out.is_empty());
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(&format!("{name}:")), "{err}");
        assert!(name == "format" || args[0] == "curve" || err.contains("range") || err.contains("missing"), "{err}");
    }
}

#[test]
fn fields_prints_the_table_the_flags_come_from() {
    let (code, out, _) = tlp(&["fields"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (_, help, _) = tlp(&["--help"]);
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), tlp_surge::inputs::all_fields().count());
    for f in rows {
        let flag = f["flag"].as_str().unwrap();
        assert!(help.contains(&format!("  {flag} ")), "help lacks {flag}");
        assert!(f["name"].is_string() && f["range"].is_string() && f.get("default").is_some() && f["unit"].is_string());
    }
    // The CLI names the flag, the library the field.
    let (code, _, err) = tlp(&["curve", "--half-width", "-1"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: half-width: ") && err.contains("valid range"), "{err}");
}

#[test]
fn sea_json_has_the_documented_fields_and_equals_the_solver() {
    let (code, out, err) = tlp(&["sea", "--hs", "2", "--tp", "8", "--gamma", "2", "--duration", "3600", "--method", "plain", "--cd", "1.5"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["method"], "plain");
    for f in ["hs", "tp", "gamma", "m0", "duration"] {
        assert!(v["sea"][f].is_number(), "sea.{f}");
    }
    for s in ["surge", "surge_no_drag"] {
        for f in ["m0", "m2", "significant_amplitude", "tz", "mpm"] {
            assert!(v[s][f].as_f64().is_some_and(|x| x.is_finite() && x > 0.0), "{s}.{f}");
        }
    }
    for f in ["iterations", "residual", "accuracy"] {
        assert!(v[f].is_number(), "{f}");
    }
    assert_eq!(v["converged"], true);
    assert_eq!(v["status"], "converged");
    assert_eq!(v["beta"].as_array().unwrap().len(), 2);
    assert!(v.get("transfer").is_none(), "no periods, no transfer");
    let spec = v["spectrum"].as_array().unwrap();
    assert!(spec.len() > 100);
    for f in ["omega", "s_eta", "s_surge", "s_surge_no_drag"] {
        assert!(spec[0][f].is_number(), "spectrum.{f}");
    }
    // 4√m0 of the sea is Hs; the CLI equals the library.
    assert!((4.0 * v["sea"]["m0"].as_f64().unwrap().sqrt() - 2.0).abs() < 1e-12);
    let g = tlp_surge::params::Geometry { method: tlp_surge::params::FluidMethod::Plain, ..Default::default() };
    let d = tlp_surge::params::Dynamics { cd: 1.5, ..Default::default() };
    let sea = tlp_surge::sea::SeaState { hs: 2.0, tp: 8.0, gamma: 2.0, duration: 3600.0 };
    let r = tlp_surge::sweep::Solver::new().sea(&g, &d, &sea, &[]).unwrap();
    assert_same(&serde_json::to_value(&r).unwrap(), &v, "");
    // csv: the spectrum table.
    let (code, out, _) = tlp(&["sea", "--hs", "2", "--tp", "8", "--method", "plain", "--format", "csv"]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "omega,weight,s_eta,s_surge,s_surge_no_drag");
    assert!(lines.len() > 100);
}

#[test]
fn sea_bad_input_exits_2_with_one_line_naming_the_flag() {
    for (args, name) in [
        (vec!["sea", "--hs", "0"], "hs"),
        (vec!["sea", "--hs", "-2"], "hs"),
        (vec!["sea", "--hs", "x"], "hs"),
        (vec!["sea", "--tp", "0"], "tp"),
        (vec!["sea", "--tp", "-8"], "tp"),
        (vec!["sea", "--gamma", "0.5"], "gamma"),
        (vec!["sea", "--gamma", "21"], "gamma"),
        (vec!["sea", "--duration", "5", "--method", "plain"], "duration"),
        (vec!["sea", "--amplitude", "1"], "amplitude"),
        (vec!["sea", "--periods", "4,5"], "periods"),
        (vec!["sea", "--points", "5"], "points"),
        (vec!["sea", "--mass", "20000"], "mass"),
        (vec!["sea", "--half-width", "0"], "half-width"),
        (vec!["curve", "--hs", "2"], "hs"),
    ] {
        let (code, out, err) = tlp(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(out.is_empty());
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{args:?}: {err}");
        assert!(lines[0].starts_with(&format!("error: {name}: ")), "{args:?}: {err}");
    }
}

/// `tlp --help` has one line per row of the table (the sea group included)
/// with its flag, value, help and default, read from the table itself.
#[test]
fn help_lists_every_field_of_the_table_with_its_default() {
    use tlp_surge::inputs::{all_fields, FieldDefault};
    let (code, help, _) = tlp(&["--help"]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = help.lines().collect();
    for f in all_fields() {
        let start = format!("  {} {} ", f.flag, f.value);
        let i = lines.iter().position(|l| l.starts_with(&start)).unwrap_or_else(|| panic!("help lacks {start:?}"));
        let first = f.help.split('\n').next().unwrap();
        assert!(lines[i].contains(first), "{}: {:?} lacks {first:?}", f.name, lines[i]);
        // The default closes the field's last help line.
        let last = i + f.help.split('\n').count() - 1;
        let default = match f.default {
            FieldDefault::Number(v) => Some(v.to_string()),
            FieldDefault::Text(t) => Some(t.to_string()),
            FieldDefault::Absent => None,
        };
        match default {
            Some(d) => assert!(lines[last].ends_with(&format!("[{d}]")), "{}: {:?} should end with [{d}]", f.name, lines[last]),
            None => assert!(!lines[last].ends_with(']'), "{}: no default shown: {:?}", f.name, lines[last]),
        }
    }
    // The sea rows sit under the SEA heading, the material presets' values
    // (from params::MATERIALS) under --material.
    let sea = lines.iter().position(|l| l.starts_with("SEA (")).expect("a SEA section");
    for f in tlp_surge::inputs::SEA_FIELDS {
        assert!(lines[sea + 1..sea + 1 + tlp_surge::inputs::SEA_FIELDS.len()].iter().any(|l| l.starts_with(&format!("  {} ", f.flag))), "{} under SEA", f.flag);
    }
    for m in tlp_surge::params::MATERIALS {
        let want = format!("{}: E {} GPa, {} kg/m^3", m.name, m.youngs / 1e9, m.density);
        assert!(lines.iter().any(|l| l.trim() == want), "help lacks {want:?}");
    }
}

/// A sea flag out of range names the flag and quotes the table's range;
/// the sea flags are refused outside `tlp sea` and the sea refuses the
/// amplitude and periods, as before.
#[test]
fn sea_flags_come_from_the_table_and_quote_its_range() {
    for f in tlp_surge::inputs::SEA_FIELDS {
        let (lo, _, lo_included) = f.bounds.unwrap();
        let bad = if lo_included { lo - 0.5 } else { lo };
        let (code, out, err) = tlp(&["sea", f.flag, &bad.to_string(), "--method", "plain"]);
        assert_eq!(code, 2, "{}", f.flag);
        assert!(out.is_empty());
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with(&format!("error: {}: ", f.flag.trim_start_matches("--"))), "{err}");
        assert!(err.trim_end().ends_with(&format!("valid range is {}", f.range)), "{}: {err}", f.flag);
        for cmd in ["curve", "hydro", "field"] {
            let (code, _, err) = tlp(&[cmd, f.flag, "1"]);
            assert_eq!(code, 2);
            assert!(err.contains(&format!("'{}' applies to 'tlp sea' only", f.flag)), "{cmd}: {err}");
        }
    }
    let (code, _, err) = tlp(&["sea", "--gamma", "0.5"]);
    assert_eq!(code, 2);
    assert_eq!(err.trim_end(), "error: gamma: 0.5 is out of range; valid range is [1, 20]");
    // Every sea flag reaches the solver: the JSON echoes the values given.
    let (code, out, err) = tlp(&["sea", "--hs=0.3", "--tp", "8.5", "--gamma", "2.5", "--duration", "7200", "--method", "plain"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for (k, want) in [("hs", 0.3), ("tp", 8.5), ("gamma", 2.5), ("duration", 7200.0)] {
        assert_eq!(v["sea"][k].as_f64(), Some(want), "{k}");
    }
}

/// A Galerkin inset below 20ℓ/(50 000π) (2.3 mm in the base geometry) gets
/// the truncated gap series: every point says so and the CLI warns, naming
/// the parameter; at the page's smallest inset (0.01 m) the series is
/// converged and nothing is flagged.
#[test]
fn a_truncated_gap_series_is_flagged_and_warned_about() {
    let (code, out, err) = tlp(&["curve", "--periods", "8", "--inset", "0.002"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["points"][0]["gap_truncated"], true);
    assert!(err.starts_with("warning: inset: 0.002 m is below") && err.contains("1200 modes"), "{err}");
    for args in [&["curve", "--periods", "8", "--inset", "0.01"][..], &["curve", "--periods", "8", "--inset", "0.002", "--method", "plain"][..]] {
        let (code, out, err) = tlp(args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["points"][0]["gap_truncated"], false, "{args:?}");
        assert!(err.is_empty(), "{args:?}: {err}");
    }
}

/// `tlp sea` reports `gap_truncated` where the curve does: below
/// 20ℓ/(50 000π) (0.0023 m in the base geometry) it says so and warns; at
/// 0.05 m (2292 modes at ℓ = 18 m) and at the default inset it is
/// converged and silent.
#[test]
fn the_sea_state_flags_its_truncated_gap_series() {
    let (code, out, err) = tlp(&["sea", "--hs", "2", "--tp", "8", "--inset", "0.002"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["gap_truncated"], true);
    assert!(err.starts_with("warning: inset: 0.002 m is below"), "{err}");
    for inset in [None, Some("0.05")] {
        let mut args = vec!["sea", "--hs", "2", "--tp", "8"];
        if let Some(e) = inset {
            args.extend(["--inset", e]);
        }
        let (code, out, err) = tlp(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["gap_truncated"], false, "inset {inset:?}");
        assert!(err.is_empty(), "{err}");
    }
}

/// `tlp hydro --format csv`: a header naming the JSON fields, one row per
/// period, and every value equal to the JSON output's (the two formats print
/// the same records); the added mass is REFERENCE.md's (N = 15, T = 4 s).
#[test]
fn hydro_csv_equals_the_json_records() {
    let args = ["hydro", "--periods", "4,8", "--modes", "15", "--method", "plain"];
    let (code, csv, err) = tlp(&[&args[..], &["--format", "csv"]].concat());
    assert_eq!(code, 0, "{err}");
    let (code, json, _) = tlp(&args);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let pts = v["points"].as_array().unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + pts.len(), "{csv}");
    let header: Vec<&str> = lines[0].split(',').collect();
    assert!(header.contains(&"added_mass") && header.contains(&"period"), "{}", lines[0]);
    for (row, p) in lines[1..].iter().zip(pts) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), header.len(), "{row}");
        for (name, cell) in header.iter().zip(&cells) {
            let want = &p[*name];
            match want.as_f64() {
                // serde_json's default float parser may be one ulp off the
                // correctly rounded value that str::parse gives.
                Some(x) => assert!((cell.parse::<f64>().unwrap() - x).abs() <= 2.0 * f64::EPSILON * x.abs(), "{name}: csv {cell} vs json {want}"),
                None if want.is_null() => assert_eq!(*cell, "", "{name}"),
                None => assert_eq!(*cell, want.as_str().map_or(want.to_string(), str::to_string), "{name}"),
            }
        }
    }
    let added_mass: f64 = lines[1].split(',').nth(header.iter().position(|h| *h == "added_mass").unwrap()).unwrap().parse().unwrap();
    let e = (added_mass - 5655.965).abs() / 5655.965;
    eprintln!("hydro csv added mass at T = 4 s: {added_mass} (relative error against REFERENCE.md {e:.1e})");
    // Measured 3.0e-8 (the table's 7 digits round by up to 8.8e-8).
    assert!(e < 9e-8, "{e:e}");
}

/// An unknown command and no arguments: a clear message, exit code 2, no
/// panic and no output on stdout for the error.
#[test]
fn unknown_command_and_no_arguments_exit_2() {
    let (code, out, err) = tlp(&["curvee", "--periods", "4"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(out.is_empty(), "{out}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("command:") && err.contains("'curvee' is unknown") && err.contains("curve, hydro, field, sea, nonlinear, fields"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // No arguments: the usage (on stdout) and a non-zero exit.
    let (code, out, err) = tlp(&[]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(out.contains("tlp curve") && out.contains("tlp hydro") && out.contains("tlp sea"), "{out}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn nonlinear_json_has_the_three_answers_and_its_lorentz_is_the_curve() {
    let (code, out, _) = tlp(&["nonlinear", "--periods", "8,11", "--harmonics", "5", "--cd", "2", "--amplitude", "0.5"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (code, curve, _) = tlp(&["curve", "--periods", "8,11", "--cd", "2", "--amplitude", "0.5"]);
    assert_eq!(code, 0);
    let c: serde_json::Value = serde_json::from_str(&curve).unwrap();
    assert_eq!(v["harmonics"], 5);
    for (p, q) in v["points"].as_array().unwrap().iter().zip(c["points"].as_array().unwrap()) {
        assert_eq!(p["lorentz"]["surge_over_a"], q["response"]);
        assert_eq!(p["lorentz"]["rd"][0], q["rd1"]);
        let hb = &p["harmonic_balance"];
        for f in ["surge_over_a", "harmonics", "peak_over_a", "drag_peak", "harmonics_used", "iterations", "residual", "converged", "truncation_estimate"] {
            assert!(hb.get(f).is_some(), "missing harmonic_balance.{f}");
        }
        assert_eq!(hb["harmonics"].as_array().unwrap().len(), 3);
        assert!(hb["converged"].as_bool().unwrap() && p["first_harmonic"]["converged"].as_bool().unwrap());
        let s1 = hb["harmonics"][0]["re"].as_f64().unwrap().hypot(hb["harmonics"][0]["im"].as_f64().unwrap());
        assert!((s1 / 0.5 - hb["surge_over_a"].as_f64().unwrap()).abs() < 1e-12 * s1);
    }
    let (code, out, _) = tlp(&["nonlinear", "--periods", "8", "--harmonics", "3", "--period", "8", "--series"]);
    assert_eq!(code, 0, "series");
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(s["t"].as_array().unwrap().len(), s["surge_exact"].as_array().unwrap().len());
    assert_eq!(s["drag"].as_array().unwrap().len(), 3);
    assert_eq!(s["nodes"]["z"].as_array().unwrap().len(), s["nodes"]["exact"].as_array().unwrap().len());
}

#[test]
fn nonlinear_bad_input_exits_2_with_one_line_naming_the_parameter() {
    for (args, name) in [
        (vec!["nonlinear", "--harmonics", "4"], "harmonics:"),
        (vec!["nonlinear", "--harmonics", "x"], "harmonics:"),
        (vec!["nonlinear", "--mass", "-1"], "mass:"),
        (vec!["nonlinear", "--series"], "period:"),
        (vec!["nonlinear", "--period", "8"], "period:"),
        (vec!["curve", "--harmonics", "3"], "harmonics:"),
        (vec!["nonlinear", "--period", "8", "--series", "--format", "csv"], "format:"),
    ] {
        let (code, out, err) = tlp(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(out.is_empty());
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with(&format!("error: {name}")), "{args:?}: {err}");
    }
    assert_eq!(tlp(&["curve", "--mass", "-1"]).2, tlp(&["nonlinear", "--mass", "-1"]).2);
}

/// `tlp sea --series`: the realisation's columns as JSON (the solver's
/// series, value for value) and as CSV (the same numbers), and its named
/// errors.
#[test]
fn sea_series_prints_the_realisation_as_json_and_csv() {
    use tlp_surge::sea::{realisation::DEFAULT_COMPONENTS, SeaState};
    let args = ["sea", "--series", "--duration", "300", "--seed", "42", "--dt", "0.5"];
    let (code, out, err) = tlp(&args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let columns = ["t", "eta_left", "eta_right", "zeta", "tether1_mid", "tether2_mid"];
    let col = |name: &str| -> Vec<f64> { v[name].as_array().unwrap_or_else(|| panic!("{name}")).iter().map(|x| x.as_f64().unwrap()).collect() };
    assert_eq!(v["seed"], 42);
    assert_eq!(v["components"], DEFAULT_COMPONENTS);
    assert_eq!(col("t").len(), 601);
    assert_eq!(col("t")[600], 300.0);
    // The library's series for the same inputs.
    let i = tlp_surge::inputs::Inputs::default();
    let g = i.geometry().unwrap();
    let d = i.dynamics(&g).unwrap();
    let sea = SeaState { duration: 300.0, ..SeaState::default() };
    let lib = tlp_surge::sweep::Solver::new().sea_series(&g, &d, &sea, 42, DEFAULT_COMPONENTS, Some(0.5)).unwrap();
    let lib_cols = [&lib.t, &lib.eta_left, &lib.eta_right, &lib.zeta, &lib.tether1_mid, &lib.tether2_mid];
    let mut worst = 0.0f64;
    for (name, want) in columns.iter().zip(lib_cols) {
        for (a, b) in col(name).iter().zip(want) {
            worst = worst.max((a - b).abs());
        }
        assert_eq!(col(name).len(), want.len());
    }
    eprintln!("tlp sea --series against the solver: max |Δ| {worst:.1e} m");
    assert!(worst <= 1e-15, "{worst}");
    assert_eq!(v["surge_maxima"]["count"], lib.surge_maxima.count);
    // CSV: the header and the same numbers (shortest round-trip decimals).
    let (code, csv, err) = tlp(&[&args[..], &["--format", "csv"]].concat());
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], columns.join(","));
    assert_eq!(lines.len(), 602);
    for (k, line) in lines[1..].iter().enumerate() {
        for (cell, want) in line.split(',').zip(lib_cols) {
            assert_eq!(cell.parse::<f64>().unwrap().to_bits(), want[k].to_bits(), "row {k}: {cell}");
        }
    }
}

#[test]
fn sea_series_flags_are_named_errors() {
    for (args, name, words) in [
        (&["sea", "--series", "--seed", "-1"][..], "seed", "valid range is whole numbers 0 to 9007199254740991"),
        (&["sea", "--series", "--seed", "1.5"][..], "seed", "is not a whole number"),
        (&["sea", "--series", "--seed", "x"][..], "seed", "is not a number"),
        (&["sea", "--series", "--components", "100"][..], "components", "valid range is whole numbers 200 to 4096"),
        (&["sea", "--series", "--dt", "0"][..], "dt", "valid range is (0, 10] s"),
        (&["sea", "--series", "--duration", "3000", "--dt", "0.001"][..], "dt", "at most 2000000"),
        (&["sea", "--series", "--duration", "0"][..], "duration", "valid range"),
        (&["sea", "--seed", "3"][..], "seed", "'tlp sea --series' only"),
        (&["curve", "--series", "--periods", "4"][..], "series", "'tlp sea' only"),
        (&["curve", "--seed", "3", "--periods", "4"][..], "seed", "'tlp sea' only"),
    ] {
        let (code, out, err) = tlp(args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(err.starts_with(&format!("error: {name}: ")) && err.contains(words), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}
