//! Inputs, their validation, and the derived mooring quantities.
//!
//! SI units throughout, everything per metre of platform (2D). The fluid
//! problem depends only on [`Geometry`] (h, d, b, g, N); everything in
//! [`Dynamics`] (mass, wave amplitude, tether material and size, Morison
//! coefficients, damping, inset, water density) is applied afterwards.
//!
//! Validation refuses physically invalid inputs with a [`ParamError`] that
//! names the parameter and its valid range, never a NaN downstream. The
//! bounds are deliberately wide; they exist to keep the numerics meaningful
//! (e.g. `d > d0`: tethers must be in tension).

pub use crate::fields::{ParamError, DEFAULT_BASIS, MAX_BASIS, MAX_MODES, MAX_POINTS};

fn err(parameter: &'static str, message: String) -> ParamError {
    ParamError { parameter, message }
}

/// Checks that `value` is finite and lies in `(lo, hi]` (or `[lo, hi]` when
/// `closed_lo`).
fn check_range(
    parameter: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    closed_lo: bool,
    unit: &str,
) -> Result<(), ParamError> {
    let ok_lo = if closed_lo { value >= lo } else { value > lo };
    if !value.is_finite() || !ok_lo || value > hi {
        let open = if closed_lo { "[" } else { "(" };
        return Err(err(
            parameter,
            format!("{value} {unit} is out of range; valid range is {open}{lo}, {hi}] {unit}").replace("  ", " "),
        ));
    }
    Ok(())
}

/// The row `name` of the table of fields ([`crate::fields::FIELDS`]), for
/// a check against its fixed bounds ([`crate::fields::FieldSpec::check`]:
/// the range is written once, in the table, and the error quotes it).
fn fixed(name: &str) -> &'static crate::fields::FieldSpec {
    crate::fields::field(name).unwrap_or_else(|| panic!("FIELDS has a row `{name}`"))
}



/// Which fluid solver computes the per-period [`crate::fluid::FluidSolution`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FluidMethod {
    /// The paper's plain eigenfunction matching with N modes per series
    /// (`Geometry::modes`); converges like N^(-4/3).
    Plain,
    /// Singularity-aware Galerkin matching (docs/model.md §10) with `basis`
    /// functions per half problem; converged answers (the default).
    Galerkin {
        /// Basis functions M per half problem.
        basis: usize,
    },
}


impl Default for FluidMethod {
    fn default() -> Self {
        FluidMethod::Galerkin { basis: DEFAULT_BASIS }
    }
}

impl FluidMethod {
    /// "galerkin" or "plain".
    pub fn name(&self) -> &'static str {
        match self {
            FluidMethod::Plain => "plain",
            FluidMethod::Galerkin { .. } => "galerkin",
        }
    }
}

/// What the fluid problem depends on. Two geometries are equal when their
/// fluid problems are: `modes` counts only under plain matching (the
/// Galerkin solver does not read N), so every cache keyed by a geometry
/// ignores N under Galerkin.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Water depth h (m).
    pub depth: f64,
    /// Draft after pretension d (m).
    pub draft: f64,
    /// Half-width b (m).
    pub half_width: f64,
    /// Gravity g (m/s²).
    pub gravity: f64,
    /// Modes N kept in every series (plain matching).
    pub modes: usize,
    /// Fluid solver.
    pub method: FluidMethod,
}

impl PartialEq for Geometry {
    fn eq(&self, other: &Self) -> bool {
        let same_modes = self.modes == other.modes || matches!(self.method, FluidMethod::Galerkin { .. });
        self.depth == other.depth && self.draft == other.draft && self.half_width == other.half_width && self.gravity == other.gravity && self.method == other.method && same_modes
    }
}

impl Geometry {
    /// Tether length ℓ = h - d (m).
    pub fn gap(&self) -> f64 {
        self.depth - self.draft
    }

    /// Validates the geometry alone.
    pub fn validate(&self) -> Result<(), ParamError> {
        fixed("depth").check(self.depth)?;
        fixed("half_width").check(self.half_width)?;
        fixed("gravity").check(self.gravity)?;
        if !self.draft.is_finite() || self.draft <= 0.0 || self.draft >= self.depth {
            return Err(err(
                "draft",
                format!(
                    "{} m is out of range; valid range is (0, depth = {} m) exclusive (the platform must float above the seabed)",
                    self.draft, self.depth
                ),
            ));
        }
        if self.gap() < 1e-6 * self.depth {
            return Err(err("draft", format!("{} m leaves a gap under the platform thinner than 1e-6 of the depth; valid range is (0, {} m)", self.draft, self.depth * (1.0 - 1e-6))));
        }
        if self.modes < 1 || self.modes > MAX_MODES {
            return Err(err("modes", format!("{} is out of range; valid range is 1 to {MAX_MODES}", self.modes)));
        }
        if let FluidMethod::Galerkin { basis } = self.method {
            if !(1..=MAX_BASIS).contains(&basis) {
                return Err(err("basis", format!("{basis} is out of range; valid range is 1 to {MAX_BASIS}")));
            }
        }
        Ok(())
    }
}

/// A tether material preset (docs/model.md §1).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Material {
    /// Name as used by `--material`.
    pub name: &'static str,
    /// Display name (the page's label: "Nylon", "GFRP").
    pub label: &'static str,
    /// Young's modulus E (Pa).
    pub youngs: f64,
    /// Density ρt (kg/m³).
    pub density: f64,
}

/// The paper's three tether materials (E from the paper, typical densities).
pub const MATERIALS: [Material; 3] = [
    Material { name: "polyethylene", label: "Polyethylene", youngs: 0.7e9, density: 950.0 },
    Material { name: "nylon", label: "Nylon", youngs: 2.0e9, density: 1140.0 },
    Material { name: "gfrp", label: "GFRP", youngs: 7.0e9, density: 2000.0 },
];

