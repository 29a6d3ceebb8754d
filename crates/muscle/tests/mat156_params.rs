//! A `[mat156]` table with an unphysical curve or a rigid tendon longer than its path is
//! refused with the file, table, field, value and rule; a path shorter than the rigid tendon
//! cannot start a run.

use muscle::mat156::{Mat156, Mat156Params};
use muscle::params::ParameterFile;
use muscle::{Control, MuscleInput, MuscleModel};

fn hl2002() -> String {
    let path = format!(
        "{}/../../models/catsoleus/hl2002.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The message for the committed HL2002 file with `from` replaced by `to` (once).
fn refused(from: &str, to: &str) -> String {
    let text = hl2002();
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    let file = ParameterFile::parse(&text.replacen(from, to, 1), "mutated.toml").expect("parses");
    match Mat156Params::from_file(&file) {
        Ok(_) => panic!("accepted with `{to}`"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_committed_table_passes() {
    let file = ParameterFile::parse(&hl2002(), "hl2002.toml").expect("parses");
    Mat156Params::from_file(&file).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn negative_multipliers_are_refused() {
    // The first point of the active force-length curve.
    let message = refused(
        "0.000104614252628, 0.000107216641176",
        "-0.5, 0.000107216641176",
    );
    assert!(
        message.contains("mutated.toml: [mat156.active_force_length] `multiplier[0]` = -0.5"),
        "{message}"
    );
    assert!(message.contains("-0.5"), "{message}");
}

#[test]
fn decreasing_passive_and_force_velocity_curves_are_refused() {
    let message = refused(
        "0.000250401403895, 0.000256627606914",
        "0.000250401403895, 0.0001",
    );
    assert!(
        message.contains("[mat156.passive_force_length] `multiplier[1]` = 0.0001"),
        "{message}"
    );
    assert!(
        message.contains("after 0.000250401403895 at index 0"),
        "{message}"
    );
    let message = refused(
        "0.000278396615104, 0.000838781791266",
        "0.000278396615104, 0.0002",
    );
    assert!(
        message.contains("[mat156.force_velocity] `multiplier[1]` = 0.0002"),
        "{message}"
    );
}

#[test]
fn a_rigid_tendon_longer_than_the_initial_path_is_refused() {
    // initial_path_length_m = 0.0452658 in the [mat156] table.
    let message = refused(
        "rigid_tendon_length_m = 0.0\n",
        "rigid_tendon_length_m = 0.05\n",
    );
    assert!(
        message.contains("[mat156] `rigid_tendon_length_m` = 0.05"),
        "{message}"
    );
    assert!(
        message.contains("initial_path_length_m = 0.0452658"),
        "{message}"
    );
}

#[test]
fn a_path_shorter_than_the_rigid_tendon_cannot_start() {
    let file = ParameterFile::parse(
        &hl2002().replacen(
            "rigid_tendon_length_m = 0.0\n",
            "rigid_tendon_length_m = 0.03\n",
            1,
        ),
        "tendon.toml",
    )
    .expect("parses");
    let mut model = Mat156::new(Mat156Params::from_file(&file).expect("valid"));
    let input = |path_length_m| MuscleInput {
        time_s: 0.0,
        path_length_m,
        path_velocity_m_per_s: 0.0,
        control: Control::Excitation(0.5),
    };
    let error = model
        .initialize(&input(0.029))
        .expect_err("path below the tendon");
    assert!(
        error.to_string().contains("longer than the rigid tendon"),
        "{error}"
    );
    // 1 mm of fibre is a (short) fibre: the model starts, and says it is off its curve.
    model.initialize(&input(0.031)).expect("starts");
    assert!(model.out_of_range().is_some());
}
