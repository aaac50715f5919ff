#!/usr/bin/python3
"""Box plots of a sweep's primary index, position RMSE and heading RMSE, one box per controller
and plant. Boxes are over complete runs; each failed draw is marked above the axis (red x) and every
box's label gives its failure rate, and every panel states the failures it leaves out, so a
controller that fails is not drawn as a tight box.

    /usr/bin/python3 tools/sweep_plots.py SWEEP_DIR [--out FILE.png] [--wmr build/wmr]

writes FILE.png (150 dpi) and FILE.pdf (default SWEEP_DIR/boxplots.*), in tools/plot_style.py's
style and checked by tools/figure_check.py (exit 1 on a defect). Controllers' order and colours:
`wmr list --json` (tools/wmr_list.py).
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_lib as L  # noqa: E402
import wmr_list  # noqa: E402

PANELS = (("primary", "primary index [m]"), ("position", "position RMSE [m]"), ("heading", "heading RMSE [rad]"))


def box_data(lines):
    """keys (sorted), {panel: [values of complete runs per key]}, {key: (failed, draws)}."""
    groups = L.sweep_groups(lines)
    keys = sorted(groups, key=L.sweep_key)
    data = {p: [] for p, _ in PANELS}
    fails = {}
    for k in keys:
        ok = [groups[k][d] for d in sorted(groups[k]) if groups[k][d]["complete"]]
        for p, _ in PANELS:
            data[p].append([L.index(r, p) for r in ok])
        fails[k] = (len(groups[k]) - len(ok), len(groups[k]))
    return keys, data, fails


def label(k, fails):
    f, n = fails[k]
    return f"{k[0]} ({k[1]})\nfailed {100 * f / n:.0f} %" if n else f"{k[0]} ({k[1]})"


def failure_marks(ax, keys, fails, rng):
    """One x per failed draw above the axis and its count; the panel's total in its corner."""
    trans = ax.get_xaxis_transform()  # x in data, y in axes fraction
    for i, k in enumerate(keys):
        f = fails[k][0]
        if f:
            ax.scatter(i + 1 + rng.uniform(-0.25, 0.25, f), 1.03 + rng.uniform(-0.015, 0.015, f), marker="x",
                       color="k", s=12, lw=0.8, transform=trans, clip_on=False)
            ax.text(i + 1, 1.07, f"{f} failed", transform=trans, ha="center", fontsize=6)
    total = sum(f for f, _ in fails.values())
    runs = sum(n for _, n in fails.values())
    ax.set_title(f"{total} of {runs} runs failed, not in the boxes", fontsize=7, pad=22)


def plot(lines, name, out, styles):
    """styles: plot_style.controller_styles(); a controller without one is grey. out: the PNG
    path (its PDF beside it)."""
    import plot_style as S
    import matplotlib.pyplot as plt
    import numpy as np
    keys, data, fails = box_data(lines)
    fig, axes = plt.subplots(1, len(PANELS), figsize=(17, 5.8))
    rng = np.random.default_rng(0)  # jitter of the failure markers, fixed
    for ax, (panel, ylabel) in zip(axes, PANELS):
        vals = data[panel]
        pos = [i + 1 for i, v in enumerate(vals) if v]
        box = ax.boxplot([v for v in vals if v], positions=pos, patch_artist=True, widths=0.6,
                         showfliers=True, flierprops={"markersize": 3},
                         medianprops={"color": "k"})  # black: a coloured median would vanish in its box
        for patch, i in zip(box["boxes"], [i for i, v in enumerate(vals) if v]):
            patch.set_facecolor(styles.get(keys[i][0], {}).get("color", "0.7"))
            if keys[i][1] != "analytic":
                patch.set_alpha(0.55)
                patch.set_hatch("////")
        failure_marks(ax, keys, fails, rng)
        ax.set_xticks(range(1, len(keys) + 1))
        ax.set_xticklabels([label(k, fails) for k in keys], fontsize=6, rotation=50, ha="right",
                           rotation_mode="anchor")
        ax.set_xlim(0.4, len(keys) + 0.6)
        ax.set_yscale("log")  # heavy tails (lost robots) would flatten the boxes
        ax.set_ylabel(f"{ylabel}, log scale", fontsize=8)
        ax.grid(alpha=0.3, axis="y")
        ax.grid(False, axis="x")
    n = max((v[1] for v in fails.values()), default=0)
    fig.suptitle(f"{name}: {n} draws per controller and plant; boxes over complete runs (MuJoCo hatched), "
                 f"x above the axis: one per failed draw", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    S.save(fig, os.path.dirname(os.path.abspath(out)), os.path.splitext(os.path.basename(out))[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out")
    wmr_list.add_argument(ap)
    a = ap.parse_args()
    path = os.path.join(a.sweep_dir, "results.jsonl")
    if not os.path.exists(path):
        sys.exit(f"sweep_plots: no {path}")
    with open(path) as f:
        lines = [json.loads(x) for x in f if x.strip()]
    if not lines:
        sys.exit(f"sweep_plots: {path} is empty")
    lst = wmr_list.load(a.wmr)
    L.set_controllers(wmr_list.controllers(lst))
    out = a.out or os.path.join(a.sweep_dir, "boxplots.png")
    import plot_style as S
    plot(lines, lines[0].get("sweep", "sweep"), out, S.controller_styles(lst))
    print(f"sweep_plots: wrote {out} and its PDF")
    S.exit_on_defects("sweep_plots")


if __name__ == "__main__":
    main()
