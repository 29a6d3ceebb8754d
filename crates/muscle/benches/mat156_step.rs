//! Cost of one MAT_156 reference step (Δt = 1e-4 s) over the HL2002 9 mm at 9 mm/s
//! active-lengthening trajectory (`ehtm_mat156.md` Part F), inputs precomputed, state in place.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use muscle::mat156::{Mat156, Mat156Params};
use muscle::{Control, MuscleInput, MuscleModel};

/// Inputs of every step of the trial: path lp0 until 2.38 s, +9 mm by 3.38 s, then held;
/// stimulation 1 from 0.95 s to 8.38 s; 13.38 s in all.
fn trial_inputs(lp0: f64, dt: f64) -> Vec<MuscleInput> {
    let steps = (13.38 / dt).round() as usize;
    let length = |t: f64| lp0 + 0.009 * ((t - 2.38) / 1.0).clamp(0.0, 1.0);
    let stimulation = |t: f64| {
        if t <= 0.949 || t >= 8.381 {
            0.0
        } else if t < 0.95 {
            (t - 0.949) / 0.001
        } else if t <= 8.38 {
            1.0
        } else {
            (8.381 - t) / 0.001
        }
    };
    let mut previous = length(0.0);
    (0..=steps)
        .map(|n| {
            let t = n as f64 * dt;
            let l = length(t);
            let v = if n == 0 { 0.0 } else { (l - previous) / dt };
            previous = l;
            MuscleInput {
                time_s: t,
                path_length_m: l,
                path_velocity_m_per_s: v,
                control: Control::Excitation(stimulation(t)),
            }
        })
        .collect()
}

fn mat156_step(c: &mut Criterion) {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/catsoleus/hl2002.toml"
    );
    let params = Mat156Params::load(file).expect("the HL2002 parameter file loads");
    let dt = params.reference_time_step_s;
    let inputs = trial_inputs(params.initial_path_length_m, dt);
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
