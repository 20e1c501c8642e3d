//! Drawing the snapshot composite: the machine at regular times on equal-aspect
//! x–y axes, earlier frames fainter, with rails, paths and a legend.

use super::Frame;
use super::SnapshotFigure;
use crate::plot::axes::finite_range;
use crate::plot::chart::{draw_curve, draw_legend, draw_mesh, Mesh, XyChart};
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
    draw_mesh(
        &mut chart,
        xr,
        yr,
        &Mesh {
            x_label: "x [m]",
            y_label: "y [m]",
            light: RGBColor(242, 242, 242),
            bold: RGBColor(222, 222, 222),
        },
    )?;
    for &(a, b) in &f.rails {
        chart.draw_series(LineSeries::new(
            [a, b],
            RGBColor(90, 90, 90).stroke_width(3),
        ))?;
    }
    let n = f.frames.len();
    for (k, fr) in f.frames.iter().enumerate() {
        let s = if n > 1 {
            k as f64 / (n - 1) as f64
        } else {
            1.0
        };
        draw_frame(&mut chart, fr, 0.12 + 0.88 * s * s)?;
    }
    // Paths after the machine, each desired path after its actual one, so the
    // dashed reference stays visible above the recorded path.
    for (label, pts, color, dashed) in &f.paths {
        let style = color.mix(0.9).stroke_width(if *dashed { 2 } else { 3 });
        let dash = dashed.then_some((8, 6));
        draw_curve(&mut chart, pts.clone(), style, dash, Some((label, *color)))?;
    }
    for (name, c) in &f.bodies {
        let c = *c;
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label(name.as_str())
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 14, y + 5)], c.mix(0.6).filled())
            });
    }
    draw_time_labels(&mut chart, f, scale)?;
    if !f.paths.is_empty() || !f.bodies.is_empty() {
        draw_legend(&mut chart, 14)?;
    }
    Ok(())
}

/// One machine frame with opacity `alpha`: body outlines, lines, pins.
fn draw_frame<DB: DrawingBackend>(chart: &mut XyChart<'_, DB>, fr: &Frame, alpha: f64) -> DrawResult
where
    DB::ErrorType: 'static,
{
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
    Ok(())
}

/// Width and height in pixels reserved for one time label ("12.34 s").
const LABEL_PX: (f64, f64) = (50.0, 15.0);

/// Positions of the time labels (data coordinates) so that no two overlap:
/// each label goes at its tag point or, if taken, up to eight label heights
/// above it; a label with no free place is left out. `scale` is pixels per
/// metre.
pub(crate) fn place_labels(tags: &[(f64, f64)], scale: f64) -> Vec<Option<(f64, f64)>> {
    let (w, h) = (LABEL_PX.0 / scale, LABEL_PX.1 / scale);
    let mut placed: Vec<(f64, f64)> = Vec::new();
    tags.iter()
        .map(|&(x, y)| {
            let spot = (0..9).map(|j| (x, y + j as f64 * h)).find(|&(px, py)| {
                placed
                    .iter()
                    .all(|&(qx, qy)| (px - qx).abs() >= w || (py - qy).abs() >= h * (1.0 - 1e-9))
            })?;
            placed.push(spot);
            Some(spot)
        })
        .collect()
}

/// The time of each frame beside its output point, without overlaps, later
/// frames darker; a label moved up from its point gets a leader line.
fn draw_time_labels<DB: DrawingBackend>(
    chart: &mut XyChart<'_, DB>,
    f: &SnapshotFigure,
    scale: f64,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let tagged: Vec<&Frame> = f.frames.iter().filter(|fr| fr.tag.is_some()).collect();
    let tags: Vec<(f64, f64)> = tagged.iter().filter_map(|fr| fr.tag).collect();
    let n = tagged.len();
    for (k, (fr, spot)) in tagged.iter().zip(place_labels(&tags, scale)).enumerate() {
        let (Some(spot), Some(tag)) = (spot, fr.tag) else {
            continue;
        };
        let s = if n > 1 {
            k as f64 / (n - 1) as f64
        } else {
            1.0
        };
        let color = BLACK.mix(0.4 + 0.6 * s);
        if spot != tag {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![tag, (spot.0, spot.1 - 0.2 * LABEL_PX.1 / scale)],
                BLACK.mix(0.3).stroke_width(1),
            )))?;
        }
        chart.draw_series(std::iter::once(Text::new(
            format!("{:.2} s", fr.t),
            spot,
            ("sans-serif", 12).into_font().color(&color),
        )))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_labels_never_overlap() {
        // Ten tags on nearly the same spot (a machine at rest): every placed
        // label is at least one label box from every other.
        let tags: Vec<(f64, f64)> = (0..10).map(|k| (1.0 + 1e-4 * k as f64, 2.0)).collect();
        let scale = 200.0;
        let spots = place_labels(&tags, scale);
        let placed: Vec<(f64, f64)> = spots.iter().flatten().copied().collect();
        assert_eq!(
            placed.len(),
            9,
            "eight heights above the first, then none free"
        );
        assert!(spots[9].is_none());
        let (w, h) = (LABEL_PX.0 / scale, LABEL_PX.1 / scale);
        for (i, a) in placed.iter().enumerate() {
            for b in &placed[..i] {
                assert!(
                    (a.0 - b.0).abs() >= w || (a.1 - b.1).abs() >= h - 1e-12,
                    "{a:?} {b:?}"
                );
            }
        }
        // Tags far apart stay where they are.
        let far = place_labels(&[(0.0, 0.0), (1.0, 0.0)], scale);
        assert_eq!(far, vec![Some((0.0, 0.0)), Some((1.0, 0.0))]);
    }
}
