//! Bar figures: grouped bars per category, undefined values marked "n/a".

use super::axes::{finite_range, tick};
use super::figure::{BarFigure, DrawResult};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Draw a bar figure.
pub(crate) fn draw_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &BarFigure,
) -> DrawResult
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
