//! Tests of the force-velocity benchmark (`protocols.md` §2): the trial table, the analyses
//! on constructed inputs, the smoke run, and the sub-maximal maximum shortening velocities
//! of the independent reproduction (§6.2).

use std::collections::HashSet;

use benchmark::analysis::hill::HillCurve;
use benchmark::data::DataLocation;
use benchmark::experiment::{Experiment, Scope};
use benchmark::experiments::force_velocity::ForceVelocity;
use benchmark::experiments::force_velocity::analysis::{
    closest_velocity, fit_joyce_rack, fit_model_hill, force_velocity_point,
    isometric_active_force_fo, passive_reference_index, time_series_rmse,
};
use benchmark::experiments::force_velocity::testing_data::ForceVelocityData;
use benchmark::experiments::force_velocity::trials::{Level, RampTrial, isometric_spec, ramp_spec};
use benchmark::profile::{ModelProfile, ReferenceLength, Variant};
use benchmark::runner::{RunOptions, run_benchmark};
use benchmark::trial::{ProjectPaths, TrialRecord, run_trial, workspace_root};
use muscle::ModelId;

const F_O: f64 = 40.568189;

fn data_location() -> DataLocation {
    DataLocation::locate(None, &workspace_root())
}

fn data() -> ForceVelocityData {
    let location = data_location();
    let dir = location
        .dir()
        .unwrap_or_else(|| panic!("the data directory is required: {location:?}"));
    ForceVelocityData::read(dir).expect("the force-velocity data files read")
}

/// A record of 411 samples on the 0.01 s grid with every column zero.
fn blank_record() -> TrialRecord {
    let n = 411;
    TrialRecord {
        time_s: (0..n).map(|i| i as f64 / 100.0).collect(),
        path_length_m: vec![0.07; n],
        path_velocity_m_per_s: vec![0.0; n],
        activation: vec![0.0; n],
        force_n: vec![0.0; n],
        ce_length_norm: vec![0.75; n],
        ce_velocity_norm: vec![0.0; n],
    }
}

#[test]
fn the_trial_table_has_every_ramp_at_both_levels() {
    let profile = ModelProfile::of(ModelId::VEXAT).unwrap();
    let full = ForceVelocity.trials(&profile, Scope::Full);
    assert_eq!(full.len(), 30);
    let ids: HashSet<&str> = full.iter().map(|t| t.id.as_str()).collect();
    assert_eq!(ids.len(), 30);
    assert!(ids.contains("ramp_00") && ids.contains("ramp_27"));
    assert!(ids.contains("isometric_max") && ids.contains("isometric_sub_max"));

    // Ramp 00: +4 mm to l_R* between 1.52384 and 3.09247 s, −2.550 mm/s (§2.1).
    let reference = profile.reference_path_length(ReferenceLength::Hl1997);
    let ramp = ramp_spec(&profile, RampTrial(0));
    assert!((ramp.path_length_m.at(1.0) - (reference + 0.004)).abs() < 1e-12);
    assert!((ramp.path_length_m.at(3.5) - reference).abs() < 1e-12);
    assert!((RampTrial(0).ramp().velocity_mm_per_s() + 2.550).abs() < 1e-3);
    assert!((RampTrial(13).ramp().velocity_mm_per_s() - 86.086).abs() < 1e-3);
    // Trial 21 is ramp 07 at the sub-maximal level.
    let sub = ramp_spec(&profile, RampTrial(21));
    assert!((sub.control.at(2.0) - 0.215565).abs() < 1e-12);
    assert!((sub.path_length_m.at(0.5) - (reference - 0.004)).abs() < 1e-12);
    assert_eq!(sub.control.at(0.341), 0.0);
    assert_eq!(*sub.control.time_s.last().expect("points"), 4.1);
    let iso = isometric_spec(&ModelProfile::of(ModelId::EHTM).unwrap(), Level::Submaximal);
    assert!((iso.control.at(1.0) - 0.120740).abs() < 1e-12);
    assert_eq!(iso.variant, Variant::Hl1997);

    let smoke = ForceVelocity.trials(&profile, Scope::Smoke);
    assert!(smoke.len() < full.len());
}

