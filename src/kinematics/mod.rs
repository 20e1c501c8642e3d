//! Configuration-level kinematics (paper §4.1).
//!
//! - [`maps`]: Φ(q), r(q), s(q) and body poses, written once, generic over the scalar;
//! - [`assembly`]: projection onto Φ(q) = 0;
//! - [`forward_kinematics`]: q = f(y), f′(y) and K (Eqs. 4.4–4.7, 4.20);
//! - [`chart`]: the charts of q = g(z, v) with self-motion coordinates (§4.1.5);
//! - [`singularity`]: the regular set and the singular sets (§4.1.2–4.1.4);
//! - [`selfmotion`]: the self-motion manifold SMM(z) (Eq. 4.18).

pub mod assembly;
pub mod chart;
mod chart_kernels;
pub mod forward_kinematics;
pub mod maps;
pub mod selfmotion;
pub mod singularity;
