//! The 70 muscles of `muscles.toml` as path actuators on the body: fixed, conditional and
//! moving points, each muscle's model built from its parameter file
//! (`models/human/<name without _r/_l>.toml`).

use std::path::{Path, PathBuf};

use human_body::{MusclePoint, MuscleSet as MuscleSetFile};
use muscle::vexat::{ReflexSettings, Vexat};
use muscle::{Control, ModelId, ModelOptions, build_model};
use rapier_actuator::{
    ControlSource, CoordinateKind, CoordinateTable, MovingTerm, MuscleActuator, MuscleHandle,
    MusclePath, MuscleSet, PathCoordinate, PathPoint, PointKind, ZxyAngle,
};
use rapier3d::math::glamx::glam::{DQuat, DVec3};
use rapier3d::prelude::PhysicsWorld;

use crate::body::{Body, BodyJointKind};
use crate::error::HumanSceneError;

/// The functional region of a muscle, for the braced control levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    /// Neck muscles (sternocleidomastoid, scalenes, longus, trapezius, splenius, ...).
    Neck,
    /// Trunk muscles (erector spinae, obliques).
    Trunk,
    /// Arm and leg muscles.
    Limb,
}

impl Region {
    /// The region of a muscle group of the sheet (`neck_*`, `trunk_*`, anything else).
    pub fn of_group(group: &str) -> Self {
        if group.starts_with("neck_") {
            Self::Neck
        } else if group.starts_with("trunk_") {
            Self::Trunk
        } else {
            Self::Limb
        }
    }
}

/// One muscle of the body: its handle in the set and what the controllers need to know.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyMuscle {
    /// The name with its side suffix (`soleus_r`).
    pub name: String,
    /// The sheet's functional group.
    pub group: String,
    /// Its region.
    pub region: Region,
    /// Optimal fibre length, m.
    pub optimal_fibre_length_m: f64,
    /// The parameter file.
    pub parameters: PathBuf,
    /// Its handle.
    pub handle: MuscleHandle,
}

/// The parameter file of a muscle: `<models>/<name without its _r or _l suffix>.toml`.
pub fn parameter_file(models: &Path, muscle: &str) -> PathBuf {
    let base = muscle
        .strip_suffix("_r")
        .or_else(|| muscle.strip_suffix("_l"))
        .unwrap_or(muscle);
    models.join(format!("{base}.toml"))
}

/// Reads `muscles.toml`.
pub fn read_muscle_set(file: &Path) -> Result<MuscleSetFile, HumanSceneError> {
    let text = std::fs::read_to_string(file).map_err(|source| HumanSceneError::Io {
        file: file.to_path_buf(),
        source,
    })?;
    Ok(MuscleSetFile::from_toml_str(
        &text,
        &file.display().to_string(),
    )?)
}

