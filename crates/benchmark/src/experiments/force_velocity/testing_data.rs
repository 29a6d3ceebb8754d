//! The experimental data of the force-velocity benchmark (`shared/data/force_velocity/`),
//! normalised as `protocols.md` §2.4–2.6 say.

use std::path::Path;

use crate::data::CsvTable;
use crate::error::BenchmarkError;

/// Scott, Brown & Loeb (1996) Fig 4 velocities are divided by this `v_max`, `l_o`/s.
pub const SCOTT_1996_VMAX_LO_PER_S: f64 = 4.5;

/// Brown, Scott & Loeb (1996) Figs 8–9 velocities are divided by this `v_max`, `l_o`/s.
pub const BROWN_1996_VMAX_LO_PER_S: f64 = 4.05;

/// Joyce & Rack (1969) velocities are divided by the Hill `v_max` of the 35/s curve, mm/s.
pub const JOYCE_RACK_VMAX_MM_PER_S: f64 = 186.42;

/// Joyce & Rack (1969) forces are divided by the 35/s force at zero velocity, kg.
pub const JOYCE_RACK_ISOMETRIC_35_KG: f64 = 2.0571;

/// The sub-maximal maximum shortening velocity of Joyce & Rack (1969), 4/s over 35/s, as the
/// benchmark's plot hard-codes it (§2.6).
pub const JOYCE_RACK_SUBMAX_VMAX_FRACTION: f64 = -0.4959;

/// Herzog & Leonard (1997) traces are divided by this force, N (§2.5).
pub const HL1997_FORCE_NORMALISER_N: f64 = 41.6618;

/// The isometric reference line `c11` of Herzog & Leonard (1997) Fig 1A, N.
pub const HL1997_ISOMETRIC_REFERENCE_N: f64 = 37.45;

const SCOTT_1996: &str = "force_velocity/ScottBrownLoeb1996_Fig4.csv";
const BROWN_1996_CONCENTRIC: &str = "force_velocity/BrownScottLoeb1996_Fig8.csv";
const BROWN_1996_ECCENTRIC: &str = "force_velocity/BrownScottLoeb1996_Fig9.csv";
const JOYCE_RACK_1969: &str = "force_velocity/JoyceRack1969_Fig5.csv";
const HL1997_FORCE: &str = "force_velocity/HerzogLeonard1997_Fig1A_force.csv";
const HL1997_LENGTH: &str = "force_velocity/HerzogLeonard1997_Fig1A_length.csv";

/// A named set of force-velocity points `(v/v_max, f/f_o)`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSet {
    /// Short label (`SBL1996`, …).
    pub label: &'static str,
    /// The points.
    pub points: Vec<(f64, f64)>,
}

/// One trace of Herzog & Leonard (1997) Fig 1A.
#[derive(Debug, Clone, PartialEq)]
pub struct Hl1997Trace {
    /// Curve name, `c01` … `c10`.
    pub curve: String,
    /// Ramp velocity: slope between the 2nd and 3rd length key points, mm/s.
    pub ramp_velocity_mm_per_s: f64,
    /// `(t [s], f / 41.6618 N)`, sorted by time.
    pub force: Vec<(f64, f64)>,
}

/// All experimental data of the benchmark, normalised.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceVelocityData {
    /// The testing pool of §2.4 (maximal activation).
    pub testing_pool: Vec<PointSet>,
    /// Joyce & Rack (1969) 4 impulses/s, every point, normalised as the 35/s curve.
    pub joyce_rack_4_per_s: Vec<(f64, f64)>,
    /// Joyce & Rack (1969) raw points `(v [mm/s], f [kg])` at 35/s and 4/s, for their Hill fits.
    pub joyce_rack_raw: JoyceRackRaw,
    /// The ten ramp traces of Herzog & Leonard (1997) Fig 1A.
    pub hl1997_traces: Vec<Hl1997Trace>,
}

/// Joyce & Rack (1969) points in the units of the figure.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JoyceRackRaw {
    /// 35 impulses/s, `(v [mm/s], f [kg])`.
    pub rate_35: Vec<(f64, f64)>,
    /// 4 impulses/s, `(v [mm/s], f [kg])`.
    pub rate_4: Vec<(f64, f64)>,
}

