//! The force-velocity section of `report.md`: our numbers beside the paper's
//! (`paper_results.md` §3) and the paper's qualitative claims, each with its verdict.

use std::fmt::Write as _;

use crate::experiment::{PaperComparison, Scope};

use super::analysis::JoyceRackFits;
use super::results::ModelResults;
use super::testing_data::{
    ForceVelocityData, JOYCE_RACK_SUBMAX_VMAX_FRACTION, JOYCE_RACK_VMAX_MM_PER_S,
};
use super::trials::TIME_SERIES_TRIALS;

/// The paper's sub-maximal maximum shortening velocities (Section 3.3), `v_max`: MAT156 has
/// no number ("unaffected", about −1).
const PAPER_SUBMAX_VMAX: [(&str, Option<f64>); 3] = [
    ("mat156", None),
    ("ehtm", Some(-0.26)),
    ("vexat", Some(-0.56)),
];

/// The independent reproduction of `protocols.md` §6.2, `v_max`.
const REPRODUCTION_SUBMAX_VMAX: [(&str, f64); 3] =
    [("mat156", -0.99), ("ehtm", -0.258), ("vexat", -0.556)];

/// The paper's rounded Joyce & Rack 4/s value, `v_max`.
const PAPER_JOYCE_RACK_SUBMAX_VMAX: f64 = -0.50;

/// The Joyce & Rack 4/s `v_max` of the benchmark's script, mm/s.
const SCRIPT_JOYCE_RACK_4_VMAX_MM_PER_S: f64 = 92.44;

/// The sub-maximal isometric tension the paper says was targeted, `f_o`.
const PAPER_SUBMAX_ISOMETRIC_FO: f64 = 0.22;

/// The paper's estimate of the fully active VEXAT CE length at the HL97 reference, `l_o`.
const PAPER_REFERENCE_CE_LENGTH_NORM: f64 = 0.75;

/// Two values within this ratio of each other count as "similar".
const SIMILAR_RATIO: f64 = 1.5;

/// A model's lasting force change counts as "not developed" below this fraction of the
/// recorded one.
const LASTING_CHANGE_FRACTION: f64 = 0.5;

/// A model's sub-maximal eccentric branch "levels off" when its slope over Joyce & Rack's
/// 4/s lengthening range is below this fraction of theirs.
const LEVELS_OFF_FRACTION: f64 = 0.5;

/// MAT156 counts as "unaffected by activation" when its sub-maximal `v_max` is within this
/// of −1 `v_max`.
const UNAFFECTED_TOLERANCE: f64 = 0.05;

/// What the report is written from.
#[derive(Debug, Clone, Copy)]
pub struct ReportInputs<'a> {
    /// The models' results, in run order.
    pub models: &'a [ModelResults],
    /// The experimental data, if found.
    pub data: Option<&'a ForceVelocityData>,
    /// The Hill fits of Joyce & Rack's curves, if there are data.
    pub joyce_rack: Option<&'a JoyceRackFits>,
    /// Which trials ran.
    pub scope: Scope,
    /// The figure's path relative to the output directory, if it was written.
    pub figure: Option<&'a str>,
}

fn num(value: Option<f64>) -> String {
    value.map_or_else(|| "—".to_string(), |v| format!("{v:.3}"))
}

/// `ours − paper` and the relative difference.
fn difference(ours: Option<f64>, reference: Option<f64>) -> String {
    match (ours, reference) {
        (Some(o), Some(r)) if r != 0.0 => {
            format!("{:+.3} ({:+.1} %)", o - r, 100.0 * (o - r) / r.abs())
        }
        _ => "—".to_string(),
    }
}

fn lookup<T: Copy>(table: &[(&str, T)], model: &str) -> Option<T> {
    table.iter().find(|(m, _)| *m == model).map(|(_, v)| *v)
}

