//! Structural sparsity of the kinematic maps, computed once per model: which
//! coordinates each row of [Φ; r; s] depends on, which bodies the rows name, and,
//! per chunk of seeded directions, which bodies carry nonzero derivatives.
//!
//! A body's pose depends only on the coordinates of the joints on its path to the
//! ground (its ancestor joints); a row of Φ, r or s depends on the poses of the
//! bodies its points or bodies lie on, plus the coordinates it names itself (a
//! cylinder length, a mimic pair, an Euler-parameter block, an input coordinate).
//! The chunked forward-mode pass ([`crate::Data::update_kinematic_jacobians`])
//! uses this to propagate jets only through bodies that are both named by some
//! row (or an ancestor of one) and downstream of a seeded coordinate; every other
//! body enters as a constant.

use crate::kinematics::maps::CHUNK;
use crate::model::{BodyId, Constraint, JointKind, Model, OutputKind};

/// Dependency sets of one model (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Sparsity {
    /// Per body, the coordinates of its ancestor joints, sorted.
    pub body_coords: Vec<Vec<usize>>,
    /// Per row of [Φ; r; s], the coordinates it depends on, sorted.
    pub row_coords: Vec<Vec<usize>>,
    /// Per body, whether some row names it or a descendant of it.
    pub named: Vec<bool>,
    /// Per chunk of [`CHUNK`] coordinates and body: whether the body's pose depends
    /// on a coordinate of the chunk (`active[c][b]`).
    pub active: Vec<Vec<bool>>,
    /// Per chunk, whether some row depends on a coordinate of the chunk.
    pub chunk_used: Vec<bool>,
    /// The bodies some row reads the pose of (its points lie on them, or a rotation
    /// output names them), without their ancestors, sorted.
    pub direct: Vec<usize>,
    /// Per chunk, whether its derivatives can be built from the joint columns
    /// ([`crate::model::columns`]): no coordinate of the chunk belongs to a
    /// spherical joint. The other chunks propagate jets through the tree.
    pub column_chunk: Vec<bool>,
    /// Per chunk, the rows of [Φ; r; s] whose dependency set meets the chunk.
    pub chunk_rows: Vec<Vec<usize>>,
    /// Whether the model has a spherical joint: the second-order pass then
    /// differentiates the whole tree with second-order duals.
    pub spherical: bool,
}

/// The coordinates each body's pose depends on: those of its ancestor joints.
pub fn ancestor_coordinates(model: &Model) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new(); model.bodies.len()];
    for (b, slot) in out.iter_mut().enumerate() {
        let mut cur = model.bodies[b].parent_joint;
        while let Some(j) = cur {
            let joint = &model.joints[j.0];
            slot.extend(joint.coords.iter().map(|c| c.0));
            cur = model.bodies[joint.parent.0].parent_joint;
        }
        slot.sort_unstable();
        slot.dedup();
    }
    out
}

/// The bodies and coordinates one row block names directly.
fn constraint_names(
    model: &Model,
    c: &Constraint,
    bodies: &mut Vec<BodyId>,
    coords: &mut Vec<usize>,
) {
    let body = |p: &crate::model::PointId| model.points[p.0].body;
    match c {
        Constraint::ActuatorLength { actuator } => {
            let a = &model.actuators[*actuator];
            bodies.extend([body(&a.from), body(&a.to)]);
            coords.push(a.coord.0);
        }
        Constraint::Distance { a, b, .. } | Constraint::Coincident { a, b, .. } => {
            bodies.extend([body(a), body(b)]);
        }
        Constraint::EulerNormalization { joint } => {
            coords.extend(model.joints[joint.0].coords.iter().map(|c| c.0));
        }
        Constraint::Mimic {
            follower, leader, ..
        } => coords.extend([follower.0, leader.0]),
    }
}

impl Sparsity {
    /// Analyse `model`.
    pub fn new(model: &Model) -> Sparsity {
        let body_coords = ancestor_coordinates(model);
        let (nc, n, m, nb, k) = (
            model.nc(),
            model.ny(),
            model.nz(),
            model.bodies.len(),
            model.nq(),
        );
        let mut row_coords = vec![Vec::new(); nc + n + m];
        let mut named = vec![false; nb];
        let mut bodies = Vec::new();
        let mut coords = Vec::new();
        let mut direct = Vec::new();
        let mut record = |rows: std::ops::Range<usize>,
                          bodies: &mut Vec<BodyId>,
                          coords: &mut Vec<usize>,
                          row_coords: &mut Vec<Vec<usize>>| {
            let mut set = std::mem::take(coords);
            for b in bodies.drain(..) {
                named[b.0] = true;
                direct.push(b.0);
                set.extend_from_slice(&body_coords[b.0]);
            }
            set.sort_unstable();
            set.dedup();
            for r in rows {
                row_coords[r] = set.clone();
            }
        };
        for blk in &model.constraints {
            constraint_names(model, &blk.constraint, &mut bodies, &mut coords);
            let rows = blk.row..blk.row + blk.constraint.rows();
            record(rows, &mut bodies, &mut coords, &mut row_coords);
        }
        for (i, c) in model.inputs.iter().enumerate() {
            coords.push(c.0);
            record(
                nc + i..nc + i + 1,
                &mut bodies,
                &mut coords,
                &mut row_coords,
            );
        }
        for (i, o) in model.outputs.iter().enumerate() {
            match &o.kind {
                OutputKind::PointComponent { point, .. } => bodies.push(model.points[point.0].body),
                OutputKind::Coordinate(c) => coords.push(c.0),
                OutputKind::Rotation { body, .. } => bodies.push(*body),
            }
            let r = nc + n + i;
            record(r..r + 1, &mut bodies, &mut coords, &mut row_coords);
        }
        direct.sort_unstable();
        direct.dedup();
        // A named body needs its ancestors' poses too.
        for j in model.joints.iter().rev() {
            if named[j.child.0] {
                named[j.parent.0] = true;
            }
        }
        let chunks = k.div_ceil(CHUNK).max(1);
        let in_chunk = |set: &[usize], c: usize| {
            set.iter()
                .any(|&i| (c * CHUNK..(c + 1) * CHUNK).contains(&i))
        };
        let active = (0..chunks)
            .map(|c| body_coords.iter().map(|s| in_chunk(s, c)).collect())
            .collect();
        let chunk_rows: Vec<Vec<usize>> = (0..chunks)
            .map(|c| {
                (0..row_coords.len())
                    .filter(|&r| in_chunk(&row_coords[r], c))
                    .collect()
            })
            .collect();
        let chunk_used = chunk_rows.iter().map(|r| !r.is_empty()).collect();
        let mut spherical_coord = vec![false; k];
        for j in &model.joints {
            if j.kind == JointKind::Spherical {
                for c in &j.coords {
                    spherical_coord[c.0] = true;
                }
            }
        }
        let column_chunk = (0..chunks)
            .map(|c| !(c * CHUNK..((c + 1) * CHUNK).min(k)).any(|i| spherical_coord[i]))
            .collect();
        Sparsity {
            body_coords,
            row_coords,
            named,
            active,
            chunk_used,
            direct,
            column_chunk,
            chunk_rows,
            spherical: spherical_coord.iter().any(|&s| s),
        }
    }
}
