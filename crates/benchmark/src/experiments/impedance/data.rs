//! The experimental curves of Kirsch, Boskov & Rymer (1994) the impedance metrics compare
//! with (`shared/data/README.md`, `impedance/`), and the reference lines of §4.7.

use std::path::Path;

use crate::analysis::impedance::ReferenceLine;
use crate::analysis::interpolate::sorted_by_x;
use crate::data::CsvTable;
use crate::error::BenchmarkError;

use super::trials::Perturbation;

/// Kirsch Fig 3 gain, N/mm, per series.
pub const FIG3_GAIN_FILE: &str = "impedance/KirschBoskovRymer1994_Fig3_gain.csv";
/// Kirsch Fig 3 phase, degrees, per series.
pub const FIG3_PHASE_FILE: &str = "impedance/KirschBoskovRymer1994_Fig3_phase.csv";
/// Kirsch Fig 3 squared coherence, per series.
pub const FIG3_COHERENCE_FILE: &str = "impedance/KirschBoskovRymer1994_Fig3_coherence.csv";
/// Kirsch Fig 12 stiffness against nominal force, per muscle.
pub const FIG12_STIFFNESS_FILE: &str = "impedance/KirschBoskovRymer1994_Fig12_K.csv";
/// Kirsch Fig 12 damping against nominal force, per muscle.
pub const FIG12_DAMPING_FILE: &str = "impedance/KirschBoskovRymer1994_Fig12_D.csv";

/// The muscles of Kirsch Fig 12, as the `series` column names them.
pub const FIG12_MUSCLES: [&str; 2] = ["soleus", "medial_gastrocnemius"];

/// `(nominal force, value)` pairs.
pub type ForcePoints = Vec<(f64, f64)>;

/// A digitised curve, sorted by its abscissa.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Curve {
    /// Abscissae, ascending.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
}

impl Curve {
    fn from_pairs(pairs: &[(f64, f64)]) -> Self {
        let (x, y): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
        let (x, y) = sorted_by_x(&x, &y);
        Self { x, y }
    }

    /// The points as `(x, y)` pairs.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.x.iter().copied().zip(self.y.iter().copied()).collect()
    }
}

/// One series of Kirsch Fig 3: the frequency response of soleus at ≈5 N.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fig3Series {
    /// Gain against frequency (Hz), N/mm.
    pub gain_n_per_mm: Curve,
    /// Phase against frequency (Hz), degrees.
    pub phase_deg: Curve,
    /// Squared coherence against frequency (Hz).
    pub coherence_squared: Curve,
}

/// One muscle of Kirsch Fig 12.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fig12Muscle {
    /// The `series` label (`soleus`, `medial_gastrocnemius`).
    pub name: String,
    /// Stiffness (N/mm) against nominal force (N).
    pub stiffness_n_per_mm: Curve,
    /// Damping (N s/mm) against nominal force (N).
    pub damping_n_s_per_mm: Curve,
}

/// The Kirsch data the impedance benchmark uses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct KirschData {
    /// Fig 3, ±1.6 mm, 90 Hz (`1.6mm_90Hz`).
    pub fig3_90hz: Fig3Series,
    /// Fig 3, ±1.6 mm, 15 Hz (`1.6mm_15Hz`).
    pub fig3_15hz: Fig3Series,
    /// Fig 12, both muscles.
    pub fig12: Vec<Fig12Muscle>,
}

