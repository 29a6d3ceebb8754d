//! The muscle set in a user's own Rapier loop: the user's forces and torques survive exactly
//! whatever the user does with them, no muscle force outlives a rigid step, any `f32` step
//! works, and the set behaves as an arena of muscles.

use muscle::mat156::{Mat156, Mat156Params};
use muscle::{Control, MuscleModel};
use rapier_actuator::{
    ActuatorError, ControlSource, MuscleActuator, MusclePath, MuscleSet, PathPoint,
};
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::prelude::*;

fn mat156() -> Box<dyn MuscleModel> {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/catsoleus/hl2002.toml"
    );
    Box::new(Mat156::new(Mat156Params::load(file).unwrap()))
}

/// An upper arm (fixed) and a 0.3 kg forearm on an elbow hinge about z at the origin, with
/// Rapier's default step (1/60 s) and gravity along −y; a MAT_156 muscle from the upper arm
/// to the forearm, in front of the elbow, fully excited.
fn arm() -> (PhysicsWorld, MuscleSet, RigidBodyHandle) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, -9.81, 0.0);
    let upper = world.bodies.insert(RigidBodyBuilder::fixed());
    let forearm = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::new(0.12, 0.0, 0.0),
                0.3,
                Vector::splat(1e-3),
            )),
    );
    let elbow = RevoluteJointBuilder::new(Vector::Z);
    world.impulse_joints.insert(upper, forearm, elbow, true);
    let path = MusclePath::new(
        "flexor",
        vec![
            PathPoint::fixed(upper, DVec3::new(0.01, 0.04, 0.0)),
            PathPoint::fixed(forearm, DVec3::new(0.03, 0.0, 0.0)),
        ],
        &world.bodies,
    )
    .unwrap();
    let mut muscles = MuscleSet::new();
    muscles.insert(MuscleActuator::new(
        "flexor",
        path,
        mat156(),
        ControlSource::Constant(Control::Excitation(1.0)),
    ));
    (world, muscles, forearm)
}

/// What the user does with the forearm's force and torque accumulators.
#[derive(Debug, Clone, Copy, PartialEq)]
enum UserPattern {
    /// Never touches them.
    Nothing,
    /// Resets the force (not the torque) every step and adds a force of its own.
    ResetForces,
    /// Resets force and torque every step and adds a force and a torque.
    ResetForcesAndTorques,
    /// Adds a constant torque once, before the first step.
    ConstantTorque,
}

fn user_force(step: usize) -> Vector {
    Vector::new(0.0, 0.4 + 0.01 * (step % 7) as f32, 0.0)
}

fn user_torque(step: usize) -> Vector {
    Vector::new(0.0, 0.0, -0.02 - 0.001 * (step % 5) as f32)
}

const CONSTANT_TORQUE: Vector = Vector::new(0.0, 0.0, 0.015);

/// The user's force and torque on the forearm during step `step`, by pattern.
fn expected_user_load(pattern: UserPattern, step: usize) -> (Vector, Vector) {
    match pattern {
        UserPattern::Nothing => (Vector::ZERO, Vector::ZERO),
        UserPattern::ResetForces => (user_force(step), Vector::ZERO),
        UserPattern::ResetForcesAndTorques => (user_force(step), user_torque(step)),
        UserPattern::ConstantTorque => (Vector::ZERO, CONSTANT_TORQUE),
    }
}

const STEPS: usize = 60;

/// The forearm's poses with the set doing its own bookkeeping in the user's loop.
fn with_set(pattern: UserPattern) -> Vec<Pose> {
    let (mut world, mut muscles, forearm) = arm();
    if pattern == UserPattern::ConstantTorque {
        world.bodies[forearm].add_torque(CONSTANT_TORQUE, true);
    }
    let mut poses = Vec::new();
    for step in 0..STEPS {
        let body = &mut world.bodies[forearm];
        match pattern {
            UserPattern::Nothing | UserPattern::ConstantTorque => {}
            UserPattern::ResetForces => {
                body.reset_forces(true);
                body.add_force(user_force(step), true);
            }
            UserPattern::ResetForcesAndTorques => {
                body.reset_forces(true);
                body.reset_torques(true);
                body.add_force(user_force(step), true);
                body.add_torque(user_torque(step), true);
            }
        }
        muscles.step_world(&mut world).unwrap();
        let (force, torque) = expected_user_load(pattern, step);
        let body = &world.bodies[forearm];
        assert_eq!(
            (body.user_force(), body.user_torque()),
            (force, torque),
            "{pattern:?}: after step {step} the accumulators hold the user's load exactly"
        );
        poses.push(*body.position());
    }
    poses
}

