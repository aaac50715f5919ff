#!/usr/bin/python3
"""The report's section on the zoo of robots (models/robots/, configs/examples/robots/): per
robot, the ranking of the controllers on each plant and the gap between the plants, split into
what the centre-of-mass offset explains and what contact does. Reads a `wmr compare` directory
of the zoo's scenarios on both plants; every number and sentence is computed here (thresholds
below).

    /usr/bin/python3 tools/report_robots.py COMPARE_DIR [--wmr build/wmr]   # prints the section

    import report_robots
    lines = report_robots.section(compare_dir, order=controller_names)     # markdown lines

Index: the primary index of metrics.json ("primary": {"name", "unit", "value"}) when the runs
have one, else the whole-run Euclidean position RMSE sqrt(RMSE_x^2 + RMSE_y^2) [m]; the heading
RMSE [rad] is shown beside it, never summed with it. A robot's score for a controller is the
mean of its index over the robot's scenarios (all of one robot share one scale); a controller
with an incomplete run ranks after every complete one.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_lib as L  # noqa: E402
import report_stats as St  # noqa: E402
import wmr_list  # noqa: E402

NEGLIGIBLE = 0.05  # a share of the gap within +- 5 % is "almost none"
PLANTS = ("analytic", "mujoco")


# ---------------------------------------------------------------- reading

def _csv(path):
    if not os.path.exists(path):
        return []
    import tool_output
    try:
        with tool_output.open_regular(path, newline="") as f:
            return list(csv.DictReader(f))
    except (OSError, ValueError, csv.Error) as e:
        raise L.InputError(f"{path}: cannot read it ({e})")


def load(d):
    """Runs {(scenario, plant, controller): {"metrics", "scn"}} of the two plants (the runs
    table.csv lists: report_lib.load_compare) and the two gap tables."""
    runs = {k: r for k, r in L.load_compare(d).items() if k[1] in PLANTS and r["scn"] is not None}
    return runs, _csv(os.path.join(d, "gap.csv")), _csv(os.path.join(d, "gap-offset.csv"))


def robot_of(scn):
    """The robot a scenario runs: its model file's name (the built-in model: wmr3)."""
    model = L.get(scn, "plant.model", "") or "wmr3.xml"
    return os.path.splitext(os.path.basename(model))[0]


def index(m):
    """(value, name, unit) of a run's ranking index; value None when the run has none."""
    p = m.get("primary")
    if isinstance(p, dict) and "value" in p:
        return p["value"], p.get("name", "primary index"), p.get("unit", "")
    ax = m["axes"]
    return math.hypot(ax["x"]["rmse"], ax["y"]["rmse"]), "position RMSE", "m"


# ---------------------------------------------------------------- pure parts

def robots(runs):
    """{robot: {"scenarios": [...], "params": robot section of a scenario.yaml}}, sorted."""
    out = {}
    for (sc, _, _), r in sorted(runs.items()):
        e = out.setdefault(robot_of(r["scn"]), {"scenarios": [], "params": L.get(r["scn"], "robot", {})})
        if sc not in e["scenarios"]:
            e["scenarios"].append(sc)
    return dict(sorted(out.items()))


def ranking(runs, scenarios, plant, order):
    """[(controller, mean index, mean heading RMSE, status)] best first; status "" for a
    controller whose runs all finished with an index, else why it ranks last."""
    rows = []
    for c in order:
        cells = [runs.get((sc, plant, c)) for sc in scenarios]
        if any(x is None for x in cells):
            continue
        ms = [x["metrics"] for x in cells]
        vals = [index(m)[0] for m in ms]
        status = ("did not finish" if not all(m["complete"] for m in ms) else
                  "no index" if any(v is None for v in vals) else "")
        score = sum(vals) / len(vals) if not status else math.inf
        heading = sum(m["axes"]["theta"]["rmse"] for m in ms) / len(ms)
        rows.append((c, score, heading, status))
    return sorted(rows, key=lambda r: (r[3] != "", r[1]))  # stable: ties keep the display order


