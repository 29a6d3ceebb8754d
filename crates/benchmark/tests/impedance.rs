//! Tests of the impedance benchmark (`protocols.md` §4, §6.1): trial construction, the
//! analysis on synthetic spring-damper records with known answers, the smoke run with and
//! without data, and the paper's numbers for the two 1.6 mm trials.

use std::time::Instant;

use benchmark::analysis::impedance::{
    KIRSCH_DAMPING_N_S_PER_MM, KIRSCH_STIFFNESS_N_PER_MM, ReferenceLine,
};
use benchmark::analysis::spectral::{DerivativeFrequencies, spectral_derivative};
use benchmark::data::DataLocation;
use benchmark::experiment::{Experiment, ModelRuns, Scope, TrialResult};
use benchmark::experiments::impedance::analysis::{analyse_model, analyse_trial, fig3_metrics};
use benchmark::experiments::impedance::data::{KirschData, least_squares_line};
use benchmark::experiments::impedance::trials::{Perturbation, PerturbationWaveforms};
use benchmark::experiments::impedance::{Impedance, PAPER_COHERENCE_THRESHOLD};
use benchmark::profile::ModelProfile;
use benchmark::runner::{RunOptions, run_benchmark};
use benchmark::trial::{
    ProjectPaths, RigidStep, TrialRecord, TrialSpec, run_trial, workspace_root,
};
use muscle::ModelId;
use serde_json::Value;

const MODELS: [ModelId; 3] = [ModelId::MAT156, ModelId::EHTM, ModelId::VEXAT];

/// The data directory; the tests that need it fail without it.
fn data() -> DataLocation {
    let location = DataLocation::locate(None, &workspace_root());
    assert!(
        location.dir().is_some(),
        "these tests need the data directory: {location:?}"
    );
    location
}

fn impedance() -> Impedance {
    Impedance::new(&data()).expect("the stored waveforms load")
}

fn trial(experiment: &Impedance, kind: ModelId, id: &str) -> TrialSpec {
    experiment
        .trials(&ModelProfile::of(kind).unwrap(), Scope::Full)
        .into_iter()
        .find(|t| t.id == id)
        .unwrap_or_else(|| panic!("no trial {id}"))
}

#[test]
fn the_full_trial_list_has_two_fig3_trials_and_ten_series_trials_per_model() {
    let experiment = impedance();
    let ids: Vec<String> = experiment
        .trials(&ModelProfile::of(ModelId::VEXAT).unwrap(), Scope::Full)
        .into_iter()
        .map(|t| t.id)
        .collect();
    let mut expected = vec![
        "impedance_1p6mm_90hz".to_string(),
        "impedance_1p6mm_15hz".to_string(),
    ];
    expected.extend((1..=10).map(|i| format!("impedance_0p8mm_35hz_{i:02}")));
    assert_eq!(ids, expected);
    let smoke = experiment.trials(&ModelProfile::of(ModelId::VEXAT).unwrap(), Scope::Smoke);
    assert_eq!(smoke.len(), 3);
    for id in &ids {
        assert!(Perturbation::of_trial_id(id).is_some(), "{id}");
    }
    assert_eq!(Perturbation::of_trial_id("impedance_0p8mm_35hz_"), None);
    // The same benchmark from waveforms read directly; the paper-text threshold as an option.
    let waveforms = PerturbationWaveforms::read(data().dir().expect("checked")).expect("reads");
    let direct = Impedance::with_waveforms(waveforms);
    assert_eq!(direct, experiment);
    assert_eq!(direct.coherence_threshold, 0.5);
    let strict = direct.with_coherence_threshold(PAPER_COHERENCE_THRESHOLD);
    assert_eq!(strict.coherence_threshold, 0.67);
    assert_eq!(Perturbation::of_trial_id("impedance_1p6mm_90hz_01"), None);
}

