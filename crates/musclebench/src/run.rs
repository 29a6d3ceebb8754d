//! `musclebench run`: the benchmark of the study, one experiment or all four, for the chosen
//! models, with a progress bar, trials in parallel.

use std::path::{Path, PathBuf};
use std::time::Instant;

use benchmark::BenchmarkError;
use benchmark::data::DataLocation;
use benchmark::experiment::{Experiment, Scope};
use benchmark::experiments::active_lengthening::ActiveLengthening;
use benchmark::experiments::force_length::ForceLength;
use benchmark::experiments::force_velocity::ForceVelocity;
use benchmark::experiments::impedance::Impedance;
use benchmark::runner::{RunOptions, RunSummary, run_benchmark_observed, trial_count};
use benchmark::trial::{ObserverFactory, ProjectPaths, workspace_root};
use muscle::ModelId;

use crate::options::worker_threads;
use crate::output::{OutputDir, OutputError};

/// What `musclebench run` was asked to do.
#[derive(Debug, Clone)]
pub struct BenchmarkOptions {
    /// `force-length`, `force-velocity`, `active-lengthening`, `impedance` or `all`.
    pub experiment: String,
    /// Output directory.
    pub out: PathBuf,
    /// The models, in report order.
    pub models: Vec<ModelId>,
    /// `--data`: the experimental data directory.
    pub data: Option<PathBuf>,
    /// `--record`: one Rerun recording per trial under `out/recordings/`.
    pub record: bool,
    /// Worker threads (0: one per available core).
    pub threads: usize,
    /// The reduced trial set of the test suite instead of every trial.
    pub smoke: bool,
    /// Coherence-squared threshold of the impedance analysis.
    pub coherence_threshold: f64,
    /// Whether to draw a progress bar.
    pub progress_bar: bool,
}

