//! The typed data sheet: the parts of `human_body.json` the generator needs.
//!
//! Reading goes in two stages. The file is parsed once into loosely typed JSON values (keeping
//! the order of the `segments` object), then every part is deserialized into its typed form
//! with the JSON path of that part, so that a missing or malformed field is reported as
//! "file: segments.thigh_r.joint: missing field `origin_in_parent_m`". Fields the generator does
//! not use (notes, sources, scenarios) are ignored.

use std::fmt;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

use muscle::curves::{Beyond, interpolate};
use serde::de::{DeserializeOwned, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};
use serde_json::Value;

/// Why a data sheet (`human_body.json` or `human_muscle_params.json`) could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SheetError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The file is not JSON.
    #[error("{file}: not valid JSON: {source}")]
    Json {
        /// The file.
        file: PathBuf,
        /// The parser's error (with line and column).
        source: serde_json::Error,
    },
    /// A part of the file that does not have the shape the generator reads.
    #[error(
        "{file}: {path}: {}{source}",
        expected.map_or_else(String::new, |e| format!("expected {e}: "))
    )]
    Shape {
        /// The file.
        file: PathBuf,
        /// The JSON path of the part.
        path: String,
        /// What the part should be, where the deserializer's message does not say it well.
        expected: Option<&'static str>,
        /// The deserializer's error.
        #[source]
        source: serde_json::Error,
    },
    /// A field is missing, has the wrong type, or holds a value the generator cannot use.
    #[error("{file}: {path}: {message}")]
    Field {
        /// The file.
        file: PathBuf,
        /// The JSON path of the part that is wrong, e.g. `segments.thigh_r.joint.range_rad`
        /// or `VEXAT.generic_set.tauAct_s.value`.
        path: String,
        /// What is wrong with it.
        message: String,
    },
}

/// The data sheet: conventions, the 14 segments in file order, and the muscles in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Sheet {
    /// The sheet's title.
    pub title: String,
    /// The sheet's version string.
    pub version: String,
    /// Body mass and stature the numbers refer to.
    pub conventions: Conventions,
    /// The segments, in the order of the file (parents before children).
    pub segments: Vec<Segment>,
    /// The muscles (both sides), in the order of the file.
    pub muscles: Vec<Muscle>,
}

/// The body the sheet's numbers describe.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Conventions {
    /// Total body mass (kg).
    pub body_mass_kg: f64,
    /// Stature of the assembled body (m).
    pub stature_as_assembled_m: f64,
}

/// One rigid segment (one URDF link).
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// The segment's name (the key in `segments`), used as the link name.
    pub name: String,
    /// Mass (kg).
    pub mass_kg: f64,
    /// Centre of mass in the segment frame (m).
    pub com_m: [f64; 3],
    /// Inertia tensor about the centre of mass, in the segment frame (kg m²).
    pub inertia_about_com_kg_m2: Inertia,
    /// Segment length (m).
    pub length_m: f64,
    /// The parent segment; `None` for the root (the pelvis).
    pub parent: Option<String>,
    /// The joint to the parent.
    pub joint: Joint,
    /// The contact shape.
    pub collision_shape: CollisionShape,
}

/// A symmetric inertia tensor (kg m²).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct Inertia {
    /// Moment about x.
    pub ixx: f64,
    /// Moment about y.
    pub iyy: f64,
    /// Moment about z.
    pub izz: f64,
    /// Product of inertia xy.
    pub ixy: f64,
    /// Product of inertia xz.
    pub ixz: f64,
    /// Product of inertia yz.
    pub iyz: f64,
}

/// The joint between a segment and its parent.
#[derive(Debug, Clone, PartialEq)]
pub enum Joint {
    /// The root: six free degrees of freedom (no URDF joint).
    Free,
    /// A ball joint, described as three rotations with their ranges.
    Spherical(BallJoint),
    /// A hinge about one axis.
    Revolute(HingeJoint),
}

impl Joint {
    /// The joint name (`None` for the free root).
    pub fn name(&self) -> Option<&str> {
        match self {
            Joint::Free => None,
            Joint::Spherical(ball) => Some(&ball.name),
            Joint::Revolute(hinge) => Some(&hinge.name),
        }
    }

