//! Code generation: a model's terms as straight-line Rust, for the machines whose
//! right-hand side runs thousands of times per control cycle (model predictive
//! control, parameter sweeps).
//!
//! `compound codegen MODEL --out FILE.rs` records the generic evaluation of the
//! model once on a symbolic scalar (`codegen/sym.rs`): the same functions the dual numbers
//! differentiate (body poses, the rows Φ, r, s, centres of mass) with every
//! structural zero and constant of the model folded and every repeated
//! subexpression shared; derivatives are taken on that graph in forward mode
//! (`codegen/trace.rs`: the chain rule a dual number applies, applied once instead of at
//! every call). The file defines one type implementing [`CompiledTerms`]; a crate
//! that includes it hands it to a formulation
//! ([`crate::formulation::BaumgarteSystem::use_compiled_terms`]), which then
//! evaluates
//!
//! - Φ, Φ_q, Φ_q q̇, Φ''[q̇, q̇] and s, s_q, s_q q̇, s''[q̇, q̇] (r is q\[inputs\]),
//! - M, S and Q^A (docs/dynamics.md §1.1's Jacobian form, equal to the recursive
//!   algorithms to rounding),
//!
//! in one call instead of the derivative passes and the recursive dynamics. The
//! generated file carries the fingerprint of the model it came from; a formulation
//! refuses terms whose fingerprint is not its model's.
//!
//! Supported: revolute, prismatic and fixed joints, every constraint, input and
//! output kind. A spherical joint, or a model whose graph exceeds
//! 400 000 expression nodes (a long chain, where the recursive algorithms are the
//! faster ones), gives an error naming it.

mod emit;
pub(crate) mod sym;
pub(crate) mod trace;

use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::model::data::Data;
use crate::model::Model;

/// The dimensions of a model's generated terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TermDims {
    /// Coordinates k.
    pub k: usize,
    /// Constraint rows nc.
    pub nc: usize,
    /// Outputs m.
    pub m: usize,
}

/// Where generated code writes the terms at (q, q̇); matrices column-major.
#[derive(Debug)]
pub struct TermsOut<'a> {
    /// Φ(q) (nc).
    pub phi: &'a mut [f64],
    /// Φ_q (nc × k).
    pub phi_q: &'a mut [f64],
    /// Φ_q q̇ (nc).
    pub phi_d: &'a mut [f64],
    /// Φ''[q̇, q̇] (nc).
    pub phi_dd: &'a mut [f64],
    /// s(q) (m).
    pub s: &'a mut [f64],
    /// s_q (m × k).
    pub s_q: &'a mut [f64],
    /// s_q q̇ (m).
    pub s_d: &'a mut [f64],
    /// s''[q̇, q̇] (m).
    pub s_dd: &'a mut [f64],
    /// M(q) (k × k).
    pub m: &'a mut [f64],
    /// S(q, q̇), the velocity-product force (k).
    pub velocity_product: &'a mut [f64],
    /// Q^A(q), gravity (k).
    pub qa: &'a mut [f64],
}

