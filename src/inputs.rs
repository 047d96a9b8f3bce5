//! One flat, named set of user inputs shared by the CLI and the page, with
//! the paper's base case as defaults, resolved into validated
//! [`Geometry`], [`Dynamics`] and a period list.
//!
//! [`FIELDS`] is the one table of the fields: name (`half_width`), CLI flag
//! (`--half-width`), unit, valid range, default and help. [`SEA_FIELDS`] is
//! its sea group (the sea state of `tlp sea` and the page's sea view: `hs`,
//! `tp`, `gamma`, `duration`), rows of the same type with
//! [`Section::Sea`]; [`crate::sea::SeaState`] takes its defaults and ranges
//! from it. A material preset sets E and ρt unless `youngs` /
//! `tether_density` are given. Periods come either as an explicit list or as
//! `period_min..period_max` with `points` values (both ends included).

pub use crate::fields::{all_fields, any_field, field, field_by_flag, field_kind, range_of, FieldDefault, FieldKind, FieldSpec, Section, FIELDS, SEA_FIELDS, TP_MAX};
use crate::params::{material, period_range, Dynamics, Geometry, ParamError};
use serde::{Deserialize, Serialize};

/// Raw inputs (SI units), every field optional in JSON.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct Inputs {
    /// h (m).
    pub depth: f64,
    /// d (m).
    pub draft: f64,
    /// b (m).
    pub half_width: f64,
    /// M (kg/m).
    pub mass: f64,
    /// A (m).
    pub amplitude: f64,
    /// "polyethylene", "nylon" or "gfrp".
    pub material: String,
    /// E override (Pa).
    pub youngs: Option<f64>,
    /// ρt override (kg/m³).
    pub tether_density: Option<f64>,
    /// D (m).
    pub diameter: f64,
    /// Cd.
    pub cd: f64,
    /// Cm.
    pub cm: f64,
    /// C (N s/m²).
    pub damping: f64,
    /// ε (m).
    pub inset: f64,
    /// N (plain matching).
    pub modes: f64,
    /// "galerkin" (default) or "plain".
    pub method: String,
    /// Galerkin basis size M.
    pub basis: f64,
    /// ρw (kg/m³).
    pub water_density: f64,
    /// g (m/s²).
    pub gravity: f64,
    /// Explicit periods (s); overrides the range.
    pub periods: Option<Vec<f64>>,
    /// Range start (s).
    pub period_min: f64,
    /// Range end (s).
    pub period_max: f64,
    /// Range point count.
    pub points: f64,
}

/// The numeric default of the row `name` of [`FIELDS`].
fn default_number(name: &str) -> f64 {
    field(name).and_then(FieldSpec::default_number).unwrap_or_else(|| panic!("FIELDS has a numeric default for `{name}`"))
}

/// The name default (`material`, `method`) of the row `name` of [`FIELDS`].
fn default_text(name: &str) -> String {
    match field(name).map(|f| f.default) {
        Some(FieldDefault::Text(t)) => t.into(),
        _ => panic!("FIELDS has a name default for `{name}`"),
    }
}

/// The table's defaults ([`FieldSpec::default`]): the one place they are
/// written. [`Geometry::default`] and [`Dynamics::default`] are these
/// resolved.
impl Default for Inputs {
    fn default() -> Self {
        let n = default_number;
        Inputs {
            depth: n("depth"),
            draft: n("draft"),
            half_width: n("half_width"),
            mass: n("mass"),
            amplitude: n("amplitude"),
            material: default_text("material"),
            youngs: None,
            tether_density: None,
            diameter: n("diameter"),
            cd: n("cd"),
            cm: n("cm"),
            damping: n("damping"),
            inset: n("inset"),
            modes: n("modes"),
            method: default_text("method"),
            basis: n("basis"),
            water_density: n("water_density"),
            gravity: n("gravity"),
            periods: None,
            period_min: n("period_min"),
            period_max: n("period_max"),
            points: n("points"),
        }
    }
}

fn number(parameter: &'static str, text: &str) -> Result<f64, ParamError> {
    text.trim().parse::<f64>().map_err(|_| ParamError { parameter, message: format!("'{text}' is not a number") })
}

fn whole(parameter: &'static str, v: f64, lo: usize, hi: usize) -> Result<usize, ParamError> {
    if v.is_finite() && v.fract() == 0.0 && v >= lo as f64 && v <= hi as f64 {
        Ok(v as usize)
    } else {
        Err(ParamError { parameter, message: format!("{v} is out of range; valid range is whole numbers {lo} to {hi}") })
    }
}

impl Inputs {
    /// Geometry only (validated).
    pub fn geometry(&self) -> Result<Geometry, ParamError> {
        let g = Geometry {
            depth: self.depth,
            draft: self.draft,
            half_width: self.half_width,
            gravity: self.gravity,
            modes: whole("modes", self.modes, 1, crate::fields::MAX_MODES)?,
            method: match self.method.to_ascii_lowercase().as_str() {
                "plain" => crate::params::FluidMethod::Plain,
                "galerkin" => crate::params::FluidMethod::Galerkin { basis: whole("basis", self.basis, 1, crate::fields::MAX_BASIS)? },
                other => return Err(ParamError { parameter: "method", message: format!("'{other}' is unknown; valid values are {}", field("method").expect("a field").range) }),
            },
        };
        g.validate()?;
        Ok(g)
    }

