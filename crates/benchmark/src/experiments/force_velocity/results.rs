//! The per-model results of the force-velocity benchmark: every analysis of §2.3–2.6 applied
//! to one model's trials, and their `summary.json` form.

use serde_json::{Value, json};

use crate::analysis::hill::HillFit;
use crate::analysis::interpolate::{Extrapolation, interp_linear};
use crate::error::BenchmarkError;
use crate::experiment::ModelRuns;
use crate::profile::Variant;
use crate::trial::TrialRecord;

use super::analysis::{
    CurveComparison, ForceVelocityPoint, TimeSeriesRmse, closest_velocity, compare_curve,
    fit_model_hill, force_velocity_point, isometric_active_force_fo, secant_slope,
    time_series_rmse,
};
use super::testing_data::{
    ForceVelocityData, HL1997_FORCE_NORMALISER_N, HL1997_ISOMETRIC_REFERENCE_N,
    JOYCE_RACK_SUBMAX_VMAX_FRACTION,
};
use super::trials::{Level, RampTrial, TIME_SERIES_TRIALS};

/// A force-velocity point with the trial it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialPoint {
    /// The ramp trial.
    pub trial: RampTrial,
    /// Its point.
    pub point: ForceVelocityPoint,
}

/// The comparison of one time-series trial with Herzog & Leonard (1997) (§2.5).
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeriesResult {
    /// The ramp trial.
    pub trial: RampTrial,
    /// The force over `f_o`, `(t, f/f_o)`, for the figure.
    pub model_force: Vec<(f64, f64)>,
    /// Final force of the ramp trial minus that of the isometric trial, over `f_o`: the
    /// model's lasting force depression (< 0) or enhancement (> 0).
    pub residual_force_change_fo: Option<f64>,
    /// The comparison with the closest experimental trace, when there are data.
    pub experiment: Option<TimeSeriesComparison>,
}

/// A model trace compared with its experimental trace.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeriesComparison {
    /// The Herzog & Leonard (1997) curve (`c01` …).
    pub curve: String,
    /// The RMSEs.
    pub rmse: TimeSeriesRmse,
    /// The experimental force at the model's last sample minus the isometric reference line
    /// (37.45 N), over 41.6618 N: the recorded lasting depression or enhancement.
    pub residual_force_change_fo: Option<f64>,
    /// The experimental trace `(t, f/41.6618 N)`, for the figure.
    pub trace: Vec<(f64, f64)>,
}

/// The comparisons of the maximal curve with the testing pool (§2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoolComparison {
    /// Shortening points against the model's shortening curve.
    pub concentric: Option<CurveComparison>,
    /// Lengthening points against the model's lengthening curve.
    pub eccentric: Option<CurveComparison>,
}

/// Everything the benchmark measures on one model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelResults {
    /// The model's name.
    pub model: muscle::ModelId,
    /// Force-velocity points of every ramp trial that ran, in trial order.
    pub points: Vec<TrialPoint>,
    /// `f_iso` of §2.6 at maximal activation, `f_o`.
    pub isometric_force_max_fo: f64,
    /// `f_iso` of §2.6 at sub-maximal activation, `f_o`.
    pub isometric_force_submax_fo: f64,
    /// The Hill fit of the maximal shortening points, or why there is none.
    pub hill_max: Result<HillFit, String>,
    /// The Hill fit of the sub-maximal shortening points, or why there is none.
    pub hill_submax: Result<HillFit, String>,
    /// The testing-pool comparison, when there are data.
    pub pool: Option<PoolComparison>,
    /// The time-series trials that ran.
    pub time_series: Vec<TimeSeriesResult>,
    /// Secant slope of the sub-maximal lengthening curve over the velocities of Joyce &
    /// Rack's 4/s lengthening points, `f_o` per `v_max`, when there are data.
    pub submax_eccentric_slope_fo_per_vmax: Option<f64>,
    /// CE length over `l_o` at the end of the maximal isometric trial (the HL97 reference
    /// length, fully active).
    pub ce_length_isometric_max_norm: Option<f64>,
}

impl ModelResults {
    /// The points `(x, y)` at `level`, shortening or lengthening.
    pub fn curve(&self, level: Level, shortening: bool) -> Vec<(f64, f64)> {
        curve_of(&self.points, level, shortening)
    }

    /// The sub-maximal maximum shortening velocity, `v_max` (negative), if the fit succeeded.
    pub fn submax_vmax_fraction(&self) -> Option<f64> {
        self.hill_submax
            .as_ref()
            .ok()
            .map(|f| f.curve.max_shortening_velocity)
    }

    /// The maximal maximum shortening velocity, `v_max` (negative), if the fit succeeded.
    pub fn max_vmax_fraction(&self) -> Option<f64> {
        self.hill_max
            .as_ref()
            .ok()
            .map(|f| f.curve.max_shortening_velocity)
    }

