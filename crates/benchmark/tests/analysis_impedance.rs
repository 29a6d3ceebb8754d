//! The impedance system identification of protocol sections 4.5–4.7: the spring-damper sanity
//! check of section 4.6 on the delivered perturbation waveforms, Welch spectra of known
//! signals, the analysis-band rules, and the comparison metrics.

use std::f64::consts::PI;
use std::path::PathBuf;

use benchmark::analysis::error::{AnalysisError, NoAnalysisBand};
use benchmark::analysis::impedance::{
    KIRSCH_DAMPING_N_S_PER_MM, KIRSCH_STIFFNESS_N_PER_MM, PAPER_COHERENCE_THRESHOLD,
    SAMPLE_INTERVAL_S, SCRIPT_COHERENCE_THRESHOLD, SystemIdentification, reference_line_rmse,
    select_analysis_band,
};
use benchmark::analysis::interpolate::{Extrapolation, interp_linear};
use benchmark::analysis::spectral::{
    DerivativeFrequencies, WelchOptions, spectral_derivative, welch_cross_spectra,
};

const SAMPLE_RATE_HZ: f64 = 1.0 / SAMPLE_INTERVAL_S;
/// The ideal spring-damper of the sanity check: 5 N/mm and 0.05 N s/mm.
const STIFFNESS_N_PER_M: f64 = 5000.0;
const DAMPING_N_S_PER_M: f64 = 50.0;
/// A constant force added to the spring-damper, read back as the nominal force.
const NOMINAL_FORCE_N: f64 = 5.0;

/// The shared data directory, `<workspace root>/../shared`; a missing file fails the test.
fn shared_data(relative: &str) -> PathBuf {
    let path =
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data")).join(relative);
    assert!(path.exists(), "missing shared data file {}", path.display());
    path
}

/// The full record (t = 0, 0.003, …, 6.144 s; 2049 samples) of the length change [m] that the
/// piecewise-linear perturbation `column` of the delivered waveforms [mm] prescribes.
fn perturbation_record_m(column: &str) -> Vec<f64> {
    let file = shared_data("impedance/Millard2024benchmark_perturbation_waveforms.csv");
    let mut reader = csv::Reader::from_path(file).expect("the waveforms are readable");
    let headers = reader.headers().expect("a header row").clone();
    let position = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let (time_column, length_column) = (position("time_s"), position(column));
    let (mut knot_times_s, mut knot_lengths_m) = (Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.expect("a well-formed row");
        knot_times_s.push(record[time_column].parse::<f64>().expect("a number"));
        knot_lengths_m.push(record[length_column].parse::<f64>().expect("a number") / 1000.0);
    }
    assert_eq!(knot_times_s.len(), 2048);
    // The last output time, 2048 · 0.003 s, equals the last knot up to rounding, so the
    // extrapolation reaches at most a rounding error past it.
    (0..=2048)
        .map(|i| {
            let t = i as f64 * SAMPLE_INTERVAL_S;
            interp_linear(&knot_times_s, &knot_lengths_m, t, Extrapolation::Linear)
                .expect("the waveform has knots")
        })
        .collect()
}

/// The force record of an ideal spring-damper with a constant offset driven by `length_m`:
/// `F0 + K x + D ẋ`, with `ẋ` the standard spectral derivative of the samples after t = 0
/// (the exact derivative of the band-limited record). The t = 0 sample, which the analysis
/// drops, is `F0`.
fn spring_damper_force_record_n(length_m: &[f64]) -> Vec<f64> {
    let samples = &length_m[1..];
    let rate = spectral_derivative(samples, SAMPLE_RATE_HZ, DerivativeFrequencies::Standard)
        .expect("a valid record");
    std::iter::once(NOMINAL_FORCE_N)
        .chain(
            samples
                .iter()
                .zip(&rate)
                .map(|(x, v)| NOMINAL_FORCE_N + STIFFNESS_N_PER_M * x + DAMPING_N_S_PER_M * v),
        )
        .collect()
}