/// The skipped comparisons of a run without data.
pub fn skipped_without_data(models: &[ModelResults]) -> Vec<String> {
    let names: Vec<&str> = models.iter().map(|m| m.model.name()).collect();
    let reason = "no experimental data directory";
    vec![
        format!(
            "force_velocity: force-velocity RMSE vs SBL1996/BSL1996/JR1969 ({}): {reason}",
            names.join(", ")
        ),
        format!(
            "force_velocity: time-series RMSE vs HL1997 Fig 1A ({}): {reason}",
            names.join(", ")
        ),
        format!(
            "force_velocity: sub-maximal eccentric slope vs JR1969 4/s ({}): {reason}",
            names.join(", ")
        ),
    ]
}

/// The section's Markdown.
pub fn markdown(inputs: &ReportInputs<'_>) -> String {
    let mut text = String::from("## Force-velocity (HL1997)\n\n");
    let scope = match inputs.scope {
        Scope::Full => "all 28 ramps (14 maximal, 14 sub-maximal) and both isometric trials",
        Scope::Smoke => {
            "the smoke subset (8 ramps and both isometric trials): curves of two points each"
        }
    };
    let _ = writeln!(
        text,
        "Trials: {scope}; activation at 0.342 s, ramps ending at the HL97 reference length, \
         output every 0.01 s (`protocols.md` §2). Forces over the model `f_o` = 40.568 N, \
         experimental HL97 traces over 41.6618 N, points `(f − f_passive)/f_o` (§2.3).\n"
    );
    if inputs.data.is_none() {
        text.push_str(
            "**No experimental data directory**: the comparisons with the testing data and the \
             HL97 traces are skipped (null in `summary.json`); the model-only metrics are below.\n\n",
        );
    }
    vmax_table(&mut text, inputs);
    curve_table(&mut text, inputs);
    time_series_table(&mut text, inputs);
    claims_table(&mut text, inputs);
    if let Some(figure) = inputs.figure {
        let _ = writeln!(text, "![Force-velocity, paper Fig 4 style]({figure})\n");
    }
    text
}

/// Why the sub-maximal isometric force is below the paper's 0.22 `f_o`.
const SUBMAX_LEVEL_NOTE: &str = "the level is Joyce & Rack's force ratio 0.2156, applied where \
                                 f_L < 1 (ambiguity 6)";

/// The numbers the paper prints beside ours: the sub-maximal `v_max` fraction (EHTM, VEXAT;
/// MAT_156's "unaffected" has no number), the sub-maximal isometric force it aims at, and
/// VEXAT's CE length at `l_R*`.
pub fn paper_comparisons(inputs: &ReportInputs<'_>) -> Vec<PaperComparison> {
    let mut comparisons = Vec::new();
    let mut push = |quantity: &str, model: &str, paper: Option<f64>, ours, note: &str| {
        let comparison = paper.and_then(|paper| PaperComparison::new(quantity, model, paper, ours));
        comparisons.extend(comparison.map(|c| c.with_note(note)));
    };
    for model in inputs.models {
        let name = model.model.name();
        push(
            "sub-maximal v_max (v_max)",
            name,
            lookup(&PAPER_SUBMAX_VMAX, name).flatten(),
            model.submax_vmax_fraction(),
            "",
        );
        push(
            "sub-maximal isometric force (f_o)",
            name,
            Some(PAPER_SUBMAX_ISOMETRIC_FO),
            Some(model.isometric_force_submax_fo),
            SUBMAX_LEVEL_NOTE,
        );
        if name == "vexat" {
            push(
                "CE length at l_R*, fully active (l_o)",
                name,
                Some(PAPER_REFERENCE_CE_LENGTH_NORM),
                model.ce_length_isometric_max_norm,
                "",
            );
        }
    }
    comparisons
}

