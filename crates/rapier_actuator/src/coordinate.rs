//! Joint coordinates that muscle path points depend on: a hinge angle or one angle of a ball
//! joint, and its rate, computed in `f64` from the motions of the joint's two bodies; and the
//! tables that place a moving path point against such a coordinate.
//!
//! The coordinate is read from the bodies, never from the joint solver, so it works the same
//! with impulse joints, multibody joints, or bodies that are not jointed at all.

use muscle::curves::{Beyond, interpolate};
use rapier3d::dynamics::RigidBodyHandle;
use rapier3d::math::glamx::glam::{DMat3, DQuat, DVec3};

use crate::error::ActuatorError;
use crate::motion::BodyMotion;

/// How a [`PathCoordinate`] reads the relative rotation `R` of the child joint frame in the
/// parent joint frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoordinateKind {
    /// The rotation angle about a unit axis given in the parent joint frame (the twist of
    /// `R` about the axis; for a hinge, its angle), rad.
    Hinge {
        /// The unit axis in the parent joint frame.
        axis: DVec3,
    },
    /// One angle of the body-fixed z-x-y decomposition `R = Rz(a)·Rx(b)·Ry(c)` of a ball
    /// joint's rotation (z first: flexion-extension for the sheet's ball joints), rad.
    BallZxy(ZxyAngle),
}

/// Which angle of the z-x-y decomposition a ball-joint coordinate is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZxyAngle {
    /// `a`, the first rotation, about z.
    Z,
    /// `b`, the second, about the once-rotated x.
    X,
    /// `c`, the third, about the twice-rotated y.
    Y,
}

/// A joint coordinate: the relative rotation of `child` (its joint frame) in `parent` (its
/// joint frame), read as a [`CoordinateKind`].
#[derive(Debug, Clone, PartialEq)]
pub struct PathCoordinate {
    /// The coordinate's name, for errors (e.g. `knee_angle_r`).
    pub name: String,
    /// The parent body.
    pub parent: RigidBodyHandle,
    /// The child body.
    pub child: RigidBodyHandle,
    /// Orientation of the joint frame in the parent body's frame.
    pub parent_frame: DQuat,
    /// Orientation of the joint frame in the child body's frame (equal to the parent's at
    /// coordinate 0).
    pub child_frame: DQuat,
    /// Which angle.
    pub kind: CoordinateKind,
}

impl PathCoordinate {
    /// The coordinate's value `q` (rad), its rate `dq/dt` (rad/s), and the world vector `g`
    /// with `dq/dt = g·(ω_child − ω_parent)`, for these motions of parent and child. A
    /// generalized force `Q` on the coordinate is the torque `Q·g` on the child and `−Q·g` on
    /// the parent (its power is `Q·dq/dt`).
    pub fn evaluate(&self, parent: &BodyMotion, child: &BodyMotion) -> CoordinateState {
        let parent_joint = parent.pose.rotation * self.parent_frame;
        let child_joint = child.pose.rotation * self.child_frame;
        let relative = parent_joint.conjugate() * child_joint;
        // Relative angular velocity in the parent joint frame.
        let omega = parent_joint.conjugate()
            * (child.angular_velocity_rad_per_s - parent.angular_velocity_rad_per_s);
        match self.kind {
            CoordinateKind::Hinge { axis } => CoordinateState {
                value_rad: twist_angle(relative, axis),
                rate_rad_per_s: omega.dot(axis),
                rate_covector: parent_joint * axis,
            },
            CoordinateKind::BallZxy(which) => {
                let (angles, rates) = zxy_angles_and_rates(relative, omega);
                let (i, covector) = {
                    // In the frame rotated by Rz(a): ȧ = w_z − tan(b)·w_y, ḃ = w_x,
                    // ċ = w_y / cos(b) (see `zxy_angles_and_rates`).
                    let cos_b = angles[1].cos();
                    let safe = |v: f64| if cos_b.abs() < 1e-12 { 0.0 } else { v };
                    match which {
                        ZxyAngle::Z => (0, DVec3::new(0.0, safe(-angles[1].tan()), 1.0)),
                        ZxyAngle::X => (1, DVec3::X),
                        ZxyAngle::Y => (2, DVec3::new(0.0, safe(1.0 / cos_b), 0.0)),
                    }
                };
                CoordinateState {
                    value_rad: angles[i],
                    rate_rad_per_s: rates[i],
                    rate_covector: parent_joint * (DQuat::from_rotation_z(angles[0]) * covector),
                }
            }
        }
    }
}

/// A [`PathCoordinate`] at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CoordinateState {
    /// The coordinate, rad.
    pub value_rad: f64,
    /// Its rate, rad/s.
    pub rate_rad_per_s: f64,
    /// The world vector `g` with `dq/dt = g·(ω_child − ω_parent)`.
    pub rate_covector: DVec3,
}

/// The angle of the twist of `rotation` about the unit `axis`, in (−π, π].
pub fn twist_angle(rotation: DQuat, axis: DVec3) -> f64 {
    let projection = DVec3::new(rotation.x, rotation.y, rotation.z).dot(axis);
    let angle = 2.0 * projection.atan2(rotation.w);
    // q and −q are the same rotation: bring the angle into (−π, π].
    if angle > std::f64::consts::PI {
        angle - std::f64::consts::TAU
    } else if angle <= -std::f64::consts::PI {
        angle + std::f64::consts::TAU
    } else {
        angle
    }
}

