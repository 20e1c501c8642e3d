//! Parameter sweeps: many variants of one scenario, each a set of overrides
//! ([`crate::simulation::overrides`]), run in parallel on the local cores (rayon),
//! each written to its own run directory, gathered into one table `sweep.csv`.
//!
//! Variants are the Cartesian product of the grid axes (`--grid key=lo:hi:n` or
//! `--grid key=a,b,c`), each combined with `random` samples of the uniform axes
//! (`--uniform key=lo:hi`). Sample `j` of variant `i` draws from a SplitMix64 stream
//! (Steele, Lea & Flood 2014) seeded from `(seed, i)`, so the table depends on the
//! seed only, not on the order in which threads finish. A failed variant (bad
//! override, diverged integration) has its message in the `error` column and does
//! not stop the sweep. docs/sweeps.md describes the layout.

use crate::compile::overrides::{override_error, Override};
use crate::error::Result;
use crate::simulation::overrides::load_scenario_with;
use crate::simulation::run_dir::write::{write_outputs_with, WriteOptions};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One swept key and its values (grid) or range (uniform).
#[derive(Debug, Clone, PartialEq)]
pub enum Axis {
    /// Every value in turn.
    Grid {
        /// Override key.
        key: String,
        /// Values.
        values: Vec<f64>,
    },
    /// A uniform random value in `[lo, hi)`.
    Uniform {
        /// Override key.
        key: String,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
}

impl Axis {
    /// The override key.
    pub fn key(&self) -> &str {
        match self {
            Axis::Grid { key, .. } | Axis::Uniform { key, .. } => key,
        }
    }

    /// Parse `key=lo:hi:n` (n values from lo to hi inclusive) or `key=a,b,c`.
    pub fn grid(s: &str) -> Result<Axis> {
        let help = "write KEY=LO:HI:N (N equally spaced values, ends included) or KEY=A,B,C";
        let (key, spec) = split(s, "--grid", help)?;
        let bad = |m: &str| override_error("--grid", s, m, help);
        let values = if let Some((lo, rest)) = spec.split_once(':') {
            let (hi, n) = rest
                .split_once(':')
                .ok_or_else(|| bad("expected LO:HI:N"))?;
            let (lo, hi) = (
                number(lo, s, "--grid", help)?,
                number(hi, s, "--grid", help)?,
            );
            let n: usize = n
                .trim()
                .parse()
                .ok()
                .filter(|&n| (1..=100_000).contains(&n))
                .ok_or_else(|| bad("N must be a whole number from 1 to 100000"))?;
            if n == 1 {
                vec![lo]
            } else {
                (0..n)
                    .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                    .collect()
            }
        } else {
            spec.split(',')
                .map(|v| number(v, s, "--grid", help))
                .collect::<Result<Vec<f64>>>()?
        };
        Ok(Axis::Grid { key, values })
    }

    /// Parse `key=lo:hi`.
    pub fn uniform(s: &str) -> Result<Axis> {
        let help = "write KEY=LO:HI with LO < HI";
        let (key, spec) = split(s, "--uniform", help)?;
        let (lo, hi) = spec
            .split_once(':')
            .ok_or_else(|| override_error("--uniform", s, "expected LO:HI", help))?;
        let (lo, hi) = (
            number(lo, s, "--uniform", help)?,
            number(hi, s, "--uniform", help)?,
        );
        if lo >= hi {
            return Err(override_error("--uniform", s, "LO must be below HI", help));
        }
        Ok(Axis::Uniform { key, lo, hi })
    }
}

fn split(s: &str, flag: &str, help: &str) -> Result<(String, String)> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() && !v.trim().is_empty() => {
            Ok((k.trim().to_string(), v.trim().to_string()))
        }
        _ => Err(override_error(flag, s, "expected KEY=VALUES", help)),
    }
}

fn number(v: &str, s: &str, flag: &str, help: &str) -> Result<f64> {
    v.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| {
            override_error(
                flag,
                s,
                &format!(
                    "'{}' is not a finite number",
                    crate::error::excerpt(v.trim(), 40)
                ),
                help,
            )
        })
}

/// The most variants one sweep may have (each is a simulation and a directory).
pub const MAX_VARIANTS: usize = 100_000;

/// The most worker threads of a sweep.
pub const MAX_JOBS: usize = 1024;

