//! Tests of the active-lengthening benchmark (`protocols.md` §3): the smoke run, the analyses
//! on constructed inputs with hand-derived answers, and the independent numbers of §6.2.

use benchmark::analysis::samples::nearest_sample;
use benchmark::data::DataLocation;
use benchmark::experiment::{Experiment, Scope};
use benchmark::experiments::active_lengthening::ActiveLengthening;
use benchmark::experiments::active_lengthening::analysis::{
    PhaseWindows, Trace, Window, butterworth_low_pass_2, detect_ramp_onset, filtfilt,
    first_crossing, maximum, window_rmse,
};
use benchmark::experiments::active_lengthening::data::InjuryThresholds;
use benchmark::experiments::active_lengthening::trials::{
    LengtheningTrial, RampTiming, Speed, TrialKind, all_trials,
};
use benchmark::profile::ModelProfile;
use benchmark::runner::{RunOptions, run_benchmark};
use benchmark::trial::{ProjectPaths, TrialRecord, run_trial, workspace_root};
use muscle::ModelId;

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance
}

// ---------------------------------------------------------------------------------------
// Trials
// ---------------------------------------------------------------------------------------

#[test]
fn the_trial_set_has_the_21_trials_of_section_3_1_with_unique_ids() {
    let trials = all_trials();
    assert_eq!(trials.len(), 21);
    let mut ids: Vec<String> = trials.iter().map(LengtheningTrial::id).collect();
    for id in [
        "ramp_9mm_9mmps",
        "ramp_3mm_3mmps",
        "isometric_9mm_3mmps",
        "passive_9mm_9mmps",
        "injury_52mm_9mmps",
        "injury_passive_52mm_27mmps",
    ] {
        assert!(ids.iter().any(|i| i == id), "missing {id}");
    }
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), 21);
}

#[test]
fn ramp_timing_matches_the_table_of_section_3_1() {
    // (kind, speed, t_s, t_e) from the table of protocols.md §3.1.
    let table = [
        (
            TrialKind::ActiveRamp { stretch_mm: 6.0 },
            Speed::Slow,
            3.33663,
            5.24990,
        ),
        (
            TrialKind::ActiveRamp { stretch_mm: 3.0 },
            Speed::Slow,
            4.29327,
            5.24990,
        ),
        (
            TrialKind::ActiveRamp { stretch_mm: 6.0 },
            Speed::Medium,
            2.71333,
            3.38000,
        ),
        (
            TrialKind::ActiveRamp { stretch_mm: 3.0 },
            Speed::Fast,
            2.60222,
            2.71333,
        ),
        (TrialKind::PassiveRamp, Speed::Slow, 2.38, 5.38),
        (TrialKind::Isometric, Speed::Slow, 2.38, 5.38),
        (TrialKind::Injury, Speed::Slow, 2.38, 19.71333),
        (TrialKind::Injury, Speed::Medium, 2.38, 8.15778),
        (TrialKind::PassiveInjury, Speed::Fast, 2.38, 4.30593),
    ];
    for (kind, speed, start, end) in table {
        let trial = LengtheningTrial::new(kind, speed);
        assert!(close(trial.timing.start_s, start, 6e-6), "{}", trial.id());
        assert!(close(trial.timing.end_s, end, 6e-6), "{}", trial.id());
        assert!(close(trial.timing.duration_s(), end + 10.0, 6e-6));
    }
    // The 6 mm ramp at 9 mm/s: +3 mm until t_s, +9 mm from t_e; stimulation 0.95 .. t_e + 5 s.
    let trial = LengtheningTrial::new(TrialKind::ActiveRamp { stretch_mm: 6.0 }, Speed::Medium);
    let path = trial.path_length(0.08);
    assert!(close(path.at(1.0), 0.083, 1e-12));
    assert!(close(path.at(20.0), 0.089, 1e-12));
    let control = trial.control();
    assert_eq!(control.at(0.949), 0.0);
    assert_eq!(control.at(0.95), 1.0);
    assert_eq!(control.at(8.379), 1.0);
    assert_eq!(control.at(8.3815), 0.0);
    assert!(close(*control.time_s.last().expect("points"), 13.38, 1e-9));
}

// ---------------------------------------------------------------------------------------
// Analyses on constructed inputs
// ---------------------------------------------------------------------------------------

