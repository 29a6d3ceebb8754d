//! The four benchmarks of the study, each an [`crate::experiment::Experiment`].

pub mod active_lengthening;
pub mod force_length;
pub mod force_velocity;
pub mod impedance;
