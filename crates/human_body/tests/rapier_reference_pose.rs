//! The committed URDF loads into a Rapier world through `rapier_actuator::skeleton`, with the
//! link poses at the reference pose where the sheet's joint origins put them.

mod common;

use common::{scene_dir, sheet};
use rapier_actuator::skeleton::{JointKind, JointModel, Skeleton};
use rapier3d::prelude::*;

struct World {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    skeleton: Skeleton,
}

fn load(joint_model: JointModel) -> World {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut impulse_joints = ImpulseJointSet::new();
    let mut multibody_joints = MultibodyJointSet::new();
    let skeleton = Skeleton::load(
        &scene_dir().join("body.urdf"),
        joint_model,
        false,
        &mut bodies,
        &mut colliders,
        &mut impulse_joints,
        &mut multibody_joints,
    )
    .expect("body.urdf loads");
    World {
        bodies,
        colliders,
        impulse_joints,
        multibody_joints,
        skeleton,
    }
}

#[test]
fn link_poses_at_the_reference_pose_follow_the_joint_origins() {
    let sheet = sheet();
    for joint_model in [JointModel::Impulse, JointModel::Multibody] {
        let world = load(joint_model);
        assert_eq!(world.skeleton.links().len(), 14);
        assert_eq!(world.colliders.len(), 14);
        for (name, expected) in sheet.reference_pose_origins_m() {
            let handle = world.skeleton.link(&name).expect("link loaded");
            let body = &world.bodies[handle];
            let t = body.translation();
            let got = [f64::from(t.x), f64::from(t.y), f64::from(t.z)];
            assert!(
                common::distance(got, expected) < 1e-5,
                "{joint_model:?} {name}: at {got:?}, expected {expected:?}"
            );
            let r = body.rotation();
            assert!(
                (f64::from(r.w).abs() - 1.0).abs() < 1e-6,
                "{name} is rotated"
            );
            assert!(body.is_dynamic(), "{name}: the root is free too");
            // Mass properties are applied when the world first updates them; do it here on a
            // copy (the colliders have density 0, so the URDF inertial is all there is).
            let mut updated = body.clone();
            updated.recompute_mass_properties_from_colliders(&world.colliders);
            let mass = f64::from(updated.mass());
            let given = sheet.segment(&name).unwrap().mass_kg;
            assert!((mass - given).abs() < 1e-4 * given, "{name}: {mass} kg");
        }
    }
}

#[test]
fn joints_load_as_hinges_and_ball_joints() {
    let world = load(JointModel::Impulse);
    assert_eq!(world.impulse_joints.len(), 13);
    let hinges: Vec<&str> = world
        .skeleton
        .joints()
        .iter()
        .filter(|j| j.kind == JointKind::Revolute)
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(
        hinges,
        [
            "elbow_r", "elbow_l", "knee_r", "ankle_r", "knee_l", "ankle_l"
        ]
    );
    let knee = world.skeleton.joint("knee_l").unwrap();
    assert_eq!(knee.limits, [-2.0944, 0.0]);
    let _ = &world.multibody_joints;
}
