//! The motion of one rigid body in `f64`, as paths and joint coordinates read it.

use rapier3d::math::glamx::glam::DVec3;

use crate::convert::{PoseF64, pose_to_f64, vector_to_f64};

/// Pose and velocity of one body, in `f64`, as the path uses them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// The body's pose.
    pub pose: PoseF64,
    /// A world point whose velocity is `reference_velocity_m_per_s` (Rapier: the centre of
    /// mass), m.
    pub reference_point_m: DVec3,
    /// Velocity of `reference_point_m`, m/s.
    pub reference_velocity_m_per_s: DVec3,
    /// Angular velocity, rad/s.
    pub angular_velocity_rad_per_s: DVec3,
}

impl BodyMotion {
    /// The motion of a Rapier body, widened to `f64`.
    pub fn of_rapier_body(body: &rapier3d::dynamics::RigidBody) -> Self {
        Self {
            pose: pose_to_f64(body.position()),
            reference_point_m: vector_to_f64(body.center_of_mass()),
            reference_velocity_m_per_s: vector_to_f64(body.linvel()),
            angular_velocity_rad_per_s: vector_to_f64(body.angvel()),
        }
    }

    /// A motion given exactly in `f64`, e.g. by a kinematic driver: the pose, the velocity of
    /// the body frame's origin and the angular velocity.
    pub fn exact(
        pose: PoseF64,
        origin_velocity_m_per_s: DVec3,
        angular_velocity_rad_per_s: DVec3,
    ) -> Self {
        Self {
            pose,
            reference_point_m: pose.translation_m,
            reference_velocity_m_per_s: origin_velocity_m_per_s,
            angular_velocity_rad_per_s,
        }
    }

    /// Velocity of the world point `point_m` moving with the body, m/s.
    #[inline]
    pub fn velocity_at(&self, point_m: DVec3) -> DVec3 {
        self.reference_velocity_m_per_s
            + self
                .angular_velocity_rad_per_s
                .cross(point_m - self.reference_point_m)
    }
}
