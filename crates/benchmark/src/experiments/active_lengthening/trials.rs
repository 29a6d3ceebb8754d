//! The trials of the active-lengthening benchmark (`protocols.md` §3.1–3.2): the 9/6/3 mm
//! ramps ending at +9 mm, the isometric and passive references, and the 52 mm injury
//! stretches, each with its timing.

use crate::experiment::Scope;
use crate::profile::{ModelProfile, ReferenceLength, Variant};
use crate::trial::{RigidStep, Schedule, TrialSpec};

/// Time the length ramps are timed from, s (`t_s = 2.38 s + start offset / v`).
pub const RAMP_TIMING_ORIGIN_S: f64 = 2.38;
/// Last time of zero activation before stimulation, s.
pub const STIMULATION_RISE_START_S: f64 = 0.949;
/// First time of full activation, s.
pub const STIMULATION_ON_S: f64 = 0.950;
/// Stimulation lasts this long after the end of the ramp, s.
pub const STIMULATION_AFTER_RAMP_S: f64 = 5.0;
/// Time the stimulation takes to fall from 1 to 0, s.
pub const STIMULATION_FALL_S: f64 = 0.001;
/// A trial lasts this long after the end of the ramp, s.
pub const RECORD_AFTER_RAMP_S: f64 = 10.0;
/// Output interval of every trial, s.
pub const OUTPUT_INTERVAL_S: f64 = 0.01;
/// Final length offset of the Herzog & Leonard 2002 ramps, mm.
pub const RAMP_END_OFFSET_MM: f64 = 9.0;
/// Length of the injury stretches, mm.
pub const INJURY_STRETCH_MM: f64 = 52.0;
/// The stretches of the active ramps, mm, largest first.
pub const STRETCHES_MM: [f64; 3] = [9.0, 6.0, 3.0];

/// One of the three speeds of the benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Speed {
    /// "3 mm/s": 3.136 mm/s for the active 9/6/3 mm ramps, 3.0 mm/s otherwise.
    Slow,
    /// 9 mm/s.
    Medium,
    /// 27 mm/s.
    Fast,
}

impl Speed {
    /// The speeds, slowest first.
    pub const ALL: [Speed; 3] = [Self::Slow, Self::Medium, Self::Fast];

    /// The nominal speed in mm/s as it appears in trial ids and summary keys (3, 9, 27).
    pub fn nominal_mm_per_s(self) -> u32 {
        match self {
            Self::Slow => 3,
            Self::Medium => 9,
            Self::Fast => 27,
        }
    }

    /// The speed of the active 9/6/3 mm ramps, mm/s (3.136 for the slow ramps, §6 item 7).
    pub fn active_ramp_mm_per_s(self) -> f64 {
        match self {
            Self::Slow => 3.136,
            _ => self.other_trials_mm_per_s(),
        }
    }

    /// The speed of the isometric, passive and 52 mm trials, mm/s (3.0, 9, 27).
    pub fn other_trials_mm_per_s(self) -> f64 {
        f64::from(self.nominal_mm_per_s())
    }

    /// The key suffix, e.g. `9mmps`.
    pub fn key(self) -> String {
        format!("{}mmps", self.nominal_mm_per_s())
    }

    /// The letter of the Herzog & Leonard 2002 Fig 7 panel holding this speed's data.
    pub fn figure_panel(self) -> char {
        match self {
            Self::Slow => 'A',
            Self::Medium => 'B',
            Self::Fast => 'C',
        }
    }
}

/// What kind of trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrialKind {
    /// An active ramp of `stretch_mm` ending at +9 mm.
    ActiveRamp {
        /// The stretch, mm (9, 6 or 3).
        stretch_mm: f64,
    },
    /// Active isometric at +9 mm with the timing of the 9 mm ramp.
    Isometric,
    /// The 9 mm ramp without activation.
    PassiveRamp,
    /// The active 52 mm stretch.
    Injury,
    /// The 52 mm stretch without activation.
    PassiveInjury,
}

/// The timing and lengths of one trial (`protocols.md` §3.1 table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampTiming {
    /// Offset of the start length from the reference length, mm.
    pub start_offset_mm: f64,
    /// Offset of the end length from the reference length, mm.
    pub end_offset_mm: f64,
    /// Ramp start `t_s`, s.
    pub start_s: f64,
    /// Ramp end `t_e`, s.
    pub end_s: f64,
}

impl RampTiming {
    /// The ramp from `end_offset_mm − stretch_mm` to `end_offset_mm` at `velocity_mm_per_s`:
    /// `t_s = 2.38 s + start/v`, `t_e = 2.38 s + end/v`.
    pub fn new(end_offset_mm: f64, stretch_mm: f64, velocity_mm_per_s: f64) -> Self {
        let start_offset_mm = end_offset_mm - stretch_mm;
        Self {
            start_offset_mm,
            end_offset_mm,
            start_s: RAMP_TIMING_ORIGIN_S + start_offset_mm / velocity_mm_per_s,
            end_s: RAMP_TIMING_ORIGIN_S + end_offset_mm / velocity_mm_per_s,
        }
    }

    /// End of stimulation `t_e + 5 s`.
    pub fn stimulation_off_s(&self) -> f64 {
        self.end_s + STIMULATION_AFTER_RAMP_S
    }

    /// Trial duration `t_e + 10 s`.
    pub fn duration_s(&self) -> f64 {
        self.end_s + RECORD_AFTER_RAMP_S
    }
}

/// A trial of this benchmark: its kind, speed and timing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengtheningTrial {
    /// What kind of trial.
    pub kind: TrialKind,
    /// Its speed class.
    pub speed: Speed,
    /// Its timing.
    pub timing: RampTiming,
}

