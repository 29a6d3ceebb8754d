//! Scene files: a URDF skeleton, muscles along paths on its links, what drives them, and what
//! to record; read and validated ([`SceneFile::load`]), then built into a Rapier world
//! ([`Scene::build`]), whose handles are named in [`SceneHandles`], and stepped.
//!
//! The schema (TOML; paths are relative to the scene file; every field is required unless
//! marked optional, and unknown fields are errors in every table):
//!
//! ```toml
//! description = "one-muscle benchmark rig"
//! urdf = "rig.urdf"
//! joint_model = "impulse"          # or "multibody"
//! fixed_root = true                # the URDF root links are fixed bodies
//! gravity_m_per_s2 = [0.0, 0.0, 0.0]
//! time_step_s = 0.001              # rigid step; muscles sub-step at their reference step
//! duration_s = 13.38
//! solver_iterations = 4            # Rapier substeps per rigid step (an integer, 1 to 100)
//!
//! [[muscles]]                      # `muscles = []` for none; names are unique
//! name = "soleus"
//! model = "vexat"                  # a model of the registry: mat156 | ehtm | vexat | ...
//! parameters = "../../models/catsoleus/hl2002.toml"
//! path = [ { link = "ground", point_m = [-0.0817025, 0.0, 0.0] },
//!          { link = "carriage", point_m = [0.0, 0.0, 0.0] } ]
//! [muscles.control]
//! kind = "activation"              # or "excitation"
//! waveform = "piecewise_linear"    # see below
//! time_s = [0.0, 0.949, 0.95, 13.38]
//! value = [0.0, 0.0, 1.0, 1.0]
//!
//! [[drivers]]                      # optional: kinematic drivers, of a joint ...
//! joint = "slide"                  # a prismatic or revolute URDF joint whose parent is fixed
//! waveform = "ramp"
//! from = 0.0
//! to = 0.009
//! start_s = 2.38
//! end_s = 3.38
//! # ... or of a link as a whole, from its start pose (instead of `joint`):
//! # body = "carriage", motion = "translation" (m) or "rotation" (rad), axis = [1.0, 0.0, 0.0]
//! # (with joint_model = "multibody" only the root link of a multibody can be driven)
//!
//! [[initial_joints]]               # optional: start away from the URDF's zero pose
//! joint = "slide"                  # any prismatic or revolute joint (either joint model)
//! position = 0.0                   # rad or m
//! velocity = 0.0                   # rad/s or m/s
//!
//! [probes]
//! bodies = ["carriage"]            # link names: pose every recorded step
//! joints = ["slide"]               # joint names: coordinate every recorded step
//! muscles = ["soleus"]             # muscle names: inputs, activation, force, states
//! every = 1                        # record every N rigid steps (an integer)
//! ```
//!
//! Waveforms (for controls and drivers; a table holds the fields of its waveform and no
//! other's): `hold` (`value`), `ramp` (`from`, `to`, `start_s`, `end_s`), `sine` (`offset`,
//! `amplitude`, `frequency_hz`, `start_s`), `piecewise_linear` (`time_s`, `value`: linear
//! between samples, held beyond), `csv` (`file`, `column`: a CSV with a `time_s` column and
//! unique column names, used piecewise linearly). Control values must lie in `[0, 1]`.
//!
//! A file that is not valid TOML, or does not follow the schema (an unknown, missing or stray
//! field, a value of the wrong type), is a [`SceneError::Schema`] naming the line and the
//! dotted path of the field (`muscles[0].control`); values out of range are
//! [`SceneError::Field`]s naming the table, the field and the value. [`SceneFile::to_toml`]
//! writes a scene file back in the same schema.

mod schema;
mod validate;

use std::path::{Path, PathBuf};

use muscle::curves::LinearCurveError;
use muscle::stepping::ControlKind;
use muscle::{ModelId, ModelOptions, ParamError, Registry};
use rapier3d::dynamics::{MultibodyIndex, RigidBodyHandle, RigidBodyType};
use rapier3d::math::glamx::glam::DVec3;
use rapier3d::math::{Real, Vector};
use rapier3d::prelude::PhysicsWorld;

use crate::control::ControlSource;
use crate::convert::{PoseF64, pose_to_f64};
use crate::error::ActuatorError;
use crate::path::{BodyMotion, MusclePath, PathPoint};
use crate::set::{MuscleHandle, MuscleSet};
use crate::skeleton::{
    JointHandle, JointKind, JointModel, Skeleton, SkeletonError, SkeletonJoint, compose,
};
use crate::waveform::Waveform;

