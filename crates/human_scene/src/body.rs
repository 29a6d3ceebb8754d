//! The 14-segment body as one Rapier multibody: the URDF through `rapier_actuator`'s skeleton
//! loader (pelvis as free root, ball joints as spherical multibody joints), the ranges of
//! `joints.toml` as joint limits, the posture and the initial whole-body motion.
//!
//! # Joint ranges
//!
//! A hinge's range is a Rapier joint limit on its one coordinate, which is its angle.
//!
//! A Rapier spherical multibody joint integrates its three angular velocity components into
//! three coordinates, and limits on those drift away from the joint's real angles once it
//! rotates about more than one axis (a flexed neck that also twists soon shows lateral
//! bending well outside its range while its coordinates sit inside). So a ball joint's three
//! ranges are applied as end stops on its true z-x-y angles, read from the link poses each
//! step: outside a range by `d = θ − θ_bound`, a torque `−k·d·min(1 + |d|/d₀, 4) − c·dθ/dt` on
//! that angle (a generalized
//! force, applied as equal and opposite torques on the two links), with
//! [`END_STOP_STIFFNESS_N_M_PER_RAD`], [`END_STOP_STIFFENING_RAD`] and
//! [`END_STOP_DAMPING_N_M_S_PER_RAD`], a ligament-like
//! stop (a choice). The posture is set so that the multibody coordinates equal the z-x-y
//! angles at the start; [`Body::joint_angles`] reads the true angles from the link poses.

use std::path::Path;

use human_body::JointSet;
use rapier_actuator::convert::{PoseF64, pose_to_f64};
use rapier_actuator::coordinate::{twist_angle, zxy_angles_and_rates};
use rapier_actuator::moment_arm::{JointTree, MomentArmError, TreeJoint, TreeJointKind};
use rapier_actuator::skeleton::{JointModel, Skeleton, compose};
use rapier_actuator::{BodyMotion, CoordinateKind, PathCoordinate, ZxyAngle};
use rapier3d::dynamics::{JointAxis, MultibodyIndex, RigidBodyHandle};
use rapier3d::math::Real;
use rapier3d::math::glamx::glam::{DQuat, DVec3};
use rapier3d::prelude::PhysicsWorld;

use crate::error::HumanSceneError;
use crate::scene_file::PostureAngle;

/// Stiffness of the ball joints' end stops, N·m/rad (at the range; it stiffens with depth):
/// stops a 100 N·m moment 0.017 rad beyond
/// the range, and stays below the explicit-stepping stability limit `I·(2/Δt)²` of the
/// lightest rotation (the neck's axial inertia, 0.0017 kg·m², at the scenes' Δt = 0.2 ms: 170 000 N·m/rad).
pub const END_STOP_STIFFNESS_N_M_PER_RAD: f64 = 5000.0;

/// Beyond-range angle over which the end stops' stiffness doubles, rad: the stop stiffens
/// with depth (`k·d·min(1 + |d|/d₀, 4)`), like a ligament.
pub const END_STOP_STIFFENING_RAD: f64 = 0.05;

/// Cap of the stiffening factor: the stop's tangent stiffness stays below 7·k = 35 000 N·m/rad,
/// so that two stops in series on the light neck link (the axial counter-rotation of its two
/// joints) stay below the stability limit.
pub const END_STOP_MAX_STIFFENING: f64 = 4.0;

/// Damping of the ball joints' end stops while engaged, N·m·s/rad (about 0.3 of critical for
/// the neck's axial rotation).
pub const END_STOP_DAMPING_N_M_S_PER_RAD: f64 = 1.0;

/// How far beyond its range a joint may be pushed by large loads, rad: Rapier's hinge limits
/// are compliant constraints, and the ball joints' end stops springs that give 0.15 rad under
/// 3 kN·m (a muscle-free body landing on its back loads its lumbar joint with about 1.6 kN·m).
pub const RANGE_TOLERANCE_RAD: f64 = 0.15;

/// A body's centre of mass in the world, m, from its pose and its local centre of mass (Rapier's
/// own world centre of mass is only refreshed by a step).
pub fn centre_of_mass(body: &rapier3d::dynamics::RigidBody) -> DVec3 {
    let pose = pose_to_f64(body.position());
    pose.transform_point(body.mass_properties().local_mprops.local_com.as_dvec3())
}

