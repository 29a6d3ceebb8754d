//! Moment arms of muscle paths about the coordinates of a joint tree.
//!
//! The moment arm of a path about a joint coordinate `q` is `r = −∂L/∂q`: the path length's
//! rate of change when `q` alone changes and the bodies distal to the joint (its child and
//! everything below the child in the [`JointTree`]) move as the joint moves them. A tension `T`
//! along the path then exerts the generalized force `T·r` on the coordinate (a torque in N·m
//! for a rotation, a force in N for a translation, where `r` is in m/m).
//!
//! # Method
//!
//! A unit rate of `q` at the current pose is a rigid motion of the distal bodies
//! ([`CoordinateAxis`]): a rotation with unit angular velocity about a world axis through the
//! joint centre, or a translation with unit velocity along a world axis; every other body
//! stands still. For a hinge the axis is the hinge axis; for the angles of a ball joint's
//! z-x-y decomposition `R = Rz(a)·Rx(b)·Ry(c)` (in the parent's joint frame) it is `z` for `a`,
//! `Rz(a)·x` for `b` and `Rz(a)·Rx(b)·y` for `c`, since `R` changed in one angle alone is
//! `R` turned about that axis. [`MusclePath::evaluate`] run with these velocities returns
//! `dL/dt = ∂L/∂q` exactly: each point's velocity per unit rate of `q`, dotted with the
//! directions of its segments, including the moving points' motion in their bodies
//! (`R·∂p/∂q_k` times the rate of each path coordinate `q_k`, which it reads from the same
//! body velocities, so a moving point that follows the coordinate through another joint's
//! angles is right too). A conditional point contributes as long as it is on the path; the
//! length jumps where it enters or leaves, and the moment arm is that of the path at the pose.
//!
//! Everything is in `f64`. A coordinate the path does not depend on (every body of the path,
//! and of its own coordinates, on the same side of the joint) has a moment arm of exactly 0.
//!
//! ```
//! use rapier3d::math::glamx::glam::{DQuat, DVec3};
//! use rapier3d::prelude::*;
//! use rapier_actuator::MusclePath;
//! use rapier_actuator::moment_arm::{BodyPoses, JointTree, TreeJoint, TreeJointKind};
//! use rapier_actuator::path::PathPoint;
//!
//! // An upper arm (fixed) and a forearm hinged at the elbow, the origin of both frames.
//! let mut bodies = RigidBodySet::new();
//! let upper = bodies.insert(RigidBodyBuilder::fixed());
//! let forearm = bodies.insert(RigidBodyBuilder::dynamic());
//! let tree = JointTree::new(vec![TreeJoint {
//!     name: "elbow".into(),
//!     parent: upper,
//!     child: forearm,
//!     centre_in_parent_m: DVec3::ZERO,
//!     parent_frame: DQuat::IDENTITY,
//!     child_frame: DQuat::IDENTITY,
//!     kind: TreeJointKind::Hinge { axis: DVec3::Z },
//! }])?;
//! // Origin 0.3 m up the upper arm, insertion 0.04 m along the forearm, at right angles.
//! let path = MusclePath::new(
//!     "biceps",
//!     vec![
//!         PathPoint::fixed(upper, DVec3::new(0.0, 0.3, 0.0)),
//!         PathPoint::fixed(forearm, DVec3::new(0.04, 0.0, 0.0)),
//!     ],
//!     &bodies,
//! )?;
//! let poses = BodyPoses::of_rapier_set(&bodies);
//! let arm = tree.moment_arm("biceps", &path, "elbow", &poses)?;
//! // Turned by q about +z: L² = a² + b² − 2·a·b·sin q, so r = −∂L/∂q = a·b·cos q / L.
//! let (a, b) = (0.3_f64, 0.04_f64);
//! assert!((arm.length_m - a.hypot(b)).abs() < 1e-12);
//! assert!((arm.moment_arm_m - a * b / a.hypot(b)).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use rapier3d::dynamics::{RigidBodyHandle, RigidBodySet};
use rapier3d::math::glamx::glam::{DQuat, DVec3};

use crate::convert::{PoseF64, pose_to_f64};
use crate::coordinate::{ZxyAngle, twist_angle, zxy_angles_and_rates};
use crate::error::ActuatorError;
use crate::path::{BodyMotion, MusclePath, PathKinematics};
use crate::skeleton::{JointKind, Skeleton};

