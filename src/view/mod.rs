//! A self-contained HTML viewer of one or two run directories: the machine
//! animated from trajectory.csv (2D for planar machines, 3D with orbit and zoom
//! otherwise), play/pause, speed, a time slider and frame steps, the run's
//! curves with a cursor at the animation time and values with units on hover,
//! and the metrics table of metrics.json. See docs/viewer.md.
//!
//! The page has no external resources (a Content-Security-Policy forbids any
//! request); numbers are embedded as base64 `f32` arrays ([`embed`]).
//!
//! ```no_run
//! let page = compound::view::write_view(&["out/loader_tracking_eos".as_ref()], None).unwrap();
//! println!("open {}", page.display());
//! ```

pub mod data;
pub mod embed;
pub mod page;
pub mod scene;
pub mod skeleton;

use crate::error::{Error, Result};
use crate::simulation::run_dir::read::RunDir;
use std::path::{Path, PathBuf};

/// The page data of the run in `dir` (loads the run and its model).
pub fn load_run_data(dir: &Path) -> Result<data::RunData> {
    let run = RunDir::load(dir)?;
    let model = run.model()?;
    data::run_data(&run, &model)
}

/// The page for the runs in `dirs` (one, or two shown in sync).
pub fn view_html(dirs: &[&Path]) -> Result<String> {
    if dirs.is_empty() || dirs.len() > 2 {
        return Err(Error::numerical(
            "compound view",
            format!("expected one or two run directories, got {}", dirs.len()),
            vec![],
            Some("compound view DIR [DIR_B]".into()),
        ));
    }
    let runs = dirs
        .iter()
        .map(|d| load_run_data(d))
        .collect::<Result<Vec<_>>>()?;
    Ok(page::page(&runs))
}

/// Write the page for `dirs` to `out` (default `dirs[0]/view.html`, or
/// `dirs[0]/view_vs_<name of dirs[1]>.html` for two runs); returns the path.
pub fn write_view(dirs: &[&Path], out: Option<&Path>) -> Result<PathBuf> {
    let html = view_html(dirs)?;
    let path = match out {
        Some(p) => p.to_path_buf(),
        None if dirs.len() == 2 => {
            let b = dirs[1]
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "b".into());
            dirs[0].join(format!("view_vs_{b}.html"))
        }
        None => dirs[0].join("view.html"),
    };
    std::fs::write(&path, html).map_err(|source| Error::Io {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}
