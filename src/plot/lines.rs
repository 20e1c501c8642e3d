//! Line figures: panels of curves on a grid, with legends and dashed limits.

use super::axes::{finite_range, padded, segments, tick};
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
