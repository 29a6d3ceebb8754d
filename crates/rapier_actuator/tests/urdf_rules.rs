//! A URDF that `rapier3d-urdf` would panic on, or build into bodies no physics can move, is
//! refused by `Skeleton::load` with the file, the element and the rule.

use rapier_actuator::skeleton::{JointModel, Skeleton, SkeletonError};
use rapier3d::prelude::*;

const CUBE: &str = r#"<inertial><mass value="1.0"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>"#;

/// A URDF of the links (name, inertial XML) and joints (name, parent, child).
fn urdf(links: &[(&str, &str)], joints: &[(&str, &str, &str)]) -> String {
    let mut text = String::from("<?xml version=\"1.0\"?>\n<robot name=\"r\">\n");
    for (name, inertial) in links {
        text.push_str(&format!("  <link name=\"{name}\">{inertial}</link>\n"));
    }
    for (name, parent, child) in joints {
        text.push_str(&format!(
            "  <joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/>\
             <child link=\"{child}\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"
        ));
    }
    text.push_str("</robot>\n");
    text
}

fn load(text: &str) -> Result<Skeleton, SkeletonError> {
    let dir = tempfile::tempdir().expect("temporary directory");
    let file = dir.path().join("body.urdf");
    std::fs::write(&file, text).expect("writes");
    for joint_model in [JointModel::Impulse, JointModel::Multibody] {
        let result = Skeleton::load(
            &file,
            joint_model,
            true,
            &mut RigidBodySet::new(),
            &mut ColliderSet::new(),
            &mut ImpulseJointSet::new(),
            &mut MultibodyJointSet::new(),
        );
        if joint_model == JointModel::Multibody {
            return result;
        }
        result?;
    }
    unreachable!("the loop returns")
}

fn refused(text: &str) -> String {
    match load(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_valid_chain_loads() {
    let skeleton = load(&urdf(
        &[("a", CUBE), ("b", CUBE), ("c", "")],
        &[("ab", "a", "b"), ("bc", "b", "c")],
    ))
    .expect("a valid chain, with a frame link");
    assert_eq!(skeleton.links().len(), 3);
    assert_eq!(skeleton.joints().len(), 2);
}

#[test]
fn a_joint_to_a_missing_link_is_refused_not_a_panic() {
    // rapier3d-urdf 0.36 panics here (`no entry found for key`).
    let message = refused(&urdf(&[("a", CUBE)], &[("ab", "ghost", "a")]));
    assert!(message.contains("body.urdf: joint `ab`"), "{message}");
    assert!(
        message.contains("parent link `ghost` is not a link"),
        "{message}"
    );
    let message = refused(&urdf(&[("a", CUBE)], &[("ab", "a", "ghost")]));
    assert!(message.contains("child link `ghost`"), "{message}");
}

#[test]
fn graph_rules() {
    let message = refused(&urdf(&[("a", CUBE), ("a", CUBE)], &[]));
    assert!(
        message.contains("link `a`: the name is used by two links"),
        "{message}"
    );
    let message = refused(&urdf(
        &[("a", CUBE), ("b", CUBE), ("c", CUBE)],
        &[("j", "a", "b"), ("j", "a", "c")],
    ));
    assert!(
        message.contains("joint `j`: the name is used by two joints"),
        "{message}"
    );
    let message = refused(&urdf(
        &[("a", CUBE), ("b", CUBE), ("c", CUBE)],
        &[("ab", "a", "b"), ("cb", "c", "b")],
    ));
    assert!(
        message.contains("already the child of joint `ab`"),
        "{message}"
    );
    let message = refused(&urdf(&[("a", CUBE)], &[("aa", "a", "a")]));
    assert!(
        message.contains("both its parent and its child"),
        "{message}"
    );
    let message = refused(&urdf(
        &[("a", CUBE), ("b", CUBE)],
        &[("ab", "a", "b"), ("ba", "b", "a")],
    ));
    assert!(message.contains("loop"), "{message}");
}

#[test]
fn masses_and_inertias_must_be_physical() {
    let with = |mass: &str, izz: &str| {
        format!(
            r#"<inertial><mass value="{mass}"/>
            <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="{izz}"/></inertial>"#
        )
    };
    let message = refused(&urdf(&[("a", &with("-2", "1"))], &[]));
    assert!(
        message.contains("link `a` <inertial>: mass = -2 kg"),
        "{message}"
    );
    let message = refused(&urdf(&[("a", &with("NaN", "1"))], &[]));
    assert!(message.contains("mass = NaN kg"), "{message}");
    let message = refused(&urdf(&[("a", &with("1", "inf"))], &[]));
    assert!(message.contains("must be finite"), "{message}");
    // Principal moments 1, 1, 2.5: 2.5 > 1 + 1.
    let message = refused(&urdf(&[("a", &with("1", "2.5"))], &[]));
    assert!(
        message.contains("exceeds the sum of the other two"),
        "{message}"
    );
    let message = refused(&urdf(&[("a", &with("1", "0"))], &[]));
    assert!(message.contains("positive principal moments"), "{message}");
    // Magnitudes that Rapier's f32 would make infinite, or that no body has.
    let message = refused(&urdf(&[("a", &with("1e300", "1"))], &[]));
    assert!(
        message.contains("mass = 1e300 kg: masses must be finite and non-negative, at most 1e6 kg"),
        "{message}"
    );
    let message = refused(&urdf(&[("a", &with("1", "1e39"))], &[]));
    assert!(message.contains("inertia entry = 1e39"), "{message}");
    // 1, 1, 2 is a thin disc about its axis: allowed.
    load(&urdf(&[("a", &with("1", "2"))], &[])).expect("a thin disc");
}

#[test]
fn unparsable_xml_is_an_error_with_its_source() {
    let error = load("<robot name=\"r\"><link name=\"a\">").expect_err("not XML");
    assert!(error.to_string().contains("not a valid URDF"), "{error}");
    assert!(std::error::Error::source(&error).is_some());
}

/// The benchmark rig with `from` replaced by `to` (found by the parser property tests of
/// `musclebench`: each was accepted, the non-finite ones making every pose NaN).
fn rig_with(from: &str, to: &str) -> String {
    let rig = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/benchmark/rig.urdf"
    ))
    .expect("the rig reads");
    assert!(rig.contains(from), "the rig has {from}");
    rig.replacen(from, to, 1)
}

