//! `tlp`: command-line front end of tlp-surge (see `tlp --help`).
//!
//! Invalid input exits with code 2 and one line on stderr naming the
//! parameter (as its flag, `half-width`) and its valid range. The input
//! flags, their help and the flag → field mapping come from
//! [`tlp_surge::inputs::FIELDS`] and its sea group
//! [`tlp_surge::inputs::SEA_FIELDS`]; `tlp fields` prints both as JSON.

use std::process::ExitCode;
use tlp_surge::inputs::{all_fields, any_field, field_by_flag, FieldDefault, Inputs, Section};
use tlp_surge::params::MATERIALS;
use tlp_surge::params::ParamError;
use tlp_surge::sweep::Solver;

const USAGE: &str = "\
tlp - dragged surge vibration of a 2D tension-leg platform (per metre of platform, SI units)

USAGE:
  tlp curve [FLAGS] (--periods T1,T2,... | --period-min S --period-max S --points N) [--format json|csv]
  tlp hydro [GEOMETRY FLAGS] [--modes N] [--water-density KG_M3] (periods as above) [--format json|csv]
  tlp field --period T [every curve flag] [--x LIST] [--z LIST]
  tlp sea --hs M --tp S [--gamma X] [--duration S] [every curve flag except --amplitude and the periods] [--format json|csv]
  tlp sea ... --series [--seed S] [--components N] [--dt S] [--format json|csv]   (one realisation over the duration)
  tlp fields   (the input fields, the sea group included, as JSON: name, flag, unit, range, default, help)
  tlp --help
";

