//! System identification of the impedance benchmark (protocol sections 4.5–4.7): from a
//! trial's sampled length change and force to the frequency response, the coherent analysis
//! band, the best-fitting parallel spring-damper, its time-domain variance accounted for, and
//! the comparisons with Kirsch, Boskov & Rymer (1994).
//!
//! Units are SI throughout (m, N, s, rad, Hz) unless a name says otherwise; the comparisons
//! with Kirsch's figures use his units (N/mm, N s/mm, degrees), again as their names say.
//!
//! ```no_run
//! # fn records() -> (Vec<f64>, Vec<f64>) { unimplemented!() }
//! use benchmark::analysis::impedance::SystemIdentification;
//! // The 2049-sample records of a 90 Hz trial (t = 0, 0.003, …, 6.144 s).
//! let (length_change_m, force_n) = records();
//! let estimate = SystemIdentification::new(90.0).identify(&length_change_m, &force_n)?;
//! println!(
//!     "K = {:.3} N/mm, D = {:.5} N s/mm, VAF = {:.1} %, coherent from {:.2} Hz",
//!     estimate.spring_damper.stiffness_n_per_mm(),
//!     estimate.spring_damper.damping_n_s_per_mm(),
//!     100.0 * estimate.variance_accounted_for,
//!     estimate.lowest_coherent_frequency_hz(),
//! );
//! # Ok::<(), benchmark::analysis::error::AnalysisError>(())
//! ```

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use realfft::num_complex::Complex;

use super::error::{AnalysisError, NoAnalysisBand, require_finite, require_length};
use super::interpolate::{Extrapolation, interp_linear, linspace, rms, sorted_by_x};
use super::least_squares::{LeastSquaresOptions, levenberg_marquardt};
use super::spectral::{
    DerivativeFrequencies, WelchOptions, spectral_derivative, welch_cross_spectra,
};

/// The output interval of the impedance trials, 0.003 s (section 0.2).
pub const SAMPLE_INTERVAL_S: f64 = 0.003;
/// The coherence-squared threshold of the benchmark scripts, which reproduces the paper's
/// numbers (section 6.1).
pub const SCRIPT_COHERENCE_THRESHOLD: f64 = 0.5;
/// The coherence-squared threshold the paper's text states (Kirsch's implied threshold,
/// ambiguity 1).
pub const PAPER_COHERENCE_THRESHOLD: f64 = 0.67;

/// The nominal force is read at this sample of the full record (1-based; t = 0.249 s).
const NOMINAL_FORCE_SAMPLE: usize = 84;
/// The offsets are the values at this sample of the record without its t = 0 sample
/// (1-based; t = 0.375 s).
const OFFSET_SAMPLE: usize = 125;
/// The analysis band starts at the first bin at or above this frequency (`k_min`).
const BAND_LOWEST_FREQUENCY_HZ: f64 = 3.9;
/// The analysis band ends at the last bin at or below the bandwidth plus this margin (`k_max`).
const BAND_UPPER_MARGIN_HZ: f64 = 0.1;
/// The comparisons with Kirsch's curves start no lower than this frequency.
const COMPARISON_LOWEST_FREQUENCY_HZ: f64 = 4.0;
/// The comparisons with Kirsch's curves use this many equally spaced frequencies.
const COMPARISON_FREQUENCY_COUNT: usize = 100;

/// The signals of one impedance trial as they enter the analysis (section 4.5).
#[derive(Debug, Clone, PartialEq)]
pub struct PreprocessedTrial {
    /// `x`: the path-length change without the t = 0 sample, less its value at sample 125
    /// (1-based), in m.
    pub length_change_m: Vec<f64>,
    /// `y`: the force without the t = 0 sample, less its value at sample 125 (1-based), in N.
    pub force_n: Vec<f64>,
    /// `F0`: the force at sample 84 (1-based) of the full record, t = 0.249 s, in N.
    pub nominal_force_n: f64,
}

