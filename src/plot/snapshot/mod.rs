//! The snapshot composite: the machine's geometry in the x–y plane at
//! [`SNAPSHOT_FRAMES`] regular times, with the path of the output point and its
//! desired path.

mod draw;
mod outline;

pub(crate) use draw::{draw_snapshots, snapshot_layout};

use crate::error::Result;
use crate::math::Pose;
use crate::model::{BodyId, Constraint, JointKind, Model, OutputKind, PointId};
use crate::plot::axes::MAX_POINTS;
use crate::simulation::run_dir::read::{content_error, RunDir, Table};
use outline::{shape_outline, world};
use plotters::prelude::*;

/// Number of machine frames in the snapshot composite.
pub const SNAPSHOT_FRAMES: usize = 10;

/// A point in world x–y.
type Pt = (f64, f64);
/// A line segment: from, to, colour, pixel width.
type Segment = (Pt, Pt, RGBColor, u32);
/// A path: legend label, points, colour, dashed.
type LabelledPath = (String, Vec<Pt>, RGBColor, bool);

#[derive(Debug, Clone, Default)]
pub(crate) struct Frame {
    pub(crate) t: f64,
    /// Filled convex outlines with their colour and body index.
    pub(crate) polys: Vec<(Vec<Pt>, RGBColor, usize)>,
    /// Line segments (from, to, colour, pixel width).
    pub(crate) lines: Vec<Segment>,
    /// Pin positions.
    pub(crate) pins: Vec<(f64, f64)>,
    /// Label position (an output point), if any.
    pub(crate) tag: Option<(f64, f64)>,
}

#[derive(Debug, Clone)]
pub(crate) struct SnapshotFigure {
    pub(crate) title: String,
    pub(crate) frames: Vec<Frame>,
    /// Fixed lines drawn once (ground rails).
    pub(crate) rails: Vec<((f64, f64), (f64, f64))>,
    /// Paths (label, points, colour, dashed).
    pub(crate) paths: Vec<LabelledPath>,
    /// Legend of bodies: name and colour of every moving body.
    pub(crate) bodies: Vec<(String, RGBColor)>,
}

const BODY_COLORS: [RGBColor; 8] = [
    RGBColor(70, 110, 170),
    RGBColor(230, 150, 20),
    RGBColor(60, 150, 80),
    RGBColor(150, 70, 160),
    RGBColor(40, 150, 170),
    RGBColor(170, 120, 60),
    RGBColor(200, 80, 120),
    RGBColor(110, 110, 110),
];
const PATH_COLORS: [RGBColor; 3] = [
    RGBColor(225, 0, 120),
    RGBColor(0, 140, 120),
    RGBColor(120, 60, 200),
];
const ACTUATOR_COLOR: RGBColor = RGBColor(170, 20, 20);
const LINK_COLOR: RGBColor = RGBColor(30, 30, 30);

/// The colour of body `b` as sRGB bytes (shared by the snapshots and the viewer).
pub fn body_rgb(b: usize) -> [u8; 3] {
    let c = body_color(b);
    [c.0, c.1, c.2]
}

/// The colour of body `b` (ground grey).
fn body_color(b: usize) -> RGBColor {
    if b == 0 {
        RGBColor(90, 90, 90)
    } else {
        BODY_COLORS[(b - 1) % BODY_COLORS.len()]
    }
}

fn point_xy(model: &Model, poses: &[Pose<f64>], p: PointId) -> (f64, f64) {
    let pt = crate::kinematics::maps::point_position(model, poses, p);
    (pt[0], pt[1])
}

/// Points whose x and y are both outputs: (point, x output name, y output name).
fn planar_output_points(model: &Model) -> Vec<(PointId, String, String)> {
    let mut out = Vec::new();
    for o in &model.outputs {
        if let OutputKind::PointComponent { point, axis: 0 } = o.kind {
            if let Some(oy) = model.outputs.iter().find(
                |p| matches!(p.kind, OutputKind::PointComponent { point: q, axis: 1 } if q == point),
            ) {
                out.push((point, o.name.clone(), oy.name.clone()));
            }
        }
    }
    out
}

fn frame_at(model: &Model, q: &[f64], t: f64, tag_point: Option<PointId>) -> Frame {
    let poses = crate::kinematics::maps::body_poses_f64(model, q);
    let mut fr = Frame {
        t,
        ..Frame::default()
    };
    for (b, body) in model.bodies.iter().enumerate() {
        for s in &body.shapes {
            let poly = shape_outline(&poses[b], s);
            if poly.len() >= 2 {
                fr.polys.push((poly, body_color(b), b));
            }
        }
        // A body without geometry: its skeleton (joint origin to its points).
        for (a, e) in crate::view::skeleton::body_skeleton(model, BodyId(b)) {
            let (pa, pe) = (world(&poses[b], &a), world(&poses[b], &e));
            fr.lines.push((pa, pe, body_color(b), 6));
        }
    }
    for a in &model.actuators {
        let (p0, p1) = (
            point_xy(model, &poses, a.from),
            point_xy(model, &poses, a.to),
        );
        // Barrel (thick) over the first 55 %, rod (thin) to the far eye.
        let mid = (p0.0 + 0.55 * (p1.0 - p0.0), p0.1 + 0.55 * (p1.1 - p0.1));
        fr.lines.push((p0, p1, ACTUATOR_COLOR, 3));
        fr.lines.push((p0, mid, ACTUATOR_COLOR, 8));
        fr.pins.extend([p0, p1]);
    }
    for blk in &model.constraints {
        if let Constraint::Distance { a, b, .. } = blk.constraint {
            let (p0, p1) = (point_xy(model, &poses, a), point_xy(model, &poses, b));
            fr.lines.push((p0, p1, LINK_COLOR, 2));
            fr.pins.extend([p0, p1]);
        }
    }
    if let Some(p) = tag_point {
        let (x, y) = point_xy(model, &poses, p);
        fr.tag = Some((x + 0.03, y + 0.03));
        fr.pins.push((x, y));
    }
    fr
}

