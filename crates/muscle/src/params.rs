//! Parameter files: one TOML file per specimen variant, one table per model.
//!
//! A file looks like
//!
//! ```toml
//! description = "Cat soleus, Herzog & Leonard 2002 fit"
//! variant = "HL2002"
//!
//! [mat156]
//! source = "..."
//! peak_isometric_force_n = 21.476803
//! # ...
//!
//! [ehtm]
//! # ...
//! ```
//!
//! [`ParameterFile::load`] reads and parses the file; each model's `from_file` constructor then
//! reads its own table through a [`TableReader`], which checks every field (presence, type,
//! finiteness, range, curve abscissae) and finally rejects any key it did not read. A model's
//! parameter struct that exists is therefore valid, and the models never re-check it.

use std::path::{Path, PathBuf};

use crate::curves::{BezierCurveError, LinearCurve, LinearCurveError};
use crate::error::ParamError;
use crate::registry::Registry;

/// Keys allowed at the top level of a parameter file besides the model tables.
const TOP_LEVEL_FIELDS: &[&str] = crate::registry::RESERVED_NAMES;

/// A parsed parameter file.
#[derive(Debug, Clone)]
pub struct ParameterFile {
    path: PathBuf,
    root: toml::Table,
}

/// Reads the file at `path` as text, or a [`ParamError::Io`] naming it.
pub fn read_text(path: &Path) -> Result<String, ParamError> {
    std::fs::read_to_string(path).map_err(|source| ParamError::Io {
        file: path.to_path_buf(),
        source,
    })
}

/// Parses `text` as a TOML table, or a one-line [`ParamError::Syntax`] naming `path`.
pub fn parse_toml(text: &str, path: &Path) -> Result<toml::Table, ParamError> {
    text.parse()
        .map_err(|e: toml::de::Error| ParamError::Syntax {
            file: path.to_path_buf(),
            source: Box::new(e),
        })
}

impl ParameterFile {
    /// Reads and parses `path`, and checks its top-level keys: the tables of the built-in
    /// models are accepted ([`Registry::builtin`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ParamError> {
        Self::load_in(path, &Registry::builtin())
    }

    /// Reads and parses `path`; the tables of the models of `registry` are accepted.
    pub fn load_in(path: impl AsRef<Path>, registry: &Registry) -> Result<Self, ParamError> {
        let path = path.as_ref();
        Self::parse_in(&read_text(path)?, path, registry)
    }

    /// Parses `text` as the contents of the file `path` (used in messages); the tables of the
    /// built-in models are accepted.
    pub fn parse(text: &str, path: impl Into<PathBuf>) -> Result<Self, ParamError> {
        Self::parse_in(text, path, &Registry::builtin())
    }

    /// Parses `text` as the contents of the file `path` (used in messages): the top level
    /// holds `description`, `variant` and tables named after models of `registry`, nothing
    /// else.
    pub fn parse_in(
        text: &str,
        path: impl Into<PathBuf>,
        registry: &Registry,
    ) -> Result<Self, ParamError> {
        let path = path.into();
        let root = parse_toml(text, &path)?;
        let file = Self { path, root };
        let mut top = TableReader::new(&file.path, "", &file.root);
        top.string("description")?;
        top.string("variant")?;
        let models = registry.names();
        for key in file.root.keys() {
            if models.contains(&key.as_str()) {
                top.mark_used(key);
            }
        }
        top.finish_with_expected(&[TOP_LEVEL_FIELDS, models.as_slice()].concat())?;
        Ok(file)
    }

    /// The file's path, as given to [`ParameterFile::load`].
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The `variant` string (e.g. `HL2002`).
    pub fn variant(&self) -> &str {
        self.root
            .get("variant")
            .and_then(toml::Value::as_str)
            .unwrap_or_default()
    }

    /// A reader over the table of `model`, or [`ParamError::MissingModel`].
    pub fn model_table(&self, model: &str) -> Result<TableReader<'_>, ParamError> {
        match self.root.get(model) {
            Some(toml::Value::Table(table)) => Ok(TableReader::new(&self.path, model, table)),
            Some(other) => Err(ParamError::WrongType {
                file: self.path.clone(),
                table: "top level".to_string(),
                field: model.to_string(),
                found: one_line(&other.to_string()),
                expected: "a table",
            }),
            None => Err(ParamError::MissingModel {
                file: self.path.clone(),
                model: model.to_string(),
            }),
        }
    }
}

