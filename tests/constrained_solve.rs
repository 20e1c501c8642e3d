//! The structured constrained solve of the Baumgarte DAE
//! (`compound::dynamics::constrained`: Cholesky of M + ρΦ_qᵀΦ_q and the Schur
//! complement of the constraints) against the former dense LU of the augmented
//! matrix [M Φ_qᵀ; Φ_q 0], kept as the oracle (`ConstrainedSolve::solve_dense`):
//! q̈ and λ equal to 1e-12 (relative to the largest entry, at least 1) on every
//! shipped model — the loader, whose M is singular (massless cylinder length q3),
//! and the Euler-parameter models, whose M has no radial inertia — and on the
//! benchmark chains and the Panda and UR5 (open trees: M itself factored, the
//! Panda's two finger branches by the branch-sparse LᵀL), at random states; the
//! structured path, not the fallback, is the one that ran. And a force blow-up is reported as such, naming the
//! coordinate, not as a singular M.

mod common;
use common::*;
use compound::dynamics::constrained::SMALL_KKT;
use compound::dynamics::forces::Forces;
use compound::formulation::BaumgarteSystem;
use compound::Model;
use nalgebra::DVector;

fn models() -> Vec<(String, Model)> {
    let mut v = shipped_models_loaded();
    for n in [
        "chain8_closed.urdf",
        "chain64_closed.urdf",
        "chain16_open.urdf",
        "fourbar.urdf",
    ] {
        v.push((n.into(), bench_model(n)));
    }
    // Open trees without constraints: M itself is factored, the Panda (two finger
    // branches) by the branch-sparse LᵀL, the UR5 (a chain) densely.
    for n in ["panda.urdf", "ur5.urdf"] {
        let path = format!("{}/tests/data/robots/{n}", env!("CARGO_MANIFEST_DIR"));
        v.push((n.into(), compound::load_model(&path).unwrap()));
    }
    v
}

/// Both paths: the default (small machines eliminate the augmented matrix with
/// partial pivoting, `SMALL_KKT`) and the structured solve forced on every model
/// (`small_limit = 0`).
#[test]
fn structured_solve_equals_the_dense_lu_of_the_augmented_matrix() {
    for small_limit in [SMALL_KKT, 0] {
        solves_equal_the_dense_lu(small_limit);
    }
}

fn solves_equal_the_dense_lu(small_limit: usize) {
    let mut rng = Lcg(0x5C4);
    for (name, model) in models() {
        let (k, nc) = (model.nq(), model.nc());
        let name = format!("{name} (small_limit {small_limit})");
        let forces = Forces {
            elements: vec![Forces::limits_from_model(&model, 100.0, 0.01)],
        };
        let mut sys = BaumgarteSystem::new(&model, &forces);
        sys.solver_mut().small_limit = small_limit;
        let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
        let mut worst = 0.0f64;
        for trial in 0..10 {
            let q: Vec<f64> = if trial == 0 {
                q0.clone()
            } else {
                q0.iter().map(|v| v + rng.range(-0.05, 0.05)).collect()
            };
            let qd = rng.vec(k, 0.8);
            let mut qdd = vec![0.0; k];
            sys.acceleration(0.0, &q, &qd, &mut qdd)
                .unwrap_or_else(|e| panic!("{name} #{trial}: {e}"));
            assert!(
                !sys.used_dense_fallback(),
                "{name} #{trial}: fell back to the LU"
            );
            // the right-hand side the system solved, rebuilt (M assembled if the
            // articulated-body path left it out), and the LU oracle's solution
            let (f, g, x, lam) = baumgarte_oracle(&model, &mut sys);
            let res = |xx: &DVector<f64>, ll: &DVector<f64>| {
                (&sys.dynamics.m * xx + sys.data.phi_q.transpose() * ll - &f).amax()
                    + (&sys.data.phi_q * xx - &g).amax()
            };
            let xs = DVector::from_vec(qdd.clone());
            let (r_s, r_d) = (res(&xs, &sys.lambda), res(&x, &lam));
            // Both solves are backward stable: the structured residual is as small as
            // the LU's (relative to |f|), or, for the articulated-body solve (which
            // does not use this M, rounded by the CRBA, but the tree's), a normwise
            // backward error ‖r‖ / (‖M‖ ‖x‖) of a few ε (the Panda's fingers at 1e4
            // rad/s², ‖M‖ ‖x‖ = 3e4 against |f| = 2e2).
            let scale = if sys.used_articulated() {
                sys.dynamics.m.abs().column_sum().amax() * xs.amax()
            } else {
                0.0
            };
            assert!(
                r_s <= 20.0 * r_d + 1e-14 * f.amax().max(1.0).max(scale),
                "{name} #{trial}: residual {r_s:e} against the LU's {r_d:e}"
            );
            let e_x = (DVector::from_vec(qdd) - &x).amax() / x.amax().max(1.0);
            let e_l = if nc == 0 {
                0.0
            } else {
                (&sys.lambda - &lam).amax() / lam.amax().max(1.0)
            };
            // The 64-link chain's M has a condition number near 1e7 (it grows as N⁴):
            // two backward-stable solves differ by up to cond · ε there.
            let tol = if name.starts_with("chain64") {
                1e-10
            } else {
                1e-12
            };
            assert!(
                e_x <= tol && e_l <= tol,
                "{name} #{trial}: q̈ differs by {e_x:e}, λ by {e_l:e}"
            );
            worst = worst.max(e_x).max(e_l);
            assert!(x.amax() > 1e-3, "{name}: vacuous");
        }
        eprintln!("{name}: worst relative difference {worst:.1e}");
    }
}

