//! Spectral tools of the impedance analysis: the spectral derivative of protocol section 4.5
//! and Welch's averaged cross- and auto-spectra of section 4.6 (steps 1–4), with the transfer
//! function (H1) and the squared coherence they give.

use std::f64::consts::PI;

use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

use super::error::{AnalysisError, require_finite, require_length};

/// The angular frequency by which [`spectral_derivative`] multiplies FFT bin `k` of an
/// `N`-sample record sampled at `fs`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DerivativeFrequencies {
    /// `ω_k = 2π (k + 1) fs / N`: the benchmark scripts' one-bin shift of the frequency axis
    /// (section 4.5, ambiguity 10). Use it to reproduce the published numbers; it overstates
    /// the derivative by the factor `(k + 1)/k`: for the 2048-sample impedance records by
    /// 4 % at 4 Hz, falling as `1/f`.
    ShiftedByOneBin,
    /// `ω_k = 2π k fs / N`: the derivative of the record's trigonometric interpolant.
    Standard,
}

/// The time derivative of a uniformly sampled `signal` (units of the signal per second),
/// computed in the frequency domain: `IFFT(X_k · i ω_k)` with `ω_k` as `frequencies` says
/// (section 4.5).
///
/// Only the non-negative-frequency half of the spectrum is used, and the result is the real
/// signal with that conjugate-symmetric spectrum (Matlab's `ifft(…, 'symmetric')`); in
/// particular the zero-frequency bin and, for even lengths, the Nyquist bin, whose product
/// with `i ω_k` is imaginary, contribute nothing. The record is treated as periodic.
///
/// # Errors
/// [`AnalysisError::TooShort`] for fewer than two samples,
/// [`AnalysisError::NonFiniteInput`] for a sample that is not finite and
/// [`AnalysisError::InvalidParameter`] for a sample rate that is not positive and finite.
pub fn spectral_derivative(
    signal: &[f64],
    sample_rate_hz: f64,
    frequencies: DerivativeFrequencies,
) -> Result<Vec<f64>, AnalysisError> {
    require_finite("signal", signal)?;
    require_sample_rate(sample_rate_hz)?;
    let n = signal.len();
    if n < 2 {
        return Err(AnalysisError::TooShort {
            name: "signal",
            length: n,
            required: 2,
        });
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let forward = planner.plan_fft_forward(n);
    let inverse = planner.plan_fft_inverse(n);

    let mut samples = signal.to_vec();
    let mut spectrum = forward.make_output_vec();
    forward.process(&mut samples, &mut spectrum)?;

    let bin_shift = match frequencies {
        DerivativeFrequencies::ShiftedByOneBin => 1.0,
        DerivativeFrequencies::Standard => 0.0,
    };
    let bin_angular_frequency = 2.0 * PI * sample_rate_hz / n as f64;
    for (k, value) in spectrum.iter_mut().enumerate() {
        *value *= Complex::new(0.0, (k as f64 + bin_shift) * bin_angular_frequency);
    }
    // The conjugate-symmetric reconstruction keeps only the real part of the bins that are
    // their own mirror image.
    spectrum[0].im = 0.0;
    if n.is_multiple_of(2) {
        spectrum[n / 2].im = 0.0;
    }

    let mut derivative = inverse.make_output_vec();
    inverse.process(&mut spectrum, &mut derivative)?;
    // The inverse transform is unnormalised.
    let normalisation = 1.0 / n as f64;
    derivative.iter_mut().for_each(|v| *v *= normalisation);
    Ok(derivative)
}

/// Segmentation of Welch's method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WelchOptions {
    /// Samples per segment, `L`; each segment is weighted by a symmetric Hamming window of
    /// this length.
    pub segment_length: usize,
    /// Samples shared by consecutive segments (the hop is `segment_length − overlap`).
    pub overlap: usize,
    /// FFT length; each windowed segment is zero-padded to it.
    pub fft_length: usize,
}

