//! The rules a URDF must satisfy before `rapier3d-urdf` builds bodies and joints from it, which
//! it does without checking (a joint naming a missing link panics inside it; a negative mass
//! gives a body that accelerates against the forces on it).
//!
//! * Link names and joint names are unique.
//! * Every joint names a parent and a child link of the file, different links, and no link is
//!   the child of two joints; following the joints from child to parent never returns to a
//!   link already passed (the links form a forest).
//! * Every number lies within ±[`MAX_MAGNITUDE`] (Rapier computes in `f32`, which turns 1e39
//!   into infinity and keeps no millimetre beyond 1e4 m; no rig or body comes near).
//! * Every link's mass is finite and non-negative. A link of mass 0 is a frame: its inertia
//!   must be 0 too. A link with mass has an inertia matrix whose principal moments are finite
//!   and positive and satisfy the triangle inequality (each at most the sum of the other two,
//!   as for every physical body), to a relative tolerance of [`TRIANGLE_TOLERANCE`].
//! * Every origin (of a joint, an inertial, a collision shape) has finite `xyz` and `rpy`; a
//!   collision shape's sizes are finite and positive (a capsule's length may be 0, a mesh's
//!   scale is finite).
//! * A revolute, continuous, prismatic or planar joint's axis is finite and not zero; a
//!   revolute or prismatic joint's limits are finite with `lower <= upper`, its `effort` and
//!   `velocity` finite and non-negative.

use std::collections::HashMap;
use std::path::Path;

use muscle::error::readable_number;
use nalgebra::Matrix3;

use super::SkeletonError;

/// Relative tolerance of the triangle inequality of the principal moments of inertia: a moment
/// may exceed the sum of the other two by this fraction of that sum (rounded inertias of thin
/// rods and plates sit on the bound).
pub const TRIANGLE_TOLERANCE: f64 = 1e-6;

/// The largest magnitude of any number of a URDF: lengths (m), masses (kg), inertias (kg m²),
/// limits, efforts and velocities.
pub const MAX_MAGNITUDE: f64 = 1e6;

/// Whether `value` is finite and within ±[`MAX_MAGNITUDE`].
fn bounded(value: f64) -> bool {
    value.is_finite() && value.abs() <= MAX_MAGNITUDE
}

/// Checks `robot`, read from `file`, against the rules of this module.
pub(crate) fn check(robot: &urdf_rs::Robot, file: &Path) -> Result<(), SkeletonError> {
    let invalid = |element: String, problem: String| SkeletonError::Invalid {
        file: file.to_path_buf(),
        element,
        problem,
    };
    let mut links: HashMap<&str, usize> = HashMap::new();
    for (index, link) in robot.links.iter().enumerate() {
        if links.insert(link.name.as_str(), index).is_some() {
            return Err(invalid(
                format!("link `{}`", link.name),
                "the name is used by two links".to_string(),
            ));
        }
        check_origin(&link.inertial.origin)
            .and_then(|()| check_inertial(&link.inertial))
            .map_err(|problem| invalid(format!("link `{}` <inertial>", link.name), problem))?;
        for (k, collision) in link.collision.iter().enumerate() {
            check_origin(&collision.origin)
                .and_then(|()| check_geometry(&collision.geometry))
                .map_err(|problem| {
                    invalid(format!("link `{}` <collision> {k}", link.name), problem)
                })?;
        }
    }
    let mut joint_names: HashMap<&str, ()> = HashMap::new();
    let mut parent_of: HashMap<&str, (&str, &str)> = HashMap::new();
    for joint in &robot.joints {
        let element = || format!("joint `{}`", joint.name);
        if joint_names.insert(joint.name.as_str(), ()).is_some() {
            return Err(invalid(
                element(),
                "the name is used by two joints".to_string(),
            ));
        }
        check_origin(&joint.origin)
            .and_then(|()| check_axis_and_limits(joint))
            .map_err(|problem| invalid(element(), problem))?;
        for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
            if !links.contains_key(link.as_str()) {
                return Err(invalid(
                    element(),
                    format!("its {role} link `{link}` is not a link of the file"),
                ));
            }
        }
        if joint.parent.link == joint.child.link {
            return Err(invalid(
                element(),
                format!(
                    "link `{}` is both its parent and its child",
                    joint.child.link
                ),
            ));
        }
        if let Some((other, _)) = parent_of.insert(
            joint.child.link.as_str(),
            (joint.name.as_str(), joint.parent.link.as_str()),
        ) {
            return Err(invalid(
                element(),
                format!(
                    "link `{}` is already the child of joint `{other}`",
                    joint.child.link
                ),
            ));
        }
    }
    // Each link has at most one parent: a walk towards the root that takes more steps than
    // there are links has gone round a loop.
    for joint in &robot.joints {
        let mut link = joint.child.link.as_str();
        for _ in 0..=robot.links.len() {
            match parent_of.get(link) {
                Some((_, parent)) => link = parent,
                None => break,
            }
        }
        if parent_of.contains_key(link) {
            return Err(invalid(
                format!("joint `{}`", joint.name),
                "the joints form a loop: a link is its own ancestor".to_string(),
            ));
        }
    }
    Ok(())
}

