//! The page's solver set ([`TlpWorker`]): one object per Web Worker (or
//! one on the main thread with `?direct`) holding every solver the page
//! uses, each with its own caches, and one entry point per request,
//! [`TlpWorker::run`], which validates the request once (its `inputs`
//! object is converted to [`Inputs`] once; the error names the parameter
//! and its valid range) and does the work; [`TlpWorker::next_result`] (JS
//! `next`) gives the converged curve after its preview, so the page draws
//! each as it comes without a second validation.
//!
//! Solvers (lanes): `main` (the curve, its hydro coefficients and fields),
//! `preview` (the quick plain N = `preview` curve drawn while a converged
//! curve is solved: only when `main` does not hold the fluid problem),
//! `profile` (the exact fluid solution at the profile's period, cached per
//! geometry and period: the profile is the curve's own Rd there, so a
//! dynamics change solves no fluid problem and runs no iteration), `convergence`
//! (the N sweeps of the convergence view), `sea` and `sea_pins` (the sea
//! state of the current curve and of pins of other geometries), `nonlinear`
//! (the harmonic balance of the exact drag, `tlp nonlinear`). None evicts
//! another's cache.
//!
//! Caches are reported, never keyed in JS: every result carries
//! `cache: {fluid: "hit" | "miss", fluid_solves}` (the fluid solves this
//! request added) and a curve's result `cache.sea_table`, an opaque key of
//! the sea's fluid table (geometry and tether inset) that the page compares
//! to know whether a sea request needs a new table.
//!
//! Sharing a request between workers: `part` of `parts` takes the periods
//! [`share`] gives it; the result's `indices` place its points in the whole
//! list. Periods: s. Failure modes: a JS `Error` with `parameter` and
//! `range`, never a panic.

use super::{inputs_capped, js_error, js_type, sea_state, to_js};
use crate::inputs::Inputs;
use crate::params::{Dynamics, FluidMethod, Geometry, ParamError};
use crate::sweep::{CurvePoint, Solver};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// Most parts a request is shared into.
const MAX_PARTS: usize = 64;

/// The indices of `n` periods that part `part` of `parts` solves. Plain
/// matching solves each period on its own, so the parts are interleaved
/// (every `parts`-th period): each part then spans the whole range, and the
/// costlier short periods are shared evenly. A Galerkin sweep of a part
/// interpolates in frequency over that part's range, so its parts are
/// contiguous (a narrower range needs fewer fitted nodes).
pub fn share(n: usize, part: usize, parts: usize, interleaved: bool) -> Vec<usize> {
    if parts <= 1 {
        return (0..n).collect();
    }
    if interleaved {
        (part..n).step_by(parts).collect()
    } else {
        let size = n.div_ceil(parts);
        (part * size..((part + 1) * size).min(n)).collect()
    }
}

/// A solver and the fluid problem (geometry, periods) its cache holds.
#[derive(Default)]
struct Lane {
    solver: Solver,
    holds: Option<(Geometry, Vec<f64>)>,
}

impl Lane {
    fn holds(&self, g: &Geometry, periods: &[f64]) -> bool {
        matches!(&self.holds, Some((hg, hp)) if hg == g && hp == periods)
    }

    /// A curve of this lane, with what it did to the fluid cache.
    fn curve(&mut self, g: &Geometry, d: &Dynamics, periods: &[f64]) -> Result<(Vec<CurvePoint>, Cache), ParamError> {
        let before = self.solver.fluid_solves;
        let out = self.solver.curve(g, d, periods);
        self.holds = out.as_ref().ok().map(|_| (*g, periods.to_vec()));
        Ok((out?, Cache::since(before, self.solver.fluid_solves)))
    }
}

/// What a request did to a fluid cache.
#[derive(Serialize, Clone)]
struct Cache {
    /// "hit": no fluid problem solved; "miss": some were.
    fluid: &'static str,
    /// Single-period fluid problems this request solved.
    fluid_solves: u64,
    /// An opaque key of the sea's fluid table for these inputs (curves only).
    #[serde(skip_serializing_if = "Option::is_none")]
    sea_table: Option<String>,
}

impl Cache {
    fn since(before: u64, after: u64) -> Cache {
        Cache { fluid: if after == before { "hit" } else { "miss" }, fluid_solves: after - before, sea_table: None }
    }
}

