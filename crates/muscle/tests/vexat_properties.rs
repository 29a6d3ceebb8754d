//! Property tests of the VEXAT model: random length, velocity and control histories within the
//! physiological range never give NaN, a panic or an error, and the CE–tendon force balance
//! (`errForce`, `vexat.md` §4.13) holds to round-off at every dynamics call; inputs outside the
//! model's domain are errors, not panics.

use muscle::registry::Initialization;
use muscle::stepping::{ControlKind, Trajectory};
use muscle::vexat::{Vexat, VexatParams};
use muscle::{Control, ModelError, MuscleInput, MuscleModel};
use proptest::prelude::*;

const DT: f64 = 5e-5;

fn params(variant: &str) -> VexatParams {
    let path = format!(
        "{}/../../models/catsoleus/{variant}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    VexatParams::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A random history: knots 0.05–0.3 s apart, path lengths from 6 mm shorter to 9 mm longer
/// than the variant's reference length (at most ~0.2 m/s, about 4 vceMax·lceOpt, in between),
/// controls anywhere in [0, 1].
#[derive(Debug, Clone)]
struct History {
    variant: &'static str,
    rigid_tendon: bool,
    initialization: Initialization,
    control_kind: ControlKind,
    knots: Vec<(f64, f64, f64)>,
}

fn history() -> impl Strategy<Value = History> {
    (
        prop::sample::select(vec!["hl1997", "hl2002", "k3", "k12"]),
        any::<bool>(),
        prop::sample::select(vec![Initialization::AsCompiled, Initialization::Intended]),
        prop::sample::select(vec![ControlKind::Activation, ControlKind::Excitation]),
        prop::collection::vec((0.05..0.3f64, -0.006..0.009f64, 0.0..=1.0f64), 2..6),
    )
        .prop_map(
            |(variant, rigid_tendon, initialization, control_kind, steps)| {
                let mut t = 0.0;
                let knots = steps
                    .into_iter()
                    .enumerate()
                    .map(|(i, (gap, offset, control))| {
                        if i > 0 {
                            t += gap;
                        }
                        (t, offset, control)
                    })
                    .collect();
                History {
                    variant,
                    rigid_tendon,
                    initialization,
                    control_kind,
                    knots,
                }
            },
        )
}

/// Runs the history at the reference step (backward-difference path velocity) and returns
/// the largest |errForce| over the dynamics calls.
fn run(h: &History) -> Result<f64, ModelError> {
    let mut p = params(h.variant);
    p.rigid_tendon = h.rigid_tendon;
    let lp0 = p.initial_path_length_m;
    let trajectory = Trajectory::new(
        h.knots.iter().map(|k| k.0).collect(),
        h.knots.iter().map(|k| lp0 + k.1).collect(),
        h.knots.iter().map(|k| k.2).collect(),
        h.control_kind,
    )
    .unwrap();
    let mut model = Vexat::new(p, h.initialization).unwrap();
    let error_index = model
        .diagnostic_names()
        .iter()
        .position(|n| *n == "force_balance_error_norm")
        .unwrap();
    let last = (trajectory.end_time_s() / DT).round() as usize;
    let mut previous = trajectory.path_length_m(0.0);
    let mut worst: f64 = 0.0;
    for n in 0..=last {
        let t = n as f64 * DT;
        let lp = trajectory.path_length_m(t);
        let input = MuscleInput {
            time_s: t,
            path_length_m: lp,
            path_velocity_m_per_s: if n == 0 { 0.0 } else { (lp - previous) / DT },
            control: trajectory.control(t),
        };
        previous = lp;
        let output = if n == 0 {
            model.initialize(&input)?
        } else {
            model.step(&input, DT)?
        };
        assert!(
            model.state().iter().all(|s| s.is_finite()),
            "states {:?}",
            model.state()
        );
        if let Some(force) = output.force_n {
            assert!(force.is_finite());
            worst = worst.max(model.diagnostics()[error_index].abs());
        }
    }
    Ok(worst)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_histories_stay_finite_and_balanced(h in history()) {
        let worst = run(&h).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(worst <= 1e-12, "errForce {worst:e}");
    }
}

#[test]
fn invalid_inputs_are_errors() {
    let p = params("hl2002");
    let lp = p.initial_path_length_m;
    let mut m = Vexat::new(p, Initialization::AsCompiled).unwrap();
    let input = |t: f64, path_length_m: f64, control: Control| MuscleInput {
        time_s: t,
        path_length_m,
        path_velocity_m_per_s: 0.0,
        control,
    };
    let ok = input(DT, lp, Control::Activation(0.5));
    assert_eq!(
        m.step(&ok, DT),
        Err(ModelError::NotInitialized { model: "vexat" })
    );
    assert!(matches!(
        m.initialize(&input(0.0, -lp, Control::Activation(0.0))),
        Err(ModelError::InvalidInput {
            quantity: "path_length_m",
            ..
        })
    ));
    m.initialize(&input(0.0, lp, Control::Activation(0.0)))
        .unwrap();
    assert!(matches!(
        m.step(&input(DT, lp, Control::Excitation(1.5)), DT),
        Err(ModelError::InvalidInput {
            quantity: "control",
            ..
        })
    ));
    assert!(matches!(
        m.step(&input(DT, f64::NAN, Control::Activation(0.5)), DT),
        Err(ModelError::InvalidInput {
            quantity: "path_length_m",
            ..
        })
    ));
    assert!(matches!(
        m.step(&ok, 0.0),
        Err(ModelError::InvalidInput {
            quantity: "dt_s",
            ..
        })
    ));
    // The rejected calls left the sequence where it was: this is still the second
    // initialisation (no force), and the next call is a dynamics call.
    assert_eq!(m.step(&ok, DT).unwrap().force_n, None);
    assert!(
        m.step(&input(2.0 * DT, lp, Control::Activation(0.5)), DT)
            .unwrap()
            .force_n
            .is_some()
    );
}
