//! The `[ehtm]` tables of `models/catsoleus/*.toml` hold the specification's values
//! (`ehtm_params.json`, `ehtm_mat156.md` §B.12), and a bad table gives a message naming the
//! file, table, field and value.

use muscle::ehtm::{ActivationDynamics, DerivedConstants, EhtmParams};
use muscle::params::ParameterFile;
use muscle::registry::{ModelId, ModelOptions, build_model};
use serde_json::Value;

fn model_file(variant: &str) -> String {
    format!(
        "{}/../../models/catsoleus/{variant}.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn spec() -> Value {
    let path = format!(
        "{}/../../../shared/spec/ehtm_params.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read the specification file {path}: {e}"));
    serde_json::from_str(&text).unwrap()
}

fn number(v: &Value) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("not a number in the spec: {v}"))
}

#[test]
fn tables_equal_the_spec() {
    let spec = spec();
    for (file, variant) in [
        ("hl1997", "HL1997"),
        ("hl2002", "HL2002"),
        ("k3", "KBR1994"),
        ("k12", "KBR1994"),
    ] {
        let v = &spec["variants"][variant];
        let m = &v["model_parameters"];
        let value = |name: &str| number(&m[name]["value"]);
        let p = EhtmParams::load(model_file(file)).unwrap_or_else(|e| panic!("{e}"));
        let pairs = [
            (p.maximum_isometric_force_along_tendon_n, "Fmax"),
            (p.optimal_fibre_length_along_tendon_m, "lCEopt"),
            (p.force_length_descending_width, "dWdes"),
            (p.force_length_descending_exponent, "nuCEdes"),
            (p.force_length_ascending_width, "dWasc"),
            (p.force_length_ascending_exponent, "nuCEasc"),
            (p.relative_hill_constant_a, "Arel0"),
            (p.relative_hill_constant_b_per_s, "Brel0"),
            (p.eccentric_slope_ratio, "Secc"),
            (p.eccentric_asymptotic_force_ratio, "Fecc"),
            (p.parallel_elastic_rest_length_normalized, "LPEE0"),
            (p.parallel_elastic_exponent, "nuPEE"),
            (p.parallel_elastic_reference_force_normalized, "FPEE"),
            (p.tendon_slack_length_m, "lSEE0"),
            (p.tendon_transition_strain, "dUSEEnll"),
            (p.tendon_linear_strain_per_transition_force, "dUSEEl"),
            (p.tendon_transition_force_n, "dFSEE0"),
            (p.serial_damping_factor, "D_SE"),
            (p.serial_damping_minimum_ratio, "R_SE"),
        ];
        for (got, name) in pairs {
            assert_eq!(got, value(name), "{file}: {name}");
        }
        let ActivationDynamics::FirstOrder(law) = p.activation_dynamics else {
            panic!("{file}: the benchmark uses ActOpt = 1");
        };
        assert_eq!(law.minimum_activation, value("q0"), "{file}: q0");
        assert_eq!(law.time_constant_s, value("tau_q"), "{file}: tau_q");
        assert_eq!(
            law.deactivation_rate_ratio,
            value("beta_q"),
            "{file}: beta_q"
        );
        assert_eq!(
            p.initial_path_length_m,
            number(&v["initial_path_length_used"]["value"]),
            "{file}: initial path length"
        );
        assert_eq!(
            p.reference_time_step_s,
            number(&v["time_step_s"]),
            "{file}: dt"
        );

        // Derived constants (§B.2), against the spec's double-precision values.
        let d = DerivedConstants::new(&p);
        let dc = &v["derived_constants"];
        for (got, name) in [
            (d.parallel_elastic_rest_length_m, "l_PEE0_m"),
            (d.parallel_elastic_stiffness, "K_PEE"),
            (d.tendon_transition_length_m, "l_SEE_nll_m"),
            (d.tendon_toe_exponent, "nu_SEE"),
            (d.tendon_toe_stiffness, "K_SEE_nl"),
            (d.tendon_linear_stiffness_n_per_m, "K_SEE_l_N_per_m"),
            (d.maximum_serial_damping_n_s_per_m, "d_SE_max_Ns_per_m"),
            (d.maximum_shortening_velocity_m_per_s, "vmax_q1_m_per_s"),
        ] {
            let expected = number(&dc[name]);
            let rel = ((got - expected) / expected).abs();
            assert!(
                rel <= 1e-12,
                "{file}: {name} = {got:e}, spec {expected:e} ({rel:.1e})"
            );
        }
    }
}

