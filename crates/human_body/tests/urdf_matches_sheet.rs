//! The committed URDF, parsed back with urdf-rs, holds the sheet's masses, centres of mass,
//! inertia tensors, joint origins, axes and ranges, and the contact shapes it describes.

// The sheet's ranges are rounded degrees (30° = 0.5236 rad), not approximations of π.
#![allow(clippy::approx_constant)]

mod common;

use common::{Frame, committed_robot, distance, read_scene_file, reference_pose_frames, sheet};
use human_body::JointSet;
use human_body::sheet::{CapsuleAxis, CollisionShape, Joint};

#[test]
fn links_have_the_sheet_masses_centres_of_mass_and_inertia_tensors() {
    let sheet = sheet();
    let robot = committed_robot();
    assert_eq!(robot.links.len(), 14);
    let mut total = 0.0;
    for segment in &sheet.segments {
        let link = robot
            .links
            .iter()
            .find(|l| l.name == segment.name)
            .unwrap_or_else(|| panic!("no link {}", segment.name));
        let inertial = &link.inertial;
        assert_eq!(inertial.mass.value, segment.mass_kg, "{}", segment.name);
        assert_eq!(*inertial.origin.xyz, segment.com_m, "{}", segment.name);
        assert_eq!(*inertial.origin.rpy, [0.0; 3], "{}", segment.name);
        let i = &segment.inertia_about_com_kg_m2;
        let u = &inertial.inertia;
        assert_eq!(
            [u.ixx, u.iyy, u.izz, u.ixy, u.ixz, u.iyz],
            [i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz],
            "{}",
            segment.name
        );
        total += inertial.mass.value;
    }
    assert!((total - 77.0).abs() < 1e-9, "total mass {total} kg");
    // Only the forearm-hand segments have products of inertia (sheet README §3.1).
    let forearm = robot
        .links
        .iter()
        .find(|l| l.name == "forearm_hand_r")
        .unwrap();
    assert_eq!(forearm.inertial.inertia.iyz, 0.0066672);
    assert_eq!(forearm.inertial.inertia.ixy, -0.0000816);
}

#[test]
fn joints_have_the_sheet_origins_axes_and_ranges() {
    let sheet = sheet();
    let robot = committed_robot();
    let joint_set = JointSet::from_toml_str(&read_scene_file("joints.toml"), "joints.toml")
        .expect("joints.toml reads");
    assert_eq!(robot.joints.len(), 13);
    assert_eq!(joint_set.joints.len(), 13);
    let mut spherical = 0;
    let mut revolute = 0;
    for segment in &sheet.segments {
        let Some(name) = segment.joint.name() else {
            assert!(segment.parent.is_none());
            assert!(
                robot.joints.iter().all(|j| j.child.link != segment.name),
                "the root has no joint"
            );
            continue;
        };
        let joint = robot
            .joints
            .iter()
            .find(|j| j.name == name)
            .unwrap_or_else(|| panic!("no joint {name}"));
        let ranges = joint_set.joint(name).expect("joint in joints.toml");
        assert_eq!(joint.parent.link, *segment.parent.as_ref().unwrap());
        assert_eq!(joint.child.link, segment.name);
        assert_eq!(ranges.parent, joint.parent.link);
        assert_eq!(ranges.child, joint.child.link);
        assert_eq!(
            Some(*joint.origin.xyz),
            segment.joint.origin_in_parent_m(),
            "{name}"
        );
        assert_eq!(*joint.origin.rpy, [0.0; 3], "{name}");
        assert_eq!(
            Some(ranges.origin_in_parent_m),
            segment.joint.origin_in_parent_m()
        );
        match &segment.joint {
            Joint::Free => unreachable!(),
            Joint::Revolute(hinge) => {
                revolute += 1;
                assert_eq!(joint.joint_type, urdf_rs::JointType::Revolute, "{name}");
                assert_eq!(*joint.axis.xyz, hinge.axis_in_parent, "{name}");
                assert_eq!(
                    [joint.limit.lower, joint.limit.upper],
                    hinge.range_rad,
                    "{name}"
                );
                assert_eq!(ranges.rotations.len(), 1);
                assert_eq!(ranges.rotations[0].range_rad, hinge.range_rad);
                assert_eq!(ranges.rotations[0].axis_in_parent, hinge.axis_in_parent);
            }
            Joint::Spherical(ball) => {
                spherical += 1;
                assert_eq!(joint.joint_type, urdf_rs::JointType::Spherical, "{name}");
                assert_eq!(ranges.rotations.len(), 3);
                for (written, given) in ranges.rotations.iter().zip(&ball.rotations) {
                    assert_eq!(written.range_rad, given.range_rad, "{name}");
                    assert_eq!(written.axis_in_parent, given.axis_in_parent, "{name}");
                    assert_eq!(written.motion, given.motion, "{name}");
                }
            }
        }
    }
    assert_eq!((spherical, revolute), (7, 6));

    // The ranges against the sheet's numbers, spelled out for a few joints.
    let hip = joint_set.joint("hip_l").unwrap();
    let hip_ranges: Vec<[f64; 2]> = hip.rotations.iter().map(|r| r.range_rad).collect();
    assert_eq!(
        hip_ranges,
        [[-0.5236, 2.0944], [-0.8727, 0.5236], [-0.6981, 0.6981]]
    );
    assert_eq!(hip.rotations[1].axis_in_parent, [-1.0, 0.0, 0.0]);
    let head = joint_set.joint("upper_neck_C0C1").unwrap();
    let head_ranges: Vec<[f64; 2]> = head.rotations.iter().map(|r| r.range_rad).collect();
    assert_eq!(
        head_ranges,
        [[-0.3491, 0.3491], [-0.1134, 0.1134], [-0.672, 0.672]]
    );
    let knee = robot.joints.iter().find(|j| j.name == "knee_r").unwrap();
    assert_eq!([knee.limit.lower, knee.limit.upper], [-2.0944, 0.0]);
    let elbow = robot.joints.iter().find(|j| j.name == "elbow_l").unwrap();
    assert_eq!([elbow.limit.lower, elbow.limit.upper], [0.0, 2.618]);
}

