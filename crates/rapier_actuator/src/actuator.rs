//! A muscle actuator: a path, a muscle model and its control source.

use muscle::{MuscleInput, MuscleModel, MuscleOutput};

use crate::control::ControlSource;
use crate::path::{MusclePath, PathKinematics};

/// One muscle of a scene: a [`MusclePath`] between bodies, a boxed model of the `muscle` crate
/// (any of them: the actuator never looks inside) and what drives its control.
pub struct MuscleActuator {
    pub(crate) name: String,
    pub(crate) path: MusclePath,
    pub(crate) model: Box<dyn MuscleModel>,
    pub(crate) control: ControlSource,
    pub(crate) kinematics: PathKinematics,
    pub(crate) initialized: bool,
    pub(crate) last_input: Option<MuscleInput>,
    pub(crate) last_output: Option<MuscleOutput>,
    pub(crate) applied_tension_n: f64,
}

impl MuscleActuator {
    /// A muscle called `name` along `path`, driven by `model` and `control`.
    pub fn new(
        name: impl Into<String>,
        path: MusclePath,
        model: Box<dyn MuscleModel>,
        control: ControlSource,
    ) -> Self {
        Self {
            name: name.into(),
            path,
            model,
            control,
            kinematics: PathKinematics::default(),
            initialized: false,
            last_input: None,
            last_output: None,
            applied_tension_n: 0.0,
        }
    }

    /// The muscle's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The path.
    pub fn path(&self) -> &MusclePath {
        &self.path
    }

    /// The model.
    pub fn model(&self) -> &dyn MuscleModel {
        self.model.as_ref()
    }

    /// Replaces the model. The new model starts at the next step (it is initialised there, as
    /// the model of a new muscle is); the last input and output are forgotten.
    pub fn set_model(&mut self, model: Box<dyn MuscleModel>) {
        self.model = model;
        self.initialized = false;
        self.last_input = None;
        self.last_output = None;
    }

    /// The control source.
    pub fn control(&self) -> &ControlSource {
        &self.control
    }

    /// Replaces the control source (takes effect at the next step).
    pub fn set_control(&mut self, control: ControlSource) {
        self.control = control;
    }

    /// The path's kinematics at the start of the last rigid step (points, directions, length,
    /// velocity).
    pub fn kinematics(&self) -> &PathKinematics {
        &self.kinematics
    }

    /// The model's input at the end of the last rigid step (its last sub-step), or at the
    /// start time after initialisation.
    pub fn last_input(&self) -> Option<MuscleInput> {
        self.last_input
    }

    /// The model's output at the end of the last rigid step (its last sub-step), if it has
    /// been stepped.
    pub fn last_output(&self) -> Option<MuscleOutput> {
        self.last_output
    }

    /// The tension applied to the bodies during the last rigid step: the mean of the sub-step
    /// forces, N.
    pub fn applied_tension_n(&self) -> f64 {
        self.applied_tension_n
    }
}

impl std::fmt::Debug for MuscleActuator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MuscleActuator")
            .field("name", &self.name)
            .field("model", &self.model.name())
            .field("path", &self.path)
            .field("applied_tension_n", &self.applied_tension_n)
            .finish_non_exhaustive()
    }
}