/// The number of variants of `axes` with `random` samples per grid point, refused
/// (before anything is allocated) when the product overflows or exceeds
/// [`MAX_VARIANTS`], or when uniform axes are given with `random` = 0.
pub fn variant_count(axes: &[Axis], random: usize) -> Result<usize> {
    let has_uniform = axes.iter().any(|a| matches!(a, Axis::Uniform { .. }));
    if has_uniform && random == 0 {
        return Err(override_error(
            "--random",
            "0",
            "no samples of the uniform axes",
            "give --random 1 or more",
        ));
    }
    let per_point = if has_uniform { random } else { 1 };
    let n = axes
        .iter()
        .filter_map(|a| match a {
            Axis::Grid { values, .. } => Some(values.len()),
            Axis::Uniform { .. } => None,
        })
        .try_fold(per_point, usize::checked_mul)
        .filter(|&n| n <= MAX_VARIANTS);
    n.ok_or_else(|| {
        let sizes: Vec<String> = axes
            .iter()
            .filter_map(|a| match a {
                Axis::Grid { values, .. } => Some(values.len().to_string()),
                Axis::Uniform { .. } => None,
            })
            .chain(has_uniform.then(|| random.to_string()))
            .collect();
        override_error(
            "--grid",
            &sizes.join(" x "),
            &format!("the sweep would have more than {MAX_VARIANTS} variants"),
            "use fewer grid values or random samples, or split the sweep",
        )
    })
}

/// What to sweep and how.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Swept axes, in column order.
    pub axes: Vec<Axis>,
    /// Random samples per grid point (used when there are uniform axes; at least 1).
    pub random: usize,
    /// Seed of the random samples.
    pub seed: u64,
    /// Overrides common to every variant (applied before the swept ones).
    pub fixed: Vec<Override>,
    /// Output directory: `DIR/sweep.csv` and `DIR/variant_NNNN/`.
    pub out: PathBuf,
    /// Write only summary.json / metrics.json per variant (no trajectory.csv).
    pub summary_only: bool,
    /// Run the refined convergence run of each variant (as the scenario says) or not.
    pub convergence_check: bool,
    /// Worker threads (0: one per core).
    pub jobs: usize,
}

/// SplitMix64 (Steele, Lea & Flood 2014): a small, fast, well-mixed 64-bit
/// generator; one stream per variant makes the samples independent of scheduling.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The stream of variant `index` under `seed`.
    pub fn for_variant(seed: u64, index: u64) -> SplitMix64 {
        let mut g = SplitMix64(seed ^ 0x9E37_79B9_7F4A_7C15u64.wrapping_mul(index + 1));
        g.next_u64();
        g
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The swept values of every variant, in order: the grid product (last axis fastest)
/// times `random` samples of the uniform axes. Check the size with
/// [`variant_count`] first: this allocates every variant.
pub fn variants(axes: &[Axis], random: usize, seed: u64) -> Vec<Vec<(String, f64)>> {
    let grid: Vec<(&str, &[f64])> = axes
        .iter()
        .filter_map(|a| match a {
            Axis::Grid { key, values } => Some((key.as_str(), values.as_slice())),
            Axis::Uniform { .. } => None,
        })
        .collect();
    let has_uniform = axes.iter().any(|a| matches!(a, Axis::Uniform { .. }));
    let per_point = if has_uniform { random.max(1) } else { 1 };
    let n_grid: usize = grid.iter().map(|(_, v)| v.len()).product();
    let mut out = Vec::with_capacity(n_grid * per_point);
    for g in 0..n_grid {
        // Mixed-radix digits of g, last axis fastest.
        let mut idx = vec![0; grid.len()];
        let mut r = g;
        for (d, (_, v)) in grid.iter().enumerate().rev() {
            idx[d] = r % v.len();
            r /= v.len();
        }
        for _ in 0..per_point {
            let mut rng = SplitMix64::for_variant(seed, out.len() as u64);
            let mut gi = 0;
            let row = axes
                .iter()
                .map(|a| match a {
                    Axis::Grid { key, values } => {
                        gi += 1;
                        (key.clone(), values[idx[gi - 1]])
                    }
                    Axis::Uniform { key, lo, hi } => (key.clone(), lo + (hi - lo) * rng.next_f64()),
                })
                .collect();
            out.push(row);
        }
    }
    out
}

/// The outcome of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantResult {
    /// Index (row) of the variant.
    pub index: usize,
    /// Its run directory.
    pub dir: PathBuf,
    /// The swept values.
    pub values: Vec<(String, f64)>,
    /// Summary and metric figures (`summary.steps`, `metrics.tracking_error_rms.position`, ...).
    pub figures: BTreeMap<String, f64>,
    /// The error message of a failed variant.
    pub error: Option<String>,
}