#[test]
fn the_path_length_is_the_kirsch_length_plus_the_stored_perturbation() {
    let experiment = impedance();
    // Values read by hand from Millard2024benchmark_perturbation_waveforms.csv (mm), rows of
    // sample_index 500, 501 and 999, at t_i = i · 6.144/2047 s (1.5007327797 s, 1.5037342452 s
    // and 2.9984640938 s as the file prints them).
    let t = |i: f64| i * 6.144 / 2047.0;
    let vexat = trial(&experiment, ModelId::VEXAT, "impedance_1p6mm_90hz");
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    assert!(close(
        vexat.path_length_m.at(t(500.0)),
        0.0847456 + 0.4262576929e-3
    ));
    assert!(close(
        vexat.path_length_m.at(t(501.0)),
        0.0847456 + 0.1334151566e-3
    ));
    // Piecewise linear between the stored points: the midpoint is the mean.
    let midpoint = 0.5 * (t(500.0) + t(501.0));
    assert!(close(
        vexat.path_length_m.at(midpoint),
        0.0847456 + 0.5 * (0.4262576929e-3 + 0.1334151566e-3)
    ));
    // Zero padding at the start: the nominal length.
    assert!(close(vexat.path_length_m.at(0.0), 0.0847456));
    let mat156 = trial(&experiment, ModelId::MAT156, "impedance_1p6mm_15hz");
    assert!(close(
        mat156.path_length_m.at(t(999.0)),
        0.0452658 + 0.3417641410e-3
    ));
    let ehtm = trial(&experiment, ModelId::EHTM, "impedance_0p8mm_35hz_01");
    assert!(close(
        ehtm.path_length_m.at(t(500.0)),
        0.0837985 - 0.03132038774e-3
    ));

    // Constant control from t = 0, held to the end of the 6.144 s trial; the variants and
    // levels of §4.1 and §4.4.
    assert_eq!(vexat.control.time_s, vec![0.0, 6.144]);
    assert_eq!(vexat.control.value, vec![0.189182, 0.189182]);
    assert_eq!(vexat.variant, benchmark::profile::Variant::K3);
    let vexat_series = trial(&experiment, ModelId::VEXAT, "impedance_0p8mm_35hz_10");
    assert_eq!(vexat_series.variant, benchmark::profile::Variant::K12);
    assert_eq!(vexat_series.control.value, vec![0.519743, 0.519743]);
    assert_eq!(ehtm.variant, benchmark::profile::Variant::Hl2002);
    assert_eq!((vexat.duration_s, vexat.output_interval_s), (6.144, 0.003));
    assert_eq!(vexat.rigid_step, RigidStep::Reference);
    assert_eq!(vexat.path_length_m.time_s.len(), 2048);
}

/// A finished trial whose force is exactly `F0 + K x + D ẋ` at the output samples, `x` the
/// sampled path-length change and `ẋ` the derivative of its trigonometric interpolant (the
/// standard spectral derivative), so that the force over length is `K + iωD` at every bin.
fn spring_damper_trial(
    spec: TrialSpec,
    nominal_force_n: f64,
    stiffness_n_per_m: f64,
    damping_n_s_per_m: f64,
) -> TrialResult {
    let nominal_length = spec.path_length_m.value[0];
    let time_s: Vec<f64> = (0..2049).map(|i| i as f64 * 0.003).collect();
    let length: Vec<f64> = time_s.iter().map(|t| spec.path_length_m.at(*t)).collect();
    let change: Vec<f64> = length.iter().map(|l| l - nominal_length).collect();
    let rate = spectral_derivative(&change, 1.0 / 0.003, DerivativeFrequencies::Standard)
        .expect("a finite record");
    let record = TrialRecord {
        force_n: change
            .iter()
            .zip(&rate)
            .map(|(x, v)| nominal_force_n + stiffness_n_per_m * x + damping_n_s_per_m * v)
            .collect(),
        activation: vec![0.2; time_s.len()],
        ce_length_norm: vec![f64::NAN; time_s.len()],
        ce_velocity_norm: vec![f64::NAN; time_s.len()],
        path_velocity_m_per_s: rate,
        path_length_m: length,
        time_s,
    };
    TrialResult { spec, record }
}

#[test]
fn an_ideal_spring_damper_is_identified_for_every_perturbation() {
    // §4.6 step 6 sanity check: 5 N/mm and 0.05 N s/mm come back within 0.2 % with a VAF
    // above 0.9999.
    let experiment = impedance();
    for id in [
        "impedance_1p6mm_90hz",
        "impedance_1p6mm_15hz",
        "impedance_0p8mm_35hz_05",
    ] {
        let spec = trial(&experiment, ModelId::VEXAT, id);
        let synthetic = spring_damper_trial(spec, 5.0, 5000.0, 50.0);
        let result = analyse_trial(&synthetic, 0.5).expect("the synthetic record analyses");
        // F0 is row 84 (1-based) of the record, t = 0.249 s, inside the zero padding.
        assert_eq!(result.nominal_force_n, synthetic.record.force_n[83], "{id}");
        assert!((result.nominal_force_n - 5.0).abs() < 0.01, "{id}");
        let k = result.stiffness_n_per_mm().expect("a band");
        let d = result.damping_n_s_per_mm().expect("a band");
        let vaf = result.vaf().expect("a band");
        println!("{id}: K {k} N/mm, D {d} N s/mm, VAF {vaf}");
        assert!((k / 5.0 - 1.0).abs() < 0.002, "{id}: K = {k}");
        assert!((d / 0.05 - 1.0).abs() < 0.002, "{id}: D = {d}");
        assert!(vaf > 0.9999, "{id}: VAF = {vaf}");
    }
}