/// A model's terms as generated code (`compound codegen`).
pub trait CompiledTerms: Send + Sync + std::fmt::Debug {
    /// The fingerprint of the model the code was generated from ([`fingerprint`]).
    fn fingerprint(&self) -> u64;
    /// The dimensions of that model.
    fn dims(&self) -> TermDims;
    /// The terms at (q, q̇) into `o`; the outputs' (s, s_q, s_q q̇, s'') only if
    /// `outputs` (else those fields are untouched). Panics when a slice is shorter
    /// than [`CompiledTerms::dims`] asks: call it through [`evaluate_into`], which
    /// checks.
    fn evaluate(&self, q: &[f64], qd: &[f64], outputs: bool, o: &mut TermsOut<'_>);
    /// Φ and Φ_q (and s, s_q if `outputs`) at q into `o`, its other fields
    /// untouched: the position-level part of [`CompiledTerms::evaluate`], the same
    /// numbers, for Newton iterations. Panics as `evaluate` does.
    fn evaluate_position(&self, q: &[f64], outputs: bool, o: &mut TermsOut<'_>);
    /// The number of values [`CompiledTerms::evaluate_position_keeping`] keeps for
    /// [`CompiledTerms::evaluate_velocity`] (0 by default).
    fn kept_len(&self) -> usize {
        0
    }
    /// [`CompiledTerms::evaluate_position`], also writing into `kept` (of
    /// [`CompiledTerms::kept_len`]) the values of q that
    /// [`CompiledTerms::evaluate_velocity`] reads instead of evaluating them
    /// again (the generated code keeps the sines, cosines and arc tangents of Φ
    /// and Φ_q). The default keeps nothing.
    fn evaluate_position_keeping(
        &self,
        q: &[f64],
        outputs: bool,
        o: &mut TermsOut<'_>,
        kept: &mut [f64],
    ) {
        let _ = kept;
        self.evaluate_position(q, outputs, o);
    }
    /// The fields of [`CompiledTerms::evaluate`] other than Φ, Φ_q, s and s_q at
    /// (q, q̇), for an `o` that holds the numbers of
    /// [`CompiledTerms::evaluate_position_keeping`] at the same q and `outputs`,
    /// and `kept` what it kept: the second-order pass after a Newton iteration
    /// that ended at q, without the position-level stores and the long-latency
    /// operations already done. The same numbers as `evaluate`. The default calls
    /// `evaluate`. Panics as `evaluate` does.
    fn evaluate_velocity(
        &self,
        q: &[f64],
        qd: &[f64],
        outputs: bool,
        o: &mut TermsOut<'_>,
        kept: &[f64],
    ) {
        let _ = kept;
        self.evaluate(q, qd, outputs, o);
    }
}

/// Generated source and the fingerprint it carries.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Generated {
    /// The Rust source file.
    pub source: String,
    /// Its [`CompiledTerms::fingerprint`] (equal to [`fingerprint`] of the model).
    pub fingerprint: u64,
}

/// The Rust source of `model`'s terms as the type `type_name` implementing
/// [`CompiledTerms`] (module docs), with its fingerprint.
pub fn generate(model: &Model, type_name: &str) -> Result<Generated> {
    if !is_identifier(type_name) {
        return Err(Error::numerical(
            "code generation",
            format!("`{type_name}` is not a Rust type name"),
            vec![],
            Some("give a name of letters, digits and underscores that starts with a letter, e.g. `MaterialLoader`".into()),
        ));
    }
    let traced = record(model)?;
    let (source, fingerprint) = emit::source_file(&traced, &model.name, type_name);
    Ok(Generated {
        source,
        fingerprint,
    })
}

/// The fingerprint of `model`'s generated terms: equal to
/// [`CompiledTerms::fingerprint`] of the code [`generate`] gives for it, and
/// different for a model whose terms differ.
pub fn fingerprint(model: &Model) -> Result<u64> {
    Ok(emit::fingerprint(&record(model)?))
}

/// The recording of `model` at its initial guess and a unit velocity (the values
/// only serve the recording; the graph holds at every state).
fn record(model: &Model) -> Result<trace::TracedTerms> {
    let qd = vec![1.0; model.nq()];
    trace::trace_terms(model, &model.q_guess, &qd)
}

/// The dimensions of `model`'s terms.
fn model_dims(model: &Model) -> TermDims {
    TermDims {
        k: model.nq(),
        nc: model.nc(),
        m: model.nz(),
    }
}

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_ascii_alphabetic())
        && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}

/// Check that `terms` were generated from `model` (fingerprint and dimensions).
pub fn check_terms(model: &Model, terms: &dyn CompiledTerms) -> Result<()> {
    let dims = model_dims(model);
    let fp = fingerprint(model)?;
    if terms.dims() != dims || terms.fingerprint() != fp {
        return Err(Error::numerical(
            "code generation",
            format!(
                "the compiled terms (fingerprint {:#018x}, {:?}) were not generated from model `{}` (fingerprint {fp:#018x}, {dims:?})",
                terms.fingerprint(),
                terms.dims(),
                model.name
            ),
            vec![],
            Some("regenerate them with `compound codegen` from this model".into()),
        ));
    }
    Ok(())
}

