//! The sparse forward-mode passes of `Data::update_jacobians` and
//! `Data::update_kinematic_jacobians` (jets propagated only through the bodies that
//! depend on the seeded chunk and that the rows name; entries written only inside
//! each row's dependency set, `compound::model::sparsity`) against the former dense
//! passes kept as the oracle (`Data::update_jacobians_dense`): Φ, r, s, Φ_q, r_q,
//! s_q, J_v and J_ω equal to 1e-12 (relative to the largest entry, at least 1) on
//! every shipped model, the benchmark chains (up to 64 links, 8 chunks) and a tree
//! with a loop between two branches and a coordinate output, at random states.
//! The dependency sets are checked too: the dense oracle is exactly zero outside them.
//!
//! The column-seeded passes (body jet poses built from the joint motion columns,
//! `compound::model::columns`) are checked the same way, first and second order
//! (Φ''[q̇, q̇], s''[q̇, q̇], Φ_q q̇, s_q q̇ and the per-body J̇_v q̇, J̇_ω q̇, v_com, ω of
//! `Data::update_second_order` against the dense second-order dual pass
//! `Data::update_second_order_dense`), at random states with random q̇, on the same
//! models plus a prismatic chain (general axes, a fixed joint, a rotation output)
//! and a chain with a spherical joint whose first chunk goes through the columns
//! and whose second through the tree jets.

mod common;
use common::*;
use compound::{Data, Model};
use nalgebra::DMatrix;

/// Two branches of four links each closed by a pin between their tips, an output
/// on one branch and a coordinate output: rows that depend on some chunks and not
/// on others, bodies that no row names (the spur).
const BRANCHES: &str = r#"
name: branches
gravity: [0, -9.81, 0]
bodies:
  - {name: a1, mass: 1.0, com: [0.5, 0, 0], inertia: {ixx: 0.01, iyy: 0.08, izz: 0.08}}
  - {name: a2, mass: 1.0, com: [0.5, 0, 0], inertia: {ixx: 0.01, iyy: 0.08, izz: 0.08}, points: {mid: [1, 0, 0]}}
  - {name: a3, mass: 1.0, com: [0.5, 0, 0], inertia: {ixx: 0.01, iyy: 0.08, izz: 0.08}}
  - {name: a4, mass: 1.0, com: [0.5, 0, 0], inertia: {ixx: 0.01, iyy: 0.08, izz: 0.08}, points: {ta: [1, 0, 0]}}
  - {name: b1, mass: 1.0, com: [0.5, 0, 0], inertia: {ixx: 0.01, iyy: 0.08, izz: 0.08}}
  - {name: b2, mass: 1.0, com: [0.5, 0, 0], inertia: {ixx: 0.01, iyy: 0.08, izz: 0.08}}
  - {name: b3, mass: 1.0, com: [0.5, 0, 0], inertia: {ixx: 0.01, iyy: 0.08, izz: 0.08}}
  - {name: b4, mass: 1.0, com: [0.5, 0, 0], inertia: {ixx: 0.01, iyy: 0.08, izz: 0.08}, points: {tb: [1, 0, 0]}}
  - {name: spur, mass: 0.5, com: [0.2, 0, 0], inertia: {ixx: 0.01, iyy: 0.02, izz: 0.02}}
joints:
  - {name: ja1, type: revolute, parent: ground, child: a1, axis: [0, 0, 1], coordinate: qa1, initial: 0.3}
  - {name: ja2, type: revolute, parent: a1, child: a2, origin: {xyz: [1, 0, 0]}, axis: [0, 0, 1], coordinate: qa2, initial: 0.2}
  - {name: ja3, type: revolute, parent: a2, child: a3, origin: {xyz: [1, 0, 0]}, axis: [0, 0, 1], coordinate: qa3, initial: 0.2}
  - {name: ja4, type: revolute, parent: a3, child: a4, origin: {xyz: [1, 0, 0]}, axis: [0, 0, 1], coordinate: qa4, initial: 0.2}
  - {name: jb1, type: revolute, parent: ground, child: b1, origin: {xyz: [3, 0, 0]}, axis: [0, 0, 1], coordinate: qb1, initial: 2.8}
  - {name: jb2, type: revolute, parent: b1, child: b2, origin: {xyz: [1, 0, 0]}, axis: [0, 0, 1], coordinate: qb2, initial: -0.2}
  - {name: jb3, type: revolute, parent: b2, child: b3, origin: {xyz: [1, 0, 0]}, axis: [0, 0, 1], coordinate: qb3, initial: -0.2}
  - {name: jb4, type: revolute, parent: b3, child: b4, origin: {xyz: [1, 0, 0]}, axis: [0, 0, 1], coordinate: qb4, initial: -0.2}
  - {name: js, type: revolute, parent: a1, child: spur, origin: {xyz: [0.5, 0, 0]}, axis: [0, 1, 0], coordinate: qs}
