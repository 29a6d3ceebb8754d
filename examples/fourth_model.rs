//! A fourth muscle model, defined here and registered at run time, run through the same
//! library code as the three built-in ones: the reference stepping of `musclebench simulate`, a
//! scene on the one-muscle rig, and the whole benchmark scorecard.
//!
//! The model is a Hill model with a rigid tendon (the path is the contractile element) whose
//! force-length and force-velocity relations are linear and whose active force scales with
//! the activation:
//!
//! `F = f_o·(a·f_L(l/l_o)·f_V(v/(l_o·v_max)) + f_PE(l/l_o))`, with
//! `f_L(x) = max(0, 1 − |x − 1|/w)`, `f_V(u) = clamp(1 + u, 0, f_ecc)` (`u > 0` lengthening)
//! and `f_PE(x) = k·max(0, x − 1)`.
//!
//! It has no activation dynamics: an excitation is taken as the activation. Its parameters
//! are the `[linear_hill]` tables of `models/linear_hill/`, its benchmark profile
//! `models/profiles/linear_hill.toml`.
//!
//! Run with `cargo run --release --example fourth_model -- OUT_DIR [--smoke]`: the benchmark's
//! `summary.json`, `report.md`, figures and CSVs for the four models go to `OUT_DIR`.

use std::error::Error;
use std::path::{Path, PathBuf};

use benchmark::data::DataLocation;
use benchmark::experiment::{Experiment, Scope};
use benchmark::experiments::active_lengthening::ActiveLengthening;
use benchmark::experiments::force_length::ForceLength;
use benchmark::experiments::force_velocity::ForceVelocity;
use benchmark::experiments::impedance::Impedance;
use benchmark::runner::{RunOptions, RunSummary, run_benchmark};
use benchmark::trial::{ProjectPaths, workspace_root};
use muscle::error::ModelError;
use muscle::model::{ensure_finite, validate_input, validate_time_step};
use muscle::params::{Bounds, ParameterFile};
use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};
use muscle::{
    ModelId, ModelOptions, ModelSpec, MuscleInput, MuscleModel, MuscleOutput, ParamError, Registry,
};
use rapier_actuator::{Scene, SceneFile};

/// The model's name: its table in parameter files and its key in results.
const NAME: &str = "linear_hill";

/// The model's registry entry.
static LINEAR_HILL: ModelSpec = ModelSpec {
    name: NAME,
    display_name: "Linear Hill",
    // Okabe–Ito reddish purple, distinct from the three built-in models' colours.
    colour: [204, 121, 167],
    build: |file, _options| {
        Ok(Box::new(LinearHill::new(LinearHillParams::from_file(
            file,
        )?)))
    },
    benchmark_profile: Some("profiles/linear_hill.toml"),
};

/// The parameters of the `[linear_hill]` table.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LinearHillParams {
    /// Peak isometric force `f_o`, N.
    peak_isometric_force_n: f64,
    /// Optimal fibre length `l_o`, m (the path's length at the force-length peak).
    optimal_fibre_length_m: f64,
    /// Maximum shortening velocity `v_max`, `l_o`/s.
    maximum_velocity_lo_per_s: f64,
    /// Half width `w` of the force-length triangle, `l_o`.
    force_length_half_width: f64,
    /// Upper bound `f_ecc` of the force-velocity factor.
    eccentric_force_max: f64,
    /// Passive stiffness `k`, `f_o` per `l_o` of stretch beyond `l_o`.
    passive_stiffness: f64,
}

impl LinearHillParams {
    /// Reads and validates the `[linear_hill]` table of `file`.
    fn from_file(file: &ParameterFile) -> Result<Self, ParamError> {
        let mut t = file.model_table(NAME)?;
        let params = Self {
            peak_isometric_force_n: t.number("peak_isometric_force_n", Bounds::FORCE_N)?,
            optimal_fibre_length_m: t.number("optimal_fibre_length_m", Bounds::LENGTH_M)?,
            maximum_velocity_lo_per_s: t.number("maximum_velocity_lo_per_s", Bounds::Positive)?,
            force_length_half_width: t.number("force_length_half_width", Bounds::Positive)?,
            eccentric_force_max: t.number("eccentric_force_max", Bounds::Within(1.0, 10.0))?,
            passive_stiffness: t.number("passive_stiffness", Bounds::NonNegative)?,
        };
        t.finish()?;
        Ok(params)
    }
}