/// Evaluate `terms` at (`q`, `qd`) into `data` (Φ, Φ_q, Φ_q q̇, Φ'', r, and s,
/// s_q, s_q q̇, s'' if `outputs`) and `dynamics` (M, S, Q^A, q̇), after checking
/// the lengths. What the generated code does not give (body Jacobians and poses,
/// the spatial tree) is marked stale in `data` and `dynamics`.
pub fn evaluate_into(
    model: &Model,
    terms: &dyn CompiledTerms,
    (q, qd): (&[f64], &[f64]),
    outputs: bool,
    data: &mut Data,
    dynamics: &mut Dynamics,
) -> Result<()> {
    let k = model.nq();
    let dims = model_dims(model);
    if q.len() != k || qd.len() != k || terms.dims() != dims {
        return Err(Error::numerical(
            "compiled terms",
            format!(
                "q has {} and q̇ {} entries, the model has {dims:?} and the terms {:?}",
                q.len(),
                qd.len(),
                terms.dims()
            ),
            vec![],
            Some("use terms generated from this model (`check_terms`)".into()),
        ));
    }
    data.set_externally(model, q);
    dynamics.set_externally(qd);
    let mut out = TermsOut {
        phi: data.phi.as_mut_slice(),
        phi_q: data.phi_q.as_mut_slice(),
        phi_d: data.phi_d.as_mut_slice(),
        phi_dd: data.phi_dd.as_mut_slice(),
        s: data.s.as_mut_slice(),
        s_q: data.s_q.as_mut_slice(),
        s_d: data.s_d.as_mut_slice(),
        s_dd: data.s_dd.as_mut_slice(),
        m: dynamics.m.as_mut_slice(),
        velocity_product: dynamics.velocity_product.as_mut_slice(),
        qa: dynamics.qa.as_mut_slice(),
    };
    terms.evaluate(q, qd, outputs, &mut out);
    Ok(())
}

/// The recorded graph of a model evaluated by an interpreter: the generated
/// code's numbers without compiling it (its test oracle; it allocates).
#[doc(hidden)]
#[derive(Debug)]
pub struct Interpreted {
    traced: trace::TracedTerms,
    fp: u64,
}

impl Interpreted {
    /// Record `model`.
    pub fn new(model: &Model) -> Result<Interpreted> {
        let traced = record(model)?;
        let fp = emit::fingerprint(&traced);
        Ok(Interpreted { traced, fp })
    }
}

impl CompiledTerms for Interpreted {
    fn fingerprint(&self) -> u64 {
        self.fp
    }
    fn dims(&self) -> TermDims {
        TermDims {
            k: self.traced.k,
            nc: self.traced.nc,
            m: self.traced.m,
        }
    }
    fn evaluate_position(&self, q: &[f64], outputs: bool, o: &mut TermsOut<'_>) {
        let vars: Vec<f64> = q.iter().chain(q).copied().collect();
        let v = self.traced.tape.evaluate(&vars);
        let outs: [&mut [f64]; 4] = [&mut *o.phi, &mut *o.phi_q, &mut *o.s, &mut *o.s_q];
        let fields = self
            .traced
            .fields
            .iter()
            .filter(|(name, _)| emit::POSITION_FIELDS.contains(name));
        for ((name, entries), out) in fields.zip(outs) {
            if !outputs && name.starts_with('s') {
                continue;
            }
            for (x, &e) in out.iter_mut().zip(entries) {
                *x = v[e as usize];
            }
        }
    }
    fn evaluate(&self, q: &[f64], qd: &[f64], outputs: bool, o: &mut TermsOut<'_>) {
        let vars: Vec<f64> = q.iter().chain(qd).copied().collect();
        let v = self.traced.tape.evaluate(&vars);
        let outs: [&mut [f64]; 11] = [
            &mut *o.phi,
            &mut *o.phi_q,
            &mut *o.phi_d,
            &mut *o.phi_dd,
            &mut *o.s,
            &mut *o.s_q,
            &mut *o.s_d,
            &mut *o.s_dd,
            &mut *o.m,
            &mut *o.velocity_product,
            &mut *o.qa,
        ];
        for ((name, entries), out) in self.traced.fields.iter().zip(outs) {
            if !outputs && name.starts_with('s') {
                continue;
            }
            for (x, &e) in out.iter_mut().zip(entries) {
                *x = v[e as usize];
            }
        }
    }
}