    /// The joint centre in the parent segment's frame (`None` for the free root).
    pub fn origin_in_parent_m(&self) -> Option<[f64; 3]> {
        match self {
            Joint::Free => None,
            Joint::Spherical(ball) => Some(ball.origin_in_parent_m),
            Joint::Revolute(hinge) => Some(hinge.origin_in_parent_m),
        }
    }
}

/// A ball joint. The sheet gives three rotation axes with their ranges; the rotations are listed
/// in the order the sheet's README prescribes for a revolute decomposition: about z
/// (flexion/extension) first, then x (adduction or lateral bending), then y (axial rotation).
#[derive(Debug, Clone, PartialEq)]
pub struct BallJoint {
    /// The joint name.
    pub name: String,
    /// The joint centre in the parent frame (m).
    pub origin_in_parent_m: [f64; 3],
    /// The three rotations, in the order z, x, y.
    pub rotations: [BallRotation; 3],
}

/// One of the three rotations of a ball joint.
#[derive(Debug, Clone, PartialEq)]
pub struct BallRotation {
    /// The sheet's label of the rotation, with its sign convention, e.g. `flexion(+)` or
    /// `extension(+)/flexion(-)`.
    pub motion: String,
    /// The rotation axis in the parent frame (the left side's axes are mirrored in the sheet).
    pub axis_in_parent: [f64; 3],
    /// The range (rad), lower and upper.
    pub range_rad: [f64; 2],
    /// Which field of the sheet the range was taken from.
    pub range_source: String,
}

/// A hinge joint.
#[derive(Debug, Clone, PartialEq)]
pub struct HingeJoint {
    /// The joint name.
    pub name: String,
    /// The joint centre in the parent frame (m).
    pub origin_in_parent_m: [f64; 3],
    /// The hinge axis in the parent frame (as given; the oblique axes are unit length to 6 digits).
    pub axis_in_parent: [f64; 3],
    /// The anatomical motion of a positive angle, as the sheet states it.
    pub positive: String,
    /// The range (rad), lower and upper.
    pub range_rad: [f64; 2],
    /// Which field of the sheet the range was taken from.
    pub range_source: String,
}

/// A contact shape in the segment frame.
#[derive(Debug, Clone, PartialEq)]
pub enum CollisionShape {
    /// A box.
    Box {
        /// Half extents along x, y, z (m).
        half_extents_m: [f64; 3],
        /// The box centre (m).
        center_m: [f64; 3],
    },
    /// A sphere (the sheet's `ellipsoid_or_sphere`, read as its sphere).
    Sphere {
        /// Radius (m).
        radius_m: f64,
        /// The sphere centre (m).
        center_m: [f64; 3],
    },
    /// A capsule: a segment swept by a sphere.
    Capsule {
        /// Radius (m).
        radius_m: f64,
        /// Where its axis segment lies.
        axis: CapsuleAxis,
    },
}

/// Where a capsule's axis segment lies.
#[derive(Debug, Clone, PartialEq)]
pub enum CapsuleAxis {
    /// Parallel to the segment's y axis, centred at `center_m` (sheet: `axis = "y"`).
    AlongY {
        /// Half length of the axis segment (m).
        half_height_m: f64,
        /// The capsule centre (m).
        center_m: [f64; 3],
    },
    /// From the segment origin to the origin of its only child joint (sheet: "origin to knee").
    ToChildJoint,
    /// From the segment origin along the direction of the centre of mass, for `length_m`
    /// (sheet: "from origin towards wrist"; the wrist point is not in the sheet, the COM lies on
    /// the elbow–wrist line).
    TowardsCentreOfMass {
        /// Length of the axis segment (m).
        length_m: f64,
    },
}

