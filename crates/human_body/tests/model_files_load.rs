//! Every committed parameter file of `models/human` loads with the three readers of the `muscle`
//! crate, builds every model through the registry, and each model starts and steps at the
//! file's initial path length.

mod common;

use common::{models_dir, toml_files_in};
use muscle::ehtm::EhtmParams;
use muscle::mat156::Mat156Params;
use muscle::params::ParameterFile;
use muscle::vexat::VexatParams;
use muscle::{Control, ModelId, ModelOptions, MuscleInput, build_model};

fn committed_files() -> Vec<ParameterFile> {
    let names = toml_files_in(&models_dir());
    assert_eq!(names.len(), 35, "one file per right-side muscle");
    names
        .iter()
        .map(|name| {
            ParameterFile::load(models_dir().join(name))
                .unwrap_or_else(|e| panic!("models/human/{name}: {e}"))
        })
        .collect()
}

#[test]
fn every_file_loads_with_the_three_readers() {
    for file in committed_files() {
        let name = file.path().display().to_string();
        let mat156 = Mat156Params::from_file(&file).unwrap_or_else(|e| panic!("{e}"));
        let ehtm = EhtmParams::from_file(&file).unwrap_or_else(|e| panic!("{e}"));
        let vexat = VexatParams::from_file(&file).unwrap_or_else(|e| panic!("{e}"));
        // The three models start from the same path, with the same tendon slack length.
        assert_eq!(
            mat156.initial_path_length_m, ehtm.initial_path_length_m,
            "{name}"
        );
        assert_eq!(
            vexat.initial_path_length_m, ehtm.initial_path_length_m,
            "{name}"
        );
        assert_eq!(
            mat156.rigid_tendon_length_m, vexat.tendon_slack_length_m,
            "{name}"
        );
        assert_eq!(
            ehtm.tendon_slack_length_m, vexat.tendon_slack_length_m,
            "{name}"
        );
        assert_eq!(vexat.curves.animal, muscle::vexat::Animal::Human, "{name}");
        assert_eq!(
            file.variant(),
            file.path().file_stem().unwrap().to_str().unwrap()
        );
    }
}

#[test]
fn every_file_builds_every_model_which_starts_and_steps() {
    for file in committed_files() {
        let name = file.path().display().to_string();
        let length = EhtmParams::from_file(&file).unwrap().initial_path_length_m;
        for kind in ModelId::BUILTIN {
            let mut model = build_model(kind, &file, &ModelOptions::default())
                .unwrap_or_else(|e| panic!("{name}: {kind}: {e}"));
            let dt = model.reference_time_step_s();
            let input = |k: usize, excitation: f64| MuscleInput {
                time_s: k as f64 * dt,
                path_length_m: length,
                path_velocity_m_per_s: 0.0,
                control: Control::Excitation(excitation),
            };
            model
                .initialize(&input(0, 0.0))
                .unwrap_or_else(|e| panic!("{name}: {kind}: initialize: {e}"));
            // 20 ms of full excitation at the reference length.
            let steps = (0.02 / dt).round() as usize;
            let mut force = None;
            for k in 1..=steps {
                let output = model
                    .step(&input(k, 1.0), dt)
                    .unwrap_or_else(|e| panic!("{name}: {kind}: step {k}: {e}"));
                force = output.force_n;
            }
            let force = force.unwrap_or_else(|| panic!("{name}: {kind}: no force after 20 ms"));
            assert!(
                force.is_finite() && force > 0.0,
                "{name}: {kind}: force {force} N after 20 ms of full excitation"
            );
        }
    }
}
