//! The `compound` command-line tool: a thin layer over the library.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "compound", version, about = "Kinematics, dynamics and control of redundant compound manipulators")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Compile a model and report its dimensions, constraints and conditioning at q0.
    Check {
        /// Model file (.yaml).
        model: PathBuf,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
}

fn run(cli: Cli) -> compound::Result<()> {
    match cli.cmd {
        Cmd::Check { model, json } => {
            let m = compound::load_model(&model)?;
            let (q0, assembled) = compound::check::initial_configuration(&m)?;
            let report = compound::check::check_report(&m, &q0, assembled);
            if json {
                println!("{}", serde_json::to_string_pretty(&report).unwrap_or_default());
            } else {
                println!("{}", report.to_text());
            }
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
