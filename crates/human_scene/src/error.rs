//! Errors of the human scenes.

use std::path::PathBuf;

/// Why a human scene could not be read, built or run. Messages name the file and field.
#[derive(Debug, thiserror::Error)]
pub enum HumanSceneError {
    /// A file cannot be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file is not valid TOML or does not have the layout of a scene file.
    #[error("{file}: {}", muscle::params::one_line(&source.to_string()))]
    Toml {
        /// The file.
        file: PathBuf,
        /// The parser's error, with the line.
        #[source]
        source: Box<toml::de::Error>,
    },
    /// The joint-range file (`joints.toml`) cannot be parsed.
    #[error(transparent)]
    JointSet(#[from] human_body::joint_set::JointSetError),
    /// The muscle-set file (`muscles.toml`) cannot be parsed.
    #[error(transparent)]
    MuscleSet(#[from] human_body::muscle_set::MuscleSetError),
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
    /// A muscle's path cannot be built from the body files.
    #[error("{file}: {source}")]
    Path {
        /// The file that describes the path.
        file: PathBuf,
        /// The path's error.
        #[source]
        source: Box<rapier_actuator::ActuatorError>,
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
    /// A muscle's parameter file cannot be read or does not describe the model.
    #[error("muscle `{muscle}`: {source}")]
    Parameters {
        /// The muscle.
        muscle: String,
        /// The reader's error (it names the file).
        #[source]
        source: Box<muscle::ParamError>,
    },
    /// A muscle's model rejects its input or fails while it is held at a length.
    #[error("{file}: muscle `{muscle}`: {source}")]
    Model {
        /// The parameter file.
        file: PathBuf,
        /// The muscle.
        muscle: String,
        /// The model's error.
        #[source]
        source: muscle::ModelError,
    },
    /// An observer of a run (e.g. a recording) failed.
    #[error("{file}: observer: {source}")]
    Observer {
        /// The scene file.
        file: PathBuf,
        /// The observer's error.
        #[source]
        source: crate::run::ObserverError,
    },
    /// The worker threads of a batch could not be started (every run of the batch reports
    /// the same error).
    #[error("{file}: cannot start the worker threads: {source}")]
    Threads {
        /// The scene file of the run.
        file: PathBuf,
        /// The thread pool's error.
        #[source]
        source: std::sync::Arc<rayon::ThreadPoolBuildError>,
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