#[test]
fn phase_windows_use_the_simulated_boundaries_and_the_shorter_record() {
    // 9 mm at 9 mm/s: t_s = 2.38, t_e = 3.38; simulation ends at 13.38 s, data at 13.49 s.
    let timing = RampTiming::new(9.0, 9.0, 9.0);
    let w = PhaseWindows::new(&timing, 13.38, 13.49);
    assert!(close(w.ramp.start_s, 2.38, 1e-12) && close(w.ramp.end_s, 3.38, 1e-12));
    assert!(close(w.hold.start_s, 3.38, 1e-12) && close(w.hold.end_s, 8.38, 1e-12));
    assert!(close(w.deactivated.start_s, 8.38, 1e-12));
    assert!(close(w.deactivated.end_s, 0.99 * 13.38, 1e-12));
    // 3 mm/s: the data (14.99 s) end before the simulation (15.2499 s).
    let slow = RampTiming::new(9.0, 9.0, 3.136);
    assert!(close(
        PhaseWindows::new(&slow, 15.2499, 14.99).deactivated.end_s,
        0.99 * 14.99,
        1e-12
    ));
}

#[test]
fn window_rmse_samples_100_evenly_spaced_times_of_linearly_interpolated_traces() {
    // Model 0, experiment f = t, both given at two points only (interpolation is exact).
    // On [a, b] at t_i = a + (b − a) i/99: mean(i/99) = 1/2, mean((i/99)²) = 199/594, so
    // RMSE² = a² + a (b − a) + (b − a)² · 199/594.
    let model = Trace {
        time_s: &[0.0, 20.0],
        value: &[0.0, 0.0],
    };
    let experiment = Trace {
        time_s: &[0.0, 20.0],
        value: &[0.0, 20.0],
    };
    for (a, b) in [(0.0_f64, 1.0_f64), (2.38, 3.38), (8.38, 13.2462)] {
        let expected = (a * a + a * (b - a) + (b - a) * (b - a) * 199.0 / 594.0).sqrt();
        let rmse = window_rmse(
            model,
            experiment,
            Window {
                start_s: a,
                end_s: b,
            },
            "test",
        )
        .expect("inside both traces");
        assert!(
            close(rmse, expected, 1e-12),
            "[{a}, {b}]: {rmse} vs {expected}"
        );
    }
    // [0, 1]: sqrt(199/594) = 0.5788064...
    let rmse = window_rmse(
        model,
        experiment,
        Window {
            start_s: 0.0,
            end_s: 1.0,
        },
        "test",
    )
    .expect("inside");
    assert!(close(rmse, 0.578_806_4, 1e-6));
    // A window leaving the experimental trace is an error, not a silent extrapolation.
    let short = Trace {
        time_s: &[0.0, 5.0],
        value: &[0.0, 5.0],
    };
    assert!(
        window_rmse(
            model,
            short,
            Window {
                start_s: 4.0,
                end_s: 6.0
            },
            "test"
        )
        .is_err()
    );
}

#[test]
fn the_three_phase_rmse_of_a_constant_offset_is_the_offset_in_every_phase() {
    // A model record sampled at 0.01 s and an "experiment" 2 N above it: every phase 2 N.
    let trial = LengtheningTrial::new(TrialKind::ActiveRamp { stretch_mm: 9.0 }, Speed::Medium);
    let time_s: Vec<f64> = (0..=1338).map(|i| i as f64 * 0.01).collect();
    let force_n: Vec<f64> = time_s
        .iter()
        .map(|t| (t * 1.7).sin() * 10.0 + 20.0)
        .collect();
    let record = TrialRecord {
        time_s: time_s.clone(),
        force_n: force_n.clone(),
        ..TrialRecord::default()
    };
    let experiment = benchmark::experiments::active_lengthening::data::ExperimentalTrace {
        time_s: time_s.clone(),
        force_n: force_n.iter().map(|f| f + 2.0).collect(),
        length_mm: vec![0.0; time_s.len()],
    };
    let rmse = benchmark::experiments::active_lengthening::metrics::phase_rmse(
        &trial,
        &record,
        &experiment,
        "test",
    )
    .expect("inside");
    for value in [rmse.ramp_n, rmse.hold_n, rmse.deactivated_n] {
        assert!(close(value, 2.0, 1e-9), "{value}");
    }
}

