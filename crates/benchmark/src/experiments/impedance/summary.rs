//! The `summary.json` entry of one model.

use serde_json::{Map, Value, json};

use crate::experiment::json_number;

use super::analysis::{Fig3Metrics, ModelAnalysis, SeriesMetrics};

fn fig3_entry(metrics: &Fig3Metrics) -> Value {
    json!({
        "vaf": json_number(metrics.vaf),
        "gain_rmse_n_per_mm": json_number(metrics.gain_rmse_n_per_mm),
        "phase_rmse_deg": json_number(metrics.phase_rmse_deg),
        "coherence_rmse": json_number(metrics.coherence_rmse),
        "lowest_coherent_hz": json_number(metrics.lowest_coherent_hz),
        "highest_coherent_hz": json_number(metrics.highest_coherent_hz),
        "stiffness_n_per_mm": json_number(metrics.stiffness_n_per_mm),
        "damping_n_s_per_mm": json_number(metrics.damping_n_s_per_mm),
        "nominal_force_n": json_number(metrics.nominal_force_n),
    })
}

fn series_entry(analysis: &ModelAnalysis, metrics: &SeriesMetrics) -> Value {
    let trials: Vec<Value> = analysis
        .series
        .iter()
        .map(|t| {
            json!({
                "trial": t.id,
                "nominal_force_n": json_number(Some(t.nominal_force_n)),
                "stiffness_n_per_mm": json_number(t.stiffness_n_per_mm()),
                "damping_n_s_per_mm": json_number(t.damping_n_s_per_mm()),
                "vaf": json_number(t.vaf()),
            })
        })
        .collect();
    json!({
        "stiffness_rmse_n_per_mm": json_number(metrics.stiffness_rmse_n_per_mm),
        "damping_rmse_n_s_per_mm": json_number(metrics.damping_rmse_n_s_per_mm),
        "vaf_min": json_number(metrics.vaf_min),
        "vaf_max": json_number(metrics.vaf_max),
        "trials": trials,
    })
}

/// The model's summary: the 90 Hz and 15 Hz trials, the force series, and the coherence
/// threshold they were analysed with.
pub fn model_summary(analysis: &ModelAnalysis, coherence_threshold: f64) -> Value {
    let mut entry = Map::new();
    entry.insert(
        "perturbation_1p6mm_90hz".to_string(),
        fig3_entry(&analysis.wide_metrics),
    );
    entry.insert(
        "perturbation_1p6mm_15hz".to_string(),
        fig3_entry(&analysis.narrow_metrics),
    );
    entry.insert(
        "stiffness_damping_vs_force".to_string(),
        series_entry(analysis, &analysis.series_metrics),
    );
    entry.insert(
        "coherence_threshold".to_string(),
        json_number(Some(coherence_threshold)),
    );
    Value::Object(entry)
}
