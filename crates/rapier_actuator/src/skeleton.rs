//! Skeletons from URDF: the bodies and joints of `rapier3d-urdf`, with the link and joint names
//! a scene refers to.

use std::path::{Path, PathBuf};

use rapier3d::dynamics::{
    ImpulseJointHandle, ImpulseJointSet, MultibodyJointHandle, MultibodyJointSet, RigidBodyBuilder,
    RigidBodyHandle, RigidBodySet,
};
use rapier3d::geometry::ColliderSet;
use rapier3d::math::glamx::glam::{DQuat, DVec3, EulerRot};
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};

use crate::convert::PoseF64;

mod urdf_rules;

pub use urdf_rules::TRIANGLE_TOLERANCE;

/// How the URDF joints become Rapier joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointModel {
    /// Impulse joints: full coordinates, constraints solved with impulses.
    Impulse,
    /// Multibody joints: reduced coordinates.
    Multibody,
}

/// The Rapier joint that a URDF joint became.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointHandle {
    /// An impulse joint ([`JointModel::Impulse`]), in the `ImpulseJointSet`.
    Impulse(ImpulseJointHandle),
    /// A multibody joint ([`JointModel::Multibody`]), in the `MultibodyJointSet`.
    Multibody(MultibodyJointHandle),
}

/// The type of a URDF joint, as far as drivers and probes need it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (`revolute` or `continuous`).
    Revolute,
    /// Translation along the axis.
    Prismatic,
    /// Anything else (fixed, floating, planar, spherical).
    Other,
}

/// A joint of the skeleton.
#[derive(Debug, Clone, PartialEq)]
pub struct SkeletonJoint {
    /// The URDF joint name.
    pub name: String,
    /// Its type.
    pub kind: JointKind,
    /// The parent link's name.
    pub parent: String,
    /// The child link's name.
    pub child: String,
    /// The joint frame in the parent link's frame (the URDF `<origin>`).
    pub origin: PoseF64,
    /// The unit joint axis in the joint frame.
    pub axis: DVec3,
    /// The URDF lower and upper limits (rad or m; both 0 when the URDF gives none).
    pub limits: [f64; 2],
}

impl SkeletonJoint {
    /// The child link's frame in the parent link's frame at joint coordinate `q`
    /// (rad for a revolute joint, m for a prismatic one).
    pub fn child_in_parent(&self, q: f64) -> PoseF64 {
        let motion = match self.kind {
            JointKind::Revolute => PoseF64 {
                rotation: DQuat::from_axis_angle(self.axis, q),
                translation_m: DVec3::ZERO,
            },
            JointKind::Prismatic => PoseF64::from_translation(self.axis * q),
            JointKind::Other => PoseF64::IDENTITY,
        };
        compose(&self.origin, &motion)
    }

    /// The joint coordinate that puts `child` at its pose relative to `parent`: the angle about
    /// the axis of the relative rotation, or the displacement along the axis.
    pub fn coordinate(&self, parent: &PoseF64, child: &PoseF64) -> f64 {
        let frame = compose(parent, &self.origin);
        let inverse = frame.rotation.inverse();
        match self.kind {
            JointKind::Revolute => {
                let relative = inverse * child.rotation;
                let along = DVec3::new(relative.x, relative.y, relative.z).dot(self.axis);
                2.0 * along.atan2(relative.w)
            }
            JointKind::Prismatic => {
                (inverse * (child.translation_m - frame.translation_m)).dot(self.axis)
            }
            JointKind::Other => 0.0,
        }
    }
}

/// `a ∘ b`: the pose `b` expressed in the frame of which `a` is a pose.
pub fn compose(a: &PoseF64, b: &PoseF64) -> PoseF64 {
    PoseF64 {
        rotation: a.rotation * b.rotation,
        translation_m: a.rotation * b.translation_m + a.translation_m,
    }
}

/// Why a URDF could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SkeletonError {
    /// The URDF file cannot be read.
    #[error("{file}: cannot read the URDF: {source}")]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The URDF file is not valid URDF XML.
    #[error("{file}: not a valid URDF: {source}")]
    Urdf {
        /// The file.
        file: PathBuf,
        /// The parser's error (boxed: it is large).
        #[source]
        source: Box<urdf_rs::UrdfError>,
    },
    /// The URDF parses but breaks a rule of [`Skeleton::load`] (link graph, masses, inertias).
    #[error("{file}: {element}: {problem}")]
    Invalid {
        /// The file.
        file: PathBuf,
        /// The link or joint, e.g. ``joint `knee_r` ``.
        element: String,
        /// What is wrong, with the value and the rule.
        problem: String,
    },
}

/// A skeleton loaded from URDF into Rapier sets.
#[derive(Debug, Clone)]
pub struct Skeleton {
    links: Vec<(String, RigidBodyHandle)>,
    joints: Vec<SkeletonJoint>,
    /// The Rapier joints, by URDF joint name, in URDF order.
    joint_handles: Vec<(String, JointHandle)>,
}