/// The allowed range of a number read by [`TableReader::number`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bounds {
    /// Any finite number.
    Finite,
    /// Finite and `> 0`.
    Positive,
    /// Finite and `>= 0`.
    NonNegative,
    /// Finite and within `[min, max]`.
    Within(f64, f64),
    /// Finite, `> 0` and at most `max`; `reason` says, for messages, why nothing larger is
    /// physical.
    PositiveAtMost {
        /// The largest value allowed.
        max: f64,
        /// Why a larger value is meaningless.
        reason: &'static str,
    },
}

// Upper bounds of plausibility: generous (every committed parameter file, cat soleus or human,
// is orders of magnitude inside), so that only absurd values (1e159 s, 1e300 N) are refused.
impl Bounds {
    /// A time constant of activation dynamics, s: muscles activate and deactivate within tens
    /// of milliseconds, so a time constant above 10 s is no muscle's.
    pub const TIME_CONSTANT_S: Bounds = Bounds::PositiveAtMost {
        max: 10.0,
        reason: "a time constant above 10 s is no muscle's: muscles activate within tens of \
                 milliseconds",
    };
    /// A muscle or tendon force, N: the strongest human muscles develop a few thousand
    /// newtons, so a force above 1e6 N is no muscle's.
    pub const FORCE_N: Bounds = Bounds::PositiveAtMost {
        max: 1e6,
        reason: "a force above 1e6 N is no muscle's: the strongest develop a few thousand \
                 newtons",
    };
    /// A fibre, tendon or path length, m: no muscle–tendon unit is longer than about 0.6 m, so
    /// a length above 10 m is no muscle's.
    pub const LENGTH_M: Bounds = Bounds::PositiveAtMost {
        max: 10.0,
        reason: "a length above 10 m is no muscle's",
    };
}

impl Bounds {
    /// Whether `value` lies within these bounds.
    pub fn contains(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Self::Finite => true,
                Self::Positive => value > 0.0,
                Self::NonNegative => value >= 0.0,
                Self::Within(min, max) => (min..=max).contains(&value),
                Self::PositiveAtMost { max, .. } => value > 0.0 && value <= max,
            }
    }

    /// The bounds in words, for messages.
    pub fn describe(self) -> String {
        match self {
            Self::Finite => "the finite numbers".to_string(),
            Self::Positive => "(0, inf)".to_string(),
            Self::NonNegative => "[0, inf)".to_string(),
            Self::Within(min, max) => format!("[{min}, {max}]"),
            Self::PositiveAtMost { max, reason } => {
                format!("(0, {}] ({reason})", crate::error::readable_bound(max))
            }
        }
    }
}

/// Reads the fields of one TOML table, validating each, and remembers which it read so that
/// [`TableReader::finish`] can reject unknown keys.
///
/// Every error names the file, the table (dotted, e.g. `mat156.force_velocity`) and the field.
#[derive(Debug)]
pub struct TableReader<'a> {
    file: &'a Path,
    name: String,
    table: &'a toml::Table,
    used: Vec<String>,
}

impl<'a> TableReader<'a> {
    /// A reader over `table`, called `name` in messages, from `file`.
    pub fn new(file: &'a Path, name: &str, table: &'a toml::Table) -> Self {
        Self {
            file,
            name: name.to_string(),
            table,
            used: Vec::new(),
        }
    }

    /// The table's dotted name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The file the table comes from.
    pub fn file(&self) -> &Path {
        self.file
    }

    fn mark_used(&mut self, field: &str) {
        self.used.push(field.to_string());
    }

    /// The table as messages show it: `[mat156.force_velocity]`, or `top level`.
    fn label(&self) -> String {
        if self.name.is_empty() {
            "top level".to_string()
        } else {
            format!("[{}]", self.name)
        }
    }

