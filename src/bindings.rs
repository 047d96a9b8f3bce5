//! WebAssembly boundary (wasm32 only): converts JS objects to [`Inputs`] and
//! results back, and every error into a JS `Error` whose `message` names the
//! parameter and its valid range and whose `parameter` property holds the
//! parameter's name. No panic crosses: inputs are validated before solving,
//! and `console_error_panic_hook` reports anything unexpected.
//!
//! The stateful [`TlpSolver`] keeps the fluid solutions of the last geometry,
//! so a change of mass, amplitude, tether material, diameter, Cd, Cm,
//! damping or inset re-runs only the dynamics (`fluid_solves` counts real
//! fluid solves).

use crate::inputs::{all_fields, field_kind, range_of, FieldKind, Inputs, FIELDS};
use crate::params::ParamError;
use crate::sweep::Solver;
use serde::Serialize;
use wasm_bindgen::prelude::*;

mod worker;
pub use worker::{share, TlpWorker};

/// An `Error` with `message`, `parameter` (the field name) and, when the
/// table of fields has the parameter, `range` (its valid range in words,
/// [`crate::inputs::range_of`]).
pub(crate) fn js_error(parameter: &str, message: &str) -> JsValue {
    let e = js_sys::Error::new(message);
    let _ = js_sys::Reflect::set(&e, &JsValue::from_str("parameter"), &JsValue::from_str(parameter));
    if let Some(range) = range_of(parameter) {
        let _ = js_sys::Reflect::set(&e, &JsValue::from_str("range"), &JsValue::from_str(range));
    }
    e.into()
}

/// An `Error` whose `message` is `field: message`, whose `parameter` is
/// the field name (`half_width`) and whose `range` is the table's valid
/// range of that field: the page reads the field and its range as data.
impl From<ParamError> for JsValue {
    fn from(e: ParamError) -> JsValue {
        js_error(e.parameter, &e.to_string())
    }
}

/// The field names, comma-separated (for error messages).
/// A field request `undefined`/`null` or `{x?: number[], z?: number[]}`.
pub(crate) fn field_request(request: JsValue) -> Result<crate::field::FieldRequest, JsValue> {
    if request.is_undefined() || request.is_null() {
        return Ok(Default::default());
    }
    // As for the inputs: serde-wasm-bindgen ignores unknown fields.
    if request.is_object() {
        for key in js_sys::Object::keys(&js_sys::Object::from(request.clone())).iter() {
            let key = key.as_string().unwrap_or_default();
            if key != "x" && key != "z" {
                return Err(js_error("request", &format!("request: unknown field `{key}`, expected x, z")));
            }
        }
    }
    serde_wasm_bindgen::from_value(request).map_err(|e| js_error("request", &format!("request: {e}; expected {{x?: number[], z?: number[]}}")))
}

/// A sea state `{hs, tp, gamma, duration?}` (a missing field takes its
/// default from [`crate::inputs::SEA_FIELDS`]); a value that is not a number
/// is refused naming the field and its valid range. The solver judges the
/// numbers (NaN included) itself.
pub(crate) fn sea_state(sea_js: &JsValue) -> Result<crate::sea::SeaState, JsValue> {
    let names = || crate::inputs::SEA_FIELDS.iter().map(|f| f.name).collect::<Vec<_>>().join(", ");
    if !sea_js.is_object() || js_sys::Array::is_array(sea_js) {
        return Err(js_error("sea", &format!("sea: {} is not a sea state; expected {{{}}}", js_type(sea_js), names())));
    }
    let mut sea = crate::sea::SeaState::default();
    for key in js_sys::Object::keys(&js_sys::Object::from(sea_js.clone())).iter() {
        let key = key.as_string().unwrap_or_default();
        let value = js_sys::Reflect::get(sea_js, &JsValue::from_str(&key)).unwrap_or(JsValue::UNDEFINED);
        let Some(spec) = crate::inputs::SEA_FIELDS.iter().find(|f| f.name == key) else {
            return Err(js_error("sea", &format!("sea: unknown field `{key}`, expected one of {}", names())));
        };
        if value.is_undefined() && key == "duration" {
            continue;
        }
        match value.as_f64() {
            Some(v) => sea.set(spec.name, v).expect("SEA_FIELDS are the SeaState's fields"),
            None => return Err(js_error(spec.name, &format!("{}: {} is not a number; valid range is {}", spec.name, js_type(&value), spec.range))),
        }
    }
    Ok(sea)
}

