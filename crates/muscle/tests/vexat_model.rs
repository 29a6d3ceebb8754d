//! VEXAT model-level checks (`vexat.md` §8.2) and initialisation checks (§8.3), both
//! initialisation modes where the spec gives values.

use muscle::registry::Initialization;
use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};
use muscle::vexat::{Vexat, VexatParams, activation_rate, titin_bond_activation};
use muscle::{Control, MuscleInput, MuscleModel};

const DT: f64 = 5e-5;

fn params(variant: &str) -> VexatParams {
    let path = format!(
        "{}/../../models/catsoleus/{variant}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    VexatParams::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn model(variant: &str, rigid: bool, mode: Initialization) -> Vexat {
    let mut p = params(variant);
    p.rigid_tendon = rigid;
    Vexat::new(p, mode).unwrap()
}

fn assert_close(actual: f64, expected: f64, rel: f64, what: &str) {
    let err = if expected == 0.0 {
        actual.abs()
    } else {
        ((actual - expected) / expected).abs()
    };
    assert!(
        err <= rel,
        "{what}: got {actual:.17e}, expected {expected:.17e} (relative error {err:.2e} > {rel:.0e})"
    );
}

/// Within half a unit of the last printed decimal (plus 1e-15 relative).
fn assert_printed(actual: f64, printed: &str, what: &str) {
    let expected: f64 = printed.parse().unwrap();
    let decimals = printed.split('.').nth(1).map_or(0, str::len);
    let tolerance = 0.5 * 10f64.powi(-(decimals as i32)) + 1e-15 * expected.abs();
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: got {actual:.15e}, spec prints {printed} (tolerance {tolerance:.1e})"
    );
}

fn diagnostic(model: &Vexat, name: &str) -> f64 {
    let i = model
        .diagnostic_names()
        .iter()
        .position(|n| *n == name)
        .unwrap();
    model.diagnostics()[i]
}

fn input(k: usize, path_length_m: f64, control: Control) -> MuscleInput {
    MuscleInput {
        time_s: k as f64 * DT,
        path_length_m,
        path_velocity_m_per_s: 0.0,
        control,
    }
}

/// The two initialisation calls of §6.3 at a constant path length: `t = 0` (default
/// excitation) and `t = dt` with `control`. Returns the states after each.
fn initialise(m: &mut Vexat, lp: f64, control: Control) -> ([f64; 5], [f64; 5]) {
    assert_eq!(m.initialize(&input(0, lp, control)).unwrap().force_n, None);
    let first: [f64; 5] = m.state().try_into().unwrap();
    assert_eq!(m.step(&input(1, lp, control), DT).unwrap().force_n, None);
    (first, m.state().try_into().unwrap())
}

/// Steps an isometric muscle at `lp` from call 2 up to `t_end_s`; returns the last force.
fn hold(m: &mut Vexat, lp: f64, control: Control, t_end_s: f64) -> f64 {
    let last = (t_end_s / DT).round() as usize;
    let mut force = f64::NAN;
    for k in 2..=last {
        force = m.step(&input(k, lp, control), DT).unwrap().force_n.unwrap();
    }
    force
}

#[test]
fn initial_states_as_compiled() {
    // §8.3 (as-compiled): lceATN, l1HN, lsHN, vsHNN after the second initialisation.
    for (variant, rigid, lp, expected) in [
        (
            "hl1997",
            false,
            0.0717682,
            [0.7826361517568252, 0.01665211583118551, 0.06613701901291735],
        ),
        (
            "hl2002",
            false,
            0.0817025,
            [0.9592592754443408, 0.07513600481459735, 0.1535879670008903],
        ),
        (
            "hl2002",
            true,
            0.0817025,
            [0.963509434116412, 0.07654589473628953, 0.1556961751305795],
        ),
    ] {
        let mut m = model(variant, rigid, Initialization::AsCompiled);
        let (first, second) = initialise(&mut m, lp, Control::Activation(0.0));
        for states in [first, second] {
            assert_eq!(states[0], 0.0, "{variant} activation");
            for (i, name) in ["lceATN", "l1HN", "lsHN"].iter().enumerate() {
                assert_close(
                    states[i + 1],
                    expected[i],
                    1e-12,
                    &format!("{variant} rigid {rigid} {name}"),
                );
            }
            assert_eq!(states[4], 0.0, "{variant} vsHNN");
        }
    }
}

