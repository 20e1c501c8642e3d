//! The dynamics terms of `compound::dynamics` — the mass matrix M(q), the
//! velocity-product force S(q, q̇) and the gravity force Q^A(q), sign convention
//! M q̈ − S − Q^A = applied generalized force (docs/equations.md) — against independent truths:
//!
//! 1. M is symmetric and positive definite on ker Φ_q on every shipped model; the
//!    material loader's M itself is singular (its cylinder length q3 carries no mass).
//! 2. S is the velocity-product force of the Lagrangian T = ½ q̇ᵀ M(q) q̇ (finite
//!    differences of M), and Q^A = −∂V/∂q (finite differences of the potential).
//! 3. A planar double pendulum against its closed-form equations of motion.
//! 4. A heavy top on a spherical joint (Euler parameters) against the closed form
//!    M = 4 Gᵀ J' G and Euler's equations about the pivot.
//! 5. The power identity q̇ᵀ S = −½ q̇ᵀ Ṁ q̇ and d/dt (T + V) = q̇ᵀ (M q̈ − S − Q^A).
//!
//! Euler parameters. The library evaluates R(e) = (2e0² − 1) I + 2(ẽẽᵀ + e0 [ẽ]×)
//! for every e, not only on the sphere eᵀe = 1, and differentiates it there: off the
//! sphere R(e) = |e|² Q(e) + (|e|² − 1) I with Q(e) the rotation of e/|e|, so the
//! body Jacobians' column along the radial direction e is not zero; the recursive
//! dynamics uses the joint model ω = 2E(e) ė, which has M e = 0. Only
//! the restriction of M and S to directions tangent to the sphere is physical (the
//! normalisation row eᵀ ė = 0 of Φ_q removes the rest). Where a spherical joint is
//! present the tests therefore use unit e, tangent ė, and compare S projected onto
//! the tangent space (P = I − e eᵀ on each Euler block).

mod common;
use common::*;
use compound::dynamics::{potential_energy, Dynamics};
use compound::kinematics::assembly::{assemble, AssemblyOptions};
use compound::model::{CoordId, JointKind};
use compound::{Data, Model};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix3x4, Vector3, Vector4};

// ---------------------------------------------------------------------------------
// helpers

/// M, S, Q^A, T and V at (q, q̇), from a fresh Data/Dynamics.
struct Terms {
    m: DMatrix<f64>,
    s: DVector<f64>,
    qa: DVector<f64>,
    t: f64,
    v: f64,
}

fn eval(model: &Model, q: &[f64], qd: &[f64]) -> Terms {
    let mut data = Data::new(model);
    let mut dy = Dynamics::new(model);
    dy.update(model, &mut data, q, qd);
    Terms {
        m: dy.m.clone(),
        s: dy.velocity_product.clone(),
        qa: dy.qa.clone(),
        t: dy.kinetic_energy(),
        v: potential_energy(model, &data),
    }
}

/// q indices of the four Euler parameters of every spherical joint.
fn euler_blocks(model: &Model) -> Vec<[usize; 4]> {
    model
        .joints
        .iter()
        .filter(|j| j.kind == JointKind::Spherical)
        .map(|j| [j.coords[0].0, j.coords[1].0, j.coords[2].0, j.coords[3].0])
        .collect()
}

/// Scale every Euler block of q to unit length.
fn normalize_euler(model: &Model, q: &mut [f64]) {
    for b in euler_blocks(model) {
        let n = b.iter().map(|&i| q[i] * q[i]).sum::<f64>().sqrt();
        for i in b {
            q[i] /= n;
        }
    }
}

/// Remove from every Euler block of v its component along that block of q (q unit).
fn make_tangent(model: &Model, q: &[f64], v: &mut [f64]) {
    for b in euler_blocks(model) {
        let d: f64 = b.iter().map(|&i| q[i] * v[i]).sum();
        for i in b {
            v[i] -= d * q[i];
        }
    }
}

/// Projector onto the tangent space of the Euler-parameter spheres (identity for
/// models without spherical joints).
fn tangent_projector(model: &Model, q: &[f64]) -> DMatrix<f64> {
    let k = model.nq();
    let mut p = DMatrix::identity(k, k);
    for b in euler_blocks(model) {
        for &i in &b {
            for &j in &b {
                p[(i, j)] -= q[i] * q[j];
            }
        }
    }
    p
}

/// A random configuration near the model's starting guess (unit Euler parameters);
/// not necessarily on Φ = 0: the identities of tests 2 and 5 hold everywhere.
fn random_q(model: &Model, rng: &mut Lcg) -> Vec<f64> {
    let mut q: Vec<f64> = model
        .q_guess
        .iter()
        .map(|v| v + rng.range(-0.3, 0.3))
        .collect();
    normalize_euler(model, &mut q);
    q
}

/// A random q̇ (tangent to the Euler spheres at q).
fn random_qdot(model: &Model, q: &[f64], rng: &mut Lcg) -> Vec<f64> {
    let mut qd = rng.vec(model.nq(), 1.0);
    make_tangent(model, q, &mut qd);
    qd
}

