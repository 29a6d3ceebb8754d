//! Cost of the path-actuator coupling.
//!
//! * `bare_step/<model>`: one reference step of the bare model (state and inputs in place);
//! * `substep_in_set/<model>`: one muscle sub-step inside `MuscleSet::step` on the one-muscle
//!   rig (a 1 ms rigid step divided by its number of sub-steps), path kinematics and force
//!   application included;
//! * `skeleton_100_vexat`: one 1 ms rigid step of a 14-body chain with 100 VEXAT muscles at
//!   their reference sub-step (20 each), muscles plus the Rapier step. Faster than real time
//!   means under 1 ms.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use muscle::params::ParameterFile;
use muscle::{Control, ModelId, ModelOptions, MuscleInput, MuscleModel, build_model};
use rapier_actuator::{ControlSource, MuscleActuator, MusclePath, MuscleSet, PathPoint};
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::prelude::*;

fn parameters() -> ParameterFile {
    ParameterFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/catsoleus/hl2002.toml"
    ))
    .expect("the HL2002 parameter file loads")
}

fn model(kind: ModelId) -> Box<dyn MuscleModel> {
    build_model(kind, &parameters(), &ModelOptions::default()).expect("the model builds")
}

fn initial_length(kind: ModelId) -> f64 {
    if kind == ModelId::MAT156 {
        0.0452658
    } else {
        0.0817025
    }
}

fn bare_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("bare_step");
    for kind in ModelId::BUILTIN {
        let mut m = model(kind);
        let dt = m.reference_time_step_s();
        let length = initial_length(kind);
        let input = |k: usize| MuscleInput {
            time_s: k as f64 * dt,
            path_length_m: length,
            path_velocity_m_per_s: 0.0,
            control: Control::Activation(1.0),
        };
        m.initialize(&input(0)).unwrap();
        let mut k = 1;
        group.bench_function(kind.name(), |b| {
            b.iter(|| {
                let out = m.step(black_box(&input(k)), dt).unwrap();
                k += 1;
                out
            })
        });
    }
    group.finish();
}

/// The rig of the benchmark: a fixed ground and a carriage moved back and forth by a
/// velocity-based kinematic driver (5 Hz, ±0.2 mm), so that the path moves and its
/// kinematics are real.
fn rig(kind: ModelId) -> (PhysicsWorld, MuscleSet, RigidBodyHandle) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = 1e-3;
    let ground = world.bodies.insert(RigidBodyBuilder::fixed());
    let length = initial_length(kind);
    let carriage = world.bodies.insert(
        RigidBodyBuilder::kinematic_velocity_based().translation(Vector::new(
            length as f32,
            0.0,
            0.0,
        )),
    );
    let path = MusclePath::new(
        "m",
        vec![
            PathPoint::fixed(ground, DVec3::ZERO),
            PathPoint::fixed(carriage, DVec3::ZERO),
        ],
        &world.bodies,
    )
    .unwrap();
    let mut muscles = MuscleSet::new();
    muscles.insert(MuscleActuator::new(
        "m",
        path,
        model(kind),
        ControlSource::Constant(Control::Activation(1.0)),
    ));
    (world, muscles, carriage)
}

/// Sets the rig carriage's velocity for the step starting after `step` steps of 1 ms.
fn drive(world: &mut PhysicsWorld, carriage: RigidBodyHandle, step: usize) {
    let omega = std::f32::consts::TAU * 5.0;
    let v = 0.0002 * omega * (omega * step as f32 * 1e-3).cos();
    world.bodies[carriage].set_linvel(Vector::new(v, 0.0, 0.0), true);
}

fn substep_in_set(c: &mut Criterion) {
    let mut group = c.benchmark_group("substep_in_set");
    for kind in ModelId::BUILTIN {
        let substeps = (1e-3 / model(kind).reference_time_step_s()).round() as u32;
        group.bench_function(kind.name(), |b| {
            b.iter_custom(|iterations| {
                let mut elapsed = Duration::ZERO;
                let mut done = 0;
                while done < iterations {
                    let (mut world, mut muscles, carriage) = rig(kind);
                    for step in 0..1000.min(iterations - done) {
                        drive(&mut world, carriage, step as usize);
                        let start = Instant::now();
                        muscles
                            .begin_step(&mut world.bodies, &world.colliders, 1e-3)
                            .unwrap();
                        elapsed += start.elapsed();
                        world.step();
                        muscles.end_step(&mut world.bodies);
                        done += 1;
                    }
                }
                elapsed / substeps
            })
        });
    }
    group.finish();
}

/// A chain of 14 capsule links hanging along −z, joined by limited revolute joints about y,
/// with 100 VEXAT muscles: each spans one joint, on alternating sides, at staggered heights.
fn skeleton_with_muscles() -> (PhysicsWorld, MuscleSet) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1e-3;
    let link_length = 0.1_f32;
    let mut links = vec![world.bodies.insert(RigidBodyBuilder::fixed())];
    for i in 1..14 {
        let body = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 0.0, -(i as f32) * link_length))
                .angular_damping(2.0)
                .can_sleep(false),
        );
        world.colliders.insert_with_parent(
            ColliderBuilder::capsule_z(0.04, 0.01).density(1000.0),
            body,
            &mut world.bodies,
        );
        let joint = RevoluteJointBuilder::new(Vector::Y)
            .local_anchor1(Vector::new(0.0, 0.0, -0.05))
            .local_anchor2(Vector::new(0.0, 0.0, 0.05))
            .limits([-0.3, 0.3]);
        world.impulse_joints.insert(links[i - 1], body, joint, true);
        links.push(body);
    }
    let mut muscles = MuscleSet::new();
    for m in 0..100 {
        let joint = m % 13;
        let side = if m % 2 == 0 { 1.0 } else { -1.0 };
        let lateral = 0.005 * ((m / 26) as f64 - 1.5);
        // Origin 3 cm above the joint on the upper link, insertion 4.5 cm below it on the
        // lower one: about 0.08 m, the HL2002 VEXAT muscle's resting path length.
        let path = MusclePath::new(
            &format!("m{m}"),
            vec![
                PathPoint::fixed(links[joint], DVec3::new(0.012 * side, lateral, -0.02)),
                PathPoint::fixed(links[joint + 1], DVec3::new(0.012 * side, lateral, 0.005)),
            ],
            &world.bodies,
        )
        .unwrap();
        muscles.insert(MuscleActuator::new(
            format!("m{m}"),
            path,
            model(ModelId::VEXAT),
            ControlSource::Constant(Control::Activation(0.02)),
        ));
    }
    (world, muscles)
}

fn skeleton_100_vexat(c: &mut Criterion) {
    let mut group = c.benchmark_group("skeleton_100_vexat");
    group.sample_size(20);
    group.bench_function("rigid_step_1ms", |b| {
        b.iter_custom(|iterations| {
            let mut elapsed = Duration::ZERO;
            let mut done = 0;
            while done < iterations {
                let (mut world, mut muscles) = skeleton_with_muscles();
                for _ in 0..500.min(iterations - done) {
                    let start = Instant::now();
                    muscles.step_world(&mut world).unwrap();
                    elapsed += start.elapsed();
                    done += 1;
                }
            }
            elapsed
        })
    });
    group.finish();
}

criterion_group!(benches, bare_step, substep_in_set, skeleton_100_vexat);
criterion_main!(benches);
