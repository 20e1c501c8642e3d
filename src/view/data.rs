//! The data embedded in the page for one run: frame times, the scene, every
//! trajectory column with its unit, the curve groups, and the metrics and
//! summary as rows of text.

use super::embed::encode_f32;
use super::scene::{scene, SceneData};
use crate::error::Result;
use crate::model::Model;
use crate::plot::compare_table::fmt_num;
use crate::plot::units::{coord_unit, force_unit, output_unit};
use crate::simulation::run_dir::read::{RunDir, Table};
use serde::Serialize;
use serde_json::Value;

/// Most frames embedded per run; longer trajectories are thinned evenly (the
/// curves keep the same rows), which bounds the page size.
pub const MAX_FRAMES: usize = 5000;

/// One trajectory column.
#[derive(Debug, Clone, Serialize)]
pub struct ColumnData {
    /// Column name as in trajectory.csv.
    pub name: String,
    /// Unit (may be empty).
    pub unit: String,
    /// Base64 `f32` values at the embedded frames.
    pub values: String,
}

/// One curve of a chart.
#[derive(Debug, Clone, Serialize)]
pub struct SeriesData {
    /// Column name.
    pub col: String,
    /// Legend label.
    pub label: String,
    /// Dashed (references).
    pub dashed: bool,
}

/// One chart beside the animation.
#[derive(Debug, Clone, Serialize)]
pub struct ChartData {
    /// Title.
    pub title: String,
    /// Unit of the y axis.
    pub unit: String,
    /// Curves.
    pub series: Vec<SeriesData>,
    /// Horizontal limit lines.
    pub hlines: Vec<f64>,
}

/// Everything the page knows about one run.
#[derive(Debug, Clone, Serialize)]
pub struct RunData {
    /// Scenario name.
    pub label: String,
    /// Model name.
    pub model: String,
    /// Number of embedded frames.
    pub frames: usize,
    /// Base64 `f32` frame times.
    pub t: String,
    /// The machine.
    pub scene: SceneData,
    /// Every trajectory column except `t`.
    pub columns: Vec<ColumnData>,
    /// The charts.
    pub charts: Vec<ChartData>,
    /// Metrics of metrics.json flattened to (name, value) text rows.
    pub metrics: Vec<(String, String)>,
    /// Run statistics of summary.json as (name, value) text rows.
    pub summary: Vec<(String, String)>,
}

/// The unit of trajectory column `name`.
pub fn column_unit(model: &Model, tr: &Table, name: &str) -> String {
    let m = Some(model);
    if let Some(c) = name
        .strip_suffix("_dot")
        .filter(|c| model.coord(c).is_some())
    {
        return format!("{}/s", coord_unit(m, c));
    }
    if model.coord(name).is_some() {
        return coord_unit(m, name).into();
    }
    if let Some(c) = name.strip_prefix("P_").filter(|c| model.coord(c).is_some()) {
        return force_unit(m, c).into();
    }
    if let Some(o) = name.strip_prefix("z_") {
        let o = o
            .strip_suffix("_d")
            .filter(|o| tr.has(&format!("z_{o}")))
            .unwrap_or(o);
        return output_unit(m, o).into();
    }
    match name {
        "kinetic_energy" | "potential_energy" | "energy" => "J".into(),
        "power" => "W".into(),
        "t" => "s".into(),
        _ => String::new(),
    }
}

