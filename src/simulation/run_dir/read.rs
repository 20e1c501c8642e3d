//! Reading a run directory: `trajectory.csv` (a numeric CSV table read by
//! header names: `t`, the coordinates, `<name>_dot`, `kinetic_energy`, and for
//! controlled runs `z_<output>`, `z_<output>_d`, `P_<coord>`, `power`, `v<i>`,
//! `v<i>_d`), `summary.json` (scenario name, model file, run statistics) and,
//! for controlled runs, `metrics.json`. Used by the plots and the viewer.
//!
//! Bad input (missing files, malformed CSV or JSON) gives an [`Error`] naming
//! the file, the line and column where there is one, and what to do.

use crate::error::{Error, Result};
use crate::model::Model;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Curves by name: `(name, [(x, y)])`.
pub type NamedCurves = Vec<(String, Vec<(f64, f64)>)>;

/// An error about the content of `path` (not an I/O failure).
pub(crate) fn content_error(path: &Path, message: impl Into<String>, help: Option<&str>) -> Error {
    Error::numerical(
        path.display().to_string(),
        message,
        vec![],
        help.map(String::from),
    )
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

// ---------------------------------------------------------------------------
// Reading run directories
// ---------------------------------------------------------------------------

/// A numeric CSV table with a header row, read by column name.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file the table was read from (for messages).
    pub path: PathBuf,
    /// Column names in file order.
    pub names: Vec<String>,
    /// Columns, `columns[j][i]` = row i of column j.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Read and parse a CSV file.
    pub fn read(path: &Path) -> Result<Table> {
        let text = read_text(path)?;
        Table::parse(path, &text)
    }

    /// Parse CSV text; `path` is used in messages only. Every row must have as
    /// many fields as the header and every field must be a number (`NaN` and
    /// `inf` are accepted); there must be at least one data row.
    pub fn parse(path: &Path, text: &str) -> Result<Table> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err(content_error(
                path,
                "the file is empty (expected a header line and data rows)",
                Some("rerun the simulation that writes this file"),
            ));
        };
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        for (j, n) in names.iter().enumerate() {
            if n.is_empty() {
                return Err(content_error(
                    path,
                    format!("header column {} has an empty name", j + 1),
                    None,
                ));
            }
            if names[..j].contains(n) {
                return Err(content_error(
                    path,
                    format!("header names column '{n}' twice"),
                    None,
                ));
            }
        }
        let mut columns = vec![Vec::new(); names.len()];
        for (i, line) in lines {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != names.len() {
                return Err(content_error(
                    path,
                    format!(
                        "line {} has {} fields but the header has {}",
                        i + 1,
                        fields.len(),
                        names.len()
                    ),
                    Some("the file may be truncated or hand-edited; rerun the simulation"),
                ));
            }
            for (j, f) in fields.iter().enumerate() {
                let v = f.trim().parse::<f64>().map_err(|_| {
                    content_error(
                        path,
                        format!(
                            "line {}, column '{}': '{}' is not a number",
                            i + 1,
                            names[j],
                            f.trim()
                        ),
                        None,
                    )
                })?;
                columns[j].push(v);
            }
        }
        if columns.first().is_none_or(|c| c.is_empty()) {
            return Err(content_error(
                path,
                "the file has a header but no data rows",
                Some("rerun the simulation that writes this file"),
            ));
        }
        Ok(Table {
            path: path.to_path_buf(),
            names,
            columns,
        })
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|j| self.columns[j].as_slice())
    }

    /// Whether there is a column called `name`.
    pub fn has(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |c| c.len())
    }

    /// Whether there are no data rows (never true for a parsed table).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column called `name`, or an error naming the file and `help`.
    pub fn required(&self, name: &str, help: &str) -> Result<&[f64]> {
        self.column(name).ok_or_else(|| {
            content_error(
                &self.path,
                format!("no column '{name}' in the header"),
                Some(help),
            )
        })
    }

    /// Coordinate names: the columns `X` that have a matching `X_dot`, in order.
    pub fn coordinate_names(&self) -> Vec<String> {
        self.names
            .iter()
            .filter(|n| n.as_str() != "t" && self.has(&format!("{n}_dot")))
            .cloned()
            .collect()
    }

    /// Output names: `N` for every pair of columns `z_N`, `z_N_d`.
    pub fn output_names(&self) -> Vec<String> {
        self.names
            .iter()
            .filter_map(|n| n.strip_prefix("z_"))
            .filter(|n| self.has(&format!("z_{n}_d")))
            .map(String::from)
            .collect()
    }

    /// Self-motion names: `v<i>` with a matching `v<i>_d`.
    pub fn self_motion_names(&self) -> Vec<String> {
        self.names
            .iter()
            .filter(|n| {
                n.len() > 1
                    && n.starts_with('v')
                    && n[1..].chars().all(|c| c.is_ascii_digit())
                    && self.has(&format!("{n}_d"))
            })
            .cloned()
            .collect()
    }

    /// The coordinates of `model` row by row (`rows[i][k]` = coordinate k at
    /// row i), or an error naming the first coordinate without a column.
    pub fn coordinate_rows(&self, model: &Model) -> Result<Vec<Vec<f64>>> {
        let mut cols = Vec::with_capacity(model.nq());
        for c in &model.coordinates {
            cols.push(self.column(&c.name).ok_or_else(|| {
                content_error(
                    &self.path,
                    format!(
                        "no column for coordinate '{}' of model '{}' (columns: {})",
                        c.name,
                        model.name,
                        self.names.join(", ")
                    ),
                    Some("the trajectory and the model in summary.json must belong together"),
                )
            })?);
        }
        Ok((0..self.len())
            .map(|i| cols.iter().map(|c| c[i]).collect())
            .collect())
    }
}

