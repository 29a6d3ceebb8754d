//! How the commands report muscles that ran outside their model's documented range: one JSON
//! object per muscle (`{steps_outside, first_time_s, kind}`, only for muscles that left it) and
//! one warning line per muscle.

use rapier_actuator::ValidityRecord;
use serde_json::{Map, Value, json};

/// `{"<muscle>": {"steps_outside": n, "first_time_s": t, "kind": "<kind>"}, ...}`.
pub fn validity_json<'a>(
    muscles: impl IntoIterator<Item = (&'a str, &'a ValidityRecord)>,
) -> Map<String, Value> {
    muscles
        .into_iter()
        .map(|(name, v)| {
            (
                name.to_string(),
                json!({
                    "steps_outside": v.steps_outside,
                    "first_time_s": v.first_time_s,
                    "kind": v.kind.name(),
                }),
            )
        })
        .collect()
}

/// The warning line of one muscle of a run called `run`.
pub fn warning_line(run: &str, muscle: &str, v: &ValidityRecord) -> String {
    format!(
        "warning: {run}: muscle `{muscle}` ran outside its model's range ({}) in {} model \
         steps from t = {} s",
        v.kind,
        v.steps_outside,
        microseconds(v.first_time_s)
    )
}

/// A time in seconds to the microsecond, without trailing zeros (a time summed from model
/// steps carries rounding noise in its last digits: 0.14329999999999998 prints 0.1433).
fn microseconds(t_s: f64) -> String {
    let text = format!("{t_s:.6}");
    benchmark::numbers::without_negative_zeros(text.trim_end_matches('0').trim_end_matches('.'))
}

#[cfg(test)]
mod tests {
    use super::*;
    use muscle::OutOfRange;

    #[test]
    fn one_entry_and_one_line_per_muscle() {
        let v = ValidityRecord {
            steps_outside: 12,
            first_time_s: 0.25,
            kind: OutOfRange::FibreShorterThanActiveCurve,
        };
        let map = validity_json([("bic", &v)]);
        assert_eq!(
            Value::Object(map),
            json!({"bic": {"steps_outside": 12, "first_time_s": 0.25,
                           "kind": "fibre_shorter_than_active_curve"}})
        );
        assert_eq!(
            warning_line("arm.toml", "bic", &v),
            "warning: arm.toml: muscle `bic` ran outside its model's range (fibre length below \
             the active force-length curve's domain) in 12 model steps from t = 0.25 s"
        );
    }

    #[test]
    fn times_print_to_the_microsecond() {
        assert_eq!(microseconds(0.14329999999999998), "0.1433");
        assert_eq!(microseconds(0.0), "0");
        assert_eq!(microseconds(-1e-9), "0");
        assert_eq!(microseconds(12.0), "12");
        assert_eq!(microseconds(1.2345675e-3), "0.001235");
    }
}
