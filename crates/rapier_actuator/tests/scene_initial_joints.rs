//! Initial joint coordinates and rates of a scene file place the links and give them the
//! velocities of the joint motion, with impulse and with multibody joints.

use std::path::PathBuf;

use muscle::ModelOptions;
use rapier_actuator::{Scene, SceneFile};
use rapier3d::math::glamx::glam::DVec3;

#[test]
fn forearm_starts_flexed_and_swinging() {
    let file = SceneFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/arm/hanging_arm.toml"
    ))
    .unwrap();
    let (q0, rate) = (
        file.initial_joints[0].position,
        file.initial_joints[0].velocity,
    );
    let mut scene = Scene::build(file, &ModelOptions::default()).unwrap();
    // The coordinate read back from the link poses is the initial one (f32 poses).
    let q = scene.joint_coordinate("elbow").unwrap();
    assert!((q - q0).abs() < 1e-6, "elbow at {q} rad, expected {q0}");
    // The forearm turns about the elbow's y axis at the initial rate, and its centre of mass
    // (7.5 cm down the forearm) moves as ω × r about the elbow at the origin.
    let forearm = scene.skeleton().link("forearm").unwrap();
    let body = &scene.world.bodies[forearm];
    let w = body.angvel().as_dvec3();
    assert!(
        (w - DVec3::new(0.0, rate, 0.0)).length() < 1e-6,
        "angular velocity {w}"
    );
    let com = body.center_of_mass().as_dvec3();
    assert!(
        (com.length() - 0.075).abs() < 1e-6,
        "centre of mass at {com}"
    );
    let expected = DVec3::new(0.0, rate, 0.0).cross(com);
    let v = body.linvel().as_dvec3();
    assert!((v - expected).length() < 1e-6, "velocity {v} vs {expected}");
    // One step later the joint has moved by about rate·dt.
    scene.step().unwrap();
    let q1 = scene.joint_coordinate("elbow").unwrap();
    assert!(
        (q1 - (q0 + rate * 1e-3)).abs() < 2e-4,
        "after one step: {q1}"
    );
}

/// The hanging arm: the forearm on a revolute elbow about y, the upper arm fixed.
const ARM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/arm/arm.urdf");
/// The benchmark rig: the carriage on a prismatic joint along x, the ground fixed.
const RIG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenes/benchmark/rig.urdf"
);

/// A fresh directory for the scene files of test `name` (no tempfile dependency here).
fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "rapier_actuator_initial_joints_{}_{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a scene without muscles (fixed root, 1 ms steps, 0.1 s) that starts `joint` at
/// `position` moving at `velocity`, and loads it.
fn write_scene(
    name: &str,
    urdf: &str,
    joint_model: &str,
    gravity: [f64; 3],
    joint: &str,
    position: f64,
    velocity: f64,
) -> SceneFile {
    let path = scratch_dir(name).join(format!("{joint_model}.toml"));
    let [gx, gy, gz] = gravity;
    let text = format!(
        r#"description = "initial joint test"
urdf = "{urdf}"
joint_model = "{joint_model}"
fixed_root = true
gravity_m_per_s2 = [{gx:?}, {gy:?}, {gz:?}]
time_step_s = 0.001
duration_s = 0.1
solver_iterations = 4
muscles = []

[[initial_joints]]
joint = "{joint}"
position = {position:?}
velocity = {velocity:?}

[probes]
bodies = []
joints = ["{joint}"]
muscles = []
every = 1
"#
    );
    std::fs::write(&path, text).unwrap();
    SceneFile::load(&path).unwrap()
}

/// Rapier gives every free rotational degree of freedom of a multibody joint a default damping
/// (0.1 N·m·s/rad) that impulse joints do not have: without it, a free joint keeps its rate.
fn undamp_multibodies(scene: &mut Scene) {
    let handles: Vec<_> = scene.skeleton().links().iter().map(|(_, h)| *h).collect();
    for handle in handles {
        let Some(id) = scene
            .world
            .multibody_joints
            .rigid_body_link(handle)
            .copied()
        else {
            continue;
        };
        let multibody = scene
            .world
            .multibody_joints
            .get_multibody_mut(id.multibody)
            .unwrap();
        multibody.damping_mut().fill(0.0);
    }
}

