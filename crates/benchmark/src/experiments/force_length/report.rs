//! The force-length section of `report.md`: our numbers per model, the paper's values beside
//! them, the paper's qualitative claims with whether they hold, and the points of the curves.

use std::fmt::Write as _;

use muscle::ModelId;

use crate::experiment::Scope;

use super::analysis::peak;
use super::testing_data::{ForceLengthData, Source};
use super::{AGREEMENT_THRESHOLD_FO, BIN_WIDTH_NORM, DataComparison, ModelForceLength};

/// The comparisons with data that are skipped without a data directory.
pub(super) const DATA_COMPARISONS: [&str; 4] = [
    "active f-l RMSE",
    "passive f-l RMSE",
    "sub-maximal peak shift against RW1969 d05",
    "length range where each model follows the active testing data",
];

/// The paper's range outside which the EHTM deviates (Fig 3 caption), `l_o`.
const PAPER_EHTM_RANGE_CAPTION: (f64, f64) = (0.67, 1.14);
/// The paper's text (§3.2): deviation below 0.57 and above 0.81 `l_o`.
const PAPER_EHTM_RANGE_TEXT: (f64, f64) = (0.57, 0.81);
/// "Similar" RMSEs: the largest and smallest differ by at most this, `f_o`.
const SIMILAR_RMSE_SPREAD_FO: f64 = 0.05;
/// "The same" passive path length change or stiffness at `f_o`: spread over mean at most this.
const SAME_RELATIVE_SPREAD: f64 = 0.10;

fn number(value: Option<f64>, digits: usize) -> String {
    value
        .filter(|v| v.is_finite())
        .map_or_else(|| "—".to_string(), |v| format!("{v:.digits$}"))
}

fn holds(condition: bool) -> &'static str {
    if condition { "holds" } else { "does not hold" }
}

fn range_text(range: Option<(f64, f64)>) -> String {
    range.map_or_else(|| "—".to_string(), |(a, b)| format!("{a:.3}–{b:.3}"))
}

/// A per-model row: the label and one cell per model.
fn row(out: &mut String, label: &str, cells: impl IntoIterator<Item = String>) {
    let cells: Vec<String> = cells.into_iter().collect();
    let _ = writeln!(out, "| {label} | {} |", cells.join(" | "));
}

/// The section.
pub(super) fn section(
    models: &[ModelForceLength],
    comparisons: &[Option<DataComparison>],
    data: Option<&ForceLengthData>,
    figure_written: bool,
    scope: Scope,
) -> String {
    let mut out = String::from("## Force-length (Benchmark 1, paper Fig 3, variant HL1997)\n\n");
    out.push_str(
        "Isometric trials at maximal activation (n = 0.4 … 1.8) and at the sub-maximal level \
         (n = 0.9 … 1.3), and a passive ramp n = 0.4 → 1.8 over 2 s (`protocols.md` §1). Each \
         isometric trial is read at t_B = 1.91 s (first sample after 0.95·T); its active force is \
         the total force minus the passive ramp's force at the trial's final CE length. CE lengths \
         are over the along-fibre l_o = 47.9621 mm for every model (§0.6), forces over \
         f_o = 40.568189 N.\n\n",
    );
    if scope == Scope::Smoke {
        out.push_str(
            "**Smoke run**: only a few of the trials ran; the numbers are not the benchmark's.\n\n",
        );
    }
    if data.is_none() {
        out.push_str(
            "**No experimental data directory**: the RMSEs, the sub-maximal peak shift and the \
             agreement ranges are skipped (null in `summary.json`); only model-only numbers follow.\n\n",
        );
    }
    if figure_written {
        out.push_str("![Fig 3: force-length](force_length/fig3.png)\n\n");
    }
    our_numbers(&mut out, models, comparisons);
    paper_comparison(&mut out, models, comparisons);
    claims(&mut out, models, comparisons, data);
    bins_table(&mut out, models, comparisons);
    points_table(&mut out, models);
    notes(&mut out);
    out
}

fn header(out: &mut String, first: &str, models: &[ModelForceLength]) {
    let names: Vec<&str> = models.iter().map(|m| m.model.display_name()).collect();
    let _ = writeln!(out, "| {first} | {} |", names.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(models.len()));
}

