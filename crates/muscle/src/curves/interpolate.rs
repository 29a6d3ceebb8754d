//! Linear interpolation in a table: the one rule behind every piecewise-linear curve of the
//! workspace (load curves, moving path points, driver schedules, data comparisons).

/// What a table gives beyond its first and last abscissae.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Beyond {
    /// The line of the first (last) segment of non-zero width continues: LS-DYNA's load
    /// curves, Matlab's `interp1(..., 'linear', 'extrap')`.
    Extend,
    /// The first (last) value is held, with slope 0: OpenSim's tables of moving path points,
    /// prescribed schedules.
    Hold,
}

/// The value at `x` of the piecewise-linear function through the points `(xs[i], ys[i])`, and
/// its slope there.
///
/// `xs` must not decrease and `ys` must be as long as `xs`; the curve types that call this check
/// both when they are built (a table that breaks the rule gives a meaningless value, never a
/// panic). A table of one point is that point's value everywhere, with slope 0; an empty one
/// has no value (NaN), and neither has a NaN `x`.
///
/// * Between the first and last abscissae the value is interpolated linearly between the two
///   points that bracket `x`. A repeated abscissa is a step: at exactly that abscissa the value
///   and slope are those of the segment that ends there (the left side), just beyond it the
///   right side's.
/// * Beyond them, as `beyond` says.
///
/// ```
/// use muscle::curves::{Beyond, interpolate};
/// let (xs, ys) = ([0.0, 1.0, 1.0, 2.0], [0.0, 2.0, 5.0, 6.0]);
/// assert_eq!(interpolate(&xs, &ys, 0.5, Beyond::Hold), (1.0, 2.0));
/// assert_eq!(interpolate(&xs, &ys, 1.0, Beyond::Hold), (2.0, 2.0)); // left side of the step
/// assert_eq!(interpolate(&xs, &ys, 1.5, Beyond::Hold), (5.5, 1.0));
/// assert_eq!(interpolate(&xs, &ys, 3.0, Beyond::Hold), (6.0, 0.0));
/// assert_eq!(interpolate(&xs, &ys, 3.0, Beyond::Extend), (7.0, 1.0));
/// assert_eq!(interpolate(&xs, &ys, -1.0, Beyond::Extend), (-2.0, 2.0));
/// ```
#[inline]
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64, beyond: Beyond) -> (f64, f64) {
    let n = xs.len().min(ys.len());
    match n {
        _ if x.is_nan() => return (f64::NAN, f64::NAN),
        0 => return (f64::NAN, f64::NAN),
        1 => return (ys[0], 0.0),
        _ => {}
    }
    let (first, last) = (0, n - 1);
    if x <= xs[first] || x >= xs[last] {
        let (end, segment) = if x <= xs[first] {
            (first, (1..n).find(|&i| xs[i] > xs[i - 1]).unwrap_or(1))
        } else {
            (last, (1..n).rev().find(|&i| xs[i] > xs[i - 1]).unwrap_or(1))
        };
        return match beyond {
            Beyond::Hold => (ys[end], 0.0),
            Beyond::Extend => {
                let slope = segment_slope(xs, ys, segment);
                (ys[end] + slope * (x - xs[end]), slope)
            }
        };
    }
    // The first index with xs[i] >= x: xs[0] < x < xs[n-1], so 1 <= i <= n-1 and the segment
    // [i-1, i] has non-zero width (xs[i-1] < x <= xs[i]).
    let i = xs[..n].partition_point(|&xi| xi < x);
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    (y0 + (y1 - y0) * (x - x0) / (x1 - x0), (y1 - y0) / (x1 - x0))
}

/// The slope of the segment that ends at point `i` (0 for a segment of zero width).
#[inline]
fn segment_slope(xs: &[f64], ys: &[f64], i: usize) -> f64 {
    let width = xs[i] - xs[i - 1];
    if width > 0.0 {
        (ys[i] - ys[i - 1]) / width
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nodes_give_their_values_and_the_left_slope() {
        let (xs, ys) = ([0.0, 1.0, 4.0], [2.0, -1.0, 5.0]);
        assert_eq!(interpolate(&xs, &ys, 0.0, Beyond::Extend), (2.0, -3.0));
        assert_eq!(interpolate(&xs, &ys, 1.0, Beyond::Extend), (-1.0, -3.0));
        assert_eq!(interpolate(&xs, &ys, 4.0, Beyond::Hold), (5.0, 0.0));
        assert_eq!(interpolate(&xs, &ys, 2.5, Beyond::Hold), (2.0, 2.0));
    }

    #[test]
    fn extension_skips_end_segments_of_zero_width() {
        // A step at each end: the extension has the slope of the inner segment.
        let (xs, ys) = ([0.0, 0.0, 1.0, 1.0], [5.0, 1.0, 3.0, 9.0]);
        assert_eq!(interpolate(&xs, &ys, -1.0, Beyond::Extend), (3.0, 2.0));
        assert_eq!(interpolate(&xs, &ys, 2.0, Beyond::Extend), (11.0, 2.0));
        assert_eq!(interpolate(&xs, &ys, 0.5, Beyond::Extend), (2.0, 2.0));
    }

    #[test]
    fn short_tables_do_not_panic() {
        assert_eq!(interpolate(&[1.0], &[4.0], 9.0, Beyond::Extend), (4.0, 0.0));
        assert!(interpolate(&[], &[], 0.0, Beyond::Hold).0.is_nan());
        assert!(
            interpolate(&[0.0, 1.0], &[0.0, 1.0], f64::NAN, Beyond::Hold)
                .0
                .is_nan()
        );
        // All abscissae equal: no segment has a slope.
        assert_eq!(
            interpolate(&[1.0, 1.0], &[2.0, 3.0], 5.0, Beyond::Extend),
            (3.0, 0.0)
        );
    }
}
