//! The committed `scenes/human` and `models/human` files are what the generator writes now:
//! regenerate into temporary folders and compare the text, so the files cannot go stale.

mod common;

use std::process::Command;

use common::{
    PARAMS_LABEL, SHEET_LABEL, models_dir, params_file, read_scene_file, scene_dir, sheet,
    sheet_file, toml_files_in, workspace_root,
};
use human_body::generate;
use human_body::generate::{JOINTS_FILE, MUSCLES_FILE, URDF_FILE};

#[test]
fn the_generator_binary_rewrites_the_committed_files_unchanged() {
    sheet_file();
    params_file();
    let out = tempfile::tempdir().expect("temporary folder");
    let models = tempfile::tempdir().expect("temporary folder");
    // --params is left at its default, the shared sheet relative to the workspace root.
    let status = Command::new(env!("CARGO_BIN_EXE_generate_human_body"))
        .current_dir(workspace_root())
        .args(["--sheet", SHEET_LABEL, "--out"])
        .arg(out.path())
        .arg("--models-out")
        .arg(models.path())
        .status()
        .expect("the generator runs");
    assert!(status.success());
    let fresh = toml_files_in(models.path());
    assert_eq!(fresh.len(), 35, "one file per right-side muscle");
    assert_eq!(
        toml_files_in(&models_dir()),
        fresh,
        "models/human holds exactly the generated files"
    );
    for name in &fresh {
        let text = std::fs::read_to_string(models.path().join(name)).expect("written");
        let committed = std::fs::read_to_string(models_dir().join(name)).expect("committed");
        assert!(
            text == committed,
            "models/human/{name} is stale: regenerate with `cargo run -p human_body --bin \
             generate_human_body -- --sheet {SHEET_LABEL} --out scenes/human --params \
             {PARAMS_LABEL} --models-out models/human`"
        );
    }
    for name in [URDF_FILE, MUSCLES_FILE, JOINTS_FILE] {
        let fresh = std::fs::read_to_string(out.path().join(name)).expect("written");
        let committed = read_scene_file(name);
        assert!(
            fresh == committed,
            "{} is stale: regenerate with `cargo run -p human_body --bin generate_human_body -- \
             --sheet {SHEET_LABEL} --out scenes/human`",
            scene_dir().join(name).display()
        );
    }
}

#[test]
fn the_library_generates_the_committed_text() {
    let files = generate(&sheet(), SHEET_LABEL, None).expect("generates");
    for (name, text) in files.files() {
        assert!(text == read_scene_file(name), "{name} differs");
    }
}

#[test]
fn scaling_options_are_recorded_in_the_headers() {
    let out = tempfile::tempdir().expect("temporary folder");
    let status = Command::new(env!("CARGO_BIN_EXE_generate_human_body"))
        .current_dir(workspace_root())
        .args(["--sheet", SHEET_LABEL, "--stature-m", "1.75", "--out"])
        .arg(out.path())
        .arg("--models-out")
        .arg(out.path())
        .status()
        .expect("the generator runs");
    assert!(status.success());
    let muscles = std::fs::read_to_string(out.path().join(MUSCLES_FILE)).unwrap();
    assert!(
        muscles.contains("--stature-m 1.75 --mass-kg 77"),
        "{}",
        &muscles[..600]
    );
    assert!(muscles.contains("Scaling: to stature 1.75 m and body mass 77 kg"));
    let urdf = std::fs::read_to_string(out.path().join(URDF_FILE)).unwrap();
    assert!(urdf.contains("stature-m 1.75 mass-kg 77"));
    let robot = urdf_rs::read_from_string(&urdf).expect("the scaled URDF parses");
    let knee = robot.joints.iter().find(|j| j.name == "knee_r").unwrap();
    let s = 1.75 / 1.711;
    assert!((knee.origin.xyz[1] - -0.395901 * s).abs() < 1e-12);
}

#[test]
fn bad_arguments_fail_with_a_message() {
    let out = tempfile::tempdir().expect("temporary folder");
    let output = Command::new(env!("CARGO_BIN_EXE_generate_human_body"))
        .current_dir(workspace_root())
        .args(["--sheet", SHEET_LABEL, "--mass-kg", "-3", "--out"])
        .arg(out.path())
        .arg("--models-out")
        .arg(out.path())
        .output()
        .expect("the generator runs");
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("body mass must be positive"), "{message}");
    let output = Command::new(env!("CARGO_BIN_EXE_generate_human_body"))
        .args(["--sheet", "/nonexistent/human_body.json", "--out"])
        .arg(out.path())
        .arg("--models-out")
        .arg(out.path())
        .output()
        .expect("the generator runs");
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("/nonexistent/human_body.json: cannot read"),
        "{message}"
    );
}
