//! The analyses of `protocols.md` §3.4–3.6 as functions on sampled traces: the three-phase
//! RMSE, the sample nearest a time, the first crossing of an injury threshold, and the ramp
//! onset detection of the experimental force-length view (zero-phase Butterworth filtering).

use crate::analysis::interpolate::{Extrapolation, interp_linear, linspace, rms};
use crate::error::BenchmarkError;

use super::trials::{RampTiming, STIMULATION_AFTER_RAMP_S};

/// Number of evenly spaced comparison times in each RMSE phase.
pub const PHASE_SAMPLES: usize = 100;
/// The deactivated phase ends at this fraction of the shorter of the two records.
pub const DEACTIVATED_END_FRACTION: f64 = 0.99;
/// Cut-off of the onset-detection low-pass filter, Hz.
pub const ONSET_FILTER_CUTOFF_HZ: f64 = 5.0;
/// Sample rate of the experimental traces, Hz.
pub const EXPERIMENT_SAMPLE_RATE_HZ: f64 = 100.0;
/// The onset moves earlier while the force rises by more than this between samples, N.
pub const ONSET_FORCE_STEP_N: f64 = 0.1;

/// A time window `[start_s, end_s]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Start, s.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

/// The three comparison windows of §3.4, from the simulated phase boundaries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseWindows {
    /// The ramp `[t_s, t_e]`.
    pub ramp: Window,
    /// The active hold `[t_e, t_e + 5 s]`.
    pub hold: Window,
    /// After deactivation `[t_e + 5 s, 0.99 · min(t_end,sim, t_end,exp)]`.
    pub deactivated: Window,
}

impl PhaseWindows {
    /// The windows of a trial with `timing` whose simulated record ends at
    /// `simulation_end_s` and whose experimental trace ends at `experiment_end_s`.
    pub fn new(timing: &RampTiming, simulation_end_s: f64, experiment_end_s: f64) -> Self {
        let off = timing.end_s + STIMULATION_AFTER_RAMP_S;
        Self {
            ramp: Window {
                start_s: timing.start_s,
                end_s: timing.end_s,
            },
            hold: Window {
                start_s: timing.end_s,
                end_s: off,
            },
            deactivated: Window {
                start_s: off,
                end_s: DEACTIVATED_END_FRACTION * simulation_end_s.min(experiment_end_s),
            },
        }
    }
}

/// A sampled trace `(time_s[i], value[i])`, times ascending.
#[derive(Debug, Clone, Copy)]
pub struct Trace<'a> {
    /// Sample times, s.
    pub time_s: &'a [f64],
    /// Values.
    pub value: &'a [f64],
}

/// RMSE between `model` and `experiment` at [`PHASE_SAMPLES`] evenly spaced times of
/// `window`, both linearly interpolated; an error when the window leaves either trace.
pub fn window_rmse(
    model: Trace<'_>,
    experiment: Trace<'_>,
    window: Window,
    context: &str,
) -> Result<f64, BenchmarkError> {
    let times = linspace(window.start_s, window.end_s, PHASE_SAMPLES);
    let mut errors = Vec::with_capacity(times.len());
    for t in times {
        let at = |trace: Trace<'_>, which: &str| {
            interp_linear(trace.time_s, trace.value, t, Extrapolation::None).ok_or_else(|| {
                BenchmarkError::Analysis {
                    context: context.to_string(),
                    message: format!("t = {t} s lies outside the {which} trace"),
                }
            })
        };
        errors.push(at(model, "model")? - at(experiment, "experimental")?);
    }
    rms(&errors).ok_or_else(|| BenchmarkError::Analysis {
        context: context.to_string(),
        message: "empty RMSE window".to_string(),
    })
}

/// Index and value of the largest finite value, the first one on a tie.
pub fn maximum(values: &[f64]) -> Option<(usize, f64)> {
    values
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .fold(None, |best, (i, v)| match best {
            Some((_, b)) if b >= v => best,
            _ => Some((i, v)),
        })
}

/// The sample at which a force first reached an injury threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Index of the sample.
    pub index: usize,
    /// Its time, s.
    pub time_s: f64,
    /// Its force, N.
    pub force_n: f64,
    /// Its normalised CE length (§0.6).
    pub length_norm: f64,
}

/// The first sample with `force_n / maximum_isometric_force_n >= threshold_fo` (§3.6), or
/// `None` when the force never gets there.
pub fn first_crossing(
    time_s: &[f64],
    force_n: &[f64],
    ce_length_norm: &[f64],
    maximum_isometric_force_n: f64,
    threshold_fo: f64,
) -> Option<Crossing> {
    let index = force_n
        .iter()
        .position(|f| f / maximum_isometric_force_n >= threshold_fo)?;
    Some(Crossing {
        index,
        time_s: *time_s.get(index)?,
        force_n: force_n[index],
        length_norm: *ce_length_norm.get(index)?,
    })
}

