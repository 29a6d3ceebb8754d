//! The parameter files in `models/` hold exactly the specification's values: every MAT_156
//! card value and curve point of `../shared/spec/mat156_params.json`.

use muscle::mat156::Mat156Params;
use serde_json::Value;
use workspace_tests::{models_dir, read_spec};

fn number(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

#[test]
fn mat156_tables_equal_the_spec() {
    let spec: Value = serde_json::from_str(&read_spec("mat156_params.json")).unwrap();
    for (file, variant) in [
        ("hl1997", "HL1997"),
        ("hl2002", "HL2002"),
        ("k3", "KBR1994"),
        ("k12", "KBR1994"),
    ] {
        let v = &spec["variants"][variant];
        let p = Mat156Params::load(models_dir().join(format!("catsoleus/{file}.toml")))
            .unwrap_or_else(|e| panic!("{e}"));
        let values = &v["parameter_file_values"];
        let card = &v["card_MAT_156"];
        assert_eq!(
            p.optimal_length_along_tendon_m,
            number(&values["lceOptAT"]),
            "{file}"
        );
        assert_eq!(p.peak_isometric_force_n, number(&card["PIS"]), "{file}");
        assert_eq!(
            p.maximum_strain_rate_per_s,
            number(&card["SRM_value"]),
            "{file}"
        );
        assert_eq!(p.strain_rate_scale_factor, number(&card["SFR"]), "{file}");
        assert_eq!(p.damping_n_s, number(&card["DMP"]), "{file}");
        assert_eq!(
            p.initial_path_length_m,
            number(&v["initial_path_length_used"]["value"]),
            "{file}"
        );
        assert_eq!(p.reference_time_step_s, number(&values["dtInt"]), "{file}");
        let filter = &v["activation_ALM"]["filter"];
        assert_eq!(
            p.activation_filter.excitation_time_constant_s,
            number(&filter["tau_ne_s"])
        );
        assert_eq!(
            p.activation_filter.activation_rise_time_constant_s,
            number(&filter["tau_rise_s"])
        );
        assert_eq!(
            p.activation_filter.activation_fall_time_constant_s,
            number(&filter["tau_fall_s"])
        );
        for (curve, lcid) in [
            (&p.active_force_length, "10"),
            (&p.passive_force_length, "11"),
            (&p.force_velocity, "12"),
        ] {
            let c = &v["curves"][lcid];
            let x: Vec<f64> = c["x"].as_array().unwrap().iter().map(number).collect();
            let y: Vec<f64> = c["y"].as_array().unwrap().iter().map(number).collect();
            assert_eq!(curve.x(), x.as_slice(), "{file} curve {lcid} abscissae");
            assert_eq!(curve.y(), y.as_slice(), "{file} curve {lcid} ordinates");
        }
    }
}
