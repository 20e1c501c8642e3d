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
use crate::math::spatial::{Inertia, Motion};
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// M(q) by the CRBA and Q^A(q) from the composite inertias. `composite` is scratch
/// of one entry per body; `tree` is up to date at q. Writes every entry of `m` and
/// `qa`.
pub fn composite_rigid_body(
    model: &Model,
    tree: &SpatialTree,
    composite: &mut [Inertia],
    m: &mut DMatrix<f64>,
    qa: &mut DVector<f64>,
) {
    m.fill(0.0);
    qa.fill(0.0);
    composite.copy_from_slice(&tree.inertia);
    let gravity = Motion::translation(model.gravity);
    for j in model.joints.iter().rev() {
        let b = j.child.0;
        let ic = composite[b];
        for &cj in &j.coords {
            let f = ic.apply(&tree.columns[cj.0]);
            qa[cj.0] = tree.columns[cj.0].dot_force(&ic.apply(&gravity));
            for &ci in &j.coords {
                m[(ci.0, cj.0)] = tree.columns[ci.0].dot_force(&f);
            }
            let mut body = j.parent.0;
            while let Some(pj) = model.bodies[body].parent_joint {
                let pj = &model.joints[pj.0];
                for &ci in &pj.coords {
                    let v = tree.columns[ci.0].dot_force(&f);
                    m[(ci.0, cj.0)] = v;
                    m[(cj.0, ci.0)] = v;
                }
                body = pj.parent.0;
            }
        }
        let p = j.parent.0;
        if p != 0 {
            composite[p].accumulate(&ic);
        }
    }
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
    qa.fill(0.0);
    composite.copy_from_slice(&tree.inertia);
    let gravity = Motion::translation(model.gravity);
    for j in model.joints.iter().rev() {
        let b = j.child.0;
        let ic = composite[b];
        if !j.coords.is_empty() {
            let w = ic.apply(&gravity);
            for &c in &j.coords {
                qa[c.0] = tree.columns[c.0].dot_force(&w);
            }
        }
        let p = j.parent.0;
        if p != 0 {
            composite[p].accumulate(&ic);
        }
    }
}
