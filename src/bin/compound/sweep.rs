//! `compound sweep SCENARIO --grid KEY=LO:HI:N ... --out DIR`: run every variant in
//! parallel with a progress bar over variants; DIR/sweep.csv and one run directory
//! per variant.

use crate::util::Failure;
use compound::simulation::sweep::{run_sweep, Axis, SweepSpec};
use std::io::Write;
use std::path::PathBuf;

/// Run a scenario over a grid and/or random samples of overrides, in parallel.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (.yaml).
    scenario: PathBuf,
    /// A grid axis: KEY=LO:HI:N (N values, ends included) or KEY=A,B,C (repeatable;
    /// keys as for `simulate --set`, e.g. controller.kp, model.L3).
    #[arg(long, value_name = "KEY=VALUES")]
    grid: Vec<String>,
    /// A uniform random axis: KEY=LO:HI (repeatable), sampled --random times per grid point.
    #[arg(long, value_name = "KEY=LO:HI")]
    uniform: Vec<String>,
    /// Random samples per grid point (with --uniform).
    #[arg(long, default_value_t = 1)]
    random: usize,
    /// Seed of the random samples: the same seed gives the same table.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// An override common to every variant (repeatable), as for `simulate --set`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Output directory (default out/sweep_<scenario name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Write summary.json and metrics.json per variant, without trajectory.csv.
    #[arg(long)]
    summary_only: bool,
    /// Skip each variant's refined run of the convergence check.
    #[arg(long)]
    no_convergence_check: bool,
    /// No progress bar and no summary on stderr.
    #[arg(long)]
    quiet: bool,
}

/// Run the command.
pub fn run(a: Args) -> Result<(), Failure> {
    use std::io::IsTerminal;
    let mut axes = a
        .grid
        .iter()
        .map(|s| Axis::grid(s))
        .collect::<compound::Result<Vec<_>>>()?;
    for s in &a.uniform {
        axes.push(Axis::uniform(s)?);
    }
    let stem = a
        .scenario
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let spec = SweepSpec {
        scenario: a.scenario.clone(),
        axes,
        random: a.random,
        seed: a.seed,
        fixed: compound::compile::overrides::parse_overrides(&a.set)?,
        out: a
            .out
            .unwrap_or_else(|| PathBuf::from("out").join(format!("sweep_{stem}"))),
        summary_only: a.summary_only,
        convergence_check: !a.no_convergence_check,
        jobs: a.jobs,
    };
    let n = compound::simulation::sweep::variant_count(&spec.axes, spec.random)?;
    let bar = (!a.quiet && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(n as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} variants ({elapsed}, eta {eta})",
        ) {
            b.set_style(style);
        }
        b.set_message(stem.clone());
        b
    });
    let rows = run_sweep(&spec, &|done, _| {
        if let Some(b) = &bar {
            b.set_position(done as u64);
        }
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if !a.quiet {
        let failed = rows.iter().filter(|r| r.error.is_some()).count();
        let mut err = std::io::stderr().lock();
        writeln!(
            err,
            "{stem}: {} variants, {failed} failed; wrote {}",
            rows.len(),
            spec.out.join("sweep.csv").display()
        )?;
        if let Some(r) = rows.iter().find(|r| r.error.is_some()) {
            writeln!(
                err,
                "first failure (variant {}):\n{}",
                r.index,
                r.error.as_deref().unwrap_or("")
            )?;
        }
    }
    Ok(())
}
