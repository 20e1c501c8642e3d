//! `compound selfmotion MODEL --z ...`: sample the self-motion manifold SMM(z).

use crate::util::{
    excerpt, input_names, limit_warnings, load_for_kinematics, usage, within_limits, Failure,
    KinematicsSetup,
};
use compound::kinematics::selfmotion::SelfMotionPoint;
use compound::simulation::run_dir::write::write_file_atomic;
use compound::{Model, Result};
use std::io::Write;
use std::path::PathBuf;

/// Sample the self-motion manifold SMM(z) over a grid of v (Eq. 4.18).
#[derive(clap::Args)]
pub struct Args {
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
    /// Output CSV file (written to a temporary file beside it, renamed when complete).
    #[arg(long)]
    out: PathBuf,
    /// Keep only the points whose coordinates are all within their limits.
    #[arg(long)]
    feasible_only: bool,
}

/// Parse `lo:hi,lo:hi,...`.
fn parse_ranges(s: &str) -> Result<Vec<(f64, f64)>> {
    let mut r = Vec::new();
    for p in s.split(',') {
        let ab: Vec<&str> = p.split(':').collect();
        let (Some(a), Some(b), 2) = (
            ab.first().and_then(|x| x.trim().parse::<f64>().ok()),
            ab.get(1).and_then(|x| x.trim().parse::<f64>().ok()),
            ab.len(),
        ) else {
            return Err(usage(format!(
                "--v-range: expected lo:hi per coordinate, got '{}'",
                excerpt(p)
            )));
        };
        r.push((a, b));
    }
    Ok(r)
}

/// The CSV header of the sampled points.
fn header(m: &Model) -> String {
    let mut header: Vec<String> = (0..m.nv()).map(|i| format!("v{}", i + 1)).collect();
    header.extend(input_names(m).iter().map(|n| format!("y_{n}")));
    header.extend(m.coordinate_names());
    header.join(",")
}

/// One CSV row of a sampled point.
fn write_row(w: &mut impl Write, p: &SelfMotionPoint) -> std::io::Result<()> {
    for (i, x) in p.v.iter().chain(&p.y).chain(&p.q).enumerate() {
        if i > 0 {
            write!(w, ",")?;
        }
        write!(w, "{x:.15e}")?;
    }
    writeln!(w)
}

/// Run the command.
pub fn run(a: Args) -> std::result::Result<(), Failure> {
    let KinematicsSetup { m, target: z, q0 } =
        load_for_kinematics(&a.model, "selfmotion", ("z", &a.z), Model::nz)?;
    let chart = compound::kinematics::chart::Chart::new(&m, &q0)?;
    let ranges = match a.v_range {
        Some(s) => parse_ranges(&s)?,
        None => chart.v_bar.iter().map(|v| (v - 0.2, v + 0.2)).collect(),
    };
    // Refuse an oversized grid before any solve.
    compound::kinematics::selfmotion::grid_size(a.steps, m.nv())?;
    let (mut written, mut infeasible, mut skipped) = (0usize, 0usize, 0usize);
    let mut first_warning = None;
    let io = |source| compound::Error::Io {
        path: a.out.clone(),
        source,
    };
    write_file_atomic(&a.out, &mut |w| {
        writeln!(w, "{}", header(&m)).map_err(io)?;
        skipped = compound::kinematics::selfmotion::for_each_grid_point(
            &m,
            &q0,
            &z,
            &ranges,
            a.steps,
            &mut |p| {
                if !within_limits(&m, &p.q) {
                    infeasible += 1;
                    if first_warning.is_none() {
                        first_warning = limit_warnings(&m, &p.q).into_iter().next();
                    }
                    if a.feasible_only {
                        return Ok(());
                    }
                }
                written += 1;
                write_row(w, p).map_err(io)
            },
        )?;
        Ok(())
    })?;
    if infeasible > 0 {
        writeln!(
            std::io::stderr(),
            "warning: {infeasible} point(s) have coordinates outside their limits ({}){}, e.g. {}",
            if a.feasible_only { "left out" } else { "kept" },
            if a.feasible_only {
                ""
            } else {
                "; --feasible-only leaves them out"
            },
            first_warning
                .unwrap_or_default()
                .trim_start_matches("warning: ")
        )?;
    }
    let pts = written;
    writeln!(
        std::io::stderr(),
        "wrote {} points to {}{}",
        pts,
        a.out.display(),
        if skipped > 0 {
            format!(" ({skipped} grid points outside the chart's reach were skipped)")
        } else {
            String::new()
        }
    )?;
    Ok(())
}
