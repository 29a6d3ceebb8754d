//! The results do not depend on the number of worker threads: `summary.json` and every CSV
//! that `musclebench run` (every experiment, smoke trial set) and `musclebench human` (one
//! scene, two models, two control modes) write are byte-identical at one and at two threads.

use std::collections::BTreeMap;
use std::path::Path;

mod support;
use support::musclebench;

/// Runs `musclebench` with `args` followed by `--threads threads --out out`; it must succeed.
fn run(args: &[&str], threads: &str, out: &Path) {
    let mut all = args.to_vec();
    all.extend([
        "--quiet",
        "--threads",
        threads,
        "--out",
        out.to_str().unwrap(),
    ]);
    let (ok, stdout, stderr) = musclebench(&all);
    assert!(
        ok,
        "musclebench {all:?}\nstdout: {stdout}\nstderr: {stderr}"
    );
}

/// `summary.json` and every CSV under `dir`, by path relative to it, as bytes.
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(folder) = pending.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|e| e == "csv")
                || path.file_name().is_some_and(|n| n == "summary.json")
            {
                let name = path.strip_prefix(dir).unwrap().display().to_string();
                files.insert(name, std::fs::read(&path).unwrap());
            }
        }
    }
    files
}

/// Runs `args` at one and at two threads; the results must be the same bytes. Returns the
/// summary.
fn same_at_one_and_two_threads(args: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    run(args, "1", &one);
    run(args, "2", &two);
    let (one, two) = (results(&one), results(&two));
    assert_eq!(
        one.keys().collect::<Vec<_>>(),
        two.keys().collect::<Vec<_>>(),
        "the same files"
    );
    for (name, bytes) in &one {
        assert!(
            *bytes == two[name],
            "{name} differs between one and two threads"
        );
    }
    serde_json::from_slice(&one["summary.json"]).unwrap()
}

#[test]
fn every_experiment_is_byte_identical_at_one_and_two_threads() {
    let summary = same_at_one_and_two_threads(&["run", "all", "--smoke"]);
    for experiment in [
        "force_length",
        "force_velocity",
        "active_lengthening",
        "impedance",
    ] {
        for model in ["mat156", "ehtm", "vexat"] {
            assert!(
                summary[experiment][model].is_object(),
                "{experiment}.{model} is in the summary"
            );
        }
    }
}

#[test]
fn the_human_batch_is_byte_identical_at_one_and_two_threads() {
    let summary = same_at_one_and_two_threads(&[
        "human",
        "--scenes",
        "sled_2g5",
        "--models",
        "mat156,ehtm",
        "--controls",
        "relaxed,reflex",
    ]);
    for model in ["mat156", "ehtm"] {
        for control in ["relaxed", "reflex"] {
            assert!(
                summary["human"]["sled_2g5"][model][control].is_object(),
                "{model}.{control} is in the summary"
            );
        }
    }
}
