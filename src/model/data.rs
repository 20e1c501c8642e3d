//! [`Data`]: preallocated results and scratch for evaluating a [`Model`], and the
//! evaluation routines (values, Jacobians by chunked forward mode, second
//! directional derivatives by second-order duals; the rows are evaluated in dual
//! numbers, the body poses they read are seeded from the joint motion columns,
//! [`crate::model::columns`]). None of them allocates.

use crate::codegen::{CompiledTerms, TermsOut};
use crate::kinematics::maps::{
    body_poses, body_poses_sparse, com_position, leading_rows, stacked, stacked_rows, CHUNK, D8,
};
use crate::math::jet::Jet;
use crate::math::linalg::{same_bits, stack_rows_into};
use crate::math::spatial::Motion;
use crate::math::*;
use crate::model::columns::{joint_columns, velocities_and_bias, ColumnJets, MotionDual2};
use crate::model::sparsity::Sparsity;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};
use num_dual::Dual2_64;
use std::sync::Arc;

/// Evaluation results and scratch space for one model (Pinocchio's Model/Data split).
///
/// After [`Data::update_jacobians`]: `phi`, `r`, `s`, their Jacobians, the body
/// rotations, centres of mass, and the per-body Jacobians `jv` (centre-of-mass
/// velocity) and `jw` (angular velocity, world frame). After
/// [`Data::update_second_order`] with direction `a` (usually q̇): `phi_dd` = Φ''(q)[a, a],
/// `r_dd`, `s_dd`, and per body the velocity-product accelerations
/// `jv_dot_a` = J̇_v a and `jw_dot_a` = J̇_ω a, plus the velocities `v_com`, `omega`
/// (these four are NaN when the second-order pass follows
/// [`Data::update_kinematic_jacobians`] at the same q: no body terms are wanted).
#[derive(Debug, Clone)]
pub struct Data {
    /// Configuration the values were computed at.
    pub q: DVector<f64>,
    /// Φ(q).
    pub phi: DVector<f64>,
    /// r(q).
    pub r: DVector<f64>,
    /// s(q).
    pub s: DVector<f64>,
    /// Φ_q (nc × k).
    pub phi_q: DMatrix<f64>,
    /// r_q (n × k).
    pub r_q: DMatrix<f64>,
    /// s_q (m × k).
    pub s_q: DMatrix<f64>,
    /// Body rotations (world).
    pub rot: Vec<Mat3<f64>>,
    /// Body frame origins (world).
    pub origin: Vec<Vec3<f64>>,
    /// Centres of mass (world).
    pub com: Vec<Vec3<f64>>,
    /// Centre-of-mass Jacobians stacked: rows 3b..3b+3 for body b (3·nb × k).
    pub jv: DMatrix<f64>,
    /// Angular-velocity Jacobians stacked, world frame (3·nb × k).
    pub jw: DMatrix<f64>,
    /// Φ''(q)[a, a].
    pub phi_dd: DVector<f64>,
    /// r''(q)[a, a].
    pub r_dd: DVector<f64>,
    /// s''(q)[a, a].
    pub s_dd: DVector<f64>,
    /// Φ_q a (from the second-order pass).
    pub phi_d: DVector<f64>,
    /// s_q a.
    pub s_d: DVector<f64>,
    /// J̇_v a per body.
    pub jv_dot_a: Vec<Vec3<f64>>,
    /// J̇_ω a per body (world).
    pub jw_dot_a: Vec<Vec3<f64>>,
    /// Centre-of-mass velocity J_v a per body.
    pub v_com: Vec<Vec3<f64>>,
    /// Angular velocity J_ω a per body (world).
    pub omega: Vec<Vec3<f64>>,
    /// Per body, the coordinates its pose depends on (those of the joints on its
    /// path to ground), sorted: the structural sparsity of J_v and J_ω.
    pub body_coords: Vec<Vec<usize>>,
    /// Dependency sets of the rows of [Φ; r; s] and the bodies they name.
    pub sparsity: Sparsity,
    every_body: Vec<bool>,
    path: DerivativePath,
    /// Whether the last pass was [`Data::update_values`], at `q`: the Jacobian pass
    /// that follows at the same q (the end of the chart's Newton iteration) takes
    /// its poses. Only that pair: a pass repeated at the same q recomputes them.
    values_at_q: bool,
    /// Whether the passes evaluate r and s (and their derivatives) as well as Φ
    /// ([`Data::set_output_rows`]).
    output_rows: bool,
    /// Whether `posesf` and `cols` hold the poses and joint columns at `columns_q`.
    columns_at_q: bool,
    columns_q: Vec<f64>,
    /// Whether `vel` and `acc` hold the body velocities and accelerations at q̈ = 0
    /// at (`columns_q`, `bias_a`).
    bias_valid: bool,
    bias_a: Vec<f64>,
    /// Whether the second-order pass computes the per-body terms (`jv_dot_a`,
    /// `jw_dot_a`, `v_com`, `omega`): false when it follows a Jacobian pass without
    /// body Jacobians at the same q ([`Data::update_kinematic_jacobians`]).
    body_terms_wanted: bool,
    /// Whether those per-body terms hold values (they are NaN otherwise).
    body_terms_current: bool,
    // scratch
    /// Jets of the chunks of [`CHUNK`] directions.
    wide: Jets<CHUNK>,
    /// Jets of a model with k ≤ [`NARROW`] coordinates (one chunk, half the width).
    narrow: Jets<NARROW>,
    q2: Vec<Dual2_64>,
    poses2: Vec<Pose<Dual2_64>>,
    out2: Vec<Dual2_64>,
    posesf: Vec<Pose<f64>>,
    outf: Vec<f64>,
    cols: Vec<Motion>,
    vel: Vec<Motion>,
    acc: Vec<Motion>,
    /// Generated terms that evaluate the passes ([`Data::use_compiled_terms`]).
    compiled: Option<Arc<dyn CompiledTerms>>,
    /// M, S and Q^A of the last compiled second-order pass, at (`q`, `compiled_a`)
    /// when `compiled_dynamics` ([`Data::compiled_dynamics_at`]).
    compiled_m: DMatrix<f64>,
    compiled_vp: DVector<f64>,
    compiled_qa: DVector<f64>,
    compiled_a: Vec<f64>,
    compiled_dynamics: bool,
    /// Whether Φ, Φ_q (and s, s_q with [`Data::set_output_rows`]) and
    /// `compiled_kept` hold the numbers of the compiled position pass at `q`: the
    /// kinematic Jacobian pass at this q has nothing to do, and the compiled
    /// second-order pass evaluates only the rest
    /// ([`CompiledTerms::evaluate_velocity`]). Every pass that writes those
    /// fields otherwise clears it.
    compiled_position_at_q: bool,
    /// The values the compiled position pass keeps for the second-order pass
    /// ([`CompiledTerms::kept_len`]).
    compiled_kept: Vec<f64>,
    /// Whether the poses, centres of mass and body terms hold the values of a
    /// generic pass (a compiled pass sets them to NaN, [`Data::forget_body_fields`]).
    body_fields_current: bool,
    /// Whether the body Jacobians were set to NaN by a compiled pass (a generic
    /// pass that fills them zeroes them first: it writes only the structural
    /// nonzeros).
    body_jacobians_nan: bool,
}

