//! The VEXAT curve set: one TOML file per animal holding every quadratic Bézier curve of
//! `vexat.md` §3, loaded and validated like a parameter file, and the interpolation of the two
//! titin curves in Q (§3.3).
//!
//! A curve file looks like
//!
//! ```toml
//! description = "VEXAT (umat43) curves, feline"
//! animal = "feline"
//! source = "..."
//!
//! [active_force_length]
//! control_point_x = [x0, x1, x2,  x0, x1, x2, ...]   # three abscissae per segment
//! control_point_y = [y0, y1, y2,  y0, y1, y2, ...]   # three ordinates per segment
//! domain = [x_first, x_last]                         # xEnd
//! end_values = [y_first, y_last]                     # yEnd
//! end_slopes = [slope_below, slope_above]            # dydxEnd
//!
//! [proximal_titin.q0]   # and q1; likewise distal_titin: no end_slopes (computed, §3.3)
//! ```

use std::path::{Path, PathBuf};

use crate::curves::{BezierCurve, BezierSegment};
use crate::error::{ParamError, readable_number};
use crate::params::{Bounds, TableReader, parse_toml, read_text};

/// The animal whose sarcomere geometry and curves a VEXAT muscle uses (`aniType`, card field
/// `cm(28)`; `vexat.md` §2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Animal {
    /// `aniType = 0`: human geometry (optimal sarcomere length 2.725 µm) and curves.
    Human,
    /// `aniType = 1`: feline geometry (2.425 µm) and curves, used by every benchmark variant.
    Feline,
}

impl Animal {
    /// The name used in parameter and curve files: `human` or `feline`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Human => "human",
            Self::Feline => "feline",
        }
    }

    /// The animal called `name` in a file, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        [Self::Human, Self::Feline]
            .into_iter()
            .find(|a| a.name() == name)
    }
}

/// A titin segment's force-length curve stored at the two extreme bond locations, from which
/// the curve of a given Q is interpolated (`vexat.md` §3.3).
#[derive(Debug, Clone, PartialEq)]
pub struct TitinCurvePair {
    /// The curve with the titin–actin bond at the proximal end of PEVK (Q = 0).
    pub q0: BezierCurve,
    /// The curve with the bond at the distal end of PEVK (Q = 1).
    pub q1: BezierCurve,
}

impl TitinCurvePair {
    /// The curve for bond location `q` (`lPevkPtN`), `vexat.md` §3.3: every control point,
    /// the domain and the end values are `(1 − q)·q0 + q·q1`; the end slopes are those of the
    /// first and last interpolated control polygons, `(y1 − y0)/(x1 − x0)` and
    /// `(y2 − y1)/(x2 − x1)`.
    ///
    /// `None` if the interpolated control points are not ordered (impossible for `q` in
    /// `[0, 1]` and two valid curves of as many segments, which the curve file guarantees).
    pub fn interpolate(&self, q: f64) -> Option<BezierCurve> {
        let (a, b) = (1.0 - q, q);
        let mix = |u: f64, v: f64| a * u + b * v;
        let segments: Vec<BezierSegment> = self
            .q0
            .segments()
            .iter()
            .zip(self.q1.segments())
            .map(|(s0, s1)| BezierSegment {
                x: [0, 1, 2].map(|i| mix(s0.x[i], s1.x[i])),
                y: [0, 1, 2].map(|i| mix(s0.y[i], s1.y[i])),
            })
            .collect();
        let first = segments.first()?;
        let last = segments.last()?;
        let end_slopes = [
            (first.y[1] - first.y[0]) / (first.x[1] - first.x[0]),
            (last.y[2] - last.y[1]) / (last.x[2] - last.x[1]),
        ];
        let [v0, v1] = [0, 1].map(|i| mix(self.q0.end_values()[i], self.q1.end_values()[i]));
        BezierCurve::new(segments, [v0, v1], end_slopes).ok()
    }
}

