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


def groups(lines, man, base_scn):
    """{(controller, switching, factor, level): [line]} for factor 'noise' and 'delay'; each line in
    one group per factor (the other factor mixed in, every level of it equally likely)."""
    noise_keys, delay_key = factors(man)
    out = {}
    for ln in lines:
        s = _sets(ln)
        sw = switching_of(ln, base_scn)
        for factor, key in (("noise", noise_keys[0]), ("delay", delay_key)):
            level = float(s.get(key, L.get(base_scn, key, 0.0)))
            out.setdefault((ln["controller"], sw, factor, level), []).append(ln)
    return out


def summarise(lines):
    """Medians with bootstrap 95 % CIs of the per-draw RMSE sum and of the chattering index over
    the complete runs, and the failure count."""
    ok = [x for x in lines if x["complete"]]
    res = {"draws": len(lines), "failed": len(lines) - len(ok)}
    for name, vals in (("rmse", [L.line_sum(x) for x in ok]), ("chattering", [x["chattering"] for x in ok])):
        vals = [v for v in vals if v is not None and math.isfinite(v)]
        res[name] = L.median(vals)
        res[name + "_ci"] = L.bootstrap_median_ci(vals) if len(vals) > 1 else None
    return res


def curves(lines, man, base_scn):
    """{(controller, switching, factor): [(level, summary)] by level}."""
    out = {}
    for (c, sw, factor, level), ls in groups(lines, man, base_scn).items():
        out.setdefault((c, sw, factor), []).append((level, summarise(ls)))
    for v in out.values():
        v.sort(key=lambda p: p[0])
    return out


def curve_key(k):
    return (L.order_key(k[0]), k[1] != "tanh", k[1])


def _ci(s, name):
    ci = s[name + "_ci"]
    return f"{L.fnum(s[name])} [{L.fnum(ci[0])}, {L.fnum(ci[1])}]" if ci else L.fnum(s[name])


def table(cur, factor, unit):
    keys = sorted((k for k in cur if k[2] == factor), key=curve_key)
    if not keys:
        return []
    levels = [lv for lv, _ in cur[keys[0]]]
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


def growth_statements(cur, factor, what):
    """Per curve: the change of each index from the lowest to the highest level (ratio of medians)."""
    out = []
    for k in sorted((k for k in cur if k[2] == factor), key=curve_key):
        lo, hi = cur[k][0], cur[k][-1]
        parts = []
        for name, label in (("rmse", "RMSE sum"), ("chattering", "chattering")):
            r = L.ratio(hi[1][name], lo[1][name])
            parts.append(L.change_phrase(r, f"the {label}") if r is not None else f"the {label} not comparable")
        out.append(f"- {k[0]} ({k[1]}), {what} {L.fmt(lo[0])} to {L.fmt(hi[0])}: " + "; ".join(parts) + ".")
    return out


def sign_statements(cur):
    """sign against tanh for the same controller at each noise level: ratio of the chattering medians."""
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


def plot(sweeps, out, colours):
    """sweeps: [(name, curves)]; rows: sweeps; columns: RMSE and chattering against noise and delay."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = (("noise", "rmse", "noise std (m, rad, m/s, rad/s)", "RMSE x + y + theta"),
              ("delay", "rmse", "delay [s]", "RMSE x + y + theta"),
              ("noise", "chattering", "noise std (m, rad, m/s, rad/s)", "chattering [N m/s]"),
              ("delay", "chattering", "delay [s]", "chattering [N m/s]"))
    fig, axes = plt.subplots(len(sweeps), len(panels), figsize=(18, 4.2 * len(sweeps)), squeeze=False)
    for row, (name, cur) in zip(axes, sweeps):
        for ax, (factor, index, xlabel, ylabel) in zip(row, panels):
            for k in sorted((k for k in cur if k[2] == factor), key=curve_key):
                pts = [(lv, s) for lv, s in cur[k] if s[index] is not None]
                if not pts:
                    continue
                x = [lv for lv, _ in pts]
                y = [s[index] for _, s in pts]
                ls = "--" if k[1] == "sign" else "-"
                ax.plot(x, y, ls, marker="o", ms=3, color=colours.get(k[0], "0.5"), label=f"{k[0]} ({k[1]})")
                lo = [s[index + "_ci"][0] if s[index + "_ci"] else s[index] for _, s in pts]
                hi = [s[index + "_ci"][1] if s[index + "_ci"] else s[index] for _, s in pts]
                ax.fill_between(x, lo, hi, color=colours.get(k[0], "0.5"), alpha=0.15, lw=0)
            ax.set_yscale("log")
            ax.set_xlabel(xlabel, fontsize=8)
            ax.set_ylabel(f"{ylabel}, median, log scale", fontsize=8)
            ax.set_title(name, fontsize=9)
            ax.grid(alpha=0.3)
        row[0].legend(fontsize=6, ncol=2)
    fig.suptitle("Noise and delay: median over complete runs with bootstrap 95 % CI (band); dashed: sign switching",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(out, dpi=80, metadata={"Software": None})
    plt.close(fig)


def structure(base_scn):
    """'extended' when the base turns on either extension, else 'paper' (as the factorial names them)."""
    aligned = any(L.get(base_scn, f"controllers.{c['name']}.second_layer.heading_aligned", False) is True
                  for c in L._entries())
    return "extended" if aligned or (L.get(base_scn, "guidance.lateral_gain", 0) or 0) > 0 else "paper"


def section(sweeps, fig_path, fig_rel, colours):
    """sweeps: [(sweep.json, resolved base scenario, results.jsonl lines)]. Draws the figure at
    fig_path (linked as fig_rel) and returns the section's lines."""
    out = ["## Noise and delay", "",
           "The paper feeds every controller the exact state and applies its torques at once. These sweeps add "
           "Gaussian sensor noise (one standard deviation on position [m], heading [rad], each velocity component "
           "[m/s] and yaw rate [rad/s]) and a control-to-torque delay, both drawn per draw from a few levels, with "
           "the paper's sign switching or tanh drawn too for every controller that has the choice. Each level's "
           "statistics are over the draws at that level, the other factor's levels mixed in (each equally likely). "
           "The controller and the FTDO see the measurement; the indices are on the true state; chattering is the "
           "total variation of the commanded (saturated) wheel torques per second. Median over complete runs with a "
           f"bootstrap 95 % CI ({L.BOOT_N} resamples, seed {L.BOOT_SEED}).", ""]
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
        plot(named, fig_path, colours)
        out += [f"![RMSE and chattering against noise level and delay]({fig_rel})", ""]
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
