//! The interface all muscle models share.
//!
//! A model sees a muscle–tendon path only through its length and lengthening velocity, plus a
//! control signal; it returns the tension along the path. It knows nothing of bodies or
//! geometry, so the same model runs under the reference stepping of [`crate::stepping`] (what
//! `musclebench simulate` does) and inside a rigid-body simulation.
//!
//! # Calling sequence
//!
//! 1. [`MuscleModel::initialize`] once, with the inputs at the first time `t_0` (velocity 0).
//! 2. [`MuscleModel::step`] for every following time `t_n = t_{n−1} + dt`, with the inputs at
//!    `t_n`.
//!
//! Each call returns the model's output at the time of its inputs. Where a model's start-up
//! computes no force (VEXAT's two initialisation calls, `vexat.md` §5.1 and §6.3) the output's
//! [`MuscleOutput::force_n`] is `None`.
//!
//! # Reference stepping
//!
//! The three original implementations advance their states by one explicit Euler step per
//! solver cycle, the force of a cycle computed from the state entering it. Models implement this
//! as: on `step(input_n, dt)`, first move the mechanical states from `t_{n−1}` to `t_n` with the
//! derivatives evaluated at `t_{n−1}` (`s_n = s_{n−1} + dt·ṡ_{n−1}`), then evaluate the model at
//! `t_n`. With a fixed `dt` this is the same arithmetic as "force, then update" and it gives the
//! same numbers to the last bit; it has the advantage that after any call [`MuscleModel::state`]
//! holds exactly the states that produced the returned force. States that the original updates
//! *before* computing the force (the activation of MAT_156 and the EHTM, `ehtm_mat156.md` §A.5
//! and §B.8) are advanced with the input at `t_n`, as there.

use crate::error::ModelError;

/// The control signal of a muscle at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// The activation itself, in `[0, 1]`: the model's activation dynamics are bypassed.
    Activation(f64),
    /// The neural excitation, in `[0, 1]`: it passes through the model's activation dynamics.
    Excitation(f64),
    /// The force of the path itself, N (finite): the model returns it as its output and
    /// integrates its states passively (VEXAT's `ctrlType = 2`, `vexat.md` §1.3). Models
    /// without force control return [`ModelError::UnsupportedControl`].
    Force(f64),
}

impl Control {
    /// The signal's value, whichever kind it is (N for a force).
    pub fn value(self) -> f64 {
        match self {
            Self::Activation(v) | Self::Excitation(v) | Self::Force(v) => v,
        }
    }

    /// The kind's name, for messages: `activation`, `excitation` or `force`.
    pub fn kind_name(self) -> &'static str {
        match self {
            Self::Activation(_) => "activation",
            Self::Excitation(_) => "excitation",
            Self::Force(_) => "force",
        }
    }
}

/// The inputs of one model evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleInput {
    /// Time, s. Some models switch on it (VEXAT uses its default excitation up to its control
    /// onset time).
    pub time_s: f64,
    /// Length of the musculotendon path, m (must be finite and positive).
    pub path_length_m: f64,
    /// Lengthening velocity of the path, m/s (positive when the path lengthens). In the
    /// reference stepping it is the backward difference `(L_n − L_{n−1})/dt`, and 0 at `t_0`.
    pub path_velocity_m_per_s: f64,
    /// The control signal.
    pub control: Control,
}

/// What a model returns for one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleOutput {
    /// Tension along the path, N (positive pulls the path's ends together). `None` when the
    /// model's start-up computes no force at this call.
    pub force_n: Option<f64>,
    /// The activation the model used at this time, in `[0, 1]` (MAT_156 and VEXAT) or
    /// `[q0, 1 + q0]` (the EHTM's activation does not saturate at 1, `ehtm_mat156.md` §B.10).
    pub activation: f64,
}

/// A way in which a model's last evaluation lay outside the range its equations are documented
/// for (see [`MuscleModel::out_of_range`]). The force is still what the model's equations give
/// there (curves extrapolated as the original implementations extrapolate them); the point is
/// that the user is told.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OutOfRange {
    /// The fibre (CE) length lies below the active force-length curve's tabulated domain.
    FibreShorterThanActiveCurve,
    /// The fibre (CE) length lies above the active force-length curve's tabulated domain.
    FibreLongerThanActiveCurve,
    /// The fibre's strain rate lies outside the force-velocity curve's tabulated domain.
    StrainRateOutsideForceVelocityCurve,
    /// A rigid tendon longer than the path: the fibre length would be negative.
    TendonLongerThanPath,
    /// The path is shorter than the contractile element: the tendon is inverted (taken as
    /// slack).
    PathShorterThanFibre,
    /// The tension along the path is negative: the muscle pushes.
    NegativeTension,
}

impl OutOfRange {
    /// Every kind, in the order of the enum.
    pub const ALL: [Self; 6] = [
        Self::FibreShorterThanActiveCurve,
        Self::FibreLongerThanActiveCurve,
        Self::StrainRateOutsideForceVelocityCurve,
        Self::TendonLongerThanPath,
        Self::PathShorterThanFibre,
        Self::NegativeTension,
    ];