constraints:
  - {name: pin, type: coincident, planar: true, a: {body: a4, point: ta}, b: {body: b4, point: tb}}
inputs: [qa1, qa2, qa3, qb1, qb2, qb3, qs]
outputs:
  - {name: x_mid, point: {body: a2, point: mid}, component: x}
  - {name: qs_out, coordinate: qs}
"#;

/// Revolute and prismatic joints about general axes, a fixed joint, a distance
/// closure and a rotation output: the column formulas for prismatic joints and
/// rotated joint frames.
const PRISMATIC: &str = r#"
name: prismatic_chain
gravity: [0, 0, -9.81]
bodies:
  - {name: b1, mass: 1.0, com: [0.1, 0, 0.2], inertia: {principal: [0.01, 0.02, 0.03]}}
  - {name: b2, mass: 1.0, com: [0.2, 0.1, 0], inertia: {principal: [0.01, 0.02, 0.03]}}
  - {name: b3, mass: 1.0, com: [0, 0.3, 0.1], inertia: {principal: [0.01, 0.02, 0.03]}, points: {p3: [0.3, 0.2, 0.1]}}
  - {name: b4, mass: 1.0, com: [0.1, 0.1, 0.1], inertia: {principal: [0.01, 0.02, 0.03]}}
  - {name: b5, mass: 1.0, com: [0.2, 0, 0.1], inertia: {principal: [0.01, 0.02, 0.03]}, points: {tip: [0.4, -0.1, 0.2]}}
joints:
  - {name: j1, type: revolute, parent: ground, child: b1, origin: {xyz: [0.1, 0.2, 0.3], rpy: [0.2, -0.3, 0.4]}, axis: [0.3, 0.5, 1.0], coordinate: q1, initial: 0.3}
  - {name: j2, type: prismatic, parent: b1, child: b2, origin: {xyz: [0.2, 0.1, 0.4], rpy: [-0.4, 0.2, 0.1]}, axis: [1.0, -0.3, 0.4], coordinate: q2, initial: 0.5}
  - {name: j3, type: revolute, parent: b2, child: b3, origin: {xyz: [0.5, 0, 0]}, axis: [0, 1, 0], coordinate: q3, initial: -0.4}
  - {name: j4, type: fixed, parent: b3, child: b4, origin: {xyz: [0.0, 0.3, 0.1], rpy: [0.5, 0.0, -0.3]}}
  - {name: j5, type: prismatic, parent: b4, child: b5, origin: {xyz: [0.1, 0, 0.2], rpy: [0.1, 0.7, -0.2]}, axis: [0, 0, 1], coordinate: q5, initial: 0.2}
constraints:
  - {name: bar, type: distance, a: {body: b5, point: tip}, b: {body: b3, point: p3}, length: 0.7}
inputs: [q1, q2, q3]
outputs:
  - {name: tip_y, point: {body: b5, point: tip}, component: y}
  - {rotation: {body: b5, axis: [0.2, 0.3, 1.0]}}
"#;

