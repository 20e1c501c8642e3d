//! Drawing the snapshot composite: the machine at regular times on equal-aspect
//! x–y axes, earlier frames fainter, with rails, paths and a legend.

use super::SnapshotFigure;
use crate::plot::axes::{finite_range, tick};
use crate::plot::figure::DrawResult;
use plotters::coord::Shift;
use plotters::prelude::*;

const SNAP_W: u32 = 1400;
const SNAP_MARGIN: u32 = 15;
const SNAP_XLABEL: u32 = 45;
const SNAP_YLABEL: u32 = 60;
const SNAP_TITLE: u32 = 40;

/// World bounds of the snapshot figure, padded, and the canvas size that gives
/// an equal aspect ratio.
pub(crate) fn snapshot_layout(f: &SnapshotFigure) -> ((f64, f64), (f64, f64), (u32, u32)) {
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

pub(crate) fn draw_snapshots<DB: DrawingBackend>(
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