def gaps(gap_rows, offset_rows, scenarios):
    """[(paper position gap, offset position gap, paper heading gap, offset heading gap)] per
    scenario and controller; without an offset both models are the paper's."""
    by = {(r["scenario"], r["controller"]): r for r in offset_rows}
    out = []
    for r in gap_rows:
        if r["scenario"] not in scenarios:
            continue
        o = by.get((r["scenario"], r["controller"]))
        pos = math.hypot(float(r["gap_x"]), float(r["gap_y"]))
        head = float(r["gap_theta"])
        if o:
            out.append((math.hypot(float(o["paper_gap_x"]), float(o["paper_gap_y"])), pos,
                        float(o["paper_gap_theta"]), head))
        else:
            out.append((pos, pos, head, head))
    return out


def median(v):
    v = sorted(v)
    n = len(v)
    return None if n == 0 else (v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2]))


def explained(paper, offset):
    """The share of the paper model's gap the offset explains: 1 - offset / paper."""
    return None if paper <= 0 else 1 - offset / paper


def pct(frac):
    """A share as a whole percentage, without a negative zero."""
    return f"{round(100 * frac) + 0:.0f} %"


def share_phrase(share, d):
    """What the offset d does to the paper model's gap, from the median share it explains."""
    if share is None:
        return "cannot be split (no gap)"
    if abs(d) < 1e-3:
        return f"is too small to explain any of it (|d| < 1 mm; median share {pct(share)})"
    if abs(share) < NEGLIGIBLE:
        return f"explains almost none of it (median share {pct(share)})"
    if share < 0:
        return f"moves the analytic model further from MuJoCo (median share {pct(share)})"
    return f"explains a median {pct(share)} of it"


def mean_ref_speed(d, sc, runs):
    """Mean reference speed of a scenario [m/s], from a run's timeseries (xd, yd)."""
    for (s, p, c) in sorted(runs):
        if s != sc:
            continue
        path = os.path.join(d, s, p, c, "timeseries.csv")
        if not os.path.exists(path):
            continue
        rows = _csv(path)
        length = sum(math.hypot(float(b["xd"]) - float(a["xd"]), float(b["yd"]) - float(a["yd"]))
                     for a, b in zip(rows, rows[1:]))
        span = float(rows[-1]["t"]) - float(rows[0]["t"])
        return length / span if span > 0 else None
    return None


# ---------------------------------------------------------------- the section

def robot_table(d, zoo, runs):
    out = ["| robot | scenarios | mass [kg] | yaw inertia [kg m^2] | wheel radius [m] | half track [m] | "
           "centre of mass ahead of the axle d [m] | torque limit [N m] | mean reference speed [m/s] |",
           "|---|---|---|---|---|---|---|---|---|"]
    for name, e in zoo.items():
        p = e["params"]
        speeds = [v for v in (mean_ref_speed(d, sc, runs) for sc in e["scenarios"]) if v is not None]
        out.append(f"| {name} | {', '.join(e['scenarios'])} | {L.fmt(p.get('mass'))} | {L.fmt(p.get('inertia'))} | "
                   f"{L.fmt(p.get('wheel_radius'))} | {L.fmt(p.get('half_track'))} | {L.fmt(p.get('com_offset', 0.0))} | "
                   f"{L.fmt(p.get('torque_limit'))} | {L.fmt(sum(speeds) / len(speeds)) if speeds else 'n/a'} |")
    return out


