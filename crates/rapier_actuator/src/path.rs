//! The geometry of a muscle path: attachment points on rigid bodies, the path's length and
//! lengthening velocity, and the segment directions along which its tension acts.
//!
//! The path knows geometry, never physiology; everything here is computed in `f64` from the
//! bodies' poses and velocities.

use rapier3d::dynamics::{RigidBodyHandle, RigidBodySet};
use rapier3d::math::glamx::glam::DVec3;

use crate::convert::{PoseF64, pose_to_f64, vector_to_f64};
use crate::error::ActuatorError;

/// Segments shorter than this are taken as zero-length, m: their direction would be dominated
/// by the `f32` rounding of the poses (about 1e-8 m near 0.1 m).
pub const MIN_SEGMENT_LENGTH_M: f64 = 1e-6;

/// A point fixed in a rigid body's frame: an origin, via point or insertion of a muscle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// The body the point moves with.
    pub body: RigidBodyHandle,
    /// The point in the body's frame (not its centre of mass frame), m.
    pub local_m: DVec3,
}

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

/// The path's state at one instant, computed by [`MusclePath::evaluate`]; buffers are reused
/// between evaluations.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PathKinematics {
    /// World positions of the path points, m.
    pub points_m: Vec<DVec3>,
    /// Unit vector of each segment, from point `k` towards point `k + 1`.
    pub directions: Vec<DVec3>,
    /// Length of each segment, m.
    pub segment_lengths_m: Vec<f64>,
    /// Path length, the sum of the segment lengths, m.
    pub length_m: f64,
    /// Lengthening velocity of the path, m/s: `Σ (v_{k+1} − v_k)·u_k`, the exact time
    /// derivative of the length for points fixed in their bodies.
    pub velocity_m_per_s: f64,
}

/// An ordered list of attachment points: origin, any number of via points, insertion.
#[derive(Debug, Clone, PartialEq)]
pub struct MusclePath {
    points: Vec<PathPoint>,
}

impl MusclePath {
    /// A path through `points`, checked against the bodies: at least two points, every body in
    /// `bodies`, finite coordinates, and no zero-length segment at the current poses.
    /// `muscle` names the muscle in errors.
    pub fn new(
        muscle: &str,
        points: Vec<PathPoint>,
        bodies: &RigidBodySet,
    ) -> Result<Self, ActuatorError> {
        if points.len() < 2 {
            return Err(ActuatorError::TooFewPoints {
                muscle: muscle.to_string(),
                found: points.len(),
            });
        }
        for (i, p) in points.iter().enumerate() {
            if !p.local_m.is_finite() {
                return Err(ActuatorError::NonFinitePoint {
                    muscle: muscle.to_string(),
                    point: i,
                });
            }
        }
        let path = Self { points };
        let mut kinematics = PathKinematics::default();
        path.evaluate(muscle, 0.0, &mut kinematics, |h| {
            bodies.get(h).map(BodyMotion::of_rapier_body)
        })?;
        Ok(path)
    }

    /// The attachment points.
    pub fn points(&self) -> &[PathPoint] {
        &self.points
    }

    /// Computes the world points, segment directions, length and lengthening velocity from
    /// the motion of each body (`motion` returns `None` for a body that does not exist).
    /// `time_s` and `muscle` only label errors. Allocates only on the first call with `out`.
    pub fn evaluate(
        &self,
        muscle: &str,
        time_s: f64,
        out: &mut PathKinematics,
        mut motion: impl FnMut(RigidBodyHandle) -> Option<BodyMotion>,
    ) -> Result<(), ActuatorError> {
        let n = self.points.len();
        out.points_m.resize(n, DVec3::ZERO);
        out.directions.resize(n - 1, DVec3::ZERO);
        out.segment_lengths_m.resize(n - 1, 0.0);
        let mut velocities = [DVec3::ZERO; 2];
        out.length_m = 0.0;
        out.velocity_m_per_s = 0.0;
        for (i, point) in self.points.iter().enumerate() {
            let m = motion(point.body).ok_or_else(|| ActuatorError::MissingBody {
                muscle: muscle.to_string(),
                point: i,
                body: point.body,
            })?;
            let world = m.pose.transform_point(point.local_m);
            out.points_m[i] = world;
            velocities[i % 2] = m.velocity_at(world);
            if i > 0 {
                let delta = world - out.points_m[i - 1];
                let length = delta.length();
                if length.is_nan() || length < MIN_SEGMENT_LENGTH_M {
                    return Err(ActuatorError::ZeroLengthSegment {
                        muscle: muscle.to_string(),
                        segment: i - 1,
                        time_s,
                    });
                }
                let direction = delta / length;
                out.directions[i - 1] = direction;
                out.segment_lengths_m[i - 1] = length;
                out.length_m += length;
                out.velocity_m_per_s +=
                    (velocities[i % 2] - velocities[(i - 1) % 2]).dot(direction);
            }
        }
        Ok(())
    }
}
