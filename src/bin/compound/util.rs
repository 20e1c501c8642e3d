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
    let v: std::result::Result<Vec<f64>, _> =
        s.split(',').map(|x| x.trim().parse::<f64>()).collect();
    let v = v.map_err(|_| {
        usage(format!(
            "--{what}: expected {n} comma-separated numbers, got '{s}'"
        ))
    })?;
    if v.len() != n || v.iter().any(|x| !x.is_finite()) {
        return Err(usage(format!(
            "--{what}: expected {n} finite numbers, got {}",
            v.len()
        )));
    }
    Ok(v)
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
