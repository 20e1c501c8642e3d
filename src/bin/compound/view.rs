//! `compound view DIR [DIR_B]`: write a self-contained HTML viewer of a run
//! (or of two runs in sync).

use crate::util::Failure;
use std::io::Write;
use std::path::PathBuf;

/// Write DIR/view.html: the machine animated, its curves and metrics (open it in any browser).
#[derive(clap::Args)]
pub struct Args {
    /// Run directory (with trajectory.csv and summary.json).
    dir: PathBuf,
    /// A second run directory, shown in sync with the first.
    dir_b: Option<PathBuf>,
    /// Output file (default DIR/view.html, or DIR/view_vs_<DIR_B name>.html).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Run `view`.
pub fn run(a: Args) -> Result<(), Failure> {
    let mut dirs = vec![a.dir.as_path()];
    dirs.extend(a.dir_b.as_deref());
    let page = compound::view::write_view(&dirs, a.out.as_deref())?;
    writeln!(std::io::stderr(), "wrote {}", page.display())?;
    Ok(())
}
