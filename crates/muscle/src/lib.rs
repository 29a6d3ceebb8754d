//! Muscle models for crash, fall and vibration simulation, in `f64`, free of any physics engine.
//!
//! The crate implements the three models of the cat-soleus benchmark of Millard, Stutzig, Fehr &
//! Siebert (2024), each numerically faithful to the implementation that produced the paper's
//! numbers:
//!
//! * [`mat156`]: LS-DYNA's `*MAT_156` Hill model with a rigid tendon (`ehtm_mat156.md`
//!   Part A);
//! * [`ehtm`]: the extended Hill-type model with a viscoelastic tendon, as LS-DYNA user
//!   material 41 (`ehtm_mat156.md` Part B);
//! * [`vexat`]: the VEXAT model, viscoelastic cross-bridges and active titin, as LS-DYNA user
//!   material 43 (`vexat.md`).
//!
//! All three implement the same [`MuscleModel`] trait and are declared once each, with their
//! names, colours and builders, in the [`registry`]; code outside the crate registers more.
//!
//! A model sees a path length, a lengthening velocity and a control (activation or excitation)
//! and returns the tension along the path ([`model`]). [`stepping`] drives a model with a
//! prescribed history at a fixed step, the way the benchmark decks drive it in LS-DYNA.
//! Parameters come from TOML files, one per specimen variant with one table per model
//! ([`params`]); loading validates every field. [`curves`] holds the piecewise-linear
//! (LS-DYNA load curve) and quadratic Bézier (VEXAT) curves the models evaluate.
//!
//! # Example
//!
//! Drive the HL2002 MAT_156 muscle through an isometric contraction at its benchmark length:
//!
//! ```
//! use muscle::mat156::{Mat156, Mat156Params};
//! use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};
//!
//! let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/catsoleus/hl2002.toml");
//! let params = Mat156Params::load(file)?;
//! let length = params.initial_path_length_m;
//! let mut muscle = Mat156::new(params);
//! let trajectory = Trajectory::new(
//!     vec![0.0, 0.5, 1.0],
//!     vec![length; 3],
//!     vec![1.0; 3],
//!     ControlKind::Excitation,
//! )?;
//! let stepping = ReferenceStepping::at_1khz(1e-4)?;
//! let mut last_force = 0.0;
//! stepping.run(&mut muscle, &trajectory, |record| last_force = record.force_n.unwrap())?;
//! assert!((last_force - 21.441466379).abs() < 1e-6); // ehtm_mat156.md E.4
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod curves;
pub mod ehtm;
pub mod error;
pub mod mat156;
pub mod model;
pub mod params;
pub mod registry;
pub mod stepping;
pub mod vexat;

pub use error::{ModelError, ParamError, RegistryError, TrajectoryError};
pub use model::{Control, MuscleInput, MuscleModel, MuscleOutput, OutOfRange};
pub use registry::{Initialization, ModelId, ModelOptions, ModelSpec, Registry, build_model};
