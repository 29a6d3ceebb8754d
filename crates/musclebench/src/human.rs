//! `musclebench human`: every human scene for every model and control mode, in parallel, with
//! `summary.json`, `report.md`, PNG plots and one CSV of time series per run.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use benchmark::figure_style::model_color;
use benchmark::runner::write_file;
use figure::{Band, Color, Figure, Panel, Series, SeriesStyle, VerticalLine};
use human_scene::batch::{ObserverFactory, PlannedRun, run_all_observed};
use human_scene::metrics::{FallMetrics, Metrics, Peak, SledMetrics};
use human_scene::{ControlMode, ControlSettings, RunResult, RunSpec};
use muscle::ModelId;
use serde_json::{Map, Value, json};

use crate::output::{OutputDir, OutputError};

/// The four scenes of `scenes/human/`, in report order.
pub const HUMAN_SCENES: [&str; 4] = ["sled_2g5", "sled_5g", "fall_sideways", "fall_backward"];

/// What `musclebench human` runs.
#[derive(Debug, Clone)]
pub struct HumanOptions {
    /// Output directory.
    pub out: PathBuf,
    /// The scenes: names of [`HUMAN_SCENES`] or paths of scene files of the same form
    /// (ending in `.toml`); their file names (without `.toml`) must differ.
    pub scenes: Vec<String>,
    /// The models.
    pub models: Vec<ModelId>,
    /// The control modes.
    pub controls: Vec<ControlMode>,
    /// Control levels and reflex constants.
    pub settings: ControlSettings,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Show a progress bar.
    pub progress_bar: bool,
    /// One Rerun recording per run under `out/recordings/<scene>/<model>_<control>.rrd`.
    pub record: bool,
}

/// Record every this many rigid steps (2 ms at the scenes' 0.2 ms step).
pub const RECORD_EVERY_STEPS: usize = 10;

/// Why `musclebench human` failed.
#[derive(Debug, thiserror::Error)]
pub enum HumanError {
    /// A run failed.
    #[error(transparent)]
    Scene(#[from] human_scene::HumanSceneError),
    /// An output file cannot be written.
    #[error(transparent)]
    Write(#[from] benchmark::BenchmarkError),
    /// A figure cannot be written.
    #[error("{file}: {source}")]
    Figure {
        /// The file.
        file: PathBuf,
        /// The figure's error.
        #[source]
        source: figure::FigureError,
    },
    /// `--record` in a build without Rerun.
    #[error("--record: {}", crate::NO_RERUN)]
    NoRerun,
    /// The output cannot be prepared or put in place.
    #[error(transparent)]
    Place(#[from] OutputError),
    /// An unknown scene name.
    #[error(
        "unknown human scene `{0}` (known: sled_2g5, sled_5g, fall_sideways, fall_backward, or \
         the path of a scene file ending in .toml)"
    )]
    UnknownScene(String),
    /// Two scenes of one batch whose outputs would share a name.
    #[error(
        "two scenes are called `{name}` ({first} and {second}): their outputs would overwrite \
         each other; rename one file"
    )]
    SameSceneName {
        /// The file name without `.toml`.
        name: String,
        /// The first file.
        first: PathBuf,
        /// The second file.
        second: PathBuf,
    },
}

/// A run that failed: which, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct FailedRun {
    /// The scene.
    pub scene: String,
    /// The model.
    pub model: ModelId,
    /// The control mode.
    pub control: ControlMode,
    /// The error.
    pub message: String,
}

impl FailedRun {
    /// `<scene> <model> <control>: <error>`, as stderr and `run_info.json` list it.
    pub fn line(&self) -> String {
        format!(
            "{} {} {}: {}",
            self.scene, self.model, self.control, self.message
        )
    }
}

