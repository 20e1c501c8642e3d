//! The right-hand side shared by the input-space (4.23) and operational-space
//! (4.35) ODEs, through the factorisation of the constrained system.
//!
//! Both reduced equations have the form Tᵀ M T ẍ = Tᵀ (S + Q^A + P − M c), with T
//! the k × n velocity map (f' or H, whose columns span ker Φ_q), c the
//! velocity-product acceleration (K or E), q̇ = T ẋ and q̈ = T ẍ + c. Their q̈ is the
//! solution of the constrained equations
//!
//! ```text
//! [ M    Φ_qᵀ ] [ q̈ ]   [ S + Q^A + P   ]
//! [ Φ_q  0    ] [ λ  ] = [ −Φ''[q̇, q̇]   ]
//! ```
//!
//! (Φ_q q̈ = Φ_q c = −Φ''[q̇, q̇], and Tᵀ(M q̈ − S − Q^A − P) = 0 because ker Tᵀ = range
//! Φ_qᵀ), so they are solved with the factorisations of the Baumgarte DAE
//! ([`ConstrainedSolve`]: Cholesky of M + ρΦ_qᵀΦ_q and the nc × nc Schur complement,
//! or the articulated-body factorisation, for large machines) instead of forming
//! Tᵀ M T (k²n) and factoring it. Small machines whose inputs partition the
//! coordinates (k + nc ≤ 12) do form it, for T = f' itself: with the dependent
//! block A = Φ_q[:, D], f' = [I; −A⁻¹Φ_q[:, I]] (rows I, then D) is sparse, and
//! f'ᵀ M f' (the input-space mass matrix of (4.23)) costs about k·nc·n; its Cholesky
//! is cheaper than eliminating the (k + nc)² augmented matrix
//! ([`ConstrainedSolve::use_partition`], `dynamics/partitioned.rs`); the others, and
//! configurations where A is ill conditioned, eliminate the augmented matrix. ẍ follows from q̈ by the left
//! inverse of T, through the second derivatives the kinematics already has: ÿ = r_q q̈ +
//! r''[q̇, q̇] for the inputs, and for w = (z, v) on a chart, z̈ = s_q q̈ + s''[q̇, q̇] and
//! v̈ = Vᵀ q̈ (v = v̄ + Vᵀ(q − q̄)). This is the same ẍ (to the chart's B tolerance),
//! for O(k³/6 + k²nc) instead of O(k²n + kn² + n³/6), and needs neither f' nor the
//! products with T.

use super::force_err;
use crate::dynamics::constrained::ConstrainedSolve;
use crate::dynamics::forces::Forces;
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::DVector;

/// Preallocated scratch of a reduced right-hand side: the constrained solve and
/// the q̈ and ẍ of the last evaluation.
#[derive(Debug, Clone)]
pub(crate) struct ReducedEquations {
    solver: ConstrainedSolve,
    f: DVector<f64>,
    g: DVector<f64>,
    lambda: DVector<f64>,
    /// q̈ of the last evaluation.
    qdd: Vec<f64>,
    /// ÿ of the last input-space evaluation ([`ReducedEquations::map_inputs`]; the
    /// operational-space ODE writes ẅ from [`ReducedEquations::qdd`] through its
    /// chart instead).
    pub(crate) rhs: DVector<f64>,
    /// A force element reads M.
    needs_mass_matrix: bool,
}

impl ReducedEquations {
    pub(crate) fn new(model: &Model, forces: &Forces) -> Self {
        let (k, nc, n) = (model.nq(), model.nc(), model.ny());
        let mut solver = ConstrainedSolve::for_model(model);
        // without refinement ẍ equals the former reduced solve to 1e-12 here
        // (tests/simulation.rs asks 1e-10)
        solver.refinement = false;
        // q̈ alone is needed: the coordinate-partitioned solve where the inputs
        // partition the coordinates (the n × n system Tᵀ M T of f' itself, by Cholesky)
        solver.use_partition = true;
        // nor λ
        solver.multipliers = false;
        ReducedEquations {
            solver,
            f: DVector::zeros(k),
            g: DVector::zeros(nc),
            lambda: DVector::zeros(nc),
            qdd: vec![0.0; k],
            rhs: DVector::zeros(n),
            needs_mass_matrix: super::forces_read_mass_matrix(forces),
        }
    }

    /// M, S, Q^A (into `dynamics`) and P (into `p`) at (`data.q`, `qdot`), and q̈ of
    /// the constrained equations with Φ_q and Φ''[q̇, q̇] from `data` (its Jacobians
    /// and second-order pass along q̇ up to date). `formulation` and `reduced` name
    /// the equations in the error.
    pub(crate) fn accelerations(
        &mut self,
        (model, forces, t): (&Model, &Forces, f64),
        data: &Data,
        qdot: &[f64],
        dynamics: &mut Dynamics,
        p: &mut DVector<f64>,
        (formulation, reduced): (&str, &str),
    ) -> Result<()> {
        let q = data.q.as_slice();
        // the articulated-body solve needs only the tree: M is assembled only for
        // the matrix solves and kinetic damping (else it stays NaN, never stale)
        if self.needs_mass_matrix || self.solver.reads_mass_matrix() {
            dynamics.assemble(model, data, qdot);
        } else {
            dynamics.assemble_terms(model, data, qdot);
        }
        forces
            .generalized(model, t, q, qdot, data, dynamics, p)
            .map_err(|e| force_err(e, model, q))?;
        // slices, not nalgebra's indexing and strided iterators: this runs per step
        let (s, qa) = (dynamics.velocity_product.as_slice(), dynamics.qa.as_slice());
        for (((f, &s), &qa), &p) in self
            .f
            .as_mut_slice()
            .iter_mut()
            .zip(s)
            .zip(qa)
            .zip(p.as_slice())
        {
            *f = s + qa + p;
        }
        for (g, &a) in self.g.as_mut_slice().iter_mut().zip(data.phi_dd.as_slice()) {
            *g = -a;
        }
        let solved = self.solver.solve_tree(
            model,
            dynamics,
            &data.phi_q,
            &self.f,
            &self.g,
            &mut self.qdd,
            &mut self.lambda,
        );
        solved.map_err(|e| {
            Error::numerical(
                formulation,
                format!("{reduced} is not positive definite at t = {t}: the constrained system [M Φ_qᵀ; Φ_q 0] is singular ({e})"),
                model.named_configuration(q),
                Some("M must be positive definite on ker Φ_q: check masses and inertias, and that the configuration is not a constraint singularity".into()),
            )
        })
    }

    /// q̈ of the last evaluation.
    pub(crate) fn qdd(&self) -> &[f64] {
        &self.qdd
    }

    /// ÿ_i = q̈_{c_i} + r''_i for the inputs (y_i = q_{c_i}): the rows of r_q are
    /// rows of the identity ([`Data::set_output_rows`]), so ÿ = r_q q̈ + r'' is read
    /// off q̈ without products.
    pub(crate) fn map_inputs(&mut self, model: &Model, r_dd: &DVector<f64>) {
        let rhs = self.rhs.as_mut_slice();
        for ((x, c), &a) in rhs.iter_mut().zip(&model.inputs).zip(r_dd.as_slice()) {
            *x = self.qdd[c.0] + a;
        }
    }
}
