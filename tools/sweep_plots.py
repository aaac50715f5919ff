#!/usr/bin/python3
"""Box plots of a sweep's RMSE per axis, one box per controller and plant.

    /usr/bin/python3 tools/sweep_plots.py SWEEP_DIR [--out FILE.png]
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ORDER = ["ahftsmc", "hfsmac", "abhsmc", "hsmc"]
COLOURS = {"ahftsmc": "#d62728", "hfsmac": "#1f77b4", "abhsmc": "#2ca02c", "hsmc": "#9467bd"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out")
    a = ap.parse_args()
    path = os.path.join(a.sweep_dir, "results.jsonl")
    if not os.path.exists(path):
        sys.exit(f"sweep_plots: no {path}")
    runs = [json.loads(line) for line in open(path)]
    name = runs[0]["sweep"] if runs else "sweep"
    groups = {}
    failed = {}
    for r in runs:
        key = (r["controller"], r["plant"])
        failed[key] = failed.get(key, 0) + (not r["complete"])
        if r["complete"]:
            groups.setdefault(key, []).append(r)
    keys = sorted(groups, key=lambda k: (k[1], ORDER.index(k[0]) if k[0] in ORDER else 9))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for ax, axis, unit in zip(axes, ("x", "y", "theta"), ("m", "m", "rad")):
        data = [[r["axes"][axis]["rmse"] for r in groups[k]] for k in keys]
        box = ax.boxplot(data, patch_artist=True, widths=0.6, showfliers=True, flierprops={"markersize": 3})
        for patch, k in zip(box["boxes"], keys):
            patch.set_facecolor(COLOURS.get(k[0], "0.7"))
            patch.set_alpha(1.0 if k[1] == "analytic" else 0.45)
        ax.set_xticks(range(1, len(keys) + 1))
        ax.set_xticklabels([f"{c}\n{p}" for c, p in keys], fontsize=7)
        ax.set_yscale("log")  # heavy tails (lost robots) would flatten the boxes
        ax.set_ylabel(f"RMSE {axis} [{unit}], log scale")
        ax.set_title(f"RMSE {axis}")
        ax.grid(alpha=0.3, axis="y")
    n = max(len(v) + failed.get(k, 0) for k, v in groups.items()) if groups else 0
    fig.suptitle(f"{name}: {n} draws per controller and plant (failed runs excluded: "
                 + ", ".join(f"{c}/{p} {failed[(c, p)]}" for c, p in keys if failed.get((c, p))) + ")"
                 if any(failed.values()) else f"{name}: {n} draws per controller and plant", fontsize=10)
    fig.tight_layout()
    out = a.out or os.path.join(a.sweep_dir, "boxplots.png")
    fig.savefig(out, dpi=90)
    print(f"sweep_plots: wrote {out}")


if __name__ == "__main__":
    main()
