//! The analyses of the force-velocity benchmark (`protocols.md` §2.3–2.6) as functions of
//! trial records and data points.

use crate::analysis::hill::{HillCurve, HillFit, fit_hill};
use crate::analysis::interpolate::{Extrapolation, interp_linear, rms, sorted_by_x};
use crate::analysis::samples::{first_sample_after, first_sample_at_or_after};
use crate::error::BenchmarkError;
use crate::trial::TrialRecord;

use super::trials::ACTIVATION_END_S;

/// A path velocity above this magnitude, m/s, counts as moving (§2.3 step 1).
pub const MOVING_PATH_VELOCITY_M_PER_S: f64 = 1e-6;

/// The early passive sample of the isometric force `f_iso` of §2.6 is the first after this
/// time, s.
pub const EARLY_PASSIVE_AFTER_S: f64 = 0.1;

/// Initial guess of `p = f(v_max/2)/f_iso` for the models' Hill fits (§2.6).
pub const MODEL_HILL_INITIAL_RATIO: f64 = 0.2;

/// Initial guess of the maximum shortening velocity for the models' Hill fits, `v_max` (§2.6).
pub const MODEL_HILL_INITIAL_VMAX: f64 = -1.0;

/// One point of a model's force-velocity curve (§2.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceVelocityPoint {
    /// Time `t*` of the last moving sample, s.
    pub time_s: f64,
    /// Path velocity at `t*`, m/s (picks the experimental trace of §2.5).
    pub path_velocity_m_per_s: f64,
    /// `x`: the CE velocity at `t*` over `l_o·v_max`.
    pub velocity_norm: f64,
    /// `y`: the force at `t*` over `f_o`, minus the passive reference `f_p`.
    pub force_fo: f64,
}

fn analysis_error(context: &str, message: impl Into<String>) -> BenchmarkError {
    BenchmarkError::Analysis {
        context: context.to_string(),
        message: message.into(),
    }
}

/// The force of sample `index` over `f_o`, an error naming `what` when there is none.
fn force_fo(
    record: &TrialRecord,
    index: usize,
    f_o: f64,
    what: &str,
) -> Result<f64, BenchmarkError> {
    match record.force_n.get(index) {
        Some(f) if f.is_finite() => Ok(f / f_o),
        _ => Err(analysis_error(
            what,
            format!("no finite force at sample {index} of {}", record.len()),
        )),
    }
}

/// The 0-based index of the passive reference sample of §2.3 step 3: with `i_on` the 1-based
/// index of the first sample at or after 0.342 s, the 1-based index `round(0.5·i_on)`.
///
/// On the 0.01 s grid `i_on` is 36 (t = 0.35 s) and the passive sample is the 18th, t = 0.17 s.
pub fn passive_reference_index(times: &[f64]) -> Option<usize> {
    let onset_one_based = first_sample_at_or_after(times, ACTIVATION_END_S)? + 1;
    let passive_one_based = (0.5 * onset_one_based as f64).round() as usize;
    Some(passive_one_based.max(1) - 1)
}

/// The passive reference `f_p` of §2.3: the isometric trial's force at the passive reference
/// sample over `f_o`.
pub fn passive_reference_fo(isometric: &TrialRecord, f_o: f64) -> Result<f64, BenchmarkError> {
    let context = "force-velocity passive reference";
    let index = passive_reference_index(&isometric.time_s)
        .ok_or_else(|| analysis_error(context, "the isometric record ends before activation"))?;
    force_fo(isometric, index, f_o, context)
}

/// The index `t*` of the last sample with `|v_P| > 1e-6 m/s` (§2.3 step 1).
pub fn last_moving_sample(record: &TrialRecord) -> Option<usize> {
    record
        .path_velocity_m_per_s
        .iter()
        .rposition(|v| v.abs() > MOVING_PATH_VELOCITY_M_PER_S)
}

/// The force-velocity point of a ramp trial (§2.3): `x = v_CE(t*)/(l_o v_max)` and
/// `y = f(t*)/f_o − f_p`, with `f_p` from the isometric trial of the same level.
pub fn force_velocity_point(
    ramp: &TrialRecord,
    isometric: &TrialRecord,
    f_o: f64,
) -> Result<ForceVelocityPoint, BenchmarkError> {
    let context = "force-velocity point";
    let index =
        last_moving_sample(ramp).ok_or_else(|| analysis_error(context, "the path never moves"))?;
    let velocity_norm = ramp
        .ce_velocity_norm
        .get(index)
        .copied()
        .filter(|v| v.is_finite())
        .ok_or_else(|| analysis_error(context, format!("no CE velocity at sample {index}")))?;
    let passive = passive_reference_fo(isometric, f_o)?;
    let time_s = ramp
        .time_s
        .get(index)
        .copied()
        .ok_or_else(|| analysis_error(context, "the record's columns differ in length"))?;
    Ok(ForceVelocityPoint {
        time_s,
        path_velocity_m_per_s: ramp.path_velocity_m_per_s[index],
        velocity_norm,
        force_fo: force_fo(ramp, index, f_o, context)? - passive,
    })
}

