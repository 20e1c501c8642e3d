//! `compound bench MODEL [--state FILE] [--json]`: how fast the dynamics of a machine
//! model evaluate, for deciding whether it suits real-time or model-predictive use.
//!
//! At q0 (or at the state of a JSON file `{"q": {name: value}, "qdot": {name: value}}`,
//! names not given keep q0 and q̇ = 0) it times the dynamics terms M, S, Q^A, the
//! forward dynamics (Baumgarte accelerations and multipliers), the right-hand sides of
//! the three formulations and one chart evaluation (a solve on the chart warm-started
//! from a neighbouring state, as in an integrator step, then H and E),
//! each as the median and minimum per call over repeated batches, and prints a table
//! or one JSON object. Timing is wall-clock on whatever else the machine is doing:
//! compare numbers from the same run only.

use crate::util::{named, usage, Failure};
use compound::dynamics::forces::Forces;
use compound::dynamics::Dynamics;
use compound::formulation::{BaumgarteSystem, InputSpaceSystem, OperationalSpaceSystem};
use compound::integrate::OdeSystem;
use compound::kinematics::chart::ChartTracker;
use compound::{Model, Result};
use serde_json::{json, Value};
use std::hint::black_box;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Time the dynamics of a model (YAML or URDF).
#[derive(clap::Args)]
pub struct Args {
    /// Model file (YAML or URDF).
    model: PathBuf,
    /// State file: {"q": {name: value}, "qdot": {name: value}}; default q0 at rest.
    #[arg(long)]
    state: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Timed batches per quantity (the median and minimum are over these).
    #[arg(long, default_value_t = 11)]
    batches: usize,
}

/// Median and minimum microseconds per call.
#[derive(Debug, Clone, Copy)]
struct Timing {
    median: f64,
    min: f64,
}

/// Batch size n doubled until a batch takes at least 2 ms, then `batches` batches.
fn time_per_call(batches: usize, mut f: impl FnMut() -> Result<()>) -> Result<Timing> {
    let mut n = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..n {
            f()?;
        }
        if t.elapsed() >= Duration::from_millis(2) || n >= 1 << 24 {
            break;
        }
        n *= 2;
    }
    let mut per_call: Vec<f64> = Vec::with_capacity(batches);
    for _ in 0..batches.max(3) {
        let t = Instant::now();
        for _ in 0..n {
            f()?;
        }
        per_call.push(t.elapsed().as_secs_f64() * 1e6 / n as f64);
    }
    per_call.sort_by(f64::total_cmp);
    Ok(Timing {
        median: per_call[per_call.len() / 2],
        min: per_call[0],
    })
}

/// Read the state file: values by coordinate name over q0 and q̇ = 0.
fn read_state(path: &Path, m: &Model, q: &mut [f64], qdot: &mut [f64]) -> Result<()> {
    let where_ = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| usage(format!("--state {where_}: cannot read: {e}")))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| {
        usage(format!(
            "--state {where_}:{}:{}: not JSON: {e}",
            e.line(),
            e.column()
        ))
    })?;
    let Value::Object(top) = v else {
        return Err(usage(format!(
            "--state {where_}: expected an object {{\"q\": {{name: value}}, \"qdot\": {{name: value}}}}"
        )));
    };
    let names = m.coordinate_names();
    for (key, val) in &top {
        let target: &mut [f64] = match key.as_str() {
            "q" => q,
            "qdot" => qdot,
            _ => {
                return Err(usage(format!(
                    "--state {where_}: unknown key '{key}': use \"q\" and \"qdot\""
                )))
            }
        };
        let Value::Object(entries) = val else {
            return Err(usage(format!(
                "--state {where_}: \"{key}\" must map coordinate names to numbers"
            )));
        };
        for (name, x) in entries {
            let Some(i) = names.iter().position(|n| n == name) else {
                return Err(usage(format!(
                    "--state {where_}: \"{key}\": unknown coordinate '{name}' (the model has {})",
                    names.join(", ")
                )));
            };
            match x.as_f64() {
                Some(x) if x.is_finite() => target[i] = x,
                _ => {
                    return Err(usage(format!(
                        "--state {where_}: \"{key}\".\"{name}\" must be a finite number, got {x}"
                    )))
                }
            }
        }
    }
    Ok(())
}

/// One measured quantity: timing, or why it does not apply to this model.
type Measured = std::result::Result<Timing, String>;

struct Report {
    terms: Measured,
    forward: Measured,
    baumgarte: Measured,
    input: Measured,
    operational: Measured,
    chart: Measured,
    qddot: Vec<f64>,
}

fn measure(m: &Model, q: &[f64], qd: &[f64], batches: usize) -> Result<Report> {
    let forces = Forces::default();
    let k = m.nq();
    let mut dynamics = Dynamics::new(m);
    let terms = time_per_call(batches, || {
        dynamics.assemble_at(m, black_box(q), black_box(qd));
        Ok(())
    });
    let mut bs = BaumgarteSystem::new(m, &forces);
    let mut qddot = vec![0.0; k];
    bs.acceleration(0.0, q, qd, &mut qddot)?;
    let mut out = vec![0.0; k];
    let forward = time_per_call(batches, || bs.acceleration(0.0, black_box(q), qd, &mut out));
    let x = bs.initial_state(q, qd);
    let mut dx = vec![0.0; 2 * k];
    let baumgarte = time_per_call(batches, || bs.rhs(0.0, black_box(&x), &mut dx));
    let input = time_input_space(m, &forces, q, qd, batches);
    let operational = time_operational_space(m, &forces, q, qd, batches);
    let chart = time_chart(m, &forces, q, qd, batches);
    let na =
        |r: Result<Timing>| r.map_err(|e| e.to_string().lines().next().unwrap_or("").to_string());
    Ok(Report {
        terms: na(terms),
        forward: na(forward),
        baumgarte: na(baumgarte),
        input: na(input),
        operational: na(operational),
        chart: na(chart),
        qddot,
    })
}

