//! From the schema's types to a validated [`SceneFile`] and back: ranges, non-decreasing
//! times, controls in `[0, 1]`, non-zero axes, model names of the registry, unique muscle
//! names, paths resolved against the scene's directory, CSV waveforms read.

use std::path::{Path, PathBuf};

use muscle::curves::LinearCurve;
use muscle::params::Bounds;
use muscle::stepping::ControlKind;
use muscle::{ParamError, Registry};

use super::schema::{
    RawControl, RawControlKind, RawDriver, RawInitialJoint, RawJointModel, RawMotion, RawMuscle,
    RawPathPoint, RawProbes, RawScene, RawTarget, RawWaveform,
};
use super::{
    CsvWaveformError, DriverSpec, DriverTarget, InitialJoint, MuscleSpec, ProbeSpec, SceneError,
    SceneFile,
};
use crate::skeleton::JointModel;
use crate::waveform::Waveform;

/// A table of the scene file, for messages: the file and the table's dotted name.
struct Table<'a> {
    file: &'a Path,
    /// `top level`, or the name in brackets (`[muscles[0].control]`).
    label: String,
}

impl<'a> Table<'a> {
    fn new(file: &'a Path, name: &str) -> Self {
        Self {
            file,
            label: if name.is_empty() {
                "top level".to_string()
            } else {
                format!("[{name}]")
            },
        }
    }

    fn out_of_range(&self, field: &str, value: f64, expected: impl Into<String>) -> ParamError {
        ParamError::OutOfRange {
            file: self.file.to_path_buf(),
            table: self.label.clone(),
            field: field.to_string(),
            value,
            expected: expected.into(),
        }
    }

    /// `value` if it lies within `bounds`.
    fn number(&self, field: &str, value: f64, bounds: Bounds) -> Result<f64, ParamError> {
        if bounds.contains(value) {
            Ok(value)
        } else {
            Err(self.out_of_range(field, value, bounds.describe()))
        }
    }

    /// `values` if each lies within `bounds` (messages name the element: `field[i]`).
    fn numbers<const N: usize>(
        &self,
        field: &str,
        values: [f64; N],
        bounds: Bounds,
    ) -> Result<[f64; N], ParamError> {
        self.all(field, &values, bounds)?;
        Ok(values)
    }

    fn all(&self, field: &str, values: &[f64], bounds: Bounds) -> Result<(), ParamError> {
        match values.iter().position(|v| !bounds.contains(*v)) {
            Some(i) => {
                Err(self.out_of_range(&format!("{field}[{i}]"), values[i], bounds.describe()))
            }
            None => Ok(()),
        }
    }
}

/// The largest gravity a scene accepts, m/s² (100 g): no steady field of a rig or a body is
/// stronger; a larger value is a typo or a unit slip.
const MAX_GRAVITY_M_PER_S2: f64 = 1000.0;

/// The largest coordinate of a path point, m: rigs and bodies are metres in size, and Rapier's
/// `f32` keeps about 0.01 mm at 100 m.
const MAX_POINT_M: f64 = 100.0;

/// The largest initial joint coordinate (m or rad) and speed (m/s or rad/s) a scene accepts.
const MAX_INITIAL_JOINT: f64 = 1000.0;

