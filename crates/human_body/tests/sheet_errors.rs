//! Bad sheets are errors that name the file and the JSON path, not panics.

mod common;

use std::path::Path;

use common::sheet_file;
use human_body::{Sheet, SheetError};

fn sheet_text() -> String {
    std::fs::read_to_string(sheet_file()).expect("the sheet reads")
}

fn error_of(text: &str) -> String {
    match Sheet::from_json_str(text, Path::new("edited.json")) {
        Ok(_) => panic!("the edited sheet was accepted"),
        Err(error) => error.to_string(),
    }
}

/// `text` with the first occurrence of `from` after `anchor` replaced by `to`.
fn replace_after(text: &str, anchor: &str, from: &str, to: &str) -> String {
    let start = text.find(anchor).expect("anchor in the sheet");
    let at = start + text[start..].find(from).expect("text after the anchor");
    format!("{}{to}{}", &text[..at], &text[at + from.len()..])
}

#[test]
fn the_shared_sheet_reads() {
    let sheet = Sheet::load(&sheet_file()).expect("reads");
    assert_eq!(sheet.segments.len(), 14);
    assert_eq!(sheet.muscles.len(), 70);
    assert_eq!(sheet.segments[0].name, "pelvis");
    // The 18 neck muscles have NaN maximum contraction velocities in the sheet.
    let missing = sheet
        .muscles
        .iter()
        .filter(|m| m.max_contraction_velocity_lo_per_s.is_none())
        .count();
    assert_eq!(missing, 18);
}

#[test]
fn a_missing_segment_field_names_file_segment_and_field() {
    let text = replace_after(&sheet_text(), "\"thigh_r\": {", "\"mass_kg\"", "\"mass\"");
    let message = error_of(&text);
    assert!(
        message.starts_with("edited.json: segments.thigh_r:"),
        "{message}"
    );
    assert!(message.contains("missing field `mass_kg`"), "{message}");
}

#[test]
fn a_missing_joint_field_names_the_joint_path() {
    let text = replace_after(
        &sheet_text(),
        "\"name\": \"knee_r\"",
        "\"axis_in_parent\"",
        "\"axis\"",
    );
    let message = error_of(&text);
    assert!(
        message.starts_with("edited.json: segments.shank_r.joint:"),
        "{message}"
    );
    assert!(message.contains("axis_in_parent"), "{message}");
}

#[test]
fn a_missing_range_names_the_range_path() {
    let text = replace_after(
        &sheet_text(),
        "\"name\": \"hip_l\"",
        "\"adduction\": [",
        "\"abduction\": [",
    );
    let message = error_of(&text);
    assert!(
        message.contains("segments.thigh_l.joint.range_rad"),
        "{message}"
    );
}

#[test]
fn a_bad_muscle_point_names_the_muscle_and_point() {
    let text = replace_after(
        &sheet_text(),
        "\"name\": \"soleus_r\"",
        "\"segment\": \"shank_r\"",
        "\"segment\": \"shin_r\"",
    );
    let message = error_of(&text);
    assert!(
        message.contains("muscles[15] (soleus_r).points[0].segment"),
        "{message}"
    );
    let text = replace_after(
        &sheet_text(),
        "\"name\": \"soleus_r\"",
        "\"position_m\"",
        "\"location\"",
    );
    let message = error_of(&text);
    assert!(
        message.contains("muscles[15] (soleus_r).points[0]"),
        "{message}"
    );
    assert!(message.contains("missing field `position_m`"), "{message}");
}

#[test]
fn a_required_nan_is_reported() {
    let text = replace_after(&sheet_text(), "\"pelvis\": {", "8.6009", "NaN");
    let message = error_of(&text);
    assert!(message.contains("segments.pelvis"), "{message}");
}

#[test]
fn syntax_errors_and_missing_files_are_typed() {
    let error = Sheet::from_json_str("{", Path::new("broken.json")).unwrap_err();
    assert!(matches!(error, SheetError::Json { .. }), "{error}");
    assert!(error.to_string().starts_with("broken.json: not valid JSON"));
    let error = Sheet::from_json_str("{\"title\": \"t\"}", Path::new("short.json")).unwrap_err();
    assert!(error.to_string().contains("missing field"), "{error}");
    let error = Sheet::load(Path::new("/nonexistent.json")).unwrap_err();
    assert!(matches!(error, SheetError::Read { .. }));
}
