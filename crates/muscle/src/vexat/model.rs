//! The VEXAT model behind [`MuscleModel`]: the LS-DYNA call sequence of `vexat.md` §5.1 and
//! §6.3 (two initialisation calls, then dynamics calls) and the forward-Euler update of §4.12.

use super::derived::VexatConstants;
use super::diagnostics::{DIAGNOSTIC_COUNT, DIAGNOSTIC_NAMES, Diagnostics, diagnostic_index};
use super::dynamics::{Derivatives, States, control_signals, evaluate};
use super::init::{InitializationRules, RememberedCandidates, initial_states};
use super::params::VexatParams;
use super::reflex::{DelayRingBuffer, ReflexSettings, reflex_excitation};
use crate::error::{ModelError, ParamError};
use crate::model::{
    Control, MuscleInput, MuscleModel, MuscleOutput, OutOfRange, ensure_finite, validate_input,
    validate_time_step,
};
use crate::params::ParameterFile;
use crate::registry::Initialization;

/// Where the filament overlap length `laN` is among the diagnostics.
const OVERLAP_LENGTH: usize = diagnostic_index("overlap_length_norm");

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

/// The last cycle (solver call, counted from 0 at [`MuscleModel::initialize`]) at which the
/// reflex's default excitation is used whatever the length (`vexat.md` §7.13: `ncycle ≤ 2`).
const REFLEX_LAST_DEFAULT_CYCLE: u64 = 2;

/// The last cycle at which a dynamics call refreshes the reflex's reference length
/// (`vexat.md` §4.12: not when `ctrlType = 3` and the cycle number is > 3).
const REFLEX_LAST_REFERENCE_CYCLE: u64 = 3;

/// An initialisation call of the reflex is skipped when the path length lies between these
/// multiples of the stored one (`vexat.md` §5.1 item 1: within ±5 %).
const REFLEX_RESTART_RANGE: (f64, f64) = (0.95, 1.05);

