//! Moment arms of the human body's muscles (`rapier_actuator::moment_arm` on
//! `Body::joint_tree`) against central differences of their path lengths: with the distal
//! links turned in `f64`, and with the whole body built again in a posture changed by ±h (the
//! multibody's own forward kinematics), for hinges, ball-joint angles, the knee with the
//! moving quadriceps insertion, and muscles that do not cross the joint.

use std::path::{Path, PathBuf};

use human_scene::scene_file::PostureAngle;
use human_scene::{ControlMode, ControlSettings, HumanRun, HumanSceneFile, RunSpec};
use muscle::ModelId;
use rapier_actuator::{BodyPoses, JointTree, MusclePath};

fn scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/human/sled_2g5.toml")
}

fn build(file: HumanSceneFile) -> HumanRun {
    let spec = RunSpec {
        model: ModelId::MAT156,
        control: ControlMode::Off,
        settings: ControlSettings::default(),
    };
    HumanRun::build(file, spec).unwrap()
}

fn path<'a>(run: &'a HumanRun, muscle: &str) -> &'a MusclePath {
    let m = run
        .body_muscles()
        .iter()
        .find(|m| m.name == muscle)
        .unwrap_or_else(|| panic!("no muscle {muscle}"));
    run.muscles().get(m.handle).unwrap().path()
}

/// (muscle, coordinate): hinges, the three angles of both neck joints, the lumbar and hip
/// ball joints, the knee with the moving quadriceps insertion and conditional hamstring points.
const CASES: [(&str, &str); 16] = [
    ("rect_fem_r", "knee_r"),
    ("vas_lat_r", "knee_r"),
    ("rect_fem_r", "hip_r.z"),
    ("rect_fem_r", "hip_r.x"),
    ("semimem_r", "knee_r"),
    ("semimem_r", "hip_r.z"),
    ("glut_max2_r", "hip_r.y"),
    ("soleus_r", "ankle_r"),
    ("BIClong_r", "elbow_r"),
    ("ercspn_r", "lumbar.z"),
    ("extobl_l", "lumbar.y"),
    ("stern_mast_r", "lower_neck_C7T1.z"),
    ("stern_mast_r", "lower_neck_C7T1.x"),
    ("stern_mast_r", "lower_neck_C7T1.y"),
    ("splen_cap_sklthx_l", "upper_neck_C0C1.x"),
    ("trap_cl_r", "upper_neck_C0C1.z"),
];

#[test]
fn moment_arms_match_central_differences_with_distal_links_turned() {
    let run = build(HumanSceneFile::load(scene()).unwrap());
    let tree: JointTree = run.body().joint_tree().unwrap();
    let poses = BodyPoses::of_rapier_set(&run.world.bodies);
    let h = 1e-5;
    for (muscle, name) in CASES {
        let path = path(&run, muscle);
        let coordinate = tree.coordinate(name).unwrap();
        let q = tree.value(coordinate, &poses).unwrap();
        let length = |value: f64| {
            let mut moved = poses.clone();
            tree.set_value(coordinate, value, &mut moved).unwrap();
            tree.moment_arm(muscle, path, name, &moved)
                .unwrap()
                .length_m
        };
        let want = -(length(q + h) - length(q - h)) / (2.0 * h);
        let got = tree.moment_arm(muscle, path, name, &poses).unwrap();
        assert!(
            want.abs() > 1e-3,
            "{muscle} about {name}: {want} m, a case that crosses the joint"
        );
        assert!(
            (got.moment_arm_m - want).abs() < 1e-8,
            "{muscle} about {name}: {} m vs central difference {want} m",
            got.moment_arm_m
        );
    }
    // Muscles that do not cross the joint: exactly 0.
    for (muscle, name) in [
        ("soleus_r", "knee_r"),
        ("vas_lat_r", "hip_r.z"),
        ("stern_mast_r", "knee_l"),
        ("BIClong_l", "elbow_r"),
    ] {
        let got = tree
            .moment_arm(muscle, path(&run, muscle), name, &poses)
            .unwrap();
        assert_eq!(got.moment_arm_m, 0.0, "{muscle} about {name}");
    }
    let e = tree
        .moment_arm("soleus_r", path(&run, "soleus_r"), "knee", &poses)
        .unwrap_err();
    assert!(e.to_string().contains("`knee`"), "{e}");
}

/// The scene with one posture angle changed by `delta`.
fn posture_changed(joint: &str, angle: Option<usize>, delta: f64) -> HumanSceneFile {
    let mut file = HumanSceneFile::load(scene()).unwrap();
    let entry = file
        .posture
        .entry(joint.to_string())
        .or_insert(match angle {
            None => PostureAngle::Hinge(0.0),
            Some(_) => PostureAngle::Ball([0.0; 3]),
        });
    match (entry, angle) {
        (PostureAngle::Hinge(q), None) => *q += delta,
        (PostureAngle::Ball(q), Some(k)) => q[k] += delta,
        _ => panic!("{joint}: wrong kind"),
    }
    file
}

#[test]
fn moment_arms_match_central_differences_of_rebuilt_postures() {
    let run = build(HumanSceneFile::load(scene()).unwrap());
    let tree = run.body().joint_tree().unwrap();
    let poses = BodyPoses::of_rapier_set(&run.world.bodies);
    // Rapier stores the poses in f32 (about 6e-8 m here): h = 0.01 rad keeps the rounding of
    // the difference near 1e-5 m.
    let h = 0.01;
    for (muscle, name, joint, angle) in [
        ("rect_fem_r", "knee_r", "knee_r", None),
        (
            "stern_mast_r",
            "lower_neck_C7T1.x",
            "lower_neck_C7T1",
            Some(1),
        ),
        ("ercspn_r", "lumbar.z", "lumbar", Some(0)),
    ] {
        let length = |delta: f64| {
            let moved = build(posture_changed(joint, angle, delta));
            let poses = BodyPoses::of_rapier_set(&moved.world.bodies);
            let tree = moved.body().joint_tree().unwrap();
            tree.moment_arm(muscle, path(&moved, muscle), name, &poses)
                .unwrap()
                .length_m
        };
        let rebuilt = -(length(h) - length(-h)) / (2.0 * h);
        // The same difference with the tree turning the distal links: the tree moves the
        // bodies as the multibody does.
        let coordinate = tree.coordinate(name).unwrap();
        let q = tree.value(coordinate, &poses).unwrap();
        let turned = |value: f64| {
            let mut moved = poses.clone();
            tree.set_value(coordinate, value, &mut moved).unwrap();
            tree.moment_arm(muscle, path(&run, muscle), name, &moved)
                .unwrap()
                .length_m
        };
        let by_tree = -(turned(q + h) - turned(q - h)) / (2.0 * h);
        assert!(
            (rebuilt - by_tree).abs() < 1e-5,
            "{muscle} about {name}: rebuilt {rebuilt} m vs turned {by_tree} m"
        );
        // The exact moment arm, where no table kink lies within ±h (the quadriceps insertion's
        // table has one near the knee angle, so its ±0.01 rad difference is 2 % off).
        if muscle != "rect_fem_r" {
            let got = tree
                .moment_arm(muscle, path(&run, muscle), name, &poses)
                .unwrap();
            assert!(
                (got.moment_arm_m - rebuilt).abs() < 1e-5 + 1e-3 * rebuilt.abs(),
                "{muscle} about {name}: {} m vs rebuilt central difference {rebuilt} m",
                got.moment_arm_m
            );
        }
    }
}
