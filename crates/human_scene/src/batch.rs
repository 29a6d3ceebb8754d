//! Many runs at once: every scene × model × control of a plan, on worker threads, in plan
//! order whatever the thread count (each run is deterministic and independent).

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::error::HumanSceneError;
use crate::run::{HumanRun, RunObserver, RunResult, RunSpec};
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
    dyn Fn(&PlannedRun, &HumanRun) -> Result<Box<dyn RunObserver>, String> + Sync;

/// [`run_all`] with an observer for every run made by `observers`.
pub fn run_all_observed(
    plan: &[PlannedRun],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    observers: Option<&ObserverFactory>,
) -> Vec<Result<RunResult, HumanSceneError>> {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<RunResult, HumanSceneError>>>> =
        Mutex::new((0..plan.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1).min(plan.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(planned) = plan.get(i) else {
                        break;
                    };
                    let result = HumanSceneFile::load(&planned.scene)
                        .and_then(|file| HumanRun::build(file, planned.spec))
                        .and_then(|run| match observers {
                            None => run.run_to_end(),
                            Some(make) => match make(planned, &run) {
                                Ok(observer) => run.run_to_end_observed(observer),
                                Err(message) => Err(HumanSceneError::Io {
                                    file: planned.scene.clone(),
                                    message: format!("observer: {message}"),
                                }),
                            },
                        });
                    if let Ok(mut slots) = results.lock() {
                        slots[i] = Some(result);
                    }
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, plan.len());
                }
            });
        }
    });
    let slots = results.into_inner().unwrap_or_default();
    slots
        .into_iter()
        .map(|r| {
            r.unwrap_or_else(|| {
                Err(HumanSceneError::NonFinite {
                    scene: PathBuf::new(),
                    time_s: 0.0,
                    what: "a run that did not finish".into(),
                })
            })
        })
        .collect()
}
