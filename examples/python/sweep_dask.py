"""A sweep on Dask distributed: one variant per task, results as small dicts,
gathered into the same table as `compound sweep`.

    python examples/python/sweep_dask.py                       # a LocalCluster here
    python examples/python/sweep_dask.py --scheduler tcp://HOST:8786 --out /mnt/cluster/sweep

On a cluster every worker needs the compound package installed and the scenario,
model and output paths visible at the same place (a shared file system): each task
writes its variant's run directory under --out, and returns only a small dict.
"""

from __future__ import annotations

import argparse
import os

import compound


def sweep_on_dask(client, scenario: str, grid: dict, out: str, uniform: dict | None = None,
                  random: int = 1, seed: int = 0, overrides: dict | None = None,
                  summary_only: bool = True) -> str:
    """Submit one task per variant to `client`, gather the rows, write and return
    out/sweep.csv (the same text `compound sweep` writes for these arguments)."""
    os.makedirs(out, exist_ok=True)
    variants = compound.sweep_variants(grid, uniform, random, seed)
    keys = list(grid) + list(uniform or {})
    futures = [
        client.submit(compound.run_variant, os.path.abspath(scenario), i, v, os.path.abspath(out),
                      overrides, summary_only, False, pure=False)
        for i, v in enumerate(variants)
    ]
    rows = client.gather(futures)
    text = compound.rows_to_csv(keys, rows)
    with open(os.path.join(out, "sweep.csv"), "w") as f:
        f.write(text)
    return text


def main(argv=None) -> None:
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenario", default=os.path.join(here, "..", "..", "scenarios", "loader_tracking_eos.yaml"))
    p.add_argument("--scheduler", help="address of a running dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--duration", type=float, default=1.0)
    p.add_argument("--out", default="out/sweep_dask")
    a = p.parse_args(argv)
    from dask.distributed import Client, LocalCluster

    grid = {"controller.kp": [80.0, 100.0, 150.0], "controller.kd": [15.0, 20.0]}
    overrides = {"duration": a.duration}
    if a.scheduler:
        client = Client(a.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        text = sweep_on_dask(client, a.scenario, grid, a.out, overrides=overrides)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    print(text, end="")


if __name__ == "__main__":
    main()
