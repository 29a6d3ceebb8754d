//! The analyses of `protocols.md` §1.4 as pure functions: the sample rule, the passive curve
//! and its subtraction, the active points of the isometric trials, RMSE against pooled testing
//! points, peaks, and the length range over which a model follows the data.

use crate::analysis::interpolate::{Extrapolation, interp_linear, rms, sorted_by_x};
use crate::analysis::samples::first_sample_after;
use crate::trial::TrialRecord;

/// Fraction of the trial duration after which the isometric force is read (§1.4 step 1).
pub const SAMPLE_FRACTION_B: f64 = 0.95;

/// Fraction of the trial duration of the first marker of the time-series panels (§1.4 step 9).
pub const SAMPLE_FRACTION_A: f64 = 0.25;

/// A force-length curve sampled at increasing lengths: the passive curve of the passive ramp,
/// `(l~(t), f(t)/f_o)`, or the ramp's force over its path length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SampledCurve {
    /// Lengths, ascending (normalised CE lengths for the passive curve).
    pub length: Vec<f64>,
    /// Forces over `f_o` at those lengths.
    pub force_fo: Vec<f64>,
}

impl SampledCurve {
    /// The curve through `points` `(l~, f/f_o)`, sorted by length; points with a non-finite
    /// coordinate (VEXAT's first call computes no CE length) are left out.
    pub fn from_points(points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        let (xs, ys): (Vec<f64>, Vec<f64>) = points
            .into_iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .unzip();
        let (length, force_fo) = sorted_by_x(&xs, &ys);
        Self { length, force_fo }
    }

    /// The passive curve of a passive ramp record: every sample's `(l~, f/f_o)` (§1.4 step 3).
    pub fn of_record(record: &TrialRecord, maximum_isometric_force_n: f64) -> Self {
        Self::from_points(
            record
                .ce_length_norm
                .iter()
                .zip(&record.force_n)
                .map(|(l, f)| (*l, f / maximum_isometric_force_n)),
        )
    }

    /// The force at `length` by linear interpolation, extrapolated linearly beyond the ends;
    /// `None` for a curve of fewer than two points or a non-finite length.
    pub fn force_at(&self, length: f64) -> Option<f64> {
        interp_linear(&self.length, &self.force_fo, length, Extrapolation::Linear)
    }

    /// Points `(l~, f/f_o)` in order.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.length
            .iter()
            .copied()
            .zip(self.force_fo.iter().copied())
            .collect()
    }

    /// Where the curve first rises through `level` (walking towards longer lengths), by linear
    /// interpolation inside the crossing segment, with that segment's slope; `None` when it
    /// never reaches `level`.
    pub fn first_crossing(&self, level: f64) -> Option<Crossing> {
        let (xs, ys) = (&self.length, &self.force_fo);
        (1..xs.len()).find_map(|i| {
            let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
            if !(y0 < level && y1 >= level) || x1 <= x0 {
                return None;
            }
            let slope = (y1 - y0) / (x1 - x0);
            Some(Crossing {
                length: x0 + (level - y0) / slope,
                slope,
            })
        })
    }
}

/// Where a curve crosses a force level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Length of the crossing, in the curve's length unit.
    pub length: f64,
    /// Slope of the curve there, `f_o` per length unit.
    pub slope: f64,
}

/// One isometric trial reduced to a point of the active force-length curve (§1.4 steps 2–4).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ActivePoint {
    /// Nominal normalised length `n` of the trial's path (§1.2).
    pub nominal_length_norm: f64,
    /// Model CE length at `t_B`, over the along-fibre `l_o` (§0.6).
    pub ce_length_norm: f64,
    /// Total force at `t_B` over `f_o`.
    pub total_force_fo: f64,
    /// Passive force of the passive curve at that CE length, over `f_o`.
    pub passive_force_fo: f64,
    /// Active force `f_A = total − passive`, over `f_o`.
    pub active_force_fo: f64,
    /// Activation at `t_B`.
    pub activation: f64,
}

/// The active point of an isometric record: CE length and total force at the first sample
/// after `0.95·duration`, minus the passive curve at that CE length.
///
/// # Errors
/// A message when the record has no sample after `0.95·duration`, the model computed no CE
/// length there, or the passive curve cannot be evaluated.
pub fn active_point(
    record: &TrialRecord,
    nominal_length_norm: f64,
    duration_s: f64,
    passive: &SampledCurve,
    maximum_isometric_force_n: f64,
) -> Result<ActivePoint, String> {
    let threshold = SAMPLE_FRACTION_B * duration_s;
    let b = first_sample_after(&record.time_s, threshold)
        .ok_or_else(|| format!("no output sample after t = {threshold} s"))?;
    let ce_length_norm = record.ce_length_norm[b];
    let total_force_fo = record.force_n[b] / maximum_isometric_force_n;
    if !ce_length_norm.is_finite() || !total_force_fo.is_finite() {
        return Err(format!(
            "CE length {ce_length_norm} or force {total_force_fo} f_o at t = {} s is not finite",
            record.time_s[b]
        ));
    }
    let passive_force_fo = passive
        .force_at(ce_length_norm)
        .ok_or("the passive curve has fewer than two points")?;
    Ok(ActivePoint {
        nominal_length_norm,
        ce_length_norm,
        total_force_fo,
        passive_force_fo,
        active_force_fo: total_force_fo - passive_force_fo,
        activation: record.activation[b],
    })
}

