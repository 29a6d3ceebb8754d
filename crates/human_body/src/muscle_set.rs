//! The muscle-set file (`muscles.toml`): the 70 lines of action in link frames, with their
//! architecture, written from and read back into [`MuscleSet`].

use std::path::Path;

use muscle::curves::{Beyond, interpolate};
use serde::{Deserialize, Serialize};

use crate::file_rules::{BrokenRule, ItemRules};
use crate::sheet::{PointKind, Sheet};

/// Why a muscle set could not be built or read.
#[derive(Debug, thiserror::Error)]
pub enum MuscleSetError {
    /// A point refers to a coordinate that maps to no joint of the body.
    #[error(
        "muscle {muscle}, point {point}: coordinate `{coordinate}` maps to no joint of the body"
    )]
    UnknownCoordinate {
        /// The muscle.
        muscle: String,
        /// The point's index in the muscle's path.
        point: usize,
        /// The coordinate name.
        coordinate: String,
    },
    /// The set cannot be written as TOML.
    #[error("cannot write the muscle set as TOML: {source}")]
    Serialize {
        /// The serializer's error.
        #[source]
        source: toml::ser::Error,
    },
    /// The file cannot be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A value breaks a rule of the file (NaN, out of its physical range, a table whose
    /// columns differ in length or whose coordinates decrease, a path of fewer than two
    /// points).
    #[error("{file}: {rule}")]
    Rule {
        /// The file (or a label for text).
        file: String,
        /// The rule broken.
        rule: Box<BrokenRule>,
    },
    /// The TOML text does not describe a muscle set.
    #[error("{file}: not a muscle set: {}", one_line(source))]
    Toml {
        /// The file (or a label for text).
        file: String,
        /// The parser's error, with the line.
        #[source]
        source: Box<toml::de::Error>,
    },
    /// The file's `format` is not [`MUSCLE_SET_FORMAT`].
    #[error("{file}: not a muscle set: format is `{found}`, expected `{MUSCLE_SET_FORMAT}`")]
    Format {
        /// The file (or a label for text).
        file: String,
        /// The `format` found.
        found: String,
    },
}

/// The TOML parser's message on one line (it quotes the offending line over several):
/// the lines trimmed and joined by spaces, without the gutter lines.
pub(crate) fn one_line(error: &toml::de::Error) -> String {
    error
        .to_string()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && *l != "|")
        .collect::<Vec<_>>()
        .join(" ")
}

/// The maximum contraction velocity the sheet's README gives for all sources (optimal fibre
/// lengths per second), used where the sheet's own field is `NaN`.
pub const DEFAULT_MAX_CONTRACTION_VELOCITY_LO_PER_S: f64 = 10.0;

/// The value of the `format` key of a muscle-set file.
pub const MUSCLE_SET_FORMAT: &str = "human_body muscle set 1";

/// All muscles of the body, as written to `muscles.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleSet {
    /// [`MUSCLE_SET_FORMAT`].
    pub format: String,
    /// The URDF whose link names the points use.
    pub urdf: String,
    /// Body mass the forces refer to (kg).
    pub body_mass_kg: f64,
    /// Stature the geometry refers to (m).
    pub stature_m: f64,
    /// The coordinates that switch conditional points and move moving points.
    #[serde(rename = "coordinate")]
    pub coordinates: Vec<CoordinateMapping>,
    /// The muscles, in sheet order.
    #[serde(rename = "muscle")]
    pub muscles: Vec<MuscleLine>,
}

/// A coordinate name of the sheet and the joint angle it is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoordinateMapping {
    /// The sheet's (gait2392) name, e.g. `knee_angle_r`.
    pub name: String,
    /// The URDF joint.
    pub joint: String,
    /// Which angle of the joint, in words.
    pub angle: String,
}

