//! One benchmark trial: a prescribed path length and control history, run on the one-muscle
//! rig of `scenes/benchmark/rig.urdf` through exactly the code a user's Rapier scene runs
//! ([`rapier_actuator::Scene`]), sampled at the decks' output interval.

use std::path::{Path, PathBuf};

use muscle::curves::{Beyond, LinearCurve, interpolate};
use muscle::{ModelId, ModelOptions, Registry};
use rapier_actuator::scene::{DriverSpec, DriverTarget, MuscleSpec, ProbeSpec};
use rapier_actuator::skeleton::JointModel;
use rapier_actuator::{Scene, SceneFile, Waveform};

use crate::error::BenchmarkError;
use crate::profile::{ModelProfile, Variant};

/// A piecewise-linear schedule: linear between the points, held beyond the first and last.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Times, s, strictly increasing.
    pub time_s: Vec<f64>,
    /// Values at those times.
    pub value: Vec<f64>,
}

impl Schedule {
    /// A schedule through `(time_s[i], value[i])`.
    pub fn new(time_s: Vec<f64>, value: Vec<f64>) -> Self {
        Self { time_s, value }
    }

    /// A constant `value` from 0 to `end_s`.
    pub fn constant(value: f64, end_s: f64) -> Self {
        Self::new(vec![0.0, end_s], vec![value, value])
    }

    /// The value at `time_s`: linear between the points, held beyond them
    /// ([`muscle::curves::interpolate`] with [`Beyond::Hold`]).
    pub fn at(&self, time_s: f64) -> f64 {
        interpolate(&self.time_s, &self.value, time_s, Beyond::Hold).0
    }

    fn curve(&self, trial: &str, what: &str) -> Result<LinearCurve, BenchmarkError> {
        LinearCurve::new(self.time_s.clone(), self.value.clone()).map_err(|e| {
            BenchmarkError::Trial {
                trial: trial.to_string(),
                message: format!("{what}: {e}"),
            }
        })
    }
}

/// The rigid time step a trial runs with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RigidStep {
    /// A coarse rigid step (s) with the muscle sub-stepped inside at its reference step: the
    /// path length moves linearly across the sub-steps, so kinks of the length history inside
    /// a rigid step are cut by a chord (error at most `Δv·h/4`).
    Coarse(f64),
    /// The rigid step equals the model's reference step: every kink of a finely sampled length
    /// history (the impedance perturbations, a kink every 3 ms) is followed as the decks do.
    Reference,
}

/// A benchmark trial for one model.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialSpec {
    /// Trial name, unique within its experiment (e.g. `isometric_max_n1p00`).
    pub id: String,
    /// The model's profile.
    pub profile: ModelProfile,
    /// The parameter set.
    pub variant: Variant,
    /// Path length against time, m.
    pub path_length_m: Schedule,
    /// Activation or excitation against time (the profile says which), in the deck's own
    /// form: the model's profile decides whether it is resampled.
    pub control: Schedule,
    /// Duration, s.
    pub duration_s: f64,
    /// Output interval, s (0.01, or 0.003 for the impedance trials).
    pub output_interval_s: f64,
    /// Rigid step of the rig.
    pub rigid_step: RigidStep,
}

impl TrialSpec {
    /// The model of the trial.
    pub fn model(&self) -> ModelId {
        self.profile.model
    }
}

/// A trial's output samples (column-wise), from t = 0 at the output interval.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrialRecord {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Path length, m.
    pub path_length_m: Vec<f64>,
    /// Path lengthening velocity, m/s.
    pub path_velocity_m_per_s: Vec<f64>,
    /// Activation the model used.
    pub activation: Vec<f64>,
    /// Path (tendon) force, N (0 where the model computes none, as VEXAT's first call).
    pub force_n: Vec<f64>,
    /// CE length over the along-fibre `l_o` (§0.6), NaN where the model computes none.
    pub ce_length_norm: Vec<f64>,
    /// CE velocity over `l_o·v_max` (§0.6), NaN where the model computes none.
    pub ce_velocity_norm: Vec<f64>,
}

