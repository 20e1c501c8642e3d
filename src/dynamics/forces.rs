//! Force elements and their generalized forces P (k-vector in q-space).
//!
//! Every element maps to q-space: actuator forces P^y through r_qᵀ, task forces P^z
//! through s_qᵀ, joint limits and damping directly. The formulations then use P
//! in place of r_qᵀP^y + s_qᵀP^z (+ other applied forces) in Eqs. (4.23) and (4.35);
//! this is the same equation because r_q f' = I and s_q H = [I 0].

use crate::description::expr::Expr;
use crate::dynamics::Dynamics;
use crate::math::linalg::sub_scaled_symmetric_product;
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::DVector;

/// A scalar function of time: a constant or an expression in `t` (and model-free
/// constants and functions, see [`crate::description::expr`]).
#[derive(Debug, Clone, PartialEq)]
pub enum TimeFunction {
    /// A constant.
    Constant(f64),
    /// An expression in `t`.
    Expr(Expr),
}

impl TimeFunction {
    /// Evaluate at time t (a non-finite value is returned as an error string).
    pub fn eval(&self, t: f64) -> Result<f64, String> {
        match self {
            TimeFunction::Constant(v) => Ok(*v),
            TimeFunction::Expr(e) => e
                .eval(&|n| if n == "t" { Some(t) } else { None })
                .map_err(|e| e.to_string()),
        }
    }
}

/// One exponential limit spring on a coordinate (docs/material_loader.md):
/// P_i = K (exp((lo − q_i)/δ) − exp((q_i − hi)/δ)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitSpring {
    /// Coordinate index.
    pub coord: usize,
    /// Lower limit.
    pub lo: f64,
    /// Upper limit.
    pub hi: f64,
    /// Force scale K.
    pub k: f64,
    /// Length scale δ.
    pub delta: f64,
}

impl LimitSpring {
    /// The force at q_i.
    #[inline]
    pub fn force(&self, qi: f64) -> f64 {
        self.k * (((self.lo - qi) / self.delta).exp() - ((qi - self.hi) / self.delta).exp())
    }

    /// The potential V with −dV/dq = force, zero in the middle of the range.
    pub fn potential(&self, qi: f64) -> f64 {
        let v = |q: f64| {
            self.k
                * self.delta
                * (((self.lo - q) / self.delta).exp() + ((q - self.hi) / self.delta).exp())
        };
        v(qi) - v(0.5 * (self.lo + self.hi))
    }
}

/// A force element.
#[derive(Debug, Clone, PartialEq)]
pub enum ForceElement {
    /// A force P^y_i at input i (mapped by r_qᵀ).
    Input {
        /// Input index.
        input: usize,
        /// Value over time.
        value: TimeFunction,
    },
    /// A task force P^z_i at output i (mapped by s_qᵀ).
    Task {
        /// Output index.
        output: usize,
        /// Value over time.
        value: TimeFunction,
    },
    /// A generalized force on a coordinate.
    Coordinate {
        /// Coordinate index.
        coord: usize,
        /// Value over time.
        value: TimeFunction,
    },
    /// Exponential limit springs.
    Limits(Vec<LimitSpring>),
    /// The dissipative force −c M q̇ (the paper's "10 ∇_q̇ T" with c = 10).
    KineticDamping {
        /// Coefficient c (1/s).
        c: f64,
    },
    /// The proximity limits declared in the model (`proximity:` pairs): an
    /// exponential repulsion along the contact normal at the witness points,
    /// mapped through the point Jacobians (`crate::dynamics::proximity`).
    Proximity,
    /// Viscous damping −c q̇_i on one coordinate.
    Viscous {
        /// Coordinate index.
        coord: usize,
        /// Coefficient.
        c: f64,
    },
}

/// The applied forces of a simulation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Forces {
    /// Elements.
    pub elements: Vec<ForceElement>,
}

/// An error evaluating a force (a bad time function).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("force element #{index}: {message}")]
pub struct ForceError {
    /// Element index.
    pub index: usize,
    /// What went wrong.
    pub message: String,
}