/// The end points of a capsule's axis segment in its link frame.
fn capsule_ends(collision: &urdf_rs::Collision) -> Option<([f64; 3], [f64; 3], f64)> {
    let urdf_rs::Geometry::Capsule { radius, length } = collision.geometry else {
        return None;
    };
    let frame = Frame::from_xyz_rpy(*collision.origin.xyz, *collision.origin.rpy);
    Some((
        frame.apply([0.0, 0.0, -0.5 * length]),
        frame.apply([0.0, 0.0, 0.5 * length]),
        radius,
    ))
}

#[test]
fn collision_shapes_are_the_sheet_shapes() {
    let sheet = sheet();
    let robot = committed_robot();
    for segment in &sheet.segments {
        let link = robot.links.iter().find(|l| l.name == segment.name).unwrap();
        assert_eq!(link.collision.len(), 1, "{}", segment.name);
        let collision = &link.collision[0];
        match &segment.collision_shape {
            CollisionShape::Box {
                half_extents_m,
                center_m,
            } => {
                let urdf_rs::Geometry::Box { size } = &collision.geometry else {
                    panic!("{}: not a box", segment.name);
                };
                assert_eq!(**size, half_extents_m.map(|h| 2.0 * h));
                assert_eq!(*collision.origin.xyz, *center_m);
                assert_eq!(*collision.origin.rpy, [0.0; 3]);
            }
            CollisionShape::Sphere { radius_m, center_m } => {
                let urdf_rs::Geometry::Sphere { radius } = collision.geometry else {
                    panic!("{}: not a sphere", segment.name);
                };
                assert_eq!(radius, *radius_m);
                assert_eq!(*collision.origin.xyz, *center_m);
            }
            CollisionShape::Capsule { radius_m, axis } => {
                let (a, b, radius) = capsule_ends(collision)
                    .unwrap_or_else(|| panic!("{}: not a capsule", segment.name));
                assert_eq!(radius, *radius_m);
                let (start, end) = match axis {
                    CapsuleAxis::AlongY {
                        half_height_m,
                        center_m,
                    } => (
                        [center_m[0], center_m[1] - half_height_m, center_m[2]],
                        [center_m[0], center_m[1] + half_height_m, center_m[2]],
                    ),
                    CapsuleAxis::ToChildJoint => {
                        let child = sheet.children(&segment.name).next().unwrap();
                        ([0.0; 3], child.joint.origin_in_parent_m().unwrap())
                    }
                    CapsuleAxis::TowardsCentreOfMass { length_m } => {
                        let c = segment.com_m;
                        let n = distance(c, [0.0; 3]);
                        ([0.0; 3], c.map(|x| x / n * length_m))
                    }
                };
                let matched = (distance(a, start) < 1e-12 && distance(b, end) < 1e-12)
                    || (distance(a, end) < 1e-12 && distance(b, start) < 1e-12);
                assert!(
                    matched,
                    "{}: capsule from {a:?} to {b:?}, expected {start:?} to {end:?}",
                    segment.name
                );
            }
        }
    }
    // The soles lie on the floor: y = -0.0586 in the foot frame (sheet README §1).
    let foot = robot.links.iter().find(|l| l.name == "foot_r").unwrap();
    let urdf_rs::Geometry::Box { size } = &foot.collision[0].geometry else {
        panic!("the foot is a box");
    };
    let sole = foot.collision[0].origin.xyz[1] - 0.5 * size[1];
    assert!((sole + 0.0586).abs() < 1e-12, "sole at {sole}");
    // At the reference pose the pelvis origin is about 0.95 m above the floor.
    let frames = reference_pose_frames(&robot);
    let height = -(frames["foot_r"].translation[1] + sole);
    assert!((height - 0.95).abs() < 0.001, "pelvis height {height} m");
}

#[test]
fn the_urdf_says_it_is_generated_and_from_which_sheet() {
    let text = read_scene_file("body.urdf");
    let head: String = text.lines().take(8).collect::<Vec<_>>().join("\n");
    assert!(head.contains("generated by generate_human_body"), "{head}");
    assert!(head.contains(common::SHEET_LABEL), "{head}");
    assert!(head.contains("Scaling: none"), "{head}");
}
