//! The EHTM against published LS-DYNA runs of umat41 v1.0 (`ehtm_mat156.md` Part D; data in
//! `shared/data/ehtm_lsdyna_runs/`): the cat isometric run with Hatze's activation, and the
//! piglet isometric runs at eight lengths with the first-order and with Hatze's law.
//!
//! Reproduction details (Part D): the last row of each force file repeats the one before and is
//! dropped; the time step of each run is LS-DYNA's truss step `TSSFAC·L/√(E/ρ)`,
//! `E = 9KG/(3K + G)` with `K = cm(3)`, `G = cm(4)`, `ρ = 1e-6`; the excitation
//! (0,0),(0.1,0),(0.1,1),(1.1,1),(1.1,0),(1.5,0) is resampled at 100 points on [0, 1.5] (§1.1);
//! the piglet lengths are 0.0615 m × {0.85 … 1.10} rounded to 0.1 mm.
//!
//! The run parameters are test fixtures, written here as parameter-file text.

use std::path::PathBuf;

use muscle::ehtm::{Ehtm, EhtmParams};
use muscle::params::ParameterFile;
use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};

/// Acceptance limits for the force, N. LS-DYNA wrote its outputs in single precision (about
/// 1e-7 relative, 4e-6 N at the piglet's 38 N peaks); Part D reproduces them to rms ≤ 5.1e-6 N,
/// max ≤ 3.7e-5 N.
const FORCE_RMS_LIMIT_N: f64 = 1e-5;
const FORCE_MAX_LIMIT_N: f64 = 1e-4;

/// The data directory: `MUSCLEBENCH_DATA` if set, else `shared/data` beside the workspace.
fn data_dir() -> PathBuf {
    match std::env::var_os("MUSCLEBENCH_DATA") {
        Some(dir) => PathBuf::from(dir),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"),
    }
}