fn field_names() -> String {
    FIELDS.iter().map(|f| f.name).collect::<Vec<_>>().join(", ")
}

/// How a JS value that has the wrong type is named in a message: `null`,
/// `missing`, `an array`, `an object`, `the text "…"` (24 characters at
/// most), or the value itself.
pub(crate) fn js_type(v: &JsValue) -> String {
    if v.is_null() {
        "null".into()
    } else if v.is_undefined() {
        "missing".into()
    } else if js_sys::Array::is_array(v) {
        "an array".into()
    } else if let Some(s) = v.as_string() {
        let short: String = s.chars().take(24).collect();
        let more = if s.chars().count() > 24 { "…" } else { "" };
        format!("the text \"{short}{more}\"")
    } else if v.is_object() {
        "an object".into()
    } else if let Some(b) = v.as_bool() {
        b.to_string()
    } else {
        format!("a value of type {}", v.js_typeof().as_string().unwrap_or_default())
    }
}

/// "; valid range is …" (or "; valid values are …" for a name) of the field `key`.
fn valid_range(key: &str, kind: FieldKind) -> String {
    match (range_of(key), kind) {
        (Some(r), FieldKind::Text) => format!("; valid values are {r}"),
        (Some(r), _) => format!("; valid range is {r}"),
        (None, _) => String::new(),
    }
}

/// Counts the JS input objects converted to [`Inputs`] (each one is one
/// validation) in this wasm instance: the page's tests read it to count one
/// validation per request.
static VALIDATIONS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Validations of JS input objects so far in this wasm instance (one per
/// `inputs` object converted; see [`TlpWorker::run`]).
#[wasm_bindgen]
pub fn validations() -> f64 {
    VALIDATIONS.load(std::sync::atomic::Ordering::Relaxed) as f64
}

fn inputs(v: JsValue) -> Result<Inputs, JsValue> {
    inputs_capped(v, None)
}

/// Converts a JS object to [`Inputs`]: every own key must be a field, and each
/// value must have the field's type (the error names the field and its valid
/// range); a `periods` array longer than `cap` is refused before it is copied.
pub(crate) fn inputs_capped(v: JsValue, cap: Option<usize>) -> Result<Inputs, JsValue> {
    VALIDATIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    if v.is_undefined() || v.is_null() {
        return Ok(Inputs::default());
    }
    if !v.is_object() || js_sys::Array::is_array(&v) {
        return Err(js_error("inputs", &format!("inputs: expected an object of named fields ({}), got {}", field_names(), js_type(&v))));
    }
    // serde-wasm-bindgen looks up only the known fields of a struct, so a
    // misspelt field would be silently ignored: check the object's own keys.
    for key in js_sys::Object::keys(&js_sys::Object::from(v.clone())).iter() {
        let key = key.as_string().unwrap_or_default();
        let Some(kind) = field_kind(&key) else {
            return Err(js_error("inputs", &format!("inputs: unknown field `{key}`, expected one of {}", field_names())));
        };
        let value = js_sys::Reflect::get(&v, &JsValue::from_str(&key)).unwrap_or(JsValue::UNDEFINED);
        let fits = match kind {
            FieldKind::Number => value.as_f64().is_some(),
            FieldKind::OptionalNumber => value.is_null() || value.is_undefined() || value.as_f64().is_some(),
            FieldKind::Text => value.as_string().is_some(),
            FieldKind::OptionalNumbers => value.is_null() || value.is_undefined() || js_sys::Array::is_array(&value),
        };
        if !fits {
            let what = match kind {
                FieldKind::Text => "is not a name".to_string(),
                FieldKind::OptionalNumbers => format!("is not a list of periods; valid range is 1 to {} periods", cap.unwrap_or(crate::params::MAX_POINTS)),
                _ => "is not a number".to_string(),
            };
            let range = if kind == FieldKind::OptionalNumbers { String::new() } else { valid_range(&key, kind) };
            return Err(js_error(&key, &format!("{key}: {} {what}{range}", js_type(&value))));
        }
        if kind == FieldKind::OptionalNumbers && js_sys::Array::is_array(&value) {
            let list = js_sys::Array::from(&value);
            let n = list.length() as usize;
            if let Some(cap) = cap.filter(|&c| n > c) {
                return Err(js_error("periods", &format!("periods: {n} periods exceed the cap of {cap} periods per request; valid range is 1 to {cap} periods")));
            }
            if let Some(bad) = list.iter().find(|t| t.as_f64().is_none()) {
                return Err(js_error("periods", &format!("periods: {} is not a number{}", js_type(&bad), valid_range("periods", kind))));
            }
        }
    }
    serde_wasm_bindgen::from_value(v).map_err(|e| js_error("inputs", &format!("inputs: {e}")))
}

pub(crate) fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsValue> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| js_error("output", &format!("output: {e}")))
}

