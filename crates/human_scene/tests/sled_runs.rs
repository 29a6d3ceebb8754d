//! The frontal sled with VEXAT muscles in every control mode: the runs finish without NaN and
//! within the joint ranges, the body sits still before the pulse, excursions grow with
//! severity, a run repeats exactly, and the volunteer findings of the sheet's §8 that hold for
//! this model are checked (the others are reported by `musclebench human`, not asserted).

use std::path::{Path, PathBuf};

use human_scene::batch::{PlannedRun, run_all};
use human_scene::body::RANGE_TOLERANCE_RAD;
use human_scene::metrics::{Metrics, SledMetrics};
use human_scene::{ControlMode, ControlSettings, HumanRun, HumanSceneFile, RunResult, RunSpec};
use muscle::ModelId;

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/human/{name}.toml"))
}

fn spec(control: ControlMode) -> RunSpec {
    RunSpec {
        model: ModelId::VEXAT,
        control,
        settings: ControlSettings::default(),
    }
}

fn sled(r: &RunResult) -> &SledMetrics {
    match &r.metrics {
        Metrics::Sled(m) => m,
        Metrics::Fall(_) => panic!("{} is not a sled run", r.scene),
    }
}

#[test]
fn vexat_sled_runs() {
    let mut plan = Vec::new();
    for name in ["sled_2g5", "sled_5g"] {
        for control in ControlMode::ALL {
            plan.push(PlannedRun {
                scene: scene(name),
                spec: spec(control),
            });
        }
    }
    let results: Vec<RunResult> = run_all(&plan, 2, &|_, _| {})
        .into_iter()
        .map(|r| r.unwrap())
        .collect();
    let get = |name: &str, control: ControlMode| {
        sled(
            results
                .iter()
                .find(|r| r.scene == name && r.control == control)
                .unwrap(),
        )
    };
    for r in &results {
        let m = sled(r);
        assert_eq!(r.steps, 1500, "{} {}", r.scene, r.control);
        for v in [
            m.head_excursion_m.value,
            m.t1_excursion_m.value,
            m.pelvis_excursion_m.value,
            m.head_pitch_deg.value,
            m.neck_force_n.value,
            m.neck_moment_n_m.value,
        ] {
            assert!(v.is_finite(), "{} {}: {m:?}", r.scene, r.control);
        }
        assert!(
            r.worst_range_violation.0 <= RANGE_TOLERANCE_RAD,
            "{} {}: {:?}",
            r.scene,
            r.control,
            r.worst_range_violation
        );
        // At rest on the seat for the 20 ms before the pulse: within 2 mm.
        assert!(
            m.pre_pulse_drift_m < 2e-3,
            "{} {}: drift {}",
            r.scene,
            r.control,
            m.pre_pulse_drift_m
        );
        // The belts hold the pelvis: it moves forward, but far less than the head.
        assert!(m.pelvis_excursion_m.value > 0.0);
        assert!(m.pelvis_excursion_m.value < 0.5 * m.head_excursion_m.value);
    }
    for control in ControlMode::ALL {
        let (low, high) = (get("sled_2g5", control), get("sled_5g", control));
        // §8.1: every region travels further at 5 g.
        assert!(
            high.head_excursion_m.value > low.head_excursion_m.value,
            "{control}"
        );
        assert!(
            high.t1_excursion_m.value > low.t1_excursion_m.value,
            "{control}"
        );
        assert!(
            high.pelvis_excursion_m.value > low.pelvis_excursion_m.value,
            "{control}"
        );
    }
    for name in ["sled_2g5", "sled_5g"] {
        // §8.2: braced < relaxed for the head and T1; §8.3: muscle-off travels further than
        // braced.
        let (relaxed, braced, off) = (
            get(name, ControlMode::Relaxed),
            get(name, ControlMode::Braced),
            get(name, ControlMode::Off),
        );
        assert!(
            braced.head_excursion_m.value < relaxed.head_excursion_m.value,
            "{name}"
        );
        assert!(
            braced.t1_excursion_m.value < relaxed.t1_excursion_m.value,
            "{name}"
        );
        assert!(
            off.head_excursion_m.value > braced.head_excursion_m.value,
            "{name}"
        );
    }
}

#[test]
fn a_run_repeats_exactly() {
    let run = || {
        let file = HumanSceneFile::load(scene("sled_2g5")).unwrap();
        let mut run = HumanRun::build(file, spec(ControlMode::Reflex)).unwrap();
        for _ in 0..400 {
            run.step().unwrap();
        }
        run.finish()
    };
    let (a, b) = (run(), run());
    assert_eq!(a.series, b.series);
    assert_eq!(a.metrics, b.metrics);
}