/// How [`Data`] differentiates the body poses for the rows of [Φ; r; s].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DerivativePath {
    /// Jet poses built from the joint motion columns ([`crate::model::columns`]),
    /// second order from the body velocities and accelerations; chunks with a
    /// spherical-joint coordinate, and the second order of a model with a spherical
    /// joint, still go through the tree. The default.
    Columns,
    /// Jets propagated through the tree for every chunk (only through the bodies
    /// that depend on it and that the rows name), and the dense second-order pass:
    /// the former passes, kept for comparison.
    TreeJets,
}

/// Φ, r, s from the stacked row values [Φ; r; s] of `model`.
fn scatter_values(
    (phi, r, s): (&mut DVector<f64>, &mut DVector<f64>, &mut DVector<f64>),
    model: &Model,
    values: impl Iterator<Item = f64>,
) {
    let (nc, n) = (model.nc(), model.ny());
    for (i, v) in values.enumerate() {
        if i < nc {
            phi[i] = v;
        } else if i < nc + n {
            r[i - nc] = v;
        } else {
            s[i - nc - n] = v;
        }
    }
}

fn eps<const N: usize>(x: &Jet<N>, i: usize) -> f64 {
    x.eps[i]
}

/// The width of the narrow jets: models with at most this many coordinates
/// differentiate in one chunk of this width instead of [`CHUNK`].
const NARROW: usize = 4;

/// Jet scratch of one width: the seeded coordinates, the jet body poses of the
/// chunks propagated through the tree (empty for the narrow width, which serves
/// column chunks only) and the rows [Φ; r; s].
#[derive(Debug, Clone)]
struct Jets<const N: usize> {
    q: Vec<Jet<N>>,
    poses: Vec<Pose<Jet<N>>>,
    out: Vec<Jet<N>>,
}

impl<const N: usize> Jets<N> {
    fn new(k: usize, nb: usize, rows: usize) -> Self {
        Jets {
            q: vec![Jet::constant(0.0); k],
            poses: vec![Pose::identity(); nb],
            out: vec![Jet::constant(0.0); rows],
        }
    }

    /// The rows of the column chunk `start..end` (at most N coordinates), reading
    /// the jets of their points straight from the joint `cols` at `poses`
    /// ([`ColumnJets`]), then their derivatives into `jac` ([`Jets::write_rows`]);
    /// `q` must hold the chunk's coordinates seeded and the others constant.
    fn rows_and_derivatives_from_columns(
        &mut self,
        model: &Model,
        sp: &Sparsity,
        (poses, cols): (&[Pose<f64>], &[Motion]),
        jac: JacobianRows<'_>,
        chunk: (usize, usize),
        all_rows: bool,
    ) {
        let body_coords = &sp.body_coords[..];
        let geometry = ColumnJets {
            poses,
            cols,
            body_coords,
            chunk,
            plane: model.plane,
        };
        leading_rows(model, &self.q, &geometry, &mut self.out, all_rows);
        self.write_rows(sp, jac, chunk, stacked_row_count(model, all_rows));
    }

    /// Φ_q, r_q, s_q entries of coordinates `start..end` (chunk `start / CHUNK`)
    /// from the jets in `out`, inside each row's dependency set, for the first
    /// `rows` stacked rows.
    fn write_rows(
        &self,
        sp: &Sparsity,
        mut jac: JacobianRows<'_>,
        (start, end): (usize, usize),
        rows: usize,
    ) {
        for &row in sp.chunk_rows[start / CHUNK]
            .iter()
            .take_while(|&&r| r < rows)
        {
            let v = &self.out[row];
            let deps = &sp.row_coords[row];
            // the row's matrix and its row there, once per row
            let (entries, stride, r) = jac.target(row);
            let lo = if start == 0 {
                0
            } else {
                deps.partition_point(|&c| c < start)
            };
            for &col in deps[lo..].iter().take_while(|&&c| c < end) {
                entries[col * stride + r] = eps(v, col - start);
            }
        }
    }
}

/// The stacked Jacobian [Φ_q; r_q; s_q] to write, with the numbers of constraints
/// and inputs.
struct JacobianRows<'a> {
    phi_q: &'a mut DMatrix<f64>,
    r_q: &'a mut DMatrix<f64>,
    s_q: &'a mut DMatrix<f64>,
    nc: usize,
    n: usize,
}

impl<'a> JacobianRows<'a> {
    fn new(
        (phi_q, r_q, s_q): (
            &'a mut DMatrix<f64>,
            &'a mut DMatrix<f64>,
            &'a mut DMatrix<f64>,
        ),
        model: &Model,
    ) -> Self {
        let (nc, n) = (model.nc(), model.ny());
        JacobianRows {
            phi_q,
            r_q,
            s_q,
            nc,
            n,
        }
    }

