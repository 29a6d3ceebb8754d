//! Piecewise-linear load curves (`ehtm_mat156.md` §A.4 and §1.1).

use super::interpolate::{Beyond, interpolate};

/// A piecewise-linear curve `y(x)` through points with non-decreasing abscissae.
///
/// * Inside `[x_first, x_last]` the value is interpolated linearly between the two points that
///   bracket `x`. A repeated abscissa is a step: at exactly that abscissa the value is the one of
///   the segment that ends there (the left side), just beyond it the right side.
/// * Outside, the curve continues linearly with the slope of its first (last) segment of non-zero
///   width, as LS-DYNA extrapolates load curves.
///
/// ```
/// use muscle::curves::LinearCurve;
/// let curve = LinearCurve::new(vec![0.0, 1.0, 2.0], vec![0.0, 2.0, 3.0]).unwrap();
/// assert_eq!(curve.evaluate(0.5), 1.0);
/// assert_eq!(curve.evaluate(3.0), 4.0); // slope 1 of the last segment
/// assert_eq!(curve.evaluate(-1.0), -2.0); // slope 2 of the first segment
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LinearCurve {
    x: Vec<f64>,
    y: Vec<f64>,
}

/// Why a set of points does not make a [`LinearCurve`].
#[derive(Debug, Clone, PartialEq)]
pub enum LinearCurveError {
    /// `x` and `y` differ in length, or there are fewer than two points.
    Length {
        /// Number of abscissae.
        x: usize,
        /// Number of ordinates.
        y: usize,
    },
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Index of the point.
        index: usize,
    },
    /// `x[index] < x[index - 1]`.
    Decreasing {
        /// Index of the first decreasing abscissa.
        index: usize,
    },
    /// All abscissae are equal: the curve has no width.
    ZeroWidth,
}

impl std::fmt::Display for LinearCurveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Length { x, y } => write!(
                f,
                "{x} abscissae and {y} ordinates (need the same number, at least 2)"
            ),
            Self::NonFinite { index } => write!(f, "point {index} is not finite"),
            Self::Decreasing { index } => write!(f, "abscissa {index} decreases"),
            Self::ZeroWidth => write!(f, "all abscissae are equal"),
        }
    }
}

impl std::error::Error for LinearCurveError {}

impl LinearCurve {
    /// Builds a curve from its points, checking that there are at least two, that `x` and `y`
    /// have the same length, that every coordinate is finite and that `x` never decreases.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, LinearCurveError> {
        if x.len() != y.len() || x.len() < 2 {
            return Err(LinearCurveError::Length {
                x: x.len(),
                y: y.len(),
            });
        }
        if let Some(index) = (0..x.len()).find(|&i| !x[i].is_finite() || !y[i].is_finite()) {
            return Err(LinearCurveError::NonFinite { index });
        }
        if let Some(index) = (1..x.len()).find(|&i| x[i] < x[i - 1]) {
            return Err(LinearCurveError::Decreasing { index });
        }
        if x[x.len() - 1] == x[0] {
            return Err(LinearCurveError::ZeroWidth);
        }
        Ok(Self { x, y })
    }

    /// The abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The ordinates.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// The value at `x`: linear interpolation inside, linear extrapolation outside
    /// ([`interpolate`] with [`Beyond::Extend`]).
    #[inline]
    pub fn evaluate(&self, x: f64) -> f64 {
        interpolate(&self.x, &self.y, x, Beyond::Extend).0
    }

    /// The curve resampled at `points` evenly spaced abscissae over `[x_first, x_last]`,
    /// `x_k = x_first + k·(x_last − x_first)/(points − 1)`, each with the value of this curve
    /// there: what LS-DYNA does with a load curve a material reads (`ehtm_mat156.md` §1.1,
    /// 100 points when the curve's LCINT is blank).
    ///
    /// `points` below 2 is taken as 2.
    pub fn resampled(&self, points: usize) -> Self {
        let points = points.max(2);
        let x_first = self.x[0];
        let x_last = self.x[self.x.len() - 1];
        let span = x_last - x_first;
        let intervals = (points - 1) as f64;
        let x: Vec<f64> = (0..points)
            .map(|k| {
                if k == points - 1 {
                    x_last
                } else {
                    x_first + k as f64 * span / intervals
                }
            })
            .collect();
        let y = x.iter().map(|&xk| self.evaluate(xk)).collect();
        Self::new(x, y).expect("resampling a valid curve of non-zero width gives a valid curve")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_between_points() {
        let c = LinearCurve::new(vec![0.0, 2.0, 4.0], vec![1.0, 5.0, 1.0]).unwrap();
        assert_eq!(c.evaluate(1.0), 3.0);
        assert_eq!(c.evaluate(2.0), 5.0);
        assert_eq!(c.evaluate(3.0), 3.0);
        assert_eq!(c.evaluate(5.0), -1.0);
        assert_eq!(c.evaluate(-1.0), -1.0);
    }

    #[test]
    fn repeated_abscissa_is_a_step() {
        // Excitation 0 until 1 s, then 1.
        let c = LinearCurve::new(vec![0.0, 1.0, 1.0, 2.0], vec![0.0, 0.0, 1.0, 1.0]).unwrap();
        assert_eq!(c.evaluate(1.0), 0.0);
        assert_eq!(c.evaluate(1.0 + 1e-12), 1.0);
        assert_eq!(c.evaluate(0.5), 0.0);
        assert_eq!(c.evaluate(3.0), 1.0);
    }

    #[test]
    fn resampling_turns_a_step_into_a_ramp_of_one_interval() {
        // ehtm_mat156.md §1.1: a step at 0.1 s of a curve spanning 0–1.5 s acts as a ramp from
        // 6·1.5/99 s to 7·1.5/99 s once resampled at 100 points.
        let c = LinearCurve::new(
            vec![0.0, 0.1, 0.1, 1.1, 1.1, 1.5],
            vec![0.0, 0.0, 1.0, 1.0, 0.0, 0.0],
        )
        .unwrap();
        let r = c.resampled(100);
        assert_eq!(r.x().len(), 100);
        assert_eq!(r.evaluate(6.0 * 1.5 / 99.0), 0.0);
        assert_eq!(r.evaluate(7.0 * 1.5 / 99.0), 1.0);
        let mid = 6.5 * 1.5 / 99.0;
        assert!((r.evaluate(mid) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_points() {
        assert_eq!(
            LinearCurve::new(vec![0.0], vec![0.0]),
            Err(LinearCurveError::Length { x: 1, y: 1 })
        );
        assert_eq!(
            LinearCurve::new(vec![0.0, 1.0, 0.5], vec![0.0, 0.0, 0.0]),
            Err(LinearCurveError::Decreasing { index: 2 })
        );
        assert_eq!(
            LinearCurve::new(vec![0.0, f64::NAN], vec![0.0, 0.0]),
            Err(LinearCurveError::NonFinite { index: 1 })
        );
        assert_eq!(
            LinearCurve::new(vec![1.0, 1.0], vec![0.0, 1.0]),
            Err(LinearCurveError::ZeroWidth)
        );
    }
}