#[test]
fn the_registry_builds_the_ehtm() {
    let file = ParameterFile::load(model_file("hl2002")).unwrap();
    let model = build_model(ModelId::EHTM, &file, &ModelOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.name(), "ehtm");
    assert_eq!(model.reference_time_step_s(), 5e-5);
    assert_eq!(
        model.state_names(),
        ["contractile_element_length_m", "activation_level"]
    );
}

/// A complete `[ehtm]` table (the HL1997 values) with one line replaced, removed or added.
const TABLE: &str = r#"description = "d"
variant = "V"
[ehtm]
source = "test"
maximum_isometric_force_along_tendon_n = 40.2658
optimal_fibre_length_along_tendon_m = 0.0476046
force_length_descending_width = 0.5852982
force_length_descending_exponent = 1.1680074
force_length_ascending_width = 0.5428657
force_length_ascending_exponent = 2.0901
relative_hill_constant_a = 0.1499274
relative_hill_constant_b_per_s = 0.4247756
eccentric_slope_ratio = 20.070496
eccentric_asymptotic_force_ratio = 1.3194354
parallel_elastic_rest_length_normalized = 0.8133809
parallel_elastic_exponent = 1.3842622
parallel_elastic_reference_force_normalized = 2.9452673
tendon_slack_length_m = 0.0340783
tendon_transition_strain = 0.0258751
tendon_linear_strain_per_transition_force = 0.0133751
tendon_transition_force_n = 16.15674
serial_damping_factor = 0.3
serial_damping_minimum_ratio = 0.01
initial_path_length_m = 0.0717682
reference_time_step_s = 0.00005
activation_dynamics = "first_order"
[ehtm.activation]
minimum_activation = 1.0e-4
time_constant_s = 0.025
deactivation_rate_ratio = 0.5
"#;