/// The sea's fluid table key: the geometry and the tether inset.
fn sea_table_key(g: &Geometry, d: &Dynamics) -> String {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    // N is no part of a Galerkin geometry's fluid problem (Geometry's `==`).
    let modes = if matches!(g.method, FluidMethod::Plain) { g.modes } else { 0 };
    format!("{:?}|{modes}|{:?}", Geometry { modes: 0, ..*g }, d.inset.to_bits()).hash(&mut h);
    format!("{:016x}", h.finish())
}

/// A request's inputs, validated once, and this part's share of its periods.
struct Parsed {
    inputs: Inputs,
    geometry: Geometry,
    /// This part's periods (s) and their indices in the whole list.
    periods: Vec<f64>,
    indices: Vec<usize>,
}

/// The converged curve of a request still to solve after its preview.
struct Pending {
    inputs: Inputs,
    geometry: Geometry,
    dynamics: Dynamics,
    periods: Vec<f64>,
    indices: Vec<usize>,
}

#[derive(Serialize)]
struct CurveOut<'a> {
    stage: &'static str,
    points: &'a [CurvePoint],
    indices: &'a [usize],
    cache: Cache,
    fluid_solves: u64,
    validations: f64,
}

/// The page's solvers, one set per worker (module doc).
#[wasm_bindgen]
#[derive(Default)]
pub struct TlpWorker {
    main: Lane,
    preview: Lane,
    profile: Lane,
    convergence: Lane,
    sea: Lane,
    sea_pins: Lane,
    nonlinear: Lane,
    pending: Option<Pending>,
    /// The inputs of the main lane's last curve (whose responses a profile uses).
    last_curve: Option<Inputs>,
}