    /// The matrix of stacked row `row` (its column-major entries and their stride)
    /// and the row's index there: entry (`row`, j) is `entries[j * stride + r]`.
    #[inline]
    fn target(&mut self, row: usize) -> (&mut [f64], usize, usize) {
        let (nc, n) = (self.nc, self.n);
        let (m, r) = if row < nc {
            (&mut *self.phi_q, row)
        } else if row < nc + n {
            (&mut *self.r_q, row - nc)
        } else {
            (&mut *self.s_q, row - nc - n)
        };
        let stride = m.nrows();
        (m.as_mut_slice(), stride, r)
    }
}

/// [a; b] into `out` (a and b with the same columns), column by column: each of
/// its columns is a's column followed by b's, contiguous in column-major storage.
/// Panics when `out` is not (rows of a + rows of b) × columns.
fn stack_rows(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let (na, nb, k) = (a.nrows(), b.nrows(), a.ncols());
    assert_eq!(out.shape(), (na + nb, k), "stacked Jacobian: output shape");
    stack_rows_into(a.as_slice(), b.as_slice(), out.as_mut_slice(), (na, nb));
}

/// r_q (n × k) of inputs that are coordinates, y_i = q_{c_i}: a one in row i,
/// column c_i (constant; the passes that evaluate the input rows write the same).
fn input_jacobian(model: &Model) -> DMatrix<f64> {
    let mut r_q = DMatrix::zeros(model.ny(), model.nq());
    for (i, c) in model.inputs.iter().enumerate() {
        r_q[(i, c.0)] = 1.0;
    }
    r_q
}

/// The number of stacked rows [Φ; r; s] a pass evaluates: all, or Φ's alone.
fn stacked_row_count(model: &Model, all: bool) -> usize {
    if all {
        model.nc() + model.ny() + model.nz()
    } else {
        model.nc()
    }
}

/// Component-wise f64 view of a dual matrix, read by reference (no copies of the
/// dual entries).
#[inline]
fn map3<T>(m: &Mat3<T>, f: impl Fn(&T) -> f64) -> Mat3<f64> {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = f(&m[i][j]);
        }
    }
    out
}

#[inline]
fn vee_skew(w: &Mat3<f64>) -> Vec3<f64> {
    [
        0.5 * (w[2][1] - w[1][2]),
        0.5 * (w[0][2] - w[2][0]),
        0.5 * (w[1][0] - w[0][1]),
    ]
}

/// W = A Bᵀ for f64 matrices.
#[inline]
fn mul_tr(a: &Mat3<f64>, b: &Mat3<f64>) -> Mat3<f64> {
    let mut w = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            w[i][j] = a[i][0] * b[j][0] + a[i][1] * b[j][1] + a[i][2] * b[j][2];
        }
    }
    w
}

/// A body's rotation and centre of mass in one chunk's jets, with the rotation's
/// value.
struct BodyJet<'a> {
    rot: &'a Mat3<D8>,
    com: &'a Vec3<D8>,
    rot_value: &'a Mat3<f64>,
}

impl BodyJet<'_> {
    /// Write body `b`'s J_v (centre of mass) and J_ω = vee(∂R/∂q_j Rᵀ) entries for
    /// its coordinates `cols` that lie in the chunk `chunk`.
    fn scatter(
        &self,
        b: usize,
        cols: &[usize],
        chunk: std::ops::Range<usize>,
        jv: &mut DMatrix<f64>,
        jw: &mut DMatrix<f64>,
    ) {
        for &col in cols.iter().filter(|c| chunk.contains(c)) {
            let i = col - chunk.start;
            for a in 0..3 {
                jv[(3 * b + a, col)] = eps(&self.com[a], i);
            }
            let dr = map3(self.rot, |x| x.eps[i]);
            let w = vee_skew(&mul_tr(&dr, self.rot_value));
            for a in 0..3 {
                jw[(3 * b + a, col)] = w[a];
            }
        }
    }
}

/// The coordinates each body's pose depends on (structural sparsity).
pub fn body_coordinates(model: &Model) -> Vec<Vec<usize>> {
    crate::model::sparsity::ancestor_coordinates(model)
}

impl Data {
    /// Allocate for `model`.
    pub fn new(model: &Model) -> Data {
        let (k, nc, n, m, nb) = (
            model.nq(),
            model.nc(),
            model.ny(),
            model.nz(),
            model.bodies.len(),
        );
        let tot = nc + n + m;
        Data {
            q: DVector::zeros(k),
            phi: DVector::zeros(nc),
            r: DVector::zeros(n),
            s: DVector::zeros(m),
            phi_q: DMatrix::zeros(nc, k),
            r_q: input_jacobian(model),
            s_q: DMatrix::zeros(m, k),
            rot: vec![Pose::<f64>::identity().rot; nb],
            origin: vec![[0.0; 3]; nb],
            com: vec![[0.0; 3]; nb],
            jv: DMatrix::zeros(3 * nb, k),
            jw: DMatrix::zeros(3 * nb, k),
            phi_dd: DVector::zeros(nc),
            r_dd: DVector::zeros(n),
            s_dd: DVector::zeros(m),
            phi_d: DVector::zeros(nc),
            s_d: DVector::zeros(m),
            jv_dot_a: vec![[0.0; 3]; nb],
            jw_dot_a: vec![[0.0; 3]; nb],
            v_com: vec![[0.0; 3]; nb],
            omega: vec![[0.0; 3]; nb],
            body_coords: body_coordinates(model),
            sparsity: Sparsity::new(model),
            every_body: vec![true; nb],
            path: DerivativePath::Columns,
            values_at_q: false,
            output_rows: true,
            columns_at_q: false,
            columns_q: vec![0.0; k],
            bias_valid: false,
            bias_a: vec![0.0; k],
            body_terms_wanted: true,
            body_terms_current: true,
            wide: Jets::new(k, nb, tot),
            narrow: if k <= NARROW {
                Jets::new(k, 0, tot)
            } else {
                Jets::new(0, 0, 0)
            },
            q2: vec![Dual2_64::from(0.0); k],
            poses2: vec![Pose::identity(); nb],
            out2: vec![Dual2_64::from(0.0); tot],
            posesf: vec![Pose::identity(); nb],
            outf: vec![0.0; tot],
            cols: vec![Motion::ZERO; k],
            vel: vec![Motion::ZERO; nb],
            acc: vec![Motion::ZERO; nb],
            compiled: None,
            compiled_m: DMatrix::zeros(k, k),
            compiled_vp: DVector::zeros(k),
            compiled_qa: DVector::zeros(k),
            compiled_a: vec![0.0; k],
            compiled_dynamics: false,
            compiled_position_at_q: false,
            compiled_kept: Vec::new(),
            body_fields_current: true,
            body_jacobians_nan: false,
        }
    }

