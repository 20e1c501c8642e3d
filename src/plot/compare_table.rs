//! The text table of `compound compare`: metrics of two runs side by side with
//! their ratio.

use super::order_by;
use crate::simulation::run_dir::read::RunDir;
use serde_json::Value;
use std::path::Path;

/// One row of the comparison table.
enum Cell {
    Num(f64),
    Text(String),
    Missing,
}

impl Cell {
    fn from_json(v: Option<&Value>) -> Cell {
        match v {
            None | Some(Value::Null) => Cell::Missing,
            Some(Value::Number(n)) => n.as_f64().map_or(Cell::Missing, Cell::Num),
            Some(Value::String(s)) => Cell::Text(s.clone()),
            Some(Value::Bool(b)) => Cell::Text(b.to_string()),
            Some(Value::Object(o)) => Cell::Text(
                o.iter()
                    .map(|(k, v)| match v {
                        Value::String(s) => format!("{k}={s}"),
                        v => format!("{k}={v}"),
                    })
                    .collect::<Vec<_>>()
                    .join(" "),
            ),
            Some(other) => Cell::Text(other.to_string()),
        }
    }
    fn show(&self) -> String {
        match self {
            Cell::Num(x) => fmt_num(*x),
            Cell::Text(s) => s.clone(),
            Cell::Missing => "-".into(),
        }
    }
}

/// A number with about six significant digits, trailing zeros trimmed.
pub(crate) fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.4e}")
    }
}

fn ratio(a: &Cell, b: &Cell) -> String {
    match (a, b) {
        (Cell::Num(a), Cell::Num(b)) if *a != 0.0 && a.is_finite() && b.is_finite() => {
            format!("{:.3}", b / a)
        }
        _ => "-".into(),
    }
}

const METRIC_ORDER: [&str; 11] = [
    "controller",
    "duration",
    "kinetic_energy_mean",
    "power_mean",
    "energy_input",
    "tracking_error_rms",
    "tracking_error_max",
    "time_at_any_limit",
    "time_at_limit",
    "sample_entropy",
    "peak_force",
];

/// Flattened metric keys of both runs: known keys in a fixed order, then the
/// others by name; objects become `key.sub` rows (sub-keys in coordinate order).
fn metric_rows(a: Option<&Value>, b: Option<&Value>, coords: &[String]) -> Vec<(String, String)> {
    let mut keys: Vec<String> = Vec::new();
    for m in [a, b].into_iter().flatten() {
        if let Some(o) = m.as_object() {
            for k in o.keys() {
                if !keys.contains(k) && k != "cumulative_sample_entropy" && k != "scenario" {
                    keys.push(k.clone());
                }
            }
        }
    }
    keys.sort_by(|x, y| {
        let px = METRIC_ORDER
            .iter()
            .position(|n| n == x)
            .unwrap_or(usize::MAX);
        let py = METRIC_ORDER
            .iter()
            .position(|n| n == y)
            .unwrap_or(usize::MAX);
        px.cmp(&py).then_with(|| x.cmp(y))
    });
    let mut rows = Vec::new();
    for k in keys {
        let mut subs: Vec<String> = Vec::new();
        let mut is_obj = false;
        for m in [a, b].into_iter().flatten() {
            if let Some(o) = m.get(&k).and_then(Value::as_object) {
                is_obj = true;
                for s in o.keys() {
                    if !subs.contains(s) {
                        subs.push(s.clone());
                    }
                }
            }
        }
        if is_obj {
            let fixed = ["position", "angle"].map(String::from);
            let order: Vec<String> = fixed.iter().chain(coords).cloned().collect();
            for (s, ()) in order_by(&order, subs.into_iter().map(|s| (s, ())).collect()) {
                rows.push((k.clone(), s));
            }
        } else {
            rows.push((k, String::new()));
        }
    }
    rows
}

fn lookup<'a>(m: Option<&'a Value>, key: &str, sub: &str) -> Option<&'a Value> {
    let v = m?.get(key)?;
    if sub.is_empty() {
        Some(v)
    } else {
        v.get(sub)
    }
}

/// The rows of the table: summary keys, then the flattened metrics, then the
/// run statistics.
fn table_rows(ra: &RunDir, rb: &RunDir, coords: &[String]) -> Vec<(String, Cell, Cell)> {
    let mut rows: Vec<(String, Cell, Cell)> = Vec::new();
    let summary = |rows: &mut Vec<(String, Cell, Cell)>, key: &str| {
        let (x, y) = (
            Cell::from_json(ra.summary.get(key)),
            Cell::from_json(rb.summary.get(key)),
        );
        if !matches!((&x, &y), (Cell::Missing, Cell::Missing)) {
            rows.push((key.to_string(), x, y));
        }
    };
    for key in ["formulation", "integrator"] {
        summary(&mut rows, key);
    }
    for (k, s) in metric_rows(ra.metrics.as_ref(), rb.metrics.as_ref(), coords) {
        let name = if s.is_empty() {
            k.clone()
        } else {
            format!("{k}.{s}")
        };
        rows.push((
            name,
            Cell::from_json(lookup(ra.metrics.as_ref(), &k, &s)),
            Cell::from_json(lookup(rb.metrics.as_ref(), &k, &s)),
        ));
    }
    for key in ["max_constraint_residual", "steps", "wall_time_s"] {
        summary(&mut rows, key);
    }
    rows
}

/// The comparison table of runs `ra` (labelled `la`, from directory `a`) and
/// `rb`: a header naming the runs, then metric, A, B and the ratio B/A.
pub(crate) fn comparison_table(
    (ra, la, a): (&RunDir, &str, &Path),
    (rb, lb, b): (&RunDir, &str, &Path),
    coords: &[String],
) -> String {
    let head = (
        "metric".to_string(),
        la.to_string(),
        lb.to_string(),
        "ratio B/A".to_string(),
    );
    let body: Vec<(String, String, String, String)> = table_rows(ra, rb, coords)
        .iter()
        .map(|(n, x, y)| {
            let r = match (x, y) {
                (Cell::Text(_), _) | (_, Cell::Text(_)) => String::new(),
                _ => ratio(x, y),
            };
            (n.clone(), x.show(), y.show(), r)
        })
        .collect();
    let width = |f: fn(&(String, String, String, String)) -> &String| {
        body.iter()
            .chain([&head])
            .map(|r| f(r).chars().count())
            .max()
            .unwrap_or(1)
    };
    let (w0, w1, w2) = (width(|r| &r.0), width(|r| &r.1), width(|r| &r.2));
    let mut table = format!("A = {la} ({})\nB = {lb} ({})\n\n", a.display(), b.display());
    let line = |r: &(String, String, String, String)| {
        format!("{:<w0$}  {:>w1$}  {:>w2$}  {:>9}", r.0, r.1, r.2, r.3)
            .trim_end()
            .to_string()
    };
    table.push_str(&line(&head));
    table.push('\n');
    table.push_str(&"-".repeat(w0 + w1 + w2 + 15));
    table.push('\n');
    for r in &body {
        table.push_str(&line(r));
        table.push('\n');
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers() {
        assert_eq!(fmt_num(1.5), "1.5");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(123456.0), "123456");
        assert_eq!(fmt_num(2.5e-7), "2.5000e-7");
    }
}