/// Prepares a trial's full records (sampled every 0.003 s from t = 0, 2049 samples in the
/// benchmark) for the analysis as section 4.5 prescribes: drops the t = 0 sample, reads the
/// nominal force at sample 84 (1-based) of the full record, and subtracts from the length
/// change and the force their values at sample 125 (1-based) of the shortened records.
///
/// # Errors
/// [`AnalysisError::EmptyInput`], [`AnalysisError::NonFiniteInput`] or
/// [`AnalysisError::LengthMismatch`] for bad records and [`AnalysisError::TooShort`] for
/// records that do not reach the offset sample.
pub fn preprocess_trial(
    length_change_m: &[f64],
    force_n: &[f64],
) -> Result<PreprocessedTrial, AnalysisError> {
    require_finite("length change", length_change_m)?;
    require_length("force", force_n, length_change_m.len())?;
    require_finite("force", force_n)?;
    // The offset sample of the shortened record is sample OFFSET_SAMPLE + 1 of the full one.
    let required = OFFSET_SAMPLE + 1;
    if length_change_m.len() < required {
        return Err(AnalysisError::TooShort {
            name: "length change",
            length: length_change_m.len(),
            required,
        });
    }
    let without_first = |record: &[f64]| {
        let offset = record[OFFSET_SAMPLE];
        record[1..].iter().map(|v| v - offset).collect()
    };
    Ok(PreprocessedTrial {
        length_change_m: without_first(length_change_m),
        force_n: without_first(force_n),
        nominal_force_n: force_n[NOMINAL_FORCE_SAMPLE - 1],
    })
}

/// The frequency bins of the analysis (section 4.6 step 5), as indices into the Welch
/// frequencies `f_k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AnalysisBand {
    /// `k_min`: the first bin at or above 3.9 Hz.
    pub lowest_allowed_bin: usize,
    /// `k_max`: the last bin at or below the bandwidth plus 0.1 Hz.
    pub highest_allowed_bin: usize,
    /// `k_mid = k_min + round((k_max − k_min)/2)`, where the searches for incoherent bins
    /// below and above meet.
    pub middle_bin: usize,
    /// `k_lo`: the first bin of the band; its frequency is the "lowest coherent frequency".
    pub lowest_bin: usize,
    /// `k_hi`: the last bin of the band.
    pub highest_bin: usize,
}

impl AnalysisBand {
    /// The bins of the band, `k_lo ..= k_hi`.
    pub fn bins(&self) -> RangeInclusive<usize> {
        self.lowest_bin..=self.highest_bin
    }
}

/// Chooses the analysis band from the squared coherence (section 4.6 step 5).
///
/// `k_min` is the first bin with `f ≥ 3.9 Hz`, `k_max` the last with `f ≤ bandwidth + 0.1 Hz`,
/// `k_mid = k_min + round((k_max − k_min)/2)`. If a bin in `[0, k_mid]` has a coherence below
/// `threshold` and the largest such bin lies above `k_min`, the band starts one bin above it,
/// otherwise at `k_min`; if a bin in `[k_mid, k_max]` is below the threshold and the smallest
/// such bin lies below `k_max`, the band ends one bin below it, otherwise at `k_max`.
///
/// # Errors
/// [`AnalysisError::EmptyInput`], [`AnalysisError::NonFiniteInput`] or
/// [`AnalysisError::LengthMismatch`] for bad inputs, [`AnalysisError::InvalidParameter`] for a
/// threshold that is not finite or a bandwidth that leaves no bin between 3.9 Hz and the
/// bandwidth plus 0.1 Hz, and [`AnalysisError::NoAnalysisBand`] when the band would have
/// fewer than two bins.
pub fn select_analysis_band(
    frequencies_hz: &[f64],
    coherence_squared: &[f64],
    bandwidth_hz: f64,
    threshold: f64,
) -> Result<AnalysisBand, AnalysisError> {
    require_finite("frequencies", frequencies_hz)?;
    require_length("coherence", coherence_squared, frequencies_hz.len())?;
    require_finite("coherence", coherence_squared)?;
    if !threshold.is_finite() {
        return Err(AnalysisError::InvalidParameter {
            name: "coherence threshold",
            value: threshold,
            reason: "must be finite",
        });
    }
    let no_bins = AnalysisError::InvalidParameter {
        name: "bandwidth (Hz)",
        value: bandwidth_hz,
        reason: "no frequency bin lies between 3.9 Hz and the bandwidth + 0.1 Hz",
    };
    let Some(lowest_allowed_bin) = frequencies_hz
        .iter()
        .position(|&f| f >= BAND_LOWEST_FREQUENCY_HZ)
    else {
        return Err(no_bins);
    };
    let Some(highest_allowed_bin) = frequencies_hz
        .iter()
        .rposition(|&f| f <= bandwidth_hz + BAND_UPPER_MARGIN_HZ)
        .filter(|&k| k >= lowest_allowed_bin)
    else {
        return Err(no_bins);
    };
    // round(d/2) with halves away from zero is ⌈d/2⌉ for d ≥ 0.
    let middle_bin = lowest_allowed_bin + (highest_allowed_bin - lowest_allowed_bin).div_ceil(2);
    let incoherent = |k: &usize| coherence_squared[*k] < threshold;

    let lowest_bin = match (0..=middle_bin).rev().find(incoherent) {
        Some(k) if k > lowest_allowed_bin => k + 1,
        _ => lowest_allowed_bin,
    };
    let highest_bin = match (middle_bin..=highest_allowed_bin).find(incoherent) {
        Some(k) if k < highest_allowed_bin => k - 1,
        _ => highest_allowed_bin,
    };
    if highest_bin <= lowest_bin {
        return Err(NoAnalysisBand {
            lowest_bin,
            highest_bin,
            first_allowed_bin: lowest_allowed_bin,
            last_allowed_bin: highest_allowed_bin,
        }
        .into());
    }
    Ok(AnalysisBand {
        lowest_allowed_bin,
        highest_allowed_bin,
        middle_bin,
        lowest_bin,
        highest_bin,
    })
}