    /// Dynamics (validated against the geometry).
    pub fn dynamics(&self, geometry: &Geometry) -> Result<Dynamics, ParamError> {
        let mat = material(&self.material)?;
        let d = Dynamics {
            mass: self.mass,
            amplitude: self.amplitude,
            youngs: self.youngs.unwrap_or(mat.youngs),
            tether_density: self.tether_density.unwrap_or(mat.density),
            diameter: self.diameter,
            cd: self.cd,
            cm: self.cm,
            damping: self.damping,
            inset: self.inset,
            water_density: self.water_density,
        };
        d.validate(geometry)?;
        Ok(d)
    }

    /// Sets the field `name` from its text form (a CLI value): numbers,
    /// comma-separated numbers for `periods`, names as given. Range checks
    /// happen in [`Inputs::resolve`].
    pub fn set_text(&mut self, name: &str, text: &str) -> Result<(), ParamError> {
        let Some(f) = field(name) else {
            return Err(ParamError { parameter: "inputs", message: format!("unknown field `{name}`") });
        };
        let n = f.name;
        match n {
            "material" => self.material = text.into(),
            "method" => self.method = text.into(),
            "periods" => self.periods = Some(text.split(',').filter(|s| !s.trim().is_empty()).map(|s| number(n, s)).collect::<Result<_, _>>()?),
            "youngs" => self.youngs = Some(number(n, text)?),
            "tether_density" => self.tether_density = Some(number(n, text)?),
            _ => {
                let v = number(n, text)?;
                *match n {
                    "depth" => &mut self.depth,
                    "draft" => &mut self.draft,
                    "half_width" => &mut self.half_width,
                    "mass" => &mut self.mass,
                    "amplitude" => &mut self.amplitude,
                    "diameter" => &mut self.diameter,
                    "cd" => &mut self.cd,
                    "cm" => &mut self.cm,
                    "damping" => &mut self.damping,
                    "inset" => &mut self.inset,
                    "modes" => &mut self.modes,
                    "basis" => &mut self.basis,
                    "water_density" => &mut self.water_density,
                    "gravity" => &mut self.gravity,
                    "period_min" => &mut self.period_min,
                    "period_max" => &mut self.period_max,
                    "points" => &mut self.points,
                    other => unreachable!("FIELDS lists `{other}` without a setter"),
                } = v;
            }
        }
        Ok(())
    }

    /// What `hydro` needs, validated: the geometry, the water density and
    /// the period list.
    pub fn hydro(&self) -> Result<(Geometry, f64, Vec<f64>), ParamError> {
        let g = self.geometry()?;
        field("water_density").expect("a field").check(self.water_density)?;
        Ok((g, self.water_density, self.period_list()?))
    }

    /// The period list (validated).
    pub fn period_list(&self) -> Result<Vec<f64>, ParamError> {
        let p = match &self.periods {
            Some(p) => p.clone(),
            None => period_range(self.period_min, self.period_max, whole("points", self.points, 1, crate::fields::MAX_POINTS)?)?,
        };
        crate::params::validate_periods(&p)?;
        Ok(p)
    }

    /// The period list (validated), refused before it is built when it would
    /// hold more than `max` periods (a caller's cap on one request, such as
    /// the page's): parameter `points` for a range, `periods` for a list.
    pub fn period_list_capped(&self, max: usize) -> Result<Vec<f64>, ParamError> {
        match &self.periods {
            Some(p) if p.len() > max => Err(ParamError {
                parameter: "periods",
                message: format!("{} periods exceed the cap of {max} periods per request; valid range is 1 to {max} periods", p.len()),
            }),
            None if self.points > max as f64 && max < crate::fields::MAX_POINTS => Err(ParamError {
                parameter: "points",
                message: format!("{} is out of range; valid range is whole numbers 1 to {max} (the cap on one request)", self.points),
            }),
            _ => self.period_list(),
        }
    }

    /// Everything, validated, in the order geometry, dynamics, periods.
    pub fn resolve(&self) -> Result<(Geometry, Dynamics, Vec<f64>), ParamError> {
        let g = self.geometry()?;
        let d = self.dynamics(&g)?;
        let p = self.period_list()?;
        Ok((g, d, p))
    }
}

/// The paper's base case: the defaults of the table of fields
/// ([`FIELDS`], their one source), resolved.
impl Default for Geometry {
    fn default() -> Self {
        Inputs::default().geometry().expect("the table's defaults are a valid geometry")
    }
}

/// The paper's base case (nylon tethers): the defaults of the table of
/// fields ([`FIELDS`], their one source), resolved.
impl Default for Dynamics {
    fn default() -> Self {
        let inputs = Inputs::default();
        inputs.dynamics(&Geometry::default()).expect("the table's defaults are valid dynamics")
    }
}
