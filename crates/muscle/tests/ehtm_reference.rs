//! The EHTM against the sanity values of `ehtm_mat156.md` Part E: element laws (E.1), static
//! equilibria (E.2), single hill-model evaluations (E.3) and whole force-velocity trials (E.5),
//! computed there in double precision from the card values.

use muscle::ehtm::contraction::{ContractionBranch, VelocityRule, solve_contraction};
use muscle::ehtm::elements::{
    isometric_force_length_multiplier, parallel_elastic_force_n, serial_elastic_force_n,
};
use muscle::ehtm::init::equilibrium_contractile_length_m;
use muscle::ehtm::{ActivationDynamics, DerivedConstants, Ehtm, EhtmParams};
use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};

use std::cell::Cell;

thread_local! {
    /// The largest relative error `assert_spec` saw in this test (tests run one per thread).
    static WORST: Cell<f64> = const { Cell::new(0.0) };
}

/// Prints the largest relative error of the test (visible with `--nocapture`).
fn report(test: &str) {
    let error = WORST.with(Cell::get);
    eprintln!("{test}: worst relative error {error:.2e}");
}

fn params(variant: &str) -> EhtmParams {
    let path = format!(
        "{}/../../models/catsoleus/{variant}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    EhtmParams::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Agreement with a value the spec prints: within `rel` relative, or within half a unit of the
/// last printed digit when the spec prints fewer digits than that (plus 1e-15 relative for the
/// print's own rounding). Handles fixed (`0.0363`) and exponent (`2.09e-05`) notation.
fn assert_spec(actual: f64, printed: &str, rel: f64, what: &str) {
    let expected: f64 = printed.parse().unwrap();
    let (mantissa, exponent) = match printed.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().unwrap()),
        None => (printed, 0),
    };
    let decimals = mantissa.split('.').nth(1).map_or(0, str::len) as i32;
    let printed_precision = 0.5 * 10f64.powi(exponent - decimals) + 1e-15 * expected.abs();
    let tolerance = printed_precision.max(rel * expected.abs());
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: got {actual:.15e}, spec prints {printed} (tolerance {tolerance:.1e})"
    );
    if expected != 0.0 {
        let relative = ((actual - expected) / expected).abs();
        WORST.with(|w| w.set(w.get().max(relative)));
    }
}

/// The E.1–E.3 tolerance: 1e-9 relative, or the printed precision where that is coarser.
const SANITY: f64 = 1e-9;

#[test]
fn e1_isometric_force_length() {
    // "same for both variants": the widths and exponents are shared.
    for variant in ["hl1997", "hl2002"] {
        let p = params(variant);
        let l_opt = p.optimal_fibre_length_along_tendon_m;
        for (x, printed) in [
            (0.5, "0.430827479544"),
            (0.8, "0.883334301653"),
            (1.0, "1"),
            (1.2, "0.751788063512"),
            (1.5, "0.435197587275"),
        ] {
            let f = isometric_force_length_multiplier(&p, x * l_opt);
            assert_spec(f, printed, SANITY, &format!("{variant} F_isom({x})"));
        }
    }
    report("e1_isometric_force_length");
}

#[test]
fn e1_parallel_elastic_force() {
    for (variant, values) in [
        (
            "hl1997",
            [
                (1.0, "16.6151646419"),
                (1.2, "45.5391012785"),
                (1.5, "100.8473615"),
            ],
        ),
        (
            "hl2002",
            [
                (1.0, "0.0143205078082"),
                (1.2, "10.401450046"),
                (1.5, "35.9476756576"),
            ],
        ),
    ] {
        let p = params(variant);
        let d = DerivedConstants::new(&p);
        for (x, printed) in values {
            let f = parallel_elastic_force_n(&p, &d, x * p.optimal_fibre_length_along_tendon_m);
            assert_spec(f, printed, SANITY, &format!("{variant} F_PEE({x})"));
        }
    }
    report("e1_parallel_elastic_force");
}