/// Row indices of `n` times spread evenly over `t` (nearest recorded times,
/// duplicates removed).
fn frame_indices(t: &[f64], n: usize) -> Vec<usize> {
    let len = t.len();
    let nf = n.min(len).max(1);
    let (t0, t1) = (t[0], t[len - 1]);
    let mut idx: Vec<usize> = (0..nf)
        .map(|k| {
            let target = if nf > 1 {
                t0 + (t1 - t0) * k as f64 / (nf - 1) as f64
            } else {
                t0
            };
            let mut best = 0;
            for i in 0..len {
                if (t[i] - target).abs() < (t[best] - target).abs() {
                    best = i;
                }
            }
            best
        })
        .collect();
    idx.dedup();
    idx
}

/// Paths of the planar output points over the run and, when recorded, their
/// desired paths (from the `z_<x>_d`, `z_<y>_d` columns).
fn output_paths(
    model: &Model,
    tr: &Table,
    qs: &[Vec<f64>],
    outs: &[(PointId, String, String)],
) -> Vec<LabelledPath> {
    let n = qs.len();
    let stride = n.div_ceil(MAX_POINTS).max(1);
    let mut paths = Vec::new();
    for (pi, (p, ox, oy)) in outs.iter().enumerate() {
        let pts: Vec<(f64, f64)> = (0..n)
            .step_by(stride)
            .filter(|&i| qs[i].iter().all(|v| v.is_finite()))
            .map(|i| {
                point_xy(
                    model,
                    &crate::kinematics::maps::body_poses_f64(model, &qs[i]),
                    *p,
                )
            })
            .collect();
        let name = &model.points[p.0].name;
        let c = PATH_COLORS[pi % PATH_COLORS.len()];
        paths.push((format!("path of {name}"), pts, c, false));
        if let (Some(xd), Some(yd)) = (
            tr.column(&format!("z_{ox}_d")),
            tr.column(&format!("z_{oy}_d")),
        ) {
            let pts: Vec<(f64, f64)> = (0..n)
                .step_by(stride)
                .map(|i| (xd[i], yd[i]))
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            paths.push((format!("desired path of {name}"), pts, BLACK, true));
        }
    }
    paths
}

/// Rails: prismatic joints on the ground, drawn along their axis over the
/// extent of the child body's travel across the frames.
fn ground_rails(model: &Model, frames: &[Frame]) -> Vec<(Pt, Pt)> {
    let mut rails = Vec::new();
    for j in &model.joints {
        let (JointKind::Prismatic { axis }, true) = (j.kind, j.parent.0 == 0) else {
            continue;
        };
        let r = &j.origin.rot;
        let d = [
            r[0][0] * axis[0] + r[0][1] * axis[1] + r[0][2] * axis[2],
            r[1][0] * axis[0] + r[1][1] * axis[1] + r[1][2] * axis[2],
        ];
        let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
        if len < 1e-9 {
            continue;
        }
        let o = (j.origin.trans[0], j.origin.trans[1]);
        let child = j.child.0;
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for fr in frames {
            for (poly, _, _) in fr.polys.iter().filter(|p| p.2 == child) {
                for p in poly {
                    let s = ((p.0 - o.0) * d[0] + (p.1 - o.1) * d[1]) / (len * len);
                    lo = lo.min(s);
                    hi = hi.max(s);
                }
            }
        }
        if lo < hi {
            let ext = 0.15 * (hi - lo);
            let (a, b) = (lo - ext, hi + ext);
            rails.push((
                (o.0 + a * d[0], o.1 + a * d[1]),
                (o.0 + b * d[0], o.1 + b * d[1]),
            ));
        }
    }
    rails
}

/// The snapshot composite of a run: [`SNAPSHOT_FRAMES`] frames at regular
/// times, the output paths and the ground rails.
pub(crate) fn snapshot_figure(run: &RunDir, model: &Model) -> Result<SnapshotFigure> {
    let tr = &run.trajectory;
    let t = tr.required("t", "")?;
    let qs = tr.coordinate_rows(model)?;
    let outs = planar_output_points(model);
    let tag = outs.first().map(|o| o.0);
    let frames: Vec<Frame> = frame_indices(t, SNAPSHOT_FRAMES)
        .into_iter()
        .filter(|&i| qs[i].iter().all(|v| v.is_finite()))
        .map(|i| frame_at(model, &qs[i], t[i], tag))
        .collect();
    if frames.is_empty() {
        return Err(content_error(
            &tr.path,
            "no row with finite coordinates to draw the snapshots from",
            None,
        ));
    }
    let paths = output_paths(model, tr, &qs, &outs);
    let rails = ground_rails(model, &frames);
    let (first, last) = (frames[0].t, frames[frames.len() - 1].t);
    let dt = if frames.len() > 1 {
        (last - first) / (frames.len() - 1) as f64
    } else {
        0.0
    };
    let title = format!(
        "{}: {} frames, t = {first:.2} to {last:.2} s every {dt:.2} s (earlier frames fainter)",
        run.label(),
        frames.len(),
    );
    let bodies = model
        .bodies
        .iter()
        .enumerate()
        .skip(1)
        .map(|(b, body)| (body.name.clone(), body_color(b)))
        .collect();
    Ok(SnapshotFigure {
        title,
        frames,
        rails,
        paths,
        bodies,
    })
}
