//! What every x–y chart of the crate shares: the mesh with its tick labels, a
//! solid or dashed curve with its legend sample, and the legend box.

use super::axes::tick;
use super::figure::DrawResult;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// An x–y chart on f64 axes.
pub(crate) type XyChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Axis labels and grid colours of a chart's mesh.
pub(crate) struct Mesh<'s> {
    /// x-axis description.
    pub(crate) x_label: &'s str,
    /// y-axis description.
    pub(crate) y_label: &'s str,
    /// Minor grid lines.
    pub(crate) light: RGBColor,
    /// Major grid lines.
    pub(crate) bold: RGBColor,
}

/// Draw the mesh, ticks labelled with as many digits as the axis spans need.
pub(crate) fn draw_mesh<DB: DrawingBackend>(
    chart: &mut XyChart<DB>,
    xr: (f64, f64),
    yr: (f64, f64),
    mesh: &Mesh,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (xs, ys) = (xr.1 - xr.0, yr.1 - yr.0);
    let fx = move |v: &f64| tick(*v, xs);
    let fy = move |v: &f64| tick(*v, ys);
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(mesh.x_label)
        .y_desc(mesh.y_label)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(mesh.light)
        .bold_line_style(mesh.bold)
        .draw()?;
    Ok(())
}

/// Draw a polyline, dashed with `dash = (dash length, gap)` in pixels, and when
/// `legend` is given, enter it in the legend as (label, colour): a short sample for
/// a dashed curve, a long one for a solid curve.
pub(crate) fn draw_curve<DB: DrawingBackend>(
    chart: &mut XyChart<DB>,
    points: Vec<(f64, f64)>,
    style: ShapeStyle,
    dash: Option<(u32, u32)>,
    legend: Option<(&str, RGBColor)>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let anno = match dash {
        Some((size, gap)) => chart.draw_series(DashedLineSeries::new(points, size, gap, style))?,
        None => chart.draw_series(LineSeries::new(points, style))?,
    };
    if let Some((label, color)) = legend {
        let length = if dash.is_some() { 8 } else { 20 };
        anno.label(label).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + length, y)], color.stroke_width(2))
        });
    }
    Ok(())
}

/// Draw the legend box in the upper right corner.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut XyChart<'a, DB>,
    font_size: u32,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .label_font(("sans-serif", font_size))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}