#[test]
fn origins_axes_limits_and_shapes_must_be_meaningful() {
    load(&rig_with("", "")).expect("the rig loads");
    let cases = [
        (
            r#"<origin xyz="0 0 0" rpy="0 0 0"/>"#,
            r#"<origin xyz="nan 0 0" rpy="0 0 0"/>"#,
            r#"joint `slide`: <origin xyz="NaN 0 0">: an origin must be finite"#,
        ),
        (
            r#"<origin xyz="0 0 0" rpy="0 0 0"/>"#,
            r#"<origin xyz="0 0 0" rpy="0 inf 0"/>"#,
            r#"joint `slide`: <origin rpy="0 inf 0">"#,
        ),
        (
            r#"<origin xyz="0.005 0 0"/>"#,
            r#"<origin xyz="0.005 -inf 0"/>"#,
            r#"link `carriage` <collision> 0: <origin xyz="0.005 -inf 0">"#,
        ),
        (
            r#"<box size="0.01 0.02 0.02"/>"#,
            r#"<box size="0.01 -0.02 0.02"/>"#,
            "link `carriage` <collision> 0: <box> size = -0.02: a collision shape's sizes must \
             be finite and positive",
        ),
        (
            r#"<box size="0.01 0.02 0.02"/>"#,
            r#"<box size="0.01 NaN 0.02"/>"#,
            "<box> size = NaN",
        ),
        (
            r#"<axis xyz="1 0 0"/>"#,
            r#"<axis xyz="0 0 0"/>"#,
            r#"joint `slide`: <axis xyz="0 0 0">: a joint's axis must be finite and not zero"#,
        ),
        (
            r#"<axis xyz="1 0 0"/>"#,
            r#"<axis xyz="1 nan 0"/>"#,
            r#"<axis xyz="1 NaN 0">"#,
        ),
        (
            r#"lower="-0.1" upper="0.1""#,
            r#"lower="0.1" upper="-0.1""#,
            r#"joint `slide`: <limit lower="0.1" upper="-0.1">: limits must be finite with lower <= upper"#,
        ),
        (
            r#"lower="-0.1" upper="0.1""#,
            r#"lower="-inf" upper="0.1""#,
            r#"<limit lower="-inf" upper="0.1">"#,
        ),
        (
            r#"<origin xyz="0 0 0" rpy="0 0 0"/>"#,
            r#"<origin xyz="2e6 0 0" rpy="0 0 0"/>"#,
            r#"joint `slide`: <origin xyz="2000000 0 0">: an origin must be finite, within ±1e6"#,
        ),
        (
            r#"<box size="0.01 0.02 0.02"/>"#,
            r#"<box size="0.01 1e300 0.02"/>"#,
            "must be finite and positive, at most 1e6 m",
        ),
        (
            r#"effort="1000""#,
            r#"effort="-0.5""#,
            r#"<limit effort="-0.5">: a limit's effort must be finite and non-negative"#,
        ),
        (
            r#"velocity="1""#,
            r#"velocity="-1""#,
            r#"<limit velocity="-1">"#,
        ),
    ];
    for (from, to, expected) in cases {
        let message = refused(&rig_with(from, to));
        assert!(message.contains(expected), "{to}: {message}");
        assert!(message.contains("body.urdf: "), "{message}");
    }
}