/// One muscle: architecture and path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleLine {
    /// Name with side suffix.
    pub name: String,
    /// Functional group.
    pub group: String,
    /// `r` or `l`.
    pub side: String,
    /// The OpenSim muscle class the parameters come from.
    pub source_type: String,
    /// Maximum isometric force (N).
    pub max_isometric_force_n: f64,
    /// Maximum isometric force before Mortensen's strength scaling (N; neck muscles only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_isometric_force_unscaled_n: Option<f64>,
    /// Optimal fibre length (m).
    pub optimal_fibre_length_m: f64,
    /// Tendon slack length (m).
    pub tendon_slack_length_m: f64,
    /// Pennation angle at optimal fibre length (rad).
    pub pennation_angle_at_optimal_rad: f64,
    /// Maximum contraction velocity (optimal fibre lengths per second).
    pub max_contraction_velocity_lo_per_s: f64,
    /// Where the maximum contraction velocity comes from when the sheet gives none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_contraction_velocity_note: Option<String>,
    /// Path length at the reference pose (every joint angle 0), from the sheet (m).
    pub reference_pose_path_length_m: f64,
    /// Wrap objects of the source that were dropped (the path ignores them).
    pub dropped_wrap_objects: Vec<String>,
    /// The path points, origin to insertion.
    #[serde(rename = "point")]
    pub points: Vec<MusclePoint>,
}

/// The largest maximum isometric force of a muscle line (N): the strongest human muscles
/// develop a few thousand newtons, so 1e6 N is no muscle.
pub const MAX_ISOMETRIC_FORCE_N: f64 = 1e6;

/// The largest fibre, tendon or path length of a muscle line (m): no human muscle–tendon unit
/// is longer than about 0.6 m, so 10 m is none.
pub const MAX_MUSCLE_LENGTH_M: f64 = 10.0;

/// The largest maximum contraction velocity (optimal fibre lengths per second): the fastest
/// muscles reach about 30, so 100 is none.
pub const MAX_CONTRACTION_VELOCITY_LO_PER_S: f64 = 100.0;

impl MuscleLine {
    /// Checks the numbers of the line: the force in (0, [`MAX_ISOMETRIC_FORCE_N`]], the fibre
    /// and path lengths in (0, [`MAX_MUSCLE_LENGTH_M`]], the tendon slack length in [0,
    /// [`MAX_MUSCLE_LENGTH_M`]], the pennation angle in [0, π/2), the maximum contraction
    /// velocity in (0, [`MAX_CONTRACTION_VELOCITY_LO_PER_S`]], and every point.
    fn check(&self) -> Result<(), BrokenRule> {
        let rules = ItemRules::new(format!("muscle {}", self.name));
        let force_why = "no muscle is that strong";
        rules.positive_up_to(
            "max_isometric_force_n",
            self.max_isometric_force_n,
            MAX_ISOMETRIC_FORCE_N,
            " N",
            force_why,
        )?;
        if let Some(unscaled) = self.max_isometric_force_unscaled_n {
            rules.positive_up_to(
                "max_isometric_force_unscaled_n",
                unscaled,
                MAX_ISOMETRIC_FORCE_N,
                " N",
                force_why,
            )?;
        }
        let length_why = "no muscle is that long";
        for (field, value) in [
            ("optimal_fibre_length_m", self.optimal_fibre_length_m),
            (
                "reference_pose_path_length_m",
                self.reference_pose_path_length_m,
            ),
        ] {
            rules.positive_up_to(field, value, MAX_MUSCLE_LENGTH_M, " m", length_why)?;
        }
        rules.within(
            "tendon_slack_length_m",
            self.tendon_slack_length_m,
            [0.0, MAX_MUSCLE_LENGTH_M],
            " m",
            length_why,
        )?;
        let pennation = self.pennation_angle_at_optimal_rad;
        if !(pennation.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&pennation)) {
            return Err(rules.broken(
                "pennation_angle_at_optimal_rad",
                muscle::error::readable_number(pennation),
                "must lie in [0, π/2) rad (a fibre at π/2 or more pulls across the line of action)",
            ));
        }
        rules.positive_up_to(
            "max_contraction_velocity_lo_per_s",
            self.max_contraction_velocity_lo_per_s,
            MAX_CONTRACTION_VELOCITY_LO_PER_S,
            " optimal lengths per second",
            "no muscle shortens that fast",
        )?;
        if self.points.len() < 2 {
            return Err(rules.broken(
                "point",
                format!("{} tables", self.points.len()),
                "a path needs at least 2 points",
            ));
        }
        for (k, point) in self.points.iter().enumerate() {
            point.check(&ItemRules::new(format!(
                "muscle {}, point {}",
                self.name,
                k + 1
            )))?;
        }
        Ok(())
    }
}

