//! `compound fk MODEL --y ...`: forward kinematics q = f(y) by continuation from q0.

use crate::util::{
    check_steps, load_for_kinematics, named, output_names, print_named, Failure, KinematicsSetup,
    MAX_STEPS,
};
use compound::Model;
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

/// Forward kinematics q = f(y), continued from the model's initial configuration.
#[derive(clap::Args)]
pub struct Args {
    /// Model file.
    model: PathBuf,
    /// Inputs y, comma separated, in the order of the model's `inputs`.
    #[arg(long, allow_hyphen_values = true)]
    y: String,
    /// Continuation steps from y(q0) to y.
    #[arg(long, default_value_t = 50)]
    steps: usize,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Run the command.
pub fn run(a: Args, stdout: &mut impl Write) -> Result<(), Failure> {
    let KinematicsSetup { m, target: y, q0 } =
        load_for_kinematics(&a.model, "fk", ("y", &a.y), Model::ny)?;
    let y0: Vec<f64> = m.inputs.iter().map(|c| q0[c.0]).collect();
    let steps = check_steps(a.steps, MAX_STEPS)?;
    let ys: Vec<Vec<f64>> = (1..=steps)
        .map(|s| {
            y0.iter()
                .zip(&y)
                .map(|(a, b)| a + (b - a) * s as f64 / steps as f64)
                .collect()
        })
        .collect();
    let path = compound::kinematics::singularity::forward_path(&m, &q0, &ys, &Default::default())?;
    let q = path.last().cloned().unwrap_or(q0);
    let mut d = compound::Data::new(&m);
    d.update_values(&m, &q);
    let z: Vec<f64> = d.s.iter().copied().collect();
    if a.json {
        writeln!(
            stdout,
            "{}",
            json!({"q": named(&m.coordinate_names(), &q), "z": named(&output_names(&m), &z), "constraint_residual": d.phi.norm()})
        )?;
    } else {
        print_named(stdout, "q", &m.coordinate_names(), &q)?;
        print_named(stdout, "z", &output_names(&m), &z)?;
        writeln!(stdout, "|Phi| = {:.3e}", d.phi.norm())?;
    }
    Ok(())
}
