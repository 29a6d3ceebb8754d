//! `musclebench scene`: run a scene file headless and write its probes as CSV.
//!
//! Files written in the output directory:
//! * `muscle_<name>.csv`: the columns of `musclebench simulate`'s output
//!   (`time_s,path_length_m,path_velocity_m_per_s,activation,force_n`, then the model's
//!   states), so a rig trial and a `simulate` run compare column by column;
//! * `body_<link>.csv`: `time_s,x_m,y_m,z_m,qx,qy,qz,qw` (position of the link frame and its
//!   orientation quaternion);
//! * `joint_<name>.csv`: `time_s,coordinate_rad` or `time_s,coordinate_m`;
//! * `summary.json`: `{"steps": n, "validity": {...}}`, the muscles whose model ran outside its
//!   documented range (`validity.<muscle>.{steps_outside, first_time_s, kind}`, only those);
//! * `run_info.json`: the command line, version, time and files ([`crate::output`]).
//!
//! They appear all at once when the run has succeeded ([`crate::output`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use muscle::ModelOptions;
use rapier_actuator::skeleton::JointKind;
use rapier_actuator::{Scene, SceneError, SceneFile, ValidityRecord};

use crate::output::{OutputDir, OutputError, OutputFile};

/// What a finished scene run reports.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSummary {
    /// Rigid steps taken.
    pub steps: usize,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// The muscles whose model ran outside its documented range, in the set's order.
    pub validity: Vec<(String, ValidityRecord)>,
}