#[test]
fn the_series_rmse_is_the_offset_from_the_reference_lines() {
    // Ten synthetic trials at F_i = 1 … 10 N whose K and D lie δ = 0.5 N/mm and
    // ε = 0.01 N s/mm above and below the reference lines alternately: RMSE δ and ε.
    let experiment = impedance();
    let profile = ModelProfile::of(ModelId::EHTM).unwrap();
    let (delta, epsilon) = (0.5, 0.01);
    let trials = (0..10)
        .map(|i| {
            let spec = trial(
                &experiment,
                ModelId::EHTM,
                &format!("impedance_0p8mm_35hz_{:02}", i + 1),
            );
            let force = (i + 1) as f64;
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            let k = KIRSCH_STIFFNESS_N_PER_MM.value_at(force) + sign * delta;
            let d = KIRSCH_DAMPING_N_S_PER_MM.value_at(force) + sign * epsilon;
            spring_damper_trial(spec, force, 1000.0 * k, 1000.0 * d)
        })
        .collect();
    let runs = ModelRuns { profile, trials };
    let analysis = analyse_model(&runs, 0.5, None).expect("analyses");
    let metrics = &analysis.series_metrics;
    let k_rmse = metrics.stiffness_rmse_n_per_mm.expect("fits");
    let d_rmse = metrics.damping_rmse_n_s_per_mm.expect("fits");
    assert!((k_rmse - delta).abs() < 0.02, "K RMSE {k_rmse}");
    assert!((d_rmse - epsilon).abs() < 0.0005, "D RMSE {d_rmse}");
    assert!(metrics.vaf_min.expect("fits") > 0.999);
    assert!(metrics.vaf_max.expect("fits") <= 1.0 + 1e-12);
    // No Fig 3 trials ran: their metrics are absent, not zero.
    assert_eq!(analysis.wide_metrics.vaf, None);
}

#[test]
fn the_least_squares_line_through_exact_points_is_that_line() {
    let line = least_squares_line(&[(0.0, 1.0), (1.0, 3.0), (3.0, 7.0)]).expect("a line");
    assert!((line.slope - 2.0).abs() < 1e-12 && (line.intercept - 1.0).abs() < 1e-12);
    // Symmetric scatter about y = x: the line y = x.
    let line =
        least_squares_line(&[(0.0, 1.0), (0.0, -1.0), (2.0, 3.0), (2.0, 1.0)]).expect("a line");
    assert!((line.slope - 1.0).abs() < 1e-12 && line.intercept.abs() < 1e-12);
    assert_eq!(least_squares_line(&[(1.0, 2.0)]), None);
    assert_eq!(least_squares_line(&[(1.0, 2.0), (1.0, 3.0)]), None);
}

#[test]
fn the_pooled_kirsch_fig12_points_give_the_protocol_reference_lines() {
    let kirsch = KirschData::read(data().dir().expect("checked")).expect("reads");
    let (stiffness, damping) = kirsch.fig12_pooled();
    let check = |points: &[(f64, f64)], line: &ReferenceLine| {
        let fitted = least_squares_line(points).expect("a line");
        assert!((fitted.slope / line.slope - 1.0).abs() < 1e-4, "{fitted:?}");
        assert!(
            (fitted.intercept / line.intercept - 1.0).abs() < 1e-4,
            "{fitted:?}"
        );
    };
    check(&stiffness, &KIRSCH_STIFFNESS_N_PER_MM);
    check(&damping, &KIRSCH_DAMPING_N_S_PER_MM);
}

fn options(out_dir: &std::path::Path, scope: Scope, data: DataLocation) -> RunOptions {
    RunOptions {
        models: MODELS.to_vec(),
        scope,
        threads: 2,
        out_dir: out_dir.to_path_buf(),
        data,
        paths: ProjectPaths::of_this_workspace(),
    }
}

fn summary(out_dir: &std::path::Path) -> Value {
    let text = std::fs::read_to_string(out_dir.join("summary.json")).expect("summary written");
    serde_json::from_str(&text).expect("summary is JSON")
}