impl ForceVelocityData {
    /// Reads every file from the data directory `dir`.
    pub fn read(dir: &Path) -> Result<Self, BenchmarkError> {
        let joyce_rack = CsvTable::read(dir, JOYCE_RACK_1969)?;
        let rate = |r: &str| {
            joyce_rack.pairs_where(
                "stimulus_rate_impulses_per_s",
                r,
                "velocity_mm_per_s",
                "force_kg",
            )
        };
        let raw = JoyceRackRaw {
            rate_35: rate("35")?,
            rate_4: rate("4")?,
        };
        let normalise_joyce_rack = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
            points
                .iter()
                .map(|(v, f)| (v / JOYCE_RACK_VMAX_MM_PER_S, f / JOYCE_RACK_ISOMETRIC_35_KG))
                .collect()
        };
        let joyce_rack_35_shortening: Vec<(f64, f64)> = normalise_joyce_rack(&raw.rate_35)
            .into_iter()
            .filter(|(v, _)| *v < 0.0)
            .collect();
        let testing_pool = vec![
            PointSet {
                label: "SBL1996",
                points: read_lo_per_s(dir, SCOTT_1996, SCOTT_1996_VMAX_LO_PER_S)?,
            },
            PointSet {
                label: "BSL1996",
                points: [
                    read_lo_per_s(dir, BROWN_1996_CONCENTRIC, BROWN_1996_VMAX_LO_PER_S)?,
                    read_lo_per_s(dir, BROWN_1996_ECCENTRIC, BROWN_1996_VMAX_LO_PER_S)?,
                ]
                .concat(),
            },
            PointSet {
                label: "JR1969 35/s",
                points: joyce_rack_35_shortening,
            },
        ];
        Ok(Self {
            testing_pool,
            joyce_rack_4_per_s: normalise_joyce_rack(&raw.rate_4),
            joyce_rack_raw: raw,
            hl1997_traces: read_hl1997_traces(dir)?,
        })
    }

    /// The slowest and fastest lengthening velocities of Joyce & Rack's 4/s curve, `v_max`.
    pub fn joyce_rack_4_lengthening_range(&self) -> Option<(f64, f64)> {
        let lengthening = self.joyce_rack_4_lengthening();
        Some((lengthening.first()?.0, lengthening.last()?.0))
    }

    /// Joyce & Rack's 4/s points with `v > 0`, sorted by velocity.
    pub fn joyce_rack_4_lengthening(&self) -> Vec<(f64, f64)> {
        let mut points: Vec<(f64, f64)> = self
            .joyce_rack_4_per_s
            .iter()
            .copied()
            .filter(|(v, _)| *v > 0.0)
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        points
    }

    /// Every testing point with `v < 0` (shortening) or, with `shortening` false, `v > 0`.
    pub fn testing_points(&self, shortening: bool) -> Vec<(f64, f64)> {
        self.testing_pool
            .iter()
            .flat_map(|set| set.points.iter().copied())
            .filter(|(v, _)| if shortening { *v < 0.0 } else { *v > 0.0 })
            .collect()
    }
}

/// Points `(v [l_o/s] / vmax, f/f_o)` of a Scott or Brown file.
fn read_lo_per_s(
    dir: &Path,
    file: &str,
    vmax_lo_per_s: f64,
) -> Result<Vec<(f64, f64)>, BenchmarkError> {
    let table = CsvTable::read(dir, file)?;
    let velocities = table.numbers("velocity_lo_per_s")?;
    let forces = table.numbers("force_norm_fo")?;
    Ok(velocities
        .iter()
        .zip(&forces)
        .filter(|(v, f)| v.is_finite() && f.is_finite())
        .map(|(v, f)| (v / vmax_lo_per_s, *f))
        .collect())
}

/// Curves of a long-format file: `(key, points)`.
type KeyedCurves = Vec<(String, Vec<(f64, f64)>)>;

/// `(key, x, y)` rows of a long-format file, grouped by key in order of first appearance,
/// each curve sorted by `x`.
fn grouped(table: &CsvTable, key: &str, x: &str, y: &str) -> Result<KeyedCurves, BenchmarkError> {
    let keys = table.text(key)?;
    let (xs, ys) = (table.numbers(x)?, table.numbers(y)?);
    let mut groups: KeyedCurves = Vec::new();
    for ((k, x), y) in keys.iter().zip(&xs).zip(&ys) {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        match groups.iter_mut().find(|(g, _)| g == k) {
            Some((_, points)) => points.push((*x, *y)),
            None => groups.push((k.to_string(), vec![(*x, *y)])),
        }
    }
    for (_, points) in &mut groups {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    Ok(groups)
}

/// The ramp traces `c01`–`c10` with their ramp velocities (the horizontal line `c11` has no
/// ramp and is left out).
fn read_hl1997_traces(dir: &Path) -> Result<Vec<Hl1997Trace>, BenchmarkError> {
    let force_table = CsvTable::read(dir, HL1997_FORCE)?;
    let length_table = CsvTable::read(dir, HL1997_LENGTH)?;
    let forces = grouped(&force_table, "trial", "time_s", "force_N")?;
    let lengths = grouped(&length_table, "trial", "time_s", "length_change_mm")?;
    let mut traces = Vec::new();
    for (curve, key_points) in lengths {
        let [_, (t_start, l_start), (t_end, l_end), ..] = key_points.as_slice() else {
            continue; // c11: two points, no ramp
        };
        let force = forces
            .iter()
            .find(|(c, _)| *c == curve)
            .map(|(_, points)| points.clone())
            .filter(|points| points.len() >= 2)
            .ok_or_else(|| BenchmarkError::Data {
                file: force_table.file.clone(),
                message: format!("no force trace for curve `{curve}` of the length file"),
            })?;
        traces.push(Hl1997Trace {
            ramp_velocity_mm_per_s: (l_end - l_start) / (t_end - t_start),
            force: force
                .into_iter()
                .map(|(t, f)| (t, f / HL1997_FORCE_NORMALISER_N))
                .collect(),
            curve,
        });
    }
    if traces.is_empty() {
        return Err(BenchmarkError::Data {
            file: length_table.file.clone(),
            message: "no trial with a ramp (four length key points)".to_string(),
        });
    }
    Ok(traces)
}
