//! The four cat-soleus benchmarks of Millard, Stutzig, Fehr & Siebert (2024).

pub mod analysis;
pub mod data;
pub mod error;
pub mod experiment;
pub mod experiments;
pub mod figure;
pub mod profile;
pub mod runner;
pub mod trial;

pub use error::BenchmarkError;
