//! The per-model and experimental numbers of the benchmark, computed from the trial records
//! and the Fig 7 traces with the functions of [`super::analysis`].

use crate::error::BenchmarkError;
use crate::experiment::{ModelRuns, TrialResult};
use crate::trial::TrialRecord;

use crate::analysis::samples::nearest_sample;

use super::analysis::{
    Crossing, PhaseWindows, Trace, Window, detect_ramp_onset, first_crossing, maximum, window_rmse,
};
use super::data::{ExperimentalTrace, Figure7Panel, InjuryThresholds};
use super::trials::{LengtheningTrial, STRETCHES_MM, Speed, TrialKind};

/// The three-phase RMSE of an active ramp against its experimental trace, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseRmse {
    /// During the ramp.
    pub ramp_n: f64,
    /// During the 5 s of active hold after the ramp.
    pub hold_n: f64,
    /// After deactivation.
    pub deactivated_n: f64,
}

/// The numbers of one active 9/6/3 mm ramp.
#[derive(Debug, Clone, PartialEq)]
pub struct RampMetrics {
    /// The trial.
    pub trial: LengtheningTrial,
    /// Maximum force over the record, N.
    pub peak_force_n: f64,
    /// Force at the output sample nearest the ramp end `t_e`, N (what the figures print).
    pub end_of_ramp_force_n: f64,
    /// The same over `f_o`.
    pub end_of_ramp_force_fo: f64,
    /// Force at the sample nearest `t_e − 0.01 s`, N: the instant of the VEXAT titin fit
    /// (§3.7: 3.37 s for the 9 mm stretch at 9 mm/s).
    pub force_before_ramp_end_n: f64,
    /// Force at the sample nearest `t_s − 0.01 s`, N.
    pub force_before_ramp_n: f64,
    /// Force at the last sample (deactivated, at +9 mm), N.
    pub final_force_n: f64,
    /// Final force minus the final force of the passive 9 mm ramp of the same speed, N
    /// (residual force enhancement after deactivation); `None` without that trial.
    pub residual_enhancement_n: Option<f64>,
    /// The three-phase RMSE; `None` without data.
    pub rmse: Option<PhaseRmse>,
    /// `(l~, f/f_o)` during the ramp `[t_s, t_e]`, for the force-length view.
    pub force_length: Vec<(f64, f64)>,
}

/// The numbers of one passive 9 mm ramp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassiveMetrics {
    /// Maximum force over the record, N.
    pub peak_force_n: f64,
    /// Force at the last sample, N.
    pub final_force_n: f64,
    /// RMSE during the ramp against the experimental passive ramp, N; `None` without data.
    pub rmse_ramp_n: Option<f64>,
}

/// The numbers of one active isometric trial at +9 mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsometricMetrics {
    /// Force at the sample nearest the `t_e` of the 9 mm ramp of its speed, N.
    pub force_n: f64,
    /// Maximum force over the record, N.
    pub peak_force_n: f64,
}

/// The numbers of one 52 mm stretch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InjuryMetrics {
    /// First crossings of the mild, major and rupture thresholds (active thresholds for the
    /// active stretch, passive thresholds for the passive one); `None` when never crossed.
    pub crossings: [Option<Crossing>; 3],
    /// Maximum force over the record over `f_o`.
    pub peak_force_fo: f64,
    /// Normalised CE length at the sample of the maximum force.
    pub length_at_peak_norm: f64,
}

/// Everything computed for one model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelMetrics {
    /// Model name.
    pub model: muscle::ModelId,
    /// Active ramps by speed (as [`Speed::ALL`]) and stretch (as [`STRETCHES_MM`]); `None`
    /// where the trial was not run.
    pub ramps: [[Option<RampMetrics>; 3]; 3],
    /// Passive 9 mm ramps by speed.
    pub passive: [Option<PassiveMetrics>; 3],
    /// Isometric trials at +9 mm by speed.
    pub isometric: [Option<IsometricMetrics>; 3],
    /// Active 52 mm stretches by speed.
    pub injury: [Option<InjuryMetrics>; 3],
    /// Passive 52 mm stretches by speed.
    pub injury_passive: [Option<InjuryMetrics>; 3],
}

/// The experimental reference numbers of one Fig 7 panel (§4.2 of `paper_results.md`).
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentalMetrics {
    /// Peak (maximum) force of the 9, 6 and 3 mm stretches, N.
    pub ramp_peak_n: [f64; 3],
    /// Maximum of the isometric trace at 0 mm, N.
    pub isometric_0mm_max_n: f64,
    /// Maximum of the isometric trace at +9 mm, N.
    pub isometric_9mm_max_n: f64,
    /// Peak of the passive 9 mm ramp, N.
    pub passive_peak_n: f64,
    /// Final force of the 9 mm stretch (passive, enhanced), N.
    pub final_force_9mm_n: f64,
    /// Final force of the passive 9 mm ramp, N.
    pub passive_final_force_n: f64,
    /// `(l~, f/f_o)` from the detected ramp onset to the force maximum, per stretch;
    /// empty when the onset could not be detected.
    pub force_length: [Vec<(f64, f64)>; 3],
}