/// What a finished `musclebench human` produced.
#[derive(Debug)]
pub struct HumanReport {
    /// The runs that finished, in plan order (scene, model, control).
    pub results: Vec<RunResult>,
    /// The runs that failed.
    pub failed: Vec<FailedRun>,
    /// The files written, `summary.json`, then `run_info.json` last.
    pub files: Vec<PathBuf>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// Runs every scene × model × control and writes the outputs, all at once when every run has
/// ended ([`crate::output`]); a run that failed is listed in `summary.json`, `report.md` and
/// `run_info.json` and in [`HumanReport::failed`].
pub fn run_human(options: &HumanOptions) -> Result<HumanReport, HumanError> {
    let started = std::time::Instant::now();
    let root = benchmark::trial::workspace_root();
    // A mode that cannot drive a model (umat43-reflex without VEXAT) stops the batch before
    // any run starts.
    for &control in &options.controls {
        if let Some(&model) = options.models.iter().find(|m| !control.applies_to(**m)) {
            return Err(HumanError::Scene(
                human_scene::HumanSceneError::ControlForModel {
                    control: control.name(),
                    model: model.name(),
                },
            ));
        }
    }
    let scenes = scene_files(&options.scenes, &root)?;
    let mut plan = Vec::new();
    for scene in &scenes.files {
        for &model in &options.models {
            for &control in &options.controls {
                plan.push(PlannedRun {
                    scene: scene.clone(),
                    spec: RunSpec {
                        model,
                        control,
                        settings: options.settings,
                    },
                });
            }
        }
    }
    let mut inputs = vec![root.join("scenes/human")];
    inputs.extend(scenes.files.iter().cloned());
    let output = OutputDir::prepare(&options.out, "human", &inputs)?;
    let out = output.staging();
    let (threads, warning) = crate::options::worker_threads(options.threads, plan.len(), "runs");
    if let Some(warning) = warning {
        eprintln!("warning: {warning}");
    }
    let bar = options.progress_bar.then(|| {
        let bar = indicatif::ProgressBar::new(plan.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} runs ({eta} left)",
            )
            .expect("a valid template"),
        );
        bar
    });
    let progress = |done: usize, _total: usize| {
        if let Some(bar) = &bar {
            bar.set_position(done as u64);
        }
    };
    let recordings = out.join("recordings");
    let factory = recorder_factory(&recordings, options.record)?;
    let outcomes = run_all_observed(&plan, threads, &progress, factory.as_deref());
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let mut results = Vec::new();
    let mut failed = Vec::new();
    for (planned, outcome) in plan.iter().zip(outcomes) {
        match outcome {
            Ok(r) => results.push(r),
            Err(e) => failed.push(FailedRun {
                scene: planned
                    .scene
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                model: planned.spec.model,
                control: planned.spec.control,
                message: e.to_string(),
            }),
        }
    }
    for r in &results {
        let file = out
            .join(&r.scene)
            .join(format!("{}_{}.csv", r.model.name(), r.control.name()));
        write_file(&file, &series_csv(r))?;
    }
    let summary = summary_json(&results, &failed, &options.settings);
    write_file(
        &out.join("summary.json"),
        &serde_json::to_string_pretty(&summary).unwrap_or_default(),
    )?;
    for (name, figure) in figures(&results, &scenes.pulse_onsets) {
        let file = out.join(format!("{name}.png"));
        figure
            .save_png(&file)
            .map_err(|source| HumanError::Figure {
                file: output.final_path(&file),
                source,
            })?;
    }
    write_file(
        &out.join("report.md"),
        &report(&results, &failed, &options.settings, &scenes.pulse_onsets),
    )?;
    let files = output.commit(&failed.iter().map(FailedRun::line).collect::<Vec<_>>())?;
    Ok(HumanReport {
        results,
        failed,
        files,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

/// The scene files of `scenes` (names of [`HUMAN_SCENES`] or paths ending in `.toml`), each
/// parsed, so that a file that is not a scene stops the batch before any run starts.
fn scene_files(scenes: &[String], root: &Path) -> Result<SceneFiles, HumanError> {
    let mut files: Vec<PathBuf> = Vec::new();
    let mut pulse_onsets = Vec::new();
    for scene in scenes {
        let file = if HUMAN_SCENES.contains(&scene.as_str()) {
            root.join("scenes/human").join(format!("{scene}.toml"))
        } else if scene.ends_with(".toml") {
            PathBuf::from(scene)
        } else {
            return Err(HumanError::UnknownScene(scene.clone()));
        };
        let scene = human_scene::HumanSceneFile::load(&file)?;
        let name = scene.name();
        if let human_scene::scene_file::SceneEvent::Sled(sled) = &scene.event {
            pulse_onsets.push((name.clone(), sled.onset_s));
        }
        if let Some(first) = files.iter().find(|f| f.file_stem() == file.file_stem()) {
            return Err(HumanError::SameSceneName {
                name,
                first: first.clone(),
                second: file,
            });
        }
        files.push(file);
    }
    Ok(SceneFiles {
        files,
        pulse_onsets,
    })
}

/// The scene files of a batch, and the sled pulses' onsets by scene name, s.
struct SceneFiles {
    files: Vec<PathBuf>,
    pulse_onsets: Vec<(String, f64)>,
}

#[cfg(feature = "rerun")]
fn recorder_factory(dir: &Path, record: bool) -> Result<Option<Box<ObserverFactory>>, HumanError> {
    use human_scene::record::HumanRecorder;
    if !record {
        return Ok(None);
    }
    let dir = dir.to_path_buf();
    Ok(Some(Box::new(
        move |planned: &PlannedRun, run: &human_scene::HumanRun| {
            let scene = planned
                .scene
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let folder = dir.join(scene);
            std::fs::create_dir_all(&folder).map_err(|source| {
                benchmark::BenchmarkError::Output {
                    file: folder.clone(),
                    source,
                }
            })?;
            let file = folder.join(format!(
                "{}_{}.rrd",
                planned.spec.model.name(),
                planned.spec.control.name()
            ));
            let recorder = HumanRecorder::to_file(&file, run, RECORD_EVERY_STEPS).map_err(|e| {
                benchmark::BenchmarkError::Observer {
                    file: file.clone(),
                    source: Box::new(e),
                }
            })?;
            Ok(Box::new(recorder) as Box<dyn human_scene::run::RunObserver>)
        },
    )))
}

#[cfg(not(feature = "rerun"))]
fn recorder_factory(_dir: &Path, record: bool) -> Result<Option<Box<ObserverFactory>>, HumanError> {
    if record {
        Err(HumanError::NoRerun)
    } else {
        Ok(None)
    }
}

/// The time series of a run as CSV.
fn series_csv(r: &RunResult) -> String {
    let s = &r.series;
    let sled = matches!(r.metrics, Metrics::Sled(_));
    let mut out = String::new();
    if sled {
        out.push_str("time_s,head_excursion_m,t1_excursion_m,pelvis_excursion_m,head_pitch_deg,neck_force_n,neck_moment_n_m\n");
        for i in 0..s.time_s.len() {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{}",
                s.time_s[i],
                s.head_excursion_m[i],
                s.t1_excursion_m[i],
                s.pelvis_excursion_m[i],
                s.head_pitch_deg[i],
                s.neck_force_n.get(i).copied().unwrap_or(f64::NAN),
                s.neck_moment_n_m.get(i).copied().unwrap_or(f64::NAN)
            );
        }
    } else {
        out.push_str("time_s,pelvis_height_m,head_height_m,hip_contact_force_n\n");
        for i in 0..s.time_s.len() {
            let _ = writeln!(
                out,
                "{},{},{},{}",
                s.time_s[i], s.pelvis_height_m[i], s.head_height_m[i], s.hip_contact_force_n[i]
            );
        }
    }
    out
}

fn number(v: f64) -> Value {
    benchmark::experiment::json_number(Some(v))
}

fn option(v: Option<f64>) -> Value {
    v.map_or(Value::Null, number)
}

fn peak(map: &mut Map<String, Value>, name: &str, unit: &str, p: &Peak) {
    map.insert(format!("{name}_{unit}"), number(p.value));
    map.insert(format!("{name}_time_s"), number(p.time_s));
}

fn sled_json(m: &SledMetrics) -> Map<String, Value> {
    let mut map = Map::new();
    peak(&mut map, "head_excursion", "m", &m.head_excursion_m);
    peak(&mut map, "t1_excursion", "m", &m.t1_excursion_m);
    peak(&mut map, "pelvis_excursion", "m", &m.pelvis_excursion_m);
    peak(&mut map, "head_pitch", "deg", &m.head_pitch_deg);
    peak(&mut map, "neck_force", "n", &m.neck_force_n);
    peak(&mut map, "neck_moment", "n_m", &m.neck_moment_n_m);
    map.insert("pre_pulse_drift_m".into(), number(m.pre_pulse_drift_m));
    for (band, p) in &m.belt_tension_n {
        peak(&mut map, &format!("{band}_belt_tension"), "n", p);
    }
    map
}

fn fall_json(m: &FallMetrics) -> Map<String, Value> {
    let mut map = Map::new();
    map.insert(
        "pelvis_impact_velocity_m_per_s".into(),
        option(m.pelvis_impact_velocity_m_per_s),
    );
    map.insert(
        "head_impact_velocity_m_per_s".into(),
        option(m.head_impact_velocity_m_per_s),
    );
    map.insert(
        "hand_impact_velocity_m_per_s".into(),
        option(m.hand_impact_velocity_m_per_s),
    );
    map.insert(
        "time_to_pelvis_contact_s".into(),
        option(m.time_to_pelvis_contact_s),
    );
    map.insert(
        "time_to_hand_contact_s".into(),
        option(m.time_to_hand_contact_s),
    );
    map.insert(
        "hip_contact_force_n".into(),
        option(m.hip_contact_force_n.map(|p| p.value)),
    );
    map.insert(
        "hip_contact_force_time_s".into(),
        option(m.hip_contact_force_n.map(|p| p.time_s)),
    );
    map
}

/// `summary.json`: `human.<scene>.<model>.<control>.{...}` (`{"failed": message}` for a run
/// that failed), plus the control settings.
pub fn summary_json(
    results: &[RunResult],
    failed: &[FailedRun],
    settings: &ControlSettings,
) -> Value {
    let mut human = Map::new();
    let mut insert =
        |scene: &str, model: ModelId, control: ControlMode, map: Map<String, Value>| {
            let scene = human
                .entry(scene.to_string())
                .or_insert_with(|| Value::Object(Map::new()));
            if let Value::Object(scene) = scene {
                let model = scene
                    .entry(model.name().to_string())
                    .or_insert_with(|| Value::Object(Map::new()));
                if let Value::Object(model) = model {
                    model.insert(control.name().to_string(), Value::Object(map));
                }
            }
        };
    for f in failed {
        let mut map = Map::new();
        map.insert("failed".into(), Value::String(f.message.clone()));
        insert(&f.scene, f.model, f.control, map);
    }
    for r in results {
        let mut map = match &r.metrics {
            Metrics::Sled(m) => sled_json(m),
            Metrics::Fall(m) => fall_json(m),
        };
        map.insert(
            "worst_range_violation_rad".into(),
            number(r.worst_range_violation.0),
        );
        map.insert(
            "worst_range_violation_joint".into(),
            Value::String(r.worst_range_violation.1.clone()),
        );
        map.insert("neck_reflex_onset_s".into(), option(r.neck_reflex_onset_s));
        if !r.validity.is_empty() {
            let validity =
                crate::validity::validity_json(r.validity.iter().map(|(n, v)| (n.as_str(), v)));
            map.insert("validity".into(), Value::Object(validity));
        }
        insert(&r.scene, r.model, r.control, map);
    }
    json!({
        "human": human,
        "control_settings": serde_json::to_value(settings).unwrap_or(Value::Null),
    })
}

fn control_color(control: ControlMode) -> Color {
    match control {
        ControlMode::Off => Color {
            r: 120,
            g: 120,
            b: 120,
        },
        ControlMode::Relaxed => Color {
            r: 31,
            g: 119,
            b: 180,
        },
        ControlMode::Braced => Color {
            r: 214,
            g: 39,
            b: 40,
        },
        ControlMode::Reflex => Color {
            r: 44,
            g: 160,
            b: 44,
        },
        ControlMode::Umat43Reflex => Color {
            r: 148,
            g: 103,
            b: 189,
        },
    }
}

/// Whether `scene`'s runs in `results` are sled runs (by their metrics, not their name, so that
/// a scene file of the user's own is reported as what it is).
fn is_sled(results: &[RunResult], scene: &str) -> bool {
    results
        .iter()
        .any(|r| r.scene == scene && matches!(r.metrics, Metrics::Sled(_)))
}

/// The scenes and the models of `results`, each once, in the order they first appear.
fn scenes_and_models(results: &[RunResult]) -> (Vec<&str>, Vec<ModelId>) {
    let mut scenes: Vec<&str> = Vec::new();
    let mut models: Vec<ModelId> = Vec::new();
    for r in results {
        if !scenes.contains(&r.scene.as_str()) {
            scenes.push(&r.scene);
        }
        if !models.contains(&r.model) {
            models.push(r.model);
        }
    }
    (scenes, models)
}

/// The plots: head excursion against time per sled scene (a panel per model, a line per
/// control mode, the pulse onset marked), and the fall impact speeds (a panel per fall scene
/// and body part, the control modes as categories, a marker per model, the published mean ±
/// SD of Choi et al. 2015 as a band).
fn figures(results: &[RunResult], pulse_onsets: &[(String, f64)]) -> Vec<(String, Figure)> {
    let mut figures = Vec::new();
    let (scenes, models) = scenes_and_models(results);
    for scene in scenes.iter().filter(|s| is_sled(results, s)) {
        let onset = pulse_onsets.iter().find(|(name, _)| name == scene);
        let panels = models
            .iter()
            .map(|&model| {
                let mut panel = Panel::new(
                    model.name().to_uppercase(),
                    "time (s)",
                    "head CoM forward excursion (m)",
                );
                for r in results
                    .iter()
                    .filter(|r| r.scene == *scene && r.model == model)
                {
                    let points = r
                        .series
                        .time_s
                        .iter()
                        .zip(&r.series.head_excursion_m)
                        .map(|(t, x)| (*t, *x))
                        .collect();
                    panel.series.push(Series::new(
                        r.control.name(),
                        points,
                        SeriesStyle::Line,
                        control_color(r.control),
                    ));
                }
                if let Some((_, onset_s)) = onset {
                    panel.vertical_lines.push(VerticalLine {
                        x: *onset_s,
                        label: "pulse onset".into(),
                    });
                }
                panel
            })
            .collect();
        figures.push((
            format!("{scene}_head_excursion"),
            Figure::new(
                format!("{scene}: head excursion relative to the sled"),
                models.len().max(1),
                panels,
            ),
        ));
    }
    let falls: Vec<&&str> = scenes.iter().filter(|s| !is_sled(results, s)).collect();
    if !falls.is_empty() {
        let controls: Vec<ControlMode> = ControlMode::ALL
            .into_iter()
            .chain(ControlMode::EXTRA)
            .filter(|c| results.iter().any(|r| r.control == *c))
            .collect();
        let mut panels = Vec::new();
        for scene in falls {
            for (what, mean, sd) in FALL_IMPACT_REFERENCES {
                let mut panel = Panel::new(
                    format!("{scene}: {what}"),
                    "control mode",
                    "downward speed at first contact (m/s)",
                );
                panel.x_categories = controls.iter().map(|c| c.name().to_string()).collect();
                panel.bands.push(Band {
                    label: format!("Choi 2015: {mean} ± {sd} m/s"),
                    y_low: mean - sd,
                    y_high: mean + sd,
                    color: Color::rgb(120, 120, 120),
                });
                for (m, &model) in models.iter().enumerate() {
                    // Side by side within a category, so that equal speeds stay visible.
                    let dodge = 0.12 * (m as f64 - (models.len() as f64 - 1.0) / 2.0);
                    let points = results
                        .iter()
                        .filter(|r| r.scene == **scene && r.model == model)
                        .filter_map(|r| {
                            let Metrics::Fall(f) = &r.metrics else {
                                return None;
                            };
                            let speed = impact_speed(f, what)?;
                            let x = controls.iter().position(|c| *c == r.control)?;
                            Some((x as f64 + dodge, speed))
                        })
                        .collect();
                    panel.series.push(Series::new(
                        model.name(),
                        points,
                        SeriesStyle::Markers,
                        model_color(model),
                    ));
                }
                panels.push(panel);
            }
        }
        figures.push((
            "fall_impact_velocities".to_string(),
            Figure::new(
                "Falls: downward speed at first contact, against real falls",
                FALL_IMPACT_REFERENCES.len(),
                panels,
            ),
        ));
    }
    figures
}

fn find<'a>(
    results: &'a [RunResult],
    scene: &str,
    model: ModelId,
    control: ControlMode,
) -> Option<&'a RunResult> {
    results
        .iter()
        .find(|r| r.scene == scene && r.model == model && r.control == control)
}

