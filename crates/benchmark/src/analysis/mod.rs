//! The paper's analyses as pure functions on sampled signals.

pub mod error;
pub mod hill;
pub mod impedance;
pub mod interpolate;
pub mod least_squares;
pub mod samples;
pub mod spectral;