impl Skeleton {
    /// Loads `urdf` into the sets. Every link becomes a body (links that are pure frames are
    /// kept, so attachment frames can be named); `fixed_root` makes the root links fixed.
    ///
    /// The file is read with `urdf-rs` and checked before `rapier3d-urdf` builds anything: link
    /// and joint names unique, joints between existing, distinct links forming a tree, masses
    /// finite and non-negative, the inertia of a link with mass positive definite and
    /// physical (its principal moments satisfy the triangle inequality); see
    /// [`SkeletonError::Invalid`].
    pub fn load(
        urdf: &Path,
        joint_model: JointModel,
        fixed_root: bool,
        bodies: &mut RigidBodySet,
        colliders: &mut ColliderSet,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
    ) -> Result<Self, SkeletonError> {
        let options = UrdfLoaderOptions {
            make_roots_fixed: fixed_root,
            squeeze_empty_fixed_links: false,
            rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
            ..UrdfLoaderOptions::default()
        };
        let text = std::fs::read_to_string(urdf).map_err(|source| SkeletonError::Read {
            file: urdf.to_path_buf(),
            source,
        })?;
        let raw = urdf_rs::read_from_string(&text).map_err(|source| SkeletonError::Urdf {
            file: urdf.to_path_buf(),
            source: Box::new(source),
        })?;
        urdf_rules::check(&raw, urdf)?;
        let mesh_dir = urdf.parent().unwrap_or(Path::new("."));
        let robot = UrdfRobot::from_robot(&raw, options, mesh_dir);
        let link_indices: Vec<usize> = robot.links.iter().map(|l| l.urdf_link_index).collect();
        // The Rapier joints by index of their URDF joint.
        let joint_indices: Vec<usize> = robot.joints.iter().map(|j| j.urdf_joint_index).collect();
        let (handles, joint_handles): (_, Vec<Option<JointHandle>>) = match joint_model {
            JointModel::Impulse => {
                let inserted = robot.insert_using_impulse_joints(bodies, colliders, impulse_joints);
                let joints = inserted
                    .joints
                    .iter()
                    .map(|j| Some(JointHandle::Impulse(j.joint)))
                    .collect();
                (inserted.links, joints)
            }
            JointModel::Multibody => {
                let inserted = robot.insert_using_multibody_joints(
                    bodies,
                    colliders,
                    multibody_joints,
                    UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
                );
                let joints = inserted
                    .joints
                    .iter()
                    .map(|j| j.joint.map(JointHandle::Multibody))
                    .collect();
                (inserted.links, joints)
            }
        };
        let mut joint_handles: Vec<(usize, JointHandle)> = joint_indices
            .iter()
            .zip(joint_handles)
            .filter_map(|(&i, h)| Some((i, h?)))
            .collect();
        joint_handles.sort_by_key(|(i, _)| *i);
        let joint_handles = joint_handles
            .into_iter()
            .map(|(i, h)| (raw.joints[i].name.clone(), h))
            .collect();
        let links = link_indices
            .iter()
            .zip(&handles)
            .map(|(&i, h)| (raw.links[i].name.clone(), h.body))
            .collect();
        let joints = raw
            .joints
            .iter()
            .map(|j| {
                let [x, y, z] = *j.axis.xyz;
                let axis = DVec3::new(x, y, z);
                let [roll, pitch, yaw] = *j.origin.rpy;
                let [ox, oy, oz] = *j.origin.xyz;
                SkeletonJoint {
                    name: j.name.clone(),
                    kind: match j.joint_type {
                        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                            JointKind::Revolute
                        }
                        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                        _ => JointKind::Other,
                    },
                    parent: j.parent.link.clone(),
                    child: j.child.link.clone(),
                    origin: PoseF64 {
                        rotation: DQuat::from_euler(EulerRot::ZYX, yaw, pitch, roll),
                        translation_m: DVec3::new(ox, oy, oz),
                    },
                    axis: if axis.length() > 0.0 {
                        axis.normalize()
                    } else {
                        DVec3::X
                    },
                    limits: [j.limit.lower, j.limit.upper],
                }
            })
            .collect();
        Ok(Self {
            links,
            joints,
            joint_handles,
        })
    }

    /// The body of the link called `name`.
    pub fn link(&self, name: &str) -> Option<RigidBodyHandle> {
        self.links.iter().find(|(n, _)| n == name).map(|(_, h)| *h)
    }

    /// The link names and bodies, in URDF order.
    pub fn links(&self) -> &[(String, RigidBodyHandle)] {
        &self.links
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&SkeletonJoint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The joints, in URDF order.
    pub fn joints(&self) -> &[SkeletonJoint] {
        &self.joints
    }

    /// The Rapier joints by URDF joint name, in URDF order (a URDF joint that Rapier could not
    /// insert as a multibody joint, closing a loop, has none).
    pub fn joint_handles(&self) -> &[(String, JointHandle)] {
        &self.joint_handles
    }
}
