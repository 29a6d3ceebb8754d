//! One 300 ms frontal sled run (2.5 g) with 70 VEXAT muscles at their reference sub-step
//! (5e-5 s, four per 0.2 ms rigid step), braced, on one core: build and run to the end.

use criterion::{Criterion, criterion_group, criterion_main};
use human_scene::{ControlMode, ControlSettings, HumanRun, HumanSceneFile, RunSpec};
use muscle::ModelId;

fn sled(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/human/sled_2g5.toml"
    );
    let mut group = c.benchmark_group("human");
    group.sample_size(10);
    for model in ModelId::BUILTIN {
        group.bench_function(format!("sled_2g5_300ms_{model}_braced"), |b| {
            b.iter(|| {
                let file = HumanSceneFile::load(path).unwrap();
                let spec = RunSpec {
                    model,
                    control: ControlMode::Braced,
                    settings: ControlSettings::default(),
                };
                HumanRun::build(file, spec).unwrap().run_to_end().unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, sled);
criterion_main!(benches);
