//! The joint-range file (`joints.toml`): every joint with its rotation axes and ranges.
//!
//! The URDF carries the hinge ranges as `<limit>`, but a URDF joint has room for one range only,
//! and rapier3d-urdf applies no limits to spherical joints. This file lists the three rotations of
//! each ball joint (order z, x, y, as the sheet's README prescribes for a revolute decomposition)
//! and, for completeness, the hinges, so that a scene can limit the joints in code.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::file_rules::{BrokenRule, ItemRules};
use crate::sheet::{Joint, Sheet};

/// Why a joint-range file could not be read or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JointSetError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's error, in words.
        message: String,
    },
    /// The TOML text does not describe a joint set.
    #[error(
        "{file}: not a joint-range file: {}",
        crate::muscle_set::one_line(source)
    )]
    Toml {
        /// The file (or a label for text).
        file: String,
        /// The parser's error, with the line.
        #[source]
        source: Box<toml::de::Error>,
    },
    /// The file's `format` is not [`JOINT_SET_FORMAT`].
    #[error("{file}: not a joint-range file: format is `{found}`, expected `{JOINT_SET_FORMAT}`")]
    Format {
        /// The file (or a label for text).
        file: String,
        /// The `format` found.
        found: String,
    },
    /// A value breaks a rule of the file (NaN, out of its physical range, a range whose
    /// bounds are swapped, a joint with the wrong number of rotations).
    #[error("{file}: {rule}")]
    Rule {
        /// The file (or a label for text).
        file: String,
        /// The rule broken.
        rule: Box<BrokenRule>,
    },
    /// The set cannot be written as TOML.
    #[error("cannot write the joint ranges as TOML: {source}")]
    Serialize {
        /// The serializer's error.
        #[source]
        source: toml::ser::Error,
    },
}

/// The value of the `format` key of a joint-range file.
pub const JOINT_SET_FORMAT: &str = "human_body joints 1";

/// All joints of the body, as written to `joints.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSet {
    /// [`JOINT_SET_FORMAT`].
    pub format: String,
    /// The URDF whose joints these are.
    pub urdf: String,
    /// The joints, in sheet order.
    #[serde(rename = "joint")]
    pub joints: Vec<JointRanges>,
}

/// One joint and its rotations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointRanges {
    /// The URDF joint name.
    pub name: String,
    /// `spherical` or `revolute` (the URDF joint type).
    #[serde(rename = "type")]
    pub joint_type: String,
    /// The parent link.
    pub parent: String,
    /// The child link.
    pub child: String,
    /// The joint centre in the parent frame (m).
    pub origin_in_parent_m: [f64; 3],
    /// The rotations: one for a hinge, three (z, x, y) for a ball joint.
    #[serde(rename = "rotation")]
    pub rotations: Vec<JointRotation>,
}

/// One rotation of a joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointRotation {
    /// The anatomical motion of a positive angle, as the sheet states it.
    pub motion: String,
    /// The axis in the parent frame.
    pub axis_in_parent: [f64; 3],
    /// The range (rad).
    pub range_rad: [f64; 2],
    /// Which field of the sheet the range comes from.
    pub range_source: String,
}

impl JointSet {
    /// The joints of `sheet`; `urdf` names the URDF file.
    pub fn from_sheet(sheet: &Sheet, urdf: &str) -> JointSet {
        let mut joints = Vec::new();
        for segment in &sheet.segments {
            let Some(parent) = &segment.parent else {
                continue;
            };
            let (name, joint_type, origin, rotations) = match &segment.joint {
                Joint::Free => continue,
                Joint::Spherical(ball) => (
                    &ball.name,
                    "spherical",
                    ball.origin_in_parent_m,
                    ball.rotations
                        .iter()
                        .map(|r| JointRotation {
                            motion: r.motion.clone(),
                            axis_in_parent: r.axis_in_parent,
                            range_rad: r.range_rad,
                            range_source: r.range_source.clone(),
                        })
                        .collect(),
                ),
                Joint::Revolute(hinge) => (
                    &hinge.name,
                    "revolute",
                    hinge.origin_in_parent_m,
                    vec![JointRotation {
                        motion: hinge.positive.clone(),
                        axis_in_parent: hinge.axis_in_parent,
                        range_rad: hinge.range_rad,
                        range_source: hinge.range_source.clone(),
                    }],
                ),
            };
            joints.push(JointRanges {
                name: name.clone(),
                joint_type: joint_type.to_string(),
                parent: parent.clone(),
                child: segment.name.clone(),
                origin_in_parent_m: origin,
                rotations,
            });
        }
        JointSet {
            format: JOINT_SET_FORMAT.to_string(),
            urdf: urdf.to_string(),
            joints,
        }
    }

