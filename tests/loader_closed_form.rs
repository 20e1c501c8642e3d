//! The loader's Φ, r, s and Φ_q against the closed form of Eqs. 3.1–3.3 as
//! corrected in docs/equations.md (boom direction e(q4) = (cos q4, sin q4); the lift
//! cylinder runs A1–A3; inputs (q1, q2, q3, q5, q6)).

mod common;
use common::*;
use compound::Data;

const L3: f64 = 2.0;
const S_A2A3: f64 = 1.0;
const S_D1D2: f64 = 0.5;

fn l_cd() -> f64 {
    (0.8275f64.powi(2) + 0.25).sqrt()
}

/// Φ(q) (Eq. 3.2 corrected), from the point positions of Eq. 3.1.
fn phi_closed(q: &[f64]) -> [f64; 2] {
    let (c4, s4) = (q[3].cos(), q[3].sin());
    let a1 = [q[0], 0.0];
    let a2 = [q[0], q[1]];
    let a3 = [a2[0] + S_A2A3 * c4, a2[1] + S_A2A3 * s4];
    let b1 = [a2[0] + q[4] * c4, a2[1] + q[4] * s4];
    let c = [b1[0] + q[5] * c4, b1[1] + q[5] * s4];
    let b2 = [b1[0] + L3 * c4, b1[1] + L3 * s4];
    let th = q[3] + q[6];
    let d2 = [b2[0] - th.sin() * S_D1D2, b2[1] + th.cos() * S_D1D2];
    let n2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
    [
        0.5 * (n2(a3, a1) - q[2] * q[2]),
        0.5 * (n2(d2, c) - l_cd().powi(2)),
    ]
}

/// Φ_q derived by hand from Φ1 = ½(1 + q2² + 2 q2 sin q4 − q3²) and
/// Φ2 = ½((L3 − q6)² + s² − 2 s (L3 − q6) sin q7 − L_CD²), s = s_D1D2.
fn phi_q_closed(q: &[f64]) -> [[f64; 7]; 2] {
    let (q2, q3, q4, q6, q7) = (q[1], q[2], q[3], q[5], q[6]);
    [
        [0.0, q2 + q4.sin(), -q3, q2 * q4.cos(), 0.0, 0.0, 0.0],
        [
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -(L3 - q6) + S_D1D2 * q7.sin(),
            -S_D1D2 * (L3 - q6) * q7.cos(),
        ],
    ]
}

/// s(q), Eq. 3.3.
fn s_closed(q: &[f64]) -> [f64; 3] {
    [
        q[0] + (q[4] + L3) * q[3].cos(),
        q[1] + (q[4] + L3) * q[3].sin(),
        q[6],
    ]
}

fn check_at(model: &compound::Model, data: &mut Data, q: &[f64]) {
    data.update_jacobians(model, q);
    let phi = phi_closed(q);
    let phi_q = phi_q_closed(q);
    let s = s_closed(q);
    for i in 0..2 {
        assert!(
            (data.phi[i] - phi[i]).abs() < 1e-12,
            "Φ{} = {} vs {}",
            i + 1,
            data.phi[i],
            phi[i]
        );
        for j in 0..7 {
            assert!(
                (data.phi_q[(i, j)] - phi_q[i][j]).abs() < 1e-12,
                "Φ_q[{i},{j}] = {} vs {} at {q:?}",
                data.phi_q[(i, j)],
                phi_q[i][j]
            );
        }
    }
    for i in 0..3 {
        assert!(
            (data.s[i] - s[i]).abs() < 1e-12,
            "s{} = {} vs {}",
            i + 1,
            data.s[i],
            s[i]
        );
    }
    let y = [q[0], q[1], q[2], q[4], q[5]];
    for i in 0..5 {
        assert_eq!(data.r[i], y[i]);
    }
    // the values pass agrees with the Jacobian pass
    let mut d2 = Data::new(model);
    d2.update_values(model, q);
    assert!((d2.phi.clone() - data.phi.clone()).norm() < 1e-15);
    assert!((d2.s.clone() - data.s.clone()).norm() < 1e-15);
}

#[test]
fn loader_matches_closed_form_at_q0_and_random_configurations() {
    let model = load("material_loader.yaml");
    assert_eq!(
        (model.nq(), model.ny(), model.nz(), model.nc(), model.nv()),
        (7, 5, 3, 2, 2)
    );
    assert_eq!(
        model.coordinate_names(),
        ["q1", "q2", "q3", "q4", "q5", "q6", "q7"]
    );
    let q0 = [0.0, 2.0, 5f64.sqrt(), 0.0, 0.5, 1.1725, 0.0];
    for (a, b) in model.q_guess.iter().zip(&q0) {
        assert_eq!(a, b);
    }
    let mut data = Data::new(&model);
    check_at(&model, &mut data, &q0);
    assert!(data.phi.norm() < 1e-12, "|Φ(q0)| = {}", data.phi.norm());
    assert!((data.s[0] - 2.5).abs() < 1e-15 && (data.s[1] - 2.0).abs() < 1e-15);
    let mut rng = Lcg(7);
    for _ in 0..50 {
        let q: Vec<f64> = q0.iter().map(|v| v + rng.range(-0.8, 0.8)).collect();
        check_at(&model, &mut data, &q);
    }
}
