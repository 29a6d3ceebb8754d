//! The `## Active lengthening` section of the report: our numbers beside the paper's
//! (`paper_results.md` §4) and the independent targets of `protocols.md` §6.2, and the
//! qualitative claims of the paper with holds / does not hold.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::experiment::{PaperComparison, Scope};

use super::data::InjuryThresholds;
use super::metrics::{ExperimentalMetrics, InjuryMetrics, ModelMetrics};
use super::trials::{STRETCHES_MM, Speed};

/// Experimental peaks of the 9, 6 and 3 mm stretches per speed (3, 9, 27 mm/s), N
/// (`paper_results.md` §4.2).
const PAPER_RAMP_PEAK_N: [[f64; 3]; 3] = [
    [34.58, 32.99, 30.57],
    [36.59, 34.90, 31.50],
    [37.40, 35.87, 32.90],
];
/// Experimental isometric maximum at 0 mm per speed, N (§4.2).
const PAPER_ISOMETRIC_0MM_N: [f64; 3] = [21.95, 22.18, 21.62];
/// Experimental isometric maximum at +9 mm per speed, N (§4.2).
const PAPER_ISOMETRIC_9MM_N: [f64; 3] = [24.29, 23.90, 23.52];
/// Experimental passive 9 mm ramp peak per speed, N (§4.2).
const PAPER_PASSIVE_PEAK_N: [f64; 3] = [7.66, 7.29, 7.49];
/// Experimental final force of the 9 mm stretch per speed, N (§4.2).
const PAPER_FINAL_9MM_N: [f64; 3] = [9.89, 9.77, 8.89];

/// `protocols.md` §6.2: VEXAT 9 mm at 9 mm/s, maximum over the record, N.
const TARGET_VEXAT_MAXIMUM_N: f64 = 36.75;
/// §6.2: VEXAT 9 mm at 9 mm/s, force at the end of the ramp (the fitted value), N.
const TARGET_VEXAT_END_OF_RAMP_N: f64 = 36.59;
/// §6.2: MAT156 and EHTM peaks, N.
const TARGET_HILL_PEAK_RANGE_N: (f64, f64) = (28.0, 29.0);
/// The 28-29 N of §6.2 is a rounded statement: a peak this close to the range still agrees.
const HILL_PEAK_TOLERANCE_N: f64 = 0.5;
/// §6 item 26: MAT156 crossing lengths of the mild and major thresholds.
const TARGET_MAT156_CROSSINGS_NORM: [f64; 2] = [1.75, 1.96];

/// "The same peak for 9, 6 and 3 mm": the peaks of a speed differ by less than this fraction
/// of the largest (the data differ by 12-15 %).
const SAME_PEAK_FRACTION: f64 = 0.05;
/// "No passive force enhancement": final force of a 9 mm stretch less than this above the
/// passive ramp's, N (the data: 2.5-3.5 N).
const NO_ENHANCEMENT_N: f64 = 0.5;
/// "Nearly the same length": crossing lengths within this many `l_o`.
const SAME_LENGTH_NORM: f64 = 0.05;

/// What the report is made of.
pub struct ReportInput<'a> {
    /// Per-model numbers.
    pub models: &'a [ModelMetrics],
    /// Experimental reference numbers per speed, when there is data.
    pub experimental: Option<&'a [ExperimentalMetrics; 3]>,
    /// Which trials ran.
    pub scope: Scope,
    /// Figures written.
    pub figures: &'a [PathBuf],
    /// The run's output directory (figure links are relative to it).
    pub out_dir: &'a Path,
}

fn value(v: Option<f64>, decimals: usize) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:.decimals$}"),
        _ => "—".to_string(),
    }
}

/// `ours − paper` in the unit and in percent of the paper's value.
fn difference(ours: Option<f64>, paper: f64, decimals: usize) -> String {
    match ours {
        Some(v) if v.is_finite() => format!(
            "{:+.decimals$} ({:+.1} %)",
            v - paper,
            100.0 * (v - paper) / paper
        ),
        _ => "—".to_string(),
    }
}

fn verdict(holds: bool) -> &'static str {
    if holds { "holds" } else { "does not hold" }
}

fn model<'a>(input: &'a ReportInput<'_>, name: &str) -> Option<&'a ModelMetrics> {
    input.models.iter().find(|m| m.model == name)
}

fn intro(input: &ReportInput<'_>) -> String {
    let mut s = String::from(
        "## Active lengthening\n\n\
         Benchmark 3 of `protocols.md` §3 (variant HL2002): per model 9 active ramps (9, 6 and 3 mm \
         ending at +9 mm, at 3.136, 9 and 27 mm/s), 3 active isometric trials at +9 mm, 3 passive 9 mm \
         ramps, and the 52 mm injury stretches (3 active, 3 passive) at 3, 9 and 27 mm/s. Activation 1 \
         from 0.95 s to 5 s after the ramp; output every 0.01 s. \"Peak\" is the maximum over the record, \
         \"f(t_e)\" the force at the sample nearest the end of the ramp (what the paper's figures print, \
         §6.2); differences are ours − paper.\n\n",
    );
    if input.scope == Scope::Smoke {
        s.push_str(
            "**Smoke run**: only the 27 mm/s 9 mm ramp, passive ramp and 52 mm stretch ran; every other \
             number is `—` and the claims that need them are not evaluated.\n\n",
        );
    }
    if input.experimental.is_none() {
        s.push_str(
            "**No data directory**: the RMSEs, the experimental reference values and the data side of \
             the force-length view are skipped; the injury thresholds are the constants of §3.6.\n\n",
        );
    } else {
        s.push_str(
            "Data: Herzog & Leonard 2002 Fig 7A-C (3, 9, 27 mm/s); the injury thresholds of \
             `Nolle2022_injury_thresholds.csv` were checked against the constants of §3.6 (equal).\n\n",
        );
    }
    s
}

