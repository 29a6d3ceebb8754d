//! Panel geometry independent of plotters: axis ranges, clipping of lines to the plotted
//! box, tick labels.

use crate::{FigureError, Panel, Series};

/// Fraction of the data span added on each side of an automatic axis range.
const MARGIN_FRACTION: f64 = 0.05;

/// Tick mantissas of a logarithmic axis, sparsest first.
const LOG_MANTISSAS: [&[f64]; 3] = [
    &[1.0],
    &[1.0, 2.0, 5.0],
    &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
];

/// Fewest labelled ticks wanted on a logarithmic axis.
const MIN_LOG_TICKS: usize = 3;

/// Most labelled ticks on a logarithmic axis.
const MAX_LOG_TICKS: usize = 10;

/// Most minor grid lines on a logarithmic axis (none beyond).
const MAX_LOG_MINOR: usize = 100;

/// The ticks of a logarithmic axis.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LogTicks {
    /// Labelled ticks with grid lines.
    pub(crate) labelled: Vec<f64>,
    /// Unlabelled minor grid lines (the other integer multiples of powers of ten).
    pub(crate) minor: Vec<f64>,
}

/// One axis of a panel: the plotted range and whether it is logarithmic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    /// Lower end of the plotted range.
    pub(crate) lo: f64,
    /// Upper end of the plotted range.
    pub(crate) hi: f64,
    /// Logarithmic scale (`lo > 0`).
    pub(crate) log: bool,
}

impl Axis {
    /// Whether `v` can be placed on this kind of axis at all (finite; positive on a log axis).
    fn accepts(log: bool, v: f64) -> bool {
        v.is_finite() && (!log || v > 0.0)
    }

    /// `v` in the axis' linear drawing space (its logarithm on a log axis).
    fn to_linear(self, v: f64) -> f64 {
        if self.log { v.ln() } else { v }
    }

    /// The inverse of [`Axis::to_linear`].
    fn value_at_linear(self, u: f64) -> f64 {
        if self.log { u.exp() } else { u }
    }

    /// Whether `v` lies in the plotted range.
    pub(crate) fn contains(self, v: f64) -> bool {
        Self::accepts(self.log, v) && (self.lo..=self.hi).contains(&v)
    }

    /// Position of `v` along the axis, 0 at `lo` and 1 at `hi`.
    pub(crate) fn fraction(self, v: f64) -> f64 {
        let (lo, hi) = (self.to_linear(self.lo), self.to_linear(self.hi));
        (self.to_linear(v) - lo) / (hi - lo)
    }

