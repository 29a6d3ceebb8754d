//! The geometry of a muscle path: attachment points on rigid bodies, the path's length and
//! lengthening velocity, and the segment directions along which its tension acts.
//!
//! A [`PathPoint`] is fixed in its body, *conditional* (on the path only while a joint
//! coordinate lies in a range, as OpenSim's conditional path points) or *moving* (its position
//! in its body tabulated against one or more joint coordinates, as OpenSim's moving path
//! points; the quadriceps insertion on the shank follows the knee angle); see [`PointKind`].
//! The coordinates are [`PathCoordinate`]s, read from the bodies' motions. Moment arms of a
//! path about the joints of a tree are in [`crate::moment_arm`].
//!
//! The path knows geometry, never physiology; everything here is computed in `f64` from the
//! bodies' poses and velocities.

use rapier3d::dynamics::{RigidBodyHandle, RigidBodySet};
use rapier3d::math::glamx::glam::DVec3;

use crate::coordinate::{CoordinateState, CoordinateTable, PathCoordinate};
use crate::error::ActuatorError;
pub use crate::motion::BodyMotion;

/// Segments shorter than this are taken as zero-length, m: their direction would be dominated
/// by the `f32` rounding of the poses (about 1e-8 m near 0.1 m).
pub const MIN_SEGMENT_LENGTH_M: f64 = 1e-6;

/// An attachment point of a path (origin, via point or insertion): its body and how it sits
/// in that body.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoint {
    /// The body the point moves with.
    pub body: RigidBodyHandle,
    /// Fixed, conditional or moving.
    pub kind: PointKind,
}

impl PathPoint {
    /// A point fixed in `body` at `local_m` (in the body's frame, not its centre of mass
    /// frame), m.
    pub fn fixed(body: RigidBodyHandle, local_m: DVec3) -> Self {
        Self {
            body,
            kind: PointKind::Fixed { local_m },
        }
    }
}

/// Where a path point sits in its body, and when it is on the path. Coordinates are indices
/// into the path's [`MusclePath::coordinates`].
#[derive(Debug, Clone, PartialEq)]
pub enum PointKind {
    /// Fixed in the body at `local_m`.
    Fixed {
        /// The point in the body's frame, m.
        local_m: DVec3,
    },
    /// Fixed in the body at `local_m`, on the path only while coordinate `coordinate` lies in
    /// `range_rad` (bounds included), as OpenSim's conditional path points.
    Conditional {
        /// The point in the body's frame, m.
        local_m: DVec3,
        /// Index of the coordinate in the path's list.
        coordinate: usize,
        /// Lower and upper bound, rad.
        range_rad: [f64; 2],
    },
    /// Moving in the body with one or more coordinates, as OpenSim's moving path points:
    /// `p = offset_m + Σ_k (x_k(q_k), y_k(q_k), z_k(q_k))`, a sum of one [`MovingTerm`] per
    /// coordinate (a point that follows one coordinate has a zero offset and one term; a
    /// point that follows three neck rotations has three terms).
    Moving {
        /// The constant part of the position in the body's frame, m.
        offset_m: DVec3,
        /// The tabulated displacements, one per coordinate.
        terms: Vec<MovingTerm>,
    },
}

/// One coordinate's share of a moving point's position: its x, y and z displacements in the
/// body's frame, each tabulated against the coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingTerm {
    /// Index of the coordinate in the path's list.
    pub coordinate: usize,
    /// The x, y and z tables, m.
    pub tables: Box<[CoordinateTable; 3]>,
}

/// The path's state at one instant, computed by [`MusclePath::evaluate`]; buffers are reused
/// between evaluations. Only the points on the path at that instant are listed (a conditional
/// point out of its range is left out).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PathKinematics {
    /// World positions of the points on the path, m.
    pub points_m: Vec<DVec3>,
    /// The body of each point on the path.
    pub bodies: Vec<RigidBodyHandle>,
    /// Each of the path's coordinates: value, rate and rate covector.
    pub coordinates: Vec<CoordinateState>,
    /// For each coordinate, the part of `∂L/∂q` (m/rad) that comes from moving points moving
    /// in their bodies: `Σ_j (R_j·dp_j/dq)·(u_{j−1} − u_j)` over the moving points `j` on the
    /// path (`u` the unit segment vectors, 0 beyond the ends). Applying the point forces alone
    /// misses this part of the muscle's work; the set applies `−T·∂L/∂q` of it as a
    /// generalized force on the coordinate, so the muscle's power is exactly `−T·dL/dt`.
    pub coordinate_length_gradients_m_per_rad: Vec<f64>,
    /// The moving points' terms on the path: (index among the points on the path, coordinate
    /// index, `R·∂p/∂q` in the world, m/rad), one entry per [`MovingTerm`].
    pub moving_point_slopes: Vec<(usize, usize, DVec3)>,
    /// Unit vector of each segment, from point `k` towards point `k + 1`.
    pub directions: Vec<DVec3>,
    /// Length of each segment, m.
    pub segment_lengths_m: Vec<f64>,
    /// Path length, the sum of the segment lengths, m.
    pub length_m: f64,
    /// Lengthening velocity of the path, m/s: `Σ (v_{k+1} − v_k)·u_k`, the exact time
    /// derivative of the length while the set of points on the path does not change; a
    /// moving point's velocity includes its motion in its body, `R·(dp/dq)·dq/dt`.
    pub velocity_m_per_s: f64,
}

