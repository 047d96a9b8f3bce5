// The words of the teaching views: one "what am I seeing" caption per view,
// keyed by the element id of the view (the curve plots and the scene too),
// and the symbol table mapping every control to the paper's notation.
// Equation numbers are the paper's (docs/references.md); docs/model.md corrects its
// misprints. Time factor e^(−iσt); the page's ω is the paper's σ.

export const VIEW_NAMES = {
  'scene-box': 'Scene',
  'plot-response': 'Surge response',
  'plot-rt': 'Reflection and transmission',
  'plot-profile': 'Tether deflection',
  'view-energy': 'Where the energy goes',
  'view-hydro': 'Hydrodynamic coefficients',
  'view-convergence': 'Convergence, live',
  'view-sea': 'Sea state: irregular waves',
};

/** The sea-state view's caption (sea.js): what the stochastic linearisation does, for students. */
export const SEA_CAPTION = 'An irregular sea is a sum of many regular waves of random phase. Its wave spectrum S_η(ω) '
  + '(JONSWAP: significant wave height Hs = 4√m0, peak period Tp, peak enhancement γ; γ = 1 is Pierson–Moskowitz) says how the '
  + 'variance of the surface elevation is spread over the frequencies ω. Without tether loads the platform answers every '
  + 'component on its own: S_ζ(ω) = |S(ω)/A|² S_η(ω). The drag on the tethers, ½ρw D Cd |v|v, is not linear, so the components '
  + 'interact. The stochastic (Gaussian) linearisation replaces it by a linear damping with one equivalent drag velocity β_j per '
  + 'tether, the same at every frequency (Rd_j = β_j/ω), chosen so that the drag does the same mean work on a Gaussian relative '
  + 'velocity of standard deviation σ_V(z): β_j = (Cd/2)·√(8/π)·∫σ_V³dz / ∫σ_V²dz, with σ_V² = ∫|V_j(z, ω)|² S_η(ω) dω. '
  + 'σ_V comes from the response to the whole sea, which itself depends on β: a fixed point, solved by iteration (the status line '
  + 'says whether it converged). So the linearisation depends on the sea: a higher Hs moves the tethers faster through the water, '
  + 'raises β and lowers the resonance peak; the sea state\'s linearised |S|/A is drawn dotted green on the response plot beside the '
  + 'regular-wave curve of amplitude A (whose Rd follows that one wave). From S_ζ, with m_n = ∫ωⁿ S_ζ dω: significant surge amplitude '
  + '2√m0, mean zero-crossing period Tz = 2π√(m0/m2), and the most probable largest surge amplitude in a storm of duration D, '
  + '√(2 m0 ln(D/Tz)). The y axis is logarithmic: without drag the peak at the surge resonance is narrow and tall.';

export const CAPTIONS = {
  'view-sea': SEA_CAPTION,
  'scene-box': 'The platform, the free surface and both tethers at the selected period, drawn to scale in metres (depth stretched by the stated vertical factor), every motion multiplied by the stated exaggeration: the surface η(x, t) (incident, reflected and transmitted waves with the evanescent modes near the body, eqs 4, 9, 11, 28, 30), the surge ζ = Re(S e^(−iσt)) (eq 26) and the tether deflections χ_j(z, t) (eq 50), all from the solver.',
  'plot-response': 'The platform\'s surge amplitude per unit wave amplitude, |S|/A (dimensionless), against the chosen x axis: S solves the platform equation (eqs 36, 51; eq 54 in matrix form) with the tether drag (solid) and without the tether loads F_d1, F_d2 (dashed, the paper\'s dotted curves).',
  'plot-rt': 'Reflection R = |a_1|/A and transmission T = |c_1|/A of the freely surging platform (the propagating amplitudes of eqs 9, 11, 28, 30 over A), with drag (solid) and without (dashed), and R² + T², which is 1 without drag; dimensionless.',
  'plot-profile': 'The amplitude |χ_j(z)| in metres of each tether\'s horizontal deflection (eqs 49, 50) over the water column, from the anchor at z = −h (Z = 0) to the platform bottom at z = −d (Z = S, eq 48), at the period marked on the curves.',
  'view-energy': 'The fraction of the incident wave power that is reflected (R²), transmitted (T²) and taken out of the waves, P_abs/P_inc (docs/model.md §8: P_abs = ½ Re[F_w conj(−iσS)], the mean work of the wave force on the moving platform, from the solver\'s force and surge; P_inc = ½ρw g A² c_g), against the x axis, with tether drag; dimensionless. Energy is conserved in the fluid, so the three add to 1 at every period: a check of the solver, drawn from two independent sets of its numbers. Without drag P_abs = 0 and R² + T² = 1 (the paper\'s Figs 6a, 11a).',
  'view-hydro': 'What a panel (BEM) code would give for this hull: the wave force on the walls (eq 39) split as F_w = F_exc + S(σ²μa + iσλr), with the added mass μa and radiation damping λr from the radiation problem (eqs 27-35) and the excitation force F_exc from the scattering problem with the body held fixed (eqs 8-25), whose R and T are shown too. Same geometry, periods and fluid solver as the curves.',
  'view-convergence': 'R and |S|/A (dimensionless) of the paper\'s plain eigenfunction matching against the number of modes N kept in every series (eqs 8-35; the paper\'s Fig. 3), at the selected period and at the period range\'s quarter points, for the current parameters; dashed: the converged (Galerkin) value. Vertical line: the paper\'s N = 15. The flow is singular at the platform\'s corners, so the series converge slowly (algebraically).',
};