/// The residuals `model(l~_e) − f~_e` of testing points `(l~_e, f~_e)` against the model
/// curve through `model` `(l~, f)` (sorted here), interpolated linearly and extrapolated
/// linearly beyond its ends; `None` when the model curve has fewer than two points.
pub fn residuals(model: &[(f64, f64)], testing: &[(f64, f64)]) -> Option<Vec<f64>> {
    let (xs, ys): (Vec<f64>, Vec<f64>) = model.iter().copied().unzip();
    let (xs, ys) = sorted_by_x(&xs, &ys);
    testing
        .iter()
        .map(|(x, y)| interp_linear(&xs, &ys, *x, Extrapolation::Linear).map(|m| m - y))
        .collect()
}

/// Root-mean-square of [`residuals`] (§1.4 steps 6–7), in the units of the forces; `None`
/// without testing points or with a model curve of fewer than two points.
///
/// ```
/// use benchmark::experiments::force_length::analysis::rmse_against;
/// // Model f = l; testing points 0.1 above and below it.
/// let model = [(0.0, 0.0), (1.0, 1.0)];
/// assert!((rmse_against(&model, &[(0.5, 0.6), (2.0, 1.9)]).unwrap() - 0.1).abs() < 1e-12);
/// ```
pub fn rmse_against(model: &[(f64, f64)], testing: &[(f64, f64)]) -> Option<f64> {
    rms(&residuals(model, testing)?)
}

/// The point of largest force (the first of equal ones); `None` for no points.
pub fn peak(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .fold(None, |best: Option<(f64, f64)>, p| match best {
            Some(b) if b.1 >= p.1 => Some(b),
            _ => Some(p),
        })
}

/// The RMSE of residuals in length bins: the bin of centre `c` holds the testing points with
/// `c − w/2 ≤ l~_e < c + w/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengthBin {
    /// Bin centre, `l_o`.
    pub centre_norm: f64,
    /// Testing points in the bin.
    pub points: usize,
    /// RMSE of their residuals, `f_o` (`None` for an empty bin).
    pub rmse_fo: Option<f64>,
}

/// Bins of width `width` centred on `centres`, each with the RMSE of the residuals of the
/// testing lengths that fall in it.
pub fn binned_rmse(
    lengths: &[f64],
    residuals: &[f64],
    centres: &[f64],
    width: f64,
) -> Vec<LengthBin> {
    centres
        .iter()
        .map(|&c| {
            let inside: Vec<f64> = lengths
                .iter()
                .zip(residuals)
                .filter(|(l, _)| **l >= c - width / 2.0 && **l < c + width / 2.0)
                .map(|(_, e)| *e)
                .collect();
            LengthBin {
                centre_norm: c,
                points: inside.len(),
                rmse_fo: rms(&inside),
            }
        })
        .collect()
}

/// The length range over which a model follows the data: the run of consecutive bins around
/// the bin holding `l~ = 1` whose RMSE is at most `threshold_fo` (empty bins neither extend nor
/// end the run), from the lower edge of its first agreeing bin to the upper edge of its last.
/// `None` when the bin at `l~ = 1` itself disagrees or is absent.
pub fn agreement_range(bins: &[LengthBin], width: f64, threshold_fo: f64) -> Option<(f64, f64)> {
    let agrees = |b: &LengthBin| b.rmse_fo.map(|r| r <= threshold_fo);
    let centre = bins
        .iter()
        .position(|b| (b.centre_norm - 1.0).abs() < width / 2.0 + 1e-12)?;
    if agrees(&bins[centre]) != Some(true) {
        return None;
    }
    let mut lower = centre;
    for i in (0..centre).rev() {
        match agrees(&bins[i]) {
            Some(true) => lower = i,
            Some(false) => break,
            None => {}
        }
    }
    let mut upper = centre;
    for (i, bin) in bins.iter().enumerate().skip(centre + 1) {
        match agrees(bin) {
            Some(true) => upper = i,
            Some(false) => break,
            None => {}
        }
    }
    Some((
        bins[lower].centre_norm - width / 2.0,
        bins[upper].centre_norm + width / 2.0,
    ))
}
