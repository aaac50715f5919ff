#!/usr/bin/python3
"""Figures that mirror the paper's (Fig. 4-11) from a `wmr compare` directory.

    /usr/bin/python3 tools/plots.py COMPARE_DIR --out FIGURES_DIR [--wmr build/wmr] [--force]

For each scenario in COMPARE_DIR/<scenario>/<plant>/<controller>/timeseries.csv, one column per
plant where the figure has time on its axis:
  <scenario>-trajectory  2D path with the reference (Fig. 4b, 8b), and the distance to the
                         reference point against time, where overlapping paths separate
  <scenario>-states      x, y, theta against time, zoom inset at the disturbance onset (Fig. 5a, 9a)
  <scenario>-errors      tracking errors, zoom inset at the onset (Fig. 5b, 9b)
  <scenario>-inputs      applied wheel torques (Fig. 6a, 10a); where the controllers' torques
                         coincide over most of the run, also each one minus the best
                         controller's (lowest primary index) from before the disturbance onset on
  <scenario>-observer    FTDO estimate against the injected and the acting disturbance (Fig. 6b, 10b)
  <scenario>-indices     the primary index, and RMSE and ISE per axis (Fig. 7, 11), a failed run
                         marked; also <scenario>-indices-1col, one column wide
  <scenario>-plant-gap   MuJoCo minus analytic tracking error of every controller
each as .pdf (vector) and .png (150 dpi), two journal columns wide (7.16 in; the plant gap one
column, 3.5 in) with text of at least 7 pt as printed (measured in the PDF); with two plants also
one column wide, <figure>-1col, for the last plant (MuJoCo) alone (the indices figure: both); the
report's summary figures have theirs too (tools/report.py, tools/sweep_plots.py). Disturbance
windows are shaded; an onset inset is left out where the data there differ only by rounding.
Style (palette, dashes, markers, the proposed controller emphasised): tools/plot_style.py; every figure passes
tools/figure_check.py or the script exits 1 naming the defects. Controllers' order and colours:
`wmr list --json` (tools/wmr_list.py).
"""
import argparse
import csv
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_style as S  # noqa: E402  (before pyplot: it selects the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.transforms  # noqa: E402
import report_lib as L  # noqa: E402
import tool_output as O  # noqa: E402
import wmr_list  # noqa: E402

PLANTS = ("analytic", "mujoco")
AXES = (("x", "m"), ("y", "m"), ("theta", "rad"))
SYMBOL = {"x": "x", "y": "y", "theta": r"\theta"}
T_LABEL = S.quantity("t", "s")


def load(path):
    """timeseries.csv as {column: values}; InputError naming the file (and row) when it is not one."""
    try:
        with O.open_regular(path, newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, ValueError, csv.Error) as e:
        raise L.InputError(f"{path}: cannot read it ({e})")
    if len(rows) < 2 or "t" not in rows[0]:
        raise L.InputError(f"{path}: no header with a t column and rows: not a wmr timeseries.csv (empty or truncated?)")
    head, data = rows[0], rows[1:]
    for n, r in enumerate(data, 2):
        if len(r) != len(head):
            raise L.InputError(f"{path}:{n}: {len(r)} values for {len(head)} columns (a truncated file?)")
    try:
        arr = np.array(data, dtype=float).reshape(len(data), len(head))
    except ValueError as e:
        raise L.InputError(f"{path}: a value that is not a number ({e})")
    return {h: arr[:, i] for i, h in enumerate(head)}


def load_metrics(path):
    try:
        with O.open_regular(path) as f:
            m = json.load(f)
    except (OSError, ValueError) as e:
        raise L.InputError(f"{path}: cannot read it ({e}): every run folder holds its metrics.json")
    if not isinstance(m, dict):
        raise L.InputError(f"{path}: not a metrics.json object")
    return m


def onset(ts):
    w = S.windows(ts)
    return w[0][0] if w else None


def order(names, display):
    """names in `wmr list` display order; names it does not know last."""
    return sorted(names, key=lambda c: (display.index(c) if c in display else len(display), c))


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
                metrics[(plant, c)] = load_metrics(os.path.join(pdir, c, "metrics.json"))
                yp = os.path.join(pdir, c, "scenario.yaml")
                scns[(plant, c)] = L.load_yaml(yp) if os.path.exists(yp) else {}
    return runs, metrics, scns


