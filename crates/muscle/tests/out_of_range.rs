//! Each model says when its last evaluation lay outside the range its equations are documented
//! for, worked out by hand from its curves' domains (`ehtm_mat156.md` §A.4, `vexat.md` §3.2,
//! §4.4); the EHTM's inverted tendon is checked in `ehtm_properties.rs`.

use muscle::mat156::{Mat156, Mat156Params};
use muscle::vexat::{Vexat, VexatParams};
use muscle::{Control, Initialization, MuscleInput, MuscleModel, OutOfRange};

fn hl2002() -> String {
    format!(
        "{}/../../models/catsoleus/hl2002.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn input(path_length_m: f64, path_velocity_m_per_s: f64) -> MuscleInput {
    MuscleInput {
        time_s: 0.0,
        path_length_m,
        path_velocity_m_per_s,
        control: Control::Activation(1.0),
    }
}

#[test]
fn mat156_reports_each_curve_it_leaves() {
    let params = Mat156Params::load(hl2002()).unwrap();
    let l_ref = params.optimal_length_along_tendon_m;
    // HL2002 tables (ehtm_mat156.md §A.4): SVS over λ in [0.198847, 1.926980], SVR over the
    // normalised strain rate in [−1, 1]; the strain rate is v / l_ref / (SRM · SFR).
    let rate_scale = l_ref * params.maximum_strain_rate_per_s * params.strain_rate_scale_factor;
    let cases = [
        (1.0 * l_ref, 0.0, None),
        (
            0.19 * l_ref,
            0.0,
            Some(OutOfRange::FibreShorterThanActiveCurve),
        ),
        (0.2 * l_ref, 0.0, None),
        (
            1.93 * l_ref,
            0.0,
            Some(OutOfRange::FibreLongerThanActiveCurve),
        ),
        (
            l_ref,
            1.01 * rate_scale,
            Some(OutOfRange::StrainRateOutsideForceVelocityCurve),
        ),
        (
            l_ref,
            -1.01 * rate_scale,
            Some(OutOfRange::StrainRateOutsideForceVelocityCurve),
        ),
        (l_ref, 0.99 * rate_scale, None),
    ];
    for (length, velocity, want) in cases {
        let mut model = Mat156::new(params.clone());
        model.initialize(&input(length, 0.0)).unwrap();
        model.step(&input(length, velocity), 1e-4).unwrap();
        assert_eq!(
            model.out_of_range(),
            want,
            "λ {}, v {velocity}",
            length / l_ref
        );
    }
    // A rigid tendon of 0.05 m: no start on a 0.04 m path, and a path that shortens from
    // 0.06 m to 0.04 m gives λ < 0.
    let mut params = params;
    params.rigid_tendon_length_m = 0.05;
    let mut model = Mat156::new(params);
    assert!(model.initialize(&input(0.04, 0.0)).is_err());
    model.initialize(&input(0.06, 0.0)).unwrap();
    model.step(&input(0.04, -0.02 / 1e-4), 1e-4).unwrap();
    assert_eq!(model.out_of_range(), Some(OutOfRange::TendonLongerThanPath));
}

#[test]
fn vexat_reports_a_fibre_below_its_active_curve() {
    let params = VexatParams::load(hl2002()).unwrap();
    let dt = params.reference_time_step_s;
    let alpha = params.optimal_pennation_angle_deg.to_radians();
    // The path with the fibre at about `fibre_norm` optimal lengths (a slack tendon at
    // zero force, fixed fibre height): the feline f^L domain starts at laN + 2/kX = 0.332.
    let path_for = |fibre_norm: f64| {
        let height = params.optimal_fibre_length_m * alpha.sin();
        let fibre = fibre_norm * params.optimal_fibre_length_m;
        params.tendon_slack_length_m + (fibre * fibre - height * height).max(0.0).sqrt()
    };
    for (fibre_norm, want) in [
        (1.0, None),
        (0.2, Some(OutOfRange::FibreShorterThanActiveCurve)),
        (1.9, Some(OutOfRange::FibreLongerThanActiveCurve)),
    ] {
        let mut model = Vexat::new(params.clone(), Initialization::AsCompiled).unwrap();
        let mut inputs = input(path_for(fibre_norm), 0.0);
        inputs.control = Control::Activation(0.0);
        model.initialize(&inputs).unwrap();
        // The initialisation calls compute no force and report nothing.
        assert_eq!(model.out_of_range(), None);
        for n in 1..=3 {
            inputs.time_s = n as f64 * dt;
            model.step(&inputs, dt).unwrap();
        }
        assert_eq!(model.out_of_range(), want, "fibre at {fibre_norm} l_opt");
    }
}
