//! The models a program knows: each declared once, as a [`ModelSpec`], and everything else
//! derived from it.
//!
//! A [`ModelSpec`] holds a model's name (also its table in parameter files), display name,
//! colour, builder and the file of its benchmark profile. A [`ModelId`] is a cheap copyable
//! handle on one spec; scenes, trials and results refer to models by it. A [`Registry`] is a set
//! of models with distinct names: [`Registry::builtin`] holds the crate's three, and
//! [`Registry::with`] adds one defined anywhere else, at run time:
//!
//! ```
//! use muscle::registry::{ModelId, ModelSpec, Registry};
//!
//! static MY_MODEL: ModelSpec = ModelSpec {
//!     name: "my_model",
//!     display_name: "My model",
//!     colour: [204, 121, 167],
//!     build: |file, _options| {
//!         // Read the `[my_model]` table of `file` and box the model.
//!         # let _ = file;
//!         # unimplemented!()
//!     },
//!     benchmark_profile: None,
//! };
//!
//! let registry = Registry::builtin().with(ModelId::new(&MY_MODEL))?;
//! assert_eq!(registry.get("my_model").map(|m| m.display_name()), Some("My model"));
//! assert!(Registry::builtin().with(ModelId::VEXAT).is_err()); // names are unique
//! # Ok::<(), muscle::RegistryError>(())
//! ```
//!
//! Parameter files accept the tables of the models of the registry they are read with
//! ([`crate::params::ParameterFile::parse_in`]); scenes and the command line look models up by
//! name in a registry.

use std::path::Path;

use crate::error::{ParamError, RegistryError};
use crate::mat156::{Mat156, Mat156Params};
use crate::model::MuscleModel;
use crate::params::ParameterFile;

/// Builds a model from its table in a parameter file (a missing or invalid table is the
/// [`ParamError`] that names it).
pub type BuildModel = fn(&ParameterFile, &ModelOptions) -> Result<Box<dyn MuscleModel>, ParamError>;

/// Everything the workspace needs to know about a model, declared once.
#[derive(Debug, Clone, Copy)]
pub struct ModelSpec {
    /// Short lower-case name (`[a-z0-9_]`, starting with a letter): the model's table in
    /// parameter files, its value of `model = "..."` in scenes and of `--model` on the command
    /// line, and its key in results.
    pub name: &'static str,
    /// Name in figures and reports (e.g. `MAT_156`).
    pub display_name: &'static str,
    /// Colour of the model's curves in figures, RGB.
    pub colour: [u8; 3],
    /// Builds the model from a parameter file.
    pub build: BuildModel,
    /// The model's benchmark profile (a TOML file, relative to the `models/` directory), or
    /// `None` for a model the benchmark cannot run.
    pub benchmark_profile: Option<&'static str>,
}

/// A model: a copyable handle on its [`ModelSpec`]. Two handles are equal when their names are.
#[derive(Clone, Copy)]
pub struct ModelId(&'static ModelSpec);

impl ModelId {
    /// LS-DYNA `*MAT_156` ([`crate::mat156`]).
    pub const MAT156: ModelId = ModelId(&ModelSpec {
        name: "mat156",
        display_name: "MAT_156",
        // Okabe–Ito blue.
        colour: [0, 114, 178],
        build: |file, _| Ok(Box::new(Mat156::new(Mat156Params::from_file(file)?))),
        benchmark_profile: Some("profiles/mat156.toml"),
    });

    /// The extended Hill-type model ([`crate::ehtm`]).
    pub const EHTM: ModelId = ModelId(&ModelSpec {
        name: "ehtm",
        display_name: "EHTM",
        // Okabe–Ito vermillion.
        colour: [213, 94, 0],
        build: |file, _| {
            Ok(Box::new(crate::ehtm::Ehtm::new(
                crate::ehtm::EhtmParams::from_file(file)?,
            )))
        },
        benchmark_profile: Some("profiles/ehtm.toml"),
    });

    /// The VEXAT model ([`crate::vexat`]).
    pub const VEXAT: ModelId = ModelId(&ModelSpec {
        name: "vexat",
        display_name: "VEXAT",
        // Okabe–Ito bluish green.
        colour: [0, 158, 115],
        build: |file, options| {
            Ok(Box::new(crate::vexat::Vexat::from_file(
                file,
                options.initialization,
            )?))
        },
        benchmark_profile: Some("profiles/vexat.toml"),
    });

    /// The crate's models, in the benchmark's order.
    pub const BUILTIN: [ModelId; 3] = [Self::MAT156, Self::EHTM, Self::VEXAT];

    /// The handle of `spec` (a `static` of the code that defines the model).
    pub const fn new(spec: &'static ModelSpec) -> Self {
        Self(spec)
    }

    /// The model's spec.
    pub fn spec(self) -> &'static ModelSpec {
        self.0
    }

    /// The model's name: also its table in parameter files.
    pub fn name(self) -> &'static str {
        self.0.name
    }

    /// The model's name in figures and reports.
    pub fn display_name(self) -> &'static str {
        self.0.display_name
    }

    /// The model's colour in figures, RGB.
    pub fn colour(self) -> [u8; 3] {
        self.0.colour
    }

    /// The model's benchmark profile, relative to the `models/` directory, if it has one.
    pub fn benchmark_profile(self) -> Option<&'static Path> {
        self.0.benchmark_profile.map(Path::new)
    }

    /// Builds the model from its table in `file`.
    pub fn build(
        self,
        file: &ParameterFile,
        options: &ModelOptions,
    ) -> Result<Box<dyn MuscleModel>, ParamError> {
        (self.0.build)(file, options)
    }
}

impl PartialEq for ModelId {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}