fn vmax_table(text: &mut String, inputs: &ReportInputs<'_>) {
    text.push_str(
        "### Sub-maximal maximum shortening velocity (Hill fit, §2.6; units of the model's `v_max`)\n\n\
         | model | ours | paper | ours − paper | reproduction (§6.2) | ours − reproduction | distance to JR1969 | max. activation fit (not in the paper) |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for model in inputs.models {
        let ours = model.submax_vmax_fraction();
        let paper = lookup(&PAPER_SUBMAX_VMAX, model.model.name()).flatten();
        let reproduction = lookup(&REPRODUCTION_SUBMAX_VMAX, model.model.name());
        let paper_text = match (model.model.name(), paper) {
            ("mat156", _) => "≈ −1.0 (\"unaffected\", no number)".to_string(),
            (_, p) => num(p),
        };
        let _ = writeln!(
            text,
            "| {} | {} | {paper_text} | {} | {} | {} | {} | {} |",
            model.model,
            num(ours),
            difference(ours, paper.or((model.model == "mat156").then_some(-1.0))),
            num(reproduction),
            difference(ours, reproduction),
            num(ours.map(|v| (v - JOYCE_RACK_SUBMAX_VMAX_FRACTION).abs())),
            num(model.max_vmax_fraction()),
        );
    }
    let ours_jr = inputs.joyce_rack.map(JoyceRackFits::submax_vmax_fraction);
    let _ = writeln!(
        text,
        "| JR1969 4/s (experiment) | {} (used: {JOYCE_RACK_SUBMAX_VMAX_FRACTION}) | {PAPER_JOYCE_RACK_SUBMAX_VMAX} | {} | −0.4959 | {} | | |\n",
        num(ours_jr),
        difference(
            Some(JOYCE_RACK_SUBMAX_VMAX_FRACTION),
            Some(PAPER_JOYCE_RACK_SUBMAX_VMAX)
        ),
        difference(ours_jr, Some(JOYCE_RACK_SUBMAX_VMAX_FRACTION)),
    );
    if let Some(fits) = inputs.joyce_rack {
        let _ = writeln!(
            text,
            "Joyce & Rack Hill fits from the data: 35/s `v_max` = {:.2} mm/s (script {JOYCE_RACK_VMAX_MM_PER_S}, \
             paper 186; {}), 4/s `v_max` = {:.2} mm/s (script {SCRIPT_JOYCE_RACK_4_VMAX_MM_PER_S}; {}). \
             The table's JR1969 reference is the script's hard-coded −0.4959.\n",
            fits.rate_35.max_shortening_velocity.abs(),
            difference(
                Some(fits.rate_35.max_shortening_velocity.abs()),
                Some(JOYCE_RACK_VMAX_MM_PER_S)
            ),
            fits.rate_4.max_shortening_velocity.abs(),
            difference(
                Some(fits.rate_4.max_shortening_velocity.abs()),
                Some(SCRIPT_JOYCE_RACK_4_VMAX_MM_PER_S)
            ),
        );
    }
    text.push_str(
        "| model | sub-max. `f_iso` (`f_o`) | paper's target | ours − paper | max. `f_iso` (`f_o`) | CE length at `l_R*`, fully active (`l_o`) | paper (VEXAT estimate) |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for model in inputs.models {
        let _ = writeln!(
            text,
            "| {} | {} | {PAPER_SUBMAX_ISOMETRIC_FO} | {} | {} | {} | {} |",
            model.model,
            num(Some(model.isometric_force_submax_fo)),
            difference(
                Some(model.isometric_force_submax_fo),
                Some(PAPER_SUBMAX_ISOMETRIC_FO)
            ),
            num(Some(model.isometric_force_max_fo)),
            num(model.ce_length_isometric_max_norm),
            if model.model == "vexat" {
                format!(
                    "{PAPER_REFERENCE_CE_LENGTH_NORM} ({})",
                    difference(
                        model.ce_length_isometric_max_norm,
                        Some(PAPER_REFERENCE_CE_LENGTH_NORM)
                    )
                )
            } else {
                "—".to_string()
            },
        );
    }
    text.push_str(
        "\nThe sub-maximal level is the Joyce & Rack 4/s : 35/s isometric-force ratio 0.2156 \
         (§0.5), not tuned to 0.22 `f_o`: at the HL97 reference length `f_L < 1`, so the \
         simulated isometric tension is lower than 0.22 `f_o` (ambiguity 6).\n\n",
    );
}