#[test]
fn the_point_is_read_at_the_last_moving_sample_against_the_passive_reference() {
    let mut ramp = blank_record();
    // Moving from sample 150 to 160 (t = 1.50 … 1.60 s); a velocity of exactly 1e-6 m/s at
    // sample 161 does not count as moving.
    for i in 150..=160 {
        ramp.path_velocity_m_per_s[i] = -0.004;
        ramp.ce_velocity_norm[i] = -0.1;
        ramp.force_n[i] = 30.0;
    }
    ramp.path_velocity_m_per_s[161] = 1e-6;
    ramp.ce_velocity_norm[160] = -0.3;
    ramp.force_n[160] = 20.0;
    let mut isometric = blank_record();
    // i_on (1-based) = 36 (t = 0.35 s), passive sample round(18) → 0-based 17, t = 0.17 s.
    isometric.force_n[16] = 1.0;
    isometric.force_n[17] = 2.0;
    isometric.force_n[18] = 3.0;
    assert_eq!(passive_reference_index(&isometric.time_s), Some(17));

    let point = force_velocity_point(&ramp, &isometric, F_O).expect("a point");
    assert_eq!(point.time_s, 1.6);
    assert_eq!(point.velocity_norm, -0.3);
    assert!((point.force_fo - (20.0 - 2.0) / F_O).abs() < 1e-15);
    assert_eq!(point.path_velocity_m_per_s, -0.004);

    // f_iso: last sample minus the first sample after 0.1 s (index 11, t = 0.11 s).
    isometric.force_n[10] = 0.5;
    isometric.force_n[11] = 1.5;
    isometric.force_n[410] = 9.5;
    let f_iso = isometric_active_force_fo(&isometric, F_O).expect("f_iso");
    assert!((f_iso - 8.0 / F_O).abs() < 1e-15);

    // A path that never moves has no point.
    assert!(force_velocity_point(&blank_record(), &isometric, F_O).is_err());
}

#[test]
fn the_time_series_windows_include_the_ramp_ends_and_extrapolate_the_trace() {
    let mut record = blank_record();
    // The trace is 0.1·t, digitised to 2 s only (extrapolated beyond); the model is the trace
    // plus 10 before the ramp, 0.3 during 1.50 ≤ t ≤ 1.60 and 0.5 after.
    let trace = [(2.0, 0.2), (0.0, 0.0)];
    for (i, t) in record.time_s.clone().into_iter().enumerate() {
        let offset = if t < 1.5 {
            10.0
        } else if t <= 1.6 {
            0.3
        } else {
            0.5
        };
        record.force_n[i] = F_O * (0.1 * t + offset);
    }
    let rmse = time_series_rmse(&record, F_O, &trace, 1.5, 1.6).expect("rmse");
    assert!((rmse.ramp_fo.expect("ramp") - 0.3).abs() < 1e-12);
    assert!((rmse.post_ramp_fo.expect("post") - 0.5).abs() < 1e-12);

    // The experimental curve of the closest ramp velocity: −9.782 mm/s picks c03 (−9.5545).
    let velocities = [-2.5799, -5.0198, -9.5545, -15.1446, 2.5167];
    assert_eq!(closest_velocity(&velocities, -9.782), Some(2));
    assert_eq!(closest_velocity(&[], 1.0), None);
}

#[test]
fn the_model_hill_fit_recovers_a_known_hyperbola() {
    let truth = HillCurve {
        isometric_force: 0.18,
        half_velocity_force_ratio: 0.25,
        max_shortening_velocity: -0.55,
    };
    let points: Vec<(f64, f64)> = [-0.02, -0.05, -0.1, -0.2, -0.3, -0.4, -0.5]
        .iter()
        .map(|v| (*v, truth.force(*v)))
        .collect();
    let fit = fit_model_hill(&points, truth.isometric_force).expect("fit");
    assert!((fit.curve.max_shortening_velocity + 0.55).abs() < 1e-6);
    assert!((fit.curve.half_velocity_force_ratio - 0.25).abs() < 1e-6);
}