/// The coordinate-partitioned solve (the reduced formulations' path on small
/// machines whose inputs partition the coordinates: R = f'ᵀ M f' by Cholesky)
/// equals the dense LU of the augmented matrix: q̈ to 1e-12 relative, λ to 2e-10
/// (λ from the dependent rows, Aᵀλ = f_D − (M q̈)_D, loses digits when |λ| is small
/// against M q̈: 4e-12 on the excavator, |λ| ≈ 50 against 1e4, and 7e-11 on the
/// forestry crane's URDF; the reduced formulations read q̈ alone). It runs on
/// every shipped model with such a partition, the loader's singular M included.
#[test]
fn partitioned_solve_equals_the_dense_lu() {
    let mut rng = Lcg(0x9A7);
    let mut partitioned = Vec::new();
    for (name, model) in models() {
        let k = model.nq();
        let forces = Forces {
            elements: vec![Forces::limits_from_model(&model, 100.0, 0.01)],
        };
        let mut sys = BaumgarteSystem::new(&model, &forces);
        sys.solver_mut().use_partition = true;
        let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
        let (mut worst_x, mut worst_l, mut solved) = (0.0f64, 0.0f64, 0);
        for trial in 0..10 {
            let q: Vec<f64> = q0.iter().map(|v| v + rng.range(-0.05, 0.05)).collect();
            let qd = rng.vec(k, 0.8);
            let mut qdd = vec![0.0; k];
            sys.acceleration(0.0, &q, &qd, &mut qdd)
                .unwrap_or_else(|e| panic!("{name} #{trial}: {e}"));
            if !sys.solver_mut().used_partition {
                break;
            }
            let (_, _, x, lam) = baumgarte_oracle(&model, &mut sys);
            worst_x = worst_x.max(rel_max_diff(&qdd, x.as_slice()));
            worst_l = worst_l.max(rel_max_diff(sys.lambda.as_slice(), lam.as_slice()));
            assert!(x.amax() > 1e-3, "{name}: vacuous");
            solved += 1;
        }
        if solved == 0 {
            // no partition, or it declined at the first state
            continue;
        }
        eprintln!("{name}: q̈ {worst_x:.1e}, λ {worst_l:.1e}");
        assert!(
            worst_x <= 1e-12 && worst_l <= 2e-10,
            "{name}: the partitioned q̈ differs by {worst_x:e}, λ by {worst_l:e}"
        );
        partitioned.push(name);
    }
    for expected in ["material_loader.yaml", "excavator.yaml", "four_bar.yaml"] {
        assert!(
            partitioned.iter().any(|n| n == expected),
            "{expected} did not take the partitioned path ({partitioned:?})"
        );
    }
    assert!(partitioned.len() >= 6, "partitioned: {partitioned:?}");
}