/// Numeric leaves of a JSON value, with dotted names (arrays are skipped: they are
/// curves, not figures).
pub fn numeric_leaves(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, f64>) {
    match v {
        serde_json::Value::Number(n) => {
            if let Some(x) = n.as_f64() {
                out.insert(prefix.to_string(), x);
            }
        }
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                numeric_leaves(&format!("{prefix}.{k}"), x, out);
            }
        }
        _ => {}
    }
}

/// Run one variant: load with overrides, run, write its directory, read back its figures.
pub fn run_variant(spec: &SweepSpec, index: usize, values: &[(String, f64)]) -> VariantResult {
    let dir = spec.out.join(format!("variant_{index:04}"));
    let figures = (|| -> Result<BTreeMap<String, f64>> {
        let mut ov = spec.fixed.clone();
        ov.extend(values.iter().map(|(k, v)| Override::number(k.clone(), *v)));
        let mut scn = load_scenario_with(&spec.scenario, &ov)?;
        scn.convergence_check &= spec.convergence_check;
        let run = scn.run(&mut |_| {})?;
        let opts = WriteOptions {
            trajectory: !spec.summary_only,
        };
        write_outputs_with(&scn, &run, &dir, opts)?;
        let mut f = BTreeMap::new();
        for (file, prefix) in [("summary.json", "summary"), ("metrics.json", "metrics")] {
            if let Ok(text) = std::fs::read_to_string(dir.join(file)) {
                if let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) {
                    let v = match v {
                        // The overrides are the swept columns already.
                        serde_json::Value::Object(mut m) => {
                            m.remove("overrides");
                            // Wall time varies from run to run: the table must not.
                            m.remove("wall_time_s");
                            serde_json::Value::Object(m)
                        }
                        v => v,
                    };
                    numeric_leaves(prefix, &v, &mut f);
                }
            }
        }
        Ok(f)
    })();
    let (figures, error) = match figures {
        Ok(f) => (f, None),
        Err(e) => (BTreeMap::new(), Some(e.to_string())),
    };
    VariantResult {
        index,
        dir,
        values: values.to_vec(),
        figures,
        error,
    }
}