/// An error of a joint tree or a moment arm.
#[derive(Debug, thiserror::Error)]
pub enum MomentArmError {
    /// A coordinate name the tree does not have.
    #[error("unknown coordinate `{coordinate}` (the joint tree has: {known})")]
    UnknownCoordinate {
        /// The name asked for.
        coordinate: String,
        /// The tree's coordinate names, comma separated.
        known: String,
    },
    /// A joint list that is not a tree, or a joint that cannot be used.
    #[error("joint `{joint}`: {problem}")]
    BadJoint {
        /// The joint.
        joint: String,
        /// What is wrong.
        problem: String,
    },
    /// A body of the joint tree without a pose.
    #[error("coordinate `{coordinate}`: body {body:?} has no pose")]
    MissingPose {
        /// The coordinate.
        coordinate: String,
        /// The body.
        body: RigidBodyHandle,
    },
    /// The path cannot be evaluated at the pose.
    #[error("moment arm of muscle `{muscle}` about `{coordinate}`: {source}")]
    Path {
        /// The muscle.
        muscle: String,
        /// The coordinate.
        coordinate: String,
        /// The path's error.
        #[source]
        source: Box<ActuatorError>,
    },
}

/// How a joint of a [`JointTree`] moves its child in its parent's joint frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TreeJointKind {
    /// Rotation about a unit axis of the joint frame; one coordinate, named as the joint, rad.
    Hinge {
        /// The unit axis in the joint frame.
        axis: DVec3,
    },
    /// Translation along a unit axis of the joint frame; one coordinate, named as the joint,
    /// m.
    Prismatic {
        /// The unit axis in the joint frame.
        axis: DVec3,
    },
    /// A ball joint: three coordinates `<joint>.z`, `<joint>.x`, `<joint>.y`, the angles
    /// `a, b, c` of `R = Rz(a)·Rx(b)·Ry(c)` (the relative rotation of the child's joint frame
    /// in the parent's), each times its sign (−1 where a mirrored joint's rotation is about
    /// −z, −x or −y), rad.
    Ball {
        /// The sign of each of the z, x and y angles.
        signs: [f64; 3],
    },
    /// No coordinate: the child moves with the parent (a fixed joint, or any joint whose
    /// coordinates are not looked at).
    Fixed,
}

/// A joint of a [`JointTree`]: which bodies it connects, where, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeJoint {
    /// The joint's name.
    pub name: String,
    /// The parent body.
    pub parent: RigidBodyHandle,
    /// The child body.
    pub child: RigidBodyHandle,
    /// The joint centre (the joint frame's origin) in the parent body's frame, m.
    pub centre_in_parent_m: DVec3,
    /// Orientation of the joint frame in the parent body's frame.
    pub parent_frame: DQuat,
    /// Orientation of the joint frame in the child body's frame (the two frames agree at
    /// coordinate 0).
    pub child_frame: DQuat,
    /// Hinge, prismatic, ball or fixed.
    pub kind: TreeJointKind,
}

/// One coordinate of a [`JointTree`]: a joint and, for a ball joint, which angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TreeCoordinate {
    /// Index of the joint in [`JointTree::joints`].
    pub joint: usize,
    /// For a ball joint, the angle; `None` for a hinge or prismatic joint.
    pub angle: Option<ZxyAngle>,
}

/// Whether a coordinate turns or shifts its distal bodies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisMotion {
    /// A rotation about the axis through the centre (a hinge, a ball joint's angle), rad.
    Rotation,
    /// A translation along the axis (a prismatic joint), m.
    Translation,
}

/// How a unit rate of a coordinate moves the bodies at one pose: a rigid motion of the distal
/// bodies, the others still.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateAxis {
    /// The coordinate's name.
    pub coordinate: String,
    /// Rotation or translation.
    pub motion: AxisMotion,
    /// The unit axis in the world.
    pub axis: DVec3,
    /// The joint centre in the world, m.
    pub centre_m: DVec3,
    /// The bodies the coordinate moves: the joint's child and its descendants.
    pub distal: Vec<RigidBodyHandle>,
}

impl CoordinateAxis {
    /// Whether the coordinate moves `body`.
    pub fn moves(&self, body: RigidBodyHandle) -> bool {
        self.distal.contains(&body)
    }

