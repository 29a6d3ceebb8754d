//! Piecewise quadratic Bézier splines, evaluated as `vexat.md` §3.2 prescribes.

/// One quadratic Bézier segment: control points `(x0, y0)`, `(x1, y1)`, `(x2, y2)` with
/// `x0 ≤ x1 ≤ x2`; `x(u) = (1−u)²x0 + 2u(1−u)x1 + u²x2`, and `y(u)` likewise, `u ∈ [0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BezierSegment {
    /// Abscissae of the three control points.
    pub x: [f64; 3],
    /// Ordinates of the three control points.
    pub y: [f64; 3],
}

/// Value and first two derivatives of a [`BezierCurve`] at one abscissa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BezierValue {
    /// `y(x)`.
    pub value: f64,
    /// `dy/dx`.
    pub slope: f64,
    /// `d²y/dx²` (0 in the extrapolated regions).
    pub curvature: f64,
}

/// A C¹ piecewise quadratic Bézier curve with linear extrapolation outside its domain
/// (`vexat.md` §3.1–3.2).
///
/// Evaluation follows the reference implementation operation for operation, because a
/// numerically nicer root formula changes the last bits of every model output:
///
/// 1. outside `[domain[0], domain[1]]` (boundaries included) the value is
///    `end_values[i] + end_slopes[i]·(x − domain[i])`;
/// 2. otherwise the **first** segment with `x0 ≤ x ≤ x2` is used (the left one at a shared knot);
/// 3. the Bézier parameter is the "+" root of the quadratic `x(u) = x`, falling back to the
///    "−" root when the first lies outside `[−tol, 1 + tol]`, then clamped to `[0, 1]`;
///    a segment whose quadratic coefficient is within `tol` of zero is solved linearly.
///
/// ```
/// use muscle::curves::{BezierCurve, BezierSegment};
/// // A straight line y = 2x on [0, 1], as one segment, extrapolated with slope 2.
/// let line = BezierCurve::new(
///     vec![BezierSegment { x: [0.0, 0.25, 1.0], y: [0.0, 0.5, 2.0] }],
///     [0.0, 2.0],
///     [2.0, 2.0],
/// ).unwrap();
/// assert!((line.value(0.5, 2.22e-15) - 1.0).abs() < 1e-15);
/// assert_eq!(line.value(2.0, 2.22e-15), 4.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BezierCurve {
    segments: Vec<BezierSegment>,
    domain: [f64; 2],
    end_values: [f64; 2],
    end_slopes: [f64; 2],
}

/// Why a set of segments does not make a [`BezierCurve`].
#[derive(Debug, Clone, PartialEq)]
pub enum BezierCurveError {
    /// No segments.
    Empty,
    /// A control point, end value or slope is NaN or infinite.
    NonFinite {
        /// The segment (or `None` for the end values and slopes).
        segment: Option<usize>,
    },
    /// A segment's abscissae `x0 ≤ x1 ≤ x2` are out of order, or `x0 = x2`.
    Unordered {
        /// The segment.
        segment: usize,
    },
    /// A segment does not start where the previous one ends (in x).
    Gap {
        /// The segment that does not continue its predecessor.
        segment: usize,
    },
}

impl std::fmt::Display for BezierCurveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Empty => write!(f, "a curve needs at least one segment"),
            Self::NonFinite { segment: Some(k) } => write!(f, "segment {k} is not finite"),
            Self::NonFinite { segment: None } => {
                write!(f, "an end value or end slope is not finite")
            }
            Self::Unordered { segment } => write!(
                f,
                "segment {segment}: abscissae must satisfy x0 <= x1 <= x2 with x0 < x2"
            ),
            Self::Gap { segment } => write!(
                f,
                "segment {segment} does not start at the abscissa where segment {} ends",
                segment - 1
            ),
        }
    }
}

impl std::error::Error for BezierCurveError {}