/// The §4.2 reference values of one speed (index `s_i`): `(quantity, from the data, paper)`.
fn experimental_rows(e: &ExperimentalMetrics, s_i: usize) -> Vec<(String, f64, f64)> {
    let mut rows: Vec<(String, f64, f64)> = STRETCHES_MM
        .iter()
        .enumerate()
        .map(|(k, mm)| {
            (
                format!("{mm:.0} mm stretch: peak"),
                e.ramp_peak_n[k],
                PAPER_RAMP_PEAK_N[s_i][k],
            )
        })
        .collect();
    rows.push((
        "isometric at 0 mm: max".into(),
        e.isometric_0mm_max_n,
        PAPER_ISOMETRIC_0MM_N[s_i],
    ));
    rows.push((
        "isometric at +9 mm: max".into(),
        e.isometric_9mm_max_n,
        PAPER_ISOMETRIC_9MM_N[s_i],
    ));
    rows.push((
        "passive 9 mm ramp: peak".into(),
        e.passive_peak_n,
        PAPER_PASSIVE_PEAK_N[s_i],
    ));
    rows.push((
        "9 mm stretch: final force".into(),
        e.final_force_9mm_n,
        PAPER_FINAL_9MM_N[s_i],
    ));
    rows
}

fn experimental_table(input: &ReportInput<'_>) -> String {
    let mut s = String::from("### Experimental reference values (paper_results.md §4.2)\n\n");
    let Some(exp) = input.experimental else {
        s.push_str("Skipped: no data directory.\n\n");
        return s;
    };
    s.push_str(
        "Computed from the delivered Fig 7 traces (maximum of the whole trace; final = last sample).\n\n\
         | quantity | speed | from the data (N) | paper (N) | difference (N, %) |\n|---|---|---|---|---|\n",
    );
    for (s_i, speed) in Speed::ALL.iter().enumerate() {
        let rows = experimental_rows(&exp[s_i], s_i);
        for (what, ours, paper) in rows {
            let _ = writeln!(
                s,
                "| {what} | {} mm/s | {ours:.2} | {paper:.2} | {} |",
                speed.nominal_mm_per_s(),
                difference(Some(ours), paper, 2)
            );
        }
    }
    s.push('\n');
    s
}

fn peak_table(input: &ReportInput<'_>) -> String {
    let mut s = String::from(
        "### Model peaks and end-of-ramp forces beside the experimental peaks\n\n\
         The paper prints the model values only inside Figs 5, C.10, C.11 (figure-only); the reference \
         here is the experimental peak of §4.2.\n\n\
         | model | stretch | speed | experimental peak (N) | model f(t_e) (N) | f(t_e) − exp. | model peak (N) | peak − exp. | f(t_s − 0.01 s) (N) | f(t_e)/f_o |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for m in input.models {
        for (s_i, speed) in Speed::ALL.iter().enumerate() {
            for (k, mm) in STRETCHES_MM.iter().enumerate() {
                let r = m.ramps[s_i][k].as_ref();
                let paper = PAPER_RAMP_PEAK_N[s_i][k];
                let _ = writeln!(
                    s,
                    "| {} | {mm:.0} mm | {} mm/s | {paper:.2} | {} | {} | {} | {} | {} | {} |",
                    m.model,
                    speed.nominal_mm_per_s(),
                    value(r.map(|r| r.end_of_ramp_force_n), 2),
                    difference(r.map(|r| r.end_of_ramp_force_n), paper, 2),
                    value(r.map(|r| r.peak_force_n), 2),
                    difference(r.map(|r| r.peak_force_n), paper, 2),
                    value(r.map(|r| r.force_before_ramp_n), 2),
                    value(r.map(|r| r.end_of_ramp_force_fo), 3),
                );
            }
        }
    }
    s.push('\n');
    s
}