/// One muscle (one line of action).
#[derive(Debug, Clone, PartialEq)]
pub struct Muscle {
    /// Name with side suffix, e.g. `semimem_r`.
    pub name: String,
    /// Functional group, e.g. `hamstring`.
    pub group: String,
    /// `r` or `l`.
    pub side: String,
    /// The OpenSim muscle class of the source.
    pub source_type: String,
    /// Maximum isometric force (N).
    pub max_isometric_force_n: f64,
    /// Maximum isometric force before Mortensen's strength scaling (N; neck muscles only).
    pub max_isometric_force_unscaled_n: Option<f64>,
    /// Optimal fibre length (m).
    pub optimal_fibre_length_m: f64,
    /// Tendon slack length (m).
    pub tendon_slack_length_m: f64,
    /// Pennation angle at optimal fibre length (rad).
    pub pennation_angle_at_optimal_rad: f64,
    /// Maximum contraction velocity (optimal fibre lengths per second); `None` where the sheet
    /// has `NaN` (the 18 neck muscles; its README states 10 for all sources).
    pub max_contraction_velocity_lo_per_s: Option<f64>,
    /// Path points, origin to insertion.
    pub points: Vec<PathPoint>,
    /// Wrap objects of the source model that were dropped.
    pub dropped_wrap_objects: Vec<String>,
    /// Path length with every joint at zero (m).
    pub reference_pose_path_length_m: f64,
    /// Reference path length over optimal fibre length plus tendon slack length.
    pub ratio_path_to_lo_plus_lts: f64,
}

/// A path point of a muscle.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoint {
    /// The segment the point is fixed to.
    pub segment: String,
    /// Its position in the segment frame (m); for a moving point, the position at coordinate 0.
    pub position_m: [f64; 3],
    /// Fixed, conditional or moving.
    pub kind: PointKind,
}

/// How a path point takes part in the path.
#[derive(Debug, Clone, PartialEq)]
pub enum PointKind {
    /// Always part of the path.
    Fixed,
    /// Part of the path only while `coordinate` is inside `range_rad` (bounds included).
    Conditional {
        /// The sheet's coordinate name, e.g. `knee_angle_r`.
        coordinate: String,
        /// The range (rad) in which the point is active.
        range_rad: [f64; 2],
    },
    /// Moves in its segment frame with a coordinate (the quadriceps insertion).
    Moving(MovingPoint),
}

/// A point whose position in its segment frame is tabulated against a coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingPoint {
    /// The sheet's coordinate name, e.g. `knee_angle_r`.
    pub coordinate: String,
    /// x, y and z tables.
    pub tables: [CoordinateTable; 3],
}

/// A position component against a coordinate, to be interpolated linearly.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateTable {
    /// The source's spline type (`SimmSpline`).
    pub spline_type: String,
    /// Coordinate values (rad), non-decreasing.
    pub coordinate_rad: Vec<f64>,
    /// Position component (m) at each coordinate value.
    pub position_m: Vec<f64>,
}

impl CoordinateTable {
    /// The position component at `coordinate_rad`, interpolated linearly and held constant
    /// beyond the ends of the table ([`muscle::curves::interpolate`] with [`Beyond::Hold`]).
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

/// A JSON object's entries in file order (serde_json's own map sorts its keys).
struct Entries<V>(Vec<(String, V)>);

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Entries<V> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct EntriesVisitor<V>(PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for EntriesVisitor<V> {
            type Value = Entries<V>;
            fn expecting(&self, formatter: &mut fmt::Formatter) -> fmt::Result {
                formatter.write_str("an object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = map.next_entry::<String, V>()? {
                    entries.push(entry);
                }
                Ok(Entries(entries))
            }
        }
        deserializer.deserialize_map(EntriesVisitor(PhantomData))
    }
}

#[derive(Deserialize)]
struct RawSheet {
    title: String,
    version: String,
    conventions: Value,
    segments: Entries<Value>,
    muscles: Vec<Value>,
}

