//! Writing a run directory atomically: every file goes into a fresh temporary
//! directory beside the target (created exclusively, so no symlink or stale file
//! is ever followed), which is renamed into place only when complete. A previous
//! run directory at the target is replaced whole; a target that is not a run
//! directory (a symlink, a file, a non-empty directory without `summary.json` or
//! `trajectory.csv`) is refused, never overwritten. Two concurrent runs into one
//! target each stage their own directory: the last to finish wins, whole.

use super::{METRICS, SUMMARY, TRAJECTORY};
use crate::error::{Error, Result};
use crate::simulation::scenario::{compute_metrics, run_flags, Run, Scenario};
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn refuse(path: &Path, message: String) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::AlreadyExists, message),
    }
}

/// A name beside `target` unique to this process and call: `.NAME.KIND-PID-N`.
fn sibling(target: &Path, kind: &str) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = target
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".into());
    target.with_file_name(format!(".{name}.{kind}-{}-{n}", std::process::id()))
}

/// Whether `target` may be replaced: absent, or a real directory (not a symlink)
/// that is empty or holds a previous run.
fn check_replaceable(target: &Path) -> Result<bool> {
    let meta = match std::fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(io(target)(e)),
    };
    if meta.file_type().is_symlink() {
        return Err(refuse(
            target,
            "is a symbolic link: outputs never follow links; give a plain directory path".into(),
        ));
    }
    if !meta.is_dir() {
        return Err(refuse(
            target,
            "exists and is not a directory: give another output directory".into(),
        ));
    }
    let empty = std::fs::read_dir(target)
        .map_err(io(target))?
        .next()
        .is_none();
    let is_run = [SUMMARY, TRAJECTORY]
        .iter()
        .any(|f| std::fs::symlink_metadata(target.join(f)).is_ok());
    if !empty && !is_run {
        return Err(refuse(target, format!("exists and is not a run directory (no {SUMMARY} or {TRAJECTORY}): it is not replaced; give another output directory")));
    }
    Ok(true)
}

/// A run directory being written: files go into [`StagedDir::path`] until
/// [`StagedDir::commit`] renames it to the target. Dropped uncommitted, the
/// staging directory is removed and the target is untouched.
pub struct StagedDir {
    target: PathBuf,
    tmp: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Stage a run directory for `target` (its parent is created if missing).
    /// Refuses a target that is not replaceable (see the module docs) up front.
    pub fn create(target: &Path) -> Result<StagedDir> {
        check_replaceable(target)?;
        if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(io(parent))?;
        }
        let tmp = sibling(target, "tmp");
        std::fs::create_dir(&tmp).map_err(io(&tmp))?;
        Ok(StagedDir {
            target: target.to_path_buf(),
            tmp,
            committed: false,
        })
    }

    /// The staging directory (write the run's files here).
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// The final directory.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// A new file `name` in the staging directory, created exclusively (an
    /// existing file or link of that name is an error, never followed).
    pub fn create_file(&self, name: &str) -> Result<BufWriter<File>> {
        let p = self.tmp.join(name);
        let f = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&p)
            .map_err(io(&p))?;
        Ok(BufWriter::new(f))
    }

    /// Write the whole file `name` (see [`StagedDir::create_file`]), flushed and
    /// synced so that a full disk is an error here, not a truncated file later.
    pub fn write_file(&self, name: &str, bytes: &[u8]) -> Result<()> {
        let mut w = self.create_file(name)?;
        w.write_all(bytes).map_err(io(&self.tmp.join(name)))?;
        finish(w, &self.tmp.join(name))
    }

    /// Move the staged directory into place, replacing a previous run directory
    /// whole (checked again: it may have appeared while the run went on).
    pub fn commit(mut self) -> Result<PathBuf> {
        if check_replaceable(&self.target)? {
            let old = sibling(&self.target, "old");
            match std::fs::rename(&self.target, &old) {
                Ok(()) => {}
                // Another run replaced or removed it meanwhile: ours goes in below.
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(io(&self.target)(e)),
            }
            let moved = std::fs::rename(&self.tmp, &self.target);
            // Put the previous run back; if another run's complete directory took
            // the place meanwhile, the previous one is superseded: remove it, so
            // that no `.old` sibling is left behind.
            if moved.is_err() && old.exists() && std::fs::rename(&old, &self.target).is_err() {
                let _ = std::fs::remove_dir_all(&old);
            }
            moved.map_err(io(&self.target))?;
            let _ = std::fs::remove_dir_all(&old);
        } else {
            std::fs::rename(&self.tmp, &self.target).map_err(io(&self.target))?;
        }
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

/// Flush and sync a staged file (write errors such as a full disk surface here).
pub fn finish(w: BufWriter<File>, path: &Path) -> Result<()> {
    let f = w.into_inner().map_err(|e| io(path)(e.into_error()))?;
    f.sync_all().map_err(io(path))
}

/// One named column of a table: its header and its value in row `i`.
pub struct Column<'a> {
    /// Header.
    pub name: String,
    /// Value in row `i`.
    pub value: Box<dyn Fn(usize) -> f64 + 'a>,
}

