//! The Hill-hyperbola fit of protocol section 2.6: recovery of a known curve, and the
//! maximum shortening velocities of Joyce & Rack (1969) Fig 5 that the benchmark quotes.

use std::path::PathBuf;

use benchmark::analysis::hill::{HillCurve, HillFit, fit_hill};

/// The shared data directory, `<workspace root>/../shared`; a missing directory fails the test.
fn shared_data(relative: &str) -> PathBuf {
    let path =
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data")).join(relative);
    assert!(path.exists(), "missing shared data file {}", path.display());
    path
}

/// The points `(velocity [mm/s], force [kg])` of one stimulus rate of Joyce & Rack Fig 5, in
/// file order.
fn joyce_rack_points(stimulus_rate_impulses_per_s: f64) -> Vec<(f64, f64)> {
    let mut reader = csv::Reader::from_path(shared_data("force_velocity/JoyceRack1969_Fig5.csv"))
        .expect("Joyce & Rack Fig 5 is readable");
    let headers = reader.headers().expect("a header row").clone();
    let column = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let (rate, velocity, force) = (
        column("stimulus_rate_impulses_per_s"),
        column("velocity_mm_per_s"),
        column("force_kg"),
    );
    reader
        .records()
        .map(|record| {
            let record = record.expect("a well-formed row");
            let number = |i: usize| record[i].parse::<f64>().expect("a number");
            (number(rate), number(velocity), number(force))
        })
        .filter(|(rate, _, _)| *rate == stimulus_rate_impulses_per_s)
        .map(|(_, velocity, force)| (velocity, force))
        .collect()
}

#[test]
fn points_on_a_known_hyperbola_give_back_its_parameters() {
    let truth = HillCurve {
        isometric_force: 1.7,
        half_velocity_force_ratio: 0.18,
        max_shortening_velocity: -140.0,
    };
    let points: Vec<(f64, f64)> = [-5.0, -20.0, -45.0, -70.0, -100.0, -130.0]
        .iter()
        .map(|&v| (v, truth.force(v)))
        .collect();
    // Start well away from the answer.
    let initial = HillCurve {
        half_velocity_force_ratio: 0.3,
        max_shortening_velocity: -60.0,
        ..truth
    };
    let fit = fit_hill(&points, &initial).expect("the fit converges");
    assert!(
        (fit.curve.half_velocity_force_ratio - 0.18).abs() < 1e-6,
        "{fit:?}"
    );
    assert!(
        (fit.curve.max_shortening_velocity / -140.0 - 1.0).abs() < 1e-6,
        "{fit:?}"
    );
    assert!(fit.rms_force_error < 1e-9);
}

/// The Hill fit of Joyce & Rack's 35/s curve (sections 2.4 and 2.6): its shortening points
/// (`v < 0`, which includes the point at −0.14 mm/s), `f_iso` the force of that ≈0-velocity
/// point (the 5th of the curve, 2.05711 kg), initial guess `(0.0922, −230 mm/s)`.
fn joyce_rack_35_per_second_fit() -> HillFit {
    let curve = joyce_rack_points(35.0);
    let isometric_force = curve[4].1;
    assert_eq!(isometric_force, 2.05711);
    let shortening: Vec<(f64, f64)> = curve.into_iter().filter(|(v, _)| *v < 0.0).collect();
    assert_eq!(shortening.len(), 7);
    let initial = HillCurve {
        isometric_force,
        half_velocity_force_ratio: 0.0922,
        max_shortening_velocity: -230.0,
    };
    fit_hill(&shortening, &initial).expect("the fit converges")
}

#[test]
fn joyce_rack_35_per_second_shortening_points_give_186_mm_per_s() {
    let fit = joyce_rack_35_per_second_fit();
    println!("Joyce & Rack 35/s: {fit:?}");
    assert!(
        (fit.curve.max_shortening_velocity + 186.42).abs() < 0.1,
        "{fit:?}"
    );
}

#[test]
fn joyce_rack_4_per_second_curve_gives_92_mm_per_s_and_ratio_0_4959() {
    // Section 2.6: the 4/s points with v ≤ 0 (4 points), f_iso = 0.443436 kg, initial guess
    // (0.2409, −75 mm/s).
    let slow: Vec<(f64, f64)> = joyce_rack_points(4.0)
        .into_iter()
        .filter(|(v, _)| *v <= 0.0)
        .collect();
    assert_eq!(slow.len(), 4);
    let initial = HillCurve {
        isometric_force: 0.443436,
        half_velocity_force_ratio: 0.2409,
        max_shortening_velocity: -75.0,
    };
    let fit = fit_hill(&slow, &initial).expect("the fit converges");
    println!("Joyce & Rack 4/s: {fit:?}");
    let v_max = fit.curve.max_shortening_velocity;
    assert!((v_max + 92.44).abs() < 0.05, "{fit:?}");
    let ratio = v_max / joyce_rack_35_per_second_fit().curve.max_shortening_velocity;
    assert!((ratio - 0.4959).abs() < 5e-5, "ratio {ratio}");
}
