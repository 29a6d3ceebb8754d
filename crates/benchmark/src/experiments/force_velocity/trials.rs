//! The trials of the force-velocity benchmark (`protocols.md` §2.1–2.2): fourteen isokinetic
//! ramps ending at the Herzog & Leonard (1997) reference length, each at maximal and at
//! sub-maximal activation, and an isometric trial per activation level.

use crate::experiment::Scope;
use crate::profile::{ModelProfile, ReferenceLength, Variant};
use crate::trial::{RigidStep, Schedule, TrialSpec};

/// Duration of every trial, s.
pub const DURATION_S: f64 = 4.1;

/// Output interval, s.
pub const OUTPUT_INTERVAL_S: f64 = 0.01;

/// The control is 0 until this time, s (§2.2).
pub const ACTIVATION_START_S: f64 = 0.341;

/// The control reaches its level at this time, s (§2.2).
pub const ACTIVATION_END_S: f64 = 0.342;

/// Number of distinct ramps (7 shortening, 7 lengthening) per activation level.
pub const RAMPS_PER_LEVEL: usize = 14;

/// Id of the isometric trial at maximal activation.
pub const ISOMETRIC_MAX_ID: &str = "isometric_max";

/// Id of the isometric trial at sub-maximal activation.
pub const ISOMETRIC_SUBMAX_ID: &str = "isometric_sub_max";

/// The rigid step of the rig: 1 ms, the muscle sub-stepped at its own reference step.
const RIGID_STEP_S: f64 = 0.001;

/// One isokinetic ramp of the §2.1 table: from `l_R* + d0` at `t0` to `l_R*` at `t1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ramp {
    /// The Herzog & Leonard (1997) Fig 1A curve the ramp was taken from (`None` for the extra
    /// ramps at twice and four times the fastest recorded velocity).
    pub hl1997_curve: Option<&'static str>,
    /// Start offset `d0` from the reference length, mm (+4 shortening, −4 lengthening).
    pub start_offset_mm: f64,
    /// Ramp start `t0`, s.
    pub start_s: f64,
    /// Ramp end `t1`, s.
    pub end_s: f64,
}

impl Ramp {
    /// Whether the path shortens during the ramp.
    pub fn is_shortening(&self) -> bool {
        self.start_offset_mm > 0.0
    }

    /// The imposed path velocity `−d0 / (t1 − t0)`, mm/s.
    pub fn velocity_mm_per_s(&self) -> f64 {
        -self.start_offset_mm / (self.end_s - self.start_s)
    }
}

const fn ramp(curve: Option<&'static str>, start_offset_mm: f64, start_s: f64, end_s: f64) -> Ramp {
    Ramp {
        hl1997_curve: curve,
        start_offset_mm,
        start_s,
        end_s,
    }
}

/// The fourteen ramps of §2.1, in deck order (00–06 shortening, 07–13 lengthening); the
/// sub-maximal trials 14–27 repeat them.
pub const RAMPS: [Ramp; RAMPS_PER_LEVEL] = [
    ramp(Some("c01"), 4.0, 1.52384, 3.09247),
    ramp(Some("c02"), 4.0, 1.51969, 2.34191),
    ramp(Some("c03"), 4.0, 1.51970, 1.92863),
    ramp(Some("c04"), 4.0, 1.51971, 1.76988),
    ramp(Some("c05"), 4.0, 1.51969, 1.69015),
    ramp(None, 4.0, 1.5, 1.585230),
    ramp(None, 4.0, 1.5, 1.542615),
    ramp(Some("c06"), -4.0, 1.51781, 3.17020),
    ramp(Some("c07"), -4.0, 1.51367, 2.36200),
    ramp(Some("c08"), -4.0, 1.50950, 1.96617),
    ramp(Some("c09"), -4.0, 1.50533, 1.80788),
    ramp(Some("c10"), -4.0, 1.50535, 1.69121),
    ramp(None, -4.0, 1.5, 1.592930),
    ramp(None, -4.0, 1.5, 1.546465),
];

/// Activation level of a trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Level {
    /// Maximal activation (deck value 1).
    Maximal,
    /// The sub-maximal level of the model's profile (Joyce & Rack 4/s : 35/s, §0.5).
    Submaximal,
}

impl Level {
    /// The deck value of the control for `profile`'s model.
    pub fn control_value(self, profile: &ModelProfile) -> f64 {
        match self {
            Self::Maximal => 1.0,
            Self::Submaximal => profile.levels.force_velocity_submaximal,
        }
    }

    /// The id of the isometric trial at this level.
    pub fn isometric_id(self) -> &'static str {
        match self {
            Self::Maximal => ISOMETRIC_MAX_ID,
            Self::Submaximal => ISOMETRIC_SUBMAX_ID,
        }
    }
}

