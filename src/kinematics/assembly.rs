//! Assembly: project a configuration onto Φ(q) = 0 with chosen coordinates held.
//!
//! Damped Newton (Levenberg–Marquardt on the free coordinates, minimum-norm when
//! there are more free coordinates than equations) with a backtracking line search
//! on ½|Φ|². Not a per-step routine: it allocates.

use crate::error::{Error, Result};
use crate::model::data::Data;
use crate::model::{CoordId, Model};
use nalgebra::{DMatrix, DVector};

/// Options of [`assemble`].
#[derive(Debug, Clone, Copy)]
pub struct AssemblyOptions {
    /// Converged when |Φ| ≤ tol.
    pub tol: f64,
    /// Maximum Newton iterations.
    pub max_iter: usize,
    /// Largest allowed step norm per iteration (keeps Newton on the branch of the guess).
    pub max_step: f64,
}

impl Default for AssemblyOptions {
    fn default() -> Self {
        AssemblyOptions {
            tol: 1e-13,
            max_iter: 100,
            max_step: 0.5,
        }
    }
}

/// Result of an assembly.
#[derive(Debug, Clone)]
pub struct Assembly {
    /// The assembled configuration.
    pub q: Vec<f64>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final |Φ|.
    pub residual: f64,
}

/// Solve Φ(q) = 0 for the coordinates not in `held`, starting from `q_guess`.
pub fn assemble(
    model: &Model,
    q_guess: &[f64],
    held: &[CoordId],
    opts: &AssemblyOptions,
) -> Result<Assembly> {
    let k = model.nq();
    let free: Vec<usize> = (0..k).filter(|i| !held.contains(&CoordId(*i))).collect();
    let mut q = q_guess.to_vec();
    if q.iter().any(|v| !v.is_finite()) {
        return Err(Error::numerical(
            "assembly",
            "the starting configuration contains a non-finite value",
            model.named_configuration(&q),
            Some("give finite initial values".into()),
        ));
    }
    let mut d = Data::new(model);
    let nc = model.nc();
    let held_names: Vec<String> = held
        .iter()
        .map(|c| model.coordinates[c.0].name.clone())
        .collect();
    let fail = |q: &[f64], it: usize, res: f64, why: &str| {
        Error::numerical(
            "assembly",
            format!("{why}: |Φ| = {res:.3e} after {it} iterations, holding {} fixed; closest configuration reached is given below", if held_names.is_empty() { "nothing".to_string() } else { held_names.join(", ") }),
            model.named_configuration(q),
            Some("check that the held values are reachable (e.g. cylinder lengths within the geometry), or give a better initial guess for the passive coordinates".into()),
        )
    };
    if nc == 0 {
        return Ok(Assembly {
            q,
            iterations: 0,
            residual: 0.0,
        });
    }
    let mut mu = 1e-10;
    for it in 0..=opts.max_iter {
        d.update_jacobians(model, &q);
        let res = d.phi.norm();
        if res <= opts.tol {
            return Ok(Assembly {
                q,
                iterations: it,
                residual: res,
            });
        }
        if it == opts.max_iter {
            return Err(fail(&q, it, res, "did not converge"));
        }
        if free.is_empty() {
            return Err(fail(
                &q,
                it,
                res,
                "every coordinate is held, nothing to adjust",
            ));
        }
        // J on the free coordinates; minimum-norm damped step Δ = −Jᵀ (J Jᵀ + μ I)⁻¹ Φ.
        let j = DMatrix::from_fn(nc, free.len(), |r, c| d.phi_q[(r, free[c])]);
        let jjt = &j * j.transpose();
        let scale = jjt.diagonal().max().max(1e-300);
        let mut step: Option<DVector<f64>> = None;
        for _ in 0..12 {
            let a = &jjt + DMatrix::identity(nc, nc) * (mu * scale);
            if let Some(lu) = a.lu().solve(&d.phi) {
                let s = -(j.transpose() * lu);
                if s.iter().all(|x| x.is_finite()) {
                    step = Some(s);
                    break;
                }
            }
            mu *= 100.0;
        }
        let Some(mut step) = step else {
            return Err(fail(
                &q,
                it,
                res,
                "the constraint Jacobian is singular on the free coordinates",
            ));
        };
        let n = step.norm();
        if n > opts.max_step {
            step *= opts.max_step / n;
        }
        // Backtracking line search on |Φ|.
        let mut alpha = 1.0;
        let mut accepted = false;
        let mut trial = q.clone();
        for _ in 0..30 {
            for (c, &fi) in free.iter().enumerate() {
                trial[fi] = q[fi] + alpha * step[c];
            }
            d.update_values(model, &trial);
            if d.phi.norm() < res * (1.0 - 1e-4 * alpha) || d.phi.norm() <= opts.tol {
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            if mu < 1e6 {
                mu = (mu * 1e3).max(1e-6);
                continue;
            }
            return Err(fail(
                &q,
                it,
                res,
                "no descent direction (a local minimum of |Φ| that is not a solution)",
            ));
        }
        q.copy_from_slice(&trial);
        mu = (mu * 0.1).max(1e-12);
    }
    unreachable!("loop returns")
}

/// Complete the model's initial configuration: coordinates given in the file are
/// held when they are inputs; passive ones (given or not) are solved for. Returns
/// the configuration and whether anything changed.
pub fn assemble_initial(model: &Model) -> Result<(Vec<f64>, bool)> {
    let held: Vec<CoordId> = model
        .inputs
        .iter()
        .copied()
        .filter(|c| model.initial[c.0].is_some())
        .collect();
    let mut d = Data::new(model);
    d.update_values(model, &model.q_guess);
    if d.phi.norm() <= 1e-12 && model.initial.iter().all(|v| v.is_some()) {
        return Ok((model.q_guess.clone(), false));
    }
    let a = assemble(model, &model.q_guess, &held, &AssemblyOptions::default())?;
    let changed = a.q.iter().zip(&model.q_guess).any(|(x, y)| x != y);
    Ok((a.q, changed))
}

/// Complete an initial configuration in which the coordinates `pinned` (set by a
/// scenario, docs/format.md §14) keep their values exactly: Φ(q) = 0 is solved for
/// the other coordinates with the pinned ones held ([`assemble`]). The model's
/// inputs with initial values are held as well unless a passive coordinate is
/// pinned: then the inputs the scenario did not set are released (they become
/// guesses), since the inputs alone already fix the configuration.
///
/// Errors, naming the coordinates: more coordinates held than the mechanism's
/// k − n_c degrees of freedom (over-determined), or no configuration with the
/// held values (the assembly error, with the closest configuration reached).
pub fn assemble_pinned(model: &Model, pinned: &[CoordId]) -> Result<(Vec<f64>, bool)> {
    let passive_pinned = pinned.iter().any(|c| !model.inputs.contains(c));
    let mut held: Vec<CoordId> = pinned.to_vec();
    if !passive_pinned {
        held.extend(
            model
                .inputs
                .iter()
                .copied()
                .filter(|c| model.initial[c.0].is_some() && !pinned.contains(c)),
        );
    }
    let names = |cs: &[CoordId]| {
        cs.iter()
            .map(|c| model.coordinates[c.0].name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let dof = model.nq().saturating_sub(model.nc());
    if held.len() > dof {
        return Err(Error::numerical(
            "assembly",
            format!(
                "over-determined: {} coordinates are fixed ({}) but the mechanism has {dof} degrees of freedom (k = {} coordinates, {} constraints)",
                held.len(),
                names(&held),
                model.nq(),
                model.nc()
            ),
            model.named_configuration(&model.q_guess),
            Some(format!("set at most {dof} coordinates in `initial.q`")),
        ));
    }
    let mut d = Data::new(model);
    d.update_values(model, &model.q_guess);
    if d.phi.norm() <= 1e-12 && model.initial.iter().all(|v| v.is_some()) {
        return Ok((model.q_guess.clone(), false));
    }
    let a = assemble(model, &model.q_guess, &held, &AssemblyOptions::default()).map_err(
        |e| match e {
            Error::Numerical(mut n) => {
                n.message = format!(
                    "no configuration with {} fixed at the given values: {}",
                    names(&held),
                    n.message
                );
                Error::Numerical(n)
            }
            e => e,
        },
    )?;
    let changed = a.q.iter().zip(&model.q_guess).any(|(x, y)| x != y);
    Ok((a.q, changed))
}