/// Every curve of the VEXAT model for one animal, as read from its curve file
/// (`vexat.md` §3.4–3.5).
#[derive(Debug, Clone, PartialEq)]
pub struct VexatCurves {
    /// The file the curves were read from.
    pub file: PathBuf,
    /// The animal the curves belong to.
    pub animal: Animal,
    /// Where the control points come from.
    pub source: String,
    /// `fal` (C1/C9): active force-length multiplier `falN`, argument `laNXeAdj` (in lceOpt).
    pub active_force_length: BezierCurve,
    /// `fv` (C2/C10): force-velocity multiplier `fvN`, argument `vaNN` (in lceOpt·vceMax).
    pub force_velocity: BezierCurve,
    /// `fecm` (C3/C11): extracellular-matrix force of the half CE, argument `lceHN − shiftECM`.
    pub ecm_force_length: BezierCurve,
    /// `f1` (C4/C12): proximal titin segment, argument `l1HN − shift1THN`.
    pub proximal_titin: TitinCurvePair,
    /// `f2` (C5/C13): distal titin segment, argument `l2HN − shift2THN`.
    pub distal_titin: TitinCurvePair,
    /// `ft` (C6): tendon force-length `ftFcnN`, argument `etN` (tendon strain / etIso).
    pub tendon_force_length: BezierCurve,
    /// `kt` (C7): tendon stiffness `ktFcnN` (≈ d ft/d etN), argument `etN`; damping only.
    pub tendon_stiffness: BezierCurve,
    /// `fcp` (C8): compressive element `fCpFcnN`, argument `lceATN`.
    pub compressive_force_length: BezierCurve,
}

impl VexatCurves {
    /// Reads and validates the curve file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ParamError> {
        let path = path.as_ref();
        Self::parse(&read_text(path)?, path)
    }

    /// Parses `text` as the curve file `path` (used in messages).
    ///
    /// Checks every table and field: three finite abscissae and ordinates per segment,
    /// abscissae non-decreasing, each segment starting where the previous one ends and of
    /// non-zero width, `domain` equal to the first and last abscissae, `end_values` equal to
    /// the first and last ordinates, and the two titin variants with as many segments.
    /// Unknown keys are rejected.
    ///
    /// It also checks the shapes `vexat.md` §3.4 gives the curves, on the control points (a
    /// quadratic Bézier segment lies within the range of its control ordinates, and is
    /// monotonic where they are): every ordinate non-negative (all are force or stiffness
    /// multipliers, and muscles and tendons only pull); the force-velocity, ECM, titin and
    /// tendon force-length ordinates never decreasing, with non-negative end slopes; the
    /// compressive element's never increasing, with non-positive end slopes.
    pub fn parse(text: &str, path: impl Into<PathBuf>) -> Result<Self, ParamError> {
        let file = path.into();
        let root = parse_toml(text, &file)?;
        let mut top = TableReader::new(&file, "", &root);
        top.string("description")?;
        let animal_name = top.string("animal")?;
        let animal = Animal::from_name(animal_name).ok_or_else(|| ParamError::WrongType {
            file: file.clone(),
            table: "top level".to_string(),
            field: "animal".to_string(),
            found: format!("{animal_name:?}"),
            expected: "\"feline\" or \"human\"",
        })?;
        let source = top.string("source")?.to_string();
        let active_force_length = read_curve(&mut top, "active_force_length", Trend::Any)?;
        let force_velocity = read_curve(&mut top, "force_velocity", Trend::NonDecreasing)?;
        let ecm_force_length = read_curve(&mut top, "ecm_force_length", Trend::NonDecreasing)?;
        let proximal_titin = read_titin(&mut top, "proximal_titin")?;
        let distal_titin = read_titin(&mut top, "distal_titin")?;
        let tendon_force_length =
            read_curve(&mut top, "tendon_force_length", Trend::NonDecreasing)?;
        let tendon_stiffness = read_curve(&mut top, "tendon_stiffness", Trend::Any)?;
        let compressive_force_length =
            read_curve(&mut top, "compressive_force_length", Trend::NonIncreasing)?;
        top.finish()?;
        Ok(Self {
            file,
            animal,
            source,
            active_force_length,
            force_velocity,
            ecm_force_length,
            proximal_titin,
            distal_titin,
            tendon_force_length,
            tendon_stiffness,
            compressive_force_length,
        })
    }
}

/// How a curve's ordinates may run along its abscissa (`vexat.md` §3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Trend {
    /// Rising and falling (the active force-length curve, the tendon stiffness).
    Any,
    /// Never falling: a force that grows with velocity (force-velocity) or stretch (ECM,
    /// titin, tendon).
    NonDecreasing,
    /// Never rising: the compressive element, whose push grows as the CE shortens.
    NonIncreasing,
}

