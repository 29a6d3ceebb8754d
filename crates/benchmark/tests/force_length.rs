//! The force-length benchmark (protocols.md §1): the smoke run end to end, the analyses on
//! constructed inputs, and the MAT_156 trials at n = 1.0 against values derived by hand from
//! its curve tables (ehtm_mat156.md Part A) and the Rack & Westbury level of protocols.md §0.5.

use benchmark::BenchmarkError;
use benchmark::analysis::samples::first_sample_after;
use benchmark::data::DataLocation;
use benchmark::experiment::{Experiment, ModelRuns, Scope, TrialResult};
use benchmark::experiments::force_length::analysis::{
    LengthBin, SampledCurve, active_point, agreement_range, binned_rmse, peak, residuals,
    rmse_against,
};
use benchmark::experiments::force_length::testing_data::{self, normalise_rode_series};
use benchmark::experiments::force_length::{ForceLength, analyse_model, trial_plan, trial_spec};
use benchmark::profile::{ModelProfile, Variant};
use benchmark::runner::{RunOptions, run_benchmark};
use benchmark::trial::{ProjectPaths, TrialRecord, run_trial, workspace_root};
use muscle::ModelId;

fn close(actual: f64, expected: f64, tolerance: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: {actual} vs {expected} (tolerance {tolerance})"
    );
}

fn data_dir() -> std::path::PathBuf {
    DataLocation::locate(None, &workspace_root())
        .dir()
        .expect("the experimental data (../shared/data) must be present for these tests")
        .to_path_buf()
}