#[test]
fn second_initialisation_remembers_the_first() {
    // §8.3: K12 / K3, second initialisation at a = 0.189182 after the a = 0 one at t = 0
    // stays at the a = 0 solution (the remembered candidates, §5.8 item 2).
    for variant in ["k12", "k3"] {
        let mut m = model(variant, false, Initialization::AsCompiled);
        let (_, states) = initialise(&mut m, 0.0847456, Control::Activation(0.189182));
        let expected = [
            0.189182,
            1.019035476826248,
            0.0949739016225609,
            0.1832515702957406,
            0.0,
        ];
        for (i, name) in m.state_names().iter().enumerate() {
            assert_close(states[i], expected[i], 1e-12, &format!("{variant} {name}"));
        }
        // The intended search starts afresh and finds the active equilibrium: a longer CE
        // and a stretched cross-bridge (lxHN > 0), hence a larger force at the first step.
        let mut fresh = model(variant, false, Initialization::Intended);
        let (_, intended) = initialise(&mut fresh, 0.0847456, Control::Activation(0.189182));
        assert!(
            intended[1] < states[1],
            "{variant}: {} vs {}",
            intended[1],
            states[1]
        );
    }
}

#[test]
fn initial_states_intended() {
    // §8.3, intended behaviour (shifts applied, no remembered candidates), printed digits.
    for (variant, lp, expected) in [
        (
            "hl1997",
            0.0717682,
            ["0.7816258125", "0.0163183055", "0.0656378724"],
        ),
        (
            "hl2002",
            0.0817025,
            ["0.959004646", "0.0750515406", "0.1534616677"],
        ),
    ] {
        let mut m = model(variant, false, Initialization::Intended);
        let (_, states) = initialise(&mut m, lp, Control::Activation(0.0));
        for (i, name) in ["lceATN", "l1HN", "lsHN"].iter().enumerate() {
            assert_printed(
                states[i + 1],
                expected[i],
                &format!("{variant} intended {name}"),
            );
        }
        assert_eq!(states[4], 0.0);
    }
}

#[test]
fn geometry_pennation_and_shifts() {
    // §8.2 rows 1–3.
    let hl1997 = model("hl1997", false, Initialization::AsCompiled);
    let g = hl1997.constants().geometry;
    assert_close(g.half_myosin_length_n, 0.3298969072164949, 1e-12, "LmHN");
    assert_close(g.z_line_to_t12_length_n, 0.04123711340206186, 1e-12, "LT12");
    assert_close(
        g.rigid_titin_length_n,
        0.37113402061855677,
        1e-12,
        "LTiRigidHN",
    );
    assert_close(g.actin_length_n, 0.46185567010309275, 1e-12, "LActHN");
    assert_close(
        hl1997.constants().optimal_pennation_angle_rad,
        0.12217304763960307,
        1e-12,
        "alphaOpt",
    );
    for (variant, shifts) in [
        (
            "hl1997",
            [-0.0919845, -0.0615156150168954, -0.03046888498310459],
        ),
        (
            "hl2002",
            [-0.0086045, -0.005754351107119965, -0.002850148892880033],
        ),
        (
            "k3",
            [-0.0086045, -0.005754351107119965, -0.002850148892880033],
        ),
        (
            "k12",
            [-0.0086045, -0.005754351107119965, -0.002850148892880033],
        ),
    ] {
        let m = model(variant, false, Initialization::AsCompiled);
        let c = m.constants();
        assert_close(c.ecm_shift_n, shifts[0], 1e-12, "shiftECM");
        assert_close(c.proximal_titin_shift_n, shifts[1], 1e-12, "shift1THN");
        assert_close(c.distal_titin_shift_n, shifts[2], 1e-12, "shift2THN");
    }
}

