//! VEXAT against the six reference trajectories of `vexat_testvectors.json` (`vexat.md` §8.4),
//! produced by the compiled `umat43.f` in LS-DYNA's call sequence (§6.3). The file is read from
//! the shared spec folder at test time; if it is missing the tests fail.
//!
//! Tolerance: 1e-9 relative (1e-12 absolute where the reference is within 1e-12 of zero) on the
//! force and every listed quantity at every sampled row. A faithful port agrees to ~1e-15
//! (the spec's own re-implementation: ≤ 4e-16); 1e-9 leaves room for `libm` differences in
//! `tanh`, `exp` and `atan2` while still catching any wrong grid point of the initial search
//! (1e-6 and more) or any misordered update.

use std::collections::HashMap;

use muscle::registry::Initialization;
use muscle::vexat::{Vexat, VexatParams};
use muscle::{Control, MuscleInput, MuscleModel};
use serde_json::Value;

const RELATIVE_TOLERANCE: f64 = 1e-9;
const ABSOLUTE_TOLERANCE: f64 = 1e-12;

fn spec_file(name: &str) -> Value {
    let path = format!("{}/../../../shared/spec/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("the reference file {path} is needed: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn params(variant: &str) -> VexatParams {
    let file = variant.to_lowercase();
    let path = format!(
        "{}/../../models/catsoleus/{file}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    VexatParams::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn number(case: &Value, key: &str) -> f64 {
    case[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{}: `{key}` is not a number", case["id"]))
}

/// One reference case, with its inputs exactly as the file defines them.
struct Case<'a> {
    json: &'a Value,
    dt: f64,
    columns: Vec<String>,
}

impl Case<'_> {
    fn id(&self) -> &str {
        self.json["id"].as_str().unwrap()
    }

    /// `lp(t)`: the file's `path` definition (ramp, plus the sine where given). The ramp is
    /// evaluated as the interpolation between its two end lengths, `lp0 + (lp1 − lp0)·(t −
    /// t0)/(t1 − t0)` with `lp1 = lp0 + dl`: this is how the harness rounded it (it reproduces
    /// the file's `lp` and `vp` columns bit for bit; `lp0 + dl·(t − t0)/(t1 − t0)` differs in
    /// the last bit at some steps, which the differenced velocity magnifies to ~3e-11).
    fn path_length_m(&self, t: f64) -> f64 {
        let c = self.json;
        let (lp0, dl, t0, t1) = (
            number(c, "lp0"),
            number(c, "dl"),
            number(c, "t0"),
            number(c, "t1"),
        );
        let lp1 = lp0 + dl;
        let mut lp = if t <= t0 {
            lp0
        } else if t < t1 {
            lp0 + (lp1 - lp0) * (t - t0) / (t1 - t0)
        } else {
            lp1
        };
        if c.get("sAmp").is_some() {
            let (amp, freq, start) = (number(c, "sAmp"), number(c, "sFreq"), number(c, "sStart"));
            if t > start {
                lp += amp * (2.0 * std::f64::consts::PI * freq * (t - start)).sin();
            }
        }
        lp
    }

    /// `u(t)`: `a0` before `tAct`, `a1` from it on, as an activation (ctl 1) or excitation (0).
    fn control(&self, t: f64) -> Control {
        let c = self.json;
        let u = if t < number(c, "tAct") {
            number(c, "a0")
        } else {
            number(c, "a1")
        };
        match c["ctl"].as_i64() {
            Some(1) => Control::Activation(u),
            Some(0) => Control::Excitation(u),
            other => panic!("{}: unexpected ctl {other:?}", self.id()),
        }
    }

    fn model(&self, mode: Initialization) -> Vexat {
        let mut p = params(self.json["var"].as_str().unwrap());
        p.rigid_tendon = self.json["rg"].as_i64() == Some(1);
        Vexat::new(p, mode).unwrap()
    }

    fn last_step(&self) -> usize {
        (number(self.json, "tend") / self.dt).round() as usize
    }

    /// Runs the §6.3 sequence, `t_k = k·dt`, calling `visit(k, model, force)` after call k.
    fn run(&self, mode: Initialization, mut visit: impl FnMut(usize, &Vexat, Option<f64>)) {
        let mut model = self.model(mode);
        let mut previous_length = self.path_length_m(0.0);
        for k in 0..=self.last_step() {
            let t = k as f64 * self.dt;
            let lp = self.path_length_m(t);
            // vp_k = ((lp_k − lp_{k−1})/lp_k)/dt·sqrt(lp_k²): LS-DYNA's strain increment / dt
            // times the length, as the file's `vp` field defines it; 0 at k = 0.
            let vp = if k == 0 {
                0.0
            } else {
                ((lp - previous_length) / lp) / self.dt * (lp * lp).sqrt()
            };
            previous_length = lp;
            let input = MuscleInput {
                time_s: t,
                path_length_m: lp,
                path_velocity_m_per_s: vp,
                control: self.control(t),
            };
            let output = if k == 0 {
                model.initialize(&input)
            } else {
                model.step(&input, self.dt)
            }
            .unwrap_or_else(|e| panic!("{}: call {k}: {e}", self.id()));
            visit(k, &model, output.force_n);
        }
    }

    fn column(&self, name: &str) -> usize {
        self.columns
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }
}

/// The file's columns evaluated at call k, and the diagnostic that holds each.
const CALL_COLUMNS: &[(&str, &str)] = &[
    ("lp", "path_length_m"),
    ("vp", "path_velocity_m_per_s"),
    ("e", "excitation"),
    ("lceN", "ce_length_norm"),
    ("alpha", "pennation_angle_rad"),
    ("fceATN", "ce_force_along_tendon_norm"),
    ("ltN", "tendon_length_norm"),
    ("ftN", "tendon_force_norm"),
    ("falN", "active_force_length_multiplier"),
    ("vaNN", "attachment_velocity_nn"),
    ("fvN", "force_velocity_multiplier"),
    ("fecmHN", "half_ecm_force_norm"),
    ("f1HN", "half_proximal_titin_force_norm"),
    ("l2HN", "half_distal_titin_length_norm"),
    ("f2HN", "half_distal_titin_force_norm"),
    ("lxHN", "half_crossbridge_stretch_norm"),
    ("vxHN", "half_crossbridge_stretch_rate_norm_per_s"),
    ("fxHN", "half_crossbridge_force_norm"),
    ("ftFcnN", "tendon_elastic_force_norm"),
    ("ftBetaN", "tendon_damping_force_norm"),
];

/// The state columns (after the Euler update of call k), with the state index, the diagnostic
/// of the state at call k and that of its derivative.
const STATE_COLUMNS: &[(&str, usize, &str, &str)] = &[
    ("a", 0, "activation", "activation_rate_per_s"),
    (
        "lceATN",
        1,
        "ce_length_along_tendon_norm",
        "ce_velocity_along_tendon_norm_per_s",
    ),
    (
        "l1HN",
        2,
        "half_proximal_titin_length_norm",
        "half_proximal_titin_velocity_norm_per_s",
    ),
    (
        "lsHN",
        3,
        "half_crossbridge_attachment_position_norm",
        "half_crossbridge_attachment_velocity_norm_per_s",
    ),
    (
        "vsHNN",
        4,
        "half_crossbridge_attachment_velocity_nn",
        "half_crossbridge_attachment_acceleration_nn_per_s",
    ),
];

fn diagnostic(model: &Vexat, name: &str) -> f64 {
    let i = model
        .diagnostic_names()
        .iter()
        .position(|n| *n == name)
        .unwrap_or_else(|| panic!("no diagnostic {name}"));
    model.diagnostics()[i]
}

/// Worst errors per quantity, and every failure.
#[derive(Default)]
struct Comparison {
    worst: Vec<(String, f64)>,
    failures: Vec<String>,
}

impl Comparison {
    fn check(&mut self, quantity: &str, k: usize, actual: f64, expected: f64) {
        let diff = (actual - expected).abs();
        let relative = if expected.abs() > ABSOLUTE_TOLERANCE {
            diff / expected.abs()
        } else {
            0.0
        };
        let ok = diff <= ABSOLUTE_TOLERANCE || diff <= RELATIVE_TOLERANCE * expected.abs();
        if !ok {
            self.failures.push(format!(
                "{quantity} at k = {k}: got {actual:.16e}, expected {expected:.16e} (rel {relative:.1e})"
            ));
        }
        match self.worst.iter_mut().find(|(q, _)| q == quantity) {
            Some((_, w)) => *w = w.max(relative),
            None => self.worst.push((quantity.to_string(), relative)),
        }
    }

    fn report(&self, id: &str) {
        let overall = self.worst.iter().map(|w| w.1).fold(0.0, f64::max);
        println!("{id}: worst relative error {overall:.2e}");
        for (q, w) in &self.worst {
            println!("    {q:>10}: {w:.2e}");
        }
        assert!(
            self.failures.is_empty(),
            "{id}: {} mismatches, first: {}",
            self.failures.len(),
            self.failures[..self.failures.len().min(10)].join("; ")
        );
    }
}

fn check_case(index: usize) {
    let file = spec_file("vexat_testvectors.json");
    let columns: Vec<String> = file["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap().to_string())
        .collect();
    let case = Case {
        json: &file["cases"][index],
        dt: file["dt"].as_f64().unwrap(),
        columns,
    };
    let rows: HashMap<usize, &Vec<Value>> = case.json["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let r = r.as_array().unwrap();
            (r[0].as_u64().unwrap() as usize, r)
        })
        .collect();
    let value = |row: &Vec<Value>, name: &str| row[case.column(name)].as_f64().unwrap();
    let prescribed_activation = case.json["ctl"].as_i64() == Some(1);
    let rigid = case.json["rg"].as_i64() == Some(1);
    let dt = case.dt;

    let mut cmp = Comparison::default();
    let mut checked_rows = 0;
    let mut worst_residuals: [f64; 2] = [0.0, 0.0];
    case.run(Initialization::AsCompiled, |k, model, force| {
        if k >= 2 {
            let force_balance = diagnostic(model, "force_balance_error_norm").abs();
            let velocity_balance = diagnostic(model, "velocity_balance_error_m_per_s").abs();
            worst_residuals[0] = worst_residuals[0].max(force_balance);
            worst_residuals[1] = worst_residuals[1].max(velocity_balance);
        }
        if let Some(row) = rows.get(&k) {
            checked_rows += 1;
            if k >= 2 {
                cmp.check(
                    "F_N",
                    k,
                    force.expect("a dynamics call returns a force"),
                    value(row, "F_N"),
                );
                for (column, name) in CALL_COLUMNS {
                    cmp.check(column, k, diagnostic(model, name), value(row, column));
                }
            } else {
                assert_eq!(force, None, "no force on initialisation calls");
            }
            // States the next call overwrites before using (the prescribed activation, the
            // rigid-tendon CE length) are compared as the Fortran's update writes them, from
            // this call's state and derivative.
            for &(column, _, state, rate) in STATE_COLUMNS {
                let overwritten =
                    (column == "a" && prescribed_activation) || (column == "lceATN" && rigid);
                if overwritten {
                    let updated = diagnostic(model, state) + diagnostic(model, rate) * dt;
                    cmp.check(column, k, updated, value(row, column));
                }
            }
        }
        if k >= 1
            && let Some(row) = rows.get(&(k - 1))
        {
            // Row k−1 holds the states after call k−1's update: the states entering call k.
            for &(column, index, _, _) in STATE_COLUMNS {
                let overwritten =
                    (column == "a" && prescribed_activation) || (column == "lceATN" && rigid);
                if !overwritten {
                    cmp.check(column, k - 1, model.state()[index], value(row, column));
                }
            }
        }
    });
    assert_eq!(checked_rows, rows.len(), "{}: every row visited", case.id());
    println!(
        "{}: max |errForce| {:.1e}, max |errVelocity| {:.1e} m/s",
        case.id(),
        worst_residuals[0],
        worst_residuals[1]
    );
    // vexat.md §8.2: both residuals are 0 to round-off at every dynamics call.
    assert!(
        worst_residuals[0] <= 1e-12,
        "errForce {:e}",
        worst_residuals[0]
    );
    assert!(
        worst_residuals[1] <= 1e-12,
        "errVelocity {:e}",
        worst_residuals[1]
    );
    cmp.report(case.id());

    // The same case with the intended initialisation (§5.8 switches off).
    if let Some(intended) = case.json["F_N_intended_behaviour"].as_array() {
        let expected: HashMap<usize, f64> = intended
            .iter()
            .map(|r| (r[0].as_u64().unwrap() as usize, r[1].as_f64().unwrap()))
            .collect();
        let mut cmp = Comparison::default();
        let mut seen = 0;
        case.run(Initialization::Intended, |k, _, force| {
            if let Some(&f) = expected.get(&k) {
                seen += 1;
                cmp.check("F_intended", k, force.unwrap(), f);
            }
        });
        assert_eq!(seen, expected.len());
        cmp.report(&format!("{} (intended initialisation)", case.id()));
    }
}

#[test]
fn tv1_hl1997_isometric_activation() {
    check_case(0);
}

#[test]
fn tv2_hl2002_active_lengthening() {
    check_case(1);
}

#[test]
fn tv3_k12_sinusoid() {
    check_case(2);
}

#[test]
fn tv4_k3_sinusoid() {
    check_case(3);
}

#[test]
fn tv5_hl2002_rigid_tendon_ramp() {
    check_case(4);
}

#[test]
fn tv6_hl1997_excitation_driven() {
    check_case(5);
}

#[test]
fn the_cases_are_the_six_of_the_spec() {
    let file = spec_file("vexat_testvectors.json");
    let ids: Vec<&str> = file["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids.len(), 6);
    assert!(
        ids[0].starts_with("TV1") && ids[5].starts_with("TV6"),
        "{ids:?}"
    );
}
