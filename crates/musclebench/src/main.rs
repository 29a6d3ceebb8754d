//! `musclebench`: drive the muscle models from the command line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Parser, Subcommand, ValueEnum};
use muscle::{Initialization, ModelId, ModelOptions, Registry};
use musclebench::scene::run_scene;
use musclebench::simulate::{SimulateOptions, simulate};

#[derive(Parser)]
#[command(
    name = "musclebench",
    version,
    about = "Three muscle models (MAT_156, EHTM, VEXAT): the cat-soleus benchmark of Millard et \
             al. 2024, one muscle or many in a Rapier world, and human-body sled and fall scenes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the human-body scenes (frontal sled at 2.5 g and 5 g, sideways and backward falls)
    /// for every model and control mode: summary.json, report.md, plots, one CSV per run.
    Human {
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// The models, comma separated.
        #[arg(
            long,
            value_delimiter = ',',
            value_parser = ModelParser(Registry::builtin()),
            default_values_t = Registry::builtin().models().to_vec()
        )]
        models: Vec<ModelId>,
        /// The control modes, comma separated (off, relaxed, braced, reflex; and
        /// umat43-reflex, VEXAT's own reflex, with --models vexat only).
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "off,relaxed,braced,reflex"
        )]
        controls: Vec<String>,
        /// The scenes, comma separated: names of scenes/human/, or paths of scene files of
        /// the same form (ending in .toml).
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "sled_2g5,sled_5g,fall_sideways,fall_backward"
        )]
        scenes: Vec<String>,
        /// Reflex latency, s (at most 1 s: human stretch reflexes take 20-100 ms).
        #[arg(
            long,
            default_value_t = human_scene::ControlSettings::default().reflex_latency_s,
            value_parser = musclebench::options::number_within(0.0, human_scene::MAX_REFLEX_LATENCY_S)
        )]
        reflex_latency_s: f64,
        /// Reflex threshold, optimal fibre lengths per second.
        #[arg(
            long,
            default_value_t = human_scene::ControlSettings::default().reflex_threshold_lo_per_s,
            value_parser = musclebench::options::non_negative()
        )]
        reflex_threshold: f64,
        /// Use the modes' uniform levels as they are, without adjusting them per muscle to
        /// hold the initial posture (the head then sinks under its weight).
        #[arg(long)]
        uniform_levels: bool,
        /// Also write one Rerun recording per run into OUT/recordings/<scene>/.
        #[arg(long)]
        record: bool,
        /// Worker threads [default: one per core, at most one per run].
        #[arg(long, value_parser = musclebench::options::count_within(1, MAX_THREADS))]
        threads: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Run the benchmark of the study: every trial of an experiment (or of all four) for each
    /// model on the one-muscle rig, the paper's analyses, summary.json, report.md, figures.
    Run {
        /// force-length, force-velocity, active-lengthening, impedance or all.
        experiment: String,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// The models, comma separated.
        #[arg(
            long,
            value_delimiter = ',',
            value_parser = ModelParser(Registry::builtin()),
            default_values_t = Registry::builtin().models().to_vec()
        )]
        models: Vec<ModelId>,
        /// Experimental data directory [default: $MUSCLEBENCH_DATA, else ../shared/data
        /// beside the workspace].
        #[arg(long)]
        data: Option<PathBuf>,
        /// Also write one Rerun recording per trial into OUT/recordings/.
        #[arg(long)]
        record: bool,
        /// Worker threads [default: one per core, at most one per trial].
        #[arg(long, value_parser = musclebench::options::count_within(1, MAX_THREADS))]
        threads: Option<usize>,
        /// Run the reduced trial set of the test suite instead of every trial.
        #[arg(long)]
        smoke: bool,
        /// Coherence-squared threshold of the impedance band (the published scripts: 0.5; the
        /// paper's text: 0.67); a squared coherence lies in [0, 1].
        #[arg(long, default_value_t = 0.5, value_parser = musclebench::options::number_within(0.0, 1.0))]
        coherence_threshold: f64,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Drive one muscle with a prescribed path length and activation or excitation history.
    Simulate {
        /// The model.
        #[arg(long, value_parser = ModelParser(Registry::builtin()))]
        model: ModelId,
        /// Parameter file holding the model's table (e.g. models/catsoleus/hl2002.toml).
        #[arg(long)]
        params: PathBuf,
        /// Input CSV: time_s, path_length_m and either activation or excitation.
        #[arg(long)]
        input: PathBuf,
        /// Output CSV: time, inputs, activation, force and the model's states.
        #[arg(long)]
        out: PathBuf,
        /// Time step in seconds, in [1e-9, 0.1] [default: the model's reference step].
        #[arg(long, value_parser = musclebench::options::number_within(1e-9, 0.1))]
        dt: Option<f64>,
        /// Write every N-th step [default: round(0.001 s / dt), i.e. 1 kHz].
        #[arg(long, value_parser = musclebench::options::count_within(1, usize::MAX))]
        every: Option<usize>,
        /// Resample the control column at N evenly spaced times first, as LS-DYNA does with
        /// the curves a material reads (the benchmark decks: 100) [default: off].
        #[arg(long)]
        resample: Option<usize>,
        /// Start-up behaviour: as the original binary behaves, or as intended (VEXAT only).
        #[arg(long, value_enum, default_value_t = Init::AsCompiled)]
        init: Init,
    },
    /// Moment arms of the muscles of a scene (a `scene` file or a human scene file) about one
    /// rotational joint coordinate over a range: moment_arms.csv and moment_arms.png.
    MomentArms {
        /// The scene file (e.g. scenes/human/sled_2g5.toml).
        scene: PathBuf,
        /// A muscle's name, or `all`.
        #[arg(long)]
        muscle: String,
        /// The coordinate: a hinge's name, or `<ball joint>.z`, `.x` or `.y`.
        #[arg(long)]
        coordinate: String,
        /// First value of the coordinate, rad (within ±2π).
        #[arg(long, allow_hyphen_values = true, value_parser = musclebench::options::number_within(-std::f64::consts::TAU, std::f64::consts::TAU))]
        from: f64,
        /// Last value of the coordinate, rad (within ±2π).
        #[arg(long, allow_hyphen_values = true, value_parser = musclebench::options::number_within(-std::f64::consts::TAU, std::f64::consts::TAU))]
        to: f64,
        /// Number of evenly spaced values, 1 (`--from` alone) to 100000.
        #[arg(long, default_value_t = 50, value_parser = musclebench::options::count_within(1, 100_000))]
        steps: usize,
        /// Every other coordinate at 0 instead of at the scene's initial pose.
        #[arg(long)]
        zero_pose: bool,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
    },
    /// Run a scene file (URDF skeleton, muscles, drivers) headless and write its probes as CSV.
    Scene {
        /// The scene file (e.g. scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml).
        file: PathBuf,
        /// Output directory for the probe CSVs.
        #[arg(long)]
        out: PathBuf,
        /// Also write a Rerun recording (.rrd) of the run: bodies, muscle lines, force plots.
        #[arg(long)]
        record: Option<PathBuf>,
        /// Start-up behaviour of the models: as compiled, or as intended (VEXAT only).
        #[arg(long, value_enum, default_value_t = Init::AsCompiled)]
        init: Init,
    },
}

