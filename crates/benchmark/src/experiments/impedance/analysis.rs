//! The impedance analysis of one model's trials (`protocols.md` §4.5–4.7): system
//! identification of every trial, the comparisons of the two 1.6 mm trials with Kirsch Fig 3,
//! and the stiffness and damping of the force series against the Fig 12 reference lines.

use crate::analysis::error::{AnalysisError, NoAnalysisBand};
use crate::analysis::impedance::{
    ImpedanceEstimate, KIRSCH_DAMPING_N_S_PER_MM, KIRSCH_STIFFNESS_N_PER_MM, SystemIdentification,
    preprocess_trial, reference_line_rmse,
};
use crate::error::BenchmarkError;
use crate::experiment::{ModelRuns, TrialResult};
use crate::profile::ReferenceLength;

use super::data::{Fig3Series, KirschData};
use super::trials::Perturbation;

/// One trial's system identification.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialAnalysis {
    /// Trial id.
    pub id: String,
    /// Its perturbation.
    pub perturbation: Perturbation,
    /// `F0`, the force at row 84 of the record (t = 0.249 s), N (§4.5).
    pub nominal_force_n: f64,
    /// The estimate, or why the coherence rules left no analysis band (§4.6 step 5: then
    /// there is no fit and the trial's metrics are `null`).
    pub estimate: Result<ImpedanceEstimate, NoAnalysisBand>,
}

impl TrialAnalysis {
    /// The estimate, if there is an analysis band.
    pub fn estimate(&self) -> Option<&ImpedanceEstimate> {
        self.estimate.as_ref().ok()
    }

    /// `K`, N/mm.
    pub fn stiffness_n_per_mm(&self) -> Option<f64> {
        self.estimate()
            .map(|e| e.spring_damper.stiffness_n_per_mm())
    }

    /// `D`, N s/mm.
    pub fn damping_n_s_per_mm(&self) -> Option<f64> {
        self.estimate()
            .map(|e| e.spring_damper.damping_n_s_per_mm())
    }

    /// Time-domain VAF of the fitted spring-damper, as a fraction.
    pub fn vaf(&self) -> Option<f64> {
        self.estimate().map(|e| e.variance_accounted_for)
    }
}

/// The metrics of one 1.6 mm trial (paper Fig 8 and D.12).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fig3Metrics {
    /// VAF, fraction.
    pub vaf: Option<f64>,
    /// Gain RMSE vs Kirsch Fig 3, N/mm.
    pub gain_rmse_n_per_mm: Option<f64>,
    /// Phase RMSE vs Kirsch Fig 3, degrees.
    pub phase_rmse_deg: Option<f64>,
    /// Squared-coherence RMSE vs Kirsch Fig 3.
    pub coherence_rmse: Option<f64>,
    /// `f[k_lo]`, Hz.
    pub lowest_coherent_hz: Option<f64>,
    /// `f[k_hi]`, Hz.
    pub highest_coherent_hz: Option<f64>,
    /// `K`, N/mm.
    pub stiffness_n_per_mm: Option<f64>,
    /// `D`, N s/mm.
    pub damping_n_s_per_mm: Option<f64>,
    /// `F0`, N.
    pub nominal_force_n: Option<f64>,
}

/// The force-series metrics (paper Fig 9).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SeriesMetrics {
    /// RMSE of `K_i` against `K_ref(F0_i)` over the trials with a fit, N/mm.
    pub stiffness_rmse_n_per_mm: Option<f64>,
    /// RMSE of `D_i` against `D_ref(F0_i)` over the trials with a fit, N s/mm.
    pub damping_rmse_n_s_per_mm: Option<f64>,
    /// Smallest VAF over the trials, fraction.
    pub vaf_min: Option<f64>,
    /// Largest VAF over the trials, fraction.
    pub vaf_max: Option<f64>,
}