/// A parallel spring and damper, `f = K x + D ẋ`, `H(ω) = K + iωD`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringDamper {
    /// `K` (N/m).
    pub stiffness_n_per_m: f64,
    /// `D` (N s/m).
    pub damping_n_s_per_m: f64,
}

impl SpringDamper {
    /// `K` in N/mm, the unit of Kirsch's figures.
    pub fn stiffness_n_per_mm(&self) -> f64 {
        self.stiffness_n_per_m / 1000.0
    }

    /// `D` in N s/mm, the unit of Kirsch's figures.
    pub fn damping_n_s_per_mm(&self) -> f64 {
        self.damping_n_s_per_m / 1000.0
    }

    /// The frequency response `H(ω) = K + iωD` (N/m) at `angular_frequency_rad_per_s`.
    pub fn frequency_response(&self, angular_frequency_rad_per_s: f64) -> Complex<f64> {
        Complex::new(
            self.stiffness_n_per_m,
            angular_frequency_rad_per_s * self.damping_n_s_per_m,
        )
    }

    /// The force `K x + D ẋ` (N) for a length change `x` (m) changing at `ẋ` (m/s).
    pub fn force_n(&self, length_change_m: f64, length_change_rate_m_per_s: f64) -> f64 {
        self.stiffness_n_per_m * length_change_m
            + self.damping_n_s_per_m * length_change_rate_m_per_s
    }
}

