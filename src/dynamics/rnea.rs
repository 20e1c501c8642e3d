//! The velocity-product force S(q, q̇) by the recursive Newton–Euler algorithm
//! (Featherstone, Rigid Body Dynamics Algorithms, 2008, §5.3, Table 5.1, in ground
//! coordinates), with q̈ = 0 and no gravity: the joint forces it returns are
//! C(q, q̇) q̇, and in the paper's convention M q̈ − S − Q^A = P this is −S.
//!
//! Outward: a_b = a_parent + v_parent ×ₘ (S q̇) (the joint columns are fixed in the
//! parent's joint frame, and no joint of the format has a velocity-product term of
//! its own, [`super::tree`]); f_b = I_b a_b + v_b ×* I_b v_b.
//! Inward: τ_i = S_iᵀ f_b for the columns of b's joint, f_parent += f_b.

use super::tree::SpatialTree;
use crate::math::planar::in_plane;
use crate::math::spatial::{Force, Motion};
use crate::model::Model;
use nalgebra::DVector;

/// S(q, q̇) by the RNEA into `s`; `acc` and `force` are scratch of one entry per
/// body, `tree` is up to date at (q, q̇).
pub fn velocity_product_force(
    model: &Model,
    tree: &SpatialTree,
    qdot: &[f64],
    acc: &mut [Motion],
    force: &mut [Force],
    s: &mut DVector<f64>,
) {
    in_plane!(model.plane, P => rnea_in::<P>(model, tree, qdot, acc, force, s))
}

/// [`velocity_product_force`] in the general or a planar form of the spatial
/// algebra ([`crate::math::planar`]).
fn rnea_in<const PLANE: usize>(
    model: &Model,
    tree: &SpatialTree,
    qdot: &[f64],
    acc: &mut [Motion],
    force: &mut [Force],
    s: &mut DVector<f64>,
) {
    acc[0] = Motion::ZERO;
    for j in &model.joints {
        let (p, b) = (j.parent.0, j.child.0);
        let mut rel = Motion::ZERO;
        for &c in &j.coords {
            rel = rel.add_scaled_in::<PLANE>(&tree.columns[c.0], qdot[c.0]);
        }
        acc[b] = acc[p].plus_in::<PLANE>(&tree.velocity[p].cross_motion_in::<PLANE>(&rel));
    }
    inward_in::<PLANE>(model, tree, acc, force, s);
}

/// The RNEA with the outward acceleration sweep already done: `acc` holds every
/// body's spatial acceleration at q̈ = 0 along q̇ (as
/// [`crate::model::columns::velocities_and_bias`] computes it), `tree` is up to
/// date at (q, q̇); S into `s`, `force` is scratch of one entry per body.
pub fn velocity_product_force_from_bias(
    model: &Model,
    tree: &SpatialTree,
    acc: &[Motion],
    force: &mut [Force],
    s: &mut DVector<f64>,
) {
    in_plane!(model.plane, P => inward_in::<P>(model, tree, acc, force, s))
}

/// The inward sweep of [`velocity_product_force_from_bias`] in the general or a
/// planar form.
fn inward_in<const PLANE: usize>(
    model: &Model,
    tree: &SpatialTree,
    acc: &[Motion],
    force: &mut [Force],
    s: &mut DVector<f64>,
) {
    s.as_mut_slice().fill(0.0);
    force.fill(Force::ZERO);
    // One inward sweep: when body b is reached its children have added their forces
    // into force[b], so b's own I a + v ×* I v completes it there.
    for j in model.joints.iter().rev() {
        let (p, b) = (j.parent.0, j.child.0);
        let v = &tree.velocity[b];
        let i = &tree.inertia[b];
        let f = force[b]
            .plus_in::<PLANE>(&i.apply_in::<PLANE>(&acc[b]))
            .plus_in::<PLANE>(&v.cross_force_in::<PLANE>(&i.apply_in::<PLANE>(v)));
        for &c in &j.coords {
            s[c.0] = -tree.columns[c.0].dot_force_in::<PLANE>(&f);
        }
        if p != 0 {
            force[p] = force[p].plus_in::<PLANE>(&f);
        }
    }
}