impl PathKinematics {
    /// The force a unit tension exerts at point `j` of those on the path: `u_j − u_{j−1}`
    /// (`u` the unit segment vectors, 0 beyond the ends), pulling the point along its
    /// segments. Moving a point by `δp` changes the path length by `−δp·(u_j − u_{j−1})`.
    #[inline]
    pub fn unit_point_force(&self, j: usize) -> DVec3 {
        let after = self.directions.get(j).copied().unwrap_or(DVec3::ZERO);
        let before = match j {
            0 => DVec3::ZERO,
            _ => self.directions.get(j - 1).copied().unwrap_or(DVec3::ZERO),
        };
        after - before
    }

    /// Calls `apply(body, force_n, point_m)` for the point forces of a tension `tension_n`
    /// along the path: on each segment between two bodies, a pull along the segment on each
    /// end towards the other (segments within one body cancel and are skipped). The work of
    /// moving points in their bodies is not included (see
    /// [`Self::coordinate_length_gradients_m_per_rad`]).
    pub fn for_each_point_force(
        &self,
        tension_n: f64,
        mut apply: impl FnMut(RigidBodyHandle, DVec3, DVec3),
    ) {
        for s in 0..self.directions.len() {
            let (a, b) = (self.bodies[s], self.bodies[s + 1]);
            if a == b {
                continue;
            }
            let force = self.directions[s] * tension_n;
            apply(a, force, self.points_m[s]);
            apply(b, -force, self.points_m[s + 1]);
        }
    }
}

/// An ordered list of attachment points: origin, any number of via points, insertion, each
/// fixed, conditional or moving (see [`PointKind`]), and the joint coordinates the conditional
/// and moving points depend on.
#[derive(Debug, Clone, PartialEq)]
pub struct MusclePath {
    points: Vec<PathPoint>,
    coordinates: Vec<PathCoordinate>,
}

impl MusclePath {
    /// A path through `points` without coordinates (so fixed points only), checked as
    /// [`MusclePath::with_coordinates`] does. `muscle` names the muscle in errors.
    pub fn new(
        muscle: &str,
        points: Vec<PathPoint>,
        bodies: &RigidBodySet,
    ) -> Result<Self, ActuatorError> {
        Self::with_coordinates(muscle, points, Vec::new(), bodies)
    }

    /// A path through `points` whose conditional and moving points depend on the joint
    /// `coordinates`, checked against the bodies: at least two points, every body in `bodies`,
    /// finite positions, every point's coordinates in the list, the first and last points not
    /// conditional, ranges ordered, and no zero-length segment at the current poses. `muscle`
    /// names the muscle in errors.
    pub fn with_coordinates(
        muscle: &str,
        points: Vec<PathPoint>,
        coordinates: Vec<PathCoordinate>,
        bodies: &RigidBodySet,
    ) -> Result<Self, ActuatorError> {
        let bad_point = |point: usize, problem: String| ActuatorError::BadPointRule {
            muscle: muscle.to_string(),
            point,
            problem,
        };
        if points.len() < 2 {
            return Err(ActuatorError::TooFewPoints {
                muscle: muscle.to_string(),
                found: points.len(),
            });
        }
        let known = |point: usize, coordinate: usize| {
            if coordinate < coordinates.len() {
                Ok(())
            } else {
                Err(bad_point(
                    point,
                    format!(
                        "coordinate {coordinate}, but the path has {}",
                        coordinates.len()
                    ),
                ))
            }
        };
        for (i, p) in points.iter().enumerate() {
            let position = match &p.kind {
                PointKind::Fixed { local_m } => *local_m,
                PointKind::Conditional {
                    local_m,
                    coordinate,
                    range_rad,
                } => {
                    if i == 0 || i + 1 == points.len() {
                        return Err(bad_point(
                            i,
                            "the origin and the insertion cannot be conditional".into(),
                        ));
                    }
                    if range_rad.iter().any(|r| r.is_nan()) || range_rad[0] > range_rad[1] {
                        return Err(bad_point(
                            i,
                            format!("range [{}, {}] is not ordered", range_rad[0], range_rad[1]),
                        ));
                    }
                    known(i, *coordinate)?;
                    *local_m
                }
                PointKind::Moving { offset_m, terms } => {
                    for term in terms {
                        known(i, term.coordinate)?;
                    }
                    *offset_m
                }
            };
            if !position.is_finite() {
                return Err(ActuatorError::NonFinitePoint {
                    muscle: muscle.to_string(),
                    point: i,
                });
            }
        }
        let path = Self {
            points,
            coordinates,
        };
        let mut kinematics = PathKinematics::default();
        path.evaluate(muscle, 0.0, &mut kinematics, |h| {
            bodies.get(h).map(BodyMotion::of_rapier_body)
        })?;
        Ok(path)
    }