fn rmse_table(input: &ReportInput<'_>) -> String {
    let mut s =
        String::from("### Three-phase RMSE against the data (§3.4; figure-only in the paper)\n\n");
    if input.experimental.is_none() {
        s.push_str("Skipped: no data directory.\n\n");
        return s;
    }
    s.push_str(
        "Simulated phase boundaries, 100 evenly spaced times per phase, both traces linearly \
         interpolated; N.\n\n\
         | model | speed | stretch | ramp | hold | deactivated |\n|---|---|---|---|---|---|\n",
    );
    for m in input.models {
        for (s_i, speed) in Speed::ALL.iter().enumerate() {
            for (k, mm) in STRETCHES_MM.iter().enumerate() {
                let rmse = m.ramps[s_i][k].as_ref().and_then(|r| r.rmse);
                let _ = writeln!(
                    s,
                    "| {} | {} mm/s | {mm:.0} mm | {} | {} | {} |",
                    m.model,
                    speed.nominal_mm_per_s(),
                    value(rmse.map(|r| r.ramp_n), 1),
                    value(rmse.map(|r| r.hold_n), 1),
                    value(rmse.map(|r| r.deactivated_n), 1),
                );
            }
            let passive = m.passive[s_i].and_then(|p| p.rmse_ramp_n);
            let _ = writeln!(
                s,
                "| {} | {} mm/s | passive 9 mm | {} | | |",
                m.model,
                speed.nominal_mm_per_s(),
                value(passive, 1)
            );
        }
    }
    s.push('\n');
    s
}

fn reference_trials_table(input: &ReportInput<'_>) -> String {
    let mut s = String::from(
        "### Isometric and passive references, residual force enhancement\n\n\
         Isometric force at the `t_e` of the 9 mm ramp and its maximum beside the experimental isometric \
         maximum at +9 mm; passive 9 mm peak beside the experimental passive peak; residual force \
         enhancement = final force of the 9 mm stretch − final force of the passive ramp (data: the same \
         from the traces).\n\n\
         | model | speed | isometric f(t_e) (N) | isometric max (N) | exp. isometric max (N) | max − exp. | passive peak (N) | exp. passive peak (N) | passive − exp. | 9 mm final force (N) | exp. final (N) | residual enhancement (N) | exp. residual enhancement (N) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for m in input.models {
        for (s_i, speed) in Speed::ALL.iter().enumerate() {
            let iso = m.isometric[s_i];
            let passive = m.passive[s_i];
            let ramp = m.ramps[s_i][0].as_ref();
            let exp_enhancement = input.experimental.map(|e| e[s_i].residual_enhancement_n());
            let _ = writeln!(
                s,
                "| {} | {} mm/s | {} | {} | {:.2} | {} | {} | {:.2} | {} | {} | {:.2} | {} | {} |",
                m.model,
                speed.nominal_mm_per_s(),
                value(iso.map(|i| i.force_n), 2),
                value(iso.map(|i| i.peak_force_n), 2),
                PAPER_ISOMETRIC_9MM_N[s_i],
                difference(iso.map(|i| i.peak_force_n), PAPER_ISOMETRIC_9MM_N[s_i], 2),
                value(passive.map(|p| p.peak_force_n), 2),
                PAPER_PASSIVE_PEAK_N[s_i],
                difference(
                    passive.map(|p| p.peak_force_n),
                    PAPER_PASSIVE_PEAK_N[s_i],
                    2
                ),
                value(ramp.map(|r| r.final_force_n), 2),
                PAPER_FINAL_9MM_N[s_i],
                value(ramp.and_then(|r| r.residual_enhancement_n), 2),
                value(exp_enhancement, 2),
            );
        }
    }
    s.push('\n');
    s
}

fn crossing_cell(m: Option<&InjuryMetrics>, i: usize) -> String {
    match m {
        None => "—".to_string(),
        Some(m) => match m.crossings[i] {
            Some(c) => format!(
                "{:.3} ({:.2} s, {:.1} N)",
                c.length_norm, c.time_s, c.force_n
            ),
            None => "never".to_string(),
        },
    }
}

fn injury_table(input: &ReportInput<'_>) -> String {
    let a = InjuryThresholds::ACTIVE;
    let p = InjuryThresholds::PASSIVE;
    let mut s = format!(
        "### 52 mm injury stretches (§3.6, Fig 6)\n\n\
         First output sample with f/f_o at or above each threshold: normalised CE length (time, force). \
         Active thresholds (paper_results.md §4.3, ours = the same constants): mild {} f_o, major {} f_o, \
         rupture {} f_o; passive {} / {} / {} f_o (used here for the passive stretches). Lengths at the \
         crossings are figure-only in the paper.\n\n\
         | model | speed | mild | major | rupture | peak f/f_o (at l/l_o) | passive: mild | passive: major | passive: rupture | passive peak f/f_o |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
        a.mild_fo, a.major_fo, a.rupture_fo, p.mild_fo, p.major_fo, p.rupture_fo
    );
    for m in input.models {
        for (s_i, speed) in Speed::ALL.iter().enumerate() {
            let active = m.injury[s_i].as_ref();
            let passive = m.injury_passive[s_i].as_ref();
            let _ = writeln!(
                s,
                "| {} | {} mm/s | {} | {} | {} | {} | {} | {} | {} | {} |",
                m.model,
                speed.nominal_mm_per_s(),
                crossing_cell(active, 0),
                crossing_cell(active, 1),
                crossing_cell(active, 2),
                active.map_or("—".to_string(), |a| format!(
                    "{:.3} ({:.3})",
                    a.peak_force_fo, a.length_at_peak_norm
                )),
                crossing_cell(passive, 0),
                crossing_cell(passive, 1),
                crossing_cell(passive, 2),
                value(passive.map(|p| p.peak_force_fo), 3),
            );
        }
    }
    s.push_str(
        "\n`never` = the threshold is not reached within the record (`null` in summary.json). MAT156 \
         never reaches rupture (protocols §6 item 26): its normalised length at +52 mm (about 2.0) runs \
         past the end of its tabulated passive curve (1.93), which is extrapolated linearly there, so its \
         force levels off near 3.16 f_o, below 3.41 f_o; the Fig 6 caption's \"every model passes all \
         three\" does not hold for the model as specified, and the curve is not changed to force it.\n\n",
    );
    s
}

