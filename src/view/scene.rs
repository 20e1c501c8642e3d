//! The machine part of the page data: bodies with their geometry (or skeleton),
//! points, actuators, links, the body poses at every frame, the output paths
//! and the coordinates with their limits.

use super::embed::encode_f32;
use super::skeleton::body_skeleton;
use crate::kinematics::maps::body_poses_f64;
use crate::math::{Mat3, Pose};
use crate::model::{BodyId, Constraint, CoordinateKind, Model, OutputKind, Shape};
use crate::plot::units::coord_unit;
use serde::Serialize;

/// A rigid pose in the page: rotation matrix rows flattened, translation.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PoseData {
    /// Row-major rotation matrix.
    pub r: [f64; 9],
    /// Translation.
    pub p: [f64; 3],
}

impl PoseData {
    fn of(rot: &Mat3<f64>, trans: &[f64; 3]) -> PoseData {
        let mut r = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                r[3 * i + j] = rot[i][j];
            }
        }
        PoseData { r, p: *trans }
    }
}

/// One shape of a body, in the body frame.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ShapeData {
    /// Box of half extents `half` at `pose`.
    Box {
        /// Half edge lengths.
        half: [f64; 3],
        /// Pose in the body frame.
        pose: PoseData,
    },
    /// Sphere.
    Ball {
        /// Radius.
        radius: f64,
        /// Pose in the body frame.
        pose: PoseData,
    },
    /// Capsule around the segment a–b.
    Capsule {
        /// Segment start.
        a: [f64; 3],
        /// Segment end.
        b: [f64; 3],
        /// Radius.
        radius: f64,
    },
    /// Cylinder along the local z axis of `pose`.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Full length.
        length: f64,
        /// Pose in the body frame.
        pose: PoseData,
    },
}

impl ShapeData {
    fn of(s: &Shape) -> ShapeData {
        match s {
            Shape::Cuboid { half_extents, pose } => ShapeData::Box {
                half: *half_extents,
                pose: PoseData::of(&pose.rot, &pose.trans),
            },
            Shape::Ball { radius, pose } => ShapeData::Ball {
                radius: *radius,
                pose: PoseData::of(&pose.rot, &pose.trans),
            },
            Shape::Capsule { a, b, radius } => ShapeData::Capsule {
                a: *a,
                b: *b,
                radius: *radius,
            },
            Shape::Cylinder {
                radius,
                length,
                pose,
            } => ShapeData::Cylinder {
                radius: *radius,
                length: *length,
                pose: PoseData::of(&pose.rot, &pose.trans),
            },
        }
    }
}

/// A body: name, colour, geometry, and skeleton segments when it has none.
#[derive(Debug, Clone, Serialize)]
pub struct BodyData {
    /// Name.
    pub name: String,
    /// sRGB colour.
    pub color: [u8; 3],
    /// Declared geometry (the proximity shapes), body frame.
    pub shapes: Vec<ShapeData>,
    /// Segments from the joint origin to the body's points and child joints
    /// (only for bodies without geometry), body frame.
    pub skeleton: Vec<([f64; 3], [f64; 3])>,
}

/// A named point on a body.
#[derive(Debug, Clone, Serialize)]
pub struct PointData {
    /// Name.
    pub name: String,
    /// Body index.
    pub body: usize,
    /// Body-frame position.
    pub local: [f64; 3],
}

/// A two-point element: a cylinder (barrel at `a`, rod at `b`) or a link.
#[derive(Debug, Clone, Serialize)]
pub struct PairData {
    /// Name.
    pub name: String,
    /// Point index of the first end (barrel eye for a cylinder).
    pub a: usize,
    /// Point index of the second end (rod eye).
    pub b: usize,
}

