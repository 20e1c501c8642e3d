//! `compound simulate SCENARIO`: run a scenario, write its run directory, plot it.
//! The progress bar and the summary on stderr live here: the library reports
//! progress through a callback and does not print.

use crate::util::Failure;
use compound::formulation::FormulationKind;
use compound::simulation::overrides::load_scenario_with;
use compound::simulation::run_dir::write::write_run;
use compound::simulation::scenario::run_flags;
use std::io::Write;
use std::path::PathBuf;

/// Run a scenario file: writes DIR/trajectory.csv and DIR/summary.json.
///
/// The run directory is written into a temporary directory beside DIR and renamed
/// into place when complete; a previous run in DIR is replaced whole.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (.yaml).
    scenario: PathBuf,
    /// Output directory (default out/<scenario name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override the formulation: baumgarte, input_space or operational_space.
    #[arg(long)]
    formulation: Option<FormulationKind>,
    /// Skip the refined run of the convergence check.
    #[arg(long)]
    no_convergence_check: bool,
    /// Also write DIR/view.html (see `compound view`).
    #[arg(long)]
    view: bool,
    /// No progress bar and no summary on stderr.
    #[arg(long)]
    quiet: bool,
    /// Override a scenario number (`controller.kp=150`, `duration=2`) or a model
    /// parameter (`model.NAME=VALUE`); repeatable. docs/sweeps.md lists the keys.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

/// A progress bar on a terminal (none when quiet or not a terminal).
fn progress_bar(show: bool, message: String) -> Option<indicatif::ProgressBar> {
    if !show {
        return None;
    }
    let b = indicatif::ProgressBar::new(1000);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% ({elapsed})")
    {
        b.set_style(style);
    }
    b.set_message(message);
    Some(b)
}

/// Run the command: load, run (with a progress bar on a terminal unless `quiet`),
/// write the outputs to `out` (default `out/<name>`), plot, summarise on stderr.
pub fn run(a: Args) -> Result<(), Failure> {
    use std::io::IsTerminal;
    let overrides = compound::compile::overrides::parse_overrides(&a.set)?;
    let mut scn = load_scenario_with(&a.scenario, &overrides)?;
    if let Some(f) = a.formulation {
        scn.options.formulation = f;
    }
    if a.no_convergence_check {
        scn.convergence_check = false;
    }
    let dir = a
        .out
        .unwrap_or_else(|| PathBuf::from("out").join(&scn.name));
    let bar = progress_bar(
        !a.quiet && std::io::stderr().is_terminal(),
        format!("{} ({:?})", scn.name, scn.options.formulation),
    );
    let duration = scn.options.duration;
    let run = scn.run(&mut |t| {
        if let Some(b) = &bar {
            b.set_position((1000.0 * t / duration) as u64);
        }
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let mut plots = Vec::new();
    write_run(&scn, &run, &dir, &mut |stage| {
        plots = compound::plot::plot_run(stage)?;
        Ok(())
    })?;
    let flags = run_flags(&scn, &run);
    for f in &flags {
        let level = if f.meaningless { "error" } else { "warning" };
        writeln!(std::io::stderr(), "{level}: {}: {}", f.what, f.message)?;
    }
    let page = if a.view {
        Some(compound::view::write_view(&[dir.as_path()], None)?)
    } else {
        None
    };
    if !a.quiet {
        let mut err = std::io::stderr().lock();
        let tr = &run.trajectory;
        writeln!(
            err,
            "wrote {} plot files to {}",
            plots.len(),
            dir.join("plots").display()
        )?;
        writeln!(
            err,
            "{}: {:?}, {} steps ({} rejected), {} chart transitions, max |Phi| = {:.2e}, wall {:.3} s{}",
            scn.name,
            scn.options.formulation,
            tr.stats.steps,
            tr.stats.rejected,
            tr.chart_transitions,
            tr.residual.iter().copied().fold(0.0, f64::max),
            tr.wall_time,
            run.convergence
                .map(|(_, d)| format!(", convergence check max |dq| = {d:.2e}"))
                .unwrap_or_default()
        )?;
        writeln!(
            err,
            "wrote {}/trajectory.csv and {}/summary.json",
            dir.display(),
            dir.display()
        )?;
        if let Some(p) = page {
            writeln!(err, "wrote {}", p.display())?;
        }
    }
    if flags.iter().any(|f| f.meaningless) {
        return Err(compound::Error::numerical(
            "simulate",
            format!(
                "the result in {} is meaningless (flagged in summary.json)",
                dir.display()
            ),
            vec![],
            Some("see the flags above".into()),
        )
        .into());
    }
    Ok(())
}
