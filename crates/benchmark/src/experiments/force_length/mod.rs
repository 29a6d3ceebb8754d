//! Benchmark 1: passive and active isometric force-length, variant HL1997 (`protocols.md` §1,
//! paper Fig 3).
//!
//! Per model: 15 maximal isometric trials at `n = 0.4 … 1.8`, 5 sub-maximal ones at
//! `n = 0.9 … 1.3` and a passive ramp from `n = 0.4` to `1.8` over 2 s. Each isometric trial
//! gives a point `(l~(t_B), f(t_B)/f_o − f_PE)` of the active force-length curve, the passive
//! force `f_PE` read off the passive ramp at the trial's final CE length; the maximal curve is
//! compared with the pooled testing data (Rode 2009, Scott 1996, Rack & Westbury 1969 `d35`),
//! the passive ramp with Rode's passive points, and the sub-maximal peak with Rack & Westbury's
//! 5 impulses/s curve.

pub mod analysis;
mod figure;
mod report;
pub mod testing_data;

use muscle::ModelId;

use crate::analysis::interpolate::linspace;
use crate::error::BenchmarkError;
use crate::experiment::{EvaluationContext, Experiment, ExperimentOutcome, ModelRuns, Scope};
use crate::profile::{ModelProfile, ReferenceLength, Variant};
use crate::trial::{RigidStep, Schedule, TrialRecord, TrialSpec};

use crate::analysis::samples::first_sample_after;
use analysis::{
    ActivePoint, Crossing, LengthBin, SAMPLE_FRACTION_A, SAMPLE_FRACTION_B, SampledCurve,
    active_point, agreement_range, binned_rmse, peak, residuals, rmse_against,
};
use testing_data::{ForceLengthData, Source};

/// The model variant of the benchmark.
pub const VARIANT: Variant = Variant::Hl1997;
/// Duration of every trial, s (§1.3).
pub const DURATION_S: f64 = 2.0;
/// Output interval, s (§0.2).
pub const OUTPUT_INTERVAL_S: f64 = 0.01;
/// Time at which the control reaches its level, s (§1.3).
pub const ACTIVATION_FULL_S: f64 = 1.0;
/// Nominal lengths of the maximal trials, tenths of `n` (0.4 … 1.8).
const MAXIMAL_TENTHS: std::ops::RangeInclusive<u32> = 4..=18;
/// Nominal lengths of the sub-maximal trials, tenths of `n` (0.9 … 1.3).
const SUBMAXIMAL_TENTHS: std::ops::RangeInclusive<u32> = 9..=13;
/// The smoke set: maximal at 0.8 and 1.0, sub-maximal at 1.0, and the passive ramp.
const SMOKE_MAXIMAL_TENTHS: [u32; 2] = [8, 10];
/// Start and end of the passive ramp, `n`.
pub const PASSIVE_RAMP_NORM: (f64, f64) = (0.4, 1.8);
/// Id of the passive ramp trial.
pub const PASSIVE_RAMP_ID: &str = "passive_ramp";
/// Width of the length bins of the agreement analysis, `l_o`.
pub const BIN_WIDTH_NORM: f64 = 0.05;
/// Largest bin RMSE at which a model still "follows the testing data", `f_o`.
pub const AGREEMENT_THRESHOLD_FO: f64 = 0.1;

/// The force-length benchmark (`force_length`, `force-length`).
#[derive(Debug, Clone, Copy, Default)]
pub struct ForceLength;

/// The three kinds of trial of the benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrialKind {
    /// Isometric at maximal activation.
    Maximal,
    /// Isometric at the sub-maximal level of the profile.
    Submaximal,
    /// Passive ramp from `n = 0.4` to `1.8`.
    PassiveRamp,
}

/// One trial of the plan: its id, kind and nominal length.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedTrial {
    /// Trial id (`isometric_max_n1p00`, `isometric_submax_n0p90`, `passive_ramp`).
    pub id: String,
    /// Kind.
    pub kind: TrialKind,
    /// Nominal normalised length `n` (the ramp's start for the passive ramp).
    pub nominal_length_norm: f64,
}

