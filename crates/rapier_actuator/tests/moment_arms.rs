//! Moment arms (`rapier_actuator::moment_arm`) against hand-computed values on a hinge (a
//! two-point path, a via-point path, a moving insertion), against a central difference of
//! lengths on a ball joint whose angles are composed by hand, and the bad inputs: a coordinate
//! the path does not cross gives exactly 0, an unknown one an error naming it.

use rapier_actuator::convert::PoseF64;
use rapier_actuator::moment_arm::{BodyPoses, JointTree, MomentArmError, TreeJoint, TreeJointKind};
use rapier_actuator::{
    CoordinateKind, CoordinateTable, MovingTerm, MusclePath, PathCoordinate, PathPoint, PointKind,
};
use rapier3d::math::glamx::glam::{DQuat, DVec3};
use rapier3d::prelude::*;

/// An upper arm (fixed), a forearm hinged to it about z at `centre`, and a hand hinged to the
/// forearm ("wrist") 0.25 m further along x.
struct Arm {
    bodies: RigidBodySet,
    upper: RigidBodyHandle,
    forearm: RigidBodyHandle,
    hand: RigidBodyHandle,
    tree: JointTree,
    centre: DVec3,
}

fn arm() -> Arm {
    // Exact in f32, as Rapier stores the translations.
    let centre = DVec3::new(0.125, -0.25, 0.0625);
    let mut bodies = RigidBodySet::new();
    let upper = bodies.insert(RigidBodyBuilder::fixed());
    let forearm =
        bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.125, -0.25, 0.0625)));
    let hand =
        bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.375, -0.25, 0.0625)));
    let hinge = |name: &str, parent, child, centre_in_parent_m| TreeJoint {
        name: name.into(),
        parent,
        child,
        centre_in_parent_m,
        parent_frame: DQuat::IDENTITY,
        child_frame: DQuat::IDENTITY,
        kind: TreeJointKind::Hinge { axis: DVec3::Z },
    };
    let tree = JointTree::new(vec![
        hinge("elbow", upper, forearm, centre),
        hinge("wrist", forearm, hand, DVec3::new(0.25, 0.0, 0.0)),
    ])
    .unwrap();
    Arm {
        bodies,
        upper,
        forearm,
        hand,
        tree,
        centre,
    }
}

/// The arm's poses with the elbow at `q` (the forearm and hand turned about the elbow).
fn elbow_at(arm: &Arm, q: f64) -> BodyPoses {
    let mut poses = BodyPoses::of_rapier_set(&arm.bodies);
    let elbow = arm.tree.coordinate("elbow").unwrap();
    arm.tree.set_value(elbow, q, &mut poses).unwrap();
    assert!((arm.tree.value(elbow, &poses).unwrap() - q).abs() < 1e-12);
    poses
}

#[test]
fn two_point_path_across_a_hinge() {
    let arm = arm();
    // Origin at a from the axis on the upper arm, insertion at b on the forearm, both along x
    // from the axis at q = 0: L² = a² + b² − 2·a·b·cos q, so −dL/dq = −a·b·sin q / L.
    let (a, b) = (0.3, 0.05);
    let path = MusclePath::new(
        "m",
        vec![
            PathPoint::fixed(arm.upper, arm.centre + DVec3::new(a, 0.0, 0.0)),
            PathPoint::fixed(arm.forearm, DVec3::new(b, 0.0, 0.0)),
        ],
        &arm.bodies,
    )
    .unwrap();
    for q in [-2.5, -1.0, -0.3, 0.4, 1.2, 2.9] {
        let poses = elbow_at(&arm, q);
        let r = arm.tree.moment_arm("m", &path, "elbow", &poses).unwrap();
        let length = (a * a + b * b - 2.0 * a * b * f64::cos(q)).sqrt();
        let want = -a * b * f64::sin(q) / length;
        assert!((r.length_m - length).abs() < 1e-12, "L at {q}");
        assert!(
            (r.moment_arm_m - want).abs() < 1e-12,
            "q {q}: {} vs {want}",
            r.moment_arm_m
        );
    }
}