impl BezierCurve {
    /// Builds a curve from its segments, with the domain taken from the first and last control
    /// abscissae, the values at the domain ends (`end_values`, the reference's `yEnd`) and the
    /// extrapolation slopes (`end_slopes`, `dydxEnd`).
    ///
    /// Checks finiteness, the order `x0 ≤ x1 ≤ x2 < …` inside each segment and that each
    /// segment starts at the abscissa where the previous one ends. Ordinates at shared knots
    /// are kept as given: the feline `fal` has a knot that differs by 1e-13 (`vexat.md` §3.5).
    pub fn new(
        segments: Vec<BezierSegment>,
        end_values: [f64; 2],
        end_slopes: [f64; 2],
    ) -> Result<Self, BezierCurveError> {
        if segments.is_empty() {
            return Err(BezierCurveError::Empty);
        }
        for (k, s) in segments.iter().enumerate() {
            if s.x.iter().chain(s.y.iter()).any(|v| !v.is_finite()) {
                return Err(BezierCurveError::NonFinite { segment: Some(k) });
            }
            if !(s.x[0] <= s.x[1] && s.x[1] <= s.x[2] && s.x[0] < s.x[2]) {
                return Err(BezierCurveError::Unordered { segment: k });
            }
            if k > 0 && segments[k - 1].x[2] != s.x[0] {
                return Err(BezierCurveError::Gap { segment: k });
            }
        }
        if end_values
            .iter()
            .chain(end_slopes.iter())
            .any(|v| !v.is_finite())
        {
            return Err(BezierCurveError::NonFinite { segment: None });
        }
        let domain = [segments[0].x[0], segments[segments.len() - 1].x[2]];
        Ok(Self {
            segments,
            domain,
            end_values,
            end_slopes,
        })
    }

    /// The segments, in order.
    pub fn segments(&self) -> &[BezierSegment] {
        &self.segments
    }

    /// The domain `[x_first, x_last]`; outside it the curve is extrapolated linearly.
    pub fn domain(&self) -> [f64; 2] {
        self.domain
    }

    /// The values at the two domain ends used for extrapolation (`yEnd`).
    pub fn end_values(&self) -> [f64; 2] {
        self.end_values
    }

    /// The extrapolation slopes at the two domain ends (`dydxEnd`).
    pub fn end_slopes(&self) -> [f64; 2] {
        self.end_slopes
    }

    /// `y(x)`, with the root tolerance `tol` of §3.2 (`2.22e-15` in the VEXAT dynamics).
    #[inline]
    pub fn value(&self, x: f64, tol: f64) -> f64 {
        match self.locate(x) {
            Location::Below => self.end_values[0] + self.end_slopes[0] * (x - self.domain[0]),
            Location::Above => self.end_values[1] + self.end_slopes[1] * (x - self.domain[1]),
            Location::Inside(k) => {
                let s = &self.segments[k];
                let u = parameter_at(s, x, tol);
                let v = 1.0 - u;
                v * v * s.y[0] + 2.0 * u * v * s.y[1] + u * u * s.y[2]
            }
        }
    }

    /// Value, slope and curvature at `x` (§3.2 step 5; both derivatives use the same `u`).
    pub fn evaluate(&self, x: f64, tol: f64) -> BezierValue {
        match self.locate(x) {
            Location::Below => BezierValue {
                value: self.end_values[0] + self.end_slopes[0] * (x - self.domain[0]),
                slope: self.end_slopes[0],
                curvature: 0.0,
            },
            Location::Above => BezierValue {
                value: self.end_values[1] + self.end_slopes[1] * (x - self.domain[1]),
                slope: self.end_slopes[1],
                curvature: 0.0,
            },
            Location::Inside(k) => {
                let s = &self.segments[k];
                let u = parameter_at(s, x, tol);
                let v = 1.0 - u;
                let value = v * v * s.y[0] + 2.0 * u * v * s.y[1] + u * u * s.y[2];
                let dy_du = -2.0 * v * s.y[0] + (2.0 * v - 2.0 * u) * s.y[1] + 2.0 * u * s.y[2];
                let dx_du = -2.0 * v * s.x[0] + (2.0 * v - 2.0 * u) * s.x[1] + 2.0 * u * s.x[2];
                let d2y_du2 = 2.0 * s.y[0] - 4.0 * s.y[1] + 2.0 * s.y[2];
                let d2x_du2 = 2.0 * s.x[0] - 4.0 * s.x[1] + 2.0 * s.x[2];
                let slope = dy_du / dx_du;
                let curvature =
                    ((d2y_du2 * dx_du - dy_du * d2x_du2) / (dx_du * dx_du)) * (1.0 / dx_du);
                BezierValue {
                    value,
                    slope,
                    curvature,
                }
            }
        }
    }

