//! `compound selfmotion MODEL --z ...`: sample the self-motion manifold SMM(z).

use crate::util::{input_names, parse_list, usage, Failure};
use compound::{Error, Model, Result};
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
    /// Output CSV file.
    #[arg(long)]
    out: PathBuf,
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
                "--v-range: expected lo:hi per coordinate, got '{p}'"
            )));
        };
        r.push((a, b));
    }
    Ok(r)
}

/// The CSV text of the sampled points.
fn points_csv(m: &Model, pts: &[compound::kinematics::selfmotion::SelfMotionPoint]) -> String {
    let mut w = String::new();
    let mut header: Vec<String> = (0..m.nv()).map(|i| format!("v{}", i + 1)).collect();
    header.extend(input_names(m).iter().map(|n| format!("y_{n}")));
    header.extend(m.coordinate_names());
    w.push_str(&header.join(","));
    w.push('\n');
    for p in pts {
        let row: Vec<String> =
            p.v.iter()
                .chain(&p.y)
                .chain(&p.q)
                .map(|x| format!("{x:.15e}"))
                .collect();
        w.push_str(&row.join(","));
        w.push('\n');
    }
    w
}

/// Run the command.
pub fn run(a: Args) -> std::result::Result<(), Failure> {
    let m = compound::load_model(&a.model)?;
    let z = parse_list(&a.z, "z", m.nz())?;
    let (q0, _) = compound::analysis::check::initial_configuration(&m)?;
    let chart = compound::kinematics::chart::Chart::new(&m, &q0)?;
    let ranges = match a.v_range {
        Some(s) => parse_ranges(&s)?,
        None => chart.v_bar.iter().map(|v| (v - 0.2, v + 0.2)).collect(),
    };
    let (pts, skipped) =
        compound::kinematics::selfmotion::sample_grid(&m, &q0, &z, &ranges, a.steps)?;
    std::fs::write(&a.out, points_csv(&m, &pts)).map_err(|source| Error::Io {
        path: a.out.clone(),
        source,
    })?;
    writeln!(
        std::io::stderr(),
        "wrote {} points to {}{}",
        pts.len(),
        a.out.display(),
        if skipped > 0 {
            format!(" ({skipped} grid points outside the chart's reach were skipped)")
        } else {
            String::new()
        }
    )?;
    Ok(())
}
