//! The experimental inputs: the Herzog & Leonard 2002 Fig 7 traces (§3.3) and the injury
//! thresholds of Nölle et al. 2022 (§3.6).

use std::path::Path;

use crate::data::CsvTable;
use crate::error::BenchmarkError;

use super::trials::Speed;

/// Normalised CE length at the experiment's 0 mm (§0.4).
pub const EXPERIMENT_LENGTH_AT_ZERO_NORM: f64 = 0.9315;
/// Optimal fibre length the experimental lengths are normalised by, mm.
pub const EXPERIMENT_OPTIMAL_LENGTH_MM: f64 = 48.9606;
/// Maximum isometric force the experimental forces are normalised by, N.
pub const EXPERIMENT_MAXIMUM_FORCE_N: f64 = 21.638;

/// The injury thresholds of §3.6, in `f_o`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InjuryThresholds {
    /// Mild (minor) injury.
    pub mild_fo: f64,
    /// Major injury.
    pub major_fo: f64,
    /// Rupture.
    pub rupture_fo: f64,
}

impl InjuryThresholds {
    /// The thresholds of actively lengthened muscle: 0.7, 0.9 and 1 × 3.41 `f_o`.
    pub const ACTIVE: Self = Self {
        mild_fo: 2.387,
        major_fo: 3.069,
        rupture_fo: 3.41,
    };
    /// The thresholds of passive muscle: 0.3, 0.8 and 1 × 3.41 `f_o`.
    pub const PASSIVE: Self = Self {
        mild_fo: 1.023,
        major_fo: 2.728,
        rupture_fo: 3.41,
    };

    /// The thresholds with their names, mildest first.
    pub fn named(&self) -> [(&'static str, f64); 3] {
        [
            ("mild", self.mild_fo),
            ("major", self.major_fo),
            ("rupture", self.rupture_fo),
        ]
    }

    /// `a·(active − passive) + passive` at activation `a`, the time-varying threshold of §3.6.
    pub fn blended(activation: f64) -> Self {
        let (a, p) = (Self::ACTIVE, Self::PASSIVE);
        let mix = |active: f64, passive: f64| activation * (active - passive) + passive;
        Self {
            mild_fo: mix(a.mild_fo, p.mild_fo),
            major_fo: mix(a.major_fo, p.major_fo),
            rupture_fo: mix(a.rupture_fo, p.rupture_fo),
        }
    }
}

/// The file of the thresholds inside the data directory.
pub const THRESHOLDS_FILE: &str = "active_lengthening/Nolle2022_injury_thresholds.csv";

/// Checks the thresholds file against [`InjuryThresholds::ACTIVE`] and
/// [`InjuryThresholds::PASSIVE`]: every (threshold, condition) row present, its value equal
/// to the constant to the file's three decimals; an error naming the file otherwise.
pub fn check_thresholds_file(dir: &Path) -> Result<(), BenchmarkError> {
    let table = CsvTable::read(dir, THRESHOLDS_FILE)?;
    let names = table.text("threshold")?;
    let conditions = table.text("condition")?;
    let values = table.numbers("force_norm_fo")?;
    for (condition, thresholds) in [
        ("active", InjuryThresholds::ACTIVE),
        ("passive", InjuryThresholds::PASSIVE),
    ] {
        for (name, expected) in thresholds.named() {
            let found = names
                .iter()
                .zip(&conditions)
                .zip(&values)
                .find(|((n, c), _)| **n == name && **c == condition)
                .map(|(_, v)| *v);
            match found {
                Some(v) if (v - expected).abs() <= 5e-4 => {}
                other => {
                    return Err(BenchmarkError::Data {
                        file: table.file.clone(),
                        message: format!(
                            "{condition} {name} threshold: expected {expected} f_o (protocols §3.6), found {other:?}"
                        ),
                    });
                }
            }
        }
    }
    Ok(())
}

/// One experimental trace: force and length change against time, rows with a missing value
/// left out.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ExperimentalTrace {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Force, N.
    pub force_n: Vec<f64>,
    /// Length change from the reference length, mm.
    pub length_mm: Vec<f64>,
}