    /// The motion of `body`, at `pose`, per unit rate of the coordinate: its pose, with the
    /// velocities of the rigid motion (zero for a body the coordinate does not move).
    pub fn unit_rate_motion(&self, body: RigidBodyHandle, pose: PoseF64) -> BodyMotion {
        let (velocity, angular) = match (self.moves(body), self.motion) {
            (false, _) => (DVec3::ZERO, DVec3::ZERO),
            (true, AxisMotion::Rotation) => (DVec3::ZERO, self.axis),
            (true, AxisMotion::Translation) => (self.axis, DVec3::ZERO),
        };
        BodyMotion {
            pose,
            reference_point_m: self.centre_m,
            reference_velocity_m_per_s: velocity,
            angular_velocity_rad_per_s: angular,
        }
    }

    /// `pose` of `body` with the coordinate changed by `delta` (rad or m): turned about the
    /// axis through the centre, or shifted along it, if the coordinate moves the body.
    pub fn displaced(&self, body: RigidBodyHandle, pose: PoseF64, delta: f64) -> PoseF64 {
        if !self.moves(body) {
            return pose;
        }
        match self.motion {
            AxisMotion::Rotation => pose.turned_about(self.centre_m, self.axis, delta),
            AxisMotion::Translation => PoseF64 {
                rotation: pose.rotation,
                translation_m: pose.translation_m + self.axis * delta,
            },
        }
    }
}

/// A path's length and moment arm at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathMomentArm {
    /// The path length, m.
    pub length_m: f64,
    /// `−∂L/∂q`: m for a rotational coordinate (m/rad), dimensionless for a translation.
    pub moment_arm_m: f64,
}

impl MusclePath {
    /// Whether the path's length can depend on the coordinate of `axis`: some of its bodies
    /// (those of its points and of its own coordinates) move with the coordinate and some do
    /// not.
    pub fn depends_on(&self, axis: &CoordinateAxis) -> bool {
        let mut moved = false;
        let mut still = false;
        for body in self.bodies() {
            if axis.moves(body) {
                moved = true;
            } else {
                still = true;
            }
        }
        moved && still
    }

    /// The path's length and its moment arm `−∂L/∂q` about the coordinate of `axis`, with the
    /// bodies at `pose` (`None` for a body without one); see the [module docs](self) for the
    /// method. Exactly 0 for a coordinate the path does not depend on. `scratch` is reused
    /// between calls; `muscle` names the muscle in errors.
    pub fn moment_arm(
        &self,
        muscle: &str,
        axis: &CoordinateAxis,
        mut pose: impl FnMut(RigidBodyHandle) -> Option<PoseF64>,
        scratch: &mut PathKinematics,
    ) -> Result<PathMomentArm, MomentArmError> {
        let depends = self.depends_on(axis);
        self.evaluate(muscle, 0.0, scratch, |h| {
            pose(h).map(|p| {
                if depends {
                    axis.unit_rate_motion(h, p)
                } else {
                    BodyMotion::exact(p, DVec3::ZERO, DVec3::ZERO)
                }
            })
        })
        .map_err(|source| MomentArmError::Path {
            muscle: muscle.to_string(),
            coordinate: axis.coordinate.clone(),
            source: Box::new(source),
        })?;
        Ok(PathMomentArm {
            length_m: scratch.length_m,
            moment_arm_m: if depends {
                -scratch.velocity_m_per_s
            } else {
                0.0
            },
        })
    }
}

/// `f64` poses of bodies, looked up by handle: a pose of a [`JointTree`] to move coordinates
/// in and take moment arms at.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BodyPoses {
    poses: Vec<(RigidBodyHandle, PoseF64)>,
}

impl BodyPoses {
    /// The poses of every body of a Rapier set, widened to `f64`.
    pub fn of_rapier_set(bodies: &RigidBodySet) -> Self {
        Self {
            poses: bodies
                .iter()
                .map(|(h, b)| (h, pose_to_f64(b.position())))
                .collect(),
        }
    }

    /// The pose of `body`, if known.
    pub fn get(&self, body: RigidBodyHandle) -> Option<PoseF64> {
        self.poses.iter().find(|(h, _)| *h == body).map(|(_, p)| *p)
    }

    /// Sets the pose of `body` (adding the body if it is new).
    pub fn set(&mut self, body: RigidBodyHandle, pose: PoseF64) {
        match self.poses.iter_mut().find(|(h, _)| *h == body) {
            Some(entry) => entry.1 = pose,
            None => self.poses.push((body, pose)),
        }
    }
}

