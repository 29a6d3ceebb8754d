//! Human scene files (`scenes/human/*.toml`): the body files, the step, the initial posture,
//! and either a frontal sled (pulse, seat, belts) or a fall (floor, perturbation).
//!
//! ```toml
//! description = "Frontal sled, 2.5 g"
//! body = "body.urdf"               # paths relative to the scene file
//! joints = "joints.toml"
//! muscles = "muscles.toml"
//! models = "../../models/human"    # one parameter file per muscle, <name without _r/_l>.toml
//! time_step_s = 0.0005             # rigid step, a whole multiple of every model's step
//! duration_s = 0.3
//! solver_iterations = 4
//! joint_damping_n_m_s_per_rad = 0.0
//! ground_friction = 0.6            # floor (and seat) Coulomb friction coefficient
//!
//! [posture]                        # joint angles, rad: a number for a hinge,
//! hip_r = [1.4, 0.0, 0.0]          # [z, x, y] for a ball joint (the joints.toml order)
//! knee_r = -1.4
//!
//! [sled]                           # or [fall]
//! peak_acceleration_g = 2.5
//! pulse_duration_s = 0.0854
//! onset_s = 0.02
//! ...
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::HumanSceneError;

/// A joint angle of the posture: one number for a hinge, three (z, x, y) for a ball joint.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PostureAngle {
    /// A hinge angle, rad.
    Hinge(f64),
    /// The z, x, y angles of a ball joint, rad.
    Ball([f64; 3]),
}

/// A point on a link (or on the sled, link name `sled`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandPoint {
    /// The link, or `sled`.
    pub link: String,
    /// The point in the link frame (the sled frame is the world frame at t = 0), m.
    pub point_m: [f64; 3],
}

/// A belt band: a tension-only spring-damper along a polyline of points.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandSpec {
    /// Its name (`lap`, `shoulder`).
    pub name: String,
    /// The points: an anchor on the sled, points on the body, an anchor on the sled.
    pub path: Vec<BandPoint>,
}

/// The belts of the sled.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeltSpec {
    /// Stiffness of each band over its whole length, N/m.
    pub stiffness_n_per_m: f64,
    /// Damping of each band, N·s/m (acts only while the band is taut).
    pub damping_n_s_per_m: f64,
    /// Tension of each band at its initial length, N.
    pub pretension_n: f64,
    /// The bands.
    pub band: Vec<BandSpec>,
}

/// A frontal sled: a kinematically driven base with a rigid seat and footrest.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SledSpec {
    /// Peak of the half-sine sled acceleration, g (9.80665 m/s²).
    pub peak_acceleration_g: f64,
    /// Duration of the half-sine, s.
    pub pulse_duration_s: f64,
    /// Time of pulse onset, s (the occupant sits still on the sled before it).
    pub onset_s: f64,
    /// Height of the pelvis origin in the sled frame, m (the seat is built under the body).
    pub pelvis_height_m: f64,
    /// Rearward (posterior) tilt of the pelvis, rad: a rotation about +z.
    pub pelvis_tilt_rad: f64,
    /// Seat-pan, seat-back and footrest friction coefficient.
    pub seat_friction: f64,
    /// Inclination of the seat back behind the vertical, rad.
    pub seat_back_angle_rad: f64,
    /// The belts.
    pub belts: BeltSpec,
}

/// Which way the body falls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FallDirection {
    /// Towards the subject's right (+z), onto the right hip.
    Sideways,
    /// Backwards (−x).
    Backward,
}

/// A fall from standing onto a rigid floor.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FallSpec {
    /// The direction.
    pub direction: FallDirection,
    /// Initial lean of the whole body about the pivot edge of the feet, rad.
    pub lean_rad: f64,
    /// Initial angular velocity of the whole body about that edge, rad/s.
    pub angular_velocity_rad_per_s: f64,
    /// Stiffness of the compliant hip-floor contact (soft tissue over the hip), N/m.
    pub hip_contact_stiffness_n_per_m: f64,
    /// Damping of the compliant hip-floor contact, N·s/m.
    pub hip_contact_damping_n_s_per_m: f64,
}

/// A human scene file, read and validated.
#[derive(Debug, Clone, PartialEq)]
pub struct HumanSceneFile {
    /// The scene file.
    pub path: PathBuf,
    /// What the scene is.
    pub description: String,
    /// The URDF.
    pub body: PathBuf,
    /// The joint ranges (`joints.toml`).
    pub joints: PathBuf,
    /// The muscle set (`muscles.toml`).
    pub muscles: PathBuf,
    /// The folder of the per-muscle parameter files.
    pub models: PathBuf,
    /// Rigid step, s.
    pub time_step_s: f64,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Rapier solver iterations per step.
    pub solver_iterations: usize,
    /// Viscous damping on every joint degree of freedom, N·m·s/rad.
    pub joint_damping_n_m_s_per_rad: f64,
    /// Coulomb friction coefficient of the floor.
    pub ground_friction: f64,
    /// Initial joint angles (joints not listed start at 0).
    pub posture: BTreeMap<String, PostureAngle>,
    /// The event.
    pub event: SceneEvent,
}

