"""The second protocol's verdict (docs/benchmark.md, "The second protocol"): the generated test
suite (configs/suites/generated/) under the realistic conditions with the gains tuned under them
(configs/tuning/realistic/benchmark.yaml), and beside it the same suite under the ideal
conditions with the first protocol's gains, as the paper's world would judge it. Per plant: the
best controller, its pairs (report_suite's statistics, Holm over every pair on both plants), each
controller's median and worst scenario, its failures by reason, its saturation after the
settling allowance; the tie floor is the runs' own (metrics.tie_floor, declared by the condition
set); the suite's power. Called by tools/report.py; pure except for the figures it draws."""
import contextlib
import math
import os
import random
import statistics

import yaml

import report_lib as L
import report_stats as St
import report_suite as RS

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONDITIONS = os.path.join(ROOT, "configs", "conditions")
POWER = 0.8          # the suite's power statement: the ratio a pair resolves at in 80 % of suites
POWER_SUITES = 400   # simulated suites per ratio (seeded: the statement is reproducible)
SATURATED = 0.2      # issue's bound: a controller saturating more than this after 5 s is bang-bang


def lost_track_of(runs):
    """The runs' limits.lost_track_error (0: off), or None when they differ."""
    v = {(r["scn"] or {}).get("limits", {}).get("lost_track_error", 0) for r in runs.values()}
    return v.pop() if len(v) == 1 else None


def tie_floor_of(runs):
    """The runs' metrics.tie_floor (every run of a verdict must declare the same)."""
    floors = {(r["scn"] or {}).get("metrics", {}).get("tie_floor") for r in runs.values()}
    if None in floors:
        raise L.InputError("a run's scenario.yaml has no metrics.tie_floor (a run written before it existed: run again)")
    if len(floors) != 1:
        raise L.InputError(f"the runs declare different tie floors {sorted(floors)}: one verdict, one condition set")
    return floors.pop()


@contextlib.contextmanager
def floor(value):
    """report_lib's primary-index floor set to `value` while one verdict is computed."""
    old = L.TIE_ABS["m"]
    L.TIE_ABS["m"] = value
    try:
        yield
    finally:
        L.TIE_ABS["m"] = old


def conditions_of(runs):
    """The condition set (configs/conditions/NAME.yaml) every run's resolved scenario matches in
    every key the set gives, or None."""
    for f in sorted(os.listdir(CONDITIONS)):
        if not f.endswith(".yaml"):
            continue
        with open(os.path.join(CONDITIONS, f)) as fh:
            want = dict(L.flat_items(yaml.safe_load(fh) or {}))
        ok = True
        for r in runs.values():
            have = dict(L.flat_items(r["scn"] or {}))
            if any(k not in have or not _same(have[k], v) for k, v in want.items()):
                ok = False
                break
        if ok:
            return f"configs/conditions/{f}"
    return None


def conditions_words(runs):
    """What the runs' sensing and actuation were, from their resolved scenarios (every run's the
    same, else 'mixed')."""
    def one(r):
        s = r["scn"] or {}
        se, ac, mo = s.get("sensors", {}), s.get("actuation", {}), s.get("robot", {}).get("motor", {})
        parts = []
        if se.get("localisation_rate"):
            parts.append(f"localisation fixes at {L.fmt(se['localisation_rate'])} Hz ({L.fmt(100 * se.get('position_std', 0))} cm, "
                         f"{L.fmt(math.degrees(se.get('heading_std', 0)), 2)} deg), the pose {se.get('pose')} between them")
        if se.get("encoder_ticks"):
            parts.append(f"{se['encoder_ticks']}-tick encoders")
        if se.get("gyro_noise_density"):
            parts.append("a MEMS gyro")
        if ac.get("delay"):
            parts.append(f"a {L.fmt(1000 * ac['delay'])} ms command delay")
        parts.append("the wheels' motors" if mo.get("enabled") else "ideal torque sources")
        return ", ".join(parts) if len(parts) > 1 else "the exact state, " + parts[0]
    words = {one(r) for r in runs.values()}
    return words.pop() if len(words) == 1 else "mixed conditions"


def _same(a, b):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return a == b or (math.isinf(a) and math.isinf(b))
    return a == b or str(a) == str(b)


