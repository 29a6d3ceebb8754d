//! Errors of the human scenes.

use std::path::PathBuf;

/// Why a human scene could not be read, built or run. Messages name the file and field.
#[derive(Debug, thiserror::Error)]
pub enum HumanSceneError {
    /// A file cannot be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The system's message.
        message: String,
    },
    /// A field of a file is missing, unknown, of the wrong type or out of range.
    #[error("{file}: {field}{}{message}", if field.is_empty() { "" } else { ": " })]
    Field {
        /// The file.
        file: PathBuf,
        /// The field (empty when the parser does not say).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The body files do not fit together (a link, joint or coordinate that is not there).
    #[error("{file}: {message}")]
    Body {
        /// The file that names the missing item.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The URDF cannot be loaded.
    #[error(transparent)]
    Skeleton(#[from] rapier_actuator::skeleton::SkeletonError),
    /// A control mode that cannot drive the run's model (`umat43-reflex` with MAT_156 or
    /// the EHTM).
    #[error("control mode `{control}` runs only with the VEXAT model, not with `{model}`")]
    ControlForModel {
        /// The control mode's name.
        control: &'static str,
        /// The model's name.
        model: &'static str,
    },
    /// A muscle's parameter file or model cannot be used.
    #[error("{file}: muscle `{muscle}`: {message}")]
    Model {
        /// The parameter file.
        file: PathBuf,
        /// The muscle.
        muscle: String,
        /// The reader's or model's message.
        message: String,
    },
    /// A muscle or band failed while stepping (a zero-length path, a model error).
    #[error("{scene}: at t = {time_s} s: {source}")]
    Actuator {
        /// The scene file.
        scene: PathBuf,
        /// Time, s.
        time_s: f64,
        /// The actuator's error.
        #[source]
        source: Box<rapier_actuator::ActuatorError>,
    },
    /// A joint tree or a moment arm cannot be computed.
    #[error("{scene}: {source}")]
    MomentArm {
        /// The file the body or muscle comes from.
        scene: PathBuf,
        /// The moment-arm error.
        #[source]
        source: Box<rapier_actuator::MomentArmError>,
    },
    /// The simulation produced a non-finite value.
    #[error("{scene}: at t = {time_s} s: {what} is not finite")]
    NonFinite {
        /// The scene file.
        scene: PathBuf,
        /// Time, s.
        time_s: f64,
        /// What.
        what: String,
    },
}
