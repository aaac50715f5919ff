"""The report's "noise and delay" section and its heat maps, from `wmr sweep` directories of
configs/sweeps/noise-delay*.yaml: every controller under sensor noise and actuation delay (a full
factorial, the paper's sign switching beside tanh), and the observer ablation (the FTDO fed the
applied torque instead of the commanded one). Per cell: the median of the primary index over
every run (a failure ranks worst), its n and failures; per controller: a model of log(primary)
with the interaction, and a main-effect statement only where no level of the other factor
reverses the effect. Called by tools/report.py (`--noise DIR ...`); pure except for the figures
(each heat map two columns wide and, as <stem>-1col, one column wide).
Statistics: tools/report_stats.py; thresholds: tools/report_lib.py."""
import math
import os

import report_lib as L
import report_stats as St

NOISE_PREFIX = "sensors."   # the noise level: the value of the vary item over the sensors' *_std keys
DELAY_KEY = "actuation.delay"
INPUT_KEY = "observer.input"


def _item(man, pred):
    return next((v for v in man["vary"] if pred(v["keys"])), None)


def factors(man):
    """(first factor's keys, delay key) that the sweep varies: the noise keys, or for the observer
    ablation observer.input; ValueError if it varies neither with the delay."""
    first = _item(man, lambda ks: all(k.startswith(NOISE_PREFIX) and k.endswith("_std") for k in ks)) \
        or _item(man, lambda ks: ks == [INPUT_KEY])
    delay = _item(man, lambda ks: DELAY_KEY in ks)
    if not first or not delay:
        raise ValueError(f"sweep {man['sweep']} does not vary the delay ({DELAY_KEY}) with the sensors' *_std keys "
                         f"or {INPUT_KEY}")
    return first["keys"], DELAY_KEY


def is_ablation(man):
    return factors(man)[0] == [INPUT_KEY]


def _sets(line):
    return dict(s.split("=", 1) for s in line["sets"])


def switching_of(line, base_scn):
    """'sign' or 'tanh' when the controller has a switching.type (the draw's, else the base's), else its law."""
    c = line["controller"]
    sets = _sets(line)
    key = f"controllers.{c}.switching.type"
    if key in sets and L.has_key(c, "switching.type"):
        return sets[key]
    sw = L.switching(base_scn, c)
    return "tanh" if sw.startswith("tanh") else sw