/// The error message for [`TABLE`] with the line of `key` replaced by `with` (empty: removed).
fn error_with(key: &str, with: &str) -> String {
    let mut found = false;
    let text: String = TABLE
        .lines()
        .map(|l| {
            if l.starts_with(&format!("{key} =")) {
                found = true;
                with.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(found, "the table has no key {key}");
    let file = ParameterFile::parse(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    EhtmParams::from_file(&file)
        .expect_err("the table should be rejected")
        .to_string()
}

#[test]
fn the_complete_table_loads() {
    let file = ParameterFile::parse(TABLE, "test.toml").unwrap();
    let p = EhtmParams::from_file(&file).unwrap_or_else(|e| panic!("{e}"));
    let mut hl1997 = EhtmParams::load(model_file("hl1997")).unwrap_or_else(|e| panic!("{e}"));
    hl1997.source = "test".to_string();
    assert_eq!(p, hl1997);
}

#[test]
fn missing_field() {
    assert_eq!(
        error_with("tendon_slack_length_m", ""),
        "test.toml: [ehtm] missing field `tendon_slack_length_m`"
    );
    assert_eq!(
        error_with("time_constant_s", ""),
        "test.toml: [ehtm.activation] missing field `time_constant_s`"
    );
}

#[test]
fn unknown_field() {
    assert_eq!(
        error_with("source", "source = \"test\"\ntendon_slack_length = 0.034"),
        "test.toml: [ehtm] unknown field `tendon_slack_length` (expected one of: source, \
         maximum_isometric_force_along_tendon_n, optimal_fibre_length_along_tendon_m, \
         force_length_descending_width, force_length_descending_exponent, \
         force_length_ascending_width, force_length_ascending_exponent, \
         relative_hill_constant_a, relative_hill_constant_b_per_s, eccentric_slope_ratio, \
         eccentric_asymptotic_force_ratio, parallel_elastic_rest_length_normalized, \
         parallel_elastic_exponent, parallel_elastic_reference_force_normalized, \
         tendon_slack_length_m, tendon_transition_strain, \
         tendon_linear_strain_per_transition_force, tendon_transition_force_n, \
         serial_damping_factor, serial_damping_minimum_ratio, initial_path_length_m, \
         reference_time_step_s, activation_dynamics, activation)"
    );
    // A Hatze constant under the first-order law.
    assert_eq!(
        error_with(
            "deactivation_rate_ratio",
            "deactivation_rate_ratio = 0.5\ncalcium_rate_constant_per_s = 11.3"
        ),
        "test.toml: [ehtm.activation] unknown field `calcium_rate_constant_per_s` (expected one \
         of: minimum_activation, time_constant_s, deactivation_rate_ratio)"
    );
}

#[test]
fn a_parallel_elastic_element_starting_beyond_its_reference_length_is_refused() {
    assert_eq!(
        error_with(
            "parallel_elastic_rest_length_normalized",
            "parallel_elastic_rest_length_normalized = 1.6"
        ),
        "test.toml: [ehtm] `parallel_elastic_rest_length_normalized` = 1.6 is outside (0, \
         1.5852982), below 1 + force_length_descending_width (the parallel elastic force must \
         start below the length where it reaches parallel_elastic_reference_force_normalized, \
         ehtm_mat156.md §B.2)"
    );
}

#[test]
fn out_of_range_values() {
    assert_eq!(
        error_with("tendon_slack_length_m", "tendon_slack_length_m = -0.034"),
        "test.toml: [ehtm] `tendon_slack_length_m` = -0.034 is outside (0, 10] (a length above 10 m \
         is no muscle's)"
    );
    assert_eq!(
        error_with(
            "eccentric_asymptotic_force_ratio",
            "eccentric_asymptotic_force_ratio = 0.9"
        ),
        "test.toml: [ehtm] `eccentric_asymptotic_force_ratio` = 0.9 is outside (1, inf)"
    );
    assert_eq!(
        error_with(
            "serial_damping_minimum_ratio",
            "serial_damping_minimum_ratio = 1.5"
        ),
        "test.toml: [ehtm] `serial_damping_minimum_ratio` = 1.5 is outside [0, 1]"
    );
    assert_eq!(
        error_with("serial_damping_factor", "serial_damping_factor = 0.0"),
        "test.toml: [ehtm] `serial_damping_factor` = 0 is outside (0, inf)"
    );
    assert_eq!(
        error_with(
            "force_length_descending_width",
            "force_length_descending_width = nan"
        ),
        "test.toml: [ehtm] `force_length_descending_width` = NaN is outside (0, inf)"
    );
    assert_eq!(
        error_with("minimum_activation", "minimum_activation = 0.0"),
        "test.toml: [ehtm.activation] `minimum_activation` = 0 is outside (0, 1)"
    );
}

#[test]
fn unknown_activation_law() {
    assert_eq!(
        error_with("activation_dynamics", "activation_dynamics = \"zajac\""),
        "test.toml: [ehtm] `activation_dynamics` = \"zajac\" is not \"first_order\" or \"hatze\""
    );
    assert_eq!(
        error_with(
            "maximum_isometric_force_along_tendon_n",
            "maximum_isometric_force_along_tendon_n = \"40\""
        ),
        "test.toml: [ehtm] `maximum_isometric_force_along_tendon_n` = \"40\" is not a number"
    );
}

#[test]
fn hatze_table_loads_and_checks_k() {
    let hatze = TABLE.replace(
        "activation_dynamics = \"first_order\"\n[ehtm.activation]\nminimum_activation = 1.0e-4\n\
         time_constant_s = 0.025\ndeactivation_rate_ratio = 0.5\n",
        "activation_dynamics = \"hatze\"\n[ehtm.activation]\nminimum_activation = 0.005\n\
         calcium_scale_mol_per_l = 1.373e-4\ncalcium_sensitivity_l_per_mol = 5.27e4\n\
         length_dependence_constant = 2.9\ncalcium_rate_constant_per_s = 11.3\n",
    );
    assert_ne!(hatze, TABLE);
    let file = ParameterFile::parse(&hatze, "test.toml").unwrap();
    let p = EhtmParams::from_file(&file).unwrap_or_else(|e| panic!("{e}"));
    let ActivationDynamics::Hatze(law) = p.activation_dynamics else {
        panic!("hatze expected");
    };
    assert_eq!(law.calcium_rate_constant_per_s, 11.3);
    let bad = hatze.replace(
        "length_dependence_constant = 2.9",
        "length_dependence_constant = 1",
    );
    let file = ParameterFile::parse(&bad, "test.toml").unwrap();
    assert_eq!(
        EhtmParams::from_file(&file).unwrap_err().to_string(),
        "test.toml: [ehtm.activation] `length_dependence_constant` = 1 is outside (1, inf)"
    );
}
