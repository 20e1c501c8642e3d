//! Every shipped model, 50 random configurations: Jacobians and second directional
//! derivatives from dual numbers agree with central finite differences (relative
//! 1e-6) and between two scalar types to 1e-12.

mod common;
use common::*;
use compound::kinematics::maps::{body_poses, com_position, stacked};
use compound::math::Pose;
use compound::{Data, Model};
use num_dual::{Dual64, HyperDual64};

fn f_stacked(model: &Model, q: &[f64]) -> Vec<f64> {
    let n = model.nc() + model.ny() + model.nz();
    let mut out = vec![0.0; n];
    let mut poses = vec![Pose::identity(); model.bodies.len()];
    stacked(model, q, &mut poses, &mut out);
    out
}

fn jacobian_rows(d: &Data) -> Vec<Vec<f64>> {
    let k = d.q.len();
    let mut rows = Vec::new();
    for m in [&d.phi_q, &d.r_q, &d.s_q] {
        for i in 0..m.nrows() {
            rows.push((0..k).map(|j| m[(i, j)]).collect());
        }
    }
    rows
}

/// World rotation and COM of every body, f64.
fn body_state(model: &Model, q: &[f64]) -> (Vec<[[f64; 3]; 3]>, Vec<[f64; 3]>) {
    let mut poses = vec![Pose::identity(); model.bodies.len()];
    body_poses(model, q, &mut poses);
    let com = (0..model.bodies.len())
        .map(|b| com_position(model, &poses, b))
        .collect();
    (poses.iter().map(|p| p.rot).collect(), com)
}