#[test]
fn e1_serial_elastic_force() {
    for (variant, printed) in [
        (
            "hl1997",
            ["0", "2.56805027551", "16.15674", "33.2192170526"],
        ),
        (
            "hl2002",
            ["0", "1.36973581882", "8.6176138", "17.7183258069"],
        ),
    ] {
        let p = params(variant);
        let d = DerivedConstants::new(&p);
        let slack = p.tendon_slack_length_m;
        let lengths = [
            slack,
            1.01 * slack,
            d.tendon_transition_length_m,
            1.04 * slack,
        ];
        for (l_see, printed) in lengths.into_iter().zip(printed) {
            let f = serial_elastic_force_n(&p, &d, l_see);
            assert_spec(f, printed, SANITY, &format!("{variant} F_SEE({l_see})"));
        }
    }
    report("e1_serial_elastic_force");
}

#[test]
fn e1_first_order_steady_state() {
    let ActivationDynamics::FirstOrder(law) = params("hl1997").activation_dynamics else {
        panic!("the benchmark uses the first-order law");
    };
    for (s, printed) in [
        (1.0, "1.0001"),
        (0.12074, "0.2155647822"),
        (0.474191, "0.6434236941"),
        (0.026669, "0.0520524793"),
    ] {
        assert_spec(law.steady_state(s), printed, SANITY, &format!("q_ss({s})"));
    }
    // The steady state is the fixed point of the Euler update.
    let q = law.steady_state(0.474191);
    assert!((law.advance(q, 0.474191, 5e-5) - q).abs() < 1e-15);
    report("e1_first_order_steady_state");
}

#[test]
fn e2_static_equilibria() {
    for (variant, length, q, l_ce, l_norm, force) in [
        (
            "hl1997",
            0.0717682,
            1e-4,
            "0.0376786193307",
            "0.791491144",
            "0.00351689614927",
        ),
        (
            "hl1997",
            0.0717682,
            1.0001,
            "0.0363123511309",
            "0.762790804",
            "33.7302509794",
        ),
        (
            "hl1997",
            0.0717682,
            0.215565,
            "0.0370987914126",
            "0.779311063",
            "7.45302611636",
        ),
        (
            "hl2002",
            0.0817025,
            1e-4,
            "0.047161756466",
            "0.970492378",
            "0.00214280495752",
        ),
        (
            "hl2002",
            0.0817025,
            1.0001,
            "0.0456034338144",
            "0.938425289",
            "21.253023623",
        ),
        (
            "k3",
            0.0837985,
            1e-4,
            "0.0491294358098",
            "1.010983190",
            "0.240750583413",
        ),
        (
            "k3",
            0.0837985,
            1.0001,
            "0.0476883309735",
            "0.981328203",
            "21.4602029391",
        ),
    ] {
        let p = params(variant);
        let d = DerivedConstants::new(&p);
        let what = format!("{variant} L = {length}, q = {q}");
        let l = equilibrium_contractile_length_m(&p, &d, length, q);
        assert_spec(l, l_ce, SANITY, &format!("{what}: l_CE"));
        assert_spec(
            l / p.optimal_fibre_length_along_tendon_m,
            l_norm,
            SANITY,
            &format!("{what}: l_CE/lopt"),
        );
        // F_MTC = F_SEE = q·Fmax·F_isom + F_PEE there; the hill model at u = 0 gives it too.
        let c = solve_contraction(&p, &d, l, length, 0.0, q);
        assert_spec(
            c.serial_elastic_force_n,
            force,
            SANITY,
            &format!("{what}: F_SEE"),
        );
        assert_spec(c.force_n, force, SANITY, &format!("{what}: F_MTC"));
        assert!(
            c.velocity_m_per_s.abs() < 1e-12,
            "{what}: v = {}",
            c.velocity_m_per_s
        );
    }
    report("e2_static_equilibria");
}

