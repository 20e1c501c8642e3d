//! The spanning tree in spatial form: per coordinate its joint motion column S_i,
//! per body its spatial inertia and velocity, all in ground coordinates
//! ([`crate::math::spatial`]). This is the forward kinematics pass shared by the
//! CRBA ([`super::crba`]) and the RNEA ([`super::rnea`]) (Featherstone 2008, §4.4
//! and §5.3: joint models and the outward velocity recursion).
//!
//! Joint motion columns (joint frame A = R_parent · O.R, p the joint centre):
//! revolute about a: (A a, p × A a); prismatic along a: (0, A a); spherical in Euler
//! parameters e: for each of the four coordinates (A g_i, p × A g_i) with g_i the
//! columns of 2 E(e) ([`euler_columns`]; ω = 2 E(e) ė in the joint frame, the
//! body-frame 2 G(e) ė rotated by R(e)). Only the revolute, prismatic and spherical
//! joints of the format exist, and none has a velocity-product term of its own
//! (S̊ q̇ = 0), so the RNEA needs no per-joint bias.
//! Coordinates that are not joint coordinates (actuator lengths) get no column.

use crate::kinematics::maps::body_poses;
use crate::math::planar::{in_plane, rotate_symmetric_in};
use crate::math::spatial::{Inertia, Motion};
use crate::math::{mat_vec, Pose, Vec3};
use crate::model::columns::{joint_frame_rotation, single_column};
use crate::model::{Joint, JointKind, Model};

/// Preallocated spatial quantities of the tree at (q, q̇).
#[derive(Debug, Clone)]
pub struct SpatialTree {
    /// Body poses (world), from the same pose map every kinematic pass uses.
    pub poses: Vec<Pose<f64>>,
    /// Joint motion column per coordinate (zero for actuator lengths).
    pub columns: Vec<Motion>,
    /// Spatial inertia per body (zero for the ground).
    pub inertia: Vec<Inertia>,
    /// Spatial velocity per body.
    pub velocity: Vec<Motion>,
    /// Parent body of every body (ground: 0).
    pub parent: Vec<usize>,
    /// Per joint coordinate j, the coordinates whose M entry with j the CRBA writes
    /// (those of j's joint, then of every ancestor joint), flat: the entries of j are
    /// `ancestors[ancestor_start[j]..ancestor_start[j + 1]]`.
    pub(crate) ancestors: Vec<usize>,
    /// Offsets into [`SpatialTree::ancestors`], one per coordinate and one more.
    pub(crate) ancestor_start: Vec<usize>,
}

impl SpatialTree {
    /// Allocate for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.bodies.len();
        let mut parent = vec![0; nb];
        for j in &model.joints {
            parent[j.child.0] = j.parent.0;
        }
        let k = model.nq();
        let (mut ancestors, mut ancestor_start) = (Vec::new(), vec![0; k + 1]);
        let mut chain = vec![Vec::new(); k];
        for j in &model.joints {
            let own: Vec<usize> = j.coords.iter().map(|c| c.0).collect();
            let mut up = Vec::new();
            let mut body = j.parent.0;
            while let Some(pj) = model.bodies[body].parent_joint {
                let pj = &model.joints[pj.0];
                up.extend(pj.coords.iter().map(|c| c.0));
                body = pj.parent.0;
            }
            for &cj in &own {
                chain[cj] = own.iter().chain(&up).copied().collect();
            }
        }
        for (c, list) in chain.iter().enumerate() {
            ancestors.extend_from_slice(list);
            ancestor_start[c + 1] = ancestors.len();
        }
        SpatialTree {
            poses: vec![Pose::identity(); nb],
            columns: vec![Motion::ZERO; k],
            inertia: vec![Inertia::ZERO; nb],
            velocity: vec![Motion::ZERO; nb],
            parent,
            ancestors,
            ancestor_start,
        }
    }

    /// The coordinates whose M entry with joint coordinate `j` the CRBA writes (its
    /// joint's, then every ancestor joint's); empty for an actuator length.
    #[inline]
    pub(crate) fn ancestors_of(&self, j: usize) -> &[usize] {
        &self.ancestors[self.ancestor_start[j]..self.ancestor_start[j + 1]]
    }

    /// Poses, joint columns, body inertias and velocities at (q, q̇).
    pub fn update(&mut self, model: &Model, q: &[f64], qdot: &[f64]) {
        body_poses(model, q, &mut self.poses);
        self.update_from(model, q, qdot, None, None);
    }

    /// As [`SpatialTree::update`], with the poses already in `self.poses` and, when
    /// given, the revolute and prismatic joint columns `cols` at the same q (the
    /// spherical ones are computed here) and the body velocities `vel` at (q, q̇)
    /// (from [`crate::model::columns`], as [`crate::Data`] computes them).
    pub(crate) fn update_from(
        &mut self,
        model: &Model,
        q: &[f64],
        qdot: &[f64],
        cols: Option<&[Motion]>,
        vel: Option<&[Motion]>,
    ) {
        if let Some(cols) = cols {
            self.columns.copy_from_slice(cols);
        }
        match vel {
            Some(vel) => {
                self.velocity.copy_from_slice(vel);
                self.spherical_columns(model, q);
            }
            None => in_plane!(model.plane, P => {
                self.columns_and_velocities::<P>(model, q, qdot, cols.is_none())
            }),
        }
        in_plane!(model.plane, P => self.body_inertias::<P>(model));
    }

    /// The body inertias in ground coordinates from the poses; in a plane, every
    /// body rotation is about its normal ([`rotate_symmetric_in`]).
    fn body_inertias<const PLANE: usize>(&mut self, model: &Model) {
        for (b, body) in model.bodies.iter().enumerate().skip(1) {
            let pose = &self.poses[b];
            let ic = rotate_symmetric_in::<PLANE>(&pose.rot, &body.inertia);
            self.inertia[b] = Inertia::from_body(body.mass, &pose.point(&body.com), &ic);
        }
    }

    /// The spherical joint columns at q (the others are in place), for a model
    /// whose velocities come from elsewhere.
    fn spherical_columns(&mut self, model: &Model, q: &[f64]) {
        for j in &model.joints {
            if j.kind == JointKind::Spherical {
                self.spherical(j, q);
            }
        }
    }

    /// The columns of the spherical joint `j` at q.
    fn spherical(&mut self, j: &Joint, q: &[f64]) {
        let a = joint_frame_rotation(&self.poses[j.parent.0].rot, j);
        let centre = self.poses[j.child.0].trans;
        let idx = [j.coords[0].0, j.coords[1].0, j.coords[2].0, j.coords[3].0];
        let e = idx.map(|i| q[i]);
        for (col, &c) in euler_columns(&e).iter().zip(&idx) {
            self.columns[c] = Motion::rotation_about(mat_vec(&a, col), &centre);
        }
    }

    /// The body velocities outward, and the joint columns (the revolute and
    /// prismatic ones only if `single`, the spherical ones always).
    /// In the general or a planar form ([`crate::math::planar`]).
    fn columns_and_velocities<const PLANE: usize>(
        &mut self,
        model: &Model,
        q: &[f64],
        qdot: &[f64],
        single: bool,
    ) {
        for j in &model.joints {
            let (p, b) = (j.parent.0, j.child.0);
            let mut v = self.velocity[p];
            match j.kind {
                JointKind::Revolute { .. } | JointKind::Prismatic { .. } => {
                    let c = j.coords[0].0;
                    if single {
                        let a = joint_frame_rotation(&self.poses[p].rot, j);
                        if let Some(s) = single_column(&j.kind, &a, &self.poses[b].trans) {
                            self.columns[c] = s;
                        }
                    }
                    v = v.add_scaled_in::<PLANE>(&self.columns[c], qdot[c]);
                }
                JointKind::Fixed => {}
                JointKind::Spherical => {
                    self.spherical(j, q);
                    for c in &j.coords {
                        v = v.add_scaled(&self.columns[c.0], qdot[c.0]);
                    }
                }
            }
            self.velocity[b] = v;
        }
    }
}

