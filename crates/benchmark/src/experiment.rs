//! The interface every benchmark experiment implements, and what it hands back.

use std::path::{Path, PathBuf};

use crate::data::DataLocation;
use crate::error::BenchmarkError;
use crate::profile::ModelProfile;
use crate::trial::{TrialRecord, TrialSpec};

/// A `summary.json` number: `null` for `None` and for a value that is not finite.
pub fn json_number(value: Option<f64>) -> serde_json::Value {
    value
        .filter(|v| v.is_finite())
        .map_or(serde_json::Value::Null, serde_json::Value::from)
}

/// The models the paper reports values for (`paper_results.md`), by name: the reports
/// compare only these with the paper; for any other model the paper columns stay empty.
pub const PAPER_MODELS: [&str; 3] = ["mat156", "ehtm", "vexat"];

/// Which trials to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// Every trial of `protocols.md`.
    Full,
    /// A reduced set that still exercises every analysis (the test suite's smoke run).
    Smoke,
}

/// A finished trial: what was asked and what came out.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialResult {
    /// The trial.
    pub spec: TrialSpec,
    /// Its samples.
    pub record: TrialRecord,
}

/// All trials of one experiment for one model, in the order [`Experiment::trials`] gave them.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelRuns {
    /// The model.
    pub profile: ModelProfile,
    /// Its trials.
    pub trials: Vec<TrialResult>,
}

impl ModelRuns {
    /// The trial called `id`, if it ran.
    pub fn trial(&self, id: &str) -> Option<&TrialResult> {
        self.trials.iter().find(|t| t.spec.id == id)
    }
}

/// What an experiment's evaluation hands back.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ExperimentOutcome {
    /// `summary.json` entries, per model name (`mat156`, `ehtm`, `vexat`): the metrics under
    /// stable snake_case keys with units in the names; `null` for a value that does not exist
    /// (a threshold never crossed) or a comparison skipped for want of data.
    pub summary: serde_json::Map<String, serde_json::Value>,
    /// The experiment's section of `report.md` (Markdown, starting with a `##` heading).
    pub report_markdown: String,
    /// Figures written.
    pub figures: Vec<PathBuf>,
    /// Comparisons that were skipped, each with its reason.
    pub skipped: Vec<String>,
    /// The numbers the paper prints (or its reference data give) beside ours, for the
    /// report's summary of the largest differences.
    pub paper_comparisons: Vec<PaperComparison>,
}

/// A number the paper prints and ours for the same quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperComparison {
    /// What is compared, with its unit (`"K at 90 Hz (N/mm)"`).
    pub quantity: String,
    /// The model (`mat156`, ...), or what else gives the number (`data`).
    pub model: String,
    /// The paper's value.
    pub paper: f64,
    /// Ours.
    pub ours: f64,
    /// Why they differ, where the report explains it (may be empty).
    pub note: String,
}

impl PaperComparison {
    /// The comparison of `ours` with `paper`, without a note; `None` when there is no finite
    /// value of ours (the trial did not run, or the metric does not exist).
    pub fn new(
        quantity: impl Into<String>,
        model: impl Into<String>,
        paper: f64,
        ours: Option<f64>,
    ) -> Option<Self> {
        ours.filter(|v| v.is_finite()).map(|ours| Self {
            quantity: quantity.into(),
            model: model.into(),
            paper,
            ours,
            note: String::new(),
        })
    }

    /// The comparison with `note` saying why the two differ.
    pub fn with_note(self, note: impl Into<String>) -> Self {
        Self {
            note: note.into(),
            ..self
        }
    }

    /// `(ours − paper) / |paper|`; infinite for a paper value of zero.
    pub fn relative(&self) -> f64 {
        (self.ours - self.paper) / self.paper.abs()
    }
}

/// Where an experiment finds its inputs and puts its outputs.
#[derive(Debug, Clone, Copy)]
pub struct EvaluationContext<'a> {
    /// The experimental data directory, or why there is none.
    pub data: &'a DataLocation,
    /// The output directory of the run (figures go here, under names the experiment picks).
    pub out_dir: &'a Path,
    /// Which trials ran.
    pub scope: Scope,
}

/// One of the four benchmarks: its trials, and its analyses, figures and report.
pub trait Experiment: Sync {
    /// The name as a `summary.json` key and output folder (`force_length`, ...).
    fn key(&self) -> &'static str;

    /// The name on the command line (`force-length`, ...).
    fn command_name(&self) -> &'static str;

    /// The trials this experiment runs for `profile`'s model. Ids are unique within the list.
    fn trials(&self, profile: &ModelProfile, scope: Scope) -> Vec<TrialSpec>;

    /// Analyses the finished trials of every model (the same models, in the run's order),
    /// compares them with the data where there is any, writes the figures and the report.
    fn evaluate(
        &self,
        runs: &[ModelRuns],
        context: &EvaluationContext<'_>,
    ) -> Result<ExperimentOutcome, BenchmarkError>;
}