impl Eq for ModelId {}

impl PartialEq<str> for ModelId {
    fn eq(&self, other: &str) -> bool {
        self.name() == other
    }
}

impl PartialEq<&str> for ModelId {
    fn eq(&self, other: &&str) -> bool {
        self.name() == *other
    }
}

impl std::hash::Hash for ModelId {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.name().hash(state);
    }
}

impl std::fmt::Debug for ModelId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ModelId({})", self.name())
    }
}

impl std::fmt::Display for ModelId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Names a parameter file uses at its top level besides the model tables: no model may take
/// them.
pub(crate) const RESERVED_NAMES: &[&str] = &["description", "variant"];

/// A set of models with distinct names, in the order they were added.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Registry {
    models: Vec<ModelId>,
}

impl Registry {
    /// The crate's three models ([`ModelId::BUILTIN`]).
    pub fn builtin() -> Self {
        Self {
            models: ModelId::BUILTIN.to_vec(),
        }
    }

    /// The registry with `model` added after the others: a
    /// [`RegistryError::DuplicateName`] if a model of that name is already registered, a
    /// [`RegistryError::InvalidName`] if the name is not a valid model name.
    pub fn with(mut self, model: ModelId) -> Result<Self, RegistryError> {
        check_name(model.name())?;
        if self.get(model.name()).is_some() {
            return Err(RegistryError::DuplicateName {
                name: model.name().to_string(),
            });
        }
        self.models.push(model);
        Ok(self)
    }

    /// The registry with `model` added unless one of its name is already registered (for
    /// reading the parameter file of a model that may or may not be built in).
    pub fn including(self, model: ModelId) -> Self {
        if self.get(model.name()).is_some() {
            self
        } else {
            let mut models = self.models;
            models.push(model);
            Self { models }
        }
    }

    /// The models, in order.
    pub fn models(&self) -> &[ModelId] {
        &self.models
    }

    /// The models' names, in order.
    pub fn names(&self) -> Vec<&'static str> {
        self.models.iter().map(|m| m.name()).collect()
    }

    /// The model called `name`, if registered.
    pub fn get(&self, name: &str) -> Option<ModelId> {
        self.models.iter().copied().find(|m| m.name() == name)
    }
}

/// Checks that `name` can name a model: `[a-z][a-z0-9_]*`, and not a reserved top-level key of
/// parameter files.
fn check_name(name: &str) -> Result<(), RegistryError> {
    let invalid = |reason| RegistryError::InvalidName {
        name: name.to_string(),
        reason,
    };
    let mut chars = name.chars();
    if !chars.next().is_some_and(|c| c.is_ascii_lowercase()) {
        return Err(invalid("it must start with a lower-case letter"));
    }
    if !chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_') {
        return Err(invalid(
            "it may hold only lower-case letters, digits and `_`",
        ));
    }
    if RESERVED_NAMES.contains(&name) {
        return Err(invalid("it is a top-level key of parameter files"));
    }
    Ok(())
}

/// How a model's start-up treats the known quirks of its original implementation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Initialization {
    /// As the original binary behaves, quirks included: reproduces its outputs bit for bit
    /// (the default, and what the benchmark needs).
    #[default]
    AsCompiled,
    /// As the original was meant to behave (VEXAT, `vexat.md` §5.8). Models without known
    /// start-up quirks behave the same either way.
    Intended,
}

/// Options that apply when a model is built.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModelOptions {
    /// Start-up behaviour.
    pub initialization: Initialization,
}

/// Builds `model` from its table in `file` (a missing or invalid table is the [`ParamError`]
/// that names it); the same as [`ModelId::build`].
pub fn build_model(
    model: ModelId,
    file: &ParameterFile,
    options: &ModelOptions,
) -> Result<Box<dyn MuscleModel>, ParamError> {
    model.build(file, options)
}

#[cfg(test)]
mod tests {
    use super::*;

    static EXTRA: ModelSpec = ModelSpec {
        name: "extra_1",
        display_name: "Extra",
        colour: [1, 2, 3],
        build: |file, options| ModelId::MAT156.build(file, options),
        benchmark_profile: None,
    };

    #[test]
    fn builtin_names_in_order() {
        assert_eq!(Registry::builtin().names(), ["mat156", "ehtm", "vexat"]);
        assert_eq!(Registry::builtin().get("ehtm"), Some(ModelId::EHTM));
        assert_eq!(Registry::builtin().get("hill"), None);
    }

    #[test]
    fn with_adds_and_rejects_duplicates() {
        let registry = Registry::builtin().with(ModelId::new(&EXTRA)).unwrap();
        assert_eq!(registry.names(), ["mat156", "ehtm", "vexat", "extra_1"]);
        let err = registry.with(ModelId::new(&EXTRA)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "a model called `extra_1` is already registered"
        );
    }

    #[test]
    fn invalid_names_are_rejected() {
        for (name, reason) in [
            ("", "start with a lower-case letter"),
            ("1x", "start with a lower-case letter"),
            ("Hill", "start with a lower-case letter"),
            ("hill-2", "only lower-case letters"),
            ("variant", "top-level key"),
        ] {
            let spec: &'static ModelSpec = Box::leak(Box::new(ModelSpec { name, ..EXTRA }));
            let err = Registry::builtin().with(ModelId::new(spec)).unwrap_err();
            assert!(err.to_string().contains(reason), "{name}: {err}");
        }
    }

    #[test]
    fn including_keeps_the_registered_model() {
        let registry = Registry::builtin().including(ModelId::VEXAT);
        assert_eq!(registry, Registry::builtin());
        let registry = registry.including(ModelId::new(&EXTRA));
        assert_eq!(registry.models().len(), 4);
    }
}
