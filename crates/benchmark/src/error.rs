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
    /// A data file cannot be opened or read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A data file is not well-formed CSV.
    #[error("{file}: not valid CSV: {source}")]
    Csv {
        /// The file.
        file: PathBuf,
        /// The CSV reader's error.
        #[source]
        source: csv::Error,
    },
    /// An analysis failed.
    #[error("{context}: {message}")]
    Analysis {
        /// Which analysis, of which trial or model.
        context: String,
        /// What went wrong.
        message: String,
    },
    /// An analysis step (a fit, a comparison) rejected its inputs or did not converge.
    #[error("{context}: {source}")]
    AnalysisFailed {
        /// Which analysis, of which trial or model.
        context: String,
        /// The analysis's error.
        #[source]
        source: crate::analysis::error::AnalysisError,
    },
    /// The worker threads could not be started.
    #[error("cannot start the worker threads: {source}")]
    Threads {
        /// The thread pool's error.
        #[source]
        source: rayon::ThreadPoolBuildError,
    },
    /// An output file could not be written.
    #[error("{file}: cannot write: {source}")]
    Output {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The summary could not be written as JSON.
    #[error("{file}: cannot write as JSON: {source}")]
    Json {
        /// The file.
        file: PathBuf,
        /// The serializer's error.
        #[source]
        source: serde_json::Error,
    },
    /// A trial's observer (e.g. a recording) failed.
    #[error("{file}: cannot record: {source}")]
    Observer {
        /// The file the observer writes.
        file: PathBuf,
        /// The observer's error (its type is the observer's own).
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}
