//! Picking output samples by time: the scripts' `find(t > threshold, 1)` and its kin, with a
//! tolerance for the rounding noise that sample times carry.

/// How far from a threshold a sample time must lie to count as past it, s: sample times carry
/// rounding noise (a sample at 1.9 s may read 1.9000000000000004), and rules such as §1.4's
/// "first sample after 1.9 s" pick the *next* sample (1.91 s), so noise must not make the
/// sample at the threshold qualify.
pub const TIME_TOLERANCE_S: f64 = 1e-9;

/// Index of the first sample with a time after `threshold_s` (the scripts'
/// `find(t > threshold, 1)`, with [`TIME_TOLERANCE_S`]); `None` when no sample is that late.
///
/// ```
/// use benchmark::analysis::samples::first_sample_after;
/// assert_eq!(first_sample_after(&[0.0, 1.9000000000000004, 1.91], 1.9), Some(2));
/// ```
pub fn first_sample_after(time_s: &[f64], threshold_s: f64) -> Option<usize> {
    time_s
        .iter()
        .position(|&t| t > threshold_s + TIME_TOLERANCE_S)
}

/// Index of the first sample at or after `threshold_s` (`find(t >= threshold, 1)`, with
/// [`TIME_TOLERANCE_S`]); `None` when no sample is that late.
///
/// ```
/// use benchmark::analysis::samples::first_sample_at_or_after;
/// assert_eq!(first_sample_at_or_after(&[0.0, 0.34199999999999997, 0.35], 0.342), Some(1));
/// ```
pub fn first_sample_at_or_after(time_s: &[f64], threshold_s: f64) -> Option<usize> {
    time_s
        .iter()
        .position(|&t| t >= threshold_s - TIME_TOLERANCE_S)
}

/// Index of the sample of `time_s` nearest to `t` (the earlier one on a tie); `None` for an
/// empty record.
pub fn nearest_sample(time_s: &[f64], t: f64) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, ti) in time_s.iter().enumerate() {
        let distance = (ti - t).abs();
        if best.is_none_or(|(_, d)| distance < d) {
            best = Some((i, distance));
        }
    }
    best.map(|(i, _)| i)
}
