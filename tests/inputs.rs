//! The one table of parameters (src/inputs.rs): its sea group is the
//! `SeaState`'s defaults and validation, and the table's range words are
//! what the errors quote.
use tlp_surge::inputs::{all_fields, any_field, range_of, FieldDefault, Section, FIELDS, SEA_FIELDS, TP_MAX};
use tlp_surge::sea::SeaState;

/// The sea rows are the SeaState's fields, in its order, and their defaults
/// are `SeaState::default()`.
#[test]
fn sea_rows_are_the_sea_state_and_its_defaults() {
    let d = serde_json::to_value(SeaState::default()).unwrap();
    let keys: Vec<&str> = d.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys, SEA_FIELDS.iter().map(|f| f.name).collect::<Vec<_>>());
    for f in SEA_FIELDS {
        assert_eq!(f.section, Section::Sea, "{}", f.name);
        assert_eq!(f.flag, format!("--{}", f.name), "{}", f.name);
        let FieldDefault::Number(v) = f.default else { panic!("{}: a numeric default", f.name) };
        assert_eq!(d[f.name].as_f64(), Some(v), "{}", f.name);
        // A default sea state is valid, and setting a field by name sets it.
        let mut s = SeaState::default();
        s.set(f.name, 2.0 * v).unwrap();
        assert_eq!(serde_json::to_value(s).unwrap()[f.name].as_f64(), Some(2.0 * v));
    }
    SeaState::default().validate().unwrap();
    assert!(SeaState::default().set("height", 1.0).is_none());
    // The sea group is not part of Inputs (its names never reach `curve`).
    for f in SEA_FIELDS {
        assert!(FIELDS.iter().all(|g| g.name != f.name && g.flag != f.flag), "{} is in both tables", f.name);
    }
    assert_eq!(all_fields().count(), FIELDS.len() + SEA_FIELDS.len() + tlp_surge::fields::SERIES_FIELDS.len());
    assert_eq!(any_field("tp").unwrap().bounds.unwrap().1, TP_MAX);
    assert_eq!(tlp_surge::sea::TP_MAX, TP_MAX);
}

/// Every fixed bound of a sea row is exactly where `SeaState::validate`
/// starts refusing, the error names the row and quotes its range.
#[test]
fn sea_bounds_are_where_validation_refuses() {
    for f in SEA_FIELDS {
        let (lo, hi, lo_included) = f.bounds.expect("fixed bounds");
        let with = |v: f64| {
            let mut s = SeaState::default();
            s.set(f.name, v).unwrap();
            s.validate()
        };
        let below = if lo_included { lo - lo.abs().max(1.0) * 1e-9 } else { lo };
        for bad in [below, hi * (1.0 + 1e-9), f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = with(bad).expect_err(f.name);
            assert_eq!(e.parameter, f.name, "{e}");
            assert!(e.message.ends_with(&format!("valid range is {}", f.range)), "{e}");
            assert_eq!(range_of(e.parameter), Some(f.range));
        }
        with(hi).unwrap_or_else(|e| panic!("{} = {hi} is valid: {e}", f.name));
        let inside = if lo_included { lo } else { lo + (hi - lo) * 1e-6 };
        with(inside).unwrap_or_else(|e| panic!("{} = {inside} is valid: {e}", f.name));
    }
}

/// The range words name the same numbers as the fixed bounds (the one place
/// a range is written twice, as words and as numbers, is checked here).
#[test]
fn range_words_quote_the_bounds() {
    let show = |v: f64| {
        let s = format!("{v:e}").replace("e0", "");
        let plain = format!("{v}");
        if plain.len() <= s.len() { plain } else { s }
    };
    for f in all_fields() {
        let Some((lo, hi, lo_included)) = f.bounds else { continue };
        if f.range.starts_with("whole numbers") {
            assert_eq!(f.range, format!("whole numbers {lo} to {hi}"), "{}", f.name);
            continue;
        }
        let open = if lo_included { "[" } else { "(" };
        let want = format!("{open}{}, {}]", show(lo), show(hi));
        assert!(f.range.starts_with(&want), "{}: range {:?} should start with {want:?}", f.name, f.range);
        if !f.unit.is_empty() {
            assert!(f.range[want.len()..].starts_with(&format!(" {}", f.unit)), "{}: {:?} names the unit {}", f.name, f.range, f.unit);
        }
    }
}