/// Why a scene could not be read, built or stepped. Messages name the scene file.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The scene file cannot be read, or a field is out of range.
    #[error(transparent)]
    Field(#[from] ParamError),
    /// The scene file is not valid TOML or does not follow the schema: a field that is unknown,
    /// missing, of the wrong type, or belongs to another waveform than the table's.
    #[error("{file}: {}: {}", schema_location(*.line, .path.as_deref()), .source.message())]
    Schema {
        /// The scene file.
        file: PathBuf,
        /// The line (from 1) the TOML deserializer points at, when it points at one.
        line: Option<usize>,
        /// The dotted path of the field or table there (`muscles[0].control`; empty for the
        /// top level), or `None` when the file is not valid TOML.
        path: Option<String>,
        /// The deserializer's error (boxed: it is large).
        #[source]
        source: Box<toml::de::Error>,
    },
    /// The scene cannot be written as TOML (a path that is not UTF-8).
    #[error("{scene}: cannot be written as TOML: {source}")]
    Write {
        /// The scene file.
        scene: PathBuf,
        /// The serializer's error.
        #[source]
        source: toml::ser::Error,
    },
    /// Two muscles of the scene file have the same name.
    #[error("{scene}: [muscles[{first}]] and [muscles[{second}]] are both named `{name}`")]
    DuplicateMuscle {
        /// The scene file.
        scene: PathBuf,
        /// The name.
        name: String,
        /// The index of the first muscle of that name.
        first: usize,
        /// The index of the second.
        second: usize,
    },
    /// The URDF cannot be loaded.
    #[error("{scene}: {source}")]
    Skeleton {
        /// The scene file.
        scene: PathBuf,
        /// The loader's error.
        #[source]
        source: SkeletonError,
    },
    /// A link name that the URDF does not have.
    #[error("{scene}: {context}: the URDF has no link `{link}`")]
    UnknownLink {
        /// The scene file.
        scene: PathBuf,
        /// Where the name is used (e.g. `muscle soleus, path point 1`).
        context: String,
        /// The name.
        link: String,
    },
    /// A joint name that the URDF does not have, or one that cannot be driven.
    #[error("{scene}: {context}: {problem}")]
    Joint {
        /// The scene file.
        scene: PathBuf,
        /// Where the joint is used.
        context: String,
        /// What is wrong.
        problem: String,
    },
    /// A driver of a link that the joint model cannot move kinematically: with multibody
    /// joints, a link that is not the root of its multibody.
    #[error(
        "{scene}: {context}: link `{link}` is a link of a multibody, not its root: Rapier needs \
         it dynamic, so it cannot be driven kinematically (drive it with joint_model = \
         \"impulse\", or drive the multibody's root)"
    )]
    NotDrivable {
        /// The scene file.
        scene: PathBuf,
        /// The driver (`driver of joint `slide``).
        context: String,
        /// The driven link.
        link: String,
    },
    /// A probe naming a muscle the scene does not define.
    #[error("{scene}: [probes] muscles: no muscle `{muscle}` in the scene")]
    UnknownMuscle {
        /// The scene file.
        scene: PathBuf,
        /// The name.
        muscle: String,
    },
    /// A muscle's model cannot be built (parameter file missing or invalid).
    #[error("{scene}: muscle `{muscle}`: {source}")]
    Model {
        /// The scene file.
        scene: PathBuf,
        /// The muscle.
        muscle: String,
        /// The parameter file's error (boxed: it is large).
        #[source]
        source: Box<ParamError>,
    },
    /// A CSV waveform file that cannot be used.
    #[error("{file}: {source}")]
    Csv {
        /// The CSV file.
        file: PathBuf,
        /// What is wrong with it.
        #[source]
        source: CsvWaveformError,
    },
    /// A muscle actuator error (bad path, stepping failure).
    #[error("{scene}: {source}")]
    Actuator {
        /// The scene file.
        scene: PathBuf,
        /// The actuator's error.
        #[source]
        source: ActuatorError,
    },
}

/// The location of a [`SceneError::Schema`] message: ``line 12, `muscles[0].control` ``.
fn schema_location(line: Option<usize>, path: Option<&str>) -> String {
    let line = line.map_or_else(String::new, |l| format!("line {l}"));
    let path = match path {
        None => "not valid TOML".to_string(),
        Some("") => "top level".to_string(),
        Some(p) => format!("`{p}`"),
    };
    if line.is_empty() {
        path
    } else {
        format!("{line}, {path}")
    }
}