#[test]
fn titin_bond_activation_switch() {
    // §8.2 and §4.10.
    let m = model("hl2002", false, Initialization::AsCompiled);
    let bond = |a: f64| titin_bond_activation(m.params(), m.constants(), a);
    assert_eq!(bond(0.0), 0.0);
    assert_eq!(bond(1.0), 1.0);
    assert_close(
        bond(0.189182),
        0.22337992318018696,
        1e-12,
        "actBond(0.189182)",
    );
    assert_printed(bond(0.3), "0.729", "actBond(0.3)");
    assert_printed(bond(0.4), "0.952", "actBond(0.4)");
}

#[test]
fn activation_dynamics_rates() {
    // §8.2: aDot(a, e) with tauAct 0.040 s, tauDeact 0.080 s.
    let p = params("hl1997");
    for (a, e, expected) in [
        (0.0, 1.0, 50.0),
        (1.0, 0.0, -25.0),
        (0.5, 1.0, 10.0),
        (0.5, 0.0, -7.8125),
    ] {
        assert_close(
            activation_rate(&p, e, a),
            expected,
            1e-12,
            &format!("aDot(a = {a}, e = {e})"),
        );
    }
}

#[test]
fn tendon_at_one_isometric_force() {
    // §8.2: etN = 1 gives ftFcnN ≈ 1, ktFcnN = 1.375 and betaTNN = 0.0556·1.375 + 1e-4.
    let p = params("hl2002");
    let tol = muscle::vexat::DYNAMICS_CURVE_TOLERANCE;
    assert_close(
        p.curves.tendon_force_length.value(1.0, tol),
        1.0,
        1e-13,
        "ftFcnN(1)",
    );
    let kt = p.curves.tendon_stiffness.value(1.0, tol);
    assert_eq!(kt, 1.375);
    assert_close(
        p.tendon_damping_s * kt + p.numerical_damping_s,
        0.07655,
        1e-12,
        "betaTNN",
    );
}

#[test]
fn isometric_steady_state_at_full_activation() {
    // §8.2: with a = 1 and the tracking negligible, lxHN → fvN/kX ≈ 1/kX, fxHN → a·falN·fvN and
    // the fal argument laNXeAdj = 2(lsHN + LmHN) + 2/kX → lceN. After 3 s the attachment point
    // has settled (dvsHN ≈ 0), while the titin still creeps, so the attachment point drifts at
    // vaNN ~ −2e-6 and fvN = 1 − 2e-5: lxHN is 1/kX only to ~2e-5 and the fal argument, which
    // exceeds lceN by 2(1/kX − lxHN), to ~1e-6.
    for (variant, stretch) in [
        ("hl2002", 0.020366598778004074),
        ("k3", 0.013422818791946308),
    ] {
        let mut m = model(variant, false, Initialization::AsCompiled);
        let lp = m.params().initial_path_length_m;
        initialise(&mut m, lp, Control::Activation(1.0));
        hold(&mut m, lp, Control::Activation(1.0), 3.0);
        let d = |name| diagnostic(&m, name);
        let kx = m.params().crossbridge_stiffness_nn;
        let lx = d("half_crossbridge_stretch_norm");
        assert_close(
            lx,
            d("force_velocity_multiplier") / kx,
            1e-6,
            &format!("{variant} lxHN = fvN/kX"),
        );
        assert_close(lx, stretch, 1e-4, &format!("{variant} lxHN ≈ 1/kX"));
        let hill =
            d("activation") * d("active_force_length_multiplier") * d("force_velocity_multiplier");
        assert_close(
            d("half_crossbridge_force_norm"),
            hill,
            1e-6,
            &format!("{variant} fxHN"),
        );
        let argument = d("overlap_length_norm") + 2.0 / kx;
        assert_close(
            argument,
            d("ce_length_norm"),
            1e-5,
            &format!("{variant} laNXeAdj"),
        );
    }
}

