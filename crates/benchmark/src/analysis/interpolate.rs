//! Linear interpolation, evenly spaced grids and root-mean-square errors: the building blocks
//! of every comparison between a model trace and a data set.

use muscle::curves::{Beyond, interpolate};

/// What linear interpolation does outside the sampled range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extrapolation {
    /// Extend the first or last segment's line (Matlab `interp1(..., 'linear', 'extrap')`).
    Linear,
    /// No value outside the range (Matlab's `NaN`, here `None`).
    None,
}

/// The value at `x` of the piecewise-linear function through `(xs[i], ys[i])`:
/// [`muscle::curves::interpolate`], with no value outside the sampled range unless
/// `extrapolation` extends it.
///
/// `xs` must be sorted ascending (a repeated abscissa is a step, worth its left side there) and
/// `xs` and `ys` of equal length with at least two points; otherwise, or for a non-finite `x`,
/// `None`.
///
/// ```
/// use benchmark::analysis::interpolate::{Extrapolation, interp_linear};
/// let (xs, ys) = ([0.0, 1.0, 2.0], [0.0, 10.0, 30.0]);
/// assert_eq!(interp_linear(&xs, &ys, 1.5, Extrapolation::None), Some(20.0));
/// assert_eq!(interp_linear(&xs, &ys, 3.0, Extrapolation::Linear), Some(50.0));
/// assert_eq!(interp_linear(&xs, &ys, 3.0, Extrapolation::None), None);
/// ```
pub fn interp_linear(xs: &[f64], ys: &[f64], x: f64, extrapolation: Extrapolation) -> Option<f64> {
    let n = xs.len();
    if n < 2 || ys.len() != n || !x.is_finite() {
        return None;
    }
    if (x < xs[0] || x > xs[n - 1]) && extrapolation == Extrapolation::None {
        return None;
    }
    Some(interpolate(xs, ys, x, Beyond::Extend).0)
}

/// Sorts the points `(xs[i], ys[i])` by `x`, for interpolation through data digitised in any
/// order.
pub fn sorted_by_x(xs: &[f64], ys: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut points: Vec<(f64, f64)> = xs.iter().copied().zip(ys.iter().copied()).collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points.into_iter().unzip()
}

/// `n` evenly spaced values from `start` to `end`, both included (Matlab `linspace`).
///
/// ```
/// use benchmark::analysis::interpolate::linspace;
/// assert_eq!(linspace(1.0, 2.0, 3), vec![1.0, 1.5, 2.0]);
/// ```
pub fn linspace(start: f64, end: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![end],
        _ => (0..n)
            .map(|i| {
                if i == n - 1 {
                    end
                } else {
                    start + (end - start) * i as f64 / (n - 1) as f64
                }
            })
            .collect(),
    }
}

/// Root-mean-square of `errors`; `None` when there are none.
///
/// ```
/// use benchmark::analysis::interpolate::rms;
/// assert_eq!(rms(&[3.0, -3.0]), Some(3.0));
/// ```
pub fn rms(errors: &[f64]) -> Option<f64> {
    if errors.is_empty() {
        return None;
    }
    Some((errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_at_the_nodes_returns_the_node_values() {
        let (xs, ys) = ([0.0, 1.0, 4.0], [2.0, -1.0, 5.0]);
        for (x, y) in xs.iter().zip(ys) {
            assert_eq!(interp_linear(&xs, &ys, *x, Extrapolation::None), Some(y));
        }
        // Below the range: the first segment's line, slope -3.
        assert_eq!(
            interp_linear(&xs, &ys, -1.0, Extrapolation::Linear),
            Some(5.0)
        );
    }

    #[test]
    fn too_few_points_or_mismatched_lengths_give_none() {
        assert_eq!(
            interp_linear(&[1.0], &[1.0], 1.0, Extrapolation::Linear),
            None
        );
        assert_eq!(
            interp_linear(&[1.0, 2.0], &[1.0], 1.0, Extrapolation::Linear),
            None
        );
        assert_eq!(rms(&[]), None);
    }
}