    /// Whether the evaluation passes evaluate the outputs s with Φ and r (the
    /// default, true). With false, the column passes ([`Data::update_values`],
    /// [`Data::update_kinematic_jacobians`], [`Data::update_jacobians`],
    /// [`Data::update_second_order`]) compute Φ, Φ_q, Φ'' and Φ_q q̇ in dual
    /// numbers, r directly (the inputs are coordinates: r = q\[inputs\], with the
    /// constant r_q and r'' = 0 that every pass gives), and s, s_q, s'' and s_q q̇
    /// keep the values of the last pass that computed them (the passes through the
    /// tree, for spherical joints, still compute everything). For a caller that
    /// reads nothing of s: the Baumgarte DAE without a controller or task forces,
    /// and the input-space ODE without task forces.
    pub fn set_output_rows(&mut self, on: bool) {
        self.compiled_position_at_q &= self.output_rows == on;
        self.output_rows = on;
    }

    /// The number of stacked rows [Φ; r; s] the column passes evaluate: all of them,
    /// or Φ's ([`Data::set_output_rows`]).
    fn evaluated_rows(&self, model: &Model) -> usize {
        stacked_row_count(model, self.output_rows)
    }

    /// Choose how the derivative passes differentiate the body poses (the results
    /// agree to round-off; only the cost differs).
    pub fn set_derivative_path(&mut self, path: DerivativePath) {
        self.path = path;
    }

    /// The current [`DerivativePath`].
    pub fn derivative_path(&self) -> DerivativePath {
        self.path
    }

    /// Evaluate the passes with code generated for this model (`compound codegen`,
    /// [`crate::codegen`]): [`Data::update_values`] and
    /// [`Data::update_kinematic_jacobians`] give Φ, Φ_q, r, r_q, s and s_q from
    /// its position-level part, [`Data::update_second_order`] Φ_q a, Φ''[a, a], s_q a
    /// and s''[a, a] (with M, S and Q^A at (q, a), which
    /// [`crate::dynamics::Dynamics::assemble`] then takes), the same numbers to
    /// rounding. They do not give the body poses, centres of mass, body Jacobians
    /// and per-body second-order terms: those are NaN after a compiled pass.
    /// [`Data::update_jacobians`] (body Jacobians wanted) and the dense passes
    /// still run the generic evaluation.
    ///
    /// # Errors
    /// Terms generated from another model (fingerprint or dimensions).
    pub fn use_compiled_terms(
        &mut self,
        model: &Model,
        terms: Arc<dyn CompiledTerms>,
    ) -> crate::error::Result<()> {
        crate::codegen::check_terms(model, &*terms)?;
        self.keep_compiled_terms(terms);
        Ok(())
    }

    /// [`Data::use_compiled_terms`] for terms already checked against the model.
    pub(crate) fn keep_compiled_terms(&mut self, terms: Arc<dyn CompiledTerms>) {
        self.compiled_kept = vec![0.0; terms.kept_len()];
        self.compiled_position_at_q = false;
        self.compiled = Some(terms);
        self.compiled_dynamics = false;
    }

    /// The generated terms in use, if any ([`Data::use_compiled_terms`]).
    pub fn compiled_terms(&self) -> Option<&Arc<dyn CompiledTerms>> {
        self.compiled.as_ref()
    }

    /// Position-level compiled pass at q (Φ, Φ_q, r, s, s_q); false without
    /// compiled terms.
    fn compiled_position(&mut self, model: &Model, q: &[f64]) -> bool {
        let Some(terms) = self.compiled.take() else {
            return false;
        };
        self.set_externally(model, q);
        let outputs = self.output_rows;
        let mut kept = std::mem::take(&mut self.compiled_kept);
        terms.evaluate_position_keeping(q, outputs, &mut self.terms_out(), &mut kept);
        self.compiled_kept = kept;
        self.compiled = Some(terms);
        self.compiled_position_at_q = true;
        true
    }

    /// The compiled second-order pass at (q, a), with M, S and Q^A; false without
    /// compiled terms.
    fn compiled_second_order(&mut self, model: &Model, q: &[f64], a: &[f64]) -> bool {
        let Some(terms) = self.compiled.take() else {
            return false;
        };
        // after the position pass at this q (the end of a chart or
        // forward-kinematics solve), the rest only
        let kept_valid = self.compiled_position_at_q && same_bits(self.q.as_slice(), q);
        if !kept_valid {
            // (after the position pass at this q, q, r and the flags are set)
            self.set_externally(model, q);
        }
        let outputs = self.output_rows;
        let kept = std::mem::take(&mut self.compiled_kept);
        if kept_valid {
            terms.evaluate_velocity(q, a, outputs, &mut self.terms_out(), &kept);
        } else {
            terms.evaluate(q, a, outputs, &mut self.terms_out());
        }
        self.compiled_kept = kept;
        self.compiled_a.copy_from_slice(a);
        self.compiled_dynamics = true;
        self.compiled = Some(terms);
        // the kept values are still those of this q only if they were before
        self.compiled_position_at_q = kept_valid;
        true
    }

