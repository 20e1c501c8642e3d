//! The articulated-body factorisation of M⁻¹ (`compound::dynamics::aba`) and the
//! constrained solve through it (`ConstrainedSolve::solve_tree`):
//! - M⁻¹ τ by the factorisation equals the LU solve of M from the CRBA, and M x by
//!   the tree equals the CRBA's M times x, for random τ, x at random states;
//! - the Baumgarte q̈ and λ on the articulated path equal the dense LU of the
//!   augmented matrix (`solve_dense`, the oracle) to 1e-12 relative (1e-10 on the
//!   64-link chains, cond M ≈ 1e7) on the chains of 8…64 links open and closed at the
//!   tip, the Panda and the UR5, and the articulated path is the one that ran, with M
//!   left NaN (not stale) until it is asked for;
//! - models that do not qualify (actuator lengths, Euler parameters) take the matrix
//!   path and still equal the oracle; a massless leaf (D = 0) falls back to the
//!   matrix solve, which still solves the closed chain and reports the open one
//!   singular.

mod common;
use common::*;
use compound::dynamics::aba::Articulated;
use compound::dynamics::forces::Forces;
use compound::dynamics::Dynamics;
use compound::formulation::{BaumgarteSystem, InputSpaceSystem};
use compound::integrate::OdeSystem;
use compound::Model;
use nalgebra::DVector;

fn robot(name: &str) -> Model {
    let path = format!("{}/tests/data/robots/{name}", env!("CARGO_MANIFEST_DIR"));
    compound::load_model(&path).unwrap()
}

/// The qualifying models: the benchmark chains, the Panda, the UR5.
fn qualifying() -> Vec<(String, Model)> {
    let mut v = Vec::new();
    for n in [8, 16, 32, 64] {
        for kind in ["open", "closed"] {
            let name = format!("chain{n}_{kind}.urdf");
            v.push((name.clone(), bench_model(&name)));
        }
    }
    for n in ["panda.urdf", "ur5.urdf"] {
        v.push((n.into(), robot(n)));
    }
    v
}

/// Two backward-stable solves of M x = τ differ by up to about cond(M) ε |x|
/// (measured: 1.5e-17 cond(M) on the chains, cond(M) ≈ 3e3, 6e4, 9e5, 1.5e7 for 8,
/// 16, 32, 64 links): 1e-12, or 2e-17 cond(M) where that is larger (chain16
/// 1.2e-12, chain32 2e-11, chain64 3.5e-10).
fn tolerance(m: &nalgebra::DMatrix<f64>) -> f64 {
    let sv = m.clone().singular_values();
    (2e-17 * sv.max() / sv.min()).max(1e-12)
}

/// The normwise backward error ‖M x − τ‖∞ / (‖M‖∞ ‖x‖∞ + ‖τ‖∞) (Higham, Accuracy
/// and Stability of Numerical Algorithms, 2002, Thm. 7.1), a few ε for a stable solve.
fn backward_error(m: &nalgebra::DMatrix<f64>, x: &DVector<f64>, tau: &DVector<f64>) -> f64 {
    let norm_m = m.abs().column_sum().amax();
    (m * x - tau).amax() / (norm_m * x.amax() + tau.amax())
}

fn random_state(model: &Model, rng: &mut Lcg, trial: usize) -> (Vec<f64>, Vec<f64>) {
    let (q0, _) = compound::analysis::check::initial_configuration(model).unwrap();
    let q = if trial == 0 {
        q0
    } else {
        q0.iter().map(|v| v + rng.range(-0.05, 0.05)).collect()
    };
    (q, rng.vec(model.nq(), 0.8))
}

