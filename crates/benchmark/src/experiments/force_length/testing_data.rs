//! The testing data of the force-length benchmark (`protocols.md` §1.4 steps 6–8,
//! `shared/data/README.md`), read and normalised onto `(l~, f/f_o)`.

use std::path::Path;

use crate::analysis::interpolate::{Extrapolation, interp_linear};
use crate::data::CsvTable;
use crate::error::BenchmarkError;

use super::analysis::peak;

/// Rode, Siebert, Herzog & Blickhan 2009, Fig 4.
pub const RODE_FILE: &str = "force_length/RodeSiebertHerzogBlickhan2009_Fig4.csv";
/// Scott, Brown & Loeb 1996, Fig 3.
pub const SCOTT_FILE: &str = "force_length/ScottBrownLoeb1996_Fig3.csv";
/// Rack & Westbury 1969, Fig 8.
pub const RACK_WESTBURY_FILE: &str = "force_length/RackWestbury1969_Fig8.csv";

/// The six Rode et al. series.
pub const RODE_SERIES: [&str; 6] = ["S1", "S2", "S3", "S4", "S5", "S6"];
/// The five Scott et al. specimens.
pub const SCOTT_SERIES: [&str; 5] = ["08", "09", "10", "11", "12"];

/// Where a testing point comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Source {
    /// Rode et al. 2009 Fig 4 (S1–S6).
    Rode2009,
    /// Scott, Brown & Loeb 1996 Fig 3 (specimens 08–12).
    Scott1996,
    /// Rack & Westbury 1969 Fig 8 (curve `d35`).
    RackWestbury1969,
}

impl Source {
    /// Every source, in report order.
    pub const ALL: [Source; 3] = [Self::Rode2009, Self::Scott1996, Self::RackWestbury1969];

    /// The summary key of the source.
    pub fn key(self) -> &'static str {
        match self {
            Self::Rode2009 => "rode2009",
            Self::Scott1996 => "scott1996",
            Self::RackWestbury1969 => "rack_westbury1969",
        }
    }

    /// The label used in the paper's figure.
    pub fn label(self) -> &'static str {
        match self {
            Self::Rode2009 => "RSHB2009",
            Self::Scott1996 => "SBL1996",
            Self::RackWestbury1969 => "RW1969",
        }
    }
}

/// A testing point `(l~_e, f~_e)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestingPoint {
    /// Its source.
    pub source: Source,
    /// Normalised length.
    pub ce_length_norm: f64,
    /// Force over `f_o`.
    pub force_fo: f64,
}

/// The force-length testing data, normalised.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceLengthData {
    /// Maximal active points pooled for the active RMSE: Rode S1–S6 active, Scott 08–12
    /// active, Rack & Westbury `d35`.
    pub active: Vec<TestingPoint>,
    /// Rode S1–S6 passive points (the passive RMSE).
    pub passive: Vec<TestingPoint>,
    /// Rack & Westbury `d05` (5 impulses/s), normalised by the `d35` peak.
    pub submaximal: Vec<(f64, f64)>,
}

impl ForceLengthData {
    /// The active points as `(l~, f)` pairs, of one source or all (`None`).
    pub fn active_pairs(&self, source: Option<Source>) -> Vec<(f64, f64)> {
        pairs(&self.active, source)
    }

    /// The passive points as `(l~, f)` pairs.
    pub fn passive_pairs(&self) -> Vec<(f64, f64)> {
        pairs(&self.passive, None)
    }
}

fn pairs(points: &[TestingPoint], source: Option<Source>) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter(|p| source.is_none_or(|s| p.source == s))
        .map(|p| (p.ce_length_norm, p.force_fo))
        .collect()
}

/// One Rode et al. series normalised (§1.4 step 6): its active points and its passive points.
#[derive(Debug, Clone, PartialEq)]
pub struct RodeSeries {
    /// `(l~, f_total − f_passive)` at the lengths of the total-force points.
    pub active: Vec<(f64, f64)>,
    /// `(l~, f_passive)` at the passive points.
    pub passive: Vec<(f64, f64)>,
}