/// Where the dependent block A = Φ_q[:, D] is singular but Φ_q has full rank (an
/// input singularity: the constrained problem stays regular), the partitioned solve
/// declines and the elimination of the augmented matrix gives the LU's answer.
#[test]
fn partitioned_solve_declines_at_an_input_singularity() {
    use compound::dynamics::constrained::ConstrainedSolve;
    let model = load("material_loader.yaml");
    let (k, nc) = (model.nq(), model.nc());
    let forces = Forces { elements: vec![] };
    let mut sys = BaumgarteSystem::new(&model, &forces);
    let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
    let mut qdd = vec![0.0; k];
    sys.acceleration(0.0, &q0, &vec![0.2; k], &mut qdd).unwrap();
    let (f, g, _, _) = baumgarte_oracle(&model, &mut sys);
    let inputs: Vec<usize> = model.inputs.iter().map(|c| c.0).collect();
    let dep: Vec<usize> = (0..k).filter(|c| !inputs.contains(c)).collect();
    // the second dependent column made equal to the first: A singular, Φ_q still
    // of rank 2 through the input columns
    let mut phi_q = sys.data.phi_q.clone();
    let first = phi_q.column(dep[0]).clone_owned();
    phi_q.set_column(dep[1], &first);
    let mut solver = ConstrainedSolve::for_model(&model);
    solver.use_partition = true;
    let (mut x, mut lam) = (vec![0.0; k], nalgebra::DVector::zeros(nc));
    solver
        .solve(&sys.dynamics.m, &phi_q, &f, &g, &mut x, &mut lam)
        .expect("the constrained problem is regular");
    assert!(
        !solver.used_partition,
        "A is singular: the partition must decline"
    );
    let (mut xd, mut ld) = (vec![0.0; k], nalgebra::DVector::zeros(nc));
    solver
        .solve_dense(&sys.dynamics.m, &phi_q, &f, &g, &mut xd, &mut ld)
        .unwrap();
    let (ex, el) = (
        rel_max_diff(&x, &xd),
        rel_max_diff(lam.as_slice(), ld.as_slice()),
    );
    assert!(
        ex <= 1e-12 && el <= 1e-12,
        "q̈ differs by {ex:e}, λ by {el:e}"
    );
    // and with the original Φ_q it does run
    solver
        .solve(&sys.dynamics.m, &sys.data.phi_q, &f, &g, &mut x, &mut lam)
        .unwrap();
    assert!(solver.used_partition);
    // without the multipliers (the reduced formulations): the same q̈ to the bit,
    // λ left as it was
    solver.multipliers = false;
    let (mut xm, mut lm) = (vec![0.0; k], nalgebra::DVector::from_element(nc, 7.0));
    solver
        .solve(&sys.dynamics.m, &sys.data.phi_q, &f, &g, &mut xm, &mut lm)
        .unwrap();
    assert!(solver.used_partition);
    assert_eq!(xm, x, "q̈ without the multipliers");
    assert!(lm.iter().all(|&l| l == 7.0), "λ is not computed");
}

/// The structured path runs (no fallback to the LU) on the loader, where M is
/// singular: M q̈ = … alone has no solution for q3, the constrained problem does.
/// The small-system elimination (the loader's default path) gives the same q̈.
#[test]
fn singular_mass_matrix_goes_through_the_structured_path() {
    let model = load("material_loader.yaml");
    let forces = Forces { elements: vec![] };
    let mut sys = BaumgarteSystem::new(&model, &forces);
    sys.solver_mut().small_limit = 0;
    let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
    let mut qdd = vec![0.0; model.nq()];
    sys.acceleration(0.0, &q0, &vec![0.1; model.nq()], &mut qdd)
        .unwrap();
    let mut small = BaumgarteSystem::new(&model, &forces);
    let mut qdd_small = vec![0.0; model.nq()];
    small
        .acceleration(0.0, &q0, &vec![0.1; model.nq()], &mut qdd_small)
        .unwrap();
    let scale = qdd.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
    for (a, b) in qdd.iter().zip(&qdd_small) {
        assert!((a - b).abs() <= 1e-12 * scale, "{qdd:?} vs {qdd_small:?}");
    }
    let q3 = model
        .coordinates
        .iter()
        .position(|c| c.name == "q3")
        .unwrap();
    assert_eq!(sys.dynamics.m[(q3, q3)], 0.0, "q3 is massless");
    assert!(!sys.used_dense_fallback(), "the Cholesky path ran");
}