#[derive(Deserialize)]
struct RawSegment {
    mass_kg: f64,
    com_m: [f64; 3],
    inertia_about_com_kg_m2: Inertia,
    length_m: f64,
    parent: Option<String>,
    joint: Value,
    collision_shape: Value,
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
enum RawJoint {
    Free,
    Spherical {
        name: String,
        origin_in_parent_m: [f64; 3],
        axes_in_parent: Value,
        range_rad: Value,
    },
    Revolute {
        name: String,
        origin_in_parent_m: [f64; 3],
        axis_in_parent: [f64; 3],
        positive: String,
        range_rad: Value,
    },
}

#[derive(Deserialize)]
struct RawBallRanges {
    flexion: Option<[f64; 2]>,
    adduction: Option<[f64; 2]>,
    rotation: Option<[f64; 2]>,
    recommended_symmetric_limits: Option<RawSymmetricLimits>,
    model_limits_gait2392: Option<[f64; 2]>,
}

#[derive(Deserialize)]
struct RawSymmetricLimits {
    fe: f64,
    lb: f64,
    ax: f64,
}

#[derive(Deserialize)]
struct RawHingeRanges {
    #[serde(rename = "Rajagopal2016")]
    rajagopal2016: Option<[f64; 2]>,
    range: Option<[f64; 2]>,
    #[serde(rename = "about_+z")]
    about_plus_z: Option<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
enum RawShape {
    Box {
        half_extents_m: [f64; 3],
        center_m: [f64; 3],
    },
    #[serde(alias = "sphere")]
    EllipsoidOrSphere {
        sphere_radius_m: f64,
        center_m: [f64; 3],
    },
    Capsule {
        axis: String,
        radius_m: f64,
        half_height_m: Option<f64>,
        center_m: Option<[f64; 3]>,
        length_m: Option<f64>,
    },
}

#[derive(Deserialize)]
struct RawMuscle {
    name: String,
    group: String,
    side: String,
    source_type: String,
    #[serde(rename = "max_isometric_force_N")]
    max_isometric_force_n: f64,
    #[serde(rename = "max_isometric_force_unscaled_N", default)]
    max_isometric_force_unscaled_n: Option<f64>,
    #[serde(rename = "optimal_fiber_length_m")] // the sheet's spelling
    optimal_fibre_length_m: f64,
    tendon_slack_length_m: f64,
    pennation_angle_at_optimal_rad: f64,
    max_contraction_velocity_lo_per_s: Option<f64>,
    points: Vec<Value>,
    dropped_wrap_objects: Vec<String>,
    reference_pose_path_length_m: f64,
    ratio_path_to_lo_plus_lts: f64,
}

#[derive(Deserialize)]
struct RawPoint {
    kind: String,
    segment: String,
    position_m: [f64; 3],
    active_when: Option<RawActiveWhen>,
    moving_point: Option<Value>,
}

#[derive(Deserialize)]
struct RawActiveWhen {
    coordinate: String,
    range_rad: [f64; 2],
}

#[derive(Deserialize)]
struct RawMovingPoint {
    coordinate: String,
    tables_in_source_frame: RawTables,
}

#[derive(Deserialize)]
struct RawTables {
    x_location: RawTable,
    y_location: RawTable,
    z_location: RawTable,
}

#[derive(Deserialize)]
struct RawTable {
    #[serde(rename = "type")]
    spline_type: String,
    x: Vec<f64>,
    y: Vec<f64>,
}

/// The sheet text with every bare `NaN` token (outside strings) replaced by `null`: the sheet
/// writes missing numbers as `NaN`, which is not JSON. A `null` then reads as "absent" where the
/// field is optional and is reported, with its path, where a number is required.
fn nan_to_null(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
        } else if c == '"' {
            in_string = true;
        } else if rest.starts_with("NaN") {
            out.push_str("null");
            rest = &rest[3..];
            continue;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

/// The text of a sheet file.
pub(crate) fn read_text(file: &Path) -> Result<String, SheetError> {
    std::fs::read_to_string(file).map_err(|source| SheetError::Read {
        file: file.to_path_buf(),
        source,
    })
}

/// A [`SheetError::Field`] at the JSON path `path` of `file`.
pub(crate) fn field_error(file: &Path, path: &str, message: impl fmt::Display) -> SheetError {
    SheetError::Field {
        file: file.to_path_buf(),
        path: path.to_string(),
        message: message.to_string(),
    }
}

/// Reading context: the file, for error messages.
struct Reader<'a> {
    file: &'a Path,
}

impl Reader<'_> {
    fn error(&self, path: &str, message: impl fmt::Display) -> SheetError {
        field_error(self.file, path, message)
    }

