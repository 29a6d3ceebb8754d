//! Levenberg–Marquardt minimisation of a sum of squared residuals over a few parameters, with
//! a central-difference Jacobian.
//!
//! The fits of the paper (the Hill hyperbola of section 2.6, the spring-damper of section 4.6)
//! have two parameters and tens of residuals, and the impedance fit must be minimised to
//! convergence (section 6.1 of the protocol), so the solver is small, dense and tight: the
//! normal equations are solved by Cholesky factorisation, damping is Marquardt's (scaled by the
//! largest diagonal of `JᵀJ` seen so far, after Moré) with Nielsen's update of the damping
//! factor, and the default tolerances are `1e-12`.
//!
//! The finite-difference step is `∛ε · max(|x_j|, 1)`, so the parameters should be scaled to be
//! of order one (both fits of the paper optimise parameters divided by their initial guess).

use super::error::AnalysisError;

/// Stopping rules of [`levenberg_marquardt`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeastSquaresOptions {
    /// The most iterations (Jacobian evaluations) before giving up with
    /// [`AnalysisError::NoConvergence`]. Default 500.
    pub max_iterations: usize,
    /// Converged when a step changes the parameters by at most this fraction of their size:
    /// `‖Δx‖ ≤ tol · (‖x‖ + tol)` (Euclidean norms). Default `1e-12`.
    pub step_tolerance: f64,
    /// Converged when every column `J_j` of the Jacobian is this close to orthogonal to the
    /// residual vector `r`: `|J_jᵀ r| ≤ tol · ‖J_j‖ ‖r‖`. Default `1e-12`.
    pub gradient_tolerance: f64,
}

impl Default for LeastSquaresOptions {
    fn default() -> Self {
        Self {
            max_iterations: 500,
            step_tolerance: 1e-12,
            gradient_tolerance: 1e-12,
        }
    }
}

/// The stopping rule that ended a successful minimisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convergence {
    /// The last step (accepted, or rejected because no smaller sum of squares exists at that
    /// scale) was below [`LeastSquaresOptions::step_tolerance`].
    Step,
    /// The gradient met [`LeastSquaresOptions::gradient_tolerance`] (or the residuals are all
    /// zero).
    Gradient,
}

/// The minimiser found by [`levenberg_marquardt`].
#[derive(Debug, Clone, PartialEq)]
pub struct LeastSquaresFit {
    /// The parameters at the minimum.
    pub parameters: Vec<f64>,
    /// The residuals at the minimum.
    pub residuals: Vec<f64>,
    /// `Σ r_i²` at the minimum.
    pub sum_of_squares: f64,
    /// The number of accepted steps.
    pub iterations: usize,
    /// The stopping rule that ended the minimisation.
    pub convergence: Convergence,
}

/// The factor applied to the damping when a step is rejected starts at this value and doubles
/// with each further rejection (Nielsen's update).
const INITIAL_DAMPING_GROWTH: f64 = 2.0;
/// The initial damping factor, relative to the scaled diagonal of `JᵀJ`.
const INITIAL_DAMPING: f64 = 1e-3;
/// A step is accepted when the actual reduction of the sum of squares is at least this fraction
/// of the reduction the linearised model predicts.
const ACCEPTANCE_RATIO: f64 = 1e-4;

