//! Line figures: panels of curves on a grid, with legends and dashed limits.

use super::axes::{finite_range, padded, segments};
use super::chart::{draw_curve, draw_legend, draw_mesh, Mesh};
use super::figure::{DrawResult, LineFigure, Panel};
use super::LIMIT_COLOR;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Draw one panel into `area`.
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
    draw_mesh(
        &mut chart,
        xr,
        yr,
        &Mesh {
            x_label: &p.x_label,
            y_label: &p.y_label,
            light: RGBColor(235, 235, 235),
            bold: RGBColor(210, 210, 210),
        },
    )?;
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
        let dash = s.dashed.then_some((8, 5));
        for (i, seg) in segments(&s.x, &s.y).into_iter().enumerate() {
            let legend = (i == 0 && !s.label.is_empty()).then_some((s.label.as_str(), s.color));
            labelled |= legend.is_some();
            draw_curve(&mut chart, seg, s.color.stroke_width(2), dash, legend)?;
        }
    }
    if labelled && p.series.len() > 1 {
        draw_legend(&mut chart, 13)?;
    }
    Ok(())
}

/// Draw a line figure: its title over a grid of panels.
pub(crate) fn draw_lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &LineFigure,
) -> DrawResult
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