    /// The axis spanning `values` (those this kind of axis accepts) with a margin; a unit
    /// range (a decade on a log axis) when there are none, a widened one when all are equal.
    fn automatic(log: bool, values: impl Iterator<Item = f64>) -> Self {
        let linear = |v: f64| if log { v.ln() } else { v };
        let (lo, hi) = values
            .filter(|&v| Self::accepts(log, v))
            .map(linear)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), u| {
                (lo.min(u), hi.max(u))
            });
        let (lo, hi) = if lo > hi {
            (0.0, if log { 10f64.ln() } else { 1.0 })
        } else if lo == hi {
            let half = if log || lo == 0.0 {
                0.5
            } else {
                0.1 * lo.abs()
            };
            (lo - half, hi + half)
        } else {
            let margin = MARGIN_FRACTION * (hi - lo);
            (lo - margin, hi + margin)
        };
        let axis = Self { lo, hi, log };
        Self {
            lo: axis.value_at_linear(lo),
            hi: axis.value_at_linear(hi),
            log,
        }
    }

    /// Ticks of a logarithmic axis: the sparsest of decades, 1-2-5 or 1…9 multiples of
    /// powers of ten that gives [`MIN_LOG_TICKS`] labels, thinned to [`MAX_LOG_TICKS`].
    pub(crate) fn log_ticks(self) -> LogTicks {
        let multiples = |mantissas: &[f64]| self.decade_multiples(mantissas);
        let labelled = LOG_MANTISSAS
            .iter()
            .map(|mantissas| multiples(mantissas))
            .find(|ticks| ticks.len() >= MIN_LOG_TICKS)
            .unwrap_or_else(|| multiples(LOG_MANTISSAS[2]));
        let step = labelled.len().div_ceil(MAX_LOG_TICKS).max(1);
        let labelled: Vec<f64> = labelled.into_iter().step_by(step).collect();
        let mut minor = multiples(LOG_MANTISSAS[2]);
        minor.retain(|v| !labelled.contains(v));
        if minor.len() > MAX_LOG_MINOR {
            minor.clear();
        }
        LogTicks { labelled, minor }
    }

    /// The values `m * 10^k` in the axis range for the given mantissas `m`.
    fn decade_multiples(self, mantissas: &[f64]) -> Vec<f64> {
        let tolerance = 1e-9;
        let (lo, hi) = (self.lo * (1.0 - tolerance), self.hi * (1.0 + tolerance));
        let decades = lo.log10().floor() as i32..=hi.log10().floor() as i32;
        decades
            .flat_map(|k| mantissas.iter().map(move |m| m * 10_f64.powi(k)))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    }

    /// The axis with the user's range, validated, or the automatic one over `values`.
    fn resolve(
        panel: &Panel,
        axis_name: &'static str,
        explicit: Option<(f64, f64)>,
        log: bool,
        values: impl Iterator<Item = f64>,
    ) -> Result<Self, FigureError> {
        match explicit {
            None => Ok(Self::automatic(log, values)),
            Some((lo, hi)) if Self::accepts(log, lo) && Self::accepts(log, hi) && lo < hi => {
                Ok(Self { lo, hi, log })
            }
            Some((lo, hi)) => Err(FigureError::InvalidRange {
                panel: panel.title.clone(),
                axis: axis_name,
                lo,
                hi,
            }),
        }
    }
}

/// The plotted box of a panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds {
    /// The horizontal axis.
    pub(crate) x: Axis,
    /// The vertical axis (always linear).
    pub(crate) y: Axis,
}