fn time_input_space(m: &Model, f: &Forces, q: &[f64], qd: &[f64], b: usize) -> Result<Timing> {
    let mut is = InputSpaceSystem::new(m, f, q);
    let x = is.initial_state(q, qd);
    let mut dx = vec![0.0; x.len()];
    is.rhs(0.0, &x, &mut dx)?;
    time_per_call(b, || is.rhs(0.0, black_box(&x), &mut dx))
}

fn time_operational_space(
    m: &Model,
    f: &Forces,
    q: &[f64],
    qd: &[f64],
    b: usize,
) -> Result<Timing> {
    let mut os = OperationalSpaceSystem::new(m, f, q)?;
    let x = os.initial_state(q, qd);
    let mut dx = vec![0.0; x.len()];
    os.rhs(0.0, &x, &mut dx)?;
    time_per_call(b, || os.rhs(0.0, black_box(&x), &mut dx))
}

/// One chart evaluation: solve on the chart, then H and E, alternately at the
/// state's (z, v) and at a neighbouring (z, v) one integration step away (each
/// coordinate moved by [`CHART_STEP`] × max(1, |value|)), so every solve starts from
/// the other state's solution as an integrator's does. At one fixed state the warm
/// start would already be the solution and Newton's method would do no iteration. If
/// the neighbouring state cannot be solved (the state on a chart boundary), the
/// error says so.
fn time_chart(m: &Model, f: &Forces, q: &[f64], qd: &[f64], b: usize) -> Result<Timing> {
    let mut tr = ChartTracker::new(m, q)?;
    let (nz, n) = (m.nz(), m.ny());
    let x = OperationalSpaceSystem::new(m, f, q)?.initial_state(q, qd);
    let (w, wd) = x.split_at(n);
    let near: Vec<f64> = w
        .iter()
        .map(|v| v + CHART_STEP * v.abs().max(1.0))
        .collect();
    let states = [w, &near[..]];
    for s in states.iter().rev() {
        tr.eval
            .solve(m, &tr.chart, &s[..nz], &s[nz..])
            .map_err(|e| {
                compound::Error::numerical(
                    "chart timing",
                    format!(
                        "the state one step of {CHART_STEP:e} (relative) away from the given \
                     one does not solve on the chart of the given one: {e}"
                    ),
                    m.named_configuration(q),
                    Some("time the chart at a state farther from the chart's boundary".into()),
                )
            })?;
    }
    let mut i = 0;
    time_per_call(b, || {
        let s = states[i & 1];
        i += 1;
        tr.eval.solve(m, &tr.chart, black_box(&s[..nz]), &s[nz..])?;
        tr.eval.compute_h(m, &tr.chart)?;
        tr.eval.compute_e(m, wd);
        Ok(())
    })
}

/// The relative distance between the two states the chart timing alternates: 1e-4,
/// one 1-ms step at 0.1 (m or rad) per second on a metre-scale machine.
const CHART_STEP: f64 = 1e-4;

fn timing_json(t: &Measured) -> Value {
    match t {
        Ok(t) => json!({"median": t.median, "min": t.min}),
        Err(e) => json!({"error": e}),
    }
}

/// Run the command.
pub fn run(a: Args, stdout: &mut impl Write) -> Result<(), Failure> {
    let m = compound::load_model(&a.model)?;
    let (mut q, _) = compound::analysis::check::initial_configuration(&m)?;
    let mut qd = vec![0.0; m.nq()];
    if let Some(p) = &a.state {
        read_state(p, &m, &mut q, &mut qd)?;
    }
    let r = measure(&m, &q, &qd, a.batches)?;
    let rows = [
        ("terms_us", "M, S, Q^A (CRBA + RNEA)", &r.terms),
        (
            "forward_dynamics_us",
            "forward dynamics (Baumgarte q'', lambda)",
            &r.forward,
        ),
        (
            "baumgarte_rhs_us",
            "Baumgarte DAE right-hand side",
            &r.baumgarte,
        ),
        (
            "input_space_rhs_us",
            "input-space ODE right-hand side",
            &r.input,
        ),
        (
            "operational_space_rhs_us",
            "operational-space ODE right-hand side",
            &r.operational,
        ),
        ("chart_us", "chart evaluation (warm solve, H, E)", &r.chart),
    ];
    if a.json {
        let mut obj = serde_json::Map::new();
        obj.insert("model".into(), json!(m.name));
        obj.insert("k".into(), json!(m.nq()));
        for (key, _, t) in &rows {
            obj.insert((*key).into(), timing_json(t));
        }
        obj.insert("qddot".into(), named(&m.coordinate_names(), &r.qddot));
        writeln!(stdout, "{}", Value::Object(obj))?;
        return Ok(());
    }
    writeln!(
        stdout,
        "{} (k = {}, {} constraints, {} inputs, {} outputs): µs per call, median and minimum of {} batches",
        m.name,
        m.nq(),
        m.nc(),
        m.ny(),
        m.nz(),
        a.batches.max(3)
    )?;
    writeln!(stdout, "{:<42} {:>10} {:>10}", "quantity", "median", "min")?;
    for (_, label, t) in &rows {
        match t {
            Ok(t) => writeln!(stdout, "{label:<42} {:>10.3} {:>10.3}", t.median, t.min)?,
            Err(e) => writeln!(stdout, "{label:<42} n/a: {e}")?,
        }
    }
    Ok(())
}
