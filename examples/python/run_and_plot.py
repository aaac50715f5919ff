#!/usr/bin/env python3
"""Load a scenario, run it on both plants, plot path, errors and inputs with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/run_and_plot.py [CONFIG] [--controller NAME] [--out PNG]
"""
import argparse
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
try:
    import wmr
except ImportError:  # run from a checkout: the module tools/setup.sh built
    sys.path.insert(0, str(ROOT / "build" / "python"))
    import wmr

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot(results, path):
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    first = results[0].columns
    ax[0, 0].plot(first["xd"], first["yd"], "k--", lw=1, label="reference")
    for r in results:
        c = r.columns  # numpy views of the run's rows, one per timeseries.csv column
        ax[0, 0].plot(c["x"], c["y"], label=r.plant)
        for name, style in (("ex", "-"), ("ey", "--"), ("etheta", ":")):
            ax[0, 1].plot(c["t"], c[name], style, label=f"{name} ({r.plant})")
        ax[1, 0].plot(c["t"], c["u1"], label=f"u1 ({r.plant})")
        ax[1, 1].plot(c["t"], c["u2"], label=f"u2 ({r.plant})")
    ax[0, 0].set(xlabel="x [m]", ylabel="y [m]", title="path", aspect="equal")
    ax[0, 1].set(xlabel="t [s]", ylabel="error [m], [rad]", title="tracking errors")
    ax[1, 0].set(xlabel="t [s]", ylabel="u1 [N m]", title="drive input")
    ax[1, 1].set(xlabel="t [s]", ylabel="u2 [N m]", title="steer input")
    for a in ax.flat:
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle(f"{results[0].scenario.name}: {results[0].controller}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", nargs="?", default=ROOT / "configs/paper/sine.yaml")
    ap.add_argument("--controller", help="a listed controller (default: the scenario's)")
    ap.add_argument("--set", action="append", default=[], help="override a key, as wmr run --set")
    ap.add_argument("--out", default="run_and_plot.png", help="the figure (PNG)")
    a = ap.parse_args()
    scenario = wmr.load_scenario(a.config, sets=a.set)
    results = [wmr.run(scenario, plant=p, controller=a.controller) for p in ("analytic", "mujoco")]
    for r in results:
        m = r.metrics["axes"]
        print(f"{r.scenario.name} {r.controller} on {r.plant}: RMSE x {m['x']['rmse']:.4g} m, y {m['y']['rmse']:.4g} m, "
              f"theta {m['theta']['rmse']:.4g} rad" + ("" if r.complete else f"; stopped: {r.failure}"))
    plot(results, a.out)
    print("figure ->", a.out)


if __name__ == "__main__":
    main()