const FIG3_KEYS: [&str; 8] = [
    "vaf",
    "gain_rmse_n_per_mm",
    "phase_rmse_deg",
    "coherence_rmse",
    "lowest_coherent_hz",
    "stiffness_n_per_mm",
    "damping_n_s_per_mm",
    "nominal_force_n",
];
const SERIES_KEYS: [&str; 4] = [
    "stiffness_rmse_n_per_mm",
    "damping_rmse_n_s_per_mm",
    "vaf_min",
    "vaf_max",
];

#[test]
fn the_smoke_run_writes_every_required_key() {
    let out = tempfile::tempdir().expect("temp dir");
    let start = Instant::now();
    let experiment = impedance();
    run_benchmark(
        &[&experiment],
        &options(out.path(), Scope::Smoke, data()),
        &|_, _| {},
    )
    .expect("smoke run");
    println!("impedance smoke run: {:?}", start.elapsed());
    let summary = summary(out.path());
    for kind in MODELS {
        let model = &summary["impedance"][kind.name()];
        assert_eq!(model["coherence_threshold"], 0.5);
        let wide = &model["perturbation_1p6mm_90hz"];
        for key in FIG3_KEYS {
            assert!(
                wide[key].as_f64().is_some_and(f64::is_finite),
                "{kind} 90 Hz {key}"
            );
        }
        // The 15 Hz trial is not in the smoke set: every key present, null.
        let narrow = &model["perturbation_1p6mm_15hz"];
        for key in FIG3_KEYS {
            assert!(narrow[key].is_null(), "{kind} 15 Hz {key}");
        }
        let series = &model["stiffness_damping_vs_force"];
        for key in SERIES_KEYS {
            assert!(
                series[key].as_f64().is_some_and(f64::is_finite),
                "{kind} series {key}"
            );
        }
        let trials = series["trials"].as_array().expect("trials");
        assert_eq!(trials.len(), 2);
        for trial in trials {
            for key in [
                "nominal_force_n",
                "stiffness_n_per_mm",
                "damping_n_s_per_mm",
                "vaf",
            ] {
                assert!(
                    trial[key].as_f64().is_some_and(f64::is_finite),
                    "{kind} {key}"
                );
            }
        }
    }
    let report = std::fs::read_to_string(out.path().join("report.md")).expect("report");
    assert!(report.contains("## Impedance"));
    assert!(report.contains("90 Hz: VAF"));
}

#[test]
fn without_data_there_are_no_trials_and_every_metric_is_null() {
    let missing = DataLocation::Missing("no data in this test".to_string());
    let experiment = Impedance::new(&missing).expect("no data is not an error");
    assert!(experiment.waveforms().is_err());
    assert!(
        experiment
            .trials(&ModelProfile::of(ModelId::VEXAT).unwrap(), Scope::Full)
            .is_empty()
    );
    let out = tempfile::tempdir().expect("temp dir");
    let run = run_benchmark(
        &[&experiment],
        &options(out.path(), Scope::Full, missing),
        &|_, _| {},
    )
    .expect("runs");
    assert_eq!(run.trials, 0);
    assert!(
        run.skipped
            .iter()
            .any(|s| s.contains("no data in this test"))
    );
    let summary = summary(out.path());
    for kind in MODELS {
        let model = &summary["impedance"][kind.name()];
        for key in FIG3_KEYS {
            assert!(model["perturbation_1p6mm_90hz"][key].is_null(), "{key}");
        }
        for key in SERIES_KEYS {
            assert!(model["stiffness_damping_vs_force"][key].is_null(), "{key}");
        }
    }
}

#[test]
fn a_data_directory_without_the_waveforms_is_an_error_naming_the_file() {
    let empty = tempfile::tempdir().expect("temp dir");
    let location = DataLocation::Found {
        dir: empty.path().to_path_buf(),
        how: "test".to_string(),
    };
    let error = Impedance::new(&location).expect_err("the waveform file is missing");
    assert!(
        error
            .to_string()
            .contains("Millard2024benchmark_perturbation_waveforms.csv")
    );
    assert!(PerturbationWaveforms::read(empty.path()).is_err());
}