/// Fits a spring-damper to a measured gain `G_k` and phase `φ_k` at the angular frequencies
/// `ω_k` of the analysis band (section 4.6 step 6).
///
/// The objective is `J(K, D) = (1/n) Σ_k { [(|H_KD(ω_k)| − G_k)/G_max]² + [(arg H_KD(ω_k) −
/// φ_k)/φ_max]² }`, `G_max`, `φ_max` the gain and phase at the last bin, minimised by
/// Levenberg–Marquardt least squares on the stacked residual vector whose squared norm is
/// `J`, to convergence. The initial guess comes from the straight line `G ≈ p1 ω + p0`:
/// `K0 = max(p0, 1)`, `D0 = max(p1, 1)` (SI units), and the variables are `(K/K0, D/D0)`
/// started at `(1, 1)`. (The scripts also divide `J` by `max(J(1, 1), 1)`; a constant factor
/// does not move the minimiser and the tolerances here are relative, so it is left out.)
///
/// # Errors
/// [`AnalysisError::TooShort`] for fewer than two bins, [`AnalysisError::NonFiniteInput`] or
/// [`AnalysisError::LengthMismatch`] for bad inputs, [`AnalysisError::ZeroVariance`] when all
/// frequencies are equal, and the minimiser's errors (among them
/// [`AnalysisError::NonFiniteResiduals`] when `G_max` or `φ_max` is zero).
pub fn fit_spring_damper(
    angular_frequencies_rad_per_s: &[f64],
    gain_n_per_m: &[f64],
    phase_rad: &[f64],
    options: &LeastSquaresOptions,
) -> Result<SpringDamper, AnalysisError> {
    let omega = angular_frequencies_rad_per_s;
    require_finite("angular frequencies", omega)?;
    require_length("gain", gain_n_per_m, omega.len())?;
    require_length("phase", phase_rad, omega.len())?;
    require_finite("gain", gain_n_per_m)?;
    require_finite("phase", phase_rad)?;
    let n = omega.len();
    if n < 2 {
        return Err(AnalysisError::TooShort {
            name: "analysis band",
            length: n,
            required: 2,
        });
    }

    // Ordinary least-squares line G = p1 ω + p0.
    let mean_omega = omega.iter().sum::<f64>() / n as f64;
    let mean_gain = gain_n_per_m.iter().sum::<f64>() / n as f64;
    let omega_spread: f64 = omega.iter().map(|w| (w - mean_omega).powi(2)).sum();
    if omega_spread == 0.0 {
        return Err(AnalysisError::ZeroVariance {
            name: "angular frequencies",
        });
    }
    let slope = omega
        .iter()
        .zip(gain_n_per_m)
        .map(|(w, g)| (w - mean_omega) * (g - mean_gain))
        .sum::<f64>()
        / omega_spread;
    let intercept = mean_gain - slope * mean_omega;
    let stiffness_scale = intercept.max(1.0);
    let damping_scale = slope.max(1.0);

    let gain_normaliser = gain_n_per_m[n - 1];
    let phase_normaliser = phase_rad[n - 1];
    let weight = 1.0 / (n as f64).sqrt();
    let fit = levenberg_marquardt(
        |scaled, residuals| {
            let (stiffness, damping) = (scaled[0] * stiffness_scale, scaled[1] * damping_scale);
            let (gain_residuals, phase_residuals) = residuals.split_at_mut(n);
            for k in 0..n {
                let response = Complex::new(stiffness, omega[k] * damping);
                gain_residuals[k] = weight * (response.norm() - gain_n_per_m[k]) / gain_normaliser;
                phase_residuals[k] = weight * (response.arg() - phase_rad[k]) / phase_normaliser;
            }
        },
        &[1.0, 1.0],
        2 * n,
        options,
    )?;
    Ok(SpringDamper {
        stiffness_n_per_m: fit.parameters[0] * stiffness_scale,
        damping_n_s_per_m: fit.parameters[1] * damping_scale,
    })
}

/// The variance accounted for, `(var(y) − var(y − ŷ)) / var(y)`, as a fraction (section 4.7),
/// of a `model` trace `ŷ` of the `measured` trace `y` (sample variances).
///
/// # Errors
/// [`AnalysisError::TooShort`] for fewer than two samples, [`AnalysisError::NonFiniteInput`]
/// or [`AnalysisError::LengthMismatch`] for bad traces and [`AnalysisError::ZeroVariance`]
/// for a constant measured trace.
pub fn variance_accounted_for(measured: &[f64], model: &[f64]) -> Result<f64, AnalysisError> {
    require_finite("measured trace", measured)?;
    require_length("model trace", model, measured.len())?;
    require_finite("model trace", model)?;
    if measured.len() < 2 {
        return Err(AnalysisError::TooShort {
            name: "measured trace",
            length: measured.len(),
            required: 2,
        });
    }
    let measured_variance = sample_variance(measured.iter().copied());
    if measured_variance == 0.0 {
        return Err(AnalysisError::ZeroVariance {
            name: "measured trace",
        });
    }
    let error_variance = sample_variance(measured.iter().zip(model).map(|(y, f)| y - f));
    Ok((measured_variance - error_variance) / measured_variance)
}

/// The sample variance (divisor `n − 1`) of at least two values.
fn sample_variance(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let (count, sum) = values
        .clone()
        .fold((0usize, 0.0), |(count, sum), v| (count + 1, sum + v));
    let mean = sum / count as f64;
    values.map(|v| (v - mean).powi(2)).sum::<f64>() / (count - 1) as f64
}

/// The settings of the impedance system identification (sections 4.5–4.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SystemIdentification {
    /// The sample rate of the records, `fs` (Hz); `1/0.003 s` in the benchmark.
    pub sample_rate_hz: f64,
    /// The bandwidth `f_c` of the perturbation (15, 35 or 90 Hz), which bounds the analysis
    /// band and the comparisons with Kirsch's curves (Hz).
    pub bandwidth_hz: f64,
    /// The squared coherence below which a bin counts as incoherent (section 4.6 step 5).
    pub coherence_threshold: f64,
    /// The frequency axis of the spectral derivative `ẋ` used for the model force `f_KD(t)`.
    pub derivative_frequencies: DerivativeFrequencies,
    /// The stopping rules of the spring-damper fit.
    pub fit_options: LeastSquaresOptions,
}