/// The state of the reflex controller of `ctrlType = 3` (`vexat.md` §7.13).
#[derive(Debug, Clone)]
struct Reflex {
    settings: ReflexSettings,
    /// The `(t, lceATN)` samples (history variables 50–55, 150…).
    buffer: DelayRingBuffer,
    /// `lceATN` of `ctrlDelay` ago, in lceOpt (history variable 60; 0 until first read).
    delayed_ce_length_norm: f64,
    /// `ref`, the reference `lceATN` (history variable 42).
    reference_ce_length_norm: f64,
    /// `e` of the previous call (history variable 4), for the latch.
    previous_excitation: f64,
    /// `lp` of the last initialisation (history variable 2; 0 before any), m.
    stored_path_length_m: f64,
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
/// # Control types
///
/// * [`Control::Activation`] is the benchmark's `ctrlType = 1` (activation prescribed);
/// * [`Control::Excitation`] is `ctrlType = 0` (activation dynamics of §4.9);
/// * [`Control::Force`] is `ctrlType = 2`: the output is the given force (0 up to
///   `ctrlOnTime`), the states are integrated passively with `e = a = 0` (§1.3, §7.14);
/// * [`Vexat::with_reflex`] makes the muscle its own controller, `ctrlType = 3` (§7.13): the
///   control of the inputs is then ignored.
///
/// # The reflex
///
/// "Cycle" counts the calls since [`MuscleModel::initialize`] (cycle 0; the first step is
/// cycle 1, the second initialisation call; cycle 2 is the first dynamics call), LS-DYNA's
/// `ncycle` of §6.3. With the reflex, each call:
///
/// 1. up to `ctrlOnTime` uses `e = a = exDefault` and takes the current `lceATN` as the
///    reference length `ref` (§4.1, §7.13);
/// 2. at cycles 0–2 (or with dt = 0) uses `e = a = exDefault` (§7.13);
/// 3. later, with `ctrlDelay > 0`, offers the current `lceATN` to the ring buffer
///    ([`DelayRingBuffer`]) and, once `t > ctrlDelay`, reads the `lceATN` of `t − ctrlDelay`;
///    the excitation is [`reflex_excitation`] of that delayed length (of the current one when
///    `ctrlDelay = 0`), the activation the state integrated by §4.9.
///
/// An initialisation call sets `ref` to the solved `lceATN` and stores the path length; a
/// later initialisation call whose path length is within ±5 % of the stored one is skipped,
/// states untouched (§5.1 item 1: a restart; in the call sequence of §6.3 this skips the
/// second initialisation, so the muscle starts from the solution of the first, at
/// `exDefault`). Dynamics calls up to cycle 3 set `ref` to the call's `lceATN` (§4.12), so
/// `ref` is the CE length at the start. [`MuscleModel::initialize`] empties the ring buffer
/// and restarts the cycle count (the time of the inputs starts again); the stored path length
/// is kept, like the remembered candidates of §5.8.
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
    /// Calls since [`MuscleModel::initialize`] (LS-DYNA's `ncycle`).
    cycle: u64,
    reflex: Option<Reflex>,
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
            cycle: 0,
            reflex: None,
        })
    }

    /// The same muscle controlled by its own delayed stretch reflex (`ctrlType = 3`,
    /// `vexat.md` §7.13; see the type's docs). `settings.default_excitation` becomes the
    /// muscle's `exDefault` everywhere (§4.1 uses the one card value `cm(2)` before
    /// `ctrlOnTime` too), so [`Vexat::params`] reports it. Allocates the ring buffer.
    ///
    /// Fails if a setting is out of range ([`ReflexSettings::validate`]).
    pub fn with_reflex(mut self, settings: ReflexSettings) -> Result<Self, ParamError> {
        settings.validate(&self.params)?;
        self.params.default_excitation = settings.default_excitation;
        self.reflex = Some(Reflex {
            settings,
            buffer: DelayRingBuffer::new(settings.reflex_delay_s),
            delayed_ce_length_norm: 0.0,
            reference_ce_length_norm: 0.0,
            previous_excitation: 0.0,
            stored_path_length_m: 0.0,
        });
        Ok(self)
    }

    /// The reflex settings, if the muscle runs its own reflex ([`Vexat::with_reflex`]).
    pub fn reflex_settings(&self) -> Option<&ReflexSettings> {
        self.reflex.as_ref().map(|r| &r.settings)
    }

    /// The reflex's reference length `ref` (`lceATN`, in lceOpt) after the last call.
    pub fn reflex_reference_length_norm(&self) -> Option<f64> {
        self.reflex.as_ref().map(|r| r.reference_ce_length_norm)
    }

    /// The delayed `lceATN` (in lceOpt) the reflex read last (0 before its first read).
    pub fn reflex_delayed_length_norm(&self) -> Option<f64> {
        self.reflex.as_ref().map(|r| r.delayed_ce_length_norm)
    }

    /// The reflex's ring buffer.
    pub fn reflex_ring_buffer(&self) -> Option<&DelayRingBuffer> {
        self.reflex.as_ref().map(|r| &r.buffer)
    }

    /// The control a call uses: the input's, or the reflex's (§4.1, §7.13) with the
    /// reference refresh up to `ctrlOnTime`. `dt_s` is 0 for [`MuscleModel::initialize`];
    /// `current` is `lceATN` as the call finds it (history variable 6), in lceOpt.
    fn call_control(
        &mut self,
        input: &MuscleInput,
        dt_s: f64,
        current: f64,
    ) -> Result<Control, ModelError> {
        let Some(reflex) = self.reflex.as_mut() else {
            return Ok(input.control);
        };
        let t = input.time_s;
        let default = reflex.settings.default_excitation;
        if t <= self.params.control_onset_time_s {
            reflex.reference_ce_length_norm = current;
            return Ok(Control::Activation(default));
        }
        if dt_s == 0.0 || self.cycle <= REFLEX_LAST_DEFAULT_CYCLE {
            return Ok(Control::Activation(default));
        }
        let delay = reflex.settings.reflex_delay_s;
        let seen = if delay > 0.0 {
            reflex.buffer.record(t, current);
            if t > delay {
                reflex.delayed_ce_length_norm =
                    reflex
                        .buffer
                        .delayed_value(t)
                        .ok_or(ModelError::InvalidInput {
                            model: NAME,
                            quantity: "time_s",
                            value: t,
                            time_s: t,
                            reason: "the reflex ring buffer holds no interval around \
                                     t − ctrlDelay (time must increase from call to call)",
                        })?;
            }
            if t >= delay {
                reflex.delayed_ce_length_norm
            } else {
                current
            }
        } else {
            current
        };
        Ok(Control::Excitation(reflex_excitation(
            &reflex.settings,
            t,
            seen,
            reflex.reference_ce_length_norm,
            reflex.previous_excitation,
        )))
    }

    /// Remembers the excitation of this call for the reflex's latch.
    fn note_excitation(&mut self, excitation: f64) {
        if let Some(reflex) = self.reflex.as_mut() {
            reflex.previous_excitation = excitation;
        }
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
    /// CE states solved, the stored derivatives zeroed; no force. With the reflex, skipped
    /// (only the control written) when `lp` is within ±5 % of the stored path length.
    fn initialize_states(
        &mut self,
        input: &MuscleInput,
        vp: f64,
        dt_s: f64,
    ) -> Result<MuscleOutput, ModelError> {
        let control = self.call_control(input, dt_s, self.states.ce_length_along_tendon_norm)?;
        let (e, a) = control_signals(&self.params, input.time_s, control, self.states.activation);
        self.note_excitation(e);
        let lp = input.path_length_m;
        if let Some(reflex) = self.reflex.as_mut() {
            let stored = reflex.stored_path_length_m;
            let (low, high) = REFLEX_RESTART_RANGE;
            if lp >= low * stored && lp <= high * stored {
                // §5.1 item 1: a restart; only the control signals were written (§4.1).
                self.states.activation = a;
                self.state = self.states.to_array();
                return Ok(MuscleOutput {
                    force_n: None,
                    activation: a,
                });
            }
            reflex.stored_path_length_m = lp;
        }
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
        if let Some(reflex) = self.reflex.as_mut() {
            reflex.reference_ce_length_norm = states.ce_length_along_tendon_norm;
        }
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
        let mut states = self.states.advanced(
            &self.derivatives,
            dt_s,
            self.params.max_contraction_velocity_per_s,
        );
        let control = self.call_control(input, dt_s, states.ce_length_along_tendon_norm)?;
        let call_input = MuscleInput { control, ..*input };
        let out = evaluate(&self.params, &self.constants, &mut states, &call_input);
        self.note_excitation(out.diagnostics.excitation);
        if let Some(reflex) = self.reflex.as_mut()
            && self.cycle <= REFLEX_LAST_REFERENCE_CYCLE
        {
            reflex.reference_ce_length_norm = states.ce_length_along_tendon_norm;
        }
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
        self.cycle = 0;
        if let Some(reflex) = self.reflex.as_mut() {
            reflex.buffer.clear();
            reflex.delayed_ce_length_norm = 0.0;
        }
        let output = self.initialize_states(input, 0.0, 0.0)?;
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
        self.cycle = self.cycle.saturating_add(1);
        if self.phase == Phase::FirstInitialization {
            let output = self.initialize_states(input, input.path_velocity_m_per_s, dt_s)?;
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