/// Why a CSV waveform file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CsvWaveformError {
    /// The file cannot be opened.
    #[error("cannot read: {0}")]
    Io(#[source] std::io::Error),
    /// The file cannot be read as CSV (a read error, rows of different lengths).
    #[error("not valid CSV: {0}")]
    Csv(#[source] csv::Error),
    /// The header has no column of this name.
    #[error("missing column `{0}`")]
    MissingColumn(String),
    /// The header names a column twice.
    #[error("column `{column}` appears twice in the header (again as column {index})")]
    DuplicateColumn {
        /// The name.
        column: String,
        /// The index (from 0) of its second appearance.
        index: usize,
    },
    /// A field that is not a number.
    #[error("line {line}, column `{column}`: `{text}` is not a number ({source})")]
    NotANumber {
        /// The line of the record (from 1).
        line: u64,
        /// The column.
        column: String,
        /// The field's text.
        text: String,
        /// The parser's error.
        #[source]
        source: std::num::ParseFloatError,
    },
    /// A number that is NaN or infinite.
    #[error("line {line}, column `{column}`: {value} is not a finite number")]
    NotFinite {
        /// The line of the record (from 1).
        line: u64,
        /// The column.
        column: String,
        /// The number.
        value: f64,
    },
    /// The samples do not make a piecewise-linear curve (fewer than two, decreasing times).
    #[error("the samples do not make a curve: {0}")]
    Curve(#[source] LinearCurveError),
}

/// A muscle of a scene file.
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleSpec {
    /// Its name.
    pub name: String,
    /// The model.
    pub model: ModelId,
    /// The parameter file (resolved against the scene's directory).
    pub parameters: PathBuf,
    /// Path points: link name and point in the link frame, m.
    pub path: Vec<(String, [f64; 3])>,
    /// What drives its activation or excitation.
    pub control_kind: ControlKind,
    /// The control's time course.
    pub control: Waveform,
}

/// A kinematic joint driver of a scene file.
#[derive(Debug, Clone, PartialEq)]
pub struct DriverSpec {
    /// What is driven.
    pub target: DriverTarget,
    /// The coordinate against time (rad or m).
    pub waveform: Waveform,
}

/// What a kinematic driver moves.
#[derive(Debug, Clone, PartialEq)]
pub enum DriverTarget {
    /// A prismatic or revolute URDF joint (its child link follows the joint coordinate).
    Joint(String),
    /// A link moved as a whole from its start pose: translated along, or rotated about, an
    /// axis through its frame's origin, given in its frame.
    Body {
        /// The link.
        link: String,
        /// Translation (the waveform in m) or rotation (in rad).
        rotation: bool,
        /// The unit axis in the link's frame.
        axis: [f64; 3],
    },
}

/// An initial joint coordinate and rate of a scene file, for a prismatic or revolute URDF joint
/// with either joint model: impulse joints start with their links posed and moving accordingly,
/// multibody joints with the coordinate and rate set on the multibody joint (and the links posed
/// and moving accordingly). The coordinate has the sign of [`Scene::joint_coordinate`]: a
/// rotation about, or a translation along, the URDF joint axis.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialJoint {
    /// The URDF joint (prismatic or revolute).
    pub joint: String,
    /// Its coordinate at t = 0 (rad or m).
    pub position: f64,
    /// Its rate at t = 0 (rad/s or m/s).
    pub velocity: f64,
}

/// What a scene records.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ProbeSpec {
    /// Links whose poses are recorded.
    pub bodies: Vec<String>,
    /// Joints whose coordinates are recorded.
    pub joints: Vec<String>,
    /// Muscles whose inputs, outputs and states are recorded.
    pub muscles: Vec<String>,
    /// Record every `every` rigid steps (the first record is at t = 0).
    pub every: usize,
}

/// A scene file, read and validated.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneFile {
    /// The scene file.
    pub path: PathBuf,
    /// What the scene is.
    pub description: String,
    /// The URDF (resolved against the scene's directory).
    pub urdf: PathBuf,
    /// Impulse or multibody joints.
    pub joint_model: JointModel,
    /// Whether the URDF root links are fixed.
    pub fixed_root: bool,
    /// Gravity, m/s².
    pub gravity_m_per_s2: [f64; 3],
    /// Rigid time step, s.
    pub time_step_s: f64,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Rapier solver substeps per rigid step.
    pub solver_iterations: usize,
    /// The muscles.
    pub muscles: Vec<MuscleSpec>,
    /// Kinematic joint drivers.
    pub drivers: Vec<DriverSpec>,
    /// Initial joint coordinates and rates.
    pub initial_joints: Vec<InitialJoint>,
    /// What to record.
    pub probes: ProbeSpec,
}

impl SceneFile {
    /// What is legal but unusual in this scene, one line each: a duration that is not a whole
    /// number of rigid steps (the run stops at the last step that does not pass it), a run of
    /// very many rigid steps or a rigid step below 1 µs.
    pub fn warnings(&self) -> Vec<String> {
        let mut warnings = Vec::new();
        let steps = self.duration_s / self.time_step_s;
        if (steps - (steps + 1e-9).floor()).abs() > 1e-9 * steps.max(1.0) {
            warnings.push(format!(
                "duration_s = {} s is not a whole number of rigid steps of {} s: the run stops \
                 at {} s",
                self.duration_s,
                self.time_step_s,
                (steps + 1e-9).floor() * self.time_step_s
            ));
        }
        if let Ok(Some(warning)) =
            muscle::stepping::check_run_length(self.time_step_s, self.duration_s, "duration_s")
        {
            warnings.push(warning);
        }
        warnings
    }

