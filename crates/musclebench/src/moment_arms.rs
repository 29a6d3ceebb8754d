//! `musclebench moment-arms`: the moment arms of a scene's muscles about one rotational joint
//! coordinate over a range, the check OpenSim users make of a model.
//!
//! The scene is a `musclebench scene` file ([`SceneFile`]) or a human scene file
//! ([`HumanSceneFile`]); whichever parses is used. The coordinate takes `steps` evenly spaced
//! values from `from_rad` to `to_rad`, every other coordinate at the scene's initial pose (or 0
//! with `zero_pose`), the distal bodies moved as the joint moves them; at each value every
//! muscle whose length depends on the coordinate gives its length and moment arm
//! ([`rapier_actuator::moment_arm`]). A hinge's coordinate is named as the joint, a ball joint's
//! three rotations `<joint>.z`, `<joint>.x`, `<joint>.y`.
//!
//! Files written in the output directory (all at once when complete, [`crate::output`]):
//! * `moment_arms.csv`: `muscle,coordinate,coordinate_rad,length_m,moment_arm_m`, the rows of
//!   each muscle in turn, by increasing step;
//! * `moment_arms.png`: moment arm against the coordinate, one line per muscle;
//! * `run_info.json`: the command line, version, time and files ([`crate::output`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use figure::{Color, Figure, Panel, Series, SeriesStyle};
use human_scene::{ControlMode, ControlSettings, HumanRun, HumanSceneError, HumanSceneFile};
use muscle::{ModelId, ModelOptions};
use rapier_actuator::moment_arm::AxisMotion;
use rapier_actuator::{
    BodyPoses, JointTree, MomentArmError, MusclePath, PathKinematics, Scene, SceneError, SceneFile,
};

use crate::output::{OutputDir, OutputError};

/// What to compute and where to write it.
#[derive(Debug, Clone, PartialEq)]
pub struct MomentArmOptions {
    /// The scene file.
    pub scene: PathBuf,
    /// A muscle's name, or `all`.
    pub muscle: String,
    /// The coordinate's name.
    pub coordinate: String,
    /// First value of the coordinate, rad.
    pub from_rad: f64,
    /// Last value, rad.
    pub to_rad: f64,
    /// Number of values (at least 1; one value is `from_rad`).
    pub steps: usize,
    /// Every other coordinate at 0 instead of at the scene's initial pose.
    pub zero_pose: bool,
    /// The output directory (created if needed).
    pub out: PathBuf,
}