/// Joint model of a spherical joint in Euler parameters, in the joint frame: the
/// four angular motion columns of ω = 2 E(e) ė, E(e) = `[−ē, e0 I + [ē]×]` (Haug,
/// Computer-Aided Kinematics and Dynamics of Mechanical Systems, 1989, §6.3; the
/// world-side form of G(e)). E(e) e = 0, so the radial direction carries no motion
/// (the normalisation row eᵀ ė = 0 of Φ_q fixes it), and E(ė) ė = 0, so the joint
/// adds no velocity-product acceleration of its own (S̊ q̇ = 0).
pub fn euler_columns(e: &[f64; 4]) -> [Vec3<f64>; 4] {
    let [e0, e1, e2, e3] = *e;
    [
        [-2.0 * e1, -2.0 * e2, -2.0 * e3],
        [2.0 * e0, 2.0 * e3, -2.0 * e2],
        [-2.0 * e3, 2.0 * e0, 2.0 * e1],
        [2.0 * e2, -2.0 * e1, 2.0 * e0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{euler_parameters, mat_mul, transpose};

    /// ω = 2 E(e) ė against vee(Ṙ Rᵀ) of the pose map's rotation by central
    /// differences along a tangent ė on the sphere, and E(e) e = 0.
    #[test]
    fn columns_give_angular_velocity_of_the_pose_map() {
        let n = (0.6f64 * 0.6 + 0.3 * 0.3 + 0.5 * 0.5 + 0.2 * 0.2).sqrt();
        let e = [0.6 / n, -0.3 / n, 0.5 / n, 0.2 / n];
        let mut ed = [0.3, 0.7, -0.4, 0.9];
        let d: f64 = (0..4).map(|i| e[i] * ed[i]).sum();
        for i in 0..4 {
            ed[i] -= d * e[i];
        }
        let g = euler_columns(&e);
        let h = 1e-6;
        let rp = euler_parameters(&std::array::from_fn(|i| e[i] + h * ed[i]));
        let rm = euler_parameters(&std::array::from_fn(|i| e[i] - h * ed[i]));
        let r = euler_parameters(&e);
        let mut rdot = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                rdot[i][j] = (rp[i][j] - rm[i][j]) / (2.0 * h);
            }
        }
        let w = mat_mul(&rdot, &transpose(&r));
        let want = [w[2][1], w[0][2], w[1][0]];
        for a in 0..3 {
            let got: f64 = (0..4).map(|i| g[i][a] * ed[i]).sum();
            assert!((got - want[a]).abs() < 1e-8, "{a}: {got} vs {want:?}");
            let radial: f64 = (0..4).map(|i| g[i][a] * e[i]).sum();
            assert!(radial.abs() < 1e-15);
            // skew: Ṙ Rᵀ is antisymmetric on the tangent space
            assert!((w[a][a]).abs() < 1e-8);
        }
        assert!(want.iter().map(|x| x.abs()).sum::<f64>() > 0.5);
    }
}
