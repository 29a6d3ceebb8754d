//! The trial the model benchmarks step through: the HL2002 9 mm at 9 mm/s active stretch
//! (`protocols.md` §3.1–3.2, `ehtm_mat156.md` Part F).

use muscle::MuscleInput;
use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};

/// Path `lp0` until t_s = 2.38 s, +9 mm linearly to t_e = 3.38 s, held; control 0 until
/// 0.949 s, 1 from 0.950 s, back to 0 between 8.38 and 8.381 s; 13.38 s in all.
pub fn stretch_trial(lp0: f64, kind: ControlKind) -> Trajectory {
    let time = vec![0.0, 0.949, 0.95, 2.38, 3.38, 8.38, 8.381, 13.38];
    let length = [0.0, 0.0, 0.0, 0.0, 0.009, 0.009, 0.009, 0.009].map(|d| lp0 + d);
    let control = vec![0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0];
    Trajectory::new(time, length.to_vec(), control, kind).expect("a valid trajectory")
}

/// The inputs of every reference step of `trajectory` at `dt`, computed before timing.
pub fn step_inputs(trajectory: &Trajectory, dt: f64) -> Vec<MuscleInput> {
    ReferenceStepping::new(dt, 1)
        .expect("a valid step")
        .inputs(trajectory)
        .collect()
}