/// `kind` with its axis normalised, or what is wrong with it (an axis without direction, signs
/// other than ±1).
fn checked_kind(kind: TreeJointKind) -> Result<TreeJointKind, String> {
    match kind {
        TreeJointKind::Hinge { axis } | TreeJointKind::Prismatic { axis } => {
            let unit = axis.normalize_or_zero();
            if unit == DVec3::ZERO {
                return Err(format!("its axis {axis:?} has no direction"));
            }
            Ok(match kind {
                TreeJointKind::Prismatic { .. } => TreeJointKind::Prismatic { axis: unit },
                _ => TreeJointKind::Hinge { axis: unit },
            })
        }
        TreeJointKind::Ball { signs } if signs.iter().any(|s| s.abs() != 1.0) => {
            Err(format!("signs {signs:?} are not ±1"))
        }
        TreeJointKind::Ball { .. } | TreeJointKind::Fixed => Ok(kind),
    }
}

/// The joints that connect a set of bodies into trees (a forest): each body is the child of
/// at most one joint, and no body is its own ancestor. It knows each coordinate's joint,
/// axis, centre and distal bodies, so it gives [`CoordinateAxis`]es and moment arms at any
/// pose, and moves coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct JointTree {
    joints: Vec<TreeJoint>,
    /// For each joint, its child and every body below it.
    distal: Vec<Vec<RigidBodyHandle>>,
    /// The joints ordered parents first.
    order: Vec<usize>,
}

impl JointTree {
    /// A tree of `joints`, checked: unique names, unit-length (normalised) finite axes and
    /// signs of ±1, no body the child of two joints, no cycle.
    pub fn new(mut joints: Vec<TreeJoint>) -> Result<Self, MomentArmError> {
        let bad = |joint: &TreeJoint, problem: String| MomentArmError::BadJoint {
            joint: joint.name.clone(),
            problem,
        };
        for joint in &mut joints {
            joint.kind = checked_kind(joint.kind).map_err(|problem| bad(joint, problem))?;
            if !joint.centre_in_parent_m.is_finite()
                || !joint.parent_frame.is_finite()
                || !joint.child_frame.is_finite()
            {
                return Err(bad(joint, "a frame is not finite".into()));
            }
        }
        for (i, joint) in joints.iter().enumerate() {
            if joints[..i].iter().any(|j| j.name == joint.name) {
                return Err(bad(joint, "two joints have this name".into()));
            }
            if joints[..i].iter().any(|j| j.child == joint.child) {
                return Err(bad(
                    joint,
                    "its child is the child of another joint too".into(),
                ));
            }
            if joint.child == joint.parent {
                return Err(bad(joint, "its parent is its child".into()));
            }
        }
        // Parents first: a joint comes after the joint whose child is its parent.
        let mut order = Vec::with_capacity(joints.len());
        let mut placed = vec![false; joints.len()];
        while order.len() < joints.len() {
            let before = order.len();
            for (i, joint) in joints.iter().enumerate() {
                let parent_placed = joints
                    .iter()
                    .position(|j| j.child == joint.parent)
                    .is_none_or(|p| placed[p]);
                if !placed[i] && parent_placed {
                    placed[i] = true;
                    order.push(i);
                }
            }
            if order.len() == before {
                let stuck = (0..joints.len()).find(|i| !placed[*i]).unwrap_or_default();
                return Err(bad(
                    &joints[stuck],
                    "it is part of a cycle of joints".into(),
                ));
            }
        }
        let distal = joints
            .iter()
            .map(|joint| {
                let mut below = vec![joint.child];
                let mut k = 0;
                while k < below.len() {
                    for j in &joints {
                        if j.parent == below[k] && !below.contains(&j.child) {
                            below.push(j.child);
                        }
                    }
                    k += 1;
                }
                below
            })
            .collect();
        Ok(Self {
            joints,
            distal,
            order,
        })
    }

    /// The tree of a URDF skeleton: revolute joints as hinges, prismatic ones as prismatic,
    /// every other joint fixed; the joint frame is the URDF `<origin>` in the parent, and the
    /// child link's frame is the joint frame. Joints whose links have no body are left out.
    pub fn of_skeleton(skeleton: &Skeleton) -> Result<Self, MomentArmError> {
        let joints = skeleton
            .joints()
            .iter()
            .filter_map(|j| {
                Some(TreeJoint {
                    name: j.name.clone(),
                    parent: skeleton.link(&j.parent)?,
                    child: skeleton.link(&j.child)?,
                    centre_in_parent_m: j.origin.translation_m,
                    parent_frame: j.origin.rotation,
                    child_frame: DQuat::IDENTITY,
                    kind: match j.kind {
                        JointKind::Revolute => TreeJointKind::Hinge { axis: j.axis },
                        JointKind::Prismatic => TreeJointKind::Prismatic { axis: j.axis },
                        JointKind::Other => TreeJointKind::Fixed,
                    },
                })
            })
            .collect();
        Self::new(joints)
    }