/// Nine revolute links (the first chunk of eight coordinates) and a spherical joint
/// at the end (coordinates 9…12, the second chunk), a distance closure from the ball
/// to the ground and an output on link 5.
fn spherical_chain() -> String {
    let mut s = String::from("name: spherical_chain\ngravity: [0, -9.81, 0]\nbodies:\n");
    for i in 1..=9 {
        s += &format!(
            "  - {{name: l{i}, mass: 1.0, com: [0.5, 0, 0], inertia: {{principal: [0.01, 0.08, 0.08]}}, points: {{e{i}: [1, 0.1, 0.05]}}}}\n"
        );
    }
    s += "  - {name: ball, mass: 2.0, com: [0.1, 0.2, 0.3], inertia: {principal: [0.04, 0.05, 0.02]}, points: {bp: [0.3, -0.2, 0.4]}}\n";
    s += "joints:\n";
    for i in 1..=9 {
        let parent = if i == 1 {
            "ground".to_string()
        } else {
            format!("l{}", i - 1)
        };
        let x = if i == 1 { 0.0 } else { 1.0 };
        let axis = if i % 3 == 0 { "[0, 1, 0]" } else { "[0, 0, 1]" };
        s += &format!(
            "  - {{name: j{i}, type: revolute, parent: {parent}, child: l{i}, origin: {{xyz: [{x}, 0, 0]}}, axis: {axis}, coordinate: q{i}, initial: 0.2}}\n"
        );
    }
    s += "  - {name: js, type: spherical, parent: l9, child: ball, origin: {xyz: [1, 0, 0], rpy: [0.1, 0.7, -0.2]}, coordinates: [e0, e1, e2, e3], initial: [0.9, 0.3, -0.2, 0.1]}\n";
    s += "constraints:\n";
    s += "  - {name: bar, type: distance, a: {body: ball, point: bp}, b: {body: ground, point: origin}, length: 5.0}\n";
    s += "inputs: [q1, q2, q3, q4, q5, q6, q7, q8, q9, e1, e2]\n";
    s += "outputs:\n  - {name: y5, point: {body: l5, point: e5}, component: y}\n";
    s
}

fn models() -> Vec<(String, Model)> {
    let mut v = shipped_models_loaded();
    for n in [
        "chain16_closed.urdf",
        "chain64_closed.urdf",
        "chain64_open.urdf",
        "fourbar.urdf",
    ] {
        v.push((n.into(), bench_model(n)));
    }
    v.push((
        "branches".into(),
        compound::compile_str(BRANCHES, "branches.yaml").unwrap(),
    ));
    v.push((
        "prismatic".into(),
        compound::compile_str(PRISMATIC, "prismatic.yaml").unwrap(),
    ));
    v.push((
        "spherical_chain".into(),
        compound::compile_str(&spherical_chain(), "spherical_chain.yaml")
            .unwrap_or_else(|e| panic!("{e}")),
    ));
    v
}

/// q0 perturbed by ±0.4, Euler parameters normalised: on the sphere |e| = 1 the
/// angular-velocity Jacobian of a body below a spherical joint is the same whether
/// taken from the columns (ω_j) or as vee(∂R/∂q_j Rᵀ) of the jets (the oracle);
/// off the sphere R(e) is not a rotation and only the latter is defined that way.
fn random_q(model: &Model, rng: &mut Lcg) -> Vec<f64> {
    let mut q: Vec<f64> = model
        .q_guess
        .iter()
        .map(|v| v + rng.range(-0.4, 0.4))
        .collect();
    for j in &model.joints {
        if j.kind == compound::model::JointKind::Spherical {
            let n = j.coords.iter().map(|c| q[c.0] * q[c.0]).sum::<f64>().sqrt();
            for c in &j.coords {
                q[c.0] /= n;
            }
        }
    }
    q
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    (a - b).amax() / b.amax().max(1.0)
}