/// A run directory: trajectory, summary and (for controlled runs) metrics.
#[derive(Debug, Clone)]
pub struct RunDir {
    /// The directory.
    pub dir: PathBuf,
    /// `trajectory.csv`.
    pub trajectory: Table,
    /// `summary.json`.
    pub summary: Value,
    /// `metrics.json`, if present.
    pub metrics: Option<Value>,
}

impl RunDir {
    /// Read `trajectory.csv`, `summary.json` and, if present, `metrics.json`.
    pub fn load(dir: &Path) -> Result<RunDir> {
        if !dir.is_dir() {
            return Err(Error::Io {
                path: dir.to_path_buf(),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "run directory not found (expected trajectory.csv and summary.json in it)",
                ),
            });
        }
        let trajectory = Table::read(&dir.join("trajectory.csv"))?;
        trajectory.required(
            "t",
            "trajectory.csv must start with a time column 't' (as written by compound simulate)",
        )?;
        let summary = read_json(&dir.join("summary.json"))?;
        let mp = dir.join("metrics.json");
        let metrics = if mp.exists() {
            Some(read_json(&mp)?)
        } else {
            None
        };
        Ok(RunDir {
            dir: dir.to_path_buf(),
            trajectory,
            summary,
            metrics,
        })
    }

    /// The scenario name from `summary.json` (the directory name if absent).
    pub fn label(&self) -> String {
        match self.summary.get("scenario").and_then(Value::as_str) {
            Some(s) => s.to_string(),
            None => self
                .dir
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| self.dir.display().to_string()),
        }
    }

    /// The model file named by `summary.json` "model". A relative path is taken
    /// as written (relative to the current directory, as `compound simulate`
    /// writes it) or, failing that, relative to the run directory or one of its
    /// ancestors (so a run can be plotted from another working directory).
    pub fn model_path(&self) -> Result<PathBuf> {
        let sp = self.dir.join("summary.json");
        let Some(m) = self.summary.get("model") else {
            return Err(content_error(
                &sp,
                "no \"model\" entry (the path of the model file)",
                Some("compound simulate writes it; add \"model\": \"path/to/model.yaml\""),
            ));
        };
        let Some(m) = m.as_str() else {
            return Err(content_error(
                &sp,
                format!("\"model\" must be a string (a file path), got {m}"),
                None,
            ));
        };
        let p = PathBuf::from(m);
        if p.exists() || p.is_absolute() {
            return Ok(p);
        }
        let base = std::fs::canonicalize(&self.dir).unwrap_or_else(|_| self.dir.clone());
        for anc in base.ancestors() {
            let c = anc.join(&p);
            if c.exists() {
                return Ok(c);
            }
        }
        Err(content_error(
            &sp,
            format!(
                "the model file '{m}' was not found (relative to the current directory, the run directory or its ancestors)"
            ),
            Some("run from the directory the simulation was run from, or fix \"model\""),
        ))
    }

    /// Load the model named by `summary.json`.
    pub fn model(&self) -> Result<Model> {
        crate::load_model(self.model_path()?)
    }

    /// The path of `metrics.json` (for messages).
    pub fn metrics_path(&self) -> PathBuf {
        self.dir.join("metrics.json")
    }

    /// Cumulative sample-entropy curves `[(prefix length, SampEn or NaN)]` per
    /// coordinate from metrics.json (empty without metrics or the key).
    pub fn cumulative_sample_entropy(&self) -> Result<NamedCurves> {
        match &self.metrics {
            Some(m) => cumulative_curves(&self.metrics_path(), m),
            None => Ok(vec![]),
        }
    }

    /// Per-coordinate values of the object-valued metric `key` (`null` → None;
    /// empty without metrics or the key).
    pub fn metric_values(&self, key: &str) -> Result<Vec<(String, Option<f64>)>> {
        match &self.metrics {
            Some(m) => metric_map(&self.metrics_path(), m, key),
            None => Ok(vec![]),
        }
    }
}

