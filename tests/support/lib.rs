//! Support code shared by the workspace-level tests and examples: where the repository's data
//! files and the shared specification are.
//!
//! ```
//! assert!(workspace_tests::models_dir().join("catsoleus/hl2002.toml").exists());
//! ```

use std::path::{Path, PathBuf};

/// The README's Rust snippets, compiled and run as doctests from the workspace root.
#[doc = include_str!("../../README.md")]
mod readme {}

/// The workspace root.
pub fn workspace_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// The repository's parameter files (`models/`).
pub fn models_dir() -> PathBuf {
    workspace_dir().join("models")
}

/// The shared specification, `../shared/spec` beside the workspace root.
pub fn spec_dir() -> PathBuf {
    workspace_dir().join("../shared/spec")
}

/// Reads a file of the shared specification; panics with the path if it is missing, so a test
/// that needs it fails rather than skips.
pub fn read_spec(name: &str) -> String {
    let path = spec_dir().join(name);
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read the specification file {}: {e}", path.display()))
}