/// `(length of a crossing or +∞ when never crossed)` of a model's active stretch.
fn crossing_length(m: &ModelMetrics, s: usize, i: usize) -> Option<f64> {
    m.injury[s]
        .as_ref()
        .map(|inj| inj.crossings[i].map_or(f64::INFINITY, |c| c.length_norm))
}

/// A crossing length, or `never` for one that was never reached (+∞).
fn length_or_never(length: f64) -> String {
    if length.is_finite() {
        format!("{length:.3}")
    } else {
        "never".to_string()
    }
}

/// The numbers the paper prints beside ours: the §4.2 experimental reference values (from
/// the data), VEXAT's §6.2 targets and MAT_156's threshold crossings (§6 item 26).
pub fn paper_comparisons(input: &ReportInput<'_>) -> Vec<PaperComparison> {
    let mut comparisons = Vec::new();
    let mut push = |quantity: String, model: &str, paper: f64, ours: Option<f64>| {
        comparisons.extend(PaperComparison::new(quantity, model, paper, ours));
    };
    for (s_i, speed) in Speed::ALL.iter().enumerate() {
        let Some(e) = input.experimental.map(|exp| &exp[s_i]) else {
            break;
        };
        for (what, ours, paper) in experimental_rows(e, s_i) {
            let quantity = format!("{what} at {} mm/s (N)", speed.nominal_mm_per_s());
            push(quantity, "data", paper, Some(ours));
        }
    }
    if let Some(v) = model(input, "vexat") {
        for (what, target, ours) in vexat_targets(v) {
            push(what.to_string(), "vexat", target, ours);
        }
    }
    if let Some(m) = model(input, "mat156") {
        for (s_i, speed) in Speed::ALL.iter().enumerate() {
            for (name, target, ours) in mat156_crossings(m, s_i) {
                let quantity = format!(
                    "52 mm at {} mm/s, {name} crossing (l/l_o)",
                    speed.nominal_mm_per_s()
                );
                push(quantity, "mat156", target, ours);
            }
        }
    }
    comparisons
}

