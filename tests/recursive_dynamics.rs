//! The recursive dynamics (CRBA for M and Q^A, RNEA for S; Featherstone 2008,
//! §6.2 and §5.3) against the former assembly from per-body Jacobians and
//! second-order duals, kept as the oracle (`Dynamics::assemble_from_body_jacobians`):
//! M, S and Q^A equal to 1e-12 (relative to the largest entry of each, at least 1)
//! on every shipped model (YAML and URDF) and on a tree that has every joint kind
//! (revolute and prismatic about oblique axes behind rotated joint frames, fixed,
//! spherical in Euler parameters below a moving body, two branches), at random
//! states.
//!
//! Spherical joints: the oracle differentiates R(e) off the sphere eᵀe = 1 as well,
//! so its Jacobian column along the radial direction e is not a rigid motion; the
//! recursive algorithms use the motion subspace 2E(e), which has none (M e = 0).
//! Only the tangent part is physical, so where a spherical joint is present the test
//! uses unit e and tangent ė and compares P M P, P Q^A and the equations of motion
//! P (M q̈ − S − Q^A) at a consistent q̈ (eᵀq̈ = −ėᵀė, random tangent part), with
//! P = I − e eᵀ on each Euler block. Everything else is compared entry by entry.

mod common;
use common::*;
use compound::dynamics::Dynamics;
use compound::model::JointKind;
use compound::{Data, Model};
use nalgebra::{DMatrix, DVector};

const EVERY_JOINT: &str = r#"
name: every_joint
gravity: [0.3, -1.2, -9.81]
bodies:
  - {name: base, mass: 4.0, com: [0.1, 0.05, 0.2],
     inertia: {matrix: [[0.05, 0.004, -0.002], [0.004, 0.06, 0.003], [-0.002, 0.003, 0.03]]}}
  - {name: slider, mass: 1.5, com: [0.02, -0.03, 0.1], inertia: {principal: [0.01, 0.02, 0.015]}}
  - {name: tool, mass: 0.7, com: [0.0, 0.1, 0.05], inertia: {principal: [0.003, 0.002, 0.004]}}
  - {name: ball, mass: 2.0, com: [0.05, -0.02, 0.3],
     inertia: {matrix: [[0.04, 0.002, 0.001], [0.002, 0.05, -0.003], [0.001, -0.003, 0.02]]}}
  - {name: tip, mass: 0.4, com: [0.1, 0.0, 0.0], inertia: {principal: [0.001, 0.002, 0.002]}}
  - {name: side, mass: 1.1, com: [0.0, 0.2, 0.0], inertia: {principal: [0.02, 0.01, 0.02]}}
joints:
  - {name: j1, type: revolute, parent: ground, child: base,
     origin: {xyz: [0.1, -0.2, 0.3], rpy: [0.3, -0.5, 0.8]}, axis: [0.2, 0.5, 1.0], coordinate: q1}
  - {name: j2, type: prismatic, parent: base, child: slider,
     origin: {xyz: [0.2, 0.1, 0.4], rpy: [-0.4, 0.2, 0.1]}, axis: [1.0, -0.3, 0.4], coordinate: q2}
  - {name: j3, type: fixed, parent: slider, child: tool,
     origin: {xyz: [0.0, 0.3, 0.1], rpy: [0.5, 0.0, -0.3]}}
  - {name: j4, type: spherical, parent: tool, child: ball,
     origin: {xyz: [0.1, 0.2, 0.0], rpy: [0.1, 0.7, -0.2]}, coordinates: [e0, e1, e2, e3],
     initial: [1, 0, 0, 0]}
  - {name: j5, type: revolute, parent: ball, child: tip,
     origin: {xyz: [0.0, 0.0, 0.5]}, axis: [0, 1, 0], coordinate: q5}
  - {name: j6, type: revolute, parent: base, child: side,
     origin: {xyz: [-0.2, 0.0, 0.1], rpy: [0.0, 0.3, 0.0]}, axis: [0, 0, -1], coordinate: q6}
inputs: [q1, q2, e1, e2, e3, q5, q6]
"#;

fn models() -> Vec<(String, Model)> {
    let mut v = shipped_models_loaded();
    v.push((
        "every_joint".into(),
        compound::compile_str(EVERY_JOINT, "every_joint.yaml").unwrap(),
    ));
    v
}

