//! A human scene whose duration is shorter than one rigid step is refused (found by the parser
//! property tests of `musclebench`: `duration_s = 1e-300` was accepted, a run of no step).

use std::path::Path;

use human_scene::HumanSceneFile;

#[test]
fn a_duration_shorter_than_one_step_is_refused() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/human/sled_2g5.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("time_step_s = 0.0002\n") && text.contains("duration_s = 0.3\n"));
    let with = |duration: &str| {
        HumanSceneFile::parse(
            &text.replace("duration_s = 0.3\n", &format!("duration_s = {duration}\n")),
            path.clone(),
        )
    };
    for duration in ["1e-300", "0.0001", "0.00019"] {
        let message = with(duration).expect_err(duration).to_string();
        assert!(
            message.contains(&format!(
                "sled_2g5.toml: duration_s: {duration} is shorter than one time step (0.0002 s)"
            )),
            "{message}"
        );
    }
    // One step exactly: accepted, one step.
    assert_eq!(with("0.0002").unwrap().total_steps(), 1);
}