    /// Reads and validates the scene file at `path` (not yet the URDF or parameter files; see
    /// [`Scene::build`]); its muscles' models are those of [`Registry::builtin`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SceneError> {
        Self::load_in(path, &Registry::builtin())
    }

    /// [`SceneFile::load`] with the models of `registry`.
    pub fn load_in(path: impl AsRef<Path>, registry: &Registry) -> Result<Self, SceneError> {
        let path = path.as_ref();
        Self::parse_in(&muscle::params::read_text(path)?, path, registry)
    }

    /// Validates `text` as the contents of the scene file `path` (named in messages; its
    /// directory is the one relative paths are resolved against, and a CSV waveform's file is
    /// read); its muscles' models are those of `registry`.
    pub fn parse_in(
        text: &str,
        path: impl Into<PathBuf>,
        registry: &Registry,
    ) -> Result<Self, SceneError> {
        let path = path.into();
        let raw: schema::RawScene = toml::from_str(text).map_err(|source| {
            let span = source.span();
            SceneError::Schema {
                line: span
                    .as_ref()
                    .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1),
                path: match span {
                    Some(s) => schema::path_at(text, s),
                    None => toml::de::DeTable::parse(text).ok().map(|_| String::new()),
                },
                file: path.clone(),
                source: Box::new(source),
            }
        })?;
        validate::scene_file(raw, path, registry)
    }

    /// The scene file as TOML, in the schema [`SceneFile::load`] reads: a curve (a
    /// `piecewise_linear` or `csv` waveform) is written as a `piecewise_linear` waveform of its
    /// samples, and paths as they are held. Loading resolves relative paths against the
    /// directory of the file read, so write absolute paths, or paths relative to where the
    /// text will be saved.
    pub fn to_toml(&self) -> Result<String, SceneError> {
        toml::to_string(&validate::raw_scene(self)).map_err(|source| SceneError::Write {
            scene: self.path.clone(),
            source,
        })
    }
}

/// Poses the links for the scene's initial joint coordinates and gives them the velocities of
/// the initial joint rates, walking the joint tree from its roots (joints not listed stay at
/// coordinate 0 and rate 0).
///
/// With impulse joints the bodies are placed directly. With multibody joints the coordinate
/// and rate are set on the multibody joint of the child link (its reduced coordinates, which
/// Rapier integrates), forward kinematics places the bodies, and the bodies are given the
/// velocities of the joint rates, so that poses and velocities agree before the first step.
fn place_initial_joints(
    file: &SceneFile,
    skeleton: &Skeleton,
    world: &mut PhysicsWorld,
) -> Result<(), SceneError> {
    if file.initial_joints.is_empty() {
        return Ok(());
    }
    let error = |context: String, problem: String| SceneError::Joint {
        scene: file.path.clone(),
        context,
        problem,
    };
    let mut listed: Vec<(&SkeletonJoint, &InitialJoint)> = Vec::new();
    for initial in &file.initial_joints {
        match skeleton.joint(&initial.joint) {
            None => {
                return Err(error(
                    "[[initial_joints]]".to_string(),
                    format!("the URDF has no joint `{}`", initial.joint),
                ));
            }
            Some(j) if j.kind == JointKind::Other => {
                return Err(error(
                    format!("initial coordinate of joint `{}`", initial.joint),
                    "only prismatic and revolute joints have a coordinate".to_string(),
                ));
            }
            // A joint listed twice starts as its first entry says (as the tree walk reads it).
            Some(j) if listed.iter().any(|(l, _)| l.name == j.name) => {}
            Some(j) => listed.push((j, initial)),
        }
    }
    // Multibody joints: find every degree of freedom before changing anything.
    let mut dofs = Vec::new();
    if file.joint_model == JointModel::Multibody {
        for (joint, initial) in &listed {
            let dof = multibody_dof(skeleton, joint, world).map_err(|problem| {
                error(
                    format!("initial coordinate of joint `{}`", initial.joint),
                    problem,
                )
            })?;
            dofs.push((dof, *initial));
        }
    }
    // Pose, origin velocity and angular velocity of every link, roots first.
    let mut known: Vec<(String, PoseF64, DVec3, DVec3)> = skeleton
        .links()
        .iter()
        .filter(|(name, _)| !skeleton.joints().iter().any(|j| &j.child == name))
        .map(|(name, body)| {
            let m = BodyMotion::of_rapier_body(&world.bodies[*body]);
            (
                name.clone(),
                m.pose,
                m.velocity_at(m.pose.translation_m),
                m.angular_velocity_rad_per_s,
            )
        })
        .collect();
    let mut pending: Vec<&SkeletonJoint> = skeleton.joints().iter().collect();
    while !pending.is_empty() {
        let before = pending.len();
        pending.retain(|joint| {
            let Some(parent) = known.iter().find(|(n, ..)| *n == joint.parent).cloned() else {
                return true;
            };
            let (_, parent_pose, parent_v, parent_w) = parent;
            let initial = file.initial_joints.iter().find(|i| i.joint == joint.name);
            let (q, rate) = initial.map_or((0.0, 0.0), |i| (i.position, i.velocity));
            let pose = compose(&parent_pose, &joint.child_in_parent(q));
            let axis = parent_pose.rotation * (joint.origin.rotation * joint.axis);
            let (relative_v, relative_w) = match joint.kind {
                JointKind::Prismatic => (axis * rate, DVec3::ZERO),
                JointKind::Revolute => (DVec3::ZERO, axis * rate),
                JointKind::Other => (DVec3::ZERO, DVec3::ZERO),
            };
            let v = parent_v
                + parent_w.cross(pose.translation_m - parent_pose.translation_m)
                + relative_v;
            known.push((joint.child.clone(), pose, v, parent_w + relative_w));
            false
        });
        if pending.len() == before {
            break; // joints whose parent is not a link: left where the URDF put them
        }
    }
    if file.joint_model == JointModel::Multibody {
        // The reduced coordinates and rates, then the bodies from forward kinematics.
        let mut multibodies: Vec<MultibodyIndex> = Vec::new();
        for (dof, initial) in &dofs {
            let Some(multibody) = world.multibody_joints.get_multibody_mut(dof.multibody) else {
                continue; // found by `multibody_dof` just above
            };
            let mut displacement = vec![0.0; multibody.ndofs()];
            let current = multibody
                .link(dof.link)
                .map_or(0.0, |link| link.joint().coords()[dof.axis]);
            if let Some(d) = displacement.get_mut(dof.assembly) {
                *d = (initial.position - f64::from(current)) as Real;
            }
            multibody.apply_displacements(&displacement);
            if let Some(rate) = multibody.generalized_velocity_mut().get_mut(dof.assembly) {
                *rate = initial.velocity as Real;
            }
            if !multibodies.contains(&dof.multibody) {
                multibodies.push(dof.multibody);
            }
        }
        for index in multibodies {
            if let Some(multibody) = world.multibody_joints.get_multibody_mut(index) {
                multibody.forward_kinematics(&world.bodies, true);
                multibody.update_rigid_bodies(&mut world.bodies, true);
            }
        }
    }
    for (name, pose, v, w) in &known {
        let Some(handle) = skeleton.link(name) else {
            continue;
        };
        let body = &mut world.bodies[handle];
        if body.is_fixed() {
            continue;
        }
        if file.joint_model == JointModel::Impulse {
            body.set_position(pose.to_rapier(), true);
            body.recompute_mass_properties_from_colliders(&world.colliders);
        }
        let com = BodyMotion::of_rapier_body(body).reference_point_m;
        let linvel = *v + w.cross(com - pose.translation_m);
        body.set_linvel(linvel.as_vec3(), true);
        body.set_angvel(w.as_vec3(), true);
    }
    Ok(())
}