/// Run every variant (in parallel, `spec.jobs` threads), write `sweep.csv`, return
/// the rows in variant order. `progress(done, total)` is called as variants finish.
pub fn run_sweep(
    spec: &SweepSpec,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<VariantResult>> {
    variant_count(&spec.axes, spec.random)?;
    if spec.jobs > MAX_JOBS {
        return Err(override_error(
            "--jobs",
            &spec.jobs.to_string(),
            &format!("more than {MAX_JOBS} worker threads"),
            "give at most one job per core (0: one per core)",
        ));
    }
    let vars = variants(&spec.axes, spec.random, spec.seed);
    // Fail early, before any work, on a bad key: check the first variant's overrides.
    if let Some(first) = vars.first() {
        let mut ov = spec.fixed.clone();
        ov.extend(first.iter().map(|(k, v)| Override::number(k.clone(), *v)));
        load_scenario_with(&spec.scenario, &ov).map(|_| ())?;
    }
    std::fs::create_dir_all(&spec.out).map_err(|source| crate::Error::Io {
        path: spec.out.clone(),
        source,
    })?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(spec.jobs)
        .build()
        .map_err(|e| {
            override_error(
                "--jobs",
                &spec.jobs.to_string(),
                &e.to_string(),
                "use fewer jobs",
            )
        })?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = vars.len();
    let rows: Vec<VariantResult> = pool.install(|| {
        vars.par_iter()
            .enumerate()
            .map(|(i, v)| {
                let r = run_variant(spec, i, v);
                let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(d, total);
                r
            })
            .collect()
    });
    let p = spec.out.join("sweep.csv");
    std::fs::write(&p, sweep_csv(&spec.axes, &rows)).map_err(|source| crate::Error::Io {
        path: p.clone(),
        source,
    })?;
    Ok(rows)
}

/// The columns of the table: `variant`, the swept keys, `status`, the figures (sorted
/// union over the variants), `error`.
pub fn sweep_columns(axes: &[Axis], rows: &[VariantResult]) -> Vec<String> {
    let mut figures: Vec<&String> = rows.iter().flat_map(|r| r.figures.keys()).collect();
    figures.sort();
    figures.dedup();
    let mut cols = vec!["variant".to_string()];
    cols.extend(axes.iter().map(|a| a.key().to_string()));
    cols.push("status".into());
    cols.extend(figures.into_iter().cloned());
    cols.push("error".into());
    cols
}

/// The text of sweep.csv: one row per variant, numbers in full precision (`{:?}`),
/// empty cells for figures a variant lacks, the error message quoted.
pub fn sweep_csv(axes: &[Axis], rows: &[VariantResult]) -> String {
    let cols = sweep_columns(axes, rows);
    let mut s = cols.join(",");
    s.push('\n');
    for r in rows {
        let mut cells = vec![r.index.to_string()];
        cells.extend(r.values.iter().map(|(_, v)| format!("{v:?}")));
        cells.push(if r.error.is_some() { "failed" } else { "ok" }.into());
        let nfig = cols.len() - 3 - axes.len();
        for c in &cols[2 + axes.len()..2 + axes.len() + nfig] {
            cells.push(
                r.figures
                    .get(c)
                    .map(|v| format!("{v:?}"))
                    .unwrap_or_default(),
            );
        }
        let e = r.error.as_deref().unwrap_or("");
        let e = e.lines().map(str::trim).collect::<Vec<_>>().join(" | ");
        cells.push(format!("\"{}\"", e.replace('"', "\"\"")));
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// Whether `dir` holds a sweep (a `sweep.csv`).
pub fn is_sweep_dir(dir: &Path) -> bool {
    dir.join("sweep.csv").is_file()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_axes_parse_ranges_and_lists() {
        assert_eq!(
            Axis::grid("m=5:8:4").unwrap(),
            Axis::Grid {
                key: "m".into(),
                values: vec![5.0, 6.0, 7.0, 8.0]
            }
        );
        assert_eq!(
            Axis::grid("kp=80,100,150").unwrap(),
            Axis::Grid {
                key: "kp".into(),
                values: vec![80.0, 100.0, 150.0]
            }
        );
        for bad in ["m", "m=", "m=1:2", "m=1:2:0", "m=a,b", "m=1:2:x"] {
            assert!(Axis::grid(bad).is_err(), "{bad}");
        }
        assert!(Axis::uniform("a=2:1").is_err());
        assert!(Axis::uniform("a=1:2").is_ok());
    }

    #[test]
    fn variants_are_the_product_times_samples_and_depend_on_the_seed_only() {
        let axes = vec![
            Axis::grid("a=1,2").unwrap(),
            Axis::grid("b=10,20,30").unwrap(),
            Axis::uniform("c=0:1").unwrap(),
        ];
        let v = variants(&axes, 2, 7);
        assert_eq!(v.len(), 12);
        assert_eq!((v[0][0].1, v[0][1].1), (1.0, 10.0));
        assert_eq!((v[2][0].1, v[2][1].1), (1.0, 20.0));
        assert_eq!((v[11][0].1, v[11][1].1), (2.0, 30.0));
        assert!(v.iter().all(|r| (0.0..1.0).contains(&r[2].1)));
        assert_ne!(v[0][2].1, v[1][2].1);
        assert_eq!(v, variants(&axes, 2, 7));
        assert_ne!(v, variants(&axes, 2, 8));
        // Mean of many uniform samples near 1/2 (σ/√n ≈ 0.009 for n = 1000).
        let u = variants(&[Axis::uniform("c=0:1").unwrap()], 1000, 1);
        let mean = u.iter().map(|r| r[0].1).sum::<f64>() / 1000.0;
        assert!((mean - 0.5).abs() < 0.05, "{mean}");
    }

    #[test]
    fn csv_has_one_row_per_variant_and_quotes_errors() {
        let axes = vec![Axis::grid("a=1,2").unwrap()];
        let rows = vec![
            VariantResult {
                index: 0,
                dir: "x".into(),
                values: vec![("a".into(), 1.0)],
                figures: [("summary.steps".to_string(), 10.0)].into(),
                error: None,
            },
            VariantResult {
                index: 1,
                dir: "y".into(),
                values: vec![("a".into(), 2.0)],
                figures: BTreeMap::new(),
                error: Some("error: bad \"x\"\n  --> f".into()),
            },
        ];
        let csv = sweep_csv(&axes, &rows);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "variant,a,status,summary.steps,error");
        assert_eq!(lines[1], "0,1.0,ok,10.0,\"\"");
        assert_eq!(lines[2], "1,2.0,failed,,\"error: bad \"\"x\"\" | --> f\"");
    }
}
