//! The `compound` command-line tool: a thin layer over the library.

use clap::{Parser, Subcommand};
use compound::{Error, Model, Result};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "compound",
    version,
    about = "Kinematics, dynamics and control of redundant compound manipulators"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Compile a model and report its dimensions, constraints and conditioning at q0.
    Check {
        /// Model file (.yaml).
        model: PathBuf,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Forward kinematics q = f(y), continued from the model's initial configuration.
    Fk {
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
    },
    /// Inverse kinematics q = g(z, v) on the chart at the model's initial configuration.
    Ik {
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
    },
    /// Run a scenario file: writes DIR/trajectory.csv and DIR/summary.json.
    Simulate {
        /// Scenario file (.yaml).
        scenario: PathBuf,
        /// Output directory (default out/<scenario name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the formulation: baumgarte, input_space or operational_space.
        #[arg(long)]
        formulation: Option<compound::formulation::FormulationKind>,
        /// Skip the refined run of the convergence check.
        #[arg(long)]
        no_convergence_check: bool,
        /// No progress bar and no summary on stderr.
        #[arg(long)]
        quiet: bool,
    },
    /// Plot a run directory written by `simulate`: PNG and SVG files in DIR/plots/.
    Plot {
        /// Run directory (with trajectory.csv and summary.json).
        dir: PathBuf,
    },
    /// Compare two run directories: print a table of their metrics and write overlay plots.
    Compare {
        /// First run directory (A).
        a: PathBuf,
        /// Second run directory (B).
        b: PathBuf,
        /// Directory for the overlay plots (default out/compare_<A>_vs_<B>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Sample the self-motion manifold SMM(z) over a grid of v (Eq. 4.18).
    Selfmotion {
        /// Model file.
        model: PathBuf,
        /// Outputs z, comma separated.
        #[arg(long, allow_hyphen_values = true)]
        z: String,
        /// Ranges of v on the chart at q0, one `lo:hi` per self-motion coordinate,
        /// comma separated; default ±0.2 around v̄.
        #[arg(long, allow_hyphen_values = true)]
        v_range: Option<String>,
        /// Points per self-motion coordinate.
        #[arg(long, default_value_t = 21)]
        steps: usize,
        /// Output CSV file.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Why a command failed: the library's error, or writing to stdout failed.
enum Failure {
    Compound(Error),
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

fn usage(msg: impl Into<String>) -> Error {
    Error::numerical("command line", msg, vec![], None)
}

fn parse_list(s: &str, what: &str, n: usize) -> Result<Vec<f64>> {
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

fn named(names: &[String], v: &[f64]) -> serde_json::Value {
    serde_json::Value::Object(
        names
            .iter()
            .zip(v)
            .map(|(n, x)| (n.clone(), json!(x)))
            .collect(),
    )
}

fn print_named(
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

fn input_names(m: &Model) -> Vec<String> {
    m.inputs
        .iter()
        .map(|c| m.coordinates[c.0].name.clone())
        .collect()
}

fn output_names(m: &Model) -> Vec<String> {
    m.outputs.iter().map(|o| o.name.clone()).collect()
}

fn run(cli: Cli, stdout: &mut impl Write) -> std::result::Result<(), Failure> {
    match cli.cmd {
        Cmd::Check { model, json } => {
            let m = compound::load_model(&model)?;
            let (q0, assembled) = compound::check::initial_configuration(&m)?;
            // Only report an assembly when it actually moved the configuration.
            let changed = assembled && q0 != m.q_guess;
            let report = compound::check::check_report(&m, &q0, changed);
            if json {
                writeln!(
                    stdout,
                    "{}",
                    serde_json::to_string_pretty(&report).unwrap_or_default()
                )?;
            } else {
                writeln!(stdout, "{}", report.to_text())?;
            }
        }
        Cmd::Fk {
            model,
            y,
            steps,
            json,
        } => {
            let m = compound::load_model(&model)?;
            let y = parse_list(&y, "y", m.ny())?;
            let (q0, _) = compound::check::initial_configuration(&m)?;
            let y0: Vec<f64> = m.inputs.iter().map(|c| q0[c.0]).collect();
            let steps = steps.max(1);
            let ys: Vec<Vec<f64>> = (1..=steps)
                .map(|s| {
                    y0.iter()
                        .zip(&y)
                        .map(|(a, b)| a + (b - a) * s as f64 / steps as f64)
                        .collect()
                })
                .collect();
            let path = compound::singularity::forward_path(&m, &q0, &ys, &Default::default())?;
            let q = path.last().cloned().unwrap_or(q0);
            let mut d = compound::Data::new(&m);
            d.update_values(&m, &q);
            let z: Vec<f64> = d.s.iter().copied().collect();
            if json {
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
        }
        Cmd::Ik {
            model,
            z,
            v,
            steps,
            json,
        } => {
            let m = compound::load_model(&model)?;
            let z = parse_list(&z, "z", m.nz())?;
            let (q0, _) = compound::check::initial_configuration(&m)?;
            let chart = compound::chart::Chart::new(&m, &q0)?;
            let v = match v {
                Some(v) => parse_list(&v, "v", m.nv())?,
                None => chart.v_bar.iter().copied().collect(),
            };
            let mut eval = compound::chart::ChartEvaluator::new(&m, &chart);
            compound::selfmotion::continue_to(&m, &chart, &mut eval, &z, &v, steps)?;
            let q: Vec<f64> = eval.q.iter().copied().collect();
            let y: Vec<f64> = m.inputs.iter().map(|c| q[c.0]).collect();
            if json {
                writeln!(
                    stdout,
                    "{}",
                    json!({"q": named(&m.coordinate_names(), &q), "y": named(&input_names(&m), &y), "v": v, "v_bar": chart.v_bar.iter().collect::<Vec<_>>()})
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
        }
        Cmd::Simulate {
            scenario,
            out,
            formulation,
            no_convergence_check,
            quiet,
        } => {
            compound::scenario::simulate_command(
                &scenario,
                out,
                formulation,
                no_convergence_check,
                quiet,
            )?;
        }
        Cmd::Plot { dir } => {
            let files = compound::plot::plot_run(&dir)?;
            let _ = writeln!(
                std::io::stderr(),
                "wrote {} files to {}",
                files.len(),
                dir.join("plots").display()
            );
        }
        Cmd::Compare { a, b, out } => {
            let name = |p: &PathBuf| {
                p.file_name()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "run".into())
            };
            let out = out.unwrap_or_else(|| {
                PathBuf::from("out").join(format!("compare_{}_vs_{}", name(&a), name(&b)))
            });
            let table = compound::plot::compare_runs(&a, &b, &out)?;
            write!(stdout, "{table}")?;
            let _ = writeln!(
                std::io::stderr(),
                "wrote overlay plots to {}",
                out.display()
            );
        }
        Cmd::Selfmotion {
            model,
            z,
            v_range,
            steps,
            out,
        } => {
            let m = compound::load_model(&model)?;
            let z = parse_list(&z, "z", m.nz())?;
            let (q0, _) = compound::check::initial_configuration(&m)?;
            let chart = compound::chart::Chart::new(&m, &q0)?;
            let ranges: Vec<(f64, f64)> = match v_range {
                Some(s) => {
                    let parts: Vec<&str> = s.split(',').collect();
                    let mut r = Vec::new();
                    for p in parts {
                        let ab: Vec<&str> = p.split(':').collect();
                        let (Some(a), Some(b), 2) = (
                            ab.first().and_then(|x| x.trim().parse::<f64>().ok()),
                            ab.get(1).and_then(|x| x.trim().parse::<f64>().ok()),
                            ab.len(),
                        ) else {
                            return Err(usage(format!(
                                "--v-range: expected lo:hi per coordinate, got '{p}'"
                            ))
                            .into());
                        };
                        r.push((a, b));
                    }
                    r
                }
                None => chart.v_bar.iter().map(|v| (v - 0.2, v + 0.2)).collect(),
            };
            let (pts, skipped) = compound::selfmotion::sample_grid(&m, &q0, &z, &ranges, steps)?;
            let mut w = String::new();
            let mut header: Vec<String> = (0..m.nv()).map(|i| format!("v{}", i + 1)).collect();
            header.extend(input_names(&m).iter().map(|n| format!("y_{n}")));
            header.extend(m.coordinate_names());
            w.push_str(&header.join(","));
            w.push('\n');
            for p in &pts {
                let row: Vec<String> =
                    p.v.iter()
                        .chain(&p.y)
                        .chain(&p.q)
                        .map(|x| format!("{x:.15e}"))
                        .collect();
                w.push_str(&row.join(","));
                w.push('\n');
            }
            std::fs::write(&out, w).map_err(|source| Error::Io {
                path: out.clone(),
                source,
            })?;
            let _ = writeln!(
                std::io::stderr(),
                "wrote {} points to {}{}",
                pts.len(),
                out.display(),
                if skipped > 0 {
                    format!(" ({skipped} grid points outside the chart's reach were skipped)")
                } else {
                    String::new()
                }
            );
        }
    }
    stdout.flush()?;
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut stdout = std::io::stdout().lock();
    match run(cli, &mut stdout) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader went away (`compound check m.yaml | head -1`): not an error.
        Err(Failure::Stdout(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(Failure::Stdout(e)) => {
            let _ = writeln!(std::io::stderr(), "error: writing to stdout: {e}");
            ExitCode::FAILURE
        }
        Err(Failure::Compound(e)) => {
            let _ = writeln!(std::io::stderr(), "{e}");
            ExitCode::FAILURE
        }
    }
}