/// Normalises one Rode et al. series: `total` and `passive` are `(length change mm, f/f_o)`.
/// The passive force at each total-force length is interpolated linearly from the passive
/// points (extrapolated linearly beyond the last one, 0 below the first: the scripts'
/// `interp1(..., 'extrap')` with the below-range rule of §1.4); active = total − passive; the
/// length of the largest active force becomes `l~ = 1` and lengths are scaled by
/// `optimal_length_mm`.
///
/// # Errors
/// A message for a series with no total points or fewer than two passive points.
pub fn normalise_rode_series(
    total: &[(f64, f64)],
    passive: &[(f64, f64)],
    optimal_length_mm: f64,
) -> Result<RodeSeries, String> {
    if passive.len() < 2 {
        return Err(format!(
            "{} passive points, at least 2 needed",
            passive.len()
        ));
    }
    let (px, py): (Vec<f64>, Vec<f64>) = passive.iter().copied().unzip();
    let (px, py) = crate::analysis::interpolate::sorted_by_x(&px, &py);
    let active_mm: Vec<(f64, f64)> = total
        .iter()
        .map(|&(x, f)| {
            let passive_at = if x < px[0] {
                Some(0.0)
            } else {
                interp_linear(&px, &py, x, Extrapolation::Linear)
            };
            passive_at
                .map(|p| (x, f - p))
                .ok_or(format!("length {x} mm is not finite"))
        })
        .collect::<Result<_, _>>()?;
    let (peak_mm, _) = peak(&active_mm).ok_or("no total-force points")?;
    let normalise = |x: f64| (x - peak_mm) / optimal_length_mm + 1.0;
    Ok(RodeSeries {
        active: active_mm.iter().map(|&(x, f)| (normalise(x), f)).collect(),
        passive: passive.iter().map(|&(x, f)| (normalise(x), f)).collect(),
    })
}

/// Divides both coordinates of `points` by those of `reference` (the Rack & Westbury
/// normalisation by the `d35` peak).
pub fn normalise_by(points: &[(f64, f64)], reference: (f64, f64)) -> Vec<(f64, f64)> {
    points
        .iter()
        .map(|&(x, y)| (x / reference.0, y / reference.1))
        .collect()
}

/// Reads and normalises the three data files in `dir` for a model variant whose optimal fibre
/// length is `optimal_length_m`.
///
/// # Errors
/// [`BenchmarkError::Data`] naming the file when one is missing, lacks a column or a series,
/// or holds a bad value.
pub fn load(dir: &Path, optimal_length_m: f64) -> Result<ForceLengthData, BenchmarkError> {
    let mut active = Vec::new();
    let mut passive = Vec::new();

    let rode = CsvTable::read(dir, RODE_FILE)?;
    for series in RODE_SERIES {
        let total = select(&rode, series, "active_plus_passive", "length_change_mm")?;
        let passive_mm = select(&rode, series, "passive", "length_change_mm")?;
        let normalised = normalise_rode_series(&total, &passive_mm, optimal_length_m * 1000.0)
            .map_err(|message| BenchmarkError::Data {
                file: rode.file.clone(),
                message: format!("series {series}: {message}"),
            })?;
        active.extend(points(Source::Rode2009, &normalised.active));
        passive.extend(points(Source::Rode2009, &normalised.passive));
    }

    let scott = CsvTable::read(dir, SCOTT_FILE)?;
    for series in SCOTT_SERIES {
        let curve = select(&scott, series, "active", "length_norm_lo")?;
        active.extend(points(Source::Scott1996, &curve));
    }

    let rack = CsvTable::read(dir, RACK_WESTBURY_FILE)?;
    let maximal = rack.pairs_where("curve", "d35", "length_cm", "force_kg")?;
    let submaximal = rack.pairs_where("curve", "d05", "length_cm", "force_kg")?;
    let reference = peak(&maximal).ok_or_else(|| missing(&rack, "curve `d35`"))?;
    if submaximal.is_empty() {
        return Err(missing(&rack, "curve `d05`"));
    }
    active.extend(points(
        Source::RackWestbury1969,
        &normalise_by(&maximal, reference),
    ));
    Ok(ForceLengthData {
        active,
        passive,
        submaximal: normalise_by(&submaximal, reference),
    })
}

fn points(source: Source, pairs: &[(f64, f64)]) -> impl Iterator<Item = TestingPoint> + '_ {
    pairs.iter().map(move |&(l, f)| TestingPoint {
        source,
        ce_length_norm: l,
        force_fo: f,
    })
}

/// The `(length, force_norm_fo)` points of one series and curve of a table with columns
/// `series`, `curve`, `length_column` and `force_norm_fo`; an error when there are none.
fn select(
    table: &CsvTable,
    series: &str,
    curve: &str,
    length_column: &str,
) -> Result<Vec<(f64, f64)>, BenchmarkError> {
    let (series_keys, curve_keys) = (table.text("series")?, table.text("curve")?);
    let (xs, ys) = (
        table.numbers(length_column)?,
        table.numbers("force_norm_fo")?,
    );
    let selected: Vec<(f64, f64)> = (0..table.rows.len())
        .filter(|&i| series_keys[i] == series && curve_keys[i] == curve)
        .filter(|&i| xs[i].is_finite() && ys[i].is_finite())
        .map(|i| (xs[i], ys[i]))
        .collect();
    if selected.is_empty() {
        return Err(missing(table, &format!("series {series}, curve `{curve}`")));
    }
    Ok(selected)
}

fn missing(table: &CsvTable, what: &str) -> BenchmarkError {
    BenchmarkError::Data {
        file: table.file.clone(),
        message: format!("no points of {what}"),
    }
}
