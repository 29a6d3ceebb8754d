//! MAT_156 against the sanity values of `ehtm_mat156.md` Part E (E.4 curve and force values,
//! E.5 whole-trial values), computed there by hand from the card values and curve points.

use muscle::mat156::{Mat156, Mat156Params};
use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};
use muscle::{Control, MuscleInput, MuscleModel};

fn params(variant: &str) -> Mat156Params {
    let path = format!(
        "{}/../../models/catsoleus/{variant}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Mat156Params::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Relative difference, the test's measure of agreement with the spec's printed digits.
fn assert_close(actual: f64, expected: f64, rel: f64, what: &str) {
    let err = ((actual - expected) / expected).abs();
    assert!(
        err <= rel,
        "{what}: got {actual:.15e}, expected {expected:.15e} (relative error {err:.2e} > {rel:.0e})"
    );
}

/// Agreement with a value the spec prints with a fixed number of decimals: within half a unit
/// of its last printed digit (plus a 1e-15 relative allowance for the print's own rounding).
fn assert_printed(actual: f64, printed: &str, what: &str) {
    let expected: f64 = printed.parse().unwrap();
    let decimals = printed.split('.').nth(1).map_or(0, str::len);
    let tolerance = 0.5 * 10f64.powi(-(decimals as i32)) + 1e-15 * expected.abs();
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: got {actual:.15e}, spec prints {printed} (tolerance {tolerance:.1e})"
    );
}

/// The force of one evaluation at a prescribed path length, velocity and activation.
fn force(p: &Mat156Params, length_m: f64, velocity_m_per_s: f64, activation: f64) -> f64 {
    let mut model = Mat156::new(p.clone());
    let input = MuscleInput {
        time_s: 0.0,
        path_length_m: length_m,
        path_velocity_m_per_s: velocity_m_per_s,
        control: Control::Activation(activation),
    };
    model.initialize(&input).unwrap().force_n.unwrap()
}

#[test]
fn e4_curve_values() {
    // E.4, both variants, compared to the printed digits.
    for (variant, ssp1, lambda, svs_l, ssp_l) in [
        (
            "hl1997",
            "0.431625685627",
            "0.756496221",
            "0.852125303203",
            "0.021604102259",
        ),
        (
            "hl2002",
            "0.060539725869",
            "0.931477476",
            "0.975425487100",
            "0.022821573536",
        ),
        (
            "k3",
            "0.060539725869",
            "0.931477476",
            "0.975425487100",
            "0.022821573536",
        ),
        (
            "k12",
            "0.060539725869",
            "0.931477476",
            "0.975425487100",
            "0.022821573536",
        ),
    ] {
        let p = params(variant);
        assert_printed(
            p.active_force_length.evaluate(1.0),
            "0.999077883045",
            "SVS(1)",
        );
        assert_printed(p.passive_force_length.evaluate(1.0), ssp1, "SSP(1)");
        assert_printed(p.force_velocity.evaluate(0.0), "1.000110311235", "SVR(0)");
        let l = p.initial_path_length_m / p.optimal_length_along_tendon_m;
        assert_printed(l, lambda, "lambda at lp0");
        assert_printed(p.active_force_length.evaluate(l), svs_l, "SVS(lambda_lp0)");
        assert_printed(p.passive_force_length.evaluate(l), ssp_l, "SSP(lambda_lp0)");
    }
}

#[test]
fn e4_hand_check_of_the_interpolation() {
    // SVS(1.0) lies between points 46 and 47 of the HL2002 curve (E.4, hand check).
    let (x0, y0) = (0.997621622500814, 0.999926331633665);
    let (x1, y1) = (1.014892084138524, 0.993765367361540);
    let by_hand = y0 + (y1 - y0) * (1.0 - x0) / (x1 - x0);
    let p = params("hl2002");
    assert_close(
        p.active_force_length.evaluate(1.0),
        by_hand,
        1e-15,
        "SVS(1) by hand",
    );
}

#[test]
fn e4_forces() {
    for (variant, iso, passive, at_lopt, v_short, svr_short, v_long, svr_long) in [
        (
            "hl1997",
            "35.185198439",
            "0.869906461",
            "57.612861430",
            "-0.173984927",
            "0.376094260808",
            "0.159408333",
            "1.248114685187",
        ),
        (
            "hl2002",
            "21.441466379",
            "0.490134439",
            "22.759565590",
            "-0.176505739",
            "0.371710169133",
            "0.161717949",
            "1.248664982826",
        ),
    ] {
        let p = params(variant);
        let lp0 = p.initial_path_length_m;
        let l_ref = p.optimal_length_along_tendon_m;
        assert_printed(force(&p, lp0, 0.0, 1.0), iso, "isometric F at lp0");
        assert_printed(force(&p, lp0, 0.0, 0.0), passive, "passive F at lp0");
        assert_printed(force(&p, l_ref, 0.0, 1.0), at_lopt, "F at lambda = 1");
        // Normalised strain rate of -23.466 mm/s and +21.5 mm/s, and SVR there.
        for (speed, rate, svr) in [(-0.023466, v_short, svr_short), (0.0215, v_long, svr_long)] {
            let mut m = Mat156::new(p.clone());
            m.initialize(&MuscleInput {
                time_s: 0.0,
                path_length_m: lp0,
                path_velocity_m_per_s: speed,
                control: Control::Activation(1.0),
            })
            .unwrap();
            let names = m.diagnostic_names();
            let get = |name: &str| m.diagnostics()[names.iter().position(|n| *n == name).unwrap()];
            assert_printed(
                get("normalized_strain_rate"),
                rate,
                "normalised strain rate",
            );
            assert_printed(get("force_velocity_multiplier"), svr, "SVR");
        }
    }
}

#[test]
fn e4_resampled_curves() {
    // A.4 / E.4: with the curves resampled at 100 points, F at lambda = 1, a = 1 is 58.9085 N
    // (HL1997) and 23.4543 N (HL2002), printed to 6 digits.
    for (variant, expected) in [("hl1997", "58.9085"), ("hl2002", "23.4543")] {
        let p = params(variant).with_resampled_curves(100);
        let l_ref = p.optimal_length_along_tendon_m;
        assert_printed(
            force(&p, l_ref, 0.0, 1.0),
            expected,
            "resampled F at lambda = 1",
        );
    }
}

/// The HL1997 force-velocity deck of Part F: path `lp0 + len0` until `ramp_start`, linear to
/// `lp0` over `ramp_time`, held to 4.1 s; stimulation 0 until 0.341 s, `act` from 0.342 s.
fn force_velocity_trial(len0: f64, ramp_start: f64, ramp_time: f64, act: f64) -> [f64; 4] {
    let p = params("hl1997");
    let lp0 = p.initial_path_length_m;
    let (time, length) = if len0 == 0.0 {
        (vec![0.0, 4.1], vec![lp0, lp0])
    } else {
        (
            vec![0.0, ramp_start, ramp_start + ramp_time, 4.1],
            vec![lp0 + len0, lp0 + len0, lp0, lp0],
        )
    };
    // The stimulation table (0, 0), (0.341, 0), (0.342, act), (4.1, act) on the same time grid
    // as the path: insert its corners into the path's samples.
    let path = Trajectory::new(
        time.clone(),
        length.clone(),
        vec![0.0; time.len()],
        ControlKind::Activation,
    )
    .unwrap();
    let mut samples: Vec<(f64, f64, f64)> = vec![
        (0.0, path.path_length_m(0.0), 0.0),
        (0.341, path.path_length_m(0.341), 0.0),
        (0.342, path.path_length_m(0.342), act),
    ];
    for (&t, &l) in time.iter().zip(&length).skip(1) {
        samples.push((t, l, act));
    }
    let trajectory = Trajectory::new(
        samples.iter().map(|s| s.0).collect(),
        samples.iter().map(|s| s.1).collect(),
        samples.iter().map(|s| s.2).collect(),
        ControlKind::Excitation,
    )
    .unwrap();
    let mut model = Mat156::new(p);
    let stepping = ReferenceStepping::new(1e-4, 1).unwrap();
    let wanted = [1.5, 1.6, 2.0, 4.1].map(|t: f64| (t / 1e-4).round() as usize);
    let mut forces = [f64::NAN; 4];
    stepping
        .run(&mut model, &trajectory, |r| {
            if let Some(i) = wanted.iter().position(|&n| n == r.step) {
                forces[i] = r.force_n.unwrap();
            }
        })
        .unwrap();
    forces
}

#[test]
fn e5_whole_trials() {
    // E.5, MAT_156 column: force at t = 1.5 / 1.6 / 2.0 / 4.1 s.
    let cases = [
        ("isometric_max", 0.0, 1.5, 1.0, 1.0, [35.185198439; 4]),
        (
            "force_velocity_04",
            0.004,
            1.51969,
            0.17046,
            1.0,
            [39.593505992, 15.066327577, 35.185198439, 35.185198439],
        ),
        (
            "force_velocity_11",
            -0.004,
            1.50535,
            0.18586,
            1.0,
            [27.805364506, 41.287464057, 35.185198439, 35.185198439],
        ),
        (
            "force_velocity_18",
            0.004,
            1.51969,
            0.17046,
            0.215565,
            [10.764162313, 4.557575958, 8.267082376, 8.267082376],
        ),
    ];
    for (name, len0, start, time, act, expected) in cases {
        let got = force_velocity_trial(len0, start, time, act);
        for (g, e) in got.iter().zip(expected) {
            assert_close(*g, e, 1e-9, name);
        }
    }
}
