//! `compound plot DIR` and `compound compare DIR_A DIR_B`.

use crate::util::Failure;
use std::io::Write;
use std::path::PathBuf;

/// Plot a run directory written by `simulate` (or a sweep directory written by
/// `sweep`: each metric against each swept key): PNG and SVG files in DIR/plots/.
#[derive(clap::Args)]
pub struct PlotArgs {
    /// Run directory (with trajectory.csv and summary.json) or sweep directory (sweep.csv).
    dir: PathBuf,
}

/// Compare two run directories: print a table of their metrics and write overlay plots.
#[derive(clap::Args)]
pub struct CompareArgs {
    /// First run directory (A).
    a: PathBuf,
    /// Second run directory (B).
    b: PathBuf,
    /// Directory for the overlay plots (default out/compare_<A>_vs_<B>).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Run `plot`.
pub fn run_plot(a: PlotArgs) -> Result<(), Failure> {
    let files = if compound::simulation::sweep::is_sweep_dir(&a.dir) {
        compound::plot::sweep::plot_sweep(&a.dir)?
    } else {
        compound::plot::plot_run(&a.dir)?
    };
    writeln!(
        std::io::stderr(),
        "wrote {} files to {}",
        files.len(),
        a.dir.join("plots").display()
    )?;
    Ok(())
}

/// Run `compare`.
pub fn run_compare(a: CompareArgs, stdout: &mut impl Write) -> Result<(), Failure> {
    let name = |p: &PathBuf| {
        p.file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "run".into())
    };
    let out = a.out.unwrap_or_else(|| {
        PathBuf::from("out").join(format!("compare_{}_vs_{}", name(&a.a), name(&a.b)))
    });
    let table = compound::plot::compare_runs(&a.a, &a.b, &out)?;
    write!(stdout, "{table}")?;
    writeln!(
        std::io::stderr(),
        "wrote overlay plots to {}",
        out.display()
    )?;
    Ok(())
}
