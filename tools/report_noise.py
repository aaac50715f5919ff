"""The report's "noise and delay" section and its figure, from `wmr sweep` directories of
configs/sweeps/noise-delay*.yaml: every controller under sensor noise and actuation delay, with
the paper's sign switching beside tanh. Called by tools/report.py (`--noise DIR ...`); pure
except for the figure it draws. Thresholds: tools/report_lib.py."""
import math
import os

import report_lib as L

NOISE_PREFIX = "sensors."   # the noise level: the value of the vary item over the sensors' *_std keys
DELAY_KEY = "actuation.delay"


def factors(man):
    """(noise keys, delay key) that the sweep varies; ValueError if it varies neither."""
    noise = next((v["keys"] for v in man["vary"] if all(k.startswith(NOISE_PREFIX) and k.endswith("_std")
                                                         for k in v["keys"])), None)
    delay = next((DELAY_KEY for v in man["vary"] if DELAY_KEY in v["keys"]), None)
    if not noise or not delay:
        raise ValueError(f"sweep {man['sweep']} does not vary both the sensors' *_std keys and {DELAY_KEY}")
    return noise, delay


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


def cells(lines, man, base_scn):
    """{(controller, switching): {(noise level, delay): [line]}}."""
    noise_keys, delay_key = factors(man)
    out = {}
    for ln in lines:
        s = _sets(ln)
        level = tuple(float(s.get(k, L.get(base_scn, k, 0.0))) for k in (noise_keys[0], delay_key))
        out.setdefault((ln["controller"], switching_of(ln, base_scn)), {}).setdefault(level, []).append(ln)
    return out


def balanced_mean(groups):
    """The mean of the groups' means, and its bootstrap 95 % CI (each group resampled on its own;
    resamples and seed of report_lib); (None, None) without a group."""
    import numpy as np
    groups = [np.asarray(g, dtype=float) for g in groups if g]
    if not groups:
        return None, None
    rng = np.random.default_rng(L.BOOT_SEED)
    boot = sum(g[rng.integers(0, len(g), size=(L.BOOT_N, len(g)))].mean(axis=1) for g in groups) / len(groups)
    point = sum(float(g.mean()) for g in groups) / len(groups)
    return point, tuple(float(q) for q in np.percentile(boot, [2.5, 97.5]))


INDICES = (("rmse", L.line_sum), ("chattering", lambda x: x["chattering"]))


def summarise(by_other, n_levels):
    """by_other: {level of the other factor: [line]}. The main effect at this level: each index
    averaged over the complete runs of each level of the other factor, then over those levels
    (so a level the draws happened to favour weighs no more), with its CI; the failures; and how
    many of the other factor's n_levels levels (the sweep's design) had a complete run."""
    every = [x for ls in by_other.values() for x in ls]
    res = {"draws": len(every), "failed": sum(1 for x in every if not x["complete"]), "levels": n_levels}
    for name, value in INDICES:
        groups = [[v for v in (value(x) for x in ls if x["complete"]) if v is not None and math.isfinite(v)]
                  for ls in by_other.values()]
        res[name], res[name + "_ci"] = balanced_mean(groups)
        res[name + "_levels"] = sum(1 for g in groups if g)
    return res


def design_levels(man, cell_map):
    """(noise levels, delay levels) of the sweep's design: a factor's `choice` list in sweep.json,
    else every level drawn for any controller."""
    noise_keys, delay_key = factors(man)
    out = []
    for axis, key in enumerate((noise_keys[0], delay_key)):
        item = next(v for v in man["vary"] if key in v["keys"])
        seen = {level[axis] for by_level in cell_map.values() for level in by_level}
        out.append(set(float(x) for x in item["choice"]) | seen if "choice" in item else seen)
    return out


def curves(lines, man, base_scn):
    """{(controller, switching, factor): [(level, summary)] by level}, factor 'noise' or 'delay'."""
    out = {}
    cell_map = cells(lines, man, base_scn)
    design = design_levels(man, cell_map)
    for (c, sw), by_level in cell_map.items():
        for factor, axis in (("noise", 0), ("delay", 1)):
            split = {}
            for level, ls in by_level.items():
                split.setdefault(level[axis], {}).setdefault(level[1 - axis], []).extend(ls)
            out[(c, sw, factor)] = sorted((lv, summarise(other, len(design[1 - axis]))) for lv, other in split.items())
    return out


def curve_key(k):
    return (L.order_key(k[0]), k[1] != "tanh", k[1])