/// The scene file `raw` read from `path`, validated; its muscles' models are those of
/// `registry`.
pub(super) fn scene_file(
    raw: RawScene,
    path: PathBuf,
    registry: &Registry,
) -> Result<SceneFile, SceneError> {
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let top = Table::new(&path, "");
    let gravity_m_per_s2 = top.numbers(
        "gravity_m_per_s2",
        raw.gravity_m_per_s2,
        Bounds::Within(-MAX_GRAVITY_M_PER_S2, MAX_GRAVITY_M_PER_S2),
    )?;
    let time_step_s = top.number("time_step_s", raw.time_step_s, Bounds::Within(1e-6, 0.1))?;
    let duration_s = top.number("duration_s", raw.duration_s, Bounds::Positive)?;
    muscle::stepping::check_run_length(time_step_s, duration_s, "duration_s").map_err(|why| {
        top.out_of_range(
            "duration_s",
            duration_s,
            format!("the durations a run can take ({why})"),
        )
    })?;
    top.number(
        "solver_iterations",
        raw.solver_iterations as f64,
        Bounds::Within(1.0, 100.0),
    )?;
    let mut muscles: Vec<MuscleSpec> = Vec::new();
    for (i, m) in raw.muscles.into_iter().enumerate() {
        let muscle = muscle(m, &path, i, &dir, registry)?;
        if let Some(first) = muscles.iter().position(|o| o.name == muscle.name) {
            return Err(SceneError::DuplicateMuscle {
                scene: path.clone(),
                name: muscle.name,
                first,
                second: i,
            });
        }
        muscles.push(muscle);
    }
    let drivers = raw
        .drivers
        .into_iter()
        .enumerate()
        .map(|(i, d)| driver(d, &Table::new(&path, &format!("drivers[{i}]")), &dir))
        .collect::<Result<_, _>>()?;
    let initial_joints = raw
        .initial_joints
        .into_iter()
        .enumerate()
        .map(|(i, j)| {
            let t = Table::new(&path, &format!("initial_joints[{i}]"));
            Ok::<_, ParamError>(InitialJoint {
                position: t.number(
                    "position",
                    j.position,
                    Bounds::Within(-MAX_INITIAL_JOINT, MAX_INITIAL_JOINT),
                )?,
                velocity: t.number(
                    "velocity",
                    j.velocity,
                    Bounds::Within(-MAX_INITIAL_JOINT, MAX_INITIAL_JOINT),
                )?,
                joint: j.joint,
            })
        })
        .collect::<Result<_, _>>()?;
    Table::new(&path, "probes").number(
        "every",
        raw.probes.every as f64,
        Bounds::Within(1.0, 1e9),
    )?;
    Ok(SceneFile {
        description: raw.description,
        urdf: dir.join(raw.urdf),
        joint_model: match raw.joint_model {
            RawJointModel::Impulse => JointModel::Impulse,
            RawJointModel::Multibody => JointModel::Multibody,
        },
        fixed_root: raw.fixed_root,
        gravity_m_per_s2,
        time_step_s,
        duration_s,
        solver_iterations: raw.solver_iterations,
        muscles,
        drivers,
        initial_joints,
        probes: ProbeSpec {
            bodies: raw.probes.bodies,
            joints: raw.probes.joints,
            muscles: raw.probes.muscles,
            every: raw.probes.every,
        },
        path,
    })
}

/// `muscles[index]`, validated.
fn muscle(
    m: RawMuscle,
    file: &Path,
    index: usize,
    dir: &Path,
    registry: &Registry,
) -> Result<MuscleSpec, SceneError> {
    let name = format!("muscles[{index}]");
    let t = Table::new(file, &name);
    let model = registry.get(&m.model).ok_or_else(|| ParamError::NotOneOf {
        file: file.to_path_buf(),
        table: t.label.clone(),
        field: "model".to_string(),
        found: m.model.as_str().into(),
        expected: registry.names().join(", ").into(),
    })?;
    let path = m
        .path
        .into_iter()
        .enumerate()
        .map(|(j, p)| {
            let t = Table::new(file, &format!("{name}.path[{j}]"));
            Ok::<_, ParamError>((
                p.link,
                t.numbers(
                    "point_m",
                    p.point_m,
                    Bounds::Within(-MAX_POINT_M, MAX_POINT_M),
                )?,
            ))
        })
        .collect::<Result<_, _>>()?;
    let c = Table::new(file, &format!("{name}.control"));
    let control = waveform(m.control.waveform, &c, dir)?;
    let (low, high) = control.range();
    if low < 0.0 || high > 1.0 {
        return Err(c
            .out_of_range(
                "waveform",
                if low < 0.0 { low } else { high },
                "controls within [0, 1]",
            )
            .into());
    }
    Ok(MuscleSpec {
        name: m.name,
        model,
        parameters: dir.join(m.parameters),
        path,
        control_kind: match m.control.kind {
            RawControlKind::Activation => ControlKind::Activation,
            RawControlKind::Excitation => ControlKind::Excitation,
        },
        control,
    })
}

