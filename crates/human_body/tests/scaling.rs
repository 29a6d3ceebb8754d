//! Scaling follows the sheet's rules (README §5), with expected numbers worked out by hand.

mod common;

use common::sheet;
use human_body::{ScaleError, scale};

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-9 * b.abs().max(1.0),
        "{what}: {a} != {b}"
    );
}

#[test]
fn scaling_to_the_sheet_own_stature_and_mass_is_the_identity() {
    let sheet = sheet();
    let same = scale(&sheet, 1.711, 77.0).expect("scales");
    assert_eq!(same, sheet);
}

#[test]
fn mass_scales_masses_inertias_and_forces() {
    let sheet = sheet();
    // 88 kg: k = 88/77 = 8/7; forces x (8/7)^(2/3) = 1.0931... (ln(8/7) = 0.1335314,
    // x 2/3 = 0.0890209, exp = 1 + 0.0890209 + 0.0039624 + 0.0001176
    // + 0.0000026 = 1.0931035).
    let heavier = scale(&sheet, 1.711, 88.0).expect("scales");
    let thigh = heavier.segment("thigh_r").unwrap();
    close(thigh.mass_kg, 12.4608, "thigh mass 10.9032 x 8/7"); // 10.9032 / 7 = 1.5576, x 8
    close(
        thigh.inertia_about_com_kg_m2.ixx,
        0.184998 * 8.0 / 7.0,
        "thigh ixx",
    );
    assert!((thigh.inertia_about_com_kg_m2.ixx - 0.211426286).abs() < 1e-9);
    let forearm = heavier.segment("forearm_hand_r").unwrap();
    // Products of inertia scale like the moments: 0.0066672 x 8/7 = 0.0076196571.
    assert!((forearm.inertia_about_com_kg_m2.iyz - 0.0076196571).abs() < 1e-10);
    // Geometry is unchanged.
    assert_eq!(thigh.com_m, sheet.segment("thigh_r").unwrap().com_m);
    assert_eq!(thigh.length_m, 0.3959);
    let total: f64 = heavier.segments.iter().map(|s| s.mass_kg).sum();
    close(total, 88.0, "total mass");
    let soleus = heavier.muscle("soleus_r").unwrap();
    assert!((soleus.max_isometric_force_n - 3549.0 * 1.0931035).abs() < 1e-3);
    assert_eq!(soleus.optimal_fibre_length_m, 0.05);
    assert_eq!(soleus.tendon_slack_length_m, 0.25);
    assert_eq!(heavier.conventions.body_mass_kg, 88.0);
}

#[test]
fn stature_scales_lengths_and_inertias_but_not_masses() {
    let sheet = sheet();
    // 1.8821 m = 1.1 x 1.711 m: s = 1.1, inertias x 1.21, masses and forces unchanged.
    let taller = scale(&sheet, 1.8821, 77.0).expect("scales");
    let thigh = taller.segment("thigh_r").unwrap();
    close(thigh.length_m, 0.43549, "thigh length 0.3959 x 1.1");
    close(thigh.mass_kg, 10.9032, "thigh mass");
    close(
        thigh.inertia_about_com_kg_m2.ixx,
        0.22384758,
        "0.184998 x 1.21",
    );
    close(thigh.com_m[1], -0.1783342, "COM y -0.162122 x 1.1");
    let knee = taller
        .segment("shank_r")
        .unwrap()
        .joint
        .origin_in_parent_m()
        .unwrap();
    close(knee[1], -0.4354911, "knee origin y -0.395901 x 1.1");
    let soleus = taller.muscle("soleus_r").unwrap();
    close(soleus.optimal_fibre_length_m, 0.055, "l_opt 0.05 x 1.1");
    close(soleus.tendon_slack_length_m, 0.275, "l_ts 0.25 x 1.1");
    close(soleus.reference_pose_path_length_m, 0.32054, "0.2914 x 1.1");
    assert_eq!(soleus.max_isometric_force_n, 3549.0);
    assert_eq!(soleus.pennation_angle_at_optimal_rad, 0.43633);
    // Angles (ranges, table coordinates) stay; tabulated positions scale.
    let rect_fem = taller.muscle("rect_fem_r").unwrap();
    let given = sheet.muscle("rect_fem_r").unwrap();
    for (p, q) in rect_fem.points.iter().zip(&given.points) {
        if let (human_body::sheet::PointKind::Moving(a), human_body::sheet::PointKind::Moving(b)) =
            (&p.kind, &q.kind)
        {
            assert_eq!(a.tables[0].coordinate_rad, b.tables[0].coordinate_rad);
            close(
                a.tables[0].position_m[0],
                b.tables[0].position_m[0] * 1.1,
                "table x",
            );
        }
    }
}

#[test]
fn invalid_sizes_are_errors() {
    let sheet = sheet();
    assert_eq!(scale(&sheet, -1.0, 77.0), Err(ScaleError::Stature(-1.0)));
    assert!(matches!(
        scale(&sheet, 1.75, f64::NAN),
        Err(ScaleError::Mass(m)) if m.is_nan()
    ));
    assert_eq!(scale(&sheet, 1.75, 0.0), Err(ScaleError::Mass(0.0)));
}
