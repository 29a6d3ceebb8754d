//! A scene whose duration is shorter than one rigid step is refused (found by the parser
//! property tests of `musclebench`: `duration_s = 1.9e-308` was accepted, a scene of no step).

use std::path::Path;

use muscle::registry::Registry;
use rapier_actuator::SceneFile;

#[test]
fn a_duration_shorter_than_one_step_is_refused() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/benchmark/hl2002_stretch_9mm_9mmps_vexat.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("time_step_s = 0.001\n") && text.contains("duration_s = 13.38\n"));
    let with = |duration: &str| {
        SceneFile::parse_in(
            &text.replace(
                "duration_s = 13.38\n",
                &format!("duration_s = {duration}\n"),
            ),
            &path,
            &Registry::builtin(),
        )
    };
    for (duration, shown) in [("0.0005", "0.0005"), ("0.00099", "0.00099")] {
        let message = with(duration).expect_err(duration).to_string();
        assert!(
            message.contains(&format!(
                "vexat.toml: top level `duration_s` = {shown} is outside the durations a run \
                 can take (a time step of 0.001 s is longer than duration_s ({shown} s): no \
                 step would be taken)"
            )),
            "{message}"
        );
    }
    assert!(with("1e-300").is_err());
    // One step exactly: accepted.
    assert_eq!(with("0.001").unwrap().duration_s, 0.001);
}
