//! Error types of the crate: [`ParamError`] for parameter and curve files, [`ModelError`] for
//! bad inputs and non-finite results while a model steps, [`TrajectoryError`] for prescribed
//! input histories, [`RegistryError`] for a model that cannot be registered.

use std::path::PathBuf;

/// An error while reading or validating a parameter or curve file.
///
/// Every variant names the file, the table (as TOML writes it, e.g. `[mat156.force_velocity]`,
/// or `top level`)
/// and, where one is involved, the field and its value, so that the message alone tells the user
/// what to fix.
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A file that a field of the file names cannot be read (e.g. VEXAT's `curve_file`).
    #[error("{file}: {table} `{field}` names {referenced}, which cannot be read: {source}")]
    Unreadable {
        /// The file holding the field.
        file: PathBuf,
        /// The table.
        table: String,
        /// The field.
        field: String,
        /// The file it names, as opened (the field's value joined to the file's folder).
        referenced: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid TOML.
    #[error("{file}: not valid TOML: {}", crate::params::one_line(&source.to_string()))]
    Syntax {
        /// The file.
        file: PathBuf,
        /// The parser's error (with line and column; its message spans several lines, the
        /// variant's is one line).
        #[source]
        source: Box<toml::de::Error>,
    },
    /// The file has no table for the requested model.
    #[error("{file}: has no [{model}] table, so it holds no {model} parameters")]
    MissingModel {
        /// The file.
        file: PathBuf,
        /// The model's table name (`mat156`, `ehtm`, `vexat`).
        model: String,
    },
    /// A required field is absent.
    #[error("{file}: {table} missing field `{field}`")]
    Missing {
        /// The file.
        file: PathBuf,
        /// The table.
        table: String,
        /// The missing field.
        field: String,
    },
    /// A field that the table does not define.
    #[error("{file}: {table} unknown field `{field}` (expected one of: {expected})")]
    Unknown {
        /// The file.
        file: PathBuf,
        /// The table.
        table: String,
        /// The unknown field.
        field: String,
        /// The fields the table accepts, comma separated.
        expected: String,
    },
    /// A field of the wrong TOML type.
    #[error("{file}: {table} `{field}` = {found} is not {expected}")]
    WrongType {
        /// The file.
        file: PathBuf,
        /// The table.
        table: String,
        /// The field.
        field: String,
        /// What was found, as written in the file.
        found: String,
        /// What was expected (e.g. "a number").
        expected: &'static str,
    },
    /// A number outside its allowed range (including NaN and infinities).
    #[error(
        "{file}: {table} `{field}` = {} is outside {expected}",
        readable_number(*.value)
    )]
    OutOfRange {
        /// The file.
        file: PathBuf,
        /// The table.
        table: String,
        /// The field, with an element index for arrays (e.g. `stretch_ratio[3]`).
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range in words.
        expected: String,
    },
    /// A string that is not one of the values the field accepts (e.g. a model name).
    #[error("{file}: {table} `{field}` = \"{found}\" is not one of {expected}")]
    NotOneOf {
        /// The file.
        file: PathBuf,
        /// The table.
        table: String,
        /// The field.
        field: String,
        /// The string found.
        found: Box<str>,
        /// The accepted values, comma separated.
        expected: Box<str>,
    },
    /// A curve abscissa smaller than the one before it.
    #[error(
        "{file}: {table} `{field}` decreases at index {index}: {value} after {previous} \
         (abscissae must be non-decreasing)"
    )]
    Decreasing {
        /// The file.
        file: PathBuf,
        /// The table.
        table: String,
        /// The abscissa field.
        field: String,
        /// Index of the first decreasing element.
        index: usize,
        /// The element before it.
        previous: f64,
        /// The decreasing element.
        value: f64,
    },
    /// A curve's control points that do not make a valid Bézier curve.
    #[error("{file}: {table} `{field}` is not a valid Bézier curve: {source}")]
    Bezier {
        /// The file.
        file: PathBuf,
        /// The table.
        table: String,
        /// The control-point field.
        field: String,
        /// Why the curve is invalid.
        #[source]
        source: crate::curves::BezierCurveError,
    },
    /// Arrays that must have the same number of elements do not, or an array is too short.
    #[error("{file}: {table} `{field}` has {found} elements, expected {expected}")]
    Length {
        /// The file.
        file: PathBuf,
        /// The table.
        table: String,
        /// The field.
        field: String,
        /// The number of elements found.
        found: usize,
        /// The number expected, in words.
        expected: String,
    },
}