impl SystemIdentification {
    /// The settings that reproduce the paper (section 6.1) for a perturbation of bandwidth
    /// `bandwidth_hz`: `fs = 1/0.003 s`, the scripts' coherence threshold 0.5
    /// ([`SCRIPT_COHERENCE_THRESHOLD`]), their one-bin-shifted derivative, and the default
    /// (tight) least-squares tolerances.
    pub fn new(bandwidth_hz: f64) -> Self {
        Self {
            sample_rate_hz: 1.0 / SAMPLE_INTERVAL_S,
            bandwidth_hz,
            coherence_threshold: SCRIPT_COHERENCE_THRESHOLD,
            derivative_frequencies: DerivativeFrequencies::ShiftedByOneBin,
            fit_options: LeastSquaresOptions::default(),
        }
    }

    /// Runs sections 4.5–4.7 on a trial's full records of length change (m) and force (N)
    /// (sampled at [`SystemIdentification::sample_rate_hz`] from t = 0, see
    /// [`preprocess_trial`]): Welch spectra over the whole preprocessed record, H1 gain and
    /// phase, squared coherence, the analysis band, the spring-damper fit on the band, the
    /// model force `f_KD(t) = K x + D ẋ` and its variance accounted for.
    ///
    /// # Errors
    /// Those of [`preprocess_trial`], [`welch_cross_spectra`], [`select_analysis_band`],
    /// [`fit_spring_damper`], [`spectral_derivative`] and [`variance_accounted_for`], and
    /// [`AnalysisError::InvalidParameter`] for a bandwidth that is not positive and finite.
    pub fn identify(
        &self,
        length_change_m: &[f64],
        force_n: &[f64],
    ) -> Result<ImpedanceEstimate, AnalysisError> {
        if !(self.bandwidth_hz > 0.0 && self.bandwidth_hz.is_finite()) {
            return Err(AnalysisError::InvalidParameter {
                name: "bandwidth (Hz)",
                value: self.bandwidth_hz,
                reason: "must be positive and finite",
            });
        }
        let trial = preprocess_trial(length_change_m, force_n)?;
        let x = &trial.length_change_m;
        let y = &trial.force_n;

        let spectra = welch_cross_spectra(
            x,
            y,
            self.sample_rate_hz,
            &WelchOptions::matlab_defaults(x.len()),
        )?;
        let transfer_function = spectra.transfer_function();
        let gain_n_per_m: Vec<f64> = transfer_function.iter().map(|h| h.norm()).collect();
        let phase_rad: Vec<f64> = transfer_function.iter().map(|h| h.arg()).collect();
        let coherence_squared = spectra.coherence_squared();
        let frequencies_hz = spectra.frequencies_hz;

        let band = select_analysis_band(
            &frequencies_hz,
            &coherence_squared,
            self.bandwidth_hz,
            self.coherence_threshold,
        )?;
        let band_angular_frequencies: Vec<f64> = frequencies_hz[band.bins()]
            .iter()
            .map(|f| 2.0 * PI * f)
            .collect();
        let spring_damper = fit_spring_damper(
            &band_angular_frequencies,
            &gain_n_per_m[band.bins()],
            &phase_rad[band.bins()],
            &self.fit_options,
        )?;

        let length_change_rate =
            spectral_derivative(x, self.sample_rate_hz, self.derivative_frequencies)?;
        let model_force_n: Vec<f64> = x
            .iter()
            .zip(&length_change_rate)
            .map(|(x, rate)| spring_damper.force_n(*x, *rate))
            .collect();
        let variance_accounted_for = variance_accounted_for(y, &model_force_n)?;

        let (model_gain_n_per_m, model_phase_rad) = band_angular_frequencies
            .iter()
            .map(|w| {
                let response = spring_damper.frequency_response(*w);
                (response.norm(), response.arg())
            })
            .unzip();

        Ok(ImpedanceEstimate {
            bandwidth_hz: self.bandwidth_hz,
            trial,
            frequencies_hz,
            gain_n_per_m,
            phase_rad,
            coherence_squared,
            band,
            spring_damper,
            variance_accounted_for,
            model_force_n,
            model_gain_n_per_m,
            model_phase_rad,
        })
    }
}

