//! Writes `body.urdf`, `muscles.toml` and `joints.toml` of the human body from the data sheet,
//! and one parameter file per distinct muscle from the parameter sheet.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use human_body::{BodySize, ParamsSheet, ScaledBody, Sheet};

/// Generate the human-body scene files and the muscles' parameter files from the data sheets.
#[derive(Debug, Parser)]
#[command(name = "generate_human_body")]
struct Arguments {
    /// The data sheet, e.g. ../shared/spec/human_body/human_body.json.
    #[arg(long)]
    sheet: PathBuf,
    /// The folder to write the scene files into, e.g. scenes/human.
    #[arg(long)]
    out: PathBuf,
    /// The muscle parameter sheet.
    #[arg(
        long,
        default_value = "../shared/spec/human_body/human_muscle_params.json"
    )]
    params: PathBuf,
    /// The folder to write the parameter files into (one per muscle).
    #[arg(long, default_value = "models/human")]
    models_out: PathBuf,
    /// Scale to this stature (m); the mass stays the sheet's unless --mass-kg is given.
    #[arg(long, allow_negative_numbers = true)]
    stature_m: Option<f64>,
    /// Scale to this body mass (kg); the stature stays the sheet's unless --stature-m is given.
    #[arg(long, allow_negative_numbers = true)]
    mass_kg: Option<f64>,
}

fn run(arguments: &Arguments) -> Result<(), Box<dyn std::error::Error>> {
    let sheet = Sheet::load(&arguments.sheet)?;
    let params = ParamsSheet::load(&arguments.params)?;
    let target = (arguments.stature_m.is_some() || arguments.mass_kg.is_some()).then(|| BodySize {
        stature_m: arguments
            .stature_m
            .unwrap_or(sheet.conventions.stature_as_assembled_m),
        mass_kg: arguments.mass_kg.unwrap_or(sheet.conventions.body_mass_kg),
    });
    // One scaled body for both kinds of file, so that they share its architecture.
    let body = ScaledBody::new(&sheet, &arguments.sheet.display().to_string(), target)?;
    let scene = body.scene_files()?;
    let models = body.model_files(&params, &arguments.params.display().to_string())?;
    scene.write_to(&arguments.out)?;
    for (name, _) in scene.files() {
        println!("wrote {}", arguments.out.join(name).display());
    }
    models.write_to(&arguments.models_out)?;
    println!(
        "wrote {} parameter files into {}",
        models.files.len(),
        arguments.models_out.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    let arguments = Arguments::parse();
    match run(&arguments) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("generate_human_body: {error}");
            ExitCode::FAILURE
        }
    }
}
