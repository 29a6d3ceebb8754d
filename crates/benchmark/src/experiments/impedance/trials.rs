//! The impedance trials of `protocols.md` §4.1–4.4: the three length perturbations, read from
//! the stored waveforms, and the twelve trials per model built on them.

use std::path::Path;

use crate::data::CsvTable;
use crate::error::BenchmarkError;
use crate::experiment::Scope;
use crate::profile::{ModelProfile, ReferenceLength, Variant};
use crate::trial::{RigidStep, Schedule, TrialSpec};

/// The stored perturbation waveforms, relative to the data directory (§4.3).
pub const WAVEFORM_FILE: &str = "impedance/Millard2024benchmark_perturbation_waveforms.csv";

/// Samples of every perturbation (§4.3 step 1).
pub const WAVEFORM_SAMPLES: usize = 2048;

/// Span of the perturbation and duration of every impedance trial, s (§4.4).
pub const TRIAL_DURATION_S: f64 = 6.144;

/// Output interval of the impedance trials, s (§0.2).
pub const OUTPUT_INTERVAL_S: f64 = 0.003;

/// Trials in the force series of Kirsch Fig 12 (§4.1).
pub const FORCE_SERIES_TRIALS: usize = 10;

/// One of the three length perturbations the benchmark uses (§4.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Perturbation {
    /// ±1.6 mm, 90 Hz bandwidth, at 5 N (Kirsch Fig 3, paper Fig 8).
    Wide1p6mm90Hz,
    /// ±1.6 mm, 15 Hz bandwidth, at 5 N (Kirsch Fig 3, paper Fig D.12).
    Narrow1p6mm15Hz,
    /// ±0.8 mm, 35 Hz bandwidth, the 1–12 N force series (Kirsch Fig 12, paper Fig 9).
    Series0p8mm35Hz,
}

impl Perturbation {
    /// All three, in the order the waveforms are stored.
    pub const ALL: [Self; 3] = [
        Self::Wide1p6mm90Hz,
        Self::Narrow1p6mm15Hz,
        Self::Series0p8mm35Hz,
    ];

    /// The column of [`WAVEFORM_FILE`] holding this perturbation, mm.
    pub fn column(self) -> &'static str {
        match self {
            Self::Wide1p6mm90Hz => "length_change_1p6mm_90Hz_mm",
            Self::Narrow1p6mm15Hz => "length_change_1p6mm_15Hz_mm",
            Self::Series0p8mm35Hz => "length_change_0p8mm_35Hz_mm",
        }
    }

    /// The low-pass cut-off `f_c` of the perturbation, Hz (§4.3 step 3).
    pub fn cutoff_hz(self) -> f64 {
        match self {
            Self::Wide1p6mm90Hz => 90.0,
            Self::Narrow1p6mm15Hz => 15.0,
            Self::Series0p8mm35Hz => 35.0,
        }
    }

    /// The positive peak `A` of the perturbation, mm (§4.3 step 4).
    pub fn amplitude_mm(self) -> f64 {
        match self {
            Self::Wide1p6mm90Hz | Self::Narrow1p6mm15Hz => 1.6,
            Self::Series0p8mm35Hz => 0.8,
        }
    }

    /// The perturbation of the trial called `id` (as [`impedance_trials`] names them).
    pub fn of_trial_id(id: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| match p {
            Self::Series0p8mm35Hz => id
                .strip_prefix(p.trial_stem())
                .and_then(|rest| rest.strip_prefix('_'))
                .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())),
            _ => id == p.trial_stem(),
        })
    }

    /// The id stem of its trials (`impedance_1p6mm_90hz`, ...).
    pub fn trial_stem(self) -> &'static str {
        match self {
            Self::Wide1p6mm90Hz => "impedance_1p6mm_90hz",
            Self::Narrow1p6mm15Hz => "impedance_1p6mm_15hz",
            Self::Series0p8mm35Hz => "impedance_0p8mm_35hz",
        }
    }
}

/// The stored length perturbations `x(t)` of §4.3, in metres, each through the
/// [`WAVEFORM_SAMPLES`] points `t_i = i · 6.144/2047 s`.
#[derive(Debug, Clone, PartialEq)]
pub struct PerturbationWaveforms {
    /// `t_i`, s.
    pub time_s: Vec<f64>,
    /// The length changes, m, in the order of [`Perturbation::ALL`].
    pub length_change_m: [Vec<f64>; 3],
}

