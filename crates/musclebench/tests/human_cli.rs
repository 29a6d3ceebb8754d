//! `musclebench human` end to end on one sled run and one fall: summary.json with the
//! issue's keys, report.md, the plots and the CSVs; bad arguments are errors.

#[path = "support/report_text.rs"]
mod report_text;
mod support;
use support::{musclebench, musclebench_status};

#[test]
fn one_sled_and_one_fall_write_summary_report_plots_and_csvs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let (ok, stdout, stderr) = musclebench(&[
        "human",
        "--out",
        out,
        "--scenes",
        "sled_2g5,fall_sideways",
        "--models",
        "mat156",
        "--controls",
        "relaxed",
        "--quiet",
    ]);
    assert!(ok, "stdout: {stdout}\nstderr: {stderr}");
    assert!(stdout.contains("2 runs (0 failed)"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let sled = &summary["human"]["sled_2g5"]["mat156"]["relaxed"];
    for key in [
        "head_excursion_m",
        "head_excursion_time_s",
        "t1_excursion_m",
        "pelvis_excursion_m",
        "head_pitch_deg",
        "neck_force_n",
        "neck_force_time_s",
        "neck_moment_n_m",
        "neck_moment_time_s",
    ] {
        assert!(sled[key].is_number(), "{key}: {sled}");
    }
    let fall = &summary["human"]["fall_sideways"]["mat156"]["relaxed"];
    for key in [
        "pelvis_impact_velocity_m_per_s",
        "head_impact_velocity_m_per_s",
        "hand_impact_velocity_m_per_s",
        "time_to_pelvis_contact_s",
        "hip_contact_force_n",
    ] {
        assert!(fall.get(key).is_some(), "{key}: {fall}");
    }
    assert!(fall["time_to_pelvis_contact_s"].as_f64().unwrap() > 0.3);
    assert!(summary["control_settings"]["relaxed_excitation"].as_f64() == Some(0.02));
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert_eq!(report_text::signed_zeros(&report), Vec::<String>::new());
    assert!(report.contains("## sled_2g5") && report.contains("## fall_sideways"));
    // The summary comes first, with the verdict the numbers give against the stated criterion.
    let summary_at = report.find("## Summary").expect("a summary");
    assert!(summary_at < report.find("## sled_2g5").unwrap());
    let x = sled["head_excursion_m"].as_f64().unwrap();
    let verdict = if x < 0.15 {
        format!("below the range by {:.3} m", 0.15 - x)
    } else if x > 0.2 {
        format!("above the range by {:.3} m", x - 0.2)
    } else {
        "within the range".to_string()
    };
    let row = format!("| sled_2g5 | MAT156 | {x:.3} m | 0.15–0.2 m | {verdict} |");
    assert!(report.contains(&row), "{row}\n{report}");
    let pelvis = fall["pelvis_impact_velocity_m_per_s"].as_f64();
    if let Some(v) = pelvis {
        let speed = v.abs();
        let verdict = if speed < 2.14 - 0.63 {
            "1 of 1 outside (1 slower, 0 faster)"
        } else if speed > 2.14 + 0.63 {
            "1 of 1 outside (0 slower, 1 faster)"
        } else {
            "all within one SD"
        };
        let row = format!(
            "| fall_sideways | MAT156 | pelvis | {speed:.2}–{speed:.2} m/s (1 run) | 2.14 ± 0.63 m/s | {verdict} |"
        );
        assert!(report.contains(&row), "{row}\n{report}");
    }
    assert!(
        report.contains("**Where the model falls short:**"),
        "{report}"
    );
    assert!(
        !report.contains("-0.000") && !report.contains("| -0 |"),
        "{report}"
    );
    assert!(report.contains("Choi et al. 2015"));
    for file in [
        "sled_2g5_head_excursion.png",
        "fall_impact_velocities.png",
        "sled_2g5/mat156_relaxed.csv",
        "fall_sideways/mat156_relaxed.csv",
    ] {
        let meta = std::fs::metadata(dir.path().join(file)).unwrap();
        assert!(meta.len() > 100, "{file}");
    }
}

#[test]
fn unknown_scenes_and_control_modes_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let (ok, _, stderr) = musclebench(&["human", "--out", out, "--scenes", "sled_9g"]);
    assert!(!ok);
    assert!(stderr.contains("unknown human scene `sled_9g`"), "{stderr}");
    let (ok, _, stderr) = musclebench(&["human", "--out", out, "--controls", "tense"]);
    assert!(!ok);
    assert!(stderr.contains("unknown control mode `tense`"), "{stderr}");
}

