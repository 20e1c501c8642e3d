//! Dynamics terms from the autodiff body kinematics (§4.2): the mass matrix M(q),
//! the velocity-product force S(q, q̇) and the gravity force Q^A(q), with the sign
//! convention of docs/equations.md: M q̈ − S − Q^A = generalized applied force.
//!
//! Per body b with mass m, centre-of-mass Jacobian J_v, angular-velocity Jacobian
//! J_ω (world frame) and world inertia I_w = R I Rᵀ:
//!
//! ```text
//! M   = Σ m J_vᵀ J_v + J_ωᵀ I_w J_ω
//! S   = −Σ [m J_vᵀ (J̇_v q̇) + J_ωᵀ (I_w (J̇_ω q̇) + ω × I_w ω)]
//! Q^A = Σ m J_vᵀ g
//! ```
//!
//! J̇ q̇ comes from one second-order dual pass along q̇ (Φ''-style second directional
//! derivatives of the centre of mass and of R), nothing is hand-derived per model.

pub mod forces;
pub mod proximity;

use crate::math::{cross, Mat3, Vec3};
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// Preallocated dynamics terms at (q, q̇). The kinematic data they are assembled
/// from lives in a [`Data`] owned by the caller (a formulation shares the one its
/// kinematic solver already filled).
#[derive(Debug, Clone)]
pub struct Dynamics {
    /// M(q) (k × k).
    pub m: DMatrix<f64>,
    /// S(q, q̇).
    pub s: DVector<f64>,
    /// Q^A(q) (gravity).
    pub qa: DVector<f64>,
    /// q̇ the terms were computed with.
    pub qdot: DVector<f64>,
    iw: Vec<Mat3<f64>>,
}

impl Dynamics {
    /// Allocate for `model`.
    pub fn new(model: &Model) -> Self {
        let k = model.nq();
        Dynamics {
            m: DMatrix::zeros(k, k),
            s: DVector::zeros(k),
            qa: DVector::zeros(k),
            qdot: DVector::zeros(k),
            iw: vec![[[0.0; 3]; 3]; model.bodies.len()],
        }
    }

    /// Evaluate the kinematics into `data` (Jacobians, then the second-order pass
    /// along q̇) and assemble M, S, Q^A.
    pub fn update(&mut self, model: &Model, data: &mut Data, q: &[f64], qdot: &[f64]) {
        data.update_jacobians(model, q);
        data.update_second_order(model, q, qdot);
        self.assemble(model, data, qdot);
    }

    /// Assemble M, S, Q^A from `data`, whose Jacobians and second-order pass (along
    /// `qdot`) are up to date.
    pub fn assemble(&mut self, model: &Model, d: &Data, qdot: &[f64]) {
        let k = model.nq();
        self.qdot.copy_from_slice(qdot);
        self.m.fill(0.0);
        self.s.fill(0.0);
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
            self.iw[b] = iw;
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
                self.s[i] += -mass * (jv0 * av[0] + jv1 * av[1] + jv2 * av[2])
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

    /// Kinetic energy T = ½ q̇ᵀ M q̇ (Eq. in §5.3).
    pub fn kinetic_energy(&self) -> f64 {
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