#[derive(Serialize)]
struct Points<T> {
    points: T,
    fluid_solves: u64,
}

#[derive(Serialize)]
struct Validated {
    periods: Vec<f64>,
}

/// The solver's own validation of `inputs` (geometry, dynamics, period list)
/// without any fluid solve: `{periods: [...]}`, or an Error whose `parameter`
/// is the field name (`half_width`, `points`, ...) and whose message names it
/// and its valid range. A period list longer than `max_periods` (the caller's
/// cap on one request) is refused before it is built or copied.
#[wasm_bindgen]
pub fn validate_inputs(inputs_js: JsValue, max_periods: f64) -> Result<JsValue, JsValue> {
    if !(max_periods.is_finite() && max_periods >= 1.0 && max_periods.fract() == 0.0) {
        return Err(js_error("max_periods", &format!("max_periods: {max_periods} is out of range; valid range is whole numbers from 1")));
    }
    let cap = max_periods.min(1.0e9) as usize;
    let i = inputs_capped(inputs_js, Some(cap))?;
    let g = i.geometry()?;
    i.dynamics(&g)?;
    let periods = i.period_list_capped(cap)?;
    to_js(&Validated { periods })
}

/// The table of input fields ([`FIELDS`], then its sea group
/// [`crate::inputs::SEA_FIELDS`] with `section: "sea"`): `[{name, flag,
/// value, unit, range, bounds, default, help, kind, section}]`, so the page
/// takes the defaults, units and ranges from the solver instead of
/// repeating them.
#[wasm_bindgen]
pub fn fields() -> Result<JsValue, JsValue> {
    to_js(&all_fields().collect::<Vec<_>>())
}

/// The tether material presets ([`crate::params::MATERIALS`]): `[{name,
/// label, youngs, density}]` (Pa, kg/m³), so the page builds its material
/// choice and values from the solver's one table.
#[wasm_bindgen]
pub fn materials() -> Result<JsValue, JsValue> {
    to_js(&crate::params::MATERIALS)
}

/// The default inputs (`Inputs::default()` as an object of fields).
#[wasm_bindgen]
pub fn defaults() -> Result<JsValue, JsValue> {
    to_js(&Inputs::default())
}

/// Installs the panic hook (called once by the page).
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The calculator's solver with its fluid cache.
#[wasm_bindgen]
pub struct TlpSolver {
    inner: Solver,
}

#[wasm_bindgen]
impl TlpSolver {
    /// A solver with an empty cache.
    #[wasm_bindgen(constructor)]
    pub fn new() -> TlpSolver {
        TlpSolver { inner: Solver::new() }
    }

    /// `{points: [...], fluid_solves}` with the fields of `tlp curve`.
    pub fn curve(&mut self, inputs_js: JsValue) -> Result<JsValue, JsValue> {
        let (g, d, p) = inputs(inputs_js)?.resolve()?;
        let points = self.inner.curve(&g, &d, &p)?;
        to_js(&Points { points, fluid_solves: self.inner.fluid_solves })
    }