/// An assembled configuration (Φ(q) = 0) with the inputs moved randomly from the
/// starting guess: inputs with limits uniform in the middle 80 % of their range,
/// others ±0.25 about the guess.
fn assembled_q(model: &Model, rng: &mut Lcg) -> Option<Vec<f64>> {
    let mut q = model.q_guess.clone();
    for c in &model.inputs {
        q[c.0] = match model.coordinates[c.0].limits {
            Some((lo, hi)) => rng.range(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo)),
            None => q[c.0] + rng.range(-0.25, 0.25),
        };
    }
    normalize_euler(model, &mut q);
    let held: Vec<CoordId> = model.inputs.clone();
    let a = assemble(model, &q, &held, &AssemblyOptions::default()).ok()?;
    (a.residual <= 1e-12).then_some(a.q)
}

/// Orthonormal basis of ker A (columns), from the SVD of A padded with zero rows to
/// a square matrix (so that all k right singular vectors are computed).
fn null_space(a: &DMatrix<f64>) -> DMatrix<f64> {
    let k = a.ncols();
    let mut sq = DMatrix::zeros(k.max(a.nrows()), k);
    sq.rows_mut(0, a.nrows()).copy_from(a);
    let svd = sq.svd(false, true);
    let vt = svd.v_t.unwrap();
    let smax = svd.singular_values.max();
    let cols: Vec<DVector<f64>> = (0..k)
        .filter(|&i| svd.singular_values[i] <= 1e-10 * smax.max(1e-300))
        .map(|i| vt.row(i).transpose())
        .collect();
    if cols.is_empty() {
        DMatrix::zeros(k, 0)
    } else {
        DMatrix::from_columns(&cols)
    }
}

fn sym_eigenvalues(a: &DMatrix<f64>) -> DVector<f64> {
    a.clone().symmetric_eigen().eigenvalues
}

fn unit(k: usize, i: usize) -> Vec<f64> {
    let mut e = vec![0.0; k];
    e[i] = 1.0;
    e
}

fn axpy(q: &[f64], h: f64, d: &[f64]) -> Vec<f64> {
    q.iter().zip(d).map(|(a, b)| a + h * b).collect()
}

/// Central difference of M(q) along direction d.
fn dm_along(model: &Model, q: &[f64], d: &[f64], h: f64) -> DMatrix<f64> {
    let z = vec![0.0; model.nq()];
    let mp = eval(model, &axpy(q, h, d), &z).m;
    let mm = eval(model, &axpy(q, -h, d), &z).m;
    (mp - mm) / (2.0 * h)
}

/// The velocity-product force of the Lagrangian T = ½ q̇ᵀ M(q) q̇, from
/// d/dt ∂T/∂q̇ − ∂T/∂q = M q̈ + Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q = M q̈ − S:
///
/// S_i = −Σ_jk (∂M_ij/∂q_k − ½ ∂M_jk/∂q_i) q̇_j q̇_k,
///
/// with ∂M/∂q_k by central differences of the library's M. Returns (S, the norm of
/// the two sums it is the difference of, for relative tolerances).
fn lagrangian_s(model: &Model, q: &[f64], qd: &[f64], h: f64) -> (DVector<f64>, f64) {
    let k = model.nq();
    let dm: Vec<DMatrix<f64>> = (0..k).map(|c| dm_along(model, q, &unit(k, c), h)).collect();
    let mut a = DVector::zeros(k);
    let mut b = DVector::zeros(k);
    for i in 0..k {
        for j in 0..k {
            for c in 0..k {
                a[i] += dm[c][(i, j)] * qd[j] * qd[c];
                b[i] += 0.5 * dm[i][(j, c)] * qd[j] * qd[c];
            }
        }
    }
    (-(&a - &b), a.norm() + b.norm())
}

fn load_all() -> Vec<(String, Model)> {
    shipped_models()
        .into_iter()
        .map(|n| {
            let m = load(&n);
            (n, m)
        })
        .collect()
}

// ---------------------------------------------------------------------------------
// 1. M symmetric, positive definite on ker Φ_q; the loader's M singular