impl Forces {
    /// Structural limit springs from the model's coordinate limits.
    pub fn limits_from_model(model: &Model, k: f64, delta: f64) -> ForceElement {
        ForceElement::Limits(
            model
                .coordinates
                .iter()
                .enumerate()
                .filter_map(|(i, c)| {
                    c.limits.map(|(lo, hi)| LimitSpring {
                        coord: i,
                        lo,
                        hi,
                        k,
                        delta,
                    })
                })
                .collect(),
        )
    }

    /// Generalized force P at (t, q, q̇): `data` must hold the Jacobians at q and
    /// `dynamics` M(q) (for kinetic damping). Writes `out` (length k).
    pub fn generalized(
        &self,
        model: &Model,
        t: f64,
        q: &[f64],
        qdot: &[f64],
        data: &Data,
        dynamics: &Dynamics,
        out: &mut DVector<f64>,
    ) -> Result<(), ForceError> {
        // slices, not nalgebra's strided iterators: this runs on every step
        out.as_mut_slice().fill(0.0);
        let k = model.nq();
        for (index, e) in self.elements.iter().enumerate() {
            match e {
                ForceElement::Input { input, value } => {
                    let f = value
                        .eval(t)
                        .map_err(|message| ForceError { index, message })?;
                    for j in 0..k {
                        out[j] += data.r_q[(*input, j)] * f;
                    }
                }
                ForceElement::Task { output, value } => {
                    let f = value
                        .eval(t)
                        .map_err(|message| ForceError { index, message })?;
                    for j in 0..k {
                        out[j] += data.s_q[(*output, j)] * f;
                    }
                }
                ForceElement::Coordinate { coord, value } => {
                    out[*coord] += value
                        .eval(t)
                        .map_err(|message| ForceError { index, message })?;
                }
                ForceElement::Limits(springs) => {
                    let out = out.as_mut_slice();
                    for s in springs {
                        out[s.coord] += s.force(q[s.coord]);
                    }
                }
                ForceElement::KineticDamping { c } => {
                    // row i of M is its column i (M is symmetric to the bit: the
                    // CRBA writes both triangles), contiguous in column-major storage
                    let (m, out) = (dynamics.m.as_slice(), out.as_mut_slice());
                    if qdot.len() != k || m.len() != k * k || out.len() != k {
                        return Err(ForceError {
                            index,
                            message: format!(
                                "kinetic damping needs q̇ and M of the model's {k} coordinates (q̇ has {}, M {} entries)",
                                qdot.len(),
                                m.len()
                            ),
                        });
                    }
                    sub_scaled_symmetric_product(m, qdot, *c, out);
                }
                ForceElement::Viscous { coord, c } => out[*coord] -= c * qdot[*coord],
                ForceElement::Proximity => {
                    crate::dynamics::proximity::add_proximity_generalized_forces(model, data, out);
                }
            }
        }
        if let Some(i) = out.as_slice().iter().position(|x| !x.is_finite()) {
            // Find the element responsible by re-evaluating the elements one at a time.
            let index = self.elements.iter().position(|e| match e {
                ForceElement::Limits(springs) => {
                    springs.iter().any(|s| !s.force(q[s.coord]).is_finite())
                }
                ForceElement::Input { value, .. }
                | ForceElement::Task { value, .. }
                | ForceElement::Coordinate { value, .. } => {
                    value.eval(t).map(|v| !v.is_finite()).unwrap_or(true)
                }
                _ => false,
            });
            return Err(ForceError {
                index: index.unwrap_or(0),
                message: format!("the generalized force on coordinate {i} is not finite at t = {t} (a limit spring far beyond its limit, or a non-finite state?)"),
            });
        }
        Ok(())
    }

    /// Potential energy of the conservative elements (limit springs, proximity
    /// limits); `data` must hold the configuration q (values, for proximity).
    pub fn potential(&self, model: &Model, q: &[f64], data: &Data) -> f64 {
        let mut v = 0.0;
        for e in &self.elements {
            match e {
                ForceElement::Limits(springs) => {
                    for s in springs {
                        v += s.potential(q[s.coord]);
                    }
                }
                ForceElement::Proximity => {
                    v += crate::dynamics::proximity::proximity_potential(model, data)
                }
                _ => {}
            }
        }
        v
    }

    /// Whether every element is conservative (energy conservation is meaningful).
    pub fn is_conservative(&self) -> bool {
        self.elements
            .iter()
            .all(|e| matches!(e, ForceElement::Limits(_) | ForceElement::Proximity))
    }
}