fn sled_of(r: Option<&RunResult>) -> Option<&SledMetrics> {
    match r.map(|r| &r.metrics) {
        Some(Metrics::Sled(m)) => Some(m),
        _ => None,
    }
}

/// `v` to `digits` decimals, without the sign of a value that rounds to zero (`-0.000` is
/// `0.000`); `–` when not finite.
fn fmt(v: f64, digits: usize) -> String {
    benchmark::numbers::fixed(v, digits)
}

fn fmt_option(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".to_string(), |v| fmt(v, digits))
}

/// The first neck-muscle reflex onset of a sled run, ms after its pulse onset.
fn reflex_after_pulse_ms(r: &RunResult, pulse_onsets: &[(String, f64)]) -> Option<f64> {
    let onset = pulse_onsets.iter().find(|(s, _)| *s == r.scene)?.1;
    Some(1000.0 * (r.neck_reflex_onset_s? - onset))
}

/// The speed at first floor contact of `what` (`pelvis`, `head` or `hand`, the body parts of
/// [`FALL_IMPACT_REFERENCES`]), m/s, if it touched.
fn impact_speed(m: &FallMetrics, what: &str) -> Option<f64> {
    match what {
        "pelvis" => m.pelvis_impact_velocity_m_per_s,
        "head" => m.head_impact_velocity_m_per_s,
        _ => m.hand_impact_velocity_m_per_s,
    }
    .map(f64::abs)
}