fn our_numbers(
    out: &mut String,
    models: &[ModelForceLength],
    comparisons: &[Option<DataComparison>],
) {
    out.push_str("### Our results\n\n");
    header(out, "quantity", models);
    let per_comparison = |f: &dyn Fn(&DataComparison) -> Option<f64>, digits| {
        comparisons
            .iter()
            .map(|c| number(c.as_ref().and_then(f), digits))
            .collect::<Vec<_>>()
    };
    let per_model = |f: &dyn Fn(&ModelForceLength) -> Option<f64>, digits| {
        models
            .iter()
            .map(|m| number(f(m), digits))
            .collect::<Vec<_>>()
    };
    row(
        out,
        "active RMSE, pooled testing points (f_o)",
        per_comparison(&|c| c.active_rmse_fo, 4),
    );
    for source in Source::ALL {
        let label = format!("active RMSE, {} only (f_o)", source.label());
        let cells = per_comparison(
            &|c| {
                c.active_rmse_by_source_fo
                    .iter()
                    .find(|(s, _)| *s == source)
                    .and_then(|(_, r)| *r)
            },
            4,
        );
        row(out, &label, cells);
    }
    row(
        out,
        "passive RMSE vs RSHB2009 (f_o)",
        per_comparison(&|c| c.passive_rmse_fo, 4),
    );
    row(
        out,
        "total force of the n = 1.0 maximal trial at t_B (f_o)",
        per_model(&|m| m.isometric_force_at_optimum_fo(), 4),
    );
    row(
        out,
        "passive force at l~ = 1 (f_o)",
        per_model(&|m| m.passive.force_at(1.0), 4),
    );
    row(
        out,
        "peak of the maximal points, l~",
        per_model(&|m| peak(&m.maximal_pairs()).map(|p| p.0), 3),
    );
    row(
        out,
        "peak of the sub-maximal points, l~",
        per_model(&|m| peak(&m.submaximal_pairs()).map(|p| p.0), 3),
    );
    row(
        out,
        "sub-maximal minus maximal peak length, l~",
        per_model(&|m| own_peak_shift(m), 3),
    );
    row(
        out,
        "sub-maximal peak shift l~_peak(RW d05) − l~_peak(model)",
        per_comparison(&|c| c.submax_peak_shift_norm, 3),
    );
    let ranges: Vec<String> = comparisons
        .iter()
        .map(|c| range_text(c.as_ref().and_then(|c| c.agreement_range_norm)))
        .collect();
    row(
        out,
        "range following the active data (bin RMSE ≤ 0.1 f_o), l~",
        ranges,
    );
    row(
        out,
        "CE length where passive force reaches f_o, l~",
        per_model(&|m| m.passive_ce_at_fo().map(|c| c.length), 3),
    );
    row(
        out,
        "passive CE stiffness at f_o (f_o/l_o)",
        per_model(&|m| m.passive_ce_at_fo().map(|c| c.slope), 2),
    );
    row(
        out,
        "path length change from l_R* where passive force reaches f_o (mm)",
        per_model(&|m| m.passive_path_at_fo().map(|c| c.length), 2),
    );
    row(
        out,
        "passive path stiffness at f_o (f_o/mm)",
        per_model(&|m| m.passive_path_at_fo().map(|c| c.slope), 4),
    );
    row(
        out,
        "activation at t_B of the sub-maximal trials",
        per_model(&|m| m.submaximal.first().map(|p| p.activation), 6),
    );
    out.push('\n');
}

fn own_peak_shift(model: &ModelForceLength) -> Option<f64> {
    let submaximal = peak(&model.submaximal_pairs())?;
    let maximal = peak(&model.maximal_pairs())?;
    Some(submaximal.0 - maximal.0)
}

