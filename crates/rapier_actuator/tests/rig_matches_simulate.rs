//! A one-muscle rig (a fixed ground and a kinematically driven carriage, the muscle between
//! them) stepped through `MuscleSet` at a 1 ms rigid step gives the force of the reference
//! stepping (`musclebench simulate`) at every rigid step, for every model.

use muscle::params::ParameterFile;
use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};
use muscle::{ModelId, ModelOptions, build_model};
use rapier_actuator::convert::PoseF64;
use rapier_actuator::{
    BodyMotion, ControlSource, KinematicHint, MuscleActuator, MusclePath, MuscleSet, PathPoint,
};
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::prelude::*;

/// The HL2002 9 mm at 9 mm/s active stretch (protocols.md §3.1–3.2) with the model's own
/// initial path length and control kind, as in `examples/inputs/`.
fn stretch_trial(initial_length_m: f64, kind: ControlKind) -> Trajectory {
    let time = vec![0.0, 0.949, 0.95, 2.38, 3.38, 8.38, 8.381, 13.38];
    let control = vec![0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0];
    let length = time
        .iter()
        .map(|&t| {
            if t <= 2.38 {
                initial_length_m
            } else {
                initial_length_m + 0.009
            }
        })
        .collect();
    Trajectory::new(time, length, control, kind).unwrap()
}

fn rig_against_reference(kind: ModelId, control_kind: ControlKind) {
    let file = ParameterFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/catsoleus/hl2002.toml"
    ))
    .unwrap();
    let options = ModelOptions::default();
    let mut reference_model = build_model(kind, &file, &options).unwrap();
    // The initial path length each model uses in the benchmark is in its table.
    let initial_length = initial_path_length(&file, kind);
    let trial = stretch_trial(initial_length, control_kind);

    // Reference: the model's own step, a record every 1 ms.
    let model_dt = reference_model.reference_time_step_s();
    let every = (1e-3 / model_dt).round() as usize;
    let mut reference = Vec::new();
    ReferenceStepping::new(model_dt, every)
        .unwrap()
        .run(reference_model.as_mut(), &trial, |r| {
            reference.push(r.force_n)
        })
        .unwrap();

    // The rig: ground at the origin with the muscle's origin at x = -L0; the carriage's frame
    // sits at the muscle's insertion and moves by L(t) - L0 along x (small coordinates keep
    // Rapier's f32 poses fine; the driver gives the exact f64 motion as hints).
    let mut bodies = RigidBodySet::new();
    let colliders = ColliderSet::new();
    let ground = bodies.insert(RigidBodyBuilder::fixed());
    let carriage = bodies.insert(RigidBodyBuilder::kinematic_position_based());
    let path = MusclePath::new(
        "soleus",
        vec![
            PathPoint {
                body: ground,
                local_m: DVec3::new(-initial_length, 0.0, 0.0),
            },
            PathPoint {
                body: carriage,
                local_m: DVec3::ZERO,
            },
        ],
        &bodies,
    )
    .unwrap();
    let times = vec![0.0, 0.949, 0.95, 8.38, 8.381, 13.38];
    let values = vec![0.0, 0.0, 1.0, 1.0, 0.0, 0.0];
    let schedule = rapier_actuator::Waveform::PiecewiseLinear(
        muscle::curves::LinearCurve::new(times, values).unwrap(),
    );
    let mut muscles = MuscleSet::new();
    let h = muscles.insert(MuscleActuator::new(
        "soleus",
        path,
        build_model(kind, &file, &options).unwrap(),
        ControlSource::Waveform {
            kind: control_kind,
            waveform: schedule,
        },
    ));
    let rigid_dt = 1e-3;
    let displacement = |t: f64| trial.path_length_m(t) - initial_length;
    let steps = reference.len() - 1;
    let mut peak: f64 = 0.0;
    let mut worst: f64 = 0.0;
    for n in 0..steps {
        let t = n as f64 * rigid_dt;
        let t_next = (n + 1) as f64 * rigid_dt;
        let now = PoseF64::from_translation(DVec3::new(displacement(t), 0.0, 0.0));
        let next = PoseF64::from_translation(DVec3::new(displacement(t_next), 0.0, 0.0));
        let velocity = DVec3::new(
            (displacement(t_next) - displacement(t)) / rigid_dt,
            0.0,
            0.0,
        );
        bodies[carriage].set_next_kinematic_position(next.to_rapier());
        muscles.set_kinematic_hint(
            carriage,
            KinematicHint {
                now: BodyMotion::exact(now, velocity, DVec3::ZERO),
                next_pose: Some(next),
            },
        );
        muscles.step(&mut bodies, &colliders, rigid_dt).unwrap();
        let rig_force = muscles
            .get(h)
            .unwrap()
            .last_output()
            .unwrap()
            .force_n
            .unwrap_or(0.0);
        let reference_force = reference[n + 1].unwrap_or(0.0);
        peak = peak.max(reference_force.abs());
        worst = worst.max((rig_force - reference_force).abs());
        // Pose the carriage where the driver put it (no rigid solver needed for a kinematic rig).
        bodies[carriage].set_position(next.to_rapier(), false);
    }
    if std::env::var("SHOW_RIG").is_ok() {
        eprintln!("{kind}: worst {worst} N, peak {peak} N");
    }
    assert!(peak > 10.0, "{kind}: the trial contracts ({peak} N)");
    assert!(
        worst <= 1e-3 * peak,
        "{kind}: worst difference {worst} N against a peak of {peak} N"
    );
}

fn initial_path_length(file: &ParameterFile, kind: ModelId) -> f64 {
    let mut table = file.model_table(kind.name()).unwrap();
    table
        .number("initial_path_length_m", muscle::params::Bounds::Positive)
        .unwrap()
}

#[test]
fn mat156_rig_matches_simulate() {
    rig_against_reference(ModelId::MAT156, ControlKind::Excitation);
}

#[test]
fn ehtm_rig_matches_simulate() {
    rig_against_reference(ModelId::EHTM, ControlKind::Excitation);
}

#[test]
fn vexat_rig_matches_simulate() {
    rig_against_reference(ModelId::VEXAT, ControlKind::Activation);
}