    /// Reads and checks the joint-range file at `path` (see [`JointSet::from_toml_str`]).
    pub fn load(path: &Path) -> Result<JointSet, JointSetError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| JointSetError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, &file)
    }

    /// Parses joint-range TOML; `file` names the source in error messages.
    ///
    /// Besides the layout it checks the numbers: every joint centre and axis finite, centres
    /// within 10 m of the parent's origin, axes of unit length (to 1e-3), ranges `[lower,
    /// upper]` with `lower <= upper` within a full turn either way, a `spherical` joint with
    /// three rotations and a `revolute` one with one.
    pub fn from_toml_str(text: &str, file: &str) -> Result<JointSet, JointSetError> {
        let set: JointSet = toml::from_str(text).map_err(|e| JointSetError::Toml {
            file: file.to_string(),
            source: Box::new(e),
        })?;
        if set.format != JOINT_SET_FORMAT {
            return Err(JointSetError::Format {
                file: file.to_string(),
                found: set.format,
            });
        }
        set.check().map_err(|rule| JointSetError::Rule {
            file: file.to_string(),
            rule: Box::new(rule),
        })?;
        Ok(set)
    }

    /// Checks the numbers of every joint (see [`JointSet::from_toml_str`]).
    fn check(&self) -> Result<(), BrokenRule> {
        for joint in &self.joints {
            let rules = ItemRules::new(format!("joint {}", joint.name));
            let rotations = match joint.joint_type.as_str() {
                "spherical" => 3,
                "revolute" => 1,
                other => {
                    return Err(rules.broken(
                        "type",
                        format!("\"{other}\""),
                        "must be \"spherical\" or \"revolute\"",
                    ));
                }
            };
            if joint.rotations.len() != rotations {
                return Err(rules.broken(
                    "rotation",
                    format!("{} tables", joint.rotations.len()),
                    format!("a {} joint has {rotations}", joint.joint_type),
                ));
            }
            rules.offset("origin_in_parent_m", &joint.origin_in_parent_m)?;
            for (k, rotation) in joint.rotations.iter().enumerate() {
                let rules = ItemRules::new(format!("joint {}, rotation {}", joint.name, k + 1));
                for (i, &a) in rotation.axis_in_parent.iter().enumerate() {
                    rules.within(
                        &format!("axis_in_parent[{i}]"),
                        a,
                        [-1.0, 1.0],
                        "",
                        "a component of a unit axis",
                    )?;
                }
                let norm = rotation
                    .axis_in_parent
                    .iter()
                    .map(|a| a * a)
                    .sum::<f64>()
                    .sqrt();
                if (norm - 1.0).abs() > 1e-3 {
                    return Err(rules.broken(
                        "axis_in_parent",
                        format!("{:?} (length {norm})", rotation.axis_in_parent),
                        "must have unit length, to 1e-3",
                    ));
                }
                rules.angle_range("range_rad", rotation.range_rad)?;
            }
        }
        Ok(())
    }

    /// The TOML text of the set (without the header comment).
    pub fn to_toml_string(&self) -> Result<String, JointSetError> {
        toml::to_string(self).map_err(|source| JointSetError::Serialize { source })
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&JointRanges> {
        self.joints.iter().find(|j| j.name == name)
    }
}