/// Catches: a wrong lower triangle (M is assembled on the upper triangle and
/// mirrored), a wrong world inertia (R I Rᵀ transposed, inertia about the wrong
/// point), a body dropped from the sum, a Jacobian column that is zero for a moving
/// coordinate (then Nᵀ M N is singular), a negative-definite contribution.
#[test]
fn mass_matrix_symmetric_and_positive_definite_on_constraint_tangent_space() {
    for (name, model) in load_all() {
        let k = model.nq();
        let mut rng = Lcg(0x5EED_0001 ^ ((k as u64) << 8));
        let mut data = Data::new(&model);
        let mut dy = Dynamics::new(&model);
        let mut done = 0;
        let mut tries = 0;
        while done < 20 {
            tries += 1;
            assert!(tries <= 200, "{name}: assembly failed too often");
            let Some(mut q) = assembled_q(&model, &mut rng) else {
                continue;
            };
            // unit to round-off (assembly leaves |e| − 1 at its tolerance, and the
            // pose map is a rotation only on the sphere)
            normalize_euler(&model, &mut q);
            let qd = random_qdot(&model, &q, &mut rng);
            dy.update(&model, &mut data, &q, &qd);
            let m = &dy.m;
            let mmax = m.amax();
            assert!(mmax > 0.0, "{name}: M = 0");
            // symmetry
            for i in 0..k {
                for j in 0..k {
                    assert!(
                        (m[(i, j)] - m[(j, i)]).abs() <= 1e-14 * mmax,
                        "{name}: M not symmetric at ({i},{j}): {} vs {}",
                        m[(i, j)],
                        m[(j, i)]
                    );
                }
            }
            // M = Σ m J_vᵀ J_v + J_ωᵀ (R I Rᵀ) J_ω, recomputed from the body Jacobians
            // in nalgebra (every entry, so the mirrored triangle is checked too).
            let mut mref = DMatrix::zeros(k, k);
            for (b, body) in model.bodies.iter().enumerate().skip(1) {
                let jv = data.jv.rows(3 * b, 3).into_owned();
                let jw = data.jw.rows(3 * b, 3).into_owned();
                let r = Matrix3::from_fn(|i, j| data.rot[b][i][j]);
                let ib = Matrix3::from_fn(|i, j| body.inertia[i][j]);
                let iw = r * ib * r.transpose();
                let iw = DMatrix::from_fn(3, 3, |i, j| iw[(i, j)]);
                mref += body.mass * jv.transpose() * &jv + jw.transpose() * iw * jw;
            }
            // (on the tangent space of the Euler spheres: the body Jacobians of the
            // pose map have a non-rigid radial column, the recursive M has none)
            let pt = tangent_projector(&model, &q);
            assert!(
                (&pt * (&mref - m) * &pt).amax() <= 1e-13 * mmax,
                "{name}: M differs from Σ m JvᵀJv + JωᵀIwJω by {:e}",
                (&pt * (&mref - m) * &pt).amax()
            );
            // T = ½ q̇ᵀ M q̇ equals Σ ½ m |v|² + ½ ωᵀ I_w ω from the body velocities.
            let mut t = 0.0;
            for (b, body) in model.bodies.iter().enumerate().skip(1) {
                let v = Vector3::from(data.v_com[b]);
                let w = Vector3::from(data.omega[b]);
                let r = Matrix3::from_fn(|i, j| data.rot[b][i][j]);
                let ib = Matrix3::from_fn(|i, j| body.inertia[i][j]);
                t +=
                    0.5 * body.mass * v.norm_squared() + 0.5 * w.dot(&(r * ib * r.transpose() * w));
            }
            assert!(
                (dy.kinetic_energy() - t).abs() <= 1e-13 * t.abs().max(1e-12),
                "{name}: T = {} vs {}",
                dy.kinetic_energy(),
                t
            );
            // positive definite on ker Φ_q
            let n = null_space(&data.phi_q);
            assert_eq!(
                n.ncols(),
                k - model.nc(),
                "{name}: Φ_q rank deficient at {q:?}"
            );
            let mn = n.transpose() * m * &n;
            let ev = sym_eigenvalues(&mn);
            let (lo, hi) = (ev.min(), ev.max());
            assert!(
                hi > 0.0 && lo > 1e-9 * hi,
                "{name}: Nᵀ M N eigenvalues {ev:?} at {q:?}"
            );
            done += 1;
        }
    }
}

/// The material loader's coordinate q3 is the length of the massless lift cylinder:
/// no body pose depends on it, so the q3 row and column of M vanish and M is
/// singular. M⁻¹ does not exist, which is why the Baumgarte DAE (and every other
/// formulation that would need M⁻¹) must be solved through the augmented KKT system
/// [M Φ_qᵀ; Φ_q 0], which is regular because Φ1 = ½(|r_A3 − r_A1|² − q3²) gives q3 a
/// nonzero column (−q3) in Φ_q. Catches: mass wrongly attached to the actuator
/// coordinate, a Jacobian column leaking into q3, or a loader model changed so that
/// q3 is no longer a pure constraint coordinate (then the comment above is stale).
#[test]
fn material_loader_mass_matrix_is_singular_but_kkt_is_regular() {
    let model = load("material_loader.yaml");
    let k = model.nq();
    let i3 = model.coord("q3").unwrap().0;
    let mut rng = Lcg(0x010A_DE12);
    let mut done = 0;
    let mut tries = 0;
    while done < 20 {
        tries += 1;
        assert!(tries <= 200, "assembly failed too often");
        let Some(q) = assembled_q(&model, &mut rng) else {
            continue;
        };
        let qd = random_qdot(&model, &q, &mut rng);
        let mut data = Data::new(&model);
        let mut dy = Dynamics::new(&model);
        dy.update(&model, &mut data, &q, &qd);
        let mmax = dy.m.amax();
        for j in 0..k {
            assert!(dy.m[(i3, j)].abs() <= 1e-15 * mmax, "M[q3, {j}] ≠ 0");
            assert!(dy.m[(j, i3)].abs() <= 1e-15 * mmax, "M[{j}, q3] ≠ 0");
        }
        assert!(dy.velocity_product[i3].abs() <= 1e-15 * dy.velocity_product.amax().max(1.0));
        assert!(dy.qa[i3].abs() <= 1e-15 * dy.qa.amax());
        let ev = sym_eigenvalues(&dy.m);
        assert!(ev.min().abs() <= 1e-13 * ev.max(), "M not singular: {ev:?}");
        assert!(dy.m.clone().cholesky().is_none(), "M has a Cholesky factor");
        // the KKT matrix is regular
        let nc = model.nc();
        let mut kkt = DMatrix::zeros(k + nc, k + nc);
        kkt.view_mut((0, 0), (k, k)).copy_from(&dy.m);
        kkt.view_mut((0, k), (k, nc))
            .copy_from(&data.phi_q.transpose());
        kkt.view_mut((k, 0), (nc, k)).copy_from(&data.phi_q);
        let sv = kkt.singular_values();
        assert!(
            sv.min() > 1e-8 * sv.max(),
            "KKT matrix singular: {sv:?} at {q:?}"
        );
        done += 1;
    }
}

