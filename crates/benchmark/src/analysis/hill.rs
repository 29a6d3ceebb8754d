//! The Hill force-velocity hyperbola of protocol section 2.6 and its least-squares fit, used
//! to find the maximum shortening velocity of a force-velocity curve (the model's sub-maximal
//! curve, Joyce & Rack's 4 and 35 impulses/s curves).
//!
//! The hyperbola passes through `(0, f_iso)` and `(v_max, 0)` and is parameterised by
//! `p = f(v_max/2) / f_iso` and `v_max`; velocities are shortening-negative, so `v_max < 0`.
//! Forces and velocities are in whatever units the caller's points use (kg and mm/s for
//! Joyce & Rack, `f_o` and `v_max` for the models); the curve keeps them.

use super::error::AnalysisError;
use super::least_squares::{LeastSquaresOptions, levenberg_marquardt};

/// A Hill hyperbola through `(0, f_iso)` and `(v_max, 0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillCurve {
    /// `f_iso`: the force at zero velocity.
    pub isometric_force: f64,
    /// `p = f(v_max/2) / f_iso`: the force at half the maximum shortening velocity, as a
    /// fraction of the isometric force (the curvature; `p < 1/2` is the usual concave curve,
    /// `p = 1/2` the straight line, where the hyperbola is undefined).
    pub half_velocity_force_ratio: f64,
    /// `v_max`: the velocity at which the force falls to zero (negative: shortening).
    pub max_shortening_velocity: f64,
}

impl HillCurve {
    /// The force at `velocity`: `f(v) = (f_iso b − a v) / (b + v)` with, for `w = v_max/2`,
    /// `a = −p f_iso w f_iso / (v_max p f_iso − f_iso v_max + f_iso w)` and `b = a v_max / f_iso`
    /// (section 2.6). Not finite at `p = 1/2` or at the asymptote `v = −b`.
    ///
    /// ```
    /// use benchmark::analysis::hill::HillCurve;
    /// let curve = HillCurve {
    ///     isometric_force: 2.0,
    ///     half_velocity_force_ratio: 0.2,
    ///     max_shortening_velocity: -100.0,
    /// };
    /// assert_eq!(curve.force(0.0), 2.0);
    /// assert!(curve.force(-100.0).abs() < 1e-12);
    /// assert!((curve.force(-50.0) - 0.2 * 2.0).abs() < 1e-12);
    /// ```
    pub fn force(&self, velocity: f64) -> f64 {
        let f_iso = self.isometric_force;
        let p = self.half_velocity_force_ratio;
        let v_max = self.max_shortening_velocity;
        let w = v_max / 2.0;
        let a = -p * f_iso * w * f_iso / (v_max * p * f_iso - f_iso * v_max + f_iso * w);
        let b = a * v_max / f_iso;
        (f_iso * b - a * velocity) / (b + velocity)
    }
}

/// A Hill hyperbola fitted by [`fit_hill`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillFit {
    /// The fitted curve (its isometric force is the one given, not fitted).
    pub curve: HillCurve,
    /// The root-mean-square of the force residuals at the points, in force units.
    pub rms_force_error: f64,
}

/// Fits `p` and `v_max` of a Hill hyperbola with a fixed isometric force to force-velocity
/// `points` `(v, f)` by unconstrained least squares on the force residuals `f(v_i) − f_i`
/// (section 2.6).
///
/// `initial` gives the isometric force `f_iso` (kept) and the initial guesses of `p` and `v_max`;
/// the minimiser works on the parameters divided by the magnitudes of their initial guesses
/// (section 2.6) and is run to its default tight tolerances.
///
/// # Errors
/// [`AnalysisError::TooShort`] for fewer than two points, [`AnalysisError::NonFiniteInput`] for a
/// point that is not finite, [`AnalysisError::InvalidParameter`] when `f_iso` or an initial guess
/// is zero or not finite, and the minimiser's errors.
pub fn fit_hill(points: &[(f64, f64)], initial: &HillCurve) -> Result<HillFit, AnalysisError> {
    if points.len() < 2 {
        return Err(AnalysisError::TooShort {
            name: "force-velocity points",
            length: points.len(),
            required: 2,
        });
    }
    if points
        .iter()
        .any(|(v, f)| !(v.is_finite() && f.is_finite()))
    {
        return Err(AnalysisError::NonFiniteInput {
            name: "force-velocity points",
        });
    }
    for (name, value) in [
        ("isometric force", initial.isometric_force),
        (
            "initial half-velocity force ratio",
            initial.half_velocity_force_ratio,
        ),
        (
            "initial maximum shortening velocity",
            initial.max_shortening_velocity,
        ),
    ] {
        if !value.is_finite() || value == 0.0 {
            return Err(AnalysisError::InvalidParameter {
                name,
                value,
                reason: "must be finite and not zero",
            });
        }
    }

    let ratio_scale = initial.half_velocity_force_ratio.abs();
    let velocity_scale = initial.max_shortening_velocity.abs();
    let curve_at = |scaled: &[f64]| HillCurve {
        isometric_force: initial.isometric_force,
        half_velocity_force_ratio: scaled[0] * ratio_scale,
        max_shortening_velocity: scaled[1] * velocity_scale,
    };
    let fit = levenberg_marquardt(
        |scaled, residuals| {
            let curve = curve_at(scaled);
            for (residual, (velocity, force)) in residuals.iter_mut().zip(points) {
                *residual = curve.force(*velocity) - force;
            }
        },
        &[
            initial.half_velocity_force_ratio / ratio_scale,
            initial.max_shortening_velocity / velocity_scale,
        ],
        points.len(),
        &LeastSquaresOptions::default(),
    )?;
    Ok(HillFit {
        curve: curve_at(&fit.parameters),
        rms_force_error: (fit.sum_of_squares / points.len() as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_formula_is_the_rectangular_hyperbola_of_hill() {
        // (f + a)(v + b) = (f_iso + a) b for every v.
        let curve = HillCurve {
            isometric_force: 3.0,
            half_velocity_force_ratio: 0.15,
            max_shortening_velocity: -7.0,
        };
        let a = curve.half_velocity_force_ratio * curve.isometric_force
            / (1.0 - 2.0 * curve.half_velocity_force_ratio);
        let b = a * curve.max_shortening_velocity / curve.isometric_force;
        for v in [-6.0, -3.0, -1.0, 0.0, 2.0] {
            let product = (curve.force(v) + a) * (v + b);
            assert!((product - (curve.isometric_force + a) * b).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_inputs_are_errors() {
        let initial = HillCurve {
            isometric_force: 1.0,
            half_velocity_force_ratio: 0.2,
            max_shortening_velocity: -1.0,
        };
        assert!(matches!(
            fit_hill(&[(-0.5, 0.2)], &initial),
            Err(AnalysisError::TooShort { .. })
        ));
        assert!(matches!(
            fit_hill(&[(-0.5, 0.2), (f64::NAN, 0.1)], &initial),
            Err(AnalysisError::NonFiniteInput { .. })
        ));
        let zero_guess = HillCurve {
            max_shortening_velocity: 0.0,
            ..initial
        };
        assert!(matches!(
            fit_hill(&[(-0.5, 0.2), (-0.7, 0.1)], &zero_guess),
            Err(AnalysisError::InvalidParameter { .. })
        ));
    }
}
