//! The native part of the `compound` Python package (`compound._compound`): thin
//! wrappers over the library. Arrays cross as numpy arrays (row-major); errors become
//! `compound.CompoundError` carrying the library's located message; long runs
//! (simulations, sweeps) release the GIL.

use compound::compile::overrides::{load_model_with, Override};
use compound::kinematics::chart::{Chart, ChartEvaluator};
use compound::simulation::sweep as sw;
use compound::simulation::sweep::{Axis, SweepSpec};
use compound::{Data, Model};
use nalgebra::DMatrix;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

create_exception!(
    _compound,
    CompoundError,
    PyValueError,
    "An error of the compound library: the message names the file, line and column (or the element) and what to do."
);

fn err(e: compound::Error) -> PyErr {
    CompoundError::new_err(e.to_string())
}

fn value_error(msg: String) -> PyErr {
    CompoundError::new_err(msg)
}

/// `{key: value}` from Python (numbers or expression strings) into overrides.
fn overrides_of(d: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<Override>> {
    let mut out = Vec::new();
    if let Some(d) = d {
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let value = if let Ok(x) = v.extract::<f64>() {
                format!("{x:?}")
            } else {
                v.extract::<String>()?
            };
            out.push(Override { key, value });
        }
    }
    Ok(out)
}

fn vec1<'py>(py: Python<'py>, v: impl IntoIterator<Item = f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v.into_iter().collect())
}

fn mat<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (r, c) = m.shape();
    let mut v = Vec::with_capacity(r * c);
    for i in 0..r {
        for j in 0..c {
            v.push(m[(i, j)]);
        }
    }
    PyArray1::from_vec(py, v).reshape([r, c])
}

fn rows<'py>(py: Python<'py>, rows: &[Vec<f64>], ncol: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let v: Vec<f64> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, v).reshape([rows.len(), ncol])
}

/// A compiled model (`compound.load_model`).
#[pyclass(module = "compound._compound", frozen)]
struct PyModel {
    model: Model,
    path: String,
    q0: Vec<f64>,
}

impl PyModel {
    fn vector(&self, x: PyReadonlyArray1<'_, f64>, len: usize, what: &str) -> PyResult<Vec<f64>> {
        let s = x.as_slice()?;
        if s.len() != len {
            return Err(value_error(format!(
                "{what} has {} entries, the model '{}' needs {len}",
                s.len(),
                self.path
            )));
        }
        if let Some(i) = s.iter().position(|v| !v.is_finite()) {
            return Err(value_error(format!("{what}[{i}] is not finite")));
        }
        Ok(s.to_vec())
    }
}

