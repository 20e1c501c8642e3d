"""Type hints of the compound Python package (see compound/__init__.py for the docs)."""

import os
from typing import Any, Mapping

import numpy as np
import numpy.typing as npt

_Path = str | os.PathLike[str]
_Vec = npt.ArrayLike
_Overrides = Mapping[str, float | str] | None

class CompoundError(ValueError):
    """A library error; the message is located (file:line:column or element) and says what to do."""

class Model:
    @property
    def nq(self) -> int: ...
    @property
    def ny(self) -> int: ...
    @property
    def nz(self) -> int: ...
    @property
    def nv(self) -> int: ...
    @property
    def nc(self) -> int: ...
    @property
    def path(self) -> str: ...
    @property
    def coordinates(self) -> list[str]: ...
    @property
    def inputs(self) -> list[str]: ...
    @property
    def outputs(self) -> list[str]: ...
    @property
    def q0(self) -> npt.NDArray[np.float64]: ...
    def check(self) -> dict[str, Any]: ...
    def constraints(self, q: _Vec) -> npt.NDArray[np.float64]: ...
    def jacobians(self, q: _Vec) -> dict[str, npt.NDArray[np.float64]]: ...
    def dynamics(
        self, q: _Vec, qdot: _Vec
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def forward_kinematics(self, y: _Vec, steps: int = 50) -> npt.NDArray[np.float64]: ...
    def inverse_kinematics(self, z: _Vec, v: _Vec | None = None, steps: int = 50) -> npt.NDArray[np.float64]: ...
    def chart(self, q: _Vec, wdot: _Vec | None = None) -> dict[str, npt.NDArray[np.float64]]: ...

class Run:
    t: npt.NDArray[np.float64]
    q: npt.NDArray[np.float64]
    qdot: npt.NDArray[np.float64]
    coordinates: list[str]
    columns: dict[str, npt.NDArray[np.float64]]
    summary: dict[str, Any]
    metrics: dict[str, Any] | None
    dir: str | None
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]: ...

def load_model(path: _Path, parameters: _Overrides = None) -> Model: ...
def simulate(
    scenario: _Path, overrides: _Overrides = None, out: _Path | None = None, convergence_check: bool | None = None
) -> Run: ...
def sweep_variants(
    grid: Mapping[str, list[float]] | None = None,
    uniform: Mapping[str, tuple[float, float]] | None = None,
    random: int = 1,
    seed: int = 0,
) -> list[dict[str, float]]: ...
def run_variant(
    scenario: _Path,
    index: int,
    values: Mapping[str, float],
    out: _Path,
    overrides: _Overrides = None,
    summary_only: bool = True,
    convergence_check: bool = False,
) -> dict[str, Any]: ...
def rows_to_csv(keys: list[str], rows: list[dict[str, Any]]) -> str: ...
def read_sweep_csv(path: _Path) -> dict[str, Any]: ...
def sweep(
    scenario: _Path,
    grid: Mapping[str, list[float]] | None = None,
    uniform: Mapping[str, tuple[float, float]] | None = None,
    random: int = 1,
    seed: int = 0,
    overrides: _Overrides = None,
    out: _Path | None = None,
    jobs: int = 0,
    summary_only: bool = True,
    convergence_check: bool = False,
) -> dict[str, Any]: ...