/// A curve table with stored end slopes, whose ordinates follow `trend`.
fn read_curve(
    parent: &mut TableReader<'_>,
    field: &str,
    trend: Trend,
) -> Result<BezierCurve, ParamError> {
    let mut table = parent.table(field)?;
    let curve = read_segments(&mut table, true)?;
    table.finish()?;
    check_shape(&table, &curve, trend)?;
    Ok(curve)
}

/// The shape rules of `vexat.md` §3.4 on the control points of `curve`, read from `table`:
/// ordinates non-negative and following `trend` (also across segments), end slopes of the
/// trend's sign.
fn check_shape(
    table: &TableReader<'_>,
    curve: &BezierCurve,
    trend: Trend,
) -> Result<(), ParamError> {
    const Y: &str = "control_point_y";
    let y: Vec<f64> = curve.segments().iter().flat_map(|s| s.y).collect();
    if let Some(i) = y.iter().position(|&v| v < 0.0) {
        return Err(table.out_of_range(
            &format!("{Y}[{i}]"),
            y[i],
            "[0, inf) (every VEXAT curve is a force or stiffness multiplier, never negative: \
             muscles and tendons only pull, vexat.md §3.4)",
        ));
    }
    let (breaks, allowed, words) = match trend {
        Trend::Any => return Ok(()),
        Trend::NonDecreasing => (
            (|a: f64, b: f64| b < a) as fn(f64, f64) -> bool,
            "[{previous}, inf)",
            "the curve never decreases: its force grows with velocity or stretch",
        ),
        Trend::NonIncreasing => (
            (|a: f64, b: f64| b > a) as fn(f64, f64) -> bool,
            "[0, {previous}]",
            "the curve never increases: the compressive element pushes harder as the CE \
             shortens",
        ),
    };
    if let Some(i) = (1..y.len()).find(|&i| breaks(y[i - 1], y[i])) {
        let range = allowed.replace("{previous}", &readable_number(y[i - 1]));
        return Err(table.out_of_range(
            &format!("{Y}[{i}]"),
            y[i],
            format!("{range}, the ordinate before it ({words}, vexat.md §3.4)"),
        ));
    }
    for (i, &slope) in curve.end_slopes().iter().enumerate() {
        let (ok, range) = match trend {
            Trend::NonIncreasing => (slope <= 0.0, "(-inf, 0]"),
            _ => (slope >= 0.0, "[0, inf)"),
        };
        if !ok {
            return Err(table.out_of_range(
                &format!("end_slopes[{i}]"),
                slope,
                format!("{range} (the extrapolation continues the curve's trend: {words})"),
            ));
        }
    }
    Ok(())
}

/// A titin table: `q0` and `q1` sub-tables without end slopes, with as many segments.
fn read_titin(parent: &mut TableReader<'_>, field: &str) -> Result<TitinCurvePair, ParamError> {
    let mut table = parent.table(field)?;
    let mut q0_table = table.table("q0")?;
    let q0 = read_segments(&mut q0_table, false)?;
    q0_table.finish()?;
    check_shape(&q0_table, &q0, Trend::NonDecreasing)?;
    let mut q1_table = table.table("q1")?;
    let q1 = read_segments(&mut q1_table, false)?;
    q1_table.finish()?;
    check_shape(&q1_table, &q1, Trend::NonDecreasing)?;
    table.finish()?;
    let (n0, n1) = (q0.segments().len(), q1.segments().len());
    if n0 != n1 {
        return Err(q1_table.length_error(
            "control_point_x",
            3 * n1,
            format!("{} (as many segments as q0)", 3 * n0),
        ));
    }
    Ok(TitinCurvePair { q0, q1 })
}

