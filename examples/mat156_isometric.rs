//! Drive a MAT_156 cat-soleus muscle with your own length and excitation history and read the
//! force back: an isometric contraction at the HL2002 reference length, then a
//! 4 mm stretch.
//!
//! Run with `cargo run --example mat156_isometric`.

use muscle::mat156::{Mat156, Mat156Params};
use muscle::stepping::{ControlKind, ReferenceStepping, Trajectory};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let params = Mat156Params::load(workspace_tests::models_dir().join("catsoleus/hl2002.toml"))?;
    let lp0 = params.initial_path_length_m;
    let mut muscle = Mat156::new(params);
    // Excitation on at 0.1 s; a 4 mm stretch between 0.5 and 0.6 s.
    let history = Trajectory::new(
        vec![0.0, 0.1, 0.101, 0.5, 0.6, 1.0],
        vec![lp0, lp0, lp0, lp0, lp0 + 0.004, lp0 + 0.004],
        vec![0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
        ControlKind::Excitation,
    )?;
    let stepping = ReferenceStepping::new(1e-4, 1000)?; // a row every 0.1 s
    println!("time_s  path_length_m  activation  force_n");
    stepping.run(&mut muscle, &history, |r| {
        println!(
            "{:6.3}  {:13.7}  {:10.6}  {:7.3}",
            r.input.time_s,
            r.input.path_length_m,
            r.activation,
            r.force_n.unwrap_or(0.0)
        );
    })?;
    Ok(())
}