/// Everything the impedance analysis found for one model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelAnalysis {
    /// The model's name (`mat156`, ...).
    pub model: muscle::ModelId,
    /// The 90 Hz trial, if it ran.
    pub wide: Option<TrialAnalysis>,
    /// The 15 Hz trial, if it ran.
    pub narrow: Option<TrialAnalysis>,
    /// Metrics of the 90 Hz trial (all `None` when it did not run).
    pub wide_metrics: Fig3Metrics,
    /// Metrics of the 15 Hz trial.
    pub narrow_metrics: Fig3Metrics,
    /// The force-series trials that ran, in order.
    pub series: Vec<TrialAnalysis>,
    /// Their metrics.
    pub series_metrics: SeriesMetrics,
}

impl ModelAnalysis {
    /// The analysis of a 1.6 mm trial and its metrics.
    pub fn fig3(&self, perturbation: Perturbation) -> (Option<&TrialAnalysis>, &Fig3Metrics) {
        match perturbation {
            Perturbation::Narrow1p6mm15Hz => (self.narrow.as_ref(), &self.narrow_metrics),
            _ => (self.wide.as_ref(), &self.wide_metrics),
        }
    }
}

/// Identifies one finished trial with coherence threshold `threshold`.
///
/// # Errors
/// [`BenchmarkError::Trial`] for an id that is not an impedance trial, and
/// [`BenchmarkError::Analysis`] when the record cannot be analysed (too short, not finite,
/// a fit that does not converge); a missing analysis band is not an error but a result.
pub fn analyse_trial(trial: &TrialResult, threshold: f64) -> Result<TrialAnalysis, BenchmarkError> {
    let spec = &trial.spec;
    let perturbation =
        Perturbation::of_trial_id(&spec.id).ok_or_else(|| BenchmarkError::Trial {
            trial: spec.id.clone(),
            message: "not an impedance trial id".to_string(),
        })?;
    let failure = |source| BenchmarkError::AnalysisFailed {
        context: format!("impedance, {} of {}", spec.id, spec.model()),
        source,
    };
    let nominal_length_m = spec
        .profile
        .reference_path_length(ReferenceLength::Kirsch1994);
    let length_change_m: Vec<f64> = trial
        .record
        .path_length_m
        .iter()
        .map(|l| l - nominal_length_m)
        .collect();
    let force_n = &trial.record.force_n;
    let nominal_force_n = preprocess_trial(&length_change_m, force_n)
        .map_err(failure)?
        .nominal_force_n;
    let identification = SystemIdentification {
        coherence_threshold: threshold,
        ..SystemIdentification::new(perturbation.cutoff_hz())
    };
    let estimate = match identification.identify(&length_change_m, force_n) {
        Ok(estimate) => Ok(estimate),
        Err(AnalysisError::NoAnalysisBand(no_band)) => Err(no_band),
        Err(e) => return Err(failure(e)),
    };
    Ok(TrialAnalysis {
        id: spec.id.clone(),
        perturbation,
        nominal_force_n,
        estimate,
    })
}

/// Analyses every trial of one model; `kirsch` (when there is data) gives the Fig 3 curves.
///
/// # Errors
/// Those of [`analyse_trial`], and [`BenchmarkError::Analysis`] when a comparison with
/// Kirsch's curves fails.
pub fn analyse_model(
    runs: &ModelRuns,
    threshold: f64,
    kirsch: Option<&KirschData>,
) -> Result<ModelAnalysis, BenchmarkError> {
    let mut analysis = ModelAnalysis {
        model: runs.profile.model,
        wide: None,
        narrow: None,
        wide_metrics: Fig3Metrics::default(),
        narrow_metrics: Fig3Metrics::default(),
        series: Vec::new(),
        series_metrics: SeriesMetrics::default(),
    };
    for trial in &runs.trials {
        let result = analyse_trial(trial, threshold)?;
        match result.perturbation {
            Perturbation::Wide1p6mm90Hz => analysis.wide = Some(result),
            Perturbation::Narrow1p6mm15Hz => analysis.narrow = Some(result),
            Perturbation::Series0p8mm35Hz => analysis.series.push(result),
        }
    }
    let fig3_curve = |p: Perturbation| kirsch.and_then(|k| k.fig3(p));
    if let Some(wide) = &analysis.wide {
        analysis.wide_metrics = fig3_metrics(wide, fig3_curve(Perturbation::Wide1p6mm90Hz))?;
    }
    if let Some(narrow) = &analysis.narrow {
        analysis.narrow_metrics = fig3_metrics(narrow, fig3_curve(Perturbation::Narrow1p6mm15Hz))?;
    }
    analysis.series_metrics = series_metrics(&analysis.series)?;
    Ok(analysis)
}

