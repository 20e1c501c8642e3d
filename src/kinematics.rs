//! Kinematic maps written once, generic over the scalar ([`Real`]): body poses,
//! point positions, Φ(q) (Eq. 4.1), r(q) and s(q) (Eq. 4.2).
//!
//! Evaluated with `f64` they give values; with a fixed-size dual vector
//! ([`D8`], eight directions per pass, "chunked forward mode") they give Jacobians;
//! with a second-order dual ([`num_dual::Dual2_64`]) seeded along a direction `a`
//! they give the second directional derivative f''(q)[a, a] (NOTES.md). See
//! [`crate::data`] for the evaluation routines that fill a preallocated [`crate::Data`].

use crate::math::*;
use crate::model::*;

/// The dual vector type of one chunked forward-mode pass: 8 directions.
pub type D8 = num_dual::DualSVec64<8>;
/// Directions per chunked pass.
pub const CHUNK: usize = 8;

/// f64 (A) · dual (B).
#[inline]
fn fmat_mul<D: Real>(a: &Mat3<f64>, b: &Mat3<D>) -> Mat3<D> {
    let mut out = [[D::zero(); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = b[0][j] * a[i][0] + b[1][j] * a[i][1] + b[2][j] * a[i][2];
        }
    }
    out
}

/// Pose of every body in world coordinates (index = [`BodyId`]); `poses[0]` is the
/// ground. `poses.len()` must be `model.bodies.len()`.
pub fn body_poses<D: Real>(model: &Model, q: &[D], poses: &mut [Pose<D>]) {
    poses[0] = Pose::identity();
    for j in &model.joints {
        let o = &j.origin;
        // Joint motion in the joint frame.
        let (rj, tj): (Option<Mat3<D>>, Option<Vec3<D>>) = match j.kind {
            JointKind::Revolute { axis } => (Some(axis_angle(&axis, q[j.coords[0].0])), None),
            JointKind::Prismatic { axis } => {
                let s = q[j.coords[0].0];
                (None, Some([s * axis[0], s * axis[1], s * axis[2]]))
            }
            JointKind::Fixed => (None, None),
            JointKind::Spherical => {
                let e = [q[j.coords[0].0], q[j.coords[1].0], q[j.coords[2].0], q[j.coords[3].0]];
                (Some(euler_parameters(&e)), None)
            }
        };
        // Child rotation and translation relative to the parent: O.R Rj, O.t + O.R tj.
        let rel_rot: Mat3<D> = match &rj {
            Some(r) => fmat_mul(&o.rot, r),
            None => o.rot.map(|r| r.map(D::from)),
        };
        let mut rel_t: Vec3<D> = o.trans.map(D::from);
        if let Some(t) = tj {
            for (i, v) in rel_t.iter_mut().enumerate() {
                *v += t[0] * o.rot[i][0] + t[1] * o.rot[i][1] + t[2] * o.rot[i][2];
            }
        }
        let pose = if j.parent == BodyId::GROUND {
            Pose { rot: rel_rot, trans: rel_t }
        } else {
            let p = &poses[j.parent.0];
            let rot = mat_mul(&p.rot, &rel_rot);
            let rt = mat_vec(&p.rot, &rel_t);
            Pose {
                rot,
                trans: [p.trans[0] + rt[0], p.trans[1] + rt[1], p.trans[2] + rt[2]],
            }
        };
        poses[j.child.0] = pose;
    }
}

/// Convenience: f64 body poses (allocates; not for hot loops).
pub fn body_poses_f64(model: &Model, q: &[f64]) -> Vec<Pose<f64>> {
    let mut poses = vec![Pose::identity(); model.bodies.len()];
    body_poses(model, q, &mut poses);
    poses
}

/// World position of a named point.
#[inline]
pub fn point_position<D: Real>(model: &Model, poses: &[Pose<D>], p: PointId) -> Vec3<D> {
    let pt = &model.points[p.0];
    poses[pt.body.0].point(&pt.local)
}

/// Φ(q), Eq. (4.1) / (3.2): writes `model.nc()` values.
pub fn constraints<D: Real>(model: &Model, q: &[D], poses: &[Pose<D>], out: &mut [D]) {
    let half = 0.5;
    for blk in &model.constraints {
        let r = blk.row;
        match &blk.constraint {
            Constraint::ActuatorLength { actuator } => {
                let a = &model.actuators[*actuator];
                let d = sub(&point_position(model, poses, a.from), &point_position(model, poses, a.to));
                let l = q[a.coord.0];
                out[r] = (dot(&d, &d) - l * l) * half;
            }
            Constraint::Distance { a, b, length } => {
                let d = sub(&point_position(model, poses, *a), &point_position(model, poses, *b));
                out[r] = (dot(&d, &d) - length * length) * half;
            }
            Constraint::Coincident { a, b, components } => {
                let d = sub(&point_position(model, poses, *a), &point_position(model, poses, *b));
                for (i, &c) in components.iter().enumerate() {
                    out[r + i] = d[c];
                }
            }
            Constraint::EulerNormalization { joint } => {
                let j = &model.joints[joint.0];
                let mut s = D::zero();
                for c in &j.coords {
                    s += q[c.0] * q[c.0];
                }
                out[r] = (s - 1.0) * half;
            }
            Constraint::Mimic { follower, leader, ratio, offset } => {
                out[r] = q[follower.0] - q[leader.0] * *ratio - *offset;
            }
        }
    }
}

/// y = r(q), Eq. (4.2): the input coordinates.
pub fn inputs<D: Real>(model: &Model, q: &[D], out: &mut [D]) {
    for (o, c) in out.iter_mut().zip(&model.inputs) {
        *o = q[c.0];
    }
}

/// z = s(q), Eq. (4.2) / (3.3).
pub fn outputs<D: Real>(model: &Model, q: &[D], poses: &[Pose<D>], out: &mut [D]) {
    for (o, out_def) in out.iter_mut().zip(&model.outputs) {
        *o = match &out_def.kind {
            OutputKind::PointComponent { point, axis } => point_position(model, poses, *point)[*axis],
            OutputKind::Coordinate(c) => q[c.0],
            OutputKind::Rotation { body, axis, reference } => {
                let ru = mat_vec_f(&poses[body.0].rot, reference);
                let w = [
                    axis[1] * reference[2] - axis[2] * reference[1],
                    axis[2] * reference[0] - axis[0] * reference[2],
                    axis[0] * reference[1] - axis[1] * reference[0],
                ];
                let sn = ru[0] * w[0] + ru[1] * w[1] + ru[2] * w[2];
                let cs = ru[0] * reference[0] + ru[1] * reference[1] + ru[2] * reference[2];
                sn.atan2(cs)
            }
        };
    }
}

/// All kinematic maps stacked: `out = [Φ(q); r(q); s(q)]` (length nc + n + m),
/// and the body poses. This is the single function that every derivative pass
/// differentiates.
pub fn stacked<D: Real>(model: &Model, q: &[D], poses: &mut [Pose<D>], out: &mut [D]) {
    body_poses(model, q, poses);
    let (nc, n) = (model.nc(), model.ny());
    let (phi, rest) = out.split_at_mut(nc);
    let (r, s) = rest.split_at_mut(n);
    constraints(model, q, poses, phi);
    inputs(model, q, r);
    outputs(model, q, poses, s);
}

/// World centre of mass of body `b`.
#[inline]
pub fn com_position<D: Real>(model: &Model, poses: &[Pose<D>], b: usize) -> Vec3<D> {
    poses[b].point(&model.bodies[b].com)
}