// ---------------------------------------------------------------------------------
// 2. S from the Lagrangian, Q^A = −∂V/∂q

/// Catches: the sign of S (S must be the force on the right-hand side, S = −Ṁq̇ + …),
/// a missing gyroscopic term ω × I ω, a J̇ q̇ that is off by a factor (e.g. a halved
/// second derivative from the second-order dual), the sign of gravity or of the
/// potential, and a Q^A that is not the gradient of the V the library reports.
#[test]
fn velocity_product_force_matches_lagrangian_and_gravity_is_minus_grad_potential() {
    let h = 1e-5;
    for (name, model) in load_all() {
        let k = model.nq();
        let mut rng = Lcg(0x5EED_0002 ^ ((k as u64) << 12));
        for trial in 0..10 {
            let q = random_q(&model, &mut rng);
            let qd = random_qdot(&model, &q, &mut rng);
            let terms = eval(&model, &q, &qd);
            let (s_ref, scale) = lagrangian_s(&model, &q, &qd, h);
            let p = tangent_projector(&model, &q);
            let err = (&p * (&terms.s - &s_ref)).amax();
            assert!(
                err <= 1e-6 * scale,
                "{name} #{trial}: S = {:?}\n Lagrangian S = {:?} (scale {scale:e})",
                (&p * &terms.s).as_slice(),
                (&p * &s_ref).as_slice()
            );
            // Q^A = −∂V/∂q, in every direction tangent to the Euler spheres (the
            // radial direction carries no motion in the joint model 2E(e)).
            let z = vec![0.0; k];
            let mut qa_ref = DVector::zeros(k);
            for i in 0..k {
                let vp = eval(&model, &axpy(&q, h, &unit(k, i)), &z).v;
                let vm = eval(&model, &axpy(&q, -h, &unit(k, i)), &z).v;
                qa_ref[i] = -(vp - vm) / (2.0 * h);
            }
            let err = (&p * (&terms.qa - &qa_ref)).amax();
            assert!(
                err <= 1e-7 * terms.qa.amax().max(1.0),
                "{name} #{trial}: Q^A = {:?} vs −∂V/∂q = {:?}",
                terms.qa.as_slice(),
                qa_ref.as_slice()
            );
        }
    }
}

// ---------------------------------------------------------------------------------
// 3. planar double pendulum

const DOUBLE_PENDULUM: &str = r#"
name: double_pendulum
parameters:
  l1: 0.7
  m1: 1.3
  m2: 0.9
  c1: 0.31          # joint 1 to COM of link 1
  c2: 0.27          # joint 2 to COM of link 2
  i1: 0.061         # Izz of link 1 about its COM
  i2: 0.023         # Izz of link 2 about its COM
  y0: 1.5           # height of the ground pivot
gravity: [0, -9.81, 0]
bodies:
  - {name: link1, mass: m1, com: [c1, 0, 0], inertia: {izz: i1}, points: {E: [l1, 0, 0]}}
  - {name: link2, mass: m2, com: [c2, 0, 0], inertia: {izz: i2}}
joints:
  - {name: j1, type: revolute, parent: ground, child: link1, origin: {xyz: [0.2, y0, 0]}, axis: [0, 0, 1], coordinate: q1}
  - {name: j2, type: revolute, parent: link1, child: link2, origin: {xyz: [l1, 0, 0]}, axis: [0, 0, 1], coordinate: q2}
inputs: [q1, q2]
"#;

