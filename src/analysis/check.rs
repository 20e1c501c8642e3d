//! The `compound check` report: dimensions, coordinates, constraints, and the
//! conditioning of Ω_q and Λ_q at the initial configuration.

use crate::model::data::Data;
use crate::model::{CoordinateKind, Model};
use nalgebra::DMatrix;
use serde::Serialize;
use std::fmt::Write;

/// One coordinate in the report.
#[derive(Debug, Clone, Serialize)]
pub struct CoordinateReport {
    /// Name.
    pub name: String,
    /// `joint <name>` or `actuator <name>`.
    pub kind: String,
    /// `input` or `passive`.
    pub role: String,
    /// Value at the checked configuration.
    pub value: f64,
    /// Limits, if any.
    pub limits: Option<(f64, f64)>,
}

/// The report of `compound check`.
#[derive(Debug, Clone, Serialize)]
pub struct CheckReport {
    /// Model name.
    pub name: String,
    /// k.
    pub k: usize,
    /// n.
    pub n: usize,
    /// m.
    pub m: usize,
    /// n − m.
    pub self_motion_dim: usize,
    /// Coordinate names in q order.
    pub coordinates: Vec<String>,
    /// Details per coordinate.
    pub coordinate_details: Vec<CoordinateReport>,
    /// Constraint blocks with their row counts.
    pub constraints: Vec<(String, usize)>,
    /// Input coordinate names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// Configuration checked, in q order.
    pub q0: Vec<f64>,
    /// Whether q0 was completed by assembly.
    pub assembled: bool,
    /// |Φ(q0)|.
    pub constraint_residual: f64,
    /// Smallest singular value of Ω_q(q0) = [Φ_q; r_q] (k × k): zero means the
    /// inputs do not determine the configuration (Eq. 4.10).
    pub omega_q_min_singular_value: f64,
    /// Smallest singular value of Λ_q(q0) = [Φ_q; s_q]: zero means the outputs are
    /// dependent or the task is singular (Eq. 4.10).
    pub lambda_q_min_singular_value: f64,
    /// Smallest singular value of Φ_q(q0) (full row rank needed).
    pub phi_q_min_singular_value: f64,
    /// Outputs at q0.
    pub z0: Vec<f64>,
    /// Input forces holding the machine at rest at q0 against gravity, with the
    /// chamber pressures of hydraulic inputs (None: Ω_q singular).
    pub static_forces: Option<Vec<crate::analysis::static_forces::StaticForce>>,
    /// For each self-motion coordinate, the coordinates it moves per unit (the
    /// columns of V at q0).
    pub self_motion_basis: Option<Vec<Vec<crate::analysis::self_motion_words::CoordinateRate>>>,
}

/// Smallest singular value ([`crate::math::linalg::min_singular_value`]); +∞ for an
/// empty matrix (no rows: nothing can lose rank), 0 (treated as singular) where the
/// matrix has non-finite entries or the SVD does not converge.
pub fn min_singular_value(a: &DMatrix<f64>) -> f64 {
    use crate::math::linalg::{min_singular_value, LinalgError};
    match min_singular_value(a) {
        Ok(s) => s,
        Err(LinalgError::Empty { .. }) => f64::INFINITY,
        Err(_) => 0.0,
    }
}

/// Build the report at configuration `q0`.
pub fn check_report(model: &Model, q0: &[f64], assembled: bool) -> CheckReport {
    let mut d = Data::new(model);
    d.update_jacobians(model, q0);
    let (k, nc, m) = (model.nq(), model.nc(), model.nz());
    let mut om = DMatrix::zeros(k, k);
    d.omega_q_into(&mut om);
    let mut la = DMatrix::zeros(nc + m, k);
    d.lambda_q_into(&mut la);
    let coordinate_details = model
        .coordinates
        .iter()
        .zip(q0)
        .map(|(c, &v)| CoordinateReport {
            name: c.name.clone(),
            kind: match c.kind {
                CoordinateKind::Joint { joint, .. } => {
                    format!("joint {}", model.joints[joint.0].name)
                }
                CoordinateKind::ActuatorLength { actuator } => {
                    format!("actuator {}", model.actuators[actuator].name)
                }
            },
            role: if c.is_input { "input" } else { "passive" }.into(),
            value: v,
            limits: c.limits,
        })
        .collect();
    CheckReport {
        name: model.name.clone(),
        k,
        n: model.ny(),
        m,
        self_motion_dim: model.nv(),
        coordinates: model.coordinate_names(),
        coordinate_details,
        constraints: model
            .constraints
            .iter()
            .map(|c| (c.name.clone(), c.constraint.rows()))
            .collect(),
        inputs: model
            .inputs
            .iter()
            .map(|c| model.coordinates[c.0].name.clone())
            .collect(),
        outputs: model.outputs.iter().map(|o| o.name.clone()).collect(),
        q0: q0.to_vec(),
        assembled,
        constraint_residual: d.phi.norm(),
        omega_q_min_singular_value: min_singular_value(&om),
        lambda_q_min_singular_value: min_singular_value(&la),
        phi_q_min_singular_value: min_singular_value(&d.phi_q),
        z0: d.s.iter().copied().collect(),
        static_forces: crate::analysis::static_forces::static_input_forces(model, q0),
        self_motion_basis: crate::analysis::self_motion_words::self_motion_directions(model, q0),
    }
}

