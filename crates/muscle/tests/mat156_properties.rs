//! Properties of MAT_156 over random inputs inside its curves' domains: no error, a finite
//! force between the passive force and the largest the curves allow, an activation in
//! [0, 1] that moves towards a constant excitation without overshooting it, and no report of
//! leaving the valid range.

use muscle::mat156::{Mat156, Mat156Params};
use muscle::{Control, MuscleInput, MuscleModel};
use proptest::prelude::*;

fn params(variant: &str) -> Mat156Params {
    let path = format!(
        "{}/../../models/catsoleus/{variant}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Mat156Params::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn variant() -> impl Strategy<Value = Mat156Params> {
    prop_oneof![Just(params("hl1997")), Just(params("hl2002"))]
}

fn largest(values: &[f64]) -> f64 {
    values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// A fraction in [0, 1] of the way through `[low, high]`, kept 1 % inside the ends.
fn inside(low: f64, high: f64, fraction: f64) -> f64 {
    low + (high - low) * (0.01 + 0.98 * fraction)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Held excitation, random stretch and strain rate inside the curves: every step's force
    /// lies within the bounds the curves set, and the activation approaches the excitation
    /// from below (it starts at 0).
    #[test]
    fn forces_stay_within_the_curves(
        p in variant(),
        stretch_fraction in 0.0..1.0f64,
        rate_fraction in 0.0..1.0f64,
        excitation in 0.0..=1.0f64,
        steps in 1usize..400,
    ) {
        let (fl, fv) = (&p.active_force_length, &p.force_velocity);
        let stretch = inside(fl.x()[0], fl.x()[fl.x().len() - 1], stretch_fraction);
        let normalized_rate = inside(fv.x()[0], fv.x()[fv.x().len() - 1], rate_fraction);
        let l_ref = p.optimal_length_along_tendon_m;
        let velocity = normalized_rate * p.maximum_strain_rate_per_s * p.strain_rate_scale_factor * l_ref;
        let path = p.rigid_tendon_length_m + stretch * l_ref;
        let bound = p.peak_isometric_force_n
            * (largest(fl.y()) * largest(fv.y()) + largest(p.passive_force_length.y()));
        let passive = p.peak_isometric_force_n * p.passive_force_length.evaluate(stretch);
        let mut model = Mat156::new(p);
        let dt = model.reference_time_step_s();
        let mut input = MuscleInput {
            time_s: 0.0,
            path_length_m: path,
            path_velocity_m_per_s: velocity,
            control: Control::Excitation(excitation),
        };
        model.initialize(&input).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let mut previous_activation = 0.0;
        for n in 1..=steps {
            input.time_s = n as f64 * dt;
            let out = model.step(&input, dt).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let force = out.force_n.expect("MAT_156 gives a force");
            prop_assert!(force.is_finite());
            // Damping is 0 in these files: the force is the curves' alone.
            prop_assert!(force >= passive * (1.0 - 1e-12) && force <= bound, "{force} N at step {n}");
            prop_assert!((0.0..=1.0).contains(&out.activation));
            prop_assert!(out.activation >= previous_activation - 1e-15, "activation fell");
            prop_assert!(out.activation <= excitation + 1e-12, "activation overshot");
            previous_activation = out.activation;
            prop_assert!(model.out_of_range().is_none(), "{:?}", model.out_of_range());
        }
    }
}
