//! The `musclebench` command-line program as a library: everything `main.rs` dispatches to.
//!
//! * [`simulate`]: one muscle driven by a prescribed path length and control history
//!   (`musclebench simulate`);
//! * [`input`]: reading and validating such a history from CSV;
//! * [`scene`]: a scene file run headless, its probes written as CSV (`musclebench scene`);
//! * [`run`]: the benchmark of the study (`musclebench run`);
//! * [`human`]: the human-body sled and fall scenes (`musclebench human`);
//! * [`moment_arms`]: the muscles' moment arms about a joint coordinate over a range
//!   (`musclebench moment-arms`);
//! * [`validity`]: how the commands report muscles that left their model's range;
//! * [`output`]: how every command writes its results (all at once when complete, never over
//!   its inputs, `run_info.json`).
//!
//! ```no_run
//! use musclebench::simulate::{SimulateOptions, simulate};
//! let summary = simulate(&SimulateOptions {
//!     model: muscle::ModelId::MAT156,
//!     params: "models/catsoleus/hl2002.toml".into(),
//!     input: "examples/inputs/hl2002_stretch_9mm_9mmps_mat156.csv".into(),
//!     out: "results/mat156.csv".into(),
//!     dt_s: None,
//!     every: None,
//!     resample: None,
//!     model_options: Default::default(),
//! })?;
//! println!("peak force {:?}", summary.peak_force);
//! # Ok::<(), musclebench::simulate::SimulateError>(())
//! ```

/// The message of a `--record` asked of a build without the `rerun` feature (opt-in, because
/// the Rerun stack is by far the largest part of a build): the command that gives a binary
/// that can record.
pub const NO_RERUN: &str = "this musclebench was built without the `rerun` feature, so it \
    cannot record: build one that can with `cargo build --release --locked -p musclebench \
    --features rerun` (then target/release/musclebench), or record in one step with \
    `bash scripts/record.sh`";

pub mod human;
pub mod input;
pub mod moment_arms;
pub mod options;
pub mod output;
pub mod run;
pub mod scene;
pub mod simulate;
pub mod validity;
