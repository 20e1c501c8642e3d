//! Plots of a simulated run and side-by-side comparison of two runs (paper §5.3,
//! Figs. 5.1, 5.5 and the time histories of §5.4).
//!
//! A run directory, as written by `compound simulate`, holds `trajectory.csv`
//! (read by header names: `t`, the coordinates, `<name>_dot`, `kinetic_energy`,
//! and for controlled runs `z_<output>`, `z_<output>_d`, `P_<coord>`, `power`,
//! `v<i>`, `v<i>_d`), `summary.json` (with the scenario name and the model file)
//! and, for controlled runs, `metrics.json`.
//!
//! * [`plot_run`] writes `DIR/plots/{tracking,q,forces,kinetic_energy,power,
//!   sample_entropy,hydraulics,snapshots}.{png,svg}`; plots whose columns are absent are
//!   skipped (an uncontrolled run gives `q`, `kinetic_energy` and `snapshots`).
//! * [`compare_runs`] returns a text table of the metrics of two runs and writes
//!   overlay plots (kinetic energy, power, tracking error norms, sample entropy).
//!
//! Run directories are read by [`crate::simulation::run_dir::read`]. Text is
//! drawn with the bundled DejaVu Sans font, so no system font library is
//! needed. Bad input (missing files, malformed CSV or JSON) gives an
//! [`Error`] naming the file and what is wrong.
//!
//! ```no_run
//! let files = compound::plot::plot_run("out/loader_tracking_eos".as_ref()).unwrap();
//! let table = compound::plot::compare_runs(
//!     "out/loader_tracking_osc".as_ref(),
//!     "out/loader_tracking_eos".as_ref(),
//!     "out/compare".as_ref(),
//! )
//! .unwrap();
//! println!("{table}");
//! # let _ = files;
//! ```

mod axes;
mod bars;
mod chart;
mod compare;
pub(crate) mod compare_table;
mod figure;
mod hydraulics;
mod lines;
mod run;
mod snapshot;
pub mod units;

pub use compare::compare_runs;
pub use run::plot_run;
pub use snapshot::{body_rgb, SNAPSHOT_FRAMES};
pub mod sweep;

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

/// The bundled font (DejaVu Sans, see `assets/fonts/DejaVu-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Register the bundled font once.
fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped with the crate; should
        // registration fail anyway, drawing reports "font unavailable".
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Colours of successive series.
pub(crate) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
pub(crate) const COLOR_A: RGBColor = RGBColor(31, 119, 180);
pub(crate) const COLOR_B: RGBColor = RGBColor(214, 39, 40);
pub(crate) const LIMIT_COLOR: RGBColor = RGBColor(120, 120, 120);

/// Create `dir` and its parents.
fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })
}

/// Order named items by the position of the name in `order` (others after, by name).
fn order_by<T>(order: &[String], mut items: Vec<(String, T)>) -> Vec<(String, T)> {
    items.sort_by(|a, b| {
        let pa = order.iter().position(|n| *n == a.0).unwrap_or(usize::MAX);
        let pb = order.iter().position(|n| *n == b.0).unwrap_or(usize::MAX);
        pa.cmp(&pb).then_with(|| a.0.cmp(&b.0))
    });
    items
}