#[test]
fn passive_isometric_force_settles() {
    // §8.2: passive, isometric at lp0, settled (as-compiled), printed to 1e-6 N.
    for (variant, expected) in [("hl1997", "0.857648"), ("hl2002", "0.533495")] {
        let mut m = model(variant, false, Initialization::AsCompiled);
        let lp = m.params().initial_path_length_m;
        initialise(&mut m, lp, Control::Activation(0.0));
        let force = hold(&mut m, lp, Control::Activation(0.0), 1.0);
        assert_printed(force, expected, &format!("{variant} passive force"));
    }
}

/// The HL2002 9 mm at 9 mm/s active-lengthening deck (protocols.md §3.1–3.2): path lp0 until
/// t_s = 2.38 s, +9 mm linearly to t_e = 3.38 s, held; activation 0 until 0.949 s, 1 from
/// 0.950 s, back to 0 between 8.38 and 8.381 s; end 13.38 s. With `resampled`, the activation
/// curve is first resampled at 100 points, as LS-DYNA does with a load curve a user material
/// reads. Returns (t, F) every 0.01 s.
fn active_lengthening_9mm_at_9mm_per_s(resampled: bool) -> Vec<(f64, f64)> {
    let p = params("hl2002");
    let lp0 = p.initial_path_length_m;
    let lp1 = lp0 + 0.009;
    let samples = [
        (0.0, lp0, 0.0),
        (0.949, lp0, 0.0),
        (0.950, lp0, 1.0),
        (2.38, lp0, 1.0),
        (3.38, lp1, 1.0),
        (8.38, lp1, 1.0),
        (8.381, lp1, 0.0),
        (13.38, lp1, 0.0),
    ];
    let mut trajectory = Trajectory::new(
        samples.iter().map(|s| s.0).collect(),
        samples.iter().map(|s| s.1).collect(),
        samples.iter().map(|s| s.2).collect(),
        ControlKind::Activation,
    )
    .unwrap();
    if resampled {
        trajectory = trajectory.with_resampled_control(100);
    }
    let mut m = Vexat::new(p, Initialization::AsCompiled).unwrap();
    let mut record = Vec::new();
    ReferenceStepping::new(DT, 200)
        .unwrap()
        .run(&mut m, &trajectory, |r| {
            if let Some(f) = r.force_n {
                record.push((r.input.time_s, f));
            }
        })
        .unwrap();
    record
}

fn peak(record: &[(f64, f64)]) -> (f64, f64) {
    record
        .iter()
        .copied()
        .fold((0.0, f64::MIN), |m, s| if s.1 > m.1 { s } else { m })
}

fn force_at(record: &[(f64, f64)], t: f64) -> f64 {
    record.iter().find(|s| (s.0 - t).abs() < 1e-9).unwrap().1
}

#[test]
fn active_lengthening_peak_at_the_end_of_the_ramp() {
    // §8.2: HL2002 with the deck timing of the 9 mm at 9 mm/s stretch peaks at 36.752 N at
    // the end of the ramp (the paper fitted Q to a measured 36.6 N).
    let record = active_lengthening_9mm_at_9mm_per_s(false);
    let (t_peak, f_peak) = peak(&record);
    assert_printed(f_peak, "36.752", "peak force");
    assert!((t_peak - 3.38).abs() < 1e-9, "peak at {t_peak} s");
    assert_eq!(
        force_at(&record, 3.38),
        f_peak,
        "the peak is the end-of-ramp sample"
    );
    // protocols.md §6.2 (original implementation, load curves as LS-DYNA reads them):
    // 36.75 N maximum, 36.59 N at 3.37 s, the value Q was fitted to.
    let resampled = active_lengthening_9mm_at_9mm_per_s(true);
    assert_printed(
        peak(&resampled).1,
        "36.75",
        "peak force, resampled activation",
    );
    assert_printed(
        force_at(&resampled, 3.37),
        "36.59",
        "force at 3.37 s, resampled activation",
    );
}