#[test]
fn ideal_spring_damper_is_recovered_from_the_delivered_perturbations() {
    for (column, bandwidth_hz) in [
        ("length_change_1p6mm_90Hz_mm", 90.0),
        ("length_change_1p6mm_15Hz_mm", 15.0),
        ("length_change_0p8mm_35Hz_mm", 35.0),
    ] {
        let length_m = perturbation_record_m(column);
        let force_n = spring_damper_force_record_n(&length_m);
        for derivative_frequencies in [
            DerivativeFrequencies::ShiftedByOneBin,
            DerivativeFrequencies::Standard,
        ] {
            let identification = SystemIdentification {
                derivative_frequencies,
                ..SystemIdentification::new(bandwidth_hz)
            };
            let estimate = identification
                .identify(&length_m, &force_n)
                .expect("the identification succeeds");
            let context = format!("{column}, {derivative_frequencies:?}");
            let stiffness_error =
                estimate.spring_damper.stiffness_n_per_m / STIFFNESS_N_PER_M - 1.0;
            let damping_error = estimate.spring_damper.damping_n_s_per_m / DAMPING_N_S_PER_M - 1.0;
            println!(
                "{context}: K {:+.4} %, D {:+.4} %, VAF {:.7}, band {:?}",
                100.0 * stiffness_error,
                100.0 * damping_error,
                estimate.variance_accounted_for,
                estimate.band,
            );
            assert!(
                stiffness_error.abs() < 2e-3,
                "{context}: K off by {stiffness_error}"
            );
            assert!(
                damping_error.abs() < 2e-3,
                "{context}: D off by {damping_error}"
            );
            assert!(estimate.variance_accounted_for > 0.9999, "{context}");
            // Noise-free: every bin is coherent, so the band is the whole allowed range.
            assert_eq!(
                estimate.band.lowest_bin, estimate.band.lowest_allowed_bin,
                "{context}"
            );
            assert_eq!(
                estimate.band.highest_bin, estimate.band.highest_allowed_bin,
                "{context}"
            );
            assert!(
                (estimate.lowest_coherent_frequency_hz() - 6.0 * SAMPLE_RATE_HZ / 512.0).abs()
                    < 1e-12
            );
            // The nominal force is the force record at sample 84 (1-based).
            assert_eq!(estimate.trial.nominal_force_n, force_n[83]);
            assert!((estimate.trial.nominal_force_n - NOMINAL_FORCE_N).abs() < 1e-3);

            // The measured phase follows the spring-damper's atan(ωD/K). Welch's estimate of
            // a differentiator is not exact (the window's slope leaks into each segment), which
            // scatters single bins by up to about 0.6°, so single bins get 0.02 rad and the
            // band's RMS a tighter bound.
            let phase_errors: Vec<f64> = estimate
                .band
                .bins()
                .map(|k| {
                    let omega = 2.0 * PI * estimate.frequencies_hz[k];
                    estimate.phase_rad[k] - (omega * DAMPING_N_S_PER_M / STIFFNESS_N_PER_M).atan()
                })
                .collect();
            let largest = phase_errors.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
            let rms = (phase_errors.iter().map(|e| e * e).sum::<f64>() / phase_errors.len() as f64)
                .sqrt();
            println!("{context}: phase error largest {largest:.2e} rad, RMS {rms:.2e} rad");
            assert!(largest < 0.02, "{context}: phase error {largest} rad");
            assert!(rms < 6e-3, "{context}: phase RMS error {rms} rad");
            // The fitted model's own response is exactly the spring-damper's.
            for (k, phase) in estimate.band.bins().zip(&estimate.model_phase_rad) {
                let omega = 2.0 * PI * estimate.frequencies_hz[k];
                let expected = (omega * estimate.spring_damper.damping_n_s_per_m
                    / estimate.spring_damper.stiffness_n_per_m)
                    .atan();
                assert!((phase - expected).abs() < 1e-14);
            }
        }
    }
}

#[test]
fn welch_puts_a_sinusoid_at_its_bin() {
    let options = WelchOptions::matlab_defaults(2048);
    let bin_width_hz = SAMPLE_RATE_HZ / 512.0;
    // One sinusoid on a bin centre (bin 20), one between bins (nearest bin 47), and one with
    // a large offset, which the window must keep out of the sinusoid's bin.
    for (frequency_hz, expected_bin) in [(20.0 * bin_width_hz, 20), (30.3, 47), (71.0, 109)] {
        let signal: Vec<f64> = (0..2048)
            .map(|i| 2.0 + (2.0 * PI * frequency_hz * i as f64 * SAMPLE_INTERVAL_S).sin())
            .collect();
        let spectra =
            welch_cross_spectra(&signal, &signal, SAMPLE_RATE_HZ, &options).expect("valid signals");
        let above_dc = &spectra.input_auto_spectrum[5..];
        let peak = 5 + above_dc
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, _)| k)
            .expect("bins");
        assert_eq!(peak, expected_bin, "{frequency_hz} Hz");
        assert!((spectra.frequencies_hz[peak] - expected_bin as f64 * bin_width_hz).abs() < 1e-12);
        // Auto- and cross-spectrum of a signal with itself agree.
        assert!((spectra.cross_spectrum[peak].re - spectra.input_auto_spectrum[peak]).abs() < 1e-9);
    }
}

