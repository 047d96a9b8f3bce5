//! Property tests over random valid inputs: no NaN/inf anywhere, and the
//! energy identities hold.
use proptest::prelude::*;
use tlp_surge::inputs::Inputs;
use tlp_surge::sweep::Solver;

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    #[test]
    fn random_valid_inputs_give_finite_energy_consistent_curves(
        depth in 3.0f64..60.0,
        draft_frac in 0.05f64..0.8,
        half_width in 0.2f64..12.0,
        mass_frac in 0.05f64..0.95,
        amplitude in 0.01f64..1.0,
        youngs in 0.3e9f64..20e9,
        diameter in 0.01f64..0.2,
        cd in 0.0f64..2.0,
        cm in 1.0f64..2.5,
        damping in 0.0f64..50.0,
        inset_frac in 0.01f64..0.9,
        modes in 1usize..25,
        t1 in 1.5f64..30.0,
    ) {
        let draft = draft_frac * depth;
        let inp = Inputs {
            depth, draft, half_width,
            mass: mass_frac * 2.0 * 1025.0 * half_width * draft,
            amplitude, youngs: Some(youngs), diameter, cd, cm, damping,
            inset: inset_frac * half_width, modes: modes as f64,
            periods: Some(vec![t1, t1 * 1.37]),
            method: "plain".into(),
            ..Inputs::default()
        };
        let (g, d, p) = inp.resolve().unwrap();
        let mut s = Solver::new();
        let hydro = s.hydro(&g, &p, 1025.0).unwrap();
        for h in &hydro {
            prop_assert!(h.added_mass.is_finite() && h.radiation_damping.is_finite() && h.excitation_force.is_finite());
            prop_assert!((h.fixed_reflection.powi(2) + h.fixed_transmission.powi(2) - 1.0).abs() < 1e-10);
        }
        let curve = s.curve(&g, &d, &p).unwrap();
        for (c, full) in curve.iter().zip(s.last_responses()) {
            prop_assert!((c.reflection_no_drag.powi(2) + c.transmission_no_drag.powi(2) - 1.0).abs() < 1e-10);
            prop_assert!(c.response_no_drag.is_finite());
            if c.status != "tether_resonance" {
                let (r, t, s) = (c.reflection.unwrap(), c.transmission.unwrap(), c.response.unwrap());
                prop_assert!(r.is_finite() && t.is_finite() && s.is_finite() && c.rd1.unwrap().is_finite());
                // 1 - R² - T² = P_abs / P_inc with the drag loads in.
                let a = d.amplitude;
                let vel = num_complex::Complex64::new(0.0, -full.omega) * full.surge;
                let pabs = 0.5 * (full.wave_force * vel.conj()).re;
                let cg = tlp_surge::waves::group_velocity(full.omega, full.k, g.depth);
                let pinc = 0.5 * 1025.0 * g.gravity * a * a * cg;
                prop_assert!((1.0 - r * r - t * t - pabs / pinc).abs() < 1e-9, "energy {} vs {}", 1.0 - r * r - t * t, pabs / pinc);
            }
        }
    }
}
