"""The material loader tracking its bucket-pivot path under traditional (OSC) and
extended (EOS) operational space control: the same reference, two controllers;
tracking, kinetic energy and power plotted side by side, metrics compared.

    python examples/python/loader_tracking.py [--duration 8] [--out out/loader_tracking_py]
"""

from __future__ import annotations

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import compound  # noqa: E402


def main(argv=None) -> dict:
    here = os.path.dirname(os.path.abspath(__file__))
    scenarios = os.path.join(here, "..", "..", "scenarios")
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--duration", type=float, default=8.0)
    p.add_argument("--out", default="out/loader_tracking_py")
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    runs = {
        name: compound.simulate(os.path.join(scenarios, f"loader_tracking_{name}.yaml"),
                                overrides={"duration": a.duration}, convergence_check=False)
        for name in ("osc", "eos")
    }
    outputs = [c[2:] for c in runs["eos"].columns if c.startswith("z_") and not c.endswith("_d")]
    fig, ax = plt.subplots(len(outputs) + 2, 1, figsize=(8, 2.2 * (len(outputs) + 2)), sharex=True)
    for i, o in enumerate(outputs):
        for name, run in runs.items():
            ax[i].plot(run.t, run[f"z_{o}"], label=f"{name.upper()} z")
        ax[i].plot(runs["eos"].t, runs["eos"][f"z_{o}_d"], "k--", label="z_d")
        ax[i].set_ylabel(o)
    for name, run in runs.items():
        ax[-2].plot(run.t, run["kinetic_energy"], label=name.upper())
        ax[-1].plot(run.t, run["power"], label=name.upper())
    ax[-2].set_ylabel("T (J)")
    ax[-1].set_ylabel("power (W)")
    ax[-1].set_xlabel("t (s)")
    ax[0].legend(loc="best", fontsize=8)
    ax[-1].legend(loc="best", fontsize=8)
    fig.tight_layout()
    png = os.path.join(a.out, "osc_vs_eos.png")
    fig.savefig(png, dpi=100)
    keys = ["kinetic_energy_mean", "power_mean", "energy_input", "time_at_any_limit"]
    print(f"{'metric':<28}{'OSC':>14}{'EOS':>14}")
    for k in keys:
        print(f"{k:<28}{runs['osc'].metrics[k]:>14.6g}{runs['eos'].metrics[k]:>14.6g}")
    rms = {n: r.metrics["tracking_error_rms"]["position"] for n, r in runs.items()}
    print(f"{'tracking_error_rms.position':<28}{rms['osc']:>14.6g}{rms['eos']:>14.6g}")
    print(f"wrote {png}")
    return {"png": png, "runs": runs}


if __name__ == "__main__":
    main()
