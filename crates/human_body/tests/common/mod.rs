//! Shared test support: the sheet's location, the committed scene files, and f64 frames.

#![allow(dead_code)]

use std::collections::HashMap;
use std::path::PathBuf;

/// How the committed files and the README name the sheet (relative to the workspace root).
pub const SHEET_LABEL: &str = "../shared/spec/human_body/human_body.json";

/// The shared data sheet; panics (fails the test) if `../shared` is missing.
pub fn sheet_file() -> PathBuf {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/spec/human_body/human_body.json");
    assert!(
        file.is_file(),
        "the data sheet {} is missing: these tests need ../shared beside the workspace",
        file.display()
    );
    file
}

/// How the committed parameter files name the parameter sheet (relative to the workspace root).
pub const PARAMS_LABEL: &str = "../shared/spec/human_body/human_muscle_params.json";

/// The shared muscle parameter sheet; panics (fails the test) if it is missing.
pub fn params_file() -> PathBuf {
    shared_spec_file("human_muscle_params.json")
}

/// The description of the parameter sheet; panics (fails the test) if it is missing.
pub fn params_md_file() -> PathBuf {
    shared_spec_file("human_muscle_params.md")
}

fn shared_spec_file(name: &str) -> PathBuf {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/spec/human_body")
        .join(name);
    assert!(
        file.is_file(),
        "{} is missing: these tests need ../shared beside the workspace",
        file.display()
    );
    file
}

/// The parameter sheet, read by the crate.
pub fn params() -> human_body::ParamsSheet {
    human_body::ParamsSheet::load(&params_file()).expect("the parameter sheet reads")
}

/// The committed parameter files' folder.
pub fn models_dir() -> PathBuf {
    workspace_root().join("models/human")
}

/// The names of the `.toml` files in `dir`, sorted.
pub fn toml_files_in(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| {
            entry
                .expect("a folder entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter(|name| name.ends_with(".toml"))
        .collect();
    names.sort();
    names
}

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The committed scene folder.
pub fn scene_dir() -> PathBuf {
    workspace_root().join("scenes/human")
}

/// The sheet, read by the crate.
pub fn sheet() -> human_body::Sheet {
    human_body::Sheet::load(&sheet_file()).expect("the sheet reads")
}

/// A rigid transform in f64: rotation matrix (rows) and translation.
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    pub rotation: [[f64; 3]; 3],
    pub translation: [f64; 3],
}

impl Frame {
    pub const IDENTITY: Frame = Frame {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0; 3],
    };

    /// The URDF `<origin xyz rpy>`: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Frame {
        let (sr, cr) = rpy[0].sin_cos();
        let (sp, cp) = rpy[1].sin_cos();
        let (sy, cy) = rpy[2].sin_cos();
        let rx = [[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]];
        let ry = [[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]];
        let rz = [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]];
        Frame {
            rotation: multiply(&multiply(&rz, &ry), &rx),
            translation: xyz,
        }
    }

    pub fn rotate(&self, v: [f64; 3]) -> [f64; 3] {
        let r = &self.rotation;
        [
            r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
            r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
            r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
        ]
    }

    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let r = self.rotate(p);
        [
            r[0] + self.translation[0],
            r[1] + self.translation[1],
            r[2] + self.translation[2],
        ]
    }

    /// `self ∘ other`.
    pub fn then(&self, other: &Frame) -> Frame {
        Frame {
            rotation: multiply(&self.rotation, &other.rotation),
            translation: self.apply(other.translation),
        }
    }
}

fn multiply(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

pub fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Forward kinematics of a parsed URDF at zero joint angles, in f64: every link's frame in the
/// root link's frame, composed from the joint `<origin>`s.
pub fn reference_pose_frames(robot: &urdf_rs::Robot) -> HashMap<String, Frame> {
    let mut frames = HashMap::new();
    let children: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    for link in &robot.links {
        if !children.contains(&link.name.as_str()) {
            frames.insert(link.name.clone(), Frame::IDENTITY);
        }
    }
    // Joints may come in any order: repeat until every child is placed.
    while frames.len() < robot.links.len() {
        let before = frames.len();
        for joint in &robot.joints {
            if frames.contains_key(&joint.child.link) {
                continue;
            }
            if let Some(parent) = frames.get(&joint.parent.link).copied() {
                let origin = Frame::from_xyz_rpy(*joint.origin.xyz, *joint.origin.rpy);
                frames.insert(joint.child.link.clone(), parent.then(&origin));
            }
        }
        assert!(frames.len() > before, "the URDF joints do not form a tree");
    }
    frames
}

pub fn read_scene_file(name: &str) -> String {
    let file = scene_dir().join(name);
    std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()))
}

pub fn committed_robot() -> urdf_rs::Robot {
    urdf_rs::read_from_string(&read_scene_file("body.urdf")).expect("body.urdf parses")
}