/// Coefficients `(b, a)` of a 2nd-order low-pass Butterworth filter with cut-off
/// `cutoff_hz` at sample rate `sample_rate_hz` (bilinear transform with pre-warping, as
/// Matlab's `butter(2, 2 fc / fs)`); `a[0] = 1`.
pub fn butterworth_low_pass_2(cutoff_hz: f64, sample_rate_hz: f64) -> ([f64; 3], [f64; 3]) {
    let k = (std::f64::consts::PI * cutoff_hz / sample_rate_hz).tan();
    let k2 = k * k;
    let norm = 1.0 + std::f64::consts::SQRT_2 * k + k2;
    let b0 = k2 / norm;
    (
        [b0, 2.0 * b0, b0],
        [
            1.0,
            2.0 * (k2 - 1.0) / norm,
            (1.0 - std::f64::consts::SQRT_2 * k + k2) / norm,
        ],
    )
}

/// Runs the 2nd-order filter `(b, a)` over `x` (direct form II transposed) from the state
/// `state`.
fn filter_from(b: &[f64; 3], a: &[f64; 3], x: &[f64], mut state: [f64; 2]) -> Vec<f64> {
    x.iter()
        .map(|&xi| {
            let y = b[0] * xi + state[0];
            state = [b[1] * xi - a[1] * y + state[1], b[2] * xi - a[2] * y];
            y
        })
        .collect()
}

/// The state of the filter in steady state under a unit input (Matlab's and SciPy's `zi`).
fn unit_steady_state(b: &[f64; 3], a: &[f64; 3]) -> [f64; 2] {
    let gain = b.iter().sum::<f64>() / a.iter().sum::<f64>();
    let second = b[2] - a[2] * gain;
    [b[1] - a[1] * gain + second, second]
}

/// Zero-phase filtering of `x` with the 2nd-order filter `(b, a)`, as Matlab's `filtfilt`:
/// `x` is extended at both ends by the point reflection of its first and last 6 samples, the
/// filter runs forward and backward, each pass started in the steady state of its first
/// value, and the extension is removed. `None` when `x` has 6 samples or fewer.
pub fn filtfilt(b: &[f64; 3], a: &[f64; 3], x: &[f64]) -> Option<Vec<f64>> {
    const EDGE: usize = 6; // 3 × (filter length − 1)
    let n = x.len();
    if n <= EDGE {
        return None;
    }
    let mut extended = Vec::with_capacity(n + 2 * EDGE);
    extended.extend((1..=EDGE).rev().map(|i| 2.0 * x[0] - x[i]));
    extended.extend_from_slice(x);
    extended.extend((1..=EDGE).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
    let zi = unit_steady_state(b, a);
    let scaled = |v: f64| [zi[0] * v, zi[1] * v];
    let forward = filter_from(b, a, &extended, scaled(extended[0]));
    let reversed: Vec<f64> = forward.into_iter().rev().collect();
    let mut backward = filter_from(b, a, &reversed, scaled(reversed[0]));
    backward.reverse();
    Some(backward[EDGE..EDGE + n].to_vec())
}

/// Derivative of evenly sampled `x` (interval `h`): central differences inside, one-sided
/// differences at the two ends.
pub fn central_difference(x: &[f64], h: f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| match i {
            _ if n < 2 => 0.0,
            0 => (x[1] - x[0]) / h,
            _ if i == n - 1 => (x[n - 1] - x[n - 2]) / h,
            _ => (x[i + 1] - x[i - 1]) / (2.0 * h),
        })
        .collect()
}

/// The ramp onset of an experimental trace (§3.5): the length filtered (zero-phase 2nd-order
/// 5 Hz Butterworth at 100 Hz), differentiated by central differences and filtered again,
/// twice; the onset is the sample of the largest second derivative, moved earlier one sample
/// at a time while the force rose by more than 0.1 N from the sample before. `None` for a
/// trace too short to filter.
pub fn detect_ramp_onset(length_mm: &[f64], force_n: &[f64]) -> Option<usize> {
    let (b, a) = butterworth_low_pass_2(ONSET_FILTER_CUTOFF_HZ, EXPERIMENT_SAMPLE_RATE_HZ);
    let h = 1.0 / EXPERIMENT_SAMPLE_RATE_HZ;
    let smooth_length = filtfilt(&b, &a, length_mm)?;
    let velocity = filtfilt(&b, &a, &central_difference(&smooth_length, h))?;
    let acceleration = filtfilt(&b, &a, &central_difference(&velocity, h))?;
    let (mut onset, _) = maximum(&acceleration)?;
    while onset > 0
        && onset < force_n.len()
        && force_n[onset] - force_n[onset - 1] > ONSET_FORCE_STEP_N
    {
        onset -= 1;
    }
    Some(onset)
}