def summaries(runs):
    """{plant: {controller: {median, worst, worst_scenario, failures {reason: n}, saturation}}}:
    median and worst primary over the complete runs, the failed runs by reason, the median
    saturation fraction after the settling allowance over the complete runs."""
    acc = {}
    for (sc, p, c), r in runs.items():
        m = r["metrics"] or {}
        e = acc.setdefault(p, {}).setdefault(c, {"values": [], "failures": {}, "sat": [], "runs": 0})
        e["runs"] += 1
        if m.get("complete"):
            e["values"].append((L.index(m, "primary"), sc))
            if m.get("saturation_fraction_settled") is not None:  # older runs have none: not the whole run's instead
                e["sat"].append(m["saturation_fraction_settled"])
        else:
            why = L.classify_failure(m.get("failure"), m.get("failure_reason"))
            e["failures"][why] = e["failures"].get(why, 0) + 1
    out = {}
    for p, cs in acc.items():
        for c, e in cs.items():
            vals = sorted(e["values"])
            out.setdefault(p, {})[c] = {
                "runs": e["runs"], "median": statistics.median(v for v, _ in vals) if vals else None,
                "worst": vals[-1][0] if vals else None, "worst_scenario": vals[-1][1] if vals else None,
                "failures": e["failures"], "saturation": statistics.median(e["sat"]) if e["sat"] else None}
    return out


def wins_needed(n, family, alpha=None):
    """The fewest scenarios of n one side must win for its pair to resolve at the strictest step
    of Holm's correction over `family` pairs (p < alpha / family), in the best case for so few
    wins: every other scenario a tie (Pratt's ties add to neither side; a loss would only raise
    the number). None when no number of wins resolves."""
    alpha = L.ALPHA if alpha is None else alpha
    if family < 1:
        return None
    for k in range(1, n + 1):
        if St.wilcoxon_p([0.0] * (n - k) + [1.0 + i for i in range(k)]) < alpha / family:
            return k
    return None


def spread(v):
    """The scenario-to-scenario spread of the log ratios of the pairs both of whose sides
    completed every scenario (1.4826 MAD, a robust standard deviation), median over the pairs."""
    out = []
    for x in v.values():
        for (a, b), r in x["pairs"].items():
            s = r.get("log_ratios")
            if s and len(s) > 2:
                med = statistics.median(s)
                out.append(1.4826 * statistics.median(abs(d - med) for d in s))
    return statistics.median(out) if out else None


def smallest_resolved_ratio(n, family, sd, alpha=None, seed=1):
    """The smallest median ratio a pair resolves at (Wilcoxon p < alpha / family, the strictest
    step of Holm) in POWER of POWER_SUITES simulated suites of n scenarios whose log ratios are
    normal with that median and standard deviation sd; the ratios tried: 1.05 to 20, 5 % apart."""
    alpha = L.ALPHA if alpha is None else alpha
    rng = random.Random(seed)
    r = 1.05
    while r <= 20:
        hits = 0
        for _ in range(POWER_SUITES):
            d = [rng.gauss(math.log(r), sd) for _ in range(n)]
            hits += St.wilcoxon_p(d) < alpha / family
        if hits >= POWER * POWER_SUITES:
            return r
        r *= 1.05
    return None


def add_log_ratios(v, by):
    """Each pair's per-scenario log ratios where both sides completed (for the power's spread)."""
    for p, x in v.items():
        table = by[p]
        for (a, b), r in x["pairs"].items():
            r["log_ratios"] = [math.log(St.ratio_of(t[a], t[b], "m")) for t in table.values()
                               if t.get(a, St.FAIL) is not St.FAIL and t.get(b, St.FAIL) is not St.FAIL]


def judge(runs):
    """(verdicts, tables, the tie floor, the conditions) of one suite's runs under their floor."""
    f = tie_floor_of(runs)
    with floor(f):
        by = RS.tables(runs, "primary")
        v = RS.verdicts(by, "m")
        add_log_ratios(v, by)
    return v, by, f, conditions_of(runs)


def n_pairs(v):
    return sum(len(x["pairs"]) for x in v.values())


def failure_words(fails):
    return ", ".join(f"{n} {L.FAILURE_LABELS.get(k, k)}" for k, n in sorted(fails.items(), key=lambda kv: -kv[1]))


def controller_table(sums, v):
    """Per plant and controller: mean rank, median and worst primary index, failures by reason,
    median saturation after 5 s."""
    out = ["| plant | controller | mean rank | median [m] | worst [m] (scenario) | failed runs | "
           "saturated from 5 s, median |", "|---|---|---|---|---|---|---|"]
    for p, x in v.items():
        for c in sorted(sums[p], key=lambda c: (x["ranks"].get(c, math.inf), L.order_key(c))):
            s = sums[p][c]
            worst = f"{L.fmt(s['worst'], 3)} ({s['worst_scenario']})" if s["worst"] is not None else "-"
            fails = f"{sum(s['failures'].values())}: {failure_words(s['failures'])}" if s["failures"] else "0"
            out.append(f"| {p} | {c} | {x['ranks'].get(c, math.nan):.2f} | {L.fnum(s['median'], 3)} | {worst} | "
                       f"{fails} | {L.fnum(s['saturation'], 2)} |")
    return out + [""]