/// The rule for an `<origin>`: finite `xyz` and `rpy`; the problem in words otherwise.
fn check_origin(origin: &urdf_rs::Pose) -> Result<(), String> {
    for (name, values) in [("xyz", &origin.xyz), ("rpy", &origin.rpy)] {
        if values.iter().any(|v| !bounded(*v)) {
            let [a, b, c] = values.map(readable_number);
            return Err(format!(
                "<origin {name}=\"{a} {b} {c}\">: an origin must be finite, within ±1e6"
            ));
        }
    }
    Ok(())
}

/// The rule for a collision shape's sizes; the problem in words otherwise.
fn check_geometry(geometry: &urdf_rs::Geometry) -> Result<(), String> {
    use urdf_rs::Geometry;
    let positive = |name: &str, value: f64| match bounded(value) && value > 0.0 {
        true => Ok(()),
        false => Err(format!(
            "{name} = {}: a collision shape's sizes must be finite and positive, at most \
             1e6 m",
            readable_number(value)
        )),
    };
    match geometry {
        Geometry::Box { size } => size.iter().try_for_each(|&v| positive("<box> size", v)),
        Geometry::Cylinder { radius, length } => {
            positive("<cylinder> radius", *radius)?;
            positive("<cylinder> length", *length)
        }
        Geometry::Capsule { radius, length } => {
            positive("<capsule> radius", *radius)?;
            match bounded(*length) && *length >= 0.0 {
                true => Ok(()),
                false => Err(format!(
                    "<capsule> length = {length}: a capsule's length must be finite and \
                     non-negative, at most 1e6 m"
                )),
            }
        }
        Geometry::Sphere { radius } => positive("<sphere> radius", *radius),
        Geometry::Mesh { scale, .. } => match scale {
            Some(scale) if scale.iter().any(|v| !bounded(*v)) => {
                let [a, b, c] = scale.map(readable_number);
                Err(format!(
                    "<mesh scale=\"{a} {b} {c}\">: a mesh's scale must be finite, within ±1e6"
                ))
            }
            _ => Ok(()),
        },
    }
}

/// The rules for a joint's axis and limits; the problem in words otherwise.
fn check_axis_and_limits(joint: &urdf_rs::Joint) -> Result<(), String> {
    use urdf_rs::JointType;
    let has_axis = matches!(
        joint.joint_type,
        JointType::Revolute | JointType::Continuous | JointType::Prismatic | JointType::Planar
    );
    let [x, y, z] = *joint.axis.xyz;
    if has_axis && !([x, y, z].iter().all(|v| v.is_finite()) && [x, y, z] != [0.0; 3]) {
        return Err(format!(
            "<axis xyz=\"{x} {y} {z}\">: a joint's axis must be finite and not zero"
        ));
    }
    if !matches!(joint.joint_type, JointType::Revolute | JointType::Prismatic) {
        return Ok(());
    }
    let limit = &joint.limit;
    let (lower, upper) = (limit.lower, limit.upper);
    if !(bounded(lower) && bounded(upper) && lower <= upper) {
        let (lower, upper) = (readable_number(lower), readable_number(upper));
        return Err(format!(
            "<limit lower=\"{lower}\" upper=\"{upper}\">: limits must be finite with lower <= \
             upper, within ±1e6"
        ));
    }
    for (name, value) in [("effort", limit.effort), ("velocity", limit.velocity)] {
        if !(bounded(value) && value >= 0.0) {
            let value = readable_number(value);
            return Err(format!(
                "<limit {name}=\"{value}\">: a limit's {name} must be finite and non-negative, \
                 at most 1e6"
            ));
        }
    }
    Ok(())
}