fn random_state(model: &Model, rng: &mut Lcg) -> (Vec<f64>, Vec<f64>) {
    let mut q: Vec<f64> = model
        .q_guess
        .iter()
        .map(|v| v + rng.range(-0.5, 0.5))
        .collect();
    for j in model
        .joints
        .iter()
        .filter(|j| j.kind == JointKind::Spherical)
    {
        let n = j.coords.iter().map(|c| q[c.0] * q[c.0]).sum::<f64>().sqrt();
        for c in &j.coords {
            q[c.0] /= n;
        }
    }
    let mut qd = rng.vec(model.nq(), 1.5);
    for b in euler_blocks(model) {
        let d: f64 = b.iter().map(|&i| q[i] * qd[i]).sum();
        for i in b {
            qd[i] -= d * q[i];
        }
    }
    (q, qd)
}

fn euler_blocks(model: &Model) -> Vec<[usize; 4]> {
    model
        .joints
        .iter()
        .filter(|j| j.kind == JointKind::Spherical)
        .map(|j| [j.coords[0].0, j.coords[1].0, j.coords[2].0, j.coords[3].0])
        .collect()
}

/// P = I − e eᵀ on every Euler block, and a consistent q̈ (eᵀq̈ = −ėᵀė per block).
fn projector_and_consistent_qdd(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    rng: &mut Lcg,
) -> (DMatrix<f64>, DVector<f64>) {
    let k = model.nq();
    let mut p = DMatrix::identity(k, k);
    let mut qdd = DVector::from_vec(rng.vec(k, 2.0));
    for b in euler_blocks(model) {
        let d: f64 = b.iter().map(|&i| q[i] * qdd[i]).sum();
        let v2: f64 = b.iter().map(|&i| qd[i] * qd[i]).sum();
        for &i in &b {
            qdd[i] -= (d + v2) * q[i];
            for &j in &b {
                p[(i, j)] -= q[i] * q[j];
            }
        }
    }
    (p, qdd)
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.amax().max(1.0)
}

fn max_abs_v(v: &DVector<f64>) -> f64 {
    v.amax().max(1.0)
}

#[test]
fn recursive_terms_equal_body_jacobian_assembly_on_every_model() {
    let mut rng = Lcg(0xC7BA);
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut fast = Dynamics::new(&model);
        let mut oracle = Dynamics::new(&model);
        let mut worst = [0.0f64; 3];
        for trial in 0..40 {
            let (q, qd) = random_state(&model, &mut rng);
            data.update_jacobians(&model, &q);
            data.update_second_order(&model, &q, &qd);
            oracle.assemble_from_body_jacobians(&model, &data, &qd);
            fast.assemble_at(&model, &q, &qd);
            let (p, qdd) = projector_and_consistent_qdd(&model, &q, &qd, &mut rng);
            let eom = |d: &Dynamics| &p * (&d.m * &qdd - &d.velocity_product - &d.qa);
            let em = (&p * (&fast.m - &oracle.m) * &p).amax() / max_abs(&oracle.m);
            let es = if euler_blocks(&model).is_empty() {
                (&fast.velocity_product - &oracle.velocity_product).amax()
                    / max_abs_v(&oracle.velocity_product)
            } else {
                (eom(&fast) - eom(&oracle)).amax() / max_abs_v(&eom(&oracle))
            };
            let eq = (&p * (&fast.qa - &oracle.qa)).amax() / max_abs_v(&oracle.qa);
            assert!(
                em <= 1e-12 && es <= 1e-12 && eq <= 1e-12,
                "{name} #{trial}: M {em:e}, S {es:e}, Q^A {eq:e}\nM fast {}\nM oracle {}\nS fast {}\nS oracle {}",
                fast.m, oracle.m, fast.velocity_product, oracle.velocity_product
            );
            // the comparison is not vacuous
            assert!(
                oracle.m.amax() > 1e-6 && oracle.velocity_product.amax() > 1e-9,
                "{name}"
            );
            worst = [worst[0].max(em), worst[1].max(es), worst[2].max(eq)];
        }
        eprintln!(
            "{name}: worst M {:.1e}, S {:.1e}, Q^A {:.1e}",
            worst[0], worst[1], worst[2]
        );
    }
}

