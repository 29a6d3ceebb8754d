//! The committed parameter files hold the values of `human_muscle_params.md`: per-muscle values
//! of two muscles worked out by hand from the sheets, the generic sets, and MAT_156's curves
//! against the table printed in §3.1.

mod common;

use common::{models_dir, params_md_file};
use muscle::ehtm::{ActivationDynamics, EhtmParams};
use muscle::mat156::Mat156Params;
use muscle::params::ParameterFile;
use muscle::vexat::VexatParams;
use muscle::{Control, ModelId, ModelOptions, MuscleInput, build_model};

struct Loaded {
    file: ParameterFile,
    mat156: Mat156Params,
    ehtm: EhtmParams,
    vexat: VexatParams,
}

fn load(name: &str) -> Loaded {
    let file = ParameterFile::load(models_dir().join(format!("{name}.toml")))
        .unwrap_or_else(|e| panic!("{e}"));
    Loaded {
        mat156: Mat156Params::from_file(&file).unwrap(),
        ehtm: EhtmParams::from_file(&file).unwrap(),
        vexat: VexatParams::from_file(&file).unwrap(),
        file,
    }
}

/// `a` equals the hand value `b` to `rel` relative.
fn near(a: f64, b: f64, rel: f64, what: &str) {
    assert!((a - b).abs() <= rel * b.abs(), "{what}: {a} != {b}");
}

/// The MAT_156 force at `length` (m), at rest (activation 0): PIS·SSP(λ).
fn mat156_passive_force_n(file: &ParameterFile, length: f64) -> f64 {
    let mut model = build_model(ModelId::MAT156, file, &ModelOptions::default()).unwrap();
    model
        .initialize(&MuscleInput {
            time_s: 0.0,
            path_length_m: length,
            path_velocity_m_per_s: 0.0,
            control: Control::Activation(0.0),
        })
        .unwrap()
        .force_n
        .unwrap()
}

#[test]
fn soleus_values_by_hand() {
    // Sheet: Fmax 3549 N, l_opt 0.05 m, l_ts 0.25 m, alpha 0.43633 rad, L_ref 0.2914 m.
    // alpha = 25 deg - 2.313e-6 rad (25 deg = 0.436332313 rad), so
    // cos alpha = cos 25 deg + sin 25 deg x 2.313e-6 = 0.906307787 + 0.000000978 = 0.906308765.
    let m = load("soleus");
    let cos = 0.906308765;
    // Fmax_card = 3549 x 0.906308765 = 3194.1 + 22.3898 = 3216.4898 N.
    near(
        m.ehtm.maximum_isometric_force_along_tendon_n,
        3216.4898,
        1e-7,
        "EHTM Fmax",
    );
    near(3549.0 * cos, 3216.4898, 1e-7, "the arithmetic");
    // dFSEE0 = 0.4 x 3216.4898 = 1286.5959 N.
    near(
        m.ehtm.tendon_transition_force_n,
        1286.5959,
        1e-7,
        "EHTM dFSEE0",
    );
    // lCEopt = 0.05 x 0.906308765 = 0.04531544 m.
    near(
        m.ehtm.optimal_fibre_length_along_tendon_m,
        0.04531544,
        1e-7,
        "EHTM lCEopt",
    );
    assert_eq!(m.ehtm.tendon_slack_length_m, 0.25);
    // MAT_156: the same along-tendon force and length; lambda at L_ref =
    // (0.2914 - 0.25)/0.04531544 = 0.0414/0.04531544 = 0.913596.
    near(m.mat156.peak_isometric_force_n, 3216.4898, 1e-7, "PIS");
    near(
        m.mat156.optimal_length_along_tendon_m,
        0.04531544,
        1e-7,
        "l_ref",
    );
    let lambda = (m.mat156.initial_path_length_m - m.mat156.rigid_tendon_length_m)
        / m.mat156.optimal_length_along_tendon_m;
    near(lambda, 0.913596, 1e-6, "lambda at L_ref");
    // SSP between (0.90, 0.00934449038) and (0.92, 0.0123000188) of the JSON table:
    // 0.00934449 + 0.00295553 x 0.013596/0.02 = 0.00934449 + 0.00200916 = 0.01135365, so
    // the force at rest is 3216.4898 x 0.01135365 = 36.5189 N.
    near(
        mat156_passive_force_n(&m.file, 0.2914),
        36.5189,
        1e-5,
        "MAT_156 passive force at L_ref",
    );
    // VEXAT takes the fibre values and alpha in degrees: 0.43633 x 180/pi = 24.999867.
    assert_eq!(m.vexat.max_isometric_force_n, 3549.0);
    assert_eq!(m.vexat.optimal_fibre_length_m, 0.05);
    assert_eq!(m.vexat.tendon_slack_length_m, 0.25);
    near(
        m.vexat.optimal_pennation_angle_deg,
        24.999867,
        1e-7,
        "alphaOptD",
    );
    for l0 in [
        m.mat156.initial_path_length_m,
        m.ehtm.initial_path_length_m,
        m.vexat.initial_path_length_m,
    ] {
        assert_eq!(l0, 0.2914);
    }
}