fn paper_comparison(
    out: &mut String,
    models: &[ModelForceLength],
    comparisons: &[Option<DataComparison>],
) {
    out.push_str("### Paper (`paper_results.md` §2) and ours\n\n");
    out.push_str("| quantity | model | paper | ours | difference |\n|---|---|---|---|---|\n");
    for (model, comparison) in models.iter().zip(comparisons) {
        let name = model.model.display_name();
        let c = comparison.as_ref();
        let _ = writeln!(
            out,
            "| active f-l RMSE (f_o) | {name} | figure-only (\"similar\" for all three) | {} | not printed in the paper's text |",
            number(c.and_then(|c| c.active_rmse_fo), 4)
        );
        let _ = writeln!(
            out,
            "| passive f-l RMSE vs RSHB2009 (f_o) | {name} | figure-only | {} | not printed in the paper's text |",
            number(c.and_then(|c| c.passive_rmse_fo), 4)
        );
        let activation = model.submaximal.first().map(|p| p.activation);
        let target = 0.643424;
        let _ = writeln!(
            out,
            "| sub-maximal activation (decks; EHTM excitation 0.474191 → q) | {name} | {target} | {} | {} |",
            number(activation, 6),
            number(activation.map(|a| a - target), 6)
        );
        let _ = writeln!(
            out,
            "| shift of the sub-maximal peak to longer lengths (l~) | {name} | none | {} (sub-maximal − maximal peak) | — |",
            number(own_peak_shift(model), 3)
        );
        if model.model == ModelId::EHTM {
            let range = c.and_then(|c| c.agreement_range_norm);
            let (caption, text) = (PAPER_EHTM_RANGE_CAPTION, PAPER_EHTM_RANGE_TEXT);
            let _ = writeln!(
                out,
                "| range where the EHTM follows the testing data (l~) | EHTM | {:.2}–{:.2} (caption); deviates below {:.2} and above {:.2} (text) | {} | {} |",
                caption.0,
                caption.1,
                text.0,
                text.1,
                range_text(range),
                range.map_or_else(
                    || "—".to_string(),
                    |(a, b)| format!(
                        "lower {:+.3}, upper {:+.3} (vs caption)",
                        a - caption.0,
                        b - caption.1
                    )
                )
            );
        }
    }
    out.push('\n');
}