/// Branch structure: M_ij = 0 exactly where i and j lie on different branches of
/// the tree or one of them is an actuator length (the loader's q3).
#[test]
fn mass_matrix_zero_across_branches_and_for_actuator_lengths() {
    let model = compound::compile_str(EVERY_JOINT, "every_joint.yaml").unwrap();
    let mut dy = Dynamics::new(&model);
    let mut rng = Lcg(7);
    let (q, qd) = random_state(&model, &mut rng);
    dy.assemble_at(&model, &q, &qd);
    let idx = |n: &str| model.coordinates.iter().position(|c| c.name == n).unwrap();
    // q6 (side branch) against the spherical and tip coordinates of the other branch
    for other in ["q2", "e0", "e1", "e2", "e3", "q5"] {
        assert_eq!(dy.m[(idx("q6"), idx(other))], 0.0, "q6 / {other}");
    }
    assert!(dy.m[(idx("q6"), idx("q1"))].abs() > 1e-6);
    let loader = load("material_loader.yaml");
    let mut dy = Dynamics::new(&loader);
    dy.assemble_at(&loader, &loader.q_guess, &vec![0.3; loader.nq()]);
    let q3 = loader
        .coordinates
        .iter()
        .position(|c| c.name == "q3")
        .unwrap();
    for j in 0..loader.nq() {
        assert_eq!((dy.m[(q3, j)], dy.m[(j, q3)]), (0.0, 0.0));
    }
    assert_eq!((dy.velocity_product[q3], dy.qa[q3]), (0.0, 0.0));
}

/// `Dynamics::assemble` reuses the body poses, joint columns, velocities and
/// accelerations of `Data`'s derivative passes when they were computed at the same
/// (q, q̇), and recomputes them otherwise: on every model, at random states, M, S
/// and Q^A equal those of `assemble_at` (which computes everything itself) to 1e-12
/// relative, with Data up to date, with its second-order pass along another q̇, with
/// its passes at another q (while `data.q` is still q), and on the tree-jet path.
/// How a case brings `Data` into its state before `assemble`.
type Prepare<'a> = dyn Fn(&mut Data) + 'a;

#[test]
fn assemble_from_data_equals_assemble_at_fresh_or_stale() {
    let mut rng = Lcg(0x5EED);
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut reuse = Dynamics::new(&model);
        let mut fresh = Dynamics::new(&model);
        for trial in 0..10 {
            let (q, qd) = random_state(&model, &mut rng);
            let (q2, qd2) = random_state(&model, &mut rng);
            fresh.assemble_at(&model, &q, &qd);
            let cases: [(&str, &Prepare); 4] = [
                ("up to date", &|d: &mut Data| {
                    d.update_kinematic_jacobians(&model, &q);
                    d.update_second_order(&model, &q, &qd);
                }),
                ("second order along another q̇", &|d: &mut Data| {
                    d.update_kinematic_jacobians(&model, &q);
                    d.update_second_order(&model, &q, &qd2);
                }),
                ("passes at another q", &|d: &mut Data| {
                    d.update_kinematic_jacobians(&model, &q);
                    d.update_second_order(&model, &q2, &qd);
                }),
                ("tree jets", &|d: &mut Data| {
                    d.set_derivative_path(compound::model::data::DerivativePath::TreeJets);
                    d.update_jacobians(&model, &q);
                    d.update_second_order(&model, &q, &qd);
                    d.set_derivative_path(compound::model::data::DerivativePath::Columns);
                }),
            ];
            for (case, prepare) in cases {
                prepare(&mut data);
                assert_eq!(data.q.as_slice(), &q[..]);
                reuse.assemble(&model, &data, &qd);
                let em = (&reuse.m - &fresh.m).amax() / max_abs(&fresh.m);
                let es = (&reuse.velocity_product - &fresh.velocity_product).amax()
                    / max_abs_v(&fresh.velocity_product);
                let eq = (&reuse.qa - &fresh.qa).amax() / max_abs_v(&fresh.qa);
                assert!(
                    em <= 1e-12 && es <= 1e-12 && eq <= 1e-12,
                    "{name} #{trial} ({case}): M {em:e}, S {es:e}, Q^A {eq:e}"
                );
                assert!(fresh.m.amax() > 1e-6, "{name}");
            }
        }
    }
}

/// A random unit quaternion's rotation and a random symmetric positive definite
/// inertia (B Bᵀ + 0.01 1, entries of either sign off the diagonal).
fn random_rotation_and_inertia(rng: &mut Lcg) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let e = rng.vec(4, 1.0);
    let n = e.iter().map(|x| x * x).sum::<f64>().sqrt();
    let r = compound::math::euler_parameters(&[e[0] / n, e[1] / n, e[2] / n, e[3] / n]);
    let b: Vec<f64> = rng.vec(9, 0.5);
    let mut i = [[0.0; 3]; 3];
    for (a, row) in i.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| b[3 * a + k] * b[3 * c + k]).sum::<f64>();
            if a == c {
                *x += 0.01;
            }
        }
    }
    (r, i)
}