def _ci(s, name):
    ci = s[name + "_ci"]
    gaps = "" if s[name + "_levels"] == s["levels"] else f" ({s[name + '_levels']} of {s['levels']} levels)"
    return (f"{L.fnum(s[name])} [{L.fnum(ci[0])}, {L.fnum(ci[1])}]" if ci else L.fnum(s[name])) + gaps


def table(cur, factor, unit):
    keys = sorted((k for k in cur if k[2] == factor), key=curve_key)
    if not keys:
        return []
    levels = sorted({lv for k in keys for lv, _ in cur[k]})  # every curve's, not the first's
    head = " | ".join(f"{L.fmt(lv)} {unit}" for lv in levels)
    out = [f"| controller | switching | index | {head} | failed |",
           "|---|---|---|" + "---|" * len(levels) + "---|"]
    for k in keys:
        pts = dict(cur[k])
        for name, label in (("rmse", "RMSE sum"), ("chattering", "chattering [N m/s]")):
            cells = " | ".join(_ci(pts[lv], name) if lv in pts else "" for lv in levels)
            fails = sum(pts[lv]["failed"] for lv in pts)
            out.append(f"| {k[0]} | {k[1]} | {label} | {cells} | {fails} of {sum(pts[lv]['draws'] for lv in pts)} |")
    return out + [""]


def _resolved(a, b, name):
    """Whether the CIs of two summaries are apart."""
    ca, cb = a[name + "_ci"], b[name + "_ci"]
    return bool(ca and cb and (ca[1] < cb[0] or cb[1] < ca[0]))


def growth_statements(cur, factor, what):
    """Per curve: the change of each index from the lowest to the highest level (ratio of the
    main effects), and whether their CIs are apart."""
    out = []
    for k in sorted((k for k in cur if k[2] == factor), key=curve_key):
        lo, hi = cur[k][0], cur[k][-1]
        parts = []
        for name, label in (("rmse", "RMSE sum"), ("chattering", "chattering")):
            r = L.ratio(hi[1][name], lo[1][name])
            if r is None:
                parts.append(f"the {label} not comparable")
                continue
            parts.append(L.change_phrase(r, f"the {label}") + (" (CIs apart)" if _resolved(lo[1], hi[1], name)
                                                                else " (CIs overlap: not resolved)"))
        out.append(f"- {k[0]} ({k[1]}), {what} {L.fmt(lo[0])} to {L.fmt(hi[0])}: " + "; ".join(parts) + ".")
    return out


def sign_statements(cur):
    """sign against tanh for the same controller at each noise level: ratios of the main effects."""
    out = []
    for c in sorted({k[0] for k in cur}, key=L.order_key):
        if (c, "sign", "noise") not in cur or (c, "tanh", "noise") not in cur:
            continue
        tanh = dict(cur[(c, "tanh", "noise")])
        ratios = [(lv, L.ratio(s["chattering"], tanh[lv]["chattering"]), L.ratio(s["rmse"], tanh[lv]["rmse"]))
                  for lv, s in cur[(c, "sign", "noise")] if lv in tanh]
        out.append(f"- {c}, sign against tanh, by noise level: chattering x "
                   + ", ".join(f"{L.xf(r) if r is not None else 'n/a'} at {L.fmt(lv)}" for lv, r, _ in ratios)
                   + "; RMSE sum x " + ", ".join(f"{L.xf(q) if q is not None else 'n/a'}" for _, _, q in ratios) + ".")
    return out


def plot(sweeps, out, styles):
    """sweeps: [(name, curves)]; rows: sweeps; columns: RMSE and chattering against noise and delay.
    A controller keeps its colour and marker from the shared style; tanh solid, sign dotted."""
    import plot_style as S
    panels = (("noise", "rmse", "noise std (m, rad, m/s, rad/s)", "RMSE x + y + theta"),
              ("delay", "rmse", "delay [s]", "RMSE x + y + theta"),
              ("noise", "chattering", "noise std (m, rad, m/s, rad/s)", "chattering [N m/s]"),
              ("delay", "chattering", "delay [s]", "chattering [N m/s]"))
    fig, axes = S.plt.subplots(len(sweeps), len(panels), figsize=(15, 3.6 * len(sweeps) + 0.9), squeeze=False)
    handles = {}
    for row, (name, cur) in zip(axes, sweeps):
        for ax, (factor, index, xlabel, ylabel) in zip(row, panels):
            for k in sorted((k for k in cur if k[2] == factor), key=curve_key):
                pts = [(lv, s) for lv, s in cur[k] if s[index] is not None]
                if not pts:
                    continue
                x = [lv for lv, _ in pts]
                kw = dict(styles.get(k[0], {"color": "0.5", "marker": "o", "lw": 1.0}))
                kw.update(ls=":" if k[1] == "sign" else "-", markersize=3.6, markeredgewidth=0.9,
                          markerfacecolor="white" if k[1] == "sign" else kw["color"])
                h, = ax.plot(x, [s[index] for _, s in pts], label=f"{k[0]} ({k[1]})", **kw)
                handles.setdefault(k[:2], h)
                lo = [s[index + "_ci"][0] if s[index + "_ci"] else s[index] for _, s in pts]
                hi = [s[index + "_ci"][1] if s[index + "_ci"] else s[index] for _, s in pts]
                ax.fill_between(x, lo, hi, color=kw["color"], alpha=0.15, lw=0)
            ax.set_yscale("log")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(f"{ylabel}, log scale")
            ax.set_title(name)
    keys = sorted(handles, key=curve_key)
    S.finish(fig, [handles[k] for k in keys], [f"{k[0]} ({k[1]})" for k in keys],
             "Noise and delay: main effect (mean over the other factor's levels), bootstrap 95 % CI as band; "
             "solid: tanh, dotted with open markers: sign switching", ncol=min(len(keys), 8))
    S.save(fig, os.path.dirname(out) or ".", os.path.splitext(os.path.basename(out))[0])