/// The result of [`SystemIdentification::identify`] for one trial.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpedanceEstimate {
    /// The perturbation bandwidth `f_c` the analysis used (Hz).
    pub bandwidth_hz: f64,
    /// The preprocessed signals (`x`, `y`) and the nominal force `F0`.
    pub trial: PreprocessedTrial,
    /// The Welch frequencies `f_k = k fs / 512`, `k = 0 … 256` (Hz).
    pub frequencies_hz: Vec<f64>,
    /// The gain `|H(f_k)|` of the H1 estimate, force over length (N/m).
    pub gain_n_per_m: Vec<f64>,
    /// The phase `arg H(f_k)` in `(−π, π]`, positive when force leads length (rad).
    pub phase_rad: Vec<f64>,
    /// The squared coherence `C(f_k)`.
    pub coherence_squared: Vec<f64>,
    /// The analysis band.
    pub band: AnalysisBand,
    /// The spring-damper fitted on the band.
    pub spring_damper: SpringDamper,
    /// The time-domain variance accounted for by `f_KD` over all samples, as a fraction.
    pub variance_accounted_for: f64,
    /// `f_KD(t) = K x(t) + D ẋ(t)` at the samples of `trial` (N).
    pub model_force_n: Vec<f64>,
    /// `|H_KD(2π f_k)|` for the bins of the band, `k_lo ..= k_hi` (N/m).
    pub model_gain_n_per_m: Vec<f64>,
    /// `arg H_KD(2π f_k)` for the bins of the band, `k_lo ..= k_hi` (rad).
    pub model_phase_rad: Vec<f64>,
}

impl ImpedanceEstimate {
    /// The lowest frequency analysed, `f[k_lo]`, which the paper reports as the lowest coherent
    /// frequency (Hz).
    pub fn lowest_coherent_frequency_hz(&self) -> f64 {
        self.frequencies_hz[self.band.lowest_bin]
    }

    /// The frequencies of the band, `f[k_lo ..= k_hi]` (Hz).
    pub fn band_frequencies_hz(&self) -> &[f64] {
        &self.frequencies_hz[self.band.bins()]
    }

    /// The RMSE (N/mm) between this trial's gain and an experimental gain curve (Kirsch
    /// Fig 3) at 100 equally spaced frequencies from `max(4 Hz, f[k_lo])` to
    /// `min(f_c, f[k_hi])`; both curves interpolated linearly without extrapolation
    /// (section 4.7). The experimental points may come in any order.
    ///
    /// # Errors
    /// [`AnalysisError::EmptyInput`], [`AnalysisError::NonFiniteInput`] or
    /// [`AnalysisError::LengthMismatch`] for a bad curve and [`AnalysisError::OutsideCurve`]
    /// when the experimental curve does not cover the frequencies.
    pub fn gain_rmse_n_per_mm(
        &self,
        experiment_frequencies_hz: &[f64],
        experiment_gain_n_per_mm: &[f64],
    ) -> Result<f64, AnalysisError> {
        let band = self.band.bins();
        let model: Vec<f64> = self.gain_n_per_m[band.clone()]
            .iter()
            .map(|g| g / 1000.0)
            .collect();
        let upper_hz = self.bandwidth_hz.min(self.frequencies_hz[*band.end()]);
        self.band_rmse(
            &model,
            experiment_frequencies_hz,
            experiment_gain_n_per_mm,
            upper_hz,
            Extrapolation::None,
        )
    }

    /// The RMSE (deg) between this trial's phase and an experimental phase curve (Kirsch
    /// Fig 3) at 100 equally spaced frequencies from `max(4 Hz, f[k_lo])` to `f_c`; both
    /// curves interpolated linearly with extrapolation (section 4.7).
    ///
    /// # Errors
    /// [`AnalysisError::EmptyInput`], [`AnalysisError::NonFiniteInput`],
    /// [`AnalysisError::LengthMismatch`] or [`AnalysisError::OutsideCurve`] (fewer than two
    /// points) for a bad curve.
    pub fn phase_rmse_deg(
        &self,
        experiment_frequencies_hz: &[f64],
        experiment_phase_deg: &[f64],
    ) -> Result<f64, AnalysisError> {
        let model: Vec<f64> = self.phase_rad[self.band.bins()]
            .iter()
            .map(|phi| phi.to_degrees())
            .collect();
        self.band_rmse(
            &model,
            experiment_frequencies_hz,
            experiment_phase_deg,
            self.bandwidth_hz,
            Extrapolation::Linear,
        )
    }

