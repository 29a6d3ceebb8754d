//! Muscle control modes: `off`, `relaxed`, `braced` and `reflex`, one law for all three
//! models; and `umat43-reflex`, VEXAT's own reflex controller (not in the default set).
//!
//! Every mode computes an excitation `u` per muscle; one first-order activation dynamics,
//! the same for every model, turns it into the activation `a` that every model receives as
//! its control (`Control::Activation`, the benchmark's way of driving the three models with the
//! same signal, `human_muscle_params.md` §4):
//!
//! `da/dt = (u − a)/τ`, `τ = τ_act` while `u > a`, else `τ_deact`, integrated exactly over
//! each rigid step (`a ← u + (a − u)·exp(−Δt/τ)`).
//!
//! * `off`: `u = 0`, `a = 0`: passive forces only.
//! * `relaxed`: `u = relaxed_excitation` in every muscle, from the start (`a(0) = u`).
//! * `braced`: `u` = the region's level (neck, trunk, limbs), from the start (`a(0) = u`): the
//!   muscles are pre-activated before the event.
//! * with `hold_posture` (the default), the relaxed and braced levels are the mode's levels
//!   adjusted per muscle so that the muscles hold the initial posture against gravity
//!   ([`crate::posture`]): constant in time, and as close to the stated levels as the balance
//!   allows; braced and seated, the antagonists of pushing into the seat (the obliques, the hip
//!   flexors) aim at the relaxed level, so the braced occupant presses into the seat.
//! * `reflex`: relaxed, plus a stretch reflex: `u = relaxed + gain·max(0, v(t − latency) −
//!   threshold)`, clamped to [0, 1], where `v` is the muscle's lengthening velocity in optimal
//!   fibre lengths per second. `v` is the path (musculotendon) velocity divided by the optimal
//!   fibre length: the rigid-tendon estimate of the fibre velocity, the same input for every
//!   model whatever its tendon (the models' own fibre velocities differ, which would make the
//!   reflex depend on the model under test).
//! * `umat43-reflex` (VEXAT only, [`ControlMode::applies_to`]): each muscle's VEXAT model runs
//!   the delayed stretch reflex of its LS-DYNA original (`ctrlType = 3`, `vexat.md` §7.13,
//!   [`muscle::vexat::Vexat::with_reflex`]): excitation 1 once the fibre (`lceATN`) of
//!   `ctlDelay` ago is longer than `(1 + ctlThrsh)` times its length at the start, held until
//!   it is back below that length, else the relaxed level; the model's own activation
//!   dynamics (§4.9) integrate it, and the control handed over here is ignored. `ctlDelay`
//!   and `ctlThrsh` are the card values of the muscle's parameter file; the relaxed level is
//!   the muscle's level in `relaxed` (this controller keeps it as the muscle's constant
//!   level, so the posture adjustment is that of `relaxed`).

use std::collections::VecDeque;

use muscle::ModelId;
use serde::{Deserialize, Serialize};

use crate::muscles::Region;

/// The control mode of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlMode {
    /// Zero activation: passive forces only.
    Off,
    /// A low constant excitation.
    Relaxed,
    /// Pre-activation of the neck, trunk and limb muscles.
    Braced,
    /// Relaxed, with a stretch reflex.
    Reflex,
    /// VEXAT's own delayed stretch reflex (`umat43`'s `ctrlType = 3`), from the relaxed levels.
    Umat43Reflex,
}

impl ControlMode {
    /// The modes of the default batch, in the order of the reports.
    pub const ALL: [ControlMode; 4] = [Self::Off, Self::Relaxed, Self::Braced, Self::Reflex];

    /// The modes run only when asked for, after [`ControlMode::ALL`] in the reports.
    pub const EXTRA: [ControlMode; 1] = [Self::Umat43Reflex];

    /// The mode's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Off => "off",
            Self::Relaxed => "relaxed",
            Self::Braced => "braced",
            Self::Reflex => "reflex",
            Self::Umat43Reflex => "umat43-reflex",
        }
    }

    /// The mode called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .chain(Self::EXTRA)
            .find(|m| m.name() == name)
    }

    /// Whether the mode can drive `model`: `umat43-reflex` only VEXAT, the others every model.
    pub fn applies_to(self, model: ModelId) -> bool {
        self != Self::Umat43Reflex || model == ModelId::VEXAT
    }
}