/// Where a URDF joint's coordinate lives in a Rapier multibody.
#[derive(Debug, Clone, Copy)]
struct MultibodyDof {
    /// The multibody.
    multibody: MultibodyIndex,
    /// The child link's id in the multibody.
    link: usize,
    /// The index of the free axis in the joint's spatial coordinates (0 = `LinX`, 3 = `AngX`).
    axis: usize,
    /// The index of the degree of freedom in the multibody's generalized velocities.
    assembly: usize,
}

/// Finds the multibody degree of freedom of `joint` (prismatic or revolute): the multibody
/// joint that carries its child link from its parent link, whose single free axis is the joint
/// frame's x axis, the URDF axis (`rapier3d-urdf` builds the joint frames so), with the sign of
/// [`SkeletonJoint::coordinate`]. Brings the multibody's root type up to date first, so that the
/// degree-of-freedom indices are final (a fixed root drops its free-joint coordinates).
fn multibody_dof(
    skeleton: &Skeleton,
    joint: &SkeletonJoint,
    world: &mut PhysicsWorld,
) -> Result<MultibodyDof, String> {
    let body = |name: &str| {
        skeleton
            .link(name)
            .ok_or_else(|| format!("the URDF has no link `{name}`"))
    };
    let (parent, child) = (body(&joint.parent)?, body(&joint.child)?);
    let not_a_joint = || {
        format!(
            "no multibody joint connects link `{}` to link `{}`",
            joint.child, joint.parent
        )
    };
    let id = *world
        .multibody_joints
        .rigid_body_link(child)
        .ok_or_else(not_a_joint)?;
    let multibody = world
        .multibody_joints
        .get_multibody_mut(id.multibody)
        .ok_or_else(not_a_joint)?;
    // Forward kinematics needs every link's body, and every link but the root dynamic.
    for (i, link) in multibody.links().enumerate() {
        match world.bodies.get(link.rigid_body_handle()) {
            Some(b) if i == 0 || b.is_dynamic() => {}
            _ => {
                return Err(format!(
                    "the multibody of link `{}` has a link whose body is missing or not dynamic",
                    joint.child
                ));
            }
        }
    }
    multibody.forward_kinematics(&world.bodies, true);
    let link = multibody.link(id.id).ok_or_else(not_a_joint)?;
    let parent_body = link
        .parent_id()
        .and_then(|p| multibody.link(p))
        .map(|p| p.rigid_body_handle());
    if parent_body != Some(parent) {
        return Err(not_a_joint());
    }
    let axis = match joint.kind {
        JointKind::Prismatic => 0,
        _ => 3,
    };
    let free = !link.joint().data.locked_axes.bits() & 0b11_1111;
    if free != 1 << axis || link.joint().ndofs() != 1 {
        return Err(format!(
            "the multibody joint of link `{}` is not a single {} degree of freedom",
            joint.child,
            if axis == 0 {
                "translational"
            } else {
                "rotational"
            }
        ));
    }
    Ok(MultibodyDof {
        multibody: id.multibody,
        link: id.id,
        axis,
        assembly: link.assembly_id(),
    })
}