#[test]
fn e3_hill_model_evaluations() {
    let q = 1.0001;
    let hl1997 = params("hl1997");
    let d1997 = DerivedConstants::new(&hl1997);
    let l_eq = equilibrium_contractile_length_m(&hl1997, &d1997, 0.0717682, q);
    let lopt_1997 = hl1997.optimal_fibre_length_along_tendon_m;
    let hl2002 = params("hl2002");
    let d2002 = DerivedConstants::new(&hl2002);
    let lopt_2002 = hl2002.optimal_fibre_length_along_tendon_m;
    struct Row<'a> {
        what: &'a str,
        p: &'a EhtmParams,
        d: &'a DerivedConstants,
        l: f64,
        path: f64,
        u: f64,
        expected: [&'a str; 4],
        hill: Option<[&'a str; 2]>,
        branch: ContractionBranch,
    }
    let rows = [
        Row {
            what: "HL1997 equilibrium, u = -0.010",
            p: &hl1997,
            d: &d1997,
            l: l_eq,
            path: 0.0717682,
            u: -0.010,
            expected: [
                "-0.000367122512421",
                "33.0211728614",
                "-0.709078117957",
                "33.0211728614",
            ],
            hill: Some(["0.149938645", "0.424799873"]),
            branch: ContractionBranch::Concentric,
        },
        Row {
            what: "HL1997 equilibrium, u = +0.010",
            p: &hl1997,
            d: &d1997,
            l: l_eq,
            path: 0.0717682,
            u: 0.010,
            expected: [
                "2.09223537105e-05",
                "34.4972490269",
                "0.766998047548",
                "34.4972490269",
            ],
            hill: Some(["-1.10527761", "-0.00573454488"]),
            branch: ContractionBranch::Eccentric,
        },
        Row {
            what: "HL1997 l = lopt, L = lopt + 1.04 lSEE0",
            p: &hl1997,
            d: &d1997,
            l: lopt_1997,
            path: lopt_1997 + 1.04 * hl1997.tendon_slack_length_m,
            u: 0.0,
            expected: [
                "-0.0186623433069",
                "18.0451529991",
                "1.44110058847",
                "34.660317641",
            ],
            hill: None,
            branch: ContractionBranch::Concentric,
        },
        Row {
            what: "HL2002 l = lopt, L = lopt + 1.04 lSEE0",
            p: &hl2002,
            d: &d2002,
            l: lopt_2002,
            path: lopt_2002 + 1.04 * hl2002.tendon_slack_length_m,
            u: 0.0,
            expected: [
                "-0.00349274918737",
                "17.8450488704",
                "0.141043571283",
                "17.8593693782",
            ],
            hill: None,
            branch: ContractionBranch::Concentric,
        },
    ];
    // The path lengths the spec prints for rows 3 and 4.
    assert_spec(rows[2].path, "0.083046032", SANITY, "row 3 path length");
    assert_spec(rows[3].path, "0.08450534", SANITY, "row 4 path length");
    for row in &rows {
        let c = solve_contraction(row.p, row.d, row.l, row.path, row.u, q);
        let [v, f_ce, f_sde, f_mtc] = row.expected;
        assert_spec(
            c.velocity_m_per_s,
            v,
            SANITY,
            &format!("{}: v_CE", row.what),
        );
        assert_spec(
            c.contractile_force_n,
            f_ce,
            SANITY,
            &format!("{}: F_CE", row.what),
        );
        assert_spec(
            c.serial_damping_force_n,
            f_sde,
            SANITY,
            &format!("{}: F_SDE", row.what),
        );
        assert_spec(c.force_n, f_mtc, SANITY, &format!("{}: F_MTC", row.what));
        assert_eq!(c.branch, row.branch, "{}", row.what);
        assert_eq!(c.rule, VelocityRule::QuadraticRoot, "{}", row.what);
        if let Some([a, b]) = row.hill {
            assert_spec(c.hill.a_relative, a, SANITY, &format!("{}: A", row.what));
            assert_spec(c.hill.b_per_s, b, SANITY, &format!("{}: B", row.what));
        }
    }
    // "F_PEE = 16.6151646419 N in row 3 and 0.0143205078 N in row 4."
    let c3 = solve_contraction(&hl1997, &d1997, rows[2].l, rows[2].path, 0.0, q);
    assert_spec(
        c3.parallel_elastic_force_n,
        "16.6151646419",
        SANITY,
        "row 3 F_PEE",
    );
    let c4 = solve_contraction(&hl2002, &d2002, rows[3].l, rows[3].path, 0.0, q);
    assert_spec(
        c4.parallel_elastic_force_n,
        "0.0143205078",
        SANITY,
        "row 4 F_PEE",
    );
    report("e3_hill_model_evaluations");
}

/// The E.5 tolerance: 1e-6 relative (or the printed precision where that is coarser).
const WHOLE_TRIAL: f64 = 1e-6;

/// The HL1997 force-velocity deck of Part F for the EHTM: path `lp0 + len0` until `ramp_start`,
/// linear to `lp0` over `ramp_time`, held to 4.1 s; excitation 0 until 0.341 s, `excitation`
/// from 0.342 s, resampled at 100 points (§1.1); Δt = 5e-5 s. Returns the forces at t = 0 and
/// at 1.5 / 1.6 / 2.0 / 4.1 s (step n = round(t/Δt)).
fn force_velocity_trial(len0: f64, ramp_start: f64, ramp_time: f64, excitation: f64) -> [f64; 5] {
    let p = params("hl1997");
    let lp0 = p.initial_path_length_m;
    let dt = p.reference_time_step_s;
    assert_eq!(dt, 5e-5);
    let mut corners = vec![0.0, 0.341, 0.342, 4.1];
    if len0 != 0.0 {
        corners.extend([ramp_start, ramp_start + ramp_time]);
    }
    corners.sort_by(f64::total_cmp);
    let length = |t: f64| lp0 + len0 * (1.0 - ((t - ramp_start) / ramp_time).clamp(0.0, 1.0));
    let control = |t: f64| if t <= 0.341 { 0.0 } else { excitation };
    let trajectory = Trajectory::new(
        corners.clone(),
        corners.iter().map(|&t| length(t)).collect(),
        corners.iter().map(|&t| control(t)).collect(),
        ControlKind::Excitation,
    )
    .unwrap()
    .with_resampled_control(100);
    let mut model = Ehtm::new(p);
    let wanted = [0.0, 1.5, 1.6, 2.0, 4.1].map(|t: f64| (t / dt).round() as usize);
    let mut forces = [f64::NAN; 5];
    ReferenceStepping::new(dt, 1)
        .unwrap()
        .run(&mut model, &trajectory, |r| {
            if let Some(i) = wanted.iter().position(|&n| n == r.step) {
                forces[i] = r.force_n.unwrap();
            }
        })
        .unwrap();
    forces
}

#[test]
fn e5_whole_force_velocity_trials() {
    let cases = [
        (
            "isometric_max",
            0.0,
            1.5,
            1.0,
            1.0,
            [
                "0.003516896",
                "33.730250940",
                "33.730250973",
                "33.730250979",
                "33.730250979",
            ],
        ),
        (
            "force_velocity_04",
            0.004,
            1.51969,
            0.17046,
            1.0,
            [
                "3.032953839",
                "38.750377881",
                "14.310438861",
                "33.683033756",
                "33.730250979",
            ],
        ),
        (
            "force_velocity_11",
            -0.004,
            1.50535,
            0.18586,
            1.0,
            [
                "0.003059655",
                "29.010704278",
                "41.015381827",
                "38.128155764",
                "34.161578588",
            ],
        ),
        (
            "force_velocity_18",
            0.004,
            1.51969,
            0.17046,
            0.12074,
            [
                "3.032953839",
                "10.683000475",
                "1.686877556",
                "7.451820539",
                "7.453018655",
            ],
        ),
    ];
    for (name, len0, start, time, excitation, expected) in cases {
        let got = force_velocity_trial(len0, start, time, excitation);
        for ((g, e), t) in got
            .iter()
            .zip(expected)
            .zip(["0", "1.5", "1.6", "2.0", "4.1"])
        {
            assert_spec(*g, e, WHOLE_TRIAL, &format!("{name} at t = {t} s"));
        }
    }
    report("e5_whole_force_velocity_trials");
}