/// Names of the model's diagnostics, in the order of [`LinearHill::diagnostics`].
const DIAGNOSTICS: [&str; 4] = [
    "fibre_length_norm",
    "fibre_velocity_norm",
    "active_force_n",
    "passive_force_n",
];

/// The linear rigid-tendon Hill model: stateless, so its reference stepping is exact at any
/// step.
#[derive(Debug, Clone)]
struct LinearHill {
    params: LinearHillParams,
    diagnostics: [f64; 4],
}

impl LinearHill {
    fn new(params: LinearHillParams) -> Self {
        Self {
            params,
            diagnostics: [f64::NAN; 4],
        }
    }

    /// The force at `input`, with the diagnostics of the evaluation.
    fn evaluate(&mut self, input: &MuscleInput) -> Result<MuscleOutput, ModelError> {
        validate_input(NAME, input)?;
        let p = &self.params;
        let length = input.path_length_m / p.optimal_fibre_length_m;
        let velocity =
            input.path_velocity_m_per_s / (p.optimal_fibre_length_m * p.maximum_velocity_lo_per_s);
        let activation = input.control.value();
        let force_length = (1.0 - (length - 1.0).abs() / p.force_length_half_width).max(0.0);
        let force_velocity = (1.0 + velocity).clamp(0.0, p.eccentric_force_max);
        let active = p.peak_isometric_force_n * activation * force_length * force_velocity;
        let passive = p.peak_isometric_force_n * p.passive_stiffness * (length - 1.0).max(0.0);
        let force = ensure_finite(NAME, "force_n", active + passive, input.time_s)?;
        self.diagnostics = [length, velocity, active, passive];
        Ok(MuscleOutput {
            force_n: Some(force),
            activation,
        })
    }
}

impl MuscleModel for LinearHill {
    fn name(&self) -> &'static str {
        NAME
    }

    fn reference_time_step_s(&self) -> f64 {
        1e-4
    }

    fn initialize(&mut self, input: &MuscleInput) -> Result<MuscleOutput, ModelError> {
        self.evaluate(input)
    }

    fn step(&mut self, input: &MuscleInput, dt_s: f64) -> Result<MuscleOutput, ModelError> {
        validate_time_step(NAME, input.time_s, dt_s)?;
        self.evaluate(input)
    }

    fn state_names(&self) -> &'static [&'static str] {
        &[]
    }

    fn state(&self) -> &[f64] {
        &[]
    }

    fn diagnostic_names(&self) -> &'static [&'static str] {
        &DIAGNOSTICS
    }

    fn diagnostics(&self) -> &[f64] {
        &self.diagnostics
    }
}

/// What [`run`] found, besides the benchmark's files.
#[derive(Debug)]
struct Outcome {
    /// Force of the isometric reference run at `l_o` and full activation, N.
    isometric_force_n: f64,
    /// Peak force of the scene's 9 mm stretch, N.
    scene_peak_force_n: f64,
    /// The benchmark run.
    benchmark: RunSummary,
}