def ranking_section(zoo, runs, order):
    name_unit = index_name_unit(runs)
    out = [f"Ranking by {name_unit[0]} [{name_unit[1]}], the mean over each robot's scenarios (heading RMSE "
           "[rad] in brackets, not part of the ranking); a controller with a run that did not finish, or without the "
           f"index, ranks last; '=': a tie with the one before it (within {L.pct(L.TIE_REL)} or "
           f"{L.fmt(L.TIE_ABS.get(name_unit[1], 0.0))} {name_unit[1]}):", "",
           "| robot | plant | " + " | ".join(str(i + 1) for i in range(len(order))) + " |",
           "|---|---|" + "---|" * len(order)]
    leaders, tied = {}, {}
    unit = name_unit[1]
    for name, e in zoo.items():
        for p in PLANTS:
            rows = ranking(runs, e["scenarios"], p, order)
            if not rows:
                continue
            leaders[(name, p)] = [r[0] for r in rows]
            # tied[i]: row i ties with row i - 1 (both complete, within the declared tolerance)
            tie = [i > 0 and not st and not rows[i - 1][3] and St.compare(v, rows[i - 1][1], unit) == 0
                   for i, (_, v, _, st) in enumerate(rows)]
            tied[(name, p)] = tie
            cells = [f"{c} ({st})" if st else f"{'= ' if t else ''}{c} {L.fmt(v, 3)} ({L.fmt(h, 3)})"
                     for (c, v, h, st), t in zip(rows, tie)]
            out.append(f"| {name} | {p} | " + " | ".join(cells) + " |")
    out.append("")
    for name in zoo:
        a, m = leaders.get((name, "analytic")), leaders.get((name, "mujoco"))
        if not a or not m:
            continue
        same = "the same order on both plants" if a == m else (
            f"first {a[0]} on the analytic plant, {m[0]} on MuJoCo" if a[0] != m[0] else
            f"first {a[0]} on both plants, the order below it changes")
        ref = L.REFERENCE
        pos = ""
        if ref in m:
            i, tie = m.index(ref), tied[(name, "mujoco")]
            with_ = [m[i - 1]] * bool(tie[i]) + [m[i + 1]] * (i + 1 < len(m) and tie[i + 1])
            pos = f"; {ref} ranks {i + 1} of {len(m)} on MuJoCo" + (f" (tied with {', '.join(with_)})" if with_ else "")
        out.append(f"- {name}: {same}{pos}.")
    orders = {n: leaders[(n, "mujoco")] for n in zoo if (n, "mujoco") in leaders}
    firsts = sorted({o[0] for o in orders.values()})
    if len(orders) > 1 and len({tuple(o) for o in orders.values()}) == 1:
        out.append("- On MuJoCo the order is the same on every robot.")
    elif len(firsts) == 1 and len(orders) > 1:
        moved = sorted({c for o in orders.values() for i, c in enumerate(o) if any(p.index(c) != i for p in orders.values())})
        out.append(f"- On MuJoCo the same controller, {firsts[0]}, ranks first on every robot; the order below it "
                   f"changes with the robot ({', '.join(moved)} change places).")
    elif len(firsts) > 1:
        out.append(f"- On MuJoCo the first place changes with the robot ({', '.join(firsts)}): a verdict on one "
                   "robot does not carry over to the others.")
    return out


