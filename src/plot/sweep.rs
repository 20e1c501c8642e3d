//! `compound plot DIR` on a sweep directory: each metric against each swept
//! parameter, one figure per parameter (`DIR/plots/sweep_<key>.png` and `.svg`),
//! one scatter panel per figure of `sweep.csv` (the metrics and the summary's
//! constraint residual). Failed variants are left out.

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The numeric part of sweep.csv: swept keys, figure names, and per variant the
/// swept values and figures (`None` where empty).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// Swept keys (the columns between `variant` and `status`).
    pub keys: Vec<String>,
    /// Figure columns (between `status` and `error`).
    pub figures: Vec<String>,
    /// Rows of successful variants: (swept values, figures).
    pub rows: Vec<(Vec<f64>, Vec<Option<f64>>)>,
}

fn bad(path: &Path, line: usize, msg: &str) -> Error {
    Error::numerical(
        format!("{}:{line}", path.display()),
        msg.to_string(),
        vec![],
        Some("sweep.csv is written by `compound sweep`; run it again to rewrite the file".into()),
    )
}

/// Read `dir/sweep.csv`.
pub fn read_sweep_table(dir: &Path) -> Result<SweepTable> {
    let path = dir.join("sweep.csv");
    let text = std::fs::read_to_string(&path).map_err(|source| Error::Io {
        path: path.clone(),
        source,
    })?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let status = header.iter().position(|c| *c == "status");
    let (Some(status), Some(&"variant"), Some(&"error")) = (status, header.first(), header.last())
    else {
        return Err(bad(
            &path,
            1,
            "the header is not variant,KEYS...,status,FIGURES...,error",
        ));
    };
    let keys: Vec<String> = header[1..status].iter().map(|s| s.to_string()).collect();
    let figures: Vec<String> = header[status + 1..header.len() - 1]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        // The error message is the last, quoted, column; the numbers come before it.
        let head = line.split_once(",\"").map_or(line, |(h, _)| h);
        let cells: Vec<&str> = head.split(',').collect();
        if cells.len() != header.len() - 1 {
            return Err(bad(&path, i + 2, "wrong number of columns"));
        }
        if cells[status] != "ok" {
            continue;
        }
        let num = |s: &str| s.parse::<f64>().ok();
        let values: Option<Vec<f64>> = cells[1..status].iter().map(|s| num(s)).collect();
        let Some(values) = values else {
            return Err(bad(&path, i + 2, "a swept value is not a number"));
        };
        rows.push((values, cells[status + 1..].iter().map(|s| num(s)).collect()));
    }
    Ok(SweepTable {
        keys,
        figures,
        rows,
    })
}

/// The figures worth a panel: every metric and the largest constraint residual.
fn plotted(name: &str) -> bool {
    name.starts_with("metrics.") && !name.starts_with("metrics.cumulative")
        || name == "summary.max_constraint_residual"
}

/// Draw the sweep in `dir` into `dir/plots/`; returns the files written.
pub fn plot_sweep(dir: &Path) -> Result<Vec<PathBuf>> {
    super::ensure_font();
    let table = read_sweep_table(dir)?;
    let out = dir.join("plots");
    std::fs::create_dir_all(&out).map_err(|source| Error::Io {
        path: out.clone(),
        source,
    })?;
    let panels: Vec<usize> = (0..table.figures.len())
        .filter(|&j| plotted(&table.figures[j]) && table.rows.iter().any(|r| r.1[j].is_some()))
        .collect();
    let mut files = Vec::new();
    for (k, key) in table.keys.iter().enumerate() {
        let stem = format!("sweep_{}", key.replace(['.', '/'], "_"));
        let png = out.join(format!("{stem}.png"));
        let svg = out.join(format!("{stem}.svg"));
        let (w, h) = panel_size(panels.len());
        draw(
            &BitMapBackend::new(&png, (w, h)).into_drawing_area(),
            &table,
            k,
            &panels,
        )
        .map_err(|e| draw_error(&png, e))?;
        draw(
            &SVGBackend::new(&svg, (w, h)).into_drawing_area(),
            &table,
            k,
            &panels,
        )
        .map_err(|e| draw_error(&svg, e))?;
        files.extend([png, svg]);
    }
    Ok(files)
}

fn panel_size(n: usize) -> (u32, u32) {
    let cols = n.clamp(1, 3) as u32;
    let rows = n.div_ceil(3).max(1) as u32;
    (360 * cols, 280 * rows)
}

fn draw_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::numerical(
        path.display().to_string(),
        format!("drawing failed: {e}"),
        vec![],
        None,
    )
}

type DrawResult = std::result::Result<(), Box<dyn std::error::Error>>;

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    t: &SweepTable,
    k: usize,
    panels: &[usize],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    if panels.is_empty() {
        return Ok(root.present()?);
    }
    let cols = panels.len().clamp(1, 3);
    let areas = root.split_evenly((panels.len().div_ceil(3), cols));
    for (area, &j) in areas.iter().zip(panels) {
        let pts: Vec<(f64, f64)> = t
            .rows
            .iter()
            .filter_map(|(v, f)| f[j].map(|y| (v[k], y)))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let range = |it: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
            let pad = if hi > lo {
                0.05 * (hi - lo)
            } else {
                lo.abs().max(1.0) * 0.05
            };
            (lo - pad)..(hi + pad)
        };
        if pts.is_empty() {
            continue;
        }
        let xr = range(&mut pts.iter().map(|p| p.0));
        let yr = range(&mut pts.iter().map(|p| p.1));
        let name = t.figures[j].trim_start_matches("metrics.").to_string();
        let mut chart = ChartBuilder::on(area)
            .caption(&name, ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(32)
            .y_label_area_size(56)
            .build_cartesian_2d(xr, yr)?;
        chart
            .configure_mesh()
            .x_desc(t.keys[k].as_str())
            .label_style(("sans-serif", 11))
            .x_labels(5)
            .y_labels(5)
            .draw()?;
        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, BLUE.filled())))?;
    }
    Ok(root.present()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_table_and_draws_one_figure_per_key() {
        let dir = std::env::temp_dir().join(format!("compound_sweep_plot_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("sweep.csv"),
            "variant,controller.kp,model.L3,status,metrics.power_mean,summary.steps,error\n\
             0,80.0,2.0,ok,1.5,100.0,\"\"\n\
             1,100.0,2.0,failed,,,\"error: x, y\"\n\
             2,150.0,2.5,ok,2.5,100.0,\"\"\n",
        )
        .unwrap();
        let t = read_sweep_table(&dir).unwrap();
        assert_eq!(t.keys, ["controller.kp", "model.L3"]);
        assert_eq!(t.figures, ["metrics.power_mean", "summary.steps"]);
        assert_eq!(t.rows.len(), 2);
        assert_eq!(t.rows[1], (vec![150.0, 2.5], vec![Some(2.5), Some(100.0)]));
        let files = plot_sweep(&dir).unwrap();
        assert_eq!(files.len(), 4);
        assert!(files
            .iter()
            .all(|f| std::fs::metadata(f).unwrap().len() > 1000));
        std::fs::write(dir.join("sweep.csv"), "a,b\n1,2\n").unwrap();
        let e = read_sweep_table(&dir).unwrap_err().to_string();
        assert!(e.contains("sweep.csv:1"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
