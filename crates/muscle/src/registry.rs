//! Building a model by name from a parameter file: the one place that knows every model.
//!
//! Scenes and the command line name a model (`mat156`, `ehtm`, `vexat`) and a parameter file;
//! [`build_model`] returns the boxed model. Adding a model means adding a [`ModelKind`] variant
//! and its arm here; nothing else changes.

use crate::error::ParamError;
use crate::mat156::{Mat156, Mat156Params};
use crate::model::MuscleModel;
use crate::params::ParameterFile;

/// The models of the crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// LS-DYNA `*MAT_156` ([`crate::mat156`]).
    Mat156,
    /// The extended Hill-type model ([`crate::ehtm`]).
    Ehtm,
    /// The VEXAT model ([`crate::vexat`]).
    Vexat,
}

impl ModelKind {
    /// Every model, in the benchmark's order.
    pub const ALL: [ModelKind; 3] = [Self::Mat156, Self::Ehtm, Self::Vexat];

    /// The model's name: also its table in parameter files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mat156 => "mat156",
            Self::Ehtm => "ehtm",
            Self::Vexat => "vexat",
        }
    }

    /// The model called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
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

/// Builds the model `kind` from its table in `file` (a missing or invalid table is the
/// [`ParamError`] that names it).
pub fn build_model(
    kind: ModelKind,
    file: &ParameterFile,
    options: &ModelOptions,
) -> Result<Box<dyn MuscleModel>, ParamError> {
    match kind {
        ModelKind::Mat156 => Ok(Box::new(Mat156::new(Mat156Params::from_file(file)?))),
        ModelKind::Ehtm => Ok(Box::new(crate::ehtm::Ehtm::new(
            crate::ehtm::EhtmParams::from_file(file)?,
        ))),
        ModelKind::Vexat => Ok(Box::new(crate::vexat::Vexat::from_file(
            file,
            options.initialization,
        )?)),
    }
}