impl<'a> Column<'a> {
    /// A column named `name` with values `value(i)`.
    pub fn new(name: impl Into<String>, value: impl Fn(usize) -> f64 + 'a) -> Column<'a> {
        Column {
            name: name.into(),
            value: Box::new(value),
        }
    }
}

/// Write a CSV table of `rows` rows row by row (no text of the whole table is
/// held): the header of the column names, then one line per row. The first
/// column is written with 9 decimals (time), the others as `{:.15e}`.
pub fn write_csv(w: &mut impl Write, columns: &[Column], rows: usize) -> std::io::Result<()> {
    let header: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
    writeln!(w, "{}", header.join(","))?;
    for i in 0..rows {
        for (j, c) in columns.iter().enumerate() {
            let v = (c.value)(i);
            match j {
                0 => write!(w, "{v:.9}")?,
                _ => write!(w, ",{v:.15e}")?,
            }
        }
        writeln!(w)?;
    }
    Ok(())
}

/// Write the file `path` atomically: `fill` writes into a fresh file beside it,
/// which is synced and renamed over `path` only when `fill` succeeded. A symlink
/// at `path` is replaced, never followed.
pub fn write_file_atomic(
    path: &Path,
    fill: &mut dyn FnMut(&mut BufWriter<File>) -> Result<()>,
) -> Result<()> {
    let tmp = sibling(path, "tmp");
    let f = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(io(&tmp))?;
    let mut w = BufWriter::new(f);
    let done = fill(&mut w)
        .and_then(|()| finish(w, &tmp))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(io(path)));
    if done.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    done
}

/// The columns of `trajectory.csv`: t, q, q̇, energies and the constraint
/// residual; for controlled runs z and z_d per output, the input powers P and the
/// total power, pressure, flow and hydraulic power per hydraulic actuator (and
/// the saturation clamp ratio, 1 = not clamped, when the limits are enforced), and
/// v, v_d when the self-motion is tracked. Extensible: a new
/// quantity is one more named [`Column`].
pub fn trajectory_columns<'a>(scn: &'a Scenario, run: &'a Run) -> Vec<Column<'a>> {
    let tr = &run.trajectory;
    let names = scn.model.coordinate_names();
    let mut cols = vec![Column::new("t", |i| tr.t[i])];
    for (j, n) in names.iter().enumerate() {
        cols.push(Column::new(n.clone(), move |i| tr.q[i][j]));
    }
    for (j, n) in names.iter().enumerate() {
        cols.push(Column::new(format!("{n}_dot"), move |i| tr.qdot[i][j]));
    }
    cols.push(Column::new("kinetic_energy", |i| tr.kinetic[i]));
    cols.push(Column::new("potential_energy", |i| tr.potential[i]));
    cols.push(Column::new("constraint_residual", |i| tr.residual[i]));
    let Some(c) = &run.control else {
        return cols;
    };
    for (j, o) in scn.model.outputs.iter().enumerate() {
        cols.push(Column::new(format!("z_{}", o.name), move |i| c.z[i][j]));
        cols.push(Column::new(format!("z_{}_d", o.name), move |i| c.z_d[i][j]));
    }
    for (j, n) in names.iter().enumerate() {
        cols.push(Column::new(format!("P_{n}"), move |i| c.p[i][j]));
    }
    cols.push(Column::new("power", |i| c.power[i]));
    for h in &scn.model.hydraulics {
        let (j, n) = (h.coord.0, &names[h.coord.0]);
        cols.push(Column::new(format!("{n}_pressure"), move |i| {
            h.pressure(c.p[i][j]).0
        }));
        cols.push(Column::new(format!("{n}_flow"), move |i| {
            h.flow(tr.qdot[i][j])
        }));
        cols.push(Column::new(format!("{n}_hydraulic_power"), move |i| {
            crate::hydraulics::hydraulic_power(c.p[i][j], tr.qdot[i][j])
        }));
        if c.clamp.first().is_some_and(|r| !r.is_empty()) {
            cols.push(Column::new(format!("{n}_saturation"), move |i| {
                c.clamp[i][j]
            }));
        }
    }
    if c.tracks_self_motion {
        for j in 0..scn.model.nv() {
            cols.push(Column::new(format!("v{}", j + 1), move |i| c.v0[i][j]));
            cols.push(Column::new(format!("v{}_d", j + 1), move |i| c.v_d[i][j]));
        }
    }
    cols
}

