//! The paper's analyses as pure functions on sampled signals.

pub mod interpolate;