def best_line(p, x, sums):
    b = x["best"]
    share = f", shared with {', '.join(x['shared'])}" if x["shared"] else ""
    res = [c for c, r in x["tests"].items() if St.verdict(r) == "higher"]
    rest = [c for c in x["tests"] if c not in res]
    s = sums[p][b]
    return (f"**{RS.S_PLANT.get(p, p)}: {b}** (mean rank {x['ranks'][b]:.3g} of {len(x['ranks'])}{share}; median "
            f"{L.fmt(s['median'], 3)} m, worst {L.fmt(s['worst'], 3)} m; best in {x['alone']} and tied for best in "
            f"{x['tied']} of {x['scenarios']} scenarios); "
            + (f"resolved better than {', '.join(res)}" if res else "resolved better than no other")
            + (f"; not resolved against {', '.join(rest)}" if rest else ""))


def all_failures(sums):
    total = {}
    for cs in sums.values():
        for s in cs.values():
            for k, n in s["failures"].items():
                total[k] = total.get(k, 0) + n
    return total


def section(real_runs, ideal_runs, fig_rel):
    """(the opening verdict lines, the body section, the README's sentence)."""
    v, by, f, cond = judge(real_runs)
    sums = summaries(real_runs)
    n = max(x["scenarios"] for x in v.values())
    fam = n_pairs(v)
    k = wins_needed(n, fam)
    sd = spread(v)
    r_min = smallest_resolved_ratio(n, fam, sd) if sd and fam else None
    fails = all_failures(sums)
    head = ["## Verdict", "",
            f"On the generated test suite ({n} scenarios drawn from pre-registered settings, none in the tuning suite; "
            f"`configs/suites/generated/`), under **{cond or 'conditions no set of configs/conditions/ matches'}** "
            f"({conditions_words(real_runs)}), "
            "both plants, every controller with the gains tuned under those conditions "
            "(`configs/tuning/realistic/benchmark.yaml`), ranked by the primary index (position RMSE from 5 s); "
            f"a failed run ranks last. Values within {L.pct(L.TIE_REL)} or **{L.fmt(f)} m** (the tie floor these "
            "conditions declare, `metrics.tie_floor`) tie; pairs are Wilcoxon-tested and Holm-corrected over all "
            f"{fam} pairs of controllers on both plants.", ""]
    head += [f"- {best_line(p, x, sums)}." for p, x in v.items()]
    lt = lost_track_of(real_runs)
    head.append("- Failed runs: " + (failure_words(fails) if fails else "none") +
                (f" (a run farther than {L.fmt(lt)} m from its path after 5 s has lost the track; per controller below)."
                 if lt else " (per controller below)."))
    sat = {c: s["saturation"] for cs in sums.values() for c, s in cs.items() if s["saturation"] is not None}
    bang = sorted({c for cs in sums.values() for c, s in cs.items() if (s["saturation"] or 0) > SATURATED},
                  key=L.order_key)
    head.append("- Saturation after 5 s, the median over scenarios: " +
                ", ".join(f"{c} {L.fnum(sums[p][c]['saturation'], 2)} ({p})" for p in v for c in
                          sorted(sums[p], key=L.order_key)) + ". "
                + (f"Above {SATURATED:g}: {', '.join(bang)}." if bang else f"None above {SATURATED:g}.") if sat else
                "- Saturation: not in these runs' metrics.")
    head.append(f"- Power: with {n} scenarios and {fam} pairs, " +
                (f"a pair resolves only when one side wins at least {k} of {n} scenarios (the rest tied, at Holm's "
                 "strictest step)" if k is not None else "no pair can resolve, whatever its wins") + (f", and its Holm p reaches 0.05 in {POWER * 100:.0f} % of "
                f"suites like this one (log ratios spread {sd:.2g} from scenario to scenario, the median over the "
                f"pairs) once its median ratio is x{r_min:.2f}" if r_min else "") + ". A verdict depends on the "
                "field: adding a controller adds pairs to the correction.")
    sentence = ("On the generated test suite (" + str(n) + " scenarios nobody tuned for) under "
                + (f"`{cond}`" if cond else "its runs' conditions") + ", the best controller by the primary index is "
                + " and ".join(f"{x['best']} on the {RS.S_PLANT.get(p, p)}" for p, x in v.items())
                + f" (tie floor {L.fmt(f)} m; [the verdict](results/README.md#verdict)).")
    ideal_lines = []
    if ideal_runs:
        vi, _, fi, ci = judge(ideal_runs)
        si = summaries(ideal_runs)
        ideal_lines = [f"- **The ideal world** (the same suite under {ci or 'ideal conditions'}, the first "
                       f"protocol's gains, tie floor {L.fmt(fi)} m) would have said: "
                       + "; ".join(best_line(p, x, si) for p, x in vi.items()) + ". Failed runs there: "
                       + (failure_words(all_failures(si)) or "none") + "."]
    head += ideal_lines + ["", f"![Scorecard of the verdict: primary index relative to the best, per generated "
                                f"scenario and plant]({fig_rel}/scorecard-realistic.png)", ""]
    body = ["## The verdict's suite, controller by controller", "",
            f"The generated suite under {cond or 'these conditions'}: every controller's median and worst scenario, its failures by "
            "reason and how much of the time after 5 s a wheel was at its torque limit.", ""]
    body += controller_table(sums, v)
    body += ["### Each controller against the best", ""] + RS.tests_table(v)
    body += ["### Every pair", ""] + RS.pairs_table(v)
    if ideal_runs:
        body += ["### The same suite in the ideal world", "",
                 f"Under {ci or 'these conditions'} with the first protocol's gains (`configs/tuning/benchmark.yaml`).", ""]
        body += controller_table(si, vi)
    return head, body, sentence, (by, f)