/// The child link's linear velocity at its centre of mass and its angular velocity, both
/// relative to the parent link's motion.
fn relative_velocity(scene: &Scene, parent: &str, child: &str) -> (DVec3, DVec3) {
    let body = |name: &str| &scene.world.bodies[scene.skeleton().link(name).unwrap()];
    let (p, c) = (body(parent), body(child));
    let com = c.center_of_mass().as_dvec3();
    let parent_w = p.angvel().as_dvec3();
    let parent_v = p.linvel().as_dvec3() + parent_w.cross(com - p.center_of_mass().as_dvec3());
    (
        c.linvel().as_dvec3() - parent_v,
        c.angvel().as_dvec3() - parent_w,
    )
}

#[test]
fn multibody_forearm_starts_flexed_and_swinging() {
    let (q0, rate) = (-0.5235987755982988, -1.0);
    let file = write_scene("forearm", ARM, "multibody", [0.0; 3], "elbow", q0, rate);
    let mut scene = Scene::build(file, &ModelOptions::default()).unwrap();
    let q = scene.joint_coordinate("elbow").unwrap();
    assert!((q - q0).abs() < 1e-6, "elbow at {q} rad, expected {q0}");
    // The forearm turns about the elbow's y axis at the initial rate, its centre of mass
    // (7.5 cm down the forearm) moving as ω × r about the elbow at the origin.
    let (v, w) = relative_velocity(&scene, "upper_arm", "forearm");
    let omega = DVec3::new(0.0, rate, 0.0);
    assert!((w - omega).length() < 1e-6, "angular velocity {w}");
    let com = scene.world.bodies[scene.skeleton().link("forearm").unwrap()]
        .center_of_mass()
        .as_dvec3();
    assert!(
        (com.length() - 0.075).abs() < 1e-6,
        "centre of mass at {com}"
    );
    let expected = omega.cross(com);
    assert!((v - expected).length() < 1e-6, "velocity {v} vs {expected}");
    // Without gravity, muscles or joint damping the elbow turns on at its rate.
    undamp_multibodies(&mut scene);
    for _ in 0..100 {
        scene.step().unwrap();
        let t = scene.time_s();
        let q = scene.joint_coordinate("elbow").unwrap();
        assert!(
            (q - (q0 + rate * t)).abs() < 2e-5,
            "at {t} s: elbow at {q} rad, expected {}",
            q0 + rate * t
        );
    }
    let (_, w) = relative_velocity(&scene, "upper_arm", "forearm");
    assert!((w - omega).length() < 1e-5, "angular velocity {w} at 0.1 s");
}

#[test]
fn multibody_carriage_starts_displaced_and_sliding() {
    let (q0, rate) = (0.02, 0.1);
    let file = write_scene("carriage", RIG, "multibody", [0.0; 3], "slide", q0, rate);
    let mut scene = Scene::build(file, &ModelOptions::default()).unwrap();
    let q = scene.joint_coordinate("slide").unwrap();
    assert!((q - q0).abs() < 1e-6, "slide at {q} m, expected {q0}");
    let (v, w) = relative_velocity(&scene, "ground", "carriage");
    assert!(
        (v - DVec3::new(rate, 0.0, 0.0)).length() < 1e-6,
        "velocity {v}"
    );
    assert!(w.length() < 1e-6, "angular velocity {w}");
    for _ in 0..100 {
        scene.step().unwrap();
        let t = scene.time_s();
        let q = scene.joint_coordinate("slide").unwrap();
        assert!(
            (q - (q0 + rate * t)).abs() < 1e-6,
            "at {t} s: slide at {q} m, expected {}",
            q0 + rate * t
        );
    }
    let (v, _) = relative_velocity(&scene, "ground", "carriage");
    assert!(
        (v - DVec3::new(rate, 0.0, 0.0)).length() < 1e-6,
        "velocity {v} at 0.1 s"
    );
}

