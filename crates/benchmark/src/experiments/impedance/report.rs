//! The `## Impedance` section of `report.md`: our numbers, the paper's beside them
//! (`paper_results.md` §5), the paper's qualitative claims, and the figures.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::analysis::impedance::{
    KIRSCH_DAMPING_N_S_PER_MM, KIRSCH_STIFFNESS_N_PER_MM, ReferenceLine,
};
use crate::experiment::{PAPER_MODELS, PaperComparison, Scope};

use super::analysis::{Fig3Metrics, ModelAnalysis};
use super::data::{KirschData, least_squares_line};
use super::trials::Perturbation;

/// The Welch frequency resolution `fs/512`, Hz (§4.6 step 1).
const BIN_WIDTH_HZ: f64 = 1.0 / 0.003 / 512.0;

/// Kirsch's VAF range over 110 trials (§4.7), fractions.
const KIRSCH_VAF_RANGE: (f64, f64) = (0.78, 0.99);

/// How a number is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Unit {
    /// A fraction shown in percent; differences in percentage points.
    Percent,
    /// A frequency in Hz, with its Welch bin.
    Hertz,
    /// Any other unit, with this many decimals.
    Plain(&'static str, usize),
}

/// One number the paper reports for each model.
struct PaperNumber {
    quantity: &'static str,
    unit: Unit,
    /// MAT156, EHTM, VEXAT.
    paper: [f64; 3],
    ours: fn(&ModelAnalysis) -> Option<f64>,
}

/// The 27 impedance numbers of the paper's text (`paper_results.md` §5.1–5.3).
fn paper_numbers() -> [PaperNumber; 9] {
    [
        PaperNumber {
            quantity: "90 Hz: VAF",
            unit: Unit::Percent,
            paper: [0.63, 0.60, 0.86],
            ours: |m| m.wide_metrics.vaf,
        },
        PaperNumber {
            quantity: "90 Hz: gain RMSE",
            unit: Unit::Plain("N/mm", 2),
            paper: [4.81, 2.61, 1.19],
            ours: |m| m.wide_metrics.gain_rmse_n_per_mm,
        },
        PaperNumber {
            quantity: "90 Hz: phase RMSE",
            unit: Unit::Plain("deg", 2),
            paper: [49.32, 20.49, 9.19],
            ours: |m| m.wide_metrics.phase_rmse_deg,
        },
        PaperNumber {
            quantity: "90 Hz: lowest coherent frequency",
            unit: Unit::Hertz,
            paper: [28.0, 12.4, 4.0],
            ours: |m| m.wide_metrics.lowest_coherent_hz,
        },
        PaperNumber {
            quantity: "15 Hz: VAF",
            unit: Unit::Percent,
            paper: [0.77, 0.38, 0.69],
            ours: |m| m.narrow_metrics.vaf,
        },
        PaperNumber {
            quantity: "15 Hz: gain RMSE",
            unit: Unit::Plain("N/mm", 2),
            paper: [0.55, 1.63, 0.32],
            ours: |m| m.narrow_metrics.gain_rmse_n_per_mm,
        },
        PaperNumber {
            quantity: "15 Hz: phase RMSE",
            unit: Unit::Plain("deg", 2),
            paper: [46.24, 22.0, 15.0],
            ours: |m| m.narrow_metrics.phase_rmse_deg,
        },
        PaperNumber {
            quantity: "K12 series: stiffness RMSE vs K_ref",
            unit: Unit::Plain("N/mm", 2),
            paper: [3.42, 5.74, 0.55],
            ours: |m| m.series_metrics.stiffness_rmse_n_per_mm,
        },
        PaperNumber {
            quantity: "K12 series: damping RMSE vs D_ref",
            unit: Unit::Plain("N s/mm", 4),
            paper: [0.067, 0.018, 0.008],
            ours: |m| m.series_metrics.damping_rmse_n_s_per_mm,
        },
    ]
}

