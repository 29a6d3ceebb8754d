//! Conditional and moving path points on joint coordinates: geometry against hand-computed
//! values, the path velocity against a finite difference of the length, and the power of the
//! applied loads against `−T·dL/dt`.

use rapier_actuator::convert::PoseF64;
use rapier_actuator::{
    ActuatorError, BodyMotion, CoordinateKind, CoordinateTable, MovingTerm, MusclePath,
    PathCoordinate, PathKinematics, PathPoint, PointKind, ZxyAngle,
};
use rapier3d::math::glamx::glam::{DQuat, DVec3};
use rapier3d::prelude::*;

/// A "thigh" fixed at the origin and a "shank" hinged to it about z at the origin.
fn two_bodies() -> (RigidBodySet, RigidBodyHandle, RigidBodyHandle) {
    let mut bodies = RigidBodySet::new();
    let thigh = bodies.insert(RigidBodyBuilder::fixed());
    let shank = bodies.insert(RigidBodyBuilder::dynamic().additional_mass(1.0));
    (bodies, thigh, shank)
}

fn knee(thigh: RigidBodyHandle, shank: RigidBodyHandle) -> PathCoordinate {
    PathCoordinate {
        name: "knee".into(),
        parent: thigh,
        child: shank,
        parent_frame: DQuat::IDENTITY,
        child_frame: DQuat::IDENTITY,
        kind: CoordinateKind::Hinge { axis: DVec3::Z },
    }
}

/// Origin on the thigh at (0, 0.3, 0); a via point on the shank at (0.05, −0.1, 0), on the
/// path for q in [−1, −0.5]; insertion on the shank moving with q: x = 0.04 + 0.01·q,
/// y = −0.2, z = 0.
fn knee_path(bodies: &RigidBodySet, thigh: RigidBodyHandle, shank: RigidBodyHandle) -> MusclePath {
    let table = |q: Vec<f64>, v: Vec<f64>| CoordinateTable::new("m", q, v).unwrap();
    MusclePath::with_coordinates(
        "m",
        vec![
            PathPoint::fixed(thigh, DVec3::new(0.0, 0.3, 0.0)),
            PathPoint {
                body: shank,
                kind: PointKind::Conditional {
                    local_m: DVec3::new(0.05, -0.1, 0.0),
                    coordinate: 0,
                    range_rad: [-1.0, -0.5],
                },
            },
            PathPoint {
                body: shank,
                kind: PointKind::Moving {
                    offset_m: DVec3::ZERO,
                    terms: vec![MovingTerm {
                        coordinate: 0,
                        tables: Box::new([
                            table(vec![-2.0, 0.0], vec![0.02, 0.04]),
                            table(vec![0.0], vec![-0.2]),
                            table(vec![0.0], vec![0.0]),
                        ]),
                    }],
                },
            },
        ],
        vec![knee(thigh, shank)],
        bodies,
    )
    .unwrap()
}

fn shank_motion(q: f64, rate: f64) -> BodyMotion {
    BodyMotion::exact(
        PoseF64 {
            rotation: DQuat::from_rotation_z(q),
            translation_m: DVec3::ZERO,
        },
        DVec3::ZERO,
        DVec3::new(0.0, 0.0, rate),
    )
}

fn evaluate(
    path: &MusclePath,
    thigh: RigidBodyHandle,
    q: f64,
    rate: f64,
) -> Result<PathKinematics, ActuatorError> {
    let mut k = PathKinematics::default();
    path.evaluate("m", 0.0, &mut k, |h| {
        Some(if h == thigh {
            BodyMotion::exact(PoseF64::IDENTITY, DVec3::ZERO, DVec3::ZERO)
        } else {
            shank_motion(q, rate)
        })
    })?;
    Ok(k)
}

