//! Kinematic maps written once, generic over the scalar ([`Real`]): body poses,
//! point positions, Φ(q) (Eq. 4.1), r(q) and s(q) (Eq. 4.2).
//!
//! Evaluated with `f64` they give values; with a fixed-size dual vector
//! ([`D8`], eight directions per pass, "chunked forward mode") they give Jacobians;
//! with a second-order dual ([`num_dual::Dual2_64`]) seeded along a direction `a`
//! they give the second directional derivative f''(q)[a, a] (docs/equations.md). See
//! [`crate::model::data`] for the evaluation routines that fill a preallocated [`crate::Data`].

use crate::math::*;
use crate::model::*;

/// The dual vector type of one chunked forward-mode pass: 8 directions.
pub type D8 = crate::math::jet::Jet<8>;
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
        joint_child_pose(j, q, poses);
    }
}

/// Body poses where only some bodies carry derivatives: for each joint in
/// topological order, the child pose is skipped if `named[child]` is false,
/// copied from the f64 poses `values` (as a constant) if `active[child]` is false,
/// and propagated in `D` otherwise. Gives the same numbers as [`body_poses`] for
/// every named body when the inactive bodies do not depend on the seeded
/// directions ([`crate::model::sparsity::Sparsity`]).
pub fn body_poses_sparse<D: Real>(
    model: &Model,
    q: &[D],
    values: &[Pose<f64>],
    named: &[bool],
    active: &[bool],
    poses: &mut [Pose<D>],
) {
    poses[0] = Pose::identity();
    for j in &model.joints {
        let c = j.child.0;
        if !named[c] {
            continue;
        }
        if active[c] {
            joint_child_pose(j, q, poses);
        } else {
            let v = &values[c];
            poses[c] = Pose {
                rot: v.rot.map(|r| r.map(D::cst)),
                trans: v.trans.map(D::cst),
            };
        }
    }
}

/// The pose of joint `j`'s child from its parent's pose in `poses` (written into
/// `poses[j.child]`).
#[inline]
fn joint_child_pose<D: Real>(j: &Joint, q: &[D], poses: &mut [Pose<D>]) {
    {
        let o = &j.origin;
        // Joint motion in the joint frame.
        let o_ident = j.shape.origin_identity;
        let ground = j.parent == BodyId::GROUND;
        if let Some(axis) = j.shape.coordinate_axis {
            revolute_elementary(j, axis, q, poses, ground);
            return;
        }
        let (rj, tj): (Option<Mat3<D>>, Option<Vec3<D>>) = match j.kind {
            JointKind::Revolute { axis } => (Some(axis_angle(&axis, q[j.coords[0].0])), None),
            JointKind::Prismatic { axis } => {
                let s = q[j.coords[0].0];
                (None, Some([s * axis[0], s * axis[1], s * axis[2]]))
            }
            JointKind::Fixed => (None, None),
            JointKind::Spherical => {
                let e = [
                    q[j.coords[0].0],
                    q[j.coords[1].0],
                    q[j.coords[2].0],
                    q[j.coords[3].0],
                ];
                (Some(euler_parameters(&e)), None)
            }
        };
        // Child pose: R = R_p O.R Rj, t = t_p + R_p (O.t + O.R tj). Products with
        // constant factors are done in mixed f64 × D arithmetic.
        let rot: Mat3<D> = match (&rj, ground) {
            (Some(r), true) => {
                if o_ident {
                    *r
                } else {
                    fmat_mul(&o.rot, r)
                }
            }
            (Some(r), false) => {
                let p = &poses[j.parent.0].rot;
                if o_ident {
                    mat_mul(p, r)
                } else {
                    mat_mul(&mat_mul_f(p, &o.rot), r)
                }
            }
            (None, true) => o.rot.map(|r| r.map(D::cst)),
            (None, false) => {
                let p = &poses[j.parent.0].rot;
                if o_ident {
                    *p
                } else {
                    mat_mul_f(p, &o.rot)
                }
            }
        };
        let trans: Vec3<D> = match (tj, ground) {
            (None, true) => o.trans.map(D::cst),
            (None, false) => {
                let p = &poses[j.parent.0];
                let rt = mat_vec_f(&p.rot, &o.trans);
                [p.trans[0] + rt[0], p.trans[1] + rt[1], p.trans[2] + rt[2]]
            }
            (Some(t), _) => {
                let mut rel: Vec3<D> = [D::zero(); 3];
                for (i, v) in rel.iter_mut().enumerate() {
                    *v = t[0] * o.rot[i][0] + t[1] * o.rot[i][1] + t[2] * o.rot[i][2] + o.trans[i];
                }
                if ground {
                    rel
                } else {
                    let p = &poses[j.parent.0];
                    let rt = mat_vec(&p.rot, &rel);
                    [p.trans[0] + rt[0], p.trans[1] + rt[1], p.trans[2] + rt[2]]
                }
            }
        };
        let pose = Pose { rot, trans };
        poses[j.child.0] = pose;
    }
}