#[test]
fn umat43_reflex_runs_vexat_with_its_own_reflex_and_no_other_model() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    // With another model: an error before any run starts.
    let (ok, stdout, stderr) = musclebench(&[
        "human",
        "--out",
        out,
        "--scenes",
        "sled_2g5",
        "--models",
        "mat156,vexat",
        "--controls",
        "umat43-reflex",
        "--quiet",
    ]);
    assert!(!ok, "{stdout}");
    assert!(
        stderr.contains(
            "control mode `umat43-reflex` runs only with the VEXAT model, not with `mat156`"
        ),
        "{stderr}"
    );
    assert!(!dir.path().join("summary.json").exists());
    let (ok, stdout, stderr) = musclebench(&[
        "human",
        "--out",
        out,
        "--scenes",
        "sled_2g5",
        "--models",
        "vexat",
        "--controls",
        "umat43-reflex",
        "--quiet",
    ]);
    assert!(ok, "stdout: {stdout}\nstderr: {stderr}");
    assert!(stdout.contains("1 runs (0 failed)"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let run = &summary["human"]["sled_2g5"]["vexat"]["umat43-reflex"];
    assert!(run["head_excursion_m"].as_f64().unwrap() > 0.0, "{run}");
    // A neck model's own reflex fires, not before its 25 ms delay.
    assert!(
        run["neck_reflex_onset_s"].as_f64().unwrap() >= 0.025,
        "{run}"
    );
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(report.contains("umat43-reflex"), "{report}");
    assert!(dir.path().join("sled_2g5/vexat_umat43-reflex.csv").exists());
}

#[test]
fn options_outside_their_meaning_are_refused_before_any_work() {
    for (args, expected) in [
        (
            vec![
                "human",
                "--out",
                "/nonexistent/never",
                "--reflex-latency-s=1e9",
            ],
            "1000000000 is outside [0, 1]",
        ),
        (
            vec![
                "human",
                "--out",
                "/nonexistent/never",
                "--reflex-latency-s=-0.01",
            ],
            "-0.01 is outside [0, 1]",
        ),
        (
            vec![
                "human",
                "--out",
                "/nonexistent/never",
                "--reflex-threshold=nan",
            ],
            "NaN is not a finite number >= 0",
        ),
        (
            vec![
                "run",
                "impedance",
                "--out",
                "/nonexistent/never",
                "--coherence-threshold",
                "5",
            ],
            "5 is outside [0, 1]",
        ),
    ] {
        let (ok, _, stderr) = support::musclebench(&args);
        assert!(!ok, "{args:?} accepted");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
}

/// A scene file of the user's own, `name.toml` in `dir`: the committed `base` scene with its
/// body files taken from `scenes/human/`, its models from `models` and `duration_s` of 20 ms.
fn own_scene(dir: &std::path::Path, name: &str, base: &str, models: &std::path::Path) -> String {
    let human = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/human");
    let text = std::fs::read_to_string(human.join(format!("{base}.toml"))).unwrap();
    let mut edited = String::new();
    for line in text.lines() {
        let line = match line.split_once(" = ") {
            Some(("body" | "joints" | "muscles", file)) => format!(
                "{} = {:?}",
                line.split_once(" = ").unwrap().0,
                human.join(file.trim_matches('"')).display().to_string()
            ),
            Some(("models", _)) => format!("models = {:?}", models.display().to_string()),
            Some(("duration_s", _)) => "duration_s = 0.02".to_string(),
            _ => line.to_string(),
        };
        edited.push_str(&line);
        edited.push('\n');
    }
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, edited).unwrap();
    file.display().to_string()
}

/// A batch in which one run fails (its scene names a models folder that does not exist)
/// still runs the others and writes every output, lists the failed run on stderr, in the
/// report, in summary.json and in run_info.json, and exits with status 3.
#[test]
fn a_failed_run_is_listed_and_the_exit_status_is_3() {
    let dir = tempfile::tempdir().unwrap();
    let committed_models =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/human");
    let good = own_scene(dir.path(), "short_sled", "sled_2g5", &committed_models);
    let bad = own_scene(
        dir.path(),
        "no_models",
        "fall_sideways",
        &dir.path().join("missing"),
    );
    let out = dir.path().join("out");
    let scenes = format!("{good},{bad}");
    let (code, stdout, stderr) = musclebench_status(&[
        "human",
        "--out",
        out.to_str().unwrap(),
        "--scenes",
        &scenes,
        "--models",
        "mat156",
        "--controls",
        "off",
        "--quiet",
    ]);
    assert_eq!(code, Some(3), "stdout: {stdout}\nstderr: {stderr}");
    assert!(stdout.contains("2 runs (1 failed)"), "{stdout}");
    assert!(
        stderr.contains("failed: no_models mat156 off: ") && stderr.contains("missing"),
        "{stderr}"
    );
    assert!(stderr.contains("1 of 2 runs failed"), "{stderr}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("no_models"), "{report}");
    assert!(report.contains("## short_sled"), "{report}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(
        summary["human"]["short_sled"]["mat156"]["off"]["head_excursion_m"].is_number(),
        "{summary}"
    );
    assert!(
        summary.to_string().contains("no_models"),
        "summary.json does not list the failed run: {summary}"
    );
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run_info.json")).unwrap()).unwrap();
    assert_eq!(info["failed"].as_array().unwrap().len(), 1, "{info}");
    assert!(out.join("short_sled/mat156_off.csv").is_file());
}

/// Two scenes whose outputs would share a name, and a file that is not a scene, stop the batch
/// before any run, naming the files.
#[test]
fn scene_files_are_checked_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    let models = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/human");
    let own = own_scene(dir.path(), "sled_2g5", "sled_2g5", &models);
    let out = dir.path().join("out");
    let scenes = format!("sled_2g5,{own}");
    let (code, _, stderr) =
        musclebench_status(&["human", "--out", out.to_str().unwrap(), "--scenes", &scenes]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("two scenes are called `sled_2g5`") && stderr.contains(&own),
        "{stderr}"
    );
    let not_a_scene = dir.path().join("notes.toml");
    std::fs::write(&not_a_scene, "title = 3\n").unwrap();
    let (code, _, stderr) = musclebench_status(&[
        "human",
        "--out",
        out.to_str().unwrap(),
        "--scenes",
        not_a_scene.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains(not_a_scene.to_str().unwrap()), "{stderr}");
    assert!(!out.exists(), "nothing is written");
}
