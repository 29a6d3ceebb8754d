//! The README's `musclebench` commands, run as written: every fenced ```` ```sh ```` block of
//! `README.md` whose text names `musclebench` is turned into runnable commands, each is run
//! with the built binary from the workspace root, and each must exit 0 and write what the
//! README says it writes. A README edit that documents a command that does not work fails here.
//!
//! How a synopsis becomes a command (each rule is a function below):
//!
//! * **Lines.** Lines ending in `\` are joined with the next; blank lines and `#` comments are
//!   dropped; every remaining line of a block is one command.
//! * **Binary.** `musclebench` and `cargo run --release -p musclebench --` are replaced by the
//!   binary cargo built for this test (`CARGO_BIN_EXE_musclebench`); any other first word is an
//!   error.
//! * **Optional parts** in `[...]` (nested too) are dropped; **alternatives** `<a|b|c>` take the
//!   first, `a`.
//! * **Placeholders.** The value of `--out` (`DIR`, `OUT.csv`, `results/...`) and the file of
//!   `scene --record FILE` become a path of the same file name in a fresh temporary folder, so
//!   that nothing is written into the workspace. `--params FILE` becomes the committed
//!   `models/catsoleus/hl2002.toml`, which holds a table for each cat model (checked for the
//!   model of `--model`); `--input IN.csv` becomes a 0.2 s record written into the temporary
//!   folder with the columns the README documents (`time_s,path_length_m,activation`), at the
//!   initial path length of the model's committed HL2002 example input
//!   (`examples/inputs/hl2002_stretch_9mm_9mmps_<model>.csv`). Any other placeholder (a word in
//!   capitals such as `N` or `FILE.toml`, `...`, a `results/` path) or a path that does not
//!   exist in the workspace is an error.
//! * **Small inputs.** Each subcommand gets [`small_inputs`] appended (replacing any of the
//!   same flag the command names) so that the whole file runs in seconds in the dev profile:
//!   `run --smoke --quiet`; `human --scenes sled_2g5 --models mat156 --controls off --quiet`
//!   (one 0.3 s sled run); `simulate`, `scene` and `moment-arms` as written (their inputs are
//!   already small). A subcommand without an entry there is an error.
//! * **Recording.** A command with `--record` (`--record FILE` for `scene`), in a build without
//!   the crate's `rerun` feature, must fail with [`musclebench::NO_RERUN`] on stderr and create
//!   no output folder; it is then run again without `--record` to check its other outputs. With
//!   the feature it must succeed and write non-empty `.rrd` files.
//!
//! The test fails, never skips, when the README has fewer such blocks than [`BLOCKS_TODAY`],
//! when a rule above does not apply, or when a command fails or misses an output. Measured on
//! the 2-core development machine in the dev profile: 3.3-4.4 s (the human run 2.6 s of it);
//! 6.6 s with `--all-features` (`scene --record` then writes its recording).

use std::path::{Path, PathBuf};
use std::process::Output;

#[path = "support/png.rs"]
mod png;
#[path = "support/process.rs"]
mod process;

use benchmark::trial::workspace_root;
use png::assert_png;

/// The number of fenced `sh` blocks naming `musclebench` in the README when this test was
/// written (`run`, `simulate`, `scene`, `moment-arms`, `human`): fewer means one was lost.
const BLOCKS_TODAY: usize = 5;

/// The invocations of the program the README uses, replaced by the built binary.
const INVOCATIONS: [&[&str]; 2] = [
    &["musclebench"],
    &["cargo", "run", "--release", "-p", "musclebench", "--"],
];

/// The first columns of every trial CSV of `run`, of `simulate`'s output and of a scene's
/// muscle probe (README: "exactly `simulate`'s columns").
const TRIAL_COLUMNS: &str = "time_s,path_length_m,path_velocity_m_per_s,activation,force_n";

/// The committed parameter file `--params FILE` stands for: one table per cat model.
const CAT_PARAMS: &str = "models/catsoleus/hl2002.toml";

/// The span of the generated `IN.csv`, s.
const INPUT_SPAN_S: f64 = 0.2;

