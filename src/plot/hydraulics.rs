//! The hydraulic figure of a run: per cylinder or motor, its load pressure p(t)
//! and flow Q(t) (the `NAME_pressure`, `NAME_flow` columns of `trajectory.csv`,
//! docs/format.md §20) with the declared pressure and flow limits dashed.

use super::figure::{Figure, LineFigure, Panel, Series};
use super::{LIMIT_COLOR, PALETTE};
use crate::hydraulics::HydraulicKind;
use crate::model::Model;
use crate::simulation::run_dir::read::Table;

/// Pa → MPa.
const MPA: f64 = 1e-6;
/// m³/s → L/min.
const L_PER_MIN: f64 = 60_000.0;

/// A dashed horizontal limit over [t0, t_end] as a labelled series.
fn limit_series(label: String, t: &[f64], value: f64) -> Option<Series> {
    let (t0, t1) = (*t.first()?, *t.last()?);
    Some(Series::new(label, &[t0, t1], &[value, value], LIMIT_COLOR).dashed())
}

/// One panel of a scaled column with its optional limit.
#[allow(clippy::too_many_arguments)]
fn panel(
    title: String,
    y_label: &str,
    name: String,
    t: &[f64],
    y: &[f64],
    scale: f64,
    limit: Option<(String, f64)>,
    color: plotters::prelude::RGBColor,
) -> Panel {
    let ys: Vec<f64> = y.iter().map(|v| v * scale).collect();
    let mut series = vec![Series::new(name, t, &ys, color)];
    if let Some((label, l)) = limit {
        series.extend(limit_series(label, t, l * scale));
    }
    Panel {
        title,
        x_label: "t [s]".into(),
        y_label: y_label.into(),
        series,
        hlines: vec![],
    }
}

/// Pressure (MPa) and flow (L/min) against time, one row per hydraulic actuator
/// of `model` whose columns are in `tr`; None when there are none.
pub(crate) fn hydraulics_figure(
    tr: &Table,
    t: &[f64],
    model: &Model,
    label: &str,
) -> Option<Figure> {
    let mut panels = Vec::new();
    for (i, h) in model.hydraulics.iter().enumerate() {
        let n = &model.coordinates[h.coord.0].name;
        let (Some(p), Some(q)) = (
            tr.column(&format!("{n}_pressure")),
            tr.column(&format!("{n}_flow")),
        ) else {
            continue;
        };
        let what = match h.kind {
            HydraulicKind::Cylinder { .. } => "cylinder",
            HydraulicKind::Motor { .. } => "motor",
        };
        let c = PALETTE[i % PALETTE.len()];
        panels.push(panel(
            format!("{n} ({what}): load pressure"),
            "p [MPa]",
            format!("{n} pressure"),
            t,
            p,
            MPA,
            h.pressure_limit
                .map(|l| (format!("pressure limit {:.1} MPa", l * MPA), l)),
            c,
        ));
        panels.push(panel(
            format!("{n} ({what}): flow"),
            "Q [L/min]",
            format!("{n} flow"),
            t,
            q,
            L_PER_MIN,
            h.flow_limit
                .map(|l| (format!("flow limit {:.0} L/min", l * L_PER_MIN), l)),
            c,
        ));
    }
    (!panels.is_empty()).then(|| {
        Figure::Lines(LineFigure {
            title: format!("{label}: hydraulic pressure and flow (dashed: limits)"),
            panels,
            columns: 2,
        })
    })
}