/// A path point in its link frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "snake_case")]
pub enum MusclePoint {
    /// Always on the path.
    Fixed {
        /// The link.
        link: String,
        /// Position in the link frame (m).
        position_m: [f64; 3],
    },
    /// On the path only while the coordinate lies in `range_rad` (bounds included).
    Conditional {
        /// The link.
        link: String,
        /// Position in the link frame (m).
        position_m: [f64; 3],
        /// The coordinate (see [`MuscleSet::coordinates`]).
        coordinate: String,
        /// Its joint.
        joint: String,
        /// The active range (rad).
        range_rad: [f64; 2],
    },
    /// Moves in its link frame with the coordinate: each component is interpolated linearly in
    /// its table and held constant beyond the table's ends.
    Moving {
        /// The link.
        link: String,
        /// Position in the link frame at coordinate 0 (m).
        position_m: [f64; 3],
        /// The coordinate (see [`MuscleSet::coordinates`]).
        coordinate: String,
        /// Its joint.
        joint: String,
        /// The x component against the coordinate.
        x: PointTable,
        /// The y component against the coordinate.
        y: PointTable,
        /// The z component against the coordinate.
        z: PointTable,
    },
}

impl MusclePoint {
    /// The link the point is fixed to.
    pub fn link(&self) -> &str {
        match self {
            MusclePoint::Fixed { link, .. }
            | MusclePoint::Conditional { link, .. }
            | MusclePoint::Moving { link, .. } => link,
        }
    }

    /// Whether the point is on the path when its coordinate (if any) has `coordinate_rad`.
    pub fn is_active(&self, coordinate_rad: f64) -> bool {
        match self {
            MusclePoint::Conditional { range_rad, .. } => {
                range_rad[0] <= coordinate_rad && coordinate_rad <= range_rad[1]
            }
            _ => true,
        }
    }

    /// The position in the link frame when its coordinate (if any) has `coordinate_rad` (m).
    pub fn position_at(&self, coordinate_rad: f64) -> [f64; 3] {
        match self {
            MusclePoint::Fixed { position_m, .. } | MusclePoint::Conditional { position_m, .. } => {
                *position_m
            }
            MusclePoint::Moving { x, y, z, .. } => [
                x.evaluate(coordinate_rad),
                y.evaluate(coordinate_rad),
                z.evaluate(coordinate_rad),
            ],
        }
    }

    /// Checks the point's numbers: positions within 10 m of the link's origin, the active
    /// range in order, the tables well formed.
    fn check(&self, rules: &ItemRules) -> Result<(), BrokenRule> {
        match self {
            MusclePoint::Fixed { position_m, .. } => rules.offset("position_m", position_m),
            MusclePoint::Conditional {
                position_m,
                range_rad,
                ..
            } => {
                rules.offset("position_m", position_m)?;
                rules.angle_range("range_rad", *range_rad)
            }
            MusclePoint::Moving {
                position_m,
                x,
                y,
                z,
                ..
            } => {
                rules.offset("position_m", position_m)?;
                for (name, table) in [("x", x), ("y", y), ("z", z)] {
                    table.check(rules, name)?;
                }
                Ok(())
            }
        }
    }

    /// The coordinate the point depends on, if any.
    pub fn coordinate(&self) -> Option<&str> {
        match self {
            MusclePoint::Fixed { .. } => None,
            MusclePoint::Conditional { coordinate, .. }
            | MusclePoint::Moving { coordinate, .. } => Some(coordinate),
        }
    }
}

/// One position component tabulated against a coordinate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointTable {
    /// The source's spline type; linear interpolation of the knots is adequate (sheet README §4).
    pub source_spline: String,
    /// Coordinate values (rad), non-decreasing.
    pub coordinate_rad: Vec<f64>,
    /// The component (m) at each coordinate value.
    pub position_m: Vec<f64>,
}