    /// Where the generated code writes, in this data.
    fn terms_out(&mut self) -> TermsOut<'_> {
        TermsOut {
            phi: self.phi.as_mut_slice(),
            phi_q: self.phi_q.as_mut_slice(),
            phi_d: self.phi_d.as_mut_slice(),
            phi_dd: self.phi_dd.as_mut_slice(),
            s: self.s.as_mut_slice(),
            s_q: self.s_q.as_mut_slice(),
            s_d: self.s_d.as_mut_slice(),
            s_dd: self.s_dd.as_mut_slice(),
            m: self.compiled_m.as_mut_slice(),
            velocity_product: self.compiled_vp.as_mut_slice(),
            qa: self.compiled_qa.as_mut_slice(),
        }
    }

    /// M, S and Q^A of the last compiled second-order pass, if it was at (`q`, `a`).
    pub(crate) fn compiled_dynamics_at(
        &self,
        q: &[f64],
        a: &[f64],
    ) -> Option<(&DMatrix<f64>, &DVector<f64>, &DVector<f64>)> {
        (self.compiled_dynamics
            && same_bits(self.q.as_slice(), q)
            && same_bits(&self.compiled_a, a))
        .then_some((&self.compiled_m, &self.compiled_vp, &self.compiled_qa))
    }

    /// What a compiled pass does not give set to NaN (once after generic passes):
    /// rotations, origins, centres of mass, body Jacobians, per-body terms.
    fn forget_body_fields(&mut self) {
        if !self.body_fields_current {
            return;
        }
        self.body_fields_current = false;
        let nan3 = [f64::NAN; 3];
        self.rot.fill([nan3; 3]);
        for v in [
            &mut self.origin,
            &mut self.com,
            &mut self.omega,
            &mut self.v_com,
            &mut self.jw_dot_a,
            &mut self.jv_dot_a,
        ] {
            v.fill(nan3);
        }
        self.body_terms_current = false;
        self.jv.fill(f64::NAN);
        self.jw.fill(f64::NAN);
        self.body_jacobians_nan = true;
    }

    /// Values only (f64 pass): Φ, r, s, body poses and centres of mass.
    pub fn update_values(&mut self, model: &Model, q: &[f64]) {
        if self.compiled_position(model, q) {
            // the position part gave Φ_q and s_q as well: the Jacobian pass that
            // follows at this q (the end of a Newton iteration) has nothing to do
            return;
        }
        self.update_poses(model, q);
        self.rows_at_poses(model, q);
        self.inputs_unless_evaluated(model, q);
        self.values_at_q = true;
    }

    /// Before terms evaluated outside the passes are written in (generated code,
    /// [`crate::codegen::evaluate_into`]): the configuration and r = q[inputs] set,
    /// the poses, columns and body motions of earlier passes no longer reused, and
    /// what generated code does not give set to NaN ([`Data::forget_body_fields`]).
    pub(crate) fn set_externally(&mut self, model: &Model, q: &[f64]) {
        self.forget_body_fields();
        self.compiled_dynamics = false;
        self.q.as_mut_slice().copy_from_slice(q);
        self.write_inputs(model, q);
        self.values_at_q = false;
        self.compiled_position_at_q = false;
        self.columns_at_q = false;
        self.bias_valid = false;
    }

    /// r = q[inputs] when the passes do not evaluate the rows after Φ
    /// ([`Data::set_output_rows`]); r_q and r'' are constant (set by [`Data::new`]).
    fn inputs_unless_evaluated(&mut self, model: &Model, q: &[f64]) {
        if !self.output_rows {
            self.write_inputs(model, q);
        }
    }

    /// r = q[inputs].
    fn write_inputs(&mut self, model: &Model, q: &[f64]) {
        for (r, c) in self.r.as_mut_slice().iter_mut().zip(&model.inputs) {
            *r = q[c.0];
        }
    }

    /// Φ, r, s by an f64 pass of the rows at the poses of [`Data::update_poses`].
    fn rows_at_poses(&mut self, model: &Model, q: &[f64]) {
        let all = self.output_rows;
        leading_rows(model, q, &self.posesf[..], &mut self.outf, all);
        let rows = self.evaluated_rows(model);
        let values = self.outf[..rows].iter().copied();
        scatter_values((&mut self.phi, &mut self.r, &mut self.s), model, values);
    }

    /// The body poses (f64), rotations, origins and centres of mass at `q`, kept
    /// when the last pass was [`Data::update_values`] at this q; what depends on
    /// more than q is marked stale either way.
    fn update_poses(&mut self, model: &Model, q: &[f64]) {
        self.body_fields_current = true;
        self.compiled_position_at_q = false;
        self.compiled_dynamics = false;
        self.columns_at_q = false;
        self.bias_valid = false;
        self.body_terms_wanted = true;
        let kept = std::mem::take(&mut self.values_at_q) && same_bits(self.q.as_slice(), q);
        if kept {
            return;
        }
        self.q.copy_from_slice(q);
        body_poses(model, q, &mut self.posesf);
        for b in 0..model.bodies.len() {
            self.rot[b] = self.posesf[b].rot;
            self.origin[b] = self.posesf[b].trans;
            self.com[b] = com_position(model, &self.posesf, b);
        }
    }

    /// Values and first derivatives (chunked forward mode, [`CHUNK`] directions per
    /// pass): Φ_q, r_q, s_q and the body Jacobians J_v, J_ω.
    pub fn update_jacobians(&mut self, model: &Model, q: &[f64]) {
        self.jacobian_passes(model, q, true);
    }

    /// Values and Φ_q, r_q, s_q only (no body Jacobians): the kinematic part of
    /// [`Data::update_jacobians`].
    pub fn update_kinematic_jacobians(&mut self, model: &Model, q: &[f64]) {
        self.jacobian_passes(model, q, false);
    }

    /// The chunked forward-mode passes. Values come from one f64 pass, then the
    /// joint columns at q ([`crate::model::columns`]). Per chunk of [`CHUNK`]
    /// coordinates that some row depends on, the jets of the points the rows read
    /// come straight from the columns ([`ColumnJets`]; no jets through the tree), the chunk's
    /// coordinates are seeded for the rows that read them directly, and the rows
    /// are evaluated in jets; only the entries in each row's dependency set are
    /// written, the others are structurally zero and stay zero from [`Data::new`].
    /// The body Jacobians come from the columns too: J_ω = ω_j, J_v = v_Oj + ω_j × c.
    /// A chunk with a spherical-joint coordinate propagates its jets through the
    /// tree instead (only through the bodies that depend on it and that the rows
    /// name, or every body when the body Jacobians are wanted).
    fn jacobian_passes(&mut self, model: &Model, q: &[f64], bodies: bool) {
        if !bodies && self.compiled.is_some() {
            let done = self.compiled_position_at_q && same_bits(self.q.as_slice(), q);
            if done || self.compiled_position(model, q) {
                return;
            }
        }
        if bodies && std::mem::take(&mut self.body_jacobians_nan) {
            // the passes write the structural nonzeros only
            self.jv.fill(0.0);
            self.jw.fill(0.0);
        }
        self.update_poses(model, q);
        self.body_terms_wanted = bodies;
        joint_columns(model, &self.posesf, &mut self.cols);
        self.columns_at_q = true;
        self.columns_q.copy_from_slice(q);
        // Φ, r, s: the values of the first column chunk's jets (the rows evaluated
        // there are all rows, and their f64 parts are the f64 evaluation), else an
        // f64 pass of the rows.
        let values_from_jets = if self.narrow_column_path(model) {
            self.narrow_passes(model, q, bodies)
        } else {
            self.wide_passes(model, q, bodies)
        };
        if !values_from_jets {
            self.rows_at_poses(model, q);
        }
        self.inputs_unless_evaluated(model, q);
    }

    /// Whether the model differentiates in one narrow column chunk (k ≤ [`NARROW`],
    /// no spherical-joint coordinate, the columns path).
    fn narrow_column_path(&self, model: &Model) -> bool {
        model.nq() <= NARROW
            && self.path == DerivativePath::Columns
            && self.sparsity.column_chunk.first() == Some(&true)
    }

    /// The one narrow chunk; true if its jets set Φ, r, s.
    fn narrow_passes(&mut self, model: &Model, q: &[f64], bodies: bool) -> bool {
        let k = model.nq();
        let used = self.sparsity.chunk_used[0];
        if used {
            self.narrow_rows_from_columns(model, q);
            let rows = self.evaluated_rows(model);
            let values = self.narrow.out[..rows].iter().map(|v| v.re);
            scatter_values((&mut self.phi, &mut self.r, &mut self.s), model, values);
        }
        if bodies {
            self.chunk_bodies_from_columns(0, k);
        }
        used
    }

    /// The chunks of [`CHUNK`] coordinates; true if a column chunk's jets set Φ, r, s.
    fn wide_passes(&mut self, model: &Model, q: &[f64], bodies: bool) -> bool {
        let k = model.nq();
        let mut values_set = false;
        for (qi, &v) in self.wide.q.iter_mut().zip(q) {
            *qi = D8::constant(v);
        }
        for chunk in 0..self.sparsity.active.len() {
            let (start, end) = (chunk * CHUNK, ((chunk + 1) * CHUNK).min(k));
            let used = self.sparsity.chunk_used[chunk];
            if start >= end || (!bodies && !used) {
                continue;
            }
            let column = self.sparsity.column_chunk[chunk] && self.path == DerivativePath::Columns;
            for i in start..end {
                self.wide.q[i] = D8::variable(q[i], i - start);
            }
            if column {
                if used {
                    self.chunk_rows_from_columns(model, start, end);
                    if !values_set {
                        let rows = self.evaluated_rows(model);
                        let values = self.wide.out[..rows].iter().map(|v| v.re);
                        scatter_values((&mut self.phi, &mut self.r, &mut self.s), model, values);
                        values_set = true;
                    }
                }
                if bodies {
                    self.chunk_bodies_from_columns(start, end);
                }
            } else {
                self.chunk_through_tree(model, chunk, bodies);
            }
            for i in start..end {
                self.wide.q[i] = D8::constant(q[i]);
            }
        }
        values_set
    }

    /// Rows of one column chunk of the wide jets, and their derivatives.
    fn chunk_rows_from_columns(&mut self, model: &Model, start: usize, end: usize) {
        let (sp, geometry) = (&self.sparsity, (&self.posesf[..], &self.cols[..]));
        let jac = JacobianRows::new((&mut self.phi_q, &mut self.r_q, &mut self.s_q), model);
        let wide = &mut self.wide;
        let all = self.output_rows;
        wide.rows_and_derivatives_from_columns(model, sp, geometry, jac, (start, end), all);
    }

    /// The rows of a model with k ≤ [`NARROW`] coordinates in one narrow chunk.
    fn narrow_rows_from_columns(&mut self, model: &Model, q: &[f64]) {
        let k = model.nq();
        for (i, (qi, &v)) in self.narrow.q.iter_mut().zip(q).enumerate() {
            *qi = Jet::variable(v, i);
        }
        let (sp, geometry) = (&self.sparsity, (&self.posesf[..], &self.cols[..]));
        let jac = JacobianRows::new((&mut self.phi_q, &mut self.r_q, &mut self.s_q), model);
        let narrow = &mut self.narrow;
        let all = self.output_rows;
        narrow.rows_and_derivatives_from_columns(model, sp, geometry, jac, (0, k), all);
    }

    /// Body Jacobians of one column chunk: J_ω = ω_j, J_v = v_Oj + ω_j × c_b.
    fn chunk_bodies_from_columns(&mut self, start: usize, end: usize) {
        for (b, coords) in self.sparsity.body_coords.iter().enumerate() {
            let lo = coords.partition_point(|&c| c < start);
            for &col in coords[lo..].iter().take_while(|&&c| c < end) {
                let s = &self.cols[col];
                let v = s.point_velocity(&self.com[b]);
                for a in 0..3 {
                    self.jw[(3 * b + a, col)] = s.w[a];
                    self.jv[(3 * b + a, col)] = v[a];
                }
            }
        }
    }

    /// One chunk with jets propagated through the tree (chunks with a spherical
    /// coordinate): the rows, and the body Jacobians if `bodies`.
    fn chunk_through_tree(&mut self, model: &Model, chunk: usize, bodies: bool) {
        let (start, end) = (chunk * CHUNK, ((chunk + 1) * CHUNK).min(model.nq()));
        let sp = &self.sparsity;
        let named = if bodies { &self.every_body } else { &sp.named };
        let active = &sp.active[chunk];
        body_poses_sparse(
            model,
            &self.wide.q,
            &self.posesf,
            named,
            active,
            &mut self.wide.poses,
        );
        stacked_rows(
            model,
            &self.wide.q,
            &self.wide.poses[..],
            &mut self.wide.out,
        );
        self.write_row_derivatives(model, start, end);
        if !bodies {
            return;
        }
        let sp = &self.sparsity;
        for b in 0..model.bodies.len() {
            if !sp.active[chunk][b] {
                continue;
            }
            let c = com_position(model, &self.wide.poses, b);
            let jet = BodyJet {
                rot: &self.wide.poses[b].rot,
                com: &c,
                rot_value: &self.rot[b],
            };
            jet.scatter(
                b,
                &sp.body_coords[b],
                start..end,
                &mut self.jv,
                &mut self.jw,
            );
        }
    }

    /// Φ_q, r_q, s_q entries of coordinates `start..end` from the wide jets.
    fn write_row_derivatives(&mut self, model: &Model, start: usize, end: usize) {
        let jac = JacobianRows::new((&mut self.phi_q, &mut self.r_q, &mut self.s_q), model);
        let rows = self.wide.out.len();
        self.wide
            .write_rows(&self.sparsity, jac, (start, end), rows);
    }

    /// The former dense chunked passes (every body, every chunk, every entry), kept
    /// as the test oracle of the sparse passes of [`Data::update_jacobians`].
    #[doc(hidden)]
    pub fn update_jacobians_dense(&mut self, model: &Model, q: &[f64]) {
        self.compiled_position_at_q = false;
        if std::mem::take(&mut self.body_jacobians_nan) {
            self.jv.fill(0.0);
            self.jw.fill(0.0);
        }
        self.body_fields_current = true;
        self.compiled_dynamics = false;
        let bodies = true;
        let k = model.nq();
        self.q.copy_from_slice(q);
        self.values_at_q = false;
        let nb = model.bodies.len();
        let mut start = 0;
        // One pass at least (the values), then one per chunk of CHUNK directions.
        loop {
            let end = (start + CHUNK).min(k);
            for (i, qi) in self.wide.q.iter_mut().enumerate() {
                *qi = if (start..end).contains(&i) {
                    D8::variable(q[i], i - start)
                } else {
                    D8::constant(q[i])
                };
            }
            stacked(
                model,
                &self.wide.q,
                &mut self.wide.poses,
                &mut self.wide.out,
            );
            let mut jac = JacobianRows::new((&mut self.phi_q, &mut self.r_q, &mut self.s_q), model);
            for (row, v) in self.wide.out.iter().enumerate() {
                let (entries, stride, r) = jac.target(row);
                for col in start..end {
                    entries[col * stride + r] = eps(v, col - start);
                }
            }
            for b in 0..if bodies { nb } else { 0 } {
                let pose = &self.wide.poses[b];
                let c = com_position(model, &self.wide.poses, b);
                let rre = map3(&pose.rot, |x| x.re);
                let jet = BodyJet {
                    rot: &pose.rot,
                    com: &c,
                    rot_value: &rre,
                };
                jet.scatter(
                    b,
                    &self.body_coords[b],
                    start..end,
                    &mut self.jv,
                    &mut self.jw,
                );
                if start == 0 {
                    self.rot[b] = rre;
                    self.origin[b] = pose.trans.map(|x| x.re);
                    self.com[b] = c.map(|x| x.re);
                }
            }
            start = end;
            if start >= k {
                break;
            }
        }
        let values = self.wide.out.iter().map(|v| v.re);
        scatter_values((&mut self.phi, &mut self.r, &mut self.s), model, values);
    }

    /// Second directional derivatives along `a`: Φ''[a, a], r''[a, a], s''[a, a]
    /// (docs/equations.md: (f_q a)_q a = f''[a, a]), Φ_q a, s_q a, and per body
    /// J̇_v a = p_com''[a, a], J̇_ω a = vee(R''[a, a] Rᵀ), v_com, ω.
    ///
    /// Without spherical joints: one f64 pass of the poses and the joint columns,
    /// the body velocities and accelerations at q̈ = 0 along `a` (the RNEA forward
    /// sweep, [`crate::model::columns`]), which give the per-body terms directly and
    /// the second-order duals of the points the rows read ([`MotionDual2`]); only
    /// the rows are evaluated in duals. With a spherical joint, the dense pass
    /// ([`Data::update_second_order_dense`]).
    pub fn update_second_order(&mut self, model: &Model, q: &[f64], a: &[f64]) {
        self.bias_valid = false;
        if self.compiled_second_order(model, q, a) {
            return;
        }
        if self.sparsity.spherical || self.path == DerivativePath::TreeJets {
            self.update_second_order_dense(model, q, a);
            return;
        }
        // The poses and columns of the Jacobian pass at the same q are reused.
        if !(self.columns_at_q && same_bits(&self.columns_q, q)) {
            self.body_terms_wanted = true;
            self.values_at_q = false;
            body_poses(model, q, &mut self.posesf);
            joint_columns(model, &self.posesf, &mut self.cols);
            self.columns_at_q = true;
            self.columns_q.copy_from_slice(q);
        }
        velocities_and_bias(model, &self.cols, a, &mut self.vel, &mut self.acc);
        self.bias_valid = true;
        self.bias_a.copy_from_slice(a);
        self.second_order_body_terms(model);
        for ((d, &qi), &ai) in self.q2.iter_mut().zip(q).zip(a) {
            *d = Dual2_64::new(qi, ai, 0.0);
        }
        let (poses, vel, acc) = (&self.posesf[..], &self.vel[..], &self.acc[..]);
        let geometry = MotionDual2 {
            poses,
            vel,
            acc,
            plane: model.plane,
        };
        leading_rows(model, &self.q2, &geometry, &mut self.out2, self.output_rows);
        self.copy_second_order_rows(model);
    }

    /// The per-body terms of the second-order pass from the body velocities and
    /// accelerations at q̈ = 0, when wanted; otherwise they are set to NaN (once).
    fn second_order_body_terms(&mut self, model: &Model) {
        if !self.body_terms_wanted {
            if self.body_terms_current {
                for v in [
                    &mut self.omega,
                    &mut self.v_com,
                    &mut self.jw_dot_a,
                    &mut self.jv_dot_a,
                ] {
                    v.fill([f64::NAN; 3]);
                }
                self.body_terms_current = false;
            }
            return;
        }
        self.body_terms_current = true;
        for b in 0..model.bodies.len() {
            let (v, ac) = (&self.vel[b], &self.acc[b]);
            let c = com_position(model, &self.posesf, b);
            let vc = v.point_velocity(&c);
            let wvc = cross(&v.w, &vc);
            let ac_c = ac.point_velocity(&c);
            self.omega[b] = v.w;
            self.v_com[b] = vc;
            self.jw_dot_a[b] = ac.w;
            self.jv_dot_a[b] = [ac_c[0] + wvc[0], ac_c[1] + wvc[1], ac_c[2] + wvc[2]];
        }
    }

    /// Φ''[a, a], Φ_q a, r''[a, a], s''[a, a] and s_q a from the duals in `out2`.
    fn copy_second_order_rows(&mut self, model: &Model) {
        let (nc, n) = (model.nc(), model.ny());
        let rows = self.evaluated_rows(model);
        for (i, v) in self.out2[..rows].iter().enumerate() {
            if i < nc {
                self.phi_dd[i] = v.v2;
                self.phi_d[i] = v.v1;
            } else if i < nc + n {
                self.r_dd[i - nc] = v.v2;
            } else {
                self.s_dd[i - nc - n] = v.v2;
                self.s_d[i - nc - n] = v.v1;
            }
        }
    }

    /// The dense second-order pass (one second-order dual pass through every body),
    /// the test oracle of [`Data::update_second_order`] and its path for models with
    /// a spherical joint.
    #[doc(hidden)]
    pub fn update_second_order_dense(&mut self, model: &Model, q: &[f64], a: &[f64]) {
        self.body_terms_current = true;
        self.compiled_dynamics = false;
        self.compiled_position_at_q = false;
        for ((d, &qi), &ai) in self.q2.iter_mut().zip(q).zip(a) {
            *d = Dual2_64::new(qi, ai, 0.0);
        }
        stacked(model, &self.q2, &mut self.poses2, &mut self.out2);
        self.copy_second_order_rows(model);
        for b in 0..model.bodies.len() {
            let pose = &self.poses2[b];
            let c = com_position(model, &self.poses2, b);
            self.jv_dot_a[b] = c.map(|x| x.v2);
            self.v_com[b] = c.map(|x| x.v1);
            let rre = map3(&pose.rot, |x| x.re);
            let r1 = map3(&pose.rot, |x| x.v1);
            let r2 = map3(&pose.rot, |x| x.v2);
            self.omega[b] = vee_skew(&mul_tr(&r1, &rre));
            self.jw_dot_a[b] = vee_skew(&mul_tr(&r2, &rre));
        }
    }

    /// The body poses and the revolute and prismatic joint columns of the last
    /// derivative pass, if it was at `q` (the spherical-joint entries of the columns
    /// are not set).
    pub(crate) fn poses_and_columns_at(&self, q: &[f64]) -> Option<(&[Pose<f64>], &[Motion])> {
        (self.columns_at_q && same_bits(&self.columns_q, q))
            .then_some((&self.posesf[..], &self.cols[..]))
    }

    /// The body spatial velocities and accelerations at q̈ = 0 of the last
    /// second-order pass ([`crate::model::columns::velocities_and_bias`]), if it was
    /// at (`q`, `a`) (never for a model with a spherical joint).
    pub(crate) fn bias_at(&self, q: &[f64], a: &[f64]) -> Option<(&[Motion], &[Motion])> {
        (self.bias_valid
            && self.columns_at_q
            && same_bits(&self.columns_q, q)
            && same_bits(&self.bias_a, a))
        .then_some((&self.vel[..], &self.acc[..]))
    }

    /// Rows 3b..3b+3 of `jv` as a view.
    pub fn jv_body(&self, b: usize) -> nalgebra::DMatrixView<'_, f64> {
        self.jv.rows(3 * b, 3)
    }

    /// Rows 3b..3b+3 of `jw` as a view.
    pub fn jw_body(&self, b: usize) -> nalgebra::DMatrixView<'_, f64> {
        self.jw.rows(3 * b, 3)
    }

    /// Ω_q = [Φ_q; r_q] (k × k), written into `out` (Eq. 4.4).
    pub fn omega_q_into(&self, out: &mut DMatrix<f64>) {
        stack_rows(&self.phi_q, &self.r_q, out);
    }

    /// Λ_q = [Φ_q; s_q] ((k − n + m) × k), written into `out` (Eq. 4.5).
    pub fn lambda_q_into(&self, out: &mut DMatrix<f64>) {
        stack_rows(&self.phi_q, &self.s_q, out);
    }
}
