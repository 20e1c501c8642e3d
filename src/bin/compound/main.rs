//! The `compound` command-line tool: a thin layer over the library, one file per
//! command. The library never prints; progress bars and summaries live here.

mod bench;
mod check;
mod codegen;
mod fk;
mod ik;
mod plot;
mod selfmotion;
mod simulate;
mod sweep;
mod util;
mod view;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;
use util::Failure;

#[derive(Parser)]
#[command(
    name = "compound",
    version,
    about = "Kinematics, dynamics and control of redundant compound manipulators"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Compile a model and report its dimensions, constraints and conditioning at q0.
    Check(check::Args),
    /// Forward kinematics q = f(y), continued from the model's initial configuration.
    Fk(fk::Args),
    /// Inverse kinematics q = g(z, v) on the chart at the model's initial configuration.
    Ik(ik::Args),
    /// Run a scenario file: writes DIR/trajectory.csv and DIR/summary.json.
    Simulate(simulate::Args),
    /// Plot a run directory written by `simulate`: PNG and SVG files in DIR/plots/.
    Plot(plot::PlotArgs),
    /// Compare two run directories: print a table of their metrics and write overlay plots.
    Compare(plot::CompareArgs),
    /// Sample the self-motion manifold SMM(z) over a grid of v (Eq. 4.18).
    Selfmotion(selfmotion::Args),
    /// Write DIR/view.html: the run animated, its curves and metrics, for any browser.
    View(view::Args),
    /// Time the dynamics terms, forward dynamics, formulation right-hand sides and a chart evaluation.
    Bench(bench::Args),
    /// Run a scenario over a grid or random samples of overrides, in parallel: DIR/sweep.csv.
    Sweep(sweep::Args),
    /// Write the model's terms (M, S, Q^A, Φ, s and their derivatives) as straight-line Rust.
    Codegen(codegen::Args),
}

fn run(cli: Cli, stdout: &mut impl Write) -> Result<(), Failure> {
    match cli.cmd {
        Cmd::Check(a) => check::run(a, stdout)?,
        Cmd::Fk(a) => fk::run(a, stdout)?,
        Cmd::Ik(a) => ik::run(a, stdout)?,
        Cmd::Simulate(a) => simulate::run(a)?,
        Cmd::Plot(a) => plot::run_plot(a)?,
        Cmd::Compare(a) => plot::run_compare(a, stdout)?,
        Cmd::Selfmotion(a) => selfmotion::run(a)?,
        Cmd::View(a) => view::run(a)?,
        Cmd::Bench(a) => bench::run(a, stdout)?,
        Cmd::Sweep(a) => sweep::run(a)?,
        Cmd::Codegen(a) => codegen::run(a, stdout)?,
    }
    stdout.flush()?;
    Ok(())
}

/// Parse the command line; help, version and usage errors are printed here so
/// that a closed or full stdout/stderr is an exit code, never a panic.
fn parse() -> Result<Cli, ExitCode> {
    Cli::try_parse().map_err(|e| {
        let text = e.render().to_string();
        let (mut out, code): (Box<dyn Write>, u8) = if e.use_stderr() {
            (Box::new(std::io::stderr()), 2)
        } else {
            (Box::new(std::io::stdout()), 0)
        };
        match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
            Ok(()) => ExitCode::from(code),
            Err(_) => ExitCode::from(code.max(1)),
        }
    })
}

fn main() -> ExitCode {
    let cli = match parse() {
        Ok(c) => c,
        Err(code) => return code,
    };
    let mut stdout = std::io::stdout().lock();
    match run(cli, &mut stdout) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader went away (`compound check m.yaml | head -1`): not an error.
        Err(Failure::Stdout(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(Failure::Stdout(e)) => {
            let _ = writeln!(std::io::stderr(), "error: writing the output: {e}");
            ExitCode::FAILURE
        }
        Err(Failure::Compound(e)) => {
            let _ = writeln!(std::io::stderr(), "{e}");
            ExitCode::FAILURE
        }
    }
}