/// The force-length view of an experimental ramp: from the detected onset to the maximum.
fn experimental_force_length(trace: &ExperimentalTrace) -> Vec<(f64, f64)> {
    let (Some(onset), Some((peak, _))) = (
        detect_ramp_onset(&trace.length_mm, &trace.force_n),
        maximum(&trace.force_n),
    ) else {
        return Vec::new();
    };
    (onset..=peak.max(onset))
        .map(|i| {
            (
                trace.length_norm(i),
                trace.force_n[i] / super::data::EXPERIMENT_MAXIMUM_FORCE_N,
            )
        })
        .collect()
}

impl ExperimentalMetrics {
    /// The numbers of `panel`.
    pub fn of(panel: &Figure7Panel) -> Self {
        let max = |t: &ExperimentalTrace| maximum(&t.force_n).map_or(f64::NAN, |(_, v)| v);
        let last = |t: &ExperimentalTrace| t.force_n.last().copied().unwrap_or(f64::NAN);
        Self {
            ramp_peak_n: std::array::from_fn(|i| max(&panel.ramps[i])),
            isometric_0mm_max_n: max(&panel.isometric_0mm),
            isometric_9mm_max_n: max(&panel.isometric_9mm),
            passive_peak_n: max(&panel.passive_ramp),
            final_force_9mm_n: last(&panel.ramps[0]),
            passive_final_force_n: last(&panel.passive_ramp),
            force_length: std::array::from_fn(|i| experimental_force_length(&panel.ramps[i])),
        }
    }

    /// Residual force enhancement of the 9 mm stretch: its final force minus the passive
    /// ramp's final force, N.
    pub fn residual_enhancement_n(&self) -> f64 {
        self.final_force_9mm_n - self.passive_final_force_n
    }
}

fn force_trace(record: &TrialRecord) -> Trace<'_> {
    Trace {
        time_s: &record.time_s,
        value: &record.force_n,
    }
}

fn experimental_force_trace(trace: &ExperimentalTrace) -> Trace<'_> {
    Trace {
        time_s: &trace.time_s,
        value: &trace.force_n,
    }
}

/// The force of `record` at the sample nearest `t`.
fn force_near(record: &TrialRecord, t: f64, context: &str) -> Result<f64, BenchmarkError> {
    nearest_sample(&record.time_s, t)
        .map(|i| record.force_n[i])
        .ok_or_else(|| empty_record(context))
}

fn empty_record(context: &str) -> BenchmarkError {
    BenchmarkError::Analysis {
        context: context.to_string(),
        message: "the trial has no samples".to_string(),
    }
}

fn peak_force(record: &TrialRecord, context: &str) -> Result<(usize, f64), BenchmarkError> {
    maximum(&record.force_n).ok_or_else(|| empty_record(context))
}

fn final_force(record: &TrialRecord, context: &str) -> Result<f64, BenchmarkError> {
    record
        .force_n
        .last()
        .copied()
        .ok_or_else(|| empty_record(context))
}

/// The three-phase RMSE of `record` (of `trial`) against `experiment`.
pub fn phase_rmse(
    trial: &LengtheningTrial,
    record: &TrialRecord,
    experiment: &ExperimentalTrace,
    context: &str,
) -> Result<PhaseRmse, BenchmarkError> {
    let simulation_end_s = record
        .time_s
        .last()
        .copied()
        .ok_or_else(|| empty_record(context))?;
    let windows = PhaseWindows::new(&trial.timing, simulation_end_s, experiment.end_s());
    let (model, data) = (force_trace(record), experimental_force_trace(experiment));
    Ok(PhaseRmse {
        ramp_n: window_rmse(model, data, windows.ramp, &format!("{context}, ramp RMSE"))?,
        hold_n: window_rmse(model, data, windows.hold, &format!("{context}, hold RMSE"))?,
        deactivated_n: window_rmse(
            model,
            data,
            windows.deactivated,
            &format!("{context}, deactivated RMSE"),
        )?,
    })
}

/// Per-model evaluation with the variant's `f_o`.
struct ModelEvaluation<'a> {
    runs: &'a ModelRuns,
    panels: Option<&'a [Figure7Panel; 3]>,
}

