//! Running the built binary.

use std::process::Command;

/// Runs the `musclebench` binary with `args` in the folder `dir`; a panic (exit status 70)
/// fails the test at once.
pub fn musclebench_output(
    dir: &std::path::Path,
    args: &[impl AsRef<std::ffi::OsStr> + std::fmt::Debug],
) -> std::process::Output {
    let output = Command::new(env!("CARGO_BIN_EXE_musclebench"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    assert_ne!(
        output.status.code(),
        Some(70),
        "musclebench {args:?} panicked: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}