/// The coordinate trajectory over the scene's 0.1 s, from t = 0, with either joint model.
fn trajectory(file: SceneFile, joint: &str) -> Vec<f64> {
    let mut scene = Scene::build(file, &ModelOptions::default()).unwrap();
    undamp_multibodies(&mut scene);
    let mut q = vec![scene.joint_coordinate(joint).unwrap()];
    for _ in 0..scene.total_steps() {
        scene.step().unwrap();
        q.push(scene.joint_coordinate(joint).unwrap());
    }
    q
}

#[test]
fn multibody_and_impulse_joints_follow_the_same_trajectory() {
    // The forearm swings under gravity from 30 degrees of flexion; the carriage slides off at
    // 0.1 m/s against gravity along -x.
    let cases = [
        (
            "arm",
            ARM,
            [0.0, 0.0, -9.81],
            "elbow",
            -0.5235987755982988,
            -1.0,
            1e-3,
        ),
        ("rig", RIG, [-9.81, 0.0, 0.0], "slide", 0.02, 0.1, 1e-5),
    ];
    for (name, urdf, gravity, joint, q0, rate, tolerance) in cases {
        let scene = |model| write_scene(name, urdf, model, gravity, joint, q0, rate);
        let impulse = trajectory(scene("impulse"), joint);
        let multibody = trajectory(scene("multibody"), joint);
        assert_eq!(impulse.len(), 101);
        assert_eq!(multibody.len(), impulse.len());
        let worst = impulse
            .iter()
            .zip(&multibody)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < tolerance,
            "{joint}: the joint models differ by up to {worst} (impulse ends at {}, multibody at {})",
            impulse[100],
            multibody[100]
        );
        // And the motion is the one of the initial rate, not a start from rest.
        assert!(
            (multibody[1] - multibody[0] - rate * 1e-3).abs() < 0.2 * rate.abs() * 1e-3,
            "{joint}: first step {} vs {}",
            multibody[1] - multibody[0],
            rate * 1e-3
        );
    }
}

#[test]
fn multibody_initial_joints_name_real_joints_with_a_coordinate() {
    let file = write_scene("unknown", ARM, "multibody", [0.0; 3], "wrist", 0.1, 0.0);
    let scene_path = file.path.clone();
    let message = Scene::build(file, &ModelOptions::default())
        .err()
        .expect("an unknown joint is an error")
        .to_string();
    assert!(
        message.contains(&scene_path.display().to_string())
            && message.contains("[[initial_joints]]")
            && message.contains("no joint `wrist`"),
        "{message}"
    );
    // A fixed joint has no coordinate.
    let dir = scratch_dir("fixed");
    let urdf = dir.join("fixed.urdf");
    let link = |name: &str| {
        format!(
            r#"<link name="{name}"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>"#
        )
    };
    std::fs::write(
        &urdf,
        format!(
            r#"<?xml version="1.0"?>
<robot name="fixed">{}{}<joint name="weld" type="fixed"><parent link="base"/><child link="tip"/></joint></robot>"#,
            link("base"),
            link("tip")
        ),
    )
    .unwrap();
    let file = write_scene(
        "fixed",
        urdf.to_str().unwrap(),
        "multibody",
        [0.0; 3],
        "weld",
        0.1,
        0.0,
    );
    let scene_path = file.path.clone();
    let message = Scene::build(file, &ModelOptions::default())
        .err()
        .expect("a fixed joint has no coordinate")
        .to_string();
    assert!(
        message.contains(&scene_path.display().to_string())
            && message.contains("initial coordinate of joint `weld`")
            && message.contains("only prismatic and revolute joints have a coordinate"),
        "{message}"
    );
}
