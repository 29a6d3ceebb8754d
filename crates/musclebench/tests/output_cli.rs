//! How the commands write their outputs (`musclebench::output`): exit codes of runs that
//! failed, all-or-nothing folders and files under SIGINT, SIGTERM and SIGKILL, `run_info.json`,
//! stale files removed and other commands' files kept, mode 0644, outputs that would overwrite
//! inputs and folders that cannot be written refused before any work.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_musclebench"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Every file below `dir` (relative path, `/` separated) with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, out);
            } else {
                let relative = path.strip_prefix(root).unwrap();
                let name = relative
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect::<Vec<_>>()
                    .join("/");
                out.insert(name, std::fs::read(&path).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn names(snapshot: &BTreeMap<String, Vec<u8>>) -> Vec<&str> {
    snapshot.keys().map(String::as_str).collect()
}

fn run_info(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("run_info.json")).unwrap()).unwrap()
}

/// The cheap benchmark run: the force-length smoke trials of `models`.
fn force_length(out: &Path, models: &str, extra: &[&str]) -> Output {
    let mut args = vec![
        "run",
        "force-length",
        "--smoke",
        "--quiet",
        "--models",
        models,
        "--out",
        s(out),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

fn assert_success(output: &Output) {
    assert!(
        output.status.success(),
        "stdout: {}\nstderr: {}",
        text(&output.stdout),
        text(&output.stderr)
    );
}

#[test]
fn a_run_writes_run_info_beside_a_summary_that_does_not_change_between_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    assert_success(&force_length(&out, "mat156", &["--threads", "1"]));
    let first = snapshot(&out);
    let info = run_info(&out);
    assert_eq!(info["command"], "run");
    assert_eq!(info["complete"], true);
    assert_eq!(info["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(info["failed"], serde_json::json!([]));
    let line: Vec<&str> = info["command_line"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    assert_eq!(&line[1..4], ["run", "force-length", "--smoke"]);
    for key in ["started_utc", "finished_utc"] {
        let time = info[key].as_str().unwrap();
        assert_eq!(time.len(), "2026-01-01T00:00:00Z".len(), "{time}");
        assert!(time.ends_with('Z'), "{time}");
    }
    // The list is every file of the folder but run_info.json itself, summary.json last.
    let listed: Vec<&str> = info["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(listed.last(), Some(&"summary.json"));
    let mut sorted = listed.clone();
    sorted.sort();
    let mut expected = names(&first);
    expected.retain(|n| *n != "run_info.json");
    assert_eq!(sorted, expected);
    assert!(listed.contains(&"report.md"), "{listed:?}");
    // summary.json holds no run information: the same bytes from another run on two threads.
    assert_success(&force_length(&out, "mat156", &["--threads", "2"]));
    let second = snapshot(&out);
    assert_eq!(first["summary.json"], second["summary.json"]);
    assert_eq!(names(&first), names(&second));
}

/// Starts a long run into `out` and sends it `signal` once it has started writing (VEXAT's
/// force-length trials on one thread: seconds of work, where MAT_156's took 0.4 s, too little
/// to be sure of catching it mid-run).
fn interrupted_run(out: &Path, signal: &str) -> std::process::ExitStatus {
    let mut child = bin()
        .args([
            "run",
            "force-length",
            "--quiet",
            "--threads",
            "1",
            "--models",
            "vexat",
            "--out",
            s(out),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let staging = out.join(".musclebench-run.partial");
    let started = Instant::now();
    while !staging.exists() {
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "no staging folder"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    // Mid-run: the trials take seconds.
    std::thread::sleep(Duration::from_millis(300));
    assert!(child.try_wait().unwrap().is_none(), "finished too soon");
    if signal == "KILL" {
        child.kill().unwrap();
    } else {
        let sent = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
    }
    child.wait().unwrap()
}

#[test]
fn an_interrupted_or_failed_run_leaves_the_previous_results_as_they_were() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    assert_success(&force_length(&out, "mat156", &[]));
    let before = snapshot(&out);
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let status = interrupted_run(&out, signal);
        assert_eq!(status.code(), Some(code), "SIG{signal}");
        let after = snapshot(&out);
        assert_eq!(names(&after), names(&before), "SIG{signal}");
        assert!(after == before, "SIG{signal} changed a file");
        assert!(
            std::fs::read_dir(&out).unwrap().all(|e| !e
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with(".musclebench")),
            "SIG{signal} left a temporary folder"
        );
    }
    // SIGKILL cannot be handled: the staging folder stays, everything else is as it was.
    let status = interrupted_run(&out, "KILL");
    assert!(!status.success());
    let staging = out.join(".musclebench-run.partial");
    assert!(staging.is_dir());
    let mut after = snapshot(&out);
    after.retain(|name, _| !name.starts_with(".musclebench-run.partial/"));
    assert!(after == before, "SIGKILL changed a file");
    // A run that fails (a data file it cannot read, found after the trials ran) exits
    // non-zero, leaves the results as they were and removes the killed run's staging folder.
    let data = dir.path().join("data");
    std::fs::create_dir_all(data.join("force_length")).unwrap();
    for name in [
        "RodeSiebertHerzogBlickhan2009_Fig4.csv",
        "ScottBrownLoeb1996_Fig3.csv",
        "RackWestbury1969_Fig8.csv",
    ] {
        std::fs::write(data.join("force_length").join(name), "series,curve\nS1,x\n").unwrap();
    }
    let failed = force_length(&out, "mat156", &["--data", s(&data)]);
    assert!(!failed.status.success());
    assert_eq!(failed.status.code(), Some(1));
    let stderr = text(&failed.stderr);
    assert!(
        stderr.contains("RodeSiebertHerzogBlickhan2009_Fig4.csv"),
        "{stderr}"
    );
    let after = snapshot(&out);
    assert!(after == before, "{:?}", names(&after));
    assert!(!staging.exists(), "the killed run's staging folder stayed");
}

#[test]
fn stale_files_go_and_other_commands_files_stay() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    // The main job's layout: `run` into results/, another command (`human` there, the cheaper
    // `moment-arms` here) into results/human/, and a file of the user's.
    assert_success(&force_length(&out, "mat156,ehtm", &[]));
    let human = out.join("human");
    assert_success(&moment_arms(&human));
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let human_files = snapshot(&human);
    let both = snapshot(&out);
    let ehtm: Vec<&str> = names(&both)
        .into_iter()
        .filter(|n| n.starts_with("force_length/ehtm/"))
        .collect();
    assert!(!ehtm.is_empty());
    // Again with one model: EHTM's trial CSVs were the last run's and go, with their folder.
    assert_success(&force_length(&out, "mat156", &[]));
    let after = snapshot(&out);
    for name in &ehtm {
        assert!(!after.contains_key(*name), "{name} stayed");
    }
    assert!(!out.join("force_length/ehtm").exists());
    assert_eq!(after["notes.txt"], b"mine");
    assert!(snapshot(&human) == human_files, "human's files changed");
    // Everything else the second run wrote is listed, and nothing else but the kept files.
    let listed: Vec<String> = run_info(&out)["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    for name in names(&after) {
        let kept = name == "notes.txt" || name == "run_info.json" || name.starts_with("human/");
        assert_eq!(listed.iter().any(|l| l == name), !kept, "{name}");
    }
    // And another command into its folder leaves `run`'s files alone.
    assert_success(&moment_arms(&human));
    let last = snapshot(&out);
    for (name, bytes) in &after {
        if !name.starts_with("human/") {
            assert_eq!(last.get(name), Some(bytes), "{name}");
        }
    }
}

/// `moment-arms` of the human knee into `out`: a cheap command writing a folder.
fn moment_arms(out: &Path) -> Output {
    run(&[
        "moment-arms",
        s(&workspace().join("scenes/human/sled_2g5.toml")),
        "--muscle",
        "all",
        "--coordinate",
        "knee_r",
        "--from",
        "0",
        "--to",
        "1",
        "--steps",
        "3",
        "--out",
        s(out),
    ])
}

/// The files of `dir` and below whose mode is not 0644.
#[cfg(unix)]
fn not_0644(dir: &Path) -> Vec<(String, u32)> {
    use std::os::unix::fs::PermissionsExt;
    snapshot(dir)
        .keys()
        .filter_map(|name| {
            let mode = std::fs::metadata(dir.join(name))
                .unwrap()
                .permissions()
                .mode()
                & 0o777;
            (mode != 0o644).then(|| (name.clone(), mode))
        })
        .collect()
}

#[cfg(unix)]
#[test]
fn outputs_get_mode_0644_whatever_the_umask() {
    let dir = tempfile::tempdir().unwrap();
    let root = workspace();
    let out = dir.path().join("sim/out.csv");
    let under_umask = |args: &[&str]| {
        let mut line = format!("umask 077; exec '{}'", env!("CARGO_BIN_EXE_musclebench"));
        for a in args {
            line.push_str(&format!(" '{a}'"));
        }
        Command::new("sh").args(["-c", &line]).output().unwrap()
    };
    let params = root.join("models/catsoleus/hl2002.toml");
    let input = root.join("examples/inputs/hl2002_stretch_9mm_9mmps_mat156.csv");
    assert_success(&under_umask(&[
        "simulate",
        "--model",
        "mat156",
        "--params",
        s(&params),
        "--input",
        s(&input),
        "--out",
        s(&out),
    ]));
    assert_eq!(not_0644(out.parent().unwrap()), []);
    let moment_arms = dir.path().join("arms");
    assert_success(&under_umask(&[
        "moment-arms",
        s(&root.join("scenes/human/sled_2g5.toml")),
        "--muscle",
        "all",
        "--coordinate",
        "knee_r",
        "--from",
        "0",
        "--to",
        "1",
        "--steps",
        "3",
        "--out",
        s(&moment_arms),
    ]));
    assert_eq!(not_0644(&moment_arms), []);
    assert_eq!(
        names(&snapshot(&moment_arms)),
        ["moment_arms.csv", "moment_arms.png", "run_info.json"]
    );
}

#[test]
fn an_output_over_an_input_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let root = workspace();
    let params = dir.path().join("hl2002.toml");
    let input = dir.path().join("input.csv");
    std::fs::copy(root.join("models/catsoleus/hl2002.toml"), &params).unwrap();
    std::fs::copy(
        root.join("examples/inputs/hl2002_stretch_9mm_9mmps_mat156.csv"),
        &input,
    )
    .unwrap();
    let before = snapshot(dir.path());
    // The same file, also spelt another way.
    let other_spelling = dir.path().join(".").join("input.csv");
    for out in [&input, &params, &other_spelling] {
        let output = run(&[
            "simulate",
            "--model",
            "mat156",
            "--params",
            s(&params),
            "--input",
            s(&input),
            "--out",
            s(out),
        ]);
        assert_eq!(output.status.code(), Some(1));
        let stderr = text(&output.stderr);
        assert!(stderr.contains("would overwrite the input"), "{stderr}");
        assert!(snapshot(dir.path()) == before, "{out:?}");
    }
    // A benchmark output folder inside the data folder it reads.
    let data = dir.path().join("data");
    std::fs::create_dir(&data).unwrap();
    let started = Instant::now();
    let output = force_length(&data.join("results"), "mat156", &["--data", s(&data)]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = text(&output.stderr);
    assert!(stderr.contains("is inside the input folder"), "{stderr}");
    assert!(started.elapsed() < Duration::from_secs(2), "did work first");
    assert!(!data.join("results").exists());
}

/// Whether this process can write into a folder of mode 0555 (root can).
#[cfg(unix)]
fn permissions_enforced(dir: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    let probe = dir.join("probe");
    std::fs::create_dir(&probe).unwrap();
    std::fs::set_permissions(&probe, std::fs::Permissions::from_mode(0o555)).unwrap();
    let enforced = std::fs::write(probe.join("x"), "").is_err();
    let _ = std::fs::remove_file(probe.join("x"));
    enforced
}

#[cfg(unix)]
#[test]
fn an_unwritable_output_folder_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let out = if permissions_enforced(dir.path()) {
        dir.path().join("probe/results")
    } else {
        // As root: a folder below a regular file.
        std::fs::write(dir.path().join("file"), "").unwrap();
        dir.path().join("file/results")
    };
    // Every trial of the force-length experiment: far more than a second of work.
    let started = Instant::now();
    let output = run(&[
        "run",
        "force-length",
        "--quiet",
        "--models",
        "mat156",
        "--out",
        s(&out),
    ]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = text(&output.stderr);
    assert!(stderr.contains("cannot create"), "{stderr}");
    assert!(stderr.contains("results"), "{stderr}");
    assert!(started.elapsed() < Duration::from_secs(2), "did work first");
    let output = run(&[
        "human",
        "--out",
        s(&out),
        "--scenes",
        "sled_5g",
        "--models",
        "vexat",
        "--quiet",
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(started.elapsed() < Duration::from_secs(4), "did work first");
}

#[test]
fn an_interrupted_simulate_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let root = workspace();
    let out = dir.path().join("out.csv");
    for signal in ["INT", "TERM"] {
        // A step far below the model's: millions of steps, seconds of work.
        let mut child = bin()
            .args([
                "simulate",
                "--model",
                "mat156",
                "--params",
                s(&root.join("models/catsoleus/hl2002.toml")),
                "--input",
                s(&root.join("examples/inputs/hl2002_stretch_9mm_9mmps_mat156.csv")),
                "--dt",
                "1e-7",
                "--out",
                s(&out),
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let temporary = dir.path().join(".out.csv.musclebench-partial");
        let started = Instant::now();
        while !temporary.exists() {
            assert!(started.elapsed() < Duration::from_secs(30), "no temporary");
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_millis(100));
        assert!(child.try_wait().unwrap().is_none(), "finished too soon");
        let sent = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        assert!(!child.wait().unwrap().success());
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert!(left.is_empty(), "SIG{signal} left {left:?}");
    }
}