    fn get(&mut self, field: &str) -> Result<&'a toml::Value, ParamError> {
        self.mark_used(field);
        self.table.get(field).ok_or_else(|| ParamError::Missing {
            file: self.file.to_path_buf(),
            table: self.label(),
            field: field.to_string(),
        })
    }

    /// Whether the table has `field` (without reading it).
    pub fn contains(&self, field: &str) -> bool {
        self.table.contains_key(field)
    }

    fn wrong_type(&self, field: &str, found: &toml::Value, expected: &'static str) -> ParamError {
        ParamError::WrongType {
            file: self.file.to_path_buf(),
            table: self.label(),
            field: field.to_string(),
            found: one_line(&found.to_string()),
            expected,
        }
    }

    /// An [`ParamError::OutOfRange`] for `field` of this table; for checks the reader cannot
    /// make itself (e.g. one field relative to another).
    pub fn out_of_range(&self, field: &str, value: f64, expected: impl Into<String>) -> ParamError {
        ParamError::OutOfRange {
            file: self.file.to_path_buf(),
            table: self.label(),
            field: field.to_string(),
            value,
            expected: expected.into(),
        }
    }

    /// A [`ParamError::NotOneOf`] for `field` of this table: the string `found` is none of
    /// `expected`.
    pub fn not_one_of(&self, field: &str, found: &str, expected: &[&str]) -> ParamError {
        ParamError::NotOneOf {
            file: self.file.to_path_buf(),
            table: self.label(),
            field: field.to_string(),
            found: found.into(),
            expected: expected.join(", ").into(),
        }
    }

    /// A required string that must be one of `expected`.
    pub fn one_of(&mut self, field: &str, expected: &[&str]) -> Result<&'a str, ParamError> {
        let value = self.string(field)?;
        if expected.contains(&value) {
            Ok(value)
        } else {
            Err(self.not_one_of(field, value, expected))
        }
    }

    /// A required number within `bounds` (TOML integers are accepted as numbers).
    pub fn number(&mut self, field: &str, bounds: Bounds) -> Result<f64, ParamError> {
        let value = self.get(field)?;
        let number = as_number(value).ok_or_else(|| self.wrong_type(field, value, "a number"))?;
        if bounds.contains(number) {
            Ok(number)
        } else {
            Err(self.out_of_range(field, number, bounds.describe()))
        }
    }

    /// A required string.
    pub fn string(&mut self, field: &str) -> Result<&'a str, ParamError> {
        let value = self.get(field)?;
        value
            .as_str()
            .ok_or_else(|| self.wrong_type(field, value, "a string"))
    }

    /// A required boolean.
    pub fn boolean(&mut self, field: &str) -> Result<bool, ParamError> {
        let value = self.get(field)?;
        value
            .as_bool()
            .ok_or_else(|| self.wrong_type(field, value, "true or false"))
    }

    /// A required array of finite numbers, each within `bounds`.
    pub fn numbers(&mut self, field: &str, bounds: Bounds) -> Result<Vec<f64>, ParamError> {
        let value = self.get(field)?;
        let array = value
            .as_array()
            .ok_or_else(|| self.wrong_type(field, value, "an array of numbers"))?;
        let mut numbers = Vec::with_capacity(array.len());
        for (i, element) in array.iter().enumerate() {
            let indexed = format!("{field}[{i}]");
            let number =
                as_number(element).ok_or_else(|| self.wrong_type(&indexed, element, "a number"))?;
            if !bounds.contains(number) {
                return Err(self.out_of_range(&indexed, number, bounds.describe()));
            }
            numbers.push(number);
        }
        Ok(numbers)
    }

    /// A required sub-table.
    pub fn table(&mut self, field: &str) -> Result<TableReader<'a>, ParamError> {
        let value = self.get(field)?;
        let table = value
            .as_table()
            .ok_or_else(|| self.wrong_type(field, value, "a table"))?;
        let name = if self.name.is_empty() {
            field.to_string()
        } else {
            format!("{}.{field}", self.name)
        };
        Ok(TableReader::new(self.file, &name, table))
    }

    /// A required array of tables (`[[field]]`, or an array of inline tables), each read by its
    /// own reader named `field[i]`.
    pub fn tables(&mut self, field: &str) -> Result<Vec<TableReader<'a>>, ParamError> {
        let value = self.get(field)?;
        let array = value
            .as_array()
            .ok_or_else(|| self.wrong_type(field, value, "an array of tables"))?;
        let mut readers = Vec::with_capacity(array.len());
        for (i, element) in array.iter().enumerate() {
            let indexed = format!("{field}[{i}]");
            let table = element
                .as_table()
                .ok_or_else(|| self.wrong_type(&indexed, element, "a table"))?;
            let name = if self.name.is_empty() {
                indexed
            } else {
                format!("{}.{indexed}", self.name)
            };
            readers.push(TableReader::new(self.file, &name, table));
        }
        Ok(readers)
    }

    /// A required array of strings.
    pub fn strings(&mut self, field: &str) -> Result<Vec<&'a str>, ParamError> {
        let value = self.get(field)?;
        let array = value
            .as_array()
            .ok_or_else(|| self.wrong_type(field, value, "an array of strings"))?;
        array
            .iter()
            .enumerate()
            .map(|(i, element)| {
                element
                    .as_str()
                    .ok_or_else(|| self.wrong_type(&format!("{field}[{i}]"), element, "a string"))
            })
            .collect()
    }

    /// A required array of exactly three numbers within `bounds` (a point or vector).
    pub fn vector3(&mut self, field: &str, bounds: Bounds) -> Result<[f64; 3], ParamError> {
        let numbers = self.numbers(field, bounds)?;
        match numbers.as_slice() {
            &[x, y, z] => Ok([x, y, z]),
            _ => Err(self.length_error(field, numbers.len(), "3".to_string())),
        }
    }

    /// Checks that `values`, the `field` array of the sub-table `table` of this table, never
    /// decrease; otherwise a [`ParamError::OutOfRange`] naming the first element that does.
    pub fn require_non_decreasing(
        &self,
        table: &str,
        field: &str,
        values: &[f64],
    ) -> Result<(), ParamError> {
        match (1..values.len()).find(|&i| values[i] < values[i - 1]) {
            None => Ok(()),
            Some(i) => Err(ParamError::OutOfRange {
                file: self.file.to_path_buf(),
                table: if self.name.is_empty() {
                    format!("[{table}]")
                } else {
                    format!("[{}.{table}]", self.name)
                },
                field: format!("{field}[{i}]"),
                value: values[i],
                expected: format!(
                    "the values allowed after {} at index {} (the curve must not decrease)",
                    values[i - 1],
                    i - 1
                ),
            }),
        }
    }

    /// A required sub-table `field` holding a piecewise-linear curve as two arrays,
    /// `x_field` (non-decreasing abscissae; a repeated value is a step) and `y_field`, of the
    /// same length (at least 2); no other keys but an optional `source` string.
    pub fn linear_curve(
        &mut self,
        field: &str,
        x_field: &str,
        y_field: &str,
        y_bounds: Bounds,
    ) -> Result<LinearCurve, ParamError> {
        let mut curve = self.table(field)?;
        if curve.contains("source") {
            curve.string("source")?;
        }
        let x = curve.numbers(x_field, Bounds::Finite)?;
        let y = curve.numbers(y_field, y_bounds)?;
        curve.finish()?;
        if x.len() < 2 {
            return Err(curve.length_error(x_field, x.len(), "at least 2".to_string()));
        }
        if y.len() != x.len() {
            return Err(curve.length_error(
                y_field,
                y.len(),
                format!("{} (as `{x_field}`)", x.len()),
            ));
        }
        match LinearCurve::new(x, y) {
            Ok(c) => Ok(c),
            Err(LinearCurveError::Decreasing { index }) => {
                let x = curve.table[x_field].as_array().expect("read above");
                Err(ParamError::Decreasing {
                    file: curve.file.to_path_buf(),
                    table: curve.label(),
                    field: x_field.to_string(),
                    index,
                    previous: as_number(&x[index - 1]).unwrap_or(f64::NAN),
                    value: as_number(&x[index]).unwrap_or(f64::NAN),
                })
            }
            Err(LinearCurveError::ZeroWidth) => Err(curve.out_of_range(
                x_field,
                0.0,
                "curves whose abscissae span a non-zero width",
            )),
            Err(other) => unreachable!("checked above: {other}"),
        }
    }

    /// A [`ParamError::Length`] for `field` of this table.
    pub fn length_error(&self, field: &str, found: usize, expected: String) -> ParamError {
        ParamError::Length {
            file: self.file.to_path_buf(),
            table: self.label(),
            field: field.to_string(),
            found,
            expected,
        }
    }

    /// A [`ParamError::Bezier`] for the control-point field `field` of this table.
    pub fn bezier_error(&self, field: &str, source: BezierCurveError) -> ParamError {
        ParamError::Bezier {
            file: self.file.to_path_buf(),
            table: self.label(),
            field: field.to_string(),
            source,
        }
    }

    /// Rejects any key of the table that was not read.
    pub fn finish(&self) -> Result<(), ParamError> {
        let expected = self.used.clone();
        let expected: Vec<&str> = expected.iter().map(String::as_str).collect();
        self.finish_with_expected(&expected)
    }

    fn finish_with_expected(&self, expected: &[&str]) -> Result<(), ParamError> {
        match self.table.keys().find(|k| !self.used.contains(k)) {
            None => Ok(()),
            Some(unknown) => Err(ParamError::Unknown {
                file: self.file.to_path_buf(),
                table: self.label(),
                field: unknown.clone(),
                expected: expected.join(", "),
            }),
        }
    }
}