/// The published references of the summary: (what, mean, standard deviation), m/s.
const FALL_IMPACT_REFERENCES: [(&str, f64, f64); 3] = [
    ("pelvis", 2.14, 0.63),
    ("head", 2.91, 0.86),
    ("hand", 2.87, 1.60),
];

/// The report's opening summary: each published reference with its criterion and a verdict
/// per model, the volunteer findings counted, the failed runs, and in words where the model
/// falls short.
fn summary_section(
    results: &[RunResult],
    failed: &[FailedRun],
    pulse_onsets: &[(String, f64)],
) -> String {
    let mut md = String::from("## Summary\n\n");
    let mut short: Vec<String> = Vec::new();
    let (scenes, models) = scenes_and_models(results);
    if !failed.is_empty() {
        let _ = writeln!(
            md,
            "**{} of {} runs failed** (listed under \"Failed runs\"); the verdicts below use \
             the others.\n",
            failed.len(),
            failed.len() + results.len()
        );
    }
    // Sled excursions against the recalled volunteer range.
    let recalled = [("sled_2g5", 0.15, 0.20), ("sled_5g", 0.25, 0.30)];
    let mut rows = String::new();
    for (scene, low, high) in recalled {
        for &model in &models {
            let Some(m) = sled_of(find(results, scene, model, ControlMode::Relaxed)) else {
                continue;
            };
            let x = m.head_excursion_m.value;
            let verdict = if x < low {
                short.push(format!(
                    "{}: the relaxed head travels {} m at {scene}, {} m short of the recalled \
                     {low}–{high} m",
                    model.name().to_uppercase(),
                    fmt(x, 3),
                    fmt(low - x, 3)
                ));
                format!("below the range by {} m", fmt(low - x, 3))
            } else if x > high {
                short.push(format!(
                    "{}: the relaxed head travels {} m at {scene}, {} m beyond the recalled \
                     {low}–{high} m",
                    model.name().to_uppercase(),
                    fmt(x, 3),
                    fmt(x - high, 3)
                ));
                format!("above the range by {} m", fmt(x - high, 3))
            } else {
                "within the range".to_string()
            };
            let _ = writeln!(
                rows,
                "| {scene} | {} | {} m | {low}–{high} m | {verdict} |",
                model.name().to_uppercase(),
                fmt(x, 3)
            );
        }
    }
    if !rows.is_empty() {
        let _ = writeln!(
            md,
            "**Sled: relaxed head excursion** against the volunteers' excursions the sheet \
             recalls from Beeman et al. 2012 (order of magnitude only: its tables were not \
             available). Criterion: the peak forward excursion of the head centre of mass \
             relative to the sled lies in the recalled range.\n\n\
             | scene | model | head excursion | recalled range | verdict |\n|---|---|---|---|---|\n{rows}"
        );
    }
    // Fall impact velocities against Choi et al. 2015.
    let falls: Vec<&&str> = scenes.iter().filter(|s| !is_sled(results, s)).collect();
    let mut rows = String::new();
    for scene in &falls {
        for &model in &models {
            let runs: Vec<&FallMetrics> = results
                .iter()
                .filter(|r| r.scene == ***scene && r.model == model)
                .filter_map(|r| match &r.metrics {
                    Metrics::Fall(m) => Some(m),
                    Metrics::Sled(_) => None,
                })
                .collect();
            if runs.is_empty() {
                continue;
            }
            for (what, mean, sd) in FALL_IMPACT_REFERENCES {
                let speeds: Vec<f64> = runs.iter().filter_map(|m| impact_speed(m, what)).collect();
                if speeds.is_empty() {
                    continue;
                }
                let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let outside = speeds.iter().filter(|v| (*v - mean).abs() > sd).count();
                let verdict = if outside == 0 {
                    "all within one SD".to_string()
                } else {
                    let (below, above) = (
                        speeds.iter().filter(|v| **v < mean - sd).count(),
                        speeds.iter().filter(|v| **v > mean + sd).count(),
                    );
                    short.push(format!(
                        "{}: {what} impacts at {scene} of {}–{} m/s, {outside} of {} outside \
                         {mean} ± {sd} m/s ({below} slower, {above} faster)",
                        model.name().to_uppercase(),
                        fmt(lo, 2),
                        fmt(hi, 2),
                        speeds.len()
                    ));
                    format!(
                        "{outside} of {} outside ({below} slower, {above} faster)",
                        speeds.len()
                    )
                };
                let _ = writeln!(
                    rows,
                    "| {scene} | {} | {what} | {}–{} m/s ({} run{}) | {mean} ± {sd} m/s | {verdict} |",
                    model.name().to_uppercase(),
                    fmt(lo, 2),
                    fmt(hi, 2),
                    speeds.len(),
                    if speeds.len() == 1 { "" } else { "s" }
                );
            }
        }
    }
    if !rows.is_empty() {
        let _ = writeln!(
            md,
            "**Falls: vertical impact velocities** against Choi et al. 2015 (25 real falls of \
             older adults, mean ± SD). Criterion: each run's speed at first floor contact lies \
             within one standard deviation of the mean; the range is over the control modes \
             (a run in which that part never touches the floor has none).\n\n\
             | scene | model | part | this model | published | verdict |\n|---|---|---|---|---|---|\n{rows}"
        );
    }
    // Reflex timing, from the pulse onset.
    let mut rows = String::new();
    for r in results
        .iter()
        .filter(|r| r.control == ControlMode::Reflex && is_sled(results, &r.scene))
    {
        let (value, verdict) = match reflex_after_pulse_ms(r, pulse_onsets) {
            Some(ms) if (100.0..=130.0).contains(&ms) => (format!("{ms:.0} ms"), "within".into()),
            Some(ms) => {
                short.push(format!(
                    "{}: the first neck reflex at {} comes {ms:.0} ms after the pulse onset, \
                     outside the volunteers' 100–130 ms",
                    r.model.name().to_uppercase(),
                    r.scene
                ));
                (format!("{ms:.0} ms"), "outside".to_string())
            }
            None => ("none".to_string(), "no reflex".to_string()),
        };
        let _ = writeln!(
            rows,
            "| {} | {} | {value} | 100–130 ms | {verdict} |",
            r.scene,
            r.model.name().to_uppercase()
        );
    }
    if !rows.is_empty() {
        let _ = writeln!(
            md,
            "**Sled: first neck-muscle reflex** (reflex mode) against the volunteers' onsets \
             (the sheet's §8.6: about 100–130 ms after sled onset). Criterion: the first \
             reflex onset of any neck muscle, counted from the pulse onset, lies in \
             100–130 ms.\n\n| scene | model | onset after the pulse | published | verdict |\n|---|---|---|---|---|\n{rows}"
        );
    }
    // The volunteer findings, counted.
    let mut rows = String::new();
    for &model in &models {
        let findings = sled_findings(results, model, pulse_onsets);
        let checked: Vec<&Finding> = findings.iter().filter(|f| f.holds.is_some()).collect();
        if checked.is_empty() {
            continue;
        }
        let not: Vec<&str> = checked
            .iter()
            .filter(|f| f.holds == Some(false))
            .map(|f| f.statement.as_str())
            .collect();
        for statement in &not {
            short.push(format!(
                "{}: {statement} does not hold",
                model.name().to_uppercase()
            ));
        }
        let _ = writeln!(
            rows,
            "| {} | {} of {} | {} |",
            model.name().to_uppercase(),
            checked.len() - not.len(),
            checked.len(),
            if not.is_empty() {
                "–".to_string()
            } else {
                not.join("; ")
            }
        );
    }
    if !rows.is_empty() {
        let _ = writeln!(
            md,
            "**Volunteer findings** of the sheet's §8 (detailed under \"Volunteer findings\"). \
             Criterion: each finding's statement holds on this model's runs.\n\n\
             | model | hold | do not hold |\n|---|---|---|\n{rows}"
        );
    }
    if short.is_empty() {
        md.push_str("**Where the model falls short:** nowhere against these references.\n\n");
    } else {
        md.push_str("**Where the model falls short:**\n\n");
        for line in &short {
            let _ = writeln!(md, "- {line}");
        }
        md.push('\n');
    }
    md
}

