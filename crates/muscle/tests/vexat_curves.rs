//! The VEXAT curve files against `vexat_curves.json` (every control point, read at test time)
//! and the curve sanity values of `vexat.md` §8.1, including the midpoint of every segment of
//! every curve checked by hand.

use muscle::curves::BezierCurve;
use muscle::registry::Initialization;
use muscle::vexat::{DYNAMICS_CURVE_TOLERANCE, Vexat, VexatCurves, VexatParams};
use serde_json::Value;

const TOL: f64 = DYNAMICS_CURVE_TOLERANCE;

fn spec_file(name: &str) -> Value {
    let path = format!("{}/../../../shared/spec/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("the reference file {path} is needed: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn curves(animal: &str) -> VexatCurves {
    let path = format!(
        "{}/../../models/vexat/curves_{animal}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    VexatCurves::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The HL2002 muscle: its constants hold the titin curves interpolated at Q = 0.5925293.
fn hl2002() -> Vexat {
    let path = format!(
        "{}/../../models/catsoleus/hl2002.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Vexat::new(
        VexatParams::load(&path).unwrap(),
        Initialization::AsCompiled,
    )
    .unwrap()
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

/// Agreement with a value the spec prints with fewer digits: within half a unit of its last
/// printed significant digit (plus 1e-15 relative for the print's own rounding).
fn assert_printed(actual: f64, printed: &str, what: &str) {
    let expected: f64 = printed.parse().unwrap();
    let mantissa = printed.split(['e', 'E']).next().unwrap();
    let exponent: i32 = printed
        .split(['e', 'E'])
        .nth(1)
        .map_or(0, |e| e.parse().unwrap());
    let decimals = mantissa.split('.').nth(1).map_or(0, str::len) as i32;
    let tolerance = 0.5 * 10f64.powi(exponent - decimals) + 1e-15 * expected.abs();
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: got {actual:.17e}, spec prints {printed} (tolerance {tolerance:.1e})"
    );
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Every control point, domain, end value and (where stored) end slope of `curve` equals the
/// JSON's `reference`, bit for bit.
fn assert_same_curve(curve: &BezierCurve, reference: &Value, with_slopes: bool, what: &str) {
    let segments = reference["segments"].as_array().unwrap();
    assert_eq!(
        curve.segments().len(),
        segments.len(),
        "{what}: segment count"
    );
    for (k, (s, r)) in curve.segments().iter().zip(segments).enumerate() {
        assert_eq!(
            s.x.to_vec(),
            numbers(&r["x"]),
            "{what}: x of segment {}",
            k + 1
        );
        assert_eq!(
            s.y.to_vec(),
            numbers(&r["y"]),
            "{what}: y of segment {}",
            k + 1
        );
    }
    assert_eq!(
        curve.domain().to_vec(),
        numbers(&reference["domain"]),
        "{what}: domain"
    );
    assert_eq!(
        curve.end_values().to_vec(),
        numbers(&reference["yEnd"]),
        "{what}: yEnd"
    );
    if with_slopes {
        assert_eq!(
            curve.end_slopes().to_vec(),
            numbers(&reference["dydxEnd"]),
            "{what}: dydxEnd"
        );
    }
}

#[test]
fn curve_files_hold_every_control_point_of_the_spec() {
    let spec = spec_file("vexat_curves.json");
    let by_id = |id: &str| {
        spec["curves"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["id"] == id)
            .unwrap_or_else(|| panic!("no curve {id} in vexat_curves.json"))
    };
    let mut compared = 0;
    for animal in ["feline", "human"] {
        let c = curves(animal);
        assert_eq!(c.animal.name(), animal);
        let own = |short: &str| format!("{short}_{animal}");
        for (curve, id) in [
            (&c.active_force_length, own("fal")),
            (&c.force_velocity, own("fv")),
            (&c.ecm_force_length, own("fecm")),
            (&c.tendon_force_length, "ft".to_string()),
            (&c.tendon_stiffness, "kt".to_string()),
            (&c.compressive_force_length, "fcp".to_string()),
        ] {
            assert_same_curve(curve, by_id(&id), true, &format!("{animal} {id}"));
            compared += 1;
        }
        for (pair, id) in [(&c.proximal_titin, own("f1")), (&c.distal_titin, own("f2"))] {
            let reference = by_id(&id);
            assert_same_curve(&pair.q0, &reference["Q0"], false, &format!("{id} Q0"));
            assert_same_curve(&pair.q1, &reference["Q1"], false, &format!("{id} Q1"));
            compared += 2;
        }
    }
    // fal, fv, fecm, f1 and f2 (Q0 and Q1 each), ft, kt and fcp in each file.
    assert_eq!(compared, 2 * 10);
}

/// The numbers of the arrays named `keys`, in order, that follow `anchor` in the JSON `text`,
/// parsed with Rust's correctly rounded `f64` parser. (`serde_json` without its
/// `float_roundtrip` feature parses 17-digit numbers to within an ulp only; the transcribed
/// control points have at most 13 digits and parse exactly either way.)
fn exact_arrays(text: &str, anchor: &str, keys: &[&str]) -> Vec<Vec<f64>> {
    let mut at = text.find(anchor).unwrap_or_else(|| panic!("no {anchor}"));
    keys.iter()
        .map(|key| {
            at += text[at..]
                .find(&format!("\"{key}\""))
                .unwrap_or_else(|| panic!("no {key}"));
            let open = at + text[at..].find('[').unwrap();
            let close = open + text[open..].find(']').unwrap();
            at = close;
            text[open + 1..close]
                .split(',')
                .map(|n| {
                    n.trim()
                        .parse::<f64>()
                        .unwrap_or_else(|e| panic!("{key}: {n}: {e}"))
                })
                .collect()
        })
        .collect()
}

#[test]
fn titin_curves_interpolated_at_the_benchmark_q() {
    // §3.3 and vexat_curves.json `derived_titin_curves_for_benchmark_Q` (computed there with
    // the same element-wise formula, so the control points agree bit for bit).
    let path = format!(
        "{}/../../../shared/spec/vexat_curves.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let m = hl2002();
    let c = m.constants();
    for (curve, id) in [
        (&c.proximal_titin, "f1_feline_Q0.5925293"),
        (&c.distal_titin, "f2_feline_Q0.5925293"),
    ] {
        let keys = ["x", "y", "x", "y", "domain", "yEnd", "dydxEnd"];
        let r = exact_arrays(&text, &format!("\"id\": \"{id}\""), &keys);
        for (k, s) in curve.segments().iter().enumerate() {
            assert_eq!(s.x.to_vec(), r[2 * k], "{id}: x of segment {}", k + 1);
            assert_eq!(s.y.to_vec(), r[2 * k + 1], "{id}: y of segment {}", k + 1);
        }
        assert_eq!(curve.domain().to_vec(), r[4], "{id}: domain");
        assert_eq!(curve.end_values().to_vec(), r[5], "{id}: yEnd");
        assert_eq!(curve.end_slopes().to_vec(), r[6], "{id}: dydxEnd");
    }
}

#[test]
fn midpoint_of_every_segment_by_hand() {
    // §8.1 row 1: at u = 1/2, x = (x0 + 2x1 + x2)/4, y = (y0 + 2y1 + y2)/4 and
    // dy/dx = (y2 − y0)/(x2 − x0). Every segment of every curve of both files, and of the
    // titin curves interpolated at the benchmark Q.
    let m = hl2002();
    let mut checked = 0;
    let mut check = |curve: &BezierCurve, what: &str| {
        for (k, s) in curve.segments().iter().enumerate() {
            let xm = (s.x[0] + 2.0 * s.x[1] + s.x[2]) / 4.0;
            let e = curve.evaluate(xm, TOL);
            let what = format!("{what} segment {}", k + 1);
            let y = (s.y[0] + 2.0 * s.y[1] + s.y[2]) / 4.0;
            let slope = (s.y[2] - s.y[0]) / (s.x[2] - s.x[0]);
            assert_close(e.value, y, 1e-12, &format!("{what} value"));
            if slope == 0.0 {
                assert!(e.slope.abs() < 1e-12, "{what} slope {}", e.slope);
            } else {
                assert_close(e.slope, slope, 1e-12, &format!("{what} slope"));
            }
            checked += 1;
        }
    };
    for animal in ["feline", "human"] {
        let c = curves(animal);
        check(&c.active_force_length, &format!("{animal} fal"));
        check(&c.force_velocity, &format!("{animal} fv"));
        check(&c.ecm_force_length, &format!("{animal} fecm"));
        check(&c.proximal_titin.q0, &format!("{animal} f1 Q0"));
        check(&c.proximal_titin.q1, &format!("{animal} f1 Q1"));
        check(&c.distal_titin.q0, &format!("{animal} f2 Q0"));
        check(&c.distal_titin.q1, &format!("{animal} f2 Q1"));
        check(&c.tendon_force_length, &format!("{animal} ft"));
        check(&c.tendon_stiffness, &format!("{animal} kt"));
        check(&c.compressive_force_length, &format!("{animal} fcp"));
    }
    check(&m.constants().proximal_titin, "f1 at Q");
    check(&m.constants().distal_titin, "f2 at Q");
    // fal 10, fv 8, fecm 2, four titin curves of 2, ft 2, kt 2, fcp 2 per file; two at Q.
    assert_eq!(checked, 2 * (10 + 8 + 2 + 8 + 6) + 4);
}

#[test]
fn active_force_length_values() {
    let fal = curves("feline").active_force_length;
    let at_one = fal.evaluate(1.0, TOL);
    assert_eq!(at_one.value, 1.0, "fal(1.0) exactly (segment 6, u = 1)");
    assert_eq!(at_one.slope, 0.0, "fal'(1.0)");
    assert_close(fal.value(0.9, TOL), 0.9548808591605431, 1e-12, "fal(0.9)");
    assert_close(fal.value(1.1, TOL), 0.8849947151050952, 1e-12, "fal(1.1)");
    assert_close(fal.value(0.5, TOL), 0.02937391736505344, 1e-12, "fal(0.5)");
    assert_close(
        fal.value(0.3, TOL),
        1.2204300398682732e-04,
        1e-12,
        "fal(0.3)",
    );
    // The left extrapolation by hand, §8.1, with yEnd[0] and dydxEnd[0] of table C1.
    let by_hand = 1.220469052030e-04 + 1.220703125000e-07 * (0.3 - 0.3319587628866);
    assert_close(fal.value(0.3, TOL), by_hand, 1e-12, "fal(0.3) by hand");
    assert_close(
        fal.value(2.0, TOL),
        1.2202450467142785e-04,
        1e-12,
        "fal(2.0)",
    );
    let mid = fal.evaluate(0.42428902917549993, TOL);
    assert_printed(
        mid.value,
        "9.2029956282745e-04",
        "fal at the segment 1 midpoint",
    );
    assert_close(
        mid.slope,
        0.02277347928310321,
        1e-12,
        "fal' at the segment 1 midpoint",
    );
}

#[test]
fn force_velocity_values() {
    let fv = curves("feline").force_velocity;
    let at_zero = fv.evaluate(0.0, TOL);
    assert_close(at_zero.value, 0.9999999999999994, 1e-12, "fv(0)");
    assert_close(at_zero.slope, 9.0, 1e-12, "fv'(0)");
    let at_minus_one = fv.evaluate(-1.0, TOL);
    assert_close(at_minus_one.value, 1.220703125e-04, 1e-12, "fv(-1)");
    assert_close(at_minus_one.slope, 1.220703120267e-07, 1e-12, "fv'(-1)");
    assert_close(fv.value(-0.5, TOL), 0.09692220935724326, 1e-12, "fv(-0.5)");
    let knot = fv.evaluate(0.0025, TOL);
    assert_close(knot.value, 1.0253125, 1e-12, "fv(0.0025)");
    assert_close(knot.slope, 18.0, 1e-12, "fv'(0.0025)");
    assert_close(fv.value(0.1, TOL), 1.234, 1e-12, "fv(0.1)");
    assert_close(
        fv.value(0.5, TOL),
        1.234 + 0.24 * 0.4,
        1e-12,
        "fv(0.5) = 1.234 + 0.24·0.4",
    );
    assert_close(fv.value(0.5, TOL), 1.33, 1e-12, "fv(0.5)");
    let mid = fv.evaluate(0.00171875, TOL);
    assert_close(
        mid.value,
        1.016171875,
        1e-12,
        "fv at the segment 5 midpoint",
    );
    assert_close(mid.slope, 10.125, 1e-12, "fv' at the segment 5 midpoint");
}

#[test]
fn tendon_values() {
    let c = curves("feline");
    let (ft, kt) = (&c.tendon_force_length, &c.tendon_stiffness);
    assert_close(ft.value(0.0, TOL), 1.220703125e-04, 1e-12, "ft(0)");
    let one = ft.evaluate(1.0, TOL);
    assert_close(one.value, 0.9999999999999751, 1e-12, "ft(1)");
    assert_close(
        one.value,
        1.375 * (1.0 - 0.7575757575758) + 0.6666666666667,
        1e-12,
        "ft(1) by hand",
    );
    assert_close(one.slope, 1.375, 1e-12, "ft'(1)");
    assert_close(ft.value(0.5, TOL), 0.32736797921081806, 1e-12, "ft(0.5)");
    assert_close(ft.value(2.0, TOL), 2.374999999999975, 1e-12, "ft(2)");
    assert_close(ft.value(-1.0, TOL), 1.219482421871332e-04, 1e-12, "ft(-1)");
    assert_close(kt.value(0.0, TOL), 1.220703128668e-07, 1e-12, "kt(0)");
    assert_close(
        kt.value(0.3787878787879, TOL),
        0.6875000610352,
        1e-12,
        "kt(knot)",
    );
    assert_close(kt.value(1.0, TOL), 1.375, 1e-12, "kt(1)");
}

#[test]
fn ecm_and_compressive_values() {
    let c = curves("feline");
    let (fecm, fcp) = (&c.ecm_force_length, &c.compressive_force_length);
    assert_close(
        fecm.value(0.5, TOL),
        0.031293630746419776,
        1e-12,
        "fecm(0.5)",
    );
    assert_close(fecm.value(0.6, TOL), 0.4244045697218082, 1e-12, "fecm(0.6)");
    let end = fecm.evaluate(0.6782917252528, TOL);
    assert_close(end.value, 1.0, 1e-12, "fecm at its domain end");
    assert_close(end.slope, 7.719557692445, 1e-12, "fecm' at its domain end");
    assert_close(fecm.value(0.8, TOL), 1.9395340485589574, 1e-12, "fecm(0.8)");
    assert_close(fcp.value(0.0, TOL), 1.0000233088965984, 1e-12, "fcp(0)");
    assert_close(
        fcp.value(0.04216996546112, TOL),
        0.06142710077956,
        1e-12,
        "fcp(knot)",
    );
    let beyond = fcp.evaluate(0.1, TOL);
    assert_eq!((beyond.value, beyond.slope), (0.0, 0.0), "fcp(0.1)");
    assert_close(
        fcp.value(-0.01, TOL),
        1.5928678326136985,
        1e-12,
        "fcp(-0.01)",
    );
}

#[test]
fn titin_values_at_the_benchmark_q() {
    let m = hl2002();
    let c = m.constants();
    let (f1, f2) = (&c.proximal_titin, &c.distal_titin);
    assert_close(f1.domain()[0], 0.0321510053870112, 1e-12, "f1 domain start");
    assert_close(f1.domain()[1], 0.20541498956623438, 1e-12, "f1 domain end");
    assert_close(
        f1.end_slopes()[0],
        3.650642755596627e-07,
        1e-12,
        "f1 dydxEnd[0]",
    );
    assert_close(
        f1.end_slopes()[1],
        11.543079823973006,
        1e-12,
        "f1 dydxEnd[1]",
    );
    assert_close(f1.value(0.3, TOL), 2.091802325588276, 1e-12, "f1(0.3)");
    assert_close(
        f2.value(0.02, TOL),
        9.809721197650918e-04,
        1e-12,
        "f2(0.02)",
    );
    assert_close(f2.value(0.05, TOL), 0.0592552295175193, 1e-12, "f2(0.05)");
    assert_close(f2.value(0.1, TOL), 0.9594794261586326, 1e-12, "f2(0.1)");
    assert_close(
        c.proximal_titin_terminal_stiffness,
        11.543079823973006,
        1e-12,
        "k1THN",
    );
    assert_close(
        c.distal_titin_terminal_stiffness,
        23.305075159611683,
        1e-12,
        "k2THN",
    );
}