export const ENERGY_SIGN_NOTE = 'In the paper\'s coupling the whole fluid load on each tether, including the part driven by the wave flow, is passed to the platform, so the tether loads can add energy to the waves as well as remove it: the absorbed fraction can change sign.';

/** The hydro view's caption for the dimensional or the dimensionless forms. */
export function hydroCaption(dimless) {
  return dimless
    ? 'Dimensionless forms: μa/(ρw·2bd) (added mass over the displaced mass per metre), λr/(ρw·σ·2bd), and |F_exc/A|/(ρw·g·2d) (the excitation force per unit wave amplitude over the hydrostatic force of a wave crest of height A on both walls of draft d); the fixed-body R, T are dimensionless already.'
    : 'Units: added mass μa in kg/m, radiation damping λr in N s/m², excitation force per unit wave amplitude |F_exc|/A in N/m² (per metre of platform); fixed-body R and T dimensionless. The same numbers as `tlp hydro`.';
}

// [control on the page, symbol, unit, where it is in the paper]
export const SYMBOLS = [
  ['Water depth h', 'h', 'm', 'seabed at z = −h; eqs 5, 12, 37 (ℓ = h − d)'],
  ['Draft d', 'd', 'm', 'draft after pretension; wall −d < z < 0; eq 37 (d₀ = M/(2ρw b) before)'],
  ['Half-width b', 'b', 'm', 'platform −b < x < b; matching at x = ±b (eqs 16-25)'],
  ['Mass M', 'M', 'kg/m', 'platform mass per metre; eq 36'],
  ['Wave amplitude A', 'A_i', 'm', 'incident wave η_i = −iA_i e^(…) (eq 4)'],
  ['Tether material: Young\'s modulus', 'E', 'GPa', 'stiffness parameter μ (eq 38), K* (eq 37)'],
  ['Tether material: density', 'ρ_t', 'kg/m³', 'tether mass per metre ρ = ρt·πD²/4 (eq 43)'],
  ['Tether diameter D', 'D', 'm', 'Morison loads (eqs 40, 44); A_t = πD²/4 (eq 38)'],
  ['Drag coefficient Cd', 'C_d', '–', 'drag term of eq 40, linearised as Rd (eq 41)'],
  ['Inertia coefficient Cm', 'C_m', '–', 'inertia terms of eqs 40, 44'],
  ['Tether damping C', 'C', 'N s/m²', 'structural damping per metre of tether (eq 43)'],
  ['Tether inset ε', 'ε', 'm', 'tethers at x = −b + ε and b − ε (eq 51)'],
  ['Modes N', 'N', '–', 'terms kept in every series (eqs 8-35, 49); used by plain matching only'],
  ['Period from / to, points', 'T', 's', 'σ = 2π/T (eq 4); the page solves at most 10 000 periods per request'],
  ['x axis ω', 'σ', 'rad/s', 'angular frequency (the page writes ω)'],
  ['x axis kh, ω²h/g', 'k, kh', '1/m, –', 'wavenumber, σ² = gk tanh kh (eq 6 with K₁ = −ik)'],
  ['Significant wave height Hs', 'H_s', 'm', 'sea state (not in the paper): Hs = 4√m0 of the JONSWAP spectrum S_η'],
  ['Peak period Tp', 'T_p', 's', 'sea state: ω_p = 2π/Tp, the peak of S_η'],
  ['Peak enhancement γ', 'γ', '–', 'sea state: JONSWAP peak factor (1 = Pierson–Moskowitz)'],
  ['Equivalent drag velocity', 'β_j', 'm/s', 'stochastic linearisation of the drag of eq 40; Rd_j = β_j/σ in eq 41'],
  ['Links', '', '', 'values from a link are checked by the solver before any work; unknown keys are ignored; at most 20 pins are restored'],
];
