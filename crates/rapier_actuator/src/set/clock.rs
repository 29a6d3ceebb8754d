//! How a rigid step is cut into muscle sub-steps, and the set's own `f64` time.

use crate::error::ActuatorError;

/// Relative tolerance within which a rigid step counts as a whole number `n` of a model's
/// reference steps: `|dt/h − n| ≤ WHOLE_MULTIPLE_TOLERANCE · n`.
///
/// Rapier stores its step as an `f32`, which rounds 1 ms to 0.0010000000474974513 s, a relative
/// error of 5e-8 (at most 6e-8 for any step); the tolerance leaves a margin of 16 over that and
/// is still far below a sub-step's share of a rigid step for any `n` under 10⁵.
pub const WHOLE_MULTIPLE_TOLERANCE: f64 = 1e-6;

/// The most muscle sub-steps one rigid step may take; a longer rigid step is an error (it
/// would be 10⁸ model evaluations per muscle at once, most likely a unit mistake).
pub const MAX_SUB_STEPS: usize = 100_000_000;

/// How [`crate::MuscleSet`] divides a rigid step `dt` among a model's reference steps `h`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SubStepping {
    /// Any positive `dt` (the default). Where `dt/h` lies within [`WHOLE_MULTIPLE_TOLERANCE`]
    /// of a whole number `n ≥ 1`, the muscle takes `n` sub-steps of exactly `h` (so Rapier's
    /// `f32` 1 ms is 20 sub-steps of 5e-5 s, the reference stepping); otherwise it takes
    /// `n = ceil(dt/h)` sub-steps of `dt/n < h`.
    #[default]
    Nearest,
    /// Only whole multiples (within [`WHOLE_MULTIPLE_TOLERANCE`]): any other rigid step is
    /// [`ActuatorError::NotWholeMultiple`]. For runs that must be the reference stepping.
    Strict,
}

/// The sub-steps of one muscle over one rigid step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SubSteps {
    /// How many.
    pub count: usize,
    /// Length of each, s.
    pub step_s: f64,
}

impl SubSteps {
    /// The time the sub-steps span, s: `count · step_s` (exactly `n·h` for whole multiples).
    pub fn span_s(self) -> f64 {
        self.count as f64 * self.step_s
    }
}

impl SubStepping {
    /// The sub-steps of a model with reference step `reference_step_s` over the positive
    /// rigid step `dt_s`.
    pub(crate) fn sub_steps(
        self,
        dt_s: f64,
        reference_step_s: f64,
    ) -> Result<SubSteps, SubStepRefusal> {
        let ratio = dt_s / reference_step_s;
        let whole = ratio.round();
        let (count, step_s) =
            if whole >= 1.0 && (ratio - whole).abs() <= WHOLE_MULTIPLE_TOLERANCE * whole {
                (whole, reference_step_s)
            } else if self == Self::Strict {
                return Err(SubStepRefusal::NotWholeMultiple);
            } else {
                let count = ratio.ceil();
                (count, dt_s / count)
            };
        if count > MAX_SUB_STEPS as f64 {
            return Err(SubStepRefusal::TooMany { count });
        }
        Ok(SubSteps {
            count: count as usize,
            step_s,
        })
    }
}

/// Why a rigid step cannot be cut into sub-steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SubStepRefusal {
    /// [`SubStepping::Strict`] and not a whole multiple.
    NotWholeMultiple,
    /// More than [`MAX_SUB_STEPS`].
    TooMany {
        /// The count it would take.
        count: f64,
    },
}

/// Checks a rigid step given to the set: finite and not negative.
pub(crate) fn check_rigid_step(dt_s: f64) -> Result<(), ActuatorError> {
    if dt_s.is_finite() && dt_s >= 0.0 {
        Ok(())
    } else {
        Err(ActuatorError::InvalidTimeStep { dt_s })
    }
}

/// The set's time, `origin + count · step` while the rigid step stays the same, so that a long
/// run of equal steps does not drift by repeated addition.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Clock {
    origin_s: f64,
    step_s: f64,
    count: u64,
}

impl Clock {
    /// The current time, s.
    pub fn time_s(&self) -> f64 {
        self.origin_s + self.count as f64 * self.step_s
    }

    /// Restarts the count at `time_s`.
    pub fn set(&mut self, time_s: f64) {
        *self = Self {
            origin_s: time_s,
            step_s: 0.0,
            count: 0,
        };
    }

    /// Advances by one step of `step_s`.
    pub fn advance(&mut self, step_s: f64) {
        if step_s == 0.0 {
            return;
        }
        if step_s != self.step_s {
            self.origin_s = self.time_s();
            self.step_s = step_s;
            self.count = 0;
        }
        self.count += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rapier_f32_millisecond_is_twenty_reference_steps() {
        let dt = f64::from(1e-3_f32);
        assert_eq!(dt, 0.0010000000474974513);
        let s = SubStepping::Nearest.sub_steps(dt, 5e-5).unwrap();
        assert_eq!((s.count, s.step_s), (20, 5e-5));
        assert_eq!(SubStepping::Strict.sub_steps(dt, 5e-5), Ok(s));
    }

    #[test]
    fn other_steps_are_cut_below_the_reference_step() {
        // 1/60 s over 5e-5 s: 333.33 → 334 sub-steps of dt/334.
        let dt = f64::from(1.0_f32 / 60.0);
        let s = SubStepping::Nearest.sub_steps(dt, 5e-5).unwrap();
        assert_eq!(s.count, 334);
        assert!(s.step_s < 5e-5 && (s.step_s * 334.0 - dt).abs() < 1e-18);
        assert_eq!(
            SubStepping::Strict.sub_steps(dt, 5e-5),
            Err(SubStepRefusal::NotWholeMultiple)
        );
        // A step shorter than h is one sub-step of dt.
        let s = SubStepping::Nearest.sub_steps(2e-5, 5e-5).unwrap();
        assert_eq!((s.count, s.step_s), (1, 2e-5));
        // 1.23 ms over MAT_156's 1e-4 s: 13 sub-steps.
        let s = SubStepping::Nearest.sub_steps(1.23e-3, 1e-4).unwrap();
        assert_eq!(s.count, 13);
        assert_eq!(
            SubStepping::Nearest.sub_steps(1e9, 5e-5),
            Err(SubStepRefusal::TooMany { count: 2e13 })
        );
    }

    #[test]
    fn the_clock_counts_equal_steps() {
        let mut clock = Clock::default();
        for _ in 0..13_380 {
            clock.advance(1e-3);
        }
        assert_eq!(clock.time_s(), 13_380.0 * 1e-3);
        clock.advance(5e-4);
        assert_eq!(clock.time_s(), 13_380.0 * 1e-3 + 5e-4);
        assert!(check_rigid_step(-1.0).is_err() && check_rigid_step(f64::NAN).is_err());
    }
}
