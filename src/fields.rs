//! The table of input fields, a leaf module that the inputs ([`crate::inputs`])
//! and their validation ([`crate::params`]) both read: per field its name
//! (`half_width`, also the JSON key and [`ParamError::parameter`]), CLI
//! flag, unit, valid range (in words, and as fixed numeric bounds where it
//! does not depend on other inputs), default, help, JSON type and section.
//! [`FIELDS`] are the fields of [`crate::inputs::Inputs`] in its order;
//! [`SEA_FIELDS`] the sea state's ([`crate::sea::SeaState`]).
//!
//! SI units. Failure modes: [`FieldSpec::check`] refuses a value outside
//! the row's fixed bounds with a [`ParamError`] naming the field and quoting
//! its range.

use serde::Serialize;

/// An input outside its valid range. `parameter` is the field name of
/// [`FIELDS`] (`half_width`, `mass`, `inset`), or the name of
/// a call's own argument (`period`, `x`, `z`); the CLI shows the flag
/// (`half-width`), the page and the bindings the field name.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The offending parameter's name.
    pub parameter: &'static str,
    /// Human-readable explanation with the valid range.
    pub message: String,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.parameter, self.message)
    }
}

impl std::error::Error for ParamError {}

/// Largest number of modes accepted for plain matching.
pub const MAX_MODES: usize = 2000;

/// Largest number of periods in a `period_min..period_max` range (`points`).
pub const MAX_POINTS: usize = 100_000;

/// Default Galerkin basis size M.
pub const DEFAULT_BASIS: usize = 9;

/// Largest Galerkin basis size accepted.
pub const MAX_BASIS: usize = 24;

/// Which part of the model a field feeds, and so which `tlp` commands take
/// it: geometry fields (and the water density) for `curve`, `hydro` and
/// `field`; dynamics for `curve` and `field`; periods for all three.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Section {
    /// The fluid problem's inputs (plus ρw, which `hydro` scales by).
    Geometry,
    /// Applied after the fluid solve (mass, wave, tethers).
    Dynamics,
    /// The period list.
    Periods,
    /// The sea state ([`SEA_FIELDS`], `tlp sea` only; not in [`Inputs`]).
    Sea,
    /// A realisation of the sea state ([`SERIES_FIELDS`], `tlp sea --series`).
    Series,
}

/// A field's default in [`Inputs::default`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum FieldDefault {
    /// A number.
    Number(f64),
    /// A name (`material`, `method`).
    Text(&'static str),
    /// Absent (null): set by another field (the material preset) or
    /// replaced by one (the period range).
    Absent,
}

/// One input field: its name in [`Inputs`] (and JSON, and the page), its
/// CLI flag, unit, valid range, default and help. The one source of every
/// parameter's spellings: the CLI derives its flags and help from it, the
/// bindings their field checks and `defaults()`, the page its defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FieldSpec {
    /// Field name (`half_width`); also [`ParamError::parameter`].
    pub name: &'static str,
    /// CLI flag (`--half-width`).
    pub flag: &'static str,
    /// The value's placeholder in `tlp --help` (`M`, `KG_M3`, `LIST`).
    pub value: &'static str,
    /// SI unit as the error messages write it ("" for pure numbers and names).
    pub unit: &'static str,
    /// The valid range (or values) in words; for `draft`, `mass`, `inset`
    /// and `period_max` it depends on other inputs.
    pub range: &'static str,
    /// Fixed numeric bounds `(lo, hi, lo_included)` where the range does
    /// not depend on other inputs (tested against the validation).
    pub bounds: Option<(f64, f64, bool)>,
    /// Default in [`Inputs::default`].
    pub default: FieldDefault,
    /// The help text (`tlp --help`; continuation lines after `\n`).
    pub help: &'static str,
    /// JSON type.
    pub kind: FieldKind,
    /// Which commands take it.
    pub section: Section,
}

#[allow(clippy::too_many_arguments)] // one row of the table, positional like the table itself
const fn spec(
    name: &'static str,
    flag: &'static str,
    value: &'static str,
    unit: &'static str,
    range: &'static str,
    bounds: Option<(f64, f64, bool)>,
    default: FieldDefault,
    help: &'static str,
    kind: FieldKind,
    section: Section,
) -> FieldSpec {
    FieldSpec { name, flag, value, unit, range, bounds, default, help, kind, section }
}

use FieldDefault::{Absent, Number as Num, Text as Txt};
use FieldKind::{Number, OptionalNumber, OptionalNumbers, Text};
use Section::{Dynamics as Dyn, Geometry as Geo, Periods as Per, Sea, Series};