impl WelchOptions {
    /// Matlab's `tfestimate`/`mscohere` defaults for a record of `signal_length` samples, the
    /// choice of section 4.6 step 1: `L = floor(N/4.5)`, overlap `floor(L/2)`, FFT length
    /// `max(256, 2^⌈log2 L⌉)`. For the 2048-sample impedance records: 455, 227 and 512,
    /// hence 7 segments.
    ///
    /// ```
    /// use benchmark::analysis::spectral::WelchOptions;
    /// let options = WelchOptions::matlab_defaults(2048);
    /// assert_eq!((options.segment_length, options.overlap, options.fft_length), (455, 227, 512));
    /// ```
    pub fn matlab_defaults(signal_length: usize) -> Self {
        // floor(N / 4.5) in integers.
        let segment_length = 2 * signal_length / 9;
        Self {
            segment_length,
            overlap: segment_length / 2,
            fft_length: segment_length.next_power_of_two().max(256),
        }
    }
}

/// One-sided Welch estimates of the auto-spectra of an input `x` and an output `y` and of
/// their cross-spectrum, at the frequencies `f_k = k fs / nfft`, `k = 0 … nfft/2`.
///
/// The spectra are the plain sums over segments of `|X_m|²`, `|Y_m|²` and `conj(X_m) Y_m`
/// (section 4.6 step 2), without the scale factors of a power spectral density; those cancel
/// in the transfer function and the coherence, the quantities the analysis uses.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossSpectra {
    /// `f_k` (Hz).
    pub frequencies_hz: Vec<f64>,
    /// `S_xx(f_k) = Σ_m |X_m(f_k)|²` (unnormalised).
    pub input_auto_spectrum: Vec<f64>,
    /// `S_yy(f_k) = Σ_m |Y_m(f_k)|²` (unnormalised).
    pub output_auto_spectrum: Vec<f64>,
    /// `S_xy(f_k) = Σ_m conj(X_m(f_k)) Y_m(f_k)` (unnormalised).
    pub cross_spectrum: Vec<Complex<f64>>,
    /// The number of segments averaged.
    pub segment_count: usize,
}

impl CrossSpectra {
    /// The H1 estimate of the transfer function from input to output, `S_xy / S_xx`, in
    /// output units per input unit (section 4.6 step 3). Not finite where `S_xx = 0`.
    pub fn transfer_function(&self) -> Vec<Complex<f64>> {
        self.cross_spectrum
            .iter()
            .zip(&self.input_auto_spectrum)
            .map(|(cross, input)| cross / input)
            .collect()
    }

    /// The squared coherence `|S_xy|² / (S_xx S_yy)`, between 0 and 1 (section 4.6 step 4).
    /// Where an auto-spectrum is zero the coherence is undefined and reported as 0 (no
    /// measurable linear relation), so such bins count as incoherent.
    pub fn coherence_squared(&self) -> Vec<f64> {
        self.cross_spectrum
            .iter()
            .zip(&self.input_auto_spectrum)
            .zip(&self.output_auto_spectrum)
            .map(|((cross, input), output)| {
                let power = input * output;
                if power > 0.0 {
                    cross.norm_sqr() / power
                } else {
                    0.0
                }
            })
            .collect()
    }
}

