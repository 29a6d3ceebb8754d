//! The URDF writer: one link per segment, one joint per non-root segment.
//!
//! * Frames: the link frame is the segment frame of the sheet (y up, x forward, z to the right);
//!   every joint origin has `rpy="0 0 0"` because all frames are parallel at the reference pose.
//! * `<inertial>`: the centre of mass and the full tensor (ixx..izz with products) of the sheet.
//! * Joints: hinges are `revolute` with the sheet's axis and range; ball joints are `spherical`
//!   (rapier3d-urdf makes them Rapier spherical joints) with `<axis>` = the flexion axis and no
//!   `<limit>`, because a URDF limit holds one range and rapier3d-urdf applies none to spherical
//!   joints: their three ranges are written as a comment here and as data in `joints.toml`.
//!   The pelvis is the root link with no joint: a free body when loaded with `fixed_root = false`.
//! * Shapes: boxes and spheres as given; capsules as `<capsule radius length>` (rapier3d-urdf's
//!   extension: axis along the shape's z, `length` = the axis segment without the end caps),
//!   turned so that z runs along the capsule's axis segment.

use std::fmt::Write as _;

use crate::provenance::Provenance;
use crate::sheet::{CapsuleAxis, CollisionShape, Joint, Segment, Sheet};

/// The URDF robot name.
pub const ROBOT_NAME: &str = "human_body";

/// The URDF text of `sheet`, with a header comment from `provenance`.
pub fn write_urdf(sheet: &Sheet, provenance: &Provenance) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\"?>\n<!--\n");
    for line in provenance.header_lines("body.urdf", true) {
        let _ = writeln!(out, "  {}", comment_safe(&line));
    }
    for line in [
        "",
        "Frames: y up, x forward, z to the subject's right (the sheet's OpenSim convention); set",
        "gravity to [0, -9.80665, 0]. Link frame = segment frame; at the reference pose (all joint",
        "angles 0) every frame is parallel to the pelvis frame. The pelvis is the root link: load",
        "it with fixed_root = false for a free body. Ball joints are URDF 'spherical' joints with",
        "no limits (rapier3d-urdf applies none); their per-axis ranges are in joints.toml.",
    ] {
        let _ = writeln!(out, "  {line}");
    }
    out.push_str("-->\n");
    let _ = writeln!(out, "<robot name=\"{ROBOT_NAME}\">");
    for segment in &sheet.segments {
        write_link(&mut out, sheet, segment);
    }
    for segment in &sheet.segments {
        write_joint(&mut out, segment);
    }
    out.push_str("</robot>\n");
    out
}

fn write_link(out: &mut String, sheet: &Sheet, segment: &Segment) {
    let i = &segment.inertia_about_com_kg_m2;
    let _ = writeln!(out, "  <link name=\"{}\">", escape(&segment.name));
    out.push_str("    <inertial>\n");
    let _ = writeln!(
        out,
        "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>",
        triple(segment.com_m)
    );
    let _ = writeln!(out, "      <mass value=\"{}\"/>", segment.mass_kg);
    let _ = writeln!(
        out,
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
        number(i.ixx),
        number(i.ixy),
        number(i.ixz),
        number(i.iyy),
        number(i.iyz),
        number(i.izz)
    );
    out.push_str("    </inertial>\n");
    let placed = place_shape(sheet, segment);
    out.push_str("    <collision>\n");
    let _ = writeln!(
        out,
        "      <origin xyz=\"{}\" rpy=\"{}\"/>",
        triple(placed.center_m),
        triple(placed.rpy)
    );
    let _ = writeln!(out, "      <geometry>{}</geometry>", placed.geometry);
    out.push_str("    </collision>\n");
    out.push_str("  </link>\n");
}

fn write_joint(out: &mut String, segment: &Segment) {
    let Some(parent) = &segment.parent else {
        return;
    };
    match &segment.joint {
        Joint::Free => {}
        Joint::Spherical(ball) => {
            let _ = writeln!(
                out,
                "  <joint name=\"{}\" type=\"spherical\">",
                escape(&ball.name)
            );
            out.push_str("    <!-- ball joint; ranges (rad), rotation order z, x, y:");
            for rotation in &ball.rotations {
                let _ = write!(
                    out,
                    " {} about [{}] in [{}, {}];",
                    comment_safe(&rotation.motion),
                    triple(rotation.axis_in_parent),
                    rotation.range_rad[0],
                    rotation.range_rad[1]
                );
            }
            out.push_str(" -->\n");
            write_joint_frame(out, ball.origin_in_parent_m, parent, &segment.name);
            let _ = writeln!(
                out,
                "    <axis xyz=\"{}\"/>",
                triple(ball.rotations[0].axis_in_parent)
            );
        }
        Joint::Revolute(hinge) => {
            let _ = writeln!(
                out,
                "  <joint name=\"{}\" type=\"revolute\">",
                escape(&hinge.name)
            );
            let _ = writeln!(
                out,
                "    <!-- positive angle: {} -->",
                comment_safe(&hinge.positive)
            );
            write_joint_frame(out, hinge.origin_in_parent_m, parent, &segment.name);
            let _ = writeln!(out, "    <axis xyz=\"{}\"/>", triple(hinge.axis_in_parent));
            let _ = writeln!(
                out,
                "    <limit lower=\"{}\" upper=\"{}\" effort=\"0\" velocity=\"0\"/>",
                hinge.range_rad[0], hinge.range_rad[1]
            );
        }
    }
    out.push_str("  </joint>\n");
}

