//! `musclebench scene` end to end: the benchmark rig scene against `simulate` on the same
//! input, and the errors of bad scenes.

use std::path::{Path, PathBuf};

mod support;
use support::musclebench;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Runs the rig scene of `model` and `simulate` on the matching example input; every row's
/// force agrees within 1e-3 of the trial's peak force, and the columns are the same.
fn rig_matches_simulate(model: &str) {
    let dir = tempfile::tempdir().unwrap();
    let root = workspace();
    let scene = root.join(format!(
        "scenes/benchmark/hl2002_stretch_9mm_9mmps_{model}.toml"
    ));
    let input = root.join(format!(
        "examples/inputs/hl2002_stretch_9mm_9mmps_{model}.csv"
    ));
    let params = root.join("models/catsoleus/hl2002.toml");
    let simulated = dir.path().join("simulate.csv");
    let scene_out = dir.path().join("scene");
    let (ok, _, err) = musclebench(&[
        "scene",
        scene.to_str().unwrap(),
        "--out",
        scene_out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (ok, _, err) = musclebench(&[
        "simulate",
        "--model",
        model,
        "--params",
        params.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
        "--out",
        simulated.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (rig_header, rig) = read_csv(&scene_out.join("muscle_soleus.csv"));
    let (sim_header, sim) = read_csv(&simulated);
    assert_eq!(rig_header, sim_header);
    assert_eq!(rig.len(), sim.len());
    let peak = sim.iter().map(|r| r[4]).fold(0.0, f64::max);
    assert!(peak > 10.0);
    for (r, s) in rig.iter().zip(&sim) {
        assert!((r[0] - s[0]).abs() < 1e-9, "times {} vs {}", r[0], s[0]);
        assert!(
            (r[1] - s[1]).abs() < 1e-8,
            "length at {}: {} vs {}",
            s[0],
            r[1],
            s[1]
        );
        assert!(
            (r[4] - s[4]).abs() <= 1e-3 * peak,
            "force at {} s: rig {} vs simulate {}",
            s[0],
            r[4],
            s[4]
        );
    }
    // The joint probe follows the driver: +9 mm at the end of the ramp.
    let (_, joint) = read_csv(&scene_out.join("joint_slide.csv"));
    assert!((joint[3380][1] - 0.009).abs() < 1e-8);
}

#[test]
fn mat156_rig_scene_matches_simulate() {
    rig_matches_simulate("mat156");
}

/// A copy of the MAT_156 rig scene in a temporary directory, with `edit` applied to its text
/// (and the URDF and parameter paths made absolute).
fn broken_scene(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let root = workspace().canonicalize().unwrap();
    let text =
        std::fs::read_to_string(root.join("scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml"))
            .unwrap()
            .replace(
                "\"rig.urdf\"",
                &format!("\"{}\"", root.join("scenes/benchmark/rig.urdf").display()),
            )
            .replace(
                "\"../../models/catsoleus/hl2002.toml\"",
                &format!(
                    "\"{}\"",
                    root.join("models/catsoleus/hl2002.toml").display()
                ),
            );
    let path = dir.join("scene.toml");
    std::fs::write(&path, edit(text)).unwrap();
    path
}

fn scene_error(edit: impl Fn(String) -> String) -> String {
    let dir = tempfile::tempdir().unwrap();
    let scene = broken_scene(dir.path(), edit);
    let out = dir.path().join("out");
    let (ok, _, err) = musclebench(&[
        "scene",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!ok, "accepted");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(!out.exists(), "output written for a bad scene");
    err
}

#[test]
fn scene_errors() {
    let err = scene_error(|t| t.replace("link = \"carriage\"", "link = \"carriag\""));
    assert!(
        err.contains("muscle `soleus`, path point 1: the URDF has no link `carriag`"),
        "{err}"
    );
    let err = scene_error(|t| t.replace("model = \"mat156\"", "model = \"hill\""));
    assert!(
        err.contains("[muscles[0]] `model` = \"hill\" is not one of mat156, ehtm, vexat"),
        "{err}"
    );
    let err = scene_error(|t| t.replace("time_step_s = 0.001", "time_step_s = -0.001"));
    assert!(err.contains("`time_step_s` = -0.001 is outside"), "{err}");
    let err = scene_error(|t| t.replace("joint = \"slide\"", "joint = \"hinge\""));
    assert!(
        err.contains("driver of joint `hinge`: the URDF has no joint `hinge`"),
        "{err}"
    );
    let err = scene_error(|t| {
        t.replace(
            "point_m = [0.0, 0.0, 0.0]",
            "point_m = [-0.0452658, 0.0, 0.0]",
        )
    });
    assert!(err.contains("has zero length"), "{err}");
    let err = scene_error(|t| {
        t.replace(
            "solver_iterations = 1\n",
            "solver_iterations = 1\ncolour = 2\n",
        )
    });
    assert!(err.contains("unknown field `colour`"), "{err}");
    // A parameter file that fails validation.
    let dir = tempfile::tempdir().unwrap();
    let params = std::fs::read_to_string(workspace().join("models/catsoleus/hl2002.toml"))
        .unwrap()
        .replacen("damping_n_s = 0.0", "damping_n_s = -1.0", 1);
    let bad_params = dir.path().join("bad.toml");
    std::fs::write(&bad_params, params).unwrap();
    let bad = bad_params.display().to_string();
    let err = scene_error(move |t| {
        let start = t.find("parameters = ").unwrap();
        let end = start + t[start..].find('\n').unwrap();
        format!("{}parameters = \"{bad}\"{}", &t[..start], &t[end..])
    });
    assert!(
        err.contains("bad.toml: [mat156] `damping_n_s` = -1 is outside [0, inf)"),
        "{err}"
    );
    // A malformed URDF.
    let dir2 = tempfile::tempdir().unwrap();
    let urdf = dir2.path().join("broken.urdf");
    std::fs::write(&urdf, "<robot name=\"x\"><link name=\"ground\">").unwrap();
    let urdf_path = urdf.display().to_string();
    let err = scene_error(move |t| {
        let start = t.find("urdf = ").unwrap();
        let end = start + t[start..].find('\n').unwrap();
        format!("{}urdf = \"{urdf_path}\"{}", &t[..start], &t[end..])
    });
    assert!(err.contains("broken.urdf: not a valid URDF"), "{err}");
}

#[test]
fn ehtm_rig_scene_matches_simulate() {
    rig_matches_simulate("ehtm");
}

#[test]
fn vexat_rig_scene_matches_simulate() {
    rig_matches_simulate("vexat");
}

#[test]
fn body_driver_moves_the_carriage_like_the_joint_driver() {
    let dir = tempfile::tempdir().unwrap();
    let by_body = broken_scene(dir.path(), |t| {
        t.replacen(
            "joint = \"slide\"\nwaveform",
            "body = \"carriage\"\nmotion = \"translation\"\naxis = [2.0, 0.0, 0.0]\nwaveform",
            1,
        )
    });
    assert!(
        std::fs::read_to_string(&by_body)
            .unwrap()
            .contains("motion = \"translation\"")
    );
    let by_joint = workspace().join("scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml");
    let mut forces = Vec::new();
    for (name, scene) in [("body", &by_body), ("joint", &by_joint)] {
        let out = dir.path().join(name);
        let (ok, _, err) = musclebench(&[
            "scene",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(ok, "{name}: {err}");
        let (_, rows) = read_csv(&out.join("muscle_soleus.csv"));
        forces.push(rows);
    }
    assert_eq!(forces[0].len(), forces[1].len());
    for (b, j) in forces[0].iter().zip(&forces[1]) {
        assert!(
            (b[1] - j[1]).abs() < 1e-12,
            "length at {}: {} vs {}",
            j[0],
            b[1],
            j[1]
        );
        assert!(
            (b[4] - j[4]).abs() < 1e-9,
            "force at {}: {} vs {}",
            j[0],
            b[4],
            j[4]
        );
    }
    // A driver of a link that does not exist.
    let err = scene_error(|t| {
        t.replacen(
            "joint = \"slide\"\nwaveform",
            "body = \"wheel\"\nmotion = \"rotation\"\naxis = [0.0, 0.0, 1.0]\nwaveform",
            1,
        )
    });
    assert!(
        err.contains("driver of body `wheel`: the URDF has no link `wheel`"),
        "{err}"
    );
}

#[test]
fn a_muscle_leaving_its_range_is_reported_once() {
    // The MAT_156 rig shortened by 38 mm over 10 s: its stretch ratio λ = L / l_ref falls below
    // the first abscissa of its active force-length table, 0.198847, where L = 0.198847 ×
    // 0.0485957 m (HL2002 l_ref; ehtm_mat156.md §A.4), i.e. after a shortening of
    // 0.0452658 − 0.198847 × 0.0485957 m, at t = that / 0.0038 m/s; the first 1e-4 s
    // sub-step after it is the first one outside.
    let dir = tempfile::tempdir().unwrap();
    let scene = broken_scene(dir.path(), |text| {
        text.replace("to = 0.009", "to = -0.038")
            .replace("start_s = 2.38", "start_s = 0.0")
            .replace("end_s = 3.38", "end_s = 10.0")
            .replace("duration_s = 13.38", "duration_s = 10.0")
    });
    let out = dir.path().join("out");
    let (ok, _, err) = musclebench(&[
        "scene",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let crossing_s: f64 = (0.0452658 - 0.198847 * 0.0485957) / 0.0038;
    let first_s = (crossing_s / 1e-4).ceil() * 1e-4;
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let v = &summary["validity"]["soleus"];
    assert_eq!(v["kind"], "fibre_shorter_than_active_curve", "{summary}");
    let first = v["first_time_s"].as_f64().unwrap();
    assert!((first - first_s).abs() < 1e-9, "{first} vs {first_s}");
    // Every later sub-step to 10 s is outside: (10 − first) / 1e-4 + 1 of them.
    let steps = v["steps_outside"].as_u64().unwrap();
    assert_eq!(
        steps,
        ((10.0 - first_s) / 1e-4).round() as u64 + 1,
        "{summary}"
    );
    let warnings: Vec<_> = err.lines().filter(|l| l.starts_with("warning:")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(warnings[0].contains("muscle `soleus`"), "{err}");

    // The unchanged scene stays in range: an empty validity and no warning.
    let scene = broken_scene(dir.path(), |text| text);
    let out = dir.path().join("out_in_range");
    let (ok, _, err) = musclebench(&[
        "scene",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["validity"], serde_json::json!({}), "{summary}");
    assert!(!err.contains("warning:"), "{err}");
}

/// A human scene file given to `scene` is an error that says which command runs it.
#[test]
fn a_human_scene_file_is_pointed_to_the_human_command() {
    let dir = tempfile::tempdir().unwrap();
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/human/sled_2g5.toml"
    );
    let (ok, _, stderr) = musclebench(&["scene", file, "--out", dir.path().to_str().unwrap()]);
    assert!(!ok);
    assert!(
        stderr.contains(&format!(
            "{file} is a human scene file: run it with `musclebench human --scenes {file}`"
        )),
        "{stderr}"
    );
}

/// Without the `rerun` feature, `--record` is refused before any work with the command that
/// builds a binary that can record.
#[cfg(not(feature = "rerun"))]
#[test]
fn record_without_rerun_names_the_build_that_can() {
    let dir = tempfile::tempdir().unwrap();
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml"
    );
    let out = dir.path().join("out");
    let rrd = dir.path().join("rig.rrd");
    let (ok, _, stderr) = musclebench(&[
        "scene",
        file,
        "--out",
        out.to_str().unwrap(),
        "--record",
        rrd.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(
        stderr.contains("cargo build --release --locked -p musclebench --features rerun")
            && stderr.contains("scripts/record.sh"),
        "{stderr}"
    );
    assert!(!out.exists() && !rrd.exists(), "nothing is written");
    for command in [
        vec!["run", "force-length", "--smoke", "--record"],
        vec!["human", "--scenes", "sled_2g5", "--record"],
    ] {
        let mut args = command.clone();
        args.extend(["--out", out.to_str().unwrap()]);
        let (ok, _, stderr) = musclebench(&args);
        assert!(
            !ok && stderr.contains("--features rerun"),
            "{command:?}: {stderr}"
        );
        assert!(!out.exists(), "{command:?}: nothing is written");
    }
}
