//! The rules of the body files read back (`joints.toml`, `muscles.toml`): a file that breaks
//! one is refused with the file, the item, the field, the value and the rule.

use std::path::{Path, PathBuf};

use human_body::{JointSet, MuscleSet};

fn scene_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/human")
        .join(name)
}

fn committed(name: &str) -> String {
    std::fs::read_to_string(scene_file(name)).unwrap()
}

/// `text` with the first `from` replaced by `to`.
fn edited(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "`{from}` must occur");
    text.replacen(from, to, 1)
}

fn joints_refused(from: &str, to: &str) -> String {
    let text = edited(&committed("joints.toml"), from, to);
    JointSet::from_toml_str(&text, "joints.toml")
        .expect_err("the joints should be refused")
        .to_string()
}

fn muscles_refused(from: &str, to: &str) -> String {
    let text = edited(&committed("muscles.toml"), from, to);
    MuscleSet::from_toml_str(&text, "muscles.toml")
        .expect_err("the muscles should be refused")
        .to_string()
}

#[test]
fn the_committed_files_load() {
    assert_eq!(
        JointSet::load(&scene_file("joints.toml"))
            .unwrap()
            .joints
            .len(),
        13
    );
    assert_eq!(
        MuscleSet::load(&scene_file("muscles.toml"))
            .unwrap()
            .muscles
            .len(),
        70
    );
}

#[test]
fn unreadable_files_are_named() {
    let missing = Path::new("/nonexistent/joints.toml");
    assert!(
        JointSet::load(missing)
            .unwrap_err()
            .to_string()
            .starts_with("/nonexistent/joints.toml: cannot read: ")
    );
    assert!(
        MuscleSet::load(&missing.with_file_name("muscles.toml"))
            .unwrap_err()
            .to_string()
            .starts_with("/nonexistent/muscles.toml: cannot read: ")
    );
}

#[test]
fn unknown_fields_are_refused() {
    let message = joints_refused(
        "range_source = \"segments.torso",
        "range_sorce = \"segments.torso",
    );
    assert!(
        message.starts_with("joints.toml: not a joint-range file: ")
            && message.contains("unknown field `range_sorce`"),
        "{message}"
    );
    let message = muscles_refused("max_isometric_force_n = 1288.0", "max_force_n = 1288.0");
    assert!(
        message.starts_with("muscles.toml: not a muscle set: ")
            && message.contains("unknown field `max_force_n`"),
        "{message}"
    );
}

#[test]
fn joint_rules() {
    assert_eq!(
        joints_refused(
            "origin_in_parent_m = [-0.1007, 0.0815, 0.0]",
            "origin_in_parent_m = [nan, 0.0815, 0.0]"
        ),
        "joints.toml: joint lumbar `origin_in_parent_m[0]` = NaN: must lie in [-10, 10] m (a \
         point of a human body lies within 10 m of its link's origin)"
    );
    assert_eq!(
        joints_refused(
            "axis_in_parent = [0.0, 0.0, 1.0]",
            "axis_in_parent = [0.0, 0.0, 0.5]"
        ),
        "joints.toml: joint lumbar, rotation 1 `axis_in_parent` = [0.0, 0.0, 0.5] (length \
         0.5): must have unit length, to 1e-3"
    );
    assert_eq!(
        joints_refused(
            "axis_in_parent = [0.0, 0.0, 1.0]",
            "axis_in_parent = [0.0, 0.0, inf]"
        ),
        "joints.toml: joint lumbar, rotation 1 `axis_in_parent[2]` = inf: must lie in [-1, 1] \
         (a component of a unit axis)"
    );
    assert_eq!(
        joints_refused(
            "range_rad = [-1.5708, 1.5708]",
            "range_rad = [1.5708, -1.5708]"
        ),
        "joints.toml: joint lumbar, rotation 1 `range_rad[1]` = -1.5708: must not be below \
         the lower bound 1.5708 (a range is [lower, upper])"
    );
    assert_eq!(
        joints_refused(
            "range_rad = [-1.5708, 1.5708]",
            "range_rad = [-1e300, 1.5708]"
        ),
        "joints.toml: joint lumbar, rotation 1 `range_rad[0]` = -1e300: must lie in \
         [-6.283185307179586, 6.283185307179586] rad (a joint angle beyond a full turn is no \
         joint)"
    );
    assert_eq!(
        joints_refused("type = \"spherical\"", "type = \"revolute\""),
        "joints.toml: joint lumbar `rotation` = 3 tables: a revolute joint has 1"
    );
    assert_eq!(
        joints_refused("type = \"spherical\"", "type = \"ball\""),
        "joints.toml: joint lumbar `type` = \"ball\": must be \"spherical\" or \"revolute\""
    );
}

