//! The reference stepping: a muscle driven by a prescribed path length and control history at a
//! fixed time step, as the benchmark decks drive it in LS-DYNA (`ehtm_mat156.md` Part C,
//! `vexat.md` §6).
//!
//! At step `n` the time is `t_n = t_0 + n·dt`; the path length `L_n` and the control are the
//! prescribed histories interpolated linearly at `t_n`; the path velocity is the backward
//! difference `(L_n − L_{n−1})/dt` (0 at `n = 0`). Step 0 calls
//! [`MuscleModel::initialize`], every later step [`MuscleModel::step`].

use crate::curves::LinearCurve;
use crate::error::{ModelError, TrajectoryError, readable_number};
use crate::model::{Control, MuscleInput, MuscleModel};

/// Whether a prescribed control history is an activation or an excitation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlKind {
    /// Used as the activation directly.
    Activation,
    /// Passed through the model's activation dynamics.
    Excitation,
}

impl ControlKind {
    /// The control of this kind with value `value`.
    pub fn with_value(self, value: f64) -> Control {
        match self {
            Self::Activation => Control::Activation(value),
            Self::Excitation => Control::Excitation(value),
        }
    }

    /// The column name used in input files: `activation` or `excitation`.
    pub fn column_name(self) -> &'static str {
        match self {
            Self::Activation => "activation",
            Self::Excitation => "excitation",
        }
    }
}

/// A prescribed history of path length and control, piecewise linear in time.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    path_length_m: LinearCurve,
    control: LinearCurve,
    control_kind: ControlKind,
}

impl Trajectory {
    /// A history from samples: strictly increasing finite times, finite positive path lengths
    /// and controls in `[0, 1]`, at least two samples.
    pub fn new(
        time_s: Vec<f64>,
        path_length_m: Vec<f64>,
        control: Vec<f64>,
        control_kind: ControlKind,
    ) -> Result<Self, TrajectoryError> {
        let n = time_s.len();
        if n < 2 {
            return Err(TrajectoryError::TooFewSamples { found: n });
        }
        for (column, len) in [
            ("path_length_m", path_length_m.len()),
            (control_kind.column_name(), control.len()),
        ] {
            if len != n {
                return Err(TrajectoryError::Length {
                    column,
                    found: len,
                    expected: n,
                });
            }
        }
        for i in 0..n {
            let invalid = |column, value, reason| TrajectoryError::InvalidValue {
                index: i,
                column,
                value,
                reason,
            };
            if !time_s[i].is_finite() {
                return Err(invalid("time_s", time_s[i], "not finite"));
            }
            if i > 0 && time_s[i] <= time_s[i - 1] {
                return Err(TrajectoryError::TimeNotIncreasing {
                    index: i,
                    value: time_s[i],
                    previous: time_s[i - 1],
                });
            }
            if !path_length_m[i].is_finite() || path_length_m[i] <= 0.0 {
                return Err(invalid(
                    "path_length_m",
                    path_length_m[i],
                    "must be finite and positive",
                ));
            }
            if !(0.0..=1.0).contains(&control[i]) {
                return Err(invalid(
                    control_kind.column_name(),
                    control[i],
                    "must lie in [0, 1]",
                ));
            }
        }
        let path_length_m = LinearCurve::new(time_s.clone(), path_length_m)
            .expect("validated: finite, increasing, same length");
        let control =
            LinearCurve::new(time_s, control).expect("validated: finite, increasing, same length");
        Ok(Self {
            path_length_m,
            control,
            control_kind,
        })
    }

    /// The same history with the control resampled at `points` evenly spaced times over its
    /// span, as LS-DYNA does with the load curves a user material reads (`ehtm_mat156.md`
    /// §1.1; the benchmark decks are reproduced with 100).
    pub fn with_resampled_control(mut self, points: usize) -> Self {
        self.control = self.control.resampled(points);
        self
    }

    /// Time of the first sample, s.
    pub fn start_time_s(&self) -> f64 {
        self.path_length_m.x()[0]
    }

    /// Time of the last sample, s.
    pub fn end_time_s(&self) -> f64 {
        let x = self.path_length_m.x();
        x[x.len() - 1]
    }

    /// Whether the control is an activation or an excitation.
    pub fn control_kind(&self) -> ControlKind {
        self.control_kind
    }

