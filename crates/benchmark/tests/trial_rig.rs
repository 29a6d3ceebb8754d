//! A benchmark trial run on the one-muscle rig (1 ms rigid steps, the muscle sub-stepped)
//! gives the force of the reference stepping (`musclebench simulate`: the model alone at its
//! reference step on the same piecewise-linear input) at every output sample, within 1e-9 of
//! the trial's peak force; and the VEXAT 9 mm at 9 mm/s stretch lands on the values an
//! independent reproduction of the paper reports (protocols.md §6.2).

use benchmark::profile::{ModelProfile, ReferenceLength, Variant};
use benchmark::trial::{ProjectPaths, RigidStep, Schedule, TrialRecord, TrialSpec, run_trial};
use muscle::params::ParameterFile;
use muscle::stepping::{ReferenceStepping, Trajectory};
use muscle::{ModelId, ModelOptions, build_model};

/// HL2002, 9 mm at 9 mm/s (protocols.md §3.1–3.2), as the decks define it.
fn stretch_9mm_9mmps(kind: ModelId) -> TrialSpec {
    let profile = ModelProfile::of(kind).unwrap();
    let l0 = profile.reference_path_length(ReferenceLength::Hl2002);
    TrialSpec {
        id: "ramp_9mm_9mmps".into(),
        profile,
        variant: Variant::Hl2002,
        path_length_m: Schedule::new(
            vec![0.0, 2.38, 3.38, 13.38],
            vec![l0, l0, l0 + 0.009, l0 + 0.009],
        ),
        control: Schedule::new(
            vec![0.0, 0.949, 0.95, 8.38, 8.381, 13.38],
            vec![0.0, 0.0, 1.0, 1.0, 0.0, 0.0],
        ),
        duration_s: 13.38,
        output_interval_s: 0.01,
        rigid_step: RigidStep::Coarse(0.001),
    }
}

/// The model alone at its reference step on the trial's input, sampled at the output interval.
fn reference_forces(spec: &TrialSpec) -> Vec<(f64, f64)> {
    let file = ParameterFile::load(spec.profile.parameter_file(spec.variant)).unwrap();
    let mut model = build_model(spec.model(), &file, &ModelOptions::default()).unwrap();
    // One time grid holding both schedules' breakpoints.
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

fn assert_matches_reference(record: &TrialRecord, reference: &[(f64, f64)]) {
    assert_eq!(record.len(), reference.len());
    let peak = reference.iter().map(|r| r.1).fold(0.0, f64::max);
    for (i, (t, f)) in reference.iter().enumerate() {
        assert!(
            (record.time_s[i] - t).abs() < 1e-9,
            "sample {i}: {} vs {t}",
            record.time_s[i]
        );
        assert!(
            (record.force_n[i] - f).abs() <= 1e-9 * peak,
            "t = {t}: rig {} N, reference {f} N (peak {peak} N)",
            record.force_n[i]
        );
    }
}

#[test]
fn every_model_on_the_rig_matches_its_reference_stepping() {
    let paths = ProjectPaths::of_this_workspace();
    for kind in ModelId::BUILTIN {
        let spec = stretch_9mm_9mmps(kind);
        let record = run_trial(&spec, &paths).unwrap();
        assert_matches_reference(&record, &reference_forces(&spec));
        // CE length and velocity are read for every sample after the start.
        assert!(
            record.ce_length_norm[10..]
                .iter()
                .all(|l| l.is_finite() && *l > 0.5 && *l < 1.5)
        );
    }
}

#[test]
fn vexat_9mm_stretch_reproduces_the_fitted_end_of_ramp_force_and_the_peak() {
    let record = run_trial(
        &stretch_9mm_9mmps(ModelId::VEXAT),
        &ProjectPaths::of_this_workspace(),
    )
    .unwrap();
    // protocols.md §6.2: 36.59 N at 3.37 s (the fitted value), 36.75 N maximum.
    let i = record
        .time_s
        .iter()
        .position(|t| (t - 3.37).abs() < 1e-6)
        .unwrap();
    assert!(
        (record.force_n[i] - 36.59).abs() < 0.005 * 36.59,
        "{} N at 3.37 s",
        record.force_n[i]
    );
    let peak = record.force_n.iter().copied().fold(0.0, f64::max);
    assert!((peak - 36.75).abs() < 0.005 * 36.75, "peak {peak} N");
}
