//! Derivatives of the body poses from the joint motion columns, without dual
//! numbers through the tree (used by the evaluation passes of [`crate::Data`]).
//!
//! Every spatial vector is in ground coordinates ([`crate::math::spatial`],
//! Featherstone 2008 §2.8). The column of coordinate j is S_j = (ω_j, v_Oj):
//! revolute about a, with joint frame A = R_parent O.R and centre p: (A a, p × A a);
//! prismatic along a: (0, A a) (Featherstone 2008, §4.4). A body b whose ancestor
//! joints include coordinate j moves rigidly with the joint, so
//!
//! ```text
//! ∂R_b/∂q_j = [ω_j]× R_b,   ∂o_b/∂q_j = v_Oj + ω_j × o_b        (0 if j is not an ancestor)
//! ```
//!
//! and along the path q(t) = q + t a, with (ω, v_O) the body's spatial velocity
//! Σ S_j a_j and (α, a_O) its spatial acceleration at q̈ = 0 (the RNEA forward sweep
//! a_b = a_parent + v_parent ×ₘ S a, Featherstone 2008 Table 5.1, S̊ = v ×ₘ S):
//!
//! ```text
//! Ṙ = [ω]× R,   R̈ = ([α]× + [ω]×[ω]×) R,   ȯ = v_O + ω × o,   ö = a_O + α × o + ω × ȯ
//! ```
//!
//! Spherical joints (Euler parameters) are excluded: the maps differentiate R(e)
//! along the straight path e + t ė, which leaves the sphere, so their derivative is
//! not a rigid motion; [`crate::model::sparsity::Sparsity`] marks the passes that
//! touch them and [`crate::Data`] evaluates those with jets through the tree.

use crate::kinematics::maps::BodyGeometry;
use crate::math::jet::Jet;
use crate::math::planar::in_plane;
use crate::math::spatial::{add3, Motion};
use crate::math::{mat_mul, mat_vec, Mat3, Pose, Vec3};
use crate::model::{Joint, JointKind, Model};
use num_dual::Dual2_64;

/// Per coordinate, the column S_j of its joint at the f64 `poses` (revolute and
/// prismatic joints; the entries of spherical-joint coordinates and of coordinates
/// that are not joint coordinates are left untouched). `cols.len()` is `model.nq()`.
pub fn joint_columns(model: &Model, poses: &[Pose<f64>], cols: &mut [Motion]) {
    for j in &model.joints {
        let a = joint_frame_rotation(&poses[j.parent.0].rot, j);
        if let Some(s) = single_column(&j.kind, &a, &poses[j.child.0].trans) {
            cols[j.coords[0].0] = s;
        }
    }
}

/// The ground-frame rotation of joint `j`'s frame, A = R_parent O.R, from its
/// parent body's rotation (URDF joint origins are mostly pure translations: A is
/// then R_parent, without the product).
pub fn joint_frame_rotation(parent: &Mat3<f64>, j: &Joint) -> Mat3<f64> {
    if j.shape.origin_identity {
        *parent
    } else {
        mat_mul(parent, &j.origin.rot)
    }
}

/// The column of a one-coordinate joint with joint frame rotation `a` (ground
/// coordinates, A = R_parent O.R) and centre `centre`: revolute about axis a:
/// (A a, p × A a); prismatic along a: (0, A a). `None` for fixed and spherical joints.
pub fn single_column(kind: &JointKind, a: &Mat3<f64>, centre: &Vec3<f64>) -> Option<Motion> {
    match kind {
        JointKind::Revolute { axis } => Some(Motion::rotation_about(mat_vec(a, axis), centre)),
        JointKind::Prismatic { axis } => Some(Motion::translation(mat_vec(a, axis))),
        JointKind::Fixed | JointKind::Spherical => None,
    }
}

/// Body spatial velocities v_b = v_parent + Σ S_j a_j and accelerations at q̈ = 0,
/// a_b = a_parent + v_parent ×ₘ Σ S_j a_j, outward over the joints (topological
/// order). `vel` and `acc` have one entry per body; the ground's are zero.
pub fn velocities_and_bias(
    model: &Model,
    cols: &[Motion],
    a: &[f64],
    vel: &mut [Motion],
    acc: &mut [Motion],
) {
    in_plane!(model.plane, P => velocities_and_bias_in::<P>(model, cols, a, vel, acc))
}

/// [`velocities_and_bias`] in the general or a planar form of the spatial
/// algebra ([`crate::math::planar`]; exact for planar motions).
fn velocities_and_bias_in<const PLANE: usize>(
    model: &Model,
    cols: &[Motion],
    a: &[f64],
    vel: &mut [Motion],
    acc: &mut [Motion],
) {
    vel[0] = Motion::ZERO;
    acc[0] = Motion::ZERO;
    for j in &model.joints {
        let (p, c) = (j.parent.0, j.child.0);
        let mut sa = Motion::ZERO;
        for coord in &j.coords {
            sa = sa.add_scaled_in::<PLANE>(&cols[coord.0], a[coord.0]);
        }
        vel[c] = vel[p].plus_in::<PLANE>(&sa);
        acc[c] = acc[p].plus_in::<PLANE>(&vel[p].cross_motion_in::<PLANE>(&sa));
    }
}

