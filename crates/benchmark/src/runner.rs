//! Running a benchmark: every trial of the chosen experiments and models in parallel, then the
//! evaluations, then `summary.json`, `report.md` and the time-series CSVs.
//!
//! Results do not depend on the thread count: each trial is independent and deterministic, and
//! results are stored by trial index, not in completion order.
//!
//! A trial that fails does not stop the others: its experiment is not evaluated (its section of
//! the report and of `summary.json` lists the failed trials), the other experiments are, and
//! [`RunSummary::failed`] names every failed trial.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use muscle::ModelId;
use rayon::prelude::*;

use crate::data::DataLocation;
use crate::error::BenchmarkError;
use crate::experiment::{
    EvaluationContext, Experiment, ModelRuns, PAPER_MODELS, PaperComparison, Scope, TrialResult,
};
use crate::numbers::without_negative_zeros;
use crate::profile::ModelProfile;
use crate::trial::{ObserverFactory, ProjectPaths, TrialRecord, TrialSpec, run_trial_observed};

/// Options of a benchmark run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The models, in report order; each needs a benchmark profile
    /// ([`muscle::ModelSpec::benchmark_profile`]) in [`ProjectPaths::models_dir`].
    pub models: Vec<ModelId>,
    /// Every trial or the smoke set.
    pub scope: Scope,
    /// Worker threads (at least 1).
    pub threads: usize,
    /// The output directory.
    pub out_dir: PathBuf,
    /// The data directory, or why there is none.
    pub data: DataLocation,
    /// Where the parameter files and the rig are.
    pub paths: ProjectPaths,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunSummary {
    /// Trials run.
    pub trials: usize,
    /// Files written (summary, report, figures, CSVs).
    pub files: Vec<PathBuf>,
    /// Comparisons skipped, with reasons.
    pub skipped: Vec<String>,
    /// The trials that failed, in plan order (experiment, model, trial).
    pub failed: Vec<FailedTrial>,
}

/// A trial that failed: which, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct FailedTrial {
    /// The experiment's key (`force_length`, ...).
    pub experiment: &'static str,
    /// The model.
    pub model: ModelId,
    /// The trial's id.
    pub trial: String,
    /// The error, with its causes, on one line.
    pub message: String,
}

impl FailedTrial {
    /// `<experiment> <model> <trial>: <error>`, as stderr, the report and `run_info.json` list
    /// it.
    pub fn line(&self) -> String {
        format!(
            "{} {} {}: {}",
            self.experiment, self.model, self.trial, self.message
        )
    }
}