/// The symmetric product `spatial::rotate_symmetric` (six unique entries) equals
/// the dense R I Rᵀ of two matrix products to 1e-14 relative to the largest entry,
/// and is exactly symmetric, on random rotations and inertias.
#[test]
fn symmetric_rotation_of_inertia_equals_dense_product() {
    use compound::math::{mat_mul, spatial::rotate_symmetric, transpose};
    let mut rng = Lcg(41);
    for _ in 0..200 {
        let (r, i) = random_rotation_and_inertia(&mut rng);
        let dense = mat_mul(&mat_mul(&r, &i), &transpose(&r));
        let got = rotate_symmetric(&r, &i);
        let scale = dense.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
        for a in 0..3 {
            for c in 0..3 {
                let err = (got[a][c] - dense[a][c]).abs() / scale;
                assert!(err < 1e-14, "({a}, {c}): {} vs {}", got[a][c], dense[a][c]);
                assert_eq!(got[a][c], got[c][a]);
            }
        }
    }
}

/// `Inertia::from_body` (six unique entries of Ī = I_c + m(|c|² 1 − c cᵀ)) against
/// the dense parallel-axis sum written entry by entry, and `Inertia::weight`
/// against `Inertia::apply` of the pure translation (0, g): 1e-14 relative.
#[test]
fn spatial_inertia_from_body_and_weight_equal_dense_forms() {
    use compound::math::spatial::{Inertia, Motion};
    let mut rng = Lcg(43);
    for _ in 0..200 {
        let (_, ic) = random_rotation_and_inertia(&mut rng);
        let m = rng.range(0.1, 5.0);
        let c = rng.vec(3, 2.0);
        let c = [c[0], c[1], c[2]];
        let got = Inertia::from_body(m, &c, &ic);
        let cc: f64 = c.iter().map(|x| x * x).sum();
        let scale = got
            .ibar
            .iter()
            .flatten()
            .fold(0.0_f64, |s, x| s.max(x.abs()));
        for a in 0..3 {
            assert!((got.h[a] - m * c[a]).abs() <= 1e-15 * m * c[a].abs());
            for b in 0..3 {
                let delta = if a == b { cc } else { 0.0 };
                let want = ic[a][b] + m * (delta - c[a] * c[b]);
                assert!((got.ibar[a][b] - want).abs() / scale < 1e-14, "({a}, {b})");
            }
        }
        let g = rng.vec(3, 10.0);
        let g = [g[0], g[1], g[2]];
        let (w, want) = (got.weight(&g), got.apply(&Motion::translation(g)));
        let fs = want
            .n
            .iter()
            .chain(&want.f)
            .fold(0.0_f64, |s, x| s.max(x.abs()));
        for a in 0..3 {
            assert!((w.n[a] - want.n[a]).abs() / fs < 1e-14);
            assert!((w.f[a] - want.f[a]).abs() / fs < 1e-14);
        }
    }
}