/// Moves a multibody's free root from `current` to `target`: the rotation first (Rapier
/// left-multiplies the root's rotation by a displacement), then the translation.
fn move_root(mb: &mut rapier3d::dynamics::Multibody, current: PoseF64, target: PoseF64) {
    let ndofs = mb.ndofs();
    let mut rotate = vec![0.0; ndofs];
    let back = (target.rotation * current.rotation.conjugate()).to_scaled_axis();
    rotate[3..6].copy_from_slice(&back.as_vec3().to_array());
    mb.apply_displacements(&rotate);
    let mut shift = vec![0.0; ndofs];
    let delta = target.translation_m - current.translation_m;
    shift[0..3].copy_from_slice(&delta.as_vec3().to_array());
    mb.apply_displacements(&shift);
}

/// How a joint rotates.
#[derive(Debug, Clone, PartialEq)]
pub enum BodyJointKind {
    /// About one axis (in the parent frame).
    Hinge {
        /// The unit axis in the parent link frame.
        axis: DVec3,
    },
    /// A ball joint with its three rotations in the order z, x, y; each axis is ±z, ±x, ±y of
    /// the parent frame (the left side's are mirrored).
    Ball {
        /// The sign of each rotation's axis against +z, +x, +y.
        signs: [f64; 3],
    },
}

/// A joint of the body with its ranges and its place in the multibody.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyJoint {
    /// The URDF joint name.
    pub name: String,
    /// The parent link.
    pub parent: String,
    /// The child link.
    pub child: String,
    /// The parent body.
    pub parent_body: RigidBodyHandle,
    /// The child body.
    pub child_body: RigidBodyHandle,
    /// The joint centre in the parent frame, m.
    pub origin_m: DVec3,
    /// Hinge or ball.
    pub kind: BodyJointKind,
    /// The range of each rotation (one for a hinge; z, x, y for a ball joint), rad.
    pub ranges_rad: Vec<[f64; 2]>,
    /// The anatomical motion of each rotation.
    pub motions: Vec<String>,
    /// For each rotation: index of the generalized coordinate in the multibody, and the sign
    /// that turns the multibody coordinate into the rotation's angle.
    dofs: Vec<(usize, f64)>,
    /// For each rotation: the Rapier joint axis of its multibody coordinate.
    axes: Vec<JointAxis>,

    /// For a ball joint, its three angles as coordinates read from the links (sheet signs
    /// applied through `signs`).
    angles: Vec<PathCoordinate>,
}

/// The body in a Rapier world.
#[derive(Debug, Clone)]
pub struct Body {
    skeleton: Skeleton,
    joints: Vec<BodyJoint>,
    multibody: MultibodyIndex,
}