/// Why a benchmark run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// An unknown experiment name.
    #[error(
        "unknown experiment `{0}`{hint}: expected force-length, force-velocity, \
         active-lengthening, impedance or all",
        hint = suggestion(.0)
    )]
    UnknownExperiment(String),
    /// The benchmark failed.
    #[error(transparent)]
    Benchmark(#[from] BenchmarkError),
    /// `--record` in a build without Rerun.
    #[error("--record: {}", crate::NO_RERUN)]
    NoRerun,
    /// The output cannot be prepared or put in place.
    #[error(transparent)]
    Place(#[from] OutputError),
}

/// The experiments by their command names.
const EXPERIMENT_NAMES: [&str; 5] = [
    "force-length",
    "force-velocity",
    "active-lengthening",
    "impedance",
    "all",
];

/// ` (did you mean `force-length`?)` for a name spelled as the output folder (`force_length`)
/// or in other case; empty otherwise.
fn suggestion(name: &str) -> String {
    let spelled = name.trim().to_lowercase().replace(['_', ' '], "-");
    EXPERIMENT_NAMES
        .iter()
        .find(|known| **known == spelled)
        .map_or_else(String::new, |known| format!(" (did you mean `{known}`?)"))
}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The runner's summary; its files are where they now are, `summary.json`, then
    /// `run_info.json` last.
    pub summary: RunSummary,
    /// Where the data were found, or why not.
    pub data: DataLocation,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// Runs the benchmark as `options` say; the output folder gets its files all at once when
/// every trial has ended ([`crate::output`]); a trial that failed is listed in
/// [`RunSummary::failed`], the report, `summary.json` and `run_info.json`, and its experiment
/// is not evaluated.
pub fn run(options: &BenchmarkOptions) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let root = workspace_root();
    let data = DataLocation::locate(options.data.as_deref(), &root);
    let wanted = |name: &str| options.experiment == "all" || options.experiment == name;
    // The impedance trials read their perturbation waveforms from the data directory: only
    // when they are asked for.
    let impedance = if wanted("impedance") {
        Some(Impedance::new(&data)?.with_coherence_threshold(options.coherence_threshold))
    } else {
        None
    };
    let others: [&dyn Experiment; 3] = [&ForceLength, &ForceVelocity, &ActiveLengthening];
    let chosen: Vec<&dyn Experiment> = others
        .into_iter()
        .filter(|e| wanted(e.command_name()))
        .chain(impedance.as_ref().map(|e| e as &dyn Experiment))
        .collect();
    if chosen.is_empty() {
        return Err(RunError::UnknownExperiment(options.experiment.clone()));
    }
    let paths = ProjectPaths::in_workspace(&root);
    let mut inputs = vec![paths.models_dir.clone(), paths.rig_urdf.clone()];
    if let DataLocation::Found { dir, .. } = &data {
        inputs.push(dir.clone());
    }
    let output = OutputDir::prepare(&options.out, "run", &inputs)?;
    let mut run_options = RunOptions {
        models: options.models.clone(),
        scope: if options.smoke {
            Scope::Smoke
        } else {
            Scope::Full
        },
        threads: 1,
        out_dir: output.staging().to_path_buf(),
        data: data.clone(),
        paths,
    };
    let (threads, warning) = worker_threads(
        options.threads,
        trial_count(&chosen, &run_options)?,
        "trials",
    );
    if let Some(warning) = warning {
        eprintln!("warning: {warning}");
    }
    run_options.threads = threads;
    let bar = options.progress_bar.then(|| {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} trials ({eta} left)",
            )
            .expect("a valid template"),
        );
        bar
    });
    let progress = |done: usize, total: usize| {
        if let Some(bar) = &bar {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        }
    };
    let recordings = output.staging().join("recordings");
    let recorder = recorder_factory(&recordings, options.record)?;
    let mut summary =
        run_benchmark_observed(&chosen, &run_options, &progress, recorder.as_deref())?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    summary.files = output.commit(
        &summary
            .failed
            .iter()
            .map(benchmark::runner::FailedTrial::line)
            .collect::<Vec<_>>(),
    )?;
    Ok(RunReport {
        summary,
        data,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

#[cfg(feature = "rerun")]
fn recorder_factory(dir: &Path, record: bool) -> Result<Option<Box<ObserverFactory>>, RunError> {
    use benchmark::trial::SampleObserver;
    use rapier_actuator::Scene;
    use rapier_actuator::record::SceneRecorder;

    struct Recorder {
        file: PathBuf,
        inner: SceneRecorder,
    }
    impl SampleObserver for Recorder {
        fn sample(&mut self, scene: &Scene) -> Result<(), BenchmarkError> {
            self.inner
                .record(scene.view())
                .map_err(|e| BenchmarkError::Observer {
                    file: self.file.clone(),
                    source: Box::new(e),
                })
        }
        fn finish(self: Box<Self>) -> Result<(), BenchmarkError> {
            let file = self.file.clone();
            self.inner.finish().map_err(|e| BenchmarkError::Observer {
                file,
                source: Box::new(e),
            })
        }
    }
    if !record {
        return Ok(None);
    }
    let dir = dir.to_path_buf();
    Ok(Some(Box::new(
        move |experiment: &str, spec: &benchmark::trial::TrialSpec, scene: &Scene| {
            let folder = dir.join(experiment).join(spec.model().name());
            let file = folder.join(format!("{}.rrd", spec.id));
            std::fs::create_dir_all(&folder).map_err(|source| BenchmarkError::Output {
                file: folder.clone(),
                source,
            })?;
            let inner = SceneRecorder::to_file(&file, scene.view()).map_err(|e| {
                BenchmarkError::Observer {
                    file: file.clone(),
                    source: Box::new(e),
                }
            })?;
            Ok(Box::new(Recorder {
                file: file.clone(),
                inner,
            }) as Box<dyn SampleObserver>)
        },
    )))
}

#[cfg(not(feature = "rerun"))]
fn recorder_factory(_dir: &Path, record: bool) -> Result<Option<Box<ObserverFactory>>, RunError> {
    if record {
        Err(RunError::NoRerun)
    } else {
        Ok(None)
    }
}