/// One volunteer finding checked on the runs: the statement, whether it holds, and the numbers.
struct Finding {
    statement: String,
    holds: Option<bool>,
    numbers: String,
}

/// The volunteer findings of the sheet's §8 on one model's sled runs.
fn sled_findings(
    results: &[RunResult],
    model: ModelId,
    pulse_onsets: &[(String, f64)],
) -> Vec<Finding> {
    let get = |scene: &str, control: ControlMode| sled_of(find(results, scene, model, control));
    let mut findings = Vec::new();
    type Pick = fn(&SledMetrics) -> f64;
    let regions: [(&str, Pick); 3] = [
        ("head CoM", |m| m.head_excursion_m.value),
        ("T1", |m| m.t1_excursion_m.value),
        ("pelvis", |m| m.pelvis_excursion_m.value),
    ];
    for (region, pick) in regions {
        for control in [ControlMode::Relaxed, ControlMode::Braced] {
            if let (Some(low), Some(high)) = (get("sled_2g5", control), get("sled_5g", control)) {
                findings.push(Finding {
                    statement: format!(
                        "§8.1 severity: {region} excursion larger at 5 g than at 2.5 g ({control})"
                    ),
                    holds: Some(pick(high) > pick(low)),
                    numbers: format!("{} m vs {} m", fmt(pick(high), 3), fmt(pick(low), 3)),
                });
            }
        }
        for scene in ["sled_2g5", "sled_5g"] {
            if let (Some(relaxed), Some(braced)) = (
                get(scene, ControlMode::Relaxed),
                get(scene, ControlMode::Braced),
            ) {
                findings.push(Finding {
                    statement: format!("§8.2 bracing: braced < relaxed, {region}, {scene}"),
                    holds: Some(pick(braced) < pick(relaxed)),
                    numbers: format!("{} m vs {} m", fmt(pick(braced), 3), fmt(pick(relaxed), 3)),
                });
            }
        }
    }
    let reduction = |scene: &str| {
        let (r, b) = (
            get(scene, ControlMode::Relaxed)?,
            get(scene, ControlMode::Braced)?,
        );
        Some((r.head_excursion_m.value - b.head_excursion_m.value) / r.head_excursion_m.value)
    };
    if let (Some(low), Some(high)) = (reduction("sled_2g5"), reduction("sled_5g")) {
        findings.push(Finding {
            statement:
                "§8.2 the relative reduction by bracing (head) is smaller at 5 g than at 2.5 g"
                    .into(),
            holds: Some(high < low),
            numbers: format!("{:.1} % vs {:.1} %", 100.0 * high, 100.0 * low),
        });
    }
    for scene in ["sled_2g5", "sled_5g"] {
        if let (Some(off), Some(braced)) = (
            get(scene, ControlMode::Off),
            get(scene, ControlMode::Braced),
        ) {
            findings.push(Finding {
                statement: format!("§8.3 muscle-off travels further than braced (head), {scene}"),
                holds: Some(off.head_excursion_m.value > braced.head_excursion_m.value),
                numbers: format!(
                    "{} m vs {} m",
                    fmt(off.head_excursion_m.value, 3),
                    fmt(braced.head_excursion_m.value, 3)
                ),
            });
        }
    }
    if let (Some(relaxed), Some(braced)) = (
        get("sled_5g", ControlMode::Relaxed),
        get("sled_5g", ControlMode::Braced),
    ) {
        let ratio = braced.neck_force_n.value / relaxed.neck_force_n.value;
        findings.push(Finding {
            statement: "§8.4 bracing leaves the peak upper-neck force about unchanged (within ±20 %) and shifts its time, 5 g".into(),
            holds: Some((ratio - 1.0).abs() <= 0.2 && braced.neck_force_n.time_s != relaxed.neck_force_n.time_s),
            numbers: format!(
                "braced {} N at {} s, relaxed {} N at {} s",
                fmt(braced.neck_force_n.value, 0),
                fmt(braced.neck_force_n.time_s, 3),
                fmt(relaxed.neck_force_n.value, 0),
                fmt(relaxed.neck_force_n.time_s, 3)
            ),
        });
    }
    if let (Some(off), Some(relaxed), Some(braced)) = (
        get("sled_5g", ControlMode::Off),
        get("sled_5g", ControlMode::Relaxed),
        get("sled_5g", ControlMode::Braced),
    ) {
        let cut = |m: &SledMetrics| {
            100.0 * (off.head_excursion_m.value - m.head_excursion_m.value)
                / off.head_excursion_m.value
        };
        findings.push(Finding {
            statement: "§8.5 Devane 2019 (a model): active muscle cuts head excursion at 5 g by 33.3 % braced and 7.6 % relaxed (soft check, reported)".into(),
            holds: None,
            numbers: format!("braced {:.1} %, relaxed {:.1} %", cut(braced), cut(relaxed)),
        });
    }
    if let Some(r) = find(results, "sled_5g", model, ControlMode::Reflex) {
        findings.push(Finding {
            statement: "§8.6 first neck-muscle reflex about 100–130 ms after sled onset (reported)"
                .into(),
            holds: None,
            numbers: match reflex_after_pulse_ms(r, pulse_onsets) {
                Some(ms) => format!("{ms:.0} ms after onset (5 g)"),
                None => "no reflex onset".into(),
            },
        });
    }
    findings
}