/// A kinematic joint driver, built.
#[derive(Debug, Clone)]
struct Driver {
    joint: SkeletonJoint,
    parent_pose: PoseF64,
    child: RigidBodyHandle,
    waveform: Waveform,
}

impl Driver {
    /// Exact pose and velocity of the child link at `time_s`.
    fn motion(&self, time_s: f64) -> BodyMotion {
        let q = self.waveform.value(time_s);
        let rate = self.waveform.derivative(time_s);
        let pose = compose(&self.parent_pose, &self.joint.child_in_parent(q));
        let axis_world = self.parent_pose.rotation * (self.joint.origin.rotation * self.joint.axis);
        match self.joint.kind {
            JointKind::Prismatic => BodyMotion::exact(pose, axis_world * rate, DVec3::ZERO),
            _ => BodyMotion::exact(pose, DVec3::ZERO, axis_world * rate),
        }
    }
}

/// The handles of a built scene by name: its muscles in the [`MuscleSet`] (in file order),
/// its links' rigid bodies and its URDF joints' Rapier joints (in URDF order), in the
/// [`Scene::world`]'s sets.
///
/// ```
/// use muscle::ModelOptions;
/// use rapier_actuator::skeleton::JointHandle;
/// use rapier_actuator::{Scene, SceneFile};
///
/// let file = SceneFile::load(concat!(
///     env!("CARGO_MANIFEST_DIR"),
///     "/../../scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml"
/// ))?;
/// let scene = Scene::build(file, &ModelOptions::default())?;
/// let handles = scene.handles();
/// // The muscle, in the scene's muscle set.
/// let soleus = handles.muscle("soleus").ok_or("no soleus")?;
/// assert_eq!(scene.muscles()[soleus].name(), "soleus");
/// // The carriage's rigid body, in the world's bodies: the driver holds it kinematic.
/// let carriage = handles.link("carriage").ok_or("no carriage")?;
/// assert!(scene.world.bodies[carriage].is_kinematic());
/// // The slide joint, an impulse joint between the ground and the carriage.
/// let Some(JointHandle::Impulse(slide)) = handles.joint("slide") else {
///     return Err("the slide is an impulse joint".into());
/// };
/// let joint = scene.world.impulse_joints.get(slide).ok_or("no slide joint")?;
/// assert_eq!(joint.body2(), carriage);
/// assert_eq!(Some(joint.body1()), handles.link("ground"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct SceneHandles {
    muscles: Vec<(String, MuscleHandle)>,
    links: Vec<(String, RigidBodyHandle)>,
    joints: Vec<(String, JointHandle)>,
}

impl SceneHandles {
    /// The handle of the muscle called `name`.
    pub fn muscle(&self, name: &str) -> Option<MuscleHandle> {
        find(&self.muscles, name)
    }

    /// The rigid body of the link called `name`.
    pub fn link(&self, name: &str) -> Option<RigidBodyHandle> {
        find(&self.links, name)
    }

    /// The Rapier joint of the URDF joint called `name`.
    pub fn joint(&self, name: &str) -> Option<JointHandle> {
        find(&self.joints, name)
    }

    /// The muscles' names and handles, in file order.
    pub fn muscles(&self) -> &[(String, MuscleHandle)] {
        &self.muscles
    }

    /// The links' names and rigid bodies, in URDF order.
    pub fn links(&self) -> &[(String, RigidBodyHandle)] {
        &self.links
    }

    /// The URDF joints' names and Rapier joints, in URDF order.
    pub fn joints(&self) -> &[(String, JointHandle)] {
        &self.joints
    }
}

fn find<H: Copy>(named: &[(String, H)], name: &str) -> Option<H> {
    named.iter().find(|(n, _)| n == name).map(|(_, h)| *h)
}

/// A scene built into a Rapier world, ready to step.
pub struct Scene {
    file: SceneFile,
    /// The Rapier world (public, as Rapier's own `PhysicsWorld` fields are).
    pub world: PhysicsWorld,
    skeleton: Skeleton,
    muscles: MuscleSet,
    handles: SceneHandles,
    step: usize,
}

