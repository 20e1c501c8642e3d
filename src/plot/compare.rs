//! `compare_runs`: the metrics table of two runs and overlay plots.

use super::compare_table::comparison_table;
use super::figure::{single, BarFigure, Figure, LineFigure, Panel, Series};
use super::units::output_is_angle;
use super::{create_dir, order_by, COLOR_A, COLOR_B};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::simulation::run_dir::read::{NamedCurves, RunDir};
use std::path::Path;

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

/// One side of a comparison: the run, its model (if it loads) and its label.
struct Side<'a> {
    run: &'a RunDir,
    model: Option<Model>,
    label: String,
}

/// Overlay of column `col` of both runs over time (empty if neither has it).
fn pair(a: &Side, b: &Side, col: &str) -> Vec<Series> {
    let mut v = Vec::new();
    for (s, c) in [(a, COLOR_A), (b, COLOR_B)] {
        let tr = &s.run.trajectory;
        if let (Some(t), Some(x)) = (tr.column("t"), tr.column(col)) {
            v.push(Series::new(s.label.clone(), t, x, c));
        }
    }
    v
}

/// Position and angle error norms of both runs, one panel each.
fn tracking_error_figure(a: &Side, b: &Side) -> Option<Figure> {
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
    for (s, c) in [(a, COLOR_A), (b, COLOR_B)] {
        let (Some((p, g)), Some(t)) = (
            error_norms(s.run, s.model.as_ref()),
            s.run.trajectory.column("t"),
        ) else {
            continue;
        };
        if p.iter().any(|v| v.is_finite()) {
            pos.series.push(Series::new(s.label.clone(), t, &p, c));
        }
        if g.iter().any(|v| v.is_finite()) {
            ang.series.push(Series::new(s.label.clone(), t, &g, c));
        }
    }
    let panels: Vec<Panel> = [pos, ang]
        .into_iter()
        .filter(|p| !p.series.is_empty())
        .collect();
    (!panels.is_empty()).then(|| {
        Figure::Lines(LineFigure {
            title: "tracking error norms".into(),
            panels,
            columns: 1,
        })
    })
}

/// Bars of the whole-run sample entropy per coordinate of both runs.
fn entropy_bars(
    (a, ea): (&Side, &[(String, Option<f64>)]),
    (b, eb): (&Side, &[(String, Option<f64>)]),
    coords: &[String],
) -> Option<Figure> {
    if ea.is_empty() && eb.is_empty() {
        return None;
    }
    let mut cats: Vec<String> = coords
        .iter()
        .filter(|c| ea.iter().chain(eb).any(|(n, _)| n == *c))
        .cloned()
        .collect();
    for (n, _) in ea.iter().chain(eb) {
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
        groups.push((a.label.clone(), COLOR_A, vals(ea)));
    }
    if !eb.is_empty() {
        groups.push((b.label.clone(), COLOR_B, vals(eb)));
    }
    Some(Figure::Bars(BarFigure {
        title: "sample entropy SampEn(2, 0.2σ) of each coordinate over the run".into(),
        y_label: "SampEn".into(),
        categories: cats,
        groups,
    }))
}

/// The cumulative sample-entropy curves of both runs, one panel per coordinate.
fn cumulative_entropy_figure(
    (a, sa): (&Side, &NamedCurves),
    (b, sb): (&Side, &NamedCurves),
    coords: &[String],
) -> Option<Figure> {
    if sa.is_empty() && sb.is_empty() {
        return None;
    }
    let mut names: Vec<String> = Vec::new();
    for (n, _) in sa.iter().chain(sb) {
        if !names.contains(n) {
            names.push(n.clone());
        }
    }
    let names = order_by(coords, names.into_iter().map(|n| (n, ())).collect());
    let panels = names
        .iter()
        .map(|(n, ())| {
            let mut series = Vec::new();
            for (s, side, c) in [(sa, a, COLOR_A), (sb, b, COLOR_B)] {
                if let Some((_, pts)) = s.iter().find(|(m, _)| m == n) {
                    let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().copied().unzip();
                    series.push(Series::new(side.label.clone(), &x, &y, c));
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
    Some(Figure::Lines(LineFigure {
        title: "cumulative sample entropy per coordinate".into(),
        panels,
        columns: 2,
    }))
}

/// The overlay figures of a comparison by file stem.
fn overlay_figures(a: &Side, b: &Side, coords: &[String]) -> Result<Vec<(&'static str, Figure)>> {
    let (sa, sb) = (
        a.run.cumulative_sample_entropy()?,
        b.run.cumulative_sample_entropy()?,
    );
    let (ea, eb) = (
        a.run.metric_values("sample_entropy")?,
        b.run.metric_values("sample_entropy")?,
    );
    let ke = pair(a, b, "kinetic_energy");
    let pw = pair(a, b, "power");
    let figs = [
        (
            "kinetic_energy",
            (!ke.is_empty()).then(|| single("kinetic energy T(t)".into(), "T [J]", ke)),
        ),
        (
            "power",
            (!pw.is_empty()).then(|| {
                single(
                    "non-regenerative power Σ max(P_i·dq_i/dt, 0)".into(),
                    "power [W]",
                    pw,
                )
            }),
        ),
        ("tracking_error", tracking_error_figure(a, b)),
        ("sample_entropy", entropy_bars((a, &ea), (b, &eb), coords)),
        (
            "sample_entropy_cumulative",
            cumulative_entropy_figure((a, &sa), (b, &sb), coords),
        ),
    ];
    Ok(figs
        .into_iter()
        .filter_map(|(s, f)| f.map(|f| (s, f)))
        .collect())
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
    let (mut la, mut lb) = (ra.label(), rb.label());
    if la == lb {
        la = format!("{la} (A)");
        lb = format!("{lb} (B)");
    }
    // The models classify outputs into positions and angles; without them all
    // outputs count as positions.
    let sa = Side {
        run: &ra,
        model: ra.model().ok(),
        label: la,
    };
    let sb = Side {
        run: &rb,
        model: rb.model().ok(),
        label: lb,
    };
    let mut coords = ra.trajectory.coordinate_names();
    for c in rb.trajectory.coordinate_names() {
        if !coords.contains(&c) {
            coords.push(c);
        }
    }
    let table = comparison_table((&ra, &sa.label, a), (&rb, &sb.label, b), &coords);
    let figs = overlay_figures(&sa, &sb, &coords)?;
    create_dir(out)?;
    for (stem, f) in &figs {
        f.save(out, stem)?;
    }
    let p = out.join("comparison.txt");
    std::fs::write(&p, &table).map_err(|source| Error::Io { path: p, source })?;
    Ok(table)
}
