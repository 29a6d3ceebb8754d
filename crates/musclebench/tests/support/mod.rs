//! What the command-line tests share.

use std::process::Command;

/// Runs the `musclebench` binary with `args`: whether it succeeded, its stdout and its stderr.
pub fn musclebench(args: &[&str]) -> (bool, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_musclebench"))
        .args(args)
        .output()
        .expect("the binary runs");
    assert_ne!(
        output.status.code(),
        Some(70),
        "musclebench {args:?} panicked: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}