impl PointTable {
    /// Checks the table `name` (`x`, `y` or `z`) of a moving point: at least one row, columns
    /// of the same length, coordinates finite, within a full turn and never decreasing,
    /// positions within 10 m of the link's origin.
    fn check(&self, rules: &ItemRules, name: &str) -> Result<(), BrokenRule> {
        let (n, m) = (self.coordinate_rad.len(), self.position_m.len());
        if n == 0 {
            return Err(rules.broken(
                &format!("{name}.coordinate_rad"),
                "0 elements",
                "a table needs at least one row",
            ));
        }
        if m != n {
            return Err(rules.broken(
                &format!("{name}.position_m"),
                format!("{m} elements"),
                format!("must have as many as `{name}.coordinate_rad` ({n})"),
            ));
        }
        for (i, &c) in self.coordinate_rad.iter().enumerate() {
            rules.within(
                &format!("{name}.coordinate_rad[{i}]"),
                c,
                [
                    -crate::file_rules::MAX_ANGLE_RAD,
                    crate::file_rules::MAX_ANGLE_RAD,
                ],
                " rad",
                "a joint angle beyond a full turn is no joint",
            )?;
            if i > 0 && c < self.coordinate_rad[i - 1] {
                return Err(rules.broken(
                    &format!("{name}.coordinate_rad[{i}]"),
                    muscle::error::readable_number(c),
                    format!(
                        "must not be below the coordinate before it, {} (coordinates never \
                         decrease)",
                        muscle::error::readable_number(self.coordinate_rad[i - 1])
                    ),
                ));
            }
        }
        rules.offset(&format!("{name}.position_m"), &self.position_m)
    }

    /// The component at `coordinate_rad`, interpolated linearly, constant beyond the ends
    /// ([`muscle::curves::interpolate`] with [`Beyond::Hold`]).
    pub fn evaluate(&self, coordinate_rad: f64) -> f64 {
        interpolate(
            &self.coordinate_rad,
            &self.position_m,
            coordinate_rad,
            Beyond::Hold,
        )
        .0
    }
}

/// The joint and angle a sheet coordinate name denotes: `hip_flexion_<side>` is the first (z,
/// flexion) angle of the `hip_<side>` ball joint in the z-x-y decomposition, `knee_angle_<side>`
/// the angle of the `knee_<side>` hinge, both with the sheet's signs.
fn coordinate_joint(coordinate: &str) -> Option<(String, &'static str)> {
    if let Some(side) = coordinate.strip_prefix("hip_flexion_") {
        Some((
            format!("hip_{side}"),
            "flexion (+): the first, z, rotation of the ball joint in z-x-y order",
        ))
    } else if let Some(side) = coordinate.strip_prefix("knee_angle_") {
        Some((
            format!("knee_{side}"),
            "hinge angle about +z, flexion negative",
        ))
    } else {
        None
    }
}

