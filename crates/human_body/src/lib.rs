//! The 14-segment, 70-muscle human body of the shared data sheet
//! (`../shared/spec/human_body/human_body.json`), and the generator of its scene files.
//!
//! * [`sheet`]: the typed sheet ([`Sheet::load`]); errors name the file and the JSON path.
//! * [`scale()`]: another stature and body mass, by the sheet's scaling rules.
//! * [`urdf`]: the URDF of the segments (links with full inertia tensors and contact shapes,
//!   spherical and revolute joints, the pelvis as free root).
//! * [`muscle_set`]: the 70 lines of action in link frames with their architecture
//!   (`muscles.toml`), readable back as a [`MuscleSet`].
//! * [`joint_set`]: the joint axes and ranges, including the three ranges of each ball joint
//!   (`joints.toml`).
//! * [`generate()`]: all three files; the `generate_human_body` binary writes them to a folder.
//! * [`params_sheet`]: the typed muscle parameter sheet (`human_muscle_params.json`,
//!   [`ParamsSheet::load`]): the generic human sets of EHTM, VEXAT and MAT_156.
//! * [`model_params`] and [`model_file`]: one parameter file per distinct muscle (left and
//!   right share it), with `[mat156]`, `[ehtm]` and `[vexat]` tables for the `muscle` crate
//!   ([`generate_models`], [`ScaledBody::model_files`]).
//!
//! Frames follow the sheet: y up, x forward, z to the subject's right.
//!
//! ```
//! use std::path::Path;
//!
//! use human_body::{MuscleSet, ParamsSheet, Sheet, generate, generate_models, scale};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let file = Path::new(env!("CARGO_MANIFEST_DIR"))
//!     .join("../../../shared/spec/human_body/human_body.json");
//! let sheet = Sheet::load(&file)?;
//! assert_eq!(sheet.segments.len(), 14);
//! assert_eq!(sheet.muscles.len(), 70);
//!
//! // A 1.80 m, 80 kg body.
//! let taller = scale(&sheet, 1.80, 80.0)?;
//! assert!(taller.segment("thigh_r").unwrap().length_m > sheet.segment("thigh_r").unwrap().length_m);
//!
//! let files = generate(&sheet, "human_body.json", None)?;
//! let muscles = MuscleSet::from_toml_str(&files.muscles_toml, "muscles.toml")?;
//! assert_eq!(muscles.muscles.len(), 70);
//! assert!(files.body_urdf.contains("<joint name=\"knee_r\" type=\"revolute\">"));
//!
//! // One parameter file per distinct muscle: 35 (left and right share theirs).
//! let params = ParamsSheet::load(&file.with_file_name("human_muscle_params.json"))?;
//! let models = generate_models(&sheet, "human_body.json", &params, "params.json", None)?;
//! assert_eq!(models.files.len(), 35);
//! assert_eq!(models.files[15].0, "soleus.toml");
//! # Ok(())
//! # }
//! ```

pub mod file_rules;
pub mod generate;
pub mod joint_set;
pub mod model_file;
pub mod model_params;
pub mod muscle_set;
pub mod params_sheet;
pub mod provenance;
pub mod scale;
pub mod sheet;
pub mod urdf;

pub use generate::{
    GenerateError, GeneratedFiles, ModelFiles, ScaledBody, generate, generate_models,
};
pub use joint_set::JointSet;
pub use model_params::{HumanMuscle, ModelParamsError};
pub use muscle_set::{MusclePoint, MuscleSet};
pub use params_sheet::ParamsSheet;
pub use provenance::{BodySize, Provenance};
pub use scale::{ScaleError, ScaleFactors, scale};
pub use sheet::{Sheet, SheetError};
