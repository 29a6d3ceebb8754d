//! The path actuator against mechanics derived by hand: conservation of momentum, static
//! equilibrium of a hanging mass, virtual work across a joint, and the path velocity as the
//! time derivative of the path length.

use muscle::Control;
use muscle::mat156::{Mat156, Mat156Params};
use rapier_actuator::convert::PoseF64;
use rapier_actuator::{
    ActuatorError, BodyMotion, ControlSource, MuscleActuator, MusclePath, MuscleSet,
    PathKinematics, PathPoint, SubStepping,
};
use rapier3d::math::glamx::glam::{DQuat, DVec3};
use rapier3d::prelude::*;

fn mat156() -> Mat156 {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/catsoleus/hl2002.toml"
    );
    Mat156::new(Mat156Params::load(file).unwrap())
}

fn point(body: RigidBodyHandle, x: f64, y: f64, z: f64) -> PathPoint {
    PathPoint::fixed(body, DVec3::new(x, y, z))
}

/// A free solid ball of `mass_kg` and `radius_m`, without a collider (so no contacts).
fn ball(world: &mut PhysicsWorld, at: Vector, radius_m: f64, mass_kg: f64) -> RigidBodyHandle {
    let inertia = (0.4 * mass_kg * radius_m * radius_m) as f32;
    let mass_properties = MassProperties::new(Vector::ZERO, mass_kg as f32, Vector::splat(inertia));
    world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(at)
            .additional_mass_properties(mass_properties)
            .can_sleep(false),
    )
}

/// Linear momentum and angular momentum about the origin, in f64, of solid balls of 0.5 kg
/// and the given radii.
fn momentum(world: &PhysicsWorld, balls: &[(RigidBodyHandle, f64)]) -> (DVec3, DVec3) {
    let mut linear = DVec3::ZERO;
    let mut angular = DVec3::ZERO;
    for &(h, radius) in balls {
        let b = &world.bodies[h];
        let m = 0.5_f32 as f64;
        let v = b.linvel().as_dvec3();
        let c = b.center_of_mass().as_dvec3();
        let inertia = 0.4 * m * radius * radius; // solid sphere
        linear += m * v;
        angular += c.cross(m * v) + inertia * b.angvel().as_dvec3();
    }
    (linear, angular)
}

/// Three free balls joined by an active muscle with a via point, in zero gravity, over 1 s of
/// rigid steps of 1 ms with `solver_iterations` Rapier substeps; returns the drift of linear and
/// angular momentum and the peak tension.
fn free_bodies_momentum_drift(solver_iterations: usize) -> (f64, f64, f64) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = 1e-3;
    world.integration_parameters.num_solver_iterations = solver_iterations;
    // Origin, via point and insertion on three 0.5 kg balls, with off-centre attachments so
    // the muscle also exerts moments; the path starts stretched (λ ≈ 1.2).
    let a = ball(&mut world, Vector::new(0.0, 0.0, 0.0), 0.01, 0.5);
    let b = ball(&mut world, Vector::new(0.03, 0.01, 0.0), 0.01, 0.5);
    let c = ball(&mut world, Vector::new(0.058, 0.0, 0.005), 0.01, 0.5);
    world.bodies[a].set_angvel(Vector::new(0.0, 0.0, 0.3), true);
    let path = MusclePath::new(
        "m",
        vec![
            point(a, 0.0, 0.005, 0.0),
            point(b, 0.0, 0.0, 0.004),
            point(c, -0.003, 0.0, 0.0),
        ],
        &world.bodies,
    )
    .unwrap();
    let mut muscles = MuscleSet::new();
    let h = muscles.insert(MuscleActuator::new(
        "m",
        path,
        Box::new(mat156()),
        ControlSource::Constant(Control::Activation(0.2)),
    ));
    let balls = [(a, 0.01), (b, 0.01), (c, 0.01)];
    let (p0, l0) = momentum(&world, &balls);
    let mut peak_tension: f64 = 0.0;
    for _ in 0..1000 {
        muscles.step_world(&mut world).unwrap();
        peak_tension = peak_tension.max(muscles.get(h).unwrap().applied_tension_n());
    }
    let (p1, l1) = momentum(&world, &balls);
    ((p1 - p0).length(), (l1 - l0).length(), peak_tension)
}

#[test]
fn free_bodies_conserve_momentum() {
    // One solver substep: the muscle's forces act on the bodies at the start-of-step points,
    // so both momenta are conserved to f32 rounding. Scale: the muscle exchanges impulses of
    // order 1 N·s, and the angular momenta involved are of order 1e-3 kg·m²/s.
    let (linear, angular, peak) = free_bodies_momentum_drift(1);
    assert!(peak > 5.0, "the muscle pulled ({peak} N)");
    assert!(linear < 1e-6, "linear momentum drifted by {linear}");
    assert!(angular < 1e-7, "angular momentum drifted by {angular}");
}

