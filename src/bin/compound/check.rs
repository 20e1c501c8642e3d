//! `compound check MODEL [--json] [--set NAME=VALUE ...]`: dimensions, constraints and conditioning at q0.

use crate::util::Failure;
use std::io::Write;
use std::path::PathBuf;

/// Compile a model and report its dimensions, constraints and conditioning at q0.
#[derive(clap::Args)]
pub struct Args {
    /// Model file (.yaml or .urdf).
    model: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Override a model parameter: `--set NAME=VALUE` (repeatable; VALUE a number or
    /// an expression over the other parameters).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
}

/// Run the command.
pub fn run(a: Args, stdout: &mut impl Write) -> Result<(), Failure> {
    let overrides = compound::compile::overrides::parse_overrides(&a.set)?;
    let m = compound::compile::overrides::load_model_with(&a.model, &overrides)?;
    if m.nq() == 0 {
        writeln!(
            std::io::stderr(),
            "warning: {}",
            crate::util::NO_COORDINATES
        )?;
    }
    let (q0, assembled) = compound::analysis::check::initial_configuration(&m)?;
    // Only report an assembly when it actually moved the configuration.
    let changed = assembled && q0 != m.q_guess;
    let report = compound::analysis::check::check_report(&m, &q0, changed);
    if m.nq() > 0 && compound::analysis::check::gravity_does_no_work(&m, &q0) {
        writeln!(std::io::stderr(), "{}", no_work_warning(m.gravity))?;
    }
    if a.json {
        writeln!(
            stdout,
            "{}",
            serde_json::to_string_pretty(&report).unwrap_or_default()
        )?;
    } else {
        writeln!(stdout, "{}", report.to_text())?;
    }
    Ok(())
}

/// The warning for a model on whose motions gravity does no work.
fn no_work_warning(g: [f64; 3]) -> String {
    if g.iter().all(|x| *x == 0.0) {
        "warning: gravity is [0, 0, 0]: the model has moving coordinates but no weight, so a free simulation stays at rest; give `gravity: [0, 0, -9.81]` unless that is intended".into()
    } else {
        format!(
            "warning: gravity {g:?} does no work on any motion of the model (every body with mass moves perpendicular to it), so a free simulation stays at rest; check the direction of `gravity` (e.g. [0, 0, -9.81] for a machine in the x-z plane) unless that is intended"
        )
    }
}