/// The rows of `simulate`'s output for [`INPUT_SPAN_S`] at its documented default output
/// rate of 1 kHz, both ends included.
const SIMULATE_ROWS: usize = 201;

/// The experiments of `run all`, as `run` names them on its command line.
const EXPERIMENTS: [&str; 4] = [
    "force-length",
    "force-velocity",
    "active-lengthening",
    "impedance",
];

/// The models every command runs by default.
const MODELS: [&str; 3] = ["mat156", "ehtm", "vexat"];

/// A flag and its value (`None` for a switch).
type Arg = (&'static str, Option<&'static str>);

/// The arguments that keep a subcommand's run short in the dev profile; an error names a
/// subcommand this test does not know.
fn small_inputs(subcommand: &str) -> Result<&'static [Arg], String> {
    match subcommand {
        "run" => Ok(&[("--smoke", None), ("--quiet", None)]),
        "human" => Ok(&[
            ("--scenes", Some("sled_2g5")),
            ("--models", Some("mat156")),
            ("--controls", Some("off")),
            ("--quiet", None),
        ]),
        "simulate" | "scene" | "moment-arms" => Ok(&[]),
        other => Err(format!(
            "unknown subcommand `{other}`: give it its small inputs and output checks here"
        )),
    }
}

/// Whether `--record` takes a file (`scene`) rather than being a switch (`run`, `human`).
fn record_takes_file(subcommand: &str) -> bool {
    subcommand == "scene"
}

/// The text of every fenced ```` ```sh ```` block of `markdown`, in order.
fn sh_blocks(markdown: &str) -> Result<Vec<String>, String> {
    let mut blocks = Vec::new();
    let mut open: Option<Vec<&str>> = None;
    for line in markdown.lines() {
        let fence = line.trim();
        match &mut open {
            None if fence == "```sh" => open = Some(Vec::new()),
            None => {}
            Some(lines) if fence.starts_with("```") => {
                blocks.push(lines.join("\n"));
                open = None;
            }
            Some(lines) => lines.push(line),
        }
    }
    match open {
        Some(_) => Err("a ```sh block is not closed".into()),
        None => Ok(blocks),
    }
}

/// The commands of a block: continued lines joined, comments and blank lines dropped, runs of
/// spaces made one.
fn commands(block: &str) -> Vec<String> {
    let mut commands = Vec::new();
    let mut current = String::new();
    let mut finish = |command: &mut String| {
        if !command.trim().is_empty() {
            commands.push(command.split_whitespace().collect::<Vec<_>>().join(" "));
        }
        command.clear();
    };
    for line in block.lines() {
        let line = line.trim();
        let line = if line.starts_with('#') {
            ""
        } else {
            line.find(" #").map_or(line, |at| &line[..at])
        };
        match line.trim_end().strip_suffix('\\') {
            Some(start) => {
                current.push_str(start);
                current.push(' ');
            }
            None => {
                current.push_str(line);
                finish(&mut current);
            }
        }
    }
    finish(&mut current);
    commands
}

/// `line` without its optional parts `[...]`, nested ones included.
fn drop_optional(line: &str) -> Result<String, String> {
    let mut kept = String::new();
    let mut depth = 0usize;
    for c in line.chars() {
        match c {
            '[' => depth += 1,
            ']' => {
                depth = depth
                    .checked_sub(1)
                    .ok_or_else(|| format!("unbalanced `]` in `{line}`"))?
            }
            _ if depth == 0 => kept.push(c),
            _ => {}
        }
    }
    if depth != 0 {
        return Err(format!("unbalanced `[` in `{line}`"));
    }
    Ok(kept)
}

/// `line` with each choice `<a|b|c>` replaced by its first alternative `a`.
fn first_alternatives(line: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = line;
    while let Some(open) = rest.find('<') {
        out.push_str(&rest[..open]);
        let close = rest[open..]
            .find('>')
            .ok_or_else(|| format!("unclosed `<` in `{line}`"))?;
        let choice = &rest[open + 1..open + close];
        out.push_str(choice.split('|').next().unwrap_or_default());
        rest = &rest[open + close + 1..];
    }
    out.push_str(rest);
    if out.contains(['|', '>']) {
        return Err(format!("a `|` or `>` outside a choice in `{line}`"));
    }
    Ok(out)
}

