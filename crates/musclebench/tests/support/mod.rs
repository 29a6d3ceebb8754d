//! What the command-line tests share.

mod process;
pub use process::musclebench_output;

/// Runs the `musclebench` binary with `args`: whether it succeeded, its stdout and its stderr.
pub fn musclebench(args: &[&str]) -> (bool, String, String) {
    let (code, stdout, stderr) = musclebench_status(args);
    (code == Some(0), stdout, stderr)
}

/// Runs the `musclebench` binary with `args`: its exit code (`None` when a signal ended it),
/// its stdout and its stderr.
pub fn musclebench_status(args: &[&str]) -> (Option<i32>, String, String) {
    let output = musclebench_output(std::path::Path::new("."), args);
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}
