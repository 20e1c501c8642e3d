import os
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def path(*p: str) -> str:
    return os.path.join(ROOT, *p)


@pytest.fixture(scope="session")
def cli():
    """Run the `compound` binary (COMPOUND_BIN, default target/release/compound) and return stdout."""
    exe = os.environ.get("COMPOUND_BIN") or os.path.join(
        os.environ.get("CARGO_TARGET_DIR", path("target")), "release", "compound")
    if not os.path.exists(exe):
        pytest.fail(f"{exe} not found: build it with `cargo build --release` or set COMPOUND_BIN")

    def run(*args: str) -> str:
        return subprocess.run([exe, *args], check=True, capture_output=True, text=True).stdout

    return run
