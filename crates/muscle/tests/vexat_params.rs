//! The `[vexat]` tables of the cat-soleus parameter files against `vexat_params.json` (read at
//! test time), their derived constants (`vexat.md` §2.3), and the messages of the errors a
//! user meets when a table or its curve file is wrong.

use std::path::PathBuf;

use muscle::params::ParameterFile;
use muscle::registry::{Initialization, ModelId, ModelOptions, build_model};
use muscle::vexat::{Animal, VexatConstants, VexatParams};
use serde_json::Value;

fn spec_file(name: &str) -> Value {
    let path = format!("{}/../../../shared/spec/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("the reference file {path} is needed: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn catsoleus(file: &str) -> PathBuf {
    PathBuf::from(format!(
        "{}/../../models/catsoleus/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
}

const VARIANTS: [(&str, &str); 4] = [
    ("HL1997", "hl1997.toml"),
    ("HL2002", "hl2002.toml"),
    ("K3", "k3.toml"),
    ("K12", "k12.toml"),
];

/// The table's value of `cm(i)`, i = 1..34.
fn cm_of(p: &VexatParams, i: usize) -> f64 {
    let card = &p.card_only;
    match i {
        1 => f64::from(card.stimulus_curve_id),
        2 => p.default_excitation,
        3 => p.activation_time_constant_s,
        4 => p.deactivation_time_constant_s,
        5 => p.max_isometric_force_n,
        6 => p.optimal_fibre_length_m,
        7 => p.optimal_pennation_angle_deg,
        8 => f64::from(u8::from(p.rigid_tendon)),
        9 => p.tendon_slack_length_m,
        10 => p.tendon_strain_at_isometric_force,
        11 => p.tendon_damping_s,
        12 => p.passive_force_scale,
        13 => p.passive_length_shift_norm,
        14 => p.ecm_force_fraction,
        15 => p.titin_bond_location_in_pevk,
        16 => p.titin_bond_min_half_ce_length_norm,
        17 => p.titin_bond_activation_threshold,
        18 => p.titin_active_damping_s,
        19 => p.titin_passive_damping_s,
        20 => p.crossbridge_stiffness_nn,
        21 => p.crossbridge_damping_s,
        22 => p.tracking_gain_per_s2,
        23 => p.tracking_activation_scale,
        24 => p.max_contraction_velocity_per_s,
        25 => p.hill_tracking_time_constant_s2,
        26 => p.attachment_damping_per_s2,
        27 => p.numerical_damping_s,
        28 => match p.curves.animal {
            Animal::Human => 0.0,
            Animal::Feline => 1.0,
        },
        29 => f64::from(card.control_type),
        30 => card.reflex_delay_s,
        31 => card.reflex_threshold,
        32 => p.control_onset_time_s,
        33 => f64::from(card.output_level),
        34 => card.output_interval_s,
        _ => unreachable!(),
    }
}

#[test]
fn tables_hold_every_card_value() {
    let spec = spec_file("vexat_params.json");
    for (variant, file) in VARIANTS {
        let p = VexatParams::load(catsoleus(file)).unwrap_or_else(|e| panic!("{e}"));
        let v = &spec["variants"][variant];
        let cm = v["cm"].as_array().unwrap();
        assert_eq!(cm.len(), 34);
        for (i, value) in cm.iter().enumerate() {
            assert_eq!(
                cm_of(&p, i + 1),
                value.as_f64().unwrap(),
                "{variant} cm({})",
                i + 1
            );
        }
        assert_eq!(
            p.initial_path_length_m,
            v["initial_path_length_m"].as_f64().unwrap()
        );
        assert_eq!(
            p.reference_time_step_s,
            v["lsdyna_time_step_s"].as_f64().unwrap()
        );
        assert!(p.source.contains("Umat43"), "{variant}: {}", p.source);
    }
}

#[test]
fn test_vector_cards_are_the_tables() {
    // Each reference trajectory lists the cm vector it ran with: the variant's card with
    // cm(8) (rigid tendon) and cm(29) (control type) set per case and the output fields
    // cm(33), cm(34) set to 0 and 0.01 by the harness.
    let cases = spec_file("vexat_testvectors.json");
    for case in cases["cases"].as_array().unwrap() {
        let variant = case["var"].as_str().unwrap();
        let file = VARIANTS.iter().find(|v| v.0 == variant).unwrap().1;
        let p = VexatParams::load(catsoleus(file)).unwrap();
        for (i, value) in case["cm"].as_array().unwrap().iter().enumerate() {
            if ![8, 29, 33, 34].contains(&(i + 1)) {
                assert_eq!(
                    cm_of(&p, i + 1),
                    value.as_f64().unwrap(),
                    "{} cm({})",
                    case["id"],
                    i + 1
                );
            }
        }
        assert_eq!(
            case["lp0"].as_f64().unwrap(),
            p.initial_path_length_m,
            "{}",
            case["id"]
        );
    }
}

#[test]
fn derived_constants() {
    // vexat.md §2.4 "Derived constants", vexat_params.json `derived_constants_computed`.
    let spec = spec_file("vexat_params.json");
    for (variant, file) in VARIANTS {
        let p = VexatParams::load(catsoleus(file)).unwrap();
        let c = VexatConstants::new(&p).unwrap();
        let d = &spec["variants"][variant]["derived_constants_computed"];
        let g = &c.geometry;
        for (name, actual) in [
            ("alphaOpt", c.optimal_pennation_angle_rad),
            ("LceXT", c.fibre_height_m),
            ("LmHN", g.half_myosin_length_n),
            ("LT12", g.z_line_to_t12_length_n),
            ("LTiRigidHN", g.rigid_titin_length_n),
            ("LActHN", g.actin_length_n),
            ("k1THN", c.proximal_titin_terminal_stiffness),
            ("k2THN", c.distal_titin_terminal_stiffness),
            ("shiftECM", c.ecm_shift_n),
            ("shift1THN", c.proximal_titin_shift_n),
            ("shift2THN", c.distal_titin_shift_n),
            (
                "kTendon_at_ft1_per_ltN",
                1.375 / p.tendon_strain_at_isometric_force,
            ),
        ] {
            let expected = d[name].as_f64().unwrap();
            let err = ((actual - expected) / expected).abs();
            assert!(err <= 1e-12, "{variant} {name}: {actual:e} vs {expected:e}");
        }
        assert!(c.pennated);
    }
}

#[test]
fn the_registry_builds_the_model() {
    let file = ParameterFile::load(catsoleus("hl2002.toml")).unwrap();
    for initialization in [Initialization::AsCompiled, Initialization::Intended] {
        let model = build_model(ModelId::VEXAT, &file, &ModelOptions { initialization }).unwrap();
        assert_eq!(model.name(), "vexat");
        assert_eq!(model.reference_time_step_s(), 5e-5);
        assert_eq!(model.state_names().len(), 5);
    }
}

/// The HL2002 file with `edit` applied to its text, parsed as if it were `test.toml` in the
/// same folder (so that the relative curve path still resolves).
fn edited(edit: impl Fn(&str) -> String) -> (Result<VexatParams, String>, PathBuf) {
    let original = std::fs::read_to_string(catsoleus("hl2002.toml")).unwrap();
    let text = edit(&original);
    assert_ne!(text, original, "the edit must change the file");
    let path = catsoleus("test.toml");
    let result = ParameterFile::parse(&text, &path)
        .and_then(|f| VexatParams::from_file(&f))
        .map_err(|e| e.to_string());
    (result, path)
}

#[test]
fn missing_field() {
    let (result, path) = edited(|t| t.replace("numerical_damping_s = 0.0001\n", ""));
    assert_eq!(
        result.unwrap_err(),
        format!(
            "{}: [vexat] missing field `numerical_damping_s`",
            path.display()
        )
    );
}

#[test]
fn unknown_field() {
    let (result, path) = edited(|t| {
        t.replace(
            "rigid_tendon = false\n",
            "rigid_tendon = false\ntendon_colour = \"white\"\n",
        )
    });
    let message = result.unwrap_err();
    let head = format!(
        "{}: [vexat] unknown field `tendon_colour` (expected one of: ",
        path.display()
    );
    assert!(message.starts_with(&head), "{message}");
    assert!(
        message.contains("rigid_tendon") && message.contains("curve_file"),
        "{message}"
    );
    let (result, path) =
        edited(|t| t.replace("output_level = 2\n", "output_level = 2\nspeed = 1\n"));
    assert!(result.unwrap_err().starts_with(&format!(
        "{}: [vexat.card_only] unknown field `speed`",
        path.display()
    )));
}

#[test]
fn out_of_range_values() {
    let (result, path) = edited(|t| {
        t.replace(
            "ecm_force_fraction = 0.5600000",
            "ecm_force_fraction = 1.56",
        )
    });
    assert_eq!(
        result.unwrap_err(),
        format!(
            "{}: [vexat] `ecm_force_fraction` = 1.56 is outside [0, 1]",
            path.display()
        )
    );
    let (result, path) = edited(|t| {
        t.replace(
            "optimal_fibre_length_m = 0.0489606",
            "optimal_fibre_length_m = -0.0489606",
        )
    });
    assert_eq!(
        result.unwrap_err(),
        format!(
            "{}: [vexat] `optimal_fibre_length_m` = -0.0489606 is outside (0, 10] (a length above \
             10 m is no muscle's)",
            path.display()
        )
    );
    let (result, path) = edited(|t| t.replace("control_type = 1", "control_type = 1.5"));
    assert_eq!(
        result.unwrap_err(),
        format!(
            "{}: [vexat.card_only] `control_type` = 1.5 is outside the whole numbers in [0, 3]",
            path.display()
        )
    );
    let (result, path) = edited(|t| t.replace("rigid_tendon = false", "rigid_tendon = 0"));
    assert_eq!(
        result.unwrap_err(),
        format!(
            "{}: [vexat] `rigid_tendon` = 0 is not true or false",
            path.display()
        )
    );
    let (result, path) = edited(|t| t.replace("animal = \"feline\"", "animal = \"canine\""));
    assert_eq!(
        result.unwrap_err(),
        format!(
            "{}: [vexat] `animal` = \"canine\" is not \"feline\" or \"human\"",
            path.display()
        )
    );
}

#[test]
fn missing_curve_file() {
    let (result, _) = edited(|t| t.replace("curves_feline.toml", "curves_missing.toml"));
    let message = result.unwrap_err();
    let file = catsoleus("../vexat/curves_missing.toml");
    assert!(
        message.starts_with(&format!(
            "{}: [vexat] `curve_file` names {}, which cannot be read: ",
            catsoleus("test.toml").display(),
            file.display()
        )),
        "{message}"
    );
}

#[test]
fn curve_file_of_another_animal() {
    let (result, _) = edited(|t| t.replace("curves_feline.toml", "curves_human.toml"));
    let file = catsoleus("../vexat/curves_human.toml");
    assert_eq!(
        result.unwrap_err(),
        format!(
            "{}: top level `animal` = \"human\" is not the animal of the [vexat] table that names \
             this curve file",
            file.display()
        )
    );
}

/// A copy of the feline curve file with `edit` applied, in the temporary directory, and the
/// error of loading HL2002 with it.
fn bad_curve_file(name: &str, edit: impl Fn(&str) -> String) -> (String, PathBuf) {
    let curves = format!(
        "{}/../../models/vexat/curves_feline.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let original = std::fs::read_to_string(curves).unwrap();
    let text = edit(&original);
    assert_ne!(text, original, "the edit must change the curve file");
    let file = std::env::temp_dir().join(format!(
        "vexat_params_test_{}_{name}.toml",
        std::process::id()
    ));
    std::fs::write(&file, text).unwrap();
    let (result, _) =
        edited(|t| t.replace("../vexat/curves_feline.toml", &file.display().to_string()));
    std::fs::remove_file(&file).unwrap();
    (result.unwrap_err(), file)
}

#[test]
fn bad_curve_files() {
    // fal, segment 1: x1 moved beyond x2.
    let (message, file) = bad_curve_file("decreasing", |t| {
        t.replacen(
            "0.3319587628866, 0.4465162026809,",
            "0.3319587628866, 0.5,",
            1,
        )
    });
    assert_eq!(
        message,
        format!(
            "{}: [active_force_length] `control_point_x` decreases at index 2: 0.4721649484536 \
             after 0.5 (abscissae must be non-decreasing)",
            file.display()
        )
    );
    // fv: a stated domain that is not the first control abscissa.
    let (message, file) = bad_curve_file("domain", |t| {
        t.replacen("domain = [-1.0, 0.1]", "domain = [-1.5, 0.1]", 1)
    });
    assert_eq!(
        message,
        format!(
            "{}: [force_velocity] `domain[0]` = -1.5 is outside -1 (the first control abscissa)",
            file.display()
        )
    );
    // A key the titin tables do not define.
    let (message, file) = bad_curve_file("length", |t| {
        t.replacen(
            "[proximal_titin.q1]\ncontrol_point_x",
            "[proximal_titin.q1]\nextra = 1\ncontrol_point_x",
            1,
        )
    });
    assert!(
        message.starts_with(&format!(
            "{}: [proximal_titin.q1] unknown field `extra`",
            file.display()
        )),
        "{message}"
    );
    let (message, file) = bad_curve_file("syntax", |t| {
        t.replacen("animal = \"feline\"", "animal = ", 1)
    });
    assert!(
        message.starts_with(&format!("{}: not valid TOML: ", file.display()))
            && !message.contains('\n'),
        "{message}"
    );
}