/// The jets of the points and directions the rows read, for one column chunk,
/// straight from the joint motion columns (no jet poses): a body-fixed point at p
/// has ∂p/∂q_j = v_Oj + ω_j × p and a body-fixed direction u has ∂u/∂q_j = ω_j × u,
/// for the body's ancestor coordinates j in the chunk (module docs). Direction
/// i of a jet is coordinate `start + i`; the others of the body are not in the chunk.
#[derive(Debug, Clone, Copy)]
pub struct ColumnJets<'a> {
    /// f64 body poses at q.
    pub poses: &'a [Pose<f64>],
    /// Joint motion columns at q, one per coordinate.
    pub cols: &'a [Motion],
    /// Per body, its ancestor coordinates, sorted.
    pub body_coords: &'a [Vec<usize>],
    /// The chunk's coordinates `start..end` (at most N of them).
    pub chunk: (usize, usize),
    /// The plane the model moves in ([`Model::plane`]): the derivatives along the
    /// columns in its planar forms ([`crate::math::planar`], the same numbers).
    pub plane: Option<usize>,
}

impl ColumnJets<'_> {
    /// The jet of the world vector `x` of body `body` whose derivative along
    /// column S_j is `d(S_j, x)`.
    #[inline]
    fn jet<const N: usize>(
        &self,
        body: usize,
        x: Vec3<f64>,
        d: impl Fn(&Motion, &Vec3<f64>) -> Vec3<f64>,
    ) -> Vec3<Jet<N>> {
        let mut out = x.map(Jet::constant);
        let (start, end) = self.chunk;
        let coords = &self.body_coords[body];
        let lo = coords.partition_point(|&c| c < start);
        for &j in coords[lo..].iter().take_while(|&&c| c < end) {
            let dx = d(&self.cols[j], &x);
            for r in 0..3 {
                out[r].eps[j - start] = dx[r];
            }
        }
        out
    }
}

impl<const N: usize> BodyGeometry<Jet<N>> for ColumnJets<'_> {
    #[inline]
    fn point(&self, body: usize, local: &Vec3<f64>) -> Vec3<Jet<N>> {
        let p = self.poses[body].point(local);
        in_plane!(self.plane, P => self.jet(body, p, |s, p| s.point_velocity_in::<P>(p)))
    }
    #[inline]
    fn rotate(&self, body: usize, v: &Vec3<f64>) -> Vec3<Jet<N>> {
        let u = mat_vec(&self.poses[body].rot, v);
        in_plane!(self.plane, P => self.jet(body, u, |s, u| s.turn_in::<P>(u)))
    }
}

/// The second-order duals of the points and directions the rows read along
/// q(t) = q + t a, straight from the body motions (no dual poses): with (ω, v_O)
/// the body's spatial velocity and (α, a_O) its acceleration at q̈ = 0, a
/// body-fixed point p has ṗ = v_O + ω × p and p̈ = a_O + α × p + ω × ṗ, a
/// body-fixed direction u has u̇ = ω × u and ü = α × u + ω × u̇ (module docs).
#[derive(Debug, Clone, Copy)]
pub struct MotionDual2<'a> {
    /// f64 body poses at q.
    pub poses: &'a [Pose<f64>],
    /// Body spatial velocities along a.
    pub vel: &'a [Motion],
    /// Body spatial accelerations at q̈ = 0 along a.
    pub acc: &'a [Motion],
    /// The plane the model moves in ([`Model::plane`]): the point and direction rates
    /// in its planar forms ([`crate::math::planar`], the same numbers).
    pub plane: Option<usize>,
}

/// (x, ẋ, ẍ) as second-order duals.
#[inline]
fn dual2_vec(x: &Vec3<f64>, xd: &Vec3<f64>, xdd: &Vec3<f64>) -> Vec3<Dual2_64> {
    std::array::from_fn(|r| Dual2_64::new(x[r], xd[r], xdd[r]))
}

impl MotionDual2<'_> {
    /// (p, ṗ, p̈) of the body-fixed point `local`, in the general or a planar form.
    #[inline(always)]
    fn point_in<const PLANE: usize>(&self, body: usize, local: &Vec3<f64>) -> Vec3<Dual2_64> {
        let (v, a) = (&self.vel[body], &self.acc[body]);
        let p = self.poses[body].point(local);
        let pd = v.point_velocity_in::<PLANE>(&p);
        let pdd = add3(&a.point_velocity_in::<PLANE>(&p), &v.turn_in::<PLANE>(&pd));
        dual2_vec(&p, &pd, &pdd)
    }

    /// (u, u̇, ü) of the body-fixed direction `x`, in the general or a planar form.
    #[inline(always)]
    fn rotate_in<const PLANE: usize>(&self, body: usize, x: &Vec3<f64>) -> Vec3<Dual2_64> {
        let (v, a) = (&self.vel[body], &self.acc[body]);
        let u = mat_vec(&self.poses[body].rot, x);
        let ud = v.turn_in::<PLANE>(&u);
        let udd = add3(&a.turn_in::<PLANE>(&u), &v.turn_in::<PLANE>(&ud));
        dual2_vec(&u, &ud, &udd)
    }
}

impl BodyGeometry<Dual2_64> for MotionDual2<'_> {
    #[inline]
    fn point(&self, body: usize, local: &Vec3<f64>) -> Vec3<Dual2_64> {
        in_plane!(self.plane, P => self.point_in::<P>(body, local))
    }
    #[inline]
    fn rotate(&self, body: usize, x: &Vec3<f64>) -> Vec3<Dual2_64> {
        in_plane!(self.plane, P => self.rotate_in::<P>(body, x))
    }
}