/// A ramp trial: deck number 0–27 (0–13 maximal, 14–27 sub-maximal).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RampTrial(pub usize);

impl RampTrial {
    /// Every ramp trial, 00 to 27.
    pub fn all() -> impl Iterator<Item = Self> {
        (0..2 * RAMPS_PER_LEVEL).map(Self)
    }

    /// The trial id, `ramp_00` … `ramp_27`.
    pub fn id(self) -> String {
        format!("ramp_{:02}", self.0)
    }

    /// The ramp of this trial.
    pub fn ramp(self) -> &'static Ramp {
        &RAMPS[self.0 % RAMPS_PER_LEVEL]
    }

    /// The activation level of this trial.
    pub fn level(self) -> Level {
        if self.0 < RAMPS_PER_LEVEL {
            Level::Maximal
        } else {
            Level::Submaximal
        }
    }
}

/// The trials at maximal activation whose time series are compared with Herzog & Leonard
/// (1997) (§2.5): shortening 00, 02, 04 and lengthening 07, 09, 11.
pub const TIME_SERIES_TRIALS: [RampTrial; 6] = [
    RampTrial(0),
    RampTrial(2),
    RampTrial(4),
    RampTrial(7),
    RampTrial(9),
    RampTrial(11),
];

/// The ramps of the smoke run: at each level the fastest recorded and the fastest extra ramp
/// of each direction (two points per curve, enough for every analysis), the maximal
/// recorded ones with a time series.
const SMOKE_RAMPS: [RampTrial; 8] = [
    RampTrial(4),
    RampTrial(6),
    RampTrial(11),
    RampTrial(13),
    RampTrial(18),
    RampTrial(20),
    RampTrial(25),
    RampTrial(27),
];

/// The control schedule of §2.2: 0 until 0.341 s, `level` from 0.342 s to the trial's end.
pub fn control_schedule(level: f64) -> Schedule {
    Schedule::new(
        vec![0.0, ACTIVATION_START_S, ACTIVATION_END_S, DURATION_S],
        vec![0.0, 0.0, level, level],
    )
}

/// The path length of `ramp` for the reference length `reference_m`: `l_R* + d0` until `t0`,
/// linear to `l_R*` at `t1`, held to the end.
pub fn ramp_path(ramp: &Ramp, reference_m: f64) -> Schedule {
    let start_m = reference_m + ramp.start_offset_mm * 1e-3;
    Schedule::new(
        vec![0.0, ramp.start_s, ramp.end_s, DURATION_S],
        vec![start_m, start_m, reference_m, reference_m],
    )
}

fn spec(profile: &ModelProfile, id: String, path_length_m: Schedule, level: Level) -> TrialSpec {
    TrialSpec {
        id,
        profile: profile.clone(),
        variant: Variant::Hl1997,
        path_length_m,
        control: control_schedule(level.control_value(profile)),
        duration_s: DURATION_S,
        output_interval_s: OUTPUT_INTERVAL_S,
        rigid_step: RigidStep::Coarse(RIGID_STEP_S),
    }
}

/// The spec of one ramp trial for `profile`'s model.
pub fn ramp_spec(profile: &ModelProfile, trial: RampTrial) -> TrialSpec {
    let reference_m = profile.reference_path_length(ReferenceLength::Hl1997);
    spec(
        profile,
        trial.id(),
        ramp_path(trial.ramp(), reference_m),
        trial.level(),
    )
}

/// The spec of the isometric trial at `level`: the path held at `l_R*`.
pub fn isometric_spec(profile: &ModelProfile, level: Level) -> TrialSpec {
    let reference_m = profile.reference_path_length(ReferenceLength::Hl1997);
    spec(
        profile,
        level.isometric_id().to_string(),
        Schedule::constant(reference_m, DURATION_S),
        level,
    )
}

/// The trials of `scope` for `profile`'s model: ramps 00–27 then the two isometric trials
/// (the smoke run keeps eight ramps and both isometric trials).
pub fn trial_specs(profile: &ModelProfile, scope: Scope) -> Vec<TrialSpec> {
    let ramps: Vec<RampTrial> = match scope {
        Scope::Full => RampTrial::all().collect(),
        Scope::Smoke => SMOKE_RAMPS.to_vec(),
    };
    let mut specs: Vec<TrialSpec> = ramps.into_iter().map(|r| ramp_spec(profile, r)).collect();
    specs.push(isometric_spec(profile, Level::Maximal));
    specs.push(isometric_spec(profile, Level::Submaximal));
    specs
}
