//! Initial joint coordinates and rates of a scene file place the links and give them the
//! velocities of the joint motion.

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