/// What the report needs besides the analyses.
pub struct ReportInputs<'a> {
    /// The analyses, in the run's model order.
    pub models: &'a [ModelAnalysis],
    /// The Kirsch data, when there is a data directory.
    pub kirsch: Option<&'a KirschData>,
    /// The coherence-squared threshold used.
    pub coherence_threshold: f64,
    /// Which trials ran.
    pub scope: Scope,
    /// Why no trials ran, if none did.
    pub no_trials: Option<&'a str>,
    /// Figures written.
    pub figures: &'a [PathBuf],
    /// The run's output directory (figure links are relative to it).
    pub out_dir: &'a Path,
}

/// The report section.
pub fn report_section(inputs: &ReportInputs<'_>) -> String {
    let mut text = String::from("## Impedance\n\n");
    text.push_str(
        "Benchmark 4 (`protocols.md` §4): band-limited length perturbations (±1.6 mm at 90 and \
         15 Hz at 5 N, variant K3 for VEXAT; ±0.8 mm at 35 Hz over ten forces from 1 to 12 N, \
         variant K12 for VEXAT; HL2002 parameters for EHTM and MAT156) at constant activation \
         from t = 0, path length `l_R,K + x(t)` piecewise linear through the 2048 stored \
         perturbation points, rigid step = the model's reference step, no special \
         initialisation (§6.1). System identification as §4.5–4.7: Welch H1 estimate, band \
         from the squared coherence, spring-damper `K + iωD` fitted to gain and phase on the \
         band, time-domain VAF over all 2048 samples.\n\n",
    );
    let _ = writeln!(
        text,
        "Coherence-squared threshold: **{}** (the published scripts use 0.5, the paper's text \
         says 0.67; §6.1).\n",
        inputs.coherence_threshold
    );
    if let Some(why) = inputs.no_trials {
        let _ = writeln!(
            text,
            "**No impedance trial ran**: {why}. Every impedance metric is `null`.\n"
        );
        return text;
    }
    if inputs.scope == Scope::Smoke {
        text.push_str(
            "*Smoke scope*: only the 90 Hz trial and the first and last trial of the force \
             series ran; the 15 Hz numbers are absent and the series RMSEs cover two trials, \
             so they are not the paper's quantities.\n\n",
        );
    }
    if inputs.kirsch.is_none() {
        text.push_str(
            "No data directory for the comparison curves: the gain, phase and coherence RMSEs \
             against Kirsch Fig 3 are `null`; the stiffness and damping RMSEs use the \
             reference lines as `protocols.md` §4.7 prints them.\n\n",
        );
    }
    our_numbers(&mut text, inputs.models);
    series_table(&mut text, inputs.models);
    paper_comparison(&mut text, inputs.models);
    claims(&mut text, inputs.models);
    if let Some(kirsch) = inputs.kirsch {
        reference_line_check(&mut text, kirsch);
    }
    for figure in inputs.figures {
        let relative = figure.strip_prefix(inputs.out_dir).unwrap_or(figure);
        let name = figure
            .file_stem()
            .map_or(String::new(), |s| s.to_string_lossy().into_owned());
        let _ = writeln!(text, "![{name}]({})\n", relative.display());
    }
    text
}

fn cell(value: Option<f64>, decimals: usize) -> String {
    match value.filter(|v| v.is_finite()) {
        Some(v) => format!("{v:.decimals$}"),
        None => "—".to_string(),
    }
}

fn percent(value: Option<f64>) -> String {
    cell(value.map(|v| 100.0 * v), 1)
}