impl TrialRecord {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The record as CSV text, one row per sample.
    pub fn to_csv(&self) -> String {
        let mut text = String::from(
            "time_s,path_length_m,path_velocity_m_per_s,activation,force_n,ce_length_norm,ce_velocity_norm\n",
        );
        for i in 0..self.len() {
            let row = [
                self.time_s[i],
                self.path_length_m[i],
                self.path_velocity_m_per_s[i],
                self.activation[i],
                self.force_n[i],
                self.ce_length_norm[i],
                self.ce_velocity_norm[i],
            ];
            let cells: Vec<String> = row
                .iter()
                .map(|v| {
                    if v.is_finite() {
                        format!("{v}")
                    } else {
                        String::new()
                    }
                })
                .collect();
            text.push_str(&cells.join(","));
            text.push('\n');
        }
        text
    }

    fn push(&mut self, sample: [f64; 7]) {
        let [t, l, v, a, f, lce, vce] = sample;
        self.time_s.push(t);
        self.path_length_m.push(l);
        self.path_velocity_m_per_s.push(v);
        self.activation.push(a);
        self.force_n.push(f);
        self.ce_length_norm.push(lce);
        self.ce_velocity_norm.push(vce);
    }
}

/// Where the project's files are: the parameter files and the benchmark rig.
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectPaths {
    /// `models/`.
    pub models_dir: PathBuf,
    /// `scenes/benchmark/rig.urdf`.
    pub rig_urdf: PathBuf,
}

impl ProjectPaths {
    /// The paths inside the workspace at `root`.
    pub fn in_workspace(root: &Path) -> Self {
        Self {
            models_dir: root.join("models"),
            rig_urdf: root.join("scenes/benchmark/rig.urdf"),
        }
    }

    /// The workspace this crate was built in.
    pub fn of_this_workspace() -> Self {
        Self::in_workspace(&workspace_root())
    }
}

/// The workspace root this crate was built in (two levels above its manifest), made absolute
/// and free of `..` where the file system allows.
pub fn workspace_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

/// The name of the rig's driven joint and of the muscle in it.
const SLIDE_JOINT: &str = "slide";
const MUSCLE: &str = "muscle";

/// The scene file of a trial: the muscle from the ground (at `−l_P(0)`) to the carriage, the
/// carriage driven along the line of action by `l_P(t) − l_P(0)`.
pub fn trial_scene(spec: &TrialSpec, paths: &ProjectPaths) -> Result<SceneFile, BenchmarkError> {
    let start_length = spec.path_length_m.value[0];
    let displacement = Schedule::new(
        spec.path_length_m.time_s.clone(),
        spec.path_length_m
            .value
            .iter()
            .map(|l| l - start_length)
            .collect(),
    );
    let mut control = spec.control.curve(&spec.id, "control")?;
    if let Some(points) = spec.profile.control_resample_points {
        control = control.resampled(points);
    }
    let parameters = spec.profile.parameter_file(spec.variant).to_path_buf();
    let time_step_s = match spec.rigid_step {
        RigidStep::Coarse(h) => h,
        RigidStep::Reference => {
            let tables = Registry::builtin().including(spec.model());
            let file = muscle::params::ParameterFile::load_in(&parameters, &tables)?;
            spec.model()
                .build(&file, &ModelOptions::default())?
                .reference_time_step_s()
        }
    };
    Ok(SceneFile {
        path: PathBuf::from(format!("<trial {} of {}>", spec.id, spec.model())),
        description: format!("benchmark trial {} ({})", spec.id, spec.model()),
        urdf: paths.rig_urdf.clone(),
        joint_model: JointModel::Impulse,
        fixed_root: true,
        gravity_m_per_s2: [0.0; 3],
        time_step_s,
        duration_s: spec.duration_s,
        solver_iterations: 1,
        muscles: vec![MuscleSpec {
            name: MUSCLE.to_string(),
            model: spec.model(),
            parameters,
            path: vec![
                ("ground".to_string(), [-start_length, 0.0, 0.0]),
                ("carriage".to_string(), [0.0, 0.0, 0.0]),
            ],
            control_kind: spec.profile.control_kind,
            control: Waveform::PiecewiseLinear(control),
        }],
        drivers: vec![DriverSpec {
            target: DriverTarget::Joint(SLIDE_JOINT.to_string()),
            waveform: Waveform::PiecewiseLinear(displacement.curve(&spec.id, "path length")?),
        }],
        initial_joints: Vec::new(),
        probes: ProbeSpec {
            every: 1,
            ..ProbeSpec::default()
        },
    })
}