/// What happens in a scene.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneEvent {
    /// A frontal sled pulse.
    Sled(SledSpec),
    /// A fall from standing.
    Fall(FallSpec),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    description: String,
    body: String,
    joints: String,
    muscles: String,
    models: String,
    time_step_s: f64,
    duration_s: f64,
    solver_iterations: usize,
    joint_damping_n_m_s_per_rad: f64,
    ground_friction: f64,
    #[serde(default)]
    posture: BTreeMap<String, PostureAngle>,
    sled: Option<SledSpec>,
    fall: Option<FallSpec>,
}

/// The largest joint damping a scene accepts, N·m·s/rad: a thousand times the committed
/// scenes' 0.1 and far beyond any joint's; more would freeze the body.
const MAX_JOINT_DAMPING_N_M_S_PER_RAD: f64 = 1e3;

/// The largest Coulomb friction coefficient a scene accepts: real contacts have 0.1–1.5.
const MAX_FRICTION: f64 = 10.0;

impl HumanSceneFile {
    /// Reads and validates the scene file at `path` (the files it names are read when the
    /// scene is built).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, HumanSceneError> {
        let path = path.as_ref().to_path_buf();
        let text = std::fs::read_to_string(&path).map_err(|source| HumanSceneError::Io {
            file: path.clone(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates scene-file text; `path` names the file in errors and anchors the
    /// relative paths.
    pub fn parse(text: &str, path: PathBuf) -> Result<Self, HumanSceneError> {
        let raw: RawScene = toml::from_str(text).map_err(|e| HumanSceneError::Toml {
            file: path.clone(),
            source: Box::new(e),
        })?;
        let field = |name: &str, message: String| HumanSceneError::Field {
            file: path.clone(),
            field: name.to_string(),
            message,
        };
        let check = |name: &str, value: f64, ok: bool, expected: &str| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(field(
                    name,
                    format!(
                        "{} is outside {expected}",
                        muscle::error::readable_number(value)
                    ),
                ))
            }
        };
        check(
            "time_step_s",
            raw.time_step_s,
            raw.time_step_s > 1e-6 && raw.time_step_s <= 0.01,
            "(1e-6, 0.01]",
        )?;
        check(
            "duration_s",
            raw.duration_s,
            raw.duration_s > 0.0 && raw.duration_s <= 60.0,
            "(0, 60]",
        )?;
        if (raw.duration_s / raw.time_step_s + 1e-9).floor() < 1.0 {
            return Err(field(
                "duration_s",
                format!(
                    "{:?} is shorter than one time step ({:?} s): the scene would take no step",
                    raw.duration_s, raw.time_step_s
                ),
            ));
        }
        if !(1..=100).contains(&raw.solver_iterations) {
            return Err(field(
                "solver_iterations",
                format!("{} is outside [1, 100]", raw.solver_iterations),
            ));
        }
        check(
            "joint_damping_n_m_s_per_rad",
            raw.joint_damping_n_m_s_per_rad,
            (0.0..=MAX_JOINT_DAMPING_N_M_S_PER_RAD).contains(&raw.joint_damping_n_m_s_per_rad),
            "[0, 1e3]",
        )?;
        check(
            "ground_friction",
            raw.ground_friction,
            (0.0..=MAX_FRICTION).contains(&raw.ground_friction),
            "[0, 10]",
        )?;
        for (joint, angle) in &raw.posture {
            let finite = match angle {
                PostureAngle::Hinge(q) => q.is_finite(),
                PostureAngle::Ball(q) => q.iter().all(|v| v.is_finite()),
            };
            if !finite {
                return Err(field(
                    &format!("posture.{joint}"),
                    "angles must be finite".into(),
                ));
            }
        }
        let event = match (raw.sled, raw.fall) {
            (Some(sled), None) => {
                check(
                    "sled.peak_acceleration_g",
                    sled.peak_acceleration_g,
                    sled.peak_acceleration_g >= 0.0 && sled.peak_acceleration_g <= 100.0,
                    "[0, 100]",
                )?;
                check(
                    "sled.pulse_duration_s",
                    sled.pulse_duration_s,
                    sled.pulse_duration_s > 0.0 && sled.pulse_duration_s <= 10.0,
                    "(0, 10]",
                )?;
                check(
                    "sled.onset_s",
                    sled.onset_s,
                    sled.onset_s >= 0.0 && sled.onset_s <= 60.0,
                    "[0, 60]",
                )?;
                check(
                    "sled.pelvis_height_m",
                    sled.pelvis_height_m,
                    sled.pelvis_height_m > 0.0 && sled.pelvis_height_m < 2.0,
                    "(0, 2)",
                )?;
                check(
                    "sled.pelvis_tilt_rad",
                    sled.pelvis_tilt_rad,
                    sled.pelvis_tilt_rad.abs() < 1.0,
                    "(-1, 1)",
                )?;
                check(
                    "sled.seat_friction",
                    sled.seat_friction,
                    (0.0..=MAX_FRICTION).contains(&sled.seat_friction),
                    "[0, 10]",
                )?;
                check(
                    "sled.seat_back_angle_rad",
                    sled.seat_back_angle_rad,
                    sled.seat_back_angle_rad.abs() < 1.0,
                    "(-1, 1)",
                )?;
                let b = &sled.belts;
                check(
                    "sled.belts.stiffness_n_per_m",
                    b.stiffness_n_per_m,
                    b.stiffness_n_per_m > 0.0 && b.stiffness_n_per_m <= 1e7,
                    "(0, 1e7]",
                )?;
                check(
                    "sled.belts.damping_n_s_per_m",
                    b.damping_n_s_per_m,
                    (0.0..=1e5).contains(&b.damping_n_s_per_m),
                    "[0, 1e5]",
                )?;
                check(
                    "sled.belts.pretension_n",
                    b.pretension_n,
                    (0.0..=1e4).contains(&b.pretension_n),
                    "[0, 1e4]",
                )?;
                for (i, band) in b.band.iter().enumerate() {
                    if band.name.trim().is_empty() {
                        return Err(field(
                            &format!("sled.belts.band[{i}].name"),
                            "is empty; a band needs a name (its tension is reported by it)".into(),
                        ));
                    }
                    if let Some(first) = b.band[..i].iter().position(|o| o.name == band.name) {
                        return Err(field(
                            &format!("sled.belts.band[{i}].name"),
                            format!("`{}` is also the name of band[{first}]", band.name),
                        ));
                    }
                    if band.path.len() < 2 {
                        return Err(field(
                            &format!("sled.belts.band[{i}].path"),
                            format!("{} points; a band needs at least 2", band.path.len()),
                        ));
                    }
                    for (k, p) in band.path.iter().enumerate() {
                        if !p.point_m.iter().all(|v| v.is_finite() && v.abs() <= 10.0) {
                            return Err(field(
                                &format!("sled.belts.band[{i}].path[{k}].point_m"),
                                format!(
                                    "{:?}: coordinates must be finite and within [-10, 10] m",
                                    p.point_m
                                ),
                            ));
                        }
                    }
                }
                SceneEvent::Sled(sled)
            }
            (None, Some(fall)) => {
                check(
                    "fall.lean_rad",
                    fall.lean_rad,
                    fall.lean_rad.abs() < 1.0,
                    "(-1, 1)",
                )?;
                check(
                    "fall.hip_contact_stiffness_n_per_m",
                    fall.hip_contact_stiffness_n_per_m,
                    fall.hip_contact_stiffness_n_per_m > 0.0
                        && fall.hip_contact_stiffness_n_per_m <= 1e6,
                    "(0, 1e6]",
                )?;
                check(
                    "fall.hip_contact_damping_n_s_per_m",
                    fall.hip_contact_damping_n_s_per_m,
                    fall.hip_contact_damping_n_s_per_m >= 0.0
                        && fall.hip_contact_damping_n_s_per_m <= 1e4,
                    "[0, 1e4]",
                )?;
                check(
                    "fall.angular_velocity_rad_per_s",
                    fall.angular_velocity_rad_per_s,
                    fall.angular_velocity_rad_per_s.abs() < 20.0,
                    "(-20, 20)",
                )?;
                SceneEvent::Fall(fall)
            }
            _ => {
                return Err(field(
                    "sled / fall",
                    "a scene has exactly one of the tables [sled] and [fall]".into(),
                ));
            }
        };
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok(Self {
            description: raw.description,
            body: dir.join(raw.body),
            joints: dir.join(raw.joints),
            muscles: dir.join(raw.muscles),
            models: dir.join(raw.models),
            time_step_s: raw.time_step_s,
            duration_s: raw.duration_s,
            solver_iterations: raw.solver_iterations,
            joint_damping_n_m_s_per_rad: raw.joint_damping_n_m_s_per_rad,
            ground_friction: raw.ground_friction,
            posture: raw.posture,
            event,
            path,
        })
    }

    /// The scene's name: the file stem (e.g. `sled_2g5`).
    pub fn name(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    }

    /// Number of rigid steps in the duration.
    pub fn total_steps(&self) -> usize {
        (self.duration_s / self.time_step_s + 1e-9).floor() as usize
    }
}
