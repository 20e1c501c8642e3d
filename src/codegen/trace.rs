//! The terms of a model recorded as one expression graph ([`super::sym`]): the
//! same generic functions the dual numbers differentiate ([`body_poses`],
//! [`leading_rows`], [`com_position`]) run on [`Sym`], then
//!
//! - Φ_q, s_q by forward-mode derivatives of the rows, Φ_q q̇ and
//!   Φ''[q̇, q̇] = Σ_ij ∂²Φ/∂q_i∂q_j q̇_i q̇_j as the first and second directional
//!   derivatives along q̇ (the second-order dual's two parts), the same for s;
//! - M, S and Q^A from the centre-of-mass Jacobians and the joint axes
//!   (docs/dynamics.md §1.1; the oracle formula of
//!   [`crate::dynamics::Dynamics::assemble_from_body_jacobians`]):
//!
//! ```text
//! M   = Σ m J_vᵀ J_v + J_ωᵀ I_w J_ω
//! S   = −Σ [m J_vᵀ (J̇_v q̇) + J_ωᵀ (I_w (J̇_ω q̇) + ω × I_w ω)]
//! Q^A = Σ m J_vᵀ g
//! ```
//!
//! with J_v = ∂c/∂q, J̇_v q̇ the second directional derivative of the centre of mass
//! c, J_ω's column j the world axis of revolute coordinate j (zero for prismatic
//! ones), ω = J_ω q̇ and J̇_ω q̇ its directional derivative along q̇.
//!
//! Variables: q_i is variable i, q̇_i variable k + i.

use super::sym::{Sym, Tape};
use crate::error::{Error, Result};
use crate::kinematics::maps::{body_poses, com_position, leading_rows};
use crate::math::{
    cross, dot, mat_mul, mat_mul_f, mat_vec, mat_vec_f, transpose, Mat3, Pose, Real, Vec3,
};
use crate::model::data::body_coordinates;
use crate::model::{JointKind, Model};

/// The most nodes a recorded model may have: beyond it the straight-line code is
/// larger than the recursive algorithms are slow (a long chain: M has k² entries
/// of O(k) terms each).
pub(crate) const MAX_NODES: usize = 400_000;

/// The terms of a model as nodes of one graph, in the layout of
/// [`super::TermsOut`] (matrices column-major).
#[derive(Debug)]
pub(crate) struct TracedTerms {
    pub(crate) tape: Tape,
    pub(crate) k: usize,
    pub(crate) nc: usize,
    pub(crate) m: usize,
    /// (field name, node of each entry).
    pub(crate) fields: Vec<(&'static str, Vec<u32>)>,
}

/// The names of [`super::TermsOut`]'s fields, in order.
pub(crate) const FIELDS: [&str; 11] = [
    "phi",
    "phi_q",
    "phi_d",
    "phi_dd",
    "s",
    "s_q",
    "s_d",
    "s_dd",
    "m",
    "velocity_product",
    "qa",
];

/// Record the terms of `model` at the configuration `q` and velocity `qd` (the
/// values only serve [`Real::value`]; the graph holds for every state).
pub(crate) fn trace_terms(model: &Model, q: &[f64], qd: &[f64]) -> Result<TracedTerms> {
    if let Some(j) = model.joints.iter().find(|j| j.kind == JointKind::Spherical) {
        return Err(codegen_error(format!(
            "joint `{}` is spherical: code generation supports revolute, prismatic and fixed joints (the Euler-parameter columns are not yet recorded)",
            j.name
        )));
    }
    let (k, nc, m) = (model.nq(), model.nc(), model.nz());
    let (tape, fields) = Tape::record(MAX_NODES, || record(model, q, qd));
    if tape.exhausted() {
        return Err(codegen_error(format!(
            "model `{}` needs more than {MAX_NODES} expression nodes: its straight-line code would be larger than the recursive algorithms are slow",
            model.name
        )));
    }
    Ok(TracedTerms {
        tape,
        k,
        nc,
        m,
        fields: FIELDS.iter().copied().zip(fields).collect(),
    })
}

fn codegen_error(message: String) -> Error {
    Error::numerical(
        "code generation",
        message,
        vec![],
        Some("the generic evaluation (`compound::Data`, `compound::dynamics::Dynamics`) handles every model".into()),
    )
}

/// The recording itself (on the thread's tape): the entries of every field.
fn record(model: &Model, q0: &[f64], qd0: &[f64]) -> Vec<Vec<u32>> {
    let k = model.nq();
    let (nc, n, m) = (model.nc(), model.ny(), model.nz());
    let q: Vec<Sym> = (0..k).map(|i| Sym::variable(i as u32, q0[i])).collect();
    let qd: Vec<Sym> = (0..k)
        .map(|i| Sym::variable((k + i) as u32, qd0[i]))
        .collect();
    let mut poses = vec![Pose::<Sym>::identity(); model.bodies.len()];
    body_poses(model, &q, &mut poses);
    let mut rows = vec![Sym::zero(); nc + n + m];
    leading_rows(model, &q, &poses[..], &mut rows, true);
    let d = Directional { q: &q, qd: &qd };
    let (phi, s) = (&rows[..nc], &rows[nc + n..]);
    let (phi_q, phi_d, phi_dd) = d.row_derivatives(phi);
    let (s_q, s_d, s_dd) = d.row_derivatives(s);
    let (mass, vp, qa) = mass_and_forces(model, &poses, &d);
    [
        phi.to_vec(),
        phi_q,
        phi_d,
        phi_dd,
        s.to_vec(),
        s_q,
        s_d,
        s_dd,
        mass,
        vp,
        qa,
    ]
    .into_iter()
    .map(|f| f.into_iter().map(|x| x.0).collect())
    .collect()
}

/// Derivatives along the coordinates and along q̇.
struct Directional<'a> {
    q: &'a [Sym],
    qd: &'a [Sym],
}

