//! The VEXAT model behind [`MuscleModel`]: the LS-DYNA call sequence of `vexat.md` §5.1 and
//! §6.3 (two initialisation calls, then dynamics calls) and the forward-Euler update of §4.12.

use super::derived::VexatConstants;
use super::diagnostics::{DIAGNOSTIC_COUNT, DIAGNOSTIC_NAMES, Diagnostics, diagnostic_index};
use super::dynamics::{Derivatives, States, control_signals, evaluate};
use super::init::{InitializationRules, RememberedCandidates, initial_states};
use super::params::VexatParams;
use crate::error::{ModelError, ParamError};
use crate::model::{
    MuscleInput, MuscleModel, MuscleOutput, OutOfRange, ensure_finite, validate_input,
    validate_time_step,
};

/// Where the filament overlap length `laN` is among the diagnostics.
const OVERLAP_LENGTH: usize = diagnostic_index("overlap_length_norm");
use crate::params::ParameterFile;
use crate::registry::Initialization;

const NAME: &str = "vexat";

/// Names of the five states (`vexat.md` §1.2), in the order of [`MuscleModel::state`]: `a`,
/// `lceATN` (in lceOpt), `l1HN` (in lceOpt), `lsHN` (in lceOpt), `vsHNN` (in lceOpt·vceMax).
pub const STATE_NAMES: &[&str] = &[
    "activation_state",
    "ce_length_along_tendon_norm",
    "half_proximal_titin_length_norm",
    "half_crossbridge_attachment_position_norm",
    "half_crossbridge_attachment_velocity_nn",
];

/// Where a muscle is in the LS-DYNA call sequence (§6.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Not initialised.
    New,
    /// After the first initialisation (`t_0`, dt = 0): the next call initialises again.
    FirstInitialization,
    /// After the second initialisation: every further call is a dynamics call.
    Running,
}

/// A VEXAT muscle (`vexat.md`): viscoelastic cross-bridges, two-segment titin with an active
/// PEVK–actin bond, viscoelastic tendon and fixed-height pennation.
///
/// Stepping follows LS-DYNA (§6.3): [`MuscleModel::initialize`] is the initialisation call at
/// `t_0` (dt = 0, so the path velocity is taken as 0); the first [`MuscleModel::step`] is the
/// second initialisation call (with its inputs: `a := e` and the CE states re-solved); neither
/// returns a force. Every later step first advances the states by one forward-Euler step with
/// the derivatives of the previous call, then evaluates §4 at the new time.
///
/// [`Control::Activation`](crate::Control::Activation) is the benchmark's `ctrlType = 1`
/// (activation prescribed); [`Control::Excitation`](crate::Control::Excitation) is
/// `ctrlType = 0` (activation dynamics of §4.9).
///
/// ```
/// use muscle::registry::Initialization;
/// use muscle::vexat::{Vexat, VexatParams};
/// use muscle::{Control, MuscleInput, MuscleModel};
///
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/catsoleus/hl2002.toml");
/// let params = VexatParams::load(file)?;
/// let dt = params.reference_time_step_s;
/// let input = |k: usize| MuscleInput {
///     time_s: k as f64 * dt,
///     path_length_m: params.initial_path_length_m,
///     path_velocity_m_per_s: 0.0,
///     control: Control::Activation(0.0),
/// };
/// let mut muscle = Vexat::new(params.clone(), Initialization::AsCompiled)?;
/// assert_eq!(muscle.initialize(&input(0))?.force_n, None);
/// assert_eq!(muscle.step(&input(1), dt)?.force_n, None);
/// let force = muscle.step(&input(2), dt)?.force_n.unwrap();
/// assert!((force - 0.5353607023977779).abs() < 1e-12); // vexat.md §8.4, TV2 k = 2
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Vexat {
    params: VexatParams,
    constants: VexatConstants,
    initialization: Initialization,
    rules: InitializationRules,
    remembered: RememberedCandidates,
    phase: Phase,
    states: States,
    state: [f64; 5],
    derivatives: Derivatives,
    diagnostics: [f64; DIAGNOSTIC_COUNT],
}

impl Vexat {
    /// A muscle with these parameters and start-up behaviour, not yet initialised.
    ///
    /// Fails only if the titin curves cannot be interpolated at the parameters' Q.
    pub fn new(params: VexatParams, initialization: Initialization) -> Result<Self, ParamError> {
        let constants = VexatConstants::new(&params)?;
        let rules = InitializationRules::new(initialization, &constants);
        Ok(Self {
            params,
            constants,
            initialization,
            rules,
            remembered: RememberedCandidates::default(),
            phase: Phase::New,
            states: States::default(),
            state: [f64::NAN; 5],
            derivatives: Derivatives::default(),
            diagnostics: [f64::NAN; DIAGNOSTIC_COUNT],
        })
    }

    /// The muscle of the `[vexat]` table of `file`.
    pub fn from_file(
        file: &ParameterFile,
        initialization: Initialization,
    ) -> Result<Self, ParamError> {
        Self::new(VexatParams::from_file(file)?, initialization)
    }

    /// The parameters.
    pub fn params(&self) -> &VexatParams {
        &self.params
    }

    /// The constants derived from the parameters (§2.3).
    pub fn constants(&self) -> &VexatConstants {
        &self.constants
    }