/// The isometric force `f_iso` of the Hill fit (§2.6): the force of the last sample minus
/// that of the first sample after 0.1 s, over `f_o`.
pub fn isometric_active_force_fo(isometric: &TrialRecord, f_o: f64) -> Result<f64, BenchmarkError> {
    let context = "force-velocity isometric force";
    let early = first_sample_after(&isometric.time_s, EARLY_PASSIVE_AFTER_S)
        .ok_or_else(|| analysis_error(context, "the isometric record ends before 0.1 s"))?;
    let last = isometric.len() - 1;
    Ok(force_fo(isometric, last, f_o, context)? - force_fo(isometric, early, f_o, context)?)
}

/// The Hill hyperbola through `(0, f_iso)` fitted to a model's shortening points `(x, y)`
/// (§2.6, initial guess `p = 0.2`, `v_max = −1`); its `max_shortening_velocity` is the
/// maximum shortening velocity in units of the model's `v_max`.
pub fn fit_model_hill(
    points: &[(f64, f64)],
    isometric_force_fo: f64,
) -> Result<HillFit, BenchmarkError> {
    let initial = HillCurve {
        isometric_force: isometric_force_fo,
        half_velocity_force_ratio: MODEL_HILL_INITIAL_RATIO,
        max_shortening_velocity: MODEL_HILL_INITIAL_VMAX,
    };
    fit_hill(points, &initial).map_err(|source| BenchmarkError::AnalysisFailed {
        context: "force-velocity Hill fit".to_string(),
        source,
    })
}

/// Errors `curve(v) − f` of a model curve, interpolated linearly with extrapolation through
/// its points `(x, y)` (in any order), at the data points `(v, f)`; `None` when the curve has
/// fewer than two points or there are no data points.
pub fn curve_errors(curve: &[(f64, f64)], data: &[(f64, f64)]) -> Option<Vec<f64>> {
    if data.is_empty() {
        return None;
    }
    let (xs, ys): (Vec<f64>, Vec<f64>) = curve.iter().copied().unzip();
    let (xs, ys) = sorted_by_x(&xs, &ys);
    data.iter()
        .map(|(v, f)| Some(interp_linear(&xs, &ys, *v, Extrapolation::Linear)? - f))
        .collect()
}

/// The comparison of a model curve with testing data (§2.4), in `f_o`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveComparison {
    /// Root-mean-square error.
    pub rmse_fo: f64,
    /// Mean signed error (model − data): negative when the model is weaker.
    pub mean_error_fo: f64,
    /// Number of data points.
    pub points: usize,
}

/// Compares a model curve with data points (§2.4); `None` as for [`curve_errors`].
pub fn compare_curve(curve: &[(f64, f64)], data: &[(f64, f64)]) -> Option<CurveComparison> {
    let errors = curve_errors(curve, data)?;
    Some(CurveComparison {
        rmse_fo: rms(&errors)?,
        mean_error_fo: errors.iter().sum::<f64>() / errors.len() as f64,
        points: errors.len(),
    })
}

/// The time-series RMSEs of one ramp trial (§2.5), in `f_o`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSeriesRmse {
    /// Over the samples with `t0 <= t <= t1`.
    pub ramp_fo: Option<f64>,
    /// Over the samples with `t > t1`.
    pub post_ramp_fo: Option<f64>,
}

/// The RMSE of `f_model(t)/f_o − trace(t)` (the trace interpolated linearly with
/// extrapolation; already normalised, points `(t, f)` in any order) over the ramp
/// `t0 <= t <= t1` and after it, `t > t1` (§2.5). A window without samples gives `None`.
pub fn time_series_rmse(
    record: &TrialRecord,
    f_o: f64,
    trace: &[(f64, f64)],
    ramp_start_s: f64,
    ramp_end_s: f64,
) -> Result<TimeSeriesRmse, BenchmarkError> {
    let (ts, fs): (Vec<f64>, Vec<f64>) = trace.iter().copied().unzip();
    let (ts, fs) = sorted_by_x(&ts, &fs);
    let mut ramp = Vec::new();
    let mut post_ramp = Vec::new();
    for (t, f) in record.time_s.iter().zip(&record.force_n) {
        let window = if *t > ramp_end_s {
            &mut post_ramp
        } else if *t >= ramp_start_s {
            &mut ramp
        } else {
            continue;
        };
        let experiment = interp_linear(&ts, &fs, *t, Extrapolation::Linear).ok_or_else(|| {
            analysis_error(
                "force-velocity time series",
                "the experimental trace has fewer than two points",
            )
        })?;
        window.push(f / f_o - experiment);
    }
    Ok(TimeSeriesRmse {
        ramp_fo: rms(&ramp),
        post_ramp_fo: rms(&post_ramp),
    })
}