impl KirschData {
    /// Reads the five files from the data directory `dir`.
    ///
    /// # Errors
    /// [`BenchmarkError::Data`] naming the file when one is missing, lacks a column, or has
    /// no points for a series the benchmark needs.
    pub fn read(dir: &Path) -> Result<Self, BenchmarkError> {
        let gain = CsvTable::read(dir, FIG3_GAIN_FILE)?;
        let phase = CsvTable::read(dir, FIG3_PHASE_FILE)?;
        let coherence = CsvTable::read(dir, FIG3_COHERENCE_FILE)?;
        let fig3 = |series: &str| -> Result<Fig3Series, BenchmarkError> {
            Ok(Fig3Series {
                gain_n_per_mm: series_curve(&gain, series, "frequency_Hz", "gain_N_per_mm")?,
                phase_deg: series_curve(&phase, series, "frequency_Hz", "phase_deg")?,
                coherence_squared: series_curve(
                    &coherence,
                    series,
                    "frequency_Hz",
                    "coherence_squared",
                )?,
            })
        };
        let stiffness = CsvTable::read(dir, FIG12_STIFFNESS_FILE)?;
        let damping = CsvTable::read(dir, FIG12_DAMPING_FILE)?;
        let fig12 = FIG12_MUSCLES
            .iter()
            .map(|muscle| {
                Ok(Fig12Muscle {
                    name: (*muscle).to_string(),
                    stiffness_n_per_mm: series_curve(
                        &stiffness,
                        muscle,
                        "force_N",
                        "stiffness_N_per_mm",
                    )?,
                    damping_n_s_per_mm: series_curve(
                        &damping,
                        muscle,
                        "force_N",
                        "damping_N_s_per_mm",
                    )?,
                })
            })
            .collect::<Result<_, BenchmarkError>>()?;
        Ok(Self {
            fig3_90hz: fig3(fig3_series_label(Perturbation::Wide1p6mm90Hz))?,
            fig3_15hz: fig3(fig3_series_label(Perturbation::Narrow1p6mm15Hz))?,
            fig12,
        })
    }

    /// The Fig 3 series a perturbation is compared with (none for the force series).
    pub fn fig3(&self, perturbation: Perturbation) -> Option<&Fig3Series> {
        match perturbation {
            Perturbation::Wide1p6mm90Hz => Some(&self.fig3_90hz),
            Perturbation::Narrow1p6mm15Hz => Some(&self.fig3_15hz),
            Perturbation::Series0p8mm35Hz => None,
        }
    }
}

/// The `series` label of Kirsch Fig 3 for a 1.6 mm perturbation.
pub fn fig3_series_label(perturbation: Perturbation) -> &'static str {
    match perturbation {
        Perturbation::Wide1p6mm90Hz => "1.6mm_90Hz",
        Perturbation::Narrow1p6mm15Hz => "1.6mm_15Hz",
        Perturbation::Series0p8mm35Hz => "",
    }
}

fn series_curve(table: &CsvTable, series: &str, x: &str, y: &str) -> Result<Curve, BenchmarkError> {
    let pairs = table.pairs_where("series", series, x, y)?;
    if pairs.len() < 2 {
        return Err(BenchmarkError::Data {
            file: table.file.clone(),
            message: format!(
                "series `{series}` has {} points, needs at least 2",
                pairs.len()
            ),
        });
    }
    Ok(Curve::from_pairs(&pairs))
}

/// The ordinary least-squares line through `points` (`(F, value)` pairs), as §4.7 derives
/// the reference lines from the pooled Kirsch Fig 12 points; `None` for fewer than two points
/// or points that all share one force.
pub fn least_squares_line(points: &[(f64, f64)]) -> Option<ReferenceLine> {
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let mean_x = points.iter().map(|p| p.0).sum::<f64>() / n;
    let mean_y = points.iter().map(|p| p.1).sum::<f64>() / n;
    let spread: f64 = points.iter().map(|p| (p.0 - mean_x).powi(2)).sum();
    if spread == 0.0 {
        return None;
    }
    let slope = points
        .iter()
        .map(|p| (p.0 - mean_x) * (p.1 - mean_y))
        .sum::<f64>()
        / spread;
    Some(ReferenceLine {
        slope,
        intercept: mean_y - slope * mean_x,
    })
}

impl KirschData {
    /// The pooled Fig 12 points of both muscles: stiffness (N/mm) and damping (N s/mm)
    /// against nominal force (N).
    pub fn fig12_pooled(&self) -> (ForcePoints, ForcePoints) {
        let stiffness = self
            .fig12
            .iter()
            .flat_map(|m| m.stiffness_n_per_mm.points())
            .collect();
        let damping = self
            .fig12
            .iter()
            .flat_map(|m| m.damping_n_s_per_mm.points())
            .collect();
        (stiffness, damping)
    }
}