impl Scene {
    /// Loads the URDF, builds every muscle's model from its parameter file, checks every name,
    /// and places driven links at their start poses; [`Scene::handles`] then names every
    /// muscle, link and joint handle.
    pub fn build(file: SceneFile, options: &ModelOptions) -> Result<Self, SceneError> {
        let scene = file.path.clone();
        let mut world = PhysicsWorld::new();
        let [gx, gy, gz] = file.gravity_m_per_s2;
        world.gravity = Vector::new(gx as f32, gy as f32, gz as f32);
        world.integration_parameters.dt = file.time_step_s as f32;
        world.integration_parameters.num_solver_iterations = file.solver_iterations;
        let skeleton = Skeleton::load(
            &file.urdf,
            file.joint_model,
            file.fixed_root,
            &mut world.bodies,
            &mut world.colliders,
            &mut world.impulse_joints,
            &mut world.multibody_joints,
        )
        .map_err(|source| SceneError::Skeleton {
            scene: scene.clone(),
            source,
        })?;
        let link = |name: &str, context: String| {
            skeleton.link(name).ok_or_else(|| SceneError::UnknownLink {
                scene: scene.clone(),
                context,
                link: name.to_string(),
            })
        };
        place_initial_joints(&file, &skeleton, &mut world)?;
        // Drivers next, so muscles see the driven poses.
        let mut drivers = Vec::new();
        for d in &file.drivers {
            let (joint, parent_pose, child) = match &d.target {
                DriverTarget::Joint(name) => {
                    let context = format!("driver of joint `{name}`");
                    let joint_error = |problem: String| SceneError::Joint {
                        scene: scene.clone(),
                        context: context.clone(),
                        problem,
                    };
                    let joint = skeleton
                        .joint(name)
                        .ok_or_else(|| joint_error(format!("the URDF has no joint `{name}`")))?
                        .clone();
                    if joint.kind == JointKind::Other {
                        return Err(joint_error(
                            "only prismatic and revolute joints can be driven".into(),
                        ));
                    }
                    let parent = link(&joint.parent, context.clone())?;
                    let child = link(&joint.child, context.clone())?;
                    if !world.bodies[parent].is_fixed() {
                        return Err(joint_error(format!(
                            "its parent link `{}` must be fixed (set fixed_root, or drive the parent's own joint)",
                            joint.parent
                        )));
                    }
                    let [lower, upper] = joint.limits;
                    let (from, to) = d.waveform.range();
                    let slack = 1e-9 * lower.abs().max(upper.abs()).max(1.0);
                    // A URDF joint without limits reads [0, 0].
                    if lower < upper && (from < lower - slack || to > upper + slack) {
                        return Err(joint_error(format!(
                            "the driver moves it over [{from}, {to}], beyond the joint's URDF \
                             limits [{lower}, {upper}]"
                        )));
                    }
                    (joint, pose_to_f64(world.bodies[parent].position()), child)
                }
                DriverTarget::Body {
                    link: name,
                    rotation,
                    axis,
                } => {
                    // A virtual joint from the link's start pose, about or along its own axis.
                    let body = link(name, format!("driver of body `{name}`"))?;
                    let joint = SkeletonJoint {
                        name: format!("driver of body `{name}`"),
                        kind: if *rotation {
                            JointKind::Revolute
                        } else {
                            JointKind::Prismatic
                        },
                        parent: name.clone(),
                        child: name.clone(),
                        origin: PoseF64::IDENTITY,
                        axis: DVec3::from_array(*axis),
                        limits: [0.0, 0.0],
                    };
                    (joint, pose_to_f64(world.bodies[body].position()), body)
                }
            };
            // Rapier requires every multibody link but the root (link 0) to be dynamic.
            if world
                .multibody_joints
                .rigid_body_link(child)
                .is_some_and(|link| link.id != 0)
            {
                return Err(SceneError::NotDrivable {
                    scene: scene.clone(),
                    context: match &d.target {
                        DriverTarget::Joint(name) => format!("driver of joint `{name}`"),
                        DriverTarget::Body { link, .. } => format!("driver of body `{link}`"),
                    },
                    link: joint.child.clone(),
                });
            }
            let driver = Driver {
                joint,
                parent_pose,
                child,
                waveform: d.waveform.clone(),
            };
            let start = driver.motion(0.0).pose.to_rapier();
            let body = &mut world.bodies[child];
            body.set_body_type(RigidBodyType::KinematicPositionBased, true);
            body.set_position(start, true);
            drivers.push(driver);
        }
        let mut muscles = MuscleSet::new();
        let mut muscle_handles: Vec<(String, MuscleHandle)> = Vec::new();
        for m in &file.muscles {
            let mut points = Vec::new();
            for (i, (link_name, local)) in m.path.iter().enumerate() {
                let body = link(link_name, format!("muscle `{}`, path point {i}", m.name))?;
                points.push(PathPoint::fixed(body, DVec3::from_array(*local)));
            }
            let model_error = |source: ParamError| SceneError::Model {
                scene: scene.clone(),
                muscle: m.name.clone(),
                source: Box::new(source),
            };
            // The file may hold the built-in models' tables and the one of its muscle's model.
            let tables = Registry::builtin().including(m.model);
            let parameters = muscle::params::ParameterFile::load_in(&m.parameters, &tables)
                .map_err(model_error)?;
            let model = m.model.build(&parameters, options).map_err(model_error)?;
            let path = MusclePath::new(&m.name, points, &world.bodies).map_err(|source| {
                SceneError::Actuator {
                    scene: scene.clone(),
                    source,
                }
            })?;
            let control = ControlSource::Waveform {
                kind: m.control_kind,
                waveform: m.control.clone(),
            };
            let handle = muscles.insert(crate::actuator::MuscleActuator::new(
                m.name.clone(),
                path,
                model,
                control,
            ));
            muscle_handles.push((m.name.clone(), handle));
        }
        for name in &file.probes.bodies {
            link(name, "[probes] bodies".to_string())?;
        }
        for name in &file.probes.joints {
            if skeleton.joint(name).is_none() {
                return Err(SceneError::Joint {
                    scene: scene.clone(),
                    context: "[probes] joints".to_string(),
                    problem: format!("the URDF has no joint `{name}`"),
                });
            }
        }
        for name in &file.probes.muscles {
            if !muscle_handles.iter().any(|(n, _)| n == name) {
                return Err(SceneError::UnknownMuscle {
                    scene: scene.clone(),
                    muscle: name.clone(),
                });
            }
        }
        // The set moves the driven links and gives every muscle their exact motion.
        for driver in drivers {
            let child = driver.child;
            muscles.drive(child, move |time_s| driver.motion(time_s));
        }
        let handles = SceneHandles {
            muscles: muscle_handles,
            links: skeleton.links().to_vec(),
            joints: skeleton.joint_handles().to_vec(),
        };
        let mut built = Self {
            file,
            world,
            skeleton,
            muscles,
            handles,
            step: 0,
        };
        let (bodies, colliders) = (&mut built.world.bodies, &built.world.colliders);
        built
            .muscles
            .initialize(bodies, colliders)
            .map_err(|source| SceneError::Actuator { scene, source })?;
        Ok(built)
    }