#[pymethods]
impl PyModel {
    /// Number of coordinates k.
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }
    /// Number of inputs n.
    #[getter]
    fn ny(&self) -> usize {
        self.model.ny()
    }
    /// Number of outputs m.
    #[getter]
    fn nz(&self) -> usize {
        self.model.nz()
    }
    /// Number of self-motion coordinates n − m.
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }
    /// Number of constraint equations.
    #[getter]
    fn nc(&self) -> usize {
        self.model.nc()
    }
    /// The model file.
    #[getter]
    fn path(&self) -> String {
        self.path.clone()
    }
    /// Coordinate names, in q order.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.model.coordinate_names()
    }
    /// Input coordinate names, in y order.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        let names = self.model.coordinate_names();
        self.model.inputs.iter().map(|c| names[c.0].clone()).collect()
    }
    /// Output names, in z order.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.model.outputs.iter().map(|o| o.name.clone()).collect()
    }
    /// The assembled initial configuration q0.
    #[getter]
    fn q0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec1(py, self.q0.iter().copied())
    }
    /// The `compound check --json` report as a JSON string.
    fn check_json(&self) -> String {
        let changed = self.q0 != self.model.q_guess;
        let r = compound::analysis::check::check_report(&self.model, &self.q0, changed);
        serde_json::to_string(&r).unwrap_or_default()
    }
    /// Φ(q).
    fn constraints<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.vector(q, self.model.nq(), "q")?;
        let mut d = Data::new(&self.model);
        d.update_values(&self.model, &q);
        Ok(vec1(py, d.phi.iter().copied()))
    }
    /// Φ, r, s and their Jacobians Φ_q, r_q, s_q at q.
    fn jacobians<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let q = self.vector(q, self.model.nq(), "q")?;
        let mut d = Data::new(&self.model);
        d.update_jacobians(&self.model, &q);
        let out = PyDict::new(py);
        out.set_item("phi", vec1(py, d.phi.iter().copied()))?;
        out.set_item("r", vec1(py, d.r.iter().copied()))?;
        out.set_item("s", vec1(py, d.s.iter().copied()))?;
        out.set_item("phi_q", mat(py, &d.phi_q)?)?;
        out.set_item("r_q", mat(py, &d.r_q)?)?;
        out.set_item("s_q", mat(py, &d.s_q)?)?;
        Ok(out)
    }
    /// (M(q), S(q, q̇), Q^A(q)) with M q̈ − S − Q^A = applied force.
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, f64>,
        qdot: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let q = self.vector(q, self.model.nq(), "q")?;
        let qdot = self.vector(qdot, self.model.nq(), "qdot")?;
        let mut d = Data::new(&self.model);
        let mut dynamics = compound::dynamics::Dynamics::new(&self.model);
        dynamics.update(&self.model, &mut d, &q, &qdot);
        Ok((
            mat(py, &dynamics.m)?,
            vec1(py, dynamics.velocity_product.iter().copied()),
            vec1(py, dynamics.qa.iter().copied()),
        ))
    }
    /// q = f(y), continued from q0 in `steps` steps (as `compound fk`).
    #[pyo3(signature = (y, steps = 50))]
    fn forward_kinematics<'py>(
        &self,
        py: Python<'py>,
        y: PyReadonlyArray1<'_, f64>,
        steps: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let y = self.vector(y, self.model.ny(), "y")?;
        let m = &self.model;
        let y0: Vec<f64> = m.inputs.iter().map(|c| self.q0[c.0]).collect();
        let steps = steps.max(1);
        let ys: Vec<Vec<f64>> = (1..=steps)
            .map(|s| {
                y0.iter()
                    .zip(&y)
                    .map(|(a, b)| a + (b - a) * s as f64 / steps as f64)
                    .collect()
            })
            .collect();
        let path = py
            .detach(|| {
                compound::kinematics::singularity::forward_path(m, &self.q0, &ys, &Default::default())
            })
            .map_err(err)?;
        Ok(vec1(py, path.last().cloned().unwrap_or_else(|| self.q0.clone())))
    }
    /// q = g(z, v) on the chart at q0 (v defaults to v̄), as `compound ik`.
    #[pyo3(signature = (z, v = None, steps = 50))]
    fn inverse_kinematics<'py>(
        &self,
        py: Python<'py>,
        z: PyReadonlyArray1<'_, f64>,
        v: Option<PyReadonlyArray1<'_, f64>>,
        steps: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let z = self.vector(z, self.model.nz(), "z")?;
        let m = &self.model;
        let chart = Chart::new(m, &self.q0).map_err(err)?;
        let v = match v {
            Some(v) => self.vector(v, m.nv(), "v")?,
            None => chart.v_bar.iter().copied().collect(),
        };
        let mut eval = ChartEvaluator::new(m, &chart);
        py.detach(|| compound::kinematics::selfmotion::continue_to(m, &chart, &mut eval, &z, &v, steps))
            .map_err(err)?;
        Ok(vec1(py, eval.q.iter().copied()))
    }
    /// The chart at q (Φ(q) = 0): U, V, B, and at w = (s(q), Vᵀq) H and E(w, ẇ).
    #[pyo3(signature = (q, wdot = None))]
    fn chart<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, f64>,
        wdot: Option<PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let m = &self.model;
        let q = self.vector(q, m.nq(), "q")?;
        let wdot = match wdot {
            Some(w) => self.vector(w, m.ny(), "wdot")?,
            None => vec![0.0; m.ny()],
        };
        let chart = Chart::new(m, &q).map_err(err)?;
        let mut eval = ChartEvaluator::new(m, &chart);
        let z: Vec<f64> = chart.z_bar.iter().copied().collect();
        let v: Vec<f64> = chart.v_bar.iter().copied().collect();
        eval.solve(m, &chart, &z, &v).map_err(err)?;
        eval.compute_h(m, &chart).map_err(err)?;
        eval.compute_e(m, &wdot);
        let out = PyDict::new(py);
        out.set_item("U", mat(py, &chart.u_mat)?)?;
        out.set_item("V", mat(py, &chart.v_mat)?)?;
        out.set_item("B", mat(py, &chart.b_bar)?)?;
        out.set_item("H", mat(py, &eval.h)?)?;
        out.set_item("E", vec1(py, eval.e.iter().copied()))?;
        out.set_item("qdot", vec1(py, eval.qdot.iter().copied()))?;
        out.set_item("z", vec1(py, z))?;
        out.set_item("v", vec1(py, v))?;
        out.set_item("singular_values", chart.singular_values.clone())?;
        Ok(out)
    }
    fn __repr__(&self) -> String {
        format!(
            "<compound.Model '{}': k={} n={} m={}>",
            self.path,
            self.model.nq(),
            self.model.ny(),
            self.model.nz()
        )
    }
}