/// Joyce & Rack (1969): 35/s Hill v_max 186.42 mm/s, 4/s : 35/s ratio 0.4959 (§2.4, §2.6).
#[test]
fn the_joyce_rack_hill_fits_give_the_published_maximum_velocities() {
    let data = data();
    let fits =
        fit_joyce_rack(&data.joyce_rack_raw.rate_35, &data.joyce_rack_raw.rate_4).expect("fits");
    let vmax_35 = fits.rate_35.max_shortening_velocity;
    assert!(
        (vmax_35 + 186.42).abs() < 0.005 * 186.42,
        "35/s v_max {vmax_35}"
    );
    assert!(
        (fits.submax_vmax_fraction() + 0.4959).abs() < 0.005 * 0.4959,
        "ratio {}",
        fits.submax_vmax_fraction()
    );
}

#[test]
fn the_smoke_run_writes_the_summary_with_the_required_keys() {
    let out = tempfile::tempdir().expect("temporary directory");
    let location = data_location();
    assert!(
        location.dir().is_some(),
        "the data directory is required: {location:?}"
    );
    let options = RunOptions {
        models: ModelId::BUILTIN.to_vec(),
        scope: Scope::Smoke,
        threads: 2,
        out_dir: out.path().to_path_buf(),
        data: location,
        paths: ProjectPaths::of_this_workspace(),
    };
    run_benchmark(&[&ForceVelocity], &options, &|_, _| {}).expect("the smoke run");
    let text = std::fs::read_to_string(out.path().join("summary.json")).expect("summary.json");
    let summary: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let finite = |v: &serde_json::Value, what: &str| {
        let x = v
            .as_f64()
            .unwrap_or_else(|| panic!("{what} is not a number: {v}"));
        assert!(x.is_finite(), "{what} = {x}");
        x
    };
    for model in ["mat156", "ehtm", "vexat"] {
        let entry = &summary["force_velocity"][model];
        let vmax = finite(&entry["submax_vmax_fraction"], "submax_vmax_fraction");
        assert!(vmax < 0.0, "{model}: {vmax}");
        finite(&entry["submax_vmax_difference_to_jr1969"], "difference");
        finite(&entry["fv_rmse_concentric_fo"], "fv_rmse_concentric_fo");
        finite(&entry["fv_rmse_eccentric_fo"], "fv_rmse_eccentric_fo");
        finite(
            &entry["submax_eccentric_slope_fo_per_vmax"],
            "submax_eccentric_slope_fo_per_vmax",
        );
        for trial in ["ramp_04", "ramp_11"] {
            let series = &entry["timeseries"][trial];
            finite(&series["rmse_ramp_fo"], "rmse_ramp_fo");
            finite(&series["rmse_post_ramp_fo"], "rmse_post_ramp_fo");
        }
        for key in ["points_max", "points_submax"] {
            let points = entry[key]
                .as_array()
                .unwrap_or_else(|| panic!("{key} is a list"));
            assert!(!points.is_empty(), "{model} {key}");
            for point in points {
                finite(&point["velocity_norm"], "velocity_norm");
                finite(&point["force_fo"], "force_fo");
            }
        }
    }
    let report = std::fs::read_to_string(out.path().join("report.md")).expect("report.md");
    assert!(report.contains("## Force-velocity"));
}

