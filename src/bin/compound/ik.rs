//! `compound ik MODEL --z ... [--v ...]`: inverse kinematics q = g(z, v) on the chart at q0.

use crate::util::{
    check_steps, input_names, limit_warnings, load_for_kinematics, named, parse_list, print_named,
    Failure, KinematicsSetup, MAX_STEPS,
};
use compound::Model;
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

/// Inverse kinematics q = g(z, v) on the chart at the model's initial configuration.
#[derive(clap::Args)]
pub struct Args {
    /// Model file.
    model: PathBuf,
    /// Outputs z, comma separated.
    #[arg(long, allow_hyphen_values = true)]
    z: String,
    /// Self-motion coordinates v on the chart at q0 (v = V₀ᵀq); default v̄ (= V₀ᵀq0).
    #[arg(long, allow_hyphen_values = true)]
    v: Option<String>,
    /// Continuation steps from (z̄, v̄) to (z, v).
    #[arg(long, default_value_t = 50)]
    steps: usize,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Run the command.
pub fn run(a: Args, stdout: &mut impl Write) -> Result<(), Failure> {
    use compound::kinematics::chart::{Chart, ChartEvaluator};
    let KinematicsSetup { m, target: z, q0 } =
        load_for_kinematics(&a.model, "ik", ("z", &a.z), Model::nz)?;
    let chart = Chart::new(&m, &q0)?;
    let v = match a.v {
        Some(v) => parse_list(&v, "v", m.nv())?,
        None => chart.v_bar.iter().copied().collect(),
    };
    let steps = check_steps(a.steps, MAX_STEPS)?;
    let mut eval = ChartEvaluator::new(&m, &chart);
    compound::kinematics::selfmotion::continue_to(&m, &chart, &mut eval, &z, &v, steps)?;
    let q: Vec<f64> = eval.q.iter().copied().collect();
    let warnings = limit_warnings(&m, &q);
    for w in &warnings {
        writeln!(std::io::stderr(), "{w}")?;
    }
    let y: Vec<f64> = m.inputs.iter().map(|c| q[c.0]).collect();
    if a.json {
        writeln!(
            stdout,
            "{}",
            json!({"q": named(&m.coordinate_names(), &q), "y": named(&input_names(&m), &y), "v": v, "v_bar": chart.v_bar.iter().collect::<Vec<_>>(), "within_limits": warnings.is_empty(), "limit_warnings": warnings})
        )?;
    } else {
        print_named(stdout, "q", &m.coordinate_names(), &q)?;
        print_named(stdout, "y", &input_names(&m), &y)?;
        writeln!(
            stdout,
            "v = {v:?} on the chart at q0 (v_bar = {:?})",
            chart.v_bar.iter().collect::<Vec<_>>()
        )?;
    }
    Ok(())
}