impl LengtheningTrial {
    /// The trial of `kind` at `speed`.
    pub fn new(kind: TrialKind, speed: Speed) -> Self {
        let timing = match kind {
            TrialKind::ActiveRamp { stretch_mm } => {
                RampTiming::new(RAMP_END_OFFSET_MM, stretch_mm, speed.active_ramp_mm_per_s())
            }
            TrialKind::Isometric | TrialKind::PassiveRamp => RampTiming::new(
                RAMP_END_OFFSET_MM,
                RAMP_END_OFFSET_MM,
                speed.other_trials_mm_per_s(),
            ),
            TrialKind::Injury | TrialKind::PassiveInjury => RampTiming::new(
                INJURY_STRETCH_MM,
                INJURY_STRETCH_MM,
                speed.other_trials_mm_per_s(),
            ),
        };
        Self {
            kind,
            speed,
            timing,
        }
    }

    /// The trial id, e.g. `ramp_9mm_9mmps`, `isometric_9mm_3mmps`, `injury_passive_52mm_27mmps`.
    pub fn id(&self) -> String {
        let speed = self.speed.key();
        match self.kind {
            TrialKind::ActiveRamp { stretch_mm } => format!("ramp_{stretch_mm:.0}mm_{speed}"),
            TrialKind::Isometric => format!("isometric_9mm_{speed}"),
            TrialKind::PassiveRamp => format!("passive_9mm_{speed}"),
            TrialKind::Injury => format!("injury_52mm_{speed}"),
            TrialKind::PassiveInjury => format!("injury_passive_52mm_{speed}"),
        }
    }

    /// Whether the muscle is stimulated.
    pub fn is_active(&self) -> bool {
        matches!(
            self.kind,
            TrialKind::ActiveRamp { .. } | TrialKind::Isometric | TrialKind::Injury
        )
    }

    /// The path length against time, m: `l_R*` plus the start offset until `t_s`, linear to
    /// `l_R*` plus the end offset at `t_e`, held; constant at +9 mm for the isometric trial.
    pub fn path_length(&self, reference_path_length_m: f64) -> Schedule {
        let t = &self.timing;
        let at = |offset_mm: f64| reference_path_length_m + offset_mm * 1e-3;
        let duration = t.duration_s();
        if self.kind == TrialKind::Isometric {
            return Schedule::constant(at(t.end_offset_mm), duration);
        }
        Schedule::new(
            vec![0.0, t.start_s, t.end_s, duration],
            vec![
                at(t.start_offset_mm),
                at(t.start_offset_mm),
                at(t.end_offset_mm),
                at(t.end_offset_mm),
            ],
        )
    }

    /// The deck's control curve (§3.2): 0 until 0.949 s, 1 from 0.950 s to `t_e + 5 s`, 0 from
    /// `t_e + 5.001 s` to the end of the trial; 0 throughout for the passive trials.
    pub fn control(&self) -> Schedule {
        let duration = self.timing.duration_s();
        if !self.is_active() {
            return Schedule::constant(0.0, duration);
        }
        let off = self.timing.stimulation_off_s();
        Schedule::new(
            vec![
                0.0,
                STIMULATION_RISE_START_S,
                STIMULATION_ON_S,
                off,
                off + STIMULATION_FALL_S,
                duration,
            ],
            vec![0.0, 0.0, 1.0, 1.0, 0.0, 0.0],
        )
    }

    /// The trial for `profile`'s model (variant HL2002, 1 ms rigid step, 0.01 s output).
    pub fn spec(&self, profile: &ModelProfile) -> TrialSpec {
        TrialSpec {
            id: self.id(),
            profile: profile.clone(),
            variant: Variant::Hl2002,
            path_length_m: self.path_length(profile.reference_path_length(ReferenceLength::Hl2002)),
            control: self.control(),
            duration_s: self.timing.duration_s(),
            output_interval_s: OUTPUT_INTERVAL_S,
            rigid_step: RigidStep::Coarse(1e-3),
        }
    }
}

/// Every trial of the benchmark for one model, in report order: the 9 active ramps (per
/// speed 9, 6, 3 mm), the 3 isometric, the 3 passive ramps, the 3 active and the 3 passive
/// injury stretches.
pub fn all_trials() -> Vec<LengtheningTrial> {
    let mut trials = Vec::new();
    for speed in Speed::ALL {
        for stretch_mm in STRETCHES_MM {
            trials.push(LengtheningTrial::new(
                TrialKind::ActiveRamp { stretch_mm },
                speed,
            ));
        }
    }
    for kind in [
        TrialKind::Isometric,
        TrialKind::PassiveRamp,
        TrialKind::Injury,
        TrialKind::PassiveInjury,
    ] {
        for speed in Speed::ALL {
            trials.push(LengtheningTrial::new(kind, speed));
        }
    }
    trials
}

/// The trials of `scope`: all of them, or for the smoke run the fast 9 mm ramp (three-phase
/// RMSE, force-length view), the fast passive ramp (passive RMSE, residual enhancement) and
/// the fast injury stretch (threshold crossings).
pub fn trials_in(scope: Scope) -> Vec<LengtheningTrial> {
    match scope {
        Scope::Full => all_trials(),
        Scope::Smoke => vec![
            LengtheningTrial::new(TrialKind::ActiveRamp { stretch_mm: 9.0 }, Speed::Fast),
            LengtheningTrial::new(TrialKind::PassiveRamp, Speed::Fast),
            LengtheningTrial::new(TrialKind::Injury, Speed::Fast),
        ],
    }
}

/// `f_o` of the HL2002 variant every trial of the benchmark uses, N.
pub fn hl2002_maximum_force_n() -> f64 {
    Variant::Hl2002.maximum_isometric_force_n()
}
