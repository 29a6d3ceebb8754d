//! `musclebench simulate` end to end: the binary on small inputs, its output format, the
//! spec's MAT_156 values (`ehtm_mat156.md` E.4, E.5) through the command line, and its errors.

use std::path::{Path, PathBuf};
use std::process::Command;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn params(variant: &str) -> PathBuf {
    workspace().join(format!("models/catsoleus/{variant}.toml"))
}

struct Run {
    success: bool,
    stdout: String,
    stderr: String,
}

fn simulate(args: &[&str]) -> Run {
    let output = Command::new(env!("CARGO_BIN_EXE_musclebench"))
        .arg("simulate")
        .args(args)
        .output()
        .expect("the binary runs");
    assert_ne!(
        output.status.code(),
        Some(70),
        "musclebench simulate {args:?} panicked: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    Run {
        success: output.status.success(),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Parses an output CSV into its header and rows of numbers.
fn read_output(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn isometric_run_format_and_force() {
    let dir = tempfile::tempdir().unwrap();
    // Prescribed activation 1 at the HL2002 rigid-tendon length lp0 = 0.0452658 m.
    let input = write(
        dir.path(),
        "in.csv",
        "time_s,path_length_m,activation\n0,0.0452658,1\n0.01,0.0452658,1\n",
    );
    let out = dir.path().join("out.csv");
    let run = simulate(&[
        "--model",
        "mat156",
        "--params",
        s(&params("hl2002")),
        "--input",
        s(&input),
        "--out",
        s(&out),
    ]);
    assert!(run.success, "{}", run.stderr);
    assert!(
        run.stdout.contains("100 steps of 0.0001 s, 11 rows"),
        "{}",
        run.stdout
    );
    let (header, rows) = read_output(&out);
    assert_eq!(
        header,
        [
            "time_s",
            "path_length_m",
            "path_velocity_m_per_s",
            "activation",
            "force_n",
            "excitation_filter_stage",
            "activation_filter_stage"
        ]
    );
    // Default output: 1 kHz, i.e. every 10th step of 1e-4 s, from t = 0 to t = 0.01 s.
    assert_eq!(rows.len(), 11);
    for (i, row) in rows.iter().enumerate() {
        assert!((row[0] - i as f64 * 1e-3).abs() < 1e-15);
        assert_eq!(row[3], 1.0);
        // E.4: isometric force at lp0 with a = 1 is 21.441466379 N (printed to 1e-9).
        assert!((row[4] - 21.441466379).abs() < 5e-10, "{}", row[4]);
    }
}

#[test]
fn force_velocity_trial_matches_e5() {
    // E.5, HL1997 force_velocity_04: lp0 + 4 mm until 1.51969 s, to lp0 over 0.17046 s,
    // stimulation 0 until 0.341 s and 1 from 0.342 s, through the activation filter.
    let dir = tempfile::tempdir().unwrap();
    let lp0 = 0.0360127;
    let start = 1.51969;
    let end = start + 0.17046;
    let input = write(
        dir.path(),
        "fv04.csv",
        &format!(
            "time_s,path_length_m,excitation\n0,{l},0\n0.341,{l},0\n0.342,{l},1\n{start},{l},1\n\
             {end},{lp0},1\n4.1,{lp0},1\n",
            l = lp0 + 0.004
        ),
    );
    let out = dir.path().join("fv04_out.csv");
    let run = simulate(&[
        "--model",
        "mat156",
        "--params",
        s(&params("hl1997")),
        "--input",
        s(&input),
        "--out",
        s(&out),
        "--every",
        "1",
    ]);
    assert!(run.success, "{}", run.stderr);
    let (_, rows) = read_output(&out);
    for (t, expected) in [
        (1.5, 39.593505992),
        (1.6, 15.066327577),
        (2.0, 35.185198439),
        (4.1, 35.185198439),
    ] {
        let row = &rows[(t / 1e-4_f64).round() as usize];
        assert!((row[0] - t).abs() < 1e-9);
        let error = ((row[4] - expected) / expected).abs();
        assert!(
            error < 1e-9,
            "t = {t}: {} vs {expected} ({error:.1e})",
            row[4]
        );
    }
    // The velocity column is the backward difference of the path length.
    let ramp = &rows[16000];
    assert!((ramp[2] + 0.004 / 0.17046).abs() < 1e-9, "{}", ramp[2]);
}

#[test]
fn dt_and_every_options() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(
        dir.path(),
        "in.csv",
        "time_s,path_length_m,excitation\n0,0.0452658,0\n0.1,0.0452658,1\n",
    );
    let out = dir.path().join("out.csv");
    let run = simulate(&[
        "--model",
        "mat156",
        "--params",
        s(&params("hl2002")),
        "--input",
        s(&input),
        "--out",
        s(&out),
        "--dt",
        "0.001",
        "--every",
        "5",
    ]);
    assert!(run.success, "{}", run.stderr);
    let (_, rows) = read_output(&out);
    assert_eq!(rows.len(), 21);
    assert!((rows[1][0] - 0.005).abs() < 1e-15);
}

/// Runs an input that must be rejected; checks the exit status, that the message is one line
/// naming the file and containing `expected`, and that no output file is left behind.
fn rejected(input_text: &str, expected: &str) {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "bad.csv", input_text);
    let out = dir.path().join("out.csv");
    let run = simulate(&[
        "--model",
        "mat156",
        "--params",
        s(&params("hl2002")),
        "--input",
        s(&input),
        "--out",
        s(&out),
    ]);
    assert!(!run.success, "accepted: {input_text}");
    let message = run.stderr.trim_end();
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.contains("bad.csv"), "{message}");
    assert!(
        message.contains(expected),
        "{message}\nexpected: {expected}"
    );
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["bad.csv"], "files left behind");
}