/// Minimises `Σ r_i(x)²` over the parameters `x`, starting from `initial`.
///
/// `residuals(x, r)` writes the `residual_count` residuals at `x` into `r` (every entry; the
/// buffer is filled with NaN before each call so a forgotten entry is caught). A trial step
/// whose residuals are not finite is rejected like one that does not reduce the sum, so the
/// residual function may return NaN outside its domain; at the initial point and during
/// differencing non-finite residuals are an error.
///
/// # Errors
/// [`AnalysisError::EmptyInput`] or [`AnalysisError::NonFiniteInput`] for a bad `initial`,
/// [`AnalysisError::TooFewResiduals`] when `residual_count < initial.len()`,
/// [`AnalysisError::InvalidParameter`] for a negative or NaN tolerance,
/// [`AnalysisError::NonFiniteResiduals`] as above, and [`AnalysisError::NoConvergence`] when the
/// tolerances are not met within [`LeastSquaresOptions::max_iterations`].
///
/// ```
/// use benchmark::analysis::least_squares::{LeastSquaresOptions, levenberg_marquardt};
/// // Fit y = a·exp(b·t) to exact data with a = 2, b = -0.5.
/// let t: Vec<f64> = (0..10).map(f64::from).collect();
/// let y: Vec<f64> = t.iter().map(|t| 2.0 * (-0.5 * t).exp()).collect();
/// let fit = levenberg_marquardt(
///     |p, r| {
///         for ((r, t), y) in r.iter_mut().zip(&t).zip(&y) {
///             *r = p[0] * (p[1] * t).exp() - y;
///         }
///     },
///     &[1.0, -1.0],
///     t.len(),
///     &LeastSquaresOptions::default(),
/// )?;
/// assert!((fit.parameters[0] - 2.0).abs() < 1e-10 && (fit.parameters[1] + 0.5).abs() < 1e-10);
/// # Ok::<(), benchmark::analysis::error::AnalysisError>(())
/// ```
pub fn levenberg_marquardt<F: FnMut(&[f64], &mut [f64])>(
    mut residuals: F,
    initial: &[f64],
    residual_count: usize,
    options: &LeastSquaresOptions,
) -> Result<LeastSquaresFit, AnalysisError> {
    let n = initial.len();
    let m = residual_count;
    if n == 0 {
        return Err(AnalysisError::EmptyInput {
            name: "initial parameters",
        });
    }
    if initial.iter().any(|x| !x.is_finite()) {
        return Err(AnalysisError::NonFiniteInput {
            name: "initial parameters",
        });
    }
    if m < n {
        return Err(AnalysisError::TooFewResiduals {
            residuals: m,
            parameters: n,
        });
    }
    for (name, value) in [
        ("step tolerance", options.step_tolerance),
        ("gradient tolerance", options.gradient_tolerance),
    ] {
        if !(value >= 0.0 && value.is_finite()) {
            return Err(AnalysisError::InvalidParameter {
                name,
                value,
                reason: "must be finite and not negative",
            });
        }
    }

    let mut evaluate = |x: &[f64], r: &mut [f64]| -> bool {
        r.fill(f64::NAN);
        residuals(x, r);
        r.iter().all(|v| v.is_finite())
    };
    let non_finite = |x: &[f64]| AnalysisError::NonFiniteResiduals {
        parameters: x.to_vec(),
    };

    let mut x = initial.to_vec();
    let mut r = vec![0.0; m];
    if !evaluate(&x, &mut r) {
        return Err(non_finite(&x));
    }
    let mut sum_of_squares = sum_of_squares_of(&r);

    // Work space, allocated once: the Jacobian (column-major, column j at j·m), the residuals
    // on either side of a difference, JᵀJ and the damped matrix (row-major), Jᵀr, the damping
    // scale, the step and the trial point.
    let mut jacobian = vec![0.0; m * n];
    let mut r_plus = vec![0.0; m];
    let mut r_minus = vec![0.0; m];
    let mut normal = vec![0.0; n * n];
    let mut damped = vec![0.0; n * n];
    let mut cholesky = vec![0.0; n * n];
    let mut gradient = vec![0.0; n];
    let mut scale = vec![0.0_f64; n];
    let mut step = vec![0.0; n];
    let mut x_trial = vec![0.0; n];
    let mut r_trial = vec![0.0; m];

    let relative_difference_step = f64::EPSILON.cbrt();
    let mut damping = INITIAL_DAMPING;
    let mut damping_growth = INITIAL_DAMPING_GROWTH;

    for iteration in 0..options.max_iterations {
        // Central-difference Jacobian. The step actually taken is (x + h) − (x − h) as
        // represented, not 2h, so rounding of the perturbed parameter does not bias the slope.
        x_trial.copy_from_slice(&x);
        for j in 0..n {
            let h = relative_difference_step * x[j].abs().max(1.0);
            let (above, below) = (x[j] + h, x[j] - h);
            x_trial[j] = above;
            let finite_above = evaluate(&x_trial, &mut r_plus);
            x_trial[j] = below;
            let finite_below = evaluate(&x_trial, &mut r_minus);
            x_trial[j] = x[j];
            if !(finite_above && finite_below) {
                return Err(non_finite(&x));
            }
            let column = &mut jacobian[j * m..(j + 1) * m];
            for ((slope, plus), minus) in column.iter_mut().zip(&r_plus).zip(&r_minus) {
                *slope = (plus - minus) / (above - below);
            }
        }

        // Normal equations JᵀJ and Jᵀr.
        for j in 0..n {
            let column_j = &jacobian[j * m..(j + 1) * m];
            gradient[j] = dot(column_j, &r);
            for l in 0..=j {
                let value = dot(column_j, &jacobian[l * m..(l + 1) * m]);
                normal[j * n + l] = value;
                normal[l * n + j] = value;
            }
            scale[j] = scale[j].max(normal[j * n + j]);
        }

        // Gradient test: the cosine between each column and the residual vector.
        let residual_norm = sum_of_squares.sqrt();
        let largest_cosine = (0..n)
            .filter(|&j| normal[j * n + j] > 0.0)
            .map(|j| gradient[j].abs() / (normal[j * n + j].sqrt() * residual_norm))
            .fold(0.0, f64::max);
        if residual_norm == 0.0 || largest_cosine <= options.gradient_tolerance {
            return Ok(LeastSquaresFit {
                parameters: x,
                residuals: r,
                sum_of_squares,
                iterations: iteration,
                convergence: Convergence::Gradient,
            });
        }

        // Damping search: raise the damping until a step reduces the sum of squares.
        loop {
            if !damping.is_finite() {
                return Err(AnalysisError::NoConvergence {
                    iterations: iteration,
                });
            }
            damped.copy_from_slice(&normal);
            for j in 0..n {
                // A parameter that never moved the residuals gets unit scale.
                let scale_j = if scale[j] > 0.0 { scale[j] } else { 1.0 };
                damped[j * n + j] += damping * scale_j;
            }
            let solved = solve_positive_definite(&damped, &gradient, &mut cholesky, &mut step);
            if !solved {
                damping *= damping_growth;
                damping_growth *= 2.0;
                continue;
            }
            // The linear system gave the step against the gradient's sign.
            step.iter_mut().for_each(|s| *s = -*s);

            let step_norm = dot(&step, &step).sqrt();
            let parameter_norm = dot(&x, &x).sqrt();
            let step_is_small =
                step_norm <= options.step_tolerance * (parameter_norm + options.step_tolerance);

            for ((trial, x), s) in x_trial.iter_mut().zip(&x).zip(&step) {
                *trial = x + s;
            }
            let trial_sum = if evaluate(&x_trial, &mut r_trial) {
                sum_of_squares_of(&r_trial)
            } else {
                f64::INFINITY
            };
            // Predicted reduction of the linearised model, ΔᵀJᵀJΔ + 2λΔᵀSΔ (never negative).
            let mut predicted = 0.0;
            for j in 0..n {
                let scale_j = if scale[j] > 0.0 { scale[j] } else { 1.0 };
                predicted += step[j] * dot(&normal[j * n..(j + 1) * n], &step)
                    + 2.0 * damping * scale_j * step[j] * step[j];
            }
            let actual = sum_of_squares - trial_sum;

            if actual > 0.0 && predicted > 0.0 && actual / predicted > ACCEPTANCE_RATIO {
                let ratio = actual / predicted;
                x.copy_from_slice(&x_trial);
                r.copy_from_slice(&r_trial);
                sum_of_squares = trial_sum;
                damping *= (1.0 / 3.0f64).max(1.0 - (2.0 * ratio - 1.0).powi(3));
                damping_growth = INITIAL_DAMPING_GROWTH;
                if step_is_small {
                    return Ok(LeastSquaresFit {
                        parameters: x,
                        residuals: r,
                        sum_of_squares,
                        iterations: iteration + 1,
                        convergence: Convergence::Step,
                    });
                }
                break;
            }
            if step_is_small {
                // Even a step this small does not reduce the sum: the minimum is resolved to
                // the precision the residuals carry.
                return Ok(LeastSquaresFit {
                    parameters: x,
                    residuals: r,
                    sum_of_squares,
                    iterations: iteration,
                    convergence: Convergence::Step,
                });
            }
            damping *= damping_growth;
            damping_growth *= 2.0;
        }
    }
    Err(AnalysisError::NoConvergence {
        iterations: options.max_iterations,
    })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

fn sum_of_squares_of(values: &[f64]) -> f64 {
    dot(values, values)
}

/// Solves `matrix · solution = rhs` for a symmetric positive-definite `matrix` (n × n,
/// row-major) by Cholesky factorisation into `factor`; `false` when the matrix is not
/// numerically positive definite.
fn solve_positive_definite(
    matrix: &[f64],
    rhs: &[f64],
    factor: &mut [f64],
    solution: &mut [f64],
) -> bool {
    let n = rhs.len();
    // factor = L (lower triangle) with matrix = L Lᵀ.
    for i in 0..n {
        for j in 0..=i {
            let mut sum = matrix[i * n + j];
            for k in 0..j {
                sum -= factor[i * n + k] * factor[j * n + k];
            }
            if i == j {
                if !(sum > 0.0 && sum.is_finite()) {
                    return false;
                }
                factor[i * n + i] = sum.sqrt();
            } else {
                factor[i * n + j] = sum / factor[j * n + j];
            }
        }
    }
    // L y = rhs, then Lᵀ solution = y.
    for i in 0..n {
        let mut sum = rhs[i];
        for k in 0..i {
            sum -= factor[i * n + k] * solution[k];
        }
        solution[i] = sum / factor[i * n + i];
    }
    for i in (0..n).rev() {
        let mut sum = solution[i];
        for k in i + 1..n {
            sum -= factor[k * n + i] * solution[k];
        }
        solution[i] = sum / factor[i * n + i];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rosenbrock_valley_is_followed_to_its_minimum() {
        // Σ r² = 100 (y − x²)² + (1 − x)², minimum at (1, 1).
        let fit = levenberg_marquardt(
            |p, r| {
                r[0] = 10.0 * (p[1] - p[0] * p[0]);
                r[1] = 1.0 - p[0];
            },
            &[-1.2, 1.0],
            2,
            &LeastSquaresOptions::default(),
        )
        .unwrap();
        assert!((fit.parameters[0] - 1.0).abs() < 1e-10, "{fit:?}");
        assert!((fit.parameters[1] - 1.0).abs() < 1e-10, "{fit:?}");
        assert!(fit.sum_of_squares < 1e-20);
    }

    #[test]
    fn overdetermined_linear_problem_matches_the_normal_equations() {
        // Fit y = a + b t to noisy points; compare with the closed-form line.
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [1.1, 2.9, 5.2, 6.8, 9.1];
        let fit = levenberg_marquardt(
            |p, r| {
                for i in 0..t.len() {
                    r[i] = p[0] + p[1] * t[i] - y[i];
                }
            },
            &[0.0, 0.0],
            t.len(),
            &LeastSquaresOptions::default(),
        )
        .unwrap();
        let n = t.len() as f64;
        let (mean_t, mean_y) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
        let slope = t
            .iter()
            .zip(&y)
            .map(|(t, y)| (t - mean_t) * (y - mean_y))
            .sum::<f64>()
            / t.iter().map(|t| (t - mean_t).powi(2)).sum::<f64>();
        let intercept = mean_y - slope * mean_t;
        assert!((fit.parameters[0] - intercept).abs() < 1e-12);
        assert!((fit.parameters[1] - slope).abs() < 1e-12);
    }

    #[test]
    fn nan_outside_the_domain_is_stepped_around() {
        // r = sqrt(p) − 0.1 is NaN for p < 0, where the first Gauss–Newton step from 1 lands.
        let fit = levenberg_marquardt(
            |p, r| {
                r[0] = p[0].sqrt() - 0.1;
                r[1] = 0.0;
            },
            &[1.0],
            2,
            &LeastSquaresOptions::default(),
        )
        .unwrap();
        assert!((fit.parameters[0] - 0.01).abs() < 1e-12, "{fit:?}");
    }

    #[test]
    fn bad_problems_are_errors() {
        let options = LeastSquaresOptions::default();
        let too_few = levenberg_marquardt(|_, r| r.fill(0.0), &[1.0, 2.0], 1, &options);
        assert!(matches!(
            too_few,
            Err(AnalysisError::TooFewResiduals {
                residuals: 1,
                parameters: 2
            })
        ));
        let nan_start = levenberg_marquardt(|_, r| r.fill(f64::NAN), &[1.0], 2, &options);
        assert!(matches!(
            nan_start,
            Err(AnalysisError::NonFiniteResiduals { .. })
        ));
        let forgotten = levenberg_marquardt(|_, r| r[0] = 1.0, &[1.0], 2, &options);
        assert!(matches!(
            forgotten,
            Err(AnalysisError::NonFiniteResiduals { .. })
        ));
        let no_parameters = levenberg_marquardt(|_, r| r.fill(0.0), &[], 2, &options);
        assert!(matches!(
            no_parameters,
            Err(AnalysisError::EmptyInput { .. })
        ));
        let one_iteration = LeastSquaresOptions {
            max_iterations: 1,
            ..options
        };
        let slow = levenberg_marquardt(
            |p, r| {
                r[0] = 10.0 * (p[1] - p[0] * p[0]);
                r[1] = 1.0 - p[0];
            },
            &[-1.2, 1.0],
            2,
            &one_iteration,
        );
        assert!(matches!(
            slow,
            Err(AnalysisError::NoConvergence { iterations: 1 })
        ));
    }
}