    /// The joints, in the order given.
    pub fn joints(&self) -> &[TreeJoint] {
        &self.joints
    }

    /// The bodies joint `joint` (an index into [`Self::joints`]) moves: its child and every
    /// body below it.
    pub fn distal_bodies(&self, joint: usize) -> &[RigidBodyHandle] {
        self.distal.get(joint).map_or(&[], Vec::as_slice)
    }

    /// Every coordinate with its name, joints in order (a ball joint's as z, x, y).
    pub fn coordinates(&self) -> Vec<(String, TreeCoordinate)> {
        let mut all = Vec::new();
        for (i, joint) in self.joints.iter().enumerate() {
            match joint.kind {
                TreeJointKind::Hinge { .. } | TreeJointKind::Prismatic { .. } => all.push((
                    joint.name.clone(),
                    TreeCoordinate {
                        joint: i,
                        angle: None,
                    },
                )),
                TreeJointKind::Ball { .. } => {
                    for (suffix, angle) in
                        [("z", ZxyAngle::Z), ("x", ZxyAngle::X), ("y", ZxyAngle::Y)]
                    {
                        all.push((
                            format!("{}.{suffix}", joint.name),
                            TreeCoordinate {
                                joint: i,
                                angle: Some(angle),
                            },
                        ));
                    }
                }
                TreeJointKind::Fixed => {}
            }
        }
        all
    }