/// Every field of [`Inputs`], in the struct's order (tested against it and
/// against the validation); [`Inputs::default`] is built from its defaults.
pub const FIELDS: &[FieldSpec] = &[
    spec("depth", "--depth", "M", "m", "(0, 1e4] m", Some((0.0, 1.0e4, false)), Num(20.0), "water depth h, m", Number, Geo),
    spec("draft", "--draft", "M", "m", "(0, depth) m, leaving a gap under the platform of at least 1e-6 of the depth", None, Num(2.0), "draft after pretension d, m (0 < d < h)", Number, Geo),
    spec("half_width", "--half-width", "M", "m", "(0, 1e4] m", Some((0.0, 1.0e4, false)), Num(4.0), "platform half-width b, m", Number, Geo),
    spec("mass", "--mass", "KG_M", "kg/m", "(0, 2 rho_w b d) kg/m: the tethers must stay in tension", None, Num(1000.0), "platform mass per metre M, kg/m", Number, Dyn),
    spec("amplitude", "--amplitude", "M", "m", "(0, 1e3] m", Some((0.0, 1.0e3, false)), Num(0.1), "incident wave amplitude A, m", Number, Dyn),
    spec("material", "--material", "NAME", "", "polyethylene, nylon, gfrp", None, Txt("nylon"), "tether material preset, sets E and the tether density", Text, Dyn),
    spec("youngs", "--youngs", "PA", "Pa", "(0, 1e13] Pa", Some((0.0, 1.0e13, false)), Absent, "tether Young's modulus E, Pa (overrides --material)", OptionalNumber, Dyn),
    spec("tether_density", "--tether-density", "KG_M3", "kg/m³", "(0, 1e5] kg/m³", Some((0.0, 1.0e5, false)), Absent, "tether density, kg/m^3 (overrides --material)", OptionalNumber, Dyn),
    spec("diameter", "--diameter", "M", "m", "(0, 100] m", Some((0.0, 100.0, false)), Num(0.0508), "tether diameter D, m", Number, Dyn),
    spec("cd", "--cd", "X", "", "[0, 100]", Some((0.0, 100.0, true)), Num(1.0), "tether drag coefficient Cd", Number, Dyn),
    spec("cm", "--cm", "X", "", "[0, 100]", Some((0.0, 100.0, true)), Num(2.0), "tether inertia coefficient Cm", Number, Dyn),
    spec("damping", "--damping", "N_S_M2", "N s/m²", "[0, 1e12] N s/m²", Some((0.0, 1.0e12, true)), Num(0.0), "tether structural damping C, N s/m^2", Number, Dyn),
    spec("inset", "--inset", "M", "m", "(0, half_width) m", None, Num(0.1), "tether inset from the wall eps, m (0 < eps < b)", Number, Dyn),
    spec("modes", "--modes", "N", "", "whole numbers 1 to 2000", Some((1.0, MAX_MODES as f64, true)), Num(15.0), "modes per series N (plain matching only)", Number, Geo),
    spec("method", "--method", "NAME", "", "galerkin, plain", None, Txt("galerkin"), "fluid solver: galerkin (converged, docs/model.md §10) or plain\n(the paper's eigenfunction matching, N modes)", Text, Geo),
    spec("basis", "--basis", "M", "", "whole numbers 1 to 24", Some((1.0, MAX_BASIS as f64, true)), Num(DEFAULT_BASIS as f64), "Galerkin basis functions per half problem", Number, Geo),
    spec("water_density", "--water-density", "KG_M3", "kg/m³", "(0, 1e5] kg/m³", Some((0.0, 1.0e5, false)), Num(1025.0), "water density rho_w, kg/m^3", Number, Geo),
    spec("gravity", "--gravity", "M_S2", "m/s²", "(0, 100] m/s²", Some((0.0, 100.0, false)), Num(9.81), "gravitational acceleration g, m/s^2", Number, Geo),
    spec("periods", "--periods", "LIST", "s", "(0, 1e4] s each, at least one", None, Absent, "comma-separated wave periods, s (replaces the range)", OptionalNumbers, Per),
    spec("period_min", "--period-min", "S", "s", "(0, 1e4] s", Some((0.0, 1.0e4, false)), Num(2.0), "first period, s", Number, Per),
    spec("period_max", "--period-max", "S", "s", "[period_min, 1e4] s", None, Num(20.0), "last period, s", Number, Per),
    spec("points", "--points", "N", "", "whole numbers 1 to 100000", Some((1.0, MAX_POINTS as f64, true)), Num(50.0), "number of periods, evenly spaced in period, both ends included", Number, Per),
];

/// Longest accepted peak period Tp (s): the top of the `tp` range; it also
/// fixes the low end of the sea's fluid range (`crate::sea::TP_MAX`).
pub const TP_MAX: f64 = 60.0;