impl PlannedTrial {
    fn isometric(kind: TrialKind, tenths: u32) -> Self {
        let n = f64::from(tenths) / 10.0;
        let prefix = match kind {
            TrialKind::Maximal => "isometric_max",
            _ => "isometric_submax",
        };
        Self {
            id: format!("{prefix}_n{}", format!("{n:.2}").replace('.', "p")),
            kind,
            nominal_length_norm: n,
        }
    }
}

/// The trials of `scope`, in run order: maximal, sub-maximal, passive ramp.
pub fn trial_plan(scope: Scope) -> Vec<PlannedTrial> {
    let (maximal, submaximal): (Vec<u32>, Vec<u32>) = match scope {
        Scope::Full => (MAXIMAL_TENTHS.collect(), SUBMAXIMAL_TENTHS.collect()),
        Scope::Smoke => (SMOKE_MAXIMAL_TENTHS.to_vec(), vec![10]),
    };
    let mut plan: Vec<PlannedTrial> = maximal
        .into_iter()
        .map(|t| PlannedTrial::isometric(TrialKind::Maximal, t))
        .chain(
            submaximal
                .into_iter()
                .map(|t| PlannedTrial::isometric(TrialKind::Submaximal, t)),
        )
        .collect();
    plan.push(PlannedTrial {
        id: PASSIVE_RAMP_ID.to_string(),
        kind: TrialKind::PassiveRamp,
        nominal_length_norm: PASSIVE_RAMP_NORM.0,
    });
    plan
}

/// The trial `planned` for `profile`'s model (§1.2–1.3): the path held at `n` (or ramped
/// 0.4 → 1.8 over 2 s), the control 0 until the profile's activation start, linear to the level
/// at 1.000 s and held to 2.0 s (0 throughout for the ramp).
pub fn trial_spec(profile: &ModelProfile, planned: &PlannedTrial) -> TrialSpec {
    let level = match planned.kind {
        TrialKind::Maximal => 1.0,
        TrialKind::Submaximal => profile.levels.force_length_submaximal,
        TrialKind::PassiveRamp => 0.0,
    };
    let path_length_m = match planned.kind {
        TrialKind::PassiveRamp => Schedule::new(
            vec![0.0, DURATION_S],
            vec![
                profile.force_length_path_length_m(PASSIVE_RAMP_NORM.0),
                profile.force_length_path_length_m(PASSIVE_RAMP_NORM.1),
            ],
        ),
        _ => Schedule::constant(
            profile.force_length_path_length_m(planned.nominal_length_norm),
            DURATION_S,
        ),
    };
    let control = match planned.kind {
        TrialKind::PassiveRamp => Schedule::constant(0.0, DURATION_S),
        _ => Schedule::new(
            vec![
                0.0,
                profile.force_length_activation_start_s,
                ACTIVATION_FULL_S,
                DURATION_S,
            ],
            vec![0.0, 0.0, level, level],
        ),
    };
    TrialSpec {
        id: planned.id.clone(),
        profile: profile.clone(),
        variant: VARIANT,
        path_length_m,
        control,
        duration_s: DURATION_S,
        output_interval_s: OUTPUT_INTERVAL_S,
        rigid_step: RigidStep::Coarse(0.001),
    }
}

/// The force trace of an `n = 1.0` trial, for the time-series panels.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimumTrace {
    /// Maximal or sub-maximal.
    pub kind: TrialKind,
    /// `(t, f/f_o)` at every sample.
    pub force_fo: Vec<(f64, f64)>,
    /// The samples at the markers: first after `0.25·T` and first after `0.95·T`.
    pub markers: Vec<(f64, f64)>,
}

