//! A run recorded to Rerun reads back with Rerun's own decoder and holds the body, the muscle
//! lines, the belts, the summary series and, for a fall, the contact events.
#![cfg(feature = "rerun")]

use std::collections::BTreeMap;
use std::path::Path;

use human_scene::record::HumanRecorder;
use human_scene::run::RunObserver;
use human_scene::{ControlMode, ControlSettings, HumanRun, HumanSceneFile, RunSpec};
use muscle::ModelId;

fn entities(path: &Path) -> BTreeMap<String, usize> {
    let reader = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut rows: BTreeMap<String, usize> = BTreeMap::new();
    for message in re_log_encoding::DecoderApp::decode_eager(reader).unwrap() {
        if let re_log_types::LogMsg::ArrowMsg(_, arrow) = message.unwrap() {
            let chunk = re_chunk::Chunk::from_arrow_msg(&arrow).unwrap();
            *rows.entry(chunk.entity_path().to_string()).or_default() += chunk.num_rows();
        }
    }
    rows
}

fn record(scene: &str, steps: usize, every: usize) -> (tempfile::TempDir, std::path::PathBuf) {
    let file = HumanSceneFile::load(
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/human/{scene}.toml")),
    )
    .unwrap();
    let spec = RunSpec {
        model: ModelId::MAT156,
        control: ControlMode::Relaxed,
        settings: ControlSettings::default(),
    };
    let mut run = HumanRun::build(file, spec).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(format!("{scene}.rrd"));
    let mut recorder: Box<dyn RunObserver> =
        Box::new(HumanRecorder::to_file(&path, &run, every).unwrap());
    recorder.observe(&run).unwrap();
    for _ in 0..steps {
        run.step().unwrap();
        recorder.observe(&run).unwrap();
    }
    recorder.finish().unwrap();
    (dir, path)
}

#[test]
fn sled_recording_reads_back() {
    let (_dir, path) = record("sled_2g5", 100, 10);
    let rows = entities(&path);
    let count = |e: &str| rows.get(e).copied().unwrap_or(0);
    // Steps 0, 10, ..., 100: 11 records.
    assert_eq!(count("/world/bodies/head"), 11, "{rows:?}");
    assert_eq!(count("/world/bodies/sled"), 11, "{rows:?}");
    assert_eq!(count("/world/muscles"), 11, "{rows:?}");
    assert_eq!(count("/plots/muscles/neck/force_n"), 11 + 1, "{rows:?}"); // + the static names
    assert_eq!(count("/plots/muscles/leg/activation"), 11 + 1, "{rows:?}");
    assert_eq!(count("/world/belts/shoulder"), 11, "{rows:?}");
    assert_eq!(count("/plots/belts/lap/tension_n"), 11, "{rows:?}");
    assert_eq!(count("/plots/summary/head_excursion_m"), 11, "{rows:?}");
    assert!(
        rows.keys()
            .any(|e| e.starts_with("/world/bodies/torso/collider")),
        "{rows:?}"
    );
}

#[test]
fn fall_recording_logs_the_contacts() {
    // 0.75 s: the pelvis is down by then in every run of the fall scenes.
    let (_dir, path) = record("fall_sideways", 3750, 250);
    let rows = entities(&path);
    assert!(rows.get("/events").copied().unwrap_or(0) >= 1, "{rows:?}");
    assert!(
        rows.get("/world/events").copied().unwrap_or(0) >= 1,
        "{rows:?}"
    );
    assert!(
        rows.contains_key("/plots/summary/pelvis_height_m"),
        "{rows:?}"
    );
    assert!(rows.contains_key("/world/bodies/floor"), "{rows:?}");
}
