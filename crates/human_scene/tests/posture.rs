//! The posture-holding levels (`human_scene::posture`): the seated body with its muscles at
//! these levels holds its posture without a pulse, where the modes' uniform levels let the
//! head sink; the levels meet the balance they solve and stay near the modes' levels.

use std::path::{Path, PathBuf};

use human_scene::control::Controller;
use human_scene::posture::Support;
use human_scene::scene_file::SceneEvent;
use human_scene::{ControlMode, ControlSettings, HumanRun, HumanSceneFile, RunSpec};
use muscle::ModelId;

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/human/{name}.toml"))
}

/// The 2.5 g sled scene with its pulse moved past the end: the occupant just sits.
fn seated_without_pulse() -> HumanSceneFile {
    let mut file = HumanSceneFile::load(scene("sled_2g5")).unwrap();
    match &mut file.event {
        SceneEvent::Sled(sled) => sled.onset_s = 10.0,
        SceneEvent::Fall(_) => unreachable!(),
    }
    file
}

/// The largest forward or backward excursion of the head centre of mass over the 0.3 s, m.
fn head_drift_m(model: ModelId, control: ControlMode, hold_posture: bool) -> f64 {
    let settings = ControlSettings {
        hold_posture,
        ..ControlSettings::default()
    };
    let spec = RunSpec {
        model,
        control,
        settings,
    };
    let result = HumanRun::build(seated_without_pulse(), spec)
        .unwrap()
        .run_to_end()
        .unwrap();
    result
        .series
        .head_excursion_m
        .iter()
        .fold(0.0, |m: f64, x| m.max(x.abs()))
}

#[test]
fn the_seated_body_holds_its_head_up() {
    // Without a pulse, a held posture keeps the head within 5 mm for 0.3 s; the uniform levels
    // let it sink forward by centimetres (the lower neck folds under the head's weight).
    for control in [ControlMode::Relaxed, ControlMode::Braced] {
        let held = head_drift_m(ModelId::VEXAT, control, true);
        assert!(held < 5e-3, "{control}: held {held}");
        let uniform = head_drift_m(ModelId::VEXAT, control, false);
        assert!(uniform > 2e-2, "{control}: uniform {uniform}");
    }
    for model in [ModelId::MAT156, ModelId::EHTM] {
        let held = head_drift_m(model, ControlMode::Relaxed, true);
        assert!(held < 5e-3, "{model}: held {held}");
    }
}

#[test]
fn levels_meet_the_balance_near_the_modes_levels() {
    let settings = ControlSettings::default();
    for model in ModelId::BUILTIN {
        for control in [ControlMode::Relaxed, ControlMode::Braced] {
            let spec = RunSpec {
                model,
                control,
                settings,
            };
            let run =
                HumanRun::build(HumanSceneFile::load(scene("sled_2g5")).unwrap(), spec).unwrap();
            let levels = run.postural_levels().expect("levels in relaxed and braced");
            assert_eq!(levels.activations.len(), 70);
            assert!(levels.activations.iter().all(|a| (0.0..=1.0).contains(a)));
            // Every joint's required moment is met: the neck's gravity moments (the head in
            // front of the pivots), the legs' zero; where the seat supports an excess, at least
            // (lumbar extension) or at most (hip extension) that.
            for (j, joint) in levels.joints.iter().enumerate() {
                let (want, got) = (levels.required_moments_n_m[j], levels.muscle_moments_n_m[j]);
                let tolerance = 1e-3 * (1.0 + want.abs());
                let met = match levels.supports[j] {
                    Support::None => (want - got).abs() < tolerance,
                    Support::Positive => got > want - tolerance,
                    Support::Negative => got < want + tolerance,
                };
                assert!(met, "{model} {control} {joint}: {want} vs {got}");
            }
            let support =
                |name: &str| levels.supports[levels.joints.iter().position(|j| j == name).unwrap()];
            assert_eq!(support("lumbar"), Support::Positive);
            assert_eq!(support("hip_r"), Support::Negative);
            assert_eq!(support("ankle_l"), Support::None);
            assert_eq!(support("upper_neck_C0C1"), Support::None);
            let neck = levels
                .joints
                .iter()
                .position(|j| j == "lower_neck_C7T1")
                .unwrap();
            // Head (4.0 kg) and neck (1.34 kg) in front of C7/T1: an extension moment of the
            // order of 5.3 kg · 9.81 m/s² · a few cm.
            let neck_moment = levels.required_moments_n_m[neck];
            assert!(neck_moment > 0.3 && neck_moment < 5.0, "{neck_moment}");
            // The levels stay near the mode's (on average within 0.2 of it), so bracing stays a
            // co-contraction of tens of % and relaxed a low tone.
            let mean_change: f64 = run
                .body_muscles()
                .iter()
                .zip(&levels.activations)
                .map(|(m, a)| (a - Controller::level(control, &settings, m.region)).abs())
                .sum::<f64>()
                / 70.0;
            assert!(mean_change < 0.2, "{model} {control}: {mean_change}");
            let mean: f64 = levels.activations.iter().sum::<f64>() / 70.0;
            match control {
                ControlMode::Braced => assert!(mean > 0.15, "{model}: {mean}"),
                _ => assert!(mean < 0.1, "{model}: {mean}"),
            }
            for (i, m) in run.body_muscles().iter().enumerate() {
                assert_eq!(
                    run.controller().activation(i),
                    levels.activations[i],
                    "{}",
                    m.name
                );
            }
        }
        let off = RunSpec {
            model,
            control: ControlMode::Off,
            settings,
        };
        let run = HumanRun::build(HumanSceneFile::load(scene("sled_2g5")).unwrap(), off).unwrap();
        assert!(run.postural_levels().is_none());
        assert!((0..70).all(|i| run.controller().activation(i) == 0.0));
    }
}