/// The arguments of a README command after the program's name: optional parts dropped, the
/// first alternatives taken, the invocation of [`INVOCATIONS`] removed.
fn synopsis_args(line: &str) -> Result<Vec<String>, String> {
    let line = first_alternatives(&drop_optional(line)?)?;
    let words: Vec<&str> = line.split_whitespace().collect();
    let invocation = INVOCATIONS
        .iter()
        .find(|i| words.starts_with(i))
        .ok_or_else(|| format!("`{line}` does not start with one of {INVOCATIONS:?}"))?;
    Ok(words[invocation.len()..]
        .iter()
        .map(|w| w.to_string())
        .collect())
}

/// Whether a word stands for something the reader supplies: capitals with an optional
/// extension (`N`, `DIR`, `IN.csv`, `FILE.toml`), an ellipsis, or an output path under
/// `results/`.
fn is_placeholder(word: &str) -> bool {
    let stem = word.split('.').next().unwrap_or_default();
    let capitals = stem.chars().any(|c| c.is_ascii_uppercase())
        && stem
            .chars()
            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_');
    capitals || word.contains("...") || word.contains('…') || word.starts_with("results/")
}

/// Whether a word names a file or folder (and so must exist in the workspace).
fn is_path(word: &str) -> bool {
    !word.starts_with('-')
        && (word.contains('/')
            || [".toml", ".csv", ".rrd", ".urdf", ".json", ".md"]
                .iter()
                .any(|e| word.ends_with(e)))
}

/// The value after the first `flag` in `args`.
fn value_of<'a>(args: &'a [String], flag: &str) -> Option<&'a str> {
    let at = args.iter().position(|a| a == flag)?;
    args.get(at + 1).map(String::as_str)
}

/// `path` in `tmp` under its own file name: an output that lands in the temporary folder.
fn in_temp(tmp: &Path, path: &str) -> String {
    tmp.join(file_name(Path::new(path))).display().to_string()
}

/// The committed parameter file for `--params FILE` with `--model model`.
fn params_file(root: &Path, model: Option<&str>) -> Result<String, String> {
    let model = model.ok_or("`--params FILE` without `--model`")?;
    let text = std::fs::read_to_string(root.join(CAT_PARAMS)).map_err(|e| e.to_string())?;
    if !text.lines().any(|l| l.trim() == format!("[{model}]")) {
        return Err(format!("{CAT_PARAMS} has no `[{model}]` table"));
    }
    Ok(root.join(CAT_PARAMS).display().to_string())
}

/// Writes the `IN.csv` of `--input` for `--model model` into `tmp`: constant length at the
/// model's initial path length, activation 0, then 1 from 0.1 s, stretched by 1 mm by the end.
fn input_file(root: &Path, tmp: &Path, name: &str, model: Option<&str>) -> Result<String, String> {
    let model = model.ok_or("`--input IN.csv` without `--model`")?;
    let example = root.join(format!(
        "examples/inputs/hl2002_stretch_9mm_9mmps_{model}.csv"
    ));
    let text = std::fs::read_to_string(&example)
        .map_err(|e| format!("no example input for `{model}`: {}: {e}", example.display()))?;
    let mut lines = text.lines().map(|l| l.split(',').collect::<Vec<_>>());
    let header = lines.next().unwrap_or_default();
    let column = header
        .iter()
        .position(|c| *c == "path_length_m")
        .ok_or("the example input has no path_length_m")?;
    let length: f64 = lines
        .next()
        .and_then(|row| row.get(column)?.parse().ok())
        .ok_or("the example input has no first path length")?;
    let half = INPUT_SPAN_S / 2.0;
    let csv = format!(
        "time_s,path_length_m,activation\n0,{length},0\n{half},{length},1\n{INPUT_SPAN_S},{},1\n",
        length + 1e-3
    );
    let path = in_temp(tmp, name);
    std::fs::write(&path, csv).map_err(|e| e.to_string())?;
    Ok(path)
}