fn curve_table(text: &mut String, inputs: &ReportInputs<'_>) {
    text.push_str(
        "### Force-velocity curve at maximal activation vs the testing pool (§2.4; `f_o`)\n\n\
         The paper prints these RMSEs only inside Fig 4 A–C (figure-only, no text value).\n\n\
         | model | RMSE concentric | RMSE eccentric | mean error concentric | mean error eccentric | points conc./ecc. | sub-max. eccentric slope over JR1969 4/s range (`f_o/v_max`) |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for model in inputs.models {
        let conc = model.pool.and_then(|p| p.concentric);
        let ecc = model.pool.and_then(|p| p.eccentric);
        let _ = writeln!(
            text,
            "| {} | {} | {} | {} | {} | {}/{} | {} |",
            model.model,
            num(conc.map(|c| c.rmse_fo)),
            num(ecc.map(|c| c.rmse_fo)),
            num(conc.map(|c| c.mean_error_fo)),
            num(ecc.map(|c| c.mean_error_fo)),
            conc.map_or(0, |c| c.points),
            ecc.map_or(0, |c| c.points),
            num(model.submax_eccentric_slope_fo_per_vmax),
        );
    }
    if let Some(slope) = inputs.data.and_then(joyce_rack_4_slope) {
        let _ = writeln!(text, "| JR1969 4/s | | | | | | {slope:.3} |");
    }
    text.push('\n');
}

/// The secant slope of Joyce & Rack's 4/s lengthening points, `f_o` per `v_max`.
fn joyce_rack_4_slope(data: &ForceVelocityData) -> Option<f64> {
    let points = data.joyce_rack_4_lengthening();
    let ((x0, y0), (x1, y1)) = (points.first()?, points.last()?);
    (x1 != x0).then(|| (y1 - y0) / (x1 - x0))
}

fn time_series_table(text: &mut String, inputs: &ReportInputs<'_>) {
    text.push_str(
        "### Time series vs Herzog & Leonard (1997) Fig 1A (§2.5; `f_o`)\n\n\
         RMSE during the ramp (`t0 ≤ t ≤ t1`) / after it (`t > t1`); the paper prints these only \
         inside Fig 4 D–I (figure-only). Lasting change: force at 4.1 s minus the isometric \
         force (model: `isometric_max`; experiment: the 37.45 N line), `f_o`.\n\n",
    );
    let mut header = String::from("| trial | HL97 curve |");
    let mut rule = String::from("|---|---|");
    for model in inputs.models {
        let _ = write!(
            header,
            " {0} ramp | {0} post | {0} lasting change |",
            model.model
        );
        rule.push_str("---|---|---|");
    }
    header.push_str(" HL97 lasting change |");
    rule.push_str("---|");
    let _ = writeln!(text, "{header}\n{rule}");
    for trial in TIME_SERIES_TRIALS {
        let results: Vec<_> = inputs
            .models
            .iter()
            .map(|m| m.time_series.iter().find(|t| t.trial == trial))
            .collect();
        if results.iter().all(Option::is_none) {
            continue;
        }
        let experiment = results.iter().flatten().find_map(|t| t.experiment.as_ref());
        let mut row = format!(
            "| {} | {} |",
            trial.id(),
            experiment.map_or("—", |e| e.curve.as_str())
        );
        for result in &results {
            let rmse = result.and_then(|t| t.experiment.as_ref()).map(|e| e.rmse);
            let _ = write!(
                row,
                " {} | {} | {} |",
                num(rmse.and_then(|r| r.ramp_fo)),
                num(rmse.and_then(|r| r.post_ramp_fo)),
                num(result.and_then(|t| t.residual_force_change_fo)),
            );
        }
        let _ = write!(
            row,
            " {} |",
            num(experiment.and_then(|e| e.residual_force_change_fo))
        );
        let _ = writeln!(text, "{row}");
    }
    text.push('\n');
}

/// Whether a claim holds.
enum Verdict {
    Holds,
    DoesNotHold,
    NotEvaluated(&'static str),
}

impl Verdict {
    fn of(holds: bool) -> Self {
        if holds {
            Self::Holds
        } else {
            Self::DoesNotHold
        }
    }