#[test]
fn without_data_the_model_metrics_remain_and_the_comparisons_are_null() {
    let out = tempfile::tempdir().expect("temporary directory");
    let options = RunOptions {
        models: vec![ModelId::EHTM],
        scope: Scope::Smoke,
        threads: 2,
        out_dir: out.path().to_path_buf(),
        data: DataLocation::Missing("no data in this test".to_string()),
        paths: ProjectPaths::of_this_workspace(),
    };
    let run = run_benchmark(&[&ForceVelocity], &options, &|_, _| {}).expect("the smoke run");
    assert!(run.skipped.iter().any(|s| s.contains("time-series RMSE")));
    let text = std::fs::read_to_string(out.path().join("summary.json")).expect("summary.json");
    let summary: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let entry = &summary["force_velocity"]["ehtm"];
    assert!(
        entry["submax_vmax_fraction"]
            .as_f64()
            .is_some_and(f64::is_finite)
    );
    assert!(entry["fv_rmse_concentric_fo"].is_null());
    assert!(entry["fv_rmse_eccentric_fo"].is_null());
    assert!(entry["timeseries"]["ramp_04"]["rmse_ramp_fo"].is_null());
    assert!(
        entry["timeseries"]["ramp_04"]["residual_force_change_fo"]
            .as_f64()
            .is_some()
    );
    let report = std::fs::read_to_string(out.path().join("report.md")).expect("report.md");
    assert!(report.contains("No experimental data directory"));
}

/// The sub-maximal maximum shortening velocity of `kind` (§2.6) from its 7 sub-maximal
/// shortening ramps (trials 14–20) and `isometric_sub_max`.
fn submaximal_vmax_fraction(kind: ModelId) -> f64 {
    let profile = ModelProfile::of(kind).unwrap();
    let paths = ProjectPaths::of_this_workspace();
    let isometric =
        run_trial(&isometric_spec(&profile, Level::Submaximal), &paths).expect("isometric trial");
    let points: Vec<(f64, f64)> = (14..=20)
        .map(|i| {
            let record = run_trial(&ramp_spec(&profile, RampTrial(i)), &paths).expect("ramp trial");
            let point = force_velocity_point(&record, &isometric, F_O).expect("point");
            (point.velocity_norm, point.force_fo)
        })
        .collect();
    let f_iso = isometric_active_force_fo(&isometric, F_O).expect("f_iso");
    fit_model_hill(&points, f_iso)
        .expect("Hill fit")
        .curve
        .max_shortening_velocity
}

/// §6.2: the independent reproduction got EHTM −0.258 and VEXAT −0.556 `v_max` (paper −0.26,
/// −0.56); ours must be within 5 %.
#[test]
fn the_submaximal_maximum_shortening_velocities_match_the_reproduction() {
    let (ehtm, vexat) = std::thread::scope(|scope| {
        let ehtm = scope.spawn(|| submaximal_vmax_fraction(ModelId::EHTM));
        let vexat = scope.spawn(|| submaximal_vmax_fraction(ModelId::VEXAT));
        (
            ehtm.join().expect("EHTM thread"),
            vexat.join().expect("VEXAT thread"),
        )
    });
    assert!((ehtm + 0.258).abs() < 0.05 * 0.258, "EHTM {ehtm}");
    assert!((vexat + 0.556).abs() < 0.05 * 0.556, "VEXAT {vexat}");
}

/// Runs every trial in release and prints the summary (`--release -- --ignored --nocapture`).
#[test]
#[ignore = "the full benchmark: run in release"]
fn full_run_prints_the_summary() {
    let out = std::env::var_os("FORCE_VELOCITY_OUT")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("force_velocity_full"));
    let options = RunOptions {
        models: ModelId::BUILTIN.to_vec(),
        scope: Scope::Full,
        threads: std::thread::available_parallelism().map_or(2, |n| n.get()),
        out_dir: out.clone(),
        data: data_location(),
        paths: ProjectPaths::of_this_workspace(),
    };
    let start = std::time::Instant::now();
    run_benchmark(&[&ForceVelocity], &options, &|_, _| {}).expect("the full run");
    println!(
        "wall time {:.1} s, output {}",
        start.elapsed().as_secs_f64(),
        out.display()
    );
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    println!("{text}");
    println!(
        "{}",
        std::fs::read_to_string(out.join("report.md")).expect("report.md")
    );
}