fn write_joint_frame(out: &mut String, origin: [f64; 3], parent: &str, child: &str) {
    let _ = writeln!(
        out,
        "    <origin xyz=\"{}\" rpy=\"0 0 0\"/>",
        triple(origin)
    );
    let _ = writeln!(out, "    <parent link=\"{}\"/>", escape(parent));
    let _ = writeln!(out, "    <child link=\"{}\"/>", escape(child));
}

/// A collision shape placed in its link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedShape {
    /// The shape's centre in the link frame (m).
    pub center_m: [f64; 3],
    /// URDF roll, pitch, yaw of the shape frame (rad).
    pub rpy: [f64; 3],
    /// The URDF `<geometry>` content.
    pub geometry: String,
}

/// Where the collision shape of `segment` lies in its link frame, and its URDF geometry.
pub fn place_shape(sheet: &Sheet, segment: &Segment) -> PlacedShape {
    match &segment.collision_shape {
        CollisionShape::Box {
            half_extents_m,
            center_m,
        } => PlacedShape {
            center_m: *center_m,
            rpy: [0.0; 3],
            geometry: format!(
                "<box size=\"{}\"/>",
                triple(half_extents_m.map(|h| 2.0 * h))
            ),
        },
        CollisionShape::Sphere { radius_m, center_m } => PlacedShape {
            center_m: *center_m,
            rpy: [0.0; 3],
            geometry: format!("<sphere radius=\"{radius_m}\"/>"),
        },
        CollisionShape::Capsule { radius_m, axis } => {
            let (start, end) = match axis {
                CapsuleAxis::AlongY {
                    half_height_m,
                    center_m,
                } => (
                    [center_m[0], center_m[1] - half_height_m, center_m[2]],
                    [center_m[0], center_m[1] + half_height_m, center_m[2]],
                ),
                CapsuleAxis::ToChildJoint => {
                    let end = sheet
                        .children(&segment.name)
                        .next()
                        .and_then(|child| child.joint.origin_in_parent_m())
                        .unwrap_or([0.0; 3]);
                    ([0.0; 3], end)
                }
                CapsuleAxis::TowardsCentreOfMass { length_m } => {
                    let c = segment.com_m;
                    let norm = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
                    let end = if norm > 0.0 {
                        c.map(|x| x / norm * length_m)
                    } else {
                        [0.0; 3]
                    };
                    ([0.0; 3], end)
                }
            };
            capsule_between(start, end, *radius_m)
        }
    }
}

/// A capsule whose axis segment runs from `start` to `end`; a sphere at `start` if they coincide.
fn capsule_between(start: [f64; 3], end: [f64; 3], radius_m: f64) -> PlacedShape {
    let d = [end[0] - start[0], end[1] - start[1], end[2] - start[2]];
    let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if length == 0.0 {
        return PlacedShape {
            center_m: start,
            rpy: [0.0; 3],
            geometry: format!("<sphere radius=\"{radius_m}\"/>"),
        };
    }
    let u = d.map(|x| x / length);
    PlacedShape {
        center_m: [
            start[0] + 0.5 * d[0],
            start[1] + 0.5 * d[1],
            start[2] + 0.5 * d[2],
        ],
        rpy: rpy_turning_z_to(u),
        geometry: format!("<capsule radius=\"{radius_m}\" length=\"{length}\"/>"),
    }
}

/// URDF roll, pitch, yaw (`R = Rz(yaw) Ry(pitch) Rx(roll)`) with yaw 0 that turn +z onto the
/// unit vector `u`: `R z = (cos roll sin pitch, -sin roll, cos roll cos pitch)`.
pub fn rpy_turning_z_to(u: [f64; 3]) -> [f64; 3] {
    let roll = (-u[1]).clamp(-1.0, 1.0).asin();
    let pitch = u[0].atan2(u[2]);
    [roll, pitch, 0.0]
}

fn triple(v: [f64; 3]) -> String {
    format!("{} {} {}", number(v[0]), number(v[1]), number(v[2]))
}

/// `x` printed in full precision, with `-0` printed as `0`.
fn number(x: f64) -> f64 {
    x + 0.0
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Text safe inside an XML comment (no `--`).
fn comment_safe(text: &str) -> String {
    let mut safe = text.to_string();
    while safe.contains("--") {
        safe = safe.replace("--", "- -");
    }
    safe
}