#[test]
fn the_first_crossing_is_the_first_sample_at_or_above_the_threshold() {
    // f/f_o = 0, 0.5, 2.5, 3.0, 4.0, 3.5 with f_o = 20 N.
    let time_s = [0.0, 0.01, 0.02, 0.03, 0.04, 0.05];
    let force_n = [0.0, 10.0, 50.0, 60.0, 80.0, 70.0];
    let length = [1.0, 1.1, 1.2, 1.3, 1.4, 1.5];
    let at = |threshold| first_crossing(&time_s, &force_n, &length, 20.0, threshold);
    let mild = at(InjuryThresholds::ACTIVE.mild_fo).expect("crossed");
    assert_eq!(
        (mild.index, mild.time_s, mild.force_n, mild.length_norm),
        (2, 0.02, 50.0, 1.2)
    );
    // 3.0 < 3.069: major and rupture are both first reached at 4.0 f_o.
    assert_eq!(
        at(InjuryThresholds::ACTIVE.major_fo).map(|c| c.index),
        Some(4)
    );
    assert_eq!(
        at(InjuryThresholds::ACTIVE.rupture_fo).map(|c| c.index),
        Some(4)
    );
    // Equality counts as a crossing; a threshold above the maximum is never crossed.
    assert_eq!(at(3.0).map(|c| c.index), Some(3));
    assert_eq!(at(4.01), None);
}

#[test]
fn nearest_sample_and_maximum_follow_the_sample_rules() {
    let time_s = [0.0, 0.01, 0.02, 0.03];
    assert_eq!(nearest_sample(&time_s, 0.014), Some(1));
    assert_eq!(nearest_sample(&time_s, 0.016), Some(2));
    assert_eq!(nearest_sample(&time_s, 5.0), Some(3));
    assert_eq!(maximum(&[1.0, f64::NAN, 3.0, 3.0, 2.0]), Some((2, 3.0)));
}

#[test]
fn the_butterworth_filter_is_matlabs_butter_2_0p1() {
    // butter(2, 5/50): b = [0.020083 0.040167 0.020083], a = [1 −1.561018 0.641352].
    let (b, a) = butterworth_low_pass_2(5.0, 100.0);
    for (x, y) in b.iter().zip([0.020_083_365, 0.040_166_730, 0.020_083_365]) {
        assert!(close(*x, y, 1e-8), "{b:?}");
    }
    for (x, y) in a.iter().zip([1.0, -1.561_018_076, 0.641_351_538]) {
        assert!(close(*x, y, 1e-8), "{a:?}");
    }
    // Unit DC gain and a start in the steady state: a constant comes out unchanged.
    let constant = vec![3.5; 50];
    for x in filtfilt(&b, &a, &constant).expect("long enough") {
        assert!(close(x, 3.5, 1e-12), "{x}");
    }
    // Zero phase: away from the ends (where the start-up transient decays with the pole
    // radius sqrt(0.6414) = 0.80 per sample) a straight line comes out unchanged.
    let line: Vec<f64> = (0..200).map(|i| 3.0 + 0.5 * i as f64).collect();
    let filtered = filtfilt(&b, &a, &line).expect("long enough");
    for (x, y) in filtered.iter().zip(&line).skip(60).take(80) {
        assert!(close(*x, *y, 1e-6), "{x} vs {y}");
    }
    assert!(filtfilt(&b, &a, &[1.0; 6]).is_none());
}

#[test]
fn the_onset_of_a_constructed_ramp_is_its_kink_moved_back_over_the_force_rise() {
    // Length 0 until sample 300, then +9 mm/s (0.09 mm per sample) to sample 400, held.
    let length_mm: Vec<f64> = (0..1000)
        .map(|i| 0.09 * (i as f64 - 300.0).clamp(0.0, 100.0))
        .collect();
    // A flat force: the onset is the sample of the largest filtered second derivative, at
    // the kink (the zero-phase filters are symmetric about it).
    let flat = vec![20.0; 1000];
    let onset = detect_ramp_onset(&length_mm, &flat).expect("long enough");
    assert!((299..=301).contains(&onset), "{onset}");
    // A force that rises by 0.5 N per sample from sample 290 on: the onset moves back to the
    // first sample of the rise.
    let rising: Vec<f64> = (0..1000)
        .map(|i| 20.0 + 0.5 * (i as f64 - 290.0).clamp(0.0, 200.0))
        .collect();
    assert_eq!(detect_ramp_onset(&length_mm, &rising), Some(290));
}

// ---------------------------------------------------------------------------------------
// The smoke run through the runner
// ---------------------------------------------------------------------------------------

