//! Time of one VEXAT reference step (one dynamics call and its Euler update, `vexat.md` §4)
//! over the HL2002 9 mm at 9 mm/s active-lengthening trial (protocols.md §3.1–3.2).
//!
//! The inputs of the whole trial (267 601 steps of 5e-5 s) are computed before timing; the timed
//! loop only steps the muscle, in place. When the trial is used up the muscle is initialised
//! again outside the timed region, so every timed step is a dynamics call of the trial.
//! Target: ≤ 400 ns per step.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use muscle::registry::Initialization;
use muscle::stepping::{ControlKind, Trajectory};
use muscle::vexat::{Vexat, VexatParams};
use muscle::{MuscleInput, MuscleModel};

/// The trial's inputs at every step: path lp0 until t_s = 2.38 s, +9 mm linearly to
/// t_e = 3.38 s, held; activation 0 until 0.949 s, 1 from 0.950 s, 0 again from 8.381 s;
/// end 13.38 s. Path velocity: the backward difference.
fn trial_inputs(lp0: f64, dt: f64) -> Vec<MuscleInput> {
    let lp1 = lp0 + 0.009;
    let samples = [
        (0.0, lp0, 0.0),
        (0.949, lp0, 0.0),
        (0.950, lp0, 1.0),
        (2.38, lp0, 1.0),
        (3.38, lp1, 1.0),
        (8.38, lp1, 1.0),
        (8.381, lp1, 0.0),
        (13.38, lp1, 0.0),
    ];
    let trajectory = Trajectory::new(
        samples.iter().map(|s| s.0).collect(),
        samples.iter().map(|s| s.1).collect(),
        samples.iter().map(|s| s.2).collect(),
        ControlKind::Activation,
    )
    .expect("a valid trajectory");
    let last = (trajectory.end_time_s() / dt).round() as usize;
    let mut previous = lp0;
    (0..=last)
        .map(|n| {
            let time_s = n as f64 * dt;
            let path_length_m = trajectory.path_length_m(time_s);
            let velocity = if n == 0 {
                0.0
            } else {
                (path_length_m - previous) / dt
            };
            previous = path_length_m;
            MuscleInput {
                time_s,
                path_length_m,
                path_velocity_m_per_s: velocity,
                control: trajectory.control(time_s),
            }
        })
        .collect()
}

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
    let inputs = trial_inputs(params.initial_path_length_m, dt);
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