/// The mass and inertia rules for one link; the problem in words otherwise.
fn check_inertial(inertial: &urdf_rs::Inertial) -> Result<(), String> {
    let mass = inertial.mass.value;
    let i = &inertial.inertia;
    let entries = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if !bounded(mass) || mass < 0.0 {
        return Err(format!(
            "mass = {} kg: masses must be finite and non-negative, at most 1e6 kg",
            readable_number(mass)
        ));
    }
    if let Some(value) = entries.iter().find(|v| !bounded(**v)) {
        return Err(format!(
            "inertia entry = {}: inertia entries must be finite, within ±1e6 kg m²",
            readable_number(*value)
        ));
    }
    if mass == 0.0 {
        return match entries.iter().any(|&v| v != 0.0) {
            true => Err(
                "mass = 0 kg with a non-zero inertia: a link of mass 0 is a frame, its inertia 0"
                    .to_string(),
            ),
            false => Ok(()),
        };
    }
    let matrix = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    let mut moments: Vec<f64> = matrix.symmetric_eigenvalues().iter().copied().collect();
    moments.sort_by(f64::total_cmp);
    let [smallest, middle, largest] = [moments[0], moments[1], moments[2]];
    if smallest <= 0.0 {
        return Err(format!(
            "principal moments of inertia {smallest:.6e}, {middle:.6e}, {largest:.6e} kg m²: \
             a link with mass needs positive principal moments"
        ));
    }
    let sum = smallest + middle;
    if largest > sum * (1.0 + TRIANGLE_TOLERANCE) {
        return Err(format!(
            "principal moments of inertia {smallest:.6e}, {middle:.6e}, {largest:.6e} kg m²: \
             the largest exceeds the sum of the other two (no body has such an inertia)"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inertial(mass: f64, diagonal: [f64; 3], ixy: f64) -> urdf_rs::Inertial {
        let mut inertial = urdf_rs::Inertial::default();
        inertial.mass.value = mass;
        inertial.inertia.ixx = diagonal[0];
        inertial.inertia.iyy = diagonal[1];
        inertial.inertia.izz = diagonal[2];
        inertial.inertia.ixy = ixy;
        inertial
    }

    #[test]
    fn physical_inertias_pass() {
        // A solid cube, and a frame (no mass, no inertia).
        assert_eq!(check_inertial(&inertial(1.0, [1e-3; 3], 0.0)), Ok(()));
        assert_eq!(check_inertial(&inertial(0.0, [0.0; 3], 0.0)), Ok(()));
        // A thin plate: Izz = Ixx + Iyy exactly.
        assert_eq!(check_inertial(&inertial(2.0, [1.0, 2.0, 3.0], 0.0)), Ok(()));
    }

    #[test]
    fn unphysical_inertias_are_refused() {
        let problem = |i| check_inertial(&i).unwrap_err();
        assert!(problem(inertial(-1.0, [1.0; 3], 0.0)).contains("mass = -1 kg"));
        assert!(problem(inertial(f64::NAN, [1.0; 3], 0.0)).contains("mass = NaN"));
        assert!(problem(inertial(1.0, [1.0, 1.0, 3.0], 0.0)).contains("exceeds the sum"));
        assert!(problem(inertial(1.0, [1.0, 1.0, -1.0], 0.0)).contains("positive principal"));
        // Off-diagonal terms count: [[1, 2], [2, 1]] has the eigenvalues 3 and −1.
        assert!(problem(inertial(1.0, [1.0, 1.0, 1.0], 2.0)).contains("positive principal"));
        assert!(problem(inertial(0.0, [1.0, 1.0, 1.0], 0.0)).contains("a link of mass 0"));
    }
}