#[test]
fn momentum_with_rapier_substeps() {
    // Rapier's default 4 substeps move the bodies within the step while the forces stay
    // fixed in the world: linear momentum is still exact (equal and opposite forces), angular
    // momentum drifts by O(v·dt) per step (see the crate's coupling docs).
    let (linear, angular, _) = free_bodies_momentum_drift(4);
    assert!(linear < 1e-6, "linear momentum drifted by {linear}");
    assert!(angular < 5e-5, "angular momentum drifted by {angular}");
}

/// The stretch ratio λ with SSP(λ) = y, by inverting the piecewise-linear passive curve.
fn passive_stretch_for(p: &Mat156Params, y: f64) -> f64 {
    let (x, ys) = (p.passive_force_length.x(), p.passive_force_length.y());
    let i = ys.iter().position(|&v| v >= y).unwrap();
    x[i - 1] + (y - ys[i - 1]) * (x[i] - x[i - 1]) / (ys[i] - ys[i - 1])
}

#[test]
fn hanging_mass_settles_at_the_passive_force_length_equilibrium() {
    let mut world = PhysicsWorld::new();
    world.integration_parameters.dt = 1e-3;
    let mass_kg: f32 = 0.5;
    let top = world.bodies.insert(RigidBodyBuilder::fixed());
    let params = mat156().params().clone();
    let l_ref = params.optimal_length_along_tendon_m;
    let hanging = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, -(1.1 * l_ref) as f32, 0.0))
            .additional_mass(mass_kg)
            .linear_damping(20.0)
            .can_sleep(false),
    );
    let path = MusclePath::new(
        "m",
        vec![point(top, 0.0, 0.0, 0.0), point(hanging, 0.0, 0.0, 0.0)],
        &world.bodies,
    )
    .unwrap();
    let mut muscles = MuscleSet::new();
    let h = muscles.insert(MuscleActuator::new(
        "m",
        path,
        Box::new(mat156()),
        ControlSource::Constant(Control::Activation(0.0)),
    ));
    for _ in 0..8000 {
        muscles.step_world(&mut world).unwrap();
    }
    let weight = mass_kg as f64 * 9.81_f32 as f64;
    let muscle = muscles.get(h).unwrap();
    let tension = muscle.applied_tension_n();
    assert!(
        ((tension - weight) / weight).abs() < 1e-3,
        "tension {tension} vs weight {weight}"
    );
    // The length where the passive curve gives the weight: F = PIS · SSP(λ).
    let lambda = passive_stretch_for(&params, weight / params.peak_isometric_force_n);
    let expected_length = lambda * l_ref;
    let length = muscle.kinematics().length_m;
    assert!(
        ((length - expected_length) / expected_length).abs() < 1e-3,
        "length {length} vs {expected_length}"
    );
}

#[test]
fn joint_torque_is_tension_times_moment_arm() {
    // Upper body fixed, lower body hinged at the origin about z; origin and via point on the
    // upper body, insertion on the lower one.
    let mut bodies = RigidBodySet::new();
    let upper = bodies.insert(RigidBodyBuilder::fixed());
    let q = 0.4_f64; // joint angle, rad
    let rotation = |angle: f64| DQuat::from_rotation_z(angle);
    let lower = bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(
                PoseF64 {
                    rotation: rotation(q),
                    translation_m: DVec3::ZERO,
                }
                .to_rapier(),
            )
            .additional_mass(1.0),
    );
    let points = vec![
        point(upper, -0.01, 0.08, 0.0),
        point(upper, -0.012, 0.01, 0.0),
        point(lower, -0.008, -0.05, 0.0),
    ];
    let path = MusclePath::new("m", points.clone(), &bodies).unwrap();
    let mut muscles = MuscleSet::new();
    let h = muscles.insert(MuscleActuator::new(
        "m",
        path.clone(),
        Box::new(mat156()),
        ControlSource::Constant(Control::Activation(1.0)),
    ));
    // The loads are on the bodies between begin_step and end_step.
    muscles
        .begin_step(&mut bodies, &ColliderSet::new(), 1e-3)
        .unwrap();
    let tension = muscles.get(h).unwrap().applied_tension_n();
    assert!(tension > 1.0);
    // Torque about the joint (the origin) on the lower body, from what the set applied.
    let b = &bodies[lower];
    let torque = b.user_torque().as_dvec3()
        + b.center_of_mass()
            .as_dvec3()
            .cross(b.user_force().as_dvec3());
    // -dL/dq by central differences on exactly set f64 poses.
    let length_at = |angle: f64| {
        let mut k = PathKinematics::default();
        path.evaluate("m", 0.0, &mut k, |body| {
            Some(if body == lower {
                BodyMotion::exact(
                    PoseF64 {
                        rotation: rotation(angle),
                        translation_m: DVec3::ZERO,
                    },
                    DVec3::ZERO,
                    DVec3::ZERO,
                )
            } else {
                BodyMotion::exact(PoseF64::IDENTITY, DVec3::ZERO, DVec3::ZERO)
            })
        })
        .unwrap();
        k.length_m
    };
    let dq = 1e-6;
    let moment_arm = -(length_at(q + dq) - length_at(q - dq)) / (2.0 * dq);
    let expected = tension * moment_arm;
    assert!(
        moment_arm.abs() > 1e-3,
        "the path crosses the joint with a moment arm"
    );
    assert!(
        ((torque.z - expected) / expected).abs() < 1e-4,
        "torque {} vs tension × moment arm {expected}",
        torque.z
    );
    assert!(torque.x.abs() < 1e-9 && torque.y.abs() < 1e-9);
}