#[test]
fn via_point_path_across_a_hinge() {
    let arm = arm();
    // Origin O and via point V on the upper arm, insertion w on the forearm (relative to the
    // elbow): L = |V − O| + |V − R(q)·w|, and with R(q)·w = (wx·cos q − wy·sin q,
    // wx·sin q + wy·cos q), −dL/dq = d(V·R(q)w)/dq / |V − R(q)w|.
    let origin = DVec3::new(0.0, 0.3, 0.0);
    let via = DVec3::new(0.05, 0.1, 0.0);
    let w = DVec3::new(0.02, -0.2, 0.0);
    let path = MusclePath::new(
        "m",
        vec![
            PathPoint::fixed(arm.upper, arm.centre + origin),
            PathPoint::fixed(arm.upper, arm.centre + via),
            PathPoint::fixed(arm.forearm, w),
        ],
        &arm.bodies,
    )
    .unwrap();
    for q in [-1.5, -0.5, 0.0, 0.7, 1.9] {
        let poses = elbow_at(&arm, q);
        let r = arm.tree.moment_arm("m", &path, "elbow", &poses).unwrap();
        let (s, c) = f64::sin_cos(q);
        let rotated = DVec3::new(w.x * c - w.y * s, w.x * s + w.y * c, 0.0);
        let distal = (via - rotated).length();
        let d_dot = via.x * (-w.x * s - w.y * c) + via.y * (w.x * c - w.y * s);
        assert!((r.length_m - ((via - origin).length() + distal)).abs() < 1e-12);
        let want = d_dot / distal;
        assert!(
            (r.moment_arm_m - want).abs() < 1e-12,
            "q {q}: {} vs {want}",
            r.moment_arm_m
        );
    }
}

#[test]
fn moving_insertion_and_conditional_via_point() {
    let arm = arm();
    let elbow = PathCoordinate {
        name: "elbow".into(),
        parent: arm.upper,
        child: arm.forearm,
        parent_frame: DQuat::IDENTITY,
        child_frame: DQuat::IDENTITY,
        kind: CoordinateKind::Hinge { axis: DVec3::Z },
    };
    let table = |q: Vec<f64>, v: Vec<f64>| CoordinateTable::new("m", q, v).unwrap();
    // Insertion p(q) = (0.04 + 0.01·q, −0.2 + 0.03·q, 0) on the forearm for q in [−2, 1]; a
    // via point on the forearm at v, on the path for q in [−2, −1].
    let v = DVec3::new(0.06, 0.05, 0.0);
    let path = MusclePath::with_coordinates(
        "m",
        vec![
            PathPoint::fixed(arm.upper, arm.centre + DVec3::new(0.0, 0.3, 0.0)),
            PathPoint {
                body: arm.forearm,
                kind: PointKind::Conditional {
                    local_m: v,
                    coordinate: 0,
                    range_rad: [-2.0, -1.0],
                },
            },
            PathPoint {
                body: arm.forearm,
                kind: PointKind::Moving {
                    offset_m: DVec3::new(0.0, -0.2, 0.0),
                    terms: vec![MovingTerm {
                        coordinate: 0,
                        tables: Box::new([
                            table(vec![-2.0, 1.0], vec![0.02, 0.05]),
                            table(vec![-2.0, 1.0], vec![-0.06, 0.03]),
                            table(vec![0.0], vec![0.0]),
                        ]),
                    }],
                },
            },
        ],
        vec![elbow],
        &arm.bodies,
    )
    .unwrap();
    let rotate = |q: f64, p: DVec3| DQuat::from_rotation_z(q) * p;
    let d_rotate = |q: f64, p: DVec3| {
        let (s, c) = f64::sin_cos(q);
        DVec3::new(-p.x * s - p.y * c, p.x * c - p.y * s, 0.0)
    };
    for q in [-0.6, 0.3, 0.9] {
        // Without the via point: L = |R(q)p(q) − O|, dL/dq = u·(R'(q)p + R(q)p').
        let poses = elbow_at(&arm, q);
        let r = arm.tree.moment_arm("m", &path, "elbow", &poses).unwrap();
        let p = DVec3::new(0.04 + 0.01 * q, -0.2 + 0.03 * q, 0.0);
        let slope = DVec3::new(0.01, 0.03, 0.0);
        let delta = rotate(q, p) - DVec3::new(0.0, 0.3, 0.0);
        let want = -(delta / delta.length()).dot(d_rotate(q, p) + rotate(q, slope));
        assert!((r.length_m - delta.length()).abs() < 1e-12);
        assert!(
            (r.moment_arm_m - want).abs() < 1e-12,
            "q {q}: {} vs {want}",
            r.moment_arm_m
        );
    }
    for q in [-1.8, -1.2] {
        // With it: L = |R v − O| + |R p(q) − R v|, the second segment turning with the
        // forearm, so only its length change from p' counts.
        let poses = elbow_at(&arm, q);
        let r = arm.tree.moment_arm("m", &path, "elbow", &poses).unwrap();
        let p = DVec3::new(0.04 + 0.01 * q, -0.2 + 0.03 * q, 0.0);
        let slope = DVec3::new(0.01, 0.03, 0.0);
        let first = rotate(q, v) - DVec3::new(0.0, 0.3, 0.0);
        let second = p - v;
        let want =
            -(first / first.length()).dot(d_rotate(q, v)) - (second / second.length()).dot(slope);
        assert!((r.length_m - first.length() - second.length()).abs() < 1e-12);
        assert!(
            (r.moment_arm_m - want).abs() < 1e-12,
            "q {q}: {} vs {want}",
            r.moment_arm_m
        );
    }
}

