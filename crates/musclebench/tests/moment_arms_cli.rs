//! `musclebench moment-arms` end to end: a two-hinge arm scene against hand-computed moment
//! arms (at the scene's initial pose and at the zero pose), a human scene against the library,
//! and the errors of an unknown coordinate, a prismatic one and a file that is no scene.

use std::path::{Path, PathBuf};

use human_scene::{ControlMode, ControlSettings, HumanRun, HumanSceneFile, RunSpec};
use rapier_actuator::BodyPoses;

mod support;
use support::musclebench;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The rows of `moment_arms.csv`: (muscle, coordinate, coordinate_rad, length_m, moment_arm_m).
fn read_rows(dir: &Path) -> Vec<(String, String, f64, f64, f64)> {
    let text = std::fs::read_to_string(dir.join("moment_arms.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("muscle,coordinate,coordinate_rad,length_m,moment_arm_m")
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 5, "{l}");
            (
                f[0].to_string(),
                f[1].to_string(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
                f[4].parse().unwrap(),
            )
        })
        .collect()
}

fn assert_png(dir: &Path) {
    let bytes = std::fs::read(dir.join("moment_arms.png")).unwrap();
    assert!(bytes.starts_with(b"\x89PNG"), "moment_arms.png is a PNG");
}

const ELBOW_TO_WRIST_M: f64 = 0.25;
const ORIGIN_M: f64 = 0.3;
const ORIGIN_Y_M: f64 = 0.1;
const INSERTION_M: f64 = 0.05;
const INITIAL_WRIST_RAD: f64 = 0.4;

/// An upper arm (fixed root), a forearm on an elbow hinge about z at the upper arm's origin, a
/// hand on a wrist hinge about z 0.25 m along the forearm; one muscle from the upper arm
/// (0.3 m along x, 0.1 m along y) to the hand (0.05 m along x), over both hinges; the wrist starts at 0.4 rad.
fn arm_scene(dir: &Path) -> PathBuf {
    let link = |name: &str| {
        format!(
            r#"  <link name="{name}">
    <inertial><origin xyz="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
"#
        )
    };
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="arm">
{}{}{}  <joint name="elbow" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="upper"/><child link="forearm"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
  <joint name="wrist" type="revolute">
    <origin xyz="{ELBOW_TO_WRIST_M} 0 0" rpy="0 0 0"/>
    <parent link="forearm"/><child link="hand"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
</robot>
"#,
        link("upper"),
        link("forearm"),
        link("hand")
    );
    std::fs::write(dir.join("arm.urdf"), urdf).unwrap();
    let parameters = workspace().join("models/catsoleus/hl2002.toml");
    let scene = format!(
        r#"description = "two-hinge arm"
urdf = "arm.urdf"
joint_model = "impulse"
fixed_root = true
gravity_m_per_s2 = [0.0, 0.0, 0.0]
time_step_s = 0.001
duration_s = 0.01
solver_iterations = 1

[[muscles]]
name = "flexor"
model = "mat156"
parameters = "{}"
path = [
  {{ link = "upper", point_m = [{ORIGIN_M}, {ORIGIN_Y_M}, 0.0] }},
  {{ link = "hand", point_m = [{INSERTION_M}, 0.0, 0.0] }},
]
[muscles.control]
kind = "activation"
waveform = "hold"
value = 0.0

[[initial_joints]]
joint = "wrist"
position = {INITIAL_WRIST_RAD}
velocity = 0.0

[probes]
bodies = []
joints = []
muscles = []
every = 1
"#,
        parameters.display().to_string().replace('\\', "/")
    );
    let file = dir.join("arm.toml");
    std::fs::write(&file, scene).unwrap();
    file
}

/// Length and −dL/dq of the arm muscle at elbow `q` and wrist `w`, by hand: the insertion is
/// at I = d·(cos q, sin q) + c·(cos(q + w), sin(q + w)), the origin at O = (a, e).
fn arm_by_hand(q: f64, w: f64) -> (f64, f64) {
    let (a, e, c, d) = (ORIGIN_M, ORIGIN_Y_M, INSERTION_M, ELBOW_TO_WRIST_M);
    let ix = d * q.cos() + c * (q + w).cos();
    let iy = d * q.sin() + c * (q + w).sin() - e;
    let length = ((ix - a).powi(2) + iy.powi(2)).sqrt();
    let dix = -d * q.sin() - c * (q + w).sin();
    let diy = d * q.cos() + c * (q + w).cos();
    (length, -((ix - a) * dix + iy * diy) / length)
}