/// Closed form of the double pendulum (q1 absolute angle of link 1 from x, q2 the
/// angle of link 2 relative to link 1, pivot at (x0, y0), gravity g along −y):
///
/// COM positions  p1 = p0 + c1 (cos q1, sin q1),
///                p2 = p0 + l1 (cos q1, sin q1) + c2 (cos(q1+q2), sin(q1+q2));
/// angular rates  ω1 = q̇1, ω2 = q̇1 + q̇2.
///
/// T = ½ m1 c1² q̇1² + ½ I1 q̇1² + ½ m2 |ṗ2|² + ½ I2 (q̇1 + q̇2)², with
/// |ṗ2|² = l1² q̇1² + c2² (q̇1+q̇2)² + 2 l1 c2 cos q2 q̇1 (q̇1+q̇2), so
///
/// M11 = I1 + I2 + m1 c1² + m2 (l1² + c2² + 2 l1 c2 cos q2)
/// M12 = M21 = I2 + m2 (c2² + l1 c2 cos q2),   M22 = I2 + m2 c2².
///
/// Only M11 and M12 depend on q (through q2), with ∂M11/∂q2 = −2h, ∂M12/∂q2 = −h,
/// h = m2 l1 c2 sin q2. Lagrange: (M q̈)_i + Σ_k (∂M_ij/∂q_k) q̇_j q̇_k − ½ ∂(q̇ᵀMq̇)/∂q_i:
///   row 1: −2h q̇1 q̇2 − h q̇2²;       row 2: −(−h q̇1² − h q̇1 q̇2) ... collected:
///   C1 = −h (2 q̇1 q̇2 + q̇2²),         C2 = h q̇1²,
/// and S = −C (S on the right-hand side): S1 = h (2 q̇1 q̇2 + q̇2²), S2 = −h q̇1².
/// (Row 2 in full: Σ_k ∂M_2j/∂q_k q̇_j q̇_k = −h q̇1 q̇2, ½ ∂(q̇ᵀMq̇)/∂q2 =
/// ½(−2h q̇1² − 2h q̇1 q̇2) = −h q̇1² − h q̇1 q̇2; difference h q̇1².)
///
/// V = g (m1 p1_y + m2 p2_y) = g [(m1 + m2) y0 + (m1 c1 + m2 l1) sin q1 + m2 c2 sin(q1+q2)],
/// Q^A = −∂V/∂q:  Q1 = −g [(m1 c1 + m2 l1) cos q1 + m2 c2 cos(q1+q2)],
///                Q2 = −g m2 c2 cos(q1+q2).
///
/// Catches: sign or factor errors in any of the three terms (e.g. S = +C, a missing
/// factor 2 on the Coriolis term 2 q̇1 q̇2, gravity along +y, V with the wrong sign),
/// a rotation inertia not carried to the child (I2 missing from M11), and the revolute
/// fast path (axes ±z) composing rotations in the wrong order.
#[test]
fn double_pendulum_matches_closed_form() {
    let model = compound::compile_str(DOUBLE_PENDULUM, "double_pendulum.yaml").unwrap();
    assert_eq!(model.nq(), 2);
    let (l1, m1, m2, c1, c2, i1, i2, y0, g) = (0.7, 1.3, 0.9, 0.31, 0.27, 0.061, 0.023, 1.5, 9.81);
    let mut rng = Lcg(0xD0B1E);
    let tol = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    for _ in 0..50 {
        let q = rng.vec(2, std::f64::consts::PI);
        let qd = rng.vec(2, 3.0);
        let t = eval(&model, &q, &qd);
        let (q1, q2) = (q[0], q[1]);
        let (w1, w2) = (qd[0], qd[1]);
        let m11 = i1 + i2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2.0 * l1 * c2 * q2.cos());
        let m12 = i2 + m2 * (c2 * c2 + l1 * c2 * q2.cos());
        let m22 = i2 + m2 * c2 * c2;
        let h = m2 * l1 * c2 * q2.sin();
        let s = [h * (2.0 * w1 * w2 + w2 * w2), -h * w1 * w1];
        let qa = [
            -g * ((m1 * c1 + m2 * l1) * q1.cos() + m2 * c2 * (q1 + q2).cos()),
            -g * m2 * c2 * (q1 + q2).cos(),
        ];
        let v = g * ((m1 + m2) * y0 + (m1 * c1 + m2 * l1) * q1.sin() + m2 * c2 * (q1 + q2).sin());
        let mc = [[m11, m12], [m12, m22]];
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    tol(t.m[(i, j)], mc[i][j]),
                    "M[{i},{j}] = {} vs {} at q {q:?}",
                    t.m[(i, j)],
                    mc[i][j]
                );
            }
            assert!(
                tol(t.s[i], s[i]),
                "S[{i}] = {} vs {} at {q:?}, {qd:?}",
                t.s[i],
                s[i]
            );
            assert!(
                tol(t.qa[i], qa[i]),
                "Q^A[{i}] = {} vs {} at {q:?}",
                t.qa[i],
                qa[i]
            );
        }
        assert!(tol(t.v, v), "V = {} vs {v}", t.v);
        let tk = 0.5 * (m11 * w1 * w1 + 2.0 * m12 * w1 * w2 + m22 * w2 * w2);
        assert!(tol(t.t, tk), "T = {} vs {tk}", t.t);
    }
}