    fn typed<T: DeserializeOwned>(&self, value: &Value, path: &str) -> Result<T, SheetError> {
        T::deserialize(value).map_err(|source| SheetError::Shape {
            file: self.file.to_path_buf(),
            path: path.to_string(),
            expected: None,
            source,
        })
    }

    fn range(&self, range: [f64; 2], path: &str) -> Result<[f64; 2], SheetError> {
        if range[0] <= range[1] {
            Ok(range)
        } else {
            Err(self.error(
                path,
                format!("lower bound {} above upper bound {}", range[0], range[1]),
            ))
        }
    }
}

impl Sheet {
    /// Reads and checks the sheet at `file`.
    pub fn load(file: &Path) -> Result<Sheet, SheetError> {
        Sheet::from_json_str(&read_text(file)?, file)
    }

    /// Parses and checks sheet text; `file` names the source in error messages.
    pub fn from_json_str(text: &str, file: &Path) -> Result<Sheet, SheetError> {
        let reader = Reader { file };
        let text = nan_to_null(text);
        let raw: RawSheet = serde_json::from_str(&text).map_err(|source| {
            if source.is_data() {
                reader.error("(top level)", &source)
            } else {
                SheetError::Json {
                    file: file.to_path_buf(),
                    source,
                }
            }
        })?;
        let conventions: Conventions = reader.typed(&raw.conventions, "conventions")?;
        if !(conventions.body_mass_kg > 0.0 && conventions.stature_as_assembled_m > 0.0) {
            return Err(reader.error(
                "conventions",
                "body_mass_kg and stature_as_assembled_m must be positive",
            ));
        }
        let mut segments = Vec::new();
        for (name, value) in &raw.segments.0 {
            segments.push(read_segment(&reader, name, value)?);
        }
        check_tree(&reader, &segments)?;
        let mut muscles = Vec::new();
        for (index, value) in raw.muscles.iter().enumerate() {
            muscles.push(read_muscle(&reader, index, value, &segments)?);
        }
        let sheet = Sheet {
            title: raw.title,
            version: raw.version,
            conventions,
            segments,
            muscles,
        };
        for segment in &sheet.segments {
            if let CollisionShape::Capsule {
                axis: CapsuleAxis::ToChildJoint,
                ..
            } = segment.collision_shape
                && sheet.children(&segment.name).count() != 1
            {
                return Err(reader.error(
                    &format!("segments.{}.collision_shape.axis", segment.name),
                    "a capsule from the origin to the child joint needs exactly one child segment",
                ));
            }
        }
        Ok(sheet)
    }

    /// The segment called `name`.
    pub fn segment(&self, name: &str) -> Option<&Segment> {
        self.segments.iter().find(|s| s.name == name)
    }

    /// The segments whose parent is `name`, in file order.
    pub fn children<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Segment> + 'a {
        self.segments
            .iter()
            .filter(move |s| s.parent.as_deref() == Some(name))
    }

    /// The muscle called `name`.
    pub fn muscle(&self, name: &str) -> Option<&Muscle> {
        self.muscles.iter().find(|m| m.name == name)
    }

    /// The origin of each segment frame in the pelvis frame at the reference pose (every joint
    /// angle zero, so every frame is parallel to the pelvis frame), in segment order.
    pub fn reference_pose_origins_m(&self) -> Vec<(String, [f64; 3])> {
        let mut origins: Vec<(String, [f64; 3])> = Vec::new();
        for segment in &self.segments {
            let parent_origin = segment
                .parent
                .as_deref()
                .and_then(|p| origins.iter().find(|(n, _)| n == p))
                .map_or([0.0; 3], |(_, o)| *o);
            let offset = segment.joint.origin_in_parent_m().unwrap_or([0.0; 3]);
            origins.push((
                segment.name.clone(),
                [
                    parent_origin[0] + offset[0],
                    parent_origin[1] + offset[1],
                    parent_origin[2] + offset[2],
                ],
            ));
        }
        origins
    }
}

