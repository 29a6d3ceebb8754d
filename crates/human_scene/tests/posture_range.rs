//! A scene's posture must lie in the joint ranges of `joints.toml` (found by the parser
//! property tests of `musclebench`: `ankle_l = -1e300` was accepted and posed the body at an
//! angle that f32 turns into an infinity).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use human_scene::HumanSceneFile;
use human_scene::body::Body;
use human_scene::scene_file::PostureAngle;
use rapier_actuator::convert::PoseF64;
use rapier3d::prelude::PhysicsWorld;

fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/human")
}

/// Sets `posture` on a freshly loaded body; the error message if it is refused.
fn pose(posture: &BTreeMap<String, PostureAngle>) -> Result<(), String> {
    let mut world = PhysicsWorld::new();
    let dir = scenes();
    let body = Body::load(
        &dir.join("body.urdf"),
        &dir.join("joints.toml"),
        &mut world,
        0.0,
    )
    .unwrap();
    body.set_posture(
        &mut world,
        PoseF64::IDENTITY,
        posture,
        &dir.join("scene.toml"),
    )
    .map_err(|e| e.to_string())
}

#[test]
fn the_committed_postures_are_inside_the_ranges() {
    for scene in ["sled_2g5", "sled_5g", "fall_sideways", "fall_backward"] {
        let file = HumanSceneFile::load(scenes().join(format!("{scene}.toml"))).unwrap();
        pose(&file.posture).unwrap_or_else(|e| panic!("{scene}: {e}"));
    }
}

#[test]
fn an_angle_outside_its_joint_range_is_refused() {
    let ranges: toml::Table = std::fs::read_to_string(scenes().join("joints.toml"))
        .unwrap()
        .parse()
        .unwrap();
    // The knee's range and the second (x) rotation's range of the right hip, from the file.
    let range = |joint: &str, rotation: usize| -> [f64; 2] {
        let joint = ranges["joint"]
            .as_array()
            .unwrap()
            .iter()
            .find(|j| j["name"].as_str() == Some(joint))
            .unwrap();
        let range = joint["rotation"][rotation]["range_rad"].as_array().unwrap();
        [range[0].as_float().unwrap(), range[1].as_float().unwrap()]
    };
    let [_, knee_upper] = range("knee_r", 0);
    let [hip_lower, _] = range("hip_r", 1);
    let cases = [
        ("knee_r", PostureAngle::Hinge(knee_upper + 0.01)),
        ("ankle_l", PostureAngle::Hinge(-1e300)),
        ("hip_r", PostureAngle::Ball([0.0, hip_lower - 0.01, 0.0])),
    ];
    for (joint, angle) in cases {
        let posture = BTreeMap::from([(joint.to_string(), angle)]);
        let message = pose(&posture).expect_err(joint);
        assert!(
            message.contains(&format!("scene.toml: posture.{joint}"))
                && message.contains("is outside the joint's range"),
            "{message}"
        );
    }
    // On the bounds: accepted.
    pose(&BTreeMap::from([(
        "knee_r".to_string(),
        PostureAngle::Hinge(knee_upper),
    )]))
    .unwrap();
}