// ---------------------------------------------------------------------------------
// 4. heavy top on a spherical joint

const HEAVY_TOP: &str = r#"
name: heavy_top
gravity: [0, 0, -9.81]
bodies:
  - name: top
    mass: 2.5
    com: [0.05, -0.03, 0.2]
    # full tensor about the COM, body axes: principal moments distinct (and
    # satisfying the triangle inequality), axes not aligned with the body frame
    inertia:
      matrix:
        - [0.040, 0.004, -0.002]
        - [0.004, 0.052, 0.003]
        - [-0.002, 0.003, 0.021]
joints:
  - name: pivot
    type: spherical
    parent: ground
    child: top
    origin: {xyz: [0.1, -0.2, 0.3], rpy: [0.3, -0.5, 0.8]}
    coordinates: [e0, e1, e2, e3]
    initial: [1, 0, 0, 0]
inputs: [e1, e2, e3]
"#;

/// G(e) of the body-frame relation ω' = 2 G(e) ė.
fn g_mat(e: &Vector4<f64>) -> Matrix3x4<f64> {
    let (e0, e1, e2, e3) = (e[0], e[1], e[2], e[3]);
    Matrix3x4::new(-e1, e0, e3, -e2, -e2, -e3, e0, e1, -e3, e2, -e1, e0)
}

/// E(e) of the world-frame relation ω = 2 E(e) ė.
fn e_mat(e: &Vector4<f64>) -> Matrix3x4<f64> {
    let (e0, e1, e2, e3) = (e[0], e[1], e[2], e[3]);
    Matrix3x4::new(-e1, e0, -e3, e2, -e2, e3, e0, -e1, -e3, -e2, e1, e0)
}

fn vee(w: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (w[(2, 1)] - w[(1, 2)]),
        0.5 * (w[(0, 2)] - w[(2, 0)]),
        0.5 * (w[(1, 0)] - w[(0, 1)]),
    )
}

fn lib_r(e: &Vector4<f64>) -> Matrix3<f64> {
    let r = compound::math::euler_parameters(&[e[0], e[1], e[2], e[3]]);
    Matrix3::from_fn(|i, j| r[i][j])
}

/// A random unit e and a random ė ⟂ e.
fn random_e_edot(rng: &mut Lcg) -> (Vector4<f64>, Vector4<f64>) {
    let e = Vector4::from_iterator(rng.vec(4, 1.0)).normalize();
    let mut ed = Vector4::from_iterator(rng.vec(4, 2.0));
    ed -= e * e.dot(&ed);
    (e, ed)
}

/// The standard Euler-parameter matrices checked against the library's R(e) before
/// they are relied on: for unit e and ė ⟂ e, Ṙ (central difference, exact because R
/// is quadratic in e) satisfies Rᵀ Ṙ = [2 G ė]× (body frame) and Ṙ Rᵀ = [2 E ė]×
/// (world frame); also G e = E e = 0, G Gᵀ = I and R = E Gᵀ, and R(e) is the rotation
/// of the unit quaternion (w, x, y, z) = e (nalgebra). Catches: a transposed R(e)
/// (e.g. e0 [ẽ]× with the other sign), or a sign slip in G or E in this file.
#[test]
fn euler_parameter_matrices_agree_with_library_rotation() {
    let mut rng = Lcg(0xE0E1E2E3);
    for _ in 0..50 {
        let (e, ed) = random_e_edot(&mut rng);
        let r = lib_r(&e);
        let quat = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            e[0], e[1], e[2], e[3],
        ));
        assert!((r - quat.to_rotation_matrix().into_inner()).amax() < 1e-14);
        let hstep = 0.1;
        let rdot = (lib_r(&(e + ed * hstep)) - lib_r(&(e - ed * hstep))) / (2.0 * hstep);
        let wb = 2.0 * g_mat(&e) * ed;
        let ww = 2.0 * e_mat(&e) * ed;
        let rtrd = r.transpose() * rdot;
        let rdrt = rdot * r.transpose();
        // skew-symmetric and equal to [ω]×
        assert!((rtrd + rtrd.transpose()).amax() < 1e-13);
        assert!((rdrt + rdrt.transpose()).amax() < 1e-13);
        assert!(
            (vee(&rtrd) - wb).amax() < 1e-13,
            "{:?} vs {:?}",
            vee(&rtrd),
            wb
        );
        assert!(
            (vee(&rdrt) - ww).amax() < 1e-13,
            "{:?} vs {:?}",
            vee(&rdrt),
            ww
        );
        assert!((g_mat(&e) * e).amax() < 1e-15 && (e_mat(&e) * e).amax() < 1e-15);
        assert!((g_mat(&e) * g_mat(&e).transpose() - Matrix3::identity()).amax() < 1e-14);
        assert!((e_mat(&e) * g_mat(&e).transpose() - r).amax() < 1e-14);
    }
}