    /// The attachment points (all of them, whether on the path now or not).
    pub fn points(&self) -> &[PathPoint] {
        &self.points
    }

    /// The joint coordinates the points refer to.
    pub fn coordinates(&self) -> &[PathCoordinate] {
        &self.coordinates
    }

    /// Every body the path depends on: the points' bodies and the coordinates' bodies (with
    /// repeats).
    pub fn bodies(&self) -> impl Iterator<Item = RigidBodyHandle> + '_ {
        self.points
            .iter()
            .map(|p| p.body)
            .chain(self.coordinates.iter().flat_map(|c| [c.parent, c.child]))
    }

    /// Computes the coordinates, the world points on the path, segment directions, length and
    /// lengthening velocity from the motion of each body (`motion` returns `None` for a body
    /// that does not exist). `time_s` and `muscle` only label errors. Allocates only on the
    /// first calls with `out`.
    pub fn evaluate(
        &self,
        muscle: &str,
        time_s: f64,
        out: &mut PathKinematics,
        mut motion: impl FnMut(RigidBodyHandle) -> Option<BodyMotion>,
    ) -> Result<(), ActuatorError> {
        let missing = |point: usize, body: RigidBodyHandle| ActuatorError::MissingBody {
            muscle: muscle.to_string(),
            point,
            body,
        };
        out.coordinates.clear();
        for c in &self.coordinates {
            let parent = motion(c.parent).ok_or_else(|| missing(0, c.parent))?;
            let child = motion(c.child).ok_or_else(|| missing(0, c.child))?;
            out.coordinates.push(c.evaluate(&parent, &child));
        }
        out.moving_point_slopes.clear();
        out.points_m.clear();
        out.bodies.clear();
        out.directions.clear();
        out.segment_lengths_m.clear();
        out.length_m = 0.0;
        out.velocity_m_per_s = 0.0;
        let mut previous_velocity = DVec3::ZERO;
        for (i, point) in self.points.iter().enumerate() {
            if let PointKind::Conditional {
                coordinate,
                range_rad,
                ..
            } = &point.kind
            {
                let q = out.coordinates[*coordinate].value_rad;
                if q < range_rad[0] || q > range_rad[1] {
                    continue;
                }
            }
            let m = motion(point.body).ok_or_else(|| missing(i, point.body))?;
            let (local, local_velocity) = match &point.kind {
                PointKind::Fixed { local_m } | PointKind::Conditional { local_m, .. } => {
                    (*local_m, DVec3::ZERO)
                }
                PointKind::Moving { offset_m, terms } => {
                    let mut local = *offset_m;
                    let mut local_velocity = DVec3::ZERO;
                    for term in terms {
                        let state = out.coordinates[term.coordinate];
                        let [x, y, z] =
                            [0, 1, 2].map(|k| term.tables[k].value_and_slope(state.value_rad));
                        let slope = DVec3::new(x.1, y.1, z.1);
                        local += DVec3::new(x.0, y.0, z.0);
                        local_velocity += slope * state.rate_rad_per_s;
                        out.moving_point_slopes.push((
                            out.points_m.len(),
                            term.coordinate,
                            m.pose.rotation * slope,
                        ));
                    }
                    (local, local_velocity)
                }
            };
            let world = m.pose.transform_point(local);
            let velocity = m.velocity_at(world) + m.pose.rotation * local_velocity;
            if let Some(&last) = out.points_m.last() {
                let delta = world - last;
                let length = delta.length();
                if length.is_nan() || length < MIN_SEGMENT_LENGTH_M {
                    return Err(ActuatorError::ZeroLengthSegment {
                        muscle: muscle.to_string(),
                        segment: out.points_m.len() - 1,
                        time_s,
                    });
                }
                let direction = delta / length;
                out.directions.push(direction);
                out.segment_lengths_m.push(length);
                out.length_m += length;
                out.velocity_m_per_s += (velocity - previous_velocity).dot(direction);
            }
            out.points_m.push(world);
            out.bodies.push(point.body);
            previous_velocity = velocity;
        }
        out.coordinate_length_gradients_m_per_rad.clear();
        out.coordinate_length_gradients_m_per_rad
            .resize(self.coordinates.len(), 0.0);
        for &(j, coordinate, slope) in &out.moving_point_slopes {
            let pull = out.unit_point_force(j);
            out.coordinate_length_gradients_m_per_rad[coordinate] -= slope.dot(pull);
        }
        Ok(())
    }
}