impl ModelEvaluation<'_> {
    fn find(&self, kind: TrialKind, speed: Speed) -> Option<(LengtheningTrial, &TrialResult)> {
        let trial = LengtheningTrial::new(kind, speed);
        self.runs.trial(&trial.id()).map(|r| (trial, r))
    }

    fn context(&self, trial: &LengtheningTrial) -> String {
        format!(
            "active lengthening, {} {}",
            self.runs.profile.model,
            trial.id()
        )
    }

    fn passive(&self, s: usize) -> Result<Option<PassiveMetrics>, BenchmarkError> {
        let speed = Speed::ALL[s];
        let Some((trial, result)) = self.find(TrialKind::PassiveRamp, speed) else {
            return Ok(None);
        };
        let context = self.context(&trial);
        let record = &result.record;
        let rmse_ramp_n = match self.panels {
            Some(panels) => {
                let ramp = Window {
                    start_s: trial.timing.start_s,
                    end_s: trial.timing.end_s,
                };
                Some(window_rmse(
                    force_trace(record),
                    experimental_force_trace(&panels[s].passive_ramp),
                    ramp,
                    &format!("{context}, ramp RMSE"),
                )?)
            }
            None => None,
        };
        Ok(Some(PassiveMetrics {
            peak_force_n: peak_force(record, &context)?.1,
            final_force_n: final_force(record, &context)?,
            rmse_ramp_n,
        }))
    }

    fn ramp(
        &self,
        s: usize,
        k: usize,
        passive: Option<&PassiveMetrics>,
    ) -> Result<Option<RampMetrics>, BenchmarkError> {
        let stretch_mm = STRETCHES_MM[k];
        let Some((trial, result)) = self.find(TrialKind::ActiveRamp { stretch_mm }, Speed::ALL[s])
        else {
            return Ok(None);
        };
        let context = self.context(&trial);
        let record = &result.record;
        let f_o = result.spec.variant.maximum_isometric_force_n();
        let end_of_ramp_force_n = force_near(record, trial.timing.end_s, &context)?;
        let final_force_n = final_force(record, &context)?;
        let rmse = match self.panels {
            Some(panels) => {
                let experiment =
                    panels[s]
                        .ramp(stretch_mm)
                        .ok_or_else(|| BenchmarkError::Analysis {
                            context: context.clone(),
                            message: format!(
                                "no experimental trace of the {stretch_mm} mm stretch"
                            ),
                        })?;
                Some(phase_rmse(&trial, record, experiment, &context)?)
            }
            None => None,
        };
        let force_length = (0..record.len())
            .filter(|&i| {
                let t = record.time_s[i];
                t >= trial.timing.start_s - 1e-9 && t <= trial.timing.end_s + 1e-9
            })
            .map(|i| (record.ce_length_norm[i], record.force_n[i] / f_o))
            .collect();
        Ok(Some(RampMetrics {
            trial,
            peak_force_n: peak_force(record, &context)?.1,
            end_of_ramp_force_n,
            end_of_ramp_force_fo: end_of_ramp_force_n / f_o,
            force_before_ramp_end_n: force_near(record, trial.timing.end_s - 0.01, &context)?,
            force_before_ramp_n: force_near(record, trial.timing.start_s - 0.01, &context)?,
            final_force_n,
            residual_enhancement_n: passive.map(|p| final_force_n - p.final_force_n),
            rmse,
            force_length,
        }))
    }

    fn isometric(&self, s: usize) -> Result<Option<IsometricMetrics>, BenchmarkError> {
        let Some((trial, result)) = self.find(TrialKind::Isometric, Speed::ALL[s]) else {
            return Ok(None);
        };
        let context = self.context(&trial);
        Ok(Some(IsometricMetrics {
            force_n: force_near(&result.record, trial.timing.end_s, &context)?,
            peak_force_n: peak_force(&result.record, &context)?.1,
        }))
    }

    fn injury(&self, s: usize, kind: TrialKind) -> Result<Option<InjuryMetrics>, BenchmarkError> {
        let Some((trial, result)) = self.find(kind, Speed::ALL[s]) else {
            return Ok(None);
        };
        let context = self.context(&trial);
        let record = &result.record;
        let f_o = result.spec.variant.maximum_isometric_force_n();
        let thresholds = if trial.is_active() {
            InjuryThresholds::ACTIVE
        } else {
            InjuryThresholds::PASSIVE
        };
        let crossings = thresholds.named().map(|(_, threshold_fo)| {
            first_crossing(
                &record.time_s,
                &record.force_n,
                &record.ce_length_norm,
                f_o,
                threshold_fo,
            )
        });
        let (peak_index, peak) = peak_force(record, &context)?;
        Ok(Some(InjuryMetrics {
            crossings,
            peak_force_fo: peak / f_o,
            length_at_peak_norm: record.ce_length_norm[peak_index],
        }))
    }

    fn evaluate(&self) -> Result<ModelMetrics, BenchmarkError> {
        let mut metrics = ModelMetrics {
            model: self.runs.profile.model,
            ramps: Default::default(),
            passive: [None; 3],
            isometric: [None; 3],
            injury: [None; 3],
            injury_passive: [None; 3],
        };
        for s in 0..Speed::ALL.len() {
            metrics.passive[s] = self.passive(s)?;
            for k in 0..STRETCHES_MM.len() {
                metrics.ramps[s][k] = self.ramp(s, k, metrics.passive[s].as_ref())?;
            }
            metrics.isometric[s] = self.isometric(s)?;
            metrics.injury[s] = self.injury(s, TrialKind::Injury)?;
            metrics.injury_passive[s] = self.injury(s, TrialKind::PassiveInjury)?;
        }
        Ok(metrics)
    }
}

/// The numbers of one model's runs; `panels` are the Fig 7 panels by speed, when there is
/// data.
pub fn model_metrics(
    runs: &ModelRuns,
    panels: Option<&[Figure7Panel; 3]>,
) -> Result<ModelMetrics, BenchmarkError> {
    ModelEvaluation { runs, panels }.evaluate()
}