    /// `{points: [...], fluid_solves}` with the fields of `tlp hydro`.
    pub fn hydro(&mut self, inputs_js: JsValue) -> Result<JsValue, JsValue> {
        let (g, water_density, p) = inputs(inputs_js)?.hydro()?;
        let points = self.inner.hydro(&g, &p, water_density)?;
        to_js(&Points { points, fluid_solves: self.inner.fluid_solves })
    }

    /// Tether deflection profiles at `period` (s), `points` heights.
    pub fn profile(&mut self, inputs_js: JsValue, period: f64, points: usize) -> Result<JsValue, JsValue> {
        let (g, d, p) = inputs(inputs_js)?.resolve()?;
        let prof = self.inner.profile(&g, &d, &p, period, points)?;
        to_js(&prof)
    }

    /// The scene's fields at `period` (s): the object of `tlp field` plus
    /// `fluid_solves`. `request` is `undefined`/`null` or `{x?: number[],
    /// z?: number[]}` (free-surface points with |x| ≥ b, tether heights in
    /// [-h, -d], at most 10000 each). Reuses the fluid cache when `period`
    /// is one of the inputs' periods after `curve`.
    pub fn field(&mut self, inputs_js: JsValue, period: f64, request: JsValue) -> Result<JsValue, JsValue> {
        let (g, d, p) = inputs(inputs_js)?.resolve()?;
        let req = field_request(request)?;
        let f = self.inner.field(&g, &d, &p, period, &req)?;
        let out = to_js(&f)?;
        js_sys::Reflect::set(&out, &JsValue::from_str("fluid_solves"), &JsValue::from_f64(self.inner.fluid_solves as f64))?;
        Ok(out)
    }

    /// The platform in a JONSWAP sea (`tlp sea`): `inputs` as for `curve`
    /// (its amplitude and periods are not used), `sea` = `{hs, tp, gamma,
    /// duration?}` (m, s, -, s; a missing field takes its default from
    /// [`crate::inputs::SEA_FIELDS`]), `periods` = number[] (may be empty or undefined) for the
    /// sea's linearised transfer. Returns the JSON of `tlp sea` plus
    /// `fluid_solves`; changing only the sea solves no fluid problem.
    pub fn sea(&mut self, inputs_js: JsValue, sea_js: JsValue, periods_js: JsValue) -> Result<JsValue, JsValue> {
        let i = inputs(inputs_js)?;
        let g = i.geometry()?;
        let d = i.dynamics(&g)?;
        let sea = sea_state(&sea_js)?;
        let periods: Vec<f64> = if periods_js.is_undefined() || periods_js.is_null() {
            Vec::new()
        } else if js_sys::Array::is_array(&periods_js) {
            let list = js_sys::Array::from(&periods_js);
            if list.length() as usize > crate::params::MAX_POINTS {
                let max = crate::params::MAX_POINTS;
                return Err(js_error("periods", &format!("periods: {} periods exceed the cap of {max} periods; valid range is 0 to {max} periods", list.length())));
            }
            let mut out = Vec::with_capacity(list.length() as usize);
            for t in list.iter() {
                match t.as_f64() {
                    Some(v) => out.push(v),
                    None => return Err(js_error("periods", &format!("periods: expected numbers, valid range (0, 1e4] s each, got {}", js_type(&t)))),
                }
            }
            out
        } else {
            return Err(js_error("periods", &format!("periods: expected an array of numbers (s), got {}", js_type(&periods_js))));
        };
        let r = self.inner.sea(&g, &d, &sea, &periods)?;
        let out = to_js(&r)?;
        js_sys::Reflect::set(&out, &JsValue::from_str("fluid_solves"), &JsValue::from_f64(self.inner.fluid_solves as f64))?;
        Ok(out)
    }

    /// Single-period fluid problems solved so far.
    #[wasm_bindgen(getter)]
    pub fn fluid_solves(&self) -> f64 {
        self.inner.fluid_solves as f64
    }
}

impl Default for TlpSolver {
    fn default() -> Self {
        Self::new()
    }
}