    fn text(&self) -> &'static str {
        match self {
            Self::Holds => "holds",
            Self::DoesNotHold => "does not hold",
            Self::NotEvaluated(why) => why,
        }
    }
}

const NO_DATA: &str = "not evaluated (no data)";
const MISSING_MODEL: &str = "not evaluated (model or value missing)";

fn model<'a>(inputs: &ReportInputs<'a>, name: &str) -> Option<&'a ModelResults> {
    inputs.models.iter().find(|m| m.model == name)
}

/// `f` of every model, or `None` when any is missing.
fn per_model(
    inputs: &ReportInputs<'_>,
    f: impl Fn(&ModelResults) -> Option<f64>,
) -> Option<Vec<(&'static str, f64)>> {
    inputs
        .models
        .iter()
        .map(|m| Some((m.model.name(), f(m)?)))
        .collect()
}

fn listing(values: &[(&str, f64)]) -> String {
    values
        .iter()
        .map(|(m, v)| format!("{m} {v:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn similar(values: &[(&str, f64)]) -> bool {
    let max = values.iter().map(|(_, v)| v.abs()).fold(0.0_f64, f64::max);
    let min = values
        .iter()
        .map(|(_, v)| v.abs())
        .fold(f64::INFINITY, f64::min);
    !values.is_empty() && max <= SIMILAR_RATIO * min
}

fn lowest(values: &[(&'static str, f64)]) -> Option<&'static str> {
    values
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(m, _)| *m)
}

/// Rows `(claim, what we get, verdict)`.
fn claims(inputs: &ReportInputs<'_>) -> Vec<(String, String, Verdict)> {
    let has_data = inputs.data.is_some();
    let mut rows = Vec::new();

    let mat156 = model(inputs, "mat156").and_then(ModelResults::submax_vmax_fraction);
    rows.push((
        format!(
            "MAT156's sub-maximal maximum shortening velocity is unaffected by activation, about −1.0 `v_max` \
             (criterion: within {UNAFFECTED_TOLERANCE} of −1)"
        ),
        mat156.map_or_else(String::new, |v| format!("{v:.3}")),
        mat156.map_or(Verdict::NotEvaluated(MISSING_MODEL), |v| {
            Verdict::of((v + 1.0).abs() < UNAFFECTED_TOLERANCE)
        }),
    ));
    let ehtm = model(inputs, "ehtm").and_then(ModelResults::submax_vmax_fraction);
    rows.push((
        "EHTM's sub-maximal maximum shortening velocity is slow compared with JR1969 (−0.26 vs −0.50)".to_string(),
        ehtm.map_or_else(String::new, |v| format!("{v:.3} vs {JOYCE_RACK_SUBMAX_VMAX_FRACTION}")),
        ehtm.map_or(Verdict::NotEvaluated(MISSING_MODEL), |v| {
            Verdict::of(v.abs() < JOYCE_RACK_SUBMAX_VMAX_FRACTION.abs())
        }),
    ));
    let distances = per_model(inputs, |m| {
        m.submax_vmax_fraction()
            .map(|v| (v - JOYCE_RACK_SUBMAX_VMAX_FRACTION).abs())
    });
    rows.push((
        "VEXAT comes closest to JR1969's sub-maximal maximum shortening velocity".to_string(),
        distances.as_deref().map_or_else(String::new, |d| {
            format!("distance to JR1969: {}", listing(d))
        }),
        distances
            .as_deref()
            .map_or(Verdict::NotEvaluated(MISSING_MODEL), |d| {
                Verdict::of(lowest(d) == Some("vexat"))
            }),
    ));

    let conc = per_model(inputs, |m| {
        m.pool.and_then(|p| p.concentric).map(|c| c.rmse_fo)
    });
    let ecc = per_model(inputs, |m| {
        m.pool.and_then(|p| p.eccentric).map(|c| c.rmse_fo)
    });
    rows.push((
        format!(
            "The concentric side is similar for all models and follows the testing data \
             (criterion: concentric RMSEs within ×{SIMILAR_RATIO} of each other and below the eccentric ones)"
        ),
        conc.as_deref().map_or_else(String::new, |c| format!("RMSE conc. {}", listing(c))),
        match (&conc, &ecc) {
            (Some(c), Some(e)) => Verdict::of(similar(c) && c.iter().zip(e).all(|(c, e)| c.1 < e.1)),
            _ if !has_data => Verdict::NotEvaluated(NO_DATA),
            _ => Verdict::NotEvaluated(MISSING_MODEL),
        },
    ));
    let ecc_bias = per_model(inputs, |m| {
        m.pool.and_then(|p| p.eccentric).map(|c| c.mean_error_fo)
    });
    rows.push((
        "The eccentric side is weaker than the testing data (mean model − data < 0)".to_string(),
        ecc_bias
            .as_deref()
            .map_or_else(String::new, |b| format!("mean error ecc. {}", listing(b))),
        match &ecc_bias {
            Some(b) => Verdict::of(b.iter().all(|(_, v)| *v < 0.0)),
            None if !has_data => Verdict::NotEvaluated(NO_DATA),
            None => Verdict::NotEvaluated(MISSING_MODEL),
        },
    ));

    for (shortening, direction) in [(true, "shortening"), (false, "lengthening")] {
        let ramp = per_model(inputs, |m| m.mean_time_series_rmse(shortening, false));
        rows.push((
            format!(
                "Ramp RMSEs are similar across models while {direction} (mean over the trials; within ×{SIMILAR_RATIO})"
            ),
            ramp.as_deref().map_or_else(String::new, listing),
            match &ramp {
                Some(r) => Verdict::of(similar(r)),
                None if !has_data => Verdict::NotEvaluated(NO_DATA),
                None => Verdict::NotEvaluated(MISSING_MODEL),
            },
        ));
    }
    let ramp_all = |m: &ModelResults| {
        Some(
            0.5 * (m.mean_time_series_rmse(true, false)?
                + m.mean_time_series_rmse(false, false)?),
        )
    };
    let pair = model(inputs, "ehtm")
        .and_then(ramp_all)
        .zip(model(inputs, "mat156").and_then(ramp_all));
    rows.push((
        "EHTM has a lower ramp RMSE than MAT156 (Discussion)".to_string(),
        pair.map_or_else(String::new, |(e, m)| format!("ehtm {e:.3}, mat156 {m:.3}")),
        match pair {
            Some((e, m)) => Verdict::of(e < m),
            None if !has_data => Verdict::NotEvaluated(NO_DATA),
            None => Verdict::NotEvaluated(MISSING_MODEL),
        },
    ));
    let post = per_model(inputs, |m| m.mean_time_series_rmse(false, true));
    rows.push((
        "After lengthening, VEXAT has the lowest post-ramp RMSE (titin force enhancement; mean over ramp_07, 09, 11)"
            .to_string(),
        post.as_deref().map_or_else(String::new, listing),
        match &post {
            Some(p) => Verdict::of(lowest(p) == Some("vexat")),
            None if !has_data => Verdict::NotEvaluated(NO_DATA),
            None => Verdict::NotEvaluated(MISSING_MODEL),
        },
    ));
    rows.push(post_ramp_leader_claim(inputs));
    for (shortening, claim) in [
        (
            true,
            "No model develops HL1997's lasting force depression after shortening",
        ),
        (
            false,
            "No model develops HL1997's sustained force enhancement after lengthening",
        ),
    ] {
        rows.push(lasting_change_claim(inputs, shortening, claim));
    }
    let slopes = per_model(inputs, |m| m.submax_eccentric_slope_fo_per_vmax);
    let jr = inputs.data.and_then(joyce_rack_4_slope);
    rows.push((
        format!(
            "The sub-maximal eccentric branch levels off while JR1969 4/s keeps rising \
             (criterion: model slope over JR1969's lengthening range < {LEVELS_OFF_FRACTION} × JR1969's)"
        ),
        match (&slopes, jr) {
            (Some(s), Some(j)) => format!("slopes {}; JR1969 {j:.3}", listing(s)),
            _ => String::new(),
        },
        match (&slopes, jr) {
            (Some(s), Some(j)) => Verdict::of(s.iter().all(|(_, v)| *v < LEVELS_OFF_FRACTION * j)),
            _ if !has_data => Verdict::NotEvaluated(NO_DATA),
            _ => Verdict::NotEvaluated(MISSING_MODEL),
        },
    ));
    rows
}

/// The Fig 4 caption: once the length change ends VEXAT follows the data more closely than
/// the other models in every time-series panel except D (trial 00).
fn post_ramp_leader_claim(inputs: &ReportInputs<'_>) -> (String, String, Verdict) {
    let exception = TIME_SERIES_TRIALS[0];
    let leaders: Option<Vec<(String, &'static str)>> = TIME_SERIES_TRIALS
        .iter()
        .map(|trial| {
            let rmse = per_model(inputs, |m| {
                m.time_series
                    .iter()
                    .find(|t| t.trial == *trial)?
                    .experiment
                    .as_ref()?
                    .rmse
                    .post_ramp_fo
            })?;
            Some((trial.id(), lowest(&rmse)?))
        })
        .collect();
    let text = leaders.as_ref().map_or_else(String::new, |l| {
        let lowest = l
            .iter()
            .map(|(id, m)| format!("{id} {m}"))
            .collect::<Vec<_>>()
            .join(", ");
        format!("lowest post-ramp RMSE: {lowest}")
    });
    let verdict = match &leaders {
        Some(l) => Verdict::of(
            l.iter()
                .filter(|(id, _)| *id != exception.id())
                .all(|(_, m)| *m == "vexat"),
        ),
        None if inputs.data.is_none() => Verdict::NotEvaluated(NO_DATA),
        None => Verdict::NotEvaluated(MISSING_MODEL),
    };
    (
        format!(
            "Once the length change ends, VEXAT follows the data more closely than the other models \
             in every panel \"with the exception of D\" (lowest post-ramp RMSE in every trial but {})",
            exception.id()
        ),
        text,
        verdict,
    )
}

/// The claim that no model keeps HL1997's force change after the ramps of one direction.
fn lasting_change_claim(
    inputs: &ReportInputs<'_>,
    shortening: bool,
    claim: &str,
) -> (String, String, Verdict) {
    let mut pairs = Vec::new();
    for m in inputs.models {
        for t in m
            .time_series
            .iter()
            .filter(|t| t.trial.ramp().is_shortening() == shortening)
        {
            let recorded = t
                .experiment
                .as_ref()
                .and_then(|e| e.residual_force_change_fo);
            if let (Some(model_change), Some(recorded)) = (t.residual_force_change_fo, recorded) {
                pairs.push((m.model, t.trial.id(), model_change, recorded));
            }
        }
    }
    let text = pairs
        .iter()
        .map(|(m, id, c, r)| format!("{m} {id} {c:+.3} (HL97 {r:+.3})"))
        .collect::<Vec<_>>()
        .join("; ");
    let verdict = if pairs.is_empty() {
        Verdict::NotEvaluated(if inputs.data.is_none() {
            NO_DATA
        } else {
            MISSING_MODEL
        })
    } else {
        Verdict::of(
            pairs
                .iter()
                .all(|(_, _, c, r)| c.abs() < LASTING_CHANGE_FRACTION * r.abs()),
        )
    };
    (
        format!(
            "{claim} (criterion: magnitude of the model's change < {LASTING_CHANGE_FRACTION} × the recorded one in every trial)"
        ),
        text,
        verdict,
    )
}

fn claims_table(text: &mut String, inputs: &ReportInputs<'_>) {
    text.push_str("### The paper's qualitative claims (Section 3.3, Fig 4 caption, Discussion)\n\n| paper says | we get | verdict |\n|---|---|---|\n");
    for (claim, ours, verdict) in claims(inputs) {
        let _ = writeln!(text, "| {claim} | {ours} | {} |", verdict.text());
    }
    text.push('\n');
}