impl CheckReport {
    /// Human-readable text.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "model {}", self.name);
        let _ = writeln!(
            s,
            "  k = {} coordinates, n = {} inputs, m = {} outputs, k - n = {} constraint equations, n - m = {} self-motion coordinates",
            self.k,
            self.n,
            self.m,
            self.k - self.n,
            self.self_motion_dim
        );
        let _ = writeln!(
            s,
            "coordinates (q order){}:",
            if self.assembled {
                ", passive ones assembled"
            } else {
                ""
            }
        );
        for c in &self.coordinate_details {
            let lim = c
                .limits
                .map(|(a, b)| format!("  limits [{a}, {b}]"))
                .unwrap_or_default();
            let _ = writeln!(
                s,
                "  {:<10} {:<8} {:<28} q0 = {:>12.6}{lim}",
                c.name, c.role, c.kind, c.value
            );
        }
        let _ = writeln!(s, "constraints:");
        for (n, r) in &self.constraints {
            let _ = writeln!(s, "  {n} ({r} eq.)");
        }
        let _ = writeln!(s, "inputs:  {}", self.inputs.join(", "));
        let _ = writeln!(s, "outputs: {}", self.outputs.join(", "));
        let z: Vec<String> = self.z0.iter().map(|v| format!("{v:.6}")).collect();
        let _ = writeln!(s, "z(q0) = [{}]", z.join(", "));
        let _ = writeln!(s, "|Phi(q0)| = {:.3e}", self.constraint_residual);
        if self.constraints.is_empty() {
            let _ = writeln!(s, "Phi_q(q0): no constraint equations (an open tree)");
        } else {
            let _ = writeln!(
                s,
                "min singular value of Phi_q(q0)    = {:.6e}",
                self.phi_q_min_singular_value
            );
        }
        let _ = writeln!(
            s,
            "min singular value of Omega_q(q0)  = {:.6e}",
            self.omega_q_min_singular_value
        );
        let _ = write!(
            s,
            "min singular value of Lambda_q(q0) = {:.6e}",
            self.lambda_q_min_singular_value
        );
        self.static_forces_text(&mut s);
        if let Some(b) = &self.self_motion_basis {
            for (c, moves) in b.iter().enumerate() {
                let _ = write!(
                    s,
                    "\n{}",
                    crate::analysis::self_motion_words::describe(c, moves)
                );
            }
        }
        let warn = |s: &mut String, v: f64, what: &str| {
            if v < 1e-8 {
                let _ = write!(s, "\nwarning: {what} is singular at q0");
            }
        };
        warn(
            &mut s,
            self.omega_q_min_singular_value,
            "Omega_q (the inputs do not determine the configuration)",
        );
        warn(
            &mut s,
            self.lambda_q_min_singular_value,
            "Lambda_q (the outputs are dependent or the task is singular)",
        );
        s
    }
}

impl CheckReport {
    fn static_forces_text(&self, s: &mut String) {
        let Some(f) = &self.static_forces else {
            return;
        };
        let _ = write!(s, "\nstatic input forces holding q0 against gravity:");
        for x in f {
            let _ = write!(s, "\n  {:<10} {:>+14.1} {}", x.input, x.force, x.unit);
            if let (Some(p), Some(ch)) = (x.pressure, x.chamber) {
                let side = match ch {
                    crate::hydraulics::Chamber::Cap => "cap side",
                    crate::hydraulics::Chamber::Rod => "rod side",
                    crate::hydraulics::Chamber::Motor => "motor",
                };
                let _ = write!(s, "  p = {:.2} MPa ({side})", p / 1e6);
                if let Some(pl) = x.pressure_limit {
                    let _ = write!(
                        s,
                        ", {:.0} % of the {:.1} MPa limit",
                        100.0 * p / pl,
                        pl / 1e6
                    );
                }
            }
        }
    }
}

/// The configuration to check: the model's initial configuration if it is
/// complete, else its guess completed by assembly (passive coordinates found
/// with the given ones held).
pub fn initial_configuration(model: &Model) -> crate::Result<(Vec<f64>, bool)> {
    crate::kinematics::assembly::assemble_initial(model)
}

/// Whether gravity does no work on any motion of the model, so that a simulation
/// without input forces stays at rest: |g| = 0, or no body with mass changes its
/// height along g when the coordinates move away from `q0` (each coordinate by
/// ±0.5 alone, then all of them together at 8 pseudo-random offsets in [−1, 1]).
/// A change below 1 nm counts as none. Constraints are not imposed on the moved
/// configurations, so the answer errs towards "gravity does work" (no false
/// warning): V = −Σ m g·c is then constant on the whole coordinate space, which
/// holds e.g. for a machine whose joints all turn about axes parallel to g and
/// slide perpendicular to it.
pub fn gravity_does_no_work(model: &Model, q0: &[f64]) -> bool {
    let g = model.gravity;
    let gn = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    if gn == 0.0 {
        return true;
    }
    if !gn.is_finite() || q0.len() != model.nq() {
        return false;
    }
    let height =
        |d: &Data, b: usize| -(g[0] * d.com[b][0] + g[1] * d.com[b][1] + g[2] * d.com[b][2]) / gn;
    let mut d = Data::new(model);
    d.update_values(model, q0);
    let h0: Vec<f64> = (0..model.bodies.len()).map(|b| height(&d, b)).collect();
    let k = q0.len();
    let mut q = q0.to_vec();
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut unit = || {
        // SplitMix64 (Steele et al. 2014), mapped to [−1, 1].
        seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64 * 2.0 - 1.0
    };
    for s in 0..2 * k + 8 {
        q.copy_from_slice(q0);
        if s < 2 * k {
            q[s / 2] += if s % 2 == 0 { 0.5 } else { -0.5 };
        } else {
            q.iter_mut().for_each(|x| *x += unit());
        }
        d.update_values(model, &q);
        let moved = model.bodies.iter().enumerate().skip(1).any(|(b, body)| {
            let dh = height(&d, b) - h0[b];
            body.mass > 0.0 && (dh.is_nan() || dh.abs() >= 1e-9)
        });
        if moved {
            return false;
        }
    }
    true
}
