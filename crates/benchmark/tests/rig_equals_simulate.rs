//! Every trial of the benchmark, run through the one-muscle rig (a `rapier_actuator::Scene`
//! with its kinematic driver), gives the force of the model alone under the reference
//! stepping (`musclebench simulate`) on the same length and control history, built here from
//! the trial's definition (its schedules), within 1e-9 of the trial's peak force at every
//! sample: the driver hands every muscle sub-step its exact length, kinks inside a rigid step
//! included (the 3.136 mm/s active-lengthening ramps end 0.1 ms before a sample).

use benchmark::data::DataLocation;
use benchmark::experiment::{Experiment, Scope};
use benchmark::experiments::active_lengthening::ActiveLengthening;
use benchmark::experiments::force_length::ForceLength;
use benchmark::experiments::force_velocity::ForceVelocity;
use benchmark::experiments::impedance::Impedance;
use benchmark::profile::ModelProfile;
use benchmark::trial::{ProjectPaths, TrialSpec, run_trial, workspace_root};
use muscle::params::ParameterFile;
use muscle::stepping::{ReferenceStepping, Trajectory};
use muscle::{ModelId, ModelOptions, build_model};
use rayon::prelude::*;

/// The model alone at the rig's muscle step on the trial's input, sampled at the output
/// interval: the length and control schedules on one time grid holding both schedules'
/// breakpoints (linear between them, as the schedules are), the control resampled where the
/// model's profile says the decks resample it.
fn reference_forces(spec: &TrialSpec) -> Vec<(f64, f64)> {
    let file = ParameterFile::load(spec.profile.parameter_file(spec.variant)).unwrap();
    let mut model = build_model(spec.model(), &file, &ModelOptions::default()).unwrap();
    let mut times: Vec<f64> = spec
        .path_length_m
        .time_s
        .iter()
        .chain(&spec.control.time_s)
        .copied()
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let lengths = times.iter().map(|&t| spec.path_length_m.at(t)).collect();
    let controls = times.iter().map(|&t| spec.control.at(t)).collect();
    let mut trajectory =
        Trajectory::new(times, lengths, controls, spec.profile.control_kind).unwrap();
    if let Some(points) = spec.profile.control_resample_points {
        trajectory = trajectory.with_resampled_control(points);
    }
    let dt = model.reference_time_step_s();
    let every = (spec.output_interval_s / dt).round() as usize;
    let mut forces = Vec::new();
    ReferenceStepping::new(dt, every)
        .unwrap()
        .run(model.as_mut(), &trajectory, |r| {
            forces.push((r.input.time_s, r.force_n.unwrap_or(0.0)))
        })
        .unwrap();
    forces
}

/// The worst difference of a trial against its reference, over its peak force.
fn worst_relative_difference(spec: &TrialSpec, paths: &ProjectPaths) -> f64 {
    let record = run_trial(spec, paths).unwrap();
    let reference = reference_forces(spec);
    assert_eq!(record.len(), reference.len(), "{}", spec.id);
    let peak = reference.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    assert!(peak > 0.0, "{}: the trial has a force", spec.id);
    let mut worst: f64 = 0.0;
    for (i, (t, f)) in reference.iter().enumerate() {
        assert!(
            (record.time_s[i] - t).abs() < 1e-9,
            "{}: sample {i}",
            spec.id
        );
        worst = worst.max((record.force_n[i] - f).abs() / peak);
    }
    worst
}

#[test]
fn every_benchmark_trial_through_the_rig_equals_the_reference_stepping() {
    let paths = ProjectPaths::of_this_workspace();
    let data = DataLocation::locate(None, &workspace_root());
    let impedance = Impedance::new(&data).expect("the impedance perturbations (../shared/data)");
    let experiments: [&dyn Experiment; 4] =
        [&ForceLength, &ForceVelocity, &ActiveLengthening, &impedance];
    let mut plan = Vec::new();
    for experiment in experiments {
        for kind in ModelId::BUILTIN {
            for spec in experiment.trials(&ModelProfile::of(kind).unwrap(), Scope::Full) {
                plan.push(spec);
            }
        }
    }
    assert!(plan.len() >= 252, "{} trials", plan.len());
    // The trials whose ramps end inside a rigid step are among them.
    assert!(
        plan.iter().any(|s| s.id.contains("3mmps")),
        "the 3.136 mm/s ramps"
    );
    let worst: Vec<(String, f64)> = plan
        .par_iter()
        .map(|spec| {
            let id = format!("{} {}", spec.model(), spec.id);
            (id, worst_relative_difference(spec, &paths))
        })
        .collect();
    let failing: Vec<_> = worst.iter().filter(|(_, w)| *w > 1e-9).collect();
    assert!(
        failing.is_empty(),
        "trials beyond 1e-9 of their peak: {failing:?}"
    );
}