impl Directional<'_> {
    /// ∂x/∂q_j (q_j is variable j).
    fn partial(&self, x: Sym, j: usize) -> Sym {
        x.derivative(j as u32)
    }

    /// Σ_j ∂x/∂q_j q̇_j (q̇ constant).
    fn along(&self, x: Sym) -> Sym {
        let mut s = Sym::zero();
        for j in 0..self.q.len() {
            s += self.partial(x, j) * self.qd[j];
        }
        s
    }

    /// Of rows x: the Jacobian (column-major, rows × k), x_q q̇ and x''[q̇, q̇].
    fn row_derivatives(&self, x: &[Sym]) -> (Vec<Sym>, Vec<Sym>, Vec<Sym>) {
        let k = self.q.len();
        let mut jac = vec![Sym::zero(); x.len() * k];
        for (r, &xr) in x.iter().enumerate() {
            for j in 0..k {
                jac[j * x.len() + r] = self.partial(xr, j);
            }
        }
        let first: Vec<Sym> = x.iter().map(|&xr| self.along(xr)).collect();
        let second = first.iter().map(|&v| self.along(v)).collect();
        (jac, first, second)
    }
}

/// M (column-major), S and Q^A (module docs).
fn mass_and_forces(
    model: &Model,
    poses: &[Pose<Sym>],
    d: &Directional<'_>,
) -> (Vec<Sym>, Vec<Sym>, Vec<Sym>) {
    let k = model.nq();
    let mut mass = vec![Sym::zero(); k * k];
    let mut vp = vec![Sym::zero(); k];
    let mut qa = vec![Sym::zero(); k];
    let axes = world_axes(model, poses);
    let g = model.gravity;
    for (b, coords) in body_coordinates(model).iter().enumerate().skip(1) {
        let body = &model.bodies[b];
        let c = com_position(model, poses, b);
        let jv: Vec<Vec3<Sym>> = coords.iter().map(|&j| c.map(|x| d.partial(x, j))).collect();
        let jw: Vec<Vec3<Sym>> = coords.iter().map(|&j| axes[j]).collect();
        // J̇_v q̇ (q̈ = 0) and ω, J̇_ω q̇
        let av = c.map(|x| d.along(d.along(x)));
        let mut w = [Sym::zero(); 3];
        for (a, &j) in jw.iter().zip(coords) {
            for r in 0..3 {
                w[r] += a[r] * d.qd[j];
            }
        }
        let wd = w.map(|x| d.along(x));
        let iw = world_inertia(&poses[b].rot, &body.inertia);
        let iw_w = mat_vec(&iw, &w);
        let gyro = cross(&w, &iw_w);
        let iw_wd = mat_vec(&iw, &wd);
        let tw: Vec3<Sym> = std::array::from_fn(|r| -(iw_wd[r] + gyro[r]));
        for (ii, &i) in coords.iter().enumerate() {
            qa[i] += dot_f(&jv[ii], &g) * body.mass;
            vp[i] += dot(&jw[ii], &tw) - dot(&jv[ii], &av) * body.mass;
            let iwj = mat_vec(&iw, &jw[ii]);
            for (jj, &j) in coords.iter().enumerate().skip(ii) {
                let v = dot(&jv[ii], &jv[jj]) * body.mass + dot(&iwj, &jw[jj]);
                mass[j * k + i] += v;
            }
        }
    }
    for i in 0..k {
        for j in 0..i {
            mass[j * k + i] = mass[i * k + j];
        }
    }
    (mass, vp, qa)
}

/// Per coordinate, the world axis of its revolute joint (zero for prismatic
/// joints and coordinates that are not joint coordinates).
fn world_axes(model: &Model, poses: &[Pose<Sym>]) -> Vec<Vec3<Sym>> {
    let mut axes = vec![[Sym::zero(); 3]; model.nq()];
    for j in &model.joints {
        if let JointKind::Revolute { axis } = j.kind {
            // A a with A = R_parent O.R, as `crate::model::columns::single_column`
            let local = if j.shape.origin_identity {
                axis
            } else {
                mat_vec(&j.origin.rot, &axis)
            };
            axes[j.coords[0].0] = mat_vec_f(&poses[j.parent.0].rot, &local);
        }
    }
    axes
}

/// R I Rᵀ.
fn world_inertia(r: &Mat3<Sym>, i: &Mat3<f64>) -> Mat3<Sym> {
    mat_mul(&mat_mul_f(r, i), &transpose(r))
}

/// a · b for a constant b.
fn dot_f(a: &Vec3<Sym>, b: &Vec3<f64>) -> Sym {
    dot(a, &b.map(Sym::cst))
}
