//! A trial that fails does not stop the run: the other trials and experiments finish, the
//! failed trial is listed in the run's summary, `summary.json` and the report, and its
//! experiment is not evaluated.

use benchmark::BenchmarkError;
use benchmark::data::DataLocation;
use benchmark::experiment::{EvaluationContext, Experiment, ExperimentOutcome, ModelRuns, Scope};
use benchmark::experiments::force_length::ForceLength;
use benchmark::profile::ModelProfile;
use benchmark::runner::{RunOptions, run_benchmark, trial_count};
use benchmark::trial::{ProjectPaths, TrialSpec, workspace_root};
use muscle::ModelId;

/// Two of the force-length smoke trials, the second with an output interval that is not a
/// whole number of the rig's steps (so it fails when it starts); its evaluation must never be
/// called.
struct OneBadTrial;

const BAD_INTERVAL_S: f64 = 0.0037;

impl Experiment for OneBadTrial {
    fn key(&self) -> &'static str {
        "one_bad_trial"
    }

    fn command_name(&self) -> &'static str {
        "one-bad-trial"
    }

    fn trials(&self, profile: &ModelProfile, scope: Scope) -> Vec<TrialSpec> {
        let mut trials: Vec<TrialSpec> = ForceLength
            .trials(profile, scope)
            .into_iter()
            .take(2)
            .collect();
        trials[1].output_interval_s = BAD_INTERVAL_S;
        trials
    }

    fn evaluate(
        &self,
        _runs: &[ModelRuns],
        _context: &EvaluationContext<'_>,
    ) -> Result<ExperimentOutcome, BenchmarkError> {
        Err(BenchmarkError::Trial {
            trial: "one_bad_trial".into(),
            message: "evaluated although one of its trials failed".into(),
        })
    }
}

#[test]
fn a_failed_trial_is_listed_and_the_other_experiments_are_evaluated() {
    let out = tempfile::tempdir().unwrap();
    let options = RunOptions {
        models: vec![ModelId::MAT156],
        scope: Scope::Smoke,
        threads: 2,
        out_dir: out.path().to_path_buf(),
        data: DataLocation::locate(None, &workspace_root()),
        paths: ProjectPaths::of_this_workspace(),
    };
    let experiments: [&dyn Experiment; 2] = [&ForceLength, &OneBadTrial];
    let force_length_trials = trial_count(&[&ForceLength], &options).unwrap();
    assert_eq!(
        trial_count(&experiments, &options).unwrap(),
        force_length_trials + 2
    );
    let summary = run_benchmark(&experiments, &options, &|_, _| {}).expect("the run ends");
    assert_eq!(summary.trials, force_length_trials + 2);
    assert_eq!(summary.failed.len(), 1, "{:?}", summary.failed);
    let failed = &summary.failed[0];
    let bad_trial = OneBadTrial.trials(
        &ModelProfile::load(ModelId::MAT156, &options.paths.models_dir).unwrap(),
        Scope::Smoke,
    )[1]
    .id
    .clone();
    assert_eq!(
        (failed.experiment, failed.model, failed.trial.as_str()),
        ("one_bad_trial", ModelId::MAT156, bad_trial.as_str())
    );
    assert!(
        failed
            .message
            .contains("0.0037 s is not a whole number of rigid steps"),
        "{}",
        failed.message
    );
    assert!(
        failed
            .line()
            .starts_with(&format!("one_bad_trial mat156 {bad_trial}: "))
    );

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("summary.json")).unwrap())
            .unwrap();
    assert!(
        json["force_length"]["mat156"]["isometric_force_at_optimum_fo"].is_number(),
        "the experiment without failures is evaluated: {json}"
    );
    assert_eq!(
        json["one_bad_trial"]["failed_trials"],
        serde_json::json!([failed.line()])
    );
    let report = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    assert!(
        report.contains("## one_bad_trial: not evaluated"),
        "{report}"
    );
    assert!(report.contains(&format!("- {}", failed.line())), "{report}");
    // The trial that finished is written.
    let finished = &OneBadTrial.trials(
        &ModelProfile::load(ModelId::MAT156, &options.paths.models_dir).unwrap(),
        Scope::Smoke,
    )[0]
    .id;
    assert!(
        out.path()
            .join(format!("one_bad_trial/mat156/{finished}.csv"))
            .is_file()
    );
}