def observer_controller(fx, plant=None):
    """The first controller, in display order, whose run compensates the FTDO estimate
    (use_observer in its scenario.yaml): its estimate is the one that matters."""
    plant = plant or fx["main_plant"]
    for c in fx["controllers"]:
        if (plant, c) in fx["runs"] and \
                L.get(fx["scns"][(plant, c)], f"controllers.{c}.use_observer", False) is True:
            return c
    return next((c for c in fx["controllers"] if (plant, c) in fx["runs"]), fx["controllers"][0])


def width(fx):
    """Two columns for two plants side by side, one column for one."""
    return "two" if len(fx["plants"]) > 1 else "one"


def grid(fx, rows, height=1.45, sharey="row"):
    """rows x plants panels, time shared down each column, y shared along each row; height: of a
    row [in], at the printed size."""
    n = len(fx["plants"])
    fig, axes = S.figure(width(fx), height * rows + 0.85, rows, n, sharex="col", sharey=sharey, squeeze=False)
    for j, plant in enumerate(fx["plants"]):
        axes[0, j].set_title(S.PLANT_TITLE.get(plant, plant))
        axes[-1, j].set_xlabel(T_LABEL)
    return fig, axes


def handles_of(fx, extra=()):
    """Legend entries: reference/extra lines, every controller, the shaded window."""
    h = [plt.Line2D([], [], **{k: v for k, v in kw.items() if k != "zorder"}) for kw in extra]
    h += [plt.Line2D([], [], **S.line(fx["styles"], c, i)) for i, c in enumerate(fx["controllers"])]
    if fx["windows"]:
        h.append(S.window_handle())
    return h, [x.get_label() for x in h]


def controller_lines(ax, fx, plant, key):
    """Every controller's `key` against time; [(t, y)] and their keywords (for the inset)."""
    series, kws = [], []
    for i, c in enumerate(fx["controllers"]):
        r = fx["runs"].get((plant, c))
        if r is not None:
            kw = S.line(fx["styles"], c, i)
            ax.plot(r["t"], r[key], **kw)
            series.append((r["t"], r[key]))
            kws.append(kw)
    return series, kws


CHATTER_BIN = 0.1      # s: a torque is summarised per bin of this width where it chatters
CHATTER_SHARE = 0.1    # ... in at least this share of the bins
CHATTER_SWING = 0.05   # a bin chatters when its range exceeds this share of the series' range
CHATTER_REVERSALS = 2  # ... and its total variation this many times its range (a reversal at least)


