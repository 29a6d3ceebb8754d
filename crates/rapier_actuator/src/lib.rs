//! Muscle models of the [`muscle`] crate as path actuators between Rapier bodies.
//!
//! This crate is a placeholder while the models are built: it will hold the muscle path
//! (attachment points on rigid bodies, length, lengthening velocity, force distribution), the
//! lockstep coupling of muscle sub-steps with the rigid-body step, URDF skeletons and scene
//! files. It depends on nothing but [`muscle`] until then.
//!
//! ```
//! // The models this crate will drive are the `muscle` crate's.
//! let _: Option<Box<dyn muscle::MuscleModel>> = None;
//! ```

pub use muscle;