/// The same run with every load put on by hand: each step the accumulators are cleared, the
/// user's load is added, then the muscle's load, which the reference's own set computes on a
/// copy of the bodies whose accumulators are zero (so the copy holds the muscle's load alone).
fn by_hand(pattern: UserPattern) -> Vec<Pose> {
    let (mut world, mut muscles, forearm) = arm();
    let mut poses = Vec::new();
    let dt = world.integration_parameters.dt;
    for step in 0..STEPS {
        let mut copy = world.bodies.clone();
        copy[forearm].reset_forces(false);
        copy[forearm].reset_torques(false);
        muscles.begin_step(&mut copy, &world.colliders, dt).unwrap();
        let (muscle_force, muscle_torque) =
            (copy[forearm].user_force(), copy[forearm].user_torque());
        muscles.end_step(&mut copy);
        let (force, torque) = expected_user_load(pattern, step);
        let body = &mut world.bodies[forearm];
        body.reset_forces(true);
        body.reset_torques(true);
        body.add_force(force, true);
        body.add_torque(torque, true);
        body.add_force(muscle_force, true);
        body.add_torque(muscle_torque, true);
        world.step();
        poses.push(*world.bodies[forearm].position());
    }
    poses
}

fn elbow_angle(pose: &Pose) -> f32 {
    let x = pose.rotation * Vector::X;
    x.y.atan2(x.x)
}

#[test]
fn the_users_own_loads_survive_exactly_in_every_pattern() {
    let mut final_angles = Vec::new();
    for pattern in [
        UserPattern::Nothing,
        UserPattern::ResetForces,
        UserPattern::ResetForcesAndTorques,
        UserPattern::ConstantTorque,
    ] {
        let set = with_set(pattern);
        let hand = by_hand(pattern);
        for (step, (a, b)) in set.iter().zip(&hand).enumerate() {
            assert_eq!(a, b, "{pattern:?}: the trajectories part at step {step}");
        }
        final_angles.push(elbow_angle(set.last().unwrap()));
    }
    // The muscle lifts the forearm from horizontal against gravity, and each user load
    // changes the motion, so the comparison above is between different trajectories.
    assert!(
        final_angles[0] > 0.1,
        "the muscle flexes the elbow: {final_angles:?}"
    );
    for i in 1..4 {
        assert!(
            (final_angles[i] - final_angles[0]).abs() > 1e-3,
            "pattern {i} changes the motion: {final_angles:?}"
        );
    }
}

#[test]
fn no_muscle_load_outlives_its_step_or_its_set() {
    let (mut world, mut muscles, forearm) = arm();
    let handle = muscles.iter().next().unwrap().0;
    for _ in 0..10 {
        muscles.step_world(&mut world).unwrap();
        assert_eq!(world.bodies[forearm].user_force(), Vector::ZERO);
        assert_eq!(world.bodies[forearm].user_torque(), Vector::ZERO);
    }
    assert!(muscles[handle].applied_tension_n() > 1.0);
    // Detached: the muscle is gone and pulls no more.
    let removed = muscles.remove(handle).unwrap();
    assert_eq!(removed.name(), "flexor");
    assert!(muscles.is_empty() && !muscles.contains(handle));
    muscles.step_world(&mut world).unwrap();
    drop(muscles);
    for _ in 0..18 {
        world.step();
    }
    let body = &world.bodies[forearm];
    assert_eq!(
        (body.user_force(), body.user_torque()),
        (Vector::ZERO, Vector::ZERO)
    );
}

#[test]
fn any_f32_step_works_and_zero_is_a_no_op() {
    for dt in [1.0_f32 / 60.0, 1e-3, 1.23e-3] {
        let (mut world, mut muscles, _) = arm();
        world.integration_parameters.dt = dt;
        let handle = muscles.iter().next().unwrap().0;
        for _ in 0..5 {
            muscles.step_world(&mut world).unwrap();
        }
        let reference_step = muscles[handle].model().reference_time_step_s();
        let ratio = f64::from(dt) / reference_step;
        // Whole multiples advance by n·h exactly, other steps by dt.
        let expected = if (ratio - ratio.round()).abs() < 1e-6 * ratio {
            5.0 * (ratio.round() * reference_step)
        } else {
            5.0 * f64::from(dt)
        };
        assert_eq!(muscles.time_s(), expected, "dt {dt}");
        // The last sub-step ends the rigid step.
        let last = muscles[handle].last_input().unwrap().time_s;
        assert!(
            (last - expected).abs() < 1e-15,
            "dt {dt}: {last} vs {expected}"
        );
        let output = muscles[handle].last_output().unwrap();
        assert!(output.force_n.unwrap().is_finite());
    }
    // dt = 0 changes nothing.
    let (mut world, mut muscles, forearm) = arm();
    let handle = muscles.iter().next().unwrap().0;
    muscles.step_world(&mut world).unwrap();
    let (time, output) = (muscles.time_s(), muscles[handle].last_output());
    world.integration_parameters.dt = 0.0;
    muscles.step_world(&mut world).unwrap();
    assert_eq!(
        (muscles.time_s(), muscles[handle].last_output()),
        (time, output)
    );
    assert_eq!(world.bodies[forearm].user_force(), Vector::ZERO);
}