impl std::fmt::Display for ControlMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The levels and constants of the control modes (see the module docs; the defaults and their
/// sources are listed in the README).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControlSettings {
    /// Excitation of every muscle when relaxed (and the reflex's baseline).
    pub relaxed_excitation: f64,
    /// Braced excitation of the neck muscles.
    pub braced_neck_excitation: f64,
    /// Braced excitation of the trunk muscles.
    pub braced_trunk_excitation: f64,
    /// Braced excitation of the arm and leg muscles.
    pub braced_limb_excitation: f64,
    /// Delay from stretch to excitation, s.
    pub reflex_latency_s: f64,
    /// Lengthening velocity above which the reflex acts, optimal fibre lengths per second.
    pub reflex_threshold_lo_per_s: f64,
    /// Excitation per unit lengthening velocity above the threshold, per (l_opt/s).
    pub reflex_gain_per_lo_per_s: f64,
    /// Activation time constant, s.
    pub activation_time_constant_s: f64,
    /// Deactivation time constant, s.
    pub deactivation_time_constant_s: f64,
    /// Adjust the relaxed and braced levels per muscle so that they hold the initial posture
    /// ([`crate::posture`]).
    pub hold_posture: bool,
}

impl Default for ControlSettings {
    fn default() -> Self {
        Self {
            relaxed_excitation: 0.02,
            braced_neck_excitation: 0.3,
            braced_trunk_excitation: 0.2,
            braced_limb_excitation: 0.3,
            reflex_latency_s: 0.03,
            reflex_threshold_lo_per_s: 1.0,
            reflex_gain_per_lo_per_s: 1.0,
            activation_time_constant_s: 0.01,
            deactivation_time_constant_s: 0.04,
            hold_posture: true,
        }
    }
}

impl ControlSettings {
    /// Checks every value: excitations in [0, 1], the reflex latency in
    /// [0, [`MAX_REFLEX_LATENCY_S`]], the threshold and the gain non-negative, time constants
    /// positive. Returns the first bad field and value.
    pub fn validate(&self) -> Result<(), (String, f64)> {
        let unit = [
            ("relaxed_excitation", self.relaxed_excitation),
            ("braced_neck_excitation", self.braced_neck_excitation),
            ("braced_trunk_excitation", self.braced_trunk_excitation),
            ("braced_limb_excitation", self.braced_limb_excitation),
        ];
        for (name, v) in unit {
            if !(0.0..=1.0).contains(&v) {
                return Err((name.into(), v));
            }
        }
        if !(0.0..=MAX_REFLEX_LATENCY_S).contains(&self.reflex_latency_s) {
            return Err(("reflex_latency_s".into(), self.reflex_latency_s));
        }
        let non_negative = [
            ("reflex_threshold_lo_per_s", self.reflex_threshold_lo_per_s),
            ("reflex_gain_per_lo_per_s", self.reflex_gain_per_lo_per_s),
        ];
        for (name, v) in non_negative {
            if !(v >= 0.0 && v.is_finite()) {
                return Err((name.into(), v));
            }
        }
        let positive = [
            (
                "activation_time_constant_s",
                self.activation_time_constant_s,
            ),
            (
                "deactivation_time_constant_s",
                self.deactivation_time_constant_s,
            ),
        ];
        for (name, v) in positive {
            if !(v > 0.0 && v.is_finite()) {
                return Err((name.into(), v));
            }
        }
        Ok(())
    }
}

/// One muscle's controller state.
#[derive(Debug, Clone)]
struct MuscleControl {
    region: Region,
    /// The mode's constant level (relaxed, braced, or the reflex's baseline).
    level: f64,
    excitation: f64,
    activation: f64,
    /// Lengthening velocities of the last steps (l_opt/s), newest last.
    history: VecDeque<f64>,
}

/// The controller of all muscles of a run.
#[derive(Debug, Clone)]
pub struct Controller {
    mode: ControlMode,
    settings: ControlSettings,
    delay_steps: usize,
    muscles: Vec<MuscleControl>,
    reflex_onset_s: Option<f64>,
    neck_reflex_onset_s: Option<f64>,
}