/// Welch's averaged, modified periodogram estimates of the spectra of `input` and `output`
/// and of their cross-spectrum (section 4.6 steps 1–2): segments of
/// [`WelchOptions::segment_length`] samples, consecutive ones overlapping by
/// [`WelchOptions::overlap`], as many as fit (the tail is unused), each multiplied by a
/// symmetric Hamming window `w[n] = 0.54 − 0.46 cos(2πn/(L − 1))`, not detrended, zero-padded
/// to [`WelchOptions::fft_length`] and transformed.
///
/// # Errors
/// [`AnalysisError::EmptyInput`], [`AnalysisError::NonFiniteInput`] or
/// [`AnalysisError::LengthMismatch`] for bad signals, [`AnalysisError::TooShort`] when the
/// signals are shorter than one segment, and [`AnalysisError::InvalidParameter`] for a
/// segment shorter than 2 samples, an overlap that leaves no hop, an FFT shorter than a
/// segment or a sample rate that is not positive and finite.
pub fn welch_cross_spectra(
    input: &[f64],
    output: &[f64],
    sample_rate_hz: f64,
    options: &WelchOptions,
) -> Result<CrossSpectra, AnalysisError> {
    require_finite("input signal", input)?;
    require_length("output signal", output, input.len())?;
    require_finite("output signal", output)?;
    require_sample_rate(sample_rate_hz)?;
    let WelchOptions {
        segment_length,
        overlap,
        fft_length,
    } = *options;
    if segment_length < 2 {
        return Err(AnalysisError::InvalidParameter {
            name: "segment length",
            value: segment_length as f64,
            reason: "must be at least 2",
        });
    }
    if overlap >= segment_length {
        return Err(AnalysisError::InvalidParameter {
            name: "overlap",
            value: overlap as f64,
            reason: "must be shorter than the segment",
        });
    }
    if fft_length < segment_length {
        return Err(AnalysisError::InvalidParameter {
            name: "FFT length",
            value: fft_length as f64,
            reason: "must be at least the segment length",
        });
    }
    if input.len() < segment_length {
        return Err(AnalysisError::TooShort {
            name: "input signal",
            length: input.len(),
            required: segment_length,
        });
    }

    let hop = segment_length - overlap;
    let segment_count = (input.len() - overlap) / hop;
    let window = symmetric_hamming(segment_length);

    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(fft_length);
    let mut buffer = fft.make_input_vec();
    let mut scratch = fft.make_scratch_vec();
    let mut input_spectrum = fft.make_output_vec();
    let mut output_spectrum = fft.make_output_vec();
    let bins = input_spectrum.len();
    let mut input_auto_spectrum = vec![0.0; bins];
    let mut output_auto_spectrum = vec![0.0; bins];
    let mut cross_spectrum = vec![Complex::new(0.0, 0.0); bins];

    for segment in 0..segment_count {
        let samples = segment * hop..segment * hop + segment_length;
        for (signal, spectrum) in [
            (&input[samples.clone()], &mut input_spectrum),
            (&output[samples.clone()], &mut output_spectrum),
        ] {
            // The FFT uses its input as work space, so the padding is re-zeroed every time.
            buffer.fill(0.0);
            for ((padded, sample), weight) in buffer.iter_mut().zip(signal).zip(&window) {
                *padded = sample * weight;
            }
            fft.process_with_scratch(&mut buffer, spectrum, &mut scratch)?;
        }
        for k in 0..bins {
            let (x, y) = (input_spectrum[k], output_spectrum[k]);
            input_auto_spectrum[k] += x.norm_sqr();
            output_auto_spectrum[k] += y.norm_sqr();
            cross_spectrum[k] += x.conj() * y;
        }
    }

    let bin_width_hz = sample_rate_hz / fft_length as f64;
    Ok(CrossSpectra {
        frequencies_hz: (0..bins).map(|k| k as f64 * bin_width_hz).collect(),
        input_auto_spectrum,
        output_auto_spectrum,
        cross_spectrum,
        segment_count,
    })
}

/// The symmetric Hamming window of `length ≥ 2` samples, `0.54 − 0.46 cos(2πn/(L − 1))`
/// (Matlab's `hamming(L)`).
fn symmetric_hamming(length: usize) -> Vec<f64> {
    let last = (length - 1) as f64;
    (0..length)
        .map(|n| 0.54 - 0.46 * (2.0 * PI * n as f64 / last).cos())
        .collect()
}