#[test]
fn bad_steps_and_call_orders_are_errors() {
    let (mut world, mut muscles, _) = arm();
    for dt in [-1e-3, f64::NAN, f64::INFINITY] {
        let err = muscles
            .begin_step(&mut world.bodies, &world.colliders, dt)
            .unwrap_err();
        assert!(
            matches!(err, ActuatorError::InvalidTimeStep { .. }),
            "{err}"
        );
    }
    muscles
        .begin_step(&mut world.bodies, &world.colliders, 1e-3)
        .unwrap();
    let err = muscles
        .begin_step(&mut world.bodies, &world.colliders, 1e-3)
        .unwrap_err();
    assert!(matches!(err, ActuatorError::StepOrder), "{err}");
    muscles.end_step(&mut world.bodies);
    // An end without a begin does nothing.
    let time = muscles.time_s();
    muscles.end_step(&mut world.bodies);
    assert_eq!(muscles.time_s(), time);
    // A rigid step of 10⁹ sub-steps is refused.
    let err = muscles
        .begin_step(&mut world.bodies, &world.colliders, 1e6)
        .unwrap_err();
    assert!(
        matches!(err, ActuatorError::TooManySubSteps { .. }),
        "{err}"
    );
}

#[test]
fn the_pipeline_closure_form_gives_the_same_motion() {
    let (mut world, mut muscles, forearm) = arm();
    let (mut other, mut other_muscles, _) = arm();
    for _ in 0..20 {
        muscles.step_world(&mut world).unwrap();
        let w = &mut other;
        let dt = w.integration_parameters.dt;
        other_muscles
            .step(&mut w.bodies, &mut w.colliders, dt, |bodies, colliders| {
                w.physics_pipeline.step(
                    w.gravity,
                    &w.integration_parameters,
                    &mut w.islands,
                    &mut w.broad_phase,
                    &mut w.narrow_phase,
                    bodies,
                    colliders,
                    &mut w.impulse_joints,
                    &mut w.multibody_joints,
                    &mut w.soft_bodies,
                    &mut w.ccd_solver,
                    &(),
                    &(),
                );
            })
            .unwrap();
    }
    assert_eq!(
        world.bodies[forearm].position(),
        other.bodies[forearm].position()
    );
}

#[test]
fn the_set_is_an_arena_of_muscles() {
    let (world, mut muscles, forearm) = arm();
    let first = muscles.iter().next().unwrap().0;
    let path = muscles[first].path().clone();
    assert_eq!(muscles.len(), 1);
    let second = muscles.insert(MuscleActuator::new(
        "second",
        path.clone(),
        mat156(),
        ControlSource::Constant(Control::Activation(0.0)),
    ));
    assert_eq!(muscles.len(), 2);
    muscles[second].set_control(ControlSource::Constant(Control::Activation(0.5)));
    assert!(muscles.remove(first).is_some());
    assert!(muscles.remove(first).is_none(), "a handle is removed once");
    // The freed slot is reused under a new handle; the old one stays dead.
    let third = muscles.insert(MuscleActuator::new(
        "third",
        path,
        mat156(),
        ControlSource::Constant(Control::Activation(0.0)),
    ));
    assert_ne!(third, first);
    assert!(muscles.get(first).is_none() && muscles.get_mut(first).is_none());
    assert_eq!(muscles[third].name(), "third");
    let names: Vec<_> = muscles
        .iter_mut()
        .map(|(_, m)| m.name().to_string())
        .collect();
    assert_eq!(names, ["third", "second"]);
    assert_eq!(muscles.len(), 2);
    let _ = (world, forearm);
}

#[test]
#[should_panic(expected = "no muscle with handle")]
fn indexing_by_a_stale_handle_panics() {
    let (_, mut muscles, _) = arm();
    let handle = muscles.iter().next().unwrap().0;
    muscles.remove(handle);
    let _ = &muscles[handle];
}