#[test]
fn input_errors() {
    rejected(
        "time_s,activation\n0,1\n1,1\n",
        "missing column `path_length_m`",
    );
    rejected(
        "time_s,path_length_m\n0,0.05\n1,0.05\n",
        "missing column `activation` or `excitation`",
    );
    rejected(
        "time_s,path_length_m,activation,excitation\n0,0.05,0,0\n1,0.05,0,0\n",
        "both `activation` and `excitation`",
    );
    rejected(
        "time_s,path_length_m,activation\n0,0.05,0\n1,0.05,0\n0.5,0.05,0\n",
        "line 4, column `time_s`: 0.5 does not increase",
    );
    rejected(
        "time_s,path_length_m,activation\n0,0.05,0\n0,0.05,0\n",
        "line 3, column `time_s`: 0 does not increase",
    );
    rejected(
        "time_s,path_length_m,activation\n0,0.05,0\n1,NaN,0\n",
        "line 3, column `path_length_m`: `NaN` is not a finite number",
    );
    rejected(
        "time_s,path_length_m,activation\n0,0.05,0\n1,-0.01,0\n",
        "line 3, column `path_length_m`: -0.01 must be finite and positive",
    );
    rejected(
        "time_s,path_length_m,activation\n0,0.05,0\n1,0.05,1.5\n",
        "line 3, column `activation`: 1.5 must lie in [0, 1]",
    );
    rejected(
        "time_s,path_length_m,activation\n0,0.05,0\n",
        "has 1 data rows, needs at least 2",
    );
    rejected(
        "time_s,path_length_m,activation\n0,0.05,0\n1,0.05\n",
        "line 3",
    );
    rejected(
        "time_s,path_length_m,activation,activation\n0,0.05,0,1\n1,0.05,0,1\n",
        "column `activation` twice",
    );
    // 1e300 s at MAT_156's reference step of 1e-4 s: 1e304 steps.
    rejected(
        "time_s,path_length_m,activation\n0,0.05,0\n1e300,0.05,0\n",
        "would not finish in a day",
    );
    // A record shorter than one reference step: no step.
    rejected(
        "time_s,path_length_m,activation\n0,0.05,0\n0.00005,0.05,0\n",
        "longer than the input record",
    );
}