fn check_model(name: &str) {
    let model = load(name);
    let k = model.nq();
    let mut data = Data::new(&model);
    let mut rng = Lcg(0xC0FFEE ^ name.len() as u64);
    let h = 1e-6;
    let h2 = 1e-4;
    let nb = model.bodies.len();
    for trial in 0..50 {
        let mut q: Vec<f64> = model
            .q_guess
            .iter()
            .map(|v| v + rng.range(-0.5, 0.5))
            .collect();
        // Angular velocity is defined on the Euler-parameter sphere eᵀe = 1, where R(e)
        // is a rotation: normalise each spherical joint's parameters.
        for j in &model.joints {
            if j.kind == compound::model::JointKind::Spherical {
                let n: f64 = j.coords.iter().map(|c| q[c.0] * q[c.0]).sum::<f64>().sqrt();
                for c in &j.coords {
                    q[c.0] /= n;
                }
            }
        }
        let a = rng.vec(k, 1.0);
        data.update_jacobians(&model, &q);
        let jac = jacobian_rows(&data);
        let jv = data.jv.clone();
        let jw = data.jw.clone();
        // --- Jacobians vs central differences
        for j in 0..k {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[j] += h;
            qm[j] -= h;
            let (fp, fm) = (f_stacked(&model, &qp), f_stacked(&model, &qm));
            for (i, row) in jac.iter().enumerate() {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!(
                    rel_err(row[j], fd) < 1e-6,
                    "{name} trial {trial}: d f{i}/dq{j} = {} vs FD {fd}",
                    row[j]
                );
            }
            let ((rp, cp), (rm, cm)) = (body_state(&model, &qp), body_state(&model, &qm));
            let (r0, _) = body_state(&model, &q);
            for b in 0..nb {
                for ax in 0..3 {
                    let fd = (cp[b][ax] - cm[b][ax]) / (2.0 * h);
                    assert!(
                        rel_err(jv[(3 * b + ax, j)], fd) < 1e-6,
                        "{name}: J_v body {b}"
                    );
                }
                // ω_j = vee(skew(dR/dq_j Rᵀ)) (exactly skew when the direction is tangent)
                let mut w = [[0.0; 3]; 3];
                for r in 0..3 {
                    for c in 0..3 {
                        for l in 0..3 {
                            w[r][c] += (rp[b][r][l] - rm[b][r][l]) / (2.0 * h) * r0[b][c][l];
                        }
                    }
                }
                let om = [
                    0.5 * (w[2][1] - w[1][2]),
                    0.5 * (w[0][2] - w[2][0]),
                    0.5 * (w[1][0] - w[0][1]),
                ];
                for ax in 0..3 {
                    assert!(
                        rel_err(jw[(3 * b + ax, j)], om[ax]) < 1e-6,
                        "{name}: J_ω body {b} axis {ax}: {} vs {}",
                        jw[(3 * b + ax, j)],
                        om[ax]
                    );
                }
            }
        }
        // --- second directional derivatives: Dual2 pass vs FD of the Jacobian pass along a
        data.update_second_order(&model, &q, &a);
        let dd: Vec<f64> = data
            .phi_dd
            .iter()
            .chain(data.r_dd.iter())
            .chain(data.s_dd.iter())
            .copied()
            .collect();
        let jva = data.jv_dot_a.clone();
        let jwa = data.jw_dot_a.clone();
        let mut dp = Data::new(&model);
        let mut dm = Data::new(&model);
        let qp: Vec<f64> = q.iter().zip(&a).map(|(x, y)| x + h2 * y).collect();
        let qm: Vec<f64> = q.iter().zip(&a).map(|(x, y)| x - h2 * y).collect();
        dp.update_jacobians(&model, &qp);
        dm.update_jacobians(&model, &qm);
        let (jp, jm) = (jacobian_rows(&dp), jacobian_rows(&dm));
        let scale: f64 = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        for i in 0..dd.len() {
            let ja: f64 = (0..k).map(|j| (jp[i][j] - jm[i][j]) * a[j]).sum::<f64>() / (2.0 * h2);
            assert!(
                rel_err(dd[i], ja) / scale.max(1.0) < 1e-6,
                "{name}: f{i}''[a,a] = {} vs FD {ja}",
                dd[i]
            );
        }
        for b in 0..nb {
            for ax in 0..3 {
                let fv: f64 = (0..k)
                    .map(|j| (dp.jv[(3 * b + ax, j)] - dm.jv[(3 * b + ax, j)]) * a[j])
                    .sum::<f64>()
                    / (2.0 * h2);
                let fw: f64 = (0..k)
                    .map(|j| (dp.jw[(3 * b + ax, j)] - dm.jw[(3 * b + ax, j)]) * a[j])
                    .sum::<f64>()
                    / (2.0 * h2);
                assert!(
                    rel_err(jva[b][ax], fv) < 1e-6,
                    "{name}: J̇_v a body {b}: {} vs {fv}",
                    jva[b][ax]
                );
                assert!(
                    rel_err(jwa[b][ax], fw) < 1e-6,
                    "{name}: J̇_ω a body {b}: {} vs {fw}",
                    jwa[b][ax]
                );
                // velocities from the second-order pass agree with J a
                let jva_: f64 = (0..k).map(|j| jv[(3 * b + ax, j)] * a[j]).sum();
                assert!((data.v_com[b][ax] - jva_).abs() < 1e-12);
            }
        }
        // --- between scalar types: chunked D8 vs Dual64 column by column; Dual2 vs HyperDual
        let n = dd.len();
        let mut poses1 = vec![Pose::<Dual64>::identity(); nb];
        let mut out1 = vec![Dual64::from(0.0); n];
        for j in 0..k {
            let qd: Vec<Dual64> = q
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    if i == j {
                        Dual64::from(v).derivative()
                    } else {
                        Dual64::from(v)
                    }
                })
                .collect();
            stacked(&model, &qd, &mut poses1, &mut out1);
            for i in 0..n {
                assert!(
                    (out1[i].eps - jac[i][j]).abs() < 1e-12 * jac[i][j].abs().max(1.0),
                    "{name}: D8 vs Dual64"
                );
            }
        }
        let qh: Vec<HyperDual64> = q
            .iter()
            .zip(&a)
            .map(|(&v, &d)| HyperDual64::new(v, d, d, 0.0))
            .collect();
        let mut posesh = vec![Pose::<HyperDual64>::identity(); nb];
        let mut outh = vec![HyperDual64::from(0.0); n];
        stacked(&model, &qh, &mut posesh, &mut outh);
        for i in 0..n {
            assert!(
                (outh[i].eps1eps2 - dd[i]).abs() < 1e-12 * dd[i].abs().max(1.0),
                "{name}: Dual2 vs HyperDual f{i}: {} vs {}",
                dd[i],
                outh[i].eps1eps2
            );
            assert!(
                (outh[i].re - f_stacked(&model, &q)[i]).abs() < 1e-15 * outh[i].re.abs().max(1.0)
            );
        }
    }
}

#[test]
fn all_shipped_models_derivatives() {
    let models = shipped_models();
    assert!(
        models.len() >= 5,
        "expected the five shipped models, got {models:?}"
    );
    for m in &models {
        check_model(m);
    }
}