    #[inline]
    fn locate(&self, x: f64) -> Location {
        if x <= self.domain[0] {
            return Location::Below;
        }
        if x >= self.domain[1] {
            return Location::Above;
        }
        // NaN compares false above and below, so it ends up here: report it through the last
        // segment, whose arithmetic propagates the NaN.
        let k = self
            .segments
            .iter()
            .position(|s| s.x[0] <= x && x <= s.x[2])
            .unwrap_or(self.segments.len() - 1);
        Location::Inside(k)
    }
}

enum Location {
    Below,
    Above,
    Inside(usize),
}

/// The Bézier parameter `u` with `x(u) = x`, exactly as `vexat.md` §3.2 step 4.
#[inline]
fn parameter_at(s: &BezierSegment, x: f64, tol: f64) -> f64 {
    let [x0, x1, x2] = s.x;
    let a = x0 - 2.0 * x1 + x2;
    let b = -2.0 * x0 + 2.0 * x1;
    let c = x0 - x;
    let t0 = (b * b - 4.0 * a * c).sqrt();
    let mut u = if a > -tol && a < tol {
        -c / b
    } else {
        (-b + t0) / (2.0 * a)
    };
    if u < -tol || u > 1.0 + tol {
        u = (-b - t0) / (2.0 * a);
    }
    u.clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_segments() -> BezierCurve {
        BezierCurve::new(
            vec![
                BezierSegment {
                    x: [0.0, 0.3, 1.0],
                    y: [0.0, 0.0, 1.0],
                },
                BezierSegment {
                    x: [1.0, 1.5, 2.0],
                    y: [1.0, 2.0, 2.0],
                },
            ],
            [0.0, 2.0],
            [0.0, 0.0],
        )
        .unwrap()
    }

    #[test]
    fn midpoints_by_hand() {
        // At u = 1/2: x = (x0 + 2x1 + x2)/4, y = (y0 + 2y1 + y2)/4, dy/dx = (y2 - y0)/(x2 - x0).
        let c = two_segments();
        for s in c.segments() {
            let xm = (s.x[0] + 2.0 * s.x[1] + s.x[2]) / 4.0;
            let e = c.evaluate(xm, 2.22e-15);
            assert!((e.value - (s.y[0] + 2.0 * s.y[1] + s.y[2]) / 4.0).abs() < 1e-14);
            assert!((e.slope - (s.y[2] - s.y[0]) / (s.x[2] - s.x[0])).abs() < 1e-13);
        }
    }

    #[test]
    fn knots_and_extrapolation() {
        let c = two_segments();
        // At the shared knot the left segment is used, at u = 1 up to the root's rounding.
        assert!((c.value(1.0, 2.22e-15) - 1.0).abs() < 1e-15);
        assert_eq!(c.value(-1.0, 2.22e-15), 0.0);
        assert_eq!(c.value(3.0, 2.22e-15), 2.0);
        let e = c.evaluate(-1.0, 0.0);
        assert_eq!((e.slope, e.curvature), (0.0, 0.0));
    }

    #[test]
    fn rejects_bad_segments() {
        let s = BezierSegment {
            x: [0.0, 2.0, 1.0],
            y: [0.0; 3],
        };
        assert_eq!(
            BezierCurve::new(vec![s], [0.0; 2], [0.0; 2]),
            Err(BezierCurveError::Unordered { segment: 0 })
        );
        assert_eq!(
            BezierCurve::new(vec![], [0.0; 2], [0.0; 2]),
            Err(BezierCurveError::Empty)
        );
        let a = BezierSegment {
            x: [0.0, 0.5, 1.0],
            y: [0.0; 3],
        };
        let b = BezierSegment {
            x: [1.1, 1.5, 2.0],
            y: [0.0; 3],
        };
        assert_eq!(
            BezierCurve::new(vec![a, b], [0.0; 2], [0.0; 2]),
            Err(BezierCurveError::Gap { segment: 1 })
        );
    }
}