#[test]
fn parameter_errors() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(
        dir.path(),
        "in.csv",
        "time_s,path_length_m,activation\n0,0.05,0\n0.01,0.05,0\n",
    );
    let text = std::fs::read_to_string(params("hl2002")).unwrap();
    let broken = text.replacen(
        "peak_isometric_force_n = 21.476803",
        "peak_isometric_force_n = -1.0",
        1,
    );
    assert_ne!(broken, text);
    let bad = write(dir.path(), "bad.toml", &broken);
    let out = dir.path().join("out.csv");
    let run = simulate(&[
        "--model",
        "mat156",
        "--params",
        s(&bad),
        "--input",
        s(&input),
        "--out",
        s(&out),
    ]);
    assert!(!run.success);
    assert!(
        run.stderr
            .contains("bad.toml: [mat156] `peak_isometric_force_n` = -1 is outside (0, 1e6]"),
        "{}",
        run.stderr
    );
    assert!(!out.exists());
    let no_table = write(
        dir.path(),
        "empty.toml",
        "description = \"x\"\nvariant = \"y\"\n",
    );
    let run = simulate(&[
        "--model",
        "mat156",
        "--params",
        s(&no_table),
        "--input",
        s(&input),
        "--out",
        s(&out),
    ]);
    assert!(!run.success);
    assert!(
        run.stderr.contains("empty.toml: has no [mat156] table"),
        "{}",
        run.stderr
    );
}

#[test]
fn an_error_and_its_sources_print_on_one_line_once() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(
        dir.path(),
        "in.csv",
        "time_s,path_length_m,activation\n0,0.05,0\n0.01,0.05,0\n",
    );
    let out = dir.path().join("out.csv");
    // A TOML parser error spans several lines; the message and its source chain do not.
    let bad = write(dir.path(), "bad.toml", "description = \nvariant = \"y\"\n");
    let run = simulate(&[
        "--model",
        "mat156",
        "--params",
        s(&bad),
        "--input",
        s(&input),
        "--out",
        s(&out),
    ]);
    assert!(!run.success);
    let message = run.stderr.trim_end();
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.contains("bad.toml: not valid TOML: "), "{message}");
    assert_eq!(message.matches("TOML parse error").count(), 1, "{message}");
    // The operating system's error is the source and part of the message: printed once.
    let missing = dir.path().join("missing.csv");
    let run = simulate(&[
        "--model",
        "mat156",
        "--params",
        s(&params("hl2002")),
        "--input",
        s(&missing),
        "--out",
        s(&out),
    ]);
    assert!(!run.success);
    let message = run.stderr.trim_end();
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.contains("missing.csv: cannot read: "), "{message}");
    assert_eq!(message.matches("(os error").count(), 1, "{message}");
}

#[test]
fn every_model_writes_unique_columns() {
    // Regression: a state called `activation` duplicated the activation column.
    let dir = tempfile::tempdir().unwrap();
    for (model, length) in [
        ("mat156", 0.0452658),
        ("ehtm", 0.0817025),
        ("vexat", 0.0817025),
    ] {
        let input = write(
            dir.path(),
            &format!("{model}.csv"),
            &format!("time_s,path_length_m,activation\n0,{length},1\n0.002,{length},1\n"),
        );
        let out = dir.path().join(format!("{model}_out.csv"));
        let run = simulate(&[
            "--model",
            model,
            "--params",
            s(&params("hl2002")),
            "--input",
            s(&input),
            "--out",
            s(&out),
        ]);
        assert!(run.success, "{model}: {}", run.stderr);
        let (header, rows) = read_output(&out);
        let mut unique = header.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(
            unique.len(),
            header.len(),
            "{model}: duplicate columns in {header:?}"
        );
        assert_eq!(rows.len(), 3, "{model}");
    }
}