    /// The start-up behaviour this muscle was built with.
    pub fn initialization(&self) -> Initialization {
        self.initialization
    }

    /// An initialisation call (§5.1) with path velocity `vp`: control signals, `a := e`, the
    /// CE states solved, the stored derivatives zeroed; no force.
    fn initialize_states(
        &mut self,
        input: &MuscleInput,
        vp: f64,
    ) -> Result<MuscleOutput, ModelError> {
        let (e, _) = control_signals(
            &self.params,
            input.time_s,
            input.control,
            self.states.activation,
        );
        let lp = input.path_length_m;
        let states = initial_states(
            &self.params,
            &self.constants,
            &self.rules,
            &mut self.remembered,
            lp,
            vp,
            e,
        );
        let state = states.to_array();
        for (name, value) in STATE_NAMES.iter().zip(state) {
            ensure_finite(NAME, name, value, input.time_s)?;
        }
        self.states = states;
        self.state = state;
        self.derivatives = Derivatives::default();
        let mut diagnostics = Diagnostics::NOT_COMPUTED;
        diagnostics.path_length_m = lp;
        diagnostics.path_velocity_m_per_s = vp;
        diagnostics.excitation = e;
        diagnostics.activation = e;
        diagnostics.ce_length_along_tendon_norm = self.states.ce_length_along_tendon_norm;
        diagnostics.half_proximal_titin_length_norm = self.states.half_proximal_titin_length_norm;
        diagnostics.half_crossbridge_attachment_position_norm =
            self.states.half_crossbridge_attachment_position_norm;
        diagnostics.half_crossbridge_attachment_velocity_nn =
            self.states.half_crossbridge_attachment_velocity_nn;
        diagnostics.activation_rate_per_s = 0.0;
        diagnostics.ce_velocity_along_tendon_norm_per_s = 0.0;
        diagnostics.half_proximal_titin_velocity_norm_per_s = 0.0;
        diagnostics.half_crossbridge_attachment_velocity_norm_per_s = 0.0;
        diagnostics.half_crossbridge_attachment_acceleration_nn_per_s = 0.0;
        diagnostics.write_to(&mut self.diagnostics);
        Ok(MuscleOutput {
            force_n: None,
            activation: e,
        })
    }

    /// A dynamics call (§4) after advancing the states by `dt_s` (§4.12).
    fn dynamics_step(
        &mut self,
        input: &MuscleInput,
        dt_s: f64,
    ) -> Result<MuscleOutput, ModelError> {
        let p = &self.params;
        let mut states =
            self.states
                .advanced(&self.derivatives, dt_s, p.max_contraction_velocity_per_s);
        let out = evaluate(p, &self.constants, &mut states, input);
        let force_n = ensure_finite(NAME, "force_n", out.force_n, input.time_s)?;
        let state = states.to_array();
        for (name, value) in STATE_NAMES.iter().zip(state) {
            ensure_finite(NAME, name, value, input.time_s)?;
        }
        self.states = states;
        self.state = state;
        self.derivatives = out.derivatives;
        out.diagnostics.write_to(&mut self.diagnostics);
        Ok(MuscleOutput {
            force_n: Some(force_n),
            activation: states.activation,
        })
    }
}

impl MuscleModel for Vexat {
    fn name(&self) -> &'static str {
        NAME
    }

    fn reference_time_step_s(&self) -> f64 {
        self.params.reference_time_step_s
    }

    /// The first initialisation call (§6.3 k = 0): dt = 0, so the path velocity is 0 whatever
    /// the input says; up to `ctrlOnTime` the default excitation is used. No force.
    fn initialize(&mut self, input: &MuscleInput) -> Result<MuscleOutput, ModelError> {
        validate_input(NAME, input)?;
        let output = self.initialize_states(input, 0.0)?;
        self.phase = Phase::FirstInitialization;
        Ok(output)
    }

    /// The second initialisation call on the first step after [`MuscleModel::initialize`]
    /// (no force), a dynamics call on every later one.
    fn step(&mut self, input: &MuscleInput, dt_s: f64) -> Result<MuscleOutput, ModelError> {
        if self.phase == Phase::New {
            return Err(ModelError::NotInitialized { model: NAME });
        }
        validate_input(NAME, input)?;
        validate_time_step(NAME, input.time_s, dt_s)?;
        if self.phase == Phase::FirstInitialization {
            let output = self.initialize_states(input, input.path_velocity_m_per_s)?;
            self.phase = Phase::Running;
            Ok(output)
        } else {
            self.dynamics_step(input, dt_s)
        }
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

    /// The argument of the active force-length curve, `laNXeAdj = laN + 2/kXOptIsoNN` (§4.4),
    /// against the curve's domain (beyond it the Bézier curve is extrapolated linearly, §3.2).
    /// The initialisation calls compute no force and report nothing (their `laN` is NaN).
    fn out_of_range(&self) -> Option<OutOfRange> {
        let overlap = self.diagnostics[OVERLAP_LENGTH] + 2.0 / self.params.crossbridge_stiffness_nn;
        let [short, long] = self.params.curves.active_force_length.domain();
        if overlap < short {
            Some(OutOfRange::FibreShorterThanActiveCurve)
        } else if overlap > long {
            Some(OutOfRange::FibreLongerThanActiveCurve)
        } else {
            None
        }
    }
}