#[test]
fn factorisation_inverts_the_crba_mass_matrix() {
    let mut rng = Lcg(0xABA);
    for (name, model) in qualifying() {
        let k = model.nq();
        let mut art = Articulated::for_model(&model).expect("qualifies");
        let mut dy = Dynamics::new(&model);
        for trial in 0..5 {
            let (q, qd) = random_state(&model, &mut rng, trial);
            dy.assemble_at(&model, &q, &qd);
            art.factor(&dy.tree)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let tau = DVector::from_vec(rng.vec(k, 1.0));
            let want = dy.m.clone().lu().solve(&tau).unwrap();
            let mut got = tau.as_slice().to_vec();
            art.solve(&mut got);
            let gv = DVector::from_vec(got);
            let e = (&gv - &want).amax() / want.amax().max(1.0);
            let tol = tolerance(&dy.m);
            assert!(
                e <= tol,
                "{name} #{trial}: M⁻¹τ differs by {e:e} (tolerance {tol:e})"
            );
            let eta = backward_error(&dy.m, &gv, &tau);
            assert!(eta <= 1e-14, "{name} #{trial}: backward error {eta:e}");
            assert!(want.amax() > 1e-3, "{name}: vacuous");
            // M x by the tree
            let x = rng.vec(k, 1.0);
            let mut mx = vec![0.0; k];
            art.mass_times(&dy.tree, &x, &mut mx);
            let want = &dy.m * DVector::from_vec(x);
            let e = (DVector::from_vec(mx) - &want).amax() / want.amax().max(1.0);
            assert!(e <= 1e-13, "{name} #{trial}: M x differs by {e:e}");
        }
    }
}

/// The Baumgarte solve on the articulated path (default `small_limit`, and 0 so
/// the 8-link chains, the Panda and the UR5, k + nc ≤ 12, take it too) against
/// the dense LU.
#[test]
fn articulated_solve_equals_the_dense_lu_of_the_augmented_matrix() {
    let mut rng = Lcg(0x5EED);
    for small_limit in [compound::dynamics::constrained::SMALL_KKT, 0] {
        for (name, model) in qualifying() {
            let (k, nc) = (model.nq(), model.nc());
            let forces = Forces {
                elements: vec![Forces::limits_from_model(&model, 100.0, 0.01)],
            };
            let mut sys = BaumgarteSystem::new(&model, &forces);
            sys.solver_mut().small_limit = small_limit;
            let small = k + nc <= small_limit;
            for trial in 0..6 {
                let (q, qd) = random_state(&model, &mut rng, trial);
                let mut qdd = vec![0.0; k];
                sys.acceleration(0.0, &q, &qd, &mut qdd)
                    .unwrap_or_else(|e| panic!("{name} #{trial}: {e}"));
                assert_eq!(sys.used_articulated(), !small, "{name}: the path that ran");
                assert!(!sys.used_dense_fallback(), "{name}");
                let mut t_tree = None;
                if !small {
                    assert!(!sys.dynamics.has_mass_matrix(), "{name}: M not assembled");
                    assert!(sys.dynamics.m.iter().all(|v| v.is_nan()), "{name}: M NaN");
                    t_tree = Some(sys.dynamics.kinetic_energy());
                }
                // M assembled, and the LU oracle on the same right-hand side
                let (f, _, x, lam) = baumgarte_oracle(&model, &mut sys);
                assert!(sys.dynamics.m.iter().all(|v| v.is_finite()));
                if let Some(t_tree) = t_tree {
                    // T without M (½ Σ vᵀ I v over the tree) equals ½ q̇ᵀ M q̇
                    let t_m = sys.dynamics.kinetic_energy();
                    assert!(
                        (t_tree - t_m).abs() <= 1e-12 * t_m.abs().max(1e-3),
                        "{name} #{trial}: T from the tree {t_tree:e}, from M {t_m:e}"
                    );
                    assert!(t_m > 1e-3, "{name}: vacuous T");
                }
                let xs = DVector::from_vec(qdd);
                let e_x = (&xs - &x).amax() / x.amax().max(1.0);
                let e_l = if nc == 0 {
                    0.0
                } else {
                    (&sys.lambda - &lam).amax() / lam.amax().max(1.0)
                };
                let tol = tolerance(&sys.dynamics.m);
                let pl = sys.data.phi_q.transpose() * &sys.lambda;
                let r = (&sys.dynamics.m * &xs + &pl - &f).amax();
                let norm_m = sys.dynamics.m.abs().column_sum().amax();
                let eta = r / (norm_m * xs.amax() + pl.amax() + f.amax());
                assert!(eta <= 1e-14, "{name} #{trial}: backward error {eta:e}");
                assert!(
                    e_x <= tol && e_l <= tol,
                    "{name} (small_limit {small_limit}) #{trial}: q̈ differs by {e_x:e}, λ by {e_l:e}"
                );
                assert!(x.amax() > 1e-3, "{name}: vacuous");
            }
        }
    }
}