/// Builds every muscle of `set` as a `model` actuator on `body` (zero activation), inserted
/// into `muscles`. `file` names `muscles.toml` in errors.
pub fn build_muscles(
    set: &MuscleSetFile,
    file: &Path,
    models: &Path,
    model: ModelId,
    body: &Body,
    world: &PhysicsWorld,
    muscles: &mut MuscleSet,
) -> Result<Vec<BodyMuscle>, HumanSceneError> {
    let body_error = |message: String| HumanSceneError::Body {
        file: file.to_path_buf(),
        message,
    };
    // Every coordinate the points use, as a path coordinate read from the joint's bodies.
    let mut coordinates = Vec::new();
    for c in &set.coordinates {
        let joint = body.joint(&c.joint).ok_or_else(|| {
            body_error(format!(
                "coordinate `{}`: the body has no joint `{}`",
                c.name, c.joint
            ))
        })?;
        let kind = match &joint.kind {
            BodyJointKind::Hinge { axis } => CoordinateKind::Hinge { axis: *axis },
            BodyJointKind::Ball { signs } if signs[0] > 0.0 => CoordinateKind::BallZxy(ZxyAngle::Z),
            BodyJointKind::Ball { .. } => {
                return Err(body_error(format!(
                    "coordinate `{}`: the first rotation of `{}` is about −z",
                    c.name, c.joint
                )));
            }
        };
        coordinates.push(PathCoordinate {
            name: c.name.clone(),
            parent: joint.parent_body,
            child: joint.child_body,
            parent_frame: DQuat::IDENTITY,
            child_frame: DQuat::IDENTITY,
            kind,
        });
    }
    let options = ModelOptions::default();
    let mut built = Vec::with_capacity(set.muscles.len());
    for line in &set.muscles {
        let mut points = Vec::new();
        let mut used: Vec<String> = Vec::new();
        let mut index_of = |name: &str| -> Result<usize, HumanSceneError> {
            if !set.coordinates.iter().any(|c| c.name == name) {
                return Err(body_error(format!(
                    "muscle `{}`: unknown coordinate `{name}`",
                    line.name
                )));
            }
            Ok(match used.iter().position(|u| u == name) {
                Some(i) => i,
                None => {
                    used.push(name.to_string());
                    used.len() - 1
                }
            })
        };
        for point in &line.points {
            let link = body.link(point.link()).ok_or_else(|| {
                body_error(format!(
                    "muscle `{}`: the URDF has no link `{}`",
                    line.name,
                    point.link()
                ))
            })?;
            let kind = match point {
                MusclePoint::Fixed { position_m, .. } => PointKind::Fixed {
                    local_m: DVec3::from_array(*position_m),
                },
                MusclePoint::Conditional {
                    position_m,
                    coordinate,
                    range_rad,
                    ..
                } => PointKind::Conditional {
                    local_m: DVec3::from_array(*position_m),
                    coordinate: index_of(coordinate)?,
                    range_rad: *range_rad,
                },
                MusclePoint::Moving {
                    coordinate,
                    x,
                    y,
                    z,
                    ..
                } => {
                    let table = |t: &human_body::muscle_set::PointTable| {
                        CoordinateTable::new(
                            &line.name,
                            t.coordinate_rad.clone(),
                            t.position_m.clone(),
                        )
                        .map_err(|source| HumanSceneError::Path {
                            file: file.to_path_buf(),
                            source: Box::new(source),
                        })
                    };
                    // The tables give the whole position: no offset, one term.
                    PointKind::Moving {
                        offset_m: DVec3::ZERO,
                        terms: vec![MovingTerm {
                            coordinate: index_of(coordinate)?,
                            tables: Box::new([table(x)?, table(y)?, table(z)?]),
                        }],
                    }
                }
            };
            points.push(PathPoint { body: link, kind });
        }
        let path_coordinates = used
            .iter()
            .map(|name| {
                let i = set
                    .coordinates
                    .iter()
                    .position(|c| &c.name == name)
                    .unwrap_or_default();
                coordinates[i].clone()
            })
            .collect();
        let path =
            MusclePath::with_coordinates(&line.name, points, path_coordinates, &world.bodies)
                .map_err(|source| HumanSceneError::Path {
                    file: file.to_path_buf(),
                    source: Box::new(source),
                })?;
        let parameters = parameter_file(models, &line.name);
        let param_error = |source| HumanSceneError::Parameters {
            muscle: line.name.clone(),
            source: Box::new(source),
        };
        let file = muscle::params::ParameterFile::load(&parameters).map_err(param_error)?;
        let boxed = build_model(model, &file, &options).map_err(param_error)?;
        let handle = muscles.insert(MuscleActuator::new(
            line.name.clone(),
            path,
            boxed,
            ControlSource::Constant(Control::Activation(0.0)),
        ));
        built.push(BodyMuscle {
            name: line.name.clone(),
            group: line.group.clone(),
            region: Region::of_group(&line.group),
            optimal_fibre_length_m: line.optimal_fibre_length_m,
            parameters,
            handle,
        });
    }
    Ok(built)
}

/// Gives every muscle of `body_muscles` a VEXAT model that runs its own delayed stretch reflex
/// (control mode `umat43-reflex`, `vexat.md` §7.13): built from the muscle's parameter file
/// like the VEXAT model of [`build_muscles`], with the file's `ctlDelay` and `ctlThrsh` and
/// `default_excitation(i)` as muscle `i`'s `exDefault`. The models start at the next step.
pub fn use_vexat_reflex(
    muscles: &mut MuscleSet,
    body_muscles: &[BodyMuscle],
    default_excitation: impl Fn(usize) -> f64,
) -> Result<(), HumanSceneError> {
    let options = ModelOptions::default();
    for (i, m) in body_muscles.iter().enumerate() {
        let param_error = |source| HumanSceneError::Parameters {
            muscle: m.name.clone(),
            source: Box::new(source),
        };
        let file = muscle::params::ParameterFile::load(&m.parameters).map_err(param_error)?;
        let vexat = Vexat::from_file(&file, options.initialization).map_err(param_error)?;
        let settings = ReflexSettings {
            default_excitation: default_excitation(i),
            ..ReflexSettings::from_card(vexat.params())
        };
        let vexat = vexat.with_reflex(settings).map_err(param_error)?;
        if let Some(actuator) = muscles.get_mut(m.handle) {
            actuator.set_model(Box::new(vexat));
        }
    }
    Ok(())
}