/// `report.md`.
///
/// `pulse_onsets` are the sled scenes' pulse onsets by scene name (s): reflex onsets are
/// counted from them.
pub fn report(
    results: &[RunResult],
    failed: &[FailedRun],
    settings: &ControlSettings,
    pulse_onsets: &[(String, f64)],
) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Human-body scenes\n");
    md.push_str(&summary_section(results, failed, pulse_onsets));
    let _ = writeln!(
        md,
        "Every scene for every model and control mode ({} runs). Control levels: relaxed \
         excitation {}, braced neck {}, trunk {}, limbs {}; reflex latency {} s, threshold {} \
         l_opt/s, gain {} per l_opt/s; activation time constants {} / {} s; {}. Excursions are \
         forward (x) displacements relative to the sled from the start. \"The sheet\" and its \
         sections (§) are `../shared/spec/human_body/README.md` and `human_body.json` beside \
         the workspace.\n",
        results.len(),
        settings.relaxed_excitation,
        settings.braced_neck_excitation,
        settings.braced_trunk_excitation,
        settings.braced_limb_excitation,
        settings.reflex_latency_s,
        settings.reflex_threshold_lo_per_s,
        settings.reflex_gain_per_lo_per_s,
        settings.activation_time_constant_s,
        settings.deactivation_time_constant_s,
        if settings.hold_posture {
            "the relaxed and braced levels adjusted per muscle to hold the initial posture \
             against gravity (static balance at t = 0, `human_scene::posture`)"
        } else {
            "the levels uniform per region, as stated (`--uniform-levels`)"
        },
    );
    if !failed.is_empty() {
        let _ = writeln!(
            md,
            "## Failed runs\n\n| scene | model | control | error |\n|---|---|---|---|"
        );
        for f in failed {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} |",
                f.scene, f.model, f.control, f.message
            );
        }
        md.push('\n');
    }
    let (scenes, models) = scenes_and_models(results);
    for scene in &scenes {
        let _ = writeln!(md, "## {scene}\n");
        let sled = is_sled(results, scene);
        if sled {
            let _ = writeln!(md, "![head excursion]({scene}_head_excursion.png)\n");
            let _ = writeln!(
                md,
                "| model | control | head CoM (m) | T1 (m) | pelvis (m) | head pitch (deg) | upper-neck force (N) at (s) | upper-neck moment (N·m) at (s) | first neck reflex after the pulse onset (ms) | worst joint overshoot (rad) |\n|---|---|---|---|---|---|---|---|---|---|"
            );
        } else {
            let _ = writeln!(
                md,
                "| model | control | pelvis impact (m/s) | head impact (m/s) | hand impact (m/s) | time to pelvis contact (s) | hand before pelvis (ms) | hip contact force (N) | worst joint overshoot (rad) |\n|---|---|---|---|---|---|---|---|---|"
            );
        }
        for r in results.iter().filter(|r| r.scene == *scene) {
            let overshoot = format!(
                "{} ({})",
                fmt(r.worst_range_violation.0, 3),
                r.worst_range_violation.1
            );
            match &r.metrics {
                Metrics::Sled(m) => {
                    let _ = writeln!(
                        md,
                        "| {} | {} | {} | {} | {} | {} | {} at {} | {} at {} | {} | {} |",
                        r.model,
                        r.control,
                        fmt(m.head_excursion_m.value, 3),
                        fmt(m.t1_excursion_m.value, 3),
                        fmt(m.pelvis_excursion_m.value, 3),
                        fmt(m.head_pitch_deg.value, 1),
                        fmt(m.neck_force_n.value, 0),
                        fmt(m.neck_force_n.time_s, 3),
                        fmt(m.neck_moment_n_m.value, 1),
                        fmt(m.neck_moment_n_m.time_s, 3),
                        fmt_option(reflex_after_pulse_ms(r, pulse_onsets), 0),
                        overshoot
                    );
                }
                Metrics::Fall(m) => {
                    let lead = match (m.time_to_pelvis_contact_s, m.time_to_hand_contact_s) {
                        (Some(p), Some(h)) => fmt(1000.0 * (p - h), 0),
                        _ => "–".into(),
                    };
                    let _ = writeln!(
                        md,
                        "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                        r.model,
                        r.control,
                        fmt_option(m.pelvis_impact_velocity_m_per_s.map(|v| -v), 2),
                        fmt_option(m.head_impact_velocity_m_per_s.map(|v| -v), 2),
                        fmt_option(m.hand_impact_velocity_m_per_s.map(|v| -v), 2),
                        fmt_option(m.time_to_pelvis_contact_s, 3),
                        lead,
                        fmt_option(m.hip_contact_force_n.map(|p| p.value), 0),
                        overshoot
                    );
                }
            }
        }
        md.push('\n');
        if sled {
            let _ = writeln!(
                md,
                "Published reference: the Beeman et al. 2012 tables were not available; the sheet \
                 recalls relaxed head excursions of about 0.15–0.2 m at 2.5 g and 0.25–0.3 m at 5 g \
                 (order of magnitude only, unverified: not an acceptance value).\n"
            );
        } else {
            let _ = writeln!(
                md,
                "Published reference (Choi et al. 2015, 25 real falls of older adults, mean ± SD): \
                 vertical impact velocity pelvis 2.14 ± 0.63, head 2.91 ± 0.86, hand 2.87 ± 1.60 m/s; \
                 imbalance to pelvis impact 1.271 ± 0.648 s, start of descent to impact \
                 0.583 ± 0.255 s. Young adults: hand contact 50 ± 40 ms before the pelvis (Feldman \
                 & Robinovitch 2007). Hip impact force on the ground 4.0 ± 1.7 kN (Lim & Choi 2020, \
                 a mass-spring estimate). The hip contact here is a compliant pelvis/thigh-floor \
                 contact standing for the soft tissue over the hip (70 kN/m, 800 N·s/m, a \
                 choice); a body that lands on its back and legs with the pelvis clear has no \
                 pelvis contact (–).\n"
            );
        }
    }
    if scenes.iter().any(|s| is_sled(results, s)) {
        let _ = writeln!(md, "## Volunteer findings (human_body README §8)\n");
        for &model in &models {
            let findings = sled_findings(results, model, pulse_onsets);
            if findings.is_empty() {
                continue;
            }
            let _ = writeln!(
                md,
                "### {}\n\n| finding | holds | numbers |\n|---|---|---|",
                model.name().to_uppercase()
            );
            for f in findings {
                let holds = match f.holds {
                    Some(true) => "holds",
                    Some(false) => "does not hold",
                    None => "reported",
                };
                let _ = writeln!(md, "| {} | {holds} | {} |", f.statement, f.numbers);
            }
            md.push('\n');
        }
        let _ = writeln!(
            md,
            "How bracing works here: the braced levels are held in balance at the neck, and \
             seated the trunk and hip extensors press the body into the seat back and pan while \
             their antagonists (obliques, hip flexors) stay at the relaxed level \
             (`human_scene::posture`). That cuts the head's and T1's excursions; a \
             co-contraction balanced at every joint changed them by a few mm either way. The \
             pelvis, though, travels a few mm further braced (not analysed yet). The neck adds \
             little: its \
             muscles make about 20 N·m of extension about C7/T1 at full activation, against \
             roughly 20 N·m (2.5 g) and 40 N·m (5 g) of head-and-neck inertia, and the upper \
             neck has almost no flexors (longus capitis only; the sheet has no hyoid or \
             suboccipital muscles), so a balanced braced neck leaves its head extensors off. \
             The reflex threshold (1 l_opt/s) is chosen so that the first neck-muscle reflex \
             starts 50–100 ms after the pulse (the sheet's §6(a)); §8.6's 100–130 ms are from a \
             slower, 1 g pulse.\n"
        );
    }
    benchmark::numbers::without_negative_zeros(&md)
}
