//! A one-muscle rig (a fixed ground and a kinematically driven carriage, the muscle between
//! them) stepped through `MuscleSet` at Rapier's `f32` 1 ms rigid step gives the force of the
//! reference stepping (`musclebench simulate`) at every rigid step, for every model, to 1e-9 of
//! the peak: the driver hands every sub-step its exact length.

use muscle::params::ParameterFile;
use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};
use muscle::{ModelId, ModelOptions, build_model};
use rapier_actuator::convert::PoseF64;
use rapier_actuator::{
    BodyMotion, ControlSource, MuscleActuator, MusclePath, MuscleSet, PathPoint,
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

fn rig_against_reference(kind: ModelId, control_kind: ControlKind, rigid_dt: f32) {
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

    // Reference: the sub-step the set takes, by the rule of `SubStepping::Nearest` worked out
    // here by hand: the reference step where the f32 rigid step is a whole multiple of it (to
    // 1e-6), else the rigid step over ceil(dt/h); a record every rigid step.
    let h = reference_model.reference_time_step_s();
    let dt = f64::from(rigid_dt);
    let ratio = dt / h;
    let (model_dt, every) = if (ratio - ratio.round()).abs() <= 1e-6 * ratio.round() {
        (h, ratio.round() as usize)
    } else {
        (dt / ratio.ceil(), ratio.ceil() as usize)
    };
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
            PathPoint::fixed(ground, DVec3::new(-initial_length, 0.0, 0.0)),
            PathPoint::fixed(carriage, DVec3::ZERO),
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
    // The driver: the carriage's exact f64 motion, from the trial's own length history.
    let history = trial.clone();
    muscles.drive(carriage, move |t| {
        let displacement = |t: f64| history.path_length_m(t) - initial_length;
        let h = 1e-7;
        let velocity = (displacement(t + h) - displacement(t - h)) / (2.0 * h);
        BodyMotion::exact(
            PoseF64::from_translation(DVec3::new(displacement(t), 0.0, 0.0)),
            DVec3::new(velocity, 0.0, 0.0),
            DVec3::ZERO,
        )
    });
    let steps = reference.len() - 1;
    let mut peak: f64 = 0.0;
    let mut worst: f64 = 0.0;
    for n in 0..steps {
        // A kinematic rig needs no rigid solver between the two calls.
        muscles
            .begin_step(&mut bodies, &colliders, rigid_dt)
            .unwrap();
        muscles.end_step(&mut bodies);
        let rig_force = muscles[h].last_output().unwrap().force_n.unwrap_or(0.0);
        let reference_force = reference[n + 1].unwrap_or(0.0);
        peak = peak.max(reference_force.abs());
        worst = worst.max((rig_force - reference_force).abs());
    }
    if std::env::var("SHOW_RIG").is_ok() {
        eprintln!("{kind} at {rigid_dt} s: worst {worst} N, peak {peak} N");
    }
    assert!(peak > 10.0, "{kind}: the trial contracts ({peak} N)");
    assert!(
        worst <= 1e-9 * peak,
        "{kind}: worst difference {worst} N against a peak of {peak} N"
    );
}

fn initial_path_length(file: &ParameterFile, kind: ModelId) -> f64 {
    let mut table = file.model_table(kind.name()).unwrap();
    table
        .number("initial_path_length_m", muscle::params::Bounds::Positive)
        .unwrap()
}

/// Rapier's default step (1/60 s as an f32), its f32 1 ms (20 reference steps of the EHTM
/// and VEXAT, 10 of MAT_156) and 1.23 ms (a step that is no whole multiple).
const RIGID_STEPS: [f32; 3] = [1.0 / 60.0, 1e-3, 1.23e-3];

#[test]
fn mat156_rig_matches_simulate() {
    for dt in RIGID_STEPS {
        rig_against_reference(ModelId::MAT156, ControlKind::Excitation, dt);
    }
}

#[test]
fn ehtm_rig_matches_simulate() {
    for dt in RIGID_STEPS {
        rig_against_reference(ModelId::EHTM, ControlKind::Excitation, dt);
    }
}

#[test]
fn vexat_rig_matches_simulate() {
    for dt in RIGID_STEPS {
        rig_against_reference(ModelId::VEXAT, ControlKind::Activation, dt);
    }
}