/// Child pose of a revolute joint about a coordinate axis: R = R_p O.R R_k(±θ)
/// applied as an elementary column rotation (columns i, j = k+1, k+2 mix), 12
/// products instead of the 27 of a general matrix product.
#[inline]
fn revolute_elementary<D: Real>(
    j: &Joint,
    (k, sign): (usize, f64),
    q: &[D],
    poses: &mut [Pose<D>],
    ground: bool,
) {
    let o = &j.origin;
    let o_ident = j.shape.origin_identity;
    let (s, c) = q[j.coords[0].0].sin_cos();
    let s = if sign < 0.0 { -s } else { s };
    let mut rot: Mat3<D> = if ground {
        o.rot.map(|r| r.map(D::cst))
    } else if o_ident {
        poses[j.parent.0].rot
    } else {
        mat_mul_f(&poses[j.parent.0].rot, &o.rot)
    };
    let (ci, cj) = ((k + 1) % 3, (k + 2) % 3);
    for row in rot.iter_mut() {
        let (a, b) = (row[ci], row[cj]);
        row[ci] = a * c + b * s;
        row[cj] = b * c - a * s;
    }
    let trans = if ground {
        o.trans.map(D::cst)
    } else {
        let p = &poses[j.parent.0];
        let rt = mat_vec_f(&p.rot, &o.trans);
        [p.trans[0] + rt[0], p.trans[1] + rt[1], p.trans[2] + rt[2]]
    };
    poses[j.child.0] = Pose { rot, trans };
}

/// Convenience: f64 body poses (allocates; not for hot loops).
pub fn body_poses_f64(model: &Model, q: &[f64]) -> Vec<Pose<f64>> {
    let mut poses = vec![Pose::identity(); model.bodies.len()];
    body_poses(model, q, &mut poses);
    poses
}

/// What the rows read of the bodies: world points and rotated directions in the
/// scalar `D`. The rows ([`constraints`], [`outputs`], [`stacked_rows`]) are written
/// once against it. A slice of body poses is the plain form (any scalar, poses
/// computed through the tree); [`crate::model::columns::ColumnJets`] and
/// [`crate::model::columns::MotionDual2`] give the same numbers directly from the
/// joint motion columns and body motions, for only the points the rows read.
pub trait BodyGeometry<D> {
    /// World position of the body-fixed point `local` of body `body`.
    fn point(&self, body: usize, local: &Vec3<f64>) -> Vec3<D>;
    /// R_body v: the body-fixed direction `v` in world coordinates.
    fn rotate(&self, body: usize, v: &Vec3<f64>) -> Vec3<D>;
}

impl<D: Real> BodyGeometry<D> for [Pose<D>] {
    #[inline]
    fn point(&self, body: usize, local: &Vec3<f64>) -> Vec3<D> {
        self[body].point(local)
    }
    #[inline]
    fn rotate(&self, body: usize, v: &Vec3<f64>) -> Vec3<D> {
        mat_vec_f(&self[body].rot, v)
    }
}

