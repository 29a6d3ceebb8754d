//! Curves shared by the models.
//!
//! * [`LinearCurve`]: an LS-DYNA load curve, piecewise linear between its points and
//!   extrapolated linearly with the slope of its first and last segments
//!   (`ehtm_mat156.md` §A.4), with the optional resampling at evenly spaced abscissae that
//!   LS-DYNA applies to the curves a user material reads (§1.1).
//! * [`interpolate`]: the linear interpolation in a table that every piecewise-linear curve
//!   of the workspace uses, extended or held beyond its ends ([`Beyond`]).
//! * [`BezierCurve`]: a C¹ piecewise quadratic Bézier spline evaluated exactly as the VEXAT
//!   implementation does (`vexat.md` §3.2), with linear extrapolation by stored end slopes.

mod bezier;
mod interpolate;
mod linear;

pub use bezier::{BezierCurve, BezierCurveError, BezierSegment, BezierValue};
pub use interpolate::{Beyond, interpolate};
pub use linear::{LinearCurve, LinearCurveError};