/// The model-only results of one model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelForceLength {
    /// The model.
    pub model: ModelId,
    /// Passive curve of the passive ramp.
    pub passive: SampledCurve,
    /// The passive ramp as `(l_P − l_R*, f/f_o)`: the path length change from the HL1997
    /// reference length of §0.4, mm.
    pub passive_path: SampledCurve,
    /// Maximal active points, ascending `n`.
    pub maximal: Vec<ActivePoint>,
    /// Sub-maximal active points, ascending `n`.
    pub submaximal: Vec<ActivePoint>,
    /// The `n = 1.0` traces present.
    pub optimum_traces: Vec<OptimumTrace>,
}

impl ModelForceLength {
    /// Maximal points as `(l~, f_A)`.
    pub fn maximal_pairs(&self) -> Vec<(f64, f64)> {
        active_pairs(&self.maximal)
    }

    /// Sub-maximal points as `(l~, f_A)`.
    pub fn submaximal_pairs(&self) -> Vec<(f64, f64)> {
        active_pairs(&self.submaximal)
    }

    /// Total force of the `n = 1.0` maximal trial at `t_B`, `f_o`.
    pub fn isometric_force_at_optimum_fo(&self) -> Option<f64> {
        self.maximal
            .iter()
            .find(|p| (p.nominal_length_norm - 1.0).abs() < 1e-9)
            .map(|p| p.total_force_fo)
    }

    /// Where the passive curve reaches `f_o`, over CE length.
    pub fn passive_ce_at_fo(&self) -> Option<Crossing> {
        self.passive.first_crossing(1.0)
    }

    /// Where the passive ramp reaches `f_o`, over the path length change from `l_R*` (mm).
    pub fn passive_path_at_fo(&self) -> Option<Crossing> {
        self.passive_path.first_crossing(1.0)
    }
}

fn active_pairs(points: &[ActivePoint]) -> Vec<(f64, f64)> {
    points
        .iter()
        .map(|p| (p.ce_length_norm, p.active_force_fo))
        .collect()
}

/// Analyses one model's trials (§1.4 steps 1–5).
///
/// # Errors
/// [`BenchmarkError::Analysis`] when a planned trial is missing or its point cannot be read.
pub fn analyse_model(runs: &ModelRuns, scope: Scope) -> Result<ModelForceLength, BenchmarkError> {
    let model = runs.profile.model;
    let f_o = VARIANT.maximum_isometric_force_n();
    let plan = trial_plan(scope);
    let record_of = |planned: &PlannedTrial| -> Result<&TrialRecord, BenchmarkError> {
        runs.trial(&planned.id)
            .map(|t| &t.record)
            .ok_or_else(|| analysis_error(model, &planned.id, "the trial did not run".into()))
    };
    let ramp = plan
        .iter()
        .find(|p| p.kind == TrialKind::PassiveRamp)
        .expect("every plan holds the passive ramp");
    let ramp_record = record_of(ramp)?;
    let passive = SampledCurve::of_record(ramp_record, f_o);
    if passive.length.len() < 2 {
        return Err(analysis_error(
            model,
            PASSIVE_RAMP_ID,
            "fewer than two samples with a CE length".into(),
        ));
    }
    let reference_m = runs.profile.reference_path_length(ReferenceLength::Hl1997);
    let passive_path = SampledCurve::from_points(
        ramp_record
            .path_length_m
            .iter()
            .zip(&ramp_record.force_n)
            .map(|(l, f)| ((l - reference_m) * 1000.0, f / f_o)),
    );
    let mut result = ModelForceLength {
        model,
        passive,
        passive_path,
        maximal: Vec::new(),
        submaximal: Vec::new(),
        optimum_traces: Vec::new(),
    };
    for planned in plan.iter().filter(|p| p.kind != TrialKind::PassiveRamp) {
        let record = record_of(planned)?;
        let point = active_point(
            record,
            planned.nominal_length_norm,
            DURATION_S,
            &result.passive,
            f_o,
        )
        .map_err(|m| analysis_error(model, &planned.id, m))?;
        if (planned.nominal_length_norm - 1.0).abs() < 1e-9 {
            result
                .optimum_traces
                .push(optimum_trace(planned.kind, record, f_o));
        }
        match planned.kind {
            TrialKind::Maximal => result.maximal.push(point),
            _ => result.submaximal.push(point),
        }
    }
    Ok(result)
}