/// Registers the model, then runs it through the reference stepping, a scene and the
/// benchmark (`scope`), writing the benchmark's outputs to `out`.
fn run(out: &Path, scope: Scope) -> Result<Outcome, Box<dyn Error>> {
    let registry = Registry::builtin().with(ModelId::new(&LINEAR_HILL))?;
    let model = registry
        .get(NAME)
        .ok_or("the registry has just been given the model")?;
    let root = workspace_root();
    let paths = ProjectPaths::in_workspace(&root);
    let hl2002 = paths.models_dir.join("linear_hill/hl2002.toml");

    // 1. The reference stepping of `musclebench simulate`: an isometric contraction at l_o.
    let file = ParameterFile::load_in(&hl2002, &registry)?;
    let mut muscle = model.build(&file, &ModelOptions::default())?;
    let l_o = 0.0489606;
    let history = Trajectory::new(
        vec![0.0, 0.1, 0.101, 0.5],
        vec![l_o; 4],
        vec![0.0, 0.0, 1.0, 1.0],
        ControlKind::Activation,
    )?;
    let mut isometric_force_n = f64::NAN;
    ReferenceStepping::at_1khz(muscle.reference_time_step_s())?.run(
        muscle.as_mut(),
        &history,
        |record| isometric_force_n = record.force_n.unwrap_or(f64::NAN),
    )?;

    // 2. A scene: the 9 mm, 9 mm/s stretch of scenes/benchmark/ on the one-muscle rig.
    let scene_file = out.join("linear_hill_stretch.toml");
    std::fs::create_dir_all(out)?;
    std::fs::write(&scene_file, stretch_scene(&paths, &hl2002))?;
    let mut scene = Scene::build(
        SceneFile::load_in(&scene_file, &registry)?,
        &ModelOptions::default(),
    )?;
    scene.initialize_muscles()?;
    let soleus = scene
        .handles()
        .muscle("soleus")
        .ok_or("the scene has its muscle")?;
    let mut scene_peak_force_n = 0.0_f64;
    while scene.steps_taken() < scene.total_steps() {
        scene.step()?;
        let force = scene
            .muscles()
            .get(soleus)
            .and_then(|m| m.last_output())
            .and_then(|o| o.force_n)
            .unwrap_or(0.0);
        scene_peak_force_n = scene_peak_force_n.max(force);
    }

    // 3. The benchmark scorecard of the four models.
    let data = DataLocation::locate(None, &root);
    let impedance = Impedance::new(&data)?;
    let experiments: [&dyn Experiment; 4] =
        [&ForceLength, &ForceVelocity, &ActiveLengthening, &impedance];
    let options = RunOptions {
        models: registry.models().to_vec(),
        scope,
        threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
        out_dir: out.to_path_buf(),
        data,
        paths,
    };
    let benchmark = run_benchmark(&experiments, &options, &|_, _| {})?;
    Ok(Outcome {
        isometric_force_n,
        scene_peak_force_n,
        benchmark,
    })
}