fn claims(
    out: &mut String,
    models: &[ModelForceLength],
    comparisons: &[Option<DataComparison>],
    data: Option<&ForceLengthData>,
) {
    out.push_str(
        "### The paper's qualitative claims\n\n| claim | ours | verdict |\n|---|---|---|\n",
    );
    let names: Vec<&str> = models.iter().map(|m| m.model.display_name()).collect();
    let listed = |values: &[Option<f64>], digits: usize| {
        names
            .iter()
            .zip(values)
            .map(|(n, v)| format!("{n} {}", number(*v, digits)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let rmse: Vec<Option<f64>> = comparisons
        .iter()
        .map(|c| c.as_ref().and_then(|c| c.active_rmse_fo))
        .collect();
    let not_evaluated = "not evaluated (no data)";
    let all_rmse: Option<Vec<f64>> = rmse.iter().copied().collect();
    let verdict = all_rmse.as_ref().map_or(not_evaluated, |r| {
        let spread =
            r.iter().copied().fold(f64::MIN, f64::max) - r.iter().copied().fold(f64::MAX, f64::min);
        holds(spread <= SIMILAR_RMSE_SPREAD_FO)
    });
    let _ = writeln!(
        out,
        "| all three models have a similar accuracy against the active testing data (criterion: RMSEs within {SIMILAR_RMSE_SPREAD_FO} f_o) | active RMSE {} f_o | {verdict} |",
        listed(&rmse, 4)
    );
    let ehtm = models.iter().position(|m| m.model == ModelId::EHTM);
    let ehtm_highest = ehtm
        .zip(all_rmse.as_ref())
        .map(|(e, r)| r.iter().enumerate().all(|(i, v)| i == e || *v < r[e]));
    let _ = writeln!(
        out,
        "| the EHTM's f_L \"leads to a higher RMSE than the other models\" (§3.2) | active RMSE {} f_o | {} |",
        listed(&rmse, 4),
        ehtm_highest.map_or(not_evaluated, holds)
    );
    ehtm_range_claim(out, models, comparisons, data, &names);
    shift_claims(out, models, comparisons, data, &names);
    compliance_claims(out, models, &names);
    out.push('\n');
}

fn ehtm_range_claim(
    out: &mut String,
    models: &[ModelForceLength],
    comparisons: &[Option<DataComparison>],
    data: Option<&ForceLengthData>,
    names: &[&str],
) {
    let ranges: Vec<Option<(f64, f64)>> = comparisons
        .iter()
        .map(|c| c.as_ref().and_then(|c| c.agreement_range_norm))
        .collect();
    let text = names
        .iter()
        .zip(&ranges)
        .map(|(n, r)| format!("{n} {}", range_text(*r)))
        .collect::<Vec<_>>()
        .join(", ");
    let longest = data.and_then(|d| {
        d.active
            .iter()
            .map(|p| p.ce_length_norm)
            .fold(None, |m: Option<f64>, l| Some(m.map_or(l, |m| m.max(l))))
    });
    // The EHTM deviates where the others do not: on each side, its range ends before each
    // other model's.
    let ehtm = models.iter().position(|m| m.model == ModelId::EHTM);
    let sides = ehtm.and_then(|e| {
        let own = ranges[e]?;
        let others: Vec<(f64, f64)> = ranges
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != e)
            .map(|(_, r)| *r)
            .collect::<Option<_>>()?;
        Some((
            others.iter().all(|o| own.0 > o.0),
            others.iter().all(|o| own.1 < o.1),
        ))
    });
    let verdict = sides.map_or_else(
        || "not evaluated".to_string(),
        |(short, long)| {
            format!(
                "short lengths: {}; long lengths: {} (the testing data end at l~ = {})",
                holds(short),
                holds(long),
                number(longest, 3)
            )
        },
    );
    let _ = writeln!(
        out,
        "| the maximal curves follow the testing data closely, \"though the EHTM deviates where l~ is outside 0.67–1.14\" (caption; text: below 0.57 and above 0.81) | ranges where the bin RMSE (bins of {BIN_WIDTH_NORM} l_o) stays ≤ {AGREEMENT_THRESHOLD_FO} f_o around l_o: {text}; see the bin table | {verdict} |"
    );
}

fn shift_claims(
    out: &mut String,
    models: &[ModelForceLength],
    comparisons: &[Option<DataComparison>],
    data: Option<&ForceLengthData>,
    names: &[&str],
) {
    let own: Vec<Option<f64>> = models.iter().map(own_peak_shift).collect();
    let experimental = data.and_then(|d| {
        let maximal = peak(&d.active_pairs(Some(Source::RackWestbury1969)))?;
        Some(peak(&d.submaximal)?.0 - maximal.0)
    });
    let own_text = names
        .iter()
        .zip(&own)
        .map(|(n, v)| format!("{n} {}", number(*v, 3)))
        .collect::<Vec<_>>()
        .join(", ");
    // No model shows the shift: each model's own shift is below half the experimental one (or,
    // without data, below half the sub-maximal grid spacing of 0.1 n).
    let half = experimental.unwrap_or(0.1) / 2.0;
    let none_shift = own.iter().all(|s| s.is_some_and(|s| s < half));
    let _ = writeln!(
        out,
        "| \"none of the models show a shift in the peak of the active force-length relation with sub-maximal activation\" (RW1969 5/s vs 35/s peak: {} l~) | sub-maximal minus maximal peak length {own_text} (criterion: below half the experimental shift, {half:.3}) | {} |",
        number(experimental, 3),
        holds(none_shift)
    );
    let shifts: Vec<Option<f64>> = comparisons
        .iter()
        .map(|c| c.as_ref().and_then(|c| c.submax_peak_shift_norm))
        .collect();
    let all: Option<Vec<f64>> = shifts.iter().copied().collect();
    let verdict = all.map_or("not evaluated (no data)", |s| {
        holds(s.iter().all(|v| v.abs() > 0.05))
    });
    let text = names
        .iter()
        .zip(&shifts)
        .map(|(n, v)| format!("{n} {}", number(*v, 3)))
        .collect::<Vec<_>>()
        .join(", ");
    let _ = writeln!(
        out,
        "| \"the sub-maximal active force-length relation of each model has a peak that deviates from the experimental data\" | l~_peak(RW d05) − l~_peak(model sub-max): {text} (criterion: more than 0.05, half the grid spacing) | {verdict} |"
    );
}

fn compliance_claims(out: &mut String, models: &[ModelForceLength], names: &[&str]) {
    let stiffness: Vec<Option<f64>> = models
        .iter()
        .map(|m| m.passive_ce_at_fo().map(|c| c.slope))
        .collect();
    let mat156 = models.iter().position(|m| m.model == ModelId::MAT156);
    let verdict = mat156.and_then(|i| {
        let own = stiffness[i]?;
        let others: Option<Vec<f64>> = stiffness
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, s)| *s)
            .collect();
        Some(holds(others?.iter().all(|o| own < *o)))
    });
    let text = names
        .iter()
        .zip(&stiffness)
        .map(|(n, v)| format!("{n} {}", number(*v, 2)))
        .collect::<Vec<_>>()
        .join(", ");
    let _ = writeln!(
        out,
        "| \"the MAT_156's CE is more compliant than the other two models\" | passive CE stiffness at f_o (f_o/l_o): {text} | {} |",
        verdict.unwrap_or("not evaluated")
    );
    let change: Vec<Option<f64>> = models
        .iter()
        .map(|m| m.passive_path_at_fo().map(|c| c.length))
        .collect();
    let path_stiffness: Vec<Option<f64>> = models
        .iter()
        .map(|m| m.passive_path_at_fo().map(|c| c.slope))
        .collect();
    let spread = |values: &[Option<f64>]| -> Option<f64> {
        let v: Vec<f64> = values.iter().copied().collect::<Option<_>>()?;
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let range =
            v.iter().copied().fold(f64::MIN, f64::max) - v.iter().copied().fold(f64::MAX, f64::min);
        Some(range / mean.abs())
    };
    let verdict = spread(&change).zip(spread(&path_stiffness)).map_or_else(
        || "not evaluated (a passive ramp never reaches f_o)".to_string(),
        |(length, stiffness)| {
            format!(
                "length: {} (spread {:.1} %); stiffness: {} (spread {:.1} %)",
                holds(length <= SAME_RELATIVE_SPREAD),
                length * 100.0,
                holds(stiffness <= SAME_RELATIVE_SPREAD),
                stiffness * 100.0
            )
        },
    );
    let listed = |values: &[Option<f64>], digits: usize| {
        names
            .iter()
            .zip(values)
            .map(|(n, v)| format!("{n} {}", number(*v, digits)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        out,
        "| the passive curves \"give all three muscle-tendon complexes the same length and stiffness when f_PE = f_o\" | path length change from l_R* at f_o (mm): {}; path stiffness there (f_o/mm): {} (criterion: max − min within {:.0} % of the mean) | {verdict} |",
        listed(&change, 2),
        listed(&path_stiffness, 4),
        SAME_RELATIVE_SPREAD * 100.0
    );
}

fn bins_table(
    out: &mut String,
    models: &[ModelForceLength],
    comparisons: &[Option<DataComparison>],
) {
    let Some(first) = comparisons.iter().flatten().next() else {
        return;
    };
    let _ = writeln!(
        out,
        "### Active residuals by testing length (bins of {BIN_WIDTH_NORM} l_o; RMSE in f_o)\n"
    );
    header(out, "bin centre (points)", models);
    for (i, bin) in first.bins.iter().enumerate().filter(|(_, b)| b.points > 0) {
        let cells = comparisons.iter().map(|c| {
            number(
                c.as_ref()
                    .and_then(|c| c.bins.get(i))
                    .and_then(|b| b.rmse_fo),
                3,
            )
        });
        row(
            out,
            &format!("{:.2} ({})", bin.centre_norm, bin.points),
            cells,
        );
    }
    out.push('\n');
}

fn points_table(out: &mut String, models: &[ModelForceLength]) {
    out.push_str("### Active force-length points (l~ at t_B, f_A = total − passive, f_o)\n\n");
    let names: Vec<String> = models
        .iter()
        .map(|m| {
            format!(
                "{} l~ | {} f_A",
                m.model.display_name(),
                m.model.display_name()
            )
        })
        .collect();
    let _ = writeln!(out, "| trial | n | {} |", names.join(" | "));
    let _ = writeln!(out, "|---|---|{}", "---|---|".repeat(models.len()));
    let Some(first) = models.first() else {
        return;
    };
    let kinds = [
        ("maximal", &first.maximal),
        ("sub-maximal", &first.submaximal),
    ];
    for (label, points) in kinds {
        for (i, p) in points.iter().enumerate() {
            let cells: Vec<String> = models
                .iter()
                .map(|m| {
                    let list = if label == "maximal" {
                        &m.maximal
                    } else {
                        &m.submaximal
                    };
                    list.get(i).map_or_else(
                        || "— | —".to_string(),
                        |q| format!("{:.4} | {:.4}", q.ce_length_norm, q.active_force_fo),
                    )
                })
                .collect();
            let _ = writeln!(
                out,
                "| {label} | {:.1} | {} |",
                p.nominal_length_norm,
                cells.join(" | ")
            );
        }
    }
    out.push('\n');
}

fn notes(out: &mut String) {
    out.push_str(
        "Notes. Rode et al. 2009: the passive force at a total-force length is interpolated \
         linearly from the passive points, 0 below the first, linearly extrapolated above the \
         last (S4, S5 end 0.03–0.09 mm beyond their passive points); the length of the largest \
         active force of each series is l~ = 1. Rack & Westbury: both axes over the d35 peak \
         (4.3433 cm, 2.08309 kg). Model curves are interpolated linearly and extrapolated \
         linearly (maximal active curve over its 15 points, passive curve over every sample of \
         the ramp). The agreement range and the verdict thresholds are this report's own \
         criteria (stated in each row); the paper gives these claims from its figure only.\n",
    );
}