impl Body {
    /// Loads `urdf` into `world` as one multibody with a free pelvis, applies the ranges of
    /// `joints_toml` as limits, and sets every joint's viscous damping to
    /// `joint_damping_n_m_s_per_rad` (the free root is undamped).
    pub fn load(
        urdf: &Path,
        joints_toml: &Path,
        world: &mut PhysicsWorld,
        joint_damping_n_m_s_per_rad: f64,
    ) -> Result<Self, HumanSceneError> {
        let skeleton = Skeleton::load(
            urdf,
            JointModel::Multibody,
            false,
            &mut world.bodies,
            &mut world.colliders,
            &mut world.impulse_joints,
            &mut world.multibody_joints,
        )?;
        // Rapier fills in the mass properties lazily, in the first step; the posture and the
        // initial motion need them now.
        for (_, handle) in skeleton.links() {
            world.bodies[*handle].recompute_mass_properties_from_colliders(&world.colliders);
        }
        let text = std::fs::read_to_string(joints_toml).map_err(|source| HumanSceneError::Io {
            file: joints_toml.to_path_buf(),
            source,
        })?;
        let set = JointSet::from_toml_str(&text, &joints_toml.display().to_string())?;
        let body_error = |message: String| HumanSceneError::Body {
            file: joints_toml.to_path_buf(),
            message,
        };
        let link = |name: &str| {
            skeleton
                .link(name)
                .ok_or_else(|| body_error(format!("the URDF has no link `{name}`")))
        };
        let root = link("pelvis")?;
        let multibody = world
            .multibody_joints
            .rigid_body_link(root)
            .map(|l| l.multibody)
            .ok_or_else(|| body_error("the pelvis is not in a multibody".into()))?;
        // Bring the root type (free) up to date so that the coordinate indices are final.
        if let Some(mb) = world.multibody_joints.get_multibody_mut(multibody) {
            mb.forward_kinematics(&world.bodies, true);
        }
        let mut joints = Vec::new();
        for ranges in &set.joints {
            let parent_body = link(&ranges.parent)?;
            let child_body = link(&ranges.child)?;
            let id = world
                .multibody_joints
                .rigid_body_link(child_body)
                .copied()
                .filter(|id| id.multibody == multibody)
                .ok_or_else(|| {
                    body_error(format!(
                        "joint `{}`: its child is not in the body",
                        ranges.name
                    ))
                })?;
            let mb = world
                .multibody_joints
                .get_multibody_mut(multibody)
                .ok_or_else(|| body_error("the body's multibody is missing".into()))?;
            let link = mb
                .link_mut(id.id)
                .ok_or_else(|| body_error(format!("joint `{}`: no multibody link", ranges.name)))?;
            let frame = link.joint.data.local_frame1.rotation.as_dquat();
            let assembly = link.assembly_id();
            let free: Vec<usize> = (3..6)
                .filter(|i| link.joint.data.locked_axes.bits() & (1 << i) == 0)
                .collect();
            let axis_in_parent = |r: &human_body::joint_set::JointRotation| {
                DVec3::from_array(r.axis_in_parent).normalize_or_zero()
            };
            let (kind, expected) = match ranges.joint_type.as_str() {
                "revolute" => (
                    BodyJointKind::Hinge {
                        axis: ranges
                            .rotations
                            .first()
                            .map(axis_in_parent)
                            .unwrap_or(DVec3::Z),
                    },
                    1,
                ),
                "spherical" => {
                    let mut signs = [1.0; 3];
                    for (k, (r, basis)) in ranges
                        .rotations
                        .iter()
                        .zip([DVec3::Z, DVec3::X, DVec3::Y])
                        .enumerate()
                    {
                        let d = axis_in_parent(r).dot(basis);
                        if (d.abs() - 1.0).abs() > 1e-9 {
                            return Err(body_error(format!(
                                "joint `{}`: rotation {k} must be about ±{} of the parent frame",
                                ranges.name,
                                ["z", "x", "y"][k]
                            )));
                        }
                        signs[k] = d.signum();
                    }
                    (BodyJointKind::Ball { signs }, 3)
                }
                other => {
                    return Err(body_error(format!(
                        "joint `{}`: type `{other}` is neither revolute nor spherical",
                        ranges.name
                    )));
                }
            };
            if ranges.rotations.len() != expected || free.len() != expected {
                return Err(body_error(format!(
                    "joint `{}`: {} rotations in joints.toml and {} free rotations in the URDF, expected {expected}",
                    ranges.name,
                    ranges.rotations.len(),
                    free.len()
                )));
            }
            // Each rotation's axis in the joint frame: which free multibody axis it is.
            let mut dofs = Vec::new();
            let mut axes = Vec::new();
            for r in &ranges.rotations {
                let in_frame = frame.conjugate() * axis_in_parent(r);
                let (slot, &axis_index) = free
                    .iter()
                    .enumerate()
                    .max_by(|a, b| {
                        let da = in_frame.to_array()[a.1 - 3].abs();
                        let db = in_frame.to_array()[b.1 - 3].abs();
                        da.total_cmp(&db)
                    })
                    .ok_or_else(|| body_error(format!("joint `{}`: no free axis", ranges.name)))?;
                let component = in_frame.to_array()[axis_index - 3];
                if (component.abs() - 1.0).abs() > 1e-6 {
                    return Err(body_error(format!(
                        "joint `{}`: the axis {:?} is not a joint-frame axis",
                        ranges.name, r.axis_in_parent
                    )));
                }
                let sign = component.signum();
                let axis = [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ][axis_index - 3];
                // The multibody coordinate is sign × the angle; a hinge's range is its limit.
                if expected == 1 {
                    let [lo, hi] = r.range_rad;
                    let limits = if sign > 0.0 { [lo, hi] } else { [-hi, -lo] };
                    link.joint
                        .data
                        .set_limits(axis, [limits[0] as Real, limits[1] as Real]);
                }
                dofs.push((assembly + slot, sign));
                axes.push(axis);
            }
            let angles = match kind {
                BodyJointKind::Ball { .. } => [ZxyAngle::Z, ZxyAngle::X, ZxyAngle::Y]
                    .into_iter()
                    .map(|which| PathCoordinate {
                        name: ranges.name.clone(),
                        parent: parent_body,
                        child: child_body,
                        parent_frame: DQuat::IDENTITY,
                        child_frame: DQuat::IDENTITY,
                        kind: CoordinateKind::BallZxy(which),
                    })
                    .collect(),
                BodyJointKind::Hinge { .. } => Vec::new(),
            };
            joints.push(BodyJoint {
                name: ranges.name.clone(),
                parent: ranges.parent.clone(),
                child: ranges.child.clone(),
                parent_body,
                child_body,
                origin_m: DVec3::from_array(ranges.origin_in_parent_m),
                kind,
                ranges_rad: ranges.rotations.iter().map(|r| r.range_rad).collect(),
                motions: ranges.rotations.iter().map(|r| r.motion.clone()).collect(),
                dofs,
                axes,
                angles,
            });
        }
        if let Some(mb) = world.multibody_joints.get_multibody_mut(multibody) {
            let damping = mb.damping_mut();
            for (i, d) in damping.iter_mut().enumerate() {
                *d = if i < 6 {
                    0.0
                } else {
                    joint_damping_n_m_s_per_rad as Real
                };
            }
        }
        Ok(Self {
            skeleton,
            joints,
            multibody,
        })
    }