/// The segments, domain, end values and (if `with_slopes`) end slopes of one curve table.
/// Without stored slopes the curve gets zero slopes, to be replaced by the interpolation.
fn read_segments(
    table: &mut TableReader<'_>,
    with_slopes: bool,
) -> Result<BezierCurve, ParamError> {
    const X: &str = "control_point_x";
    const Y: &str = "control_point_y";
    let x = table.numbers(X, Bounds::Finite)?;
    let y = table.numbers(Y, Bounds::Finite)?;
    let domain = pair(table, "domain")?;
    let end_values = pair(table, "end_values")?;
    let end_slopes = if with_slopes {
        pair(table, "end_slopes")?
    } else {
        [0.0, 0.0]
    };
    if x.is_empty() || x.len() % 3 != 0 {
        return Err(table.length_error(
            X,
            x.len(),
            "a positive multiple of 3 (x0, x1, x2 per segment)".to_string(),
        ));
    }
    if y.len() != x.len() {
        return Err(table.length_error(Y, y.len(), format!("{} (as `{X}`)", x.len())));
    }
    for (i, w) in x.windows(2).enumerate() {
        if w[1] < w[0] {
            return Err(ParamError::Decreasing {
                file: table.file().to_path_buf(),
                table: format!("[{}]", table.name()),
                field: X.to_string(),
                index: i + 1,
                previous: w[0],
                value: w[1],
            });
        }
    }
    let segments: Vec<BezierSegment> = x
        .chunks_exact(3)
        .zip(y.chunks_exact(3))
        .map(|(xs, ys)| BezierSegment {
            x: [xs[0], xs[1], xs[2]],
            y: [ys[0], ys[1], ys[2]],
        })
        .collect();
    for (k, s) in segments.iter().enumerate() {
        if s.x[0] == s.x[2] {
            return Err(table.out_of_range(
                &format!("{X}[{}]", 3 * k + 2),
                s.x[2],
                format!(
                    "values above x0 = {} (segment {} has zero width)",
                    s.x[0],
                    k + 1
                ),
            ));
        }
        if k > 0 && s.x[0] != segments[k - 1].x[2] {
            return Err(table.out_of_range(
                &format!("{X}[{}]", 3 * k),
                s.x[0],
                format!(
                    "{} (segment {} must start where segment {k} ends)",
                    segments[k - 1].x[2],
                    k + 1
                ),
            ));
        }
    }
    let curve =
        BezierCurve::new(segments, end_values, end_slopes).map_err(|e| table.bezier_error(X, e))?;
    for (i, (&stated, actual)) in domain.iter().zip(curve.domain()).enumerate() {
        if stated != actual {
            return Err(table.out_of_range(
                &format!("domain[{i}]"),
                stated,
                format!("{actual} (the {} control abscissa)", ["first", "last"][i]),
            ));
        }
    }
    // The curve is continuous at the domain's ends (vexat.md §3.2: the value there is yEnd on
    // one side and the segment's on the other).
    let (first, last) = (
        curve.segments()[0].y[0],
        curve.segments()[curve.segments().len() - 1].y[2],
    );
    for (i, (&stated, actual)) in end_values.iter().zip([first, last]).enumerate() {
        if stated != actual {
            return Err(table.out_of_range(
                &format!("end_values[{i}]"),
                stated,
                format!(
                    "{} (the {} control ordinate: the curve is continuous at the domain's ends)",
                    readable_number(actual),
                    ["first", "last"][i]
                ),
            ));
        }
    }
    Ok(curve)
}

/// A two-element array of finite numbers.
fn pair(table: &mut TableReader<'_>, field: &str) -> Result<[f64; 2], ParamError> {
    let values = table.numbers(field, Bounds::Finite)?;
    match values.as_slice() {
        &[a, b] => Ok([a, b]),
        _ => Err(table.length_error(field, values.len(), "2".to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(x: [f64; 3], y: [f64; 3]) -> BezierCurve {
        BezierCurve::new(vec![BezierSegment { x, y }], [y[0], y[2]], [0.0, 0.0]).unwrap()
    }

    #[test]
    fn interpolation_mixes_control_points_and_recomputes_end_slopes() {
        let pair = TitinCurvePair {
            q0: curve([0.0, 1.0, 2.0], [0.0, 0.5, 2.0]),
            q1: curve([2.0, 3.0, 6.0], [0.0, 0.5, 2.0]),
        };
        let mid = pair.interpolate(0.5).unwrap();
        assert_eq!(mid.segments()[0].x, [1.0, 2.0, 4.0]);
        assert_eq!(mid.segments()[0].y, [0.0, 0.5, 2.0]);
        assert_eq!(mid.domain(), [1.0, 4.0]);
        // (y1 − y0)/(x1 − x0) and (y2 − y1)/(x2 − x1) of the interpolated control polygon.
        assert_eq!(mid.end_slopes(), [0.5, 0.75]);
        assert_eq!(
            pair.interpolate(0.0).unwrap().segments(),
            pair.q0.segments()
        );
    }

    #[test]
    fn animal_names() {
        assert_eq!(Animal::from_name("feline"), Some(Animal::Feline));
        assert_eq!(Animal::from_name(Animal::Human.name()), Some(Animal::Human));
        assert_eq!(Animal::from_name("cat"), None);
    }
}