/// A force blow-up names the force and the coordinate instead of blaming M.
#[test]
fn enormous_force_is_named_not_blamed_on_the_mass_matrix() {
    let model = load("material_loader.yaml");
    let forces = Forces {
        elements: vec![Forces::limits_from_model(&model, 1e200, 0.01)],
    };
    let mut sys = BaumgarteSystem::new(&model, &forces);
    let (mut q, _) = compound::analysis::check::initial_configuration(&model).unwrap();
    let q1 = model
        .coordinates
        .iter()
        .position(|c| c.name == "q1")
        .unwrap();
    q[q1] = 1.0; // at its upper limit: P = −K
    let mut qdd = vec![0.0; model.nq()];
    let e = sys
        .acceleration(0.0, &q, &vec![0.0; model.nq()], &mut qdd)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("applied force P on coordinate 'q1' is enormous"),
        "{e}"
    );
    assert!(!e.contains("positive definite"), "{e}");
}

/// The Baumgarte DAE evaluates the input and output rows only when something reads
/// them (`Data::set_output_rows`): with a task (or input) force of zero, which
/// reads s_q (r_q), the accelerations are the same to the last bit as without it,
/// on every model, at random states with limit springs; and without it r and s were
/// indeed not evaluated (`data.s` keeps its initial zeros).
#[test]
fn baumgarte_accelerations_do_not_depend_on_the_output_rows() {
    use compound::dynamics::forces::{ForceElement, TimeFunction};
    let mut rng = Lcg(0x0B5);
    for (name, model) in models() {
        let k = model.nq();
        let zero = TimeFunction::Constant(0.0);
        let reader = if model.nz() > 0 {
            ForceElement::Task {
                output: 0,
                value: zero,
            }
        } else if model.ny() > 0 {
            ForceElement::Input {
                input: 0,
                value: zero,
            }
        } else {
            continue;
        };
        let limits = Forces::limits_from_model(&model, 100.0, 0.01);
        let lean_forces = Forces {
            elements: vec![limits.clone()],
        };
        let full_forces = Forces {
            elements: vec![limits, reader],
        };
        let mut lean = BaumgarteSystem::new(&model, &lean_forces);
        let mut full = BaumgarteSystem::new(&model, &full_forces);
        let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
        for trial in 0..5 {
            let q: Vec<f64> = q0.iter().map(|v| v + rng.range(-0.05, 0.05)).collect();
            let qd = rng.vec(k, 0.8);
            let (mut a, mut b) = (vec![0.0; k], vec![0.0; k]);
            lean.acceleration(0.0, &q, &qd, &mut a).unwrap();
            full.acceleration(0.0, &q, &qd, &mut b).unwrap();
            assert!(a == b, "{name} #{trial}: {a:?} vs {b:?}");
            assert!(
                lean.lambda.iter().zip(&full.lambda).all(|(x, y)| x == y),
                "{name}: λ"
            );
            // (the passes through the tree, for spherical joints, evaluate every row)
            if model.nz() > 0 && !lean.data.sparsity.spherical {
                assert!(lean.data.s.iter().all(|&v| v == 0.0), "{name}: s evaluated");
                assert!(full.data.s.iter().any(|&v| v != 0.0), "{name}: vacuous");
            }
        }
    }
}

/// Kinetic damping reads M q̇: a q̇ of another length is an error naming the
/// element, not a panic or a product of parts.
#[test]
fn kinetic_damping_with_a_short_qdot_is_an_error() {
    use compound::dynamics::forces::ForceElement;
    let model = load("material_loader.yaml");
    let k = model.nq();
    let forces = Forces {
        elements: vec![ForceElement::KineticDamping { c: 10.0 }],
    };
    let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
    let mut data = compound::Data::new(&model);
    data.update_jacobians(&model, &q0);
    let mut dynamics = compound::dynamics::Dynamics::new(&model);
    dynamics.assemble_at(&model, &q0, &vec![0.0; k]);
    let mut p = DVector::zeros(k);
    let e = forces
        .generalized(
            &model,
            0.0,
            &q0,
            &vec![0.1; k - 1],
            &data,
            &dynamics,
            &mut p,
        )
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("force element #0") && e.contains("q̇ has 6"),
        "{e}"
    );
    forces
        .generalized(&model, 0.0, &q0, &vec![0.1; k], &data, &dynamics, &mut p)
        .unwrap();
    assert!(p.amax() > 0.0);
}