#[test]
fn sparse_jacobian_passes_equal_the_dense_oracle() {
    let mut rng = Lcg(0x5BA5E);
    for (name, model) in models() {
        let mut sparse = Data::new(&model);
        let mut kin = Data::new(&model);
        let mut dense = Data::new(&model);
        let mut tree = Data::new(&model);
        tree.set_derivative_path(compound::model::data::DerivativePath::TreeJets);
        for trial in 0..10 {
            let q = random_q(&model, &mut rng);
            sparse.update_jacobians(&model, &q);
            kin.update_kinematic_jacobians(&model, &q);
            dense.update_jacobians_dense(&model, &q);
            tree.update_jacobians(&model, &q);
            let pairs = [
                ("phi_q (tree jets)", &tree.phi_q, &dense.phi_q),
                ("s_q (tree jets)", &tree.s_q, &dense.s_q),
                ("jw (tree jets)", &tree.jw, &dense.jw),
                ("phi_q", &sparse.phi_q, &dense.phi_q),
                ("r_q", &sparse.r_q, &dense.r_q),
                ("s_q", &sparse.s_q, &dense.s_q),
                ("jv", &sparse.jv, &dense.jv),
                ("jw", &sparse.jw, &dense.jw),
                ("phi_q (kinematic)", &kin.phi_q, &dense.phi_q),
                ("r_q (kinematic)", &kin.r_q, &dense.r_q),
                ("s_q (kinematic)", &kin.s_q, &dense.s_q),
            ];
            for (what, a, b) in pairs {
                let e = rel(a, b);
                assert!(e <= 1e-12, "{name} #{trial}: {what} differs by {e:e}");
            }
            for (what, a, b) in [
                ("phi", &sparse.phi, &dense.phi),
                ("r", &sparse.r, &dense.r),
                ("s", &sparse.s, &dense.s),
                ("phi (kinematic)", &kin.phi, &dense.phi),
                ("s (kinematic)", &kin.s, &dense.s),
            ] {
                let e = (a - b).amax() / b.amax().max(1.0);
                assert!(
                    a.is_empty() || e <= 1e-12,
                    "{name} #{trial}: {what} differs by {e:e}"
                );
            }
            for b in 1..model.bodies.len() {
                for a in 0..3 {
                    let (x, y) = (sparse.com[b][a], dense.com[b][a]);
                    assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{name}: com");
                }
            }
            // The dependency sets hold: the dense oracle is zero outside them.
            let (nc, n) = (model.nc(), model.ny());
            let deps = &sparse.sparsity.row_coords;
            for col in 0..model.nq() {
                for row in 0..nc + n + model.nz() {
                    let v = if row < nc {
                        dense.phi_q[(row, col)]
                    } else if row < nc + n {
                        dense.r_q[(row - nc, col)]
                    } else {
                        dense.s_q[(row - nc - n, col)]
                    };
                    assert!(
                        v == 0.0 || deps[row].contains(&col),
                        "{name}: row {row} depends on coordinate {col} outside its set {:?}",
                        deps[row]
                    );
                }
            }
        }
        // not vacuous
        assert!(
            dense.phi_q.is_empty() || dense.phi_q.amax() > 1e-3,
            "{name}"
        );
    }
}

/// The branched model's dependency sets and named bodies, by hand.
#[test]
fn dependency_sets_of_a_branched_loop() {
    let model = compound::compile_str(BRANCHES, "branches.yaml").unwrap();
    let data = Data::new(&model);
    let sp = &data.sparsity;
    let c = |n: &str| model.coordinates.iter().position(|c| c.name == n).unwrap();
    let mut pin: Vec<usize> = ["qa1", "qa2", "qa3", "qa4", "qb1", "qb2", "qb3", "qb4"]
        .iter()
        .map(|n| c(n))
        .collect();
    pin.sort_unstable();
    assert_eq!(sp.row_coords[0], pin);
    assert_eq!(sp.row_coords[1], pin);
    let (nc, n) = (model.nc(), model.ny());
    let mut mid = vec![c("qa1"), c("qa2")];
    mid.sort_unstable();
    assert_eq!(sp.row_coords[nc + n], mid);
    assert_eq!(sp.row_coords[nc + n + 1], vec![c("qs")]);
    let body = |n: &str| model.bodies.iter().position(|b| b.name == n).unwrap();
    assert!(!sp.named[body("spur")], "no row names the spur");
    assert!(sp.named[body("a3")] && sp.named[body("b1")]);
}

