//! Curves shared by the models.
//!
//! * [`LinearCurve`]: an LS-DYNA load curve, piecewise linear between its points and
//!   extrapolated linearly with the slope of its first and last segments
//!   (`ehtm_mat156.md` §A.4), with the optional resampling at evenly spaced abscissae that
//!   LS-DYNA applies to the curves a user material reads (§1.1).
//! * [`BezierCurve`]: a C¹ piecewise quadratic Bézier spline evaluated exactly as the VEXAT
//!   implementation does (`vexat.md` §3.2), with linear extrapolation by stored end slopes.

mod bezier;
mod linear;

pub use bezier::{BezierCurve, BezierCurveError, BezierSegment, BezierValue};
pub use linear::{LinearCurve, LinearCurveError};