    /// The RMSE between this trial's squared coherence and an experimental one (Kirsch Fig 3)
    /// at 100 equally spaced frequencies from `max(4 Hz, f[k_lo])` to `f_c`; both curves
    /// interpolated linearly with extrapolation (section 4.7).
    ///
    /// # Errors
    /// As [`ImpedanceEstimate::phase_rmse_deg`].
    pub fn coherence_rmse(
        &self,
        experiment_frequencies_hz: &[f64],
        experiment_coherence_squared: &[f64],
    ) -> Result<f64, AnalysisError> {
        self.band_rmse(
            &self.coherence_squared[self.band.bins()],
            experiment_frequencies_hz,
            experiment_coherence_squared,
            self.bandwidth_hz,
            Extrapolation::Linear,
        )
    }

    /// The RMSE between `model` (values on the band bins) and an experimental curve at 100
    /// equally spaced frequencies from `max(4 Hz, f[k_lo])` to `upper_hz`, both interpolated
    /// with `extrapolation`.
    fn band_rmse(
        &self,
        model: &[f64],
        experiment_frequencies_hz: &[f64],
        experiment_values: &[f64],
        upper_hz: f64,
        extrapolation: Extrapolation,
    ) -> Result<f64, AnalysisError> {
        require_finite("experimental frequencies", experiment_frequencies_hz)?;
        require_length(
            "experimental values",
            experiment_values,
            experiment_frequencies_hz.len(),
        )?;
        require_finite("experimental values", experiment_values)?;
        let (experiment_frequencies_hz, experiment_values) =
            sorted_by_x(experiment_frequencies_hz, experiment_values);
        let band_frequencies_hz = self.band_frequencies_hz();
        let lower_hz = COMPARISON_LOWEST_FREQUENCY_HZ.max(band_frequencies_hz[0]);
        let differences = linspace(lower_hz, upper_hz, COMPARISON_FREQUENCY_COUNT)
            .into_iter()
            .map(|frequency_hz| {
                let outside = |name| AnalysisError::OutsideCurve { name, frequency_hz };
                let simulated =
                    interp_linear(band_frequencies_hz, model, frequency_hz, extrapolation)
                        .ok_or_else(|| outside("simulated curve"))?;
                let measured = interp_linear(
                    &experiment_frequencies_hz,
                    &experiment_values,
                    frequency_hz,
                    extrapolation,
                )
                .ok_or_else(|| outside("experimental curve"))?;
                Ok(simulated - measured)
            })
            .collect::<Result<Vec<f64>, AnalysisError>>()?;
        rms(&differences).ok_or(AnalysisError::EmptyInput {
            name: "comparison frequencies",
        })
    }
}

/// A straight reference line `value = slope · F + intercept` of a quantity against the nominal
/// force `F` (N), in the units its name gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceLine {
    /// The slope, in the line's units per newton.
    pub slope: f64,
    /// The value at zero force, in the line's units.
    pub intercept: f64,
}

impl ReferenceLine {
    /// The line's value at the nominal force `force_n` (N).
    pub fn value_at(&self, force_n: f64) -> f64 {
        self.slope * force_n + self.intercept
    }
}

/// Stiffness against nominal force (N/mm): the ordinary least-squares line through Kirsch et
/// al. (1994) Fig 12's soleus and medial gastrocnemius points pooled (section 4.7),
/// `K_ref(F) = 0.438387 F + 0.371207`.
pub const KIRSCH_STIFFNESS_N_PER_MM: ReferenceLine = ReferenceLine {
    slope: 0.438387,
    intercept: 0.371207,
};

/// Damping against nominal force (N s/mm): the ordinary least-squares line through Kirsch et
/// al. (1994) Fig 12's points pooled (section 4.7), `D_ref(F) = 0.00294329 F + 0.00475034`.
pub const KIRSCH_DAMPING_N_S_PER_MM: ReferenceLine = ReferenceLine {
    slope: 0.00294329,
    intercept: 0.00475034,
};