fn our_numbers(text: &mut String, models: &[ModelAnalysis]) {
    let names: Vec<&str> = models.iter().map(|m| m.model.name()).collect();
    let _ = writeln!(text, "### Our numbers\n");
    let _ = writeln!(text, "| quantity | {} |", names.join(" | "));
    let _ = writeln!(text, "|---|{}", "---|".repeat(names.len()));
    let mut row = |label: &str, value: &dyn Fn(&ModelAnalysis) -> String| {
        let cells: Vec<String> = models.iter().map(value).collect();
        let _ = writeln!(text, "| {label} | {} |", cells.join(" | "));
    };
    for perturbation in [Perturbation::Wide1p6mm90Hz, Perturbation::Narrow1p6mm15Hz] {
        let hz = perturbation.cutoff_hz();
        let m = move |a: &ModelAnalysis| -> Fig3Metrics { a.fig3(perturbation).1.clone() };
        row(&format!("{hz} Hz: nominal force F0 (N)"), &|a| {
            cell(m(a).nominal_force_n, 3)
        });
        row(&format!("{hz} Hz: VAF (%)"), &|a| percent(m(a).vaf));
        row(&format!("{hz} Hz: K (N/mm)"), &|a| {
            cell(m(a).stiffness_n_per_mm, 3)
        });
        row(&format!("{hz} Hz: D (N s/mm)"), &|a| {
            cell(m(a).damping_n_s_per_mm, 4)
        });
        row(&format!("{hz} Hz: analysed band (Hz)"), &|a| {
            let m = m(a);
            format!(
                "{}–{}",
                cell(m.lowest_coherent_hz, 2),
                cell(m.highest_coherent_hz, 2)
            )
        });
        row(&format!("{hz} Hz: gain RMSE (N/mm)"), &|a| {
            cell(m(a).gain_rmse_n_per_mm, 3)
        });
        row(&format!("{hz} Hz: phase RMSE (deg)"), &|a| {
            cell(m(a).phase_rmse_deg, 2)
        });
        row(&format!("{hz} Hz: coherence² RMSE"), &|a| {
            cell(m(a).coherence_rmse, 3)
        });
    }
    row("series: K RMSE vs K_ref (N/mm)", &|a| {
        cell(a.series_metrics.stiffness_rmse_n_per_mm, 3)
    });
    row("series: D RMSE vs D_ref (N s/mm)", &|a| {
        cell(a.series_metrics.damping_rmse_n_s_per_mm, 4)
    });
    row("series: VAF range (%)", &|a| {
        format!(
            "{}–{}",
            percent(a.series_metrics.vaf_min),
            percent(a.series_metrics.vaf_max)
        )
    });
    text.push('\n');
}

fn series_table(text: &mut String, models: &[ModelAnalysis]) {
    let _ = writeln!(text, "### Force series (±0.8 mm, 35 Hz): per trial\n");
    let _ = writeln!(
        text,
        "| model | trial | F0 (N) | K (N/mm) | K_ref(F0) | D (N s/mm) | D_ref(F0) | VAF (%) |"
    );
    let _ = writeln!(text, "|---|---|---|---|---|---|---|---|");
    for model in models {
        for trial in &model.series {
            let f = trial.nominal_force_n;
            let _ = writeln!(
                text,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                model.model,
                trial.id,
                cell(Some(f), 3),
                cell(trial.stiffness_n_per_mm(), 3),
                cell(Some(KIRSCH_STIFFNESS_N_PER_MM.value_at(f)), 3),
                cell(trial.damping_n_s_per_mm(), 4),
                cell(Some(KIRSCH_DAMPING_N_S_PER_MM.value_at(f)), 4),
                percent(trial.vaf()),
            );
        }
    }
    text.push('\n');
}

/// The paper row of one model and number: `(paper, ours, difference, relative)` cells.
fn comparison_cells(number: &PaperNumber, paper: f64, ours: Option<f64>) -> [String; 4] {
    let ours = ours.filter(|v| v.is_finite());
    let relative = ours.map(|o| 100.0 * (o - paper) / paper);
    match number.unit {
        Unit::Percent => [
            format!("{:.0} %", 100.0 * paper),
            format!("{} %", percent(ours)),
            format!("{} pp", cell(ours.map(|o| 100.0 * (o - paper)), 1)),
            format!("{} %", cell(relative, 1)),
        ],
        Unit::Hertz => {
            let paper_bin = (paper / BIN_WIDTH_HZ).round();
            let ours_bin = ours.map(|o| (o / BIN_WIDTH_HZ).round());
            let same_bin = match ours_bin {
                Some(b) if b == paper_bin => "same bin",
                Some(_) => "**other bin**",
                None => "—",
            };
            [
                format!("{paper} Hz (bin {paper_bin})"),
                format!("{} Hz (bin {})", cell(ours, 2), cell(ours_bin, 0)),
                format!("{} Hz, {same_bin}", cell(ours.map(|o| o - paper), 2)),
                format!("{} %", cell(relative, 1)),
            ]
        }
        Unit::Plain(unit, decimals) => [
            format!("{paper} {unit}"),
            format!("{} {unit}", cell(ours, decimals + 1)),
            format!("{} {unit}", cell(ours.map(|o| o - paper), decimals + 1)),
            format!("{} %", cell(relative, 1)),
        ],
    }
}