    /// The coordinate called `name`: a hinge's or prismatic joint's name, or
    /// `<ball joint>.z`, `.x` or `.y`.
    pub fn coordinate(&self, name: &str) -> Result<TreeCoordinate, MomentArmError> {
        let all = self.coordinates();
        all.iter()
            .find(|(n, _)| n == name)
            .map(|(_, c)| *c)
            .ok_or_else(|| MomentArmError::UnknownCoordinate {
                coordinate: name.to_string(),
                known: all
                    .iter()
                    .map(|(n, _)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The name of a coordinate.
    pub fn coordinate_name(&self, coordinate: TreeCoordinate) -> String {
        let name = self
            .joints
            .get(coordinate.joint)
            .map_or("", |j| j.name.as_str());
        match coordinate.angle {
            None => name.to_string(),
            Some(ZxyAngle::Z) => format!("{name}.z"),
            Some(ZxyAngle::X) => format!("{name}.x"),
            Some(ZxyAngle::Y) => format!("{name}.y"),
        }
    }

    /// The joint of `coordinate`, its world joint frame and centre, and the relative rotation
    /// of the child's joint frame in it, at `poses`.
    fn frames(
        &self,
        coordinate: TreeCoordinate,
        poses: &BodyPoses,
    ) -> Result<(&TreeJoint, DQuat, DVec3, PoseF64), MomentArmError> {
        let missing = |body| MomentArmError::MissingPose {
            coordinate: self.coordinate_name(coordinate),
            body,
        };
        let joint =
            self.joints
                .get(coordinate.joint)
                .ok_or_else(|| MomentArmError::UnknownCoordinate {
                    coordinate: format!("joint {}", coordinate.joint),
                    known: format!("{} joints", self.joints.len()),
                })?;
        let parent = poses
            .get(joint.parent)
            .ok_or_else(|| missing(joint.parent))?;
        let child = poses.get(joint.child).ok_or_else(|| missing(joint.child))?;
        let frame = parent.rotation * joint.parent_frame;
        let centre = parent.transform_point(joint.centre_in_parent_m);
        Ok((joint, frame, centre, child))
    }

    /// How a unit rate of `coordinate` moves the bodies at `poses` (see the module docs).
    pub fn axis(
        &self,
        coordinate: TreeCoordinate,
        poses: &BodyPoses,
    ) -> Result<CoordinateAxis, MomentArmError> {
        let (joint, frame, centre_m, child) = self.frames(coordinate, poses)?;
        let (motion, axis) = match (joint.kind, coordinate.angle) {
            (TreeJointKind::Hinge { axis }, None) => (AxisMotion::Rotation, frame * axis),
            (TreeJointKind::Prismatic { axis }, None) => (AxisMotion::Translation, frame * axis),
            (TreeJointKind::Ball { signs }, Some(angle)) => {
                let relative = frame.conjugate() * child.rotation * joint.child_frame;
                let ([a, b, _], _) = zxy_angles_and_rates(relative, DVec3::ZERO);
                let (in_frame, sign) = match angle {
                    ZxyAngle::Z => (DVec3::Z, signs[0]),
                    ZxyAngle::X => (DQuat::from_rotation_z(a) * DVec3::X, signs[1]),
                    ZxyAngle::Y => (
                        DQuat::from_rotation_z(a) * DQuat::from_rotation_x(b) * DVec3::Y,
                        signs[2],
                    ),
                };
                (AxisMotion::Rotation, frame * in_frame * sign)
            }
            _ => {
                return Err(MomentArmError::UnknownCoordinate {
                    coordinate: self.coordinate_name(coordinate),
                    known: format!("joint `{}` has no such coordinate", joint.name),
                });
            }
        };
        Ok(CoordinateAxis {
            coordinate: self.coordinate_name(coordinate),
            motion,
            axis,
            centre_m,
            distal: self.distal_bodies(coordinate.joint).to_vec(),
        })
    }

    /// The value of `coordinate` at `poses`: a hinge's angle (in (−π, π]), a prismatic joint's
    /// displacement of the child's frame origin from the joint centre along the axis (m), a
    /// ball joint's signed z-x-y angle (rad).
    pub fn value(
        &self,
        coordinate: TreeCoordinate,
        poses: &BodyPoses,
    ) -> Result<f64, MomentArmError> {
        let (joint, frame, centre, child) = self.frames(coordinate, poses)?;
        let relative = frame.conjugate() * child.rotation * joint.child_frame;
        Ok(match (joint.kind, coordinate.angle) {
            (TreeJointKind::Hinge { axis }, _) => twist_angle(relative, axis),
            (TreeJointKind::Prismatic { axis }, _) => {
                (child.translation_m - centre).dot(frame * axis)
            }
            (TreeJointKind::Ball { signs }, Some(angle)) => {
                let (angles, _) = zxy_angles_and_rates(relative, DVec3::ZERO);
                let k = match angle {
                    ZxyAngle::Z => 0,
                    ZxyAngle::X => 1,
                    ZxyAngle::Y => 2,
                };
                signs[k] * angles[k]
            }
            _ => 0.0,
        })
    }

    /// Moves the bodies of `poses` so that `coordinate` is `value` (rad or m) and every other
    /// coordinate keeps its value: the distal bodies turned about (or shifted along) the
    /// coordinate's axis by the difference.
    pub fn set_value(
        &self,
        coordinate: TreeCoordinate,
        value: f64,
        poses: &mut BodyPoses,
    ) -> Result<(), MomentArmError> {
        let delta = value - self.value(coordinate, poses)?;
        let axis = self.axis(coordinate, poses)?;
        for entry in &mut poses.poses {
            entry.1 = axis.displaced(entry.0, entry.1, delta);
        }
        Ok(())
    }

    /// Moves the bodies of `poses` so that every coordinate is 0, the roots where they are
    /// (joints parents first; a ball joint's angles y, x, then z).
    pub fn set_zero_pose(&self, poses: &mut BodyPoses) -> Result<(), MomentArmError> {
        for &i in &self.order {
            let angles: &[Option<ZxyAngle>] = match self.joints[i].kind {
                TreeJointKind::Hinge { .. } | TreeJointKind::Prismatic { .. } => &[None],
                TreeJointKind::Ball { .. } => {
                    &[Some(ZxyAngle::Y), Some(ZxyAngle::X), Some(ZxyAngle::Z)]
                }
                TreeJointKind::Fixed => &[],
            };
            for &angle in angles {
                self.set_value(TreeCoordinate { joint: i, angle }, 0.0, poses)?;
            }
        }
        Ok(())
    }

    /// The length and moment arm of `path` (of muscle `muscle`, for errors) about the
    /// coordinate called `coordinate` at `poses`: [`MusclePath::moment_arm`] on
    /// [`Self::axis`].
    pub fn moment_arm(
        &self,
        muscle: &str,
        path: &MusclePath,
        coordinate: &str,
        poses: &BodyPoses,
    ) -> Result<PathMomentArm, MomentArmError> {
        let axis = self.axis(self.coordinate(coordinate)?, poses)?;
        path.moment_arm(
            muscle,
            &axis,
            |h| poses.get(h),
            &mut PathKinematics::default(),
        )
    }
}
