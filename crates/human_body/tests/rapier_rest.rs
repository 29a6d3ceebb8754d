//! The body at rest in Rapier without gravity: which contact shapes overlap at the reference pose.
//!
//! The sheet's contact shapes are estimates: each forearm capsule starts inside the torso box and
//! the pelvis box (the torso box is as wide as the shoulders, ±0.17 m). With multibody joints
//! (self-contacts disabled, as `rapier_actuator::skeleton` loads them) the body stays still; with
//! impulse joints only jointed pairs are filtered, and these overlaps push the arms. The test
//! pins both facts so that a change of shapes or loader shows here.

mod common;

use common::scene_dir;
use rapier_actuator::skeleton::{JointModel, Skeleton};
use rapier3d::prelude::*;

/// Steps `steps` times without gravity; returns the largest link displacement (m) and the link
/// pairs in contact after the last step (sorted names).
fn rest(joint_model: JointModel, steps: usize) -> (f32, Vec<(String, String)>) {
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
    let start: Vec<_> = skeleton
        .links()
        .iter()
        .map(|(_, h)| (*h, bodies[*h].translation()))
        .collect();
    let mut pipeline = PhysicsPipeline::new();
    let mut islands = IslandManager::new();
    let mut broad_phase = DefaultBroadPhase::new();
    let mut narrow_phase = NarrowPhase::new();
    let mut soft_bodies = SoftBodySet::new();
    let mut ccd = CCDSolver::new();
    let parameters = IntegrationParameters::default();
    for _ in 0..steps {
        pipeline.step(
            Vector::new(0.0, 0.0, 0.0),
            &parameters,
            &mut islands,
            &mut broad_phase,
            &mut narrow_phase,
            &mut bodies,
            &mut colliders,
            &mut impulse_joints,
            &mut multibody_joints,
            &mut soft_bodies,
            &mut ccd,
            &(),
            &(),
        );
    }
    let name = |collider: ColliderHandle| {
        let body = colliders[collider].parent().expect("attached");
        skeleton
            .links()
            .iter()
            .find(|(_, h)| *h == body)
            .map(|(n, _)| n.clone())
            .unwrap_or_default()
    };
    let mut pairs: Vec<(String, String)> = narrow_phase
        .contact_pairs()
        .filter(|p| p.has_any_active_contact())
        .map(|p| {
            let (a, b) = (name(p.collider1), name(p.collider2));
            if a < b { (a, b) } else { (b, a) }
        })
        .collect();
    pairs.sort();
    let moved = start
        .iter()
        .map(|(h, t)| (bodies[*h].translation() - *t).length())
        .fold(0.0, f32::max);
    (moved, pairs)
}

#[test]
fn multibody_body_stays_at_rest_without_gravity() {
    let (moved, pairs) = rest(JointModel::Multibody, 60);
    assert!(moved < 1e-5, "moved {moved} m");
    assert!(pairs.is_empty(), "{pairs:?}");
}

#[test]
fn with_impulse_joints_the_forearms_overlap_torso_and_pelvis() {
    let (_, pairs) = rest(JointModel::Impulse, 1);
    let expected: Vec<(String, String)> = [
        ("forearm_hand_l", "pelvis"),
        ("forearm_hand_l", "torso"),
        ("forearm_hand_r", "pelvis"),
        ("forearm_hand_r", "torso"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    assert_eq!(pairs, expected);
}
