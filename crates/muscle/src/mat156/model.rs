//! The MAT_156 model: force law (§A.3) and activation (§A.5) behind [`MuscleModel`].

use super::activation::ActivationFilter;
use super::params::Mat156Params;
use crate::curves::LinearCurve;
use crate::error::ModelError;
use crate::model::{
    Control, MuscleInput, MuscleModel, MuscleOutput, OutOfRange, ensure_finite, validate_input,
    validate_time_step,
};

const NAME: &str = "mat156";

const STATE_NAMES: &[&str] = &["excitation_filter_stage", "activation_filter_stage"];

const DIAGNOSTIC_NAMES: &[&str] = &[
    "stretch_ratio",
    "normalized_strain_rate",
    "active_force_length_multiplier",
    "force_velocity_multiplier",
    "passive_force_length_multiplier",
    "active_force_n",
    "passive_force_n",
];

/// A MAT_156 muscle (`ehtm_mat156.md` Part A).
///
/// ```
/// use muscle::mat156::{ActivationFilterParams, Mat156, Mat156Params};
/// use muscle::curves::LinearCurve;
/// use muscle::{Control, MuscleInput, MuscleModel};
///
/// let flat = |x0: f64, x1: f64, y: f64| LinearCurve::new(vec![x0, x1], vec![y, y]).unwrap();
/// let params = Mat156Params {
///     source: "example".into(),
///     optimal_length_along_tendon_m: 0.05,
///     peak_isometric_force_n: 20.0,
///     maximum_strain_rate_per_s: 3.0,
///     strain_rate_scale_factor: 1.0,
///     damping_n_s: 0.0,
///     rigid_tendon_length_m: 0.0,
///     initial_path_length_m: 0.05,
///     reference_time_step_s: 1e-4,
///     activation_filter: ActivationFilterParams {
///         excitation_time_constant_s: 0.04,
///         activation_rise_time_constant_s: 0.04,
///         activation_fall_time_constant_s: 0.08,
///     },
///     active_force_length: flat(0.2, 2.0, 1.0),
///     passive_force_length: flat(0.2, 2.0, 0.0),
///     force_velocity: flat(-1.0, 1.0, 1.0),
/// };
/// let mut muscle = Mat156::new(params);
/// let input = MuscleInput {
///     time_s: 0.0,
///     path_length_m: 0.05,
///     path_velocity_m_per_s: 0.0,
///     control: Control::Activation(0.5),
/// };
/// let out = muscle.initialize(&input).unwrap();
/// assert_eq!(out.force_n, Some(10.0)); // 20 N · 0.5 · 1 · 1
/// ```
#[derive(Debug, Clone)]
pub struct Mat156 {
    params: Mat156Params,
    filter: ActivationFilter,
    state: [f64; 2],
    diagnostics: [f64; 7],
    initialized: bool,
}

