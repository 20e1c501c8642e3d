//! Dynamics terms (§4.2): the mass matrix M(q), the velocity-product force S(q, q̇)
//! and the gravity force Q^A(q), with the sign convention of docs/equations.md:
//! M q̈ − S − Q^A = generalized applied force.
//!
//! Computed on the spanning tree by the recursive algorithms of Featherstone, Rigid
//! Body Dynamics Algorithms (2008): M and Q^A by the composite-rigid-body algorithm
//! ([`crba`], §6.2), S by the recursive Newton–Euler algorithm ([`rnea`], §5.3), in
//! spatial vectors of ground coordinates ([`crate::math::spatial`], [`tree`]).
//! Coordinates that are not joint coordinates (actuator lengths) have zero rows.
//!
//! The earlier assembly from per-body Jacobians,
//!
//! ```text
//! M   = Σ m J_vᵀ J_v + J_ωᵀ I_w J_ω
//! S   = −Σ [m J_vᵀ (J̇_v q̇) + J_ωᵀ (I_w (J̇_ω q̇) + ω × I_w ω)]
//! Q^A = Σ m J_vᵀ g
//! ```
//!
//! with J̇ q̇ from a second-order dual pass, is kept as
//! [`Dynamics::assemble_from_body_jacobians`], the test oracle of the recursive one.

pub mod aba;
pub mod constrained;
pub mod crba;
pub mod forces;
mod partitioned;
pub mod proximity;
pub mod rnea;
mod small_kkt;
pub mod tree;

use crate::math::spatial::{Force, Inertia, Motion};
use crate::math::{cross, Mat3, Vec3};
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};
use tree::SpatialTree;

/// Preallocated dynamics terms at (q, q̇). The kinematic data they are assembled
/// from lives in a [`Data`] owned by the caller (a formulation shares the one its
/// kinematic solver already filled).
#[derive(Debug, Clone)]
pub struct Dynamics {
    /// M(q) (k × k). An evaluation that does not need it
    /// ([`Dynamics::assemble_terms_at`], the articulated-body path of the
    /// formulations) leaves it filled with NaN, never stale:
    /// [`Dynamics::ensure_mass_matrix`] assembles it at the current q on demand.
    pub m: DMatrix<f64>,
    /// S(q, q̇), the velocity-product force (its sign: docs/equations.md §0; not the output
    /// map s(q) of [`Data::s`]).
    pub velocity_product: DVector<f64>,
    /// Q^A(q) (gravity).
    pub qa: DVector<f64>,
    /// q̇ the terms were computed with.
    pub qdot: DVector<f64>,
    /// The spatial tree (joint columns, body inertias and velocities) of the last
    /// evaluation.
    pub tree: SpatialTree,
    composite: Vec<Inertia>,
    acc: Vec<Motion>,
    force: Vec<Force>,
    /// Whether `m` holds M at the q of `tree` (else it is all NaN).
    m_current: bool,
    /// Whether `tree` is at the q and q̇ of the last evaluation (not after
    /// compiled terms, [`crate::codegen`]).
    tree_current: bool,
}

impl Dynamics {
    /// Allocate for `model`.
    pub fn new(model: &Model) -> Self {
        let k = model.nq();
        Dynamics {
            m: DMatrix::zeros(k, k),
            velocity_product: DVector::zeros(k),
            qa: DVector::zeros(k),
            qdot: DVector::zeros(k),
            tree: SpatialTree::new(model),
            composite: vec![Inertia::ZERO; model.bodies.len()],
            acc: vec![Motion::ZERO; model.bodies.len()],
            force: vec![Force::ZERO; model.bodies.len()],
            m_current: true,
            tree_current: false,
        }
    }

    /// Evaluate the kinematics into `data` (Jacobians, then the second-order pass
    /// along q̇) and assemble M, S, Q^A.
    pub fn update(&mut self, model: &Model, data: &mut Data, q: &[f64], qdot: &[f64]) {
        data.update_jacobians(model, q);
        data.update_second_order(model, q, qdot);
        self.assemble(model, data, qdot);
    }

    /// M, Q^A (CRBA) and S (RNEA) at (`d.q`, `qdot`): `d` needs only its
    /// configuration `q` (set by every evaluation pass of [`Data`]). The body poses
    /// and joint columns of `d`'s last derivative pass, and the body velocities and
    /// accelerations of its second-order pass, are reused when they were computed
    /// at the same (q, q̇); otherwise they are computed here.
    pub fn assemble(&mut self, model: &Model, d: &Data, qdot: &[f64]) {
        self.assemble_from(model, d, qdot, true);
    }

    /// S and Q^A as [`Dynamics::assemble`] (reusing `d`), without M: O(N) for the
    /// articulated-body solve ([`aba`]), which needs only the tree. M is left all
    /// NaN (filled once, when it last held a value) until
    /// [`Dynamics::ensure_mass_matrix`] or a full assembly.
    pub fn assemble_terms(&mut self, model: &Model, d: &Data, qdot: &[f64]) {
        self.assemble_from(model, d, qdot, false);
    }

