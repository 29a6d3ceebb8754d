//! Generating the committed files: the scene files `body.urdf`, `muscles.toml` and
//! `joints.toml`, and one parameter file per distinct muscle (`<muscle>.toml`), all from the same
//! (possibly scaled) sheet, a [`ScaledBody`].

use std::path::{Path, PathBuf};

use crate::joint_set::{JointSet, JointSetError};
use crate::model_file::parameter_file_text;
use crate::model_params::{ModelParamsError, distinct_muscles};
use crate::muscle_set::{MuscleSet, MuscleSetError};
use crate::params_sheet::ParamsSheet;
use crate::provenance::{BodySize, Provenance};
use crate::scale::{ScaleError, ScaleFactors, scale};
use crate::sheet::{Sheet, SheetError};
use crate::urdf::write_urdf;

/// The URDF file name.
pub const URDF_FILE: &str = "body.urdf";
/// The muscle-set file name.
pub const MUSCLES_FILE: &str = "muscles.toml";
/// The joint-range file name.
pub const JOINTS_FILE: &str = "joints.toml";

/// Why the files could not be generated.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// The body sheet or the parameter sheet is unreadable.
    #[error(transparent)]
    Sheet(#[from] SheetError),
    /// The requested size is invalid.
    #[error(transparent)]
    Scale(#[from] ScaleError),
    /// The muscle set cannot be built.
    #[error(transparent)]
    MuscleSet(#[from] MuscleSetError),
    /// The joint ranges cannot be written.
    #[error(transparent)]
    JointSet(#[from] JointSetError),
    /// The muscles cannot be paired into parameter files.
    #[error(transparent)]
    ModelParams(#[from] ModelParamsError),
    /// An output file cannot be written.
    #[error("{file}: cannot write: {source}")]
    Write {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
}

/// The text of the three generated files.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedFiles {
    /// `body.urdf`.
    pub body_urdf: String,
    /// `muscles.toml`.
    pub muscles_toml: String,
    /// `joints.toml`.
    pub joints_toml: String,
}

impl GeneratedFiles {
    /// File names and texts.
    pub fn files(&self) -> [(&'static str, &str); 3] {
        [
            (URDF_FILE, &self.body_urdf),
            (MUSCLES_FILE, &self.muscles_toml),
            (JOINTS_FILE, &self.joints_toml),
        ]
    }

    /// Writes the files into `dir`, creating it if needed.
    pub fn write_to(&self, dir: &Path) -> Result<(), GenerateError> {
        std::fs::create_dir_all(dir).map_err(|source| GenerateError::Write {
            file: dir.to_path_buf(),
            source,
        })?;
        for (name, text) in self.files() {
            let file = dir.join(name);
            std::fs::write(&file, text).map_err(|source| GenerateError::Write { file, source })?;
        }
        Ok(())
    }
}

fn toml_header(provenance: &Provenance, file: &str, extra: &[&str]) -> String {
    let mut header = String::new();
    for line in provenance.header_lines(file, false) {
        header.push_str(&format!("# {line}\n"));
    }
    for line in extra {
        header.push_str(&format!("# {line}\n").replace("# \n", "#\n"));
    }
    header.push('\n');
    header
}

/// The body the files are generated from: the sheet, scaled if asked, and the provenance the
/// file headers record. Scene files and parameter files made from one `ScaledBody` share its
/// scaled architecture (optimal fibre and tendon slack lengths, maximum isometric forces, path
/// lengths).
#[derive(Debug, Clone, PartialEq)]
pub struct ScaledBody {
    /// The sheet, scaled to the target size if one was given.
    pub sheet: Sheet,
    /// Where the files come from.
    pub provenance: Provenance,
}

impl ScaledBody {
    /// `sheet` scaled to `target` if given; `sheet_label` is how the headers name the sheet.
    pub fn new(
        sheet: &Sheet,
        sheet_label: &str,
        target: Option<BodySize>,
    ) -> Result<ScaledBody, GenerateError> {
        let sheet_size = BodySize {
            stature_m: sheet.conventions.stature_as_assembled_m,
            mass_kg: sheet.conventions.body_mass_kg,
        };
        let (body, scaling) = match target {
            None => (sheet.clone(), None),
            Some(size) => (
                scale(sheet, size.stature_m, size.mass_kg)?,
                Some((
                    size,
                    ScaleFactors::new(sheet, size.stature_m, size.mass_kg)?,
                )),
            ),
        };
        Ok(ScaledBody {
            sheet: body,
            provenance: Provenance {
                sheet_label: sheet_label.to_string(),
                sheet_version: sheet.version.clone(),
                sheet_size,
                scaling,
            },
        })
    }

    /// The scene files: `body.urdf`, `muscles.toml` and `joints.toml`.
    pub fn scene_files(&self) -> Result<GeneratedFiles, GenerateError> {
        let body = &self.sheet;
        let provenance = &self.provenance;
        let body_urdf = write_urdf(body, provenance);
        let muscles = MuscleSet::from_sheet(body, URDF_FILE)?;
        let muscles_toml = toml_header(
            provenance,
            MUSCLES_FILE,
            &[
                "",
                "Every point is in the frame of its link of body.urdf (m). A path is the polyline",
                "through its points in order. A conditional point is on the path only while its",
                "coordinate lies in range_rad (bounds included). A moving point (the quadriceps",
                "insertions) has x, y, z tabulated against its coordinate in its link frame:",
                "interpolate linearly, hold the end values beyond the table; position_m is its",
                "position at coordinate 0. Coordinates: see the [[coordinate]] tables. Wrap surfaces",
                "of the sources were dropped (dropped_wrap_objects). reference_pose_path_length_m is",
                "the path length with every joint angle 0.",
            ],
        ) + &muscles.to_toml_string()?;
        let joints = JointSet::from_sheet(body, URDF_FILE);
        let joints_toml = toml_header(
            provenance,
            JOINTS_FILE,
            &[
                "",
                "Joint axes and ranges (rad). A ball joint lists three rotations in the order z, x, y",
                "(the sheet's revolute decomposition); body.urdf models it as a spherical joint,",
                "which rapier3d-urdf does not limit, so apply these ranges in code. Hinges repeat",
                "their URDF axis and <limit>.",
            ],
        ) + &joints.to_toml_string()?;
        Ok(GeneratedFiles {
            body_urdf,
            muscles_toml,
            joints_toml,
        })
    }

    /// One parameter file per distinct muscle (left and right share one, named after the right
    /// muscle without `_r`), with the generic values of `params`; `params_label` is how the
    /// headers name the parameter sheet.
    pub fn model_files(
        &self,
        params: &ParamsSheet,
        params_label: &str,
    ) -> Result<ModelFiles, GenerateError> {
        let mut files = Vec::new();
        for muscle in distinct_muscles(&self.sheet)? {
            let name = format!("{}.toml", muscle.name);
            let header = self.provenance.model_header_lines(&name, params_label);
            let text = parameter_file_text(&muscle, params, &header);
            files.push((name, text));
        }
        Ok(ModelFiles { files })
    }
}

/// The text of the parameter files, one per distinct muscle.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelFiles {
    /// File names (`soleus.toml`) and texts, in sheet order.
    pub files: Vec<(String, String)>,
}

impl ModelFiles {
    /// Writes the files into `dir`, creating it if needed.
    pub fn write_to(&self, dir: &Path) -> Result<(), GenerateError> {
        std::fs::create_dir_all(dir).map_err(|source| GenerateError::Write {
            file: dir.to_path_buf(),
            source,
        })?;
        for (name, text) in &self.files {
            let file = dir.join(name);
            std::fs::write(&file, text).map_err(|source| GenerateError::Write { file, source })?;
        }
        Ok(())
    }
}

/// Generates the scene files from `sheet`, scaled to `target` if given; `sheet_label` is how
/// the headers name the sheet.
pub fn generate(
    sheet: &Sheet,
    sheet_label: &str,
    target: Option<BodySize>,
) -> Result<GeneratedFiles, GenerateError> {
    ScaledBody::new(sheet, sheet_label, target)?.scene_files()
}

/// Generates the parameter files from `sheet` and `params`, the body scaled to `target` if
/// given; the labels are how the headers name the two sheets.
pub fn generate_models(
    sheet: &Sheet,
    sheet_label: &str,
    params: &ParamsSheet,
    params_label: &str,
    target: Option<BodySize>,
) -> Result<ModelFiles, GenerateError> {
    ScaledBody::new(sheet, sheet_label, target)?.model_files(params, params_label)
}