/// Parses a model's name into the model of a registry; `--help` lists the registry's models.
#[derive(Clone)]
struct ModelParser(Registry);

impl ModelParser {
    fn values(&self) -> impl Iterator<Item = PossibleValue> + '_ {
        self.0
            .models()
            .iter()
            .map(|m| PossibleValue::new(m.name()).help(m.display_name()))
    }
}

impl TypedValueParser for ModelParser {
    type Value = ModelId;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<ModelId, clap::Error> {
        let name = PossibleValuesParser::new(self.values()).parse_ref(cmd, arg, value)?;
        self.0
            .get(&name)
            .ok_or_else(|| clap::Error::new(clap::error::ErrorKind::InvalidValue).with_cmd(cmd))
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(self.values()))
    }
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Init {
    AsCompiled,
    Intended,
}

/// The exit code of an internal error (a panic): `EX_SOFTWARE` of BSD's sysexits.
const EXIT_INTERNAL_ERROR: i32 = 70;

/// Exit status of a command that finished and wrote its outputs but some of whose runs failed
/// (listed on stderr, in the report and in `run_info.json`).
const SOME_FAILED: u8 = 3;

fn main() -> ExitCode {
    // A panic is a bug whatever the input: one line asking for a report, and exit code 70
    // (the default hook's backtrace hint and exit code 101 would read as a normal failure).
    std::panic::set_hook(Box::new(|info| {
        let location = info
            .location()
            .map_or_else(String::new, |l| format!(" at {}:{}", l.file(), l.line()));
        let message = info
            .payload()
            .downcast_ref::<&str>()
            .map(|m| m.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        eprintln!(
            "musclebench: internal error{location}: {message} (this is a bug: please report it \
             with the command line that caused it)"
        );
        musclebench::output::remove_pending_outputs_and_exit(EXIT_INTERNAL_ERROR);
    }));
    let cli = Cli::parse();
    if let Err(e) = musclebench::output::handle_signals() {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    match run(cli) {
        Ok(code) => code,
        Err(error) => {
            eprintln!(
                "error: {}",
                muscle::params::error_chain_line(error.as_ref())
            );
            ExitCode::FAILURE
        }
    }
}

impl Command {
    /// Whether the command was asked to write a Rerun recording.
    fn records(&self) -> bool {
        match self {
            Command::Human { record, .. } | Command::Run { record, .. } => *record,
            Command::Scene { record, .. } => record.is_some(),
            _ => false,
        }
    }
}

/// The most worker threads `--threads` accepts.
const MAX_THREADS: usize = 1024;

/// Lists `failed` (of `total` `jobs`) on stderr: `SUCCESS` when there are none, else
/// [`SOME_FAILED`].
fn exit_for_failures(failed: &[String], total: usize, jobs: &str) -> ExitCode {
    if failed.is_empty() {
        return ExitCode::SUCCESS;
    }
    for line in failed {
        eprintln!("failed: {line}");
    }
    eprintln!("{} of {total} {jobs} failed", failed.len());
    ExitCode::from(SOME_FAILED)
}

/// `<out>/summary.json, report.md, run_info.json and N other files` for the files a command
/// wrote into `out`.
fn written(out: &std::path::Path, files: &[std::path::PathBuf]) -> String {
    const NAMED: [&str; 3] = ["summary.json", "report.md", "run_info.json"];
    // The folder as the output code spells it: that of run_info.json, the last file.
    let folder = files.last().and_then(|f| f.parent());
    let named = files
        .iter()
        .filter(|f| {
            f.parent() == folder && f.file_name().is_some_and(|n| NAMED.iter().any(|m| n == *m))
        })
        .count();
    format!(
        "{}/summary.json, report.md, run_info.json and {} other files",
        out.display(),
        files.len() - named
    )
}

/// Runs the command: `SUCCESS`, or [`SOME_FAILED`] where some of its runs failed.
fn run(cli: Cli) -> Result<ExitCode, Box<dyn std::error::Error>> {
    // A recording this build cannot make is refused before any work (and any folder).
    if !cfg!(feature = "rerun") && cli.command.records() {
        return Err(format!("--record: {}", musclebench::NO_RERUN).into());
    }
    match cli.command {
        Command::Human {
            out,
            models,
            controls,
            scenes,
            reflex_latency_s,
            reflex_threshold,
            uniform_levels,
            record,
            threads,
            quiet,
        } => {
            let mut modes = Vec::new();
            for c in &controls {
                modes.push(human_scene::ControlMode::from_name(c).ok_or_else(|| {
                    format!(
                        "unknown control mode `{c}` (off, relaxed, braced, reflex, umat43-reflex)"
                    )
                })?);
            }
            let settings = human_scene::ControlSettings {
                reflex_latency_s,
                reflex_threshold_lo_per_s: reflex_threshold,
                hold_posture: !uniform_levels,
                ..Default::default()
            };
            let report = musclebench::human::run_human(&musclebench::human::HumanOptions {
                out: out.clone(),
                scenes,
                models,
                controls: modes,
                settings,
                threads: threads.unwrap_or(0),
                progress_bar: !quiet,
                record,
            })?;
            for r in &report.results {
                let run = format!("{} {} {}", r.scene, r.model, r.control.name());
                for (muscle, v) in &r.validity {
                    eprintln!("{}", musclebench::validity::warning_line(&run, muscle, v));
                }
            }
            let failed: Vec<String> = report.failed.iter().map(|f| f.line()).collect();
            let total = report.results.len() + report.failed.len();
            println!(
                "{total} runs ({} failed) in {:.1} s; wrote {}",
                failed.len(),
                report.wall_time_s,
                written(&out, &report.files)
            );
            Ok(exit_for_failures(&failed, total, "runs"))
        }
        Command::Run {
            experiment,
            out,
            models,
            data,
            record,
            threads,
            smoke,
            coherence_threshold,
            quiet,
        } => {
            let report = musclebench::run::run(&musclebench::run::BenchmarkOptions {
                experiment,
                out: out.clone(),
                models,
                data,
                record,
                threads: threads.unwrap_or(0),
                smoke,
                coherence_threshold,
                progress_bar: !quiet,
            })?;
            match &report.data {
                benchmark::data::DataLocation::Found { dir, how } => {
                    println!("experimental data: {} ({how})", dir.display())
                }
                benchmark::data::DataLocation::Missing(why) => println!(
                    "experimental data not found: {why}; the simulations and model-only metrics ran, the comparisons were skipped"
                ),
            }
            let failed: Vec<String> = report.summary.failed.iter().map(|f| f.line()).collect();
            println!(
                "{} trials ({} failed) in {:.1} s; wrote {}",
                report.summary.trials,
                failed.len(),
                report.wall_time_s,
                written(&out, &report.summary.files)
            );
            Ok(exit_for_failures(&failed, report.summary.trials, "trials"))
        }
        Command::Simulate {
            model,
            params,
            input,
            out,
            dt,
            every,
            resample,
            init,
        } => {
            let initialization = initialization(init);
            let summary = simulate(&SimulateOptions {
                model,
                params,
                input,
                out: out.clone(),
                dt_s: dt,
                every,
                resample,
                model_options: ModelOptions { initialization },
            })?;
            if let Some(warning) = &summary.warning {
                eprintln!("warning: {warning}");
            }
            let peak = summary.peak_force.map_or_else(
                || "no force computed".to_string(),
                |(f, t)| format!("peak force {f:.6} N at t = {t:.4} s"),
            );
            println!(
                "{model}: {} steps of {} s, {} rows written to {}; {peak}",
                summary.steps,
                summary.dt_s,
                summary.rows,
                out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::MomentArms {
            scene,
            muscle,
            coordinate,
            from,
            to,
            steps,
            zero_pose,
            out,
        } => {
            let summary = musclebench::moment_arms::moment_arms(
                &musclebench::moment_arms::MomentArmOptions {
                    scene,
                    muscle,
                    coordinate: coordinate.clone(),
                    from_rad: from,
                    to_rad: to,
                    steps,
                    zero_pose,
                    out,
                },
            )?;
            if summary.muscles.is_empty() {
                println!("no muscle's length depends on `{coordinate}`");
            }
            println!(
                "{} muscles about `{coordinate}`, {} rows; wrote {}",
                summary.muscles.len(),
                summary.rows,
                file_list(&summary.files)
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Scene {
            file,
            out,
            record,
            init,
        } => {
            let options = ModelOptions {
                initialization: initialization(init),
            };
            let scene = rapier_actuator::SceneFile::load(&file).map_err(|e| {
                // A human scene file is run by `human`: say so rather than list the fields.
                if human_scene::HumanSceneFile::load(&file).is_ok() {
                    format!(
                        "{} is a human scene file: run it with `musclebench human --scenes {}`",
                        file.display(),
                        file.display()
                    )
                    .into()
                } else {
                    Box::<dyn std::error::Error>::from(e)
                }
            })?;
            // Unusual but legal settings, before the run.
            for warning in scene.warnings() {
                eprintln!("warning: {}: {warning}", file.display());
            }
            let summary = run_scene(scene, &out, &options, record.as_deref(), |_, _| {})?;
            for (muscle, v) in &summary.validity {
                eprintln!(
                    "{}",
                    musclebench::validity::warning_line(&file.display().to_string(), muscle, v)
                );
            }
            if let Some(path) = &record {
                println!("recording written to {}", path.display());
            }
            println!(
                "{}: {} rigid steps; wrote {}",
                file.display(),
                summary.steps,
                file_list(&summary.files)
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// The files written, for the closing line of a command.
fn file_list(files: &[PathBuf]) -> String {
    files
        .iter()
        .map(|f| f.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

fn initialization(init: Init) -> Initialization {
    match init {
        Init::AsCompiled => Initialization::AsCompiled,
        Init::Intended => Initialization::Intended,
    }
}