/// The index of the trace whose ramp velocity is closest to `velocity` (any unit shared by
/// both); `None` when there are none.
pub fn closest_velocity(velocities: &[f64], velocity: f64) -> Option<usize> {
    velocities
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .min_by(|a, b| (a.1 - velocity).abs().total_cmp(&(b.1 - velocity).abs()))
        .map(|(i, _)| i)
}

/// The secant slope of a curve (points `(x, y)` in any order, interpolated linearly with
/// extrapolation) between `x0` and `x1`; `None` for fewer than two points or `x0 == x1`.
pub fn secant_slope(curve: &[(f64, f64)], x0: f64, x1: f64) -> Option<f64> {
    let (xs, ys): (Vec<f64>, Vec<f64>) = curve.iter().copied().unzip();
    let (xs, ys) = sorted_by_x(&xs, &ys);
    let y0 = interp_linear(&xs, &ys, x0, Extrapolation::Linear)?;
    let y1 = interp_linear(&xs, &ys, x1, Extrapolation::Linear)?;
    (x1 != x0).then(|| (y1 - y0) / (x1 - x0))
}

/// Initial guess `(p, v_max [mm/s])` of the Hill fit of Joyce & Rack's 35/s curve (§2.6).
pub const JOYCE_RACK_35_INITIAL: (f64, f64) = (0.0922, -230.0);

/// Initial guess `(p, v_max [mm/s])` of the Hill fit of Joyce & Rack's 4/s curve (§2.6).
pub const JOYCE_RACK_4_INITIAL: (f64, f64) = (0.2409, -75.0);

/// The Hill fits of Joyce & Rack (1969), in mm/s and kg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JoyceRackFits {
    /// The 35 impulses/s curve.
    pub rate_35: HillCurve,
    /// The 4 impulses/s curve.
    pub rate_4: HillCurve,
}

impl JoyceRackFits {
    /// `v_max` at 4/s in units of `v_max` at 35/s, signed (shortening negative).
    pub fn submax_vmax_fraction(&self) -> f64 {
        self.rate_4.max_shortening_velocity / self.rate_35.max_shortening_velocity.abs()
    }
}

/// The Hill fit of one Joyce & Rack curve `(v [mm/s], f [kg])`: fitted to its points with
/// `v <= 0`, `f_iso` the force of the point nearest zero velocity.
fn joyce_rack_hill(
    points: &[(f64, f64)],
    initial: (f64, f64),
) -> Result<HillCurve, BenchmarkError> {
    let context = "Joyce & Rack (1969) Hill fit";
    let shortening: Vec<(f64, f64)> = points.iter().copied().filter(|(v, _)| *v <= 0.0).collect();
    let isometric_force = shortening
        .iter()
        .min_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
        .map(|(_, f)| *f)
        .ok_or_else(|| analysis_error(context, "no shortening points"))?;
    let guess = HillCurve {
        isometric_force,
        half_velocity_force_ratio: initial.0,
        max_shortening_velocity: initial.1,
    };
    let fit = fit_hill(&shortening, &guess).map_err(|source| BenchmarkError::AnalysisFailed {
        context: context.to_string(),
        source,
    })?;
    Ok(fit.curve)
}

/// The Hill fits of Joyce & Rack's 35/s and 4/s curves (§2.4, §2.6): `v_max` 186.42 mm/s and
/// 92.44 mm/s, ratio 0.4959, in the benchmark's scripts.
pub fn fit_joyce_rack(
    rate_35: &[(f64, f64)],
    rate_4: &[(f64, f64)],
) -> Result<JoyceRackFits, BenchmarkError> {
    Ok(JoyceRackFits {
        rate_35: joyce_rack_hill(rate_35, JOYCE_RACK_35_INITIAL)?,
        rate_4: joyce_rack_hill(rate_4, JOYCE_RACK_4_INITIAL)?,
    })
}