/// A ball joint at `centre` between a fixed trunk and a head frame whose joint frame is turned
/// by `frame` in both bodies; returns the head pose for sheet angles `[a, b, c]` with signs.
fn head_pose(centre: DVec3, frame: DQuat, signs: [f64; 3], angles: [f64; 3]) -> PoseF64 {
    let [a, b, c] = [0, 1, 2].map(|k| signs[k] * angles[k]);
    let relative =
        DQuat::from_rotation_z(a) * DQuat::from_rotation_x(b) * DQuat::from_rotation_y(c);
    PoseF64 {
        rotation: frame * relative * frame.conjugate(),
        translation_m: centre,
    }
}

/// Whether two rotations agree to 1e-12 on the three unit vectors.
fn same_rotation(a: DQuat, b: DQuat) -> bool {
    [DVec3::X, DVec3::Y, DVec3::Z]
        .iter()
        .all(|v| (a * *v - b * *v).length() < 1e-12)
}

#[test]
fn ball_joint_angles_against_a_central_difference() {
    let centre = DVec3::new(0.0, 0.5, 0.03125);
    let frame = DQuat::from_rotation_y(0.3) * DQuat::from_rotation_x(-0.2);
    let signs = [1.0, -1.0, 1.0];
    let mut bodies = RigidBodySet::new();
    let trunk = bodies.insert(RigidBodyBuilder::fixed());
    let head =
        bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.5, 0.03125)));
    let tree = JointTree::new(vec![TreeJoint {
        name: "neck".into(),
        parent: trunk,
        child: head,
        centre_in_parent_m: centre,
        parent_frame: frame,
        child_frame: frame,
        kind: TreeJointKind::Ball { signs },
    }])
    .unwrap();
    // A muscle from the trunk to the head over a via point on the head.
    let path = MusclePath::new(
        "m",
        vec![
            PathPoint::fixed(trunk, DVec3::new(0.03, 0.35, -0.04)),
            PathPoint::fixed(head, DVec3::new(0.05, 0.04, -0.02)),
            PathPoint::fixed(head, DVec3::new(0.02, 0.1, 0.03)),
        ],
        &bodies,
    )
    .unwrap();
    let angles = [0.4, -0.25, 0.6];
    let length = |angles: [f64; 3]| {
        let mut poses = BodyPoses::of_rapier_set(&bodies);
        poses.set(head, head_pose(centre, frame, signs, angles));
        tree.moment_arm("m", &path, "neck.z", &poses)
            .unwrap()
            .length_m
    };
    let mut poses = BodyPoses::of_rapier_set(&bodies);
    poses.set(head, head_pose(centre, frame, signs, angles));
    let h = 1e-5;
    for (k, name) in ["neck.z", "neck.x", "neck.y"].into_iter().enumerate() {
        let coordinate = tree.coordinate(name).unwrap();
        assert!((tree.value(coordinate, &poses).unwrap() - angles[k]).abs() < 1e-12);
        let (mut plus, mut minus) = (angles, angles);
        plus[k] += h;
        minus[k] -= h;
        let want = -(length(plus) - length(minus)) / (2.0 * h);
        let r = tree.moment_arm("m", &path, name, &poses).unwrap();
        assert!(
            want.abs() > 1e-3,
            "{name}: a test path that crosses the axis"
        );
        assert!(
            (r.moment_arm_m - want).abs() < 1e-9,
            "{name}: {} vs central difference {want}",
            r.moment_arm_m
        );
        // Setting the angle by the tree moves the head to the hand-composed pose.
        let mut moved = poses.clone();
        tree.set_value(coordinate, plus[k], &mut moved).unwrap();
        let want_pose = head_pose(centre, frame, signs, plus);
        let got = moved.get(head).unwrap();
        assert!(same_rotation(got.rotation, want_pose.rotation), "{name}");
        assert!((got.translation_m - want_pose.translation_m).length() < 1e-12);
    }
    let mut zero = poses.clone();
    tree.set_zero_pose(&mut zero).unwrap();
    assert!(same_rotation(
        zero.get(head).unwrap().rotation,
        DQuat::IDENTITY
    ));
}