fn as_number(value: &toml::Value) -> Option<f64> {
    match value {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// Collapses a multi-line message (TOML errors quote the offending line) to one line: its
/// lines trimmed and joined by spaces, without blank lines and TOML's `|` gutter lines.
pub fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && *l != "|")
        .collect::<Vec<_>>()
        .join(" ")
}

/// `error` followed by each of its sources whose text the line does not hold yet, joined by
/// `: `, on one line: how the command line and the batch reports print an error.
pub fn error_chain_line(error: &(dyn std::error::Error + 'static)) -> String {
    let mut line = one_line(&error.to_string());
    let mut source = error.source();
    while let Some(cause) = source {
        let full = cause.to_string();
        let text = one_line(&full);
        // A cause that quotes the file above its message (a TOML error) is already told when
        // its last line is.
        let last = full.lines().map(str::trim).rfind(|l| !l.is_empty());
        if !line.contains(&text) && !last.is_some_and(|last| line.contains(last)) {
            line.push_str(": ");
            line.push_str(&text);
        }
        source = cause.source();
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(text: &str) -> Result<ParameterFile, ParamError> {
        ParameterFile::parse(text, "test.toml")
    }

    const HEAD: &str = "description = \"d\"\nvariant = \"V\"\n";

    #[test]
    fn top_level_unknown_key() {
        let err = file(&format!("{HEAD}colour = 3\n")).unwrap_err();
        assert_eq!(
            err.to_string(),
            "test.toml: top level unknown field `colour` (expected one of: description, variant, \
             mat156, ehtm, vexat)"
        );
    }

    #[test]
    fn missing_model_table() {
        let f = file(HEAD).unwrap();
        let err = f.model_table("ehtm").unwrap_err();
        assert_eq!(
            err.to_string(),
            "test.toml: has no [ehtm] table, so it holds no ehtm parameters"
        );
    }

    #[test]
    fn number_checks() {
        let f = file(&format!(
            "{HEAD}[mat156]\na = 1\nb = -2.0\nc = nan\nd = \"x\"\n"
        ))
        .unwrap();
        let mut t = f.model_table("mat156").unwrap();
        assert_eq!(t.number("a", Bounds::Positive).unwrap(), 1.0);
        assert_eq!(
            t.number("b", Bounds::Positive).unwrap_err().to_string(),
            "test.toml: [mat156] `b` = -2 is outside (0, inf)"
        );
        assert_eq!(
            t.number("c", Bounds::Finite).unwrap_err().to_string(),
            "test.toml: [mat156] `c` = NaN is outside the finite numbers"
        );
        assert_eq!(
            t.number("d", Bounds::Finite).unwrap_err().to_string(),
            "test.toml: [mat156] `d` = \"x\" is not a number"
        );
        assert_eq!(
            t.number("e", Bounds::Finite).unwrap_err().to_string(),
            "test.toml: [mat156] missing field `e`"
        );
    }

    #[test]
    fn curve_checks() {
        let f = file(&format!(
            "{HEAD}[mat156.c]\nx = [0.0, 1.0, 1.0, 0.5]\ny = [0, 1, 2, 3]\n[mat156.d]\nx = [0, 1]\ny = [0]\n"
        ))
        .unwrap();
        let mut t = f.model_table("mat156").unwrap();
        assert_eq!(
            t.linear_curve("c", "x", "y", Bounds::Finite)
                .unwrap_err()
                .to_string(),
            "test.toml: [mat156.c] `x` decreases at index 3: 0.5 after 1 (abscissae must be \
             non-decreasing)"
        );
        assert_eq!(
            t.linear_curve("d", "x", "y", Bounds::Finite)
                .unwrap_err()
                .to_string(),
            "test.toml: [mat156.d] `y` has 1 elements, expected 2 (as `x`)"
        );
    }

    #[test]
    fn string_choice() {
        let f = file(&format!(
            "{HEAD}[mat156]\nkind = \"foo\"\nside = \"left\"\n"
        ))
        .unwrap();
        let mut t = f.model_table("mat156").unwrap();
        assert_eq!(t.one_of("side", &["left", "right"]).unwrap(), "left");
        assert_eq!(
            t.one_of("kind", &["left", "right"])
                .unwrap_err()
                .to_string(),
            "test.toml: [mat156] `kind` = \"foo\" is not one of left, right"
        );
    }

    #[test]
    fn tables_follow_the_registry() {
        use crate::registry::{ModelId, ModelSpec};
        static HILL: ModelSpec = ModelSpec {
            name: "hill",
            display_name: "Hill",
            colour: [0, 0, 0],
            build: |file, options| ModelId::MAT156.build(file, options),
            benchmark_profile: None,
        };
        let text = format!("{HEAD}[hill]\na = 1\n");
        let err = file(&text).unwrap_err();
        assert_eq!(
            err.to_string(),
            "test.toml: top level unknown field `hill` (expected one of: description, variant, \
             mat156, ehtm, vexat)"
        );
        let registry = Registry::builtin().with(ModelId::new(&HILL)).unwrap();
        let f = ParameterFile::parse_in(&text, "test.toml", &registry).unwrap();
        assert!(f.model_table("hill").is_ok());
    }

    #[test]
    fn syntax_error_is_one_line() {
        let err = file("description = \n").unwrap_err().to_string();
        assert!(err.starts_with("test.toml: not valid TOML: "), "{err}");
        assert!(!err.contains('\n'), "{err}");
    }

    #[test]
    fn errors_keep_their_source() {
        use std::error::Error;
        let err = file("description = \n").unwrap_err();
        let ParamError::Syntax { source: toml, .. } = &err else {
            panic!("expected a syntax error, got {err:?}");
        };
        assert!(err.to_string().ends_with(&one_line(&toml.to_string())));
        // The boxed parser error is the source (downcast as the box it is stored in).
        let source = err.source().expect("a syntax error has a source");
        assert!(source.downcast_ref::<Box<toml::de::Error>>().is_some());
        let err = ParameterFile::load("/nonexistent/test.toml").unwrap_err();
        let io = err
            .source()
            .and_then(|s| s.downcast_ref::<std::io::Error>());
        assert_eq!(
            io.map(std::io::Error::kind),
            Some(std::io::ErrorKind::NotFound)
        );
    }
}