/// Something that watches a trial's scene at every output sample (a Rerun recorder, say).
pub trait SampleObserver {
    /// Called at t = 0 and after every output interval.
    fn sample(&mut self, scene: &Scene) -> Result<(), BenchmarkError>;
    /// Called once after the last sample.
    fn finish(self: Box<Self>) -> Result<(), BenchmarkError>;
}

/// Makes the observer of a trial from its experiment key, its spec and its built scene.
pub type ObserverFactory =
    dyn Fn(&str, &TrialSpec, &Scene) -> Result<Box<dyn SampleObserver>, BenchmarkError> + Sync;

/// Runs a trial on the rig and samples it every output interval from t = 0.
pub fn run_trial(spec: &TrialSpec, paths: &ProjectPaths) -> Result<TrialRecord, BenchmarkError> {
    run_trial_observed(spec, paths, |_| Ok(None))
}

/// [`run_trial`] with an observer, made by `observer` once the scene is built, called at every
/// sample.
pub fn run_trial_observed(
    spec: &TrialSpec,
    paths: &ProjectPaths,
    observer: impl FnOnce(&Scene) -> Result<Option<Box<dyn SampleObserver>>, BenchmarkError>,
) -> Result<TrialRecord, BenchmarkError> {
    let file = trial_scene(spec, paths)?;
    let h = file.time_step_s;
    let per_sample = (spec.output_interval_s / h).round() as usize;
    if per_sample == 0 || ((per_sample as f64) * h - spec.output_interval_s).abs() > 1e-9 {
        return Err(BenchmarkError::Trial {
            trial: spec.id.clone(),
            message: format!(
                "output interval {} s is not a whole number of rigid steps of {h} s",
                spec.output_interval_s
            ),
        });
    }
    let mut scene = Scene::build(file, &ModelOptions::default())?;
    scene.initialize_muscles()?;
    let mut observer = observer(&scene)?;
    let samples = (spec.duration_s / spec.output_interval_s + 1e-9).floor() as usize + 1;
    let mut record = TrialRecord::default();
    for n in 0..samples {
        if n > 0 {
            for _ in 0..per_sample {
                scene.step()?;
            }
        }
        record.push(sample(&scene, spec));
        if let Some(o) = observer.as_mut() {
            o.sample(&scene)?;
        }
    }
    if let Some(o) = observer {
        o.finish()?;
    }
    Ok(record)
}

fn sample(scene: &Scene, spec: &TrialSpec) -> [f64; 7] {
    let actuator = scene
        .handles()
        .muscle(MUSCLE)
        .and_then(|h| scene.muscles().get(h))
        .expect("the trial scene has its muscle");
    let (Some(input), Some(output)) = (actuator.last_input(), actuator.last_output()) else {
        unreachable!("the muscles are initialised before the first sample");
    };
    let (lce, vce) = spec
        .profile
        .ce_state(actuator.model(), &input, spec.variant)
        .unwrap_or((f64::NAN, f64::NAN));
    [
        input.time_s,
        input.path_length_m,
        input.path_velocity_m_per_s,
        output.activation,
        output.force_n.unwrap_or(0.0),
        lce,
        vce,
    ]
}
