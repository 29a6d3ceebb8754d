//! Benchmark 4, impedance (`protocols.md` §4, §6.1): the models' small-signal stiffness and
//! damping under band-limited length perturbations at constant activation, compared with
//! Kirsch, Boskov & Rymer (1994) Figs 3 and 12 (paper Figs 8, 9, D.12).
//!
//! # The perturbations are input data
//! The trials need the stored pseudorandom perturbations
//! ([`trials::WAVEFORM_FILE`]): their seed is not recorded, so they cannot be regenerated.
//! [`Experiment::trials`] has no data argument, so [`Impedance`] reads them when it is built
//! ([`Impedance::new`]) and keeps them. Without a data directory it has no trials, and its
//! evaluation reports every metric as `null` with a `skipped` entry saying why.

pub mod analysis;
pub mod data;
pub mod figures;
pub mod report;
pub mod summary;
pub mod trials;

use std::path::PathBuf;

use figure::FigureError;

pub use crate::analysis::impedance::{PAPER_COHERENCE_THRESHOLD, SCRIPT_COHERENCE_THRESHOLD};
use crate::data::DataLocation;
use crate::error::BenchmarkError;
use crate::experiment::{EvaluationContext, Experiment, ExperimentOutcome, ModelRuns, Scope};
use crate::profile::ModelProfile;
use crate::trial::TrialSpec;

use analysis::{ModelAnalysis, analyse_model};
use data::KirschData;
use report::{ReportInputs, report_section};
use trials::{Perturbation, PerturbationWaveforms, impedance_trials, trial_spec};

/// The impedance benchmark. Holds the perturbation waveforms its trials are built from.
#[derive(Debug, Clone, PartialEq)]
pub struct Impedance {
    /// The coherence-squared threshold `C_thr` that bounds the analysed band (§4.6 step 5):
    /// [`SCRIPT_COHERENCE_THRESHOLD`] (0.5, what reproduces the paper's numbers) by default,
    /// [`PAPER_COHERENCE_THRESHOLD`] (0.67) as the alternative.
    pub coherence_threshold: f64,
    waveforms: Result<PerturbationWaveforms, String>,
}

impl Impedance {
    /// The benchmark with the waveforms of the data directory `data` and the default
    /// threshold. Without a data directory it has no trials (the reason is kept for the
    /// report).
    ///
    /// # Errors
    /// [`BenchmarkError::Data`] when the directory exists but the waveform file is missing or
    /// malformed.
    pub fn new(data: &DataLocation) -> Result<Self, BenchmarkError> {
        let waveforms = match data {
            DataLocation::Found { dir, .. } => Ok(PerturbationWaveforms::read(dir)?),
            DataLocation::Missing(why) => Err(format!(
                "impedance: no trials run: the length perturbations are stored input data \
                 ({}) and there is no data directory ({why})",
                trials::WAVEFORM_FILE
            )),
        };
        Ok(Self {
            coherence_threshold: SCRIPT_COHERENCE_THRESHOLD,
            waveforms,
        })
    }

    /// The benchmark with these waveforms and the default threshold.
    pub fn with_waveforms(waveforms: PerturbationWaveforms) -> Self {
        Self {
            coherence_threshold: SCRIPT_COHERENCE_THRESHOLD,
            waveforms: Ok(waveforms),
        }
    }

    /// The same benchmark with the coherence-squared threshold `threshold`.
    pub fn with_coherence_threshold(self, threshold: f64) -> Self {
        Self {
            coherence_threshold: threshold,
            ..self
        }
    }

    /// The waveforms, or why there are none.
    pub fn waveforms(&self) -> Result<&PerturbationWaveforms, &str> {
        self.waveforms.as_ref().map_err(String::as_str)
    }
}

