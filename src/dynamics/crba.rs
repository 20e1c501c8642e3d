//! The mass matrix by the composite-rigid-body algorithm and the gravity force
//! from the composite inertias (Featherstone, Rigid Body Dynamics Algorithms, 2008,
//! §6.2, Table 6.2, in ground coordinates so no transforms appear).
//!
//! With Iᶜ_b the inertia of the subtree rooted at body b, M_ij = S_iᵀ Iᶜ_b S_j for a
//! column j of b's joint and a column i of that joint or of any ancestor joint; all
//! other entries are zero (coordinates on different branches, actuator lengths).
//! Gravity is a uniform acceleration, so the generalized gravity force of column i is
//! Q^A_i = S_iᵀ Iᶜ_b (0, g) (the subtree's weight as a wrench about the origin).

use super::tree::SpatialTree;
use crate::math::planar::in_plane;
#[cfg(doc)]
use crate::math::planar::SPATIAL;
use crate::math::spatial::Inertia;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// M(q) by the CRBA and Q^A(q) from the composite inertias. `composite` is scratch
/// of one entry per body; `tree` is up to date at q. Writes every entry of `m` and
/// `qa`.
///
/// Column j of M is written over the coordinate list of j's joint and its
/// ancestors (precomputed by [`SpatialTree::new`]), each ancestor entry M_ij together
/// with its mirror M_ji (measured faster than a separate symmetrisation pass, and M
/// is zeroed as one slice: together 1.5× faster on a 64-link chain).
pub fn composite_rigid_body(
    model: &Model,
    tree: &SpatialTree,
    composite: &mut [Inertia],
    m: &mut DMatrix<f64>,
    qa: &mut DVector<f64>,
) {
    in_plane!(model.plane, P => crba_in::<P>(model, tree, composite, m, qa))
}

/// [`composite_rigid_body`] in the general (`PLANE` = [`SPATIAL`]) or a planar form
/// of the spatial algebra ([`crate::math::planar`]).
fn crba_in<const PLANE: usize>(
    model: &Model,
    tree: &SpatialTree,
    composite: &mut [Inertia],
    m: &mut DMatrix<f64>,
    qa: &mut DVector<f64>,
) {
    let k = m.nrows();
    let ms = m.as_mut_slice();
    ms.fill(0.0);
    qa.as_mut_slice().fill(0.0);
    composite.copy_from_slice(&tree.inertia);
    let cols = &tree.columns[..k];
    for j in model.joints.iter().rev() {
        let b = j.child.0;
        let ic = &composite[b];
        let weight = ic.weight_in::<PLANE>(&model.gravity);
        for &cj in &j.coords {
            let cj = cj.0;
            let f = ic.apply_in::<PLANE>(&cols[cj]);
            qa[cj] = cols[cj].dot_force_in::<PLANE>(&weight);
            let (own, up) = tree.ancestors_of(cj).split_at(j.coords.len());
            let column = &mut ms[cj * k..(cj + 1) * k];
            for &ci in own {
                column[ci] = cols[ci].dot_force_in::<PLANE>(&f);
            }
            for &ci in up {
                let v = cols[ci].dot_force_in::<PLANE>(&f);
                ms[cj * k + ci] = v;
                ms[ci * k + cj] = v;
            }
        }
        let p = j.parent.0;
        if p != 0 {
            accumulate_into_parent::<PLANE>(composite, b, p);
        }
    }
}

/// Iᶜ_parent += Iᶜ_child in place (no copy of the child's inertia).
#[inline]
fn accumulate_into_parent<const PLANE: usize>(
    composite: &mut [Inertia],
    child: usize,
    parent: usize,
) {
    let (child, parent) = if child > parent {
        let (lo, hi) = composite.split_at_mut(child);
        (&hi[0], &mut lo[parent])
    } else {
        let (lo, hi) = composite.split_at_mut(parent);
        (&lo[child], &mut hi[0])
    };
    parent.accumulate_in::<PLANE>(child);
}

/// Q^A(q) alone, from the composite inertias in O(N) (no M fill): Q^A_i =
/// S_iᵀ Iᶜ_b (0, g) for the columns i of b's joint, as [`composite_rigid_body`]
/// computes it. `composite` is scratch of one entry per body; writes every entry
/// of `qa`.
pub fn gravity_force(
    model: &Model,
    tree: &SpatialTree,
    composite: &mut [Inertia],
    qa: &mut DVector<f64>,
) {
    in_plane!(model.plane, P => gravity_force_in::<P>(model, tree, composite, qa))
}

/// [`gravity_force`] in the general or a planar form.
fn gravity_force_in<const PLANE: usize>(
    model: &Model,
    tree: &SpatialTree,
    composite: &mut [Inertia],
    qa: &mut DVector<f64>,
) {
    qa.as_mut_slice().fill(0.0);
    composite.copy_from_slice(&tree.inertia);
    for j in model.joints.iter().rev() {
        let b = j.child.0;
        let ic = &composite[b];
        if !j.coords.is_empty() {
            let w = ic.weight_in::<PLANE>(&model.gravity);
            for &c in &j.coords {
                qa[c.0] = tree.columns[c.0].dot_force_in::<PLANE>(&w);
            }
        }
        let p = j.parent.0;
        if p != 0 {
            accumulate_into_parent::<PLANE>(composite, b, p);
        }
    }
}