    /// The scene file.
    pub fn file(&self) -> &SceneFile {
        &self.file
    }

    /// The skeleton (link and joint names).
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// The muscles.
    pub fn muscles(&self) -> &MuscleSet {
        &self.muscles
    }

    /// The handles of the scene's muscles, links and joints by name.
    pub fn handles(&self) -> &SceneHandles {
        &self.handles
    }

    /// Number of rigid steps taken.
    pub fn steps_taken(&self) -> usize {
        self.step
    }

    /// Number of rigid steps in the scene's duration.
    pub fn total_steps(&self) -> usize {
        (self.file.duration_s / self.file.time_step_s + 1e-9).floor() as usize
    }

    /// Time of the scene, s.
    pub fn time_s(&self) -> f64 {
        self.step as f64 * self.file.time_step_s
    }

    /// Initialises the muscles at the start poses and time, so that their outputs at the
    /// start time can be read before the first step ([`Scene::step`] does it itself when
    /// needed).
    pub fn initialize_muscles(&mut self) -> Result<(), SceneError> {
        let t = self.time_s();
        self.muscles.set_time_s(t);
        self.muscles
            .initialize(&mut self.world.bodies, &self.world.colliders)
            .map_err(|source| SceneError::Actuator {
                scene: self.file.path.clone(),
                source,
            })
    }

    /// One rigid step: the muscles' sub-steps and loads (drivers' exact motion included), the
    /// rigid step, the loads taken off and the driven links placed at their drivers' poses.
    pub fn step(&mut self) -> Result<(), SceneError> {
        // Time as n·dt, so that it does not drift by repeated addition.
        let t = self.time_s();
        self.muscles.set_time_s(t);
        let (bodies, colliders) = (&mut self.world.bodies, &self.world.colliders);
        self.muscles
            .begin_step(bodies, colliders, self.file.time_step_s)
            .map_err(|source| SceneError::Actuator {
                scene: self.file.path.clone(),
                source,
            })?;
        self.world.step();
        self.muscles.end_step(&mut self.world.bodies);
        self.step += 1;
        Ok(())
    }

    /// The pose of a link's body in `f64` (widened from Rapier), or `None` for an unknown link.
    pub fn link_pose(&self, link: &str) -> Option<PoseF64> {
        let handle = self.skeleton.link(link)?;
        Some(pose_to_f64(self.world.bodies[handle].position()))
    }

    /// The coordinate of a joint (rad or m) from its links' current poses.
    pub fn joint_coordinate(&self, joint: &str) -> Option<f64> {
        let j = self.skeleton.joint(joint)?;
        let parent = self.link_pose(&j.parent)?;
        let child = self.link_pose(&j.child)?;
        Some(j.coordinate(&parent, &child))
    }
}