#[test]
fn path_velocity_is_the_derivative_of_path_length() {
    // Two bodies in exact f64 motion: one translating, one spinning and translating.
    let motion_at = |t: f64, which: usize| {
        let (pose, v, w) = if which == 0 {
            let v = DVec3::new(0.02, -0.01, 0.005);
            (PoseF64::from_translation(v * t), v, DVec3::ZERO)
        } else {
            let w = DVec3::new(0.3, -1.2, 2.0);
            let v = DVec3::new(-0.01, 0.0, 0.03);
            let origin = DVec3::new(0.08, 0.02, 0.0) + v * t;
            let rotation = DQuat::from_scaled_axis(w * t);
            (
                PoseF64 {
                    rotation,
                    translation_m: origin,
                },
                v,
                w,
            )
        };
        BodyMotion::exact(pose, v, w)
    };
    let mut bodies = RigidBodySet::new();
    let a = bodies.insert(RigidBodyBuilder::dynamic());
    let b = bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.08, 0.02, 0.0)));
    let path = MusclePath::new(
        "m",
        vec![
            point(a, 0.0, 0.01, 0.0),
            point(a, 0.03, 0.0, 0.0),
            point(b, 0.0, -0.01, 0.02),
        ],
        &bodies,
    )
    .unwrap();
    let evaluate = |t: f64| {
        let mut k = PathKinematics::default();
        path.evaluate("m", t, &mut k, |h| {
            Some(motion_at(t, if h == a { 0 } else { 1 }))
        })
        .unwrap();
        k
    };
    for t in [0.0, 0.1, 0.37] {
        let h = 1e-6;
        let derivative = (evaluate(t + h).length_m - evaluate(t - h).length_m) / (2.0 * h);
        let velocity = evaluate(t).velocity_m_per_s;
        assert!(
            (velocity - derivative).abs() < 1e-8 * (1.0 + derivative.abs()),
            "t = {t}: path velocity {velocity} vs dL/dt {derivative}"
        );
    }
}

#[test]
fn bad_paths_are_errors() {
    let mut bodies = RigidBodySet::new();
    let a = bodies.insert(RigidBodyBuilder::fixed());
    let b = bodies.insert(RigidBodyBuilder::dynamic());
    let zero = MusclePath::new(
        "m",
        vec![point(a, 0.0, 0.0, 0.0), point(b, 0.0, 0.0, 0.0)],
        &bodies,
    );
    assert_eq!(
        zero.unwrap_err().to_string(),
        "muscle `m`: segment 0 (points 0 and 1) has zero length (under 1e-6 m) at t = 0 s"
    );
    let one = MusclePath::new("m", vec![point(a, 0.0, 0.0, 0.0)], &bodies);
    assert!(matches!(
        one,
        Err(ActuatorError::TooFewPoints { found: 1, .. })
    ));
    let nan = MusclePath::new(
        "m",
        vec![point(a, f64::NAN, 0.0, 0.0), point(b, 0.1, 0.0, 0.0)],
        &bodies,
    );
    assert!(matches!(
        nan,
        Err(ActuatorError::NonFinitePoint { point: 0, .. })
    ));
    let removed = bodies.insert(RigidBodyBuilder::dynamic());
    bodies.remove(
        removed,
        &mut IslandManager::new(),
        &mut ColliderSet::new(),
        &mut ImpulseJointSet::new(),
        &mut MultibodyJointSet::new(),
        &mut SoftBodySet::new(),
        true,
    );
    let missing = MusclePath::new(
        "m",
        vec![point(a, 0.0, 0.0, 0.0), point(removed, 0.1, 0.0, 0.0)],
        &bodies,
    );
    assert!(matches!(
        missing,
        Err(ActuatorError::MissingBody { point: 1, .. })
    ));

    // A rigid step that is not a whole number of MAT_156 steps (1e-4 s).
    let path = MusclePath::new(
        "m",
        vec![point(a, 0.0, 0.0, 0.0), point(b, 0.05, 0.0, 0.0)],
        &bodies,
    )
    .unwrap();
    let mut muscles = MuscleSet::new();
    muscles.insert(MuscleActuator::new(
        "m",
        path,
        Box::new(mat156()),
        ControlSource::Constant(Control::Activation(0.0)),
    ));
    muscles.set_sub_stepping(SubStepping::Strict);
    let err = muscles
        .begin_step(&mut bodies, &ColliderSet::new(), 2.5e-4)
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "muscle `m`: the rigid time step 0.00025 s is not a whole multiple of the mat156 \
         reference step 0.0001 s"
    );
    // Moving the insertion onto the origin makes the segment vanish at run time.
    bodies[b].set_translation(Vector::new(-0.05, 0.0, 0.0), true);
    let err = muscles
        .begin_step(&mut bodies, &ColliderSet::new(), 1e-3)
        .unwrap_err();
    assert!(err.to_string().contains("has zero length"), "{err}");
}
