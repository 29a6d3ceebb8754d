//! Writes `body.urdf`, `muscles.toml` and `joints.toml` of the human body from the data sheet.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use human_body::generate::generate_from_file;
use human_body::{BodySize, Sheet};

/// Generate the human-body scene files from the data sheet.
#[derive(Debug, Parser)]
#[command(name = "generate_human_body")]
struct Arguments {
    /// The data sheet, e.g. ../shared/spec/human_body/human_body.json.
    #[arg(long)]
    sheet: PathBuf,
    /// The folder to write into, e.g. scenes/human.
    #[arg(long)]
    out: PathBuf,
    /// Scale to this stature (m); the mass stays the sheet's unless --mass-kg is given.
    #[arg(long, allow_negative_numbers = true)]
    stature_m: Option<f64>,
    /// Scale to this body mass (kg); the stature stays the sheet's unless --stature-m is given.
    #[arg(long, allow_negative_numbers = true)]
    mass_kg: Option<f64>,
}

fn run(arguments: &Arguments) -> Result<(), Box<dyn std::error::Error>> {
    let target = if arguments.stature_m.is_some() || arguments.mass_kg.is_some() {
        let sheet = Sheet::load(&arguments.sheet)?;
        Some(BodySize {
            stature_m: arguments
                .stature_m
                .unwrap_or(sheet.conventions.stature_as_assembled_m),
            mass_kg: arguments.mass_kg.unwrap_or(sheet.conventions.body_mass_kg),
        })
    } else {
        None
    };
    let files = generate_from_file(&arguments.sheet, target)?;
    files.write_to(&arguments.out)?;
    for (name, _) in files.files() {
        println!("wrote {}", arguments.out.join(name).display());
    }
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