def scorecard(by_floor, out, title, width="two"):
    """report_suite.scorecard at the verdict's floor; width "one": <stem>-1col, MuJoCo alone."""
    by, f = by_floor
    with floor(f):
        RS.scorecard(by, "m", out, title, width)


SLIP_FAST = 1.0  # m/s: a wheel's contact slipping faster than this has left traction by far (walking pace)


def slip_peaks(runs):
    """{(scenario, controller): the run's largest |slip_r|, |slip_l| [m/s]} of the MuJoCo runs (their
    timeseries.csv; the analytic plant does not slip), failed runs included up to their end."""
    import numpy as np
    out = {}
    for (sc, p, c), r in runs.items():
        f = os.path.join(r["dir"], "timeseries.csv")
        if p != "mujoco" or not os.path.exists(f):
            continue
        with open(f) as fh:
            head = fh.readline().strip().split(",")
        if "slip_r" not in head:
            continue
        a = np.loadtxt(f, delimiter=",", skiprows=1, usecols=(head.index("slip_r"), head.index("slip_l")), ndmin=2)
        out[(sc, c)] = float(np.abs(a).max()) if a.size else 0.0
    return out


def slip_lines(items):
    """items: [(label, runs)]: per suite, how many MuJoCo runs had a wheel slipping faster than
    SLIP_FAST and the peaks per controller (median and largest over its scenarios)."""
    out = ["## Wheel slip on MuJoCo", "",
           f"The largest slip speed of either driven wheel's contact over each MuJoCo run (`slip_r`, `slip_l` in its "
           f"timeseries.csv), counted against {L.fmt(SLIP_FAST)} m/s. With ideal torque sources nothing bounds a sliding "
           "wheel's spin; with the motors' speed-torque line (the realistic conditions) no torque drives a wheel beyond "
           "the motor's no-load speed (docs/scenarios.md, \"The wheel motors\"; models/README.md, Traction).", ""]
    for label, runs in items:
        pk = slip_peaks(runs)
        if not pk:
            continue
        vals = sorted(pk.values())
        fast = sum(v > SLIP_FAST for v in vals)
        cs = sorted({c for _, c in pk}, key=L.order_key)
        per = "; ".join(f"{c} {L.fmt(statistics.median(v for (s, cc), v in pk.items() if cc == c), 2)} / "
                        f"{L.fmt(max(v for (s, cc), v in pk.items() if cc == c), 2)}" for c in cs)
        out += [f"- **{label}**: {fast} of {len(vals)} runs above {L.fmt(SLIP_FAST)} m/s; peak over the runs median "
                f"{L.fmt(statistics.median(vals), 2)} m/s, largest {L.fmt(vals[-1], 3)} m/s. Per controller, median / "
                f"largest peak [m/s]: {per}."]
    return out + [""]