    /// M, Q^A (CRBA) and S (RNEA) at (q, q̇), without any kinematic data.
    pub fn assemble_at(&mut self, model: &Model, q: &[f64], qdot: &[f64]) {
        self.assemble_fresh(model, q, qdot, true);
    }

    /// S and Q^A at (q, q̇) without any kinematic data and without M, as
    /// [`Dynamics::assemble_terms`].
    pub fn assemble_terms_at(&mut self, model: &Model, q: &[f64], qdot: &[f64]) {
        self.assemble_fresh(model, q, qdot, false);
    }

    /// The assembly reusing `d` where it was computed at (q, q̇); M only if `mass`.
    fn assemble_from(&mut self, model: &Model, d: &Data, qdot: &[f64], mass: bool) {
        let q = d.q.as_slice();
        if let Some((m, s, qa)) = d.compiled_dynamics_at(q, qdot) {
            // the generated terms of `d`'s last second-order pass (M with them)
            self.set_externally(qdot);
            self.m.as_mut_slice().copy_from_slice(m.as_slice());
            self.velocity_product
                .as_mut_slice()
                .copy_from_slice(s.as_slice());
            self.qa.as_mut_slice().copy_from_slice(qa.as_slice());
            return;
        }
        self.tree_current = true;
        let Some((poses, cols)) = d.poses_and_columns_at(q) else {
            self.assemble_fresh(model, q, qdot, mass);
            return;
        };
        self.qdot.copy_from_slice(qdot);
        self.tree.poses.copy_from_slice(poses);
        let bias = d.bias_at(q, qdot);
        self.tree
            .update_from(model, q, qdot, Some(cols), bias.map(|(vel, _)| vel));
        self.mass_and_gravity(model, mass);
        match bias {
            Some((_, acc)) => rnea::velocity_product_force_from_bias(
                model,
                &self.tree,
                acc,
                &mut self.force,
                &mut self.velocity_product,
            ),
            None => self.velocity_product_force(model, qdot),
        }
    }

    /// The assembly from the tree recomputed at (q, q̇); M only if `mass`.
    fn assemble_fresh(&mut self, model: &Model, q: &[f64], qdot: &[f64], mass: bool) {
        self.tree_current = true;
        self.qdot.copy_from_slice(qdot);
        self.tree.update(model, q, qdot);
        self.mass_and_gravity(model, mass);
        self.velocity_product_force(model, qdot);
    }

    /// S by the full RNEA (its own outward sweep) from the up-to-date tree.
    fn velocity_product_force(&mut self, model: &Model, qdot: &[f64]) {
        rnea::velocity_product_force(
            model,
            &self.tree,
            qdot,
            &mut self.acc,
            &mut self.force,
            &mut self.velocity_product,
        );
    }

    /// From the up-to-date tree: M and Q^A by the CRBA if `mass`, else Q^A alone
    /// from the composite inertias (O(N)) and M marked absent (all NaN).
    fn mass_and_gravity(&mut self, model: &Model, mass: bool) {
        if mass {
            crba::composite_rigid_body(
                model,
                &self.tree,
                &mut self.composite,
                &mut self.m,
                &mut self.qa,
            );
            self.m_current = true;
            return;
        }
        crba::gravity_force(model, &self.tree, &mut self.composite, &mut self.qa);
        if self.m_current {
            self.m.fill(f64::NAN);
            self.m_current = false;
        }
    }

    /// Before M, S and Q^A evaluated outside (generated code,
    /// [`crate::codegen::evaluate_into`]) are written in at velocity `qdot`: M is
    /// then current, the spatial tree is not (nothing of it is read afterwards: the
    /// formulations solve with M).
    pub(crate) fn set_externally(&mut self, qdot: &[f64]) {
        self.qdot.copy_from_slice(qdot);
        self.m_current = true;
        self.tree_current = false;
    }

    /// Whether [`Dynamics::tree`] belongs to the last evaluation (false after
    /// compiled terms, which give M, S and Q^A without it).
    pub fn tree_is_current(&self) -> bool {
        self.tree_current
    }

    /// Whether [`Dynamics::m`] holds M at the last evaluated q (false after
    /// [`Dynamics::assemble_terms`] or [`Dynamics::assemble_terms_at`] until
    /// [`Dynamics::ensure_mass_matrix`]).
    pub fn has_mass_matrix(&self) -> bool {
        self.m_current
    }

    /// Assemble M (CRBA) at the q of the last evaluation if it is not there yet,
    /// from the spatial tree of that evaluation (Q^A is recomputed with it, the
    /// same values).
    pub fn ensure_mass_matrix(&mut self, model: &Model) {
        if !self.m_current {
            self.mass_and_gravity(model, true);
        }
    }