impl Bounds {
    /// The panel's box: its explicit ranges, or ranges covering its points and vertical
    /// lines (`-0.5..n - 0.5` for `n` categories), the y range from the points inside the x
    /// range, the horizontal lines and the bands.
    ///
    /// # Errors
    /// [`FigureError::InvalidRange`] for an explicit range that is not finite, empty or
    /// reversed, or not positive on a log axis.
    pub(crate) fn of(panel: &Panel) -> Result<Self, FigureError> {
        let points = || {
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().copied())
                .filter(|&(x, y)| Axis::accepts(panel.x_log, x) && y.is_finite())
        };
        let x = match (panel.x_range, panel.x_categories.len()) {
            (None, categories) if categories > 0 && !panel.x_log => Self::categorical(categories),
            (explicit, _) => Axis::resolve(
                panel,
                "x",
                explicit,
                panel.x_log,
                points()
                    .map(|p| p.0)
                    .chain(panel.vertical_lines.iter().map(|line| line.x)),
            )?,
        };
        let ys = points()
            .filter(|&(px, _)| x.contains(px))
            .map(|p| p.1)
            .chain(panel.horizontal_lines.iter().map(|line| line.0))
            .chain(
                panel
                    .bands
                    .iter()
                    .flat_map(|band| [band.y_low, band.y_high]),
            );
        let y = Axis::resolve(panel, "y", panel.y_range, false, ys)?;
        Ok(Self { x, y })
    }

    /// The x axis of `count` categories at `0..count`, half a category beyond each end.
    fn categorical(count: usize) -> Axis {
        Axis {
            lo: -0.5,
            hi: count as f64 - 0.5,
            log: false,
        }
    }

    /// The box with its vertical range extended upwards by `fraction` of its span.
    pub(crate) fn with_headroom(self, fraction: f64) -> Self {
        let span = self.y.hi - self.y.lo;
        Self {
            y: Axis {
                hi: self.y.hi + fraction * span,
                ..self.y
            },
            ..self
        }
    }

    /// Whether the point lies in the box.
    pub(crate) fn contains(&self, (x, y): (f64, f64)) -> bool {
        self.x.contains(x) && self.y.contains(y)
    }

    /// The points of `series` inside the box, for markers.
    pub(crate) fn inside(&self, series: &Series) -> Vec<(f64, f64)> {
        series
            .points
            .iter()
            .copied()
            .filter(|&p| self.contains(p))
            .collect()
    }

    /// The polylines that draw `points` inside the box: a non-finite point (or a
    /// non-positive x on a log axis) breaks the line, and segments are clipped to the box.
    pub(crate) fn clipped_runs(&self, points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        let mut runs = Vec::new();
        let mut current = Vec::new();
        for pair in points.windows(2) {
            match self.clip_segment(pair[0], pair[1]) {
                None => flush(&mut runs, &mut current),
                Some(clipped) => {
                    if clipped.entered || current.is_empty() {
                        flush(&mut runs, &mut current);
                        current.push(clipped.start);
                    }
                    current.push(clipped.end);
                    if clipped.left {
                        flush(&mut runs, &mut current);
                    }
                }
            }
        }
        flush(&mut runs, &mut current);
        runs
    }

    /// The part of segment `a`–`b` inside the box (Liang–Barsky, in drawing space).
    fn clip_segment(&self, a: (f64, f64), b: (f64, f64)) -> Option<ClippedSegment> {
        let usable = |(x, y): (f64, f64)| Axis::accepts(self.x.log, x) && y.is_finite();
        if !usable(a) || !usable(b) {
            return None;
        }
        let (ax, bx) = (self.x.to_linear(a.0), self.x.to_linear(b.0));
        let (dx, dy) = (bx - ax, b.1 - a.1);
        let (x_lo, x_hi) = (self.x.to_linear(self.x.lo), self.x.to_linear(self.x.hi));
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        let edges = [
            (-dx, ax - x_lo),
            (dx, x_hi - ax),
            (-dy, a.1 - self.y.lo),
            (dy, self.y.hi - a.1),
        ];
        for (p, q) in edges {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
        }
        if t0 > t1 {
            return None;
        }
        let at = |t: f64| (self.x.value_at_linear(ax + t * dx), a.1 + t * dy);
        Some(ClippedSegment {
            start: at(t0),
            end: at(t1),
            entered: t0 > 0.0,
            left: t1 < 1.0,
        })
    }
}

/// Appends the current polyline to `runs` when it has a segment, and empties it.
fn flush(runs: &mut Vec<Vec<(f64, f64)>>, current: &mut Vec<(f64, f64)>) {
    if current.len() >= 2 {
        runs.push(std::mem::take(current));
    } else {
        current.clear();
    }
}

/// The visible part of a segment.
struct ClippedSegment {
    /// First visible point.
    start: (f64, f64),
    /// Last visible point.
    end: (f64, f64),
    /// The segment starts outside the box.
    entered: bool,
    /// The segment ends outside the box.
    left: bool,
}