fn read_json(path: &Path) -> Result<Value> {
    let text = read_text(path)?;
    let v: Value = serde_json::from_str(&text).map_err(|e| {
        content_error(
            path,
            format!("not valid JSON: {e}"),
            Some("rerun the simulation that writes this file"),
        )
    })?;
    if !v.is_object() {
        return Err(content_error(
            path,
            "expected a JSON object at the top level",
            None,
        ));
    }
    Ok(v)
}

/// Cumulative sample-entropy curves `[(prefix length, SampEn or NaN)]` per
/// coordinate from metrics.json (empty if the key is absent).
fn cumulative_curves(path: &Path, metrics: &Value) -> Result<NamedCurves> {
    let Some(c) = metrics.get("cumulative_sample_entropy") else {
        return Ok(vec![]);
    };
    let Some(obj) = c.as_object() else {
        return Err(content_error(
            path,
            "\"cumulative_sample_entropy\" must be an object of coordinate name to [[prefix_len, value], ...]",
            None,
        ));
    };
    let mut out = Vec::new();
    for (name, curve) in obj {
        let bad = || {
            content_error(
                path,
                format!("\"cumulative_sample_entropy\".\"{name}\" must be a list of [prefix_len, value or null] pairs"),
                None,
            )
        };
        let arr = curve.as_array().ok_or_else(bad)?;
        let mut pts = Vec::with_capacity(arr.len());
        for p in arr {
            let pair = p.as_array().filter(|a| a.len() == 2).ok_or_else(bad)?;
            let n = pair[0].as_f64().ok_or_else(bad)?;
            let v = match &pair[1] {
                Value::Null => f64::NAN,
                x => x.as_f64().ok_or_else(bad)?,
            };
            pts.push((n, v));
        }
        out.push((name.clone(), pts));
    }
    Ok(out)
}

/// Per-coordinate values of an object-valued metric (`null` → None).
fn metric_map(path: &Path, metrics: &Value, key: &str) -> Result<Vec<(String, Option<f64>)>> {
    let Some(v) = metrics.get(key) else {
        return Ok(vec![]);
    };
    let Some(obj) = v.as_object() else {
        return Err(content_error(
            path,
            format!("\"{key}\" must be an object of coordinate name to number"),
            None,
        ));
    };
    obj.iter()
        .map(|(k, x)| match x {
            Value::Null => Ok((k.clone(), None)),
            x => x.as_f64().map(|f| (k.clone(), Some(f))).ok_or_else(|| {
                content_error(
                    path,
                    format!("\"{key}\".\"{k}\" must be a number or null, got {x}"),
                    None,
                )
            }),
        })
        .collect()
}

// ---------------------------------------------------------------------------
