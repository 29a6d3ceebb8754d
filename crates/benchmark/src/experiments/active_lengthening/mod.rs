//! Benchmark 3 of `protocols.md` §3: active lengthening on the descending limb after Herzog &
//! Leonard 2002 (9, 6 and 3 mm stretches ending at +9 mm, at 3, 9 and 27 mm/s, with their
//! isometric and passive references) and the 52 mm injury stretches, variant HL2002.
//!
//! Analyses: the three-phase RMSE against the Fig 7 traces (§3.4), the end-of-ramp and peak
//! forces and the force-length view (§3.5), and the first crossings of the injury thresholds
//! (§3.6). Figures in the style of the paper's Figs 5, C.10, C.11 and 6.

pub mod analysis;
pub mod data;
mod figures;
pub mod metrics;
mod report;
mod summary;
pub mod trials;

use crate::error::BenchmarkError;
use crate::experiment::{EvaluationContext, Experiment, ExperimentOutcome, ModelRuns, Scope};
use crate::profile::ModelProfile;
use crate::trial::TrialSpec;

use data::{Figure7Panel, check_thresholds_file};
use metrics::{ExperimentalMetrics, ModelMetrics, model_metrics};
use trials::Speed;

/// The active-lengthening and injury benchmark.
#[derive(Debug, Clone, Copy, Default)]
pub struct ActiveLengthening;

/// The experimental inputs when the data directory is present.
struct Experimental {
    /// The Fig 7 panels by speed.
    panels: [Figure7Panel; 3],
    /// Their reference numbers.
    metrics: [ExperimentalMetrics; 3],
}

fn read_experimental(
    context: &EvaluationContext<'_>,
) -> Result<Option<Experimental>, BenchmarkError> {
    let Some(dir) = context.data.dir() else {
        return Ok(None);
    };
    check_thresholds_file(dir)?;
    let [slow, medium, fast] = Speed::ALL.map(|speed| Figure7Panel::read(dir, speed));
    let panels = [slow?, medium?, fast?];
    let metrics = std::array::from_fn(|s| ExperimentalMetrics::of(&panels[s]));
    Ok(Some(Experimental { panels, metrics }))
}

/// The comparisons skipped without the data directory.
fn skipped_without_data(context: &EvaluationContext<'_>) -> Vec<String> {
    let why = match context.data {
        crate::data::DataLocation::Missing(why) => why.as_str(),
        crate::data::DataLocation::Found { .. } => "",
    };
    vec![
        format!(
            "active_lengthening: three-phase RMSE of the 9/6/3 mm ramps and passive-ramp RMSE against Herzog & Leonard 2002 Fig 7 (no data directory: {why})"
        ),
        format!(
            "active_lengthening: experimental reference peaks, residual force enhancement of the data and experimental force-length view (no data directory: {why})"
        ),
        format!(
            "active_lengthening: cross-check of the injury thresholds against Nolle2022_injury_thresholds.csv (no data directory: {why}); the constants of protocols §3.6 are used"
        ),
    ]
}

impl Experiment for ActiveLengthening {
    fn key(&self) -> &'static str {
        "active_lengthening"
    }

    fn command_name(&self) -> &'static str {
        "active-lengthening"
    }

    fn trials(&self, profile: &ModelProfile, scope: Scope) -> Vec<TrialSpec> {
        trials::trials_in(scope)
            .iter()
            .map(|t| t.spec(profile))
            .collect()
    }

    fn evaluate(
        &self,
        runs: &[ModelRuns],
        context: &EvaluationContext<'_>,
    ) -> Result<ExperimentOutcome, BenchmarkError> {
        let experimental = read_experimental(context)?;
        let panels = experimental.as_ref().map(|e| &e.panels);
        let models = runs
            .iter()
            .map(|r| model_metrics(r, panels))
            .collect::<Result<Vec<ModelMetrics>, _>>()?;
        let mut outcome = ExperimentOutcome::default();
        for m in &models {
            outcome
                .summary
                .insert(m.model.to_string(), summary::model_summary(m));
        }
        if experimental.is_none() {
            outcome.skipped.extend(skipped_without_data(context));
        }
        let out_dir = context.out_dir.join(self.key());
        let drawn = figures::draw_all(
            &out_dir,
            runs,
            &models,
            experimental.as_ref().map(|e| &e.panels),
            experimental.as_ref().map(|e| &e.metrics),
        );
        outcome.skipped.extend(drawn.skipped);
        outcome.figures = drawn.written;
        let input = report::ReportInput {
            models: &models,
            experimental: experimental.as_ref().map(|e| &e.metrics),
            scope: context.scope,
            figures: &outcome.figures,
            out_dir: context.out_dir,
        };
        let comparisons = report::paper_comparisons(&input);
        outcome.report_markdown = report::section(&input);
        outcome.paper_comparisons = comparisons;
        Ok(outcome)
    }
}
