#!/usr/bin/python3
"""Figures that mirror the paper's (Fig. 4-11) from a `wmr compare` directory.

    /usr/bin/python3 tools/plots.py COMPARE_DIR [--out results/figures]

For each scenario in COMPARE_DIR/<scenario>/<plant>/<controller>/timeseries.csv:
  <scenario>-trajectory.png  2D path with the reference, per controller and plant (Fig. 4b, 8b)
  <scenario>-states.png      x, y, theta against time (Fig. 5a, 9a)
  <scenario>-errors.png      tracking errors (Fig. 5b, 9b)
  <scenario>-inputs.png      wheel torques (Fig. 6a, 10a)
  <scenario>-observer.png    FTDO estimate against the injected and the acting disturbance (Fig. 6b, 10b)
  <scenario>-indices.png     RMSE and ISE bar charts per axis (Fig. 7, 11)
  <scenario>-plant-gap.png   analytic and MuJoCo tracking errors of every controller overlaid
The disturbance onset (first sample with a non-zero injected disturbance) is marked.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CONTROLLER_ORDER = ["ahftsmc", "hfsmac", "abhsmc", "hsmc"]
COLOURS = {"ahftsmc": "#d62728", "hfsmac": "#1f77b4", "abhsmc": "#2ca02c", "hsmc": "#9467bd"}
PLANT_STYLE = {"analytic": "-", "mujoco": "--"}
DPI = 90


def load(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head, data = rows[0], rows[1:]
    cols = {h: [float(r[i]) for r in data] for i, h in enumerate(head)}
    return cols


def onset(ts):
    for i, t in enumerate(ts["t"]):
        if ts["dx"][i] != 0 or ts["dy"][i] != 0 or ts["dtheta"][i] != 0:
            return t
    return None


def mark_onset(ax, t0):
    if t0 is not None:
        ax.axvline(t0, color="0.4", lw=0.8, ls=":")
        ax.text(t0, ax.get_ylim()[1], " disturbance", va="top", ha="left", fontsize=7, color="0.3")


def order(names):
    return sorted(names, key=lambda c: CONTROLLER_ORDER.index(c) if c in CONTROLLER_ORDER else 99)


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def scenario_figures(sc_dir, scenario, out):
    runs = {}  # (plant, controller) -> columns
    metrics = {}
    for plant in sorted(os.listdir(sc_dir)):
        pdir = os.path.join(sc_dir, plant)
        if not os.path.isdir(pdir):
            continue
        for c in os.listdir(pdir):
            ts = os.path.join(pdir, c, "timeseries.csv")
            if os.path.exists(ts):
                runs[(plant, c)] = load(ts)
                with open(os.path.join(pdir, c, "metrics.json")) as f:
                    metrics[(plant, c)] = json.load(f)
    if not runs:
        return []
    plants = sorted({p for p, _ in runs}, key=lambda p: list(PLANT_STYLE).index(p) if p in PLANT_STYLE else 9)
    controllers = order({c for _, c in runs})
    main_plant = "analytic" if "analytic" in plants else plants[0]
    any_run = runs[(main_plant, controllers[0])]
    t0 = onset(any_run)
    written = []

    # trajectory per plant
    fig, axes = plt.subplots(1, len(plants), figsize=(5.2 * len(plants), 4.4), squeeze=False)
    for ax, plant in zip(axes[0], plants):
        ref = runs[(plant, controllers[0])]
        ax.plot(ref["xd"], ref["yd"], color="k", lw=1.2, ls="--", label="reference")
        for c in controllers:
            if (plant, c) in runs:
                r = runs[(plant, c)]
                ax.plot(r["x"], r["y"], color=COLOURS.get(c), lw=1.2, label=c)
        ax.set_title(f"{scenario}: {plant} plant")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    written.append(save(fig, out, f"{scenario}-trajectory.png"))

    # states and errors, main plant
    for kind, keys, labels in (("states", ("x", "y", "theta"), ("x [m]", "y [m]", "theta [rad]")),
                               ("errors", ("ex", "ey", "etheta"), ("e_x [m]", "e_y [m]", "e_theta [rad]"))):
        fig, axes = plt.subplots(3, 1, figsize=(8, 6.4), sharex=True)
        for ax, key, label in zip(axes, keys, labels):
            if kind == "states":
                ref = runs[(main_plant, controllers[0])]
                ax.plot(ref["t"], ref[key + "d" if key != "theta" else "thetad"], color="k", ls="--", lw=1.1,
                        label="reference")
            for c in controllers:
                r = runs.get((main_plant, c))
                if r:
                    ax.plot(r["t"], r[key], color=COLOURS.get(c), lw=1.0, label=c)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            mark_onset(ax, t0)
        axes[0].legend(fontsize=8, ncol=5, loc="lower right")
        axes[0].set_title(f"{scenario}: {'position and heading' if kind == 'states' else 'tracking errors'} "
                          f"({main_plant} plant)")
        axes[-1].set_xlabel("t [s]")
        fig.tight_layout()
        written.append(save(fig, out, f"{scenario}-{kind}.png"))

    # inputs
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for ax, key, label in zip(axes, ("tau_r", "tau_l"), ("right wheel torque [N m]", "left wheel torque [N m]")):
        for c in controllers:
            r = runs.get((main_plant, c))
            if r:
                ax.plot(r["t"], r[key], color=COLOURS.get(c), lw=0.9, label=c)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        mark_onset(ax, t0)
    axes[0].legend(fontsize=8, ncol=4)
    axes[0].set_title(f"{scenario}: applied wheel torques ({main_plant} plant)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    written.append(save(fig, out, f"{scenario}-inputs.png"))

    # observer (the proposed controller's run: it uses the estimate)
    obs_c = "ahftsmc" if (main_plant, "ahftsmc") in runs else controllers[0]
    r = runs[(main_plant, obs_c)]
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.4), sharex=True)
    for ax, axis, unit in zip(axes, ("x", "y", "theta"), ("m/s^2", "m/s^2", "rad/s^2")):
        ax.plot(r["t"], r["d" + axis], color="0.6", lw=1.6, label="injected d")
        if axis != "theta" and ("d" + axis + "_eff") in r:
            ax.plot(r["t"], r["d" + axis + "_eff"], color="k", lw=1.0, ls="--", label="acting d (after the wheels)")
        ax.plot(r["t"], r["dhat_" + axis], color=COLOURS.get(obs_c, "r"), lw=1.0, label="FTDO estimate")
        ax.set_ylabel(f"d_{axis} [{unit}]")
        ax.grid(alpha=0.3)
        mark_onset(ax, t0)
    axes[0].legend(fontsize=8, ncol=3, loc="upper left", framealpha=0.9)
    axes[0].set_title(f"{scenario}: FTDO estimate ({obs_c}, {main_plant} plant)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    written.append(save(fig, out, f"{scenario}-observer.png"))

    # indices
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    width = 0.8 / (len(controllers) * len(plants))
    for ax, key, label in zip(axes, ("rmse", "ise"), ("RMSE [m, m, rad]", "ISE [m^2 s, m^2 s, rad^2 s]")):
        k = 0
        for plant in plants:
            for c in controllers:
                m = metrics.get((plant, c))
                if not m:
                    continue
                vals = [m["axes"][a][key] for a in ("x", "y", "theta")]
                xs = [i - 0.4 + width * (k + 0.5) for i in range(3)]
                ax.bar(xs, vals, width, color=COLOURS.get(c), alpha=1.0 if plant == "analytic" else 0.5,
                       hatch=None if plant == "analytic" else "//", edgecolor="white",
                       label=f"{c} ({plant})")
                k += 1
        ax.set_xticks(range(3))
        ax.set_xticklabels(["x", "y", "theta"])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_title(f"{scenario}: RMSE")
    axes[1].set_title(f"{scenario}: ISE")
    axes[1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    written.append(save(fig, out, f"{scenario}-indices.png"))

    # plant gap: both plants' tracking errors overlaid (centimetre gaps vanish on a path plot)
    if "analytic" in plants and "mujoco" in plants:
        fig, axes = plt.subplots(3, 1, figsize=(8, 6.4), sharex=True)
        for ax, key, label in zip(axes, ("ex", "ey", "etheta"), ("e_x [m]", "e_y [m]", "e_theta [rad]")):
            for c in controllers:
                for plant in ("analytic", "mujoco"):
                    r = runs.get((plant, c))
                    if r:
                        ax.plot(r["t"], r[key], color=COLOURS.get(c), ls=PLANT_STYLE[plant], lw=1.0,
                                label=f"{c} {plant}")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            mark_onset(ax, t0)
        axes[0].legend(fontsize=7, ncol=4, loc="lower right")
        axes[0].set_title(f"{scenario}: tracking errors, analytic (solid) against MuJoCo (dashed)")
        axes[-1].set_xlabel("t [s]")
        fig.tight_layout()
        written.append(save(fig, out, f"{scenario}-plant-gap.png"))
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("compare_dir")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                                  "results", "figures"))
    a = ap.parse_args()
    if not os.path.isdir(a.compare_dir):
        sys.exit(f"plots: {a.compare_dir} is not a directory (run `wmr compare ... --out DIR` first)")
    os.makedirs(a.out, exist_ok=True)
    written = []
    for scenario in sorted(os.listdir(a.compare_dir)):
        d = os.path.join(a.compare_dir, scenario)
        if os.path.isdir(d) and not scenario.startswith("."):
            written += scenario_figures(d, scenario, a.out)
    if not written:
        sys.exit(f"plots: no runs found under {a.compare_dir}")
    print(f"plots: wrote {len(written)} figures to {a.out}")


if __name__ == "__main__":
    main()