def _level(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return str(v)


def design(lines, man, base_scn, index="primary"):
    """{(controller, switching): [(first factor's level, delay, outcome of `index`)]}; a failed
    run is St.FAIL and stays in."""
    first, delay = factors(man)
    out = {}
    for ln in lines:
        s = _sets(ln)
        a = _level(s.get(first[0], L.get(base_scn, first[0], 0.0)))
        d = float(s.get(delay, L.get(base_scn, delay, 0.0)))
        v = St.outcome(ln["complete"], L.index(ln, index) if ln["complete"] else None)
        out.setdefault((ln["controller"], switching_of(ln, base_scn)), []).append((a, d, v))
    return out


def design_key(k):
    return (L.order_key(k[0]), k[1] != "tanh", k[1])


def listed(man, axis_keys):
    """A factor's `levels` (or `choice`) list in sweep.json, in its order."""
    item = _item(man, lambda ks: ks == axis_keys or axis_keys[0] in ks)
    return [_level(x) for x in item.get("levels") or item.get("choice") or []]


def levels_of(man, axis_keys, rows):
    """A factor's levels: numbers sorted, names in the sweep file's order; with every level drawn."""
    return St.level_order(set(listed(man, axis_keys)) | set(rows), [v for v in listed(man, axis_keys) if isinstance(v, str)])


def cell_text(c):
    if c is None:
        return "not drawn"
    med = "failed" if math.isinf(c["median"]) else L.fmt(c["median"], 3)
    return f"{med} ({c['failed']}/{c['n']})" if c["failed"] else f"{med} (n {c['n']})"


def cell_table(des, man, first_label, unit):
    """Rows (controller, switching, first factor's level), columns the delay levels."""
    first, delay = factors(man)
    all_rows = [r for rows in des.values() for r in rows]
    fl = levels_of(man, first, {a for a, _, _ in all_rows})
    dl = levels_of(man, [delay], {d for _, d, _ in all_rows})
    out = [f"| controller | switching | {first_label} | " + " | ".join(f"delay {L.fmt(d)} s" for d in dl) + " |",
           "|---|---|---|" + "---|" * len(dl)]
    for k in sorted(des, key=design_key):
        cm = St.cells(des[k])
        for a in fl:
            out.append(f"| {k[0]} | {k[1]} | {a if isinstance(a, str) else L.fmt(a)} | "
                       + " | ".join(cell_text(cm.get((a, d))) for d in dl) + " |")
    return out + ["", f"Each cell: the median of the primary index [{unit}] over every run of the cell, a failed run "
                  "ranked worst (\"failed\" when half or more failed), and (failed/n) or (n runs).", ""]


def effect_text(what, lo, hi, res, other, other_unit):
    """One main-effect sentence, or the reason there is none."""
    ratio, eff = res
    per = ", ".join(f"x{St.fmt_ratio(r)} at {other} {L.fmt(o) if not isinstance(o, str) else o}{other_unit}"
                    for o, r in eff)
    lo, hi = (v if isinstance(v, str) else L.fmt(v) for v in (lo, hi))
    if ratio is None:
        return (f"{what} {lo} to {hi}: no main-effect statement, the effect reverses with the {other} ({per})")
    if St.direction(ratio) == 0:
        # "no change" only where every simple effect is within the tolerance
        if all(St.direction(r) == 0 for _, r in eff):
            return (f"{what} {lo} to {hi}: within +-{L.pct(L.NEGLIGIBLE)} at every {other}, no change of practical "
                    f"size ({per})")
        return (f"{what} {lo} to {hi}: a median change of {100 * (ratio - 1):+.1f} %, yet beyond "
                f"+-{L.pct(L.NEGLIGIBLE)} at some {other} ({per})")
    beyond = sum(St.direction(r) != 0 for _, r in eff)
    where = "" if beyond == len(eff) else f"; beyond +-{L.pct(L.NEGLIGIBLE)} at {beyond} of {len(eff)} {other} levels"
    return f"{what} {lo} to {hi}: {L.change_phrase(ratio, 'the primary index')} (no {other} reverses it{where}: {per})"


def model_text(mod, p_holm, first_label):
    if mod is None:
        return "too few complete runs for the model"
    parts = [f"{name} F({mod[t][1]}, {mod['df_resid']}) = {mod[t][0]:.3g}, p {L.fnum(mod[t][2], 2)}" for t, name in
             (("a", first_label), ("b", "delay"), ("a:b", "interaction")) if t in mod]
    return (f"OLS of log(primary) on both factors and their interaction over the {mod['used']} complete runs "
            f"({mod['failed']} failed, in the table, not in the model): " + "; ".join(parts)
            + f"; interaction p Holm-corrected over this sweep's models {L.fnum(p_holm, 2)}")


def statements(des, first_label, ablation, order=None):
    """Per (controller, switching): the model and the two main effects (or why there is none);
    order: the first factor's levels when they are names (the sweep file's order)."""
    keys = sorted(des, key=design_key)
    models = {k: St.interaction_model(des[k]) for k in keys}
    holm = St.holm([m["a:b"][2] if m and "a:b" in m else None for m in models.values()])
    out = []
    for k, p_h in zip(keys, holm):
        cm = St.cells(des[k])
        n = sorted({c["n"] for c in cm.values()})
        fl = St.level_order({a for a, _ in cm}, order)
        dl = sorted({d for _, d in cm})
        lead = f"- {k[0]} ({k[1]}), {min(n)}-{max(n)} runs per cell" if len(n) > 1 else f"- {k[0]} ({k[1]}), {n[0]} runs per cell"
        a_txt = effect_text(first_label, fl[0], fl[-1], St.main_effect(cm, 0, order), "delay", " s")
        d_txt = effect_text("delay", f"{L.fmt(dl[0])} s", f"{L.fmt(dl[-1])} s", St.main_effect(cm, 1, None, order),
                            "observer input" if ablation else "noise level", "")
        out.append(f"{lead}: {a_txt}; {d_txt}. {model_text(models[k], p_h, first_label.split(' (')[0])}.")
    return out


def sign_statements(des):
    """sign against tanh for the same controller, cell by cell (ratio of the cell medians)."""
    out = []
    for c in sorted({k[0] for k in des}, key=L.order_key):
        if (c, "sign") not in des or (c, "tanh") not in des:
            continue
        s, t = St.cells(des[(c, "sign")]), St.cells(des[(c, "tanh")])
        rs = [St._median_ratio(s[k]["median"], t[k]["median"]) for k in sorted(set(s) & set(t))]
        dirs = [St.direction(r) for r in rs]
        out.append(f"- {c}, sign against tanh, primary index cell by cell ({len(rs)} cells): higher in {dirs.count(1)}, "
                   f"lower in {dirs.count(-1)}, within +-{L.pct(L.NEGLIGIBLE)} in {dirs.count(0)}"
                   + (f" (the median of the {len(rs)} cell ratios x{St.fmt_ratio(St.median_ratio_of(rs))})" if rs else "")
                   + ".")
    return out


def heat_layout(n, cell_rows, width):
    """(columns, rows, figure size) of n panels: two columns wide, up to 5 in a row (4 when more);
    one column, 2 in a row, each cell row 0.24 in tall (a two-line cell's text with room)."""
    if width == "two":
        ncol = n if n <= 5 else 4
        nrow = math.ceil(n / ncol)
        return ncol, nrow, (7.16, 0.7 + (1.9 if ncol == 4 else 1.6) * nrow)
    ncol = min(n, 2)
    nrow = math.ceil(n / ncol)
    return ncol, nrow, (3.5, 1.2 + nrow * (max(0.24 * cell_rows, 0.7) + 0.45))


def _heat_panel(ax, rows, norm, cmap, order):
    """One (controller, switching) panel: the cells' colours and texts; (first levels, delays)."""
    import numpy as np
    cm = St.cells(rows)
    fl = St.level_order({a for a, _ in cm}, order)
    dl = sorted({d for _, d in cm})
    grid = np.full((len(fl), len(dl)), np.nan)
    for i, a in enumerate(fl):
        for j, d in enumerate(dl):
            c = cm.get((a, d))
            if c and math.isfinite(c["median"]):
                grid[i, j] = max(1e3 * c["median"], norm.vmin)
    im = ax.pcolormesh(np.arange(len(dl) + 1) - 0.5, np.arange(len(fl) + 1) - 0.5, np.ma.masked_invalid(grid),
                       cmap=cmap, norm=norm)
    for i, a in enumerate(fl):
        for j, d in enumerate(dl):
            c = cm.get((a, d))
            if c is None:
                continue
            mm = 1e3 * c["median"]
            txt = ("failed" if math.isinf(mm) else (f"{mm:.0f}" if mm >= 100 else f"{mm:.2g}" if mm >= 0.01 else "<0.01")) + \
                (f"\n{c['failed']} f" if c["failed"] else "")
            light = math.isfinite(mm) and norm(max(mm, norm.vmin)) > 0.6
            ax.text(j, i, txt, ha="center", va="center", fontsize=7, color="black" if light else "white")
    return im, fl, dl


def heatmap(named, out, order=None, width="two"):
    """named: [(title, des, first_label)]; one figure per call: a panel per (controller,
    switching), first factor down, delay across, coloured by the cell's median primary index
    (log, shared scale), the value and failures written in each cell. Two columns wide (out);
    width "one": 3.5 in, two panels a row, the scale below (<stem>-1col beside out)."""
    import textwrap
    import plot_style as S
    from matplotlib.colors import LogNorm
    panels = [(t, k, des[k], fl) for t, des, fl in named for k in sorted(des, key=design_key)]
    # in mm: a cell holds "0.39" or "1100", not "0.00039"
    vals = [1e3 * c["median"] for _, _, rows, _ in panels for c in St.cells(rows).values() if math.isfinite(c["median"])]
    norm = LogNorm(max(min(vals), 1e-3), max(vals)) if vals else None
    cell_rows = max((len({a for a, _ in St.cells(rows)}) for _, _, rows, _ in panels), default=1)
    ncol, nrow, size = heat_layout(len(panels), cell_rows, width)
    fig, axes = S.plt.subplots(nrow, ncol, figsize=size, squeeze=False, sharex=True, sharey=True,
                               layout="constrained")
    cmap = S.plt.get_cmap("viridis").copy()
    im = None
    for ax, (title, k, rows, fl_label) in zip(axes.ravel(), panels):
        im, fl, dl = _heat_panel(ax, rows, norm, cmap, order)
        ax.set_xticks(range(len(dl)))
        ax.set_xticklabels([L.fmt(d) for d in dl], fontsize=7)
        ax.set_yticks(range(len(fl)))
        ax.set_yticklabels([a if isinstance(a, str) else L.fmt(a) for a in fl], fontsize=7)
        if ax in axes[-1]:
            ax.set_xlabel("delay [s]", fontsize=7)
        if ax is axes[ax.get_subplotspec().rowspan.start][0]:
            # one column: the label wrapped to a short panel's height
            ax.set_ylabel(fl_label if width == "two" else textwrap.fill(fl_label, 20), fontsize=7)
        ax.grid(False)
        ax.set_title(f"{k[0]} ({k[1] if len(k[1]) < 8 else 'own law'})", fontsize=8)
    for ax in axes.ravel()[len(panels):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        if not ax.get_visible():  # the panel above an empty slot keeps the delay axis' labels
            above = axes[nrow - 2][list(axes[-1]).index(ax)] if nrow > 1 else None
            if above is not None:
                above.xaxis.set_tick_params(labelbottom=True)
                above.set_xlabel("delay [s]", fontsize=7)
    if im is not None:
        cb = fig.colorbar(im, ax=axes.ravel().tolist(), **({"fraction": 0.02, "pad": 0.01} if width == "two" else
                                                            {"location": "bottom", "fraction": 0.03, "pad": 0.01,
                                                             "aspect": 30, "shrink": 0.8}))
        cb.set_label("median primary index [mm], log", fontsize=7)
        cb.ax.tick_params(labelsize=7)
    head = (named[0][0] if len(named) == 1 else "noise and delay") + " [mm]"
    note = "'<0.01': below 0.01 mm; 'n f': n runs failed"
    if width == "two":
        fig.suptitle(head + "\n" + note, fontsize=9)
    else:
        S.wrapped_title(fig, f"{head}; {note}".replace(" mm", "\u00a0mm"))  # a unit stays by its number
    S.save(fig, os.path.dirname(out) or ".", os.path.splitext(os.path.basename(out))[0] + ("-1col" if width == "one" else ""))


NOISE_LABEL = "noise std (each channel in its unit)"


def structure(base_scn):
    """'extended' when the base turns on either extension, else 'paper' (as the factorial names them)."""
    aligned = any(L.get(base_scn, f"controllers.{c['name']}.second_layer.heading_aligned", False) is True
                  for c in L._entries())
    return "extended" if aligned or (L.get(base_scn, "guidance.lateral_gain", 0) or 0) > 0 else "paper"


def describe(man):
    parts = []
    for v in man["vary"]:
        kind = next(d for d in ("uniform", "normal", "choice", "levels", "draw_index") if d in v)
        keys = f"`{v['keys'][0]}`" + (f" and {len(v['keys']) - 1} more keys" if len(v["keys"]) > 1 else "")
        what = {"levels": "levels", "draw_index": "draw index from", "choice": "drawn from"}.get(kind, kind)
        parts.append(f"{keys} {what} {v[kind]}")
    return "; ".join(parts)


def sweep_lines(man, base_scn, lines, fig_path, fig_rel):
    ablation = is_ablation(man)
    first_label = "observer input" if ablation else NOISE_LABEL
    des = design(lines, man, base_scn)
    users = L.observer_users([(c, base_scn) for c in man.get("controllers") or [k[0] for k in des]])
    role = ("the observer ablation: every controller with the FTDO, fed the commanded or the applied torque"
            if ablation else
            ("the controlled comparison: every controller with the FTDO" if len(users) == len({k[0] for k in des})
             else f"as published: only {', '.join(users) or 'no controller'} uses the FTDO, so law and observer are "
                  "confounded here"))
    out = [f"### `{man['sweep']}`: {structure(base_scn)} structure, {role}", "",
           f"Base `{man['base']}`, {man['draws']} draws (seed {man['seed']}), plants {', '.join(man['plants'])}; fixed sets "
           f"{man['sets'] or 'none'}; sweep.json: {describe(man)}. Observer used by (resolved base): "
           f"{', '.join(users) or 'none'}.", ""]
    out += cell_table(des, man, first_label, "m")
    order = [v for v in listed(man, factors(man)[0]) if isinstance(v, str)]
    out += statements(des, first_label, ablation, order) + sign_statements(des) + [""]
    if fig_path:
        for width in ("two", "one"):
            heatmap([(f"{man['sweep']} ({structure(base_scn)} structure): median primary index per cell", des, first_label)],
                    fig_path, order, width)
        rel = os.path.splitext(fig_rel)[0]
        out += [f"![{man['sweep']}: median primary index per cell]({fig_rel})",
                f"([PDF]({rel}.pdf), [one column]({rel}-1col.pdf))", ""]
    return out


def section(sweeps, fig_dir, fig_rel_dir):
    """sweeps: [(sweep.json, resolved base scenario, results.jsonl lines)]. Draws one heat map per
    sweep into fig_dir (linked under fig_rel_dir) and returns the section's lines."""
    out = ["## Noise and delay", "",
           "The paper feeds every controller the exact state and applies its torques at once. These sweeps add "
           "Gaussian sensor noise (one standard deviation on position [m], heading [rad], each velocity component "
           "[m/s] and yaw rate [rad/s]) and a control-to-torque delay as a full factorial (every cell the same number "
           "of runs, each run its own noise seed), with the paper's sign switching beside tanh for every controller "
           "that has the choice. The controller and the FTDO see the measurement; the indices are on the true state. "
           "A main effect (lowest to highest level) is stated only where it points the same way at every level of "
           f"the other factor (beyond +-{L.pct(L.NEGLIGIBLE)}); otherwise the simple effects are given instead. "
           "Which sweep is the controlled comparison of the laws under delay: the one where every controller has the "
           "FTDO (the extended structure); in the paper-structure sweep only the proposed controller has it.", ""]
    for man, base_scn, lines in sweeps:
        stem = man["sweep"]
        out += sweep_lines(man, base_scn, lines, os.path.join(fig_dir, stem + ".png") if fig_dir else None,
                           f"{fig_rel_dir}/{stem}.png")
    return out


def load(sweep_dir):
    """(sweep.json, results.jsonl lines) of a sweep directory (report_lib.load_sweep)."""
    man, lines = L.load_sweep(sweep_dir)
    factors(man)
    return man, lines