/// Looks a material preset up by name (case-insensitive).
pub fn material(name: &str) -> Result<Material, ParamError> {
    MATERIALS
        .iter()
        .find(|m| m.name.eq_ignore_ascii_case(name))
        .copied()
        .ok_or_else(|| {
            let names: Vec<&str> = MATERIALS.iter().map(|m| m.name).collect();
            err("material", format!("'{name}' is unknown; valid values are {}", names.join(", ")))
        })
}

/// Everything applied after the fluid problem is solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// Platform mass per metre M (kg/m).
    pub mass: f64,
    /// Incident wave amplitude A (m).
    pub amplitude: f64,
    /// Tether Young's modulus E (Pa).
    pub youngs: f64,
    /// Tether density ρt (kg/m³).
    pub tether_density: f64,
    /// Tether diameter D (m).
    pub diameter: f64,
    /// Drag coefficient Cd.
    pub cd: f64,
    /// Inertia coefficient Cm.
    pub cm: f64,
    /// Tether structural damping per metre C (N s/m²).
    pub damping: f64,
    /// Tether inset from the wall ε (m): tethers at x = ∓(b - ε).
    pub inset: f64,
    /// Water density ρw (kg/m³).
    pub water_density: f64,
}

/// Derived mooring quantities (eqs 37-38).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mooring {
    /// Draft before pretension d0 = M/(2ρw b) (m).
    pub d0: f64,
    /// Pretension per tether T* = ρw g b (d - d0) (N).
    pub pretension: f64,
    /// Tether cross-section At = πD²/4 (m²).
    pub area: f64,
    /// Stiffness ratio μ = (E At/ℓ)/(2ρw g b).
    pub mu: f64,
    /// Equivalent surge stiffness K* (N/m per m).
    pub stiffness: f64,
    /// Tether mass plus added mass per length m_e = ρt At + ρw At (Cm - 1) (kg/m).
    pub effective_mass: f64,
}

impl Dynamics {
    /// Validates the dynamic inputs against a (valid) geometry.
    pub fn validate(&self, geometry: &Geometry) -> Result<(), ParamError> {
        fixed("water_density").check(self.water_density)?;
        check_range("mass", self.mass, 0.0, 1.0e9, false, "kg/m")?;
        fixed("amplitude").check(self.amplitude)?;
        fixed("youngs").check(self.youngs)?;
        fixed("tether_density").check(self.tether_density)?;
        fixed("diameter").check(self.diameter)?;
        fixed("cd").check(self.cd)?;
        fixed("cm").check(self.cm)?;
        fixed("damping").check(self.damping)?;
        let b = geometry.half_width;
        if !self.inset.is_finite() || self.inset <= 0.0 || self.inset >= b {
            return Err(err(
                "inset",
                format!("{} m is out of range; valid range is (0, half-width = {b} m) exclusive", self.inset),
            ));
        }
        let d0 = self.mass / (2.0 * self.water_density * b);
        if geometry.draft <= d0 * (1.0 + 1e-9) {
            return Err(err(
                "mass",
                format!(
                    "{} kg/m floats the platform at d0 = {:.6} m without pretension, not above the draft {} m, so the tethers go slack; valid range is (0, {:.6}) kg/m for this draft and half-width (or increase the draft above {:.6} m)",
                    self.mass,
                    d0,
                    geometry.draft,
                    2.0 * self.water_density * b * geometry.draft,
                    d0
                ),
            ));
        }
        Ok(())
    }

    /// d0, T*, At, μ, K*, m_e for this geometry.
    pub fn mooring(&self, geometry: &Geometry) -> Mooring {
        let rho = self.water_density;
        let g = geometry.gravity;
        let b = geometry.half_width;
        let l = geometry.gap();
        let d0 = self.mass / (2.0 * rho * b);
        let pretension = rho * g * b * (geometry.draft - d0);
        let area = std::f64::consts::PI * self.diameter * self.diameter / 4.0;
        let mu = (self.youngs * area / l) / (2.0 * rho * g * b);
        let stiffness = (2.0 * rho * g * b / l) * (geometry.draft - d0) * mu / (mu + 1.0);
        let effective_mass = self.tether_density * area + rho * area * (self.cm - 1.0);
        Mooring { d0, pretension, area, mu, stiffness, effective_mass }
    }
}

/// Validates a list of wave periods (s): non-empty, each finite and positive.
pub fn validate_periods(periods: &[f64]) -> Result<(), ParamError> {
    if periods.is_empty() {
        return Err(err("periods", "the list is empty; give at least one period, valid range (0, 1e4] s each".into()));
    }
    for &t in periods {
        check_range("periods", t, 0.0, 1.0e4, false, "s")?;
    }
    Ok(())
}

/// `points` periods evenly spaced from `min` to `max`, both ends included.
pub fn period_range(min: f64, max: f64, points: usize) -> Result<Vec<f64>, ParamError> {
    fixed("period_min").check(min)?;
    check_range("period_max", max, 0.0, 1.0e4, false, "s")?;
    if max < min {
        return Err(err("period_max", format!("{max} s is below period-min = {min} s; valid range is [{min}, 1e4] s")));
    }
    if !(1..=MAX_POINTS).contains(&points) {
        return Err(err("points", format!("{points} is out of range; valid range is 1 to {MAX_POINTS}")));
    }
    if points == 1 {
        return Ok(vec![min]);
    }
    Ok((0..points).map(|i| min + (max - min) * i as f64 / (points - 1) as f64).collect())
}