/// The input-space RHS on the articulated path equals the one with M assembled
/// (a kinetic-damping element of zero coefficient forces the matrix path).
#[test]
fn input_space_rhs_on_the_articulated_path_equals_the_matrix_path() {
    let mut rng = Lcg(0x1A);
    for name in ["chain16_closed.urdf", "chain64_closed.urdf"] {
        let model = bench_model(name);
        let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
        let none = Forces { elements: vec![] };
        let damped = Forces {
            elements: vec![compound::dynamics::forces::ForceElement::KineticDamping { c: 0.0 }],
        };
        let mut a = InputSpaceSystem::new(&model, &none, &q0);
        let mut b = InputSpaceSystem::new(&model, &damped, &q0);
        let mut x = a.initial_state(&q0, &vec![0.0; model.nq()]);
        let n = model.ny();
        for v in &mut x[n..] {
            *v = rng.range(-0.5, 0.5);
        }
        let (mut da, mut db) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        a.rhs(0.0, &x, &mut da).unwrap();
        b.rhs(0.0, &x, &mut db).unwrap();
        assert!(!a.dynamics.has_mass_matrix() && b.dynamics.has_mass_matrix());
        let scale = db.iter().fold(1.0_f64, |s, v| s.max(v.abs()));
        let e = da
            .iter()
            .zip(&db)
            .fold(0.0_f64, |s, (u, v)| s.max((u - v).abs()))
            / scale;
        assert!(e <= 1e-10, "{name}: ẍ differs by {e:e}");
        assert!(db[n..].iter().any(|v| v.abs() > 1e-3), "{name}: vacuous");
    }
}

/// Actuator lengths (the loader) and Euler parameters (the spatial loop) do not
/// qualify: the matrix path runs and still equals the oracle.
#[test]
fn models_that_do_not_qualify_take_the_matrix_path() {
    for name in ["material_loader.yaml", "spatial_loop.yaml"] {
        let model = load(name);
        assert!(Articulated::for_model(&model).is_none(), "{name}");
    }
    let mut rng = Lcg(9);
    for (name, model) in shipped_models_loaded() {
        let k = model.nq();
        let qualifies = Articulated::for_model(&model).is_some();
        let forces = Forces { elements: vec![] };
        let mut sys = BaumgarteSystem::new(&model, &forces);
        sys.solver_mut().small_limit = 0;
        let (q, qd) = random_state(&model, &mut rng, 1);
        let mut qdd = vec![0.0; k];
        sys.acceleration(0.0, &q, &qd, &mut qdd)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(sys.used_articulated(), qualifies, "{name}");
        assert_eq!(sys.dynamics.has_mass_matrix(), !qualifies, "{name}");
        let (_, _, x, _) = baumgarte_oracle(&model, &mut sys);
        let e = rel_max_diff(&qdd, x.as_slice());
        assert!(e <= 1e-12, "{name}: q̈ differs by {e:e}");
    }
}

/// The last link of a chain made massless: D = 0 at that leaf, so the
/// factorisation fails. Closed at the tip the constrained problem is still regular
/// and the matrix solve gives the oracle's q̈; open, M is singular and the
/// singularity is reported.
#[test]
fn massless_leaf_falls_back_to_the_matrix_solve() {
    for (name, closed) in [("chain16_closed.urdf", true), ("chain16_open.urdf", false)] {
        let mut model = bench_model(name);
        let last = model.bodies.len() - 1;
        model.bodies[last].mass = 0.0;
        model.bodies[last].inertia = [[0.0; 3]; 3];
        let mut art = Articulated::for_model(&model).expect("qualifies");
        let k = model.nq();
        let mut rng = Lcg(5);
        let (q, qd) = random_state(&model, &mut rng, 1);
        let mut dy = Dynamics::new(&model);
        dy.assemble_at(&model, &q, &qd);
        assert!(art.factor(&dy.tree).is_err(), "{name}: D = 0 is caught");
        let forces = Forces { elements: vec![] };
        let mut sys = BaumgarteSystem::new(&model, &forces);
        let mut qdd = vec![0.0; k];
        let r = sys.acceleration(0.0, &q, &qd, &mut qdd);
        assert!(!sys.used_articulated(), "{name}");
        if !closed {
            let e = r.unwrap_err().to_string();
            assert!(e.contains("singular"), "{name}: {e}");
            continue;
        }
        r.unwrap_or_else(|e| panic!("{name}: {e}"));
        let (_, _, x, _) = baumgarte_oracle(&model, &mut sys);
        let e = rel_max_diff(&qdd, x.as_slice());
        assert!(e <= 1e-12, "{name}: q̈ differs by {e:e}");
    }
}