#[test]
fn band_rules_give_the_hand_derived_bins() {
    let frequencies_hz: Vec<f64> = (0..=256)
        .map(|k| k as f64 * SAMPLE_RATE_HZ / 512.0)
        .collect();
    let coherence_with_dips = |dips: &[(usize, f64)]| {
        let mut coherence = vec![0.95; 257];
        for &(k, value) in dips {
            coherence[k] = value;
        }
        coherence
    };

    // 90 Hz: k_min = 6 (3.906 Hz), k_max = 138 (89.84 Hz), k_mid = 6 + round(132/2) = 72.
    // Incoherent bins 0–18 and 40 below k_mid: the largest, 40, is above k_min, so k_lo = 41.
    // Incoherent 100 and 120 above k_mid: the smallest, 100, is below k_max, so k_hi = 99.
    let mut dips: Vec<(usize, f64)> = (0..=18).map(|k| (k, 0.2)).collect();
    dips.extend([(40, 0.3), (100, 0.1), (120, 0.1)]);
    let band = select_analysis_band(
        &frequencies_hz,
        &coherence_with_dips(&dips),
        90.0,
        SCRIPT_COHERENCE_THRESHOLD,
    )
    .expect("a band");
    assert_eq!(
        (
            band.lowest_allowed_bin,
            band.highest_allowed_bin,
            band.middle_bin
        ),
        (6, 138, 72)
    );
    assert_eq!((band.lowest_bin, band.highest_bin), (41, 99));

    // 90 Hz with only bins 0–18 incoherent: k_lo = 19, the paper's 12.37 Hz.
    let dips: Vec<(usize, f64)> = (0..=18).map(|k| (k, 0.2)).collect();
    let band = select_analysis_band(&frequencies_hz, &coherence_with_dips(&dips), 90.0, 0.5)
        .expect("a band");
    assert_eq!((band.lowest_bin, band.highest_bin), (19, 138));
    assert!((frequencies_hz[band.lowest_bin] - 12.37).abs() < 0.005);

    // 15 Hz: k_min = 6, k_max = 23 (14.97 Hz), k_mid = 6 + round(8.5) = 15. The largest
    // incoherent bin below k_mid is k_min itself, which is not above k_min, so k_lo = k_min;
    // the smallest above is k_max itself, which is not below k_max, so k_hi = k_max.
    let dips = [(2, 0.1), (6, 0.4), (23, 0.4), (30, 0.0)];
    let band = select_analysis_band(&frequencies_hz, &coherence_with_dips(&dips), 15.0, 0.5)
        .expect("a band");
    assert_eq!(
        (
            band.lowest_allowed_bin,
            band.highest_allowed_bin,
            band.middle_bin
        ),
        (6, 23, 15)
    );
    assert_eq!((band.lowest_bin, band.highest_bin), (6, 23));

    // 35 Hz: k_min = 6, k_max = 53 (34.51 Hz), k_mid = 6 + round(23.5) = 30. A coherence of
    // exactly 0.5 at bin 28 is not below the scripts' threshold, so only bin 25 counts below
    // k_mid: k_lo = 26; with the paper's 0.67, bin 28 counts too: k_lo = 29. Above k_mid, bin
    // 42 (0.6) is incoherent only under 0.67 and bin 43 (0.2) under both: k_hi = 42 with 0.5,
    // 41 with 0.67.
    let coherence = coherence_with_dips(&[(25, 0.3), (28, 0.5), (42, 0.6), (43, 0.2)]);
    let band = select_analysis_band(
        &frequencies_hz,
        &coherence,
        35.0,
        SCRIPT_COHERENCE_THRESHOLD,
    )
    .expect("a band");
    assert_eq!(
        (
            band.lowest_allowed_bin,
            band.highest_allowed_bin,
            band.middle_bin
        ),
        (6, 53, 30)
    );
    assert_eq!((band.lowest_bin, band.highest_bin), (26, 42));
    let band = select_analysis_band(&frequencies_hz, &coherence, 35.0, PAPER_COHERENCE_THRESHOLD)
        .expect("a band");
    assert_eq!((band.lowest_bin, band.highest_bin), (29, 41));

    // An incoherent k_mid leaves k_lo = 31 above k_hi = 29: no band.
    let band = select_analysis_band(
        &frequencies_hz,
        &coherence_with_dips(&[(30, 0.1)]),
        35.0,
        0.5,
    );
    assert!(matches!(
        band,
        Err(AnalysisError::NoAnalysisBand(NoAnalysisBand {
            lowest_bin: 31,
            highest_bin: 29,
            ..
        }))
    ));
    // A bandwidth below 3.9 Hz leaves no allowed bin.
    assert!(matches!(
        select_analysis_band(&frequencies_hz, &coherence_with_dips(&[]), 3.0, 0.5),
        Err(AnalysisError::InvalidParameter { .. })
    ));
}

