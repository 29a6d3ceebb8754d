//! The HL2002 9 mm at 9 mm/s stretch on the one-muscle rig: every model's CE length is read at
//! every sample, and VEXAT lands on the values an independent reproduction of the paper reports
//! (protocols.md §6.2). That every trial's force equals the reference stepping is
//! `rig_equals_simulate.rs`.

use benchmark::profile::{ModelProfile, ReferenceLength, Variant};
use benchmark::trial::{ProjectPaths, RigidStep, Schedule, TrialSpec, run_trial};
use muscle::ModelId;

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

#[test]
fn every_model_reads_its_ce_length_on_the_rig() {
    let paths = ProjectPaths::of_this_workspace();
    for kind in ModelId::BUILTIN {
        let record = run_trial(&stretch_9mm_9mmps(kind), &paths).unwrap();
        // CE length is read for every sample after the start, near l_o on this stretch.
        assert!(
            record.ce_length_norm[10..]
                .iter()
                .all(|l| l.is_finite() && *l > 0.5 && *l < 1.5),
            "{kind}"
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
