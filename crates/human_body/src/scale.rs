//! Scaling the sheet to another stature and body mass (the sheet's README, section 5).

use crate::sheet::{CapsuleAxis, CollisionShape, Joint, PointKind, Sheet};

/// Why a body could not be scaled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScaleError {
    /// The target stature is not a positive finite number.
    #[error("stature must be positive and finite, got {0} m")]
    Stature(f64),
    /// The target body mass is not a positive finite number.
    #[error("body mass must be positive and finite, got {0} kg")]
    Mass(f64),
}

/// The factors a scaling applies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaleFactors {
    /// Length factor `s = stature / sheet stature`: positions, lengths, shape sizes, optimal
    /// fibre and tendon slack lengths.
    pub length: f64,
    /// Mass factor `k = mass / sheet mass`: segment masses.
    pub mass: f64,
    /// Inertia factor `k s²`.
    pub inertia: f64,
    /// Force factor `k^(2/3)`: maximum isometric forces (area scaling at constant density).
    pub force: f64,
}

impl ScaleFactors {
    /// The factors that take `sheet` to `stature_m` and `mass_kg`.
    pub fn new(sheet: &Sheet, stature_m: f64, mass_kg: f64) -> Result<ScaleFactors, ScaleError> {
        if !(stature_m.is_finite() && stature_m > 0.0) {
            return Err(ScaleError::Stature(stature_m));
        }
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(ScaleError::Mass(mass_kg));
        }
        let length = stature_m / sheet.conventions.stature_as_assembled_m;
        let mass = mass_kg / sheet.conventions.body_mass_kg;
        Ok(ScaleFactors {
            length,
            mass,
            inertia: mass * length * length,
            force: mass.powf(2.0 / 3.0),
        })
    }
}

/// The sheet scaled uniformly to `stature_m` and `mass_kg`, following the sheet's rules: every
/// position, length and shape size and the optimal fibre and tendon slack lengths times
/// `s = stature / 1.711 m`; masses times `k = mass / 77 kg`; inertias times `k s²`; maximum
/// isometric forces times `k^(2/3)`. Angles, axes, pennation and the maximum contraction
/// velocity (in optimal lengths per second) are unchanged; the reference path lengths scale with
/// `s` because every point does. Scaling to the sheet's own stature and mass returns it unchanged.
pub fn scale(sheet: &Sheet, stature_m: f64, mass_kg: f64) -> Result<Sheet, ScaleError> {
    let f = ScaleFactors::new(sheet, stature_m, mass_kg)?;
    let s = f.length;
    let v = |p: [f64; 3]| [p[0] * s, p[1] * s, p[2] * s];
    let mut out = sheet.clone();
    out.conventions.stature_as_assembled_m = stature_m;
    out.conventions.body_mass_kg = mass_kg;
    for segment in &mut out.segments {
        segment.mass_kg *= f.mass;
        segment.com_m = v(segment.com_m);
        let i = &mut segment.inertia_about_com_kg_m2;
        for moment in [
            &mut i.ixx, &mut i.iyy, &mut i.izz, &mut i.ixy, &mut i.ixz, &mut i.iyz,
        ] {
            *moment *= f.inertia;
        }
        segment.length_m *= s;
        match &mut segment.joint {
            Joint::Free => {}
            Joint::Spherical(ball) => ball.origin_in_parent_m = v(ball.origin_in_parent_m),
            Joint::Revolute(hinge) => hinge.origin_in_parent_m = v(hinge.origin_in_parent_m),
        }
        match &mut segment.collision_shape {
            CollisionShape::Box {
                half_extents_m,
                center_m,
            } => {
                *half_extents_m = v(*half_extents_m);
                *center_m = v(*center_m);
            }
            CollisionShape::Sphere { radius_m, center_m } => {
                *radius_m *= s;
                *center_m = v(*center_m);
            }
            CollisionShape::Capsule { radius_m, axis } => {
                *radius_m *= s;
                match axis {
                    CapsuleAxis::AlongY {
                        half_height_m,
                        center_m,
                    } => {
                        *half_height_m *= s;
                        *center_m = v(*center_m);
                    }
                    CapsuleAxis::ToChildJoint => {}
                    CapsuleAxis::TowardsCentreOfMass { length_m } => *length_m *= s,
                }
            }
        }
    }
    for muscle in &mut out.muscles {
        muscle.max_isometric_force_n *= f.force;
        if let Some(unscaled) = &mut muscle.max_isometric_force_unscaled_n {
            *unscaled *= f.force;
        }
        muscle.optimal_fibre_length_m *= s;
        muscle.tendon_slack_length_m *= s;
        muscle.reference_pose_path_length_m *= s;
        for point in &mut muscle.points {
            point.position_m = v(point.position_m);
            if let PointKind::Moving(moving) = &mut point.kind {
                for table in &mut moving.tables {
                    for value in &mut table.position_m {
                        *value *= s;
                    }
                }
            }
        }
    }
    Ok(out)
}
