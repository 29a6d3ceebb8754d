//! Why a benchmark run failed.

use std::path::PathBuf;

/// An error of the benchmark: a trial that could not be built or run, a data file that could
/// not be read, an output that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum BenchmarkError {
    /// A trial's definition is inconsistent.
    #[error("trial {trial}: {message}")]
    Trial {
        /// The trial.
        trial: String,
        /// What is wrong.
        message: String,
    },
    /// The trial's scene failed to build or step.
    #[error(transparent)]
    Scene(#[from] rapier_actuator::SceneError),
    /// A parameter file failed.
    #[error(transparent)]
    Parameters(#[from] muscle::ParamError),
    /// The model's registry entry names no benchmark profile.
    #[error("model `{model}` has no benchmark profile, so the benchmark cannot run it")]
    NoProfile {
        /// The model's name.
        model: String,
    },
    /// A data file is missing a column or holds a bad value.
    #[error("{file}: {message}")]
    Data {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An analysis failed.
    #[error("{context}: {message}")]
    Analysis {
        /// Which analysis, of which trial or model.
        context: String,
        /// What went wrong.
        message: String,
    },
    /// An output file could not be written.
    #[error("{file}: cannot write: {message}")]
    Output {
        /// The file.
        file: PathBuf,
        /// What went wrong.
        message: String,
    },
}
