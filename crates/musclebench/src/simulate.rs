//! `musclebench simulate`: one muscle driven by a prescribed path length and control history,
//! with the model's reference stepping, written as CSV.

use std::io::Write;
use std::path::PathBuf;

use muscle::params::ParameterFile;
use muscle::stepping::ReferenceStepping;
use muscle::{ModelId, ModelOptions, Registry};

use crate::input::{InputError, read_input};
use crate::output::{OutputError, OutputFile};

/// What to simulate.
#[derive(Debug, Clone)]
pub struct SimulateOptions {
    /// The model.
    pub model: ModelId,
    /// Parameter file with the model's table.
    pub params: PathBuf,
    /// Input history (`time_s`, `path_length_m`, `activation` or `excitation`).
    pub input: PathBuf,
    /// Output CSV.
    pub out: PathBuf,
    /// Time step, s; `None` = the model's reference step.
    pub dt_s: Option<f64>,
    /// Write every `every`-th step; `None` = `round(0.001 s / dt)` (1 kHz).
    pub every: Option<usize>,
    /// Resample the control column at this many evenly spaced times first (LS-DYNA's
    /// treatment of the load curves a material reads; the benchmark decks use 100).
    pub resample: Option<usize>,
    /// Model options (start-up behaviour).
    pub model_options: ModelOptions,
}

/// What a finished run reports.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateSummary {
    /// Time step used, s.
    pub dt_s: f64,
    /// Number of steps taken after the initial one.
    pub steps: usize,
    /// Rows written.
    pub rows: usize,
    /// Largest force computed, N, and its time, s (`None` if no force was computed).
    pub peak_force: Option<(f64, f64)>,
    /// A legal but unusual run (very many steps, a step below 1 µs), in words.
    pub warning: Option<String>,
}

/// Why a simulation failed.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// The parameter file or the model's table is invalid.
    #[error(transparent)]
    Model(#[from] muscle::ParamError),
    /// The input file is invalid.
    #[error(transparent)]
    Input(#[from] InputError),
    /// Invalid `--resample`.
    #[error("{0}")]
    Options(String),
    /// Invalid `--dt` or `--every`.
    #[error("--dt {dt_s} / --every: {source}")]
    Stepping {
        /// The time step, s.
        dt_s: f64,
        /// Why the stepping is rejected.
        #[source]
        source: muscle::TrajectoryError,
    },
    /// The time step and the input record make no run (no step fits) or an endless one.
    #[error("{input}: {source}")]
    RunLength {
        /// The input file.
        input: PathBuf,
        /// Why.
        #[source]
        source: muscle::TrajectoryError,
    },
    /// The model failed while stepping.
    #[error("{model} on {input}: {source}")]
    Step {
        /// The model.
        model: ModelId,
        /// The input file.
        input: PathBuf,
        /// The model's error.
        #[source]
        source: muscle::ModelError,
    },
    /// The output cannot be prepared or put in place.
    #[error(transparent)]
    Place(#[from] OutputError),
    /// The output could not be written.
    #[error("{file}: cannot write: {source}")]
    Output {
        /// The output file.
        file: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
}

/// Runs the simulation and writes the output file (creating its directory if needed). The
/// output appears only when the whole run succeeded: rows go to a temporary file beside it,
/// renamed at the end ([`OutputFile`]); an output that is one of the inputs is refused first.
pub fn simulate(options: &SimulateOptions) -> Result<SimulateSummary, SimulateError> {
    let inputs = [options.params.clone(), options.input.clone()];
    let (output, temporary) = OutputFile::prepare(&options.out, &inputs)?;
    let tables = Registry::builtin().including(options.model);
    let file = ParameterFile::load_in(&options.params, &tables)?;
    let mut model = options.model.build(&file, &options.model_options)?;
    let mut trajectory = read_input(&options.input)?;
    if let Some(points) = options.resample {
        if points < 2 {
            return Err(SimulateError::Options(format!(
                "--resample {points}: needs at least 2 points"
            )));
        }
        trajectory = trajectory.with_resampled_control(points);
    }
    let dt_s = options.dt_s.unwrap_or(model.reference_time_step_s());
    let stepping = match options.every {
        Some(every) => ReferenceStepping::new(dt_s, every),
        None => ReferenceStepping::at_1khz(dt_s),
    }
    .map_err(|source| SimulateError::Stepping { dt_s, source })?;
    let warning = stepping
        .check_run(&trajectory)
        .map_err(|source| SimulateError::RunLength {
            input: options.input.clone(),
            source,
        })?;

    let output_error = |source| SimulateError::Output {
        file: options.out.clone(),
        source,
    };
    let mut writer = std::io::BufWriter::new(temporary);
    write_header(&mut writer, model.state_names()).map_err(output_error)?;

    let mut rows = 0;
    let mut peak: Option<(f64, f64)> = None;
    let mut write_failure: Option<std::io::Error> = None;
    let mut line = String::new();
    stepping
        .run(model.as_mut(), &trajectory, |record| {
            if let Some(force) = record.force_n
                && peak.is_none_or(|(f, _)| force > f)
            {
                peak = Some((force, record.input.time_s));
            }
            if write_failure.is_some() {
                return;
            }
            line.clear();
            let values = [
                record.input.time_s,
                record.input.path_length_m,
                record.input.path_velocity_m_per_s,
                record.activation,
                record.force_n.unwrap_or(0.0),
            ];
            for (i, v) in values.iter().chain(record.state).enumerate() {
                if i > 0 {
                    line.push(',');
                }
                line.push_str(&v.to_string());
            }
            line.push('\n');
            if let Err(e) = writer.write_all(line.as_bytes()) {
                write_failure = Some(e);
            }
            rows += 1;
        })
        .map_err(|source| SimulateError::Step {
            model: options.model,
            input: options.input.clone(),
            source,
        })?;
    if let Some(e) = write_failure {
        return Err(output_error(e));
    }
    let file = writer
        .into_inner()
        .map_err(|e| output_error(e.into_error()))?;
    drop(file);
    output.commit()?;
    Ok(SimulateSummary {
        dt_s,
        steps: stepping.last_step(&trajectory),
        rows,
        peak_force: peak,
        warning,
    })
}

fn write_header(out: &mut impl Write, states: &[&str]) -> std::io::Result<()> {
    let mut header = String::from("time_s,path_length_m,path_velocity_m_per_s,activation,force_n");
    for s in states {
        header.push(',');
        header.push_str(s);
    }
    header.push('\n');
    out.write_all(header.as_bytes())
}