/// The scene file of a 9 mm stretch at 9 mm/s from the HL2002 reference length, activation 1.
fn stretch_scene(paths: &ProjectPaths, parameters: &Path) -> String {
    format!(
        r#"description = "HL2002 9 mm at 9 mm/s active stretch, linear Hill model"
urdf = "{urdf}"
joint_model = "impulse"
fixed_root = true
gravity_m_per_s2 = [0.0, 0.0, 0.0]
time_step_s = 0.001
duration_s = 5.0
solver_iterations = 1

[[muscles]]
name = "soleus"
model = "{NAME}"
parameters = "{parameters}"
path = [
  {{ link = "ground", point_m = [-0.0452658, 0.0, 0.0] }},
  {{ link = "carriage", point_m = [0.0, 0.0, 0.0] }},
]

[muscles.control]
kind = "activation"
waveform = "piecewise_linear"
time_s = [0.0, 0.949, 0.95, 5.0]
value = [0.0, 0.0, 1.0, 1.0]

[[drivers]]
joint = "slide"
waveform = "ramp"
from = 0.0
to = 0.009
start_s = 2.38
end_s = 3.38

[probes]
bodies = ["carriage"]
joints = ["slide"]
muscles = ["soleus"]
every = 1
"#,
        urdf = paths.rig_urdf.display(),
        parameters = parameters.display(),
    )
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut out = None;
    let mut scope = Scope::Full;
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--smoke" => scope = Scope::Smoke,
            other => out = Some(PathBuf::from(other)),
        }
    }
    let out = out.ok_or("usage: fourth_model OUT_DIR [--smoke]")?;
    let outcome = run(&out, scope)?;
    println!(
        "isometric force at l_o: {:.6} N; peak force of the stretch scene: {:.6} N",
        outcome.isometric_force_n, outcome.scene_peak_force_n
    );
    println!(
        "benchmark: {} trials; wrote {}/summary.json, {}/report.md and {} other files",
        outcome.benchmark.trials,
        out.display(),
        out.display(),
        outcome.benchmark.files.len().saturating_sub(2)
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;
    use std::collections::BTreeSet;

    /// Every key path of `value` (objects' keys joined by `.`, arrays' elements as `[]`), each
    /// with whether its value is null.
    fn key_paths(value: &Value, prefix: &str, paths: &mut BTreeSet<(String, bool)>) {
        match value {
            Value::Object(map) => {
                for (key, v) in map {
                    let path = format!("{prefix}.{key}");
                    paths.insert((path.clone(), v.is_null()));
                    key_paths(v, &path, paths);
                }
            }
            Value::Array(items) => {
                for item in items {
                    key_paths(item, &format!("{prefix}[]"), paths);
                }
            }
            _ => {}
        }
    }

    /// The subtrees of `value` keyed by a model's name, by model, with the path to them.
    fn model_subtrees<'a>(
        value: &'a Value,
        path: &str,
        models: &[&str],
        found: &mut Vec<(String, &'a str, &'a Value)>,
    ) {
        if let Value::Object(map) = value {
            for (key, v) in map {
                match models.iter().find(|m| **m == key) {
                    Some(_) => found.push((path.to_string(), key.as_str(), v)),
                    None => model_subtrees(v, &format!("{path}.{key}"), models, found),
                }
            }
        }
    }

    #[test]
    fn the_fourth_model_runs_everywhere_and_its_summary_has_every_key_of_the_three() {
        let out = tempfile::tempdir().unwrap();
        let outcome = run(out.path(), Scope::Smoke).unwrap();
        // At l_o with activation 1 and no velocity: f_L = f_V = 1, no passive force, so f_o.
        assert!((outcome.isometric_force_n - 21.638090).abs() < 1e-9);
        // During the ramp (lengthening at u = 0.009/(l_o·v_max)) the force is
        // f_o·(f_L·(1 + u) + 2·max(0, l/l_o − 1)): rising below l_o, falling beyond it (the
        // passive slope 2 is below the active one 2·(1 + u)), so the peak is at l_o, where it is
        // f_o·(1 + u); the path passes l_o within a rigid step (9 µm, 2e-4 l_o).
        let u = 0.009 / (0.0489606 * 2.7357877);
        let expected = 21.638090 * (1.0 + u);
        assert!(
            (outcome.scene_peak_force_n - expected).abs() < 1e-3 * expected,
            "{} vs {expected}",
            outcome.scene_peak_force_n
        );

        let text = std::fs::read_to_string(out.path().join("summary.json")).unwrap();
        let summary: Value = serde_json::from_str(&text).unwrap();
        let models = ["mat156", "ehtm", "vexat", NAME];
        let mut subtrees = Vec::new();
        model_subtrees(&summary, "", &models, &mut subtrees);
        let places: BTreeSet<&str> = subtrees.iter().map(|(p, _, _)| p.as_str()).collect();
        assert!(!places.is_empty(), "no results keyed by model");
        for place in places {
            let at = |name: &str| {
                subtrees
                    .iter()
                    .find(|(p, m, _)| p == place && *m == name)
                    .map(|(_, _, v)| *v)
            };
            let fourth = at(NAME).unwrap_or_else(|| panic!("{place}: no `{NAME}` entry"));
            let mut own = BTreeSet::new();
            key_paths(fourth, "", &mut own);
            for builtin in &models[..3] {
                let Some(value) = at(builtin) else { continue };
                let mut theirs = BTreeSet::new();
                key_paths(value, "", &mut theirs);
                for (path, _) in theirs {
                    // The key is there, or an enclosing key is null (a metric that does not
                    // apply).
                    let present = own.iter().any(|(p, null)| {
                        *p == path || (*null && path.starts_with(&format!("{p}.")))
                    });
                    assert!(present, "{place}.{NAME} lacks `{path}` of {builtin}");
                }
            }
        }
    }
}