impl PerturbationWaveforms {
    /// Reads [`WAVEFORM_FILE`] in the data directory `dir` (its columns in mm).
    ///
    /// # Errors
    /// [`BenchmarkError::Data`] naming the file when it is missing, lacks a column, holds a
    /// value that is not a finite number or does not have [`WAVEFORM_SAMPLES`] rows.
    pub fn read(dir: &Path) -> Result<Self, BenchmarkError> {
        let table = CsvTable::read(dir, WAVEFORM_FILE)?;
        let bad = |message: String| BenchmarkError::Data {
            file: table.file.clone(),
            message,
        };
        if table.rows.len() != WAVEFORM_SAMPLES {
            return Err(bad(format!(
                "{} rows, expected {WAVEFORM_SAMPLES}",
                table.rows.len()
            )));
        }
        let mut length_change_m: [Vec<f64>; 3] = Default::default();
        for (slot, perturbation) in length_change_m.iter_mut().zip(Perturbation::ALL) {
            let millimetres = table.numbers(perturbation.column())?;
            if let Some(row) = millimetres.iter().position(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "row {}, column `{}`: missing value",
                    row + 2,
                    perturbation.column()
                )));
            }
            *slot = millimetres.iter().map(|mm| mm * 1e-3).collect();
        }
        Ok(Self {
            time_s: waveform_times_s(),
            length_change_m,
        })
    }

    /// The length change of `perturbation`, m, at the points [`Self::time_s`].
    pub fn length_change_m(&self, perturbation: Perturbation) -> &[f64] {
        let index = Perturbation::ALL
            .iter()
            .position(|p| *p == perturbation)
            .expect("ALL lists every perturbation");
        &self.length_change_m[index]
    }
}

/// The waveform times `t_i = i · (N/fs)/(N − 1)`, `i = 0 … N − 1` (§4.3 step 1).
pub fn waveform_times_s() -> Vec<f64> {
    let step = TRIAL_DURATION_S / (WAVEFORM_SAMPLES - 1) as f64;
    (0..WAVEFORM_SAMPLES).map(|i| i as f64 * step).collect()
}

/// What distinguishes one impedance trial of a model from another.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpedanceTrial {
    /// Trial id (`impedance_1p6mm_90hz`, `impedance_0p8mm_35hz_01`, ...).
    pub id: String,
    /// The perturbation applied.
    pub perturbation: Perturbation,
    /// The constant activation or excitation (§4.4).
    pub control_level: f64,
    /// The parameter set (§4.1).
    pub variant: Variant,
}

/// The trials of §4.1 for `profile`'s model: the two 1.6 mm trials at the 5 N level with the
/// first impedance variant, then the ten 0.8 mm, 35 Hz trials at the force-series levels with
/// the second. The smoke scope keeps the 90 Hz trial and the first and last of the series.
pub fn impedance_trials(profile: &ModelProfile, scope: Scope) -> Vec<ImpedanceTrial> {
    let (fig3_variant, series_variant) = profile.impedance_variants;
    let mut trials = Vec::new();
    for perturbation in [Perturbation::Wide1p6mm90Hz, Perturbation::Narrow1p6mm15Hz] {
        if scope == Scope::Smoke && perturbation == Perturbation::Narrow1p6mm15Hz {
            continue;
        }
        trials.push(ImpedanceTrial {
            id: perturbation.trial_stem().to_string(),
            perturbation,
            control_level: profile.levels.impedance_5n,
            variant: fig3_variant,
        });
    }
    for (i, level) in profile.levels.impedance_force_series.iter().enumerate() {
        if scope == Scope::Smoke && i != 0 && i != FORCE_SERIES_TRIALS - 1 {
            continue;
        }
        trials.push(ImpedanceTrial {
            id: series_trial_id(i),
            perturbation: Perturbation::Series0p8mm35Hz,
            control_level: *level,
            variant: series_variant,
        });
    }
    trials
}

/// The id of the `index`-th (0-based) trial of the force series: `impedance_0p8mm_35hz_01`...
pub fn series_trial_id(index: usize) -> String {
    format!(
        "{}_{:02}",
        Perturbation::Series0p8mm35Hz.trial_stem(),
        index + 1
    )
}

/// The trial spec of `trial` for `profile`'s model: path length `l_R,K + x(t)` piecewise
/// linear through the stored points (§4.2, §4.3 step 5), the control constant from t = 0 as a
/// two-point schedule over the trial (§4.4), 6.144 s sampled every 3 ms, the rigid step at the
/// model's reference step so that every kink of the perturbation is followed (§6.1).
pub fn trial_spec(
    profile: &ModelProfile,
    trial: &ImpedanceTrial,
    waveforms: &PerturbationWaveforms,
) -> TrialSpec {
    let nominal_length_m = profile.reference_path_length(ReferenceLength::Kirsch1994);
    let path_length_m = waveforms
        .length_change_m(trial.perturbation)
        .iter()
        .map(|x| nominal_length_m + x)
        .collect();
    TrialSpec {
        id: trial.id.clone(),
        profile: profile.clone(),
        variant: trial.variant,
        path_length_m: Schedule::new(waveforms.time_s.clone(), path_length_m),
        control: Schedule::constant(trial.control_level, TRIAL_DURATION_S),
        duration_s: TRIAL_DURATION_S,
        output_interval_s: OUTPUT_INTERVAL_S,
        rigid_step: RigidStep::Reference,
    }
}