def structure(base_scn):
    """'extended' when the base turns on either extension, else 'paper' (as the factorial names them)."""
    aligned = any(L.get(base_scn, f"controllers.{c['name']}.second_layer.heading_aligned", False) is True
                  for c in L._entries())
    return "extended" if aligned or (L.get(base_scn, "guidance.lateral_gain", 0) or 0) > 0 else "paper"


def section(sweeps, fig_path, fig_rel, styles):
    """sweeps: [(sweep.json, resolved base scenario, results.jsonl lines)]. Draws the figure at
    fig_path (linked as fig_rel) and returns the section's lines."""
    out = ["## Noise and delay", "",
           "The paper feeds every controller the exact state and applies its torques at once. These sweeps add "
           "Gaussian sensor noise (one standard deviation on position [m], heading [rad], each velocity component "
           "[m/s] and yaw rate [rad/s]) and a control-to-torque delay, both drawn per draw from a few levels, with "
           "the paper's sign switching or tanh drawn too for every controller that has the choice. The two factors are "
           "crossed; each level's value is its main effect: the mean over the complete runs at each level of the other "
           "factor, averaged over those levels (a level is flagged when some of the other factor's levels had no "
           "complete run). "
           "The controller and the FTDO see the measurement; the indices are on the true state; chattering is the "
           "total variation of the commanded (saturated) wheel torques per second. In brackets: a bootstrap 95 % CI "
           f"(each cell resampled on its own, {L.BOOT_N} resamples, seed {L.BOOT_SEED}); failed runs are counted "
           "apart. A change is called resolved when the CIs of the two levels are apart.", ""]
    named = []
    for man, base_scn, lines in sweeps:
        cur = curves(lines, man, base_scn)
        name = f"{man['sweep']} ({structure(base_scn)} structure)"
        named.append((name, cur))
        out += [f"### `{man['sweep']}`: {structure(base_scn)} structure", "",
                f"Base `{man['base']}`, {man['draws']} draws (seed {man['seed']}), plants {', '.join(man['plants'])}; "
                f"fixed sets {man['sets'] or 'none'}; drawn (sweep.json): "
                + "; ".join(f"`{v['keys'][0]}`" + (f" and {len(v['keys']) - 1} more keys" if len(v['keys']) > 1 else "")
                            + f" {next(d for d in ('uniform', 'normal', 'choice') if d in v)} "
                            + str(v[next(d for d in ('uniform', 'normal', 'choice') if d in v)]) for v in man["vary"])
                + ".", "", "Against the noise level:", ""]
        out += table(cur, "noise", "") + ["Against the delay:", ""] + table(cur, "delay", "s")
        out += growth_statements(cur, "noise", "noise std") + growth_statements(cur, "delay", "delay [s]")
        out += sign_statements(cur) + [""]
    if named and fig_path:
        plot(named, fig_path, styles)
        out += [f"![RMSE and chattering against noise level and delay]({fig_rel})",
                f"([PDF]({os.path.splitext(fig_rel)[0]}.pdf))", ""]
    return out


def load(sweep_dir):
    """(sweep.json, results.jsonl lines) of a sweep directory."""
    import json
    with open(os.path.join(sweep_dir, "sweep.json")) as f:
        man = json.load(f)
    with open(os.path.join(sweep_dir, "results.jsonl")) as f:
        lines = [json.loads(x) for x in f if x.strip()]
    factors(man)
    return man, lines
