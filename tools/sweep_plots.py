#!/usr/bin/python3
"""Box plots of a sweep's primary index, position RMSE and heading RMSE: one row per index, one
column per plant, one box per controller. Boxes are over complete runs; each failed draw is
marked at the top of its controller's column (x), and each plant's column says once which runs
it leaves out, so a controller that fails is not drawn as a tight box.

    /usr/bin/python3 tools/sweep_plots.py SWEEP_DIR [--out FILE.png] [--wmr build/wmr] [--force]

writes FILE.png (150 dpi) and FILE.pdf (default SWEEP_DIR/boxplots.*), two columns wide (one
for one plant) in tools/plot_style.py's style and checked by tools/figure_check.py (exit 1 on a
defect); with two plants also one column wide, FILE-1col.png and .pdf, for the last plant
(MuJoCo) alone. Controllers' order and colours: `wmr list --json` (tools/wmr_list.py).
"""
import argparse
import json
import os
import textwrap
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_lib as L  # noqa: E402
import tool_output as O  # noqa: E402
import wmr_list  # noqa: E402



def panels():
    """(index, y label) per panel: the sweep summary's indices (report_lib.SWEEP_INDICES), labelled
    from `wmr list --json`; the primary by its role ("primary index [m]")."""
    return [(k, f"{L.label_of(k)} [{L.unit_of(k)}]" if k == "primary" else L.heading_of(k)) for k in L.SWEEP_INDICES]

HEADROOM = 0.16  # of a panel's log height, above the data: the failure marks


def box_data(lines):
    """keys (sorted), {panel: [values of complete runs per key]}, {key: (failed, draws)}."""
    groups = L.sweep_groups(lines)
    keys = sorted(groups, key=L.sweep_key)
    data = {p: [] for p, _ in panels()}
    fails = {}
    for k in keys:
        ok = [groups[k][d] for d in sorted(groups[k]) if groups[k][d]["complete"]]
        for p, _ in panels():
            data[p].append([v for v in (L.index(r, p) for r in ok) if v is not None])  # a run too short for it
        fails[k] = (len(groups[k]) - len(ok), len(groups[k]))
    return keys, data, fails


def failure_note(ax, keys, fails, rng):
    """One x per failed draw at the top of its controller's column; the panel's count once."""
    trans = ax.get_xaxis_transform()  # x in data, y in axes fraction
    for i, k in enumerate(keys):
        f = fails[k][0]
        if f:
            ax.scatter(i + 1 + rng.uniform(-0.22, 0.22, f), 0.94 + rng.uniform(-0.02, 0.02, f), marker="x",
                       color="k", s=9, lw=0.7, transform=trans, zorder=5)
    return failure_text(keys, fails)


def wrap_note(note, width=44):
    """The failure note in lines of at most `width`, never breaking inside one controller's count."""
    head, sep, rest = note.partition(": ")
    items = [x.replace(" ", "\u00a0") for x in rest.split(", ")] if sep else []
    return textwrap.fill(head + sep + ", ".join(items), width) if sep else textwrap.fill(note, width)


def failure_text(keys, fails):
    """Which of these boxes leave failed draws out, in one line."""
    failed = [f"{k[0]} {fails[k][0]} of {fails[k][1]}" for k in keys if fails[k][0]]
    if not failed:
        return f"all {sum(fails[k][1] for k in keys)} runs complete"
    if len(failed) > 3:
        failed = [f"{sum(fails[k][0] for k in keys)} of {sum(fails[k][1] for k in keys)} runs"]
    return "failed (x, not in the boxes): " + ", ".join(failed)


def log_limits(ax, vals):
    """Log y limits around the data, with HEADROOM above it for the failure marks."""
    import numpy as np
    v = np.array([x for b in vals for x in b if x is not None and x > 0])
    if not v.size:
        return
    lo, hi = np.log10(v.min()), np.log10(v.max())
    span = max(hi - lo, 0.3)
    ax.set_ylim(10 ** (lo - 0.06 * span), 10 ** (hi + span * HEADROOM / (1 - HEADROOM)))


def panel(ax, keys, vals, fails, styles, rng):
    """One index on one plant: a box per controller; returns the panel's failure note."""
    import plot_style as S
    filled = [i for i, v in enumerate(vals) if v]
    box = {"boxes": []} if not filled else ax.boxplot([vals[i] for i in filled], positions=[i + 1 for i in filled], patch_artist=True, widths=0.6,
                     flierprops={"markersize": 2, "markeredgewidth": 0.5}, boxprops={"lw": 0.6},
                     whiskerprops={"lw": 0.6}, capprops={"lw": 0.6},
                     medianprops={"color": "k", "lw": 0.9})  # black: a coloured median would vanish in its box
    for patch, i in zip(box["boxes"], filled):
        patch.set_facecolor(S.style_of(styles, keys[i][0])["color"])
        if keys[i][1] != "analytic":
            patch.set_alpha(0.55)
            patch.set_hatch("////")
    ax.set_xticks(range(1, len(keys) + 1))
    ax.set_xticklabels([k[0] for k in keys], rotation=30, ha="right", rotation_mode="anchor")
    ax.set_xlim(0.4, len(keys) + 0.6)
    ax.set_yscale("log")  # heavy tails (lost robots) would flatten the boxes
    ax.grid(alpha=0.3, axis="y", which="major")
    ax.grid(False, axis="x")
    return failure_note(ax, keys, fails, rng)