/// Heavy top: one body on a spherical joint at the pivot, body frame rotated and
/// offset by the joint origin, full inertia tensor, COM c off the pivot.
///
/// With ω' = 2 G ė (body frame) and v_c = R (ω' × c), the kinetic energy is
/// T = ½ ω'ᵀ J' ω', J' = I_c + m (cᵀc I − c cᵀ) the inertia about the pivot (body
/// axes), so on the tangent space of the sphere M = 4 Gᵀ J' G. (It does not depend on
/// the joint origin: the rotated frame only tests that the library carries it.)
///
/// Equations of motion: with eᵀë = −ėᵀė (the second derivative of eᵀe = 1),
/// ω̇' = 2 G(ė) ė + 2 G(e) ë = 2 G ë (G is linear in e and G(x) x = 0). The virtual
/// work of the body-frame moment n' is n'ᵀ δπ' with δπ' = 2 G δe, so the generalized
/// inertia force is 2 Gᵀ (J' ω̇' + ω' × J' ω') (Euler's equations about the fixed
/// pivot), and gravity's is 2 Gᵀ (c × m Rᵀ g) with R the world rotation of the body.
/// Only tangent components are physical (the normal one is taken by the multiplier
/// of eᵀe = 1), so the test compares P (M ë − S) and P Q^A with P = I − e eᵀ.
///
/// Catches: a wrong or missing gyroscopic term ω × I ω (it is the only source of the
/// J' ω̇'-independent part), I_w = Rᵀ I R instead of R I Rᵀ (the tensor is non-diagonal
/// and the body frame rotated), a world/body frame mix-up in J_ω, a COM Jacobian that
/// ignores the joint origin, and a sign error in S or Q^A.
#[test]
fn heavy_top_matches_closed_form() {
    let model = compound::compile_str(HEAVY_TOP, "heavy_top.yaml").unwrap();
    assert_eq!((model.nq(), model.nc()), (4, 1));
    let blk = euler_blocks(&model)[0];
    assert_eq!(blk, [0, 1, 2, 3]);
    let mass = 2.5;
    let c = Vector3::new(0.05, -0.03, 0.2);
    let ic = Matrix3::new(
        0.040, 0.004, -0.002, 0.004, 0.052, 0.003, -0.002, 0.003, 0.021,
    );
    let jp = ic + mass * (c.norm_squared() * Matrix3::identity() - c * c.transpose());
    let r0 = nalgebra::Rotation3::from_euler_angles(0.3, -0.5, 0.8).into_inner();
    let t0 = Vector3::new(0.1, -0.2, 0.3);
    let gvec = Vector3::new(0.0, 0.0, -9.81);
    let mut rng = Lcg(0x70B);
    let mut data = Data::new(&model);
    let mut dy = Dynamics::new(&model);
    for trial in 0..50 {
        let (e, ed) = random_e_edot(&mut rng);
        let q: Vec<f64> = e.iter().copied().collect();
        let qd: Vec<f64> = ed.iter().copied().collect();
        dy.update(&model, &mut data, &q, &qd);
        let g = g_mat(&e);
        let r = r0 * lib_r(&e);
        // pose
        let rot = Matrix3::from_fn(|i, j| data.rot[1][i][j]);
        assert!((rot - r).amax() < 1e-14, "body rotation");
        let com = Vector3::from(data.com[1]);
        assert!((com - (t0 + r * c)).amax() < 1e-14, "COM");
        // kinetic energy, v_c from central differences of the library COM (exact:
        // the COM is quadratic in e)
        let hstep = 0.05;
        let mut dp = Data::new(&model);
        let mut dm = Data::new(&model);
        dp.update_values(&model, &axpy(&q, hstep, &qd));
        dm.update_values(&model, &axpy(&q, -hstep, &qd));
        let vc = (Vector3::from(dp.com[1]) - Vector3::from(dm.com[1])) / (2.0 * hstep);
        let wb = 2.0 * g * ed;
        assert!((vc - r * wb.cross(&c)).amax() < 1e-13 * vc.amax().max(1.0));
        let t_ref = 0.5 * mass * vc.norm_squared() + 0.5 * wb.dot(&(ic * wb));
        assert!(
            (dy.kinetic_energy() - t_ref).abs() <= 1e-12 * t_ref,
            "#{trial}: T = {} vs {t_ref}",
            dy.kinetic_energy()
        );
        // M on the tangent space
        let p4 = nalgebra::Matrix4::identity() - e * e.transpose();
        let mc = 4.0 * g.transpose() * jp * g;
        let mlib = nalgebra::Matrix4::from_fn(|i, j| dy.m[(i, j)]);
        assert!(
            (p4 * (mlib - mc) * p4).amax() <= 1e-12 * mc.amax(),
            "#{trial}: P M P = {:?}\nvs P 4GᵀJ'G P = {:?}",
            p4 * mlib * p4,
            p4 * mc * p4
        );
        // equations of motion with a consistent ë (eᵀë = −ėᵀė)
        let mut edd = Vector4::from_iterator(rng.vec(4, 3.0));
        edd -= e * e.dot(&edd);
        edd -= e * ed.norm_squared();
        let slib = Vector4::from_fn(|i, _| dy.velocity_product[i]);
        let lhs = p4 * (mlib * edd - slib);
        let wdot = 2.0 * g * edd;
        let rhs = p4 * (2.0 * g.transpose() * (jp * wdot + wb.cross(&(jp * wb))));
        assert!(
            (lhs - rhs).amax() <= 1e-12 * rhs.amax().max(mc.amax()),
            "#{trial}: P(M ë − S) = {lhs:?} vs Euler {rhs:?}"
        );
        // gravity
        let qalib = Vector4::from_fn(|i, _| dy.qa[i]);
        let qa_ref = p4 * (2.0 * g.transpose() * c.cross(&(mass * r.transpose() * gvec)));
        assert!(
            (p4 * qalib - qa_ref).amax() <= 1e-12 * qa_ref.amax().max(1.0),
            "#{trial}: P Q^A = {:?} vs {qa_ref:?}",
            p4 * qalib
        );
        // S against the Lagrangian of the library's own M (tangent directions)
        let (s_ref, scale) = lagrangian_s(&model, &q, &qd, 1e-5);
        let p = tangent_projector(&model, &q);
        assert!((&p * (&dy.velocity_product - &s_ref)).amax() <= 1e-6 * scale);
    }
}

