//! Many runs at once: every scene × model × control of a plan, on worker threads, in plan
//! order whatever the thread count (each run is deterministic and independent).

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::error::HumanSceneError;
use crate::run::{HumanRun, ObserverError, RunObserver, RunResult, RunSpec};
use crate::scene_file::HumanSceneFile;

/// One planned run.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedRun {
    /// The scene file.
    pub scene: PathBuf,
    /// Model and control.
    pub spec: RunSpec,
}

/// Runs every planned run on `threads` workers (at least 1), calling `progress(done, total)`
/// after each; returns each run's result or error, in plan order (a failed run does not stop
/// the others).
pub fn run_all(
    plan: &[PlannedRun],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<Result<RunResult, HumanSceneError>> {
    run_all_observed(plan, threads, progress, None)
}

/// Makes the observer of a planned run (e.g. its recorder), or says why it cannot.
pub type ObserverFactory =
    dyn Fn(&PlannedRun, &HumanRun) -> Result<Box<dyn RunObserver>, ObserverError> + Sync;

/// [`run_all`] with an observer for every run made by `observers`.
pub fn run_all_observed(
    plan: &[PlannedRun],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    observers: Option<&ObserverFactory>,
) -> Vec<Result<RunResult, HumanSceneError>> {
    let done = AtomicUsize::new(0);
    let run = |planned: &PlannedRun| {
        let result = HumanSceneFile::load(&planned.scene)
            .and_then(|file| HumanRun::build(file, planned.spec))
            .and_then(|run| match observers {
                None => run.run_to_end(),
                Some(make) => match make(planned, &run) {
                    Ok(observer) => run.run_to_end_observed(observer),
                    Err(source) => Err(HumanSceneError::Observer {
                        file: planned.scene.clone(),
                        source,
                    }),
                },
            });
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, plan.len());
        result
    };
    match rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
    {
        Ok(pool) => pool.install(|| plan.par_iter().map(run).collect()),
        Err(e) => {
            let source = std::sync::Arc::new(e);
            plan.iter()
                .map(|planned| {
                    Err(HumanSceneError::Threads {
                        file: planned.scene.clone(),
                        source: source.clone(),
                    })
                })
                .collect()
        }
    }
}