/// Runs the 1.6 mm trials `perturbations` of every model of `kinds` in parallel and analyses
/// them against Kirsch Fig 3: `(model, perturbation, VAF, lowest coherent Hz)`.
fn run_fig3_trials(
    kinds: &[ModelId],
    perturbations: &[Perturbation],
    threshold: f64,
) -> Vec<(ModelId, Perturbation, f64, f64)> {
    let experiment = impedance();
    let kirsch = KirschData::read(data().dir().expect("checked")).expect("reads");
    let paths = ProjectPaths::of_this_workspace();
    let jobs: Vec<(ModelId, Perturbation)> = kinds
        .iter()
        .flat_map(|k| perturbations.iter().map(move |p| (*k, *p)))
        .collect();
    std::thread::scope(|scope| {
        let handles: Vec<_> = jobs
            .iter()
            .map(|(kind, perturbation)| {
                let spec = trial(&experiment, *kind, perturbation.trial_stem());
                let paths = &paths;
                scope.spawn(move || {
                    let record = run_trial(&spec, paths).expect("trial runs");
                    TrialResult { spec, record }
                })
            })
            .collect();
        handles
            .into_iter()
            .zip(&jobs)
            .map(|(handle, (kind, perturbation))| {
                let result = handle.join().expect("no panic");
                let analysis = analyse_trial(&result, threshold).expect("analyses");
                let metrics = fig3_metrics(&analysis, kirsch.fig3(*perturbation)).expect("metrics");
                (
                    *kind,
                    *perturbation,
                    metrics.vaf.expect("a band"),
                    metrics.lowest_coherent_hz.expect("a band"),
                )
            })
            .collect()
    })
}

/// The Welch bin of a frequency (fs/512 = 0.651 Hz per bin).
fn bin(frequency_hz: f64) -> i64 {
    (frequency_hz * 0.003 * 512.0).round() as i64
}

#[test]
fn the_fig3_trials_reproduce_the_papers_vaf_and_lowest_coherent_frequency() {
    // paper_results.md §5.1–5.2: 90 Hz VAF 63/60/86 %, lowest coherent 28/12.4/4 Hz
    // (MAT156/EHTM/VEXAT); 15 Hz VAF 77/38/69 %, all of 4–15 Hz coherent. Protocols §6.1:
    // a faithful implementation lands within 10 % and in the paper's bins.
    let start = Instant::now();
    let paper = |kind: ModelId| match kind.name() {
        "mat156" => (0.63, 28.0, 0.77),
        "ehtm" => (0.60, 12.4, 0.38),
        _ => (0.86, 4.0, 0.69),
    };
    let results = run_fig3_trials(
        &MODELS,
        &[Perturbation::Wide1p6mm90Hz, Perturbation::Narrow1p6mm15Hz],
        0.5,
    );
    for (kind, perturbation, vaf, lowest) in results {
        println!("{kind} {perturbation:?}: VAF {vaf:.4}, lowest coherent {lowest:.3} Hz");
        let (vaf_90, lowest_90, vaf_15) = paper(kind);
        match perturbation {
            Perturbation::Wide1p6mm90Hz => {
                assert!((vaf - vaf_90).abs() < 0.05, "{kind} 90 Hz VAF {vaf}");
                assert_eq!(bin(lowest), bin(lowest_90), "{kind} 90 Hz lowest {lowest}");
            }
            _ => {
                assert!((vaf - vaf_15).abs() < 0.05, "{kind} 15 Hz VAF {vaf}");
                assert_eq!(bin(lowest), bin(4.0), "{kind} 15 Hz lowest {lowest}");
            }
        }
    }
    println!(
        "six 1.6 mm trials and their analyses: {:?}",
        start.elapsed()
    );
}

#[test]
fn the_paper_text_threshold_moves_the_lowest_coherent_frequencies_to_34p5_hz() {
    // Protocols §6.1: with 0.67 the MAT156 and EHTM 90 Hz lowest coherent frequencies move
    // to 34.5 Hz (bin 53).
    let results = run_fig3_trials(
        &[ModelId::MAT156, ModelId::EHTM],
        &[Perturbation::Wide1p6mm90Hz],
        PAPER_COHERENCE_THRESHOLD,
    );
    for (kind, _, _, lowest) in results {
        assert_eq!(
            bin(lowest),
            bin(34.5),
            "{kind}: lowest coherent {lowest} Hz"
        );
    }
}

#[test]
#[ignore = "the full benchmark: run with --release -- --ignored --nocapture"]
fn full_run_prints_the_summary() {
    let out = std::env::var_os("IMPEDANCE_OUT")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("impedance_full_run"));
    let start = Instant::now();
    let experiment = impedance();
    let mut options = options(&out, Scope::Full, data());
    options.threads = std::thread::available_parallelism().map_or(4, usize::from);
    run_benchmark(&[&experiment], &options, &|_, _| {}).expect("full run");
    println!(
        "full impedance run in {:?}, output in {}",
        start.elapsed(),
        out.display()
    );
    let summary = summary(&out);
    println!(
        "{}",
        serde_json::to_string_pretty(&summary["impedance"]).expect("JSON")
    );
}
