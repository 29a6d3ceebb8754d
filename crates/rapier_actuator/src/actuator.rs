//! A muscle actuator: a path, a muscle model and its control source.

use muscle::{MuscleInput, MuscleModel, MuscleOutput, OutOfRange};
use rapier3d::dynamics::RigidBodyHandle;
use rapier3d::math::glamx::glam::DVec3;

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
    pub(crate) validity: Option<ValidityRecord>,
}

/// How a muscle's model has left the range its equations are documented for (see
/// [`muscle::MuscleModel::out_of_range`]; a negative tension counts for every model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidityRecord {
    /// The number of model evaluations (initialisation and sub-steps) outside the range.
    pub steps_outside: u64,
    /// The time of the first of them, s.
    pub first_time_s: f64,
    /// How the first of them was outside.
    pub kind: OutOfRange,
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
            validity: None,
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
    /// forces, N (after [`crate::MuscleSet::initialize`] and before the first step: the force at
    /// the start time).
    pub fn applied_tension_n(&self) -> f64 {
        self.applied_tension_n
    }

    /// Whether, since it started, the muscle's model has run outside the range its equations
    /// are documented for: `None` while it never has.
    pub fn validity(&self) -> Option<&ValidityRecord> {
        self.validity.as_ref()
    }

    /// Counts the model's last evaluation, at `time_s`, if it lay outside its range.
    pub(crate) fn check_range(&mut self, time_s: f64) {
        let pushes = self
            .last_output
            .and_then(|o| o.force_n)
            .is_some_and(|f| f < 0.0);
        let outside = if pushes {
            Some(OutOfRange::NegativeTension)
        } else {
            self.model.out_of_range()
        };
        if let Some(kind) = outside {
            let record = self.validity.get_or_insert(ValidityRecord {
                steps_outside: 0,
                first_time_s: time_s,
                kind,
            });
            record.steps_outside += 1;
        }
    }

    /// The force the muscle exerts at each point on its path during the last rigid step, in
    /// the world frame, from the origin to the insertion: `T·u_0` at the origin, `T·(u_k −
    /// u_{k−1})` at a via point, `−T·u_last` at the insertion (`T` the
    /// [applied tension](Self::applied_tension_n), `u_k` the unit segment vectors of
    /// [`Self::kinematics`]). The forces sum to zero. A moving point's work in its body, which
    /// the set applies as a generalized force on its coordinate, is not part of them.
    pub fn point_forces(&self) -> impl Iterator<Item = PointForce> + '_ {
        let k = &self.kinematics;
        let tension = self.applied_tension_n;
        (0..k.points_m.len()).map(move |j| PointForce {
            body: k.bodies[j],
            point_m: k.points_m[j],
            force_n: k.unit_point_force(j) * tension,
        })
    }
}

/// The force of a muscle at one point of its path (see [`MuscleActuator::point_forces`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointForce {
    /// The body the point is on.
    pub body: RigidBodyHandle,
    /// The point in the world, m.
    pub point_m: DVec3,
    /// The force on the body at the point, world frame, N.
    pub force_n: DVec3,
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
