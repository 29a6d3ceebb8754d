//! Properties of the EHTM over random inputs in and around the physiological range: finite
//! forces, a velocity that satisfies the force balance of `ehtm_mat156.md` §B.5, no panics, and
//! finite results for slack paths (§B.7).

use muscle::ehtm::contraction::{VelocityRule, solve_contraction};
use muscle::ehtm::{DerivedConstants, Ehtm, EhtmParams};
use muscle::{Control, MuscleInput, MuscleModel};
use proptest::prelude::*;

fn params(variant: &str) -> EhtmParams {
    let path = format!(
        "{}/../../models/catsoleus/{variant}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    EhtmParams::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn variant() -> impl Strategy<Value = EhtmParams> {
    prop_oneof![Just(params("hl1997")), Just(params("hl2002"))]
}

/// Drives `model` from `path_length_m` through `segments` of (excitation, path velocity),
/// each held for `steps` reference steps, and checks every output.
fn drive(
    mut model: Ehtm,
    path_length_m: f64,
    segments: &[(Control, f64)],
    steps: usize,
) -> Result<(), TestCaseError> {
    let dt = model.reference_time_step_s();
    let mut input = MuscleInput {
        time_s: 0.0,
        path_length_m,
        path_velocity_m_per_s: 0.0,
        control: segments[0].0,
    };
    let out = model.initialize(&input);
    prop_assert!(out.is_ok(), "initialize: {out:?}");
    prop_assert!(out.unwrap().force_n.unwrap().is_finite());
    let mut n = 0;
    for &(control, velocity) in segments {
        for _ in 0..steps {
            n += 1;
            let previous = input.path_length_m;
            // Keep the path positive: a path cannot pass through zero length.
            input.path_length_m = (previous + dt * velocity).max(1e-4);
            input.path_velocity_m_per_s = (input.path_length_m - previous) / dt;
            input.time_s = n as f64 * dt;
            input.control = control;
            let out = model.step(&input, dt);
            prop_assert!(out.is_ok(), "step {n}: {out:?} at {input:?}");
            let out = out.unwrap();
            prop_assert!(out.force_n.unwrap().is_finite());
            prop_assert!(
                model.state().iter().all(|s| s.is_finite()),
                "{:?}",
                model.state()
            );
            prop_assert!(model.diagnostics().iter().all(|d| d.is_finite()));
        }
    }
    Ok(())
}

fn control() -> impl Strategy<Value = Control> {
    prop_oneof![
        (0.0..=1.0f64).prop_map(Control::Excitation),
        prop_oneof![Just(0.0), Just(1.0), 0.0..=1.0f64].prop_map(Control::Activation),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// One hill-model evaluation (§B.6): a finite force, and whenever v is a root of the
    /// quadratic, F_SEE + F_SDE = F_CE + F_PEE to rounding.
    #[test]
    fn velocity_satisfies_the_force_balance(
        p in variant(),
        normalized_length in 0.3..1.95f64,
        tendon_strain in -0.02..0.08f64,
        path_velocity in -0.3..0.3f64,
        activation in 1e-4..1.0001f64,
    ) {
        let d = DerivedConstants::new(&p);
        let l = normalized_length * p.optimal_fibre_length_along_tendon_m;
        let path = l + p.tendon_slack_length_m * (1.0 + tendon_strain);
        let c = solve_contraction(&p, &d, l, path, path_velocity, activation);
        for value in [c.velocity_m_per_s, c.contractile_force_n, c.serial_damping_force_n, c.force_n] {
            prop_assert!(value.is_finite(), "{c:?}");
        }
        if c.rule == VelocityRule::QuadraticRoot {
            let residual = c.serial_elastic_force_n + c.serial_damping_force_n
                - c.contractile_force_n
                - c.parallel_elastic_force_n;
            let scale = p.maximum_isometric_force_along_tendon_n
                + c.serial_elastic_force_n.abs()
                + c.serial_damping_force_n.abs()
                + c.contractile_force_n.abs()
                + c.parallel_elastic_force_n.abs();
            // Rounding: the root formula cancels digits when v is small, and the eccentric
            // force-velocity slope is steep; 2e6 random samples show residuals up to 3e-11 of
            // the scale.
            prop_assert!(residual.abs() <= 1e-9 * scale, "residual {residual:e} N in {c:?}");
            prop_assert!((c.force_n - c.contractile_force_n - c.parallel_elastic_force_n).abs() <= 1e-9 * scale);
        }
    }

    /// Random excitations or activations and path velocities from a random physiological path
    /// length: every step succeeds with finite force, states and diagnostics.
    #[test]
    fn stepping_stays_finite(
        p in variant(),
        normalized_path in 0.4..1.8f64,
        segments in prop::collection::vec((control(), -0.1..0.1f64), 1..20),
    ) {
        let path = p.tendon_slack_length_m + normalized_path * p.optimal_fibre_length_along_tendon_m;
        drive(Ehtm::new(p), path, &segments, 100)?;
    }

    /// A path shorter than the tendon slack length, or so short that tendon and PEE are slack:
    /// initialisation and stepping still give finite results.
    #[test]
    fn slack_paths_stay_finite(
        p in variant(),
        path_fraction in 0.05..1.3f64,
        segments in prop::collection::vec((control(), -0.05..0.05f64), 1..10),
    ) {
        let path = path_fraction * p.tendon_slack_length_m;
        drive(Ehtm::new(p), path, &segments, 50)?;
    }
}

fn diagnostic(model: &Ehtm, name: &str) -> f64 {
    let i = model
        .diagnostic_names()
        .iter()
        .position(|n| *n == name)
        .unwrap_or_else(|| panic!("no diagnostic {name}"));
    model.diagnostics()[i]
}

/// A prescribed activation of 0 during a stretch reaches the eccentric branch with
/// q·F_isom = 0, where the source's F_CE would be 0/0: the CE force is its limit, 0.
#[test]
fn zero_activation_while_lengthening() {
    let p = params("hl2002");
    let dt = p.reference_time_step_s;
    let mut input = MuscleInput {
        time_s: 0.0,
        path_length_m: p.initial_path_length_m,
        path_velocity_m_per_s: 0.0,
        control: Control::Activation(0.0),
    };
    let mut model = Ehtm::new(p);
    model.initialize(&input).unwrap();
    let mut eccentric_steps = 0;
    for n in 1..=200 {
        input.time_s = n as f64 * dt;
        input.path_velocity_m_per_s = 0.01;
        input.path_length_m += dt * 0.01;
        let force = model.step(&input, dt).unwrap().force_n.unwrap();
        assert!(force.is_finite());
        if diagnostic(&model, "eccentric_branch_flag") == 1.0 {
            eccentric_steps += 1;
            assert_eq!(diagnostic(&model, "contractile_element_force_n"), 0.0);
        }
    }
    assert!(
        eccentric_steps > 0,
        "the stretch should reach the eccentric branch"
    );
}

/// A path shorter than the tendon slack length has no equilibrium: the CE sits at the lower
/// end of the bracket (l = 0, §B.9 as documented), the tendon is slack and the force is finite.
#[test]
fn path_shorter_than_the_tendon_slack_length() {
    let p = params("hl1997");
    let path = 0.5 * p.tendon_slack_length_m;
    let mut model = Ehtm::new(p);
    let input = MuscleInput {
        time_s: 0.0,
        path_length_m: path,
        path_velocity_m_per_s: 0.0,
        control: Control::Excitation(1.0),
    };
    let force = model.initialize(&input).unwrap().force_n.unwrap();
    assert_eq!(model.state()[0], 0.0);
    assert_eq!(diagnostic(&model, "serial_elastic_force_n"), 0.0);
    assert_eq!(force, 0.0);
}

/// A path shortened faster than the contractile element can follow at zero activation (a human
/// neck muscle, levator scapulae, shortened at 2.7 m/s, some 24 optimal fibre lengths per
/// second, as in a fall): the tendon takes up its slack and then inverts (the path becomes
/// shorter than the contractile element). umat41 v2.0's signed `l_SEE = L − l` keeps an
/// inverted tendon slack; v1.0's `|L − l|` made it a stretched one whose force ran away to
/// about 13 kN (125 Fmax).
#[test]
fn an_inverted_tendon_is_slack() {
    let path = format!(
        "{}/../../models/human/levator_scap.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let p = EhtmParams::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let f_max = p.maximum_isometric_force_along_tendon_n;
    let dt = p.reference_time_step_s;
    let mut input = MuscleInput {
        time_s: 0.0,
        path_length_m: p.optimal_fibre_length_along_tendon_m + p.tendon_slack_length_m,
        path_velocity_m_per_s: 0.0,
        control: Control::Activation(0.0),
    };
    let mut model = Ehtm::new(p);
    model.initialize(&input).unwrap();
    let mut inverted_steps = 0;
    // 20 ms of shortening by 54 mm, then 20 ms held.
    for n in 1..=800 {
        input.time_s = n as f64 * dt;
        input.path_velocity_m_per_s = if n <= 400 { -2.7 } else { 0.0 };
        input.path_length_m += dt * input.path_velocity_m_per_s;
        let force = model.step(&input, dt).unwrap().force_n.unwrap();
        assert!(force.is_finite());
        assert!(force < 0.5 * f_max, "step {n}: {force} N");
        let inverted = diagnostic(&model, "tendon_length_m") < 0.0;
        if inverted {
            inverted_steps += 1;
            assert_eq!(diagnostic(&model, "serial_elastic_force_n"), 0.0);
        }
        // The model says so whenever its tendon is inverted, and only then.
        assert_eq!(
            model.out_of_range(),
            inverted.then_some(muscle::OutOfRange::PathShorterThanFibre)
        );
    }
    assert!(inverted_steps > 0, "the tendon should invert");
}