    /// Short snake-case name, for files and keys (`fibre_shorter_than_active_curve`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Self::FibreShorterThanActiveCurve => "fibre_shorter_than_active_curve",
            Self::FibreLongerThanActiveCurve => "fibre_longer_than_active_curve",
            Self::StrainRateOutsideForceVelocityCurve => "strain_rate_outside_force_velocity_curve",
            Self::TendonLongerThanPath => "tendon_longer_than_path",
            Self::PathShorterThanFibre => "path_shorter_than_fibre",
            Self::NegativeTension => "negative_tension",
        }
    }

    /// What it means, in words.
    pub fn description(self) -> &'static str {
        match self {
            Self::FibreShorterThanActiveCurve => {
                "fibre length below the active force-length curve's domain"
            }
            Self::FibreLongerThanActiveCurve => {
                "fibre length above the active force-length curve's domain"
            }
            Self::StrainRateOutsideForceVelocityCurve => {
                "strain rate outside the force-velocity curve's domain"
            }
            Self::TendonLongerThanPath => "rigid tendon longer than the path",
            Self::PathShorterThanFibre => "path shorter than the contractile element",
            Self::NegativeTension => "negative tension (the muscle pushes)",
        }
    }
}

impl std::fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.description())
    }
}

/// A muscle model: a path length, a lengthening velocity and a control in, a tension out.
///
/// The trait is object safe, so a scene can hold `Box<dyn MuscleModel>` of any mix of models. A
/// new model plugs in by implementing it; nothing else in the workspace needs to change.
pub trait MuscleModel: Send {
    /// Short lower-case name of the model (`mat156`, `ehtm`, `vexat`), used in file names,
    /// column headers and error messages.
    fn name(&self) -> &'static str;

    /// The time step of the model's reference stepping, s: the step of the original solver
    /// runs that the model reproduces (`1e-4` s for MAT_156, `5e-5` s for the EHTM and VEXAT).
    fn reference_time_step_s(&self) -> f64;

    /// Starts (or restarts) the model from the inputs at the first time `t_0`, and returns its
    /// output there.
    fn initialize(&mut self, input: &MuscleInput) -> Result<MuscleOutput, ModelError>;

    /// Advances the model by `dt_s` to the time of `input` and returns its output there.
    fn step(&mut self, input: &MuscleInput, dt_s: f64) -> Result<MuscleOutput, ModelError>;

    /// Names of the states, spelled out with their units (e.g. `contractile_element_length_m`),
    /// in the order of [`MuscleModel::state`].
    fn state_names(&self) -> &'static [&'static str];

    /// The states at the time of the last call: the values the returned force was computed from.
    fn state(&self) -> &[f64];

    /// Names of the model's diagnostic quantities, with units, in the order of
    /// [`MuscleModel::diagnostics`].
    fn diagnostic_names(&self) -> &'static [&'static str];

    /// Internal quantities of the last evaluation (element forces, normalised lengths, ...), for
    /// logging. Values are NaN where the last call did not compute them.
    fn diagnostics(&self) -> &[f64];

    /// Whether the last evaluation lay outside the range the model's equations are documented
    /// for, and how (the first applicable kind if several). Called after every step by the
    /// muscle set, so it must be cheap. A negative returned force is caught by the caller
    /// whatever this says. The default reports nothing: a model without a documented range.
    fn out_of_range(&self) -> Option<OutOfRange> {
        None
    }
}

/// Checks the part of an input every model needs: finite time, finite positive path length,
/// finite velocity, and an activation or excitation in `[0, 1]` or a finite force.
pub fn validate_input(model: &'static str, input: &MuscleInput) -> Result<(), ModelError> {
    let invalid = |quantity, value, reason| ModelError::InvalidInput {
        model,
        quantity,
        value,
        time_s: input.time_s,
        reason,
    };
    if !input.time_s.is_finite() {
        return Err(invalid("time_s", input.time_s, "not finite"));
    }
    if !input.path_length_m.is_finite() || input.path_length_m <= 0.0 {
        return Err(invalid(
            "path_length_m",
            input.path_length_m,
            "must be finite and positive",
        ));
    }
    if !input.path_velocity_m_per_s.is_finite() {
        return Err(invalid(
            "path_velocity_m_per_s",
            input.path_velocity_m_per_s,
            "not finite",
        ));
    }
    match input.control {
        Control::Activation(u) | Control::Excitation(u) if !(0.0..=1.0).contains(&u) => {
            Err(invalid("control", u, "must lie in [0, 1]"))
        }
        Control::Force(f) if !f.is_finite() => Err(invalid("control", f, "not finite")),
        _ => Ok(()),
    }
}

/// Checks a time step: finite and positive.
pub fn validate_time_step(model: &'static str, time_s: f64, dt_s: f64) -> Result<(), ModelError> {
    if dt_s.is_finite() && dt_s > 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidInput {
            model,
            quantity: "dt_s",
            value: dt_s,
            time_s,
            reason: "the time step must be finite and positive",
        })
    }
}

/// Returns `value` if it is finite, else a [`ModelError::NonFinite`] naming `quantity`.
#[inline]
pub fn ensure_finite(
    model: &'static str,
    quantity: &'static str,
    value: f64,
    time_s: f64,
) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NonFinite {
            model,
            quantity,
            value,
            time_s,
        })
    }
}
