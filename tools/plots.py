#!/usr/bin/python3
"""Figures that mirror the paper's (Fig. 4-11) from a `wmr compare` directory.

    /usr/bin/python3 tools/plots.py COMPARE_DIR [--out results/figures] [--wmr build/wmr]

For each scenario in COMPARE_DIR/<scenario>/<plant>/<controller>/timeseries.csv:
  <scenario>-trajectory.png  2D path with the reference, per controller and plant (Fig. 4b, 8b)
  <scenario>-states.png      x, y, theta against time (Fig. 5a, 9a)
  <scenario>-errors.png      tracking errors (Fig. 5b, 9b)
  <scenario>-inputs.png      wheel torques (Fig. 6a, 10a)
  <scenario>-observer.png    FTDO estimate against the injected and the acting disturbance (Fig. 6b, 10b)
  <scenario>-indices.png     RMSE and ISE bar charts per axis (Fig. 7, 11)
  <scenario>-plant-gap.png   analytic and MuJoCo tracking errors of every controller overlaid
The disturbance onset (first sample with a non-zero injected disturbance) is marked. Controllers'
order and colours: `wmr list --json` (tools/wmr_list.py).
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_lib as L  # noqa: E402
import wmr_list  # noqa: E402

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


def order(names, display):
    """names in `wmr list` display order; names it does not know last."""
    return sorted(names, key=lambda c: (display.index(c) if c in display else len(display), c))


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def load_scenario(sc_dir):
    """{(plant, controller): columns}, {(plant, controller): metrics}, {(plant, controller): scenario}."""
    runs, metrics, scns = {}, {}, {}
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
                yp = os.path.join(pdir, c, "scenario.yaml")
                scns[(plant, c)] = L.load_yaml(yp) if os.path.exists(yp) else {}
    return runs, metrics, scns


def observer_controller(fx):
    """The first controller, in display order, whose run compensates the FTDO estimate
    (use_observer in its scenario.yaml): its estimate is the one that matters."""
    for c in fx["controllers"]:
        if (fx["main_plant"], c) in fx["runs"] and \
                L.get(fx["scns"][(fx["main_plant"], c)], f"controllers.{c}.use_observer", False) is True:
            return c
    return fx["controllers"][0]


def trajectory_figure(fx):
    """2D path per plant."""
    plants, runs, controllers = fx["plants"], fx["runs"], fx["controllers"]
    fig, axes = plt.subplots(1, len(plants), figsize=(5.2 * len(plants), 4.4), squeeze=False)
    for ax, plant in zip(axes[0], plants):
        ref = runs[(plant, controllers[0])]
        ax.plot(ref["xd"], ref["yd"], color="k", lw=1.2, ls="--", label="reference")
        for c in controllers:
            if (plant, c) in runs:
                r = runs[(plant, c)]
                ax.plot(r["x"], r["y"], color=fx["colours"].get(c), lw=1.2, label=c)
        ax.set_title(f"{fx['scenario']}: {plant} plant")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return save(fig, fx["out"], f"{fx['scenario']}-trajectory.png")


def time_figure(fx, kind, keys, labels):
    """States (with the reference) or tracking errors against time, main plant."""
    runs, main_plant, controllers = fx["runs"], fx["main_plant"], fx["controllers"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.4), sharex=True)
    for ax, key, label in zip(axes, keys, labels):
        if kind == "states":
            ref = runs[(main_plant, controllers[0])]
            ax.plot(ref["t"], ref[key + "d" if key != "theta" else "thetad"], color="k", ls="--", lw=1.1,
                    label="reference")
        for c in controllers:
            r = runs.get((main_plant, c))
            if r:
                ax.plot(r["t"], r[key], color=fx["colours"].get(c), lw=1.0, label=c)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        mark_onset(ax, fx["t0"])
    axes[0].legend(fontsize=8, ncol=5, loc="lower right")
    axes[0].set_title(f"{fx['scenario']}: {'position and heading' if kind == 'states' else 'tracking errors'} "
                      f"({main_plant} plant)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    return save(fig, fx["out"], f"{fx['scenario']}-{kind}.png")


def inputs_figure(fx):
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for ax, key, label in zip(axes, ("tau_r", "tau_l"), ("right wheel torque [N m]", "left wheel torque [N m]")):
        for c in fx["controllers"]:
            r = fx["runs"].get((fx["main_plant"], c))
            if r:
                ax.plot(r["t"], r[key], color=fx["colours"].get(c), lw=0.9, label=c)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        mark_onset(ax, fx["t0"])
    axes[0].legend(fontsize=8, ncol=4)
    axes[0].set_title(f"{fx['scenario']}: applied wheel torques ({fx['main_plant']} plant)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    return save(fig, fx["out"], f"{fx['scenario']}-inputs.png")


def observer_figure(fx):
    """The FTDO estimate against the injected and the acting disturbance."""
    obs_c = observer_controller(fx)
    r = fx["runs"][(fx["main_plant"], obs_c)]
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.4), sharex=True)
    for ax, axis, unit in zip(axes, ("x", "y", "theta"), ("m/s^2", "m/s^2", "rad/s^2")):
        ax.plot(r["t"], r["d" + axis], color="0.6", lw=1.6, label="injected d")
        if axis != "theta" and ("d" + axis + "_eff") in r:
            ax.plot(r["t"], r["d" + axis + "_eff"], color="k", lw=1.0, ls="--", label="acting d (after the wheels)")
        ax.plot(r["t"], r["dhat_" + axis], color=fx["colours"].get(obs_c, "r"), lw=1.0, label="FTDO estimate")
        ax.set_ylabel(f"d_{axis} [{unit}]")
        ax.grid(alpha=0.3)
        mark_onset(ax, fx["t0"])
    axes[0].legend(fontsize=8, ncol=3, loc="upper left", framealpha=0.9)
    axes[0].set_title(f"{fx['scenario']}: FTDO estimate ({obs_c}, {fx['main_plant']} plant)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    return save(fig, fx["out"], f"{fx['scenario']}-observer.png")


def index_bars(ax, fx, key, width):
    """One bar group per axis: every controller on every plant (MuJoCo hatched)."""
    k = 0
    for plant in fx["plants"]:
        for c in fx["controllers"]:
            m = fx["metrics"].get((plant, c))
            if not m:
                continue
            vals = [m["axes"][a][key] for a in ("x", "y", "theta")]
            xs = [i - 0.4 + width * (k + 0.5) for i in range(3)]
            ax.bar(xs, vals, width, color=fx["colours"].get(c), alpha=1.0 if plant == "analytic" else 0.5,
                   hatch=None if plant == "analytic" else "//", edgecolor="white",
                   label=f"{c} ({plant})")
            k += 1


def indices_figure(fx):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    width = 0.8 / (len(fx["controllers"]) * len(fx["plants"]))
    for ax, key, label in zip(axes, ("rmse", "ise"), ("RMSE [m, m, rad]", "ISE [m^2 s, m^2 s, rad^2 s]")):
        index_bars(ax, fx, key, width)
        ax.set_xticks(range(3))
        ax.set_xticklabels(["x", "y", "theta"])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_title(f"{fx['scenario']}: RMSE")
    axes[1].set_title(f"{fx['scenario']}: ISE")
    axes[1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return save(fig, fx["out"], f"{fx['scenario']}-indices.png")


def plant_gap_figure(fx):
    """Both plants' tracking errors overlaid (centimetre gaps vanish on a path plot)."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.4), sharex=True)
    for ax, key, label in zip(axes, ("ex", "ey", "etheta"), ("e_x [m]", "e_y [m]", "e_theta [rad]")):
        for c in fx["controllers"]:
            for plant in ("analytic", "mujoco"):
                r = fx["runs"].get((plant, c))
                if r:
                    ax.plot(r["t"], r[key], color=fx["colours"].get(c), ls=PLANT_STYLE[plant], lw=1.0,
                            label=f"{c} {plant}")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        mark_onset(ax, fx["t0"])
    axes[0].legend(fontsize=7, ncol=4, loc="lower right")
    axes[0].set_title(f"{fx['scenario']}: tracking errors, analytic (solid) against MuJoCo (dashed)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    return save(fig, fx["out"], f"{fx['scenario']}-plant-gap.png")


def scenario_figures(sc_dir, scenario, out, lst):
    """Every figure of one scenario; lst: `wmr list --json` (order and colours)."""
    runs, metrics, scns = load_scenario(sc_dir)
    if not runs:
        return []
    plants = sorted({p for p, _ in runs}, key=lambda p: list(PLANT_STYLE).index(p) if p in PLANT_STYLE else 9)
    controllers = order({c for _, c in runs}, wmr_list.names(lst))
    main_plant = "analytic" if "analytic" in plants else plants[0]
    fx = {"runs": runs, "metrics": metrics, "scns": scns, "plants": plants, "controllers": controllers,
          "main_plant": main_plant, "t0": onset(runs[(main_plant, controllers[0])]), "scenario": scenario,
          "out": out, "colours": wmr_list.colours(lst)}
    written = [trajectory_figure(fx),
               time_figure(fx, "states", ("x", "y", "theta"), ("x [m]", "y [m]", "theta [rad]")),
               time_figure(fx, "errors", ("ex", "ey", "etheta"), ("e_x [m]", "e_y [m]", "e_theta [rad]")),
               inputs_figure(fx), observer_figure(fx), indices_figure(fx)]
    if "analytic" in plants and "mujoco" in plants:
        written.append(plant_gap_figure(fx))
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("compare_dir")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                                  "results", "figures"))
    wmr_list.add_argument(ap)
    a = ap.parse_args()
    if not os.path.isdir(a.compare_dir):
        sys.exit(f"plots: {a.compare_dir} is not a directory (run `wmr compare ... --out DIR` first)")
    os.makedirs(a.out, exist_ok=True)
    lst = wmr_list.load(a.wmr)
    written = []
    for scenario in sorted(os.listdir(a.compare_dir)):
        d = os.path.join(a.compare_dir, scenario)
        if os.path.isdir(d) and not scenario.startswith("."):
            written += scenario_figures(d, scenario, a.out, lst)
    if not written:
        sys.exit(f"plots: no runs found under {a.compare_dir}")
    print(f"plots: wrote {len(written)} figures to {a.out}")


if __name__ == "__main__":
    main()
