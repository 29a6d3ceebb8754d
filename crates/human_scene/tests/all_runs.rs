//! All 48 runs (4 scenes × 3 models × 4 control modes): every one finishes with finite
//! measurements; the joints stay within their ranges (up to the end stops' and limits'
//! compliance) in every run; and the fall measurements are those of a fall (the body lands; the
//! hip force is that of the compliant hip contact).
//!
//! A debug build (the plain `cargo test`) runs a sample of 8 of the 48, in which every scene,
//! model and control mode appears (a 1.5 s fall takes about a minute unoptimised); a release
//! build (`cargo test --release -p human_scene --test all_runs`, which CI runs) runs all 48.

use std::path::Path;

use human_scene::batch::{PlannedRun, run_all};
use human_scene::body::RANGE_TOLERANCE_RAD;
use human_scene::metrics::Metrics;
use human_scene::{ControlMode, ControlSettings, RunSpec};
use muscle::ModelId;

/// Whether run `(scene, model, control)` (indices) is in the debug build's sample: two per
/// scene, with the models and the control modes in turn, so that each appears at least twice.
fn sampled(scene: usize, model: usize, control: usize) -> bool {
    (0..2).any(|k| model == (2 * scene + k) % 3 && control == (2 * scene + k) % 4)
}

#[test]
fn the_debug_sample_covers_every_scene_model_and_control_mode() {
    let sample: Vec<(usize, usize, usize)> = (0..4)
        .flat_map(|s| (0..3).flat_map(move |m| (0..4).map(move |c| (s, m, c))))
        .filter(|&(s, m, c)| sampled(s, m, c))
        .collect();
    assert_eq!(sample.len(), 8, "{sample:?}");
    for s in 0..4 {
        assert_eq!(sample.iter().filter(|r| r.0 == s).count(), 2, "scene {s}");
    }
    for m in 0..3 {
        assert!(sample.iter().filter(|r| r.1 == m).count() >= 2, "model {m}");
    }
    for c in 0..4 {
        assert!(
            sample.iter().filter(|r| r.2 == c).count() >= 2,
            "control {c}"
        );
    }
}

#[test]
fn every_scene_model_and_control_mode() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/human");
    let everything = !cfg!(debug_assertions);
    let mut plan = Vec::new();
    for (s, scene) in ["sled_2g5", "sled_5g", "fall_sideways", "fall_backward"]
        .iter()
        .enumerate()
    {
        for (m, model) in ModelId::BUILTIN.into_iter().enumerate() {
            for (c, control) in ControlMode::ALL.into_iter().enumerate() {
                if !(everything || sampled(s, m, c)) {
                    continue;
                }
                plan.push(PlannedRun {
                    scene: dir.join(format!("{scene}.toml")),
                    spec: RunSpec {
                        model,
                        control,
                        settings: ControlSettings::default(),
                    },
                });
            }
        }
    }
    let threads = std::thread::available_parallelism().map_or(2, usize::from);
    let results = run_all(&plan, threads, &|_, _| {});
    assert_eq!(results.len(), if everything { 48 } else { 8 });
    for (planned, result) in plan.iter().zip(results) {
        let label = format!(
            "{} {} {}",
            planned.scene.display(),
            planned.spec.model,
            planned.spec.control
        );
        let r = result.unwrap_or_else(|e| panic!("{label}: {e}"));
        for series in [&r.series.pelvis_height_m, &r.series.head_height_m] {
            assert!(series.iter().all(|v| v.is_finite()), "{label}");
        }
        assert!(
            r.worst_range_violation.0 <= RANGE_TOLERANCE_RAD,
            "{label}: {:?}",
            r.worst_range_violation
        );
        match &r.metrics {
            Metrics::Sled(m) => {
                assert!(m.head_excursion_m.value.is_finite(), "{label}");
                assert!(m.neck_force_n.value.is_finite(), "{label}");
            }
            Metrics::Fall(m) => {
                // The body reaches the floor (pelvis, head or a hand first) within the 1.5 s;
                // a body may land on its back and legs with the pelvis clear.
                let landed = m.time_to_pelvis_contact_s.is_some()
                    || m.time_to_hand_contact_s.is_some()
                    || m.head_impact_velocity_m_per_s.is_some();
                assert!(landed, "{label}: {m:?}");
                if let (Some(t), Some(v)) =
                    (m.time_to_pelvis_contact_s, m.pelvis_impact_velocity_m_per_s)
                {
                    assert!(t > 0.3 && t < 1.5, "{label}: {t}");
                    let f = m
                        .hip_contact_force_n
                        .unwrap_or_else(|| panic!("{label}"))
                        .value;
                    let hand_first = m.time_to_hand_contact_s.is_some_and(|h| h < t);
                    if hand_first {
                        // Arrested by a hand first, the pelvis may settle slowly.
                        assert!(v < 0.0 && v > -6.0, "{label}: {v}");
                        assert!(f > 0.0 && f < 20_000.0, "{label}: {f}");
                    } else {
                        assert!(v < -0.3 && v > -6.0, "{label}: {v}");
                        // The compliant hip contact: kilonewtons, not the impulse of rigid
                        // shapes.
                        assert!(f > 300.0 && f < 20_000.0, "{label}: {f}");
                    }
                }
            }
        }
    }
}