def chatter_bins(t, y, span):
    """(bin centres, min, mean, max) when y switches faster than a plot resolves (many reversals
    per CHATTER_BIN over a large share of the run), else None."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    if len(t) < 50 or span <= 0:
        return None
    edges = np.arange(t[0], t[-1] + CHATTER_BIN, CHATTER_BIN)
    idx = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, len(edges) - 1)
    out, noisy = [], 0
    for b in np.unique(idx):
        seg = y[idx == b]
        lo, hi = float(seg.min()), float(seg.max())
        tv = float(np.abs(np.diff(seg)).sum())
        if hi - lo > CHATTER_SWING * span and tv > CHATTER_REVERSALS * (hi - lo):
            noisy += 1
        out.append((edges[b] + 0.5 * CHATTER_BIN, lo, float(seg.mean()), hi))
    if noisy < CHATTER_SHARE * len(out):
        return None
    return tuple(np.array(v) for v in zip(*out))


def torque_lines(ax, fx, plant, key):
    """controller_lines for a torque: a controller whose torque chatters is drawn as its range
    per CHATTER_BIN (a band) and its mean there (the line), so it neither hides the others nor
    becomes a block; True when one was."""
    banded = False
    for i, c in enumerate(fx["controllers"]):
        r = fx["runs"].get((plant, c))
        if r is None:
            continue
        kw = S.line(fx["styles"], c, i)
        y = np.asarray(r[key], float)
        ch = chatter_bins(r["t"], y, float(np.ptp(y)) if len(y) else 0)
        if ch is None:
            ax.plot(r["t"], y, **kw)
            continue
        tc, lo, mean, hi = ch
        ax.fill_between(tc, lo, hi, color=kw["color"], alpha=0.25, lw=0, zorder=kw.get("zorder", 3) - 0.5)
        ax.plot(tc, mean, **kw)
        banded = True
    return banded


def trajectory_figure(fx):
    """Path per plant; below it the distance to the reference point, where paths that lie on top
    of each other come apart."""
    n = len(fx["plants"])
    ref0 = next(fx["runs"][k] for k in sorted(fx["runs"]))
    spans = [max(float(np.ptp(ref0[k])), 1e-3) if len(ref0[k]) else 1.0 for k in ("xd", "yd")]
    w = S.WIDTHS[width(fx)] / n
    path_h = min(max(0.85 * w * spans[1] / spans[0] + 0.8, 1.3), 2.8)  # the path's own aspect and room for the inset
    fig, axes = S.figure(width(fx), path_h + 2.3, 2, n, squeeze=False, gridspec_kw={"height_ratios": [path_h, 1.2]})
    for j, plant in enumerate(fx["plants"]):
        ax, ex = axes[0, j], axes[1, j]
        ref = next(fx["runs"][(plant, c)] for c in fx["controllers"] if (plant, c) in fx["runs"])
        ax.plot(ref["xd"], ref["yd"], **S.REFERENCE_KW)
        dist = []
        for i, c in enumerate(fx["controllers"]):
            r = fx["runs"].get((plant, c))
            if r is not None:
                ax.plot(r["x"], r["y"], **S.line(fx["styles"], c, i))
                d = np.hypot(r["ex"], r["ey"])
                ex.plot(r["t"], d, **S.line(fx["styles"], c, i))
                dist.append(d)
        ax.set(title=S.PLANT_TITLE.get(plant, plant), xlabel=S.quantity("x", "m"), ylabel=S.quantity("y", "m"))
        path_limits(ax)
        if fx["t0"] is not None:
            path_inset(ax, fx, plant, ref)
        S.shade_windows(ex, fx["windows"])
        S.robust_ylim(ex, dist, floor=0.01)
        ex.set(xlabel=T_LABEL, ylabel="distance [m]")
    h, lab = handles_of(fx, [S.REFERENCE_KW])
    at = f" (inset: at the disturbance onset, t = {fx['t0']:g} s, reference point +)" if fx["t0"] is not None else ""
    S.finish(fig, h, lab, f"{fx['scenario']}: path{at}; below, distance to the reference point")
    return S.save(fig, fx["out"], f"{fx['scenario']}-trajectory{fx.get('suffix', '')}")


def path_limits(ax, pad=0.04, thinnest=0.2):
    """Every path whole in its panel at equal scales: limits from the drawn lines (each axis at
    least `thinnest` of the other's span), the panel's box shaped to them. (Limits adjusted to the
    box instead cut paths off when the layout later reshapes the box.)"""
    xy = np.concatenate([np.asarray(ln.get_xydata(), float) for ln in ax.get_lines()])
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    span = max(float((hi - lo).max()), 1e-3)
    half = np.maximum((hi - lo) / 2, thinnest * span / 2) + pad * span
    mid = (lo + hi) / 2
    ax.set_xlim(mid[0] - half[0], mid[0] + half[0])
    ax.set_ylim(mid[1] - half[1], mid[1] + half[1])
    ax.set_aspect("equal", adjustable="box")


def same_rows(axes):
    """Each row on one y scale (the union of its panels'), without sharing: an inset may then
    open up one panel's range alone."""
    for row in axes:
        lims = [a.get_ylim() for a in row]
        for a in row:
            a.set_ylim(min(l[0] for l in lims), max(l[1] for l in lims))


def path_inset(ax, fx, plant, ref):
    """Zoom on the reference point at the disturbance onset, wide enough for every controller's
    position there: paths that lie on top of each other at the panel's scale separate."""
    i = int(np.searchsorted(ref["t"], fx["t0"]))
    cx, cy = ref["xd"][min(i, len(ref["t"]) - 1)], ref["yd"][min(i, len(ref["t"]) - 1)]
    series, kws, far = [(ref["xd"], ref["yd"])], [S.REFERENCE_KW], 0.0
    for k, c in enumerate(fx["controllers"]):
        r = fx["runs"].get((plant, c))
        if r is not None and i < len(r["t"]):
            far = max(far, abs(r["x"][i] - cx), abs(r["y"][i] - cy))
            series.append((r["x"], r["y"]))
            kws.append(S.line(fx["styles"], c, k))
    half = 1.6 * max(far, 0.005)
    ax.figure.canvas.draw()  # the equal aspect settles the panel's limits first
    ins = S.zoom_inset(ax, series, kws, (cx - half, cx + half), (cy - half, cy + half), (0.4, 0.4))
    ins.plot([cx], [cy], marker="+", color="k", ms=7, mew=1.0)
    ins.set_aspect("equal", adjustable="box")
    for a in (ins.xaxis, ins.yaxis):  # the square inset is narrow: few ticks, none at an edge (cut label)
        a.set_major_locator(S.InnerLocator(2))


def time_figure(fx, kind):
    """States (with the reference) or tracking errors against time, one column per plant, with a
    zoom on the disturbance onset."""
    fig, axes = grid(fx, 3, sharey=False)
    insets = []
    for j, plant in enumerate(fx["plants"]):
        for row, (axis, unit) in enumerate(AXES):
            ax = axes[row, j]
            key = axis if kind == "states" else "e" + axis
            S.shade_windows(ax, fx["windows"])
            series, kws = controller_lines(ax, fx, plant, key)
            if kind == "states":
                ref = next(fx["runs"][(plant, c)] for c in fx["controllers"] if (plant, c) in fx["runs"])
                ax.plot(ref["t"], ref[axis + "d"], **S.REFERENCE_KW)
                series.append((ref["t"], ref[axis + "d"]))
                kws.append(S.REFERENCE_KW)
            if j == 0:
                ax.set_ylabel(S.quantity(SYMBOL[axis] if kind == "states" else f"e_{{{SYMBOL[axis]}}}", unit))
            insets.append((ax, series, kws))
    same_rows(axes)
    # states move along the reference: a short window keeps the offsets between them visible
    span = fx["span"] / 8 if kind == "states" else fx["span"]
    # an onset at the run's end (a shortened run) has nothing after it to zoom on
    onset = fx["t0"] is not None and fx["t0"] + span < fx["duration"]
    for ax, series, kws in insets if onset else []:
        S.onset_inset(ax, series, kws, fx["t0"], span)
    h, lab = handles_of(fx, [S.REFERENCE_KW] if kind == "states" else [])
    what = "position and heading" if kind == "states" else "tracking errors"
    S.finish(fig, h, lab, f"{fx['scenario']}: {what}" + (" (inset: the disturbance onset)" if onset else ""))
    return S.save(fig, fx["out"], f"{fx['scenario']}-{kind}{fx.get('suffix', '')}")


TORQUES = (("tau_r", r"\tau_r"), ("tau_l", r"\tau_l"))
COINCIDE = 0.01  # of the panel's range: curves closer than this are drawn on top of each other


def coincide(runs, key, frac=0.5):
    """True when, over more than `frac` of the run, every controller's `key` lies within COINCIDE
    of the curves' range of the others: one line is all a reader sees."""
    ys = [r[key] for r in runs]
    n = min(len(y) for y in ys) if ys else 0
    if len(ys) < 2 or n == 0:
        return False
    y = np.array([v[:n] for v in ys])
    span = float(np.nanmax(y) - np.nanmin(y)) or 1.0
    return float(np.mean(np.ptp(y, axis=0) < COINCIDE * span)) > frac


def best_controller(fx, plant):
    """The controller of lowest primary index among the plant's complete runs (None without one)."""
    sums = [(L.index(m, "primary"), c) for (p, c), m in fx["metrics"].items() if p == plant and m.get("complete")]
    sums = [(v, c) for v, c in sums if v is not None]
    return min(sums)[1] if sums else None


def difference_lines(ax, fx, plant, key, best, t_from):
    """From t_from on, every controller's `key` minus the best controller's (the best itself is
    the zero line), on the differences' own scale but at least 0.01 N m tall (a chatter of 1e-4
    N m stays a flat line)."""
    b, arrays = fx["runs"][(plant, best)], []
    ax.axhline(0, **{**fx["styles"].get(best, {}), "lw": 0.9, "label": best, "marker": None, "zorder": 2})
    for i, c in enumerate(fx["controllers"]):
        r = fx["runs"].get((plant, c))
        if r is None or c == best:
            continue
        n = min(len(r["t"]), len(b["t"]))
        d = r[key][:n] - b[key][:n]
        ax.plot(r["t"][:n], d, **S.line(fx["styles"], c, i))
        arrays.append(d[r["t"][:n] >= t_from])
    ax.set_xlim(t_from, float(b["t"][-1]) if len(b["t"]) else t_from + 1)
    S.robust_ylim(ax, arrays, floor=0.01)


def inputs_figure(fx):
    """Applied wheel torques; where the controllers' torques coincide over most of the run, two
    more rows from before the disturbance onset on: each controller's torque minus the best
    controller's (lowest primary index), on their own scale."""
    runs = {p: [fx["runs"][(p, c)] for c in fx["controllers"] if (p, c) in fx["runs"]] for p in fx["plants"]}
    best = {p: best_controller(fx, p) for p in fx["plants"]}
    diff = all(best.values()) and any(coincide(runs[p], k) for p in fx["plants"] for k, _ in TORQUES)
    rows = 4 if diff else 2
    fig, axes = S.figure(width(fx), (1.2 if diff else 1.6) * rows + 0.85, rows, len(fx["plants"]), squeeze=False)
    t_from = fx["t0"] - fx["span"] / 2 if fx["t0"] is not None else 0.25 * fx["duration"]
    banded = False
    for j, plant in enumerate(fx["plants"]):
        axes[0, j].set_title(S.PLANT_TITLE.get(plant, plant))
        for row, (key, sym) in enumerate(TORQUES):
            ax = axes[row, j]
            S.shade_windows(ax, fx["windows"])
            banded |= torque_lines(ax, fx, plant, key)
            ax.set_ylabel(S.quantity(sym, "N m") if j == 0 else "")
            if diff:
                dx = axes[row + 2, j]
                S.shade_windows(dx, fx["windows"])
                difference_lines(dx, fx, plant, key, best[plant], t_from)
                dx.set_ylabel(S.quantity(rf"{sym} - {sym}^{{\rm {best[plant]}}}", "N m"))
        axes[1, j].sharex(axes[0, j])
        axes[0, j].tick_params(labelbottom=False)
        if diff:
            axes[3, j].sharex(axes[2, j])
            axes[2, j].tick_params(labelbottom=False)
        axes[-1, j].set_xlabel(T_LABEL)
    same_rows(axes[:2])
    h, lab = handles_of(fx)
    below = f"; below, from t = {t_from:g} s, minus the best controller's (lowest primary index)" if diff else ""
    band = (f"; a chattering torque: its range per {CHATTER_BIN:g} s (band) and mean (line)" if banded else "")
    S.finish(fig, h, lab, f"{fx['scenario']}: applied wheel torques{band}{below}")
    return S.save(fig, fx["out"], f"{fx['scenario']}-inputs{fx.get('suffix', '')}")


INJECTED_KW = {"color": "0.6", "lw": 2.0, "label": "injected $d$", "zorder": 2}
ACTING_KW = {"color": "k", "lw": 0.8, "ls": (0, (4, 2)), "label": "acting $d$ (after the wheels)", "zorder": 3}


def estimate_kw(fx, c):
    """The FTDO estimate of controller c: in its colour, solid."""
    return {"color": fx["styles"].get(c, {}).get("color", "k"), "lw": 1.0, "label": f"FTDO estimate ({c})", "zorder": 4}


def observer_panel(ax, r, axis, est_kw, floor):
    """Injected, acting and estimated disturbance on one axis; returns the plotted arrays."""
    ax.plot(r["t"], r["d" + axis], **INJECTED_KW)
    arrays = [r["d" + axis], r["dhat_" + axis]]
    if axis != "theta" and ("d" + axis + "_eff") in r:
        ax.plot(r["t"], r["d" + axis + "_eff"], **ACTING_KW)
        arrays.append(r["d" + axis + "_eff"])
    ax.plot(r["t"], r["dhat_" + axis], **est_kw)
    S.robust_ylim(ax, arrays, floor=floor)
    peak = float(np.max(np.abs(r["dhat_" + axis]))) if len(r["t"]) else 0.0
    if peak < 0.05 * floor:  # a flat line at this scale: say how small it is
        ax.text(0.99, 0.95, f"max |estimate| = {peak:.2g}", transform=ax.transAxes, ha="right", va="top",
                fontsize=S.MIN_PT, color="0.25", bbox={"fc": "white", "ec": "none", "pad": 1})


def observer_figure(fx):
    """The FTDO estimate against the injected and the acting disturbance, per plant: the estimate of
    the first controller that compensates it."""
    fig, axes = grid(fx, 3, sharey=False)
    names = []
    for j, plant in enumerate(fx["plants"]):
        c = observer_controller(fx, plant)
        names.append(c)
        r = fx["runs"][(plant, c)]
        # one scale per figure: 10 % of the largest disturbance, so a near-zero axis stays flat
        peak = max(float(np.max(np.abs(r[k]))) if len(r[k]) else 0.0 for k in ("dx", "dy", "dtheta"))
        for row, (axis, unit) in enumerate((("x", "m/s^2"), ("y", "m/s^2"), ("theta", "rad/s^2"))):
            ax = axes[row, j]
            S.shade_windows(ax, fx["windows"])
            observer_panel(ax, r, axis, estimate_kw(fx, c), floor=max(0.1 * peak, 0.05))
            if j == 0:
                ax.set_ylabel(S.quantity(f"d_{{{SYMBOL[axis]}}}", unit))
        axes[0, j].set_title(f"{S.PLANT_TITLE.get(plant, plant)}: {c}")
    h = [plt.Line2D([], [], **INJECTED_KW), plt.Line2D([], [], **ACTING_KW)]
    h += [plt.Line2D([], [], **estimate_kw(fx, c)) for c in sorted(set(names), key=fx["controllers"].index)]
    if fx["windows"]:
        h.append(S.window_handle())
    S.finish(fig, h, [x.get_label() for x in h], f"{fx['scenario']}: FTDO estimate ({', '.join(sorted(set(names)))})")
    return S.save(fig, fx["out"], f"{fx['scenario']}-observer{fx.get('suffix', '')}")


def index_bars(ax, fx, entries, width):
    """One bar group per index entry: every controller on every plant (MuJoCo hatched, lighter); a
    failed run has no bar (its value is of the part it ran) but a cross at the panel's foot.
    Returns whether a run failed."""
    k, failed = 0, False
    vals_all = [wmr_list.value(e, m) for m in fx["metrics"].values() if m and m.get("complete") for e in entries]
    pos = [v for v in vals_all if v is not None and v > 0]
    if pos and max(pos) / min(pos) > 30:  # values decades apart: a log axis, so the small stay visible
        ax.set_yscale("log")
    foot = matplotlib.transforms.blended_transform_factory(ax.transData, ax.transAxes)
    for plant in fx["plants"]:
        for c in fx["controllers"]:
            m = fx["metrics"].get((plant, c))
            if not m:
                continue
            xs = [i - 0.4 + width * (k + 0.5) for i in range(len(entries))]
            style = S.style_of(fx["styles"], c)
            if m.get("complete"):
                vals = [np.nan if v is None else v for v in (wmr_list.value(e, m) for e in entries)]  # n/a: no bar
                ax.bar(xs, vals, width, color=style["color"], alpha=1.0 if plant == "analytic" else 0.55,
                       hatch=None if plant == "analytic" else "////", edgecolor="white" if plant == "analytic" else "k",
                       lw=0.3, label=f"{c} ({plant})")
            else:
                failed = True
                ax.plot(xs, [0.04] * len(xs), ls="none", marker="x", color="k", ms=4, mew=0.8, transform=foot)
                ax.bar([], [], width, color=style["color"], alpha=1.0 if plant == "analytic" else 0.55,
                       hatch=None if plant == "analytic" else "////", edgecolor="white" if plant == "analytic" else "k",
                       lw=0.3, label=f"{c} ({plant})")
            k += 1
    if ax.get_yscale() != "log":
        ax.set_ylim(bottom=0)
    return failed


def axis_indices(measure, axes=("x", "y", "theta")):
    """The index entries of `measure` ("rmse", "ise") of the given axes (`wmr list --json`)."""
    return [L.index_entry(f"{a}_{measure}") for a in axes]


# the indices figure's panels: (title, index entries, tick labels); the primary index first
def index_panels(fx):
    """The primary index's panel only where a run has one (a run shorter than its window has none)."""
    prim = L.index_entry("primary")
    has = any(m and m.get("complete") and wmr_list.value(prim, m) is not None for m in fx["metrics"].values())
    return ([(f"primary: {prim['label']}", [prim], [""])] if has else []) + [
            ("RMSE $x$, $y$", axis_indices("rmse", ("x", "y")), ["$x$", "$y$"]),
            (r"RMSE $\theta$", axis_indices("rmse", ("theta",)), [r"$\theta$"]),
            ("ISE $x$, $y$", axis_indices("ise", ("x", "y")), ["$x$", "$y$"]),
            (r"ISE $\theta$", axis_indices("ise", ("theta",)), [r"$\theta$"])]


def indices_layout(width, n=5):
    """The five panels at the width: two columns: the primary index tall on the left, RMSE above
    ISE beside it; one column: the primary across the top, then RMSE and ISE rows. Without the
    primary (n = 4): RMSE above ISE."""
    if n == 4:
        fig = plt.figure(figsize=(S.WIDTHS[width], 3.6 if width == "two" else 4.0))
        gs = fig.add_gridspec(2, 2, width_ratios=(1.3, 0.8))
        return fig, [fig.add_subplot(gs[i, j]) for i in range(2) for j in range(2)]
    if width == "two":
        fig = plt.figure(figsize=(S.TWO_COLUMN, 3.6))
        gs = fig.add_gridspec(2, 3, width_ratios=(1.2, 1.3, 0.8))
        cells = [gs[:, 0], gs[0, 1], gs[0, 2], gs[1, 1], gs[1, 2]]
    else:
        fig = plt.figure(figsize=(S.ONE_COLUMN, 5.4))
        gs = fig.add_gridspec(3, 2, width_ratios=(1.3, 0.8))
        cells = [gs[0, :], gs[1, 0], gs[1, 1], gs[2, 0], gs[2, 1]]
    return fig, [fig.add_subplot(c) for c in cells]


def indices_figure(fx, width="two"):
    """The primary index and the paper's RMSE and ISE per axis (Fig. 7 / 11), each panel in one
    unit; a failed run marked, not drawn."""
    panels = index_panels(fx)
    fig, axes = indices_layout(width, len(panels))
    bar = 0.8 / (len(fx["controllers"]) * len(fx["plants"]))
    failed = False
    for ax, (title, entries, ticks) in zip(axes, panels):
        failed |= index_bars(ax, fx, entries, bar)
        ax.set_xticks(range(len(entries)))
        ax.set_xticklabels(ticks)
        ax.set_ylabel(f"[{S.unit(entries[0]['unit'])}]")
        ax.grid(alpha=0.3, axis="y")
        ax.grid(False, axis="x")
        ax.set_title(title)
    if len(panels) == 5:
        axes[0].set_xticks([])
    # one entry per controller, its first plant's bar (the title says how the other is drawn)
    first = {}
    for h, lab in zip(*axes[0].get_legend_handles_labels()):
        first.setdefault(lab.rsplit(" (", 1)[0], h)
    pairs = [(first[c], c) for c in fx["controllers"] if c in first]
    if failed:
        pairs.append((plt.Line2D([], [], ls="none", marker="x", color="k", ms=4, mew=0.8), "failed run (no bar)"))
    other = [S.PLANT_TITLE.get(p, p) for p in fx["plants"][1:]]
    S.finish(fig, [x for x, _ in pairs], [y for _, y in pairs],
             f"{fx['scenario']}: performance indices" + (f" ({' and '.join(other)} hatched, lighter)" if other else ""))
    return S.save(fig, fx["out"], f"{fx['scenario']}-indices" + ("" if width == "two" else "-1col"))


def plant_gap_figure(fx):
    """MuJoCo minus analytic tracking error per controller (the gap itself, which vanishes when
    two error curves are overlaid)."""
    fig, axes = S.figure("one", 4.9, 3, 1, sharex=True)
    for ax, (axis, unit) in zip(axes, AXES):
        S.shade_windows(ax, fx["windows"])
        gaps = []
        for i, c in enumerate(fx["controllers"]):
            a, m = fx["runs"].get(("analytic", c)), fx["runs"].get(("mujoco", c))
            if a is None or m is None:
                continue
            n = min(len(a["t"]), len(m["t"]))  # a failed run stops early
            g = m["e" + axis][:n] - a["e" + axis][:n]
            ax.plot(a["t"][:n], g, **S.line(fx["styles"], c, i))
            gaps.append(g)
        S.robust_ylim(ax, gaps, floor=0.01)
        ax.set_ylabel(S.quantity(rf"\Delta e_{{{SYMBOL[axis]}}}", unit))
    axes[-1].set_xlabel(T_LABEL)
    h, lab = handles_of(fx)
    S.finish(fig, h, lab, f"{fx['scenario']}: tracking error on MuJoCo minus on the analytic plant")
    return S.save(fig, fx["out"], f"{fx['scenario']}-plant-gap")


def figure_context(sc_dir, scenario, out, lst):
    """What every figure of one scenario draws from (None without runs); lst: `wmr list --json`."""
    runs, metrics, scns = load_scenario(sc_dir)
    if not runs:
        return None
    plants = sorted({p for p, _ in runs}, key=lambda p: (PLANTS.index(p) if p in PLANTS else 9, p))
    controllers = order({c for _, c in runs}, wmr_list.names(lst))
    main_plant = "analytic" if "analytic" in plants else plants[0]
    first = runs[(main_plant, next(c for c in controllers if (main_plant, c) in runs))]
    duration = float(first["t"][-1]) if len(first["t"]) else 1.0
    fx = {"runs": runs, "metrics": metrics, "scns": scns, "plants": plants, "controllers": controllers,
          "main_plant": main_plant, "t0": onset(first), "windows": S.windows(first), "scenario": scenario,
          "out": out, "styles": S.controller_styles(lst), "span": max(min(3.0, 0.15 * duration), 0.05),
          "duration": duration}
    return fx


def scenario_figures(sc_dir, scenario, out, lst):
    """Every figure of one scenario (the PNG paths); lst: `wmr list --json` (order and colours)."""
    fx = figure_context(sc_dir, scenario, out, lst)
    if fx is None:
        return []
    plants = fx["plants"]
    written = [trajectory_figure(fx), time_figure(fx, "states"), time_figure(fx, "errors"),
               inputs_figure(fx), observer_figure(fx), indices_figure(fx), indices_figure(fx, "one")]
    if "analytic" in plants and "mujoco" in plants:
        written.append(plant_gap_figure(fx))
    if len(plants) > 1:  # one column wide (3.5 in): the same figures for the last plant (MuJoCo's) alone
        one = dict(fx, plants=plants[-1:], main_plant=plants[-1], suffix="-1col")
        written += [trajectory_figure(one), time_figure(one, "states"), time_figure(one, "errors"),
                    inputs_figure(one), observer_figure(one)]
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("compare_dir")
    ap.add_argument("--out", required=True,
                    help="the folder of figures (made with wmr's marker; an existing one is written into with --force)")
    wmr_list.add_argument(ap)
    O.add_force(ap)
    a = ap.parse_args()
    O.output_folder("plots", a.out, a.force, a.wmr, create=False)
    if not os.path.isdir(a.compare_dir):
        O.fail("plots", f"{a.compare_dir} is not a directory (run `wmr compare ... --out DIR` first)")
    scenarios = [sc for sc in sorted(os.listdir(a.compare_dir))
                 if os.path.isdir(os.path.join(a.compare_dir, sc)) and not sc.startswith(".")]
    if not scenarios:
        O.fail("plots", f"no runs found under {a.compare_dir}")
    a.out = O.output_folder("plots", a.out, a.force, a.wmr)
    lst = wmr_list.load(a.wmr)
    written = []
    try:
        for scenario in scenarios:
            written += scenario_figures(os.path.join(a.compare_dir, scenario), scenario, a.out, lst)
    except L.InputError as e:
        O.fail("plots", str(e))
    except O.MALFORMED as e:
        O.malformed("plots", e)
    if not written:
        O.fail("plots", f"no runs found under {a.compare_dir}")
    print(f"plots: wrote {len(written)} figures (PDF and PNG) to {a.out}")
    S.exit_on_defects("plots")


if __name__ == "__main__":
    main()