#[test]
fn the_smoke_run_writes_every_required_key_with_finite_model_only_metrics() {
    let out = tempfile::tempdir().expect("temp dir");
    let options = RunOptions {
        models: ModelId::BUILTIN.to_vec(),
        scope: Scope::Smoke,
        threads: 2,
        out_dir: out.path().to_path_buf(),
        data: DataLocation::locate(None, &workspace_root()),
        paths: ProjectPaths::of_this_workspace(),
    };
    assert!(
        options.data.dir().is_some(),
        "../shared/data is required by this test"
    );
    run_benchmark(&[&ActiveLengthening], &options, &|_, _| {}).expect("smoke run");
    let text = std::fs::read_to_string(out.path().join("summary.json")).expect("summary");
    let summary: serde_json::Value = serde_json::from_str(&text).expect("json");
    let experiment = &summary[ActiveLengthening.key()];
    for model in ["mat156", "ehtm", "vexat"] {
        let m = &experiment[model];
        for stretch in [3, 6, 9] {
            for speed in [3, 9, 27] {
                let trial = &m["trials"][format!("{stretch}mm_{speed}mmps")];
                for key in [
                    "peak_force_n",
                    "end_of_ramp_force_n",
                    "rmse_ramp_n",
                    "rmse_hold_n",
                    "rmse_deactivated_n",
                ] {
                    assert!(
                        trial.get(key).is_some(),
                        "{model} {stretch} mm {speed} mm/s: {key}"
                    );
                }
            }
        }
        for speed in [3, 9, 27] {
            let injury = &m["injury_52mm"][format!("{speed}mmps")];
            for key in [
                "mild_length_norm",
                "major_length_norm",
                "rupture_length_norm",
            ] {
                assert!(injury.get(key).is_some(), "{model} {speed}: {key}");
            }
        }
        // The smoke trials: the 27 mm/s 9 mm ramp (with data), passive ramp and injury stretch.
        let ramp = &m["trials"]["9mm_27mmps"];
        for key in [
            "peak_force_n",
            "end_of_ramp_force_n",
            "rmse_ramp_n",
            "rmse_hold_n",
            "rmse_deactivated_n",
            "residual_force_enhancement_n",
        ] {
            assert!(
                ramp[key].as_f64().is_some_and(f64::is_finite),
                "{model}: {key} = {}",
                ramp[key]
            );
        }
        assert!(
            m["passive_9mm"]["27mmps"]["rmse_ramp_n"]
                .as_f64()
                .is_some_and(f64::is_finite)
        );
        let injury = &m["injury_52mm"]["27mmps"];
        for key in ["mild_length_norm", "major_length_norm", "peak_force_fo"] {
            assert!(
                injury[key].as_f64().is_some_and(f64::is_finite),
                "{model}: {key}"
            );
        }
    }
    let report = std::fs::read_to_string(out.path().join("report.md")).expect("report");
    assert!(report.contains("## Active lengthening"));
}

#[test]
fn without_data_the_model_only_metrics_run_and_the_comparisons_are_null_and_listed() {
    let out = tempfile::tempdir().expect("temp dir");
    let options = RunOptions {
        models: vec![ModelId::MAT156],
        scope: Scope::Smoke,
        threads: 2,
        out_dir: out.path().to_path_buf(),
        data: DataLocation::Missing("test without data".to_string()),
        paths: ProjectPaths::of_this_workspace(),
    };
    let result = run_benchmark(&[&ActiveLengthening], &options, &|_, _| {}).expect("smoke run");
    assert!(
        result
            .skipped
            .iter()
            .any(|s| s.contains("three-phase RMSE"))
    );
    let text = std::fs::read_to_string(out.path().join("summary.json")).expect("summary");
    let summary: serde_json::Value = serde_json::from_str(&text).expect("json");
    let m = &summary[ActiveLengthening.key()]["mat156"];
    let ramp = &m["trials"]["9mm_27mmps"];
    assert!(ramp["rmse_ramp_n"].is_null() && ramp["rmse_deactivated_n"].is_null());
    assert!(
        ramp["end_of_ramp_force_n"]
            .as_f64()
            .is_some_and(f64::is_finite)
    );
    // The thresholds are model-only inputs: the crossings are there without data.
    assert!(
        m["injury_52mm"]["27mmps"]["mild_length_norm"]
            .as_f64()
            .is_some_and(f64::is_finite)
    );
    assert!(m["injury_52mm"]["27mmps"]["rupture_length_norm"].is_null());
}

