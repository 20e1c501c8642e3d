//! Helpers shared by the commands: failures, number lists, named printing.

use compound::{Error, Model, Result};
use serde_json::json;
use std::io::Write;

/// Why a command failed: the library's error, or writing to stdout failed.
pub enum Failure {
    /// The library refused or failed.
    Compound(Error),
    /// Writing the result failed.
    Stdout(std::io::Error),
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Compound(e)
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::Stdout(e)
    }
}

pub fn usage(msg: impl Into<String>) -> Error {
    Error::numerical("command line", msg, vec![], None)
}

pub fn parse_list(s: &str, what: &str, n: usize) -> Result<Vec<f64>> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != n {
        return Err(usage(format!(
            "--{what}: expected {n} comma-separated numbers, got {} in '{}'",
            parts.len(),
            excerpt(s)
        )));
    }
    parts
        .iter()
        .enumerate()
        .map(|(i, x)| match x.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(usage(format!(
                "--{what}: value {} ('{}') is not a finite number",
                i + 1,
                excerpt(x)
            ))),
            Err(_) => Err(usage(format!(
                "--{what}: value {} ('{}') is not a number",
                i + 1,
                excerpt(x)
            ))),
        })
        .collect()
}

/// At most 80 characters of `s` (user text echoed in a message).
pub fn excerpt(s: &str) -> String {
    compound::error::excerpt(s, 80)
}

/// The most continuation steps of `fk` and `ik` (each is a Newton solve, and `fk`
/// keeps the path).
pub const MAX_STEPS: usize = 100_000;

/// `--steps`, refused when 0 or above [`MAX_STEPS`].
pub fn check_steps(steps: usize, max: usize) -> Result<usize> {
    if steps == 0 || steps > max {
        return Err(usage(format!(
            "--steps {steps} is outside 1..={max}: give a number of steps in that range"
        )));
    }
    Ok(steps)
}

/// The message for a model without coordinates (k = 0).
pub const NO_COORDINATES: &str = "the model has no generalized coordinates (k = 0): no joint moves and no actuator is declared, so nothing moves";

/// A model loaded for a kinematics command (`fk`, `ik`, `selfmotion`): the
/// model, the target values of its flag (`--y` or `--z`) and the assembled
/// initial configuration q0.
pub struct KinematicsSetup {
    /// The compiled model (it has coordinates).
    pub m: Model,
    /// The flag's values, one finite number per input or output.
    pub target: Vec<f64>,
    /// The initial configuration q0, assembled (Φ(q0) = 0).
    pub q0: Vec<f64>,
}

/// Load `model` for `command`: refuse a model without coordinates, parse `--FLAG
/// values` as `count(m)` finite numbers (before the assembly, which may take
/// a while), then assemble q0.
pub fn load_for_kinematics(
    model: &std::path::Path,
    command: &str,
    (flag, values): (&str, &str),
    count: fn(&Model) -> usize,
) -> Result<KinematicsSetup> {
    let m = compound::load_model(model)?;
    require_coordinates(&m, command)?;
    let target = parse_list(values, flag, count(&m))?;
    let (q0, _) = compound::analysis::check::initial_configuration(&m)?;
    Ok(KinematicsSetup { m, target, q0 })
}

/// Refuse a model without coordinates for a command that needs motion.
pub fn require_coordinates(m: &Model, command: &str) -> Result<()> {
    if m.nq() == 0 {
        return Err(usage(format!(
            "{command}: {NO_COORDINATES}; add bodies connected by revolute, prismatic or free joints (fixed joints add no coordinate)"
        )));
    }
    Ok(())
}

/// One warning per coordinate of `q` outside its declared limits.
pub fn limit_warnings(m: &Model, q: &[f64]) -> Vec<String> {
    m.coordinates
        .iter()
        .zip(q)
        .filter_map(|(c, &x)| {
            let (lo, hi) = c.limits?;
            (x < lo || x > hi).then(|| {
                format!(
                    "warning: {} = {x:.6} is outside its limits [{lo}, {hi}]",
                    c.name
                )
            })
        })
        .collect()
}

/// Whether every coordinate of `q` is within its declared limits.
pub fn within_limits(m: &Model, q: &[f64]) -> bool {
    m.coordinates
        .iter()
        .zip(q)
        .all(|(c, &x)| c.limits.is_none_or(|(lo, hi)| (lo..=hi).contains(&x)))
}

pub fn named(names: &[String], v: &[f64]) -> serde_json::Value {
    serde_json::Value::Object(
        names
            .iter()
            .zip(v)
            .map(|(n, x)| (n.clone(), json!(x)))
            .collect(),
    )
}

pub fn print_named(
    w: &mut impl Write,
    title: &str,
    names: &[String],
    v: &[f64],
) -> std::io::Result<()> {
    let parts: Vec<String> = names
        .iter()
        .zip(v)
        .map(|(n, x)| format!("{n} = {x:.12}"))
        .collect();
    writeln!(w, "{title}: {}", parts.join(", "))
}

pub fn input_names(m: &Model) -> Vec<String> {
    m.inputs
        .iter()
        .map(|c| m.coordinates[c.0].name.clone())
        .collect()
}

pub fn output_names(m: &Model) -> Vec<String> {
    m.outputs.iter().map(|o| o.name.clone()).collect()
}