fn read_segment(reader: &Reader, name: &str, value: &Value) -> Result<Segment, SheetError> {
    let path = format!("segments.{name}");
    let raw: RawSegment = reader.typed(value, &path)?;
    if raw.mass_kg <= 0.0 {
        return Err(reader.error(&format!("{path}.mass_kg"), "must be positive"));
    }
    let joint_path = format!("{path}.joint");
    let joint = match reader.typed::<RawJoint>(&raw.joint, &joint_path)? {
        RawJoint::Free => Joint::Free,
        RawJoint::Spherical {
            name,
            origin_in_parent_m,
            axes_in_parent,
            range_rad,
        } => Joint::Spherical(read_ball(
            reader,
            &joint_path,
            name,
            origin_in_parent_m,
            &axes_in_parent,
            &range_rad,
        )?),
        RawJoint::Revolute {
            name,
            origin_in_parent_m,
            axis_in_parent,
            positive,
            range_rad,
        } => {
            let range_path = format!("{joint_path}.range_rad");
            let ranges: RawHingeRanges = reader.typed(&range_rad, &range_path)?;
            let (range, key) = if let Some(r) = ranges.rajagopal2016 {
                (r, "Rajagopal2016")
            } else if let Some(r) = ranges.range {
                (r, "range")
            } else if let Some(r) = ranges.about_plus_z {
                (r, "about_+z")
            } else {
                return Err(reader.error(
                    &range_path,
                    "no range: expected one of `Rajagopal2016`, `range`, `about_+z`",
                ));
            };
            let range_source = format!("{range_path}.{key}");
            Joint::Revolute(HingeJoint {
                name,
                origin_in_parent_m,
                axis_in_parent,
                positive,
                range_rad: reader.range(range, &range_source)?,
                range_source,
            })
        }
    };
    if (raw.parent.is_none()) != matches!(joint, Joint::Free) {
        return Err(reader.error(
            &joint_path,
            "the root segment (no parent) must have a free joint, and only the root",
        ));
    }
    let shape_path = format!("{path}.collision_shape");
    let collision_shape = match reader.typed::<RawShape>(&raw.collision_shape, &shape_path)? {
        RawShape::Box {
            half_extents_m,
            center_m,
        } => CollisionShape::Box {
            half_extents_m,
            center_m,
        },
        RawShape::EllipsoidOrSphere {
            sphere_radius_m,
            center_m,
        } => CollisionShape::Sphere {
            radius_m: sphere_radius_m,
            center_m,
        },
        RawShape::Capsule {
            axis,
            radius_m,
            half_height_m,
            center_m,
            length_m,
        } => {
            let axis = if axis == "y" {
                match (half_height_m, center_m) {
                    (Some(half_height_m), Some(center_m)) => CapsuleAxis::AlongY {
                        half_height_m,
                        center_m,
                    },
                    _ => {
                        return Err(reader.error(
                            &shape_path,
                            "a capsule along y needs `half_height_m` and `center_m`",
                        ));
                    }
                }
            } else if let Some(length_m) = length_m {
                CapsuleAxis::TowardsCentreOfMass { length_m }
            } else {
                CapsuleAxis::ToChildJoint
            };
            CollisionShape::Capsule { radius_m, axis }
        }
    };
    Ok(Segment {
        name: name.to_string(),
        mass_kg: raw.mass_kg,
        com_m: raw.com_m,
        inertia_about_com_kg_m2: raw.inertia_about_com_kg_m2,
        length_m: raw.length_m,
        parent: raw.parent,
        joint,
        collision_shape,
    })
}

/// Which of the three ball-joint rotations a sheet axis label names: 0 = z (flexion/extension),
/// 1 = x (adduction/lateral bending), 2 = y (axial rotation).
fn ball_rotation_index(label: &str) -> Option<usize> {
    match label {
        "flexion(+)" | "extension(+)/flexion(-)" => Some(0),
        "adduction" | "adduction(+)" | "lateral_bending" => Some(1),
        "internal_rotation" | "internal_rotation(+)" | "axial_rotation" => Some(2),
        _ => None,
    }
}