const OUTPUT: &str = "\
OUTPUT:
  --format json|csv    [json]
  curve JSON: {\"method\",\"points\":[{\"period\",\"omega\",\"k\",\"reflection\",\"transmission\",\"response\",\"phase\",\"wave_force_re\",\"wave_force_im\",
    \"reflection_no_drag\",\"transmission_no_drag\",\"response_no_drag\",\"rd1\",\"rd2\",\"iterations\",\"converged\",\"status\",\"residual\",\"gap_truncated\"}]}
    response = |S|/A; phase of S in degrees relative to the incident elevation at x = 0; rd in m;
    wave_force_re/im: the wave force on the walls F_w/A in the same phase reference (N/m^2);
    *_no_drag drop the tether loads F_d1, F_d2 and keep the elastic K*.
    gap_truncated: the Galerkin gap series at the tethers is truncated (inset below
    20l/(50000 pi)), so the drag results are not converged in the mode count (also a warning).
  hydro JSON: {\"method\",\"points\":[{\"period\",\"omega\",\"k\",\"added_mass\",\"radiation_damping\",\"excitation_force\",
    \"fixed_reflection\",\"fixed_transmission\"}]}  (kg/m, N s/m^2, |F_exc|/A in N/m^2)

FIELD (the page's animated scene at one period; JSON only):
  --period S           wave period T, s (0 < T <= 1e4); reuses nothing, solves this one period
  --x LIST             comma-separated free-surface points x, m, each |x| >= b (at most 10000)
                       [3 wavelengths each side, graded towards the walls, both walls included]
  --z LIST             comma-separated tether heights z, m, in [-h, -d] (at most 10000)  [41 from -h to -d]
  field JSON: {\"method\",\"period\",\"omega\",\"k\",\"wavelength\",\"depth\",\"draft\",\"half_width\",\"tether_x\",\"x\",\"z\",
    \"drag\":{\"status\",\"surge\":{\"re\",\"im\"},\"eta\":{\"re\":[..],\"im\":[..]},\"tether1\",\"tether2\",\"reflection\",
    \"transmission\",\"rd\":[Rd1,Rd2]}, \"no_drag\":{same without \"rd\"}}
    complex amplitudes with time factor e^{-i sigma t}: the value at time t is re cos(sigma t) + im sin(sigma t);
    eta(x) = free surface (incident + reflected + evanescent left, transmitted + evanescent right),
    tether1/2 = deflections at x = -b+eps, b-eps (zero at the anchor, S at the top), surge = S, all m;
    no_drag: S without tether loads, tethers as strings at Rd = 0 moved by that S; null where a
    tether string resonance leaves no bounded answer (status says so).

SEA OUTPUT (tlp sea; the sea-state flags are under SEA above):
  sea JSON: {\"method\",\"sea\":{\"hs\",\"tp\",\"gamma\",\"m0\",\"duration\"},\"surge\":{\"m0\",\"m2\",\"significant_amplitude\",\"tz\",\"mpm\"},
    \"surge_no_drag\":{same},\"beta\":[b1,b2],\"iterations\",\"converged\",\"status\",\"residual\",\"accuracy\",\"gap_truncated\",
    \"spectrum\":[{\"omega\",\"s_eta\",\"s_surge\",\"s_surge_no_drag\"}]}  (m^2 s, m, s, m/s); csv prints the spectrum.
    beta_j = sigma Rd_j: equivalent drag velocity of tether j, the same at every frequency (Rd_j = beta_j/omega).
  sea --series JSON: {\"method\",\"seed\",\"components\",\"dt\",\"duration\",\"surge\":{as above},\"t\":[..],\"eta_left\":[..],
    \"eta_right\",\"zeta\",\"tether1_mid\",\"tether2_mid\",\"surge_maxima\":{\"count\",\"significant_amplitude\",\"m0\",\"largest\",\"values\"}}
    one random-phase realisation of the linearised response over t = 0..duration (s): eta at x = -b and +b,
    surge zeta, tether deflections at their mid-points z = -(h+d)/2 (m); csv: the columns
    t,eta_left,eta_right,zeta,tether1_mid,tether2_mid. The same seed gives the same series (and the page's).
    surge_maxima: the largest zeta between zero up-crossings; significant_amplitude = mean of their highest third.

Invalid input: exit code 2 and one line on stderr naming the parameter and its valid range.
Example: tlp curve --material gfrp --periods 6,8,10
";

/// `tlp --help`: the usage, one section per [`Section`] with a line per
/// row of the table (`all_fields`: flag, value, help, default; the material
/// presets' values from `MATERIALS`), then the output and
/// field-command notes.
fn help() -> String {
    let mut out = String::from(USAGE);
    for (section, title) in [
        (Section::Geometry, "GEOMETRY (all commands):"),
        (Section::Dynamics, "DYNAMICS (curve and field):"),
        (Section::Periods, "PERIODS:"),
        (Section::Sea, "SEA (tlp sea only; a JONSWAP sea, stochastic linearisation of the tether drag, docs/model.md §15):"),
        (Section::Series, "SERIES (tlp sea --series only; a random-phase realisation over the sea's --duration):"),
    ] {
        out.push('\n');
        out.push_str(title);
        out.push('\n');
        for f in all_fields().filter(|f| f.section == section) {
            let mut line = format!("  {} {}", f.flag, f.value);
            let pad = |line: &mut String, col: usize| {
                let n = col.saturating_sub(line.chars().count()).max(2);
                line.push_str(&" ".repeat(n));
            };
            let mut parts = f.help.split('\n');
            pad(&mut line, 23);
            line.push_str(parts.next().unwrap_or_default());
            for more in parts {
                line.push('\n');
                line.push_str(&" ".repeat(23));
                line.push_str(more);
            }
            let default = match f.default {
                FieldDefault::Number(v) => Some(v.to_string()),
                FieldDefault::Text(t) => Some(t.to_string()),
                FieldDefault::Absent => None,
            };
            if let Some(d) = default {
                let last = line.rsplit('\n').next().map_or(0, |l| l.chars().count());
                line.push_str(&" ".repeat(65usize.saturating_sub(last).max(2)));
                line.push_str(&format!("[{d}]"));
            }
            out.push_str(&line);
            out.push('\n');
            if f.name == "material" {
                // The presets' values from their one table (MATERIALS).
                for m in MATERIALS {
                    out.push_str(&format!("{:23}{}: E {} GPa, {} kg/m^3\n", "", m.name, m.youngs / 1e9, m.density));
                }
            }
        }
    }
    out.push('\n');
    out.push_str(OUTPUT);
    out
}

enum Command {
    Curve,
    Hydro,
    Field,
    Sea,
}

/// The flags of `tlp field` and `tlp sea` only.
#[derive(Default)]
struct FieldArgs {
    period: Option<f64>,
    x: Option<Vec<f64>>,
    z: Option<Vec<f64>>,
    sea: tlp_surge::sea::SeaState,
    /// `--series`, and the realisation's fields (seed, components, dt) by name.
    series: bool,
    realisation: Vec<(&'static str, f64)>,
}

impl FieldArgs {
    fn realisation_field(&self, name: &str) -> Option<f64> {
        self.realisation.iter().rev().find(|(n, _)| *n == name).map(|(_, v)| *v)
    }
}

fn list(flag: &'static str, v: &str) -> Result<Vec<f64>, ParamError> {
    v.split(',').filter(|s| !s.trim().is_empty()).map(|s| number(flag, s)).collect()
}

fn bad(parameter: &'static str, message: String) -> ParamError {
    ParamError { parameter, message }
}

fn number(flag: &'static str, v: &str) -> Result<f64, ParamError> {
    v.trim().parse::<f64>().map_err(|_| bad(flag, format!("'{v}' is not a number")))
}

/// Parses the flags after the command into inputs and the output format.
fn parse(cmd: &Command, args: &[String]) -> Result<(Inputs, bool, FieldArgs), ParamError> {
    let mut inp = Inputs::default();
    let mut field = FieldArgs::default();
    let mut csv = false;
    let mut i = 0;
    while i < args.len() {
        let flag = args[i].as_str();
        let (name, inline) = match flag.split_once('=') {
            Some((n, v)) => (n, Some(v.to_string())),
            None => (flag, None),
        };
        // The flags of the input fields come from the table; the others
        // (output format, the field command's point lists) are the CLI's own.
        let spec = field_by_flag(name);
        let key: &'static str = match (spec, name) {
            (Some(f), _) => f.name,
            (None, "--format") => "format",
            (None, "--period") => "period",
            (None, "--x") => "x",
            (None, "--z") => "z",
            (None, "--series") => "series",
            _ => return Err(bad("arguments", format!("unknown flag '{flag}'; see tlp --help"))),
        };
        if spec.is_some_and(|f| f.section == Section::Dynamics) && matches!(cmd, Command::Hydro) {
            return Err(bad(key, format!("'{name}' applies to 'tlp curve' and 'tlp field' only; hydro takes geometry, --modes, --water-density, periods and --format")));
        }
        if matches!(key, "period" | "x" | "z") && !matches!(cmd, Command::Field) {
            return Err(bad(key, format!("'{name}' applies to 'tlp field' only; see tlp --help")));
        }
        if key == "series" {
            if !matches!(cmd, Command::Sea) || inline.is_some() {
                return Err(bad("series", format!("'{flag}' applies to 'tlp sea' only and takes no value; see tlp --help")));
            }
            field.series = true;
            i += 1;
            continue;
        }
        let series_field = spec.is_some_and(|f| f.section == Section::Series);
        let sea_field = spec.is_some_and(|f| f.section == Section::Sea) || series_field;
        if sea_field && !matches!(cmd, Command::Sea) {
            return Err(bad(key, format!("'{name}' applies to 'tlp sea' only; see tlp --help")));
        }
        if matches!(cmd, Command::Sea) && (key == "amplitude" || spec.is_some_and(|f| f.section == Section::Periods)) {
            return Err(bad(key, format!("'{name}' does not apply to 'tlp sea' (the sea state sets the wave; the frequencies are chosen by the solver); see tlp --help")));
        }
        let value = match inline {
            Some(v) => v,
            None => {
                i += 1;
                args.get(i).cloned().ok_or_else(|| bad(key, format!("'{name}' needs a value; see tlp --help")))?
            }
        };
        match key {
            "format" => {
                csv = match value.as_str() {
                    "json" => false,
                    "csv" => true,
                    _ => return Err(bad("format", format!("'{value}' is unknown; valid values are json, csv"))),
                }
            }
            "period" => field.period = Some(number(key, &value)?),
            "x" => field.x = Some(list(key, &value)?),
            "z" => field.z = Some(list(key, &value)?),
            _ if series_field => field.realisation.push((key, number(key, &value)?)),
            _ if sea_field => field.sea.set(key, number(key, &value)?).expect("SEA_FIELDS are the SeaState's fields"),
            _ => inp.set_text(key, &value)?,
        }
        i += 1;
    }
    if let Some((name, _)) = field.realisation.first().filter(|_| !field.series) {
        return Err(bad(name, format!("'--{name}' applies to 'tlp sea --series' only; see tlp --help")));
    }
    if csv && matches!(cmd, Command::Field) {
        return Err(bad("format", "'csv' is not available for 'tlp field'; valid value is json".into()));
    }
    Ok((inp, csv, field))
}

/// CSV with a header row from serialised records (null → empty field).
fn to_csv<T: serde::Serialize>(rows: &[T]) -> String {
    let mut out = String::new();
    let values: Vec<serde_json::Value> = rows.iter().map(|r| serde_json::to_value(r).expect("plain records serialise")).collect();
    if let Some(serde_json::Value::Object(first)) = values.first() {
        out.push_str(&first.keys().cloned().collect::<Vec<_>>().join(","));
        out.push('\n');
        for v in &values {
            if let serde_json::Value::Object(map) = v {
                let cells: Vec<String> = map
                    .values()
                    .map(|c| match c {
                        serde_json::Value::Null => String::new(),
                        serde_json::Value::String(s) => s.clone(),
                        other => other.to_string(),
                    })
                    .collect();
                out.push_str(&cells.join(","));
                out.push('\n');
            }
        }
    }
    out
}

fn run(args: &[String]) -> Result<String, ParamError> {
    let cmd = match args.first().map(String::as_str) {
        Some("fields") if args.len() == 1 => return Ok(serde_json::to_string_pretty(&all_fields().collect::<Vec<_>>()).expect("plain records serialise") + "\n"),
        Some("curve") => Command::Curve,
        Some("hydro") => Command::Hydro,
        Some("field") => Command::Field,
        Some("sea") => Command::Sea,
        Some(other) => return Err(bad("command", format!("'{other}' is unknown; valid commands are curve, hydro, field, sea, fields (see tlp --help)"))),
        None => return Err(bad("command", "missing; valid commands are curve, hydro, field, sea, fields (see tlp --help)".into())),
    };
    let (inp, csv, field) = parse(&cmd, &args[1..])?;
    let mut solver = Solver::new();
    match cmd {
        Command::Curve => {
            let (g, d, p) = inp.resolve()?;
            let points = solver.curve(&g, &d, &p)?;
            if points.first().is_some_and(|p| p.gap_truncated) {
                truncation_warning("the Galerkin gap series", "the drag results are", d.inset, g.gap(), tlp_surge::fluid::galerkin::MAX_CONVERGED_GAP_MODES);
            }
            Ok(if csv { to_csv(&points) } else { serde_json::json!({ "method": g.method.name(), "points": points }).to_string() + "\n" })
        }
        Command::Hydro => {
            let (g, water_density, p) = inp.hydro()?;
            let points = solver.hydro(&g, &p, water_density)?;
            Ok(if csv { to_csv(&points) } else { serde_json::json!({ "method": g.method.name(), "points": points }).to_string() + "\n" })
        }
        Command::Field => {
            let (g, d, p) = inp.resolve()?;
            let period = field.period.ok_or_else(|| bad("period", "missing; 'tlp field' needs --period T, valid range (0, 1e4] s".into()))?;
            let request = tlp_surge::field::FieldRequest { x: field.x, z: field.z };
            let f = solver.field(&g, &d, &p, period, &request)?;
            Ok(serde_json::to_string(&f).expect("plain records serialise") + "\n")
        }
        Command::Sea => {
            field.sea.validate()?;
            let g = inp.geometry()?;
            let d = inp.dynamics(&g)?;
            if field.series {
                let (seed, components) = tlp_surge::sea::realisation::realisation_options(field.realisation_field("seed"), field.realisation_field("components"))?;
                let s = solver.sea_series(&g, &d, &field.sea, seed, components, field.realisation_field("dt"))?;
                return Ok(if csv { series_csv(&s) } else { serde_json::to_string(&s).expect("plain records serialise") + "\n" });
            }
            let r = solver.sea(&g, &d, &field.sea, &[])?;
            if r.gap_truncated {
                truncation_warning("the sea state's Galerkin gap series", "beta and the drag statistics are", d.inset, g.gap(), tlp_surge::fluid::galerkin::MAX_CONVERGED_GAP_MODES);
            }
            Ok(if csv { to_csv(&r.spectrum) } else { serde_json::to_string(&r).expect("plain records serialise") + "\n" })
        }
    }
}

/// The realisation's columns as CSV (t, eta_left, eta_right, zeta,
/// tether1_mid, tether2_mid; shortest round-trip decimals).
fn series_csv(s: &tlp_surge::sea::realisation::Series) -> String {
    use std::fmt::Write;
    let mut out = String::from("t,eta_left,eta_right,zeta,tether1_mid,tether2_mid\n");
    for k in 0..s.t.len() {
        let _ = writeln!(out, "{},{},{},{},{},{}", s.t[k], s.eta_left[k], s.eta_right[k], s.zeta[k], s.tether1_mid[k], s.tether2_mid[k]);
    }
    out
}

/// The stderr warning of a truncated gap series (`gap_truncated`): `series`
/// is truncated below the inset 20ℓ/(`modes` π) (m) of gap length `gap`.
fn truncation_warning(series: &str, results: &str, inset: f64, gap: f64, modes: usize) {
    use tlp_surge::fluid::galerkin::{GAP_TAIL_PHASE, TRUNCATED_GAP_MODES};
    eprintln!(
        "warning: inset: {inset} m is below 20l/({modes} pi) = {:.4} m: {series} is truncated at {TRUNCATED_GAP_MODES} modes at the tethers, so {results} not converged in the mode count (gap_truncated)",
        GAP_TAIL_PHASE * gap / (std::f64::consts::PI * modes as f64)
    );
}

/// Writes `text` to stdout; a closed pipe (`tlp curve | head`) ends the
/// output quietly instead of panicking as `print!` does.
fn write_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") || args.is_empty() {
        write_stdout(&help());
        return if args.is_empty() { ExitCode::from(2) } else { ExitCode::SUCCESS };
    }
    match run(&args) {
        Ok(out) => {
            write_stdout(&out);
            ExitCode::SUCCESS
        }
        Err(e) => {
            // The parameter as the user typed it: the flag of a field
            // (`half-width`), else the CLI's own name (`period`, `format`).
            let shown = any_field(e.parameter).map_or(e.parameter, |f| f.flag.trim_start_matches("--"));
            eprintln!("error: {shown}: {}", e.message);
            ExitCode::from(2)
        }
    }
}
