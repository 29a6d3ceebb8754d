//! The `summary.json` value of one model: every key present whichever trials ran, `null`
//! where a trial was not run, a comparison had no data or a threshold was never crossed.

use serde_json::{Map, Value, json};

use crate::experiment::json_number;

use super::metrics::{InjuryMetrics, ModelMetrics};
use super::trials::{STRETCHES_MM, Speed};

/// `trials.<S>mm_<V>mmps`: the active 9/6/3 mm ramps.
fn ramps(metrics: &ModelMetrics) -> Value {
    let mut map = Map::new();
    for (s, speed) in Speed::ALL.iter().enumerate() {
        for (k, stretch_mm) in STRETCHES_MM.iter().enumerate() {
            let m = metrics.ramps[s][k].as_ref();
            let rmse = m.and_then(|m| m.rmse);
            map.insert(
                format!("{stretch_mm:.0}mm_{}", speed.key()),
                json!({
                    "peak_force_n": json_number(m.map(|m| m.peak_force_n)),
                    "end_of_ramp_force_n": json_number(m.map(|m| m.end_of_ramp_force_n)),
                    "end_of_ramp_force_fo": json_number(m.map(|m| m.end_of_ramp_force_fo)),
                    "force_before_ramp_end_n": json_number(m.map(|m| m.force_before_ramp_end_n)),
                    "force_before_ramp_n": json_number(m.map(|m| m.force_before_ramp_n)),
                    "final_force_n": json_number(m.map(|m| m.final_force_n)),
                    "residual_force_enhancement_n": json_number(m.and_then(|m| m.residual_enhancement_n)),
                    "rmse_ramp_n": json_number(rmse.map(|r| r.ramp_n)),
                    "rmse_hold_n": json_number(rmse.map(|r| r.hold_n)),
                    "rmse_deactivated_n": json_number(rmse.map(|r| r.deactivated_n)),
                }),
            );
        }
    }
    Value::Object(map)
}

/// One entry per speed, `<V>mmps`.
fn per_speed<T>(items: &[Option<T>; 3], entry: impl Fn(Option<&T>) -> Value) -> Value {
    Value::Object(
        Speed::ALL
            .iter()
            .zip(items)
            .map(|(speed, item)| (speed.key(), entry(item.as_ref())))
            .collect(),
    )
}

/// The crossings of a 52 mm stretch: `<threshold>_{length_norm,time_s,force_n}`.
fn injury(m: Option<&InjuryMetrics>) -> Value {
    let mut map = Map::new();
    for (i, name) in ["mild", "major", "rupture"].iter().enumerate() {
        let crossing = m.and_then(|m| m.crossings[i]);
        map.insert(
            format!("{name}_length_norm"),
            json_number(crossing.map(|c| c.length_norm)),
        );
        map.insert(
            format!("{name}_time_s"),
            json_number(crossing.map(|c| c.time_s)),
        );
        map.insert(
            format!("{name}_force_n"),
            json_number(crossing.map(|c| c.force_n)),
        );
    }
    map.insert(
        "peak_force_fo".to_string(),
        json_number(m.map(|m| m.peak_force_fo)),
    );
    map.insert(
        "length_at_peak_norm".to_string(),
        json_number(m.map(|m| m.length_at_peak_norm)),
    );
    Value::Object(map)
}

/// The summary value of one model.
pub fn model_summary(metrics: &ModelMetrics) -> Value {
    json!({
        "trials": ramps(metrics),
        "passive_9mm": per_speed(&metrics.passive, |m| json!({
            "peak_force_n": json_number(m.map(|m| m.peak_force_n)),
            "final_force_n": json_number(m.map(|m| m.final_force_n)),
            "rmse_ramp_n": json_number(m.and_then(|m| m.rmse_ramp_n)),
        })),
        "isometric_9mm": per_speed(&metrics.isometric, |m| json!({
            "force_n": json_number(m.map(|m| m.force_n)),
            "peak_force_n": json_number(m.map(|m| m.peak_force_n)),
        })),
        "injury_52mm": per_speed(&metrics.injury, injury),
        "injury_passive_52mm": per_speed(&metrics.injury_passive, injury),
    })
}