/// MAT_156's mild and major threshold crossings at the speed of index `s_i` against §6 item
/// 26's lengths: `(threshold, target, ours)`.
fn mat156_crossings(m: &ModelMetrics, s_i: usize) -> [(&'static str, f64, Option<f64>); 2] {
    let ours = |i: usize| {
        m.injury[s_i]
            .as_ref()
            .and_then(|inj| inj.crossings[i])
            .map(|c| c.length_norm)
    };
    let [mild, major] = TARGET_MAT156_CROSSINGS_NORM;
    [("mild", mild, ours(0)), ("major", major, ours(1))]
}

/// The VEXAT targets of protocols.md §6.2 (9 mm at 9 mm/s): `(target, value, ours)`.
fn vexat_targets(v: &ModelMetrics) -> [(&'static str, f64, Option<f64>); 3] {
    let r = v.ramps[1][0].as_ref(); // 9 mm/s, 9 mm
    [
        (
            "VEXAT 9 mm at 9 mm/s, maximum (N)",
            TARGET_VEXAT_MAXIMUM_N,
            r.map(|r| r.peak_force_n),
        ),
        (
            "VEXAT 9 mm at 9 mm/s, f(t_e) at the sample nearest t_e = 3.38 s (N)",
            TARGET_VEXAT_END_OF_RAMP_N,
            r.map(|r| r.end_of_ramp_force_n),
        ),
        (
            "VEXAT 9 mm at 9 mm/s, force at t_e − 0.01 s = 3.37 s, the titin-fit instant of §3.7 (N)",
            TARGET_VEXAT_END_OF_RAMP_N,
            r.map(|r| r.force_before_ramp_end_n),
        ),
    ]
}

fn independent_table(input: &ReportInput<'_>) -> String {
    let mut s = String::from(
        "### Independent targets (protocols.md §6.2, §6 item 26)\n\n\
         | target | value | ours | difference | verdict |\n|---|---|---|---|---|\n",
    );
    let medium = 1; // 9 mm/s
    if let Some(v) = model(input, "vexat") {
        for (what, target, ours) in vexat_targets(v) {
            let ok = ours.map(|o| (o - target).abs() <= 0.005 * target);
            let _ = writeln!(
                s,
                "| {what} | {target:.2} | {} | {} | {} |",
                value(ours, 2),
                difference(ours, target, 2),
                ok.map_or("not run", |ok| if ok {
                    "within 0.5 %"
                } else {
                    "outside 0.5 %"
                })
            );
        }
    }
    for name in ["mat156", "ehtm"] {
        let Some(m) = model(input, name) else {
            continue;
        };
        for (k, mm) in STRETCHES_MM.iter().enumerate() {
            let peak = m.ramps[medium][k].as_ref().map(|r| r.peak_force_n);
            let (lo, hi) = TARGET_HILL_PEAK_RANGE_N;
            let _ = writeln!(
                s,
                "| {name} {mm:.0} mm at 9 mm/s, peak (N) | {lo:.0}-{hi:.0} | {} | {} | {} |",
                value(peak, 2),
                peak.map_or("—".to_string(), |p| format!(
                    "{:+.2} from the range",
                    if p < lo {
                        p - lo
                    } else if p > hi {
                        p - hi
                    } else {
                        0.0
                    }
                )),
                peak.map_or("not run", |p| if (lo..=hi).contains(&p) {
                    "in range"
                } else if (lo - HILL_PEAK_TOLERANCE_N..=hi + HILL_PEAK_TOLERANCE_N).contains(&p) {
                    "within 0.5 N of the range (\"28-29 N\" is rounded)"
                } else {
                    "outside"
                }),
            );
        }
    }
    if let Some(m) = model(input, "mat156") {
        for (s_i, speed) in Speed::ALL.iter().enumerate() {
            for (name, target, ours) in mat156_crossings(m, s_i) {
                let _ = writeln!(
                    s,
                    "| mat156 52 mm at {} mm/s, {name} crossing (l/l_o) | about {target:.2} | {} | {} | {} |",
                    speed.nominal_mm_per_s(),
                    value(ours, 3),
                    difference(ours, target, 3),
                    ours.map_or("not run", |o| if (o - target).abs() <= 0.03 {
                        "within 0.03"
                    } else {
                        "outside 0.03"
                    }),
                );
            }
            let rupture = m.injury[s_i].as_ref().map(|inj| inj.crossings[2].is_none());
            let _ = writeln!(
                s,
                "| mat156 52 mm at {} mm/s, rupture | never | {} | | {} |",
                speed.nominal_mm_per_s(),
                rupture.map_or("—", |never| if never { "never" } else { "crossed" }),
                rupture.map_or("not run", |never| if never {
                    "as specified"
                } else {
                    "differs"
                }),
            );
        }
    }
    s.push('\n');
    s
}

/// A claim row: the paper's statement, what we get, the verdict (or not evaluated).
fn claim(s: &mut String, paper: &str, ours: String, holds: Option<bool>) {
    let _ = writeln!(
        s,
        "| {paper} | {ours} | {} |",
        holds.map_or("not evaluated (trials not run)", verdict)
    );
}

/// The peaks of a model's 9, 6, 3 mm stretches at speed `s`, if all ran.
fn peaks(m: &ModelMetrics, s: usize) -> Option<[f64; 3]> {
    let p: Vec<f64> = m.ramps[s]
        .iter()
        .filter_map(|r| r.as_ref().map(|r| r.peak_force_n))
        .collect();
    <[f64; 3]>::try_from(p).ok()
}

fn claims_on_ramps(input: &ReportInput<'_>, s: &mut String) {
    for name in ["mat156", "ehtm"] {
        let Some(m) = model(input, name) else {
            continue;
        };
        let mut worst: Option<f64> = None;
        let mut all = true;
        for s_i in 0..3 {
            match peaks(m, s_i) {
                Some(p) => {
                    let spread = (p.iter().cloned().fold(f64::MIN, f64::max)
                        - p.iter().cloned().fold(f64::MAX, f64::min))
                        / p.iter().cloned().fold(f64::MIN, f64::max);
                    worst = Some(worst.map_or(spread, |w: f64| w.max(spread)));
                }
                None => all = false,
            }
        }
        claim(
            s,
            &format!("{name}: the same peak for the 9, 6 and 3 mm stretches (Fig 5, C.10, C.11)"),
            format!(
                "largest spread of the three peaks at one speed {} % (criterion < {:.0} %; data 12-15 %)",
                value(worst.map(|w| 100.0 * w), 1),
                100.0 * SAME_PEAK_FRACTION
            ),
            all.then(|| worst.is_some_and(|w| w < SAME_PEAK_FRACTION)),
        );
        let below: Vec<bool> = (0..3)
            .flat_map(|s_i| (0..3).map(move |k| (s_i, k)))
            .filter_map(|(s_i, k)| {
                m.ramps[s_i][k]
                    .as_ref()
                    .map(|r| r.peak_force_n < PAPER_RAMP_PEAK_N[s_i][k])
            })
            .collect();
        claim(
            s,
            &format!("{name} underestimates the peak force of the data"),
            format!(
                "model peak below the experimental peak in {} of {} trials",
                below.iter().filter(|b| **b).count(),
                below.len()
            ),
            (below.len() == 9).then(|| below.iter().all(|b| *b)),
        );
    }
    if let Some(v) = model(input, "vexat") {
        let mut falls = true;
        let mut all = true;
        let mut text = Vec::new();
        for (s_i, speed) in Speed::ALL.iter().enumerate() {
            match peaks(v, s_i) {
                Some(p) => {
                    falls &= p[0] > p[1] && p[1] > p[2];
                    text.push(format!(
                        "{} mm/s: {:.1} / {:.1} / {:.1} N",
                        speed.nominal_mm_per_s(),
                        p[0],
                        p[1],
                        p[2]
                    ));
                }
                None => all = false,
            }
        }
        claim(
            s,
            "vexat: the peak falls with stretch size (9 > 6 > 3 mm) like the data",
            format!(
                "peaks 9/6/3 mm: {}",
                if text.is_empty() {
                    "—".to_string()
                } else {
                    text.join("; ")
                }
            ),
            all.then_some(falls),
        );
        let deviations: Vec<f64> = (0..3)
            .flat_map(|s_i| (0..3).map(move |k| (s_i, k)))
            .filter_map(|(s_i, k)| {
                v.ramps[s_i][k].as_ref().map(|r| {
                    (r.end_of_ramp_force_n - PAPER_RAMP_PEAK_N[s_i][k]) / PAPER_RAMP_PEAK_N[s_i][k]
                })
            })
            .collect();
        let worst = deviations.iter().cloned().map(f64::abs).fold(0.0, f64::max);
        claim(
            s,
            "vexat reproduces the peak force during the ramp",
            format!(
                "f(t_e) within {:.1} % of the experimental peak in every trial (criterion 10 %)",
                100.0 * worst
            ),
            (deviations.len() == 9).then_some(worst <= 0.10),
        );
    }
    let mut enhancements = Vec::new();
    for m in input.models {
        for s_i in 0..3 {
            if let Some(e) = m.ramps[s_i][0]
                .as_ref()
                .and_then(|r| r.residual_enhancement_n)
            {
                enhancements.push((m.model, e));
            }
        }
    }
    let largest = enhancements
        .iter()
        .map(|(_, e)| *e)
        .fold(f64::MIN, f64::max);
    let data = input.experimental.map(|e| {
        e.iter()
            .map(|x| format!("{:.2}", x.residual_enhancement_n()))
            .collect::<Vec<_>>()
            .join(" / ")
    });
    claim(
        s,
        "no model shows passive force enhancement after deactivation, while the data do",
        format!(
            "largest model residual enhancement of a 9 mm stretch {} N (criterion < {NO_ENHANCEMENT_N} N); data 3/9/27 mm/s: {} N",
            value((!enhancements.is_empty()).then_some(largest), 2),
            data.unwrap_or_else(|| "— (no data)".to_string())
        ),
        (enhancements.len() == 3 * input.models.len()).then_some(largest < NO_ENHANCEMENT_N),
    );
}

fn claims_on_injury(input: &ReportInput<'_>, s: &mut String) {
    let names = ["mild", "major", "rupture"];
    let (Some(mat), Some(ehtm), Some(vexat)) = (
        model(input, "mat156"),
        model(input, "ehtm"),
        model(input, "vexat"),
    ) else {
        return;
    };
    // VEXAT shortest at 9 and 27 mm/s.
    let mut shortest = Some(true);
    let mut text = Vec::new();
    for s_i in [1, 2] {
        for (i, name) in names.iter().enumerate() {
            match (
                crossing_length(vexat, s_i, i),
                crossing_length(ehtm, s_i, i),
                crossing_length(mat, s_i, i),
            ) {
                (Some(v), Some(e), Some(m)) => {
                    shortest = shortest.map(|ok| ok && v < e && v < m);
                    text.push(format!(
                        "{} mm/s {name}: {} vs {} / {}",
                        Speed::ALL[s_i].nominal_mm_per_s(),
                        length_or_never(v),
                        length_or_never(e),
                        length_or_never(m)
                    ));
                }
                _ => shortest = None,
            }
        }
    }
    claim(
        s,
        "vexat passes the thresholds at the shortest lengths at 9 and 27 mm/s",
        format!(
            "vexat vs ehtm / mat156: {}",
            if text.is_empty() {
                "—".into()
            } else {
                text.join("; ")
            }
        ),
        shortest,
    );
    let mut longest = Some(true);
    for s_i in 0..3 {
        for i in 0..3 {
            match (
                crossing_length(mat, s_i, i),
                crossing_length(ehtm, s_i, i),
                crossing_length(vexat, s_i, i),
            ) {
                (Some(m), Some(e), Some(v)) => longest = longest.map(|ok| ok && m > e && m > v),
                _ => longest = None,
            }
        }
    }
    claim(
        s,
        "mat156 passes the thresholds at the longest lengths (lowest stiffness, no titin)",
        "at every speed and threshold mat156's crossing length is the largest (a threshold never crossed counts as the longest)".to_string(),
        longest,
    );
    for m in [mat, ehtm] {
        let mut spread = Some(0.0_f64);
        for i in 0..2 {
            let lengths: Option<Vec<f64>> = (0..3).map(|s_i| crossing_length(m, s_i, i)).collect();
            spread = match (spread, lengths) {
                (Some(w), Some(l)) => Some(w.max(
                    l.iter().cloned().fold(f64::MIN, f64::max)
                        - l.iter().cloned().fold(f64::MAX, f64::min),
                )),
                _ => None,
            };
        }
        claim(
            s,
            &format!(
                "{}: crosses the thresholds at nearly the same lengths at all speeds",
                m.model
            ),
            format!(
                "largest spread of the mild and major crossing lengths over the speeds {} l_o (criterion < {SAME_LENGTH_NORM})",
                value(spread, 3)
            ),
            spread.map(|w| w < SAME_LENGTH_NORM),
        );
    }
    let mut later = Some(true);
    for i in 0..3 {
        match (
            crossing_length(vexat, 0, i),
            crossing_length(vexat, 1, i),
            crossing_length(vexat, 2, i),
        ) {
            (Some(a), Some(b), Some(c)) => later = later.map(|ok| ok && a > b && a > c),
            _ => later = None,
        }
    }
    claim(
        s,
        "vexat: at 3 mm/s the thresholds are reached at longer lengths than at 9 and 27 mm/s (titin-actin bond slips)",
        format!(
            "vexat mild/major/rupture at 3 mm/s: {} / {} / {}",
            value(crossing_length(vexat, 0, 0), 3),
            value(crossing_length(vexat, 0, 1), 3),
            value(crossing_length(vexat, 0, 2), 3)
        ),
        later,
    );
    let close_to_ehtm: Option<Vec<f64>> = [1, 2]
        .iter()
        .map(|&i| Some((crossing_length(vexat, 0, i)? - crossing_length(ehtm, 0, i)?).abs()))
        .collect();
    claim(
        s,
        "vexat at 3 mm/s crosses major and rupture at nearly the same lengths as ehtm",
        format!(
            "vexat − ehtm, absolute, major / rupture: {} l_o (criterion < {SAME_LENGTH_NORM})",
            close_to_ehtm
                .as_ref()
                .map_or("—".into(), |d| format!("{:.3} / {:.3}", d[0], d[1]))
        ),
        close_to_ehtm.map(|d| d.iter().all(|d| *d < SAME_LENGTH_NORM)),
    );
    let mut all_pass = Vec::new();
    for m in [mat, ehtm, vexat] {
        let crossed: Option<bool> = (0..3)
            .map(|s_i| {
                m.injury[s_i]
                    .as_ref()
                    .map(|inj| inj.crossings.iter().all(Option::is_some))
            })
            .collect::<Option<Vec<bool>>>()
            .map(|v| v.iter().all(|b| *b));
        all_pass.push((m.model, crossed));
    }
    let evaluated = all_pass.iter().all(|(_, c)| c.is_some());
    claim(
        s,
        "every model passes the mild, major and rupture thresholds (Fig 6 caption)",
        all_pass
            .iter()
            .map(|(n, c)| {
                format!(
                    "{n}: {}",
                    c.map_or("—", |c| if c {
                        "all three"
                    } else {
                        "not all (rupture never, §6 item 26)"
                    })
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        evaluated.then(|| all_pass.iter().all(|(_, c)| *c == Some(true))),
    );
}

fn claims(input: &ReportInput<'_>) -> String {
    let mut s = String::from(
        "### Qualitative claims (paper_results.md §4.1, §4.3)\n\n| the paper says | we get | verdict |\n|---|---|---|\n",
    );
    claims_on_ramps(input, &mut s);
    claims_on_injury(input, &mut s);
    s.push_str(
        "| vexat: two-phase force development during the ramp; mat156/ehtm an initial rise only | see the force-length columns of the figures (not quantified) | not evaluated |\n\n",
    );
    s
}

/// `lo-hi` of finite `values` with `decimals`, or `—` when there are none.
fn range(values: impl IntoIterator<Item = f64>, decimals: usize) -> String {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo.is_finite() {
        format!("{lo:.decimals$}-{hi:.decimals$}")
    } else {
        "—".to_string()
    }
}

/// Every active ramp of the named models with its speed and stretch index.
fn ramps_of<'a>(
    input: &'a ReportInput<'_>,
    names: &'a [&str],
) -> impl Iterator<Item = (usize, usize, &'a super::metrics::RampMetrics)> + 'a {
    input
        .models
        .iter()
        .filter(move |m| names.contains(&m.model.name()))
        .flat_map(|m| {
            (0..3).flat_map(move |s_i| {
                (0..3).filter_map(move |k| m.ramps[s_i][k].as_ref().map(|r| (s_i, k, r)))
            })
        })
}

/// Percent by which `ours` falls short of (negative) or exceeds the paper's `paper`.
fn percent(ours: f64, paper: f64) -> f64 {
    100.0 * (ours - paper) / paper
}

fn explanations(input: &ReportInput<'_>) -> String {
    let hill = ["mat156", "ehtm"];
    let all = ["mat156", "ehtm", "vexat"];
    let hill_gap = |k: usize| {
        range(
            ramps_of(input, &hill)
                .filter(|(_, kk, _)| *kk == k)
                .map(|(s_i, _, r)| -percent(r.end_of_ramp_force_n, PAPER_RAMP_PEAK_N[s_i][k])),
            0,
        )
    };
    let passive_models = input
        .models
        .iter()
        .flat_map(|m| m.passive.iter().flatten().zip(0..));
    let passive_gap = range(
        passive_models
            .clone()
            .map(|(p, s_i)| -percent(p.peak_force_n, PAPER_PASSIVE_PEAK_N[s_i])),
        0,
    );
    let final_gap = range(
        ramps_of(input, &all)
            .filter(|(_, k, _)| *k == 0)
            .map(|(s_i, _, r)| -percent(r.final_force_n, PAPER_FINAL_9MM_N[s_i])),
        0,
    );
    let deactivated_rmse = range(
        ramps_of(input, &all).filter_map(|(_, _, r)| r.rmse.map(|x| x.deactivated_n)),
        1,
    );
    let vexat_worst = ramps_of(input, &["vexat"])
        .map(|(s_i, k, r)| percent(r.end_of_ramp_force_n, PAPER_RAMP_PEAK_N[s_i][k]).abs())
        .reduce(f64::max);
    let fitted = model(input, "vexat").and_then(|v| v.ramps[1][0].as_ref());
    let (data_passive_final, data_enhancement) = input.experimental.map_or(
        ("— (no data)".to_string(), "— (no data)".to_string()),
        |e| {
            (
                range(e.iter().map(|x| x.passive_final_force_n), 2),
                range(e.iter().map(ExperimentalMetrics::residual_enhancement_n), 1),
            )
        },
    );
    format!(
        "### Differences above 10 % and why\n\n\
         * **MAT156 and EHTM f(t_e) below the experimental peaks** by {} % (9 mm stretches), {} % \
         (6 mm), {} % (3 mm): the paper's own finding (Figs 5, C.10, C.11: both \"underestimate\"). \
         Without titin their force during the ramp is capped by the eccentric branch of the \
         force-velocity curve, f(t_e) = {} f_o ({} N) whatever the stretch, which §6.2's independent \
         reproduction also gives (28-29 N); the experimental peak grows with the stretch, so the gap does \
         too.\n\
         * **Passive 9 mm peaks below the data** by {} % (all models): the experimental passive peak is a \
         viscoelastic transient at the end of the ramp that relaxes within seconds (final passive force of \
         the data {} N); the models' passive elements are elastic (VEXAT's titin damping acts only when \
         active), so their passive force stays near the relaxed level ({} N).\n\
         * **Final force of the 9 mm stretches below the data** by {} %, and deactivated-phase RMSEs of \
         {} N: the data keep a residual (passive) force enhancement of {} N after deactivation that no \
         model has — the paper's \"none of the models is able to produce the passive force \
         enhancement\" (claims table).\n\
         * **VEXAT**: f(t_e) within {} % of the experimental peaks. For 9 mm at 9 mm/s its f(t_e) at the \
         sample nearest t_e = 3.38 s is {} N (the maximum); the fitted 36.59 N of §3.7 is the force one \
         sample earlier, at 3.37 s, where we get {} N.\n\
         * **MAT156 rupture** never reached (null): protocols §6 item 26, see the injury table.\n\n",
        hill_gap(0),
        hill_gap(1),
        hill_gap(2),
        range(
            ramps_of(input, &hill).map(|(_, _, r)| r.end_of_ramp_force_fo),
            2
        ),
        range(
            ramps_of(input, &hill).map(|(_, _, r)| r.end_of_ramp_force_n),
            1
        ),
        passive_gap,
        data_passive_final,
        range(passive_models.map(|(p, _)| p.peak_force_n), 1),
        final_gap,
        deactivated_rmse,
        data_enhancement,
        value(vexat_worst, 1),
        value(fitted.map(|r| r.end_of_ramp_force_n), 2),
        value(fitted.map(|r| r.force_before_ramp_end_n), 2),
    )
}

fn figure_links(input: &ReportInput<'_>) -> String {
    let mut s = String::from("### Figures\n\n");
    if input.figures.is_empty() {
        s.push_str("No figures were written (see the skipped comparisons).\n\n");
    }
    for f in input.figures {
        let relative = f.strip_prefix(input.out_dir).unwrap_or(f);
        let _ = writeln!(s, "![{}]({})\n", relative.display(), relative.display());
    }
    s.push_str(
        "Figs 5/C.10/C.11: per model, the time series of the 9, 6, 3 mm stretches (shades) and the \
         passive ramp (dashed) with the data (grey), annotated with f(t_e) and the ramp/hold/deactivated \
         RMSE; beside them the force-length view (model during [t_s, t_e]; data from the detected onset \
         — zero-phase 2nd-order 5 Hz Butterworth, §3.5 — to the force maximum). Fig 6: active (solid) and \
         passive (dashed) 52 mm stretches against the active thresholds; the grey reference areas of the \
         paper (VEXAT `ramp_reference`) are not drawn. The time-domain figure draws the \
         activation-weighted thresholds of the deck activation.\n\n",
    );
    s
}

/// The `## Active lengthening` section.
pub fn section(input: &ReportInput<'_>) -> String {
    [
        intro(input),
        independent_table(input),
        experimental_table(input),
        peak_table(input),
        rmse_table(input),
        reference_trials_table(input),
        injury_table(input),
        claims(input),
        explanations(input),
        figure_links(input),
    ]
    .concat()
}