def gap_section(zoo, gap_rows, offset_rows):
    out = ["Plant gap: the RMS difference between the MuJoCo and analytic trajectories of the same controller "
           "and scenario (position: sqrt(gap_x^2 + gap_y^2) [m]; heading [rad]); the median over the robot's "
           "scenarios and controllers. Paper model: eq. (5), the centre of mass on the axle; offset model: the "
           "analytic plant with the robot's d (models/README.md). Explained: the median of 1 - offset gap / "
           "paper gap.", "",
           "| robot | d [m] | position gap, paper model [m] | offset model [m] | explained | heading gap, paper "
           "model [rad] | offset model [rad] | explained | pairs |",
           "|---|---|---|---|---|---|---|---|---|"]
    summary = []
    for name, e in zoo.items():
        g = gaps(gap_rows, offset_rows, e["scenarios"])
        if not g:
            continue
        d = float(e["params"].get("com_offset", 0.0))
        pos_share = median([s for s in (explained(a, b) for a, b, _, _ in g) if s is not None])
        head_share = median([s for s in (explained(c, dd) for _, _, c, dd in g) if s is not None])
        med = [median([x[i] for x in g]) for i in range(4)]
        out.append(f"| {name} | {L.fmt(d)} | {L.fmt(med[0])} | {L.fmt(med[1])} | "
                   f"{pct(pos_share) if pos_share is not None else '-'} | {L.fmt(med[2])} | {L.fmt(med[3])} | "
                   f"{pct(head_share) if head_share is not None else '-'} | {len(g)} |")
        summary.append((name, d, med, pos_share))
    out.append("")
    for name, d, med, share in summary:
        out.append(f"- {name}: the position gap of the paper model is {L.fmt(med[0])} m; the offset "
                   f"(d = {L.fmt(d)} m) {share_phrase(share, d)}.")
    if len(summary) > 1:
        lo = min(summary, key=lambda s: s[2][1])
        hi = max(summary, key=lambda s: s[2][1])
        out.append(f"- With the offset in the analytic model, the remaining position gap (what both analytic "
                   f"models neglect: wheel spin inertia, the casters, soft contact; models/README.md) ranges from "
                   f"{L.fmt(lo[2][1])} m ({lo[0]}) to {L.fmt(hi[2][1])} m ({hi[0]}).")
    return out


def index_name_unit(runs):
    """(name, unit) of the ranking index, from the first run that has metrics."""
    return next((index(r["metrics"])[1:] for r in runs.values() if r.get("metrics")), ("position RMSE", "m"))


def present(runs, order):
    """The controllers of `order` (default: every one, sorted) that have runs here."""
    if order is None:
        order = sorted({c for (_, _, c) in runs})
    return [c for c in order if any(k[2] == c for k in runs)]


def headline(compare_dir, order=None):
    """The verdict's line on the robots: who ranks first on each robot, per plant (None without runs)."""
    runs, _, _ = load(compare_dir)
    if not runs:
        return None
    zoo = robots(runs)
    order = present(runs, order)
    unit = index_name_unit(runs)[1]
    parts = []
    for p in PLANTS:
        firsts = []
        for name, e in zoo.items():
            rows = ranking(runs, e["scenarios"], p, order)
            if rows:
                top = [rows[0][0]] + [c for c, v, _, st in rows[1:] if not st and not rows[0][3]
                                      and St.compare(v, rows[0][1], unit) == 0]
                firsts.append(f"{name} {' = '.join(top)}")
        if firsts:
            parts.append(f"on {p}: " + ", ".join(firsts))
    return (f"Robots ({len(zoo)}, each on its own scenarios, every controller with its code's default gains, tuned "
            "for no robot; ranked by its index): first " + "; ".join(parts) + ".")


def section(compare_dir, order=None):
    """The robots section as markdown lines (empty when the directory has no runs)."""
    runs, gap_rows, offset_rows = load(compare_dir)
    if not runs:
        return []
    zoo = robots(runs)
    order = present(runs, order)
    out = ["## Robots, with default gains", "",
           f"{len(zoo)} robots ({', '.join(zoo)}), every controller on both plants, on each robot's scenarios "
           "(configs/examples/robots/: the paper's two, scaled to the robot's top speed), **every controller with "
           "its code's default gains**: tuned for none of these robots, so this ranks the defaults, not the "
           "controllers (the verdict's gains were tuned for the built-in robot). The robot's values are "
           "the model's (robot.from_model), read from the runs' scenario.yaml:", ""]
    out += robot_table(compare_dir, zoo, runs) + [""]
    out += ranking_section(zoo, runs, order) + [""]
    out += gap_section(zoo, gap_rows, offset_rows) + [""]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("compare_dir")
    wmr_list.add_argument(ap)
    a = ap.parse_args()
    lst = wmr_list.load(a.wmr)
    L.set_controllers(wmr_list.controllers(lst))
    names = [c["name"] for c in wmr_list.controllers(lst)]
    try:
        print("\n".join(section(a.compare_dir, names)))
    except L.InputError as e:
        print(f"report_robots: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
