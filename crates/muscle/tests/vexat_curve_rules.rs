//! The shape rules of the VEXAT curve files (`vexat.md` §3.2, §3.4): a curve file that breaks
//! one is refused with the file, the table, the field, the value and the rule.

use muscle::vexat::VexatCurves;

fn committed(animal: &str) -> String {
    let path = format!(
        "{}/../../models/vexat/curves_{animal}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The message for the committed feline curve file with the first `from` replaced by `to`.
fn refused(from: &str, to: &str) -> String {
    let text = committed("feline");
    assert!(text.contains(from), "`{from}` must occur");
    match VexatCurves::parse(&text.replacen(from, to, 1), "curves.toml") {
        Ok(_) => panic!("accepted with `{to}`"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_committed_curve_files_pass() {
    for animal in ["feline", "human"] {
        VexatCurves::parse(&committed(animal), format!("curves_{animal}.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn a_negative_ordinate_is_refused() {
    assert_eq!(
        refused(
            "0.000122046905203, 0.0001220608892654",
            "0.000122046905203, -0.0001220608892654"
        ),
        "curves.toml: [active_force_length] `control_point_y[1]` = -0.0001220608892654 is \
         outside [0, inf) (every VEXAT curve is a force or stiffness multiplier, never \
         negative: muscles and tendons only pull, vexat.md §3.4)"
    );
    assert!(
        refused("1.22070312969e-07", "-1.22070312969e-07").starts_with(
            "curves.toml: [tendon_stiffness] `control_point_y[1]` = -0.000000122070312969 is \
             outside [0, inf)"
        )
    );
}

#[test]
fn a_decreasing_force_velocity_curve_is_refused() {
    assert_eq!(
        refused("0.07272493564212", "0.02"),
        "curves.toml: [force_velocity] `control_point_y[7]` = 0.02 is outside \
         [0.02702702702703, inf), the ordinate before it (the curve never decreases: its \
         force grows with velocity or stretch, vexat.md §3.4)"
    );
    assert_eq!(
        refused(
            "end_slopes = [1.220703120267e-07, 0.24]",
            "end_slopes = [1.220703120267e-07, -0.24]"
        ),
        "curves.toml: [force_velocity] `end_slopes[1]` = -0.24 is outside [0, inf) (the \
         extrapolation continues the curve's trend: the curve never decreases: its force \
         grows with velocity or stretch)"
    );
}

#[test]
fn decreasing_passive_curves_are_refused() {
    // The first occurrence is in [proximal_titin.q0].
    assert_eq!(
        refused("0.2501166996103", "0.1"),
        "curves.toml: [proximal_titin.q0] `control_point_y[4]` = 0.1 is outside \
         [0.1252294527741, inf), the ordinate before it (the curve never decreases: its \
         force grows with velocity or stretch, vexat.md §3.4)"
    );
    assert!(refused("0.3113730843139", "0.1").starts_with(
        "curves.toml: [tendon_force_length] `control_point_y[4]` = 0.1 is outside \
             [0.1882567514616, inf)"
    ));
    assert!(refused("0.2500620959037", "0.1").starts_with(
        "curves.toml: [ecm_force_length] `control_point_y[4]` = 0.1 is outside \
             [0.1251221267026, inf)"
    ));
}

#[test]
fn an_increasing_compressive_curve_is_refused() {
    assert_eq!(
        refused("1.0, 0.203980088439", "1.0, 1.5"),
        "curves.toml: [compressive_force_length] `control_point_y[1]` = 1.5 is outside [0, 1], \
         the ordinate before it (the curve never increases: the compressive element pushes \
         harder as the CE shortens, vexat.md §3.4)"
    );
    assert_eq!(
        refused(
            "end_slopes = [-59.28445237171, 0.0]",
            "end_slopes = [59.28445237171, 0.0]"
        ),
        "curves.toml: [compressive_force_length] `end_slopes[0]` = 59.28445237171 is outside \
         (-inf, 0] (the extrapolation continues the curve's trend: the curve never increases: \
         the compressive element pushes harder as the CE shortens)"
    );
}

#[test]
fn end_values_off_the_curve_are_refused() {
    assert_eq!(
        refused(
            "end_values = [0.0001220703125, 1.234]",
            "end_values = [0.0001220703125, 1.2]"
        ),
        "curves.toml: [force_velocity] `end_values[1]` = 1.2 is outside 1.234 (the last \
         control ordinate: the curve is continuous at the domain's ends)"
    );
}