fn read_ball(
    reader: &Reader,
    joint_path: &str,
    name: String,
    origin_in_parent_m: [f64; 3],
    axes_in_parent: &Value,
    range_rad: &Value,
) -> Result<BallJoint, SheetError> {
    let axes_path = format!("{joint_path}.axes_in_parent");
    let axes: std::collections::BTreeMap<String, [f64; 3]> =
        reader.typed(axes_in_parent, &axes_path)?;
    let mut found: [Option<(String, [f64; 3])>; 3] = [None, None, None];
    for (label, axis) in axes {
        let Some(index) = ball_rotation_index(&label) else {
            return Err(reader.error(
                &format!("{axes_path}.{label}"),
                "unknown rotation (expected flexion/extension, adduction/lateral bending or axial rotation)",
            ));
        };
        if found[index].is_some() {
            return Err(reader.error(&axes_path, format!("rotation `{label}` given twice")));
        }
        found[index] = Some((label, axis));
    }
    let range_path = format!("{joint_path}.range_rad");
    let ranges: RawBallRanges = reader.typed(range_rad, &range_path)?;
    let mut rotations = Vec::new();
    for (index, entry) in found.into_iter().enumerate() {
        let role = ["flexion/extension", "adduction", "axial rotation"][index];
        let Some((motion, axis_in_parent)) = entry else {
            return Err(reader.error(&axes_path, format!("missing the {role} axis")));
        };
        let (own, own_key, symmetric, symmetric_key) = match index {
            0 => (
                ranges.flexion,
                "flexion",
                ranges.recommended_symmetric_limits.as_ref().map(|l| l.fe),
                "fe",
            ),
            1 => (
                ranges.adduction,
                "adduction",
                ranges.recommended_symmetric_limits.as_ref().map(|l| l.lb),
                "lb",
            ),
            _ => (
                ranges.rotation,
                "rotation",
                ranges.recommended_symmetric_limits.as_ref().map(|l| l.ax),
                "ax",
            ),
        };
        let (range, range_source) = if let Some(r) = own {
            (r, format!("{range_path}.{own_key}"))
        } else if let Some(limit) = symmetric {
            (
                [-limit, limit],
                format!("{range_path}.recommended_symmetric_limits.{symmetric_key} (as ±)"),
            )
        } else if let Some(r) = ranges.model_limits_gait2392 {
            (r, format!("{range_path}.model_limits_gait2392"))
        } else {
            return Err(reader.error(
                &range_path,
                format!(
                    "no range for the {role} rotation: expected `{own_key}`, \
                     `recommended_symmetric_limits` or `model_limits_gait2392`"
                ),
            ));
        };
        rotations.push(BallRotation {
            motion,
            axis_in_parent,
            range_rad: reader.range(range, &range_source)?,
            range_source,
        });
    }
    let rotations: [BallRotation; 3] = rotations
        .try_into()
        .map_err(|_| reader.error(&axes_path, "expected three rotations"))?;
    Ok(BallJoint {
        name,
        origin_in_parent_m,
        rotations,
    })
}

fn check_tree(reader: &Reader, segments: &[Segment]) -> Result<(), SheetError> {
    let roots = segments.iter().filter(|s| s.parent.is_none()).count();
    if roots != 1 {
        return Err(reader.error(
            "segments",
            format!("expected exactly one root segment, found {roots}"),
        ));
    }
    for (index, segment) in segments.iter().enumerate() {
        if segments[index + 1..].iter().any(|s| s.name == segment.name) {
            return Err(reader.error(&format!("segments.{}", segment.name), "segment named twice"));
        }
        if let Some(parent) = &segment.parent
            && !segments[..index].iter().any(|s| &s.name == parent)
        {
            return Err(reader.error(
                &format!("segments.{}.parent", segment.name),
                format!("parent `{parent}` is not a segment listed before this one"),
            ));
        }
    }
    Ok(())
}