    /// The mean over the time-series trials of one direction of a window's RMSE, `f_o`.
    pub fn mean_time_series_rmse(&self, shortening: bool, post_ramp: bool) -> Option<f64> {
        let values: Vec<f64> = self
            .time_series
            .iter()
            .filter(|t| t.trial.ramp().is_shortening() == shortening)
            .filter_map(|t| t.experiment.as_ref())
            .filter_map(|e| {
                if post_ramp {
                    e.rmse.post_ramp_fo
                } else {
                    e.rmse.ramp_fo
                }
            })
            .collect();
        (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
    }

    /// The model's `summary.json` entry.
    pub fn summary(&self) -> Value {
        let submax = self.submax_vmax_fraction();
        let points = |level| {
            self.points
                .iter()
                .filter(|p| p.trial.level() == level)
                .map(|p| {
                    json!({
                        "trial": p.trial.id(),
                        "velocity_norm": p.point.velocity_norm,
                        "force_fo": p.point.force_fo,
                    })
                })
                .collect::<Vec<_>>()
        };
        let pool = |pick: fn(&PoolComparison) -> Option<CurveComparison>| {
            self.pool.as_ref().and_then(pick)
        };
        let timeseries: serde_json::Map<String, Value> = self
            .time_series
            .iter()
            .map(|t| {
                let experiment = t.experiment.as_ref();
                (
                    t.trial.id(),
                    json!({
                        "experiment_curve": experiment.map(|e| e.curve.clone()),
                        "rmse_ramp_fo": experiment.and_then(|e| e.rmse.ramp_fo),
                        "rmse_post_ramp_fo": experiment.and_then(|e| e.rmse.post_ramp_fo),
                        "residual_force_change_fo": t.residual_force_change_fo,
                        "experiment_residual_force_change_fo":
                            experiment.and_then(|e| e.residual_force_change_fo),
                    }),
                )
            })
            .collect();
        json!({
            "submax_vmax_fraction": submax,
            "submax_vmax_difference_to_jr1969":
                submax.map(|v| (v - JOYCE_RACK_SUBMAX_VMAX_FRACTION).abs()),
            "max_vmax_fraction": self.max_vmax_fraction(),
            "isometric_force_max_fo": self.isometric_force_max_fo,
            "isometric_force_submax_fo": self.isometric_force_submax_fo,
            "fv_rmse_concentric_fo": pool(|p| p.concentric).map(|c| c.rmse_fo),
            "fv_rmse_eccentric_fo": pool(|p| p.eccentric).map(|c| c.rmse_fo),
            "fv_mean_error_concentric_fo": pool(|p| p.concentric).map(|c| c.mean_error_fo),
            "fv_mean_error_eccentric_fo": pool(|p| p.eccentric).map(|c| c.mean_error_fo),
            "submax_eccentric_slope_fo_per_vmax": self.submax_eccentric_slope_fo_per_vmax,
            "ce_length_isometric_max_norm": self.ce_length_isometric_max_norm,
            "timeseries": timeseries,
            "points_max": points(Level::Maximal),
            "points_submax": points(Level::Submaximal),
        })
    }
}

fn trial_record<'a>(runs: &'a ModelRuns, id: &str) -> Result<&'a TrialRecord, BenchmarkError> {
    runs.trial(id)
        .map(|t| &t.record)
        .ok_or_else(|| BenchmarkError::Analysis {
            context: format!("force-velocity, {}", runs.profile.model),
            message: format!("trial {id} did not run"),
        })
}

/// A Hill fit of the shortening points at `level`, or the reason it failed.
fn hill_fit(points: &[(f64, f64)], isometric_force_fo: f64) -> Result<HillFit, String> {
    fit_model_hill(points, isometric_force_fo).map_err(|e| e.to_string())
}

/// The force over `f_o` of the last sample of a record.
fn final_force_fo(record: &TrialRecord, f_o: f64) -> Option<f64> {
    record
        .force_n
        .last()
        .map(|f| f / f_o)
        .filter(|f| f.is_finite())
}

/// The points `(x, y)` of `points` at `level`, shortening or lengthening.
fn curve_of(points: &[TrialPoint], level: Level, shortening: bool) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter(|p| p.trial.level() == level && p.trial.ramp().is_shortening() == shortening)
        .map(|p| (p.point.velocity_norm, p.point.force_fo))
        .collect()
}

/// The force-velocity point of every ramp trial that ran (§2.3).
fn ramp_points(
    runs: &ModelRuns,
    isometric_max: &TrialRecord,
    isometric_submax: &TrialRecord,
    f_o: f64,
) -> Result<Vec<TrialPoint>, BenchmarkError> {
    let mut points = Vec::new();
    for trial in RampTrial::all() {
        let Some(result) = runs.trial(&trial.id()) else {
            continue;
        };
        let isometric = match trial.level() {
            Level::Maximal => isometric_max,
            Level::Submaximal => isometric_submax,
        };
        let point = force_velocity_point(&result.record, isometric, f_o)
            .map_err(|e| with_trial(e, runs, trial))?;
        points.push(TrialPoint { trial, point });
    }
    Ok(points)
}