#[test]
fn unrelated_coordinate_is_zero_and_unknown_is_an_error() {
    let arm = arm();
    let path = MusclePath::new(
        "m",
        vec![
            PathPoint::fixed(arm.upper, arm.centre + DVec3::new(0.3, 0.0, 0.0)),
            PathPoint::fixed(arm.forearm, DVec3::new(0.05, 0.02, 0.0)),
        ],
        &arm.bodies,
    )
    .unwrap();
    let poses = elbow_at(&arm, 0.8);
    // The path does not reach the hand: the wrist moves none of its points.
    let r = arm.tree.moment_arm("m", &path, "wrist", &poses).unwrap();
    assert_eq!(r.moment_arm_m, 0.0);
    assert!(r.moment_arm_m.is_sign_positive());
    // A path within the forearm and hand does not depend on the elbow.
    let within = MusclePath::new(
        "m",
        vec![
            PathPoint::fixed(arm.forearm, DVec3::new(0.05, 0.02, 0.0)),
            PathPoint::fixed(arm.hand, DVec3::new(0.05, 0.02, 0.0)),
        ],
        &arm.bodies,
    )
    .unwrap();
    let r = arm.tree.moment_arm("m", &within, "elbow", &poses).unwrap();
    assert_eq!(r.moment_arm_m, 0.0);
    let e = arm.tree.moment_arm("m", &path, "knee", &poses).unwrap_err();
    assert!(matches!(e, MomentArmError::UnknownCoordinate { .. }));
    let message = e.to_string();
    assert!(message.contains("`knee`"), "{message}");
    assert!(message.contains("elbow, wrist"), "{message}");
    // A tree with a body that is the child of two joints is refused, naming the joint.
    let mut joints = arm.tree.joints().to_vec();
    joints[1].child = arm.forearm;
    joints[1].name = "second".into();
    let e = JointTree::new(joints).unwrap_err();
    assert!(e.to_string().contains("joint `second`"), "{e}");
}
