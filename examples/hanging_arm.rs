//! A hanging forearm lifted by a VEXAT muscle across the elbow, recorded to Rerun.
//!
//! `cargo run --release --example hanging_arm`, then open `hanging_arm.rrd` in the Rerun
//! viewer (`pip install rerun-sdk==0.36.3; rerun hanging_arm.rrd`).

use muscle::stepping::ControlKind;
use muscle::{ModelId, ModelOptions, build_model, params::ParameterFile};
use rapier_actuator::record::{RecordView, SceneRecorder};
use rapier_actuator::skeleton::{JointModel, Skeleton};
use rapier_actuator::{ControlSource, MuscleActuator, MusclePath, MuscleSet, PathPoint, Waveform};
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::prelude::*;
use workspace_tests::workspace_dir;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1e-3;
    let skeleton = Skeleton::load(
        &workspace_dir().join("examples/arm/arm.urdf"),
        JointModel::Impulse,
        true,
        &mut world.bodies,
        &mut world.colliders,
        &mut world.impulse_joints,
        &mut world.multibody_joints,
    )?;
    // An elbow flexor: from the front of the upper arm to the front of the forearm.
    let params = ParameterFile::load(workspace_dir().join("models/catsoleus/hl2002.toml"))?;
    let model = build_model(ModelId::VEXAT, &params, &ModelOptions::default())?;
    let path = MusclePath::new(
        "flexor",
        vec![
            PathPoint::fixed(
                skeleton.link("upper_arm").unwrap(),
                DVec3::new(0.012, 0.0, 0.062),
            ),
            PathPoint::fixed(
                skeleton.link("forearm").unwrap(),
                DVec3::new(0.012, 0.0, -0.02),
            ),
        ],
        &world.bodies,
    )?;
    let mut muscles = MuscleSet::new();
    let activation = Waveform::Ramp {
        from: 0.0,
        to: 1.0,
        start_s: 0.3,
        end_s: 0.5,
    };
    muscles.insert(MuscleActuator::new(
        "flexor",
        path,
        model,
        ControlSource::Waveform {
            kind: ControlKind::Activation,
            waveform: activation,
        },
    ));
    let bodies = skeleton.links();
    let recorder = SceneRecorder::to_file(
        "hanging_arm.rrd".as_ref(),
        view(&world, bodies, &muscles, 0),
    )?;
    for step in 1..=1500 {
        muscles.step_world(&mut world)?;
        recorder.record(view(&world, bodies, &muscles, step))?;
    }
    recorder.finish()?;
    let elbow = skeleton.joint("elbow").unwrap();
    let pose = |link: &str| {
        rapier_actuator::convert::pose_to_f64(world.bodies[skeleton.link(link).unwrap()].position())
    };
    let angle = elbow.coordinate(&pose("upper_arm"), &pose("forearm"));
    println!(
        "elbow angle after 1.5 s: {:.1} deg; recording in hanging_arm.rrd",
        angle.to_degrees()
    );
    Ok(())
}

/// What the recording reads after `step` rigid steps of 1 ms.
fn view<'a>(
    world: &'a PhysicsWorld,
    bodies: &'a [(String, RigidBodyHandle)],
    muscles: &'a MuscleSet,
    step: usize,
) -> RecordView<'a> {
    RecordView {
        world,
        bodies,
        muscles,
        time_s: step as f64 * 1e-3,
        step,
    }
}
