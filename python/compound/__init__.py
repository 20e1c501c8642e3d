"""Python bindings of compound: kinematics, dynamics and control of redundant
compound (closed-loop, cylinder-driven) manipulators.

    >>> import compound
    >>> m = compound.load_model("models/material_loader.yaml", parameters={"L3": 2.2})
    >>> m.nq, m.coordinates[:2]
    (7, ['q1', 'q2'])
    >>> run = compound.simulate("scenarios/loader_tracking_eos.yaml",
    ...                         overrides={"duration": 1.0, "controller.kp": 150})
    >>> run.q.shape[1] == m.nq
    True

Errors are :class:`CompoundError` exceptions whose message is the library's located
message (file, line and column, or the element, and what to do). Simulations and
sweeps release the GIL, so Python threads run them in parallel.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from typing import Any, Mapping

import numpy as np

from . import _compound
from ._compound import CompoundError

__all__ = [
    "CompoundError",
    "Model",
    "Run",
    "load_model",
    "simulate",
    "sweep",
    "sweep_variants",
    "run_variant",
    "read_sweep_csv",
]


class Model:
    """A compiled model. Build it with :func:`load_model`."""

    def __init__(self, native: Any):
        self._m = native

    nq = property(lambda self: self._m.nq, doc="Number of coordinates k.")
    ny = property(lambda self: self._m.ny, doc="Number of inputs n.")
    nz = property(lambda self: self._m.nz, doc="Number of outputs m.")
    nv = property(lambda self: self._m.nv, doc="Number of self-motion coordinates n - m.")
    nc = property(lambda self: self._m.nc, doc="Number of constraint equations.")
    path = property(lambda self: self._m.path, doc="The model file.")
    coordinates = property(lambda self: self._m.coordinates, doc="Coordinate names in q order.")
    inputs = property(lambda self: self._m.inputs, doc="Input coordinate names in y order.")
    outputs = property(lambda self: self._m.outputs, doc="Output names in z order.")
    q0 = property(lambda self: self._m.q0, doc="Assembled initial configuration q0.")

    def check(self) -> dict:
        """The report of ``compound check --json``, as a dict."""
        return json.loads(self._m.check_json())

    def constraints(self, q) -> np.ndarray:
        """Constraint values Phi(q)."""
        return self._m.constraints(_vec(q))

    def jacobians(self, q) -> dict[str, np.ndarray]:
        """Phi, r, s and the Jacobians Phi_q, r_q, s_q at q (keys phi, r, s, phi_q, r_q, s_q)."""
        return self._m.jacobians(_vec(q))

    def dynamics(self, q, qdot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, S, Q^A) at (q, qdot): M qddot - S - Q^A = applied generalized force."""
        return self._m.dynamics(_vec(q), _vec(qdot))

    def forward_kinematics(self, y, steps: int = 50) -> np.ndarray:
        """q = f(y), continued from q0 in ``steps`` steps (as ``compound fk``)."""
        return self._m.forward_kinematics(_vec(y), steps)

    def inverse_kinematics(self, z, v=None, steps: int = 50) -> np.ndarray:
        """q = g(z, v) on the chart at q0; v defaults to the chart's v-bar (as ``compound ik``)."""
        return self._m.inverse_kinematics(_vec(z), None if v is None else _vec(v), steps)

    def chart(self, q, wdot=None) -> dict[str, np.ndarray]:
        """The chart at q: U, V, B, and at w = (s(q), V^T q) the matrix H and E(w, wdot)."""
        return self._m.chart(_vec(q), None if wdot is None else _vec(wdot))

    def __repr__(self) -> str:
        return repr(self._m)


def _vec(x) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(x, dtype=np.float64).reshape(-1))


def load_model(path: str | os.PathLike, parameters: Mapping[str, float | str] | None = None) -> Model:
    """Load a model file (YAML or URDF). ``parameters`` overrides declared parameters
    (numbers, or expressions over the other parameters)."""
    return Model(_compound.load_model(os.fspath(path), dict(parameters or {})))


def _read_csv(path: str) -> tuple[list[str], np.ndarray]:
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


class Run:
    """The result of :func:`simulate`: ``t``, ``q``, ``qdot`` (rows are samples,
    columns in coordinate order), every trajectory.csv column by name
    (``run["kinetic_energy"]``, ``run.columns``), ``summary`` and ``metrics`` dicts."""

    def __init__(self, native: dict, columns: dict[str, np.ndarray], summary: dict, metrics: dict | None, out: str | None):
        self.t: np.ndarray = native["t"]
        self.q: np.ndarray = native["q"]
        self.qdot: np.ndarray = native["qdot"]
        self.coordinates: list[str] = native["coordinates"]
        self.columns: dict[str, np.ndarray] = columns
        self.summary: dict = summary
        self.metrics: dict | None = metrics
        self.dir: str | None = out

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def __repr__(self) -> str:
        return f"<compound.Run {self.summary.get('scenario')}: {len(self.t)} samples>"