impl Experiment for Impedance {
    fn key(&self) -> &'static str {
        "impedance"
    }

    fn command_name(&self) -> &'static str {
        "impedance"
    }

    fn trials(&self, profile: &ModelProfile, scope: Scope) -> Vec<TrialSpec> {
        let Ok(waveforms) = &self.waveforms else {
            return Vec::new();
        };
        impedance_trials(profile, scope)
            .iter()
            .map(|trial| trial_spec(profile, trial, waveforms))
            .collect()
    }

    fn evaluate(
        &self,
        runs: &[ModelRuns],
        context: &EvaluationContext<'_>,
    ) -> Result<ExperimentOutcome, BenchmarkError> {
        let mut outcome = ExperimentOutcome::default();
        let kirsch = match context.data {
            DataLocation::Found { dir, .. } => Some(KirschData::read(dir)?),
            DataLocation::Missing(why) => {
                if self.waveforms.is_ok() {
                    outcome.skipped.push(format!(
                        "impedance: gain, phase and coherence RMSE vs Kirsch Fig 3 and the \
                         Kirsch points of the figures: no data directory ({why})"
                    ));
                }
                None
            }
        };
        let no_trials = self.waveforms.as_ref().err();
        if let Some(why) = no_trials {
            outcome.skipped.push(why.clone());
        }
        let models = runs
            .iter()
            .map(|run| analyse_model(run, self.coherence_threshold, kirsch.as_ref()))
            .collect::<Result<Vec<ModelAnalysis>, BenchmarkError>>()?;
        for model in &models {
            let trials = model.wide.iter().chain(&model.narrow).chain(&model.series);
            for trial in trials {
                if let Err(why) = &trial.estimate {
                    outcome.skipped.push(format!(
                        "impedance: {} {}: {why}; its fit and metrics are null",
                        model.model, trial.id
                    ));
                }
            }
            outcome.summary.insert(
                model.model.to_string(),
                summary::model_summary(model, self.coherence_threshold),
            );
        }
        if no_trials.is_none() {
            self.write_figures(&models, kirsch.as_ref(), context, &mut outcome);
        }
        outcome.paper_comparisons = report::paper_comparisons(&models);
        outcome.report_markdown = report_section(&ReportInputs {
            models: &models,
            kirsch: kirsch.as_ref(),
            coherence_threshold: self.coherence_threshold,
            scope: context.scope,
            no_trials: no_trials.map(String::as_str),
            figures: &outcome.figures,
            out_dir: context.out_dir,
        });
        Ok(outcome)
    }
}

impl Impedance {
    /// Writes Fig 8 (90 Hz), Fig D.12 (15 Hz, when that trial ran) and Fig 9 under
    /// `<out>/impedance/`; a figure that fails becomes a `skipped` entry.
    fn write_figures(
        &self,
        models: &[ModelAnalysis],
        kirsch: Option<&KirschData>,
        context: &EvaluationContext<'_>,
        outcome: &mut ExperimentOutcome,
    ) {
        let dir = context.out_dir.join(self.key());
        let mut record = |name: &str, result: Result<PathBuf, FigureError>| match result {
            Ok(file) => outcome.figures.push(file),
            Err(e) => outcome
                .skipped
                .push(format!("figure impedance/{name}: {e}")),
        };
        let frequency_figures = [
            (Perturbation::Wide1p6mm90Hz, "fig8_1p6mm_90hz.png"),
            (Perturbation::Narrow1p6mm15Hz, "figD12_1p6mm_15hz.png"),
        ];
        for (perturbation, name) in frequency_figures {
            if models.iter().all(|m| m.fig3(perturbation).0.is_none()) {
                continue;
            }
            let result = figures::frequency_response_figure(
                perturbation,
                models,
                kirsch,
                self.coherence_threshold,
                &dir.join(name),
            );
            record(name, result);
        }
        if models.iter().any(|m| !m.series.is_empty()) {
            let name = "fig9_stiffness_damping.png";
            record(
                name,
                figures::stiffness_damping_figure(models, kirsch, &dir.join(name)),
            );
        }
    }
}