#[test]
fn a_noise_free_linear_filter_is_fully_coherent() {
    let input = perturbation_record_m("length_change_1p6mm_90Hz_mm")[1..].to_vec();
    let options = WelchOptions::matlab_defaults(input.len());

    // A pure gain: the coherence is 1 and the transfer function the gain, to rounding.
    let scaled: Vec<f64> = input.iter().map(|x| -3.0 * x).collect();
    let spectra = welch_cross_spectra(&input, &scaled, SAMPLE_RATE_HZ, &options).expect("valid");
    let transfer_function = spectra.transfer_function();
    for (k, coherence) in spectra.coherence_squared().iter().enumerate() {
        assert!((coherence - 1.0).abs() < 1e-12, "bin {k}: {coherence}");
        assert!((transfer_function[k].re + 3.0).abs() < 1e-12);
        assert!(transfer_function[k].im.abs() < 1e-12);
    }

    // A three-tap FIR filter y[n] = 2 x[n] − 0.5 x[n−1] + 0.25 x[n−2]. Within the input's
    // bandwidth (90 Hz) the coherence is 1 and H1 the filter's response, up to the small bias
    // of windowing a delayed signal (the window is not shifted with it): found 4e-5 and 0.3 %.
    let taps = [2.0, -0.5, 0.25];
    let filtered: Vec<f64> = (0..input.len())
        .map(|n| {
            taps.iter()
                .enumerate()
                .filter(|(delay, _)| *delay <= n)
                .map(|(delay, tap)| tap * input[n - delay])
                .sum()
        })
        .collect();
    let spectra = welch_cross_spectra(&input, &filtered, SAMPLE_RATE_HZ, &options).expect("valid");
    let transfer_function = spectra.transfer_function();
    for (k, coherence) in spectra.coherence_squared().iter().enumerate() {
        if spectra.frequencies_hz[k] > 90.0 {
            break;
        }
        assert!(*coherence > 1.0 - 1e-4, "bin {k}: {coherence}");
        let omega_dt = 2.0 * PI * spectra.frequencies_hz[k] * SAMPLE_INTERVAL_S;
        let response: realfft::num_complex::Complex<f64> = taps
            .iter()
            .enumerate()
            .map(|(delay, tap)| {
                realfft::num_complex::Complex::from_polar(*tap, -omega_dt * delay as f64)
            })
            .sum();
        assert!(
            (transfer_function[k] - response).norm() < 5e-3 * response.norm(),
            "bin {k}"
        );
    }
}