/// `req[key]`.
fn get(req: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(req, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

/// A whole number `req[key]` in `lo..=hi`, `default` when absent.
fn whole(req: &JsValue, key: &str, default: usize, lo: usize, hi: usize) -> Result<usize, JsValue> {
    let v = get(req, key);
    if v.is_undefined() || v.is_null() {
        return Ok(default);
    }
    match v.as_f64() {
        Some(x) if x.fract() == 0.0 && x >= lo as f64 && x <= hi as f64 => Ok(x as usize),
        _ => Err(js_error(key, &format!("{key}: {} is out of range; valid range is whole numbers {lo} to {hi}", js_type(&v)))),
    }
}

/// A list of numbers `req[key]` (s), at most `cap` long.
fn numbers(req: &JsValue, key: &str, cap: usize) -> Result<Vec<f64>, JsValue> {
    let v = get(req, key);
    if v.is_undefined() || v.is_null() {
        return Ok(Vec::new());
    }
    if !js_sys::Array::is_array(&v) {
        return Err(js_error(key, &format!("{key}: {} is not a list of numbers", js_type(&v))));
    }
    let list = js_sys::Array::from(&v);
    if list.length() as usize > cap {
        return Err(js_error(key, &format!("{key}: {} values exceed the cap of {cap}; valid range is 0 to {cap} values", list.length())));
    }
    list.iter()
        .map(|t| t.as_f64().ok_or_else(|| js_error(key, &format!("{key}: {} is not a number; valid range (0, 1e4] s each", js_type(&t)))))
        .collect()
}

impl TlpWorker {
    /// The request's inputs, validated once, with this part's periods.
    fn parse(req: &JsValue) -> Result<Parsed, JsValue> {
        let max = whole(req, "max_periods", crate::params::MAX_POINTS, 1, crate::params::MAX_POINTS)?;
        let parts = whole(req, "parts", 1, 1, MAX_PARTS)?;
        let part = whole(req, "part", 0, 0, parts - 1)?;
        let i = inputs_capped(get(req, "inputs"), Some(max))?;
        let g = i.geometry()?;
        let all = i.period_list_capped(max)?;
        let indices = share(all.len(), part, parts, matches!(g.method, FluidMethod::Plain));
        let periods = indices.iter().map(|&k| all[k]).collect();
        Ok(Parsed { inputs: i, geometry: g, periods, indices })
    }

    fn curve_out(&self, stage: &'static str, points: &[CurvePoint], indices: &[usize], cache: Cache) -> Result<JsValue, JsValue> {
        to_js(&CurveOut { stage, points, indices, cache, fluid_solves: self.main.solver.fluid_solves, validations: super::validations() })
    }

    /// 'curve': {inputs, part?, parts?, max_periods?, preview?: N}. The
    /// first stage: the preview (plain matching with N = `preview` modes,
    /// only for a converged curve whose fluid problem the main solver does
    /// not hold) or the curve.
    fn curve(&mut self, req: &JsValue) -> Result<JsValue, JsValue> {
        let Parsed { inputs: i, geometry: g, periods, indices, .. } = Self::parse(req)?;
        let d = i.dynamics(&g)?;
        let preview = whole(req, "preview", 0, 0, crate::params::MAX_MODES)?;
        if periods.is_empty() {
            // A list shorter than the parts: this part has nothing to solve.
            return self.curve_out("curve", &[], &[], Cache::since(0, 0));
        }
        let galerkin = matches!(g.method, FluidMethod::Galerkin { .. });
        if preview > 0 && galerkin && !self.main.holds(&g, &periods) {
            let mut pi = i.clone();
            pi.method = "plain".into();
            pi.modes = preview as f64;
            let pg = pi.geometry()?;
            let (points, cache) = self.preview.curve(&pg, &d, &periods)?;
            self.pending = Some(Pending { inputs: i, geometry: g, dynamics: d, periods, indices: indices.clone() });
            self.last_curve = None;
            return self.curve_out("preview", &points, &indices, cache);
        }
        self.last_curve = None;
        let (points, mut cache) = self.main.curve(&g, &d, &periods)?;
        self.last_curve = Some(i);
        cache.sea_table = Some(sea_table_key(&g, &d));
        self.curve_out("curve", &points, &indices, cache)
    }

    /// The tether profiles at grid period `t` of the last main curve, from
    /// that curve's own solution (its Rd at `t`) and the exact fluid
    /// solution at `t` (the profile lane's, cached per geometry and period):
    /// no drag iteration, and a dynamics change solves no fluid problem.
    fn profile(&mut self, g: &Geometry, d: &Dynamics, periods: &[f64], t: f64, n: usize) -> Result<crate::sweep::Profile, ParamError> {
        let resonance = || ParamError { parameter: "period", message: format!("{t} s is a tether string resonance; the undamped tether has no bounded deflection there (add tether damping or pick another period)") };
        let j = periods.iter().position(|&p| p == t).expect("t is one of this part's periods");
        let point = self.main.solver.last_responses().get(j).cloned().ok_or_else(resonance)?;
        let mut fluid = self.profile.solver.fluid(g, &[t])?[0].clone();
        self.profile.holds = Some((*g, vec![t]));
        fluid.ensure_gap_modes(fluid.wanted_gap_modes(d.inset));
        crate::sweep::profile_of(&fluid, &crate::platform::DynamicSetup::new(g, d), &point, t, n)
    }

    /// The converged curve after a preview, or `undefined` when done.
    fn next_stage(&mut self) -> Result<JsValue, JsValue> {
        let Some(p) = self.pending.take() else {
            return Ok(JsValue::UNDEFINED);
        };
        self.last_curve = None;
        let (points, mut cache) = self.main.curve(&p.geometry, &p.dynamics, &p.periods)?;
        self.last_curve = Some(p.inputs);
        cache.sea_table = Some(sea_table_key(&p.geometry, &p.dynamics));
        self.curve_out("curve", &points, &p.indices, cache)
    }

    /// 'profile': {inputs, part?, parts?, period, npoints?}: the tether
    /// profiles at `period`, a grid period of this part, after the main
    /// lane's curve of the same `inputs` (else an error naming `stale`: a
    /// newer curve has replaced it); {profile} or {profile_error} (a tether
    /// resonance at that period, naming `period`).
    fn profile_request(&mut self, req: &JsValue) -> Result<JsValue, JsValue> {
        let Parsed { inputs: i, geometry: g, periods, .. } = Self::parse(req)?;
        let d = i.dynamics(&g)?;
        let t = get(req, "period").as_f64().unwrap_or(f64::NAN);
        let n = whole(req, "npoints", 101, 2, 10_000)?;
        if self.last_curve.as_ref() != Some(&i) || !self.main.holds(&g, &periods) || !periods.contains(&t) {
            return Err(js_error("stale", "stale: the solver now holds another curve; a newer one is on its way"));
        }
        let out = js_sys::Object::new();
        match self.profile(&g, &d, &periods, t, n) {
            Ok(prof) => js_sys::Reflect::set(&out, &"profile".into(), &to_js(&prof)?)?,
            Err(e) => {
                let err: JsValue = e.into();
                js_sys::Reflect::set(&err, &"period".into(), &JsValue::from_f64(t))?;
                js_sys::Reflect::set(&out, &"profile_error".into(), &err)?
            }
        };
        Ok(out.into())
    }

    /// 'hydro': {inputs, part?, parts?}: the hydrodynamic coefficients of
    /// the main solver's cached fluid problem, only when it holds this one
    /// (else an error naming `stale`: a newer curve has replaced it).
    fn hydro(&mut self, req: &JsValue) -> Result<JsValue, JsValue> {
        let Parsed { inputs: i, geometry: g, periods, indices, .. } = Self::parse(req)?;
        if !periods.is_empty() && !self.main.holds(&g, &periods) {
            return Err(js_error("stale", "stale: the solver now holds another geometry; a newer curve is on its way"));
        }
        let points = if periods.is_empty() { Vec::new() } else { self.main.solver.hydro(&g, &periods, i.water_density)? };
        #[derive(Serialize)]
        struct Out<'a> {
            points: &'a [crate::sweep::HydroPoint],
            indices: &'a [usize],
            cache: Cache,
        }
        let n = self.main.solver.fluid_solves;
        to_js(&Out { points: &points, indices: &indices, cache: Cache::since(n, n) })
    }

    /// 'field': {inputs, part?, parts?, period, request?: {x?, z?}}:
    /// {field, cache}, the scene's fields (the JSON of `tlp field`) from the main solver (its cached solution when
    /// `period` is one of this part's periods).
    fn field(&mut self, req: &JsValue) -> Result<JsValue, JsValue> {
        let Parsed { inputs: i, geometry: g, periods, .. } = Self::parse(req)?;
        let d = i.dynamics(&g)?;
        let period = get(req, "period").as_f64().unwrap_or(f64::NAN);
        let request = super::field_request(get(req, "request"))?;
        let before = self.main.solver.fluid_solves;
        let f = self.main.solver.field(&g, &d, &periods, period, &request)?;
        let out = js_sys::Object::new();
        js_sys::Reflect::set(&out, &"field".into(), &to_js(&f)?)?;
        js_sys::Reflect::set(&out, &"cache".into(), &to_js(&Cache::since(before, self.main.solver.fluid_solves))?)?;
        Ok(out.into())
    }

    /// 'convergence': {inputs, periods, modes: [N...], converged?}: plain
    /// matching with each N at `periods` on the convergence lane, and with
    /// `converged` the Galerkin values: {rows: [{modes, reflection[],
    /// response[], status[]}], converged}.
    fn convergence(&mut self, req: &JsValue) -> Result<JsValue, JsValue> {
        let mut i = inputs_capped(get(req, "inputs"), Some(crate::params::MAX_POINTS))?;
        i.periods = Some(numbers(req, "periods", crate::params::MAX_POINTS)?);
        let modes: Vec<f64> = numbers(req, "modes", crate::params::MAX_MODES)?;
        let converged = get(req, "converged").as_bool().unwrap_or(false);
        #[derive(Serialize)]
        struct Row {
            modes: f64,
            reflection: Vec<Option<f64>>,
            response: Vec<Option<f64>>,
            status: Vec<&'static str>,
        }
        let row = |modes: f64, pts: &[CurvePoint]| Row {
            modes,
            reflection: pts.iter().map(|p| p.reflection).collect(),
            response: pts.iter().map(|p| p.response).collect(),
            status: pts.iter().map(|p| p.status).collect(),
        };
        let before = self.convergence.solver.fluid_solves;
        let mut rows = Vec::with_capacity(modes.len());
        for &n in &modes {
            let mut plain = i.clone();
            plain.method = "plain".into();
            plain.modes = n;
            let (g, d, p) = plain.resolve()?;
            rows.push(row(n, &self.convergence.curve(&g, &d, &p)?.0));
        }
        let conv = if converged {
            let mut gal = i.clone();
            gal.method = "galerkin".into();
            let (g, d, p) = gal.resolve()?;
            Some(row(0.0, &self.convergence.curve(&g, &d, &p)?.0))
        } else {
            None
        };
        #[derive(Serialize)]
        struct Out {
            rows: Vec<Row>,
            converged: Option<Row>,
            cache: Cache,
        }
        to_js(&Out { rows, converged: conv, cache: Cache::since(before, self.convergence.solver.fluid_solves) })
    }

    /// 'sea': {inputs, sea: {hs, tp, gamma, duration?}, periods?, solver?:
    /// "pins"}: the platform in the sea state (the JSON of `tlp sea`) on the
    /// sea lane (or the pins' lane), with its lane's `fluid_solves`.
    fn sea(&mut self, req: &JsValue) -> Result<JsValue, JsValue> {
        let i = inputs_capped(get(req, "inputs"), Some(crate::params::MAX_POINTS))?;
        let g = i.geometry()?;
        let d = i.dynamics(&g)?;
        let sea = sea_state(&get(req, "sea"))?;
        let periods = numbers(req, "periods", crate::params::MAX_POINTS)?;
        let lane = if get(req, "solver").as_string().as_deref() == Some("pins") { &mut self.sea_pins } else { &mut self.sea };
        let before = lane.solver.fluid_solves;
        let r = lane.solver.sea(&g, &d, &sea, &periods)?;
        let out = to_js(&r)?;
        js_sys::Reflect::set(&out, &"fluid_solves".into(), &JsValue::from_f64(lane.solver.fluid_solves as f64))?;
        let res = js_sys::Object::new();
        js_sys::Reflect::set(&res, &"sea".into(), &out)?;
        js_sys::Reflect::set(&res, &"cache".into(), &to_js(&Cache::since(before, lane.solver.fluid_solves))?)?;
        Ok(res.into())
    }
}

impl TlpWorker {
    /// 'nonlinear': {inputs, harmonics?, part?, parts?} → the JSON of `tlp
    /// nonlinear` at this part's periods (interleaved: the short periods,
    /// whose harmonics are costlier, are shared evenly), with their
    /// `indices` in the whole list; 'nonlinear_series': {inputs, period,
    /// harmonics?} → the JSON of `tlp nonlinear --period T --series`; both
    /// on the nonlinear lane, with `cache`.
    fn nonlinear(&mut self, req: &JsValue, series: bool) -> Result<JsValue, JsValue> {
        let max = whole(req, "max_periods", crate::params::MAX_POINTS, 1, crate::params::MAX_POINTS)?;
        let i = inputs_capped(get(req, "inputs"), Some(max))?;
        let g = i.geometry()?;
        let d = i.dynamics(&g)?;
        let periods = i.period_list_capped(max)?;
        let k = whole(req, "harmonics", crate::nonlinear::DEFAULT_HARMONICS, 1, crate::nonlinear::MAX_HARMONICS)?;
        crate::nonlinear::check_harmonics(k)?;
        let lane = &mut self.nonlinear;
        let before = lane.solver.fluid_solves;
        let out = if series {
            let period = get(req, "period").as_f64().ok_or_else(|| js_error("period", "period: missing or not a number; valid range (0, 1e4] s"))?;
            to_js(&lane.solver.nonlinear_series(&g, &d, &periods, period, k)?)?
        } else {
            let parts = whole(req, "parts", 1, 1, MAX_PARTS)?;
            let part = whole(req, "part", 0, 0, parts - 1)?;
            let indices = share(periods.len(), part, parts, true);
            let out = to_js(&lane.solver.nonlinear_at(&g, &d, &periods, k, &indices)?)?;
            js_sys::Reflect::set(&out, &"indices".into(), &to_js(&indices)?)?;
            out
        };
        js_sys::Reflect::set(&out, &"cache".into(), &to_js(&Cache::since(before, lane.solver.fluid_solves))?)?;
        Ok(out)
    }
}

/// `req[key]` as a number, None when absent; another type is refused
/// naming `key` and its range in the table of fields.
fn optional_number(req: &JsValue, key: &'static str) -> Result<Option<f64>, JsValue> {
    let v = get(req, key);
    if v.is_undefined() || v.is_null() {
        return Ok(None);
    }
    v.as_f64().map(Some).ok_or_else(|| js_error(key, &format!("{key}: {} is not a number; valid range is {}", js_type(&v), crate::inputs::range_of(key).unwrap_or("a number"))))
}

impl TlpWorker {
    /// The sea lane's inputs of a realisation request: geometry, dynamics,
    /// sea state (its `duration` replaced by `req.duration` when given),
    /// seed and component count.
    fn realisation_inputs(req: &JsValue) -> Result<(Geometry, Dynamics, crate::sea::SeaState, u64, usize), JsValue> {
        let i = inputs_capped(get(req, "inputs"), Some(crate::params::MAX_POINTS))?;
        let g = i.geometry()?;
        let d = i.dynamics(&g)?;
        let mut sea = sea_state(&get(req, "sea"))?;
        if let Some(v) = optional_number(req, "duration")? {
            sea.duration = v;
        }
        let (seed, components) = crate::sea::realisation::realisation_options(optional_number(req, "seed")?, optional_number(req, "components")?)?;
        Ok((g, d, sea, seed, components))
    }

    /// 'sea_realisation': {inputs, sea, seed?, components?, request?: {x?, z?}}:
    /// {realisation, cache}: the components with the scene's samples and
    /// the statistics ([`Solver::sea_realisation`]) on the sea lane.
    fn sea_realisation(&mut self, req: &JsValue) -> Result<JsValue, JsValue> {
        let (g, d, sea, seed, components) = Self::realisation_inputs(req)?;
        let request = super::field_request(get(req, "request"))?;
        let before = self.sea.solver.fluid_solves;
        let r = self.sea.solver.sea_realisation(&g, &d, &sea, seed, components, Some(&request))?;
        let out = js_sys::Object::new();
        js_sys::Reflect::set(&out, &"realisation".into(), &to_js(&r)?)?;
        js_sys::Reflect::set(&out, &"cache".into(), &to_js(&Cache::since(before, self.sea.solver.fluid_solves))?)?;
        Ok(out.into())
    }

    /// 'sea_series': {inputs, sea, seed?, components?, duration?, dt?}:
    /// {series, cache}, the series as the JSON of `tlp sea --series`.
    fn sea_series(&mut self, req: &JsValue) -> Result<JsValue, JsValue> {
        let (g, d, sea, seed, components) = Self::realisation_inputs(req)?;
        let dt = optional_number(req, "dt")?;
        let before = self.sea.solver.fluid_solves;
        let s = self.sea.solver.sea_series(&g, &d, &sea, seed, components, dt)?;
        let out = js_sys::Object::new();
        js_sys::Reflect::set(&out, &"series".into(), &to_js(&s)?)?;
        js_sys::Reflect::set(&out, &"cache".into(), &to_js(&Cache::since(before, self.sea.solver.fluid_solves))?)?;
        Ok(out.into())
    }
}

#[wasm_bindgen]
impl TlpWorker {
    /// A solver set with empty caches.
    #[wasm_bindgen(constructor)]
    pub fn new() -> TlpWorker {
        TlpWorker::default()
    }

    /// One request `{kind, ...}` (kinds: curve, profile, hydro, field,
    /// convergence, sea, sea_realisation, sea_series, nonlinear,
    /// nonlinear_series; see each), validated once, solved: the result of its first
    /// stage (`stage` "preview" or "curve" for a curve, "done" otherwise).
    /// A new request drops the stages left of the last one.
    pub fn run(&mut self, req: JsValue) -> Result<JsValue, JsValue> {
        self.pending = None;
        if !req.is_object() {
            return Err(js_error("request", &format!("request: expected an object {{kind, inputs, ...}}, got {}", js_type(&req))));
        }
        let kind = get(&req, "kind").as_string().unwrap_or_else(|| "curve".into());
        let out = match kind.as_str() {
            "curve" => return self.curve(&req),
            "profile" => self.profile_request(&req),
            "hydro" => self.hydro(&req),
            "field" => self.field(&req),
            "convergence" => self.convergence(&req),
            "sea" => self.sea(&req),
            "nonlinear" => self.nonlinear(&req, false),
            "nonlinear_series" => self.nonlinear(&req, true),
            "sea_realisation" => self.sea_realisation(&req),
            "sea_series" => self.sea_series(&req),
            other => Err(js_error("kind", &format!("kind: unknown request kind \"{other}\"; valid values are curve, profile, hydro, field, convergence, sea, sea_realisation, sea_series, nonlinear, nonlinear_series"))),
        }?;
        js_sys::Reflect::set(&out, &"stage".into(), &"done".into())?;
        Ok(out)
    }

    /// The next stage of the last request ({stage: "curve"} after a
    /// preview), or `undefined`.
    #[wasm_bindgen(js_name = next)]
    pub fn next_result(&mut self) -> Result<JsValue, JsValue> {
        self.next_stage()
    }

    /// Whether the last request has stages left ([`TlpWorker::next`]).
    #[wasm_bindgen(getter)]
    pub fn more(&self) -> bool {
        self.pending.is_some()
    }

    /// Fluid problems the main solver has solved.
    #[wasm_bindgen(getter)]
    pub fn fluid_solves(&self) -> f64 {
        self.main.solver.fluid_solves as f64
    }
}
