//! Benchmark 2: isokinetic force-velocity on the ascending limb, variant HL97, after Herzog &
//! Leonard (1997) (`protocols.md` §2, the paper's Fig 4).
//!
//! Fourteen ramps of ±4 mm ending at the HL97 reference length, at maximal and at sub-maximal
//! activation, give each model's force-velocity curve (§2.3). The maximal curve is compared
//! with the testing data of Scott et al. (1996), Brown et al. (1996) and Joyce & Rack (1969)
//! (§2.4), six maximal trials with the recorded force traces (§2.5), and the sub-maximal
//! shortening points give the sub-maximal maximum shortening velocity by a Hill fit (§2.6).
//!
//! # Summary keys (per model)
//! * `submax_vmax_fraction`: sub-maximal maximum shortening velocity, model `v_max` (negative);
//!   `submax_vmax_difference_to_jr1969`: its distance to Joyce & Rack's −0.4959;
//!   `max_vmax_fraction`: the same fit at maximal activation (not in the paper). Null when the
//!   fit fails (a `skipped` entry gives the reason).
//! * `isometric_force_max_fo`, `isometric_force_submax_fo`: the `f_iso` of the fits;
//!   `ce_length_isometric_max_norm`: CE length at the reference length, fully active.
//! * `fv_rmse_{concentric,eccentric}_fo`, `fv_mean_error_{concentric,eccentric}_fo`: the
//!   maximal curve against the testing pool; `submax_eccentric_slope_fo_per_vmax`: the
//!   sub-maximal lengthening curve's slope over Joyce & Rack's 4/s lengthening velocities.
//!   Null without data (or with fewer than two model points on the curve).
//! * `timeseries.<trial>`: `experiment_curve`, `rmse_ramp_fo`, `rmse_post_ramp_fo` (null
//!   without data), `residual_force_change_fo` (force at 4.1 s minus the isometric one) and
//!   `experiment_residual_force_change_fo` (the recorded one, null without data).
//! * `points_max`, `points_submax`: `{trial, velocity_norm, force_fo}` of every ramp.

pub mod analysis;
pub mod figures;
pub mod report;
pub mod results;
pub mod testing_data;
pub mod trials;

use crate::error::BenchmarkError;
use crate::experiment::{EvaluationContext, Experiment, ExperimentOutcome, ModelRuns, Scope};
use crate::profile::ModelProfile;
use crate::trial::TrialSpec;

use results::{ModelResults, analyse_model};
use testing_data::ForceVelocityData;

/// The force-velocity benchmark (`force_velocity`, command `force-velocity`).
#[derive(Debug, Clone, Copy, Default)]
pub struct ForceVelocity;

/// The figure's file name under the experiment's output folder.
const FIGURE_FILE: &str = "fig4.png";

impl Experiment for ForceVelocity {
    fn key(&self) -> &'static str {
        "force_velocity"
    }

    fn command_name(&self) -> &'static str {
        "force-velocity"
    }

    fn trials(&self, profile: &ModelProfile, scope: Scope) -> Vec<TrialSpec> {
        trials::trial_specs(profile, scope)
    }

    fn evaluate(
        &self,
        runs: &[ModelRuns],
        context: &EvaluationContext<'_>,
    ) -> Result<ExperimentOutcome, BenchmarkError> {
        let data = context
            .data
            .dir()
            .map(ForceVelocityData::read)
            .transpose()?;
        let models = runs
            .iter()
            .map(|r| analyse_model(r, data.as_ref()))
            .collect::<Result<Vec<ModelResults>, _>>()?;
        let mut outcome = ExperimentOutcome::default();
        for model in &models {
            outcome
                .summary
                .insert(model.model.to_string(), model.summary());
            for (what, fit) in [
                ("maximal", &model.hill_max),
                ("sub-maximal", &model.hill_submax),
            ] {
                if let Err(reason) = fit {
                    outcome.skipped.push(format!(
                        "force_velocity: {} {what} Hill fit (its v_max is null): {reason}",
                        model.model
                    ));
                }
            }
        }
        let joyce_rack = data
            .as_ref()
            .map(|d| analysis::fit_joyce_rack(&d.joyce_rack_raw.rate_35, &d.joyce_rack_raw.rate_4))
            .transpose()?;
        if data.is_none() {
            outcome
                .skipped
                .extend(report::skipped_without_data(&models));
        }
        let figure = context.out_dir.join(self.key()).join(FIGURE_FILE);
        let figure_link =
            match figures::write_figure(&models, data.as_ref(), joyce_rack.as_ref(), &figure) {
                Ok(()) => {
                    outcome.figures.push(figure);
                    Some(format!("{}/{FIGURE_FILE}", self.key()))
                }
                Err(e) => {
                    outcome
                        .skipped
                        .push(format!("force_velocity: figure {FIGURE_FILE}: {e}"));
                    None
                }
            };
        let inputs = report::ReportInputs {
            models: &models,
            data: data.as_ref(),
            joyce_rack: joyce_rack.as_ref(),
            scope: context.scope,
            figure: figure_link.as_deref(),
        };
        outcome.paper_comparisons = report::paper_comparisons(&inputs);
        outcome.report_markdown = report::markdown(&inputs);
        Ok(outcome)
    }
}
