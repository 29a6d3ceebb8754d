//! Functions of time used by scenes: kinematic joint drivers and muscle controls.

use muscle::curves::LinearCurve;

/// A scalar function of time with an exact derivative, in `f64`.
#[derive(Debug, Clone, PartialEq)]
pub enum Waveform {
    /// A constant value.
    Hold {
        /// The value.
        value: f64,
    },
    /// `from` until `start_s`, linear to `to` at `end_s`, `to` afterwards.
    Ramp {
        /// Value before the ramp.
        from: f64,
        /// Value after the ramp.
        to: f64,
        /// Start of the ramp, s.
        start_s: f64,
        /// End of the ramp, s (after `start_s`).
        end_s: f64,
    },
    /// `offset` until `start_s`, then `offset + amplitude·sin(2π·frequency·(t − start_s))`.
    Sine {
        /// Mean value.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Frequency, Hz.
        frequency_hz: f64,
        /// Time the oscillation starts, s.
        start_s: f64,
    },
    /// Linear between samples in time, held beyond the first and last (from a scene table or
    /// a CSV file).
    PiecewiseLinear(LinearCurve),
}

impl Waveform {
    /// The value at `time_s`.
    pub fn value(&self, time_s: f64) -> f64 {
        match self {
            Self::Hold { value } => *value,
            Self::Ramp {
                from,
                to,
                start_s,
                end_s,
            } => {
                if time_s <= *start_s {
                    *from
                } else if time_s >= *end_s {
                    *to
                } else {
                    from + (to - from) * (time_s - start_s) / (end_s - start_s)
                }
            }
            Self::Sine {
                offset,
                amplitude,
                frequency_hz,
                start_s,
            } => {
                if time_s <= *start_s {
                    *offset
                } else {
                    let phase = std::f64::consts::TAU * frequency_hz * (time_s - start_s);
                    offset + amplitude * phase.sin()
                }
            }
            Self::PiecewiseLinear(curve) => {
                let x = curve.x();
                curve.evaluate(time_s.clamp(x[0], x[x.len() - 1]))
            }
        }
    }

    /// The time derivative at `time_s` (the right derivative at a corner).
    pub fn derivative(&self, time_s: f64) -> f64 {
        match self {
            Self::Hold { .. } => 0.0,
            Self::Ramp {
                from,
                to,
                start_s,
                end_s,
            } => {
                if time_s < *start_s || time_s >= *end_s {
                    0.0
                } else {
                    (to - from) / (end_s - start_s)
                }
            }
            Self::Sine {
                amplitude,
                frequency_hz,
                start_s,
                ..
            } => {
                if time_s < *start_s {
                    0.0
                } else {
                    let omega = std::f64::consts::TAU * frequency_hz;
                    amplitude * omega * (omega * (time_s - start_s)).cos()
                }
            }
            Self::PiecewiseLinear(curve) => {
                // The slope of the segment that starts at or before `time_s`: a driver's
                // velocity over the step that begins there (`muscle::curves::interpolate`
                // gives the left side at a corner, the segment that ends there).
                let (x, y) = (curve.x(), curve.y());
                if time_s < x[0] || time_s >= x[x.len() - 1] {
                    return 0.0;
                }
                let i = x.partition_point(|&xi| xi <= time_s);
                (y[i] - y[i - 1]) / (x[i] - x[i - 1])
            }
        }
    }

    /// The smallest and largest value the waveform takes.
    pub fn range(&self) -> (f64, f64) {
        match self {
            Self::Hold { value } => (*value, *value),
            Self::Ramp { from, to, .. } => (from.min(*to), from.max(*to)),
            Self::Sine {
                offset, amplitude, ..
            } => (offset - amplitude.abs(), offset + amplitude.abs()),
            Self::PiecewiseLinear(curve) => curve
                .y()
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_and_derivatives() {
        let ramp = Waveform::Ramp {
            from: 1.0,
            to: 3.0,
            start_s: 1.0,
            end_s: 2.0,
        };
        assert_eq!(ramp.value(0.5), 1.0);
        assert_eq!(ramp.value(1.5), 2.0);
        assert_eq!(ramp.value(3.0), 3.0);
        assert_eq!(ramp.derivative(1.5), 2.0);
        assert_eq!(ramp.derivative(2.5), 0.0);
        let sine = Waveform::Sine {
            offset: 0.0,
            amplitude: 2.0,
            frequency_hz: 0.25,
            start_s: 1.0,
        };
        assert!((sine.value(2.0) - 2.0).abs() < 1e-15);
        assert!((sine.derivative(1.0) - 2.0 * std::f64::consts::TAU * 0.25).abs() < 1e-15);
        let table = Waveform::PiecewiseLinear(
            LinearCurve::new(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 1.0]).unwrap(),
        );
        assert_eq!(table.value(-1.0), 0.0);
        assert_eq!(table.value(0.5), 0.5);
        assert_eq!(table.value(5.0), 1.0);
        assert_eq!(table.derivative(0.5), 1.0);
        assert_eq!(table.derivative(1.5), 0.0);
        assert_eq!(table.range(), (0.0, 1.0));
    }
}