#[test]
fn muscle_rules() {
    assert_eq!(
        muscles_refused("body_mass_kg = 77.0", "body_mass_kg = inf"),
        "muscles.toml: top level `body_mass_kg` = inf: must lie in (0, 1000] kg (no human body)"
    );
    assert_eq!(
        muscles_refused("stature_m = 1.711", "stature_m = 0.0"),
        "muscles.toml: top level `stature_m` = 0: must lie in (0, 5] m (no human body)"
    );
    assert_eq!(
        muscles_refused(
            "max_isometric_force_n = 1288.0",
            "max_isometric_force_n = 1e300"
        ),
        "muscles.toml: muscle semimem_r `max_isometric_force_n` = 1e300: must lie in (0, 1e6] \
         N (no muscle is that strong)"
    );
    assert_eq!(
        muscles_refused(
            "optimal_fibre_length_m = 0.08",
            "optimal_fibre_length_m = -0.08"
        ),
        "muscles.toml: muscle semimem_r `optimal_fibre_length_m` = -0.08: must lie in (0, 10] m \
         (no muscle is that long)"
    );
    assert_eq!(
        muscles_refused(
            "tendon_slack_length_m = 0.359",
            "tendon_slack_length_m = 1e300"
        ),
        "muscles.toml: muscle semimem_r `tendon_slack_length_m` = 1e300: must lie in [0, 10] m \
         (no muscle is that long)"
    );
    assert_eq!(
        muscles_refused(
            "pennation_angle_at_optimal_rad = 0.2618",
            "pennation_angle_at_optimal_rad = 1.6"
        ),
        "muscles.toml: muscle semimem_r `pennation_angle_at_optimal_rad` = 1.6: must lie in [0, \
         π/2) rad (a fibre at π/2 or more pulls across the line of action)"
    );
    assert_eq!(
        muscles_refused(
            "max_contraction_velocity_lo_per_s = 10.0",
            "max_contraction_velocity_lo_per_s = nan"
        ),
        "muscles.toml: muscle semimem_r `max_contraction_velocity_lo_per_s` = NaN: must lie in \
         (0, 100] optimal lengths per second (no muscle shortens that fast)"
    );
}

#[test]
fn point_rules() {
    assert_eq!(
        muscles_refused(
            "position_m = [-0.1192, -0.09747, 0.07151]",
            "position_m = [-0.1192, -1e12, 0.07151]"
        ),
        "muscles.toml: muscle semimem_r, point 1 `position_m[1]` = -1000000000000: must lie in \
         [-10, 10] m (a point of a human body lies within 10 m of its link's origin)"
    );
    assert_eq!(
        muscles_refused(
            "range_rad = [-0.558505, 0.174533]",
            "range_rad = [0.174533, -0.558505]"
        ),
        "muscles.toml: muscle semimem_r, point 2 `range_rad[1]` = -0.558505: must not be below \
         the lower bound 0.174533 (a range is [lower, upper])"
    );
    // The first moving point: rect_fem_r's insertion.
    let message = muscles_refused(
        "coordinate_rad = [-2.0944, 0.1745]\nposition_m = [0.0014, 0.0014]",
        "coordinate_rad = [-2.0944, 0.1745]\nposition_m = [0.0014]",
    );
    assert!(
        message
            .ends_with("`z.position_m` = 1 elements: must have as many as `z.coordinate_rad` (2)"),
        "{message}"
    );
    let message = muscles_refused(
        "coordinate_rad = [-2.0944, 0.1745]\nposition_m = [0.0014, 0.0014]",
        "coordinate_rad = [0.1745, -2.0944]\nposition_m = [0.0014, 0.0014]",
    );
    assert!(
        message.ends_with(
            "`z.coordinate_rad[1]` = -2.0944: must not be below the coordinate before it, 0.1745 \
             (coordinates never decrease)"
        ),
        "{message}"
    );
    let message = muscles_refused(
        "coordinate_rad = [-2.0944, 0.1745]\nposition_m = [0.0014, 0.0014]",
        "coordinate_rad = []\nposition_m = []",
    );
    assert!(
        message.ends_with("`z.coordinate_rad` = 0 elements: a table needs at least one row"),
        "{message}"
    );
}
