//! `musclebench run` end to end on the smoke trial set: the files it writes, a run without the
//! data directory, and its errors (that the results do not depend on the thread count is
//! `determinism.rs`'s).

use std::path::Path;

#[path = "support/png.rs"]
mod png;
#[path = "support/report_text.rs"]
mod report_text;
mod support;
use support::musclebench;

fn smoke_run(out: &Path, threads: &str, extra: &[&str]) -> serde_json::Value {
    let out_arg = out.to_str().unwrap();
    let mut args = vec![
        "run",
        "all",
        "--smoke",
        "--quiet",
        "--threads",
        threads,
        "--out",
        out_arg,
    ];
    args.extend_from_slice(extra);
    let (ok, stdout, stderr) = musclebench(&args);
    assert!(ok, "stdout: {stdout}\nstderr: {stderr}");
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn the_smoke_run_writes_summary_report_figures_and_trial_csvs() {
    let dir = tempfile::tempdir().unwrap();
    let summary = smoke_run(&dir.path().join("one"), "2", &[]);
    for experiment in [
        "force_length",
        "force_velocity",
        "active_lengthening",
        "impedance",
    ] {
        for model in ["mat156", "ehtm", "vexat"] {
            assert!(
                summary[experiment][model].is_object(),
                "{experiment}.{model} missing"
            );
        }
    }
    // Keys the issue names, with the conventions it states.
    let vaf = summary["impedance"]["vexat"]["perturbation_1p6mm_90hz"]["vaf"]
        .as_f64()
        .unwrap();
    assert!(vaf > 0.0 && vaf < 1.0, "vaf is a fraction: {vaf}");
    let rupture =
        &summary["active_lengthening"]["mat156"]["injury_52mm"]["27mmps"]["rupture_length_norm"];
    assert!(
        rupture.is_null(),
        "MAT_156 never reaches rupture: {rupture}"
    );
    let report = std::fs::read_to_string(dir.path().join("one/report.md")).unwrap();
    assert_eq!(report_text::signed_zeros(&report), Vec::<String>::new());
    for heading in [
        "## Force-length",
        "## Force-velocity",
        "## Active lengthening",
        "## Impedance",
    ] {
        assert!(report.contains(heading), "report lacks {heading}");
    }
    // Every figure of the smoke trials: one that would have a box over its data is not
    // written (`figure::FigureError::Crowded`).
    for figure in [
        "force_length/fig3.png",
        "force_velocity/fig4.png",
        "active_lengthening/figC10_27mmps.png",
        "active_lengthening/fig6_injury.png",
        "active_lengthening/fig6_injury_time.png",
        "impedance/fig8_1p6mm_90hz.png",
        "impedance/fig9_stiffness_damping.png",
    ] {
        png::assert_png(&dir.path().join("one").join(figure));
    }
    let csv = std::fs::read_to_string(dir.path().join("one/force_length/vexat/passive_ramp.csv"))
        .unwrap();
    assert!(csv.starts_with("time_s,path_length_m,path_velocity_m_per_s,activation,force_n"));
    assert_eq!(csv.lines().count(), 1 + 201, "2 s at 0.01 s from t = 0");
}

#[test]
fn without_the_data_directory_the_simulations_run_and_the_report_says_what_was_skipped() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no_data_here");
    let summary = smoke_run(
        &dir.path().join("out"),
        "2",
        &["--data", missing.to_str().unwrap()],
    );
    // Model-only metrics are there, comparisons with data are null.
    let peak = &summary["active_lengthening"]["vexat"]["trials"]["9mm_27mmps"]["peak_force_n"];
    assert!(peak.as_f64().is_some_and(|f| f > 30.0), "peak {peak}");
    let rmse = &summary["active_lengthening"]["vexat"]["trials"]["9mm_27mmps"]["rmse_ramp_n"];
    assert!(rmse.is_null(), "no data, no RMSE: {rmse}");
    let report = std::fs::read_to_string(dir.path().join("out/report.md")).unwrap();
    assert!(
        report.contains("not found"),
        "the report says the data are missing"
    );
    assert!(report.contains("## Skipped comparisons"));
    assert!(
        report.contains(missing.to_str().unwrap()),
        "the report names the directory tried"
    );
}

#[test]
fn an_unknown_experiment_is_an_error_that_lists_the_known_ones() {
    let dir = tempfile::tempdir().unwrap();
    let (ok, _, stderr) = musclebench(&["run", "stiffness", "--out", dir.path().to_str().unwrap()]);
    assert!(!ok);
    assert!(
        stderr.contains("unknown experiment `stiffness`") && stderr.contains("force-velocity"),
        "{stderr}"
    );
    // The output folder's spelling gets the command's name suggested.
    let (ok, _, stderr) =
        musclebench(&["run", "force_length", "--out", dir.path().to_str().unwrap()]);
    assert!(!ok);
    assert!(
        stderr.contains("unknown experiment `force_length` (did you mean `force-length`?)"),
        "{stderr}"
    );
}

/// More threads than trials is legal but unusual: one warning line, the run as usual, and
/// the line `N trials (0 failed)`.
#[test]
fn more_threads_than_trials_is_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let (ok, stdout, stderr) = musclebench(&[
        "run",
        "force-length",
        "--smoke",
        "--quiet",
        "--models",
        "mat156",
        "--threads",
        "64",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(ok, "stdout: {stdout}\nstderr: {stderr}");
    let line = stdout
        .lines()
        .find(|l| l.contains(" trials ("))
        .unwrap_or_default();
    let trials: usize = line.split(' ').next().unwrap().parse().unwrap();
    assert!(
        stdout.contains(&format!("{trials} trials (0 failed)")),
        "{stdout}"
    );
    assert_eq!(
        stderr.trim(),
        format!(
            "warning: --threads 64 for {trials} trials: {} threads would have nothing to do; \
             using {trials}",
            64 - trials
        )
    );
    let (ok, _, stderr) = musclebench(&["run", "force-length", "--threads", "0", "--out", "x"]);
    assert!(!ok && stderr.contains("0 is outside [1, 1024]"), "{stderr}");
}

#[cfg(feature = "rerun")]
#[test]
fn record_writes_one_rerun_recording_per_trial() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let (ok, stdout, stderr) = musclebench(&[
        "run",
        "force-length",
        "--smoke",
        "--quiet",
        "--record",
        "--out",
        out,
    ]);
    assert!(ok, "stdout: {stdout}\nstderr: {stderr}");
    for model in ["mat156", "ehtm", "vexat"] {
        for trial in [
            "isometric_max_n0p80",
            "isometric_max_n1p00",
            "isometric_submax_n1p00",
            "passive_ramp",
        ] {
            let file = dir
                .path()
                .join(format!("recordings/force_length/{model}/{trial}.rrd"));
            let bytes = std::fs::read(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            // A Rerun recording file (RRF2 framing) with more than its header.
            assert_eq!(&bytes[..4], b"RRF2", "{}", file.display());
            assert!(
                bytes.len() > 10_000,
                "{}: only {} bytes",
                file.display(),
                bytes.len()
            );
        }
    }
}