/// The charts: outputs against references (by unit), self-motion coordinates,
/// coordinates (by unit, with limits when there is one coordinate), forces (by
/// unit), energy, power.
fn charts(model: &Model, tr: &Table) -> Vec<ChartData> {
    let mut out: Vec<ChartData> = Vec::new();
    let mut add = |title: &str, unit: String, s: SeriesData| {
        let title = if unit.is_empty() {
            title.to_string()
        } else {
            format!("{title} [{unit}]")
        };
        match out.iter_mut().find(|c| c.title == title) {
            Some(c) => c.series.push(s),
            None => out.push(ChartData {
                title,
                unit,
                series: vec![s],
                hlines: vec![],
            }),
        }
    };
    let s = |col: String, label: String, dashed: bool| SeriesData { col, label, dashed };
    for o in tr.output_names() {
        let u = column_unit(model, tr, &format!("z_{o}"));
        add(
            "outputs z (solid), references z_d (dashed)",
            u.clone(),
            s(format!("z_{o}"), o.clone(), false),
        );
        add(
            "outputs z (solid), references z_d (dashed)",
            u,
            s(format!("z_{o}_d"), format!("{o} desired"), true),
        );
    }
    for v in tr.self_motion_names() {
        add(
            "self-motion v",
            String::new(),
            s(v.clone(), v.clone(), false),
        );
        add(
            "self-motion v",
            String::new(),
            s(format!("{v}_d"), format!("{v} desired"), true),
        );
    }
    let coords = tr.coordinate_names();
    for c in &coords {
        add(
            "coordinates q",
            column_unit(model, tr, c),
            s(c.clone(), c.clone(), false),
        );
    }
    for c in coords.iter().filter(|c| tr.has(&format!("P_{c}"))) {
        let col = format!("P_{c}");
        add(
            "generalized forces P",
            column_unit(model, tr, &col),
            s(col.clone(), col, false),
        );
    }
    for (col, title) in [
        ("kinetic_energy", "kinetic energy T"),
        ("power", "non-regenerative power"),
    ] {
        if tr.has(col) {
            add(
                title,
                column_unit(model, tr, col),
                s(col.into(), col.into(), false),
            );
        }
    }
    out
}

/// Text rows of a JSON object: numbers formatted, objects flattened one level
/// as `key.sub`, arrays and the keys in `skip` left out.
pub fn json_rows(v: Option<&Value>, skip: &[&str]) -> Vec<(String, String)> {
    let show = |x: &Value| match x {
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), fmt_num),
        Value::String(s) => s.clone(),
        Value::Null => "-".into(),
        other => other.to_string(),
    };
    let mut rows = Vec::new();
    for (k, x) in v.and_then(Value::as_object).into_iter().flatten() {
        if skip.contains(&k.as_str()) || x.is_array() {
            continue;
        }
        match x.as_object() {
            Some(o) => rows.extend(
                o.iter()
                    .filter(|(_, y)| !y.is_array() && !y.is_object())
                    .map(|(s, y)| (format!("{k}.{s}"), show(y))),
            ),
            None => rows.push((k.clone(), show(x))),
        }
    }
    rows
}

/// Rows `0, stride, 2·stride, …` and the last row, at most [`MAX_FRAMES`].
pub fn frame_rows(n: usize) -> Vec<usize> {
    let stride = n.div_ceil(MAX_FRAMES).max(1);
    let mut rows: Vec<usize> = (0..n).step_by(stride).collect();
    if rows.last() != Some(&(n - 1)) && n > 0 {
        rows.push(n - 1);
    }
    rows
}

/// The page data of a loaded run and its model. Rows with non-finite
/// coordinates are left out of the animation (they cannot be drawn).
pub fn run_data(run: &RunDir, model: &Model) -> Result<RunData> {
    let tr = &run.trajectory;
    let t = tr.required("t", "")?;
    let qs_all = tr.coordinate_rows(model)?;
    let rows: Vec<usize> = frame_rows(tr.len())
        .into_iter()
        .filter(|&i| qs_all[i].iter().all(|v| v.is_finite()))
        .collect();
    if rows.is_empty() {
        return Err(crate::simulation::run_dir::read::content_error(
            &tr.path,
            "no row with finite coordinates to draw",
            Some("the simulation diverged from the start; check the scenario"),
        ));
    }
    let qs: Vec<Vec<f64>> = rows.iter().map(|&i| qs_all[i].clone()).collect();
    let mut charts = charts(model, tr);
    for c in &mut charts {
        if let [only] = c.series.as_slice() {
            if let Some((lo, hi)) = model
                .coord(&only.col)
                .and_then(|id| model.coordinates[id.0].limits)
            {
                c.hlines = vec![lo, hi];
            }
        }
    }
    Ok(RunData {
        label: run.label(),
        model: model.name.clone(),
        frames: rows.len(),
        t: encode_f32(rows.iter().map(|&i| t[i])),
        scene: scene(model, tr, &rows, &qs),
        columns: tr
            .names
            .iter()
            .zip(&tr.columns)
            .filter(|(n, _)| n.as_str() != "t")
            .map(|(n, c)| ColumnData {
                name: n.clone(),
                unit: column_unit(model, tr, n),
                values: encode_f32(rows.iter().map(|&i| c[i])),
            })
            .collect(),
        charts,
        metrics: json_rows(run.metrics.as_ref(), &["scenario"]),
        summary: json_rows(Some(&run.summary), &["scenario", "model"]),
    })
}