/// What a finished run reports.
#[derive(Debug, Clone, PartialEq)]
pub struct MomentArmSummary {
    /// The muscles whose length depends on the coordinate, in the scene's order.
    pub muscles: Vec<String>,
    /// Rows written to the CSV.
    pub rows: usize,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Why the moment arms could not be computed or written.
#[derive(Debug, thiserror::Error)]
pub enum MomentArmsError {
    /// The file is neither kind of scene file.
    #[error(
        "{file}: neither a scene file ({}) nor a human scene file ({})",
        muscle::params::one_line(&scene.to_string()),
        muscle::params::one_line(&human.to_string()),
        file = file.display()
    )]
    NotAScene {
        /// The file.
        file: PathBuf,
        /// Why it is not a `musclebench scene` file.
        scene: Box<SceneError>,
        /// Why it is not a human scene file (the source: the file is tried as one last).
        #[source]
        human: Box<HumanSceneError>,
    },
    /// The scene file cannot be built.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The human scene cannot be built.
    #[error(transparent)]
    Human(#[from] HumanSceneError),
    /// A joint tree, coordinate or moment arm error (an unknown coordinate names itself).
    #[error(transparent)]
    MomentArm(#[from] MomentArmError),
    /// A muscle the scene does not have.
    #[error("unknown muscle `{muscle}` (the scene has: {known})")]
    UnknownMuscle {
        /// The name asked for.
        muscle: String,
        /// The scene's muscles, comma separated.
        known: String,
    },
    /// A translational coordinate.
    #[error("coordinate `{0}` is a prismatic joint's; moment-arms takes rotational coordinates")]
    NotRotational(String),
    /// A range or step count that cannot be used.
    #[error("{0}")]
    BadRange(String),
    /// The output cannot be prepared or put in place.
    #[error(transparent)]
    Place(#[from] OutputError),
    /// An output file could not be written.
    #[error("{file}: cannot write: {source}", file = file.display())]
    Output {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The figure could not be drawn or written.
    #[error("{file}: cannot write: {source}", file = file.display())]
    Figure {
        /// The file.
        file: PathBuf,
        /// The figure's error.
        #[source]
        source: figure::FigureError,
    },
}

/// A scene's joints, initial pose and muscle paths.
struct Model {
    tree: JointTree,
    poses: BodyPoses,
    muscles: Vec<(String, MusclePath)>,
}

/// Builds the scene of `file`: a `musclebench scene` file if it parses as one, else a human
/// scene file.
fn load(file: &Path) -> Result<Model, MomentArmsError> {
    let scene_error = match SceneFile::load(file) {
        Ok(scene_file) => {
            let scene = Scene::build(scene_file, &ModelOptions::default())?;
            let muscles = scene
                .file()
                .muscles
                .iter()
                .filter_map(|m| {
                    let actuator = scene.muscles().get(scene.handles().muscle(&m.name)?)?;
                    Some((m.name.clone(), actuator.path().clone()))
                })
                .collect();
            return Ok(Model {
                tree: JointTree::of_skeleton(scene.skeleton())?,
                poses: BodyPoses::of_rapier_set(&scene.world.bodies),
                muscles,
            });
        }
        Err(e) => e,
    };
    let human_file = HumanSceneFile::load(file).map_err(|e| MomentArmsError::NotAScene {
        file: file.to_path_buf(),
        scene: Box::new(scene_error),
        human: Box::new(e),
    })?;
    // The geometry does not depend on the model or the control; the muscles stay off.
    let spec = human_scene::RunSpec {
        model: ModelId::MAT156,
        control: ControlMode::Off,
        settings: ControlSettings::default(),
    };
    let run = HumanRun::build(human_file, spec)?;
    let muscles = run
        .body_muscles()
        .iter()
        .filter_map(|m| {
            let actuator = run.muscles().get(m.handle)?;
            Some((m.name.clone(), actuator.path().clone()))
        })
        .collect();
    Ok(Model {
        tree: run.body().joint_tree()?,
        poses: BodyPoses::of_rapier_set(&run.world.bodies),
        muscles,
    })
}

/// Computes the moment arms and writes `moment_arms.csv` and `moment_arms.png` into
/// `options.out`.
pub fn moment_arms(options: &MomentArmOptions) -> Result<MomentArmSummary, MomentArmsError> {
    if !options.from_rad.is_finite() || !options.to_rad.is_finite() {
        return Err(MomentArmsError::BadRange(format!(
            "--from {} and --to {} must be finite",
            options.from_rad, options.to_rad
        )));
    }
    if options.steps == 0 {
        return Err(MomentArmsError::BadRange(
            "--steps must be at least 1".into(),
        ));
    }
    let model = load(&options.scene)?;
    let output = OutputDir::prepare(
        &options.out,
        "moment-arms",
        std::slice::from_ref(&options.scene),
    )?;
    let out = output.staging();
    let coordinate = model.tree.coordinate(&options.coordinate)?;
    let mut base = model.poses.clone();
    if options.zero_pose {
        model.tree.set_zero_pose(&mut base)?;
    }
    let start_axis = model.tree.axis(coordinate, &base)?;
    if start_axis.motion != AxisMotion::Rotation {
        return Err(MomentArmsError::NotRotational(options.coordinate.clone()));
    }
    let selected: Vec<&(String, MusclePath)> = if options.muscle == "all" {
        model.muscles.iter().collect()
    } else {
        let found: Vec<_> = model
            .muscles
            .iter()
            .filter(|(name, _)| *name == options.muscle)
            .collect();
        if found.is_empty() {
            return Err(MomentArmsError::UnknownMuscle {
                muscle: options.muscle.clone(),
                known: model
                    .muscles
                    .iter()
                    .map(|(n, _)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        found
    };
    let dependent: Vec<&(String, MusclePath)> = selected
        .into_iter()
        .filter(|(_, path)| path.depends_on(&start_axis))
        .collect();
    let values: Vec<f64> = (0..options.steps)
        .map(|i| {
            if options.steps == 1 {
                options.from_rad
            } else {
                let s = i as f64 / (options.steps - 1) as f64;
                options.from_rad + (options.to_rad - options.from_rad) * s
            }
        })
        .collect();
    // results[m][i]: muscle m's length and moment arm at values[i].
    let mut results = vec![Vec::with_capacity(values.len()); dependent.len()];
    let mut poses = base.clone();
    let mut scratch = PathKinematics::default();
    for &value in &values {
        poses.clone_from(&base);
        model.tree.set_value(coordinate, value, &mut poses)?;
        let axis = model.tree.axis(coordinate, &poses)?;
        for (m, (name, path)) in dependent.iter().enumerate() {
            results[m].push(path.moment_arm(name, &axis, |h| poses.get(h), &mut scratch)?);
        }
    }
    let mut csv = String::from("muscle,coordinate,coordinate_rad,length_m,moment_arm_m\n");
    for ((name, _), rows) in dependent.iter().zip(&results) {
        for (value, r) in values.iter().zip(rows) {
            let _ = writeln!(
                csv,
                "{name},{},{value},{},{}",
                options.coordinate, r.length_m, r.moment_arm_m
            );
        }
    }
    let csv_file = out.join("moment_arms.csv");
    std::fs::write(&csv_file, csv).map_err(|source| MomentArmsError::Output {
        file: output.final_path(&csv_file),
        source,
    })?;
    let mut panel = Panel::new(
        format!(
            "{}{}",
            options
                .scene
                .file_stem()
                .map_or_else(String::new, |s| s.to_string_lossy().into_owned()),
            if options.zero_pose {
                " (zero pose)"
            } else {
                ""
            }
        ),
        format!("{} (rad)", options.coordinate),
        "moment arm (m)",
    );
    for (m, ((name, _), rows)) in dependent.iter().zip(&results).enumerate() {
        let points = values
            .iter()
            .zip(rows)
            .map(|(v, r)| (*v, r.moment_arm_m))
            .collect();
        panel.series.push(Series::new(
            name.clone(),
            points,
            SeriesStyle::Line,
            PALETTE[m % PALETTE.len()],
        ));
    }
    panel.horizontal_lines.push((0.0, String::new()));
    let figure = Figure::new(
        format!("Moment arms about {}", options.coordinate),
        1,
        vec![panel],
    );
    let png_file = out.join("moment_arms.png");
    figure
        .save_png(&png_file)
        .map_err(|source| MomentArmsError::Figure {
            file: output.final_path(&png_file),
            source,
        })?;
    Ok(MomentArmSummary {
        muscles: dependent.iter().map(|(n, _)| n.clone()).collect(),
        rows: dependent.len() * values.len(),
        files: output.commit(&[])?,
    })
}

/// Line colours, repeated beyond eight muscles (Okabe–Ito, then black).
const PALETTE: [Color; 8] = [
    Color::rgb(0, 114, 178),
    Color::rgb(213, 94, 0),
    Color::rgb(0, 158, 115),
    Color::rgb(204, 121, 167),
    Color::rgb(230, 159, 0),
    Color::rgb(86, 180, 233),
    Color::rgb(240, 228, 66),
    Color::rgb(0, 0, 0),
];
