//! Human-body scenes driven by the muscle models: frontal sled tests at 2.5 g and 5 g and falls
//! from standing, with the muscles off, relaxed, braced or reflexive.
//!
//! * [`scene_file`]: the scene files of `scenes/human/` ([`HumanSceneFile`]).
//! * [`body`]: the 14-segment body of `scenes/human/body.urdf` as one Rapier multibody with
//!   spherical and revolute joints limited to the ranges of `joints.toml`, posed.
//! * [`muscles`]: the 70 muscles of `muscles.toml` as `rapier_actuator` path actuators, every
//!   one with the same model ([`muscle::ModelId`]) and its parameter file of `models/human/`.
//! * [`control`]: the control modes ([`ControlMode`]) and their one activation law;
//!   [`posture`]: the per-muscle levels at which the muscles hold the initial posture.
//! * [`sled`], [`band`], [`fall`], [`hip_contact`]: the sled with its pulse, seat and belts;
//!   the floor, the perturbation of a fall and the compliant hip-floor contact.
//! * [`run`]: one scene × model × control, stepped ([`HumanRun`]) and measured
//!   ([`metrics`]); [`batch`]: many runs on worker threads;
//! * `record` (cargo feature `rerun`): a run recorded to Rerun (`.rrd`).
//!
//! ```no_run
//! use human_scene::{ControlMode, ControlSettings, HumanRun, HumanSceneFile, RunSpec};
//! use muscle::ModelId;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let file = HumanSceneFile::load("scenes/human/sled_2g5.toml")?;
//! let spec = RunSpec {
//!     model: ModelId::VEXAT,
//!     control: ControlMode::Braced,
//!     settings: ControlSettings::default(),
//! };
//! let result = HumanRun::build(file, spec)?.run_to_end()?;
//! println!("{:?}", result.metrics);
//! # Ok(())
//! # }
//! ```

pub mod band;
pub mod batch;
pub mod body;
pub mod control;
mod error;
pub mod fall;
pub mod hip_contact;
pub mod metrics;
pub mod muscles;
pub mod posture;
#[cfg(feature = "rerun")]
pub mod record;
pub mod run;
pub mod scene_file;
pub mod sled;

pub use control::{ControlMode, ControlSettings, MAX_REFLEX_LATENCY_S};
pub use error::HumanSceneError;
pub use run::{HumanRun, RunResult, RunSpec};
pub use scene_file::HumanSceneFile;