/// The metrics of a 1.6 mm trial; the comparisons are `None` without `experiment`.
///
/// # Errors
/// [`BenchmarkError::Analysis`] when a comparison fails (a curve that does not cover the
/// compared frequencies).
pub fn fig3_metrics(
    trial: &TrialAnalysis,
    experiment: Option<&Fig3Series>,
) -> Result<Fig3Metrics, BenchmarkError> {
    let mut metrics = Fig3Metrics {
        nominal_force_n: Some(trial.nominal_force_n),
        ..Fig3Metrics::default()
    };
    let Some(estimate) = trial.estimate() else {
        return Ok(metrics);
    };
    metrics.vaf = Some(estimate.variance_accounted_for);
    metrics.lowest_coherent_hz = Some(estimate.lowest_coherent_frequency_hz());
    metrics.highest_coherent_hz = Some(estimate.frequencies_hz[estimate.band.highest_bin]);
    metrics.stiffness_n_per_mm = Some(estimate.spring_damper.stiffness_n_per_mm());
    metrics.damping_n_s_per_mm = Some(estimate.spring_damper.damping_n_s_per_mm());
    if let Some(curves) = experiment {
        let failure = |what: &str, source| BenchmarkError::AnalysisFailed {
            context: format!("impedance, {} {what} RMSE vs Kirsch Fig 3", trial.id),
            source,
        };
        let gain = &curves.gain_n_per_mm;
        let phase = &curves.phase_deg;
        let coherence = &curves.coherence_squared;
        metrics.gain_rmse_n_per_mm = Some(
            estimate
                .gain_rmse_n_per_mm(&gain.x, &gain.y)
                .map_err(|e| failure("gain", e))?,
        );
        metrics.phase_rmse_deg = Some(
            estimate
                .phase_rmse_deg(&phase.x, &phase.y)
                .map_err(|e| failure("phase", e))?,
        );
        metrics.coherence_rmse = Some(
            estimate
                .coherence_rmse(&coherence.x, &coherence.y)
                .map_err(|e| failure("coherence", e))?,
        );
    }
    Ok(metrics)
}

/// The force-series metrics over the trials that have a fit (all `None` when none has).
///
/// # Errors
/// [`BenchmarkError::Analysis`] for a nominal force or fit that is not finite.
pub fn series_metrics(series: &[TrialAnalysis]) -> Result<SeriesMetrics, BenchmarkError> {
    let fitted: Vec<(f64, f64, f64, f64)> = series
        .iter()
        .filter_map(|t| {
            let e = t.estimate()?;
            Some((
                t.nominal_force_n,
                e.spring_damper.stiffness_n_per_mm(),
                e.spring_damper.damping_n_s_per_mm(),
                e.variance_accounted_for,
            ))
        })
        .collect();
    if fitted.is_empty() {
        return Ok(SeriesMetrics::default());
    }
    let forces: Vec<f64> = fitted.iter().map(|f| f.0).collect();
    let stiffness: Vec<f64> = fitted.iter().map(|f| f.1).collect();
    let damping: Vec<f64> = fitted.iter().map(|f| f.2).collect();
    let failure = |source| BenchmarkError::AnalysisFailed {
        context: "impedance, stiffness/damping RMSE vs the Kirsch Fig 12 lines".to_string(),
        source,
    };
    let vafs = fitted.iter().map(|f| f.3);
    Ok(SeriesMetrics {
        stiffness_rmse_n_per_mm: Some(
            reference_line_rmse(&forces, &stiffness, &KIRSCH_STIFFNESS_N_PER_MM)
                .map_err(failure)?,
        ),
        damping_rmse_n_s_per_mm: Some(
            reference_line_rmse(&forces, &damping, &KIRSCH_DAMPING_N_S_PER_MM).map_err(failure)?,
        ),
        vaf_min: vafs.clone().reduce(f64::min),
        vaf_max: vafs.reduce(f64::max),
    })
}