/// Load a model file (YAML or URDF), with optional parameter overrides.
#[pyfunction]
#[pyo3(signature = (path, parameters = None))]
fn load_model(py: Python<'_>, path: PathBuf, parameters: Option<&Bound<'_, PyDict>>) -> PyResult<PyModel> {
    let ov = overrides_of(parameters)?;
    let (model, q0) = py
        .detach(|| -> compound::Result<_> {
            let m = load_model_with(&path, &ov)?;
            let (q0, _) = compound::analysis::check::initial_configuration(&m)?;
            Ok((m, q0))
        })
        .map_err(err)?;
    Ok(PyModel {
        model,
        path: path.display().to_string(),
        q0,
    })
}

/// Run a scenario with overrides, write its run directory `out`; returns a dict
/// with t, q, qdot, the run directory and the coordinate names.
#[pyfunction]
#[pyo3(signature = (scenario, out, overrides = None, convergence_check = None))]
fn simulate<'py>(
    py: Python<'py>,
    scenario: PathBuf,
    out: PathBuf,
    overrides: Option<&Bound<'_, PyDict>>,
    convergence_check: Option<bool>,
) -> PyResult<Bound<'py, PyDict>> {
    let ov = overrides_of(overrides)?;
    let (names, run) = py
        .detach(|| -> compound::Result<_> {
            let mut scn = compound::simulation::overrides::load_scenario_with(&scenario, &ov)?;
            if let Some(c) = convergence_check {
                scn.convergence_check = c;
            }
            let run = scn.run(&mut |_| {})?;
            compound::simulation::scenario::write_outputs(&scn, &run, &out)?;
            Ok((scn.model.coordinate_names(), run))
        })
        .map_err(err)?;
    let tr = &run.trajectory;
    let k = names.len();
    let d = PyDict::new(py);
    d.set_item("t", vec1(py, tr.t.iter().copied()))?;
    d.set_item("q", rows(py, &tr.q, k)?)?;
    d.set_item("qdot", rows(py, &tr.qdot, k)?)?;
    d.set_item("coordinates", names)?;
    d.set_item("dir", out.display().to_string())?;
    Ok(d)
}