// ---------------------------------------------------------------------------------------
// Independent numbers (protocols.md §6.2 and §6 item 26)
// ---------------------------------------------------------------------------------------

fn run(kind: ModelId, trial: &LengtheningTrial) -> TrialRecord {
    run_trial(
        &trial.spec(&ModelProfile::of(kind).unwrap()),
        &ProjectPaths::of_this_workspace(),
    )
    .expect("trial runs")
}

fn nine_mm_at_nine_mm_per_s() -> LengtheningTrial {
    LengtheningTrial::new(TrialKind::ActiveRamp { stretch_mm: 9.0 }, Speed::Medium)
}

#[test]
fn vexat_9mm_at_9mmps_reproduces_the_fitted_end_of_ramp_force_and_the_maximum() {
    // §6.2: 36.59 N at 3.37 s (the fitted value, the force at the end of the ramp) and a
    // maximum of 36.75 N, each within 0.5 %.
    let trial = nine_mm_at_nine_mm_per_s();
    let record = run(ModelId::VEXAT, &trial);
    let end = nearest_sample(&record.time_s, trial.timing.end_s).expect("samples");
    let end_of_ramp = record.force_n[end];
    let (_, peak) = maximum(&record.force_n).expect("samples");
    assert!(
        close(end_of_ramp, 36.59, 0.005 * 36.59),
        "end of ramp {end_of_ramp} N"
    );
    assert!(close(peak, 36.75, 0.005 * 36.75), "maximum {peak} N");
}

#[test]
fn mat156_and_ehtm_9mm_at_9mmps_peak_at_28_to_29_newtons() {
    let trial = nine_mm_at_nine_mm_per_s();
    for kind in [ModelId::MAT156, ModelId::EHTM] {
        let record = run(kind, &trial);
        let (_, peak) = maximum(&record.force_n).expect("samples");
        assert!((28.0..=29.5).contains(&peak), "{kind}: peak {peak} N");
    }
}

#[test]
fn mat156_52mm_crosses_mild_near_1p75_and_never_reaches_rupture() {
    // §6 item 26: mild at about 1.75, major about 1.96, rupture never (levels off at 3.16 f_o).
    let trial = LengtheningTrial::new(TrialKind::Injury, Speed::Fast);
    let record = run(ModelId::MAT156, &trial);
    let f_o = trial
        .spec(&ModelProfile::of(ModelId::MAT156).unwrap())
        .variant
        .maximum_isometric_force_n();
    let cross = |threshold| {
        first_crossing(
            &record.time_s,
            &record.force_n,
            &record.ce_length_norm,
            f_o,
            threshold,
        )
    };
    let mild = cross(InjuryThresholds::ACTIVE.mild_fo).expect("mild is crossed");
    assert!(
        close(mild.length_norm, 1.75, 0.03),
        "mild at {}",
        mild.length_norm
    );
    let major = cross(InjuryThresholds::ACTIVE.major_fo).expect("major is crossed");
    assert!(
        close(major.length_norm, 1.96, 0.03),
        "major at {}",
        major.length_norm
    );
    assert_eq!(cross(InjuryThresholds::ACTIVE.rupture_fo), None);
}

/// The full benchmark in release: `cargo test --release --test active_lengthening -- --ignored --nocapture`.
#[test]
#[ignore = "the full trial set: run in release"]
fn full_run_prints_the_summary() {
    let out = std::path::PathBuf::from(
        std::env::var("ACTIVE_LENGTHENING_OUT")
            .unwrap_or_else(|_| "/tmp/active_lengthening_full".to_string()),
    );
    let options = RunOptions {
        models: ModelId::BUILTIN.to_vec(),
        scope: Scope::Full,
        threads: std::thread::available_parallelism().map_or(2, |n| n.get()),
        out_dir: out.clone(),
        data: DataLocation::locate(None, &workspace_root()),
        paths: ProjectPaths::of_this_workspace(),
    };
    let start = std::time::Instant::now();
    let result = run_benchmark(&[&ActiveLengthening], &options, &|_, _| {}).expect("full run");
    println!(
        "wall time {:.1} s, {} trials, skipped {:?}",
        start.elapsed().as_secs_f64(),
        result.trials,
        result.skipped
    );
    println!(
        "{}",
        std::fs::read_to_string(out.join("summary.json")).expect("summary")
    );
    println!(
        "{}",
        std::fs::read_to_string(out.join("report.md")).expect("report")
    );
}
