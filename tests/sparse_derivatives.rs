//! The sparse forward-mode passes of `Data::update_jacobians` and
//! `Data::update_kinematic_jacobians` (jets propagated only through the bodies that
//! depend on the seeded chunk and that the rows name; entries written only inside
//! each row's dependency set, `compound::model::sparsity`) against the former dense
//! passes kept as the oracle (`Data::update_jacobians_dense`): Φ, r, s, Φ_q, r_q,
//! s_q, J_v and J_ω equal to 1e-12 (relative to the largest entry, at least 1) on
//! every shipped model, the benchmark chains (up to 64 links, 8 chunks) and a tree
//! with a loop between two branches and a coordinate output, at random states.
//! The dependency sets are checked too: the dense oracle is exactly zero outside them.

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
    v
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
        for trial in 0..10 {
            let q: Vec<f64> = model
                .q_guess
                .iter()
                .map(|v| v + rng.range(-0.4, 0.4))
                .collect();
            sparse.update_jacobians(&model, &q);
            kin.update_kinematic_jacobians(&model, &q);
            dense.update_jacobians_dense(&model, &q);
            let pairs = [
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
