//! The plots of one run: tracking, coordinates, forces, energy, power, sample
//! entropy and the snapshot composite.

use super::figure::{single, Figure, LineFigure, Panel, Series};
use super::snapshot::snapshot_figure;
use super::units::{coord_unit, force_unit, output_unit, unit_label};
use super::{create_dir, order_by, PALETTE};
use crate::error::Result;
use crate::model::Model;
use crate::simulation::run_dir::read::{NamedCurves, RunDir, Table};
use plotters::prelude::BLACK;
use std::path::{Path, PathBuf};

/// Each output z against z_d, one panel per output, then the self-motion
/// coordinates v against v_d; None when nothing is tracked.
fn tracking_figure(tr: &Table, t: &[f64], model: &Model, label: &str) -> Option<Figure> {
    let mut panels = Vec::new();
    for (i, o) in tr.output_names().iter().enumerate() {
        let (Some(z), Some(zd)) = (tr.column(&format!("z_{o}")), tr.column(&format!("z_{o}_d")))
        else {
            continue;
        };
        let c = PALETTE[i % PALETTE.len()];
        panels.push(Panel {
            title: format!("output {o}"),
            x_label: "t [s]".into(),
            y_label: unit_label(o, output_unit(Some(model), o)),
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
    (!panels.is_empty()).then(|| {
        Figure::Lines(LineFigure {
            title: format!("{label}: outputs z (solid) and references z_d (dashed)"),
            panels,
            columns: 1,
        })
    })
}

/// Every coordinate q_i(t) with its structural limits dashed.
fn coordinates_figure(tr: &Table, t: &[f64], model: &Model, label: &str) -> Option<Figure> {
    let mut panels = Vec::new();
    for (i, c) in tr.coordinate_names().iter().enumerate() {
        let Some(x) = tr.column(c) else { continue };
        let hlines = model
            .coord(c)
            .and_then(|id| model.coordinates[id.0].limits)
            .map(|(lo, hi)| vec![lo, hi])
            .unwrap_or_default();
        panels.push(Panel {
            title: c.clone(),
            x_label: "t [s]".into(),
            y_label: unit_label(c, coord_unit(Some(model), c)),
            series: vec![Series::new(c.clone(), t, x, PALETTE[i % PALETTE.len()])],
            hlines,
        });
    }
    (!panels.is_empty()).then(|| {
        Figure::Lines(LineFigure {
            title: format!("{label}: coordinates q(t) (dashed: structural limits)"),
            panels,
            columns: 2,
        })
    })
}

/// The controller's generalized forces P_i(t), passive coordinates marked.
fn forces_figure(tr: &Table, t: &[f64], model: &Model, label: &str) -> Option<Figure> {
    let mut panels = Vec::new();
    for (i, c) in tr.coordinate_names().iter().enumerate() {
        let Some(p) = tr.column(&format!("P_{c}")) else {
            continue;
        };
        panels.push(Panel {
            title: match model.coord(c) {
                Some(id) if !model.coordinates[id.0].is_input => format!("P_{c} (passive)"),
                _ => format!("P_{c}"),
            },
            x_label: "t [s]".into(),
            y_label: unit_label(&format!("P_{c}"), force_unit(Some(model), c)),
            series: vec![Series::new(
                format!("P_{c}"),
                t,
                p,
                PALETTE[i % PALETTE.len()],
            )],
            hlines: vec![],
        });
    }
    (!panels.is_empty()).then(|| {
        Figure::Lines(LineFigure {
            title: format!("{label}: controller generalized forces P(t)"),
            panels,
            columns: 2,
        })
    })
}

/// The cumulative sample-entropy curves of metrics.json, in coordinate order.
fn entropy_figure(cumulative: NamedCurves, coords: &[String], label: &str) -> Option<Figure> {
    if cumulative.is_empty() {
        return None;
    }
    let series = order_by(coords, cumulative)
        .into_iter()
        .enumerate()
        .map(|(i, (c, pts))| {
            let (x, y): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
            Series::new(c, &x, &y, PALETTE[i % PALETTE.len()])
        })
        .collect();
    Some(Figure::Lines(LineFigure {
        title: format!("{label}: cumulative sample entropy SampEn(2, 0.2σ)"),
        panels: vec![Panel {
            title: String::new(),
            x_label: "samples N".into(),
            y_label: "SampEn".into(),
            series,
            hlines: vec![],
        }],
        columns: 1,
    }))
}

/// The figures of a run by file stem, in the order they are written.
fn run_figures(run: &RunDir, model: &Model) -> Result<Vec<(&'static str, Figure)>> {
    let snap = snapshot_figure(run, model)?;
    let cumulative = run.cumulative_sample_entropy()?;
    let tr = &run.trajectory;
    let t = tr.required("t", "")?;
    let label = run.label();
    let ke = tr.column("kinetic_energy").map(|ke| {
        single(
            format!("{label}: kinetic energy T(t)"),
            "T [J]",
            vec![Series::new("T", t, ke, PALETTE[0])],
        )
    });
    let power = tr.column("power").map(|p| {
        single(
            format!("{label}: non-regenerative power Σ max(P_i·dq_i/dt, 0)"),
            "power [W]",
            vec![Series::new("power", t, p, PALETTE[1])],
        )
    });
    let figs = [
        ("tracking", tracking_figure(tr, t, model, &label)),
        ("q", coordinates_figure(tr, t, model, &label)),
        ("forces", forces_figure(tr, t, model, &label)),
        ("kinetic_energy", ke),
        ("power", power),
        (
            "sample_entropy",
            entropy_figure(cumulative, &tr.coordinate_names(), &label),
        ),
        (
            "hydraulics",
            super::hydraulics::hydraulics_figure(tr, t, model, &label),
        ),
        ("snapshots", Some(Figure::Snapshots(snap))),
    ];
    Ok(figs
        .into_iter()
        .filter_map(|(s, f)| f.map(|f| (s, f)))
        .collect())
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
/// * `hydraulics` – per hydraulic cylinder or motor, load pressure and flow
///   against time with the declared limits dashed (runs with hydraulic columns);
/// * `snapshots` – the machine's geometry in the x–y plane at
///   [`SNAPSHOT_FRAMES`](super::SNAPSHOT_FRAMES) regular times, earlier frames
///   fainter, with the path of the output point (and its desired path).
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
    let figs = run_figures(&run, &model)?;
    let out = dir.join("plots");
    create_dir(&out)?;
    let mut files = Vec::new();
    for (stem, f) in &figs {
        files.extend(f.save(&out, stem)?);
    }
    Ok(files)
}
