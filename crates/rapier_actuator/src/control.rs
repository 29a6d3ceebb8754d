//! What drives a muscle's activation or excitation over time.

use muscle::Control;
use muscle::stepping::ControlKind;

use crate::waveform::Waveform;

/// The source of a muscle's control signal.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlSource {
    /// The same control at all times.
    Constant(Control),
    /// A function of time (a schedule, a CSV waveform, ...), clamped to `[0, 1]`.
    Waveform {
        /// Whether the values are activations or excitations.
        kind: ControlKind,
        /// Value against time.
        waveform: Waveform,
    },
}

impl ControlSource {
    /// The control at `time_s`.
    #[inline]
    pub fn at(&self, time_s: f64) -> Control {
        match self {
            Self::Constant(c) => *c,
            Self::Waveform { kind, waveform } => {
                kind.with_value(waveform.value(time_s).clamp(0.0, 1.0))
            }
        }
    }
}