/// max |a − b| / max(1, max |b|) over two slices of 3-vectors.
/// Largest |a − b| relative to the largest |b| (at least 1); infinite if an entry
/// of `a` is not finite (`f64::max` alone would skip a NaN).
fn rel3(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    if a.iter().flatten().any(|x| !x.is_finite()) {
        return f64::INFINITY;
    }
    let scale = b.iter().flatten().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Second order: `update_second_order` (velocities and accelerations from the
/// columns, dual poses only for the bodies the rows read) against the dense
/// second-order dual pass, at random states with random q̇, to 1e-12 relative to
/// the largest entry of each quantity (at least 1).
#[test]
fn second_order_pass_equals_the_dense_oracle() {
    let mut rng = Lcg(0x2D2D);
    for (name, model) in models() {
        let mut sparse = Data::new(&model);
        let mut dense = Data::new(&model);
        let mut moved = 0.0f64;
        for trial in 0..6 {
            let q = random_q(&model, &mut rng);
            let qd = rng.vec(model.nq(), 1.5);
            // trials 1, 4 reuse the poses and columns of a kinematic Jacobian pass at
            // the same q (no body terms wanted: they are NaN); trials 2, 5 those of the
            // pass with body Jacobians; trials 0, 3 compute their own
            let kinematic_only = trial % 3 == 1;
            if kinematic_only {
                sparse.update_kinematic_jacobians(&model, &q);
            } else if trial % 3 == 2 {
                sparse.update_jacobians(&model, &q);
            }
            sparse.update_second_order(&model, &q, &qd);
            dense.update_second_order_dense(&model, &q, &qd);
            for (what, a, b) in [
                ("phi_dd", &sparse.phi_dd, &dense.phi_dd),
                ("phi_d", &sparse.phi_d, &dense.phi_d),
                ("r_dd", &sparse.r_dd, &dense.r_dd),
                ("s_dd", &sparse.s_dd, &dense.s_dd),
                ("s_d", &sparse.s_d, &dense.s_d),
            ] {
                let e = if a.is_empty() {
                    0.0
                } else {
                    (a - b).amax() / b.amax().max(1.0)
                };
                assert!(e <= 1e-12, "{name} #{trial}: {what} differs by {e:e}");
            }
            for (what, a, b) in [
                ("jv_dot_a", &sparse.jv_dot_a, &dense.jv_dot_a),
                ("jw_dot_a", &sparse.jw_dot_a, &dense.jw_dot_a),
                ("v_com", &sparse.v_com, &dense.v_com),
                ("omega", &sparse.omega, &dense.omega),
            ] {
                if kinematic_only && !sparse.sparsity.spherical {
                    let nan = a.iter().flatten().all(|x| x.is_nan());
                    assert!(nan, "{name} #{trial}: {what} should be NaN (not wanted)");
                    continue;
                }
                let e = rel3(a, b);
                assert!(e <= 1e-12, "{name} #{trial}: {what} differs by {e:e}");
            }
            moved = moved.max(dense.phi_dd.amax()).max(dense.s_dd.amax());
        }
        // not vacuous: the second derivatives are not all zero
        assert!(
            model.nc() + model.nz() == 0 || moved > 1e-2,
            "{name}: second derivatives {moved:e}"
        );
    }
}

/// Which path each model takes: without spherical joints every chunk is built
/// from the columns (the 64-link chain too); the spherical chain mixes a column
/// chunk and a tree-jet chunk, and its second order is the dense pass.
#[test]
fn column_path_is_taken_where_it_applies() {
    for (name, model) in models() {
        let d = Data::new(&model);
        let sp = &d.sparsity;
        let spherical = model
            .joints
            .iter()
            .any(|j| j.kind == compound::model::JointKind::Spherical);
        assert_eq!(sp.spherical, spherical, "{name}");
        if !spherical {
            assert!(sp.column_chunk.iter().all(|&c| c), "{name}");
        }
    }
    let m = bench_model("chain64_closed.urdf");
    let d = Data::new(&m);
    assert_eq!(d.sparsity.column_chunk, vec![true; 8]);
    // the pin names the tip link and a ground point: two bodies read, not 65
    assert!(d.sparsity.direct.len() <= 2, "{:?}", d.sparsity.direct);
    let m = compound::compile_str(&spherical_chain(), "spherical_chain.yaml").unwrap();
    let d = Data::new(&m);
    assert_eq!(d.sparsity.column_chunk, vec![true, false]);
}

/// A Jacobian pass reuses the poses of a value pass at the same q (the chart's
/// Newton iteration ends so) and never those of another q: after values at q1, a
/// second-order pass at q2 (which rewrites the poses) and then a Jacobian pass at
/// q1, every value and derivative equals that of a fresh `Data` at q1, exactly;
/// the same after values at q1 and the Jacobian pass at q1 directly.
#[test]
fn jacobian_pass_reuses_poses_of_the_same_q_only() {
    let mut rng = Lcg(0xC0FFEE);
    for (name, model) in models() {
        let (q1, q2) = (random_q(&model, &mut rng), random_q(&model, &mut rng));
        let a: Vec<f64> = (0..model.nq()).map(|_| rng.range(-1.0, 1.0)).collect();
        let mut fresh = Data::new(&model);
        fresh.update_jacobians(&model, &q1);
        for detour in [false, true] {
            let mut d = Data::new(&model);
            d.update_values(&model, &q1);
            if detour {
                d.update_second_order(&model, &q2, &a);
            }
            d.update_jacobians(&model, &q1);
            let what = format!("{name} (detour through q2: {detour})");
            assert_eq!(d.phi, fresh.phi, "{what}: Φ");
            assert_eq!(d.s, fresh.s, "{what}: s");
            assert_eq!(d.phi_q, fresh.phi_q, "{what}: Φ_q");
            assert_eq!(d.s_q, fresh.s_q, "{what}: s_q");
            assert_eq!(d.jv, fresh.jv, "{what}: J_v");
            assert_eq!(d.jw, fresh.jw, "{what}: J_ω");
            assert_eq!(d.com, fresh.com, "{what}: centres of mass");
        }
    }
}

/// With the output rows off (`Data::set_output_rows(false)`), every pass gives Φ,
/// Φ_q, Φ'', Φ_q q̇ and r, r_q, r'' bit-identical to the passes with all rows, on
/// every model (the spherical chain's tree chunk included), and leaves s and its
/// derivatives as the last full pass left them; switched back on, the next pass
/// computes them again, equal to a fresh `Data`.
#[test]
fn constraint_rows_alone_equal_the_full_passes_and_keep_the_outputs() {
    let mut rng = Lcg(0x0C05);
    for (name, model) in models() {
        let k = model.nq();
        let (q1, q2) = (random_q(&model, &mut rng), random_q(&model, &mut rng));
        let qd = rng.vec(k, 1.0);
        let mut full = Data::new(&model);
        let mut lean = Data::new(&model);
        // a full pass at q1, then constraint rows only at q2
        for d in [&mut full, &mut lean] {
            d.update_kinematic_jacobians(&model, &q1);
            d.update_second_order(&model, &q1, &qd);
        }
        let kept = (lean.s.clone(), lean.s_q.clone(), lean.s_dd.clone());
        lean.set_output_rows(false);
        for pass in 0..3 {
            match pass {
                0 => {
                    full.update_values(&model, &q2);
                    lean.update_values(&model, &q2);
                }
                1 => {
                    full.update_kinematic_jacobians(&model, &q2);
                    lean.update_kinematic_jacobians(&model, &q2);
                }
                _ => {
                    full.update_jacobians(&model, &q2);
                    lean.update_jacobians(&model, &q2);
                    full.update_second_order(&model, &q2, &qd);
                    lean.update_second_order(&model, &q2, &qd);
                }
            }
            let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x == y);
            assert!(
                same(full.phi.as_slice(), lean.phi.as_slice()),
                "{name} #{pass}: Φ"
            );
            assert_eq!(full.r, lean.r, "{name} #{pass}: r");
            assert_eq!(full.r_q, lean.r_q, "{name} #{pass}: r_q");
            assert_eq!(full.r_dd, lean.r_dd, "{name} #{pass}: r''");
            if pass > 0 {
                assert!(
                    same(full.phi_q.as_slice(), lean.phi_q.as_slice()),
                    "{name}: Φ_q"
                );
            }
            if pass == 2 {
                assert!(
                    same(full.phi_dd.as_slice(), lean.phi_dd.as_slice()),
                    "{name}: Φ''"
                );
                assert!(
                    same(full.phi_d.as_slice(), lean.phi_d.as_slice()),
                    "{name}: Φ_q q̇"
                );
            }
        }
        if !lean.sparsity.spherical {
            assert_eq!(lean.s, kept.0, "{name}: s is kept");
            assert_eq!(lean.s_q, kept.1, "{name}: s_q is kept");
            assert_eq!(lean.s_dd, kept.2, "{name}: s'' is kept");
            if model.nz() > 0 && q1 != q2 {
                assert_ne!(full.s, kept.0, "{name}: vacuous, s did not move");
            }
        }
        lean.set_output_rows(true);
        lean.update_kinematic_jacobians(&model, &q2);
        lean.update_second_order(&model, &q2, &qd);
        let mut fresh = Data::new(&model);
        fresh.update_kinematic_jacobians(&model, &q2);
        fresh.update_second_order(&model, &q2, &qd);
        assert_eq!(lean.s, fresh.s, "{name}: s again");
        assert_eq!(lean.s_q, fresh.s_q, "{name}: s_q again");
        assert_eq!(lean.r_q, fresh.r_q, "{name}: r_q again");
        assert_eq!(lean.s_dd, fresh.s_dd, "{name}: s'' again");
    }
}