/// `range_of` answers for the fields of both tables, nothing for a call's
/// own argument.
#[test]
fn range_of_covers_the_table_only() {
    for f in all_fields() {
        assert_eq!(range_of(f.name), Some(f.range));
    }
    for arg in ["period", "x", "z", "inputs", "sea", "command"] {
        assert_eq!(range_of(arg), None, "{arg}");
    }
}

/// The material field's values in the table are the preset names.
#[test]
fn material_range_lists_the_presets() {
    let names: Vec<&str> = tlp_surge::params::MATERIALS.iter().map(|m| m.name).collect();
    assert_eq!(any_field("material").unwrap().range, names.join(", "));
    for m in tlp_surge::params::MATERIALS {
        assert_eq!(tlp_surge::params::material(m.name).unwrap(), m);
        assert!(!m.label.is_empty() && m.label.eq_ignore_ascii_case(m.name), "{m:?}");
    }
}

/// The table's defaults are the paper's base case as docs/model.md §1
/// lists it (written out here, not read from the code), and
/// `Geometry::default()` / `Dynamics::default()`, which are built from the
/// table, resolve to it (nylon tethers: E and ρt from the preset).
#[test]
fn defaults_are_the_documented_base_case() {
    use tlp_surge::inputs::Inputs;
    use tlp_surge::params::{Dynamics, FluidMethod, Geometry};
    let g = Geometry::default();
    assert_eq!((g.depth, g.draft, g.half_width, g.gravity, g.modes), (20.0, 2.0, 4.0, 9.81, 15));
    assert_eq!(g.method, FluidMethod::Galerkin { basis: 9 });
    let d = Dynamics::default();
    assert_eq!((d.mass, d.amplitude, d.diameter, d.cd, d.cm, d.damping, d.inset), (1000.0, 0.1, 0.0508, 1.0, 2.0, 0.0, 0.1));
    assert_eq!((d.youngs, d.tether_density, d.water_density), (2.0e9, 1140.0, 1025.0));
    let inp = Inputs::default();
    assert_eq!((inp.material.as_str(), inp.method.as_str()), ("nylon", "galerkin"));
    assert_eq!((inp.period_min, inp.period_max, inp.points), (2.0, 20.0, 50.0));
    assert_eq!(inp.resolve().unwrap(), (g, d, inp.period_list().unwrap()));
    // The sea group as README "Sea state" and docs/model.md §15 state it:
    // Hs = 0.2 m (2A), Tp = 9.6 s, γ = 3.3, a 3-hour storm.
    let sea: Vec<Option<f64>> = SEA_FIELDS.iter().map(|f| f.default_number()).collect();
    assert_eq!(sea, [Some(0.2), Some(9.6), Some(3.3), Some(10800.0)]);
}

/// Every fixed bound of an input row is checked by the row itself: the
/// error for a value just outside it (or NaN) names the field and ends with
/// the row's range words, the same words `tlp --help`, `fields()` and the
/// page's tooltip show.
#[test]
fn input_errors_quote_the_tables_range() {
    use tlp_surge::inputs::Inputs;
    for f in FIELDS {
        let Some((lo, hi, lo_included)) = f.bounds else { continue };
        let below = if lo_included { lo - lo.abs().max(1.0) * 1e-9 - 1e-12 } else { lo };
        for bad in [below, hi * (1.0 + 1e-9), f64::NAN] {
            let mut i = Inputs { period_max: 1.0e4, ..Inputs::default() };
            i.set_text(f.name, &bad.to_string()).unwrap();
            let mut errors = vec![i.resolve().map(|_| ()).expect_err(f.name)];
            // `tlp hydro` takes the geometry, periods and the water density.
            if f.section != Section::Dynamics {
                errors.push(i.hydro().map(|_| ()).expect_err(f.name));
            }
            for e in errors {
                assert_eq!(e.parameter, f.name, "{e}");
                assert!(e.message.ends_with(&format!("valid range is {}", f.range)), "{}: {e}", f.name);
                assert_eq!(range_of(e.parameter), Some(f.range));
            }
        }
    }
}