/// The time-series trials that ran (§2.5), compared with the data when there are data.
fn time_series_results(
    runs: &ModelRuns,
    points: &[TrialPoint],
    isometric_max: &TrialRecord,
    f_o: f64,
    data: Option<&ForceVelocityData>,
) -> Result<Vec<TimeSeriesResult>, BenchmarkError> {
    let mut results = Vec::new();
    for trial in TIME_SERIES_TRIALS {
        let Some(result) = runs.trial(&trial.id()) else {
            continue;
        };
        let point = points.iter().find(|p| p.trial == trial).map(|p| p.point);
        let experiment = match (data, point) {
            (Some(d), Some(p)) => Some(
                compare_time_series(&result.record, f_o, trial, p.path_velocity_m_per_s, d)
                    .map_err(|e| with_trial(e, runs, trial))?,
            ),
            _ => None,
        };
        let residual_force_change_fo = final_force_fo(&result.record, f_o)
            .zip(final_force_fo(isometric_max, f_o))
            .map(|(ramp, iso)| ramp - iso);
        let record = &result.record;
        results.push(TimeSeriesResult {
            trial,
            model_force: record
                .time_s
                .iter()
                .zip(&record.force_n)
                .map(|(t, f)| (*t, f / f_o))
                .collect(),
            residual_force_change_fo,
            experiment,
        });
    }
    Ok(results)
}

/// Analyses one model's trials; `data` adds the comparisons with experiments.
pub fn analyse_model(
    runs: &ModelRuns,
    data: Option<&ForceVelocityData>,
) -> Result<ModelResults, BenchmarkError> {
    let f_o = Variant::Hl1997.maximum_isometric_force_n();
    let isometric_max = trial_record(runs, Level::Maximal.isometric_id())?;
    let isometric_submax = trial_record(runs, Level::Submaximal.isometric_id())?;
    let points = ramp_points(runs, isometric_max, isometric_submax, f_o)?;
    let curve = |level, shortening| curve_of(&points, level, shortening);
    let isometric_force_max_fo = isometric_active_force_fo(isometric_max, f_o)?;
    let isometric_force_submax_fo = isometric_active_force_fo(isometric_submax, f_o)?;
    Ok(ModelResults {
        model: runs.profile.model,
        isometric_force_max_fo,
        isometric_force_submax_fo,
        hill_max: hill_fit(&curve(Level::Maximal, true), isometric_force_max_fo),
        hill_submax: hill_fit(&curve(Level::Submaximal, true), isometric_force_submax_fo),
        pool: data.map(|d| PoolComparison {
            concentric: compare_curve(&curve(Level::Maximal, true), &d.testing_points(true)),
            eccentric: compare_curve(&curve(Level::Maximal, false), &d.testing_points(false)),
        }),
        submax_eccentric_slope_fo_per_vmax: data
            .and_then(ForceVelocityData::joyce_rack_4_lengthening_range)
            .and_then(|(x0, x1)| secant_slope(&curve(Level::Submaximal, false), x0, x1)),
        time_series: time_series_results(runs, &points, isometric_max, f_o, data)?,
        ce_length_isometric_max_norm: isometric_max
            .ce_length_norm
            .last()
            .copied()
            .filter(|l| l.is_finite()),
        points,
    })
}

/// Compares a trial with the Herzog & Leonard (1997) trace of the closest ramp velocity.
fn compare_time_series(
    record: &TrialRecord,
    f_o: f64,
    trial: RampTrial,
    path_velocity_m_per_s: f64,
    data: &ForceVelocityData,
) -> Result<TimeSeriesComparison, BenchmarkError> {
    let velocities: Vec<f64> = data
        .hl1997_traces
        .iter()
        .map(|t| t.ramp_velocity_mm_per_s)
        .collect();
    let index = closest_velocity(&velocities, path_velocity_m_per_s * 1e3).ok_or_else(|| {
        BenchmarkError::Analysis {
            context: "force-velocity time series".to_string(),
            message: "no Herzog & Leonard (1997) trace with a ramp velocity".to_string(),
        }
    })?;
    let trace = &data.hl1997_traces[index];
    let ramp = trial.ramp();
    let rmse = time_series_rmse(record, f_o, &trace.force, ramp.start_s, ramp.end_s)?;
    let (ts, fs): (Vec<f64>, Vec<f64>) = trace.force.iter().copied().unzip();
    let residual_force_change_fo = record
        .time_s
        .last()
        .and_then(|t| interp_linear(&ts, &fs, *t, Extrapolation::Linear))
        .map(|f| f - HL1997_ISOMETRIC_REFERENCE_N / HL1997_FORCE_NORMALISER_N);
    Ok(TimeSeriesComparison {
        curve: trace.curve.clone(),
        rmse,
        residual_force_change_fo,
        trace: trace.force.clone(),
    })
}

fn with_trial(error: BenchmarkError, runs: &ModelRuns, trial: RampTrial) -> BenchmarkError {
    match error {
        BenchmarkError::Analysis { context, message } => BenchmarkError::Analysis {
            context: format!("{context} ({}, {})", runs.profile.model, trial.id()),
            message,
        },
        other => other,
    }
}
