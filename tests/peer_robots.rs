//! Two real arm geometries against Pinocchio 4.1 (values shipped as test data in
//! tests/data/robots/, made by its `generate.py` with Pinocchio's `crba`,
//! `nonLinearEffects` and `aba`): a UR5 (6 revolute joints, standard DH) and a
//! Franka Emika Panda (7 revolute joints in modified DH, a hand and two prismatic
//! fingers: 9 coordinates), at 6 random states each.
//!
//! In the paper's sign convention M q̈ = S + Q^A + P (S the velocity-dependent
//! force, Q^A the applied force, here gravity), so Pinocchio's bias force
//! C(q, q̇)q̇ + g(q) is −(S + Q^A), its gravity torque g(q) is −Q^A, and its forward
//! dynamics with τ = 0 is compound's Baumgarte acceleration (no constraints).
//! Tolerances relative to the largest entry of each quantity (at least 1): M, the
//! bias force and the gravity torque 1e-12, q̈ 1e-10 (it goes through a solve).

mod common;
use compound::dynamics::forces::Forces;
use compound::dynamics::Dynamics;
use compound::formulation::BaumgarteSystem;
use compound::Model;
use serde_json::Value;
use std::path::PathBuf;

fn data_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/robots")
        .join(name)
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Compound's coordinate index of each of Pinocchio's joints.
fn permutation(model: &Model, joints: &Value) -> Vec<usize> {
    let names = model.coordinate_names();
    joints
        .as_array()
        .unwrap()
        .iter()
        .map(|j| {
            let j = j.as_str().unwrap();
            names
                .iter()
                .position(|n| n == j)
                .unwrap_or_else(|| panic!("joint {j} not a coordinate"))
        })
        .collect()
}

fn check_robot(robot: &str) {
    let model = compound::load_model(data_path(&format!("{robot}.urdf")))
        .unwrap_or_else(|e| panic!("{robot}: {e}"));
    let text = std::fs::read_to_string(data_path(&format!("{robot}_pinocchio.json"))).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let perm = permutation(&model, &reference["joints"]);
    let k = model.nq();
    assert_eq!(
        perm.len(),
        k,
        "{robot}: every coordinate is a Pinocchio joint"
    );
    let forces = Forces::default();
    let mut dy = Dynamics::new(&model);
    let mut bs = BaumgarteSystem::new(&model, &forces);
    let states = reference["states"].as_array().unwrap();
    assert!(states.len() >= 6);
    let mut worst = [0.0f64; 4];
    for (i, st) in states.iter().enumerate() {
        let (qp, vp) = (vector(&st["q"]), vector(&st["v"]));
        let (mut q, mut qd) = (vec![0.0; k], vec![0.0; k]);
        for (a, &c) in perm.iter().enumerate() {
            q[c] = qp[a];
            qd[c] = vp[a];
        }
        dy.assemble_at(&model, &q, &qd);
        // M, entry by entry in Pinocchio's order
        let m_ref: Vec<f64> = st["M"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(vector)
            .collect();
        let m_ours: Vec<f64> = (0..k)
            .flat_map(|a| (0..k).map(move |b| (a, b)))
            .map(|(a, b)| dy.m[(perm[a], perm[b])])
            .collect();
        let em = rel(&m_ours, &m_ref);
        let pick = |v: &dyn Fn(usize) -> f64| -> Vec<f64> { perm.iter().map(|&c| v(c)).collect() };
        let nle = pick(&|c| -(dy.velocity_product[c] + dy.qa[c]));
        let en = rel(&nle, &vector(&st["nle"]));
        let g = pick(&|c| -dy.qa[c]);
        let eg = rel(&g, &vector(&st["gravity_torque"]));
        let mut qdd = vec![0.0; k];
        bs.acceleration(0.0, &q, &qd, &mut qdd)
            .unwrap_or_else(|e| panic!("{robot} #{i}: {e}"));
        let ea = rel(&pick(&|c| qdd[c]), &vector(&st["aba"]));
        assert!(
            em <= 1e-12 && en <= 1e-12 && eg <= 1e-12 && ea <= 1e-10,
            "{robot} state #{i}: M {em:.2e}, bias force {en:.2e}, gravity {eg:.2e}, q̈ {ea:.2e}"
        );
        // not vacuous: the velocity terms and gravity are of order one
        assert!(vector(&st["nle"]).iter().any(|x| x.abs() > 0.1), "{robot}");
        worst = [
            worst[0].max(em),
            worst[1].max(en),
            worst[2].max(eg),
            worst[3].max(ea),
        ];
    }
    eprintln!(
        "{robot}: worst relative differences to Pinocchio: M {:.1e}, C q̇ + g {:.1e}, g {:.1e}, q̈ {:.1e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

#[test]
fn ur5_dynamics_equal_pinocchio() {
    check_robot("ur5");
}

#[test]
fn panda_dynamics_equal_pinocchio() {
    check_robot("panda");
}