#[test]
fn scene_files_read_and_bad_fields_are_named() {
    for name in ["sled_2g5", "sled_5g", "fall_sideways", "fall_backward"] {
        let file = HumanSceneFile::load(scene(name)).unwrap();
        assert_eq!(file.name(), name);
    }
    let text = std::fs::read_to_string(scene("sled_2g5")).unwrap();
    let bad = text.replace("peak_acceleration_g = 2.5", "peak_acceleration_g = -2.5");
    let e = HumanSceneFile::parse(&bad, PathBuf::from("bad.toml")).unwrap_err();
    assert!(
        e.to_string()
            .contains("bad.toml: sled.peak_acceleration_g: -2.5 is outside [0, 100]"),
        "{e}"
    );
    // Magnitudes no sled or body has.
    for (from, to, message) in [
        (
            "ground_friction = 0.6",
            "ground_friction = 1e45",
            "bad.toml: ground_friction: 1e45 is outside [0, 10]",
        ),
        (
            "damping_n_s_per_m = 500.0",
            "damping_n_s_per_m = 1e300",
            "bad.toml: sled.belts.damping_n_s_per_m: 1e300 is outside [0, 1e5]",
        ),
        (
            "name = \"lap\"",
            "name = \"\"",
            "bad.toml: sled.belts.band[0].name: is empty",
        ),
        (
            "name = \"lap\"",
            "name = \"shoulder\"",
            "bad.toml: sled.belts.band[1].name: `shoulder` is also the name of band[0]",
        ),
        (
            "{ link = \"pelvis\", point_m = [0.03, -0.05, -0.12] }",
            "{ link = \"pelvis\", point_m = [0.03, -0.05, -1e30] }",
            "bad.toml: sled.belts.band[0].path[1].point_m: [0.03, -0.05, -1e30]: coordinates \
             must be finite and within [-10, 10] m",
        ),
    ] {
        assert_eq!(text.matches(from).count(), 1, "{from}");
        let e =
            HumanSceneFile::parse(&text.replace(from, to), PathBuf::from("bad.toml")).unwrap_err();
        assert!(e.to_string().contains(message), "{e}");
    }
    let bad = text.replace("time_step_s = 0.0002", "time_step = 0.0002");
    let e = HumanSceneFile::parse(&bad, PathBuf::from("bad.toml")).unwrap_err();
    assert!(e.to_string().contains("time_step"), "{e}");
    let bad = text.replace("knee_r = -1.4", "knee_q = -1.4");
    let file = HumanSceneFile::parse(&bad, scene("sled_2g5")).unwrap();
    let e = HumanRun::build(file, spec(ControlMode::Off)).err().unwrap();
    assert!(
        e.to_string()
            .contains("posture.knee_q: the body has no such joint"),
        "{e}"
    );
}

#[test]
fn umat43_reflex_runs_the_vexat_models_own_reflex_in_the_sled() {
    // Each VEXAT model runs its ctrlType-3 reflex (vexat.md §7.13) from its relaxed level:
    // the excitation is that level or 1, the level until ctlDelay (25 ms) has passed, and 1
    // in some muscles once their fibres of 25 ms before were 7.5 % longer than at the start
    // (the pulse; and, 31 ms in, the levator scapulae, whose fibres lengthen by 8 % in the
    // first 10 ms as VEXAT settles from its initialisation at the held level 0.40).
    let file = HumanSceneFile::load(scene("sled_2g5")).unwrap();
    let mut run = HumanRun::build(file, spec(ControlMode::Umat43Reflex)).unwrap();
    let relaxed = HumanRun::build(
        HumanSceneFile::load(scene("sled_2g5")).unwrap(),
        spec(ControlMode::Relaxed),
    )
    .unwrap();
    // The models' default excitation is the relaxed mode's posture-holding level.
    for i in 0..run.body_muscles().len() {
        assert_eq!(
            run.controller().level_of(i),
            relaxed.controller().level_of(i)
        );
    }
    let excitation = |run: &HumanRun, i: usize| {
        let m = run.muscles().get(run.body_muscles()[i].handle).unwrap();
        let model = m.model();
        let k = model
            .diagnostic_names()
            .iter()
            .position(|n| *n == "excitation")
            .unwrap();
        model.diagnostics()[k]
    };
    let mut fired = vec![false; run.body_muscles().len()];
    while !run.is_finished() {
        run.step().unwrap();
        let t = run.time_s();
        for (i, fired) in fired.iter_mut().enumerate() {
            let (e, level) = (excitation(&run, i), run.controller().level_of(i));
            if t < 0.025 {
                assert_eq!(e, level, "t = {t}");
            } else {
                assert!(e == level || e == 1.0, "t = {t}: {e}");
            }
            *fired |= e == 1.0;
        }
    }
    let onset = run.controller().reflex_onset_s().expect("a reflex fires");
    assert!(onset >= 0.025, "onset {onset}");
    let count = fired.iter().filter(|f| **f).count();
    assert!(count > 2, "{count} muscles fired");
    let result = run.finish();
    assert_eq!(result.steps, 1500);
    assert_eq!(result.control, ControlMode::Umat43Reflex);
    let m = sled(&result);
    assert!(m.head_excursion_m.value.is_finite() && m.head_excursion_m.value > 0.0);
    assert!(result.worst_range_violation.0 <= RANGE_TOLERANCE_RAD);
}

#[test]
fn umat43_reflex_is_an_error_for_the_other_models() {
    for model in [ModelId::MAT156, ModelId::EHTM] {
        let file = HumanSceneFile::load(scene("sled_2g5")).unwrap();
        let e = HumanRun::build(
            file,
            RunSpec {
                model,
                ..spec(ControlMode::Umat43Reflex)
            },
        )
        .err()
        .unwrap();
        assert_eq!(
            e.to_string(),
            format!(
                "control mode `umat43-reflex` runs only with the VEXAT model, not with `{model}`"
            )
        );
    }
}