/// A machine moving in the coordinate plane normal to axis `n`, written in plane
/// coordinates (u, v, w = the normal) and mapped to the world by (i, j) = (n + 1,
/// n + 2) mod 3: a revolute joint about +e_n behind a frame turned about e_n, a
/// prismatic one along an oblique in-plane axis, a fixed joint turned about e_n, a
/// revolute one about −e_n, a second branch and a distance loop between the
/// branches; general 3-D body inertias and points off the plane. `tilt` turns the
/// fixed joint's frame by that angle about an in-plane axis as well.
fn machine_in_plane(n: usize, tilt: f64) -> String {
    let (i, j) = ((n + 1) % 3, (n + 2) % 3);
    let v = |u: f64, v: f64, w: f64| {
        let mut x = [0.0; 3];
        (x[i], x[j], x[n]) = (u, v, w);
        format!("[{}, {}, {}]", x[0], x[1], x[2])
    };
    let turn = |a: f64| {
        let mut r = [0.0; 3];
        r[n] = a;
        r[i] += tilt;
        format!("[{}, {}, {}]", r[0], r[1], r[2])
    };
    let no_tilt = |a: f64| {
        let mut r = [0.0; 3];
        r[n] = a;
        format!("[{}, {}, {}]", r[0], r[1], r[2])
    };
    format!(
        r#"
name: plane_{n}
gravity: {g}
bodies:
  - {{name: a, mass: 2.0, com: {c1}, points: {{P: {p1}}},
     inertia: {{matrix: [[0.05, 0.004, -0.002], [0.004, 0.06, 0.003], [-0.002, 0.003, 0.03]]}}}}
  - {{name: b, mass: 1.5, com: {c2}, inertia: {{principal: [0.01, 0.02, 0.015]}}}}
  - {{name: c, mass: 0.7, com: {c3}, inertia: {{principal: [0.003, 0.002, 0.004]}}}}
  - {{name: d, mass: 1.1, com: {c4}, points: {{T: {p4}}},
     inertia: {{matrix: [[0.02, -0.001, 0.002], [-0.001, 0.01, 0.001], [0.002, 0.001, 0.02]]}}}}
  - {{name: e, mass: 0.9, com: {c5}, points: {{E: {p5}}}, inertia: {{principal: [0.01, 0.01, 0.02]}}}}
joints:
  - {{name: j1, type: revolute, parent: ground, child: a,
     origin: {{xyz: {o1}, rpy: {r1}}}, axis: {en}, coordinate: q1}}
  - {{name: j2, type: prismatic, parent: a, child: b,
     origin: {{xyz: {o2}, rpy: {r2}}}, axis: {ax2}, coordinate: q2}}
  - {{name: j3, type: fixed, parent: b, child: c, origin: {{xyz: {o3}, rpy: {r3}}}}}
  - {{name: j4, type: revolute, parent: c, child: d, origin: {{xyz: {o4}}}, axis: {men}, coordinate: q3}}
  - {{name: j5, type: revolute, parent: ground, child: e, origin: {{xyz: {o5}}}, axis: {en}, coordinate: q4}}
constraints:
  - {{name: link, type: distance, a: {{body: d, point: T}}, b: {{body: e, point: E}}, length: 0.9}}
inputs: [q1, q2, q3]
outputs:
  - {{name: tip_u, point: {{body: d, point: T}}, component: {comp}}}
"#,
        g = v(0.3, -9.81, 0.0),
        c1 = v(0.3, 0.05, 0.1),
        p1 = v(0.6, 0.0, 0.2),
        c2 = v(0.02, -0.03, 0.1),
        c3 = v(0.0, 0.1, -0.05),
        c4 = v(0.2, 0.0, 0.0),
        p4 = v(0.5, 0.1, 0.05),
        c5 = v(0.0, 0.3, 0.0),
        p5 = v(0.0, 0.6, 0.0),
        o1 = v(0.1, -0.2, 0.3),
        r1 = no_tilt(0.8),
        o2 = v(0.6, 0.1, 0.0),
        r2 = no_tilt(-0.4),
        ax2 = v(0.6, 0.8, 0.0),
        o3 = v(0.0, 0.3, 0.1),
        r3 = turn(0.5),
        o4 = v(0.1, 0.2, 0.0),
        o5 = v(1.2, 0.0, 0.0),
        en = v(0.0, 0.0, 1.0),
        men = v(0.0, 0.0, -1.0),
        comp = ["x", "y", "z"][i],
    )
}

/// Which models are planar ([`Model::plane`]): the x–y machines and chains are, a
/// machine with a joint about a horizontal axis, a spatial loop or a spherical
/// joint is not, the generated machines of [`machine_in_plane`] are in their plane,
/// and not when one joint frame is tilted by 1e-9 rad out of it.
#[test]
fn planar_models_are_detected_exactly() {
    for n in [
        "material_loader.yaml",
        "material_loader.urdf",
        "four_bar.yaml",
    ] {
        assert_eq!(load(n).plane, Some(2), "{n} moves in the x–y plane");
    }
    for n in ["chain16_closed.urdf", "chain64_open.urdf", "fourbar.urdf"] {
        assert_eq!(bench_model(n).plane, Some(2), "{n} moves in the x–y plane");
    }
    for n in [
        "excavator.yaml",
        "forestry_crane.urdf",
        "spatial_loop.yaml",
        "arm7.urdf",
    ] {
        assert_eq!(load(n).plane, None, "{n} is spatial");
    }
    let every = compound::compile_str(EVERY_JOINT, "every_joint.yaml").unwrap();
    assert_eq!(every.plane, None);
    for n in 0..3 {
        let m = compound::compile_str(&machine_in_plane(n, 0.0), "plane.yaml").unwrap();
        assert_eq!(m.plane, Some(n), "plane {n}");
        let t = compound::compile_str(&machine_in_plane(n, 1e-9), "tilted.yaml").unwrap();
        assert_eq!(t.plane, None, "plane {n}, tilted");
    }
    let src = std::fs::read_to_string(model_path("four_bar.yaml")).unwrap();
    // the four-bar with its first pivot about −z is still planar
    let flipped = src.replacen("axis: [0, 0, 1]", "axis: [0, 0, -1]", 1);
    let flipped = compound::compile_str(&flipped, "flipped.yaml").unwrap();
    assert_eq!(flipped.plane, Some(2));
}