    /// Path length at `time_s`, m.
    pub fn path_length_m(&self, time_s: f64) -> f64 {
        self.path_length_m.evaluate(time_s)
    }

    /// Control at `time_s`.
    pub fn control(&self, time_s: f64) -> Control {
        self.control_kind.with_value(self.control.evaluate(time_s))
    }
}

/// The most steps a run may take: about a day's work on one core at a microsecond per model
/// step (a VEXAT step takes about that; MAT_156 less). More is refused as a run that would not
/// finish.
pub const MAX_RUN_STEPS: f64 = 1e11;

/// Steps above which a run is legal but unusual (minutes to hours of work): callers warn.
pub const MANY_RUN_STEPS: f64 = 1e8;

/// What a run in steps of `dt_s` over `span_s` seconds (of `what`, e.g. `the input
/// record`) amounts to: an error when no step fits in the span or when there are more than
/// [`MAX_RUN_STEPS`], a warning (`Ok(Some(..))`) above [`MANY_RUN_STEPS`] or for a step below
/// 1 µs.
///
/// ```
/// use muscle::stepping::check_run_length;
/// assert_eq!(check_run_length(1e-4, 13.38, "the record"), Ok(None));
/// assert!(check_run_length(1e-4, 1e300, "the record").is_err()); // endless
/// assert!(check_run_length(1.0, 0.5, "the record").is_err()); // no step at all
/// assert!(check_run_length(1e-7, 100.0, "the record").unwrap().is_some()); // 1e9 steps
/// ```
pub fn check_run_length(dt_s: f64, span_s: f64, what: &str) -> Result<Option<String>, String> {
    let steps = span_s / dt_s;
    let (dt, span) = (readable_number(dt_s), readable_number(span_s));
    if steps.is_nan() || steps < 1.0 - 1e-9 {
        return Err(format!(
            "a time step of {dt} s is longer than {what} ({span} s): no step would be taken"
        ));
    }
    if steps > MAX_RUN_STEPS {
        return Err(format!(
            "{steps:.3e} steps of {dt} s over {what} ({span} s): more than {MAX_RUN_STEPS:e}, \
             a run that would not finish in a day on one core"
        ));
    }
    if steps > MANY_RUN_STEPS {
        return Ok(Some(format!(
            "{steps:.3e} steps of {dt} s over {what} ({span} s): expect a long run"
        )));
    }
    if dt_s < 1e-6 {
        return Ok(Some(format!(
            "a time step of {dt} s is below 1 µs, far finer than any model's reference step"
        )));
    }
    Ok(None)
}

/// The fixed step and output interval of a reference run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceStepping {
    dt_s: f64,
    output_every: usize,
}