/// Why a scene run failed.
#[derive(Debug, thiserror::Error)]
pub enum SceneRunError {
    /// The scene is invalid or failed while stepping.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The Rerun recording failed.
    #[cfg(feature = "rerun")]
    #[error("{file}: {source}")]
    Record {
        /// The recording's file.
        file: PathBuf,
        /// The recording's error.
        #[source]
        source: rapier_actuator::record::RecordError,
    },
    /// A recording was asked for, but this build has no Rerun support.
    #[error("{file}: {}", crate::NO_RERUN)]
    NoRerun {
        /// The recording's file.
        file: PathBuf,
    },
    /// The output cannot be prepared or put in place.
    #[error(transparent)]
    Place(#[from] OutputError),
    /// An output file could not be written.
    #[error("{file}: cannot write: {source}")]
    Output {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
}

struct Table {
    file: PathBuf,
    text: String,
}

/// Runs the scene `file` (read by [`SceneFile::load`]) and writes its probes into `out_dir` (created if needed),
/// and, with `record`, a Rerun recording of every recorded step into that file; both appear
/// only when the run succeeded ([`crate::output`]), with `run_info.json` beside `summary.json`.
/// `progress` is called after every rigid step with (steps done, total steps).
pub fn run_scene(
    file: SceneFile,
    out_dir: &Path,
    options: &ModelOptions,
    record: Option<&Path>,
    mut progress: impl FnMut(usize, usize),
) -> Result<SceneSummary, SceneRunError> {
    let inputs = scene_inputs(&file);
    let mut scene = Scene::build(file, options)?;
    let output = OutputDir::prepare(out_dir, "scene", &inputs)?;
    let record_file = record
        .map(|path| OutputFile::prepare(path, &inputs))
        .transpose()?;
    let recorder = match &record_file {
        None => None,
        Some((file, _)) => Some(Recorder::start(file.temporary(), &scene)?),
    };
    let staging = output.staging().to_path_buf();
    let out_dir = staging.as_path();
    let probes = scene.file().probes.clone();
    let mut muscles: Vec<(String, Table)> = Vec::new();
    for name in &probes.muscles {
        let handle = scene
            .handles()
            .muscle(name)
            .expect("checked when the scene was built");
        let model = scene.muscles().get(handle).expect("in the set").model();
        let mut text =
            String::from("time_s,path_length_m,path_velocity_m_per_s,activation,force_n");
        for s in model.state_names() {
            text.push(',');
            text.push_str(s);
        }
        text.push('\n');
        muscles.push((
            name.clone(),
            Table {
                file: out_dir.join(format!("muscle_{name}.csv")),
                text,
            },
        ));
    }
    let mut bodies: Vec<(String, Table)> = probes
        .bodies
        .iter()
        .map(|name| {
            let text = "time_s,x_m,y_m,z_m,qx,qy,qz,qw\n".to_string();
            (
                name.clone(),
                Table {
                    file: out_dir.join(format!("body_{name}.csv")),
                    text,
                },
            )
        })
        .collect();
    let mut joints: Vec<(String, Table)> = probes
        .joints
        .iter()
        .map(|name| {
            let unit = match scene.skeleton().joint(name).map(|j| j.kind) {
                Some(JointKind::Prismatic) => "m",
                _ => "rad",
            };
            let text = format!("time_s,coordinate_{unit}\n");
            (
                name.clone(),
                Table {
                    file: out_dir.join(format!("joint_{name}.csv")),
                    text,
                },
            )
        })
        .collect();
    let total = scene.total_steps();
    record_probes(&scene, &mut muscles, &mut bodies, &mut joints);
    if let Some(r) = &recorder {
        r.record(&scene)?;
    }
    for n in 1..=total {
        scene.step()?;
        if n % probes.every == 0 {
            record_probes(&scene, &mut muscles, &mut bodies, &mut joints);
            if let Some(r) = &recorder {
                r.record(&scene)?;
            }
        }
        progress(n, total);
    }
    if let Some(r) = recorder {
        r.finish()?;
    }
    let validity: Vec<(String, ValidityRecord)> = scene
        .muscles()
        .iter()
        .filter_map(|(_, m)| m.validity().map(|v| (m.name().to_string(), *v)))
        .collect();
    let summary = serde_json::json!({
        "steps": total,
        "validity": crate::validity::validity_json(validity.iter().map(|(n, v)| (n.as_str(), v))),
    });
    let summary_table = Table {
        file: out_dir.join("summary.json"),
        text: serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n",
    };
    for (_, table) in muscles
        .iter()
        .chain(&bodies)
        .chain(&joints)
        .chain(std::iter::once(&(String::new(), summary_table)))
    {
        std::fs::write(&table.file, &table.text).map_err(|source| SceneRunError::Output {
            file: table.file.clone(),
            source,
        })?;
    }
    if let Some((file, _)) = record_file {
        file.commit()?;
    }
    let files = output.commit(&[])?;
    Ok(SceneSummary {
        steps: total,
        files,
        validity,
    })
}

/// The files a scene reads: itself, its URDF and its muscles' parameter files.
fn scene_inputs(file: &SceneFile) -> Vec<PathBuf> {
    let mut inputs = vec![file.path.clone(), file.urdf.clone()];
    inputs.extend(file.muscles.iter().map(|m| m.parameters.clone()));
    inputs
}

fn record_probes(
    scene: &Scene,
    muscles: &mut [(String, Table)],
    bodies: &mut [(String, Table)],
    joints: &mut [(String, Table)],
) {
    let t = scene.time_s();
    for (name, table) in muscles.iter_mut() {
        let handle = scene
            .handles()
            .muscle(name)
            .expect("checked when the scene was built");
        let actuator = scene.muscles().get(handle).expect("in the set");
        let (Some(input), Some(output)) = (actuator.last_input(), actuator.last_output()) else {
            continue;
        };
        let values = [
            input.time_s,
            input.path_length_m,
            input.path_velocity_m_per_s,
            output.activation,
            output.force_n.unwrap_or(0.0),
        ];
        let row = values.iter().chain(actuator.model().state());
        push_row(&mut table.text, row);
    }
    for (name, table) in bodies.iter_mut() {
        let pose = scene
            .link_pose(name)
            .expect("checked when the scene was built");
        let p = pose.translation_m;
        let q = pose.rotation;
        push_row(
            &mut table.text,
            [t, p.x, p.y, p.z, q.x, q.y, q.z, q.w].iter(),
        );
    }
    for (name, table) in joints.iter_mut() {
        let q = scene
            .joint_coordinate(name)
            .expect("checked when the scene was built");
        push_row(&mut table.text, [t, q].iter());
    }
}

fn push_row<'a>(text: &mut String, values: impl Iterator<Item = &'a f64>) {
    for (i, v) in values.enumerate() {
        if i > 0 {
            text.push(',');
        }
        let _ = write!(text, "{v}");
    }
    text.push('\n');
}

/// The Rerun recording of a scene run, or an error where the build lacks the `rerun` feature.
struct Recorder {
    #[cfg(feature = "rerun")]
    file: PathBuf,
    #[cfg(feature = "rerun")]
    inner: rapier_actuator::record::SceneRecorder,
}

impl Recorder {
    #[cfg(feature = "rerun")]
    fn start(path: &Path, scene: &Scene) -> Result<Self, SceneRunError> {
        let inner = rapier_actuator::record::SceneRecorder::to_file(path, scene.view()).map_err(
            |source| SceneRunError::Record {
                file: path.to_path_buf(),
                source,
            },
        )?;
        Ok(Self {
            file: path.to_path_buf(),
            inner,
        })
    }

    #[cfg(not(feature = "rerun"))]
    fn start(path: &Path, _scene: &Scene) -> Result<Self, SceneRunError> {
        Err(SceneRunError::NoRerun {
            file: path.to_path_buf(),
        })
    }

    fn record(&self, scene: &Scene) -> Result<(), SceneRunError> {
        #[cfg(feature = "rerun")]
        self.inner
            .record(scene.view())
            .map_err(|source| SceneRunError::Record {
                file: self.file.clone(),
                source,
            })?;
        #[cfg(not(feature = "rerun"))]
        let _ = scene;
        Ok(())
    }

    fn finish(self) -> Result<(), SceneRunError> {
        #[cfg(feature = "rerun")]
        self.inner
            .finish()
            .map_err(|source| SceneRunError::Record {
                file: self.file,
                source,
            })?;
        Ok(())
    }
}