#[test]
fn point_forces_are_readable_after_initialisation() {
    // Origin, via point and insertion at (0, 0), (0.03, 0.04), (0.06, 0) (cm-scale 3-4-5
    // triangles): u0 = (0.6, 0.8, 0), u1 = (0.6, −0.8, 0), so by hand the point forces are
    // T·u0, T·(u1 − u0) = (0, −1.6·T, 0) and −T·u1.
    let mut world = PhysicsWorld::new();
    let ground = world.bodies.insert(RigidBodyBuilder::fixed());
    let pulley = world.bodies.insert(RigidBodyBuilder::fixed());
    let mass = world
        .bodies
        .insert(RigidBodyBuilder::dynamic().additional_mass(1.0));
    let path = MusclePath::new(
        "m",
        vec![
            PathPoint::fixed(ground, DVec3::ZERO),
            PathPoint::fixed(pulley, DVec3::new(0.03, 0.04, 0.0)),
            PathPoint::fixed(mass, DVec3::new(0.06, 0.0, 0.0)),
        ],
        &world.bodies,
    )
    .unwrap();
    let mut muscles = MuscleSet::new();
    let h = muscles.insert(MuscleActuator::new(
        "m",
        path,
        mat156(),
        ControlSource::Constant(Control::Activation(1.0)),
    ));
    muscles
        .initialize(&mut world.bodies, &world.colliders)
        .unwrap();
    let tension = muscles[h].applied_tension_n();
    assert_eq!(Some(tension), muscles[h].last_output().unwrap().force_n);
    assert!(tension > 1.0, "an active muscle at 0.1 m: {tension} N");
    let forces: Vec<_> = muscles[h].point_forces().collect();
    let want = [
        DVec3::new(0.6, 0.8, 0.0) * tension,
        DVec3::new(0.0, -1.6, 0.0) * tension,
        DVec3::new(-0.6, 0.8, 0.0) * tension,
    ];
    assert_eq!(forces.len(), 3);
    for (got, want) in forces.iter().zip(want) {
        assert!(
            (got.force_n - want).length() < 1e-12 * tension,
            "{got:?} vs {want}"
        );
    }
    assert_eq!(forces[1].body, pulley);
    assert!((forces[2].point_m - DVec3::new(0.06, 0.0, 0.0)).length() < 1e-9);
}

/// A model that pushes: a constant −1 N, for the set's own check of the tension's sign.
struct Pushing;

impl MuscleModel for Pushing {
    fn name(&self) -> &'static str {
        "pushing"
    }
    fn reference_time_step_s(&self) -> f64 {
        1e-4
    }
    fn initialize(
        &mut self,
        _: &muscle::MuscleInput,
    ) -> Result<muscle::MuscleOutput, muscle::ModelError> {
        Ok(muscle::MuscleOutput {
            force_n: Some(1.0),
            activation: 0.0,
        })
    }
    fn step(
        &mut self,
        input: &muscle::MuscleInput,
        _: f64,
    ) -> Result<muscle::MuscleOutput, muscle::ModelError> {
        // Pulls until 5 ms, then pushes.
        let force = if input.time_s < 5e-3 - 1e-12 {
            1.0
        } else {
            -1.0
        };
        Ok(muscle::MuscleOutput {
            force_n: Some(force),
            activation: 0.0,
        })
    }
    fn state_names(&self) -> &'static [&'static str] {
        &[]
    }
    fn state(&self) -> &[f64] {
        &[]
    }
    fn diagnostic_names(&self) -> &'static [&'static str] {
        &[]
    }
    fn diagnostics(&self) -> &[f64] {
        &[]
    }
}

#[test]
fn leaving_the_range_is_counted_per_muscle() {
    let (mut world, mut muscles, _) = arm();
    world.integration_parameters.dt = 1e-3;
    let flexor = muscles.iter().next().unwrap().0;
    let path = muscles[flexor].path().clone();
    let pushing = muscles.insert(MuscleActuator::new(
        "pushing",
        path,
        Box::new(Pushing),
        ControlSource::Constant(Control::Activation(0.0)),
    ));
    for _ in 0..10 {
        muscles.step_world(&mut world).unwrap();
    }
    // 10 rigid steps of 10 sub-steps at t = 0.1 ms ... 10 ms: the pushes are those at 5 ms and
    // later, 51 of them, the first at 5 ms.
    let record = muscles[pushing].validity().expect("the muscle pushed");
    assert_eq!(record.kind, muscle::OutOfRange::NegativeTension);
    assert_eq!(record.steps_outside, 51);
    assert!(
        (record.first_time_s - 5e-3).abs() < 1e-12,
        "{}",
        record.first_time_s
    );
    // The flexor (λ ≈ 1.0, slow) stays in its range.
    assert_eq!(muscles[flexor].validity(), None);
}
