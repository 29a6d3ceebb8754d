//! At the reference pose (every joint angle 0) every muscle's path, computed in f64 from the
//! committed URDF's joint origins and the committed `muscles.toml`, has the sheet's
//! `reference_pose_path_length_m` to within 1 mm.

mod common;

use common::{committed_robot, distance, read_scene_file, reference_pose_frames, sheet};
use human_body::{MusclePoint, MuscleSet};

/// Path length at the reference pose: conditional points count only when 0 lies in their
/// range; moving points sit where their tables put them at coordinate 0.
fn reference_length(
    muscle: &human_body::muscle_set::MuscleLine,
    frames: &std::collections::HashMap<String, common::Frame>,
) -> f64 {
    let points: Vec<[f64; 3]> = muscle
        .points
        .iter()
        .filter(|p| p.is_active(0.0))
        .map(|p| frames[p.link()].apply(p.position_at(0.0)))
        .collect();
    points.windows(2).map(|w| distance(w[0], w[1])).sum()
}

#[test]
fn every_reference_path_length_matches_the_sheet_within_a_millimetre() {
    let robot = committed_robot();
    let frames = reference_pose_frames(&robot);
    let set = MuscleSet::from_toml_str(&read_scene_file("muscles.toml"), "muscles.toml")
        .expect("muscles.toml reads");
    assert_eq!(set.muscles.len(), 70);
    let mut mismatches = Vec::new();
    let mut largest = (0.0_f64, String::new());
    for muscle in &set.muscles {
        let length = reference_length(muscle, &frames);
        let error = length - muscle.reference_pose_path_length_m;
        if error.abs() > largest.0.abs() {
            largest = (error, muscle.name.clone());
        }
        if error.abs() > 0.001 {
            mismatches.push(format!(
                "{}: {length:.5} m computed, {:.5} m in the sheet ({:+.2} mm)",
                muscle.name,
                muscle.reference_pose_path_length_m,
                error * 1000.0
            ));
        }
    }
    println!(
        "largest reference path length difference: {:+.3} mm ({})",
        largest.0 * 1000.0,
        largest.1
    );
    assert!(
        mismatches.is_empty(),
        "muscles off by more than 1 mm:\n{}",
        mismatches.join("\n")
    );
}

#[test]
fn muscle_set_carries_the_sheet_architecture_and_points() {
    let sheet = sheet();
    let set = MuscleSet::from_toml_str(&read_scene_file("muscles.toml"), "muscles.toml")
        .expect("muscles.toml reads");
    assert_eq!(set.muscles.len(), sheet.muscles.len());
    let link_names: Vec<String> = committed_robot()
        .links
        .iter()
        .map(|l| l.name.clone())
        .collect();
    for (line, muscle) in set.muscles.iter().zip(&sheet.muscles) {
        assert_eq!(line.name, muscle.name);
        assert_eq!(line.max_isometric_force_n, muscle.max_isometric_force_n);
        assert_eq!(line.optimal_fibre_length_m, muscle.optimal_fibre_length_m);
        assert_eq!(line.tendon_slack_length_m, muscle.tendon_slack_length_m);
        assert_eq!(
            line.pennation_angle_at_optimal_rad,
            muscle.pennation_angle_at_optimal_rad
        );
        assert_eq!(
            line.max_contraction_velocity_lo_per_s,
            muscle.max_contraction_velocity_lo_per_s.unwrap_or(10.0)
        );
        assert_eq!(
            line.reference_pose_path_length_m,
            muscle.reference_pose_path_length_m
        );
        assert_eq!(line.points.len(), muscle.points.len(), "{}", muscle.name);
        for (point, given) in line.points.iter().zip(&muscle.points) {
            assert_eq!(point.link(), given.segment);
            assert!(link_names.iter().any(|n| n == point.link()));
            match point {
                MusclePoint::Fixed { position_m, .. }
                | MusclePoint::Conditional { position_m, .. }
                | MusclePoint::Moving { position_m, .. } => {
                    assert_eq!(*position_m, given.position_m, "{}", muscle.name);
                }
            }
            // A moving point's tables at 0 give its listed position (rounded to 1 µm there).
            assert!(
                distance(point.position_at(0.0), given.position_m) < 1e-6,
                "{}",
                muscle.name
            );
        }
    }
    // The sheet's architecture of two muscles, as its README table gives it.
    let soleus = set.muscle("soleus_l").unwrap();
    assert_eq!(
        (
            soleus.max_isometric_force_n,
            soleus.optimal_fibre_length_m,
            soleus.tendon_slack_length_m
        ),
        (3549.0, 0.05, 0.25)
    );
    let scm = set.muscle("stern_mast_r").unwrap();
    assert_eq!(scm.max_isometric_force_unscaled_n, Some(68.95));
    assert!(scm.max_contraction_velocity_note.is_some());

    // 24 conditional points, each switched by a hip or knee coordinate.
    let conditional: Vec<&MusclePoint> = set
        .muscles
        .iter()
        .flat_map(|m| &m.points)
        .filter(|p| matches!(p, MusclePoint::Conditional { .. }))
        .collect();
    assert_eq!(conditional.len(), 24);
    for point in conditional {
        let coordinate = point.coordinate().unwrap();
        assert!(set.coordinates.iter().any(|c| c.name == coordinate));
    }
}

#[test]
fn quadriceps_insertions_move_with_the_knee() {
    let set = MuscleSet::from_toml_str(&read_scene_file("muscles.toml"), "muscles.toml")
        .expect("muscles.toml reads");
    let mut moving = 0;
    for muscle in &set.muscles {
        for point in &muscle.points {
            if let MusclePoint::Moving {
                link,
                coordinate,
                joint,
                ..
            } = point
            {
                moving += 1;
                assert!(
                    ["rect_fem", "vas_med", "vas_int", "vas_lat"]
                        .iter()
                        .any(|q| muscle.name.starts_with(q)),
                    "{}",
                    muscle.name
                );
                assert_eq!(*link, format!("shank_{}", muscle.side));
                assert_eq!(*coordinate, format!("knee_angle_{}", muscle.side));
                assert_eq!(*joint, format!("knee_{}", muscle.side));
                // At 90° of flexion the insertion lies posterior of where it is at 0
                // (x falls from about 0.06 m to about 0.03 m in the shank frame).
                let straight = point.position_at(0.0);
                let bent = point.position_at(-std::f64::consts::FRAC_PI_2);
                assert!(bent[0] < straight[0] - 0.02, "{}: {bent:?}", muscle.name);
            }
        }
    }
    assert_eq!(moving, 8);
    // Linear interpolation between knots: rect_fem_r x at the mid-point of the knots
    // -0.174533 (0.0534299) and 0 (0.0617576).
    let rect_fem = set.muscle("rect_fem_r").unwrap();
    let point = rect_fem
        .points
        .iter()
        .find(|p| matches!(p, MusclePoint::Moving { .. }))
        .unwrap();
    let x = point.position_at(-0.0872665)[0];
    assert!((x - 0.5 * (0.0534299 + 0.0617576)).abs() < 1e-9, "{x}");
}