fn require_sample_rate(sample_rate_hz: f64) -> Result<(), AnalysisError> {
    if sample_rate_hz > 0.0 && sample_rate_hz.is_finite() {
        Ok(())
    } else {
        Err(AnalysisError::InvalidParameter {
            name: "sample rate (Hz)",
            value: sample_rate_hz,
            reason: "must be positive and finite",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hamming_window_is_symmetric_with_its_textbook_ends_and_peak() {
        let window = symmetric_hamming(455);
        assert!((window[0] - 0.08).abs() < 1e-15 && (window[454] - 0.08).abs() < 1e-15);
        assert!((window[227] - 1.0).abs() < 1e-15);
        for n in 0..455 {
            assert!((window[n] - window[454 - n]).abs() < 1e-15);
        }
    }

    #[test]
    fn derivative_of_a_bin_centred_sinusoid_is_exact_or_one_bin_high() {
        // sin(2π k0 t fs/N): derivative ω cos(ω t) with ω = 2π k0 fs/N.
        let (n, k0, fs) = (64, 5, 100.0);
        let omega = 2.0 * PI * k0 as f64 * fs / n as f64;
        let signal: Vec<f64> = (0..n)
            .map(|i| (omega * i as f64 / fs).sin() + 3.0)
            .collect();
        let standard = spectral_derivative(&signal, fs, DerivativeFrequencies::Standard).unwrap();
        let shifted =
            spectral_derivative(&signal, fs, DerivativeFrequencies::ShiftedByOneBin).unwrap();
        let shift = (k0 + 1) as f64 / k0 as f64;
        for i in 0..n {
            let exact = omega * (omega * i as f64 / fs).cos();
            assert!((standard[i] - exact).abs() < 1e-10 * omega, "sample {i}");
            assert!(
                (shifted[i] - shift * exact).abs() < 1e-10 * omega,
                "sample {i}"
            );
        }
    }

    #[test]
    fn odd_lengths_are_differentiated_too() {
        let (n, fs) = (45, 1.0);
        let omega = 2.0 * PI * 3.0 / n as f64;
        let signal: Vec<f64> = (0..n).map(|i| (omega * i as f64).cos()).collect();
        let derivative = spectral_derivative(&signal, fs, DerivativeFrequencies::Standard).unwrap();
        for (i, value) in derivative.iter().enumerate() {
            assert!((value + omega * (omega * i as f64).sin()).abs() < 1e-12);
        }
    }

    #[test]
    fn impedance_records_give_seven_segments_and_257_bins() {
        let x: Vec<f64> = (0..2048).map(|i| (i as f64 * 0.37).sin()).collect();
        let spectra =
            welch_cross_spectra(&x, &x, 1.0 / 0.003, &WelchOptions::matlab_defaults(2048)).unwrap();
        assert_eq!(spectra.segment_count, 7);
        assert_eq!(spectra.frequencies_hz.len(), 257);
        assert!((spectra.frequencies_hz[1] - 0.651_041_666).abs() < 1e-8);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let fs = 1.0;
        let options = WelchOptions::matlab_defaults(2048);
        let short = vec![1.0; 100];
        assert!(matches!(
            welch_cross_spectra(&short, &short, fs, &options),
            Err(AnalysisError::TooShort { .. })
        ));
        let long = vec![1.0; 2048];
        assert!(matches!(
            welch_cross_spectra(&long, &long[1..], fs, &options),
            Err(AnalysisError::LengthMismatch { .. })
        ));
        let mut with_nan = long.clone();
        with_nan[7] = f64::NAN;
        assert!(matches!(
            welch_cross_spectra(&long, &with_nan, fs, &options),
            Err(AnalysisError::NonFiniteInput { .. })
        ));
        assert!(matches!(
            spectral_derivative(&long, 0.0, DerivativeFrequencies::Standard),
            Err(AnalysisError::InvalidParameter { .. })
        ));
        assert!(matches!(
            spectral_derivative(&[], fs, DerivativeFrequencies::Standard),
            Err(AnalysisError::EmptyInput { .. })
        ));
    }
}
