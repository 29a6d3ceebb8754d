//! A scene recorded to a Rerun `.rrd` file reads back with Rerun's own decoder and holds the
//! bodies, the muscle line and the muscle time series, one row per recorded step.
#![cfg(feature = "rerun")]

use std::collections::BTreeMap;

use muscle::ModelOptions;
use rapier_actuator::record::SceneRecorder;
use rapier_actuator::{Scene, SceneFile};

#[test]
fn recording_reads_back() {
    let file = SceneFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml"
    ))
    .unwrap();
    let mut scene = Scene::build(file, &ModelOptions::default()).unwrap();
    let dir = tempfile_dir();
    let path = dir.join("rig.rrd");
    let recorder = SceneRecorder::to_file(&path, scene.view()).unwrap();
    let steps = 200;
    recorder.record(scene.view()).unwrap();
    for _ in 0..steps {
        scene.step().unwrap();
        recorder.record(scene.view()).unwrap();
    }
    recorder.finish().unwrap();

    // Decode the file and count rows per entity.
    let reader = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
    let mut rows: BTreeMap<String, usize> = BTreeMap::new();
    let mut components: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut blueprint_entities: Vec<String> = Vec::new();
    let mut activated = false;
    for message in re_log_encoding::DecoderApp::decode_eager(reader).unwrap() {
        let message = message.unwrap();
        if let re_log_types::LogMsg::BlueprintActivationCommand(command) = &message {
            activated = command.make_active;
        }
        if let re_log_types::LogMsg::ArrowMsg(store, arrow) = message {
            let chunk = re_chunk::Chunk::from_arrow_msg(&arrow).unwrap();
            if store.kind() == re_log_types::StoreKind::Blueprint {
                blueprint_entities.push(chunk.entity_path().to_string());
                continue;
            }
            let entity = chunk.entity_path().to_string();
            *rows.entry(entity.clone()).or_default() += chunk.num_rows();
            components
                .entry(entity)
                .or_default()
                .extend(chunk.component_descriptors().map(|d| d.to_string()));
        }
    }
    // The viewer layout came with it: a blueprint with a 3D view and the time panel, active
    // when the file opens.
    assert!(activated, "no active blueprint");
    assert!(
        blueprint_entities.iter().any(|e| e.contains("view")),
        "{blueprint_entities:?}"
    );
    assert!(
        blueprint_entities.iter().any(|e| e.contains("time_panel")),
        "{blueprint_entities:?}"
    );
    let count = |entity: &str| rows.get(entity).copied().unwrap_or(0);
    // One transform per step for each link, one line strip and one scalar per series.
    assert_eq!(count("/world/bodies/carriage"), steps + 1, "{rows:?}");
    assert_eq!(count("/world/muscles/soleus"), steps + 1, "{rows:?}");
    assert_eq!(count("/plots/soleus/force_n"), steps + 1 + 1, "{rows:?}"); // + the static style
    let line = components["/world/muscles/soleus"].join(" ");
    assert!(line.contains("LineStrips3D"), "{line}");
    let shape = components
        .iter()
        .filter(|(e, _)| e.starts_with("/world/bodies/carriage/collider"))
        .flat_map(|(_, c)| c.iter())
        .cloned()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(shape.contains("Boxes3D"), "collider shape logged: {shape}");
    // The muscle stays in its range: no validity event.
    assert_eq!(count("/events/validity"), 0, "{rows:?}");
}

#[test]
fn a_muscle_leaving_its_range_is_an_event() {
    let mut file = SceneFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/benchmark/hl2002_stretch_9mm_9mmps_mat156.toml"
    ))
    .unwrap();
    // Shortened to λ = (0.0452658 − 0.04) / 0.0485957 = 0.108 < 0.198847 within 0.1 s.
    file.drivers[0].waveform = rapier_actuator::Waveform::Ramp {
        from: 0.0,
        to: -0.04,
        start_s: 0.0,
        end_s: 0.1,
    };
    let mut scene = Scene::build(file, &ModelOptions::default()).unwrap();
    let dir = tempfile_dir();
    let path = dir.join("short.rrd");
    let recorder = SceneRecorder::to_file(&path, scene.view()).unwrap();
    for _ in 0..150 {
        scene.step().unwrap();
        recorder.record(scene.view()).unwrap();
    }
    recorder.finish().unwrap();
    let reader = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
    let mut rows = 0;
    for message in re_log_encoding::DecoderApp::decode_eager(reader).unwrap() {
        if let re_log_types::LogMsg::ArrowMsg(_, arrow) = message.unwrap() {
            let chunk = re_chunk::Chunk::from_arrow_msg(&arrow).unwrap();
            if chunk.entity_path().to_string() == "/events/validity" {
                rows += chunk.num_rows();
            }
        }
    }
    // Logged once, when first seen.
    assert_eq!(rows, 1);
}

/// A fresh directory under the target directory (no tempfile dependency here).
fn tempfile_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rapier_actuator_record_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
