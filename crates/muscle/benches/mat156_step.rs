//! Cost of one MAT_156 reference step (Δt = 1e-4 s) over the HL2002 9 mm at 9 mm/s
//! active-lengthening trajectory (`ehtm_mat156.md` Part F), inputs precomputed, state in place.

use std::hint::black_box;

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use muscle::MuscleModel;
use muscle::mat156::{Mat156, Mat156Params};
use muscle::stepping::ControlKind;

fn mat156_step(c: &mut Criterion) {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/catsoleus/hl2002.toml"
    );
    let params = Mat156Params::load(file).expect("the HL2002 parameter file loads");
    let dt = params.reference_time_step_s;
    let trial = common::stretch_trial(params.initial_path_length_m, ControlKind::Excitation);
    let inputs = common::step_inputs(&trial, dt);
    let mut muscle = Mat156::new(params);
    muscle.initialize(&inputs[0]).expect("initialises");
    let mut n = 1;
    c.bench_function("mat156_reference_step_hl2002_stretch", |b| {
        b.iter(|| {
            if n == inputs.len() {
                muscle.initialize(&inputs[0]).expect("initialises");
                n = 1;
            }
            let out = muscle.step(black_box(&inputs[n]), dt).expect("steps");
            n += 1;
            black_box(out)
        })
    });
}

criterion_group!(benches, mat156_step);
criterion_main!(benches);