    /// The former assembly from per-body Jacobians, kept as the test oracle of
    /// [`Dynamics::assemble`]: `d` must have its Jacobians and second-order pass
    /// (along `qdot`) up to date.
    #[doc(hidden)]
    pub fn assemble_from_body_jacobians(&mut self, model: &Model, d: &Data, qdot: &[f64]) {
        let k = model.nq();
        self.qdot.copy_from_slice(qdot);
        self.m_current = true;
        self.m.fill(0.0);
        self.velocity_product.fill(0.0);
        self.qa.fill(0.0);
        let g = model.gravity;
        for (b, body) in model.bodies.iter().enumerate().skip(1) {
            let mass = body.mass;
            // I_w = R I Rᵀ
            let r = &d.rot[b];
            let mut ri = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    ri[i][j] = r[i][0] * body.inertia[0][j]
                        + r[i][1] * body.inertia[1][j]
                        + r[i][2] * body.inertia[2][j];
                }
            }
            let mut iw = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    iw[i][j] = ri[i][0] * r[j][0] + ri[i][1] * r[j][1] + ri[i][2] * r[j][2];
                }
            }
            let rv = 3 * b;
            // translational part: −m J̇_v q̇
            let av = d.jv_dot_a[b];
            // rotational part: −(I_w J̇_ω q̇ + ω × I_w ω)
            let om = d.omega[b];
            let iwom = mat3_vec(&iw, &om);
            let gyro = cross(&om, &iwom);
            let iwa = mat3_vec(&iw, &d.jw_dot_a[b]);
            let tw: Vec3<f64> = [
                -(iwa[0] + gyro[0]),
                -(iwa[1] + gyro[1]),
                -(iwa[2] + gyro[2]),
            ];
            // Only the coordinates this body depends on have nonzero Jacobian columns.
            let deps = &d.body_coords[b];
            for (ii, &i) in deps.iter().enumerate() {
                let (jv0, jv1, jv2) = (d.jv[(rv, i)], d.jv[(rv + 1, i)], d.jv[(rv + 2, i)]);
                let (jw0, jw1, jw2) = (d.jw[(rv, i)], d.jw[(rv + 1, i)], d.jw[(rv + 2, i)]);
                self.qa[i] += mass * (jv0 * g[0] + jv1 * g[1] + jv2 * g[2]);
                self.velocity_product[i] += -mass * (jv0 * av[0] + jv1 * av[1] + jv2 * av[2])
                    + jw0 * tw[0]
                    + jw1 * tw[1]
                    + jw2 * tw[2];
                // I_w J_ω column i
                let iwj = [
                    iw[0][0] * jw0 + iw[0][1] * jw1 + iw[0][2] * jw2,
                    iw[1][0] * jw0 + iw[1][1] * jw1 + iw[1][2] * jw2,
                    iw[2][0] * jw0 + iw[2][1] * jw1 + iw[2][2] * jw2,
                ];
                for &j in &deps[ii..] {
                    let v = mass
                        * (jv0 * d.jv[(rv, j)] + jv1 * d.jv[(rv + 1, j)] + jv2 * d.jv[(rv + 2, j)])
                        + iwj[0] * d.jw[(rv, j)]
                        + iwj[1] * d.jw[(rv + 1, j)]
                        + iwj[2] * d.jw[(rv + 2, j)];
                    self.m[(i, j)] += v;
                }
            }
        }
        for i in 0..k {
            for j in 0..i {
                self.m[(i, j)] = self.m[(j, i)];
            }
        }
    }

    /// Kinetic energy T = ½ q̇ᵀ M q̇ (Eq. in §5.3). When M was not assembled
    /// ([`Dynamics::has_mass_matrix`]) it is the same sum over the bodies of the
    /// last evaluation's tree, T = ½ Σ v_bᵀ I_b v_b (spatial velocity and inertia).
    pub fn kinetic_energy(&self) -> f64 {
        if !self.m_current {
            let t = &self.tree;
            return 0.5
                * t.velocity
                    .iter()
                    .zip(&t.inertia)
                    .map(|(v, i)| v.dot_force(&i.apply(v)))
                    .sum::<f64>();
        }
        let k = self.qdot.len();
        let mut t = 0.0;
        for i in 0..k {
            for j in 0..k {
                t += self.qdot[i] * self.m[(i, j)] * self.qdot[j];
            }
        }
        0.5 * t
    }
}

#[inline]
fn mat3_vec(a: &Mat3<f64>, v: &Vec3<f64>) -> Vec3<f64> {
    [
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    ]
}

/// Gravitational potential energy V = −Σ m g · p_com (zero at the world origin),
/// from the centres of mass in `data` (after any update).
pub fn potential_energy(model: &Model, data: &Data) -> f64 {
    let g = model.gravity;
    model
        .bodies
        .iter()
        .enumerate()
        .skip(1)
        .map(|(b, body)| {
            -body.mass * (g[0] * data.com[b][0] + g[1] * data.com[b][1] + g[2] * data.com[b][2])
        })
        .sum()
}