def simulate(scenario: str | os.PathLike, overrides: Mapping[str, float | str] | None = None,
             out: str | os.PathLike | None = None, convergence_check: bool | None = None) -> Run:
    """Run a scenario file with overrides (keys as ``compound simulate --set``:
    ``duration``, ``controller.kp``, ``model.L3``, ...). With ``out`` the run
    directory is kept there, else it is written to a temporary directory and removed.
    Releases the GIL while it runs."""
    tmp = None
    if out is None:
        tmp = tempfile.mkdtemp(prefix="compound_run_")
        dir_ = tmp
    else:
        dir_ = os.fspath(out)
    try:
        native = _compound.simulate(os.fspath(scenario), dir_, dict(overrides or {}), convergence_check)
        header, data = _read_csv(os.path.join(dir_, "trajectory.csv"))
        columns = {h: data[:, i].copy() for i, h in enumerate(header)}
        with open(os.path.join(dir_, "summary.json")) as f:
            summary = json.load(f)
        metrics = None
        mp = os.path.join(dir_, "metrics.json")
        if os.path.exists(mp):
            with open(mp) as f:
                metrics = json.load(f)
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
    return Run(native, columns, summary, metrics, None if tmp else dir_)


def sweep_variants(grid: Mapping[str, list[float]] | None = None,
                   uniform: Mapping[str, tuple[float, float]] | None = None,
                   random: int = 1, seed: int = 0) -> list[dict[str, float]]:
    """The swept values of every variant, in table order, as ``compound sweep``."""
    return [dict(v) for v in _compound.sweep_variants(dict(grid or {}), dict(uniform or {}), random, seed)]


def run_variant(scenario: str | os.PathLike, index: int, values: Mapping[str, float], out: str | os.PathLike,
                overrides: Mapping[str, float | str] | None = None, summary_only: bool = True,
                convergence_check: bool = False) -> dict:
    """Run one variant exactly as ``compound sweep`` does (its directory is
    ``out/variant_NNNN``); returns a small dict: ``index``, ``values``, ``figures``,
    ``error`` (a message or None). Meant as one task of a distributed sweep."""
    figures, error = _compound.run_variant(os.fspath(scenario), index, list(values.items()), os.fspath(out),
                                           dict(overrides or {}), summary_only, convergence_check)
    return {"index": index, "values": dict(values), "figures": figures, "error": error}


def rows_to_csv(keys: list[str], rows: list[dict]) -> str:
    """The sweep.csv text of rows returned by :func:`run_variant` (same format as ``compound sweep``)."""
    rows = sorted(rows, key=lambda r: r["index"])
    return _compound.sweep_csv(list(keys), [(r["index"], [(k, r["values"][k]) for k in keys], r["figures"], r["error"]) for r in rows])


def read_sweep_csv(path: str | os.PathLike) -> dict[str, np.ndarray | list[str]]:
    """A sweep.csv as a dict of columns: numpy arrays for numbers (NaN where a failed
    variant has no value), lists of str for ``status`` and ``error``."""
    import csv

    with open(path, newline="") as f:
        r = list(csv.reader(f))
    header, body = r[0], r[1:]
    out: dict[str, Any] = {}
    for j, h in enumerate(header):
        cells = [row[j] for row in body]
        if h in ("status", "error"):
            out[h] = cells
        else:
            out[h] = np.array([float(c) if c != "" else np.nan for c in cells])
    if "variant" in out:
        out["variant"] = out["variant"].astype(int)
    return out


def sweep(scenario: str | os.PathLike, grid: Mapping[str, list[float]] | None = None,
          uniform: Mapping[str, tuple[float, float]] | None = None, random: int = 1, seed: int = 0,
          overrides: Mapping[str, float | str] | None = None, out: str | os.PathLike | None = None,
          jobs: int = 0, summary_only: bool = True, convergence_check: bool = False) -> dict:
    """Run a sweep as ``compound sweep`` (all variants in parallel on the local cores,
    GIL released) and return its table as a dict of numpy columns (see
    :func:`read_sweep_csv`). Without ``out`` the directory is temporary."""
    tmp = None
    if out is None:
        tmp = tempfile.mkdtemp(prefix="compound_sweep_")
        out = tmp
    try:
        path = _compound.sweep(os.fspath(scenario), os.fspath(out), dict(grid or {}), dict(uniform or {}),
                               random, seed, dict(overrides or {}), jobs, summary_only, convergence_check)
        return read_sweep_csv(path)
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