#[test]
fn upper_trapezius_values_by_hand() {
    // The most pennate muscle. Sheet: Fmax 108.64 N, l_opt 0.08366 m, l_ts 0.11874 m,
    // alpha 0.5236 rad, L_ref 0.1994 m. alpha = 30 deg + 1.224e-6 rad (30 deg = 0.523598776),
    // so cos alpha = 0.866025404 - 0.5 x 1.224e-6 = 0.866024792.
    let m = load("trap_cl");
    // Fmax_card = 108.64 x 0.866024792 = 94.08493 N; dFSEE0 = 0.4 x that = 37.63397 N.
    near(
        m.ehtm.maximum_isometric_force_along_tendon_n,
        94.08493,
        1e-6,
        "EHTM Fmax",
    );
    near(
        m.ehtm.tendon_transition_force_n,
        37.63397,
        1e-6,
        "EHTM dFSEE0",
    );
    near(m.mat156.peak_isometric_force_n, 94.08493, 1e-6, "PIS");
    // l_ref = 0.08366 x 0.866024792 = 0.07245163 m.
    near(
        m.mat156.optimal_length_along_tendon_m,
        0.07245163,
        1e-7,
        "l_ref",
    );
    near(
        m.ehtm.optimal_fibre_length_along_tendon_m,
        0.07245163,
        1e-7,
        "lCEopt",
    );
    // lambda at L_ref = (0.1994 - 0.11874)/0.07245163 = 0.08066/0.07245163 = 1.113294.
    let lambda = (m.mat156.initial_path_length_m - m.mat156.rigid_tendon_length_m)
        / m.mat156.optimal_length_along_tendon_m;
    near(lambda, 1.113294, 1e-6, "lambda at L_ref");
    // SSP between (1.10, 0.0754664962) and (1.12, 0.0900745483):
    // 0.0754665 + 0.0146081 x 0.013294/0.02 = 0.0754665 + 0.0097100 = 0.0851765; force at rest
    // 94.08493 x 0.0851765 = 8.01383 N.
    near(
        mat156_passive_force_n(&m.file, 0.1994),
        8.01383,
        1e-5,
        "MAT_156 passive force at L_ref",
    );
    // alphaOptD = 0.5236 x 180/pi = 30.000070.
    near(
        m.vexat.optimal_pennation_angle_deg,
        30.000070,
        1e-7,
        "alphaOptD",
    );
    assert_eq!(m.vexat.max_isometric_force_n, 108.64);
    assert_eq!(m.vexat.tendon_slack_length_m, 0.11874);
}

#[test]
fn generic_sets_are_the_default_choices() {
    let m = load("soleus");
    // EHTM set A (§1.1) and Hatze's law (§1.2).
    let e = &m.ehtm;
    let set_a = [
        (e.force_length_descending_width, 0.45),
        (e.force_length_descending_exponent, 1.5),
        (e.force_length_ascending_width, 0.45),
        (e.force_length_ascending_exponent, 3.0),
        (e.relative_hill_constant_a, 0.2),
        (e.relative_hill_constant_b_per_s, 2.0),
        (e.eccentric_slope_ratio, 2.0),
        (e.eccentric_asymptotic_force_ratio, 1.5),
        (e.parallel_elastic_rest_length_normalized, 0.95),
        (e.parallel_elastic_exponent, 2.5),
        (e.parallel_elastic_reference_force_normalized, 2.0),
        (e.tendon_transition_strain, 0.0425),
        (e.tendon_linear_strain_per_transition_force, 0.017),
        (e.serial_damping_factor, 0.3),
        (e.serial_damping_minimum_ratio, 0.01),
        (e.reference_time_step_s, 5e-5),
    ];
    for (i, (value, expected)) in set_a.into_iter().enumerate() {
        assert_eq!(value, expected, "EHTM value {i}");
    }
    let ActivationDynamics::Hatze(h) = e.activation_dynamics else {
        panic!("EHTM activation is {:?}, not Hatze", e.activation_dynamics);
    };
    assert_eq!(h.minimum_activation, 0.005);
    assert_eq!(h.calcium_scale_mol_per_l, 1.37e-4);
    assert_eq!(h.calcium_sensitivity_l_per_mol, 5.27e4);
    assert_eq!(h.length_dependence_constant, 2.9);
    assert_eq!(h.calcium_rate_constant_per_s, 11.3);
    // Tendon strain at Fmax: 0.0425 + 0.017 x (1 - 0.4)/0.4 = 0.068 (§1.1, §4).
    let ratio = e.tendon_transition_force_n / e.maximum_isometric_force_along_tendon_n;
    near(
        e.tendon_transition_strain
            + e.tendon_linear_strain_per_transition_force * (1.0 / ratio - 1.0),
        0.068,
        1e-12,
        "EHTM tendon strain at Fmax",
    );
    // VEXAT generic human set (§2.1).
    let v = &m.vexat;
    let generic = [
        (v.activation_time_constant_s, 0.010),
        (v.deactivation_time_constant_s, 0.040),
        (v.tendon_strain_at_isometric_force, 0.049),
        (v.tendon_damping_s, 0.0556),
        (v.passive_force_scale, 1.0),
        (v.passive_length_shift_norm, 0.0),
        (v.ecm_force_fraction, 0.56),
        (v.titin_bond_location_in_pevk, 0.5),
        (v.titin_bond_min_half_ce_length_norm, 0.4),
        (v.titin_bond_activation_threshold, 0.1),
        (v.titin_active_damping_s, 65.0),
        (v.titin_passive_damping_s, 0.05),
        (v.crossbridge_stiffness_nn, 47.9),
        (v.crossbridge_damping_s, 0.35),
        (v.tracking_gain_per_s2, 1000.0),
        (v.tracking_activation_scale, 0.05),
        (v.max_contraction_velocity_per_s, 10.0),
        (v.hill_tracking_time_constant_s2, 0.001),
        (v.attachment_damping_per_s2, 1.0),
        (v.numerical_damping_s, 1e-4),
        (v.reference_time_step_s, 5e-5),
    ];
    for (i, (value, expected)) in generic.into_iter().enumerate() {
        assert_eq!(value, expected, "VEXAT value {i}");
    }
    assert!(!v.rigid_tendon);
    assert_eq!(v.card_only.control_type, 0);
    // MAT_156 (§3.2, §3.3).
    let p = &m.mat156;
    assert_eq!(p.maximum_strain_rate_per_s, 10.0);
    assert_eq!(p.strain_rate_scale_factor, 1.0);
    assert_eq!(p.damping_n_s, 0.0);
    assert_eq!(p.reference_time_step_s, 1e-4);
    assert_eq!(p.activation_filter.excitation_time_constant_s, 0.035);
    assert_eq!(p.activation_filter.activation_rise_time_constant_s, 0.010);
    assert_eq!(p.activation_filter.activation_fall_time_constant_s, 0.040);
}