/// A coordinate with its unit, structural limits and what to highlight near them.
#[derive(Debug, Clone, Serialize)]
pub struct CoordData {
    /// Name (the trajectory column).
    pub name: String,
    /// Unit: "m" or "rad".
    pub unit: &'static str,
    /// Structural limits (lo, hi), if any.
    pub limits: Option<(f64, f64)>,
    /// Body moved by the coordinate's joint (for joint coordinates).
    pub body: Option<usize>,
    /// Actuator index (for actuator-length coordinates).
    pub actuator: Option<usize>,
}

/// The path of an output point: recorded positions and, when the references of
/// its x and y are recorded, the desired path.
#[derive(Debug, Clone, Serialize)]
pub struct PathData {
    /// Point name.
    pub name: String,
    /// Base64 `f32` x, y, z per frame.
    pub actual: String,
    /// Base64 `f32` x, y, z per frame of the desired path (z from the
    /// reference of the z output if any, else the actual z).
    pub desired: Option<String>,
}

/// The machine: static description plus the body poses at every frame.
#[derive(Debug, Clone, Serialize)]
pub struct SceneData {
    /// Whether every body moves in the x–y plane (drawn in 2D).
    pub planar: bool,
    /// World "up" for the 3D camera: opposite to gravity (y without gravity).
    pub up: [f64; 3],
    /// Bodies, ground first.
    pub bodies: Vec<BodyData>,
    /// Points.
    pub points: Vec<PointData>,
    /// Hydraulic cylinders (actuators).
    pub actuators: Vec<PairData>,
    /// Distance links.
    pub links: Vec<PairData>,
    /// Coordinates.
    pub coords: Vec<CoordData>,
    /// Output-point paths.
    pub paths: Vec<PathData>,
    /// Base64 `f32`: per frame, per body, a unit quaternion (w, x, y, z) then
    /// the translation (x, y, z): 7 numbers.
    pub poses: String,
}

/// Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method:
/// the largest of the four squared components is computed first).
pub fn quaternion(r: &Mat3<f64>) -> [f64; 4] {
    let tr = r[0][0] + r[1][1] + r[2][2];
    let q = if tr > 0.0 {
        let s = 2.0 * (1.0 + tr).sqrt();
        [
            0.25 * s,
            (r[2][1] - r[1][2]) / s,
            (r[0][2] - r[2][0]) / s,
            (r[1][0] - r[0][1]) / s,
        ]
    } else if r[0][0] > r[1][1] && r[0][0] > r[2][2] {
        let s = 2.0 * (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt();
        [
            (r[2][1] - r[1][2]) / s,
            0.25 * s,
            (r[0][1] + r[1][0]) / s,
            (r[0][2] + r[2][0]) / s,
        ]
    } else if r[1][1] > r[2][2] {
        let s = 2.0 * (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt();
        [
            (r[0][2] - r[2][0]) / s,
            (r[0][1] + r[1][0]) / s,
            0.25 * s,
            (r[1][2] + r[2][1]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt();
        [
            (r[1][0] - r[0][1]) / s,
            (r[0][2] + r[2][0]) / s,
            (r[1][2] + r[2][1]) / s,
            0.25 * s,
        ]
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    q.map(|v| v / n)
}

/// Whether every body keeps its z axis along the world z and its origin in
/// one z plane over all frames, i.e. the motion is planar in x–y.
fn is_planar(poses: &[Vec<Pose<f64>>]) -> bool {
    let Some(first) = poses.first() else {
        return true;
    };
    let scale = first
        .iter()
        .flat_map(|p| p.trans.iter().map(|v| v.abs()))
        .fold(1.0, f64::max);
    poses.iter().all(|frame| {
        frame.iter().zip(first).all(|(p, p0)| {
            (p.rot[2][2] - 1.0).abs() < 1e-6 && (p.trans[2] - p0.trans[2]).abs() < 1e-6 * scale
        })
    })
}

/// Output paths: every point with both an x and a y output component.
fn paths(
    model: &Model,
    tr: &crate::simulation::run_dir::read::Table,
    rows: &[usize],
    poses: &[Vec<Pose<f64>>],
) -> Vec<PathData> {
    let comp = |point, axis| {
        model.outputs.iter().find(
            |o| matches!(o.kind, OutputKind::PointComponent { point: p, axis: a } if p == point && a == axis),
        )
    };
    let mut out = Vec::new();
    for (pi, p) in model.points.iter().enumerate() {
        let id = crate::model::PointId(pi);
        let (Some(ox), Some(oy)) = (comp(id, 0), comp(id, 1)) else {
            continue;
        };
        let actual: Vec<[f64; 3]> = poses
            .iter()
            .map(|ps| ps[p.body.0].point(&p.local))
            .collect();
        let col = |o: &crate::model::Output| tr.column(&format!("z_{}_d", o.name));
        let desired = match (col(ox), col(oy)) {
            (Some(xd), Some(yd)) => {
                let zd = comp(id, 2).and_then(col);
                Some(encode_f32(rows.iter().enumerate().flat_map(|(k, &i)| {
                    [xd[i], yd[i], zd.map_or(actual[k][2], |z| z[i])]
                })))
            }
            _ => None,
        };
        out.push(PathData {
            name: p.name.clone(),
            actual: encode_f32(actual.iter().flatten().copied()),
            desired,
        });
    }
    out
}

/// Coordinates with units, limits and the body or actuator to highlight.
fn coords(model: &Model) -> Vec<CoordData> {
    model
        .coordinates
        .iter()
        .map(|c| {
            let (body, actuator) = match c.kind {
                CoordinateKind::Joint { joint, .. } => (Some(model.joints[joint.0].child.0), None),
                CoordinateKind::ActuatorLength { actuator } => (None, Some(actuator)),
            };
            CoordData {
                name: c.name.clone(),
                unit: coord_unit(Some(model), &c.name),
                limits: c.limits,
                body,
                actuator,
            }
        })
        .collect()
}

/// The scene of a run: `qs[k]` are the coordinates at frame k, taken from rows
/// `rows[k]` of the trajectory `tr` (for the reference columns).
pub fn scene(
    model: &Model,
    tr: &crate::simulation::run_dir::read::Table,
    rows: &[usize],
    qs: &[Vec<f64>],
) -> SceneData {
    let poses: Vec<Vec<Pose<f64>>> = qs.iter().map(|q| body_poses_f64(model, q)).collect();
    let g = model.gravity;
    let gn = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    let up = if gn > 0.0 {
        [-g[0] / gn, -g[1] / gn, -g[2] / gn]
    } else {
        [0.0, 1.0, 0.0]
    };
    let bodies = model
        .bodies
        .iter()
        .enumerate()
        .map(|(b, body)| {
            let c = crate::plot::body_rgb(b);
            BodyData {
                name: body.name.clone(),
                color: c,
                shapes: body.shapes.iter().map(ShapeData::of).collect(),
                skeleton: body_skeleton(model, BodyId(b)),
            }
        })
        .collect();
    let pair = |name: &str, a: crate::model::PointId, b: crate::model::PointId| PairData {
        name: name.to_string(),
        a: a.0,
        b: b.0,
    };
    let links = model
        .constraints
        .iter()
        .filter_map(|blk| match blk.constraint {
            Constraint::Distance { a, b, .. } => Some(pair(&blk.name, a, b)),
            _ => None,
        })
        .collect();
    SceneData {
        planar: is_planar(&poses),
        up,
        bodies,
        points: model
            .points
            .iter()
            .map(|p| PointData {
                name: p.name.clone(),
                body: p.body.0,
                local: p.local,
            })
            .collect(),
        actuators: model
            .actuators
            .iter()
            .map(|a| pair(&a.name, a.from, a.to))
            .collect(),
        links,
        coords: coords(model),
        paths: paths(model, tr, rows, &poses),
        poses: encode_f32(poses.iter().flatten().flat_map(|p| {
            let q = quaternion(&p.rot);
            [q[0], q[1], q[2], q[3], p.trans[0], p.trans[1], p.trans[2]]
        })),
    }
}