impl ExperimentalTrace {
    /// Time of the last sample, s (0 for an empty trace).
    pub fn end_s(&self) -> f64 {
        self.time_s.last().copied().unwrap_or(0.0)
    }

    /// Normalised CE length of sample `i` (§3.5): `0.9315 + L_mm / 48.9606`.
    pub fn length_norm(&self, i: usize) -> f64 {
        EXPERIMENT_LENGTH_AT_ZERO_NORM + self.length_mm[i] / EXPERIMENT_OPTIMAL_LENGTH_MM
    }
}

/// The traces of one Fig 7 panel (one speed).
#[derive(Debug, Clone, PartialEq)]
pub struct Figure7Panel {
    /// The speed of the panel.
    pub speed: Speed,
    /// Active isometric at 0 mm.
    pub isometric_0mm: ExperimentalTrace,
    /// Active isometric at +9 mm.
    pub isometric_9mm: ExperimentalTrace,
    /// Active ramps 0 → 9, 3 → 9 and 6 → 9 mm (9, 6, 3 mm stretches, the order of
    /// [`super::trials::STRETCHES_MM`]).
    pub ramps: [ExperimentalTrace; 3],
    /// Passive 0 → 9 mm ramp.
    pub passive_ramp: ExperimentalTrace,
}

impl Figure7Panel {
    /// The file of `speed`'s panel inside the data directory.
    pub fn file(speed: Speed) -> String {
        format!(
            "active_lengthening/HerzogLeonard2002_Fig7{}.csv",
            speed.figure_panel()
        )
    }

    /// Reads `speed`'s panel from the data directory `dir`.
    pub fn read(dir: &Path, speed: Speed) -> Result<Self, BenchmarkError> {
        let table = CsvTable::read(dir, &Self::file(speed))?;
        let trace = |prefix: &str| read_trace(&table, prefix);
        Ok(Self {
            speed,
            isometric_0mm: trace("iso_0mm_")?,
            isometric_9mm: trace("iso_9mm_")?,
            ramps: [
                trace("ramp_0to9mm_")?,
                trace("ramp_3to9mm_")?,
                trace("ramp_6to9mm_")?,
            ],
            passive_ramp: trace("passive_ramp_0to9mm_")?,
        })
    }

    /// The ramp of `stretch_mm` (9, 6 or 3).
    pub fn ramp(&self, stretch_mm: f64) -> Option<&ExperimentalTrace> {
        super::trials::STRETCHES_MM
            .iter()
            .position(|s| *s == stretch_mm)
            .map(|i| &self.ramps[i])
    }
}

/// The trace whose force column starts with `prefix` and ends in `_force_N` and whose length
/// column starts with `prefix` and ends in `_length_change_mm`.
fn read_trace(table: &CsvTable, prefix: &str) -> Result<ExperimentalTrace, BenchmarkError> {
    let column = |suffix: &str| {
        table
            .headers
            .iter()
            .find(|h| h.starts_with(prefix) && h.ends_with(suffix))
            .ok_or_else(|| BenchmarkError::Data {
                file: table.file.clone(),
                message: format!("no column `{prefix}*{suffix}`"),
            })
    };
    let time = table.numbers("time_s")?;
    let force = table.numbers(column("_force_N")?)?;
    let length = table.numbers(column("_length_change_mm")?)?;
    let mut trace = ExperimentalTrace::default();
    for ((t, f), l) in time.into_iter().zip(force).zip(length) {
        if t.is_finite() && f.is_finite() && l.is_finite() {
            trace.time_s.push(t);
            trace.force_n.push(f);
            trace.length_mm.push(l);
        }
    }
    if trace.time_s.len() < 2 {
        return Err(BenchmarkError::Data {
            file: table.file.clone(),
            message: format!("trace `{prefix}` has fewer than two complete rows"),
        });
    }
    Ok(trace)
}
