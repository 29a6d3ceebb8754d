//! The experimental data directory (`../shared/data` of the study, documented in its README):
//! where it is, and reading its CSV files by column name.
//!
//! Lookup order: an explicit directory (`--data DIR`), then the `MUSCLEBENCH_DATA` environment
//! variable, then `../shared/data` beside the workspace root. Without it the simulations and the
//! model-only metrics still run; the comparisons with data are skipped and the report says why.

use std::path::{Path, PathBuf};

use crate::error::BenchmarkError;

/// The environment variable naming the data directory.
pub const DATA_ENV: &str = "MUSCLEBENCH_DATA";

/// Where the data directory was found, or why it was not.
#[derive(Debug, Clone, PartialEq)]
pub enum DataLocation {
    /// Found at this directory; `how` says by which rule.
    Found {
        /// The directory.
        dir: PathBuf,
        /// `--data`, `MUSCLEBENCH_DATA` or `../shared/data beside the workspace`.
        how: String,
    },
    /// Not found: the reason, naming what was tried.
    Missing(String),
}

impl DataLocation {
    /// Looks the data directory up: `explicit`, then `MUSCLEBENCH_DATA`, then `../shared/data`
    /// beside `workspace_root`. An explicit or environment directory that does not exist is
    /// reported as missing rather than silently replaced by the next rule.
    pub fn locate(explicit: Option<&Path>, workspace_root: &Path) -> Self {
        let from_env = std::env::var_os(DATA_ENV).map(PathBuf::from);
        Self::locate_with(explicit, from_env.as_deref(), workspace_root)
    }

    /// [`DataLocation::locate`] with the environment variable's value given.
    pub fn locate_with(
        explicit: Option<&Path>,
        from_env: Option<&Path>,
        workspace_root: &Path,
    ) -> Self {
        let check = |dir: &Path, how: &str| {
            if dir.is_dir() {
                Self::Found {
                    dir: dir.to_path_buf(),
                    how: how.to_string(),
                }
            } else {
                Self::Missing(format!(
                    "{how} names {}, which is not a directory",
                    dir.display()
                ))
            }
        };
        if let Some(dir) = explicit {
            return check(dir, "--data");
        }
        if let Some(dir) = from_env {
            return check(dir, DATA_ENV);
        }
        let beside = workspace_root.join("../shared/data");
        if beside.is_dir() {
            return Self::Found {
                dir: beside.canonicalize().unwrap_or(beside),
                how: "../shared/data beside the workspace".to_string(),
            };
        }
        Self::Missing(format!(
            "no --data option, no {DATA_ENV} variable, and no directory at {}",
            beside.display()
        ))
    }

    /// The directory, if found.
    pub fn dir(&self) -> Option<&Path> {
        match self {
            Self::Found { dir, .. } => Some(dir),
            Self::Missing(_) => None,
        }
    }
}

/// A CSV file read whole, its cells addressed by column name.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvTable {
    /// The file.
    pub file: PathBuf,
    /// Column names.
    pub headers: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl CsvTable {
    /// Reads `relative` inside the data directory `dir`.
    pub fn read(dir: &Path, relative: &str) -> Result<Self, BenchmarkError> {
        let file = dir.join(relative);
        let opened = std::fs::File::open(&file).map_err(|source| BenchmarkError::Read {
            file: file.clone(),
            source,
        })?;
        let error = |source| BenchmarkError::Csv {
            file: file.clone(),
            source,
        };
        let mut reader = csv::Reader::from_reader(opened);
        let headers = reader
            .headers()
            .map_err(error)?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        let mut rows = Vec::new();
        for row in reader.records() {
            let row = row.map_err(error)?;
            rows.push(row.iter().map(|c| c.trim().to_string()).collect());
        }
        Ok(Self {
            file,
            headers,
            rows,
        })
    }

    fn column_index(&self, name: &str) -> Result<usize, BenchmarkError> {
        self.headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| BenchmarkError::Data {
                file: self.file.clone(),
                message: format!("no column `{name}` (columns: {})", self.headers.join(", ")),
            })
    }

    /// The text cells of column `name`.
    pub fn text(&self, name: &str) -> Result<Vec<&str>, BenchmarkError> {
        let i = self.column_index(name)?;
        Ok(self
            .rows
            .iter()
            .map(|r| r.get(i).map_or("", String::as_str))
            .collect())
    }

    /// The numbers of column `name`; an empty cell is NaN (the data files pad columns of
    /// unequal length), anything else that is not a number is an error naming row and value.
    pub fn numbers(&self, name: &str) -> Result<Vec<f64>, BenchmarkError> {
        let i = self.column_index(name)?;
        self.rows
            .iter()
            .enumerate()
            .map(|(row, cells)| {
                let cell = cells.get(i).map_or("", String::as_str);
                if cell.is_empty() {
                    return Ok(f64::NAN);
                }
                cell.parse::<f64>().map_err(|_| BenchmarkError::Data {
                    file: self.file.clone(),
                    message: format!("row {}, column `{name}`: `{cell}` is not a number", row + 2),
                })
            })
            .collect()
    }

    /// The `(x, y)` pairs of columns `x` and `y` on the rows where column `key` equals
    /// `value`, skipping rows where either number is missing.
    pub fn pairs_where(
        &self,
        key: &str,
        value: &str,
        x: &str,
        y: &str,
    ) -> Result<Vec<(f64, f64)>, BenchmarkError> {
        let keys = self.text(key)?;
        let (xs, ys) = (self.numbers(x)?, self.numbers(y)?);
        Ok(keys
            .iter()
            .zip(xs.iter().zip(&ys))
            .filter(|(k, (x, y))| **k == value && x.is_finite() && y.is_finite())
            .map(|(_, (x, y))| (*x, *y))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_explicit_directory_that_does_not_exist_is_missing_and_named() {
        let location = DataLocation::locate_with(
            Some(Path::new("/no/such/dir")),
            None,
            Path::new("/also/none"),
        );
        match location {
            DataLocation::Missing(why) => {
                assert!(why.contains("--data") && why.contains("/no/such/dir"))
            }
            other => panic!("expected missing, got {other:?}"),
        }
    }

    #[test]
    fn a_missing_file_keeps_the_operating_systems_error_as_its_source() {
        use std::error::Error;
        let err = CsvTable::read(Path::new("/no/such/dir"), "table.csv").unwrap_err();
        assert!(
            matches!(&err, BenchmarkError::Read { file, .. } if file.ends_with("table.csv")),
            "{err:?}"
        );
        let io = err
            .source()
            .and_then(|s| s.downcast_ref::<std::io::Error>());
        assert_eq!(
            io.map(std::io::Error::kind),
            Some(std::io::ErrorKind::NotFound)
        );
    }

    #[test]
    fn the_environment_comes_before_the_default_and_the_default_is_named_when_absent() {
        let dir = std::env::temp_dir();
        let found = DataLocation::locate_with(None, Some(&dir), Path::new("/also/none"));
        assert_eq!(found.dir(), Some(dir.as_path()));
        let missing = DataLocation::locate_with(None, None, Path::new("/also/none"));
        assert!(
            matches!(missing, DataLocation::Missing(ref w) if w.contains("/also/none/../shared/data"))
        );
    }
}