fn optimum_trace(kind: TrialKind, record: &TrialRecord, f_o: f64) -> OptimumTrace {
    let force_fo: Vec<(f64, f64)> = record
        .time_s
        .iter()
        .zip(&record.force_n)
        .map(|(t, f)| (*t, f / f_o))
        .collect();
    let markers = [SAMPLE_FRACTION_A, SAMPLE_FRACTION_B]
        .iter()
        .filter_map(|fraction| first_sample_after(&record.time_s, fraction * DURATION_S))
        .map(|i| force_fo[i])
        .collect();
    OptimumTrace {
        kind,
        force_fo,
        markers,
    }
}

fn analysis_error(model: ModelId, trial: &str, message: String) -> BenchmarkError {
    BenchmarkError::Analysis {
        context: format!("force_length {model} {trial}"),
        message,
    }
}

/// One model's comparison with the testing data (§1.4 steps 6–8).
#[derive(Debug, Clone, PartialEq)]
pub struct DataComparison {
    /// Active RMSE against the pooled points, `f_o`.
    pub active_rmse_fo: Option<f64>,
    /// Active RMSE against each source's points alone, `f_o`.
    pub active_rmse_by_source_fo: Vec<(Source, Option<f64>)>,
    /// Passive RMSE against Rode's passive points, `f_o`.
    pub passive_rmse_fo: Option<f64>,
    /// `l~_peak(RW d05) − l~_peak(model sub-maximal)`.
    pub submax_peak_shift_norm: Option<f64>,
    /// The active residuals binned by testing length.
    pub bins: Vec<LengthBin>,
    /// The range around `l_o` over which the model follows the data
    /// ([`agreement_range`] with [`AGREEMENT_THRESHOLD_FO`]).
    pub agreement_range_norm: Option<(f64, f64)>,
}

/// Compares a model's curves with the testing data.
pub fn compare_with_data(model: &ModelForceLength, data: &ForceLengthData) -> DataComparison {
    let maximal = model.maximal_pairs();
    let active = data.active_pairs(None);
    let lengths: Vec<f64> = active.iter().map(|p| p.0).collect();
    let errors = residuals(&maximal, &active).unwrap_or_default();
    let centres = linspace(0.40, 1.60, 25);
    let bins = if errors.is_empty() {
        Vec::new()
    } else {
        binned_rmse(&lengths, &errors, &centres, BIN_WIDTH_NORM)
    };
    let submax_peak_shift_norm = peak(&data.submaximal)
        .zip(peak(&model.submaximal_pairs()))
        .map(|(experiment, simulated)| experiment.0 - simulated.0);
    DataComparison {
        active_rmse_fo: rmse_against(&maximal, &active),
        active_rmse_by_source_fo: Source::ALL
            .iter()
            .map(|s| (*s, rmse_against(&maximal, &data.active_pairs(Some(*s)))))
            .collect(),
        passive_rmse_fo: rmse_against(&model.passive.points(), &data.passive_pairs()),
        submax_peak_shift_norm,
        agreement_range_norm: agreement_range(&bins, BIN_WIDTH_NORM, AGREEMENT_THRESHOLD_FO),
        bins,
    }
}

/// A finite number or `None` (so that a JSON `null` always means "does not exist").
fn finite(value: Option<f64>) -> Option<f64> {
    value.filter(|v| v.is_finite())
}

