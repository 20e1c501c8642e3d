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
//!   sample_entropy,snapshots}.{png,svg}`; plots whose columns are absent are
//!   skipped (an uncontrolled run gives `q`, `kinetic_energy` and `snapshots`).
//! * [`compare_runs`] returns a text table of the metrics of two runs and writes
//!   overlay plots (kinetic energy, power, tracking error norms, sample entropy).
//!
//! Text is drawn with the bundled DejaVu Sans font, so no system font library is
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

pub mod sweep;

use crate::error::{Error, Result};
use crate::math::Pose;
use crate::model::{Constraint, CoordinateKind, JointKind, Model, OutputKind, Shape};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The bundled font (DejaVu Sans, see `assets/fonts/DejaVu-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Number of machine frames in the snapshot composite.
pub const SNAPSHOT_FRAMES: usize = 10;

/// Most points drawn per curve; longer series are reduced by min/max bucketing,
/// which keeps spikes.
const MAX_POINTS: usize = 2000;

fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped with the crate; should
        // registration fail anyway, drawing reports "font unavailable".
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn content_error(path: &Path, message: impl Into<String>, help: Option<&str>) -> Error {
    Error::numerical(
        path.display().to_string(),
        message,
        vec![],
        help.map(String::from),
    )
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

// ---------------------------------------------------------------------------
// Reading run directories
// ---------------------------------------------------------------------------

/// A numeric CSV table with a header row, read by column name.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file the table was read from (for messages).
    pub path: PathBuf,
    /// Column names in file order.
    pub names: Vec<String>,
    /// Columns, `columns[j][i]` = row i of column j.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Read and parse a CSV file.
    pub fn read(path: &Path) -> Result<Table> {
        let text = read_text(path)?;
        Table::parse(path, &text)
    }

    /// Parse CSV text; `path` is used in messages only. Every row must have as
    /// many fields as the header and every field must be a number (`NaN` and
    /// `inf` are accepted); there must be at least one data row.
    pub fn parse(path: &Path, text: &str) -> Result<Table> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err(content_error(
                path,
                "the file is empty (expected a header line and data rows)",
                Some("rerun the simulation that writes this file"),
            ));
        };
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        for (j, n) in names.iter().enumerate() {
            if n.is_empty() {
                return Err(content_error(
                    path,
                    format!("header column {} has an empty name", j + 1),
                    None,
                ));
            }
            if names[..j].contains(n) {
                return Err(content_error(
                    path,
                    format!("header names column '{n}' twice"),
                    None,
                ));
            }
        }
        let mut columns = vec![Vec::new(); names.len()];
        for (i, line) in lines {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != names.len() {
                return Err(content_error(
                    path,
                    format!(
                        "line {} has {} fields but the header has {}",
                        i + 1,
                        fields.len(),
                        names.len()
                    ),
                    Some("the file may be truncated or hand-edited; rerun the simulation"),
                ));
            }
            for (j, f) in fields.iter().enumerate() {
                let v = f.trim().parse::<f64>().map_err(|_| {
                    content_error(
                        path,
                        format!(
                            "line {}, column '{}': '{}' is not a number",
                            i + 1,
                            names[j],
                            f.trim()
                        ),
                        None,
                    )
                })?;
                columns[j].push(v);
            }
        }
        if columns.first().is_none_or(|c| c.is_empty()) {
            return Err(content_error(
                path,
                "the file has a header but no data rows",
                Some("rerun the simulation that writes this file"),
            ));
        }
        Ok(Table {
            path: path.to_path_buf(),
            names,
            columns,
        })
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|j| self.columns[j].as_slice())
    }

    /// Whether there is a column called `name`.
    pub fn has(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |c| c.len())
    }

    /// Whether there are no data rows (never true for a parsed table).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn required(&self, name: &str, help: &str) -> Result<&[f64]> {
        self.column(name).ok_or_else(|| {
            content_error(
                &self.path,
                format!("no column '{name}' in the header"),
                Some(help),
            )
        })
    }

    /// Coordinate names: the columns `X` that have a matching `X_dot`, in order.
    pub fn coordinate_names(&self) -> Vec<String> {
        self.names
            .iter()
            .filter(|n| n.as_str() != "t" && self.has(&format!("{n}_dot")))
            .cloned()
            .collect()
    }

    /// Output names: `N` for every pair of columns `z_N`, `z_N_d`.
    pub fn output_names(&self) -> Vec<String> {
        self.names
            .iter()
            .filter_map(|n| n.strip_prefix("z_"))
            .filter(|n| self.has(&format!("z_{n}_d")))
            .map(String::from)
            .collect()
    }

    /// Self-motion names: `v<i>` with a matching `v<i>_d`.
    pub fn self_motion_names(&self) -> Vec<String> {
        self.names
            .iter()
            .filter(|n| {
                n.len() > 1
                    && n.starts_with('v')
                    && n[1..].chars().all(|c| c.is_ascii_digit())
                    && self.has(&format!("{n}_d"))
            })
            .cloned()
            .collect()
    }
}

/// A run directory: trajectory, summary and (for controlled runs) metrics.
#[derive(Debug, Clone)]
pub struct RunDir {
    /// The directory.
    pub dir: PathBuf,
    /// `trajectory.csv`.
    pub trajectory: Table,
    /// `summary.json`.
    pub summary: Value,
    /// `metrics.json`, if present.
    pub metrics: Option<Value>,
}

impl RunDir {
    /// Read `trajectory.csv`, `summary.json` and, if present, `metrics.json`.
    pub fn load(dir: &Path) -> Result<RunDir> {
        if !dir.is_dir() {
            return Err(Error::Io {
                path: dir.to_path_buf(),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "run directory not found (expected trajectory.csv and summary.json in it)",
                ),
            });
        }
        let trajectory = Table::read(&dir.join("trajectory.csv"))?;
        trajectory.required(
            "t",
            "trajectory.csv must start with a time column 't' (as written by compound simulate)",
        )?;
        let summary = read_json(&dir.join("summary.json"))?;
        let mp = dir.join("metrics.json");
        let metrics = if mp.exists() {
            Some(read_json(&mp)?)
        } else {
            None
        };
        Ok(RunDir {
            dir: dir.to_path_buf(),
            trajectory,
            summary,
            metrics,
        })
    }

    /// The scenario name from `summary.json` (the directory name if absent).
    pub fn label(&self) -> String {
        match self.summary.get("scenario").and_then(Value::as_str) {
            Some(s) => s.to_string(),
            None => self
                .dir
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| self.dir.display().to_string()),
        }
    }

    /// The model file named by `summary.json` "model". A relative path is taken
    /// as written (relative to the current directory, as `compound simulate`
    /// writes it) or, failing that, relative to the run directory or one of its
    /// ancestors (so a run can be plotted from another working directory).
    pub fn model_path(&self) -> Result<PathBuf> {
        let sp = self.dir.join("summary.json");
        let Some(m) = self.summary.get("model") else {
            return Err(content_error(
                &sp,
                "no \"model\" entry (the path of the model file)",
                Some("compound simulate writes it; add \"model\": \"path/to/model.yaml\""),
            ));
        };
        let Some(m) = m.as_str() else {
            return Err(content_error(
                &sp,
                format!("\"model\" must be a string (a file path), got {m}"),
                None,
            ));
        };
        let p = PathBuf::from(m);
        if p.exists() || p.is_absolute() {
            return Ok(p);
        }
        let base = std::fs::canonicalize(&self.dir).unwrap_or_else(|_| self.dir.clone());
        for anc in base.ancestors() {
            let c = anc.join(&p);
            if c.exists() {
                return Ok(c);
            }
        }
        Err(content_error(
            &sp,
            format!(
                "the model file '{m}' was not found (relative to the current directory, the run directory or its ancestors)"
            ),
            Some("run from the directory the simulation was run from, or fix \"model\""),
        ))
    }

    /// Load the model named by `summary.json`.
    pub fn model(&self) -> Result<Model> {
        crate::load_model(self.model_path()?)
    }

    fn metric_path(&self) -> PathBuf {
        self.dir.join("metrics.json")
    }
}

fn read_json(path: &Path) -> Result<Value> {
    let text = read_text(path)?;
    let v: Value = serde_json::from_str(&text).map_err(|e| {
        content_error(
            path,
            format!("not valid JSON: {e}"),
            Some("rerun the simulation that writes this file"),
        )
    })?;
    if !v.is_object() {
        return Err(content_error(
            path,
            "expected a JSON object at the top level",
            None,
        ));
    }
    Ok(v)
}

/// A point in a plot's data coordinates.
type Pt = (f64, f64);
/// Curves by name.
type NamedCurves = Vec<(String, Vec<Pt>)>;
/// A line segment: from, to, colour, pixel width.
type Segment = (Pt, Pt, RGBColor, u32);
/// A path: legend label, points, colour, dashed.
type LabelledPath = (String, Vec<Pt>, RGBColor, bool);

/// Cumulative sample-entropy curves `[(prefix length, SampEn or NaN)]` per
/// coordinate from metrics.json (empty if the key is absent).
fn cumulative_curves(path: &Path, metrics: &Value) -> Result<NamedCurves> {
    let Some(c) = metrics.get("cumulative_sample_entropy") else {
        return Ok(vec![]);
    };
    let Some(obj) = c.as_object() else {
        return Err(content_error(
            path,
            "\"cumulative_sample_entropy\" must be an object of coordinate name to [[prefix_len, value], ...]",
            None,
        ));
    };
    let mut out = Vec::new();
    for (name, curve) in obj {
        let bad = || {
            content_error(
                path,
                format!("\"cumulative_sample_entropy\".\"{name}\" must be a list of [prefix_len, value or null] pairs"),
                None,
            )
        };
        let arr = curve.as_array().ok_or_else(bad)?;
        let mut pts = Vec::with_capacity(arr.len());
        for p in arr {
            let pair = p.as_array().filter(|a| a.len() == 2).ok_or_else(bad)?;
            let n = pair[0].as_f64().ok_or_else(bad)?;
            let v = match &pair[1] {
                Value::Null => f64::NAN,
                x => x.as_f64().ok_or_else(bad)?,
            };
            pts.push((n, v));
        }
        out.push((name.clone(), pts));
    }
    Ok(out)
}

/// Per-coordinate values of an object-valued metric (`null` → None).
fn metric_map(path: &Path, metrics: &Value, key: &str) -> Result<Vec<(String, Option<f64>)>> {
    let Some(v) = metrics.get(key) else {
        return Ok(vec![]);
    };
    let Some(obj) = v.as_object() else {
        return Err(content_error(
            path,
            format!("\"{key}\" must be an object of coordinate name to number"),
            None,
        ));
    };
    obj.iter()
        .map(|(k, x)| match x {
            Value::Null => Ok((k.clone(), None)),
            x => x.as_f64().map(|f| (k.clone(), Some(f))).ok_or_else(|| {
                content_error(
                    path,
                    format!("\"{key}\".\"{k}\" must be a number or null, got {x}"),
                    None,
                )
            }),
        })
        .collect()
}

// ---------------------------------------------------------------------------
// Figures
// ---------------------------------------------------------------------------

const PALETTE: [RGBColor; 10] = [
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
const COLOR_A: RGBColor = RGBColor(31, 119, 180);
const COLOR_B: RGBColor = RGBColor(214, 39, 40);
const LIMIT_COLOR: RGBColor = RGBColor(120, 120, 120);

#[derive(Debug, Clone)]
struct Series {
    label: String,
    x: Vec<f64>,
    y: Vec<f64>,
    color: RGBColor,
    dashed: bool,
}

impl Series {
    fn new(label: impl Into<String>, x: &[f64], y: &[f64], color: RGBColor) -> Series {
        Series {
            label: label.into(),
            x: x.to_vec(),
            y: y.to_vec(),
            color,
            dashed: false,
        }
    }
    fn dashed(mut self) -> Series {
        self.dashed = true;
        self
    }
}

#[derive(Debug, Clone, Default)]
struct Panel {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    /// Horizontal reference lines (structural limits).
    hlines: Vec<f64>,
}

#[derive(Debug, Clone)]
struct LineFigure {
    title: String,
    panels: Vec<Panel>,
    columns: usize,
}

#[derive(Debug, Clone)]
struct BarFigure {
    title: String,
    y_label: String,
    categories: Vec<String>,
    groups: Vec<(String, RGBColor, Vec<Option<f64>>)>,
}

/// One machine frame of the snapshot composite, in world x–y.
#[derive(Debug, Clone, Default)]
struct Frame {
    t: f64,
    /// Filled convex outlines with their colour and body index.
    polys: Vec<(Vec<Pt>, RGBColor, usize)>,
    /// Line segments (from, to, colour, pixel width).
    lines: Vec<Segment>,
    /// Pin positions.
    pins: Vec<(f64, f64)>,
    /// Label position (an output point), if any.
    tag: Option<(f64, f64)>,
}

#[derive(Debug, Clone)]
struct SnapshotFigure {
    title: String,
    frames: Vec<Frame>,
    /// Fixed lines drawn once (ground rails).
    rails: Vec<((f64, f64), (f64, f64))>,
    /// Paths (label, points, colour, dashed).
    paths: Vec<LabelledPath>,
}

#[derive(Debug, Clone)]
enum Figure {
    Lines(LineFigure),
    Bars(BarFigure),
    Snapshots(SnapshotFigure),
}

type DrawResult = std::result::Result<(), Box<dyn std::error::Error>>;

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    if hi - lo > 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let p = (hi - lo) * frac;
        (lo - p, hi + p)
    } else {
        let p = if lo.abs() > 0.0 { 0.05 * lo.abs() } else { 1.0 };
        (lo - p, hi + p)
    }
}

/// Split at non-finite points and reduce long runs to at most [`MAX_POINTS`]
/// by keeping the min and max of each bucket.
fn segments(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let n = x.len().min(y.len());
    let bucket = n.div_ceil(MAX_POINTS / 2).max(1);
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut i = 0;
    while i < n {
        let end = (i + bucket).min(n);
        let mut lo: Option<usize> = None;
        let mut hi: Option<usize> = None;
        let mut broken = false;
        for k in i..end {
            if !(x[k].is_finite() && y[k].is_finite()) {
                broken = true;
                continue;
            }
            if lo.is_none_or(|l| y[k] < y[l]) {
                lo = Some(k);
            }
            if hi.is_none_or(|h| y[k] > y[h]) {
                hi = Some(k);
            }
        }
        if let (Some(l), Some(h)) = (lo, hi) {
            let (a, b) = if l <= h { (l, h) } else { (h, l) };
            cur.push((x[a], y[a]));
            if b != a {
                cur.push((x[b], y[b]));
            }
        }
        if broken && !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
        i = end;
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// A tick label for value `v` on an axis spanning `span`: enough decimals for
/// the tick spacing, trailing zeros trimmed, no "-0"; scientific notation for
/// very large or very small magnitudes.
fn tick(v: f64, span: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let m = v.abs().max(span.abs());
    if !(1e-3..1e5).contains(&m) {
        if v.abs() < 1e-9 * m {
            return "0".into();
        }
        return format!("{v:.2e}");
    }
    let step = span.abs() / 10.0;
    let dec = if step > 0.0 {
        (2.0 - step.log10().floor()).clamp(0.0, 9.0) as usize
    } else {
        2
    };
    let mut s = format!("{v:.dec$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s == "-0" {
        s = "0".into();
    }
    s
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let xr = finite_range(p.series.iter().flat_map(|s| s.x.iter().copied()))
        .map(|r| padded(r, 0.0))
        .unwrap_or((0.0, 1.0));
    let yr = finite_range(
        p.series
            .iter()
            .flat_map(|s| s.y.iter().copied())
            .chain(p.hlines.iter().copied()),
    )
    .map(|r| padded(r, 0.06))
    .unwrap_or((-1.0, 1.0));
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    let (xs, ys) = (xr.1 - xr.0, yr.1 - yr.0);
    let fx = move |v: &f64| tick(*v, xs);
    let fy = move |v: &f64| tick(*v, ys);
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()?;
    for &h in &p.hlines {
        chart.draw_series(DashedLineSeries::new(
            [(xr.0, h), (xr.1, h)],
            6,
            4,
            LIMIT_COLOR.stroke_width(1),
        ))?;
    }
    let mut labelled = false;
    for s in &p.series {
        let style = s.color.stroke_width(2);
        let mut first = true;
        for seg in segments(&s.x, &s.y) {
            let anno = if s.dashed {
                chart.draw_series(DashedLineSeries::new(seg, 8, 5, style))?
            } else {
                chart.draw_series(LineSeries::new(seg, style))?
            };
            if first && !s.label.is_empty() {
                let c = s.color;
                let dashed = s.dashed;
                anno.label(s.label.as_str()).legend(move |(x, y)| {
                    let st = c.stroke_width(2);
                    if dashed {
                        PathElement::new(vec![(x, y), (x + 8, y)], st)
                    } else {
                        PathElement::new(vec![(x, y), (x + 20, y)], st)
                    }
                });
                labelled = true;
            }
            first = false;
        }
    }
    if labelled && p.series.len() > 1 {
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 13))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

fn draw_lines<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, f: &LineFigure) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let body = root.titled(&f.title, ("sans-serif", 22))?;
    let cols = f.columns.max(1);
    let rows = f.panels.len().div_ceil(cols).max(1);
    let areas = body.split_evenly((rows, cols));
    for (area, p) in areas.iter().zip(&f.panels) {
        draw_panel(area, p)?;
    }
    Ok(())
}

fn draw_bars<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, f: &BarFigure) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let n = f.categories.len().max(1);
    let yr = finite_range(
        f.groups
            .iter()
            .flat_map(|g| g.2.iter().filter_map(|v| *v))
            .chain([0.0]),
    )
    .unwrap_or((0.0, 1.0));
    let yr = (
        if yr.0 < 0.0 { yr.0 * 1.1 } else { 0.0 },
        if yr.1 > 0.0 { yr.1 * 1.15 } else { 1.0 },
    );
    let mut chart = ChartBuilder::on(root)
        .caption(&f.title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, yr.0..yr.1)?;
    let ys = yr.1 - yr.0;
    let fy = move |v: &f64| tick(*v, ys);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_label_formatter(&fy)
        .y_desc(f.y_label.as_str())
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()?;
    // Category names under the axis, centred on their bar groups.
    let style = ("sans-serif", 15)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Top));
    for (i, c) in f.categories.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(i as f64, yr.0));
        root.draw(&Text::new(c.as_str(), (px, py + 8), style.clone()))?;
    }
    let g = f.groups.len().max(1) as f64;
    let w = 0.8 / g;
    for (gi, (label, color, values)) in f.groups.iter().enumerate() {
        let c = *color;
        let rects: Vec<Rectangle<(f64, f64)>> = values
            .iter()
            .enumerate()
            .filter_map(|(i, v)| {
                let v = (*v)?;
                v.is_finite().then(|| {
                    let x0 = i as f64 - 0.4 + gi as f64 * w;
                    Rectangle::new([(x0 + 0.05 * w, 0.0), (x0 + 0.95 * w, v)], c.filled())
                })
            })
            .collect();
        chart
            .draw_series(rects)?
            .label(label.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], c.filled()));
        // Mark missing (undefined) values.
        let missing: Vec<_> = values
            .iter()
            .enumerate()
            .filter(|(_, v)| !v.is_some_and(f64::is_finite))
            .map(|(i, _)| {
                let x = i as f64 - 0.4 + (gi as f64 + 0.5) * w;
                Text::new(
                    "n/a",
                    (x, 0.0),
                    ("sans-serif", 13)
                        .into_font()
                        .color(&c)
                        .pos(Pos::new(HPos::Center, VPos::Bottom)),
                )
            })
            .collect();
        chart.draw_series(missing)?;
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// Layout of the snapshot chart: margins and label areas in pixels.
const SNAP_W: u32 = 1400;
const SNAP_MARGIN: u32 = 15;
const SNAP_XLABEL: u32 = 45;
const SNAP_YLABEL: u32 = 60;
const SNAP_TITLE: u32 = 40;

/// World bounds of the snapshot figure, padded, and the canvas size that gives
/// an equal aspect ratio.
fn snapshot_layout(f: &SnapshotFigure) -> ((f64, f64), (f64, f64), (u32, u32)) {
    let xs = f
        .frames
        .iter()
        .flat_map(|fr| {
            fr.polys
                .iter()
                .flat_map(|p| p.0.iter().copied())
                .chain(fr.lines.iter().flat_map(|l| [l.0, l.1]))
        })
        .chain(f.paths.iter().flat_map(|p| p.1.iter().copied()))
        .collect::<Vec<_>>();
    let xr = finite_range(xs.iter().map(|p| p.0)).unwrap_or((-1.0, 1.0));
    let yr = finite_range(xs.iter().map(|p| p.1)).unwrap_or((-1.0, 1.0));
    let span = (xr.1 - xr.0).max(yr.1 - yr.0).max(1e-6);
    let pad = 0.06 * span;
    let mut xr = (xr.0 - pad, xr.1 + pad);
    let mut yr = (yr.0 - pad, yr.1 + pad);
    let pw = (SNAP_W - 2 * SNAP_MARGIN - SNAP_YLABEL) as f64;
    let ph = (pw * (yr.1 - yr.0) / (xr.1 - xr.0)).clamp(350.0, 1300.0);
    // Widen whichever range is short so that one metre is the same in x and y.
    let scale = (pw / (xr.1 - xr.0)).min(ph / (yr.1 - yr.0));
    let (wx, wy) = (pw / scale, ph / scale);
    let (cx, cy) = ((xr.0 + xr.1) / 2.0, (yr.0 + yr.1) / 2.0);
    xr = (cx - wx / 2.0, cx + wx / 2.0);
    yr = (cy - wy / 2.0, cy + wy / 2.0);
    let h = ph.round() as u32 + 2 * SNAP_MARGIN + SNAP_XLABEL + SNAP_TITLE;
    (xr, yr, (SNAP_W, h))
}

fn draw_snapshots<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &SnapshotFigure,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (xr, yr, _) = snapshot_layout(f);
    let (w, _) = root.dim_in_pixel();
    let title = root.titled(&f.title, ("sans-serif", 20))?;
    let (_, th) = title.dim_in_pixel();
    // The title area takes whatever `titled` reserves; re-fit y to keep the aspect.
    let pw = w.saturating_sub(2 * SNAP_MARGIN + SNAP_YLABEL).max(1) as f64;
    let ph = (th.saturating_sub(2 * SNAP_MARGIN + SNAP_XLABEL)).max(1) as f64;
    let scale = pw / (xr.1 - xr.0);
    let cy = (yr.0 + yr.1) / 2.0;
    let yr = (cy - ph / scale / 2.0, cy + ph / scale / 2.0);
    let mut chart = ChartBuilder::on(&title)
        .margin(SNAP_MARGIN)
        .x_label_area_size(SNAP_XLABEL)
        .y_label_area_size(SNAP_YLABEL)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    let (xs, ys) = (xr.1 - xr.0, yr.1 - yr.0);
    let fx = move |v: &f64| tick(*v, xs);
    let fy = move |v: &f64| tick(*v, ys);
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc("x [m]")
        .y_desc("y [m]")
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(RGBColor(242, 242, 242))
        .bold_line_style(RGBColor(222, 222, 222))
        .draw()?;
    for &(a, b) in &f.rails {
        chart.draw_series(LineSeries::new(
            [a, b],
            RGBColor(90, 90, 90).stroke_width(3),
        ))?;
    }
    for (label, pts, color, dashed) in &f.paths {
        let st = color.mix(0.9).stroke_width(if *dashed { 1 } else { 3 });
        let c = *color;
        let d = *dashed;
        let anno = if *dashed {
            chart.draw_series(DashedLineSeries::new(pts.clone(), 8, 6, st))?
        } else {
            chart.draw_series(LineSeries::new(pts.clone(), st))?
        };
        anno.label(label.as_str()).legend(move |(x, y)| {
            let l = if d { 8 } else { 20 };
            PathElement::new(vec![(x, y), (x + l, y)], c.stroke_width(2))
        });
    }
    let n = f.frames.len();
    for (k, fr) in f.frames.iter().enumerate() {
        let s = if n > 1 {
            k as f64 / (n - 1) as f64
        } else {
            1.0
        };
        let alpha = 0.12 + 0.88 * s * s;
        for (poly, c, _) in &fr.polys {
            chart.draw_series(std::iter::once(Polygon::new(
                poly.clone(),
                c.mix(0.45 * alpha).filled(),
            )))?;
            let mut closed = poly.clone();
            if let Some(&p0) = poly.first() {
                closed.push(p0);
            }
            chart.draw_series(std::iter::once(PathElement::new(
                closed,
                c.mix(alpha).stroke_width(2),
            )))?;
        }
        for &(a, b, c, wpx) in &fr.lines {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![a, b],
                c.mix(alpha).stroke_width(wpx),
            )))?;
        }
        for &p in &fr.pins {
            chart.draw_series(std::iter::once(Circle::new(
                p,
                3,
                BLACK.mix(alpha).filled(),
            )))?;
        }
        if let Some(p) = fr.tag {
            chart.draw_series(std::iter::once(Text::new(
                format!("{:.2} s", fr.t),
                p,
                ("sans-serif", 12)
                    .into_font()
                    .color(&BLACK.mix(0.3 + 0.7 * alpha)),
            )))?;
        }
    }
    if !f.paths.is_empty() {
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 14))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

impl Figure {
    fn size(&self) -> (u32, u32) {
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

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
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
    fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>> {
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

// ---------------------------------------------------------------------------
// Units and the model
// ---------------------------------------------------------------------------

fn is_angle_coord(model: Option<&Model>, name: &str) -> Option<bool> {
    let m = model?;
    let c = &m.coordinates[m.coord(name)?.0];
    Some(match c.kind {
        CoordinateKind::Joint { joint, .. } => matches!(
            m.joints[joint.0].kind,
            JointKind::Revolute { .. } | JointKind::Spherical
        ),
        CoordinateKind::ActuatorLength { .. } => false,
    })
}

fn coord_unit(model: Option<&Model>, name: &str) -> &'static str {
    match is_angle_coord(model, name) {
        Some(true) => "rad",
        Some(false) => "m",
        None => "",
    }
}

fn force_unit(model: Option<&Model>, name: &str) -> &'static str {
    match is_angle_coord(model, name) {
        Some(true) => "N·m",
        Some(false) => "N",
        None => "",
    }
}

fn output_is_angle(model: Option<&Model>, name: &str) -> Option<bool> {
    model?
        .outputs
        .iter()
        .find(|o| o.name == name)
        .map(|o| o.is_angle)
}

fn unit_label(what: &str, unit: &str) -> String {
    if unit.is_empty() {
        what.to_string()
    } else {
        format!("{what} [{unit}]")
    }
}

// ---------------------------------------------------------------------------
// The snapshot composite
// ---------------------------------------------------------------------------

fn world(pose: &Pose<f64>, p: &[f64; 3]) -> (f64, f64) {
    let w = pose.point(p);
    (w[0], w[1])
}

fn compose(body: &Pose<f64>, local: &crate::model::Iso, p: &[f64; 3]) -> (f64, f64) {
    let mut b = local.trans;
    for i in 0..3 {
        b[i] += local.rot[i][0] * p[0] + local.rot[i][1] * p[1] + local.rot[i][2] * p[2];
    }
    world(body, &b)
}

fn circle_points(c: (f64, f64), r: f64, n: usize) -> impl Iterator<Item = (f64, f64)> {
    (0..n).map(move |k| {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        (c.0 + r * a.cos(), c.1 + r * a.sin())
    })
}

/// Convex hull (Andrew's monotone chain), counter-clockwise.
fn convex_hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.retain(|p| p.0.is_finite() && p.1.is_finite());
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The x–y projection of a shape on a body at `pose`, as a convex polygon.
fn shape_outline(pose: &Pose<f64>, shape: &Shape) -> Vec<(f64, f64)> {
    let pts: Vec<(f64, f64)> = match shape {
        Shape::Cuboid {
            half_extents: h,
            pose: sp,
        } => {
            let mut v = Vec::with_capacity(8);
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        v.push(compose(pose, sp, &[sx * h[0], sy * h[1], sz * h[2]]));
                    }
                }
            }
            v
        }
        Shape::Ball { radius, pose: sp } => {
            circle_points(compose(pose, sp, &[0.0; 3]), *radius, 40).collect()
        }
        Shape::Capsule { a, b, radius } => {
            let (pa, pb) = (world(pose, a), world(pose, b));
            circle_points(pa, *radius, 32)
                .chain(circle_points(pb, *radius, 32))
                .collect()
        }
        Shape::Cylinder {
            radius,
            length,
            pose: sp,
        } => {
            let mut v = Vec::with_capacity(64);
            for z in [-0.5 * length, 0.5 * length] {
                for k in 0..32 {
                    let a = std::f64::consts::TAU * k as f64 / 32.0;
                    v.push(compose(pose, sp, &[radius * a.cos(), radius * a.sin(), z]));
                }
            }
            v
        }
    };
    convex_hull(pts)
}

const BODY_COLORS: [RGBColor; 8] = [
    RGBColor(70, 110, 170),
    RGBColor(230, 150, 20),
    RGBColor(60, 150, 80),
    RGBColor(150, 70, 160),
    RGBColor(40, 150, 170),
    RGBColor(170, 120, 60),
    RGBColor(200, 80, 120),
    RGBColor(110, 110, 110),
];
const PATH_COLORS: [RGBColor; 3] = [
    RGBColor(225, 0, 120),
    RGBColor(0, 140, 120),
    RGBColor(120, 60, 200),
];
const ACTUATOR_COLOR: RGBColor = RGBColor(170, 20, 20);
const LINK_COLOR: RGBColor = RGBColor(30, 30, 30);

fn body_color(b: usize) -> RGBColor {
    if b == 0 {
        RGBColor(90, 90, 90)
    } else {
        BODY_COLORS[(b - 1) % BODY_COLORS.len()]
    }
}

fn point_xy(model: &Model, poses: &[Pose<f64>], p: crate::model::PointId) -> (f64, f64) {
    let pt = crate::kinematics::maps::point_position(model, poses, p);
    (pt[0], pt[1])
}

/// Points whose x and y are both outputs: (point, x output name, y output name).
fn planar_output_points(model: &Model) -> Vec<(crate::model::PointId, String, String)> {
    let mut out = Vec::new();
    for o in &model.outputs {
        if let OutputKind::PointComponent { point, axis: 0 } = o.kind {
            if let Some(oy) = model.outputs.iter().find(
                |p| matches!(p.kind, OutputKind::PointComponent { point: q, axis: 1 } if q == point),
            ) {
                out.push((point, o.name.clone(), oy.name.clone()));
            }
        }
    }
    out
}

fn frame_at(model: &Model, q: &[f64], t: f64, tag_point: Option<crate::model::PointId>) -> Frame {
    let poses = crate::kinematics::maps::body_poses_f64(model, q);
    let mut fr = Frame {
        t,
        ..Frame::default()
    };
    for (b, body) in model.bodies.iter().enumerate() {
        for s in &body.shapes {
            let poly = shape_outline(&poses[b], s);
            if poly.len() >= 2 {
                fr.polys.push((poly, body_color(b), b));
            }
        }
    }
    for a in &model.actuators {
        let (p0, p1) = (
            point_xy(model, &poses, a.from),
            point_xy(model, &poses, a.to),
        );
        // Barrel (thick) over the first 55 %, rod (thin) to the far eye.
        let mid = (p0.0 + 0.55 * (p1.0 - p0.0), p0.1 + 0.55 * (p1.1 - p0.1));
        fr.lines.push((p0, p1, ACTUATOR_COLOR, 3));
        fr.lines.push((p0, mid, ACTUATOR_COLOR, 8));
        fr.pins.extend([p0, p1]);
    }
    for blk in &model.constraints {
        if let Constraint::Distance { a, b, .. } = blk.constraint {
            let (p0, p1) = (point_xy(model, &poses, a), point_xy(model, &poses, b));
            fr.lines.push((p0, p1, LINK_COLOR, 2));
            fr.pins.extend([p0, p1]);
        }
    }
    if let Some(p) = tag_point {
        let (x, y) = point_xy(model, &poses, p);
        fr.tag = Some((x + 0.03, y + 0.03));
        fr.pins.push((x, y));
    }
    fr
}

fn q_matrix(model: &Model, tr: &Table) -> Result<Vec<Vec<f64>>> {
    let mut cols = Vec::with_capacity(model.nq());
    for c in &model.coordinates {
        cols.push(tr.column(&c.name).ok_or_else(|| {
            content_error(
                &tr.path,
                format!(
                    "no column for coordinate '{}' of model '{}' (columns: {})",
                    c.name,
                    model.name,
                    tr.names.join(", ")
                ),
                Some("the trajectory and the model in summary.json must belong together"),
            )
        })?);
    }
    Ok((0..tr.len())
        .map(|i| cols.iter().map(|c| c[i]).collect())
        .collect())
}

fn snapshot_figure(run: &RunDir, model: &Model) -> Result<SnapshotFigure> {
    let tr = &run.trajectory;
    let t = tr.required("t", "")?;
    let qs = q_matrix(model, tr)?;
    let n = tr.len();
    let nf = SNAPSHOT_FRAMES.min(n).max(1);
    let (t0, t1) = (t[0], t[n - 1]);
    let mut idx: Vec<usize> = (0..nf)
        .map(|k| {
            let target = if nf > 1 {
                t0 + (t1 - t0) * k as f64 / (nf - 1) as f64
            } else {
                t0
            };
            let mut best = 0;
            for i in 0..n {
                if (t[i] - target).abs() < (t[best] - target).abs() {
                    best = i;
                }
            }
            best
        })
        .collect();
    idx.dedup();
    let outs = planar_output_points(model);
    let tag = outs.first().map(|o| o.0);
    let mut frames = Vec::with_capacity(idx.len());
    for &i in &idx {
        if qs[i].iter().all(|v| v.is_finite()) {
            frames.push(frame_at(model, &qs[i], t[i], tag));
        }
    }
    if frames.is_empty() {
        return Err(content_error(
            &tr.path,
            "no row with finite coordinates to draw the snapshots from",
            None,
        ));
    }
    // Paths of planar output points, and their desired paths when recorded.
    let mut paths = Vec::new();
    let stride = n.div_ceil(MAX_POINTS).max(1);
    for (pi, (p, ox, oy)) in outs.iter().enumerate() {
        let pts: Vec<(f64, f64)> = (0..n)
            .step_by(stride)
            .filter(|&i| qs[i].iter().all(|v| v.is_finite()))
            .map(|i| {
                point_xy(
                    model,
                    &crate::kinematics::maps::body_poses_f64(model, &qs[i]),
                    *p,
                )
            })
            .collect();
        let name = &model.points[p.0].name;
        let c = PATH_COLORS[pi % PATH_COLORS.len()];
        paths.push((format!("path of {name}"), pts, c, false));
        if let (Some(xd), Some(yd)) = (
            tr.column(&format!("z_{ox}_d")),
            tr.column(&format!("z_{oy}_d")),
        ) {
            let pts: Vec<(f64, f64)> = (0..n)
                .step_by(stride)
                .map(|i| (xd[i], yd[i]))
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            paths.push((format!("desired path of {name}"), pts, BLACK, true));
        }
    }
    // Rails: prismatic joints on the ground, drawn along their axis across the frames.
    let mut rails = Vec::new();
    for j in &model.joints {
        if let (JointKind::Prismatic { axis }, true) = (j.kind, j.parent.0 == 0) {
            let r = &j.origin.rot;
            let d = [
                r[0][0] * axis[0] + r[0][1] * axis[1] + r[0][2] * axis[2],
                r[1][0] * axis[0] + r[1][1] * axis[1] + r[1][2] * axis[2],
            ];
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if len < 1e-9 {
                continue;
            }
            let o = (j.origin.trans[0], j.origin.trans[1]);
            // Extent of the child body's travel plus its size.
            let child = j.child.0;
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for fr in &frames {
                for (poly, _, _) in fr.polys.iter().filter(|p| p.2 == child) {
                    for p in poly {
                        let s = ((p.0 - o.0) * d[0] + (p.1 - o.1) * d[1]) / (len * len);
                        lo = lo.min(s);
                        hi = hi.max(s);
                    }
                }
            }
            if lo < hi {
                let ext = 0.15 * (hi - lo);
                let (a, b) = (lo - ext, hi + ext);
                rails.push((
                    (o.0 + a * d[0], o.1 + a * d[1]),
                    (o.0 + b * d[0], o.1 + b * d[1]),
                ));
            }
        }
    }
    let dt = if frames.len() > 1 {
        (frames[frames.len() - 1].t - frames[0].t) / (frames.len() - 1) as f64
    } else {
        0.0
    };
    let title = format!(
        "{}: {} frames, t = {:.2} to {:.2} s every {:.2} s (earlier frames fainter)",
        run.label(),
        frames.len(),
        frames[0].t,
        frames[frames.len() - 1].t,
        dt
    );
    Ok(SnapshotFigure {
        title,
        frames,
        rails,
        paths,
    })
}

// ---------------------------------------------------------------------------
// plot_run
// ---------------------------------------------------------------------------

fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })
}

/// Write the plots of the run in `dir` into `dir/plots/`, each as PNG and SVG:
///
/// * `tracking` – each output z against z_d over time, one panel per output
///   (and the self-motion coordinates v against v_d when tracked);
/// * `q` – every coordinate q_i(t), with its structural limits dashed;
/// * `forces` – the controller's generalized forces P_i(t);
/// * `kinetic_energy` – T(t);
/// * `power` – the non-regenerative power Σ max(P_i q̇_i, 0) over time;
/// * `sample_entropy` – the cumulative sample-entropy curves from metrics.json;
/// * `snapshots` – the machine's geometry in the x–y plane at
///   [`SNAPSHOT_FRAMES`] regular times, earlier frames fainter, with the path
///   of the output point (and its desired path).
///
/// Plots whose data are absent are skipped (an uncontrolled run gives `q`,
/// `kinetic_energy` and `snapshots`). Returns the files written.
///
/// Errors: a missing or malformed `trajectory.csv`, `summary.json` or
/// `metrics.json`, a model that does not load or does not match the trajectory,
/// or an unwritable output directory.
pub fn plot_run(dir: &Path) -> Result<Vec<PathBuf>> {
    let run = RunDir::load(dir)?;
    let model = run.model()?;
    let snap = snapshot_figure(&run, &model)?;
    let cumulative = match &run.metrics {
        Some(m) => cumulative_curves(&run.metric_path(), m)?,
        None => vec![],
    };
    let tr = &run.trajectory;
    let t = tr.required("t", "")?;
    let label = run.label();
    let m = Some(&model);
    let mut figs: Vec<(&str, Figure)> = Vec::new();

    // Tracking.
    let mut panels = Vec::new();
    for (i, o) in tr.output_names().iter().enumerate() {
        let (Some(z), Some(zd)) = (tr.column(&format!("z_{o}")), tr.column(&format!("z_{o}_d")))
        else {
            continue;
        };
        let unit = match output_is_angle(m, o) {
            Some(true) => "rad",
            Some(false) => "m",
            None => "",
        };
        let c = PALETTE[i % PALETTE.len()];
        panels.push(Panel {
            title: format!("output {o}"),
            x_label: "t [s]".into(),
            y_label: unit_label(o, unit),
            series: vec![
                Series::new(format!("{o} (z)"), t, z, c),
                Series::new(format!("{o} desired (z_d)"), t, zd, BLACK).dashed(),
            ],
            hlines: vec![],
        });
    }
    for (i, v) in tr.self_motion_names().iter().enumerate() {
        let (Some(x), Some(xd)) = (tr.column(v), tr.column(&format!("{v}_d"))) else {
            continue;
        };
        let c = PALETTE[(i + 4) % PALETTE.len()];
        panels.push(Panel {
            title: format!("self-motion coordinate {v}"),
            x_label: "t [s]".into(),
            y_label: v.clone(),
            series: vec![
                Series::new(v.clone(), t, x, c),
                Series::new(format!("{v} desired"), t, xd, BLACK).dashed(),
            ],
            hlines: vec![],
        });
    }
    if !panels.is_empty() {
        figs.push((
            "tracking",
            Figure::Lines(LineFigure {
                title: format!("{label}: outputs z (solid) and references z_d (dashed)"),
                panels,
                columns: 1,
            }),
        ));
    }

    // Coordinates, with limits.
    let coords = tr.coordinate_names();
    let mut panels = Vec::new();
    for (i, c) in coords.iter().enumerate() {
        let Some(x) = tr.column(c) else { continue };
        let hlines = model
            .coord(c)
            .and_then(|id| model.coordinates[id.0].limits)
            .map(|(lo, hi)| vec![lo, hi])
            .unwrap_or_default();
        panels.push(Panel {
            title: c.clone(),
            x_label: "t [s]".into(),
            y_label: unit_label(c, coord_unit(m, c)),
            series: vec![Series::new(c.clone(), t, x, PALETTE[i % PALETTE.len()])],
            hlines,
        });
    }
    if !panels.is_empty() {
        figs.push((
            "q",
            Figure::Lines(LineFigure {
                title: format!("{label}: coordinates q(t) (dashed: structural limits)"),
                panels,
                columns: 2,
            }),
        ));
    }

    // Generalized forces.
    let mut panels = Vec::new();
    for (i, c) in coords.iter().enumerate() {
        let Some(p) = tr.column(&format!("P_{c}")) else {
            continue;
        };
        panels.push(Panel {
            title: match model.coord(c) {
                Some(id) if !model.coordinates[id.0].is_input => format!("P_{c} (passive)"),
                _ => format!("P_{c}"),
            },
            x_label: "t [s]".into(),
            y_label: unit_label(&format!("P_{c}"), force_unit(m, c)),
            series: vec![Series::new(
                format!("P_{c}"),
                t,
                p,
                PALETTE[i % PALETTE.len()],
            )],
            hlines: vec![],
        });
    }
    if !panels.is_empty() {
        figs.push((
            "forces",
            Figure::Lines(LineFigure {
                title: format!("{label}: controller generalized forces P(t)"),
                panels,
                columns: 2,
            }),
        ));
    }

    if let Some(ke) = tr.column("kinetic_energy") {
        figs.push((
            "kinetic_energy",
            single(
                format!("{label}: kinetic energy T(t)"),
                "T [J]",
                vec![Series::new("T", t, ke, PALETTE[0])],
            ),
        ));
    }
    if let Some(p) = tr.column("power") {
        figs.push((
            "power",
            single(
                format!("{label}: non-regenerative power Σ max(P_i·dq_i/dt, 0)"),
                "power [W]",
                vec![Series::new("power", t, p, PALETTE[1])],
            ),
        ));
    }
    if !cumulative.is_empty() {
        let series = order_by(&coords, cumulative)
            .into_iter()
            .enumerate()
            .map(|(i, (c, pts))| {
                let (x, y): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
                Series::new(c, &x, &y, PALETTE[i % PALETTE.len()])
            })
            .collect();
        figs.push((
            "sample_entropy",
            Figure::Lines(LineFigure {
                title: format!("{label}: cumulative sample entropy SampEn(2, 0.2σ)"),
                panels: vec![Panel {
                    title: String::new(),
                    x_label: "samples N".into(),
                    y_label: "SampEn".into(),
                    series,
                    hlines: vec![],
                }],
                columns: 1,
            }),
        ));
    }
    figs.push(("snapshots", Figure::Snapshots(snap)));

    let out = dir.join("plots");
    create_dir(&out)?;
    let mut files = Vec::new();
    for (stem, f) in &figs {
        files.extend(f.save(&out, stem)?);
    }
    Ok(files)
}

fn single(title: String, y_label: &str, series: Vec<Series>) -> Figure {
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

/// Order named items by the position of the name in `order` (others after, by name).
fn order_by<T>(order: &[String], mut items: Vec<(String, T)>) -> Vec<(String, T)> {
    items.sort_by(|a, b| {
        let pa = order.iter().position(|n| *n == a.0).unwrap_or(usize::MAX);
        let pb = order.iter().position(|n| *n == b.0).unwrap_or(usize::MAX);
        pa.cmp(&pb).then_with(|| a.0.cmp(&b.0))
    });
    items
}

// ---------------------------------------------------------------------------
// compare_runs
// ---------------------------------------------------------------------------

/// One row of the comparison table.
enum Cell {
    Num(f64),
    Text(String),
    Missing,
}

impl Cell {
    fn from_json(v: Option<&Value>) -> Cell {
        match v {
            None | Some(Value::Null) => Cell::Missing,
            Some(Value::Number(n)) => n.as_f64().map_or(Cell::Missing, Cell::Num),
            Some(Value::String(s)) => Cell::Text(s.clone()),
            Some(Value::Bool(b)) => Cell::Text(b.to_string()),
            Some(Value::Object(o)) => Cell::Text(
                o.iter()
                    .map(|(k, v)| match v {
                        Value::String(s) => format!("{k}={s}"),
                        v => format!("{k}={v}"),
                    })
                    .collect::<Vec<_>>()
                    .join(" "),
            ),
            Some(other) => Cell::Text(other.to_string()),
        }
    }
    fn show(&self) -> String {
        match self {
            Cell::Num(x) => fmt_num(*x),
            Cell::Text(s) => s.clone(),
            Cell::Missing => "-".into(),
        }
    }
}

fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.4e}")
    }
}

fn ratio(a: &Cell, b: &Cell) -> String {
    match (a, b) {
        (Cell::Num(a), Cell::Num(b)) if *a != 0.0 && a.is_finite() && b.is_finite() => {
            format!("{:.3}", b / a)
        }
        _ => "-".into(),
    }
}

const METRIC_ORDER: [&str; 11] = [
    "controller",
    "duration",
    "kinetic_energy_mean",
    "power_mean",
    "energy_input",
    "tracking_error_rms",
    "tracking_error_max",
    "time_at_any_limit",
    "time_at_limit",
    "sample_entropy",
    "peak_force",
];

/// Flattened metric keys of both runs: known keys in a fixed order, then the
/// others by name; objects become `key.sub` rows (sub-keys in coordinate order).
fn metric_rows(a: Option<&Value>, b: Option<&Value>, coords: &[String]) -> Vec<(String, String)> {
    let mut keys: Vec<String> = Vec::new();
    for m in [a, b].into_iter().flatten() {
        if let Some(o) = m.as_object() {
            for k in o.keys() {
                if !keys.contains(k) && k != "cumulative_sample_entropy" && k != "scenario" {
                    keys.push(k.clone());
                }
            }
        }
    }
    keys.sort_by(|x, y| {
        let px = METRIC_ORDER
            .iter()
            .position(|n| n == x)
            .unwrap_or(usize::MAX);
        let py = METRIC_ORDER
            .iter()
            .position(|n| n == y)
            .unwrap_or(usize::MAX);
        px.cmp(&py).then_with(|| x.cmp(y))
    });
    let mut rows = Vec::new();
    for k in keys {
        let mut subs: Vec<String> = Vec::new();
        let mut is_obj = false;
        for m in [a, b].into_iter().flatten() {
            if let Some(o) = m.get(&k).and_then(Value::as_object) {
                is_obj = true;
                for s in o.keys() {
                    if !subs.contains(s) {
                        subs.push(s.clone());
                    }
                }
            }
        }
        if is_obj {
            let fixed = ["position", "angle"].map(String::from);
            let order: Vec<String> = fixed.iter().chain(coords).cloned().collect();
            for (s, ()) in order_by(&order, subs.into_iter().map(|s| (s, ())).collect()) {
                rows.push((k.clone(), s));
            }
        } else {
            rows.push((k, String::new()));
        }
    }
    rows
}

fn lookup<'a>(m: Option<&'a Value>, key: &str, sub: &str) -> Option<&'a Value> {
    let v = m?.get(key)?;
    if sub.is_empty() {
        Some(v)
    } else {
        v.get(sub)
    }
}

/// Tracking error norms over time: (position norm, angle norm), NaN when the
/// group is empty.
fn error_norms(run: &RunDir, model: Option<&Model>) -> Option<(Vec<f64>, Vec<f64>)> {
    let tr = &run.trajectory;
    let outs = tr.output_names();
    if outs.is_empty() {
        return None;
    }
    let n = tr.len();
    let mut pos = vec![0.0; n];
    let mut ang = vec![0.0; n];
    let (mut any_pos, mut any_ang) = (false, false);
    for o in &outs {
        let (Some(z), Some(zd)) = (tr.column(&format!("z_{o}")), tr.column(&format!("z_{o}_d")))
        else {
            continue;
        };
        let angle = output_is_angle(model, o).unwrap_or(false);
        let acc = if angle { &mut ang } else { &mut pos };
        if angle {
            any_ang = true;
        } else {
            any_pos = true;
        }
        for i in 0..n {
            let e = z[i] - zd[i];
            acc[i] += e * e;
        }
    }
    let fin = |v: Vec<f64>, any: bool| -> Vec<f64> {
        if any {
            v.into_iter().map(f64::sqrt).collect()
        } else {
            vec![f64::NAN; n]
        }
    };
    Some((fin(pos, any_pos), fin(ang, any_ang)))
}

/// Compare two run directories: returns a side-by-side table of their metrics
/// (metric, A, B, ratio B/A; columns headed by the scenario names from
/// summary.json) and writes overlay plots into `out`, each as PNG and SVG:
/// `kinetic_energy` (T(t) of A and B), `power` (non-regenerative power),
/// `tracking_error` (position and angle error norms |z − z_d|),
/// `sample_entropy` (per-coordinate bars of SampEn over the whole run) and
/// `sample_entropy_cumulative` (the cumulative curves of A and B per
/// coordinate). Plots whose data neither run has are skipped. The table is
/// also written to `out/comparison.txt`.
///
/// Runs without metrics.json (uncontrolled runs) compare on what the
/// trajectories and summaries hold.
pub fn compare_runs(a: &Path, b: &Path, out: &Path) -> Result<String> {
    let ra = RunDir::load(a)?;
    let rb = RunDir::load(b)?;
    // The models classify outputs into positions and angles; without them all
    // outputs count as positions.
    let ma = ra.model().ok();
    let mb = rb.model().ok();
    let (mut la, mut lb) = (ra.label(), rb.label());
    if la == lb {
        la = format!("{la} (A)");
        lb = format!("{lb} (B)");
    }
    let sa = cumulative_or_empty(&ra)?;
    let sb = cumulative_or_empty(&rb)?;
    let ea = entropy_or_empty(&ra)?;
    let eb = entropy_or_empty(&rb)?;
    let mut coords = ra.trajectory.coordinate_names();
    for c in rb.trajectory.coordinate_names() {
        if !coords.contains(&c) {
            coords.push(c);
        }
    }

    // The table.
    let mut rows: Vec<(String, Cell, Cell)> = Vec::new();
    for key in ["formulation", "integrator"] {
        let (x, y) = (
            Cell::from_json(ra.summary.get(key)),
            Cell::from_json(rb.summary.get(key)),
        );
        if !matches!((&x, &y), (Cell::Missing, Cell::Missing)) {
            rows.push((key.to_string(), x, y));
        }
    }
    for (k, s) in metric_rows(ra.metrics.as_ref(), rb.metrics.as_ref(), &coords) {
        let name = if s.is_empty() {
            k.clone()
        } else {
            format!("{k}.{s}")
        };
        rows.push((
            name,
            Cell::from_json(lookup(ra.metrics.as_ref(), &k, &s)),
            Cell::from_json(lookup(rb.metrics.as_ref(), &k, &s)),
        ));
    }
    for key in ["max_constraint_residual", "steps", "wall_time_s"] {
        let (x, y) = (
            Cell::from_json(ra.summary.get(key)),
            Cell::from_json(rb.summary.get(key)),
        );
        if !matches!((&x, &y), (Cell::Missing, Cell::Missing)) {
            rows.push((key.to_string(), x, y));
        }
    }
    let head = (
        "metric".to_string(),
        la.clone(),
        lb.clone(),
        "ratio B/A".to_string(),
    );
    let body: Vec<(String, String, String, String)> = rows
        .iter()
        .map(|(n, x, y)| {
            let r = match (x, y) {
                (Cell::Text(_), _) | (_, Cell::Text(_)) => String::new(),
                _ => ratio(x, y),
            };
            (n.clone(), x.show(), y.show(), r)
        })
        .collect();
    let w0 = body
        .iter()
        .map(|r| r.0.chars().count())
        .chain([head.0.len()])
        .max()
        .unwrap_or(6);
    let w1 = body
        .iter()
        .map(|r| r.1.chars().count())
        .chain([head.1.chars().count()])
        .max()
        .unwrap_or(1);
    let w2 = body
        .iter()
        .map(|r| r.2.chars().count())
        .chain([head.2.chars().count()])
        .max()
        .unwrap_or(1);
    let mut table = String::new();
    table.push_str(&format!(
        "A = {} ({})\nB = {} ({})\n\n",
        la,
        a.display(),
        lb,
        b.display()
    ));
    let line = |r: &(String, String, String, String)| {
        format!("{:<w0$}  {:>w1$}  {:>w2$}  {:>9}", r.0, r.1, r.2, r.3)
            .trim_end()
            .to_string()
    };
    table.push_str(&line(&head));
    table.push('\n');
    table.push_str(&"-".repeat(w0 + w1 + w2 + 15));
    table.push('\n');
    for r in &body {
        table.push_str(&line(r));
        table.push('\n');
    }

    // The overlays.
    let mut figs: Vec<(&str, Figure)> = Vec::new();
    let ta = ra.trajectory.required("t", "")?;
    let tb = rb.trajectory.required("t", "")?;
    let pair = |col: &str| -> Vec<Series> {
        let mut v = Vec::new();
        if let Some(x) = ra.trajectory.column(col) {
            v.push(Series::new(la.clone(), ta, x, COLOR_A));
        }
        if let Some(x) = rb.trajectory.column(col) {
            v.push(Series::new(lb.clone(), tb, x, COLOR_B));
        }
        v
    };
    let ke = pair("kinetic_energy");
    if !ke.is_empty() {
        figs.push((
            "kinetic_energy",
            single("kinetic energy T(t)".into(), "T [J]", ke),
        ));
    }
    let pw = pair("power");
    if !pw.is_empty() {
        figs.push((
            "power",
            single(
                "non-regenerative power Σ max(P_i·dq_i/dt, 0)".into(),
                "power [W]",
                pw,
            ),
        ));
    }
    let na = error_norms(&ra, ma.as_ref());
    let nb = error_norms(&rb, mb.as_ref());
    if na.is_some() || nb.is_some() {
        let mut pos = Panel {
            title: "position error |z - z_d| (position outputs)".into(),
            x_label: "t [s]".into(),
            y_label: "error [m]".into(),
            ..Panel::default()
        };
        let mut ang = Panel {
            title: "angle error |z - z_d| (angle outputs)".into(),
            x_label: "t [s]".into(),
            y_label: "error [rad]".into(),
            ..Panel::default()
        };
        for (norms, t, l, c) in [(&na, ta, &la, COLOR_A), (&nb, tb, &lb, COLOR_B)] {
            if let Some((p, g)) = norms {
                if p.iter().any(|v| v.is_finite()) {
                    pos.series.push(Series::new(l.clone(), t, p, c));
                }
                if g.iter().any(|v| v.is_finite()) {
                    ang.series.push(Series::new(l.clone(), t, g, c));
                }
            }
        }
        let panels: Vec<Panel> = [pos, ang]
            .into_iter()
            .filter(|p| !p.series.is_empty())
            .collect();
        if !panels.is_empty() {
            figs.push((
                "tracking_error",
                Figure::Lines(LineFigure {
                    title: "tracking error norms".into(),
                    panels,
                    columns: 1,
                }),
            ));
        }
    }
    if !ea.is_empty() || !eb.is_empty() {
        let mut cats: Vec<String> = coords
            .iter()
            .filter(|c| ea.iter().chain(&eb).any(|(n, _)| n == *c))
            .cloned()
            .collect();
        for (n, _) in ea.iter().chain(&eb) {
            if !cats.contains(n) {
                cats.push(n.clone());
            }
        }
        let vals = |e: &[(String, Option<f64>)]| -> Vec<Option<f64>> {
            cats.iter()
                .map(|c| e.iter().find(|(n, _)| n == c).and_then(|(_, v)| *v))
                .collect()
        };
        let mut groups = Vec::new();
        if !ea.is_empty() {
            groups.push((la.clone(), COLOR_A, vals(&ea)));
        }
        if !eb.is_empty() {
            groups.push((lb.clone(), COLOR_B, vals(&eb)));
        }
        figs.push((
            "sample_entropy",
            Figure::Bars(BarFigure {
                title: "sample entropy SampEn(2, 0.2σ) of each coordinate over the run".into(),
                y_label: "SampEn".into(),
                categories: cats,
                groups,
            }),
        ));
    }
    if !sa.is_empty() || !sb.is_empty() {
        let mut names: Vec<String> = Vec::new();
        for (n, _) in sa.iter().chain(&sb) {
            if !names.contains(n) {
                names.push(n.clone());
            }
        }
        let names: Vec<String> = order_by(&coords, names.into_iter().map(|n| (n, ())).collect())
            .into_iter()
            .map(|(n, ())| n)
            .collect();
        let panels = names
            .iter()
            .map(|n| {
                let mut series = Vec::new();
                for (s, l, c) in [(&sa, &la, COLOR_A), (&sb, &lb, COLOR_B)] {
                    if let Some((_, pts)) = s.iter().find(|(m, _)| m == n) {
                        let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().copied().unzip();
                        series.push(Series::new(l.clone(), &x, &y, c));
                    }
                }
                Panel {
                    title: n.clone(),
                    x_label: "samples N".into(),
                    y_label: "SampEn".into(),
                    series,
                    hlines: vec![],
                }
            })
            .collect();
        figs.push((
            "sample_entropy_cumulative",
            Figure::Lines(LineFigure {
                title: "cumulative sample entropy per coordinate".into(),
                panels,
                columns: 2,
            }),
        ));
    }

    create_dir(out)?;
    for (stem, f) in &figs {
        f.save(out, stem)?;
    }
    let p = out.join("comparison.txt");
    std::fs::write(&p, &table).map_err(|source| Error::Io { path: p, source })?;
    Ok(table)
}

fn cumulative_or_empty(run: &RunDir) -> Result<NamedCurves> {
    match &run.metrics {
        Some(m) => cumulative_curves(&run.metric_path(), m),
        None => Ok(vec![]),
    }
}

fn entropy_or_empty(run: &RunDir) -> Result<Vec<(String, Option<f64>)>> {
    match &run.metrics {
        Some(m) => metric_map(&run.metric_path(), m, "sample_entropy"),
        None => Ok(vec![]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_square_with_interior_point() {
        let h = convex_hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.5),
            (1.0, 1.0),
            (0.0, 1.0),
        ]);
        assert_eq!(h.len(), 4);
    }

    #[test]
    fn segments_split_at_nan_and_decimate() {
        let x: Vec<f64> = (0..10).map(f64::from).collect();
        let mut y = x.clone();
        y[4] = f64::NAN;
        let s = segments(&x, &y);
        assert_eq!(s.len(), 2);
        let x: Vec<f64> = (0..100_000).map(f64::from).collect();
        let s = segments(&x, &x);
        assert!(s[0].len() <= MAX_POINTS + 2);
    }

    #[test]
    fn ticks() {
        assert_eq!(tick(-1e-17, 2.0), "0");
        assert_eq!(tick(0.25, 2.5), "0.25");
        assert_eq!(tick(100.0, 900.0), "100");
        assert_eq!(tick(0.018, 0.019), "0.018");
        assert_eq!(tick(250000.0, 1e6), "2.50e5");
    }

    #[test]
    fn numbers() {
        assert_eq!(fmt_num(1.5), "1.5");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(123456.0), "123456");
        assert_eq!(fmt_num(2.5e-7), "2.5000e-7");
    }
}