/// `(time, value)` rows of a run file; a missing or malformed file fails the test.
fn read_run(name: &str) -> Vec<(f64, f64)> {
    let path = data_dir().join("ehtm_lsdyna_runs").join(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read the LS-DYNA run {}: {e}", path.display()));
    text.lines()
        .skip(1)
        .filter(|line| !line.trim().is_empty())
        .map(|line| {
            let (t, v) = line
                .split_once(',')
                .unwrap_or_else(|| panic!("{}: malformed row {line:?}", path.display()));
            (t.trim().parse().unwrap(), v.trim().parse().unwrap())
        })
        .collect()
}

/// A force file without its repeated last row (Part D).
fn read_forces(name: &str) -> Vec<(f64, f64)> {
    let mut rows = read_run(name);
    let last = rows.pop().expect("a non-empty run");
    assert_eq!(
        rows.last().map(|r| r.1),
        Some(last.1),
        "{name}: the last row repeats the one before"
    );
    rows
}

/// LS-DYNA's truss time step for these runs (Part D).
fn truss_time_step_s(length_m: f64, bulk: f64, shear: f64, tssfac: f64) -> f64 {
    let modulus = 9.0 * bulk * shear / (3.0 * bulk + shear);
    tssfac * length_m / (modulus / 1e-6).sqrt()
}

/// The piglet card (`matpiglet.k`) or the cat card (`matcat.k`) with the given activation
/// table, as the text of a parameter file.
fn card(mechanics: &str, activation: &str, length_m: f64, dt_s: f64) -> EhtmParams {
    let text = format!(
        "description = \"LS-DYNA regression fixture\"\nvariant = \"fixture\"\n[ehtm]\n\
         source = \"ehtm_mat156.md Part D\"\n{mechanics}\nserial_damping_factor = 0.3\n\
         serial_damping_minimum_ratio = 0.01\ninitial_path_length_m = {length_m}\n\
         reference_time_step_s = {dt_s}\n{activation}"
    );
    let file = ParameterFile::parse(&text, "fixture.toml").unwrap_or_else(|e| panic!("{e}"));
    EhtmParams::from_file(&file).unwrap_or_else(|e| panic!("{e}"))
}

const PIGLET: &str = "maximum_isometric_force_along_tendon_n = 30.0
optimal_fibre_length_along_tendon_m = 0.015
force_length_descending_width = 0.14
force_length_descending_exponent = 3.0
force_length_ascending_width = 0.57
force_length_ascending_exponent = 4.0
relative_hill_constant_a = 0.1
relative_hill_constant_b_per_s = 1.0
eccentric_slope_ratio = 2.0
eccentric_asymptotic_force_ratio = 1.8
parallel_elastic_rest_length_normalized = 0.89999998
parallel_elastic_exponent = 2.5
parallel_elastic_reference_force_normalized = 1.0
tendon_slack_length_m = 0.045
tendon_transition_strain = 0.1825
tendon_linear_strain_per_transition_force = 0.073
tendon_transition_force_n = 60.0";

const CAT: &str = "maximum_isometric_force_along_tendon_n = 10.0
optimal_fibre_length_along_tendon_m = 0.053
force_length_descending_width = 0.35
force_length_descending_exponent = 1.5
force_length_ascending_width = 0.35
force_length_ascending_exponent = 3.0
relative_hill_constant_a = 0.07
relative_hill_constant_b_per_s = 0.2
eccentric_slope_ratio = 2.0
eccentric_asymptotic_force_ratio = 1.5
parallel_elastic_rest_length_normalized = 0.9
parallel_elastic_exponent = 2.5
parallel_elastic_reference_force_normalized = 2.0
tendon_slack_length_m = 0.060
tendon_transition_strain = 0.0425
tendon_linear_strain_per_transition_force = 0.017
tendon_transition_force_n = 4.0";

/// The piglet card's first-order law: q0 = 1e-4, τ_q = 0.025 s, β_q = 0.5.
const PIGLET_FIRST_ORDER: (&str, f64, f64) = (
    "activation_dynamics = \"first_order\"\n[ehtm.activation]\nminimum_activation = 1e-4\n\
     time_constant_s = 0.025\ndeactivation_rate_ratio = 0.5\n",
    1e-4,
    0.025,
);

/// Hatze's law of the piglet runs: q0 = 0.005, c = 1.373e-4, η = 5.27e4, k = 2.9, m = 11.3.
const PIGLET_HATZE: (&str, f64, f64) = (
    "activation_dynamics = \"hatze\"\n[ehtm.activation]\nminimum_activation = 0.005\n\
     calcium_scale_mol_per_l = 1.373e-4\ncalcium_sensitivity_l_per_mol = 5.27e4\n\
     length_dependence_constant = 2.9\ncalcium_rate_constant_per_s = 11.3\n",
    0.005,
    1.373e-4,
);

/// Hatze's law of the cat run: q0 = 1e-4, c = 1.373e-4, η = 5.27e4, k = 2.9, m = 22.54.
const CAT_HATZE: (&str, f64, f64) = (
    "activation_dynamics = \"hatze\"\n[ehtm.activation]\nminimum_activation = 1e-4\n\
     calcium_scale_mol_per_l = 1.373e-4\ncalcium_sensitivity_l_per_mol = 5.27e4\n\
     length_dependence_constant = 2.9\ncalcium_rate_constant_per_s = 22.54\n",
    1e-4,
    1.373e-4,
);

/// The piglet lengths of Part D: 0.0615 m × h rounded to 0.1 mm, with their file tags.
const PIGLET_LENGTHS: [(&str, f64); 8] = [
    ("085", 0.0523),
    ("088", 0.0541),
    ("091", 0.0560),
    ("094", 0.0578),
    ("100", 0.0615),
    ("103", 0.0633),
    ("108", 0.0664),
    ("110", 0.0677),
];

/// One isometric run at `length_m` with the Part D excitation (resampled at 100 points) and
/// step `dt_s`: force and activation at every step up to 1.5 s.
fn run(params: EhtmParams, length_m: f64, dt_s: f64) -> Vec<(f64, f64)> {
    // The excitation's steps at 0.1 s and 1.1 s, written 1 ns wide (the trajectory needs
    // increasing times); after resampling on the 1.5/99 s grid the curve is the same.
    let time = vec![0.0, 0.1, 0.1 + 1e-9, 1.1, 1.1 + 1e-9, 1.5];
    let excitation = vec![0.0, 0.0, 1.0, 1.0, 0.0, 0.0];
    let trajectory = Trajectory::new(time, vec![length_m; 6], excitation, ControlKind::Excitation)
        .unwrap()
        .with_resampled_control(100);
    let mut model = Ehtm::new(params);
    let mut out = Vec::new();
    ReferenceStepping::new(dt_s, 1)
        .unwrap()
        .run(&mut model, &trajectory, |r| {
            out.push((r.force_n.unwrap(), r.activation));
        })
        .unwrap();
    out
}

/// Checks that the file's times are `n·dt` (to `rel` relative) and that the run has as many
/// steps as the file has rows.
fn check_time_grid(name: &str, rows: &[(f64, f64)], dt_s: f64, steps: usize, rel: f64) {
    assert_eq!(rows.len(), steps, "{name}: rows vs simulated steps");
    for (n, (t, _)) in rows.iter().enumerate().skip(1) {
        let err = ((t - n as f64 * dt_s) / t).abs();
        assert!(
            err <= rel,
            "{name}: row {n} at {t} s is not n·dt (relative {err:.1e})"
        );
    }
}

/// rms and max of the force error, N.
fn force_errors(name: &str, data: &[(f64, f64)], run: &[(f64, f64)]) -> (f64, f64) {
    let mut sum = 0.0;
    let mut max: f64 = 0.0;
    for ((_, expected), (force, _)) in data.iter().zip(run) {
        let e = force - expected;
        sum += e * e;
        max = max.max(e.abs());
    }
    let rms = (sum / data.len() as f64).sqrt();
    eprintln!("{name}: force rms {rms:.2e} N, max {max:.2e} N");
    assert!(
        rms <= FORCE_RMS_LIMIT_N && max <= FORCE_MAX_LIMIT_N,
        "{name}: rms {rms:.2e} N (limit {FORCE_RMS_LIMIT_N:.0e}), max {max:.2e} N (limit {FORCE_MAX_LIMIT_N:.0e})"
    );
    (rms, max)
}

/// The largest activation error against an activation file.
fn activation_error(name: &str, data: &[(f64, f64)], run: &[(f64, f64)]) -> f64 {
    assert_eq!(data.len(), run.len(), "{name}: rows vs simulated steps");
    let max = data
        .iter()
        .zip(run)
        .map(|((_, q_file), (_, q))| (q - q_file).abs())
        .fold(0.0, f64::max);
    eprintln!("{name}: activation max error {max:.2e}");
    max
}

#[test]
fn piglet_lengths_are_the_rounded_products() {
    for (tag, length) in PIGLET_LENGTHS {
        let h: f64 = tag.parse::<f64>().unwrap() / 100.0;
        let rounded = (0.0615 * h * 1e4).round() / 1e4;
        assert!(
            (rounded - length).abs() < 1e-12,
            "h{tag}: {rounded} vs {length}"
        );
    }
}

#[test]
fn cat_isometric_hatze() {
    let length = 0.113;
    let (activation, bulk, shear) = CAT_HATZE;
    let dt = truss_time_step_s(length, bulk, shear, 0.49999998);
    let data = read_forces("cat_isometric_simulation.csv");
    let out = run(card(CAT, activation, length, dt), length, dt);
    // Single-precision time stamps.
    check_time_grid("cat", &data, dt, out.len(), 2e-7);
    force_errors("cat isometric (Hatze)", &data, &out);
}

#[test]
fn piglet_isometric_first_order() {
    let (activation, bulk, shear) = PIGLET_FIRST_ORDER;
    for (tag, length) in PIGLET_LENGTHS {
        let name = format!("isometric_piglet_h{tag}.csv");
        let dt = truss_time_step_s(length, bulk, shear, 0.89999998);
        let data = read_forces(&name);
        let out = run(card(PIGLET, activation, length, dt), length, dt);
        check_time_grid(&name, &data, dt, out.len(), 2e-7);
        force_errors(&name, &data, &out);
        if tag == "100" {
            // The activation file of this run has double-precision time stamps.
            let name = "isometric_piglet_zajac_h100_activationlevel.csv";
            let q = read_run(name);
            check_time_grid(name, &q, dt, out.len(), 1e-12);
            let error = activation_error(name, &q, &out);
            assert!(error <= 1e-12, "{name}: activation error {error:.1e}");
        }
    }
}

#[test]
fn piglet_isometric_hatze() {
    let (activation, bulk, shear) = PIGLET_HATZE;
    for (tag, length) in PIGLET_LENGTHS {
        let name = format!("isometric_piglet_hatze_h{tag}_force.csv");
        let dt = truss_time_step_s(length, bulk, shear, 0.89999998);
        let data = read_forces(&name);
        let out = run(card(PIGLET, activation, length, dt), length, dt);
        check_time_grid(&name, &data, dt, out.len(), 2e-7);
        force_errors(&name, &data, &out);
        let name = format!("isometric_piglet_hatze_h{tag}_activationlevel.csv");
        let q = read_run(&name);
        check_time_grid(&name, &q, dt, out.len(), 1e-12);
        // Part D reproduces these to 6.5e-7.
        let error = activation_error(&name, &q, &out);
        assert!(error <= 1e-6, "{name}: activation error {error:.1e}");
    }
}
