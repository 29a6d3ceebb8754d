//! What a scene may ask of the rig: drivers inside their joint's URDF limits, a duration that
//! ends (at most `muscle::stepping::MAX_RUN_STEPS` rigid steps), and a one-line warning when
//! the duration is not a whole number of rigid steps.

use muscle::{ModelOptions, Registry};
use rapier_actuator::{Scene, SceneError, SceneFile};

/// The MAT_156 benchmark rig scene (its slide joint's URDF limits are ±0.1 m).
const SCENE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml"
);

/// The rig scene with `from` (once) replaced by `to`, read.
fn edited(from: &str, to: &str) -> Result<SceneFile, SceneError> {
    let text = std::fs::read_to_string(SCENE).unwrap();
    assert_eq!(text.matches(from).count(), 1, "{from}");
    SceneFile::parse_in(&text.replace(from, to), SCENE, &Registry::builtin())
}

#[test]
fn a_driver_beyond_the_joint_limits_is_refused() {
    let file = edited("to = 0.009\n", "to = 0.12\n").expect("a valid file");
    let Err(error) = Scene::build(file, &ModelOptions::default()) else {
        panic!("a 120 mm drive of a ±100 mm slide was built");
    };
    let message = error.to_string();
    assert!(message.contains("driver of joint `slide`"), "{message}");
    assert!(
        message.contains("[0, 0.12], beyond the joint's URDF limits [-0.1, 0.1]"),
        "{message}"
    );
    // The committed 9 mm drive is inside them.
    let file = edited("to = 0.009\n", "to = 0.1\n").expect("a valid file");
    Scene::build(file, &ModelOptions::default()).expect("at the limit");
}

#[test]
fn an_endless_duration_is_refused() {
    let message = edited("duration_s = 13.38\n", "duration_s = 1e300\n")
        .unwrap_err()
        .to_string();
    assert!(message.contains("`duration_s` = 1e300"), "{message}");
    assert!(message.contains("would not finish in a day"), "{message}");
}

#[test]
fn a_duration_of_part_steps_warns() {
    let file = edited("duration_s = 13.38\n", "duration_s = 13.3805\n").expect("valid");
    let warnings = file.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("not a whole number of rigid steps of 0.001 s"),
        "{}",
        warnings[0]
    );
    assert!(warnings[0].contains("stops at 13.38"), "{}", warnings[0]);
    // 13.38 s is 13380 steps of 1 ms (13379.999999999998 in f64): no warning.
    assert_eq!(
        SceneFile::load(SCENE).expect("loads").warnings(),
        Vec::<String>::new()
    );
}
