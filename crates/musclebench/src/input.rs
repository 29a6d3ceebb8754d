//! Reading a prescribed input history (`IN.csv` of `musclebench simulate`).
//!
//! The file is CSV with a header row. It must have the columns `time_s` and `path_length_m` and
//! exactly one of `activation` (used as the activation directly) or `excitation` (passed through
//! the model's activation dynamics), each once; other columns are ignored. Times strictly increase, path
//! lengths are positive, controls lie in `[0, 1]`, every value is a finite number, and there are
//! at least two rows.

use std::path::{Path, PathBuf};

use muscle::TrajectoryError;
use muscle::stepping::{ControlKind, Trajectory};

/// Why an input file was rejected. Every message names the file and, where it applies, the line
/// (counting the header as line 1) and the column.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file cannot be opened or read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not well-formed CSV (a bad header, a row with a different number of
    /// fields, text that is not UTF-8).
    #[error("{file}: line {line}: {source}")]
    Csv {
        /// The file.
        file: PathBuf,
        /// Line number (header = 1; 0 where the reader does not say).
        line: u64,
        /// The CSV reader's error.
        #[source]
        source: csv::Error,
    },
    /// The columns do not make a trajectory (other than a bad value or time, reported as
    /// [`InputError::Value`]).
    #[error("{file}: {source}")]
    Trajectory {
        /// The file.
        file: PathBuf,
        /// The trajectory's error.
        #[source]
        source: TrajectoryError,
    },
    /// A required column is absent.
    #[error("{file}: missing column `{column}` (the header has: {header})")]
    MissingColumn {
        /// The file.
        file: PathBuf,
        /// The missing column.
        column: &'static str,
        /// The header as found.
        header: String,
    },
    /// A column that the input is read from appears twice in the header.
    #[error("{file}: the header has column `{column}` twice; which one is meant?")]
    DuplicateColumn {
        /// The file.
        file: PathBuf,
        /// The column.
        column: &'static str,
    },
    /// Both `activation` and `excitation` are present.
    #[error(
        "{file}: has both `activation` and `excitation` columns; keep the one to drive the model"
    )]
    AmbiguousControl {
        /// The file.
        file: PathBuf,
    },
    /// A row with too few fields.
    #[error("{file}: line {line}: {message}")]
    Row {
        /// The file.
        file: PathBuf,
        /// Line number (header = 1).
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A value that is not a finite number, or outside its range.
    #[error("{file}: line {line}, column `{column}`: {message}")]
    Value {
        /// The file.
        file: PathBuf,
        /// Line number (header = 1).
        line: u64,
        /// The column.
        column: String,
        /// What is wrong.
        message: String,
    },
    /// Fewer than two data rows.
    #[error("{file}: has {rows} data rows, needs at least 2")]
    TooFewRows {
        /// The file.
        file: PathBuf,
        /// Number of data rows found.
        rows: usize,
    },
}

/// Reads `path` into a [`Trajectory`].
pub fn read_input(path: &Path) -> Result<Trajectory, InputError> {
    let file = path.to_path_buf();
    let opened = std::fs::File::open(path).map_err(|source| InputError::Io {
        file: file.clone(),
        source,
    })?;
    let csv_error = |source: csv::Error| InputError::Csv {
        file: file.clone(),
        line: source.position().map_or(0, |p| p.line()),
        source,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(opened);
    let header = reader.headers().map_err(csv_error)?.clone();
    for name in ["time_s", "path_length_m", "activation", "excitation"] {
        if header.iter().filter(|h| *h == name).count() > 1 {
            return Err(InputError::DuplicateColumn { file, column: name });
        }
    }
    let find = |name: &str| header.iter().position(|h| h == name);
    let missing = |column| InputError::MissingColumn {
        file: file.clone(),
        column,
        header: header.iter().collect::<Vec<_>>().join(","),
    };
    let time_col = find("time_s").ok_or_else(|| missing("time_s"))?;
    let length_col = find("path_length_m").ok_or_else(|| missing("path_length_m"))?;
    let (control_col, kind) = match (find("activation"), find("excitation")) {
        (Some(_), Some(_)) => return Err(InputError::AmbiguousControl { file }),
        (Some(c), None) => (c, ControlKind::Activation),
        (None, Some(c)) => (c, ControlKind::Excitation),
        (None, None) => return Err(missing("activation` or `excitation")),
    };
    let columns = [
        (time_col, "time_s"),
        (length_col, "path_length_m"),
        (control_col, kind.column_name()),
    ];
    let mut values: [Vec<f64>; 3] = Default::default();
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(csv_error)?;
        let line = record.position().map_or(0, |p| p.line());
        for (k, &(index, name)) in columns.iter().enumerate() {
            let text = record.get(index).ok_or_else(|| InputError::Row {
                file: file.clone(),
                line,
                message: format!("has no field for column `{name}`"),
            })?;
            let value = text
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| InputError::Value {
                    file: file.clone(),
                    line,
                    column: name.to_string(),
                    message: format!("`{text}` is not a finite number"),
                })?;
            values[k].push(value);
        }
        lines.push(line);
    }
    let [time, length, control] = values;
    if time.len() < 2 {
        return Err(InputError::TooFewRows {
            file,
            rows: time.len(),
        });
    }
    Trajectory::new(time, length, control, kind).map_err(|e| match e {
        TrajectoryError::InvalidValue {
            index,
            column,
            value,
            reason,
        } => InputError::Value {
            file,
            line: lines[index],
            column: column.to_string(),
            message: format!("{value} {reason}"),
        },
        TrajectoryError::TimeNotIncreasing {
            index,
            value,
            previous,
        } => InputError::Value {
            file,
            line: lines[index],
            column: "time_s".to_string(),
            message: format!(
                "{value} does not increase (previous row has {previous}); times must be sorted and unique"
            ),
        },
        other => InputError::Trajectory {
            file,
            source: other,
        },
    })
}