/// The sea group of the table: the sea state ([`crate::sea::SeaState`],
/// same order as its fields). Not fields of [`Inputs`]: `tlp sea` takes
/// their flags, the other commands refuse them, and the bindings' `sea`
/// argument holds them. The `tp` bound is [`TP_MAX`] (tested).
pub const SEA_FIELDS: &[FieldSpec] = &[
    spec("hs", "--hs", "M", "m", "(0, 100] m", Some((0.0, 100.0, false)), Num(0.2), "significant wave height Hs = 4 sqrt(m0), m", Number, Sea),
    spec("tp", "--tp", "S", "s", "(0, 60] s", Some((0.0, TP_MAX, false)), Num(9.6), "peak period Tp, s", Number, Sea),
    spec("gamma", "--gamma", "X", "", "[1, 20]", Some((1.0, 20.0, true)), Num(3.3), "JONSWAP peak enhancement gamma (1 = Pierson-Moskowitz)", Number, Sea),
    spec("duration", "--duration", "S", "s", "(0, 1e7] s, and at least the zero-crossing period Tz", Some((0.0, 1.0e7, false)), Num(10800.0), "storm duration D for the most probable maximum, s (D >= Tz)", Number, Sea),
];

/// The realisation group ([`crate::sea::realisation`]): the phases' seed,
/// the component count and the series step; the series lasts the sea's
/// `duration`. `tlp sea --series` takes their flags, the bindings'
/// `sea_realisation` and `sea_series` requests their names.
pub const SERIES_FIELDS: &[FieldSpec] = &[
    spec("seed", "--seed", "S", "", "whole numbers 0 to 9007199254740991", Some((0.0, 9_007_199_254_740_991.0, true)), Num(1.0), "seed of the realisation's random phases", Number, Series),
    spec("components", "--components", "N", "", "whole numbers 200 to 4096", Some((200.0, 4096.0, true)), Num(256.0), "wave components summed (bins of equal weight in S_eta and S_zeta)", Number, Series),
    spec("dt", "--dt", "S", "s", "(0, 10] s, and at most 2000000 samples over the duration", Some((0.0, 10.0, false)), Absent, "time step of the series, s (default: 1/10 of the shortest component period)", OptionalNumber, Series),
];

/// Every row of the table: [`FIELDS`], [`SEA_FIELDS`], [`SERIES_FIELDS`].
pub fn all_fields() -> impl Iterator<Item = &'static FieldSpec> {
    FIELDS.iter().chain(SEA_FIELDS).chain(SERIES_FIELDS)
}

/// The field of [`Inputs`] called `name` ([`FIELDS`] only).
pub fn field(name: &str) -> Option<&'static FieldSpec> {
    FIELDS.iter().find(|f| f.name == name)
}

/// The row called `name` in either table ([`FIELDS`] or [`SEA_FIELDS`]).
pub fn any_field(name: &str) -> Option<&'static FieldSpec> {
    all_fields().find(|f| f.name == name)
}

/// The row (of either table) whose CLI flag is `flag` (`--half-width`, `--hs`).
pub fn field_by_flag(flag: &str) -> Option<&'static FieldSpec> {
    all_fields().find(|f| f.flag == flag)
}

/// The valid range in words of the parameter `parameter` (a
/// [`ParamError::parameter`]) from the table, `None` for a call's own
/// argument (`period`, `x`): the range as data beside the error's message.
pub fn range_of(parameter: &str) -> Option<&'static str> {
    any_field(parameter).map(|f| f.range)
}

impl FieldSpec {
    /// Checks `value` against the row's fixed [`FieldSpec::bounds`]
    /// (finite, inside them); the error names the field and quotes its
    /// `range`. A row without fixed bounds accepts any finite value here.
    pub fn check(&self, value: f64) -> Result<(), ParamError> {
        let inside = match self.bounds {
            Some((lo, hi, lo_included)) => (if lo_included { value >= lo } else { value > lo }) && value <= hi,
            None => true,
        };
        if value.is_finite() && inside {
            return Ok(());
        }
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        Err(ParamError { parameter: self.name, message: format!("{value}{unit} is out of range; valid range is {}", self.range) })
    }

    /// The default as a number (`None` for a name or an absent default).
    pub fn default_number(&self) -> Option<f64> {
        match self.default {
            FieldDefault::Number(v) => Some(v),
            _ => None,
        }
    }
}

/// The JSON type each field of [`Inputs`] takes (for boundaries that must
/// name the field whose value has the wrong type, before deserializing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FieldKind {
    /// A number (NaN and infinities pass here and are refused by validation).
    Number,
    /// A number or null (null = absent).
    OptionalNumber,
    /// A string.
    Text,
    /// A list of numbers or null.
    OptionalNumbers,
}

/// The kind of the field `name`, or `None` if [`Inputs`] has no such field.
pub fn field_kind(name: &str) -> Option<FieldKind> {
    field(name).map(|f| f.kind)
}

