//! Errors of the actuator crate.

use rapier3d::dynamics::RigidBodyHandle;

/// An error while building or stepping muscle actuators.
#[derive(Debug, thiserror::Error)]
pub enum ActuatorError {
    /// A path with fewer than two points.
    #[error("muscle `{muscle}`: a path needs at least 2 points, found {found}")]
    TooFewPoints {
        /// The muscle.
        muscle: String,
        /// Number of points given.
        found: usize,
    },
    /// A path point on a body that is not in the body set.
    #[error(
        "muscle `{muscle}`: path point {point} is attached to a body that does not exist ({body:?})"
    )]
    MissingBody {
        /// The muscle.
        muscle: String,
        /// Index of the path point.
        point: usize,
        /// The stale or foreign handle.
        body: RigidBodyHandle,
    },
    /// A path point given with a NaN or infinite coordinate.
    #[error("muscle `{muscle}`: path point {point} has a non-finite coordinate")]
    NonFinitePoint {
        /// The muscle.
        muscle: String,
        /// Index of the path point.
        point: usize,
    },
    /// Two consecutive path points coincide (closer than
    /// [`crate::path::MIN_SEGMENT_LENGTH_M`]), so the segment has no direction.
    #[error(
        "muscle `{muscle}`: segment {segment} (points {segment} and {next}) has zero length \
         (under 1e-6 m) at t = {time_s} s",
        next = segment + 1
    )]
    ZeroLengthSegment {
        /// The muscle.
        muscle: String,
        /// Index of the segment (between points `segment` and `segment + 1`).
        segment: usize,
        /// Time, s.
        time_s: f64,
    },
    /// A path point that cannot be used (a conditional origin or insertion, an unknown
    /// coordinate, an unordered range).
    #[error("muscle `{muscle}`: path point {point}: {problem}")]
    BadPointRule {
        /// The muscle.
        muscle: String,
        /// Index of the path point.
        point: usize,
        /// What is wrong.
        problem: String,
    },
    /// A moving point's table that cannot be used.
    #[error("muscle `{muscle}`: moving point table: {problem}")]
    BadTable {
        /// The muscle.
        muscle: String,
        /// What is wrong.
        problem: String,
    },
    /// The rigid time step is not a whole number of the muscle's reference steps, under
    /// [`crate::set::SubStepping::Strict`].
    #[error(
        "muscle `{muscle}`: the rigid time step {rigid_dt_s} s is not a whole multiple of the \
         {model} reference step {model_dt_s} s"
    )]
    NotWholeMultiple {
        /// The muscle.
        muscle: String,
        /// The model's name.
        model: &'static str,
        /// The rigid step, s.
        rigid_dt_s: f64,
        /// The model's reference step, s.
        model_dt_s: f64,
    },
    /// A rigid step that would take more than [`crate::set::MAX_SUB_STEPS`] muscle sub-steps.
    #[error(
        "muscle `{muscle}`: the rigid time step {rigid_dt_s} s would take {count} sub-steps of \
         the reference step {model_dt_s} s (at most {max})",
        max = crate::set::MAX_SUB_STEPS
    )]
    TooManySubSteps {
        /// The muscle.
        muscle: String,
        /// The rigid step, s.
        rigid_dt_s: f64,
        /// The model's reference step, s.
        model_dt_s: f64,
        /// The number of sub-steps it would take.
        count: f64,
    },
    /// A rigid step that is negative or not finite.
    #[error("the rigid time step {dt_s} s must be finite and not negative")]
    InvalidTimeStep {
        /// The step, s.
        dt_s: f64,
    },
    /// `begin_step` called again before `end_step`.
    #[error(
        "begin_step was called twice without end_step: end each rigid step before beginning the next"
    )]
    StepOrder,
    /// The muscle model failed.
    #[error("muscle `{muscle}`: {source}")]
    Model {
        /// The muscle.
        muscle: String,
        /// The model's error.
        #[source]
        source: muscle::ModelError,
    },
}