/// A tick label: at most four significant digits, no trailing zeros, scientific notation
/// for very large or very small magnitudes.
pub(crate) fn format_tick(v: f64) -> String {
    let magnitude = v.abs();
    if magnitude < 1e-12 {
        return "0".to_owned();
    }
    if !(1e-3..1e5).contains(&magnitude) {
        return format!("{v:.1e}");
    }
    let decimals = (3 - magnitude.log10().floor() as i32).max(0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Color, SeriesStyle};

    fn linear_box() -> Bounds {
        Bounds {
            x: Axis {
                lo: 0.0,
                hi: 1.0,
                log: false,
            },
            y: Axis {
                lo: 0.0,
                hi: 1.0,
                log: false,
            },
        }
    }

    #[test]
    fn automatic_range_has_margin_and_skips_non_finite() {
        let axis = Axis::automatic(false, [0.0, f64::NAN, 10.0, f64::INFINITY].into_iter());
        assert_eq!((axis.lo, axis.hi), (-0.5, 10.5));
    }

    #[test]
    fn automatic_range_of_nothing_or_one_value() {
        assert_eq!(Axis::automatic(false, std::iter::empty()).hi, 1.0);
        let single = Axis::automatic(false, std::iter::once(2.0));
        assert!(single.lo < 2.0 && single.hi > 2.0);
        let log = Axis::automatic(true, [-1.0, 0.0].into_iter());
        assert!((log.lo - 1.0).abs() < 1e-12 && (log.hi - 10.0).abs() < 1e-9);
    }

    #[test]
    fn log_range_margin_is_multiplicative() {
        let axis = Axis::automatic(true, [1.0, 100.0].into_iter());
        assert!((axis.lo * axis.hi - 100.0).abs() < 1e-9);
        assert!(axis.lo < 1.0 && axis.lo > 0.0);
    }

    #[test]
    fn invalid_explicit_range_is_an_error() {
        let panel = Panel {
            x_range: Some((1.0, 1.0)),
            ..Panel::default()
        };
        assert!(matches!(
            Bounds::of(&panel),
            Err(FigureError::InvalidRange { axis: "x", .. })
        ));
    }

    #[test]
    fn y_range_covers_points_in_x_range_and_horizontal_lines() {
        let panel = Panel {
            x_range: Some((0.0, 1.0)),
            series: vec![Series::new(
                "s",
                vec![(0.5, 1.0), (5.0, 100.0)],
                SeriesStyle::Line,
                Color::rgb(0, 0, 0),
            )],
            horizontal_lines: vec![(3.0, String::new())],
            ..Panel::default()
        };
        let bounds = Bounds::of(&panel).unwrap();
        assert!(bounds.y.lo < 1.0 && bounds.y.hi > 3.0 && bounds.y.hi < 100.0);
    }

    #[test]
    fn nan_breaks_a_line() {
        let points = [
            (0.1, 0.1),
            (0.2, 0.2),
            (f64::NAN, 0.3),
            (0.4, 0.4),
            (0.5, 0.5),
        ];
        let runs = linear_box().clipped_runs(&points);
        assert_eq!(
            runs,
            vec![vec![(0.1, 0.1), (0.2, 0.2)], vec![(0.4, 0.4), (0.5, 0.5)]]
        );
    }

    #[test]
    fn lines_are_clipped_to_the_box() {
        let points = [(0.5, 0.5), (0.5, 1.5), (0.6, 1.5), (0.6, 0.5)];
        let runs = linear_box().clipped_runs(&points);
        assert_eq!(
            runs,
            vec![vec![(0.5, 0.5), (0.5, 1.0)], vec![(0.6, 1.0), (0.6, 0.5)]]
        );
    }

    #[test]
    fn log_ticks_are_decades_or_denser_for_short_ranges() {
        let log = |lo, hi| Axis { lo, hi, log: true }.log_ticks();
        assert_eq!(log(0.8, 120.0).labelled, vec![1.0, 10.0, 100.0]);
        assert_eq!(log(0.8, 120.0).minor.len(), 2 + 8 + 8);
        assert_eq!(log(1.5, 12.0).labelled.len(), 3);
        assert_eq!(
            log(21.0, 89.0).labelled,
            vec![30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
        );
        assert!(log(1e-200, 1e200).labelled.len() <= MAX_LOG_TICKS);
        assert!(log(1e-200, 1e200).minor.is_empty());
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(format_tick(0.30000000000000004), "0.3");
        assert_eq!(format_tick(1000.0), "1000");
        assert_eq!(format_tick(-2.5), "-2.5");
        assert_eq!(format_tick(1e-16), "0");
        assert_eq!(format_tick(2e6), "2.0e6");
    }
}