// ---------------------------------------------------------------------------------
// 5. power identity and energy rate

/// From the Lagrangian form of test 2, q̇ᵀ S = −q̇ᵀ Ṁ q̇ + ½ q̇ᵀ Ṁ q̇ = −½ q̇ᵀ Ṁ q̇ with
/// Ṁ = Σ_k ∂M/∂q_k q̇_k, here one central difference of M along q̇ (independent of
/// test 2's coordinate-wise differences). Then along the curve
/// q(t) = q + t q̇ + ½ t² q̈: d/dt (T + V) = q̇ᵀ M q̈ + ½ q̇ᵀ Ṁ q̇ − q̇ᵀ Q^A
/// = q̇ᵀ (M q̈ − S − Q^A), checked by central differences of the library's T and V.
/// Catches: the overall sign of S (the power identity flips sign), S with a wrong
/// factor (e.g. −Ṁ q̇ alone gives −q̇ᵀṀq̇), Q^A with the wrong sign (the energy rate),
/// and kinetic_energy() not being ½ q̇ᵀ M q̇. It cannot see errors in the gyroscopic
/// term ω × I ω alone (that force does no work: ωᵀ (ω × I ω) = 0); tests 2 and 4 do.
#[test]
fn power_identity_and_energy_rate() {
    let h = 1e-5;
    for (name, model) in load_all() {
        let k = model.nq();
        let mut rng = Lcg(0x5EED_0005 ^ ((k as u64) << 20));
        let mut informative = 0;
        for trial in 0..20 {
            let q = random_q(&model, &mut rng);
            let qd = random_qdot(&model, &q, &mut rng);
            let qdd = rng.vec(k, 2.0);
            let tm = eval(&model, &q, &qd);
            let qdv = DVector::from_column_slice(&qd);
            let mdot = dm_along(&model, &q, &qd, h);
            let lhs = qdv.dot(&tm.s);
            let rhs = -0.5 * qdv.dot(&(&mdot * &qdv));
            let bound = qdv.norm() * tm.s.norm();
            assert!(
                (lhs - rhs).abs() <= 1e-7 * bound.max(1e-300),
                "{name} #{trial}: q̇ᵀS = {lhs:e} vs −½q̇ᵀṀq̇ = {rhs:e}"
            );
            if lhs.abs() > 1e-2 * bound {
                informative += 1;
            }
            // energy rate along q(t) = q + t q̇ + ½ t² q̈, q̇(t) = q̇ + t q̈
            let at = |t: f64| {
                let qt: Vec<f64> = (0..k)
                    .map(|i| q[i] + t * qd[i] + 0.5 * t * t * qdd[i])
                    .collect();
                let qdt: Vec<f64> = (0..k).map(|i| qd[i] + t * qdd[i]).collect();
                let e = eval(&model, &qt, &qdt);
                e.t + e.v
            };
            let rate_fd = (at(h) - at(-h)) / (2.0 * h);
            let qddv = DVector::from_column_slice(&qdd);
            let rate = qdv.dot(&(&tm.m * &qddv - &tm.s - &tm.qa));
            let scale = qdv.norm() * ((&tm.m * &qddv).norm() + tm.s.norm() + tm.qa.norm());
            assert!(
                (rate_fd - rate).abs() <= 1e-7 * scale,
                "{name} #{trial}: d/dt(T+V) = {rate_fd:e} vs q̇ᵀ(Mq̈ − S − Q^A) = {rate:e}"
            );
            // T = ½ q̇ᵀ M q̇
            let t_ref = 0.5 * qdv.dot(&(&tm.m * &qdv));
            assert!((tm.t - t_ref).abs() <= 1e-14 * t_ref.abs().max(1e-300));
        }
        assert!(
            informative >= 10,
            "{name}: q̇ᵀS too often ≈ 0, the sign check is not informative"
        );
    }
}