/// The paper's impedance numbers (`paper_results.md` §5.1–5.3) beside ours, for every model
/// that ran and every number it has.
pub fn paper_comparisons(models: &[ModelAnalysis]) -> Vec<PaperComparison> {
    let mut comparisons = Vec::new();
    for number in paper_numbers() {
        for (paper_index, name) in PAPER_MODELS.iter().enumerate() {
            let ours = models
                .iter()
                .find(|m| m.model == *name)
                .and_then(|m| (number.ours)(m));
            let unit = match number.unit {
                Unit::Percent => " (fraction)".to_string(),
                Unit::Hertz => " (Hz)".to_string(),
                Unit::Plain(unit, _) => format!(" ({unit})"),
            };
            let quantity = format!("{}{unit}", number.quantity);
            comparisons.extend(PaperComparison::new(
                quantity,
                *name,
                number.paper[paper_index],
                ours,
            ));
        }
    }
    comparisons
}

fn paper_comparison(text: &mut String, models: &[ModelAnalysis]) {
    let _ = writeln!(text, "### Against the paper (`paper_results.md` §5)\n");
    let _ = writeln!(
        text,
        "| quantity | model | paper | ours | difference | relative | within 10 % |"
    );
    let _ = writeln!(text, "|---|---|---|---|---|---|---|");
    let (mut compared, mut within_10, mut within_3) = (0, 0, 0);
    for number in paper_numbers() {
        for (paper_index, name) in PAPER_MODELS.iter().enumerate() {
            let Some(model) = models.iter().find(|m| m.model == *name) else {
                continue;
            };
            let paper = number.paper[paper_index];
            let ours = (number.ours)(model).filter(|v| v.is_finite());
            let [p, o, d, r] = comparison_cells(&number, paper, ours);
            let verdict = match ours.map(|o| ((o - paper) / paper).abs()) {
                Some(relative) => {
                    compared += 1;
                    within_10 += usize::from(relative <= 0.10);
                    within_3 += usize::from(relative <= 0.03);
                    if relative <= 0.10 { "yes" } else { "**no**" }
                }
                None => "—",
            };
            let _ = writeln!(
                text,
                "| {} | {name} | {p} | {o} | {d} | {r} | {verdict} |",
                number.quantity
            );
        }
    }
    let _ = writeln!(
        text,
        "\n{compared} numbers compared: {within_10} within 10 %, {within_3} within 3 % of the \
         paper (`protocols.md` §6.1: a faithful reproduction gets all 27 within 10 %, 24 \
         within 3 %, and the lowest coherent frequencies in the paper's bins).\n"
    );
}

/// A claim row: the paper's statement, what we get, and whether it holds (`None`: not
/// evaluated for want of trials).
fn claim_row(text: &mut String, claim: &str, ours: String, holds: Option<bool>) {
    let verdict = match holds {
        Some(true) => "holds",
        Some(false) => "**does not hold**",
        None => "not evaluated",
    };
    let _ = writeln!(text, "| {claim} | {ours} | {verdict} |");
}

fn both<A, B>(a: Option<A>, b: Option<B>) -> Option<(A, B)> {
    Some((a?, b?))
}