#[test]
fn arm_scene_matches_hand_values_at_the_initial_and_the_zero_pose() {
    let dir = tempfile::tempdir().unwrap();
    let scene = arm_scene(dir.path());
    for (zero_pose, wrist) in [(false, INITIAL_WRIST_RAD), (true, 0.0)] {
        let out = dir.path().join(format!("out_{zero_pose}"));
        let mut args = vec![
            "moment-arms",
            scene.to_str().unwrap(),
            "--muscle",
            "all",
            "--coordinate",
            "elbow",
            "--from",
            "-1.0",
            "--to",
            "1.5",
            "--steps",
            "6",
            "--out",
            out.to_str().unwrap(),
        ];
        if zero_pose {
            args.push("--zero-pose");
        }
        let (ok, stdout, stderr) = musclebench(&args);
        assert!(ok, "stdout: {stdout}\nstderr: {stderr}");
        let rows = read_rows(&out);
        assert_eq!(rows.len(), 6);
        for (i, (muscle, coordinate, q, length, arm)) in rows.iter().enumerate() {
            assert_eq!((muscle.as_str(), coordinate.as_str()), ("flexor", "elbow"));
            assert!((q - (-1.0 + 0.5 * i as f64)).abs() < 1e-12, "{q}");
            let (want_length, want_arm) = arm_by_hand(*q, wrist);
            // Rapier's f32 poses: about 1e-8 m.
            assert!((length - want_length).abs() < 1e-6, "L at {q}: {length}");
            assert!(
                (arm - want_arm).abs() < 1e-6,
                "zero pose {zero_pose}, q {q}: {arm} vs {want_arm}"
            );
        }
        assert_png(&out);
    }
    // The wrist: the same muscle, a different coordinate; the moment arm at w with the elbow at
    // its initial 0: −∂L/∂w with dI/dw = c·(−sin w, cos w).
    let out = dir.path().join("wrist");
    let (ok, _, stderr) = musclebench(&[
        "moment-arms",
        scene.to_str().unwrap(),
        "--muscle",
        "flexor",
        "--coordinate",
        "wrist",
        "--from",
        "0.2",
        "--to",
        "0.2",
        "--steps",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let rows = read_rows(&out);
    assert_eq!(rows.len(), 1);
    let (a, e, c, d, w) = (ORIGIN_M, ORIGIN_Y_M, INSERTION_M, ELBOW_TO_WRIST_M, 0.2_f64);
    let (ix, iy) = (d + c * w.cos(), c * w.sin() - e);
    let length = ((ix - a).powi(2) + iy.powi(2)).sqrt();
    let want = -((ix - a) * (-c * w.sin()) + iy * (c * w.cos())) / length;
    assert!((rows[0].4 - want).abs() < 1e-6, "{} vs {want}", rows[0].4);
}

#[test]
fn human_scene_rows_match_the_library() {
    let dir = tempfile::tempdir().unwrap();
    let scene = workspace().join("scenes/human/sled_2g5.toml");
    let out = dir.path().join("knee");
    let (ok, stdout, stderr) = musclebench(&[
        "moment-arms",
        scene.to_str().unwrap(),
        "--muscle",
        "all",
        "--coordinate",
        "knee_r",
        "--from",
        "-1.6",
        "--to",
        "-0.4",
        "--steps",
        "4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "stdout: {stdout}\nstderr: {stderr}");
    let rows = read_rows(&out);
    let muscles: Vec<&str> = rows.iter().map(|r| r.0.as_str()).collect();
    for crossing in ["rect_fem_r", "vas_lat_r", "semimem_r", "med_gas_r"] {
        assert_eq!(
            muscles.iter().filter(|m| **m == crossing).count(),
            4,
            "{crossing}"
        );
    }
    for not_crossing in ["soleus_r", "rect_fem_l", "stern_mast_r"] {
        assert!(!muscles.contains(&not_crossing), "{not_crossing}");
    }
    assert_png(&out);
    // The library at the same knee angles.
    let run = HumanRun::build(
        HumanSceneFile::load(&scene).unwrap(),
        RunSpec {
            model: muscle::ModelId::MAT156,
            control: ControlMode::Off,
            settings: ControlSettings::default(),
        },
    )
    .unwrap();
    let tree = run.body().joint_tree().unwrap();
    let knee = tree.coordinate("knee_r").unwrap();
    let m = run
        .body_muscles()
        .iter()
        .find(|m| m.name == "rect_fem_r")
        .unwrap();
    let path = run.muscles().get(m.handle).unwrap().path();
    for row in rows.iter().filter(|r| r.0 == "rect_fem_r") {
        let mut poses = BodyPoses::of_rapier_set(&run.world.bodies);
        tree.set_value(knee, row.2, &mut poses).unwrap();
        let want = tree
            .moment_arm("rect_fem_r", path, "knee_r", &poses)
            .unwrap();
        assert!((row.3 - want.length_m).abs() < 1e-12);
        assert!((row.4 - want.moment_arm_m).abs() < 1e-12);
        assert!(row.4 > 0.01, "the quadriceps extends the knee: {}", row.4);
    }
}

#[test]
fn bad_coordinates_and_files_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let human = workspace().join("scenes/human/sled_2g5.toml");
    let rig = workspace().join("scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml");
    let junk = dir.path().join("junk.toml");
    std::fs::write(&junk, "this = \"is no scene\"\n").unwrap();
    let run = |scene: &Path, muscle: &str, coordinate: &str| {
        musclebench(&[
            "moment-arms",
            scene.to_str().unwrap(),
            "--muscle",
            muscle,
            "--coordinate",
            coordinate,
            "--from",
            "0",
            "--to",
            "1",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    for (scene, muscle, coordinate, want) in [
        (&human, "all", "knee", "unknown coordinate `knee`"),
        (&human, "biceps", "knee_r", "unknown muscle `biceps`"),
        (&rig, "all", "slide", "`slide` is a prismatic joint's"),
        (&junk, "all", "knee_r", "neither a scene file"),
    ] {
        let (ok, _, stderr) = run(scene, muscle, coordinate);
        assert!(!ok, "{coordinate}: should fail");
        assert!(stderr.contains(want), "{stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    }
    assert!(!out.join("moment_arms.csv").exists());
}