/// The command a README line stands for, runnable: placeholders replaced (outputs in `tmp`),
/// [`small_inputs`] appended. An error names the rule that does not apply.
fn runnable(line: &str, root: &Path, tmp: &Path) -> Result<Vec<String>, String> {
    let args = synopsis_args(line)?;
    let subcommand = args.first().ok_or("no subcommand")?.clone();
    let small = small_inputs(&subcommand)?;
    let model = value_of(&args, "--model");
    let mut out = vec![subcommand.clone()];
    for (i, word) in args.iter().enumerate().skip(1) {
        let word = match args[i - 1].as_str() {
            "--out" => in_temp(tmp, word),
            "--record" if record_takes_file(&subcommand) => in_temp(tmp, word),
            "--params" if is_placeholder(word) => params_file(root, model)?,
            "--input" if is_placeholder(word) => input_file(root, tmp, word, model)?,
            _ if is_placeholder(word) => {
                return Err(format!("placeholder `{word}` not handled by this test"));
            }
            _ if is_path(word) && !root.join(word).exists() => {
                return Err(format!(
                    "`{word}` is not in the workspace (a placeholder this test does not handle?)"
                ));
            }
            _ => word.clone(),
        };
        out.push(word);
    }
    for (flag, value) in small {
        out = without(&out, flag, value.is_some());
        out.push(flag.to_string());
        out.extend(value.map(str::to_string));
    }
    Ok(out)
}

/// `args` without any `flag` (and its value, when `takes_value`).
fn without(args: &[String], flag: &str, takes_value: bool) -> Vec<String> {
    let mut kept = Vec::new();
    let mut words = args.iter();
    while let Some(word) = words.next() {
        if word == flag {
            if takes_value {
                words.next();
            }
        } else {
            kept.push(word.clone());
        }
    }
    kept
}

/// Runs the built binary with `args` from the workspace root; a panic (exit 70) fails at once.
fn musclebench(args: &[String]) -> Output {
    process::musclebench_output(&workspace_root(), args)
}

/// Runs `args` and asserts that they succeed.
fn run_ok(line: &str, args: &[String]) {
    let output = musclebench(args);
    assert!(
        output.status.success(),
        "README command `{line}` as `musclebench {}` exited with {}\nstdout: {}\nstderr: {}",
        args.join(" "),
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

/// Every file under `dir`, recursively.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            files.extend(files_under(&path));
        } else {
            files.push(path);
        }
    }
    files
}

/// The files directly in `dir` whose names end in `ext`.
fn files_in(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.to_string_lossy().ends_with(ext))
        .collect();
    files.sort();
    files
}

/// The file name of `path`.
fn file_name(path: &Path) -> String {
    path.file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
}