/// An error while a model is initialised or stepped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// An input (path length, velocity, control, time step) that the model cannot take.
    #[error("{model}: input `{quantity}` = {value} at t = {time_s} s is invalid: {reason}")]
    InvalidInput {
        /// The model's name.
        model: &'static str,
        /// The input quantity (e.g. `path_length_m`).
        quantity: &'static str,
        /// The offending value.
        value: f64,
        /// Time of the step, s.
        time_s: f64,
        /// Why the value is rejected.
        reason: &'static str,
    },
    /// A computed quantity is NaN or infinite.
    #[error("{model}: `{quantity}` became non-finite ({value}) at t = {time_s} s")]
    NonFinite {
        /// The model's name.
        model: &'static str,
        /// The quantity (e.g. `force_n`, `contractile_element_length_m`).
        quantity: &'static str,
        /// The value (NaN or ±inf).
        value: f64,
        /// Time of the step, s.
        time_s: f64,
    },
    /// A kind of control the model cannot take (force control for MAT_156 or the EHTM).
    #[error("{model}: cannot take a {control} control (only VEXAT takes force control)")]
    UnsupportedControl {
        /// The model's name.
        model: &'static str,
        /// The control's kind ([`crate::Control::kind_name`]).
        control: &'static str,
    },
    /// `step` was called before `initialize`.
    #[error("{model}: step called before initialize")]
    NotInitialized {
        /// The model's name.
        model: &'static str,
    },
}

/// An error in a prescribed input history ([`crate::stepping::Trajectory`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// Fewer than two samples.
    #[error("needs at least 2 samples, found {found}")]
    TooFewSamples {
        /// Number of samples found.
        found: usize,
    },
    /// The columns do not have the same number of samples.
    #[error("column `{column}` has {found} samples, expected {expected}")]
    Length {
        /// The column.
        column: &'static str,
        /// Number found.
        found: usize,
        /// Number expected (that of `time_s`).
        expected: usize,
    },
    /// A value that is NaN, infinite or out of its range.
    #[error("sample {index}, `{column}` = {value}: {reason}")]
    InvalidValue {
        /// Zero-based sample index.
        index: usize,
        /// The column.
        column: &'static str,
        /// The value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// Time that does not strictly increase.
    #[error("sample {index}, `time_s` = {value} does not increase (previous {previous})")]
    TimeNotIncreasing {
        /// Zero-based sample index.
        index: usize,
        /// The time.
        value: f64,
        /// The previous time.
        previous: f64,
    },
    /// A time step that is not positive and finite, or an output interval of zero.
    #[error("invalid stepping: {reason}")]
    Stepping {
        /// Why.
        reason: String,
    },
}

/// A model that cannot join a [`crate::registry::Registry`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RegistryError {
    /// A model of that name is already registered.
    #[error("a model called `{name}` is already registered")]
    DuplicateName {
        /// The name.
        name: String,
    },
    /// The name cannot name a model.
    #[error("`{name}` cannot name a model: {reason}")]
    InvalidName {
        /// The name.
        name: String,
        /// Why not.
        reason: &'static str,
    },
}

/// A bound of an allowed range as messages show it: from 1e6 on in scientific notation
/// (`1e6`, not `1000000`), otherwise as [`readable_number`] prints it.
pub fn readable_bound(x: f64) -> String {
    if x.abs() >= 1e6 {
        format!("{x:e}")
    } else {
        readable_number(x)
    }
}

/// `x` as Rust prints it, or in scientific notation where that would run to tens of digits
/// (below 1e-9 or from 1e15 on): `0.00005`, `1e300`.
pub fn readable_number(x: f64) -> String {
    if x != 0.0 && !(1e-9..1e15).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