fn summary_of(model: &ModelForceLength, comparison: Option<&DataComparison>) -> serde_json::Value {
    let submax_peak = peak(&model.submaximal_pairs());
    let max_peak = peak(&model.maximal_pairs());
    let ce_at_fo = model.passive_ce_at_fo();
    let path_at_fo = model.passive_path_at_fo();
    let by_source: serde_json::Map<String, serde_json::Value> = Source::ALL
        .iter()
        .map(|s| {
            let value = comparison.and_then(|c| {
                c.active_rmse_by_source_fo
                    .iter()
                    .find(|(source, _)| source == s)
                    .and_then(|(_, r)| *r)
            });
            (s.key().to_string(), serde_json::json!(finite(value)))
        })
        .collect();
    let range = comparison
        .and_then(|c| c.agreement_range_norm)
        .map(|(lower, upper)| serde_json::json!({"lower": lower, "upper": upper}));
    serde_json::json!({
        "active_rmse_fo": finite(comparison.and_then(|c| c.active_rmse_fo)),
        "active_rmse_by_source_fo": by_source,
        "passive_rmse_fo": finite(comparison.and_then(|c| c.passive_rmse_fo)),
        "submax_peak_shift_norm": finite(comparison.and_then(|c| c.submax_peak_shift_norm)),
        "submax_peak_length_norm": finite(submax_peak.map(|p| p.0)),
        "max_peak_length_norm": finite(max_peak.map(|p| p.0)),
        "submax_minus_max_peak_length_norm":
            finite(submax_peak.zip(max_peak).map(|(s, m)| s.0 - m.0)),
        "active_agreement_range_norm": range,
        "isometric_force_at_optimum_fo": finite(model.isometric_force_at_optimum_fo()),
        "passive_force_at_optimum_fo": finite(model.passive.force_at(1.0)),
        "passive_ce_length_at_fo_norm": finite(ce_at_fo.map(|c| c.length)),
        "passive_ce_stiffness_at_fo_fo_per_lo": finite(ce_at_fo.map(|c| c.slope)),
        "passive_path_change_at_fo_mm": finite(path_at_fo.map(|c| c.length)),
        "passive_path_stiffness_at_fo_fo_per_mm": finite(path_at_fo.map(|c| c.slope)),
        "submax_activation": finite(model.submaximal.first().map(|p| p.activation)),
        "active_points": model.maximal,
        "submax_points": model.submaximal,
    })
}

impl Experiment for ForceLength {
    fn key(&self) -> &'static str {
        "force_length"
    }

    fn command_name(&self) -> &'static str {
        "force-length"
    }

    fn trials(&self, profile: &ModelProfile, scope: Scope) -> Vec<TrialSpec> {
        trial_plan(scope)
            .iter()
            .map(|planned| trial_spec(profile, planned))
            .collect()
    }

    fn evaluate(
        &self,
        runs: &[ModelRuns],
        context: &EvaluationContext<'_>,
    ) -> Result<ExperimentOutcome, BenchmarkError> {
        let models = runs
            .iter()
            .map(|r| analyse_model(r, context.scope))
            .collect::<Result<Vec<_>, _>>()?;
        let data = match context.data.dir() {
            Some(dir) => Some(testing_data::load(dir, VARIANT.optimal_fibre_length_m())?),
            None => None,
        };
        let comparisons: Vec<Option<DataComparison>> = models
            .iter()
            .map(|m| data.as_ref().map(|d| compare_with_data(m, d)))
            .collect();
        let mut outcome = ExperimentOutcome::default();
        for (model, comparison) in models.iter().zip(&comparisons) {
            outcome.summary.insert(
                model.model.name().to_string(),
                summary_of(model, comparison.as_ref()),
            );
        }
        if data.is_none() {
            let why = match context.data {
                crate::data::DataLocation::Missing(why) => why.clone(),
                crate::data::DataLocation::Found { .. } => String::new(),
            };
            for what in report::DATA_COMPARISONS {
                outcome
                    .skipped
                    .push(format!("force_length {what}: no experimental data ({why})"));
            }
        }
        let figure_file = context.out_dir.join(self.key()).join("fig3.png");
        match figure::fig3(&models, &comparisons, data.as_ref()).save_png(&figure_file) {
            Ok(()) => outcome.figures.push(figure_file),
            Err(e) => outcome
                .skipped
                .push(format!("force_length figure fig3.png: {e}")),
        }
        outcome.report_markdown = report::section(
            &models,
            &comparisons,
            data.as_ref(),
            !outcome.figures.is_empty(),
            context.scope,
        );
        Ok(outcome)
    }
}