/// The cells of the row of `table` whose first cell is `label`.
fn row<'a>(table: &'a str, label: &str) -> Vec<&'a str> {
    let line = table
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with(&format!("| {label} |")))
        .unwrap_or_else(|| panic!("no row `{label}` in human_muscle_params.md §3.1"));
    line.trim_matches('|')
        .split('|')
        .map(str::trim)
        .skip(1)
        .collect()
}

#[test]
fn mat156_curves_match_the_printed_table_of_section_3_1() {
    let md = std::fs::read_to_string(params_md_file()).expect("the .md reads");
    let start = md.find("### 3.1 Curves").expect("§3.1 in the .md");
    let end = start + md[start..].find("### 3.2").expect("§3.2 after §3.1");
    let table = &md[start..end];
    let lambdas: Vec<f64> = row(table, "λ").iter().map(|c| c.parse().unwrap()).collect();
    assert_eq!(lambdas.len(), 12, "λ = 0.5 ... 1.6");
    assert_eq!(lambdas[0], 0.5);
    assert_eq!(lambdas[11], 1.6);
    let m = load("soleus");
    for (label, curve) in [
        ("SVS", &m.mat156.active_force_length),
        ("SSP", &m.mat156.passive_force_length),
    ] {
        let printed = row(table, label);
        assert_eq!(printed.len(), lambdas.len(), "{label} row");
        for (&lambda, cell) in lambdas.iter().zip(&printed) {
            let value: f64 = cell.parse().unwrap();
            let digits = cell.split('.').nth(1).map_or(0, str::len);
            let half_unit = 0.5 * 10f64.powi(-(digits as i32));
            let ours = curve.evaluate(lambda);
            assert!(
                (ours - value).abs() <= half_unit + 1e-12,
                "{label}({lambda}) = {ours}, printed {cell}"
            );
        }
    }
    // The SVR points quoted in §3.1 item 1. Those on the table's 0.02 grid match to their
    // printed digits; −0.25 and 0.05 fall between grid points, where the table interpolates
    // linearly and the printed value (of the smooth curve) lies between the two neighbours.
    let svr = &m.mat156.force_velocity;
    for (rate, printed, half_unit) in [
        (-1.0, 1.22e-4, 0.005e-4),
        (-0.5, 0.2062, 0.5e-4),
        (0.0, 1.0, 0.0),
        (0.1, 1.315, 0.5e-3),
        (1.0, 1.45, 0.5e-2),
    ] {
        let ours = svr.evaluate(rate);
        assert!(
            (ours - printed).abs() <= half_unit + 1e-12,
            "SVR({rate}) = {ours}, printed {printed}"
        );
    }
    for (rate, printed) in [(-0.25, 0.4454), (0.05, 1.3053)] {
        let (below, above) = (svr.evaluate(rate - 0.01), svr.evaluate(rate + 0.01));
        assert!(
            below < printed && printed < above,
            "SVR({rate}) printed {printed}, neighbours {below} and {above}"
        );
    }
    // "then slope 0.15": from 0.1 to 1, (1.45 - 1.315)/0.9 = 0.15.
    near(
        (svr.evaluate(1.0) - svr.evaluate(0.1)) / 0.9,
        0.15,
        1e-3,
        "SVR slope above 0.1",
    );
}