fn read_muscle(
    reader: &Reader,
    index: usize,
    value: &Value,
    segments: &[Segment],
) -> Result<Muscle, SheetError> {
    let label = value
        .get("name")
        .and_then(Value::as_str)
        .map_or(String::new(), |n| format!(" ({n})"));
    let path = format!("muscles[{index}]{label}");
    let raw: RawMuscle = reader.typed(value, &path)?;
    let mut points = Vec::new();
    for (point_index, point) in raw.points.iter().enumerate() {
        let point_path = format!("{path}.points[{point_index}]");
        let raw_point: RawPoint = reader.typed(point, &point_path)?;
        if !segments.iter().any(|s| s.name == raw_point.segment) {
            return Err(reader.error(
                &format!("{point_path}.segment"),
                format!("`{}` is not a segment", raw_point.segment),
            ));
        }
        let kind = match raw_point.kind.as_str() {
            "fixed" => PointKind::Fixed,
            "conditional" => {
                let Some(active) = raw_point.active_when else {
                    return Err(reader.error(&point_path, "missing field `active_when`"));
                };
                PointKind::Conditional {
                    coordinate: active.coordinate,
                    range_rad: reader
                        .range(active.range_rad, &format!("{point_path}.active_when"))?,
                }
            }
            "moving" => {
                let Some(moving) = raw_point.moving_point else {
                    return Err(reader.error(&point_path, "missing field `moving_point`"));
                };
                let moving_path = format!("{point_path}.moving_point");
                let moving: RawMovingPoint = reader.typed(&moving, &moving_path)?;
                let tables = moving.tables_in_source_frame;
                let mut typed = Vec::new();
                for (table, key) in [
                    (tables.x_location, "x_location"),
                    (tables.y_location, "y_location"),
                    (tables.z_location, "z_location"),
                ] {
                    let table_path = format!("{moving_path}.tables_in_source_frame.{key}");
                    if table.x.is_empty() || table.x.len() != table.y.len() {
                        return Err(reader.error(
                            &table_path,
                            "`x` and `y` must be non-empty and of equal length",
                        ));
                    }
                    if table.x.windows(2).any(|w| w[1] < w[0]) {
                        return Err(reader.error(&table_path, "`x` must be non-decreasing"));
                    }
                    typed.push(CoordinateTable {
                        spline_type: table.spline_type,
                        coordinate_rad: table.x,
                        position_m: table.y,
                    });
                }
                let tables: [CoordinateTable; 3] = typed
                    .try_into()
                    .map_err(|_| reader.error(&moving_path, "expected three tables"))?;
                PointKind::Moving(MovingPoint {
                    coordinate: moving.coordinate,
                    tables,
                })
            }
            other => {
                return Err(reader.error(
                    &format!("{point_path}.kind"),
                    format!("unknown point kind `{other}` (expected fixed, conditional or moving)"),
                ));
            }
        };
        points.push(PathPoint {
            segment: raw_point.segment,
            position_m: raw_point.position_m,
            kind,
        });
    }
    if points.len() < 2 {
        return Err(reader.error(
            &format!("{path}.points"),
            "a path needs at least two points",
        ));
    }
    Ok(Muscle {
        name: raw.name,
        group: raw.group,
        side: raw.side,
        source_type: raw.source_type,
        max_isometric_force_n: raw.max_isometric_force_n,
        max_isometric_force_unscaled_n: raw.max_isometric_force_unscaled_n,
        optimal_fibre_length_m: raw.optimal_fibre_length_m,
        tendon_slack_length_m: raw.tendon_slack_length_m,
        pennation_angle_at_optimal_rad: raw.pennation_angle_at_optimal_rad,
        max_contraction_velocity_lo_per_s: raw.max_contraction_velocity_lo_per_s,
        points,
        dropped_wrap_objects: raw.dropped_wrap_objects,
        reference_pose_path_length_m: raw.reference_pose_path_length_m,
        ratio_path_to_lo_plus_lts: raw.ratio_path_to_lo_plus_lts,
    })
}