/// The planar forms of the tree and derivative passes give the general forms'
/// numbers to the last bit on every planar model (the shipped ones, benchmark chains
/// and the machines of [`machine_in_plane`] in all three planes), at random states:
/// M, S and Q^A fresh and from `Data`, and `Data`'s Φ_q, s_q, Φ''[q̇, q̇] and
/// s''[q̇, q̇] (the column jets and second-order duals in planar forms).
#[test]
fn planar_tree_passes_equal_the_general_ones_to_the_bit() {
    let mut rng = Lcg(0x9A1A);
    let mut planar: Vec<(String, Model)> = shipped_models_loaded()
        .into_iter()
        .filter(|(_, m)| m.plane.is_some())
        .collect();
    for n in ["chain16_closed.urdf", "chain8_open.urdf", "fourbar.urdf"] {
        planar.push((n.into(), bench_model(n)));
    }
    for n in 0..3 {
        let m = compound::compile_str(&machine_in_plane(n, 0.0), "plane.yaml").unwrap();
        planar.push((format!("plane {n}"), m));
    }
    assert!(
        planar.len() >= 9,
        "{:?}",
        planar.iter().map(|p| &p.0).collect::<Vec<_>>()
    );
    for (name, model) in planar {
        assert!(model.plane.is_some(), "{name}");
        let mut general = model.clone();
        general.plane = None;
        let (mut dp, mut dg) = (Dynamics::new(&model), Dynamics::new(&general));
        let (mut data_p, mut data_g) = (Data::new(&model), Data::new(&general));
        for trial in 0..8 {
            let (q, qd) = random_state(&model, &mut rng);
            dp.assemble_at(&model, &q, &qd);
            dg.assemble_at(&general, &q, &qd);
            let bits = |a: &[f64], b: &[f64], what: &str| {
                let same = a
                    .iter()
                    .zip(b)
                    .all(|(x, y)| x.to_bits() == y.to_bits() || x == y);
                assert!(
                    same,
                    "{name} #{trial} {what}: planar {a:?} vs general {b:?}"
                );
            };
            bits(dp.m.as_slice(), dg.m.as_slice(), "M (fresh)");
            bits(
                dp.velocity_product.as_slice(),
                dg.velocity_product.as_slice(),
                "S",
            );
            bits(dp.qa.as_slice(), dg.qa.as_slice(), "Q^A");
            // through Data (joint columns, velocities and accelerations of Data)
            for (data, m) in [(&mut data_p, &model), (&mut data_g, &general)] {
                data.update_kinematic_jacobians(m, &q);
                data.update_second_order(m, &q, &qd);
            }
            bits(data_p.phi_q.as_slice(), data_g.phi_q.as_slice(), "Φ_q");
            bits(data_p.s_q.as_slice(), data_g.s_q.as_slice(), "s_q");
            bits(
                data_p.phi_dd.as_slice(),
                data_g.phi_dd.as_slice(),
                "Φ''[q̇, q̇]",
            );
            bits(data_p.s_dd.as_slice(), data_g.s_dd.as_slice(), "s''[q̇, q̇]");
            dp.assemble(&model, &data_p, &qd);
            dg.assemble(&general, &data_g, &qd);
            bits(dp.m.as_slice(), dg.m.as_slice(), "M (from Data)");
            bits(
                dp.velocity_product.as_slice(),
                dg.velocity_product.as_slice(),
                "S (Data)",
            );
            assert!(
                max_abs(&dp.m) > 1e-3 && max_abs_v(&dp.velocity_product) > 1e-9,
                "{name}"
            );
        }
    }
}
