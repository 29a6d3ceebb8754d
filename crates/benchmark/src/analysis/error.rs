//! The error type shared by the analysis modules.

/// Why an analysis could not produce a result.
///
/// Every analysis validates its inputs and returns one of these instead of panicking or
/// silently producing `NaN`.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// An input that needs at least one value has none.
    #[error("{name} is empty")]
    EmptyInput {
        /// What the input is.
        name: &'static str,
    },
    /// Two inputs that are read sample by sample have different lengths.
    #[error("{name}: expected {expected} values, found {found}")]
    LengthMismatch {
        /// What the mismatched input is.
        name: &'static str,
        /// The length it should have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// An input holds a NaN or an infinity.
    #[error("{name} holds a value that is not finite")]
    NonFiniteInput {
        /// What the input is.
        name: &'static str,
    },
    /// A record is shorter than the analysis needs.
    #[error("{name} has {length} samples, the analysis needs at least {required}")]
    TooShort {
        /// What the record is.
        name: &'static str,
        /// Its length.
        length: usize,
        /// The length the analysis needs.
        required: usize,
    },
    /// A scalar setting or parameter lies outside the range where the analysis is defined.
    #[error("{name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The condition it violates.
        reason: &'static str,
    },
    /// A least-squares problem has fewer residuals than parameters.
    #[error("{residuals} residuals cannot determine {parameters} parameters")]
    TooFewResiduals {
        /// The number of residuals.
        residuals: usize,
        /// The number of parameters.
        parameters: usize,
    },
    /// The residual function returned a NaN or an infinity where the minimiser needs a value
    /// (at the initial point or while differencing for the Jacobian).
    #[error("the residuals are not finite at the parameters {parameters:?}")]
    NonFiniteResiduals {
        /// The parameters at which the residuals were evaluated.
        parameters: Vec<f64>,
    },
    /// The minimiser ran out of iterations before meeting its tolerances.
    #[error("no convergence within {iterations} iterations")]
    NoConvergence {
        /// The iterations spent.
        iterations: usize,
    },
    /// The record holds no variation, so a variance-based measure is undefined.
    #[error("{name} has zero variance")]
    ZeroVariance {
        /// What the record is.
        name: &'static str,
    },
    /// The coherence rules leave no analysis band of at least two bins.
    #[error(transparent)]
    NoAnalysisBand(#[from] NoAnalysisBand),
    /// A comparison needs a curve's value at a frequency outside the curve's range.
    #[error("{name} has no value at {frequency_hz} Hz (no extrapolation)")]
    OutsideCurve {
        /// The curve.
        name: &'static str,
        /// The frequency asked for, in Hz.
        frequency_hz: f64,
    },
    /// The FFT library refused a buffer.
    #[error(transparent)]
    Fft(#[from] realfft::FftError),
}

/// The coherence rules leave no analysis band of at least two bins (a result of a trial, not
/// only an error: its fit and metrics are then `null`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "no analysis band: the coherent bins run from {lowest_bin} to {highest_bin} \
     (bins {first_allowed_bin} to {last_allowed_bin} are allowed)"
)]
pub struct NoAnalysisBand {
    /// The lowest bin the coherence rules allow (`k_lo`).
    pub lowest_bin: usize,
    /// The highest bin the coherence rules allow (`k_hi`).
    pub highest_bin: usize,
    /// The first bin at or above the lower frequency limit (`k_min`).
    pub first_allowed_bin: usize,
    /// The last bin at or below the bandwidth limit (`k_max`).
    pub last_allowed_bin: usize,
}

/// Checks that `values` is not empty and holds only finite numbers.
pub(crate) fn require_finite(name: &'static str, values: &[f64]) -> Result<(), AnalysisError> {
    if values.is_empty() {
        return Err(AnalysisError::EmptyInput { name });
    }
    if values.iter().any(|value| !value.is_finite()) {
        return Err(AnalysisError::NonFiniteInput { name });
    }
    Ok(())
}

/// Checks that an input read alongside another one of length `expected` has the same length.
pub(crate) fn require_length(
    name: &'static str,
    values: &[f64],
    expected: usize,
) -> Result<(), AnalysisError> {
    if values.len() != expected {
        return Err(AnalysisError::LengthMismatch {
            name,
            expected,
            found: values.len(),
        });
    }
    Ok(())
}
