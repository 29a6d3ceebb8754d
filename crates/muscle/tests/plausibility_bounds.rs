//! Upper bounds of plausibility on the magnitudes of a parameter file: a time constant above
//! 10 s, a force above 1e6 N or a length above 10 m is no muscle's, and is refused with the
//! file, the table, the field, the value and the reason; every committed parameter file lies
//! inside the bounds.

use std::path::{Path, PathBuf};

use muscle::ModelId;
use muscle::params::ParameterFile;
use muscle::registry::ModelOptions;

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

/// The HL2002 file with the value of `key` in table `[table]` replaced by `value`, built as
/// the model of `table`'s model (the file keeps its folder, so VEXAT finds its curves).
fn refused(table: &str, key: &str, value: &str) -> String {
    let path = models().join("catsoleus/hl2002.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut in_table = false;
    let mut replaced = 0;
    let edited: Vec<String> = text
        .lines()
        .map(|line| {
            if line.starts_with('[') {
                in_table = line == format!("[{table}]");
            }
            if in_table && line.starts_with(&format!("{key} =")) {
                replaced += 1;
                format!("{key} = {value}")
            } else {
                line.to_string()
            }
        })
        .collect();
    assert_eq!(replaced, 1, "[{table}] has one `{key}`");
    let file = ParameterFile::parse(&edited.join("\n"), &path).expect("parses");
    let model = table.split('.').next().unwrap();
    let id = ModelId::BUILTIN
        .into_iter()
        .find(|m| m.name() == model)
        .unwrap();
    match id.build(&file, &ModelOptions::default()) {
        Ok(_) => panic!("accepted [{table}] {key} = {value}"),
        Err(e) => e
            .to_string()
            .strip_prefix(&format!("{}: ", path.display()))
            .expect("the message names the file")
            .to_string(),
    }
}

const TIME: &str = "(0, 10] (a time constant above 10 s is no muscle's: muscles activate \
                    within tens of milliseconds)";
const FORCE: &str = "(0, 1e6] (a force above 1e6 N is no muscle's: the strongest develop a \
                     few thousand newtons)";
const LENGTH: &str = "(0, 10] (a length above 10 m is no muscle's)";

#[test]
fn absurd_time_constants_are_refused() {
    for (table, key) in [
        ("vexat", "activation_time_constant_s"),
        ("vexat", "deactivation_time_constant_s"),
        ("ehtm.activation", "time_constant_s"),
        ("mat156.activation_filter", "excitation_time_constant_s"),
        (
            "mat156.activation_filter",
            "activation_rise_time_constant_s",
        ),
        (
            "mat156.activation_filter",
            "activation_fall_time_constant_s",
        ),
    ] {
        assert_eq!(
            refused(table, key, "1e159"),
            format!("[{table}] `{key}` = 1e159 is outside {TIME}")
        );
    }
    // The bound itself is allowed; just above it is not.
    assert_eq!(
        refused("vexat", "activation_time_constant_s", "10.5"),
        format!("[vexat] `activation_time_constant_s` = 10.5 is outside {TIME}")
    );
}

#[test]
fn absurd_forces_are_refused() {
    for (table, key) in [
        ("vexat", "max_isometric_force_n"),
        ("ehtm", "maximum_isometric_force_along_tendon_n"),
        ("ehtm", "tendon_transition_force_n"),
        ("mat156", "peak_isometric_force_n"),
    ] {
        assert_eq!(
            refused(table, key, "1e300"),
            format!("[{table}] `{key}` = 1e300 is outside {FORCE}")
        );
    }
}

#[test]
fn absurd_lengths_are_refused() {
    for (table, key) in [
        ("vexat", "optimal_fibre_length_m"),
        ("vexat", "tendon_slack_length_m"),
        ("vexat", "initial_path_length_m"),
        ("ehtm", "optimal_fibre_length_along_tendon_m"),
        ("ehtm", "tendon_slack_length_m"),
        ("ehtm", "initial_path_length_m"),
        ("mat156", "optimal_length_along_tendon_m"),
        ("mat156", "initial_path_length_m"),
    ] {
        assert_eq!(
            refused(table, key, "1e300"),
            format!("[{table}] `{key}` = 1e300 is outside {LENGTH}")
        );
    }
}

/// Every committed parameter file of the cat soleus and the human muscles builds every model
/// it has a table for (all three for each).
#[test]
fn every_committed_parameter_file_is_inside_the_bounds() {
    let mut files = 0;
    for folder in ["catsoleus", "human"] {
        for entry in std::fs::read_dir(models().join(folder)).unwrap() {
            let path = entry.unwrap().path();
            let file = ParameterFile::load(&path).unwrap_or_else(|e| panic!("{e}"));
            for model in ModelId::BUILTIN {
                model
                    .build(&file, &ModelOptions::default())
                    .unwrap_or_else(|e| panic!("{e}"));
            }
            files += 1;
        }
    }
    assert_eq!(files, 4 + 35);
}