impl<D: Real> BodyGeometry<D> for Vec<Pose<D>> {
    #[inline]
    fn point(&self, body: usize, local: &Vec3<f64>) -> Vec3<D> {
        self[..].point(body, local)
    }
    #[inline]
    fn rotate(&self, body: usize, v: &Vec3<f64>) -> Vec3<D> {
        self[..].rotate(body, v)
    }
}

/// World position of a named point.
#[inline]
pub fn point_position<D: Real, G: BodyGeometry<D> + ?Sized>(
    model: &Model,
    poses: &G,
    p: PointId,
) -> Vec3<D> {
    let pt = &model.points[p.0];
    poses.point(pt.body.0, &pt.local)
}

/// Φ(q), Eq. (4.1) / (3.2): writes `model.nc()` values.
pub fn constraints<D: Real, G: BodyGeometry<D> + ?Sized>(
    model: &Model,
    q: &[D],
    poses: &G,
    out: &mut [D],
) {
    let half = 0.5;
    for blk in &model.constraints {
        let r = blk.row;
        match &blk.constraint {
            Constraint::ActuatorLength { actuator } => {
                let a = &model.actuators[*actuator];
                let d = sub(
                    &point_position(model, poses, a.from),
                    &point_position(model, poses, a.to),
                );
                let l = q[a.coord.0];
                out[r] = (dot(&d, &d) - l * l) * half;
            }
            Constraint::Distance { a, b, length } => {
                let d = sub(
                    &point_position(model, poses, *a),
                    &point_position(model, poses, *b),
                );
                out[r] = (dot(&d, &d) - length * length) * half;
            }
            Constraint::Coincident { a, b, components } => {
                let d = sub(
                    &point_position(model, poses, *a),
                    &point_position(model, poses, *b),
                );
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
            Constraint::Mimic {
                follower,
                leader,
                ratio,
                offset,
            } => {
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
pub fn outputs<D: Real, G: BodyGeometry<D> + ?Sized>(
    model: &Model,
    q: &[D],
    poses: &G,
    out: &mut [D],
) {
    for (o, out_def) in out.iter_mut().zip(&model.outputs) {
        *o = match &out_def.kind {
            OutputKind::PointComponent { point, axis } => {
                point_position(model, poses, *point)[*axis]
            }
            OutputKind::Coordinate(c) => q[c.0],
            OutputKind::Rotation {
                body,
                axis,
                reference,
            } => {
                let ru = poses.rotate(body.0, reference);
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
    stacked_rows(model, q, &*poses, out);
}

/// `out = [Φ(q); r(q); s(q)]` from body poses already in `poses` (only those of the
/// bodies the rows name and their ancestors are read).
pub fn stacked_rows<D: Real, G: BodyGeometry<D> + ?Sized>(
    model: &Model,
    q: &[D],
    poses: &G,
    out: &mut [D],
) {
    leading_rows(model, q, poses, out, true);
}

/// [`stacked_rows`] if `all`, else Φ(q) alone into the first `model.nc()` entries
/// of `out` (for a caller that reads nothing of r and s).
pub fn leading_rows<D: Real, G: BodyGeometry<D> + ?Sized>(
    model: &Model,
    q: &[D],
    poses: &G,
    out: &mut [D],
    all: bool,
) {
    let (nc, n) = (model.nc(), model.ny());
    let (phi, rest) = out.split_at_mut(nc);
    constraints(model, q, poses, phi);
    if all {
        let (r, s) = rest.split_at_mut(n);
        inputs(model, q, r);
        outputs(model, q, poses, s);
    }
}

/// World centre of mass of body `b`.
#[inline]
pub fn com_position<D: Real>(model: &Model, poses: &[Pose<D>], b: usize) -> Vec3<D> {
    poses[b].point(&model.bodies[b].com)
}