/// A driver, validated (a body driver's axis made a unit vector).
fn driver(d: RawDriver, t: &Table<'_>, dir: &Path) -> Result<DriverSpec, SceneError> {
    let target = match d.target {
        RawTarget::Joint(joint) => DriverTarget::Joint(joint),
        RawTarget::Body { body, motion, axis } => {
            let axis = t.numbers("axis", axis, Bounds::Finite)?;
            let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
            if norm < 1e-12 {
                return Err(t
                    .out_of_range("axis", norm, "axes of non-zero length")
                    .into());
            }
            DriverTarget::Body {
                link: body,
                rotation: motion == RawMotion::Rotation,
                axis: axis.map(|a| a / norm),
            }
        }
    };
    Ok(DriverSpec {
        target,
        waveform: waveform(d.waveform, t, dir)?,
    })
}

/// A waveform of table `t`, validated; a CSV waveform's file (resolved against `dir`) is read.
fn waveform(raw: RawWaveform, t: &Table<'_>, dir: &Path) -> Result<Waveform, SceneError> {
    Ok(match raw {
        RawWaveform::Hold { value } => Waveform::Hold {
            value: t.number("value", value, Bounds::Finite)?,
        },
        RawWaveform::Ramp {
            from,
            to,
            start_s,
            end_s,
        } => {
            let from = t.number("from", from, Bounds::Finite)?;
            let to = t.number("to", to, Bounds::Finite)?;
            let start_s = t.number("start_s", start_s, Bounds::Finite)?;
            let end_s = t.number("end_s", end_s, Bounds::Finite)?;
            if end_s <= start_s {
                return Err(t
                    .out_of_range("end_s", end_s, format!("times after start_s = {start_s}"))
                    .into());
            }
            Waveform::Ramp {
                from,
                to,
                start_s,
                end_s,
            }
        }
        RawWaveform::Sine {
            offset,
            amplitude,
            frequency_hz,
            start_s,
        } => Waveform::Sine {
            offset: t.number("offset", offset, Bounds::Finite)?,
            amplitude: t.number("amplitude", amplitude, Bounds::Finite)?,
            frequency_hz: t.number("frequency_hz", frequency_hz, Bounds::NonNegative)?,
            start_s: t.number("start_s", start_s, Bounds::Finite)?,
        },
        RawWaveform::PiecewiseLinear { time_s, value } => {
            t.all("time_s", &time_s, Bounds::Finite)?;
            t.all("value", &value, Bounds::Finite)?;
            if time_s.len() != value.len() || time_s.len() < 2 {
                return Err(ParamError::Length {
                    file: t.file.to_path_buf(),
                    table: t.label.clone(),
                    field: "value".to_string(),
                    found: value.len(),
                    expected: format!("{} (as `time_s`, at least 2)", time_s.len()),
                }
                .into());
            }
            if let Some(i) = (1..time_s.len()).find(|&i| time_s[i] < time_s[i - 1]) {
                return Err(t
                    .out_of_range(&format!("time_s[{i}]"), time_s[i], "non-decreasing times")
                    .into());
            }
            Waveform::PiecewiseLinear(
                LinearCurve::new(time_s, value)
                    .map_err(|e| t.out_of_range("time_s", f64::NAN, e.to_string()))?,
            )
        }
        RawWaveform::Csv { file, column } => {
            let file = dir.join(file);
            let curve = read_csv_waveform(&file, &column)
                .map_err(|source| SceneError::Csv { file, source })?;
            Waveform::PiecewiseLinear(curve)
        }
    })
}