/// Runs `experiments` for every model of `options`; `progress(done, total)` is called after
/// each trial (from worker threads).
pub fn run_benchmark(
    experiments: &[&dyn Experiment],
    options: &RunOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RunSummary, BenchmarkError> {
    run_benchmark_observed(experiments, options, progress, None)
}

/// [`run_benchmark`] with an observer of every trial (e.g. a Rerun recorder per trial).
pub fn run_benchmark_observed(
    experiments: &[&dyn Experiment],
    options: &RunOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
    observer: Option<&ObserverFactory>,
) -> Result<RunSummary, BenchmarkError> {
    let profiles = load_profiles(options)?;
    let plan = plan(experiments, &profiles, options.scope);
    let keys: Vec<&str> = experiments.iter().map(|e| e.key()).collect();
    let outcomes = run_in_parallel(&plan, &keys, options, progress, observer)?;
    let trials = plan.len();

    let mut files = Vec::new();
    let mut skipped = Vec::new();
    let mut failed = Vec::new();
    let mut summary = serde_json::Map::new();
    let mut report = String::new();
    let mut comparisons: Vec<(String, PaperComparison)> = Vec::new();
    let mut outcomes = outcomes.into_iter();
    let mut plan = plan.into_iter().peekable();
    for (e, experiment) in experiments.iter().enumerate() {
        let mut runs: Vec<ModelRuns> = profiles
            .iter()
            .map(|p| ModelRuns {
                profile: p.clone(),
                trials: Vec::new(),
            })
            .collect();
        let mut experiment_failed = Vec::new();
        while plan.peek().is_some_and(|(pe, _, _)| *pe == e) {
            let (_, m, spec) = plan.next().expect("peeked");
            match outcomes.next().expect("one outcome per planned trial") {
                Ok(record) => runs[m].trials.push(TrialResult { spec, record }),
                Err(error) => experiment_failed.push(FailedTrial {
                    experiment: experiment.key(),
                    model: spec.model(),
                    trial: spec.id,
                    message: muscle::params::error_chain_line(&error),
                }),
            }
        }
        for run in &runs {
            for trial in &run.trials {
                let file = options
                    .out_dir
                    .join(experiment.key())
                    .join(run.profile.model.name())
                    .join(format!("{}.csv", trial.spec.id));
                write_file(&file, &trial.record.to_csv())?;
                files.push(file);
            }
        }
        if !experiment_failed.is_empty() {
            summary.insert(
                experiment.key().to_string(),
                serde_json::json!({
                    "failed_trials": experiment_failed.iter().map(FailedTrial::line).collect::<Vec<_>>()
                }),
            );
            report.push_str(&failed_section(experiment.key(), &experiment_failed, &runs));
            failed.extend(experiment_failed);
            continue;
        }
        let context = EvaluationContext {
            data: &options.data,
            out_dir: &options.out_dir,
            scope: options.scope,
        };
        let outcome = experiment.evaluate(&runs, &context)?;
        summary.insert(
            experiment.key().to_string(),
            serde_json::Value::Object(outcome.summary),
        );
        report.push_str(&outcome.report_markdown);
        report.push('\n');
        let title = section_title(&outcome.report_markdown).unwrap_or(experiment.key());
        comparisons.extend(
            outcome
                .paper_comparisons
                .into_iter()
                .map(|c| (title.to_string(), c)),
        );
        files.extend(outcome.figures);
        skipped.extend(outcome.skipped);
    }
    if !skipped.is_empty() {
        report.push_str("## Skipped comparisons\n\n");
        for s in &skipped {
            report.push_str(&format!("- {s}\n"));
        }
    }
    let summary_file = options.out_dir.join("summary.json");
    let text =
        serde_json::to_string_pretty(&serde_json::Value::Object(summary)).map_err(|source| {
            BenchmarkError::Json {
                file: summary_file.clone(),
                source,
            }
        })?;
    write_file(&summary_file, &text)?;
    let report_file = options.out_dir.join("report.md");
    let report = without_negative_zeros(&format!(
        "{}{}{}{report}",
        report_header(options),
        summary_section(&report, &failed),
        differences_section(&comparisons)
    ));
    write_file(&report_file, &report)?;
    files.push(summary_file);
    files.push(report_file);
    Ok(RunSummary {
        trials,
        files,
        skipped,
        failed,
    })
}

/// The rows of the claim tables of a report (those under a `###` heading that names claims):
/// (section, claim, what we get, verdict), in order; the section is the `##` heading above.
fn claim_rows(markdown: &str) -> Vec<(String, String, String, String)> {
    let mut rows = Vec::new();
    // `in_claims`: under a claims heading; `in_table`: inside its table (which the first
    // line that is not a table row ends).
    let (mut section, mut in_claims, mut in_table) = (String::new(), false, false);
    for line in markdown.lines() {
        if in_table && !line.starts_with('|') {
            (in_claims, in_table) = (false, false);
        }
        if let Some(heading) = line.strip_prefix("## ") {
            section = heading.trim().to_string();
            in_claims = false;
        } else if let Some(heading) = line.strip_prefix("### ") {
            in_claims = heading.to_lowercase().contains("claims");
        } else if in_claims && line.starts_with('|') {
            in_table = true;
            if line.starts_with("|---") {
                continue;
            }
            let cells: Vec<&str> = line.trim().trim_matches('|').split(" | ").collect();
            if cells.len() < 3 {
                continue;
            }
            let verdict = cells[cells.len() - 1].trim().to_string();
            let claim = cells[0].trim().to_string();
            // The header row of each table.
            if verdict == "verdict" {
                continue;
            }
            let ours = cells[1..cells.len() - 1].join(" | ").trim().to_string();
            rows.push((section.clone(), claim, ours, verdict));
        }
    }
    rows
}

/// The verdict of a claim row: `Some(true)` holds, `Some(false)` does not, `None` not
/// evaluated.
fn verdict_of(text: &str) -> Option<bool> {
    let text = text.trim_matches('*').to_lowercase();
    if text.starts_with("does not hold") {
        Some(false)
    } else if text.starts_with("holds") {
        Some(true)
    } else {
        None
    }
}

/// The report's opening summary: per experiment, how many of the paper's claims hold, do not
/// hold or were not evaluated (read from the sections' own claim tables, so it cannot
/// disagree with them), then each claim that does not hold with what we get, and the failed
/// trials.
fn summary_section(sections: &str, failed: &[FailedTrial]) -> String {
    let rows = claim_rows(sections);
    let mut text = String::from("## Summary\n\n");
    if !failed.is_empty() {
        text.push_str(&format!(
            "**{} trials failed**: their experiments are not evaluated (see their sections).\n\n",
            failed.len()
        ));
    }
    if rows.is_empty() {
        text.push_str("No claim of the paper was checked in this run.\n\n");
        return text;
    }
    text.push_str(
        "The paper's qualitative claims, checked on these runs; each section's claim table \
         gives the claim with its criterion and the numbers.\n\n\
         | experiment | hold | do not hold | not evaluated |\n|---|---|---|---|\n",
    );
    let mut sections: Vec<&str> = Vec::new();
    for (section, ..) in &rows {
        if !sections.contains(&section.as_str()) {
            sections.push(section);
        }
    }
    for section in &sections {
        let count = |v: Option<bool>| {
            rows.iter()
                .filter(|r| r.0 == *section && verdict_of(&r.3) == v)
                .count()
        };
        text.push_str(&format!(
            "| {section} | {} | {} | {} |\n",
            count(Some(true)),
            count(Some(false)),
            count(None)
        ));
    }
    let failing: Vec<_> = rows
        .iter()
        .filter(|r| verdict_of(&r.3) == Some(false))
        .collect();
    if failing.is_empty() {
        text.push_str("\nEvery claim evaluated holds.\n\n");
    } else {
        text.push_str("\nThe claims that do not hold:\n\n");
        for (section, claim, ours, _) in failing {
            text.push_str(&format!("- {section}: {claim}. We get: {ours}.\n"));
        }
        text.push('\n');
    }
    text
}

/// How many of the largest differences the summary lists.
const LARGEST_DIFFERENCES: usize = 5;

/// The title of a report section: its first `## ` heading.
fn section_title(markdown: &str) -> Option<&str> {
    markdown
        .lines()
        .find_map(|line| line.strip_prefix("## "))
        .map(str::trim)
}

/// The end of the summary: how close the numbers the paper prints are, and the largest
/// relative differences.
fn differences_section(comparisons: &[(String, PaperComparison)]) -> String {
    let finite: Vec<&(String, PaperComparison)> = comparisons
        .iter()
        .filter(|(_, c)| c.relative().is_finite())
        .collect();
    if finite.is_empty() {
        return String::new();
    }
    let within = |fraction: f64| {
        finite
            .iter()
            .filter(|(_, c)| c.relative().abs() <= fraction)
            .count()
    };
    let mut text = format!(
        "Against the numbers the paper prints: {} compared, {} within 1 %, {} within 10 %. \
         The largest relative differences:\n\n\
         | experiment | quantity | model | paper | ours | relative | why |\n|---|---|---|---|---|---|---|\n",
        finite.len(),
        within(0.01),
        within(0.10)
    );
    let mut sorted = finite;
    sorted.sort_by(|a, b| b.1.relative().abs().total_cmp(&a.1.relative().abs()));
    for (section, c) in sorted.into_iter().take(LARGEST_DIFFERENCES) {
        text.push_str(&format!(
            "| {section} | {} | {} | {} | {} | {:+.1} % | {} |\n",
            c.quantity,
            c.model,
            significant(c.paper),
            significant(c.ours),
            100.0 * c.relative(),
            if c.note.is_empty() { "—" } else { &c.note }
        ));
    }
    text.push('\n');
    text
}

/// `v` with four significant digits.
fn significant(v: f64) -> String {
    let digits = if v == 0.0 {
        0
    } else {
        (3 - v.abs().log10().floor() as i32).max(0) as usize
    };
    format!("{v:.digits$}")
}

/// The report's section of an experiment some of whose trials failed: not evaluated, and why.
fn failed_section(key: &str, failed: &[FailedTrial], runs: &[ModelRuns]) -> String {
    let finished: usize = runs.iter().map(|r| r.trials.len()).sum();
    let mut text = format!(
        "## {key}: not evaluated\n\n{} of {} trials failed, so none of this experiment's \
         analyses ran (the {finished} finished trials' CSVs are written):\n\n",
        failed.len(),
        failed.len() + finished
    );
    for f in failed {
        text.push_str(&format!("- {}\n", f.line()));
    }
    text.push('\n');
    text
}

/// How many trials [`run_benchmark`] would run for `experiments` and `options` (to size a
/// thread pool or a progress bar before the run).
pub fn trial_count(
    experiments: &[&dyn Experiment],
    options: &RunOptions,
) -> Result<usize, BenchmarkError> {
    Ok(plan(experiments, &load_profiles(options)?, options.scope).len())
}

fn load_profiles(options: &RunOptions) -> Result<Vec<ModelProfile>, BenchmarkError> {
    options
        .models
        .iter()
        .map(|m| ModelProfile::load(*m, &options.paths.models_dir))
        .collect()
}

/// Every trial of every experiment and model, flattened: (experiment, model, spec).
fn plan(
    experiments: &[&dyn Experiment],
    profiles: &[ModelProfile],
    scope: Scope,
) -> Vec<(usize, usize, TrialSpec)> {
    let mut plan = Vec::new();
    for (e, experiment) in experiments.iter().enumerate() {
        for (m, profile) in profiles.iter().enumerate() {
            for spec in experiment.trials(profile, scope) {
                plan.push((e, m, spec));
            }
        }
    }
    plan
}

fn report_header(options: &RunOptions) -> String {
    let models: Vec<&str> = options.models.iter().map(|m| m.name()).collect();
    let data = match &options.data {
        DataLocation::Found { dir, how } => format!("`{}` (found by {how})", dir.display()),
        DataLocation::Missing(why) => {
            format!("**not found**: {why}; comparisons with data are skipped")
        }
    };
    let scope = match options.scope {
        Scope::Full => "every trial of `protocols.md`",
        Scope::Smoke => "the reduced smoke set (not the full benchmark)",
    };
    let without_paper: Vec<&str> = options
        .models
        .iter()
        .filter(|m| !PAPER_MODELS.contains(&m.name()))
        .map(|m| m.name())
        .collect();
    let paper = if without_paper.is_empty() {
        String::new()
    } else {
        format!(
            "- Paper values: the paper reports only {}; for {} every comparison with a paper \
             value is left empty (`null` where `summary.json` would hold it), the model's own \
             metrics are all there\n",
            PAPER_MODELS.join(", "),
            without_paper.join(", ")
        )
    };
    format!(
        "# Muscle-model benchmark report\n\n\
         Reproduction of Millard, Stutzig, Fehr & Siebert (2024), \"A benchmark of muscle models \
         to length changes great and small\": trials run on the one-muscle Rapier rig, analyses of \
         `protocols.md`, the paper's reported values from `paper_results.md`.\n\n\
         - Models: {}\n- Trials: {scope}\n- Experimental data: {data}\n{paper}\
         - References to `protocols.md`, `paper_results.md`, `vexat.md` and the other spec \
         files (with their sections, §) are to the files of `../shared/spec/` beside the \
         workspace\n\n",
        models.join(", ")
    )
}

fn run_in_parallel(
    plan: &[(usize, usize, TrialSpec)],
    keys: &[&str],
    options: &RunOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
    observer: Option<&ObserverFactory>,
) -> Result<Vec<Result<TrialRecord, BenchmarkError>>, BenchmarkError> {
    let total = plan.len();
    let done = AtomicUsize::new(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads.max(1))
        .build()
        .map_err(|source| BenchmarkError::Threads { source })?;
    // In plan order; a failed trial does not stop the others.
    Ok(pool.install(|| {
        plan.par_iter()
            .map(|(experiment, _, spec)| {
                let result = run_trial_observed(spec, &options.paths, |scene| {
                    observer
                        .map(|make| make(keys[*experiment], spec, scene))
                        .transpose()
                });
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                result
            })
            .collect()
    }))
}

/// Writes `text` to `file`, creating its directory.
pub fn write_file(file: &Path, text: &str) -> Result<(), BenchmarkError> {
    let error = |source| BenchmarkError::Output {
        file: file.to_path_buf(),
        source,
    };
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir).map_err(error)?;
    }
    std::fs::write(file, text).map_err(error)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn comparison(quantity: &str, paper: f64, ours: f64) -> (String, PaperComparison) {
        let c = PaperComparison::new(quantity, "vexat", paper, Some(ours)).unwrap();
        ("Impedance".to_string(), c)
    }

    #[test]
    fn the_largest_differences_come_first_with_the_counts_within_1_and_10_percent() {
        let comparisons = [
            comparison("a", 1.0, 1.005),
            comparison("b", 2.0, 1.0),
            comparison("c", -4.0, -4.2),
            comparison("zero in the paper", 0.0, 1.0),
            comparison("d", 10.0, 10.0),
            comparison("e", 1.0, 1.3),
            comparison("f", 1.0, 0.8),
            comparison("g", 1.0, 1.02),
        ];
        let text = differences_section(&comparisons);
        assert!(
            text.starts_with(
                "Against the numbers the paper prints: 7 compared, 2 within 1 %, 4 within 10 %."
            ),
            "{text}"
        );
        let rows: Vec<&str> = text
            .lines()
            .filter(|l| l.starts_with("| Impedance"))
            .collect();
        assert_eq!(rows.len(), LARGEST_DIFFERENCES);
        assert_eq!(
            rows[0],
            "| Impedance | b | vexat | 2.000 | 1.000 | -50.0 % | — |"
        );
        assert_eq!(
            rows[1],
            "| Impedance | e | vexat | 1.000 | 1.300 | +30.0 % | — |"
        );
        assert!(
            rows[3].contains("| c | vexat | -4.000 | -4.200 | -5.0 % |"),
            "{}",
            rows[3]
        );
        assert!(differences_section(&[]).is_empty());
    }

    const SECTIONS: &str = "## Force-length (§1)\n\ntext\n\n### The paper's qualitative claims\n\n\
        | claim | ours | verdict |\n|---|---|---|\n\
        | A holds (criterion: x < 1) | x = 0.5 | holds |\n\
        | B is low | y = 3 | **does not hold** |\n\
        | C | — | not evaluated (no data) |\n\n\
        | other | table | holds |\n\n\
        ## Impedance\n\n### Qualitative claims\n\n| paper says | we get | verdict |\n|---|---|---|\n\
        | D: a \\| b | 1 | 2 | does not hold |\n";

    #[test]
    fn claim_rows_are_read_from_the_claim_tables_only() {
        let rows = claim_rows(SECTIONS);
        let verdicts: Vec<(&str, Option<bool>)> = rows
            .iter()
            .map(|r| (r.1.as_str(), verdict_of(&r.3)))
            .collect();
        assert_eq!(
            verdicts,
            [
                ("A holds (criterion: x < 1)", Some(true)),
                ("B is low", Some(false)),
                ("C", None),
                ("D: a \\| b", Some(false)),
            ]
        );
        // An escaped pipe stays in its cell; a cell of `ours` with a pipe is kept whole.
        assert_eq!(rows[3].2, "1 | 2");
        assert_eq!(rows[0].0, "Force-length (§1)");
        assert_eq!(rows[3].0, "Impedance");
    }

    #[test]
    fn the_summary_counts_and_lists_what_does_not_hold() {
        let text = summary_section(SECTIONS, &[]);
        assert!(text.contains("| Force-length (§1) | 1 | 1 | 1 |"), "{text}");
        assert!(text.contains("| Impedance | 0 | 1 | 0 |"), "{text}");
        assert!(
            text.contains("- Force-length (§1): B is low. We get: y = 3."),
            "{text}"
        );
    }
}
