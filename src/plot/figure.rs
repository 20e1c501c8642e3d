//! The figures the plots are made of (line panels, bar groups, the snapshot
//! composite) and writing one as PNG and SVG.

use super::snapshot::{draw_snapshots, snapshot_layout, SnapshotFigure};
use super::{bars::draw_bars, ensure_font, lines::draw_lines};
use crate::error::Result;
use crate::simulation::run_dir::read::content_error;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One curve of a panel.
#[derive(Debug, Clone)]
pub(crate) struct Series {
    pub(crate) label: String,
    pub(crate) x: Vec<f64>,
    pub(crate) y: Vec<f64>,
    pub(crate) color: RGBColor,
    pub(crate) dashed: bool,
}

impl Series {
    pub(crate) fn new(label: impl Into<String>, x: &[f64], y: &[f64], color: RGBColor) -> Series {
        Series {
            label: label.into(),
            x: x.to_vec(),
            y: y.to_vec(),
            color,
            dashed: false,
        }
    }
    pub(crate) fn dashed(mut self) -> Series {
        self.dashed = true;
        self
    }
}

/// One chart: a title, axis labels, curves and horizontal limit lines.
#[derive(Debug, Clone, Default)]
pub(crate) struct Panel {
    pub(crate) title: String,
    pub(crate) x_label: String,
    pub(crate) y_label: String,
    pub(crate) series: Vec<Series>,
    /// Horizontal reference lines (structural limits).
    pub(crate) hlines: Vec<f64>,
}

/// Panels on a grid of `columns` columns.
#[derive(Debug, Clone)]
pub(crate) struct LineFigure {
    pub(crate) title: String,
    pub(crate) panels: Vec<Panel>,
    pub(crate) columns: usize,
}

/// Grouped bars: one bar per category and group (None marked "n/a").
#[derive(Debug, Clone)]
pub(crate) struct BarFigure {
    pub(crate) title: String,
    pub(crate) y_label: String,
    pub(crate) categories: Vec<String>,
    pub(crate) groups: Vec<(String, RGBColor, Vec<Option<f64>>)>,
}

/// Any figure.
#[derive(Debug, Clone)]
pub(crate) enum Figure {
    Lines(LineFigure),
    Bars(BarFigure),
    Snapshots(SnapshotFigure),
}

pub(crate) type DrawResult = std::result::Result<(), Box<dyn std::error::Error>>;

impl Figure {
    pub(crate) fn size(&self) -> (u32, u32) {
        match self {
            Figure::Lines(f) => {
                let cols = f.columns.max(1) as u32;
                let rows = f.panels.len().div_ceil(f.columns.max(1)).max(1) as u32;
                let pw = if cols == 1 { 1100 } else { 620 };
                let ph = if rows == 1 { 480 } else { 330 };
                (pw * cols, 40 + ph * rows)
            }
            Figure::Bars(f) => ((300 + 110 * f.categories.len() as u32).max(800), 600),
            Figure::Snapshots(f) => snapshot_layout(f).2,
        }
    }

    pub(crate) fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        match self {
            Figure::Lines(f) => draw_lines(root, f)?,
            Figure::Bars(f) => draw_bars(root, f)?,
            Figure::Snapshots(f) => draw_snapshots(root, f)?,
        }
        root.present()?;
        Ok(())
    }

    /// Write `dir/stem.png` and `dir/stem.svg`.
    pub(crate) fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>> {
        ensure_font();
        let size = self.size();
        let png = dir.join(format!("{stem}.png"));
        let svg = dir.join(format!("{stem}.svg"));
        let fail = |p: &Path, e: Box<dyn std::error::Error>| {
            content_error(
                p,
                format!("could not draw the {stem} plot: {e}"),
                Some("check that the output directory is writable"),
            )
        };
        {
            let root = BitMapBackend::new(&png, size).into_drawing_area();
            self.draw(&root).map_err(|e| fail(&png, e))?;
        }
        {
            let root = SVGBackend::new(&svg, size).into_drawing_area();
            self.draw(&root).map_err(|e| fail(&svg, e))?;
        }
        // The bitmap backend reports write errors only on present; double-check.
        for p in [&png, &svg] {
            if !p.exists() {
                return Err(content_error(
                    p,
                    format!("the {stem} plot was not written"),
                    Some("check that the output directory is writable"),
                ));
            }
        }
        Ok(vec![png, svg])
    }
}

/// A figure with one panel over time.
pub(crate) fn single(title: String, y_label: &str, series: Vec<Series>) -> Figure {
    Figure::Lines(LineFigure {
        title,
        panels: vec![Panel {
            title: String::new(),
            x_label: "t [s]".into(),
            y_label: y_label.into(),
            series,
            hlines: vec![],
        }],
        columns: 1,
    })
}