fn axes_of(
    grid: Option<&Bound<'_, PyDict>>,
    uniform: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<Axis>> {
    let mut axes = Vec::new();
    if let Some(g) = grid {
        for (k, v) in g.iter() {
            let key: String = k.extract()?;
            let values: Vec<f64> = v.extract()?;
            if values.is_empty() || values.iter().any(|x| !x.is_finite()) {
                return Err(value_error(format!("grid '{key}': give a non-empty list of finite numbers")));
            }
            axes.push(Axis::Grid { key, values });
        }
    }
    if let Some(u) = uniform {
        for (k, v) in u.iter() {
            let key: String = k.extract()?;
            let (lo, hi): (f64, f64) = v.extract()?;
            if !(lo < hi) {
                return Err(value_error(format!("uniform '{key}': give (lo, hi) with lo < hi")));
            }
            axes.push(Axis::Uniform { key, lo, hi });
        }
    }
    Ok(axes)
}

/// The swept values of every variant: a list of {key: value} dicts (as `compound sweep`).
#[pyfunction]
#[pyo3(signature = (grid = None, uniform = None, random = 1, seed = 0))]
fn sweep_variants(
    grid: Option<&Bound<'_, PyDict>>,
    uniform: Option<&Bound<'_, PyDict>>,
    random: usize,
    seed: u64,
) -> PyResult<Vec<Vec<(String, f64)>>> {
    Ok(sw::variants(&axes_of(grid, uniform)?, random, seed))
}

fn spec_of(
    scenario: PathBuf,
    axes: Vec<Axis>,
    random: usize,
    seed: u64,
    overrides: Option<&Bound<'_, PyDict>>,
    out: PathBuf,
    jobs: usize,
    summary_only: bool,
    convergence_check: bool,
) -> PyResult<SweepSpec> {
    Ok(SweepSpec {
        scenario,
        axes,
        random,
        seed,
        fixed: overrides_of(overrides)?,
        out,
        summary_only,
        convergence_check,
        jobs,
    })
}

/// Run one variant as `compound sweep` does (directory `out/variant_NNNN`); returns
/// (figures dict, error message or None).
#[pyfunction]
#[pyo3(signature = (scenario, index, values, out, overrides = None, summary_only = true, convergence_check = false))]
fn run_variant(
    py: Python<'_>,
    scenario: PathBuf,
    index: usize,
    values: Vec<(String, f64)>,
    out: PathBuf,
    overrides: Option<&Bound<'_, PyDict>>,
    summary_only: bool,
    convergence_check: bool,
) -> PyResult<(std::collections::BTreeMap<String, f64>, Option<String>)> {
    let spec = spec_of(scenario, vec![], 1, 0, overrides, out, 1, summary_only, convergence_check)?;
    let r = py.detach(|| sw::run_variant(&spec, index, &values));
    Ok((r.figures, r.error))
}

/// Run a sweep as `compound sweep` (rayon over variants, GIL released); writes
/// `out/sweep.csv` and returns its path.
#[pyfunction]
#[pyo3(signature = (scenario, out, grid = None, uniform = None, random = 1, seed = 0, overrides = None, jobs = 0, summary_only = true, convergence_check = false))]
fn sweep(
    py: Python<'_>,
    scenario: PathBuf,
    out: PathBuf,
    grid: Option<&Bound<'_, PyDict>>,
    uniform: Option<&Bound<'_, PyDict>>,
    random: usize,
    seed: u64,
    overrides: Option<&Bound<'_, PyDict>>,
    jobs: usize,
    summary_only: bool,
    convergence_check: bool,
) -> PyResult<String> {
    let axes = axes_of(grid, uniform)?;
    let spec = spec_of(scenario, axes, random, seed, overrides, out, jobs, summary_only, convergence_check)?;
    py.detach(|| sw::run_sweep(&spec, &|_, _| {})).map_err(err)?;
    Ok(spec.out.join("sweep.csv").display().to_string())
}

/// Write the sweep table of rows gathered elsewhere (e.g. by Dask): same format as
/// `compound sweep`.
#[pyfunction]
fn sweep_csv(
    keys: Vec<String>,
    rows: Vec<(usize, Vec<(String, f64)>, std::collections::BTreeMap<String, f64>, Option<String>)>,
) -> String {
    let axes: Vec<Axis> = keys
        .into_iter()
        .map(|key| Axis::Grid { key, values: vec![] })
        .collect();
    let rows: Vec<sw::VariantResult> = rows
        .into_iter()
        .map(|(index, values, figures, error)| sw::VariantResult {
            index,
            dir: PathBuf::new(),
            values,
            figures,
            error,
        })
        .collect();
    sw::sweep_csv(&axes, &rows)
}

/// The native module.
#[pymodule]
fn _compound(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CompoundError", m.py().get_type::<CompoundError>())?;
    m.add_class::<PyModel>()?;
    m.add_function(wrap_pyfunction!(load_model, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_variants, m)?)?;
    m.add_function(wrap_pyfunction!(run_variant, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_csv, m)?)?;
    Ok(())
}