    /// The skeleton (link names and bodies).
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// The joints, in `joints.toml` order.
    pub fn joints(&self) -> &[BodyJoint] {
        &self.joints
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&BodyJoint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The body of link `name`.
    pub fn link(&self, name: &str) -> Option<RigidBodyHandle> {
        self.skeleton.link(name)
    }

    /// The joints as a joint tree for moment arms: hinges about their axes, ball joints with
    /// the sheet's signed z-x-y angles (coordinates `<joint>.z`, `.x`, `.y`), each centred at
    /// its origin in the parent link, whose frame is the joint frame.
    pub fn joint_tree(&self) -> Result<JointTree, MomentArmError> {
        JointTree::new(
            self.joints
                .iter()
                .map(|j| TreeJoint {
                    name: j.name.clone(),
                    parent: j.parent_body,
                    child: j.child_body,
                    centre_in_parent_m: j.origin_m,
                    parent_frame: DQuat::IDENTITY,
                    child_frame: DQuat::IDENTITY,
                    kind: match j.kind {
                        BodyJointKind::Hinge { axis } => TreeJointKind::Hinge { axis },
                        BodyJointKind::Ball { signs } => TreeJointKind::Ball { signs },
                    },
                })
                .collect(),
        )
    }

    /// Poses a freshly loaded body: the pelvis frame at `pelvis`, every joint at the angles of
    /// `posture` (joints not listed at 0; a listed angle must lie in its joint's range of
    /// `joints.toml`), zero velocity. `scene` names the file in errors.
    pub fn set_posture(
        &self,
        world: &mut PhysicsWorld,
        pelvis: PoseF64,
        posture: &std::collections::BTreeMap<String, PostureAngle>,
        scene: &Path,
    ) -> Result<(), HumanSceneError> {
        let error = |field: String, message: String| HumanSceneError::Field {
            file: scene.to_path_buf(),
            field,
            message,
        };
        for name in posture.keys() {
            if self.joint(name).is_none() {
                return Err(error(
                    format!("posture.{name}"),
                    "the body has no such joint".into(),
                ));
            }
        }
        let Some(mb) = world.multibody_joints.get_multibody_mut(self.multibody) else {
            return Ok(());
        };
        // From the zero pose at the origin, which a freshly loaded body is in.
        let ndofs = mb.ndofs();
        let current_root = pose_to_f64(&mb.root().joint().body_to_parent());
        let moved = self
            .joints
            .iter()
            .any(|j| self.coordinates_of(mb, j).iter().any(|q| *q != 0.0));
        if moved {
            return Err(error(
                "posture".into(),
                "a posture can only be set on a freshly loaded body".into(),
            ));
        }
        move_root(mb, current_root, pelvis);
        // Joints: a ball joint as y, then x, then z, so that R = Rz·Rx·Ry.
        for joint in &self.joints {
            let angles: Vec<f64> = match (posture.get(&joint.name), &joint.kind) {
                (None, BodyJointKind::Hinge { .. }) => vec![0.0],
                (None, BodyJointKind::Ball { .. }) => vec![0.0; 3],
                (Some(PostureAngle::Hinge(q)), BodyJointKind::Hinge { .. }) => vec![*q],
                (Some(PostureAngle::Ball(q)), BodyJointKind::Ball { .. }) => q.to_vec(),
                (Some(_), BodyJointKind::Hinge { .. }) => {
                    return Err(error(
                        format!("posture.{}", joint.name),
                        "a hinge takes one angle".into(),
                    ));
                }
                (Some(_), BodyJointKind::Ball { .. }) => {
                    return Err(error(
                        format!("posture.{}", joint.name),
                        "a ball joint takes three angles [z, x, y]".into(),
                    ));
                }
            };
            if posture.contains_key(&joint.name) {
                for (angle, [lower, upper]) in angles.iter().zip(&joint.ranges_rad) {
                    if !(lower..=upper).contains(&angle) {
                        return Err(error(
                            format!("posture.{}", joint.name),
                            format!(
                                "angle {angle} rad is outside the joint's range [{lower}, \
                                 {upper}] (joints.toml)"
                            ),
                        ));
                    }
                }
            }
            for (k, &(dof, sign)) in joint.dofs.iter().enumerate().rev() {
                let mut d = vec![0.0; ndofs];
                d[dof] = (sign * angles[k]) as Real;
                mb.apply_displacements(&d);
            }
        }
        for v in mb.generalized_velocity_mut().iter_mut() {
            *v = 0.0;
        }
        mb.forward_kinematics(&world.bodies, false);
        mb.update_rigid_bodies(&mut world.bodies, true);
        world
            .bodies
            .propagate_modified_body_positions_to_colliders(&mut world.colliders);
        for (_, handle) in self.skeleton.links() {
            let body = &mut world.bodies[*handle];
            body.set_linvel(rapier3d::math::Vector::ZERO, true);
            body.set_angvel(rapier3d::math::Vector::ZERO, true);
        }
        Ok(())
    }

    /// Moves the whole body rigidly so that the pelvis frame is at `pelvis` (joint angles and
    /// velocities unchanged).
    pub fn set_root_pose(&self, world: &mut PhysicsWorld, pelvis: PoseF64) {
        let Some(mb) = world.multibody_joints.get_multibody_mut(self.multibody) else {
            return;
        };
        let current = pose_to_f64(&mb.root().joint().body_to_parent());
        move_root(mb, current, pelvis);
        mb.forward_kinematics(&world.bodies, false);
        mb.update_rigid_bodies(&mut world.bodies, true);
        world
            .bodies
            .propagate_modified_body_positions_to_colliders(&mut world.colliders);
    }

    /// Sets the whole body moving rigidly: angular velocity `omega` about the world point
    /// `pivot_m` (all joint rates 0).
    pub fn set_rigid_rotation(&self, world: &mut PhysicsWorld, pivot_m: DVec3, omega: DVec3) {
        let Some(root) = self.link("pelvis") else {
            return;
        };
        let com = centre_of_mass(&world.bodies[root]);
        let v = omega.cross(com - pivot_m);
        if let Some(mb) = world.multibody_joints.get_multibody_mut(self.multibody) {
            let mut velocity = mb.generalized_velocity_mut();
            for (i, value) in velocity.iter_mut().enumerate() {
                *value = match i {
                    0..3 => v.to_array()[i] as Real,
                    3..6 => omega.to_array()[i - 3] as Real,
                    _ => 0.0,
                };
            }
        }
        for (_, handle) in self.skeleton.links() {
            let body = &mut world.bodies[*handle];
            let c = centre_of_mass(body);
            body.set_linvel(omega.cross(c - pivot_m).as_vec3(), true);
            body.set_angvel(omega.as_vec3(), true);
        }
    }

    /// Sets a joint's rates (rad/s; one per rotation, in the joint's order) as multibody
    /// generalized velocities; the bodies' velocities follow at the next step.
    pub fn set_joint_rates(&self, world: &mut PhysicsWorld, joint: &BodyJoint, rates: &[f64]) {
        if let Some(mb) = world.multibody_joints.get_multibody_mut(self.multibody) {
            let mut velocity = mb.generalized_velocity_mut();
            for (&(dof, sign), rate) in joint.dofs.iter().zip(rates) {
                if let Some(v) = velocity.get_mut(dof) {
                    *v = (sign * rate) as Real;
                }
            }
        }
    }

    /// The multibody coordinates of a joint's rotations, as angles (sign applied).
    fn coordinates_of(&self, mb: &rapier3d::dynamics::Multibody, joint: &BodyJoint) -> Vec<f64> {
        let Some(id) = mb
            .links()
            .position(|l| l.rigid_body_handle() == joint.child_body)
        else {
            return vec![0.0; joint.dofs.len()];
        };
        let Some(link) = mb.link(id) else {
            return vec![0.0; joint.dofs.len()];
        };
        let coords = link.joint().coords();
        joint
            .dofs
            .iter()
            .zip(&joint.axes)
            .map(|(&(_, sign), axis)| sign * f64::from(coords[*axis as usize]))
            .collect()
    }

    /// The joint's angles from the link poses: the hinge angle, or the z, x, y angles of the
    /// ball joint (with the signs of the sheet's axes), rad.
    pub fn joint_angles(&self, world: &PhysicsWorld, joint: &BodyJoint) -> Vec<f64> {
        let parent = pose_to_f64(world.bodies[joint.parent_body].position());
        let child = pose_to_f64(world.bodies[joint.child_body].position());
        let relative = parent.rotation.conjugate() * child.rotation;
        match &joint.kind {
            BodyJointKind::Hinge { axis } => vec![twist_angle(relative, *axis)],
            BodyJointKind::Ball { signs } => {
                // Mirrored axes: R = Rz(s0·a)·Rx(s1·b)·Ry(s2·c) in the parent's own axes.
                let (angles, _) = zxy_angles_and_rates(relative, DVec3::ZERO);
                (0..3).map(|k| signs[k] * angles[k]).collect()
            }
        }
    }

    /// Adds the end-stop torques of every ball joint that is outside a range (see the module
    /// docs) to its two links; call once per step after the forces were reset.
    pub fn apply_end_stops(&self, world: &mut PhysicsWorld) {
        for joint in &self.joints {
            let BodyJointKind::Ball { signs } = &joint.kind else {
                continue;
            };
            let parent = BodyMotion::of_rapier_body(&world.bodies[joint.parent_body]);
            let child = BodyMotion::of_rapier_body(&world.bodies[joint.child_body]);
            let mut torque = DVec3::ZERO;
            for (k, angle) in joint.angles.iter().enumerate() {
                let state = angle.evaluate(&parent, &child);
                let (q, rate) = (signs[k] * state.value_rad, signs[k] * state.rate_rad_per_s);
                let [lo, hi] = joint.ranges_rad[k];
                let beyond = if q > hi {
                    q - hi
                } else if q < lo {
                    q - lo
                } else {
                    continue;
                };
                let stiffening =
                    (1.0 + beyond.abs() / END_STOP_STIFFENING_RAD).min(END_STOP_MAX_STIFFENING);
                let generalized = -END_STOP_STIFFNESS_N_M_PER_RAD * beyond * stiffening
                    - END_STOP_DAMPING_N_M_S_PER_RAD * rate;
                torque += state.rate_covector * (signs[k] * generalized);
            }
            if torque != DVec3::ZERO {
                world.bodies[joint.child_body].add_torque(torque.as_vec3(), true);
                world.bodies[joint.parent_body].add_torque((-torque).as_vec3(), true);
            }
        }
    }

    /// How far the joint's angles lie outside its ranges (0 inside), rad.
    pub fn range_violation(&self, world: &PhysicsWorld, joint: &BodyJoint) -> f64 {
        self.joint_angles(world, joint)
            .iter()
            .zip(&joint.ranges_rad)
            .map(|(q, [lo, hi])| (lo - q).max(q - hi).max(0.0))
            .fold(0.0, f64::max)
    }

    /// The world position of the joint centre (from the parent link's pose), m.
    pub fn joint_centre_m(&self, world: &PhysicsWorld, joint: &BodyJoint) -> DVec3 {
        let parent = pose_to_f64(world.bodies[joint.parent_body].position());
        compose(&parent, &PoseF64::from_translation(joint.origin_m)).translation_m
    }

    /// The multibody's index in the world's multibody joint set.
    pub fn multibody(&self) -> MultibodyIndex {
        self.multibody
    }
}