impl Mat156 {
    /// A muscle with these parameters, not yet initialised.
    pub fn new(params: Mat156Params) -> Self {
        Self {
            params,
            filter: ActivationFilter::default(),
            state: [0.0; 2],
            diagnostics: [f64::NAN; 7],
            initialized: false,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &Mat156Params {
        &self.params
    }

    fn evaluate(&mut self, input: &MuscleInput, dt_s: f64) -> Result<MuscleOutput, ModelError> {
        let p = &self.params;
        let activation = match input.control {
            Control::Excitation(u) => self.filter.update(&p.activation_filter, u, dt_s),
            Control::Activation(a) => a,
            Control::Force(_) => {
                return Err(ModelError::UnsupportedControl {
                    model: NAME,
                    control: input.control.kind_name(),
                });
            }
        };
        let l_ref = p.optimal_length_along_tendon_m;
        let stretch_ratio = (input.path_length_m - p.rigid_tendon_length_m) / l_ref;
        let strain_rate_per_s = input.path_velocity_m_per_s / l_ref;
        let normalized_strain_rate =
            strain_rate_per_s / (p.maximum_strain_rate_per_s * p.strain_rate_scale_factor);
        let svs = p.active_force_length.evaluate(stretch_ratio);
        let svr = p.force_velocity.evaluate(normalized_strain_rate);
        let ssp = p.passive_force_length.evaluate(stretch_ratio);
        let force_n = p.peak_isometric_force_n * (activation * svs * svr + ssp)
            + p.damping_n_s * strain_rate_per_s;
        let force_n = ensure_finite(NAME, "force_n", force_n, input.time_s)?;
        self.state = [self.filter.excitation_stage, self.filter.activation_stage];
        self.diagnostics = [
            stretch_ratio,
            normalized_strain_rate,
            svs,
            svr,
            ssp,
            p.peak_isometric_force_n * activation * svs * svr,
            p.peak_isometric_force_n * ssp,
        ];
        Ok(MuscleOutput {
            force_n: Some(force_n),
            activation,
        })
    }
}

impl MuscleModel for Mat156 {
    fn name(&self) -> &'static str {
        NAME
    }

    fn reference_time_step_s(&self) -> f64 {
        self.params.reference_time_step_s
    }

    /// Resets the filter to 0 and evaluates the force at `t_0` (the deck's first cycle, with a
    /// filter step of 0).
    ///
    /// The path must be longer than the rigid tendon (a fibre of positive length); a path
    /// that shortens below it later is reported by [`MuscleModel::out_of_range`].
    fn initialize(&mut self, input: &MuscleInput) -> Result<MuscleOutput, ModelError> {
        validate_input(NAME, input)?;
        if input.path_length_m <= self.params.rigid_tendon_length_m {
            return Err(ModelError::InvalidInput {
                model: NAME,
                quantity: "path_length_m",
                value: input.path_length_m,
                time_s: input.time_s,
                reason: "the path must be longer than the rigid tendon \
                         (rigid_tendon_length_m of the parameter file)",
            });
        }
        self.filter = ActivationFilter::default();
        self.initialized = true;
        self.evaluate(input, 0.0)
    }

    fn step(&mut self, input: &MuscleInput, dt_s: f64) -> Result<MuscleOutput, ModelError> {
        if !self.initialized {
            return Err(ModelError::NotInitialized { model: NAME });
        }
        validate_input(NAME, input)?;
        validate_time_step(NAME, input.time_s, dt_s)?;
        self.evaluate(input, dt_s)
    }

    fn state_names(&self) -> &'static [&'static str] {
        STATE_NAMES
    }

    fn state(&self) -> &[f64] {
        &self.state
    }

    fn diagnostic_names(&self) -> &'static [&'static str] {
        DIAGNOSTIC_NAMES
    }

    fn diagnostics(&self) -> &[f64] {
        &self.diagnostics
    }

    /// The stretch ratio λ against 0 (a rigid tendon longer than the path) and the active
    /// force-length table's abscissae, and the normalised strain rate against the
    /// force-velocity table's (`ehtm_mat156.md` §A.4: LS-DYNA extrapolates beyond them).
    fn out_of_range(&self) -> Option<OutOfRange> {
        let [stretch_ratio, strain_rate, ..] = self.diagnostics;
        let span = |curve: &LinearCurve| {
            let x = curve.x();
            (x[0], x[x.len() - 1])
        };
        let (short, long) = span(&self.params.active_force_length);
        let (slowest, fastest) = span(&self.params.force_velocity);
        if stretch_ratio < 0.0 {
            Some(OutOfRange::TendonLongerThanPath)
        } else if stretch_ratio < short {
            Some(OutOfRange::FibreShorterThanActiveCurve)
        } else if stretch_ratio > long {
            Some(OutOfRange::FibreLongerThanActiveCurve)
        } else if !(slowest..=fastest).contains(&strain_rate) {
            Some(OutOfRange::StrainRateOutsideForceVelocityCurve)
        } else {
            None
        }
    }
}