/// The longest reflex latency a [`ControlSettings`] takes, s: human stretch reflexes answer
/// in 20-100 ms, and the controller keeps one sample per rigid step of the delay.
pub const MAX_REFLEX_LATENCY_S: f64 = 1.0;

/// Excitation above the baseline that counts as reflex onset.
pub const REFLEX_ONSET_EXCITATION: f64 = 0.01;

impl Controller {
    /// A controller for muscles of these regions, in `mode`, for rigid steps of `dt_s`.
    pub fn new(
        mode: ControlMode,
        settings: ControlSettings,
        regions: &[Region],
        dt_s: f64,
    ) -> Self {
        let delay_steps = (settings.reflex_latency_s / dt_s).round() as usize;
        let muscles = regions
            .iter()
            .map(|&region| {
                let u = Self::level(mode, &settings, region);
                MuscleControl {
                    region,
                    level: u,
                    excitation: u,
                    activation: u,
                    history: VecDeque::with_capacity(delay_steps + 1),
                }
            })
            .collect();
        Self {
            mode,
            settings,
            delay_steps,
            muscles,
            reflex_onset_s: None,
            neck_reflex_onset_s: None,
        }
    }

    /// Replaces the mode's levels by one level per muscle (the posture-holding levels of
    /// [`crate::posture`]), clamped to [0, 1]; the excitation and activation start there.
    /// Ignored when `off`.
    pub fn with_levels(mut self, levels: &[f64]) -> Self {
        if self.mode == ControlMode::Off {
            return self;
        }
        for (m, level) in self.muscles.iter_mut().zip(levels) {
            m.level = level.clamp(0.0, 1.0);
            m.excitation = m.level;
            m.activation = m.level;
        }
        self
    }

    /// The constant level of a muscle of `region` in `mode` before any posture adjustment.
    pub fn level(mode: ControlMode, s: &ControlSettings, region: Region) -> f64 {
        match mode {
            ControlMode::Off => 0.0,
            ControlMode::Relaxed | ControlMode::Reflex | ControlMode::Umat43Reflex => {
                s.relaxed_excitation
            }
            ControlMode::Braced => match region {
                Region::Neck => s.braced_neck_excitation,
                Region::Trunk => s.braced_trunk_excitation,
                Region::Limb => s.braced_limb_excitation,
            },
        }
    }

    /// The mode.
    pub fn mode(&self) -> ControlMode {
        self.mode
    }

    /// The settings.
    pub fn settings(&self) -> &ControlSettings {
        &self.settings
    }

    /// The activation of muscle `i` over the coming step.
    pub fn activation(&self, i: usize) -> f64 {
        self.muscles[i].activation
    }

    /// The excitation of muscle `i` over the coming step.
    pub fn excitation(&self, i: usize) -> f64 {
        self.muscles[i].excitation
    }

    /// The constant level of muscle `i` (the mode's, or the posture-holding one of
    /// [`Controller::with_levels`]).
    pub fn level_of(&self, i: usize) -> f64 {
        self.muscles[i].level
    }

    /// Records the excitation muscle `i`'s model used at `time_s` (in `umat43-reflex`, where
    /// the model computes it), for the reflex onsets.
    pub fn note_model_excitation(&mut self, time_s: f64, i: usize, excitation: f64) {
        let m = &self.muscles[i];
        if excitation - m.level >= REFLEX_ONSET_EXCITATION {
            self.reflex_onset_s.get_or_insert(time_s);
            if m.region == Region::Neck {
                self.neck_reflex_onset_s.get_or_insert(time_s);
            }
        }
    }

    /// The first time any muscle's reflex raised its excitation by
    /// [`REFLEX_ONSET_EXCITATION`] above the baseline, s.
    pub fn reflex_onset_s(&self) -> Option<f64> {
        self.reflex_onset_s
    }

    /// The same for the neck muscles alone, s.
    pub fn neck_reflex_onset_s(&self) -> Option<f64> {
        self.neck_reflex_onset_s
    }