fn run(scope: Scope, out_dir: &std::path::Path) -> serde_json::Value {
    let options = RunOptions {
        models: ModelId::BUILTIN.to_vec(),
        scope,
        threads: 2,
        out_dir: out_dir.to_path_buf(),
        data: DataLocation::locate(None, &workspace_root()),
        paths: ProjectPaths::of_this_workspace(),
    };
    run_benchmark(&[&ForceLength], &options, &|_, _| {}).expect("the benchmark runs");
    let text = std::fs::read_to_string(out_dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

#[test]
fn the_smoke_run_writes_every_key_with_finite_model_only_numbers() {
    data_dir();
    let out = tempfile::tempdir().unwrap();
    let summary = run(Scope::Smoke, out.path());
    for model in ["mat156", "ehtm", "vexat"] {
        let entry = &summary["force_length"][model];
        for key in [
            "isometric_force_at_optimum_fo",
            "submax_peak_length_norm",
            "max_peak_length_norm",
            "passive_force_at_optimum_fo",
            "submax_activation",
            // The data are present, so the comparisons are numbers too.
            "active_rmse_fo",
            "passive_rmse_fo",
            "submax_peak_shift_norm",
        ] {
            let value = entry[key].as_f64();
            assert!(
                value.is_some_and(f64::is_finite),
                "{model}.{key} = {}",
                entry[key]
            );
        }
        assert!(
            entry.get("active_agreement_range_norm").is_some(),
            "{model}: agreement range key"
        );
        assert_eq!(
            entry["active_points"].as_array().map(Vec::len),
            Some(2),
            "{model}"
        );
        assert_eq!(
            entry["submax_points"].as_array().map(Vec::len),
            Some(1),
            "{model}"
        );
        let point = &entry["active_points"][1];
        for key in ["ce_length_norm", "active_force_fo"] {
            assert!(
                point[key].as_f64().is_some_and(f64::is_finite),
                "{model} point {key}"
            );
        }
    }
    let report = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    assert!(report.contains("## Force-length"));
}

#[test]
fn without_data_the_comparisons_are_null_and_listed_as_skipped() {
    let out = tempfile::tempdir().unwrap();
    let options = RunOptions {
        models: vec![ModelId::MAT156],
        scope: Scope::Smoke,
        threads: 2,
        out_dir: out.path().to_path_buf(),
        data: DataLocation::Missing("no data in this test".into()),
        paths: ProjectPaths::of_this_workspace(),
    };
    let result = run_benchmark(&[&ForceLength], &options, &|_, _| {}).unwrap();
    assert_eq!(
        result
            .skipped
            .iter()
            .filter(|s| s.contains("no data in this test"))
            .count(),
        4
    );
    let text = std::fs::read_to_string(out.path().join("summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    let entry = &summary["force_length"]["mat156"];
    for key in [
        "active_rmse_fo",
        "passive_rmse_fo",
        "submax_peak_shift_norm",
        "active_agreement_range_norm",
    ] {
        assert!(entry[key].is_null(), "{key} = {}", entry[key]);
    }
    assert!(
        entry["isometric_force_at_optimum_fo"]
            .as_f64()
            .is_some_and(f64::is_finite)
    );
}

#[test]
fn the_full_plan_has_the_protocols_trials() {
    let plan = trial_plan(Scope::Full);
    assert_eq!(plan.len(), 21);
    assert_eq!(plan[0].id, "isometric_max_n0p40");
    assert_eq!(plan[14].id, "isometric_max_n1p80");
    assert_eq!(plan[15].id, "isometric_submax_n0p90");
    assert_eq!(plan[19].id, "isometric_submax_n1p30");
    assert_eq!(plan[20].id, "passive_ramp");
    // EHTM sub-maximal: excitation 0 until 0.99 s, 0.474191 at 1.0 s, held to 2.0 s;
    // path n·l_o·cos 7° + l_sT.
    let spec = trial_spec(&ModelProfile::of(ModelId::EHTM).unwrap(), &plan[16]);
    assert_eq!(spec.control.time_s, vec![0.0, 0.99, 1.0, 2.0]);
    assert_eq!(spec.control.value, vec![0.0, 0.0, 0.474191, 0.474191]);
    close(
        spec.path_length_m.at(1.5),
        0.0476046 + 0.0340783,
        1e-7,
        "EHTM path at n = 1.0",
    );
    let ramp = trial_spec(&ModelProfile::of(ModelId::VEXAT).unwrap(), &plan[20]);
    close(
        ramp.path_length_m.at(1.0),
        1.1 * 0.0476046 + 0.0340783,
        1e-7,
        "VEXAT ramp at 1 s",
    );
}

#[test]
fn the_sample_rule_picks_1_91_s_on_the_output_grid() {
    let times: Vec<f64> = (0..=200).map(|i| f64::from(i) * 0.01).collect();
    assert_eq!(first_sample_after(&times, 0.95 * 2.0), Some(191));
    assert_eq!(first_sample_after(&times, 0.25 * 2.0), Some(51));
    assert_eq!(first_sample_after(&times, 2.0), None);
}

/// A record of constant CE length and force: the active point subtracts the passive curve at
/// that length, extrapolating it linearly beyond its last point.
#[test]
fn the_active_point_subtracts_the_passive_curve_at_the_final_ce_length() {
    let f_o = 40.0;
    // Passive f/f_o = 2 (l − 0.8) from l = 0.8 to 1.0 (0 below), sampled at 0.8, 0.9, 1.0.
    let passive = SampledCurve::from_points([(1.0, 0.4), (0.8, 0.0), (0.9, 0.2), (f64::NAN, 9.0)]);
    assert_eq!(passive.length, vec![0.8, 0.9, 1.0]);
    let times: Vec<f64> = (0..=200).map(|i| f64::from(i) * 0.01).collect();
    let n = times.len();
    let mut ce = vec![1.0; n];
    ce[191] = 1.1; // only the sample at t_B counts
    let record = TrialRecord {
        time_s: times,
        path_length_m: vec![0.05; n],
        path_velocity_m_per_s: vec![0.0; n],
        activation: vec![1.0; n],
        force_n: vec![48.0; n],
        ce_length_norm: ce,
        ce_velocity_norm: vec![0.0; n],
    };
    let point = active_point(&record, 1.0, 2.0, &passive, f_o).unwrap();
    close(point.ce_length_norm, 1.1, 0.0, "CE length at t_B");
    close(point.total_force_fo, 1.2, 1e-12, "total");
    // Extrapolated: 2 (1.1 − 0.8) = 0.6.
    close(point.passive_force_fo, 0.6, 1e-12, "passive");
    close(point.active_force_fo, 0.6, 1e-12, "active");
    let mut missing = record.clone();
    missing.ce_length_norm[191] = f64::NAN;
    assert!(active_point(&missing, 1.0, 2.0, &passive, f_o).is_err());
}

#[test]
fn the_rmse_interpolates_and_extrapolates_the_model_curve() {
    // Model f = 1 − |l − 1| sampled at 0.5, 1.0, 1.5 (given out of order).
    let model = [(1.5, 0.5), (0.5, 0.5), (1.0, 1.0)];
    // At 0.75 the model is 0.75 (point 0.65: +0.1); at 1.25 it is 0.75 (point 0.95: −0.2);
    // at 2.0 extrapolated 0.0 (point 0.2: −0.2); at 0.25 extrapolated 0.25 (point 0.25: 0).
    let testing = [(0.75, 0.65), (1.25, 0.95), (2.0, 0.2), (0.25, 0.25)];
    let e = residuals(&model, &testing).unwrap();
    for (got, want) in e.iter().zip([0.1, -0.2, -0.2, 0.0]) {
        close(*got, want, 1e-12, "residual");
    }
    let expected = ((0.01 + 0.04 + 0.04) / 4.0_f64).sqrt();
    close(
        rmse_against(&model, &testing).unwrap(),
        expected,
        1e-12,
        "RMSE",
    );
    assert_eq!(rmse_against(&model[..1], &testing), None);
    assert_eq!(rmse_against(&model, &[]), None);
}

#[test]
fn a_rode_series_is_made_active_and_centred_on_its_active_peak() {
    // Passive 0 at 0 mm, 0.5 at 10 mm. Totals at −10, 0, 5, 10, 12 mm.
    let passive = [(0.0, 0.0), (10.0, 0.5)];
    let total = [
        (-10.0, 0.5),
        (0.0, 1.0),
        (5.0, 1.2),
        (10.0, 1.3),
        (12.0, 1.4),
    ];
    let series = normalise_rode_series(&total, &passive, 50.0).unwrap();
    // Passive at the totals: 0 (below the first point), 0, 0.25, 0.5, 0.6 (extrapolated):
    // active 0.5, 1.0, 0.95, 0.8, 0.8; the peak is at 0 mm, which becomes l~ = 1.
    let expected = [(0.8, 0.5), (1.0, 1.0), (1.1, 0.95), (1.2, 0.8), (1.24, 0.8)];
    for ((l, f), (el, ef)) in series.active.iter().zip(expected) {
        close(*l, el, 1e-12, "active length");
        close(*f, ef, 1e-12, "active force");
    }
    close(series.passive[1].0, 1.2, 1e-12, "passive length");
    assert!(normalise_rode_series(&total, &passive[..1], 50.0).is_err());
}

#[test]
fn the_agreement_range_spans_the_agreeing_bins_around_the_optimum() {
    let lengths = [0.6, 0.7, 0.8, 1.0, 1.2, 1.3];
    let errors = [0.3, 0.05, -0.05, 0.01, 0.08, 0.2];
    let centres = [0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3];
    let bins = binned_rmse(&lengths, &errors, &centres, 0.1);
    assert_eq!(
        bins[3],
        LengthBin {
            centre_norm: 0.9,
            points: 0,
            rmse_fo: None
        }
    );
    close(bins[0].rmse_fo.unwrap(), 0.3, 1e-12, "bin 0.6");
    // 0.7 … 1.2 agree (0.9 and 1.1 are empty), 0.6 and 1.3 do not.
    let (lower, upper) = agreement_range(&bins, 0.1, 0.1).unwrap();
    close(lower, 0.65, 1e-12, "lower");
    close(upper, 1.25, 1e-12, "upper");
    assert_eq!(agreement_range(&bins, 0.1, 0.005), None);
    assert_eq!(
        peak(&[(0.9, 0.5), (1.0, 0.7), (1.1, 0.7)]),
        Some((1.0, 0.7))
    );
}

/// The peak of Rack & Westbury's 5/s curve over the 35/s peak is the sub-maximal level of the
/// decks (protocols.md §0.5: 1.3403 kg / 2.08309 kg = 0.643424; the five digits of the CSV give
/// 0.643419, so the tolerance is 1e-5), at 4.83651/4.3433 l~.
#[test]
fn the_rack_westbury_curves_reproduce_the_published_submaximal_level() {
    let data = testing_data::load(&data_dir(), Variant::Hl1997.optimal_fibre_length_m()).unwrap();
    let (length, force) = peak(&data.submaximal).unwrap();
    close(force, 0.643424, 1e-5, "d05 peak over d35 peak");
    close(length, 4.83651 / 4.3433, 1e-4, "d05 peak length");
    let rw: Vec<_> = data.active_pairs(Some(testing_data::Source::RackWestbury1969));
    assert_eq!(rw.len(), 10);
    assert_eq!(peak(&rw), Some((1.0, 1.0)));
    // 6 × 19 Rode totals, 11 + 14 + 11 + 15 + 14 Scott actives, 10 RW points; 66 Rode passives.
    assert_eq!(data.active.len(), 114 + 65 + 10);
    assert_eq!(data.passive_pairs().len(), 66);
}

#[test]
fn a_data_directory_without_the_files_is_an_error_naming_the_file() {
    let empty = tempfile::tempdir().unwrap();
    match testing_data::load(empty.path(), 0.048) {
        Err(BenchmarkError::Read { file, source }) => {
            assert!(
                file.ends_with(testing_data::RODE_FILE),
                "{}",
                file.display()
            );
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("expected a read error, got {other:?}"),
    }
}

/// MAT_156 at n = 1.0: the path is l_o cos 7° = 47.60460 mm, so λ = path / l_oAT = 1.0000000
/// (47.6046 mm). From the HL1997 tables (models/catsoleus/hl1997.toml, ehtm_mat156.md
/// Appendix A1), between points 46 (λ 0.997621622500814) and 47 (λ 1.014892084138524):
/// SVS = 0.999926331633665 + (0.993765367361540 − 0.999926331633665)·0.13772 = 0.9990779,
/// SSP = 0.424701254390788 + (0.474982643310112 − 0.424701254390788)·0.13772 = 0.4316255;
/// SVR(0) = 1.000110311234852. With PIS = 40.2658 N and f_o = 40.568189 N (Part A.3):
/// passive 40.2658·0.4316255/40.568189 = 0.428408 f_o, active
/// 40.2658·0.9990779·1.0001103/40.568189 = 0.991740 f_o, total 1.420149 f_o (57.6129 N, the
/// F at λ = 1, a = 1 of ehtm_mat156.md E.4: 57.612861 N).
#[test]
fn mat156_at_the_optimum_gives_its_curve_values() {
    let profile = ModelProfile::of(ModelId::MAT156).unwrap();
    let paths = ProjectPaths::of_this_workspace();
    let plan: Vec<_> = trial_plan(Scope::Full)
        .into_iter()
        .filter(|p| p.id == "isometric_max_n1p00" || p.id == "passive_ramp")
        .collect();
    let trials: Vec<TrialResult> = plan
        .iter()
        .map(|p| {
            let spec = trial_spec(&profile, p);
            let record = run_trial(&spec, &paths).unwrap();
            TrialResult { spec, record }
        })
        .collect();
    // The analysis of the full plan needs every trial: analyse the two by hand instead.
    let runs = ModelRuns { profile, trials };
    assert!(
        analyse_model(&runs, Scope::Full).is_err(),
        "the other trials are missing"
    );
    let f_o = Variant::Hl1997.maximum_isometric_force_n();
    let passive = SampledCurve::of_record(&runs.trial("passive_ramp").unwrap().record, f_o);
    let optimum_ce = 0.992546151641322; // path / l_o = cos 7°
    close(
        passive.force_at(optimum_ce).unwrap(),
        0.428408,
        2e-4,
        "passive ramp at n = 1.0",
    );
    let record = &runs.trial("isometric_max_n1p00").unwrap().record;
    let point = active_point(record, 1.0, 2.0, &passive, f_o).unwrap();
    close(point.ce_length_norm, optimum_ce, 1e-9, "CE length");
    close(point.total_force_fo, 1.420149, 2e-6, "total force");
    close(point.active_force_fo, 0.991740, 2e-4, "active force");
    close(point.activation, 1.0, 1e-6, "activation");
}

/// The full benchmark in release: `cargo test --release --test force_length -- --ignored
/// --nocapture` prints the summary and the wall time.
#[test]
#[ignore = "the full benchmark: run in release with --ignored --nocapture"]
fn full_run_prints_the_summary() {
    let out = std::env::var_os("FORCE_LENGTH_OUT")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("force_length_full"));
    let start = std::time::Instant::now();
    let summary = run(Scope::Full, &out);
    println!(
        "wall time {:.1} s, output in {}",
        start.elapsed().as_secs_f64(),
        out.display()
    );
    println!(
        "{}",
        serde_json::to_string_pretty(&summary["force_length"]).unwrap()
    );
    let key = ForceLength.key();
    assert_eq!(key, "force_length");
}