impl ReferenceStepping {
    /// A step of `dt_s` seconds (finite, positive) with a record every `output_every` steps
    /// (at least 1), starting at step 0.
    pub fn new(dt_s: f64, output_every: usize) -> Result<Self, TrajectoryError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(TrajectoryError::Stepping {
                reason: format!("the time step must be finite and positive, got {dt_s}"),
            });
        }
        if output_every == 0 {
            return Err(TrajectoryError::Stepping {
                reason: "the output interval must be at least 1 step".to_string(),
            });
        }
        Ok(Self { dt_s, output_every })
    }

    /// The step `dt_s` with output at 1 kHz: every `round(0.001 s / dt)` steps (at least 1).
    pub fn at_1khz(dt_s: f64) -> Result<Self, TrajectoryError> {
        let every = (0.001 / dt_s).round();
        Self::new(dt_s, if every >= 1.0 { every as usize } else { 1 })
    }

    /// The time step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Steps between records.
    pub fn output_every(&self) -> usize {
        self.output_every
    }

    /// [`check_run_length`] for a run over `trajectory`.
    pub fn check_run(&self, trajectory: &Trajectory) -> Result<Option<String>, TrajectoryError> {
        let span = trajectory.end_time_s() - trajectory.start_time_s();
        check_run_length(self.dt_s, span, "the input record")
            .map_err(|reason| TrajectoryError::Stepping { reason })
    }

    /// Index of the last step of a run over `trajectory`: the last `n` with
    /// `t_0 + n·dt ≤ t_end` (within 1e-9 of a step, so that a span of whole steps is not cut
    /// short by rounding).
    pub fn last_step(&self, trajectory: &Trajectory) -> usize {
        let span = trajectory.end_time_s() - trajectory.start_time_s();
        (span / self.dt_s + 1e-9).floor() as usize
    }

    /// The inputs of every step of a run over `trajectory`, in order: `t_n = t_0 + n·dt`, the
    /// history interpolated there, and the backward-difference path velocity (0 at `n = 0`).
    pub fn inputs<'a>(&self, trajectory: &'a Trajectory) -> impl Iterator<Item = MuscleInput> + 'a {
        let t0 = trajectory.start_time_s();
        let dt_s = self.dt_s;
        let mut previous_length = trajectory.path_length_m(t0);
        (0..=self.last_step(trajectory)).map(move |n| {
            let time_s = t0 + n as f64 * dt_s;
            let path_length_m = trajectory.path_length_m(time_s);
            let path_velocity_m_per_s = if n == 0 {
                0.0
            } else {
                (path_length_m - previous_length) / dt_s
            };
            previous_length = path_length_m;
            MuscleInput {
                time_s,
                path_length_m,
                path_velocity_m_per_s,
                control: trajectory.control(time_s),
            }
        })
    }

    /// Runs `model` over `trajectory`, calling `record` at every `output_every`-th step
    /// (starting with step 0). Stops at the first model error.
    pub fn run(
        &self,
        model: &mut dyn MuscleModel,
        trajectory: &Trajectory,
        mut record: impl FnMut(&StepRecord<'_>),
    ) -> Result<(), ModelError> {
        for (n, input) in self.inputs(trajectory).enumerate() {
            let output = if n == 0 {
                model.initialize(&input)?
            } else {
                model.step(&input, self.dt_s)?
            };
            if n % self.output_every == 0 {
                record(&StepRecord {
                    step: n,
                    input,
                    activation: output.activation,
                    force_n: output.force_n,
                    state: model.state(),
                });
            }
        }
        Ok(())
    }
}

/// One recorded step of a reference run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord<'a> {
    /// Step index `n`.
    pub step: usize,
    /// The inputs at `t_n`.
    pub input: MuscleInput,
    /// The activation the model used at `t_n`.
    pub activation: f64,
    /// The force at `t_n`, N (`None` where the model's start-up computes none).
    pub force_n: Option<f64>,
    /// The states the force was computed from (see [`MuscleModel::state`]).
    pub state: &'a [f64],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectory_validation() {
        let ok = Trajectory::new(
            vec![0.0, 1.0],
            vec![0.05, 0.06],
            vec![0.0, 1.0],
            ControlKind::Activation,
        )
        .unwrap();
        assert!((ok.path_length_m(0.5) - 0.055).abs() < 1e-15);
        assert_eq!(
            Trajectory::new(
                vec![0.0, 0.0],
                vec![0.05; 2],
                vec![0.0; 2],
                ControlKind::Activation
            ),
            Err(TrajectoryError::TimeNotIncreasing {
                index: 1,
                value: 0.0,
                previous: 0.0
            })
        );
        assert!(matches!(
            Trajectory::new(
                vec![0.0, 1.0],
                vec![0.05, -0.01],
                vec![0.0; 2],
                ControlKind::Activation
            ),
            Err(TrajectoryError::InvalidValue {
                index: 1,
                column: "path_length_m",
                ..
            })
        ));
        assert!(matches!(
            Trajectory::new(
                vec![0.0, 1.0],
                vec![0.05; 2],
                vec![0.0, 1.5],
                ControlKind::Excitation
            ),
            Err(TrajectoryError::InvalidValue {
                index: 1,
                column: "excitation",
                ..
            })
        ));
    }

    #[test]
    fn step_count_covers_the_span() {
        let t = Trajectory::new(
            vec![0.0, 0.3],
            vec![0.05; 2],
            vec![0.0; 2],
            ControlKind::Activation,
        )
        .unwrap();
        let s = ReferenceStepping::new(1e-4, 10).unwrap();
        // 0.3/1e-4 = 2999.9999999999995 in f64: still 3000 steps.
        assert_eq!(s.last_step(&t), 3000);
        assert_eq!(ReferenceStepping::at_1khz(5e-5).unwrap().output_every(), 20);
        assert!(ReferenceStepping::new(0.0, 1).is_err());
    }
}
