//! Time of one VEXAT reference step (one dynamics call and its Euler update, `vexat.md` §4)
//! over the HL2002 9 mm at 9 mm/s active-lengthening trial (protocols.md §3.1–3.2).
//!
//! The inputs of the whole trial (267 601 steps of 5e-5 s) are computed before timing; the timed
//! loop only steps the muscle, in place. When the trial is used up the muscle is initialised
//! again outside the timed region, so every timed step is a dynamics call of the trial.
//! Target: ≤ 400 ns per step.

use std::hint::black_box;
use std::time::{Duration, Instant};

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use muscle::registry::Initialization;
use muscle::stepping::ControlKind;
use muscle::vexat::{Vexat, VexatParams};
use muscle::{MuscleInput, MuscleModel};

/// The two initialisation calls of the trial (§6.3).
fn start(model: &mut Vexat, inputs: &[MuscleInput], dt: f64) {
    model.initialize(&inputs[0]).expect("initialisation");
    model.step(&inputs[1], dt).expect("second initialisation");
}

fn vexat_step(c: &mut Criterion) {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/catsoleus/hl2002.toml"
    );
    let params = VexatParams::load(file).expect("the HL2002 parameter file");
    let dt = params.reference_time_step_s;
    let trial = common::stretch_trial(params.initial_path_length_m, ControlKind::Activation);
    let inputs = common::step_inputs(&trial, dt);
    let mut model = Vexat::new(params, Initialization::AsCompiled).expect("a valid muscle");
    start(&mut model, &inputs, dt);
    let mut next = 2;
    c.bench_function("vexat_step_hl2002_9mm_at_9mm_per_s", |b| {
        b.iter_custom(|iterations| {
            let mut timed = Duration::ZERO;
            let mut remaining = iterations as usize;
            while remaining > 0 {
                if next == inputs.len() {
                    start(&mut model, &inputs, dt);
                    next = 2;
                }
                let chunk = remaining.min(inputs.len() - next);
                let begin = Instant::now();
                for input in &inputs[next..next + chunk] {
                    let output = model.step(black_box(input), dt).expect("a dynamics call");
                    black_box(output);
                }
                timed += begin.elapsed();
                next += chunk;
                remaining -= chunk;
            }
            timed
        })
    });
}

criterion_group!(benches, vexat_step);
criterion_main!(benches);