/// The summary of a run (`summary.json`), with its quality flags.
pub fn summary(scn: &Scenario, run: &Run) -> serde_json::Value {
    let tr = &run.trajectory;
    let conservative = scn.forces.is_conservative() && scn.controller.is_none();
    let flags = run_flags(scn, run);
    serde_json::json!({
        "scenario": scn.name,
        "model": std::fs::canonicalize(&scn.model_path).unwrap_or_else(|_| scn.model_path.clone()).display().to_string(),
        "formulation": scn.options.formulation,
        "integrator": scn.options.integrator,
        "duration": scn.options.duration,
        "record_dt": scn.options.record_dt,
        "steps": tr.stats.steps,
        "rejected_steps": tr.stats.rejected,
        "rhs_evaluations": tr.stats.rhs_evals,
        "chart_transitions": tr.chart_transitions,
        "max_constraint_residual": tr.residual.iter().copied().fold(0.0, f64::max),
        "energy_drift": if conservative { serde_json::json!(tr.energy_drift()) } else { serde_json::Value::Null },
        "energy_drift_note": if conservative { "relative change of T + V (conservative forces only)" } else { "not meaningful: dissipative or non-conservative forces act" },
        "final_kinetic_energy": tr.kinetic.last(),
        "convergence": run.convergence.map(|(spec, d)| serde_json::json!({"refined_integrator": spec, "max_q_difference": d.is_finite().then_some(d), "compared": d.is_finite()})),
        "time_saturated": run.control.as_ref().map(|c| crate::hydraulics::record::time_saturated(&scn.model, &tr.t, &c.clamp)),
        "flags": flags,
        "meaningless": flags.iter().any(|f| f.meaningless),
        "wall_time_s": tr.wall_time,
        "overrides": crate::simulation::overrides::overrides_json(&scn.overrides),
    })
}

/// What a run directory holds besides `summary.json` (and `metrics.json` for
/// controlled runs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WriteOptions {
    /// Write `trajectory.csv` (`false` for `sweep --summary-only`).
    pub trajectory: bool,
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions { trajectory: true }
    }
}

/// Write the run's files (`trajectory.csv` row by row, `summary.json`, and
/// `metrics.json` for controlled runs) into the staging directory.
pub fn write_files(scn: &Scenario, run: &Run, stage: &StagedDir) -> Result<()> {
    write_files_with(scn, run, stage, WriteOptions::default())
}

/// [`write_files`] with options: `trajectory.csv` is skipped (never written)
/// unless `opts.trajectory`.
pub fn write_files_with(
    scn: &Scenario,
    run: &Run,
    stage: &StagedDir,
    opts: WriteOptions,
) -> Result<()> {
    if opts.trajectory {
        let p = stage.path().join(TRAJECTORY);
        let mut w = stage.create_file(TRAJECTORY)?;
        write_csv(
            &mut w,
            &trajectory_columns(scn, run),
            run.trajectory.t.len(),
        )
        .map_err(io(&p))?;
        finish(w, &p)?;
    }
    let text = serde_json::to_string_pretty(&summary(scn, run)).unwrap_or_default();
    stage.write_file(SUMMARY, text.as_bytes())?;
    if run.control.is_some() {
        let m = compute_metrics(scn, run)?;
        let text = serde_json::to_string_pretty(&m).unwrap_or_default();
        stage.write_file(METRICS, text.as_bytes())?;
    }
    Ok(())
}

/// Write the run directory `dir` atomically (see the module docs): the run's
/// files, then `extra` on the staging directory (e.g. plots), then the rename.
pub fn write_run(
    scn: &Scenario,
    run: &Run,
    dir: &Path,
    extra: &mut dyn FnMut(&Path) -> Result<()>,
) -> Result<PathBuf> {
    let stage = StagedDir::create(dir)?;
    write_files(scn, run, &stage)?;
    extra(stage.path())?;
    stage.commit()
}

/// Write the run directory `dir` atomically without plots (see [`write_run`]).
pub fn write_outputs(scn: &Scenario, run: &Run, dir: &Path) -> Result<()> {
    write_outputs_with(scn, run, dir, WriteOptions::default())
}

/// [`write_outputs`] with options (e.g. no `trajectory.csv`).
pub fn write_outputs_with(scn: &Scenario, run: &Run, dir: &Path, opts: WriteOptions) -> Result<()> {
    let stage = StagedDir::create(dir)?;
    write_files_with(scn, run, &stage, opts)?;
    stage.commit().map(|_| ())
}
