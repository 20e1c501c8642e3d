#!/usr/bin/env bash
# Python bindings: a fresh virtual environment with maturin, pytest, numpy,
# matplotlib and dask[distributed]; build the `compound` module (release) and run
# python/tests. Called from .ci/run after the Rust tests (so target/release/compound,
# which the tests compare against, is built). The module builds into the root
# target/ directory (CARGO_TARGET_DIR), reusing the release dependencies.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
VENV="${COMPOUND_VENV:-$ROOT/target/py-venv}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
export MPLBACKEND=Agg

echo "== python venv ($VENV)"
python3 --version
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --upgrade pip
"$VENV/bin/python" -m pip install --quiet "maturin>=1.5,<2" pytest numpy matplotlib "dask[distributed]"

echo "== build the compound binary (the tests compare against it)"
cargo build --release --bin compound

echo "== build the python module"
# `maturin develop` installs into the active virtual environment.
(source "$VENV/bin/activate" && cd python && maturin develop --release --quiet)

echo "== pytest"
cd python
"$VENV/bin/python" -m pytest -q -rA tests
