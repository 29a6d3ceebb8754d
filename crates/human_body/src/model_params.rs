//! The distinct muscles of the body and the per-muscle card values of the three models
//! (`human_muscle_params.md` §1.3, §2.3, §3.3).
//!
//! Left and right muscles of the sheet have the same architecture, so each pair gets one
//! parameter file, named after the right-side muscle without its `_r` suffix
//! (`soleus_r` → `soleus`). A left muscle that differs from its right twin, or has none, is an
//! error, so that no muscle is silently given its twin's parameters.

use crate::sheet::{Muscle, Sheet};

/// Why the distinct muscles could not be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelParamsError {
    /// A right-side muscle's name does not end in `_r`.
    #[error("muscle {muscle}: a right-side muscle's name must end in `_r`")]
    Suffix {
        /// The muscle.
        muscle: String,
    },
    /// A left-side muscle has no right-side twin (`<name>_l` without `<name>_r`).
    #[error("muscle {muscle}: no right-side twin `{twin}` to share its parameter file")]
    Unpaired {
        /// The left muscle.
        muscle: String,
        /// The name its twin would have.
        twin: String,
    },
    /// A left-side muscle's architecture differs from its right twin's.
    #[error("muscle {left}: {field} is {left_value}, but {right} has {right_value}")]
    Asymmetric {
        /// The left muscle.
        left: String,
        /// The right muscle.
        right: String,
        /// The sheet field that differs.
        field: &'static str,
        /// The left value.
        left_value: f64,
        /// The right value.
        right_value: f64,
    },
}

/// One distinct muscle: the architecture its parameter file is computed from.
#[derive(Debug, Clone, PartialEq)]
pub struct HumanMuscle {
    /// The file stem: the right-side name without `_r`, e.g. `soleus`.
    pub name: String,
    /// The sheet's muscles this file stands for: the right one, then its left twin if any.
    pub sheet_names: Vec<String>,
    /// Functional group, e.g. `ankle_plantarflexor`.
    pub group: String,
    /// Maximum isometric force `Fmax` (N).
    pub max_isometric_force_n: f64,
    /// Optimal fibre length `l_opt` (m).
    pub optimal_fibre_length_m: f64,
    /// Tendon slack length `l_ts` (m).
    pub tendon_slack_length_m: f64,
    /// Pennation at optimal fibre length `α` (rad).
    pub pennation_angle_at_optimal_rad: f64,
    /// Path length with every joint angle 0 (m): the initial path length of the files.
    pub reference_pose_path_length_m: f64,
}

impl HumanMuscle {
    fn from_sheet(muscle: &Muscle) -> Result<HumanMuscle, ModelParamsError> {
        let name = muscle
            .name
            .strip_suffix("_r")
            .ok_or_else(|| ModelParamsError::Suffix {
                muscle: muscle.name.clone(),
            })?;
        Ok(HumanMuscle {
            name: name.to_string(),
            sheet_names: vec![muscle.name.clone()],
            group: muscle.group.clone(),
            max_isometric_force_n: muscle.max_isometric_force_n,
            optimal_fibre_length_m: muscle.optimal_fibre_length_m,
            tendon_slack_length_m: muscle.tendon_slack_length_m,
            pennation_angle_at_optimal_rad: muscle.pennation_angle_at_optimal_rad,
            reference_pose_path_length_m: muscle.reference_pose_path_length_m,
        })
    }

    /// `Fmax·cos α` (N): the force along the tendon, EHTM's `Fmax` and MAT_156's PIS.
    pub fn force_along_tendon_n(&self) -> f64 {
        self.max_isometric_force_n * self.pennation_angle_at_optimal_rad.cos()
    }

    /// `l_opt·cos α` (m): the optimal fibre length along the tendon, EHTM's `lCEopt` and
    /// MAT_156's `l_ref`.
    pub fn optimal_length_along_tendon_m(&self) -> f64 {
        self.optimal_fibre_length_m * self.pennation_angle_at_optimal_rad.cos()
    }

    /// `α` in degrees: VEXAT's `alphaOptD`.
    pub fn pennation_angle_deg(&self) -> f64 {
        self.pennation_angle_at_optimal_rad.to_degrees()
    }

    /// MAT_156's stretch at the path length `path_length_m`, with the tendon rigid at `l_ts`:
    /// `λ = (L − l_ts)/(l_opt·cos α)` (§3.3).
    pub fn mat156_stretch(&self, path_length_m: f64) -> f64 {
        (path_length_m - self.tendon_slack_length_m) / self.optimal_length_along_tendon_m()
    }
}

/// The distinct muscles of `sheet`: one per right-side muscle, in sheet order, each with its
/// left twin checked to have the same architecture.
pub fn distinct_muscles(sheet: &Sheet) -> Result<Vec<HumanMuscle>, ModelParamsError> {
    let mut muscles: Vec<HumanMuscle> = Vec::new();
    for muscle in sheet.muscles.iter().filter(|m| m.side == "r") {
        muscles.push(HumanMuscle::from_sheet(muscle)?);
    }
    for left in sheet.muscles.iter().filter(|m| m.side != "r") {
        let stem = left.name.strip_suffix("_l").unwrap_or(&left.name);
        let twin = format!("{stem}_r");
        let Some(right) = sheet.muscle(&twin) else {
            return Err(ModelParamsError::Unpaired {
                muscle: left.name.clone(),
                twin,
            });
        };
        let fields = [
            (
                "max_isometric_force_N",
                left.max_isometric_force_n,
                right.max_isometric_force_n,
            ),
            (
                "optimal_fiber_length_m",
                left.optimal_fibre_length_m,
                right.optimal_fibre_length_m,
            ),
            (
                "tendon_slack_length_m",
                left.tendon_slack_length_m,
                right.tendon_slack_length_m,
            ),
            (
                "pennation_angle_at_optimal_rad",
                left.pennation_angle_at_optimal_rad,
                right.pennation_angle_at_optimal_rad,
            ),
            (
                "reference_pose_path_length_m",
                left.reference_pose_path_length_m,
                right.reference_pose_path_length_m,
            ),
        ];
        for (field, left_value, right_value) in fields {
            if left_value != right_value {
                return Err(ModelParamsError::Asymmetric {
                    left: left.name.clone(),
                    right: right.name.clone(),
                    field,
                    left_value,
                    right_value,
                });
            }
        }
        if let Some(entry) = muscles.iter_mut().find(|m| m.sheet_names[0] == twin) {
            entry.sheet_names.push(left.name.clone());
        }
    }
    Ok(muscles)
}