/// The slope of the least-squares line through a model's `(F0, value)` series points.
fn series_slope(
    model: &ModelAnalysis,
    value: fn(&super::analysis::TrialAnalysis) -> Option<f64>,
) -> Option<f64> {
    let points: Vec<(f64, f64)> = model
        .series
        .iter()
        .filter_map(|t| Some((t.nominal_force_n, value(t)?)))
        .collect();
    least_squares_line(&points).map(|l| l.slope)
}

/// The mean over the series of `value / reference(F0)`.
fn mean_ratio(
    model: &ModelAnalysis,
    value: fn(&super::analysis::TrialAnalysis) -> Option<f64>,
    reference: &ReferenceLine,
) -> Option<f64> {
    let ratios: Vec<f64> = model
        .series
        .iter()
        .filter_map(|t| Some(value(t)? / reference.value_at(t.nominal_force_n)))
        .collect();
    (!ratios.is_empty()).then(|| ratios.iter().sum::<f64>() / ratios.len() as f64)
}

fn claims(text: &mut String, models: &[ModelAnalysis]) {
    use super::analysis::TrialAnalysis as T;
    let _ = writeln!(text, "### The paper's qualitative claims\n");
    let _ = writeln!(text, "| paper says | we get | verdict |");
    let _ = writeln!(text, "|---|---|---|");
    let model = |name: &str| models.iter().find(|m| m.model == name);
    for m in models {
        let vaf = both(m.wide_metrics.vaf, m.narrow_metrics.vaf);
        let gain = both(
            m.wide_metrics.gain_rmse_n_per_mm,
            m.narrow_metrics.gain_rmse_n_per_mm,
        );
        let (claim, holds) = match m.model.name() {
            "mat156" => (
                "MAT156: from 90 to 15 Hz the VAF rises and the gain error falls (Fig D.12)",
                both(vaf, gain).map(|((v90, v15), (g90, g15))| v15 > v90 && g15 < g90),
            ),
            "ehtm" => (
                "EHTM: from 90 to 15 Hz the VAF falls a lot (60 → 38 %)",
                vaf.map(|(v90, v15)| v90 - v15 > 0.1),
            ),
            "vexat" => (
                "VEXAT: from 90 to 15 Hz the VAF falls a little and the gain error falls",
                both(vaf, gain)
                    .map(|((v90, v15), (g90, g15))| v15 < v90 && v90 - v15 < 0.25 && g15 < g90),
            ),
            // The paper makes no claim about any other model.
            _ => continue,
        };
        let ours = format!(
            "VAF {} → {} %, gain RMSE {} → {} N/mm",
            percent(m.wide_metrics.vaf),
            percent(m.narrow_metrics.vaf),
            cell(m.wide_metrics.gain_rmse_n_per_mm, 2),
            cell(m.narrow_metrics.gain_rmse_n_per_mm, 2)
        );
        claim_row(text, claim, ours, holds);
    }
    for m in models {
        let band = both(
            m.narrow_metrics.lowest_coherent_hz,
            m.narrow_metrics.highest_coherent_hz,
        );
        claim_row(
            text,
            &format!("{}: at 15 Hz the whole band 4–15 Hz is coherent", m.model),
            band.map_or("—".to_string(), |(lo, hi)| {
                format!("band {lo:.2}–{hi:.2} Hz")
            }),
            band.map(|(lo, hi)| lo < 4.0 && hi > 14.0),
        );
    }
    if let Some(m) = model("mat156") {
        let k_slope = series_slope(m, T::stiffness_n_per_mm);
        let d_slope = series_slope(m, T::damping_n_s_per_mm);
        let low = mean_ratio(m, T::stiffness_n_per_mm, &KIRSCH_STIFFNESS_N_PER_MM);
        claim_row(
            text,
            "MAT156: stiffness very low (~0) compared with the data (Fig 9)",
            format!("mean K/K_ref {}", cell(low, 2)),
            low.map(|r| r < 0.25),
        );
        claim_row(
            text,
            "MAT156: stiffness independent of force (Fig 9)",
            format!(
                "slope {} N/mm per N (K_ref slope {:.3})",
                cell(k_slope, 4),
                KIRSCH_STIFFNESS_N_PER_MM.slope
            ),
            k_slope.map(|s| s.abs() < 0.1 * KIRSCH_STIFFNESS_N_PER_MM.slope),
        );
        let ratio = d_slope.map(|s| s / KIRSCH_DAMPING_N_S_PER_MM.slope);
        claim_row(
            text,
            "MAT156: damping rises ~4× faster with force than the data (Fig 9)",
            format!("slope ratio to D_ref {}", cell(ratio, 2)),
            ratio.map(|r| (3.0..=5.0).contains(&r)),
        );
    }
    if let Some(m) = model("ehtm") {
        let k = mean_ratio(m, T::stiffness_n_per_mm, &KIRSCH_STIFFNESS_N_PER_MM);
        let d = mean_ratio(m, T::damping_n_s_per_mm, &KIRSCH_DAMPING_N_S_PER_MM);
        claim_row(
            text,
            "EHTM: stiffness much larger than the data, damping larger (Fig 9)",
            format!("mean K/K_ref {}, mean D/D_ref {}", cell(k, 2), cell(d, 2)),
            both(k, d).map(|(k, d)| k > 2.0 && d > 1.0),
        );
    }
    if let Some(m) = model("vexat") {
        let k = series_slope(m, T::stiffness_n_per_mm).map(|s| s / KIRSCH_STIFFNESS_N_PER_MM.slope);
        let d = series_slope(m, T::damping_n_s_per_mm).map(|s| s / KIRSCH_DAMPING_N_S_PER_MM.slope);
        claim_row(
            text,
            "VEXAT: stiffness and damping closely follow the data (Fig 9)",
            format!(
                "slope ratios to K_ref {}, to D_ref {}",
                cell(k, 2),
                cell(d, 2)
            ),
            both(k, d).map(|(k, d)| (k - 1.0).abs() < 0.5 && (d - 1.0).abs() < 0.5),
        );
    }
    for m in models {
        let vaf = m.wide_metrics.vaf;
        claim_row(
            text,
            &format!(
                "{}: the 90 Hz VAF lies {} Kirsch's 78–99 % (the paper: only VEXAT's inside)",
                m.model,
                if m.model == "vexat" {
                    "inside"
                } else {
                    "outside"
                }
            ),
            format!("{} %", percent(vaf)),
            vaf.map(|v| {
                let inside = (KIRSCH_VAF_RANGE.0..=KIRSCH_VAF_RANGE.1).contains(&v);
                inside == (m.model == "vexat")
            }),
        );
    }
    text.push_str(
        "\nVerdict rules: \"a lot\" = more than 10 percentage points, \"a little\" = less than \
         25; \"very low\" = K/K_ref below 0.25 on average; \"independent of force\" = a slope \
         under a tenth of K_ref's; \"~4×\" = a slope ratio between 3 and 5; \"much larger\" = \
         K/K_ref above 2 on average; \"closely follows\" = slope ratios within 0.5 of 1.\n\n",
    );
}

fn reference_line_check(text: &mut String, kirsch: &KirschData) {
    let (stiffness, damping) = kirsch.fig12_pooled();
    let line = |points: &[(f64, f64)]| {
        least_squares_line(points).map_or("—".to_string(), |l| {
            format!("{:.6} F + {:.6}", l.slope, l.intercept)
        })
    };
    let _ = writeln!(
        text,
        "Reference lines: least squares through the {} pooled Kirsch Fig 12 stiffness points \
         gives K = {} N/mm (§4.7: {} F + {}), through the {} damping points D = {} N s/mm \
         (§4.7: {} F + {}); the metrics use the §4.7 lines.\n",
        stiffness.len(),
        line(&stiffness),
        KIRSCH_STIFFNESS_N_PER_MM.slope,
        KIRSCH_STIFFNESS_N_PER_MM.intercept,
        damping.len(),
        line(&damping),
        KIRSCH_DAMPING_N_S_PER_MM.slope,
        KIRSCH_DAMPING_N_S_PER_MM.intercept,
    );
}
