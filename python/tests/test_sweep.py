"""compound.sweep against individual simulate runs, the CLI's table, and Dask."""

import os
import sys

import numpy as np

import compound
from conftest import path

TRACK = path("scenarios", "loader_tracking_eos.yaml")
GRID = {"controller.kp": [80.0, 150.0], "controller.kd": [15.0, 20.0]}
FIXED = {"duration": 0.2}


def test_sweep_rows_equal_individual_simulate_runs():
    t = compound.sweep(TRACK, grid=GRID, overrides=FIXED, jobs=2)
    assert list(t["variant"]) == [0, 1, 2, 3]
    assert t["status"] == ["ok"] * 4
    for i in range(4):
        ov = dict(FIXED, **{k: float(t[k][i]) for k in GRID})
        run = compound.simulate(TRACK, overrides=ov, convergence_check=False)
        rms = run.metrics["tracking_error_rms"]["position"]
        assert abs(t["metrics.tracking_error_rms.position"][i] - rms) <= 1e-12 * max(1, abs(rms))
        assert abs(t["metrics.energy_input"][i] - run.metrics["energy_input"]) <= 1e-12 * max(
            1, abs(run.metrics["energy_input"]))
        assert t["summary.steps"][i] == run.summary["steps"]


def test_sweep_equals_the_cli_table(cli, tmp_path):
    compound.sweep(TRACK, grid=GRID, overrides=FIXED, out=tmp_path / "py", jobs=2)
    cli("sweep", TRACK, "--grid", "controller.kp=80,150", "--grid", "controller.kd=15,20", "--set",
        "duration=0.2", "--summary-only", "--no-convergence-check", "--quiet", "--out", str(tmp_path / "cli"))
    assert (tmp_path / "py" / "sweep.csv").read_text() == (tmp_path / "cli" / "sweep.csv").read_text()


def test_failed_variant_keeps_its_message():
    t = compound.sweep(TRACK, grid={"record.dt": [0.008, 0.00031]}, overrides=FIXED, jobs=2)
    assert t["status"] == ["ok", "failed"]
    assert "not a multiple" in t["error"][1]
    assert np.isnan(t["metrics.energy_input"][1])


def test_dask_local_cluster_gives_the_same_table(tmp_path):
    sys.path.insert(0, path("examples", "python"))
    import sweep_dask
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        text = sweep_dask.sweep_on_dask(client, TRACK, GRID, str(tmp_path / "dask"), overrides=FIXED)
    compound.sweep(TRACK, grid=GRID, overrides=FIXED, out=tmp_path / "local", jobs=2)
    assert text == (tmp_path / "local" / "sweep.csv").read_text()
    assert os.path.isfile(tmp_path / "dask" / "variant_0003" / "summary.json")


def test_loader_tracking_example_writes_its_figure(tmp_path):
    sys.path.insert(0, path("examples", "python"))
    import loader_tracking

    r = loader_tracking.main(["--duration", "0.3", "--out", str(tmp_path)])
    assert os.path.getsize(r["png"]) > 10_000
    assert set(r["runs"]) == {"osc", "eos"}
