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

use crate::math::jet::Jet;
use crate::math::spatial::Motion;
use crate::math::{cross, mat_mul, mat_vec, Mat3, Pose, Vec3};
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
    if j.origin.rot == Pose::<f64>::IDENTITY.rot {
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
    vel[0] = Motion::ZERO;
    acc[0] = Motion::ZERO;
    for j in &model.joints {
        let (p, c) = (j.parent.0, j.child.0);
        let mut sa = Motion::ZERO;
        for coord in &j.coords {
            sa = sa.add_scaled(&cols[coord.0], a[coord.0]);
        }
        vel[c] = vel[p] + sa;
        acc[c] = acc[p] + vel[p].cross_motion(&sa);
    }
}

/// The jet pose of a body from its f64 `pose`, written into `out`: direction i of
/// the jet is the derivative along coordinate `start + i`, nonzero for the
/// coordinates in `coords` (the body's ancestor coordinates, sorted) that lie in
/// `start..end` (`end - start ≤ N`).
pub fn jet_pose<const N: usize>(
    pose: &Pose<f64>,
    coords: &[usize],
    (start, end): (usize, usize),
    cols: &[Motion],
    out: &mut Pose<Jet<N>>,
) {
    for r in 0..3 {
        for c in 0..3 {
            out.rot[r][c] = Jet::constant(pose.rot[r][c]);
        }
        out.trans[r] = Jet::constant(pose.trans[r]);
    }
    let lo = coords.partition_point(|&c| c < start);
    for &j in coords[lo..].iter().take_while(|&&c| c < end) {
        let i = j - start;
        let s = &cols[j];
        for c in 0..3 {
            let col = [pose.rot[0][c], pose.rot[1][c], pose.rot[2][c]];
            let d = cross(&s.w, &col);
            for r in 0..3 {
                out.rot[r][c].eps[i] = d[r];
            }
        }
        let d = s.point_velocity(&pose.trans);
        for r in 0..3 {
            out.trans[r].eps[i] = d[r];
        }
    }
}

/// The second-order dual pose of a body along q(t) = q + t a from its f64 `pose`,
/// spatial velocity `vel` and acceleration at q̈ = 0 `acc` (module docs), written
/// into `out`.
pub fn dual2_pose(pose: &Pose<f64>, vel: &Motion, acc: &Motion, out: &mut Pose<Dual2_64>) {
    let (w, al) = (&vel.w, &acc.w);
    for c in 0..3 {
        let col = [pose.rot[0][c], pose.rot[1][c], pose.rot[2][c]];
        let d1 = cross(w, &col);
        let wd1 = cross(w, &d1);
        let ad = cross(al, &col);
        for r in 0..3 {
            out.rot[r][c] = Dual2_64::new(pose.rot[r][c], d1[r], ad[r] + wd1[r]);
        }
    }
    let o = &pose.trans;
    let o1 = vel.point_velocity(o);
    let wo1 = cross(w, &o1);
    let o2 = acc.point_velocity(o);
    for r in 0..3 {
        out.trans[r] = Dual2_64::new(o[r], o1[r], o2[r] + wo1[r]);
    }
}