def plot(lines, name, out, styles, width="two"):
    """styles: plot_style.controller_styles(); a controller without one is grey. out: the PNG
    path (its PDF beside it). Two columns wide for two plants (one for one); width "one": the last
    plant (MuJoCo) alone, 3.5 in, as <stem>-1col beside out."""
    import plot_style as S
    import numpy as np
    alone = ""
    if width == "one":
        last = max({x["plant"] for x in lines}, key=L.plant_key)
        lines = [x for x in lines if x["plant"] == last]
        alone = f" ({S.PLANT_TITLE.get(last, last)} alone)"
    keys, data, fails = box_data(lines)
    # an index no run has a value of (the primary index of runs shorter than its settling
    # allowance) gets no row
    shown = [(index, ylabel) for index, ylabel in panels() if any(data[index])]
    plants = sorted({k[1] for k in keys}, key=L.plant_key)
    fig, axes = S.figure("two" if len(plants) > 1 else "one", 1.3 * len(shown) + 0.9, len(shown), len(plants),
                         squeeze=False, sharex="col", sharey="row")
    rng = np.random.default_rng(0)  # jitter of the failure markers, fixed
    for j, plant in enumerate(plants):
        cols = [i for i, k in enumerate(keys) if k[1] == plant]
        for row, (index, ylabel) in enumerate(shown):
            ax = axes[row, j]
            note = panel(ax, [keys[i] for i in cols], [data[index][i] for i in cols], fails, styles, rng)
            if row == 0:  # a failed draw fails every index: said once per plant
                # the count under the plant's name, wrapped to the column's width
                ax.set_title(S.PLANT_TITLE.get(plant, plant) + "\n" + wrap_note(note), fontsize=S.MIN_PT)
            ax.set_ylabel(ylabel if j == 0 else "")
    for row, (index, _) in enumerate(shown):  # one scale along a row: plants compared at a glance
        log_limits(axes[row, 0], data[index])
        S.log_ticks(axes[row, 0], "y")
    n = max((v[1] for v in fails.values()), default=0)
    hatched = ", MuJoCo hatched" if any(p != "analytic" for p in plants) else ""
    S.finish(fig, [], [], f"{name}{alone}: {n} draws per controller and plant, log scales; boxes over complete runs{hatched}")
    S.save(fig, os.path.dirname(os.path.abspath(out)), os.path.splitext(os.path.basename(out))[0] + ("-1col" if alone else ""))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out", help="the figure, FILE.png beside FILE.pdf (default: boxplots.png in the sweep's folder)")
    wmr_list.add_argument(ap)
    O.add_force(ap)
    a = ap.parse_args()
    out = a.out or os.path.join(a.sweep_dir, "boxplots.png")
    stem = os.path.splitext(out)[0]
    for f in (stem + ".png", stem + ".pdf"):  # both files the figure writes
        O.output_file("sweep_plots", f, a.force, a.wmr)
    path = os.path.join(a.sweep_dir, "results.jsonl")
    text = O.read_input("sweep_plots", path, "sweep results")
    lines = []
    for n, x in enumerate(text.splitlines(), 1):
        if not x.strip():
            continue
        try:
            lines.append(json.loads(x))
        except ValueError as e:
            O.fail("sweep_plots", f"{path}:{n}: not a JSON line ({e}): a torn or edited results.jsonl")
    if not lines:
        O.fail("sweep_plots", f"{path} is empty")
    lst = wmr_list.load(a.wmr)
    L.set_controllers(wmr_list.controllers(lst))
    import plot_style as S
    if not all(isinstance(x, dict) and "controller" in x and "plant" in x for x in lines):
        O.fail("sweep_plots", f"{path}: a line that is not a sweep's run (an object with its controller and plant)")
    widths = ["two", "one"] if len({str(x["plant"]) for x in lines}) > 1 else ["two"]
    if len(widths) > 1:  # known once the lines are read: checked before anything is drawn
        for f in (stem + "-1col.png", stem + "-1col.pdf"):
            O.output_file("sweep_plots", f, a.force, a.wmr)
    try:
        for w in widths:
            plot(lines, lines[0].get("sweep", "sweep"), stem + ".png", S.controller_styles(lst), w)
    except O.MALFORMED as e:
        O.malformed("sweep_plots", e)
    print(f"sweep_plots: wrote {stem}.png and its PDF" + (f", and {stem}-1col.png (one column)" if len(widths) > 1 else ""))
    S.exit_on_defects("sweep_plots")


if __name__ == "__main__":
    main()