/// The z-x-y angles `[a, b, c]` of `R = Rz(a)·Rx(b)·Ry(c)` and their rates for the angular
/// velocity `omega` (in the frame `R` is expressed in). `b` lies in [−π/2, π/2]; at
/// `|b| = π/2` (gimbal lock) the rates of `a` and `c` are not defined and are returned as 0.
pub fn zxy_angles_and_rates(rotation: DQuat, omega: DVec3) -> ([f64; 3], [f64; 3]) {
    let m = DMat3::from_quat(rotation);
    // glam matrices are column-major: m.col(j)[i] is the element (i, j).
    let r01 = m.col(1).x;
    let r11 = m.col(1).y;
    let r21 = m.col(1).z;
    let r20 = m.col(0).z;
    let r22 = m.col(2).z;
    let a = (-r01).atan2(r11);
    let b = r21.clamp(-1.0, 1.0).asin();
    let c = (-r20).atan2(r22);
    // ω = ȧ·e_z + ḃ·Rz·e_x + ċ·Rz·Rx·e_y; in the frame rotated by Rz(a):
    let w = DQuat::from_rotation_z(a).conjugate() * omega;
    let cos_b = b.cos();
    let (a_rate, c_rate) = if cos_b.abs() < 1e-12 {
        (0.0, 0.0)
    } else {
        let c_rate = w.y / cos_b;
        (w.z - b.sin() * c_rate, c_rate)
    };
    ([a, b, c], [a_rate, w.x, c_rate])
}

/// One coordinate of a moving point tabulated against a joint coordinate: linear between the
/// samples, held at the end values beyond them.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateTable {
    coordinate_rad: Vec<f64>,
    value_m: Vec<f64>,
}

impl CoordinateTable {
    /// A table of `value_m` against strictly increasing, finite `coordinate_rad` (at least one
    /// sample). `muscle` names the muscle in errors.
    pub fn new(
        muscle: &str,
        coordinate_rad: Vec<f64>,
        value_m: Vec<f64>,
    ) -> Result<Self, ActuatorError> {
        let problem = if coordinate_rad.is_empty() || coordinate_rad.len() != value_m.len() {
            Some(format!(
                "{} coordinates and {} values (need as many, at least one)",
                coordinate_rad.len(),
                value_m.len()
            ))
        } else if let Some(i) = (0..coordinate_rad.len())
            .find(|&i| !coordinate_rad[i].is_finite() || !value_m[i].is_finite())
        {
            Some(format!("sample {i} is not finite"))
        } else {
            (1..coordinate_rad.len())
                .find(|&i| coordinate_rad[i] <= coordinate_rad[i - 1])
                .map(|i| {
                    format!(
                        "coordinates must increase strictly: {} after {}",
                        coordinate_rad[i],
                        coordinate_rad[i - 1]
                    )
                })
        };
        match problem {
            Some(problem) => Err(ActuatorError::BadTable {
                muscle: muscle.to_string(),
                problem,
            }),
            None => Ok(Self {
                coordinate_rad,
                value_m,
            }),
        }
    }

    /// The value at `q` and its slope with respect to `q`: linear between the entries, held
    /// (slope 0) beyond the table ([`muscle::curves::interpolate`] with [`Beyond::Hold`]).
    #[inline]
    pub fn value_and_slope(&self, q: f64) -> (f64, f64) {
        interpolate(&self.coordinate_rad, &self.value_m, q, Beyond::Hold)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zxy_angles_invert_the_composition() {
        let (a, b, c) = (0.7, -0.4, 1.1);
        let r = DQuat::from_rotation_z(a) * DQuat::from_rotation_x(b) * DQuat::from_rotation_y(c);
        let (angles, _) = zxy_angles_and_rates(r, DVec3::ZERO);
        for (got, want) in angles.iter().zip([a, b, c]) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn zxy_rates_match_a_finite_difference() {
        let angles = |t: f64| (0.3 + 0.5 * t, -0.2 + 0.8 * t, 0.6 - 1.3 * t);
        let rot = |t: f64| {
            let (a, b, c) = angles(t);
            DQuat::from_rotation_z(a) * DQuat::from_rotation_x(b) * DQuat::from_rotation_y(c)
        };
        // ω from the rotation's derivative: [ω]× = Ṙ Rᵀ, via a central difference.
        let h = 1e-6;
        let delta = rot(h) * rot(-h).conjugate();
        let (axis, angle) = delta.to_axis_angle();
        let omega = axis * angle / (2.0 * h);
        let (_, rates) = zxy_angles_and_rates(rot(0.0), omega);
        for (got, want) in rates.iter().zip([0.5, 0.8, -1.3]) {
            assert!((got - want).abs() < 1e-6, "{got} vs {want}");
        }
    }

    #[test]
    fn twist_angle_of_a_pure_rotation() {
        let axis = DVec3::new(0.2, 0.3, -0.9).normalize();
        for angle in [-3.0, -1.0, 0.0, 0.5, 3.1] {
            let q = DQuat::from_axis_angle(axis, angle);
            assert!((twist_angle(q, axis) - angle).abs() < 1e-12);
            assert!((twist_angle(-q, axis) - angle).abs() < 1e-12);
        }
    }

    #[test]
    fn tables_interpolate_and_hold() {
        let t = CoordinateTable::new("m", vec![-1.0, 0.0, 2.0], vec![1.0, 3.0, 2.0]).unwrap();
        assert_eq!(t.value_and_slope(-0.5), (2.0, 2.0));
        assert_eq!(t.value_and_slope(1.0), (2.5, -0.5));
        assert_eq!(t.value_and_slope(-5.0), (1.0, 0.0));
        assert_eq!(t.value_and_slope(5.0), (2.0, 0.0));
        assert!(CoordinateTable::new("m", vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
        assert!(CoordinateTable::new("m", vec![0.0], vec![]).is_err());
        assert!(CoordinateTable::new("m", vec![0.0, f64::NAN], vec![1.0, 2.0]).is_err());
    }
}