impl MuscleSet {
    /// The muscle set of `sheet`; `urdf` names the URDF file the link names refer to.
    pub fn from_sheet(sheet: &Sheet, urdf: &str) -> Result<MuscleSet, MuscleSetError> {
        let joint_names: Vec<&str> = sheet
            .segments
            .iter()
            .filter_map(|s| s.joint.name())
            .collect();
        let mut coordinates: Vec<CoordinateMapping> = Vec::new();
        let mut map = |muscle: &str, point: usize, coordinate: &str| {
            let found = coordinate_joint(coordinate)
                .filter(|(joint, _)| joint_names.contains(&joint.as_str()));
            let Some((joint, angle)) = found else {
                return Err(MuscleSetError::UnknownCoordinate {
                    muscle: muscle.to_string(),
                    point,
                    coordinate: coordinate.to_string(),
                });
            };
            if !coordinates.iter().any(|c| c.name == coordinate) {
                coordinates.push(CoordinateMapping {
                    name: coordinate.to_string(),
                    joint: joint.clone(),
                    angle: angle.to_string(),
                });
            }
            Ok(joint)
        };
        let mut muscles = Vec::new();
        for muscle in &sheet.muscles {
            let mut points = Vec::new();
            for (index, point) in muscle.points.iter().enumerate() {
                let link = point.segment.clone();
                let position_m = point.position_m;
                points.push(match &point.kind {
                    PointKind::Fixed => MusclePoint::Fixed { link, position_m },
                    PointKind::Conditional {
                        coordinate,
                        range_rad,
                    } => MusclePoint::Conditional {
                        link,
                        position_m,
                        joint: map(&muscle.name, index, coordinate)?,
                        coordinate: coordinate.clone(),
                        range_rad: *range_rad,
                    },
                    PointKind::Moving(moving) => {
                        let [x, y, z] = moving.tables.clone().map(|t| PointTable {
                            source_spline: t.spline_type,
                            coordinate_rad: t.coordinate_rad,
                            position_m: t.position_m,
                        });
                        MusclePoint::Moving {
                            link,
                            position_m,
                            joint: map(&muscle.name, index, &moving.coordinate)?,
                            coordinate: moving.coordinate.clone(),
                            x,
                            y,
                            z,
                        }
                    }
                });
            }
            muscles.push(MuscleLine {
                name: muscle.name.clone(),
                group: muscle.group.clone(),
                side: muscle.side.clone(),
                source_type: muscle.source_type.clone(),
                max_isometric_force_n: muscle.max_isometric_force_n,
                max_isometric_force_unscaled_n: muscle.max_isometric_force_unscaled_n,
                optimal_fibre_length_m: muscle.optimal_fibre_length_m,
                tendon_slack_length_m: muscle.tendon_slack_length_m,
                pennation_angle_at_optimal_rad: muscle.pennation_angle_at_optimal_rad,
                max_contraction_velocity_lo_per_s: muscle
                    .max_contraction_velocity_lo_per_s
                    .unwrap_or(DEFAULT_MAX_CONTRACTION_VELOCITY_LO_PER_S),
                max_contraction_velocity_note: muscle
                    .max_contraction_velocity_lo_per_s
                    .is_none()
                    .then(|| {
                        String::from(
                            "NaN in the sheet; 10 from the sheet's README section 4 \
                             (all sources use 10 optimal lengths per second)",
                        )
                    }),
                reference_pose_path_length_m: muscle.reference_pose_path_length_m,
                dropped_wrap_objects: muscle.dropped_wrap_objects.clone(),
                points,
            });
        }
        Ok(MuscleSet {
            format: MUSCLE_SET_FORMAT.to_string(),
            urdf: urdf.to_string(),
            body_mass_kg: sheet.conventions.body_mass_kg,
            stature_m: sheet.conventions.stature_as_assembled_m,
            coordinates,
            muscles,
        })
    }

    /// Reads and checks the muscle-set file at `path` (see [`MuscleSet::from_toml_str`]).
    pub fn load(path: &Path) -> Result<MuscleSet, MuscleSetError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| MuscleSetError::Io {
            file: file.clone(),
            source,
        })?;
        Self::from_toml_str(&text, &file)
    }

    /// Parses muscle-set TOML; `file` names the source in error messages.
    ///
    /// Besides the layout it checks the numbers (see [`MuscleLine`] for the bounds): every one
    /// finite and within a generous physical range, at least two points per path, ranges
    /// `[lower, upper]` in order, and moving-point tables of at least one row whose columns
    /// have the same length and whose coordinates never decrease.
    pub fn from_toml_str(text: &str, file: &str) -> Result<MuscleSet, MuscleSetError> {
        let set: MuscleSet = toml::from_str(text).map_err(|e| MuscleSetError::Toml {
            file: file.to_string(),
            source: Box::new(e),
        })?;
        if set.format != MUSCLE_SET_FORMAT {
            return Err(MuscleSetError::Format {
                file: file.to_string(),
                found: set.format,
            });
        }
        set.check().map_err(|rule| MuscleSetError::Rule {
            file: file.to_string(),
            rule: Box::new(rule),
        })?;
        Ok(set)
    }

    /// Checks the numbers of the set (see [`MuscleSet::from_toml_str`]).
    fn check(&self) -> Result<(), BrokenRule> {
        let top = ItemRules::new("top level");
        // The heaviest and tallest people on record are below 650 kg and 2.8 m.
        top.positive_up_to(
            "body_mass_kg",
            self.body_mass_kg,
            1000.0,
            " kg",
            "no human body",
        )?;
        top.positive_up_to("stature_m", self.stature_m, 5.0, " m", "no human body")?;
        for muscle in &self.muscles {
            muscle.check()?;
        }
        Ok(())
    }

    /// The TOML text of the set (without the header comment).
    pub fn to_toml_string(&self) -> Result<String, MuscleSetError> {
        toml::to_string(self).map_err(|source| MuscleSetError::Serialize { source })
    }

    /// The muscle called `name`.
    pub fn muscle(&self, name: &str) -> Option<&MuscleLine> {
        self.muscles.iter().find(|m| m.name == name)
    }
}