    /// Updates every muscle for the step starting at `time_s`: `velocity_lo_per_s(i)` is
    /// muscle `i`'s lengthening velocity now (l_opt/s). Excitation first, then the activation
    /// over the step `dt_s`. Allocates nothing once the delay lines are full.
    pub fn update(
        &mut self,
        time_s: f64,
        dt_s: f64,
        mut velocity_lo_per_s: impl FnMut(usize) -> f64,
    ) {
        let s = self.settings;
        for (i, m) in self.muscles.iter_mut().enumerate() {
            let baseline = m.level;
            m.excitation = if self.mode == ControlMode::Reflex {
                m.history.push_back(velocity_lo_per_s(i));
                let delayed = if m.history.len() > self.delay_steps {
                    m.history.pop_front().unwrap_or(0.0)
                } else {
                    0.0
                };
                let u = (baseline
                    + s.reflex_gain_per_lo_per_s
                        * (delayed - s.reflex_threshold_lo_per_s).max(0.0))
                .clamp(0.0, 1.0);
                if u - baseline >= REFLEX_ONSET_EXCITATION {
                    self.reflex_onset_s.get_or_insert(time_s);
                    if m.region == Region::Neck {
                        self.neck_reflex_onset_s.get_or_insert(time_s);
                    }
                }
                u
            } else {
                baseline
            };
            let tau = if m.excitation > m.activation {
                s.activation_time_constant_s
            } else {
                s.deactivation_time_constant_s
            };
            m.activation = m.excitation + (m.activation - m.excitation) * (-dt_s / tau).exp();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relaxed_and_braced_hold_their_levels() {
        let s = ControlSettings::default();
        let regions = [Region::Neck, Region::Trunk, Region::Limb];
        let mut braced = Controller::new(ControlMode::Braced, s, &regions, 1e-3);
        for k in 0..100 {
            braced.update(k as f64 * 1e-3, 1e-3, |_| 5.0);
        }
        assert_eq!(braced.activation(0), 0.3);
        assert_eq!(braced.activation(1), 0.2);
        assert_eq!(braced.activation(2), 0.3);
        let off = Controller::new(ControlMode::Off, s, &regions, 1e-3);
        assert_eq!(off.activation(2), 0.0);
        assert!(braced.reflex_onset_s().is_none());
    }

    #[test]
    fn reflex_follows_the_stretch_after_the_latency() {
        let s = ControlSettings::default();
        let dt = 1e-3;
        let mut c = Controller::new(ControlMode::Reflex, s, &[Region::Neck], dt);
        // Stretch at 1.5 l_opt/s from t = 0.1 s: excitation 0.02 + 1.0·(1.5 − 1.0) = 0.52
        // from t = 0.1 + latency.
        let mut onset = None;
        for k in 0..300 {
            let t = k as f64 * dt;
            c.update(t, dt, |_| if t >= 0.1 - 1e-12 { 1.5 } else { 0.0 });
            if onset.is_none() && c.excitation(0) > 0.02 + 1e-9 {
                onset = Some(t);
            }
        }
        let onset = onset.unwrap();
        assert!((onset - 0.13).abs() < 1.5e-3, "onset {onset}");
        assert!((c.excitation(0) - 0.52).abs() < 1e-12);
        // After 170 ms at constant excitation the activation has converged (τ = 10 ms).
        assert!((c.activation(0) - 0.52).abs() < 1e-6);
        assert_eq!(c.neck_reflex_onset_s(), Some(onset));
    }

    #[test]
    fn activation_rises_with_the_activation_time_constant() {
        let s = ControlSettings {
            relaxed_excitation: 0.0,
            ..ControlSettings::default()
        };
        let dt = 1e-3;
        let mut c = Controller::new(ControlMode::Reflex, s, &[Region::Limb], dt);
        // A step of excitation to 0.02 + 1.0 (clamped to 1) after the latency.
        for k in 0..40 {
            c.update(k as f64 * dt, dt, |_| 2.0);
        }
        // 40 updates: 30 of delay, then 10 steps (10 ms = τ_act) of rise to 1.
        let want = 1.0 - (-1.0_f64).exp();
        assert!((c.activation(0) - want).abs() < 0.04, "{}", c.activation(0));
    }
}
