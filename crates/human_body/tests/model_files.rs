//! The parameter files of `models/human`: the library writes the committed text, scaling the
//! body scales the files' architecture by the sheet's rules, and a bad parameter sheet stops the
//! generator before it writes anything.

mod common;

use std::process::Command;

use common::{PARAMS_LABEL, SHEET_LABEL, models_dir, params, params_file, sheet, workspace_root};
use human_body::{BodySize, ScaledBody, generate_models};
use muscle::ehtm::EhtmParams;
use muscle::mat156::Mat156Params;
use muscle::params::ParameterFile;
use muscle::vexat::VexatParams;

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-9 * b.abs().max(1e-3),
        "{what}: {a} != {b}"
    );
}

#[test]
fn the_library_generates_the_committed_parameter_files() {
    let files =
        generate_models(&sheet(), SHEET_LABEL, &params(), PARAMS_LABEL, None).expect("generates");
    assert_eq!(files.files.len(), 35);
    for (name, text) in &files.files {
        let committed = std::fs::read_to_string(models_dir().join(name))
            .unwrap_or_else(|e| panic!("models/human/{name}: {e}"));
        assert!(*text == committed, "models/human/{name} differs");
    }
    // One file per right-side muscle, named without `_r`, in sheet order.
    let names: Vec<&str> = files.files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names[0], "semimem.toml");
    assert!(names.contains(&"soleus.toml"));
    assert!(names.contains(&"levator_scap.toml"));
    assert!(
        !names
            .iter()
            .any(|n| n.ends_with("_r.toml") || n.ends_with("_l.toml"))
    );
}

#[test]
fn scene_and_parameter_files_of_one_scaled_body_agree() {
    // 1.8821 m = 1.1 x 1.711 m and 88 kg = 8/7 x 77 kg: lengths x 1.1, forces x (8/7)^(2/3)
    // = 1.0931035 (see tests/scaling.rs).
    let body = ScaledBody::new(
        &sheet(),
        SHEET_LABEL,
        Some(BodySize {
            stature_m: 1.8821,
            mass_kg: 88.0,
        }),
    )
    .expect("scales");
    let scene = body.scene_files().expect("scene files");
    let models = body
        .model_files(&params(), PARAMS_LABEL)
        .expect("model files");
    let muscles =
        human_body::MuscleSet::from_toml_str(&scene.muscles_toml, "muscles.toml").expect("reads");
    let soleus_line = muscles.muscle("soleus_r").unwrap();
    let (_, text) = models
        .files
        .iter()
        .find(|(n, _)| n == "soleus.toml")
        .expect("soleus.toml");
    let dir = tempfile::tempdir().expect("temporary folder");
    let path = dir.path().join("soleus.toml");
    std::fs::write(&path, text).unwrap();
    let file = ParameterFile::load(&path).expect("parses");
    let ehtm = EhtmParams::from_file(&file).expect("ehtm");
    let mat156 = Mat156Params::from_file(&file).expect("mat156");
    let cos = 0.43633f64.cos();
    let force = 3549.0 * 1.0931035330127936;
    close(soleus_line.max_isometric_force_n, force, "scene Fmax");
    close(
        ehtm.maximum_isometric_force_along_tendon_n,
        force * cos,
        "EHTM Fmax",
    );
    close(
        ehtm.tendon_transition_force_n,
        0.4 * force * cos,
        "EHTM dFSEE0",
    );
    close(
        ehtm.optimal_fibre_length_along_tendon_m,
        0.055 * cos,
        "EHTM lCEopt",
    );
    close(ehtm.tendon_slack_length_m, 0.275, "EHTM lSEE0");
    close(ehtm.initial_path_length_m, 0.32054, "0.2914 x 1.1");
    close(
        ehtm.initial_path_length_m,
        soleus_line.reference_pose_path_length_m,
        "same path length as muscles.toml",
    );
    close(mat156.peak_isometric_force_n, force * cos, "MAT_156 PIS");
    close(mat156.rigid_tendon_length_m, 0.275, "MAT_156 l_ts");
    // A uniform length scaling leaves the stretch at the reference pose unchanged.
    close(
        (mat156.initial_path_length_m - mat156.rigid_tendon_length_m)
            / mat156.optimal_length_along_tendon_m,
        (0.2914 - 0.25) / (0.05 * cos),
        "lambda",
    );
    assert!(
        text.contains("--stature-m 1.8821 --mass-kg 88"),
        "{}",
        &text[..500]
    );
    assert!(text.contains("Scaling: to stature 1.8821 m and body mass 88 kg"));
}

#[test]
fn the_binary_scales_the_parameter_files() {
    params_file();
    let out = tempfile::tempdir().expect("temporary folder");
    // models/human and models/vexat side by side, as the curve file is named relative to the
    // parameter file.
    let models = out.path().join("models/human");
    let curves = out.path().join("models/vexat");
    std::fs::create_dir_all(&curves).unwrap();
    std::fs::copy(
        workspace_root().join("models/vexat/curves_human.toml"),
        curves.join("curves_human.toml"),
    )
    .unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_generate_human_body"))
        .current_dir(workspace_root())
        .args(["--sheet", SHEET_LABEL, "--params", PARAMS_LABEL])
        .args(["--stature-m", "1.8821", "--out"])
        .arg(out.path().join("scenes"))
        .arg("--models-out")
        .arg(&models)
        .status()
        .expect("the generator runs");
    assert!(status.success());
    let vexat = VexatParams::load(models.join("soleus.toml")).expect("the scaled file loads");
    // Stature only: forces stay, lengths x 1.1.
    close(vexat.max_isometric_force_n, 3549.0, "fceOptIso");
    close(vexat.optimal_fibre_length_m, 0.055, "lceOpt 0.05 x 1.1");
    close(vexat.tendon_slack_length_m, 0.275, "ltSlk 0.25 x 1.1");
    close(vexat.initial_path_length_m, 0.32054, "path 0.2914 x 1.1");
    close(
        vexat.optimal_pennation_angle_deg,
        24.999867474943212,
        "alpha unchanged",
    );
}

#[test]
fn a_bad_parameter_sheet_stops_the_binary_before_it_writes() {
    let out = tempfile::tempdir().expect("temporary folder");
    let output = Command::new(env!("CARGO_BIN_EXE_generate_human_body"))
        .current_dir(workspace_root())
        .args([
            "--sheet",
            SHEET_LABEL,
            "--params",
            "/nonexistent/params.json",
        ])
        .arg("--out")
        .arg(out.path().join("scenes"))
        .arg("--models-out")
        .arg(out.path().join("models"))
        .output()
        .expect("the generator runs");
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("/nonexistent/params.json: cannot read"),
        "{message}"
    );
    assert!(!out.path().join("scenes").exists());
    assert!(!out.path().join("models").exists());
}