/// The text of `path`, or a failure naming it.
fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The JSON of `path`.
fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&read(path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Asserts that `path` is a CSV whose header starts with `columns` and that has more than one
/// data row.
fn assert_csv(path: &Path, columns: &str) {
    let text = read(path);
    assert!(
        text.starts_with(columns),
        "{} does not start with `{columns}`",
        path.display()
    );
    assert!(text.lines().count() > 2, "{} has no rows", path.display());
}

/// Asserts that `out` holds the `run_info.json` of a complete `subcommand` that lists files
/// which all exist.
fn assert_run_info(out: &Path, subcommand: &str) {
    let info = json(&out.join("run_info.json"));
    assert_eq!(info["command"], subcommand, "{}", out.display());
    assert_eq!(info["complete"], true, "{}", out.display());
    let files = info["files"].as_array().expect("run_info.json lists files");
    assert!(!files.is_empty());
    for file in files {
        let file = out.join(file.as_str().expect("a file name"));
        assert!(file.is_file(), "run_info.json lists {}", file.display());
    }
}

/// The comma-separated values of `flag`, else `default`.
fn list_of(args: &[String], flag: &str, default: &[&str]) -> Vec<String> {
    value_of(args, flag).map_or_else(
        || default.iter().map(|d| d.to_string()).collect(),
        |v| v.split(',').map(str::to_string).collect(),
    )
}

/// Asserts that a successful `args` wrote what the README documents for its subcommand.
fn assert_outputs(args: &[String], readme: &str) {
    let subcommand = args[0].as_str();
    let out = PathBuf::from(value_of(args, "--out").expect("every command has --out"));
    match subcommand {
        "run" => {
            let experiment = args[1].as_str();
            let experiments = if experiment == "all" {
                EXPERIMENTS.to_vec()
            } else {
                vec![experiment]
            };
            let summary = json(&out.join("summary.json"));
            assert!(read(&out.join("report.md")).starts_with('#'));
            for experiment in experiments {
                let folder = experiment.replace('-', "_");
                let pngs = files_in(&out.join(&folder), ".png");
                assert!(!pngs.is_empty(), "no figure of {experiment}");
                for png in pngs {
                    assert_png(&png);
                    let name = file_name(&png);
                    assert!(readme.contains(&name), "the README does not list {name}");
                }
                for model in list_of(args, "--models", &MODELS) {
                    assert!(summary[&folder][&model].is_object(), "{folder}.{model}");
                    let csvs = files_in(&out.join(&folder).join(&model), ".csv");
                    assert!(!csvs.is_empty(), "no trial CSV of {folder}/{model}");
                    csvs.iter().for_each(|c| assert_csv(c, TRIAL_COLUMNS));
                }
            }
            assert_run_info(&out, subcommand);
        }
        "simulate" => {
            assert_csv(&out, TRIAL_COLUMNS);
            assert_eq!(read(&out).lines().count(), 1 + SIMULATE_ROWS);
        }
        "scene" => {
            let probes = files_in(&out, ".csv");
            let muscles: Vec<_> = probes
                .iter()
                .filter(|p| file_name(p).starts_with("muscle_"))
                .collect();
            assert!(!muscles.is_empty(), "no muscle probe in {probes:?}");
            muscles.iter().for_each(|m| assert_csv(m, TRIAL_COLUMNS));
            assert!(json(&out.join("summary.json"))["steps"].as_u64() > Some(0));
            assert_run_info(&out, subcommand);
        }
        "moment-arms" => {
            assert_csv(
                &out.join("moment_arms.csv"),
                "muscle,coordinate,coordinate_rad,length_m,moment_arm_m\n",
            );
            assert_png(&out.join("moment_arms.png"));
            assert_run_info(&out, subcommand);
        }
        "human" => {
            let summary = json(&out.join("summary.json"));
            let report = read(&out.join("report.md"));
            for scene in list_of(args, "--scenes", &musclebench::human::HUMAN_SCENES) {
                assert!(report.contains(&format!("## {scene}")), "report: {scene}");
                for model in list_of(args, "--models", &MODELS) {
                    for control in list_of(
                        args,
                        "--controls",
                        &human_scene::ControlMode::ALL.map(|c| c.name()),
                    ) {
                        let run = &summary["human"][&scene][&model][&control];
                        assert!(
                            run.is_object() && run.get("failed").is_none(),
                            "{scene}.{model}.{control}: {run}"
                        );
                        let csv = out.join(&scene).join(format!("{model}_{control}.csv"));
                        assert_csv(&csv, "time_s,");
                    }
                }
            }
            let plots = files_in(&out, ".png");
            assert!(!plots.is_empty(), "no plot");
            plots.iter().for_each(|p| assert_png(p));
            assert_run_info(&out, subcommand);
        }
        other => panic!("no output checks for `{other}`"),
    }
    if args.iter().any(|a| a == "--record") {
        let recordings = match value_of(args, "--record") {
            Some(file) if record_takes_file(subcommand) => vec![PathBuf::from(file)],
            _ => files_under(&out.join("recordings")),
        };
        assert!(!recordings.is_empty(), "no recording in {}", out.display());
        for rrd in recordings {
            let size = std::fs::metadata(&rrd).map_or(0, |m| m.len());
            assert!(size > 0, "{} is missing or empty", rrd.display());
        }
    }
}

/// Runs one README command and checks its outputs; a `--record` without the `rerun` feature
/// must be refused with the rebuild hint, and the rest of the command is then checked alone.
fn check_command(line: &str, args: &[String], readme: &str) {
    let records = args.iter().any(|a| a == "--record");
    if records && !cfg!(feature = "rerun") {
        let output = musclebench(args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            output.status.code().is_some_and(|c| c != 0) && stderr.contains(musclebench::NO_RERUN),
            "`{line}` without the rerun feature: {} {stderr}",
            output.status
        );
        let out = value_of(args, "--out").expect("every command has --out");
        assert!(!Path::new(out).exists(), "a refused --record created {out}");
        let args = without(args, "--record", record_takes_file(&args[0]));
        run_ok(line, &args);
        assert_outputs(&args, readme);
    } else {
        run_ok(line, args);
        assert_outputs(args, readme);
    }
}

#[test]
fn every_musclebench_command_of_the_readme_runs_and_writes_its_outputs() {
    let root = workspace_root();
    let readme = read(&root.join("README.md"));
    let blocks: Vec<String> = sh_blocks(&readme)
        .expect("the README's fences")
        .into_iter()
        .filter(|b| b.contains("musclebench"))
        .collect();
    assert!(
        blocks.len() >= BLOCKS_TODAY,
        "the README has {} ```sh blocks naming musclebench, {BLOCKS_TODAY} when this test was \
         written",
        blocks.len()
    );
    let mut ran = 0;
    for block in &blocks {
        let lines = commands(block);
        assert!(!lines.is_empty(), "no command in the block\n{block}");
        for line in lines {
            let tmp = tempfile::tempdir().unwrap();
            let args = runnable(&line, &root, tmp.path())
                .unwrap_or_else(|e| panic!("README command `{line}`: {e}"));
            let started = std::time::Instant::now();
            check_command(&line, &args, &readme);
            eprintln!(
                "{:.1} s: musclebench {}",
                started.elapsed().as_secs_f64(),
                args.join(" ")
            );
            ran += 1;
        }
    }
    eprintln!("{ran} commands of {} blocks ran", blocks.len());
}

#[test]
fn optional_parts_are_dropped_and_first_alternatives_taken() {
    let line = "musclebench run <a|b> --out DIR [--controls x,y[,z]] [--smoke]";
    assert_eq!(synopsis_args(line).unwrap(), ["run", "a", "--out", "DIR"]);
    let cargo = "cargo run --release -p musclebench -- human --out results/human [--quiet]";
    assert_eq!(
        synopsis_args(cargo).unwrap(),
        ["human", "--out", "results/human"]
    );
    assert!(synopsis_args("bash scripts/record.sh scene FILE.toml").is_err());
    assert!(synopsis_args("musclebench run [--smoke").is_err());
    assert!(synopsis_args("musclebench run all | tee log").is_err());
}

#[test]
fn continued_lines_are_joined_and_comments_dropped() {
    let block = concat!(
        "# a comment # with a hash\n",
        "musclebench scene a.toml \\\n",
        "    --out DIR   # the folder\n",
        "\n",
        "musclebench human --out DIR",
    );
    assert_eq!(
        commands(block),
        [
            "musclebench scene a.toml --out DIR",
            "musclebench human --out DIR"
        ]
    );
}

#[test]
fn unhandled_placeholders_and_unknown_subcommands_are_errors() {
    let root = workspace_root();
    let tmp = tempfile::tempdir().unwrap();
    for line in [
        "musclebench run all --out DIR --threads N",
        "musclebench run all --out DIR --data DIR",
        "musclebench human --out DIR --scenes path/to/own_scene.toml",
        "musclebench scene results/rig.toml --out DIR",
        "musclebench scene FILE.toml --out DIR",
        "musclebench simulate --params FILE --input IN.csv --out OUT.csv",
        "musclebench frobnicate --out DIR",
    ] {
        assert!(
            runnable(line, &root, tmp.path()).is_err(),
            "`{line}` was accepted"
        );
    }
    let args = runnable(
        "musclebench run force-length --out results --smoke",
        &root,
        tmp.path(),
    )
    .unwrap();
    assert_eq!(args.iter().filter(|a| *a == "--smoke").count(), 1);
    assert_eq!(
        value_of(&args, "--out"),
        Some(&*in_temp(tmp.path(), "results"))
    );
}
