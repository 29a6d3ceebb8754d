//! MAT_156 parameters: the `[mat156]` table of a parameter file (`ehtm_mat156.md` §A.1, §A.7).

use std::path::Path;

use super::activation::ActivationFilterParams;
use crate::curves::LinearCurve;
use crate::error::ParamError;
use crate::params::{Bounds, ParameterFile};

/// Every value of a MAT_156 card as the benchmark uses it, plus the benchmark's initial path
/// length. The truss section area is 1 m², so stresses are forces in N.
///
/// | field | card | meaning |
/// |---|---|---|
/// | `optimal_length_along_tendon_m` | `L(0)/SNO` = lceOptAT | reference length `l_ref`: λ = L/l_ref, ε̇ = (dL/dt)/l_ref (§A.2) |
/// | `peak_isometric_force_n` | PIS × A | force of the value 1 of the dimensionless curves |
/// | `maximum_strain_rate_per_s` | SRM | strain rate of ε̇* = −1 (vceMax in lceOptAT/s) |
/// | `strain_rate_scale_factor` | SFR | constant scale on SRM (1.0) |
/// | `damping_n_s` | DMP × A | linear damping on ε̇ (0 in the benchmark) |
/// | `rigid_tendon_length_m` | (truss offset) | rigid tendon in series: λ = (L − l_rt)/l_ref (0 in the benchmark) |
/// | `active_force_length` | SVS | active multiplier vs λ |
/// | `passive_force_length` | SSP | passive multiplier vs λ |
/// | `force_velocity` | SVR | active multiplier vs ε̇* |
/// | `activation_filter` | ALM | the two-stage filter of §A.5 |
///
/// Typical ranges for the cat soleus: l_ref 0.0476–0.0486 m, PIS 21–40 N, SRM 2.7–2.8 1/s.
#[derive(Debug, Clone, PartialEq)]
pub struct Mat156Params {
    /// Where the values come from.
    pub source: String,
    /// `l_ref` = lceOptAT, m: the CE optimal length projected on the line of action.
    pub optimal_length_along_tendon_m: f64,
    /// PIS × A, N: the force the dimensionless curves are scaled by (fceOptAT).
    pub peak_isometric_force_n: f64,
    /// SRM, 1/s: the strain rate that the force-velocity abscissa −1 stands for.
    pub maximum_strain_rate_per_s: f64,
    /// SFR: scale factor on SRM (a constant; 1.0 in the benchmark).
    pub strain_rate_scale_factor: f64,
    /// DMP × A, N·s: damping force per unit strain rate (0 in the benchmark).
    pub damping_n_s: f64,
    /// Length of a rigid tendon in series with the truss, m: the fibre length along the
    /// tendon is the path length minus this (0 in the benchmark, whose MAT_156 decks zeroed
    /// the tendon; the tendon slack length for human muscles, `human_muscle_params.md` §3.3).
    pub rigid_tendon_length_m: f64,
    /// Initial path length of the benchmark trials with this variant, m (rigid-tendon value).
    pub initial_path_length_m: f64,
    /// Time step of the benchmark decks, s (1e-4).
    pub reference_time_step_s: f64,
    /// The activation filter's time constants (ALM).
    pub activation_filter: ActivationFilterParams,
    /// SVS(λ): active force-length multiplier.
    pub active_force_length: LinearCurve,
    /// SSP(λ): passive force-length multiplier.
    pub passive_force_length: LinearCurve,
    /// SVR(ε̇*): force-velocity multiplier.
    pub force_velocity: LinearCurve,
}

impl Mat156Params {
    /// Reads the `[mat156]` table of the parameter file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ParamError> {
        Self::from_file(&ParameterFile::load(path)?)
    }

    /// Reads the `[mat156]` table of a parsed parameter file.
    pub fn from_file(file: &ParameterFile) -> Result<Self, ParamError> {
        let mut t = file.model_table("mat156")?;
        let source = t.string("source")?.to_string();
        let optimal_length_along_tendon_m =
            t.number("optimal_length_along_tendon_m", Bounds::LENGTH_M)?;
        let peak_isometric_force_n = t.number("peak_isometric_force_n", Bounds::FORCE_N)?;
        let maximum_strain_rate_per_s = t.number("maximum_strain_rate_per_s", Bounds::Positive)?;
        let strain_rate_scale_factor = t.number("strain_rate_scale_factor", Bounds::Positive)?;
        let damping_n_s = t.number("damping_n_s", Bounds::NonNegative)?;
        let rigid_tendon_length_m = t.number("rigid_tendon_length_m", Bounds::NonNegative)?;
        let initial_path_length_m = t.number("initial_path_length_m", Bounds::LENGTH_M)?;
        let reference_time_step_s =
            t.number("reference_time_step_s", Bounds::Within(1e-9, 1e-2))?;
        let mut filter = t.table("activation_filter")?;
        let activation_filter = ActivationFilterParams {
            excitation_time_constant_s: filter
                .number("excitation_time_constant_s", Bounds::TIME_CONSTANT_S)?,
            activation_rise_time_constant_s: filter
                .number("activation_rise_time_constant_s", Bounds::TIME_CONSTANT_S)?,
            activation_fall_time_constant_s: filter
                .number("activation_fall_time_constant_s", Bounds::TIME_CONSTANT_S)?,
        };
        filter.finish()?;
        if rigid_tendon_length_m >= initial_path_length_m {
            return Err(t.out_of_range(
                "rigid_tendon_length_m",
                rigid_tendon_length_m,
                format!(
                    "lengths below initial_path_length_m = {initial_path_length_m} m \
                     (the fibre is the path minus the rigid tendon)"
                ),
            ));
        }
        // Force multipliers are never negative; the passive force and the force-velocity
        // multiplier grow with stretch and strain rate (§A.4).
        let active_force_length = t.linear_curve(
            "active_force_length",
            "stretch_ratio",
            "multiplier",
            Bounds::NonNegative,
        )?;
        let passive_force_length = t.linear_curve(
            "passive_force_length",
            "stretch_ratio",
            "multiplier",
            Bounds::NonNegative,
        )?;
        t.require_non_decreasing(
            "passive_force_length",
            "multiplier",
            passive_force_length.y(),
        )?;
        let force_velocity = t.linear_curve(
            "force_velocity",
            "normalized_strain_rate",
            "multiplier",
            Bounds::NonNegative,
        )?;
        t.require_non_decreasing("force_velocity", "multiplier", force_velocity.y())?;
        t.finish()?;
        Ok(Self {
            source,
            optimal_length_along_tendon_m,
            peak_isometric_force_n,
            maximum_strain_rate_per_s,
            strain_rate_scale_factor,
            damping_n_s,
            rigid_tendon_length_m,
            initial_path_length_m,
            reference_time_step_s,
            activation_filter,
            active_force_length,
            passive_force_length,
            force_velocity,
        })
    }

    /// The same parameters with the three curves resampled at `points` evenly spaced
    /// abscissae, as LS-DYNA may do with the curves of a built-in material (`ehtm_mat156.md`
    /// §A.4, open question; LS-DYNA's default is 100). The default, and the reference, is to
    /// evaluate the curves on their original points.
    pub fn with_resampled_curves(mut self, points: usize) -> Self {
        self.active_force_length = self.active_force_length.resampled(points);
        self.passive_force_length = self.passive_force_length.resampled(points);
        self.force_velocity = self.force_velocity.resampled(points);
        self
    }
}
