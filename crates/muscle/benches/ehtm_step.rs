//! Cost of one EHTM reference step (Δt = 5e-5 s) over the HL2002 9 mm at 9 mm/s
//! active-lengthening trajectory (`ehtm_mat156.md` Part F): path lp0HL2002 until 2.38 s,
//! +9 mm by 3.38 s, then held; excitation 0 → 1 over 0.949–0.95 s and 1 → 0 over
//! 8.38–8.381 s, resampled at 100 points as LS-DYNA does (§1.1); 13.38 s in all.
//!
//! The inputs of every step are computed before timing; the timed loop only calls `step` with
//! the state and the inputs in place. Each sample times a batch of consecutive steps and
//! criterion divides by the batch size, so the reported time is per step.

use std::hint::black_box;
use std::time::{Duration, Instant};

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use muscle::MuscleModel;
use muscle::ehtm::{Ehtm, EhtmParams};
use muscle::stepping::ControlKind;

fn ehtm_step(c: &mut Criterion) {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/catsoleus/hl2002.toml"
    );
    let params = EhtmParams::load(file).expect("the HL2002 parameter file loads");
    let dt = params.reference_time_step_s;
    let trial = common::stretch_trial(params.initial_path_length_m, ControlKind::Excitation)
        .with_resampled_control(100);
    let inputs = common::step_inputs(&trial, dt);
    let mut muscle = Ehtm::new(params);
    muscle.initialize(&inputs[0]).expect("initialises");
    let mut next = 1;
    c.bench_function("ehtm_reference_step_hl2002_stretch", |b| {
        b.iter_custom(|iterations| {
            let mut elapsed = Duration::ZERO;
            let mut remaining = iterations as usize;
            while remaining > 0 {
                if next == inputs.len() {
                    // End of the trial: start it again, outside the timed batch.
                    muscle.initialize(&inputs[0]).expect("initialises");
                    next = 1;
                }
                let batch = remaining.min(inputs.len() - next);
                let start = Instant::now();
                for input in &inputs[next..next + batch] {
                    black_box(muscle.step(black_box(input), dt).expect("steps"));
                }
                elapsed += start.elapsed();
                next += batch;
                remaining -= batch;
            }
            elapsed
        })
    });
}

criterion_group!(benches, ehtm_step);
criterion_main!(benches);
