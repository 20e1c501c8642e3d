//! Quality flags of a finished run: a constraint residual or an energy drift far
//! outside the expected range, or a convergence check that could not compare
//! (in `summary.json` and on stderr; a meaningless run exits non-zero).

use super::{Run, Scenario};

/// A constraint residual above this (m or rad) is flagged in the summary.
pub const RESIDUAL_WARN: f64 = 1e-3;
/// A constraint residual above this (m or rad) makes the run meaningless.
pub const RESIDUAL_MEANINGLESS: f64 = 1e-1;
/// A relative energy drift (conservative runs) above this is flagged.
pub const DRIFT_WARN: f64 = 1e-2;
/// A relative energy drift (conservative runs) above this makes the run meaningless.
pub const DRIFT_MEANINGLESS: f64 = 0.5;
/// The most samples a recording may have (duration / record.dt + 1): every sample
/// is kept in memory for the metrics and the convergence check.
pub const MAX_SAMPLES: f64 = 1_000_000.0;

/// A quality flag of a finished run (in `summary.json` and on stderr).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunFlag {
    /// The quantity (`max_constraint_residual`, `energy_drift`, `convergence`).
    pub what: String,
    /// Its value (`null` in JSON when it could not be computed).
    pub value: Option<f64>,
    /// The limit it exceeds.
    pub limit: f64,
    /// Whether the result cannot be trusted at all (the CLI exits non-zero).
    pub meaningless: bool,
    /// What it means and what to do.
    pub message: String,
}

/// The quality flags of a run: a constraint residual or (conservative runs) an
/// energy drift far outside the expected range, and a convergence check that
/// could not compare the runs (too few samples) or found them far apart.
pub fn run_flags(scn: &Scenario, run: &Run) -> Vec<RunFlag> {
    let tr = &run.trajectory;
    let mut flags = Vec::new();
    let res = tr.residual.iter().copied().fold(0.0, f64::max);
    if res.is_nan() || res > RESIDUAL_WARN {
        let bad = res.is_nan() || res > RESIDUAL_MEANINGLESS;
        flags.push(RunFlag {
            what: "max_constraint_residual".into(),
            value: res.is_finite().then_some(res),
            limit: if bad { RESIDUAL_MEANINGLESS } else { RESIDUAL_WARN },
            meaningless: bad,
            message: format!("the constraints are violated by up to {res:.3e}: the mechanism came apart; use a smaller step or tolerance, or Baumgarte projection"),
        });
    }
    if scn.forces.is_conservative() && scn.controller.is_none() {
        let d = tr.energy_drift();
        if d.is_nan() || d > DRIFT_WARN {
            let bad = d.is_nan() || d > DRIFT_MEANINGLESS;
            flags.push(RunFlag {
                what: "energy_drift".into(),
                value: d.is_finite().then_some(d),
                limit: if bad { DRIFT_MEANINGLESS } else { DRIFT_WARN },
                meaningless: bad,
                message: format!("the total energy of a conservative run changed by {:.1} %: use a smaller step or tolerance", 100.0 * d),
            });
        }
    }
    if let Some((_, d)) = run.convergence {
        if tr.t.len() < 3 || !d.is_finite() {
            flags.push(RunFlag {
                what: "convergence".into(),
                value: None,
                limit: 0.0,
                meaningless: true,
                message: "the convergence check could not compare the run with the refined run (fewer than 3 samples, or different sample times): record more samples".into(),
            });
        }
    }
    flags
}
