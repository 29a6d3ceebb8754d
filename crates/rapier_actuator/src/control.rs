//! What drives a muscle's activation or excitation over time.

use muscle::Control;
use muscle::curves::LinearCurve;
use muscle::stepping::ControlKind;

/// The source of a muscle's control signal.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlSource {
    /// The same control at all times.
    Constant(Control),
    /// A piecewise-linear schedule in time (`x` = time in s, `y` = value in `[0, 1]`), held
    /// beyond its ends.
    Schedule {
        /// Whether the values are activations or excitations.
        kind: ControlKind,
        /// Value against time.
        curve: LinearCurve,
    },
}

impl ControlSource {
    /// The control at `time_s`.
    #[inline]
    pub fn at(&self, time_s: f64) -> Control {
        match self {
            Self::Constant(c) => *c,
            Self::Schedule { kind, curve } => {
                let x = curve.x();
                let t = time_s.clamp(x[0], x[x.len() - 1]);
                kind.with_value(curve.evaluate(t))
            }
        }
    }
}