/// The RMSE between `values` (in the line's units, e.g. stiffness in N/mm for
/// [`KIRSCH_STIFFNESS_N_PER_MM`]) at `nominal_forces_n` (N) and the reference `line`:
/// `sqrt(mean_i (v_i − line(F_i))²)` (section 4.7).
///
/// # Errors
/// [`AnalysisError::EmptyInput`], [`AnalysisError::NonFiniteInput`] or
/// [`AnalysisError::LengthMismatch`] for bad inputs.
///
/// ```
/// use benchmark::analysis::impedance::{KIRSCH_STIFFNESS_N_PER_MM, reference_line_rmse};
/// let on_the_line = KIRSCH_STIFFNESS_N_PER_MM.value_at(5.0);
/// let rmse = reference_line_rmse(&[5.0, 5.0], &[on_the_line + 0.1, on_the_line - 0.1],
///     &KIRSCH_STIFFNESS_N_PER_MM)?;
/// assert!((rmse - 0.1).abs() < 1e-12);
/// # Ok::<(), benchmark::analysis::error::AnalysisError>(())
/// ```
pub fn reference_line_rmse(
    nominal_forces_n: &[f64],
    values: &[f64],
    line: &ReferenceLine,
) -> Result<f64, AnalysisError> {
    require_finite("nominal forces", nominal_forces_n)?;
    require_length("values", values, nominal_forces_n.len())?;
    require_finite("values", values)?;
    let differences: Vec<f64> = nominal_forces_n
        .iter()
        .zip(values)
        .map(|(force, value)| value - line.value_at(*force))
        .collect();
    rms(&differences).ok_or(AnalysisError::EmptyInput {
        name: "nominal forces",
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preprocessing_drops_the_first_sample_and_subtracts_sample_125() {
        let length: Vec<f64> = (0..2049).map(|i| i as f64 * 1e-3).collect();
        let force: Vec<f64> = (0..2049).map(|i| 10.0 + i as f64).collect();
        let trial = preprocess_trial(&length, &force).unwrap();
        assert_eq!(trial.length_change_m.len(), 2048);
        // Sample 84 (1-based) of the full record is index 83.
        assert_eq!(trial.nominal_force_n, 93.0);
        // Sample 125 (1-based) of the shortened record is zero after the offset.
        assert_eq!(trial.force_n[124], 0.0);
        assert_eq!(trial.length_change_m[124], 0.0);
        assert_eq!(trial.force_n[0], -124.0);
    }

    #[test]
    fn preprocessing_rejects_short_mismatched_and_nan_records() {
        let short = vec![0.0; 125];
        assert!(matches!(
            preprocess_trial(&short, &short),
            Err(AnalysisError::TooShort { required: 126, .. })
        ));
        let record = vec![0.0; 2049];
        assert!(matches!(
            preprocess_trial(&record, &record[1..]),
            Err(AnalysisError::LengthMismatch { .. })
        ));
        let mut with_nan = record.clone();
        with_nan[1000] = f64::NAN;
        assert!(matches!(
            preprocess_trial(&record, &with_nan),
            Err(AnalysisError::NonFiniteInput { .. })
        ));
    }

    #[test]
    fn spring_damper_fit_recovers_an_exact_response() {
        let truth = SpringDamper {
            stiffness_n_per_m: 800.0,
            damping_n_s_per_m: 3.0,
        };
        let omega: Vec<f64> = (6..=53).map(|k| 2.0 * PI * k as f64 * 0.651).collect();
        let (gain, phase): (Vec<f64>, Vec<f64>) = omega
            .iter()
            .map(|w| {
                let h = truth.frequency_response(*w);
                (h.norm(), h.arg())
            })
            .unzip();
        let fit =
            fit_spring_damper(&omega, &gain, &phase, &LeastSquaresOptions::default()).unwrap();
        assert!(
            (fit.stiffness_n_per_m / 800.0 - 1.0).abs() < 1e-9,
            "{fit:?}"
        );
        assert!((fit.damping_n_s_per_m / 3.0 - 1.0).abs() < 1e-9, "{fit:?}");
    }

    #[test]
    fn variance_accounted_for_is_one_for_a_perfect_model_and_zero_for_the_mean() {
        let y = [1.0, 3.0, 2.0, 5.0];
        assert_eq!(variance_accounted_for(&y, &y).unwrap(), 1.0);
        assert!(variance_accounted_for(&y, &[2.75; 4]).unwrap().abs() < 1e-15);
        assert!(matches!(
            variance_accounted_for(&[2.0; 4], &y),
            Err(AnalysisError::ZeroVariance { .. })
        ));
    }
}
