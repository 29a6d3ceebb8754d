//! The four cat-soleus benchmarks of Millard, Stutzig, Fehr & Siebert (2024), "A benchmark of
//! muscle models to length changes great and small", run on the one-muscle Rapier rig with the
//! paper's analyses.
//!
//! * [`profile`]: what the benchmark knows about each model (reference lengths, activation
//!   levels, how to read its CE length and velocity);
//! * [`trial`]: one trial (path length and control histories) run on the rig of
//!   `scenes/benchmark/rig.urdf` through [`rapier_actuator::Scene`], sampled as the decks sample;
//! * [`experiments`]: force-length, force-velocity, active lengthening (with the 52 mm injury
//!   stretches) and impedance, each an [`experiment::Experiment`]: its trials, analyses, figures
//!   and report section;
//! * [`analysis`]: the analyses as pure functions (interpolation, Levenberg–Marquardt, Hill fit,
//!   Welch spectra and system identification);
//! * [`figure_style`]: the models' and the data's colours in the figures, which are drawn in
//!   the paper's style with the [`figure`] crate;
//! * [`data`]: finding and reading the experimental data;
//! * [`runner`]: every trial in parallel, then `summary.json`, `report.md` and the CSVs.
//!
//! ```no_run
//! use benchmark::data::DataLocation;
//! use benchmark::experiment::Scope;
//! use benchmark::experiments::active_lengthening::ActiveLengthening;
//! use benchmark::runner::{RunOptions, run_benchmark};
//! use benchmark::trial::{ProjectPaths, workspace_root};
//! use muscle::ModelId;
//!
//! let options = RunOptions {
//!     models: ModelId::BUILTIN.to_vec(),
//!     scope: Scope::Full,
//!     threads: 2,
//!     out_dir: "results".into(),
//!     data: DataLocation::locate(None, &workspace_root()),
//!     paths: ProjectPaths::of_this_workspace(),
//! };
//! let summary = run_benchmark(&[&ActiveLengthening], &options, &|done, total| {
//!     eprintln!("{done}/{total} trials");
//! })?;
//! println!("{} trials, {} files", summary.trials, summary.files.len());
//! # Ok::<(), benchmark::BenchmarkError>(())
//! ```

pub mod analysis;
pub mod data;
pub mod error;
pub mod experiment;
pub mod experiments;
pub mod figure_style;
pub mod numbers;
pub mod profile;
pub mod runner;
pub mod trial;

pub use error::BenchmarkError;