#[test]
fn comparison_metrics_measure_known_offsets() {
    let length_m = perturbation_record_m("length_change_1p6mm_90Hz_mm");
    let force_n = spring_damper_force_record_n(&length_m);
    let estimate = SystemIdentification::new(90.0)
        .identify(&length_m, &force_n)
        .expect("the identification succeeds");
    let band_frequencies_hz = estimate.band_frequencies_hz().to_vec();
    let band = estimate.band.bins();

    // An "experiment" equal to the trial's own curves plus a constant, listed in reverse
    // order: the RMSE is the constant.
    let reversed = |values: Vec<f64>| values.into_iter().rev().collect::<Vec<f64>>();
    let experiment_frequencies_hz = reversed(band_frequencies_hz.clone());
    let gain_n_per_mm = reversed(
        estimate.gain_n_per_m[band.clone()]
            .iter()
            .map(|g| g / 1000.0 + 0.3)
            .collect(),
    );
    let rmse = estimate
        .gain_rmse_n_per_mm(&experiment_frequencies_hz, &gain_n_per_mm)
        .expect("the curve covers the band");
    assert!((rmse - 0.3).abs() < 1e-12, "{rmse}");

    let phase_deg = reversed(
        estimate.phase_rad[band.clone()]
            .iter()
            .map(|phi| phi.to_degrees() - 2.0)
            .collect(),
    );
    let rmse = estimate
        .phase_rmse_deg(&experiment_frequencies_hz, &phase_deg)
        .expect("extrapolated where needed");
    assert!((rmse - 2.0).abs() < 1e-10, "{rmse}");

    let coherence = reversed(
        estimate.coherence_squared[band.clone()]
            .iter()
            .map(|c| c - 0.1)
            .collect(),
    );
    let rmse = estimate
        .coherence_rmse(&experiment_frequencies_hz, &coherence)
        .expect("extrapolated where needed");
    assert!((rmse - 0.1).abs() < 1e-12, "{rmse}");

    // A gain curve that stops short of the band has no value there (no extrapolation).
    let short = estimate.gain_rmse_n_per_mm(&[10.0, 50.0], &[1.0, 2.0]);
    assert!(matches!(short, Err(AnalysisError::OutsideCurve { .. })));

    // Kirsch's Fig 3 gain at 90 Hz is a real curve: the metric is finite.
    let mut reader =
        csv::Reader::from_path(shared_data("impedance/KirschBoskovRymer1994_Fig3_gain.csv"))
            .expect("readable");
    let (mut frequencies, mut gains) = (Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.expect("a well-formed row");
        if &record[0] == "1.6mm_90Hz" {
            frequencies.push(record[1].parse::<f64>().expect("a number"));
            gains.push(record[2].parse::<f64>().expect("a number"));
        }
    }
    let rmse = estimate
        .gain_rmse_n_per_mm(&frequencies, &gains)
        .expect("Kirsch's curve covers 4–90 Hz");
    assert!(rmse.is_finite() && rmse > 0.0);
}

#[test]
fn stiffness_and_damping_rmse_against_kirsch_lines() {
    let forces_n = [1.0, 6.5, 12.0];
    let stiffness_n_per_mm: Vec<f64> = forces_n
        .iter()
        .zip([0.2, -0.2, 0.2])
        .map(|(f, offset)| KIRSCH_STIFFNESS_N_PER_MM.value_at(*f) + offset)
        .collect();
    let rmse = reference_line_rmse(&forces_n, &stiffness_n_per_mm, &KIRSCH_STIFFNESS_N_PER_MM)
        .expect("valid points");
    assert!((rmse - 0.2).abs() < 1e-12);
    assert!((KIRSCH_STIFFNESS_N_PER_MM.value_at(10.0) - (4.38387 + 0.371207)).abs() < 1e-12);
    assert!((KIRSCH_DAMPING_N_S_PER_MM.value_at(10.0) - (0.0294329 + 0.00475034)).abs() < 1e-12);
    assert!(matches!(
        reference_line_rmse(&forces_n, &[1.0], &KIRSCH_DAMPING_N_S_PER_MM),
        Err(AnalysisError::LengthMismatch { .. })
    ));
}

#[test]
fn bad_records_are_errors_not_panics() {
    let identification = SystemIdentification::new(90.0);
    assert!(matches!(
        identification.identify(&[], &[]),
        Err(AnalysisError::EmptyInput { .. })
    ));
    let record = perturbation_record_m("length_change_1p6mm_90Hz_mm");
    let mut force = spring_damper_force_record_n(&record);
    assert!(matches!(
        identification.identify(&record, &force[..100]),
        Err(AnalysisError::LengthMismatch { .. })
    ));
    force[500] = f64::NAN;
    assert!(matches!(
        identification.identify(&record, &force),
        Err(AnalysisError::NonFiniteInput { .. })
    ));
    assert!(matches!(
        identification.identify(&record[..100], &record[..100]),
        Err(AnalysisError::TooShort { .. })
    ));
    let zero_bandwidth = SystemIdentification::new(0.0);
    assert!(matches!(
        zero_bandwidth.identify(&record, &record),
        Err(AnalysisError::InvalidParameter { .. })
    ));
}