#[test]
fn conditional_point_counts_only_inside_its_range() {
    let (bodies, thigh, shank) = two_bodies();
    let path = knee_path(&bodies, thigh, shank);
    let rotate = |q: f64, p: DVec3| DQuat::from_rotation_z(q) * p;
    let origin = DVec3::new(0.0, 0.3, 0.0);
    // q = 0: two points, insertion at (0.04, −0.2, 0).
    let k = evaluate(&path, thigh, 0.0, 0.0).unwrap();
    assert_eq!(k.points_m.len(), 2);
    let want = (DVec3::new(0.04, -0.2, 0.0) - origin).length();
    assert!(
        (k.length_m - want).abs() < 1e-12,
        "{} vs {want}",
        k.length_m
    );
    // q = −0.75: the via point is on the path; insertion x = 0.04 + 0.01·(−0.75).
    let q = -0.75;
    let k = evaluate(&path, thigh, q, 0.0).unwrap();
    assert_eq!(k.points_m.len(), 3);
    let via = rotate(q, DVec3::new(0.05, -0.1, 0.0));
    let insertion = rotate(q, DVec3::new(0.04 + 0.01 * q, -0.2, 0.0));
    let want = (via - origin).length() + (insertion - via).length();
    assert!(
        (k.length_m - want).abs() < 1e-12,
        "{} vs {want}",
        k.length_m
    );
    // Bounds are included.
    assert_eq!(evaluate(&path, thigh, -0.5, 0.0).unwrap().points_m.len(), 3);
    assert_eq!(evaluate(&path, thigh, -1.0, 0.0).unwrap().points_m.len(), 3);
    assert_eq!(
        evaluate(&path, thigh, -1.01, 0.0).unwrap().points_m.len(),
        2
    );
}

#[test]
fn path_velocity_includes_the_moving_point() {
    let (bodies, thigh, shank) = two_bodies();
    let path = knee_path(&bodies, thigh, shank);
    // Inside the conditional range and outside it; the table slope is 0.01 m/rad.
    for q in [-0.75, -0.2, -1.5] {
        let rate = 2.0;
        let h = 1e-6;
        let k = evaluate(&path, thigh, q, rate).unwrap();
        let plus = evaluate(&path, thigh, q + h, 0.0).unwrap().length_m;
        let minus = evaluate(&path, thigh, q - h, 0.0).unwrap().length_m;
        let dl_dq = (plus - minus) / (2.0 * h);
        assert!(
            (k.velocity_m_per_s - dl_dq * rate).abs() < 1e-7,
            "q {q}: {} vs {}",
            k.velocity_m_per_s,
            dl_dq * rate
        );
        // Without the point's own motion the velocity would be off by about 0.01·rate.
        let rigid = k.velocity_m_per_s - k.coordinate_length_gradients_m_per_rad[0] * rate;
        assert!((rigid - dl_dq * rate).abs() > 1e-3);
        assert!((k.coordinates[0].value_rad - q).abs() < 1e-12);
    }
}

#[test]
fn ball_joint_angle_and_rate_from_the_bodies() {
    let (_, thigh, shank) = two_bodies();
    let coordinate = PathCoordinate {
        kind: CoordinateKind::BallZxy(ZxyAngle::Z),
        ..knee(thigh, shank)
    };
    let (a, b, c) = (0.9, 0.3, -0.4);
    let rotation =
        |a: f64| DQuat::from_rotation_z(a) * DQuat::from_rotation_x(b) * DQuat::from_rotation_y(c);
    // Rotating about the body's own z after Rz(a)·Rx(b)·Ry(c) is not a change of `a` alone;
    // a change of `a` alone is a rotation about the parent's z: ω = ȧ·e_z.
    let parent = BodyMotion::exact(PoseF64::IDENTITY, DVec3::ZERO, DVec3::ZERO);
    let child = BodyMotion::exact(
        PoseF64 {
            rotation: rotation(a),
            translation_m: DVec3::ZERO,
        },
        DVec3::ZERO,
        DVec3::new(0.0, 0.0, 1.5),
    );
    let state = coordinate.evaluate(&parent, &child);
    assert!((state.value_rad - a).abs() < 1e-12);
    assert!((state.rate_rad_per_s - 1.5).abs() < 1e-12);
    assert!((state.rate_covector.dot(DVec3::new(0.0, 0.0, 1.5)) - 1.5).abs() < 1e-12);
}