/// Reads the `time_s` column and `column` of a CSV file as a piecewise-linear curve.
fn read_csv_waveform(file: &Path, column: &str) -> Result<LinearCurve, CsvWaveformError> {
    let reader = std::fs::File::open(file).map_err(CsvWaveformError::Io)?;
    let mut csv = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(reader);
    let header = csv.headers().map_err(CsvWaveformError::Csv)?.clone();
    if let Some((i, name)) = header
        .iter()
        .enumerate()
        .find(|(i, name)| header.iter().take(*i).any(|earlier| earlier == *name))
    {
        return Err(CsvWaveformError::DuplicateColumn {
            column: name.to_string(),
            index: i,
        });
    }
    let index = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| CsvWaveformError::MissingColumn(name.to_string()))
    };
    let (ti, vi) = (index("time_s")?, index(column)?);
    let (mut time, mut value) = (Vec::new(), Vec::new());
    for record in csv.records() {
        let record = record.map_err(CsvWaveformError::Csv)?;
        let line = record.position().map_or(0, csv::Position::line);
        let parse = |i: usize, name: &str| {
            let text = record.get(i).unwrap_or_default();
            let number = text
                .parse::<f64>()
                .map_err(|source| CsvWaveformError::NotANumber {
                    line,
                    column: name.to_string(),
                    text: text.to_string(),
                    source,
                })?;
            if number.is_finite() {
                Ok(number)
            } else {
                Err(CsvWaveformError::NotFinite {
                    line,
                    column: name.to_string(),
                    value: number,
                })
            }
        };
        time.push(parse(ti, "time_s")?);
        value.push(parse(vi, column)?);
    }
    LinearCurve::new(time, value).map_err(CsvWaveformError::Curve)
}

/// The scene file as the schema's types write it.
pub(super) fn raw_scene(file: &SceneFile) -> RawScene {
    RawScene {
        description: file.description.clone(),
        urdf: file.urdf.clone(),
        joint_model: match file.joint_model {
            JointModel::Impulse => RawJointModel::Impulse,
            JointModel::Multibody => RawJointModel::Multibody,
        },
        fixed_root: file.fixed_root,
        gravity_m_per_s2: file.gravity_m_per_s2,
        time_step_s: file.time_step_s,
        duration_s: file.duration_s,
        solver_iterations: file.solver_iterations,
        muscles: file
            .muscles
            .iter()
            .map(|m| RawMuscle {
                name: m.name.clone(),
                model: m.model.name().to_string(),
                parameters: m.parameters.clone(),
                path: m
                    .path
                    .iter()
                    .map(|(link, point_m)| RawPathPoint {
                        link: link.clone(),
                        point_m: *point_m,
                    })
                    .collect(),
                control: RawControl {
                    kind: match m.control_kind {
                        ControlKind::Activation => RawControlKind::Activation,
                        ControlKind::Excitation => RawControlKind::Excitation,
                    },
                    waveform: raw_waveform(&m.control),
                },
            })
            .collect(),
        drivers: file
            .drivers
            .iter()
            .map(|d| RawDriver {
                target: match &d.target {
                    DriverTarget::Joint(joint) => RawTarget::Joint(joint.clone()),
                    DriverTarget::Body {
                        link,
                        rotation,
                        axis,
                    } => RawTarget::Body {
                        body: link.clone(),
                        motion: if *rotation {
                            RawMotion::Rotation
                        } else {
                            RawMotion::Translation
                        },
                        axis: *axis,
                    },
                },
                waveform: raw_waveform(&d.waveform),
            })
            .collect(),
        initial_joints: file
            .initial_joints
            .iter()
            .map(|j| RawInitialJoint {
                joint: j.joint.clone(),
                position: j.position,
                velocity: j.velocity,
            })
            .collect(),
        probes: RawProbes {
            bodies: file.probes.bodies.clone(),
            joints: file.probes.joints.clone(),
            muscles: file.probes.muscles.clone(),
            every: file.probes.every,
        },
    }
}

/// A waveform as the schema writes it (a curve, from a table or a CSV file, as its samples).
fn raw_waveform(waveform: &Waveform) -> RawWaveform {
    match waveform {
        Waveform::Hold { value } => RawWaveform::Hold { value: *value },
        Waveform::Ramp {
            from,
            to,
            start_s,
            end_s,
        } => RawWaveform::Ramp {
            from: *from,
            to: *to,
            start_s: *start_s,
            end_s: *end_s,
        },
        Waveform::Sine {
            offset,
            amplitude,
            frequency_hz,
            start_s,
        } => RawWaveform::Sine {
            offset: *offset,
            amplitude: *amplitude,
            frequency_hz: *frequency_hz,
            start_s: *start_s,
        },
        Waveform::PiecewiseLinear(curve) => RawWaveform::PiecewiseLinear {
            time_s: curve.x().to_vec(),
            value: curve.y().to_vec(),
        },
    }
}