#[test]
fn loads_deliver_the_muscle_power() {
    use muscle::mat156::{Mat156, Mat156Params};
    use muscle::{Control, MuscleModel};
    use rapier_actuator::{ControlSource, MuscleActuator, MuscleSet};
    // A shank hinged at the origin, rotating; the muscle's tension times its shortening
    // velocity must equal the power of the forces and torques the set applies.
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    let thigh = world.bodies.insert(RigidBodyBuilder::fixed());
    let q = -0.7;
    let rate = -1.5;
    let shank = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .rotation(Vector::new(0.0, 0.0, q as f32))
            .angvel(Vector::new(0.0, 0.0, rate as f32))
            .additional_mass(1.0),
    );
    let path = knee_path(&world.bodies, thigh, shank);
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/catsoleus/hl2002.toml"
    );
    let model: Box<dyn MuscleModel> = Box::new(Mat156::new(Mat156Params::load(file).unwrap()));
    let mut muscles = MuscleSet::new();
    let handle = muscles.insert(MuscleActuator::new(
        "m",
        path,
        model,
        ControlSource::Constant(Control::Activation(1.0)),
    ));
    muscles
        .begin_step(&mut world.bodies, &world.colliders, 1e-3)
        .unwrap();
    let actuator = muscles.get(handle).unwrap();
    let tension = actuator.applied_tension_n();
    assert!(tension > 0.0);
    let k = actuator.kinematics();
    let body = &world.bodies[shank];
    let (force, torque) = (body.user_force(), body.user_torque());
    // Power of the loads on the shank (the thigh is fixed): F·v_com + τ·ω.
    let com = body.center_of_mass().as_dvec3();
    let omega = DVec3::new(0.0, 0.0, rate);
    let v_com = omega.cross(com);
    let power = force.as_dvec3().dot(v_com) + torque.as_dvec3().dot(omega);
    let want = -tension * k.velocity_m_per_s;
    assert!(
        (power - want).abs() < 1e-5 * tension.abs().max(1.0),
        "power {power} vs −T·v {want}"
    );
}

#[test]
fn bad_points_are_errors() {
    let (bodies, thigh, shank) = two_bodies();
    let origin = PathPoint::fixed(thigh, DVec3::new(0.0, 0.3, 0.0));
    let insertion = PathPoint::fixed(shank, DVec3::new(0.0, -0.2, 0.0));
    let conditional = PathPoint {
        body: shank,
        kind: PointKind::Conditional {
            local_m: DVec3::new(0.0, -0.1, 0.0),
            coordinate: 0,
            range_rad: [-1.0, 0.0],
        },
    };
    let e = MusclePath::with_coordinates(
        "m",
        vec![conditional.clone(), insertion.clone()],
        vec![knee(thigh, shank)],
        &bodies,
    )
    .unwrap_err();
    assert!(e.to_string().contains("origin and the insertion"), "{e}");
    let e = MusclePath::new("m", vec![origin.clone(), insertion.clone()], &bodies);
    assert!(e.is_ok());
    let e = MusclePath::new(
        "m",
        vec![origin.clone(), conditional.clone(), insertion.clone()],
        &bodies,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("coordinate 0, but the path has 0"),
        "{e}"
    );
    let mut unordered = conditional;
    if let PointKind::Conditional { range_rad, .. } = &mut unordered.kind {
        *range_rad = [0.5, -0.5];
    }
    let e = MusclePath::with_coordinates(
        "m",
        vec![origin, unordered, insertion],
        vec![knee(thigh, shank)],
        &bodies,
    )
    .unwrap_err();
    assert!(e.to_string().contains("not ordered"), "{e}");
}
