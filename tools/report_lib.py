"""Shared, pure code of the report scripts: a reader for wmr's resolved scenario.yaml, the
switching-function disclosure, computed statements (each with its threshold here), sweep
statistics, and the factorial and sign-ablation tables. No I/O except the small loaders."""
import json
import math
import os
import re

AXES = ("x", "y", "theta")
PLANTS = ["analytic", "mujoco"]
# The paper's proposed controller, by design the one the paired tests and its published indices are about.
REFERENCE = "ahftsmc"
CONTROLLERS = None             # `wmr list --json`'s controller entries, in display order: set_controllers

# Thresholds of the computed statements.
NEGLIGIBLE = 0.05              # a ratio within 1 +- 5 % is "no change"
CLOSE_FACTOR = 2.0             # "within a factor N of the paper's" only if N <= 2
DOMINATED = 0.5                # "dominated by the start-up transient": > 50 % of ISE before onset
ALPHA = 0.05                   # significance of the paired tests
BOOT_N = 10000                 # bootstrap resamples
BOOT_SEED = 20260              # fixed: the report is deterministic
P95 = 0.95


# ---------------------------------------------------------------- scenario.yaml (wmr's subset)

def _strip_comment(s):
    q = False
    for i, ch in enumerate(s):
        if ch == '"' and (i == 0 or s[i - 1] != "\\"):
            q = not q
        elif ch == "#" and not q and (i == 0 or s[i - 1] in " \t"):
            return s[:i].rstrip()
    return s.rstrip()


def _scalar(s):
    s = s.strip()
    if s == "" or s in ("~", "null"):
        return None
    if s.startswith('"'):
        return json.loads(s)
    if s.startswith("'") and s.endswith("'"):
        return s[1:-1].replace("''", "'")
    if s.startswith("[") and s.endswith("]"):
        inner = s[1:-1].strip()
        return [_scalar(p) for p in inner.split(",")] if inner else []
    if s in ("true", "false"):
        return s == "true"
    low = s.lower()
    if low in (".inf", "+.inf"):
        return math.inf
    if low == "-.inf":
        return -math.inf
    if low == ".nan":
        return math.nan
    try:
        return int(s)
    except ValueError:
        pass
    try:
        return float(s)
    except ValueError:
        return s


def parse_yaml(text):
    """Block mappings, block lists ('- '), plain/quoted scalars and flow lists of scalars: the
    subset wmr's EmitScenario writes."""
    lines = []
    for raw in text.splitlines():
        body = _strip_comment(raw)
        if not body.strip():
            continue
        ind = len(body) - len(body.lstrip(" "))
        lines.append([ind, body.strip()])

    def block(i, ind):
        if lines[i][1].startswith("- ") or lines[i][1] == "-":
            out = []
            while i < len(lines) and lines[i][0] == ind and (lines[i][1].startswith("- ") or lines[i][1] == "-"):
                rest = lines[i][1][2:].strip()
                if re.match(r"^[^\"'\[{][^:]*:(\s|$)", rest):
                    lines[i] = [ind + 2, rest]
                    v, i = block(i, ind + 2)
                elif rest == "":
                    v, i = block(i + 1, lines[i + 1][0])
                else:
                    v, i = _scalar(rest), i + 1
                out.append(v)
            return out, i
        out = {}
        while i < len(lines) and lines[i][0] == ind:
            m = re.match(r"^([^:]+?):(?:\s+(.*))?$", lines[i][1])
            if not m:
                raise ValueError(f"scenario.yaml: cannot read line {lines[i][1]!r}")
            key, rest = m.group(1).strip(), (m.group(2) or "").strip()
            i += 1
            if rest:
                out[key] = _scalar(rest)
            elif i < len(lines) and (lines[i][0] > ind or (lines[i][0] == ind and lines[i][1].startswith("-"))):
                out[key], i = block(i, lines[i][0])
            else:
                out[key] = None
        return out, i

    if not lines:
        return {}
    v, i = block(0, lines[0][0])
    if i != len(lines):
        raise ValueError(f"scenario.yaml: unexpected indentation at {lines[i][1]!r}")
    return v


def load_yaml(path):
    with open(path) as f:
        return parse_yaml(f.read())


def get(d, dotted, default=KeyError):
    cur = d
    for k in dotted.split("."):
        if isinstance(cur, list) and k.isdigit() and int(k) < len(cur):
            cur = cur[int(k)]
        elif isinstance(cur, dict) and k in cur:
            cur = cur[k]
        else:
            if default is KeyError:
                raise KeyError(dotted)
            return default
    return cur


# ---------------------------------------------------------------- formatting

def fmt(v, digits=4):
    if v is None:
        return "never"
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    return f"{v:.{digits}g}"


def fnum(v, digits=3):
    return "n/a" if v is None else fmt(v, digits)


def xf(r):
    """A factor: 7.7, 34, 614."""
    return f"{r:.0f}" if r >= 100 else f"{r:.2g}"


def pct(frac):
    return f"{100 * frac:.0f} %"


def set_controllers(entries):
    """Every script calls this first, with wmr_list.controllers(wmr_list.load(wmr))."""
    global CONTROLLERS
    CONTROLLERS = list(entries)


def _entries():
    if CONTROLLERS is None:
        raise RuntimeError("report_lib.set_controllers was not called (the order comes from `wmr list --json`)")
    return CONTROLLERS


def order_key(c):
    """Display order of `wmr list`; a controller it does not know goes last, by name."""
    order = [e["name"] for e in _entries()]
    return (order.index(c) if c in order else len(order), c)


def has_key(controller, key):
    """Whether `wmr list` gives the controller the key (relative to its section); unknown: False."""
    e = next((e for e in _entries() if e["name"] == controller), None)
    return e is not None and any(k["key"] == key for k in e["keys"])


def plant_key(p):
    return (PLANTS.index(p) if p in PLANTS else len(PLANTS), p)


# ---------------------------------------------------------------- switching disclosure

def switching(scn, controller):
    """The switching function a controller used, read from its resolved scenario."""
    c = get(scn, f"controllers.{controller}", None) or {}
    sw = c.get("switching")
    if isinstance(sw, dict) and "type" in sw:
        if sw["type"] == "tanh":
            return f"tanh(s/{fmt(sw.get('boundary'))})"
        return str(sw["type"])
    if "phi_s1" in c or "phi_s2" in c:
        return f"fuzzy (phi_s1 {fmt(c.get('phi_s1'))}, phi_s2 {fmt(c.get('phi_s2'))})"
    if c:
        return "none (a smooth law)"
    return "not stated in scenario.yaml"


def switching_note(pairs, source="the runs' scenario.yaml"):
    """pairs: (controller, scenario dict). One sentence naming each controller's switching."""
    seen = {}
    for c, scn in pairs:
        seen.setdefault(c, set()).add(switching(scn, c))
    parts = [f"{c} {' or '.join(sorted(seen[c]))}" for c in sorted(seen, key=order_key)]
    return f"Switching functions (read from {source}): " + "; ".join(parts) + "."


def observer_users(pairs):
    return sorted({c for c, scn in pairs if get(scn, f"controllers.{c}.use_observer", False) is True}, key=order_key)


# ---------------------------------------------------------------- metrics helpers

def rmse_sum(axes):
    if not axes:
        return None
    vals = [axes[a]["rmse"] for a in AXES]
    return None if any(v is None for v in vals) else sum(vals)


def window_axes(m):
    w = m.get("window") if m else None
    return w["axes"] if w else None


def ratio(a, b):
    if a is None or b is None or b == 0:
        return None
    return a / b


def change_phrase(r, what="it"):
    """r = new / old. 'cuts it by 8.3x', 'raises it by 2.1x', 'changes it by +3 % (negligible)'."""
    if r is None:
        return "n/a"
    if abs(r - 1) <= NEGLIGIBLE:
        return f"changes {what} by {100 * (r - 1):+.1f} % (within {pct(NEGLIGIBLE)}: no change)"
    if r < 1:
        return f"cuts {what} by {xf(1 / r)}x"
    return f"raises {what} by {xf(r)}x"


def relative_phrase(v, ref):
    """'within 5 % of', '12 % below', '30 % above'."""
    r = v / ref
    if abs(r - 1) <= NEGLIGIBLE:
        return f"within {pct(NEGLIGIBLE)} of"
    return f"{100 * abs(r - 1):.2g} % {'below' if r < 1 else 'above'}"


def paper_factor(ours, paper):
    """'within a factor 1.4 of the paper's' or '7.7x smaller than the paper's'."""
    r = ours / paper
    big = max(r, 1 / r)
    if big <= CLOSE_FACTOR:
        return f"within a factor {big:.2g} of the paper's"
    return f"{xf(big)}x {'smaller' if r < 1 else 'larger'} than the paper's"


def max_change(ratios):
    """Largest |r - 1| over ratios, in %."""
    rs = [r for r in ratios if r is not None]
    return 100 * max(abs(r - 1) for r in rs) if rs else None


def max_factor(ratios):
    """Largest max(r, 1/r) over ratios."""
    rs = [r for r in ratios if r]
    return max(max(r, 1 / r) for r in rs) if rs else None


def ratio_summary(ratios):
    """ratios: list of new/old. Median, range and counts of lower / higher / within NEGLIGIBLE."""
    rs = sorted(r for r in ratios if r is not None)
    if not rs:
        return "no cells"
    med = median(rs)
    lo = sum(1 for r in rs if r < 1 - NEGLIGIBLE)
    hi = sum(1 for r in rs if r > 1 + NEGLIGIBLE)
    return (f"median ratio {med:.3g} (range {rs[0]:.3g}-{rs[-1]:.3g} over {len(rs)} cells; lower in {lo}, "
            f"higher in {hi}, within +-{pct(NEGLIGIBLE)} in {len(rs) - lo - hi})")


def median(v):
    s = sorted(v)
    n = len(s)
    if n == 0:
        return None
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def nearest_rank(v, q):
    s = sorted(v)
    if not s:
        return None
    k = max(1, math.ceil(q * len(s)))
    return s[k - 1]


# ---------------------------------------------------------------- comparison (one scenario, one plant)

INDEX_COLUMNS = ([("settling", a) for a in AXES] + [("rmse", a) for a in AXES] + [("ise", a) for a in AXES]
                 + [("window_rmse", a) for a in AXES])


def index_value(m, kind, axis):
    """Lower is better; None (never settles) counts as infinite; a missing window as None."""
    if kind == "window_rmse":
        w = window_axes(m)
        return None if w is None else w[axis]["rmse"]
    v = m["axes"][axis]["settling_time" if kind == "settling" else kind]
    return math.inf if v is None else v


def firsts(runs):
    """runs: {controller: metrics} (complete runs). {controller: number of index columns where it is
    best or tied}, and the number of columns that could be compared."""
    counts = {c: 0 for c in runs}
    used = 0
    for kind, axis in INDEX_COLUMNS:
        vals = {c: index_value(m, kind, axis) for c, m in runs.items()}
        vals = {c: v for c, v in vals.items() if v is not None}
        if not vals:
            continue
        used += 1
        best = min(vals.values())
        for c, v in vals.items():
            if v <= best:
                counts[c] += 1
    return counts, used


def ranking(runs, window=False):
    """[(controller, sum)] sorted by whole-run (or window) RMSE sum; runs without the value are left out."""
    vals = {c: rmse_sum(window_axes(m) if window else m["axes"]) for c, m in runs.items()}
    return sorted(((c, v) for c, v in vals.items() if v is not None), key=lambda cv: (cv[1], order_key(cv[0])))


def comparison_statements(cells, ref=REFERENCE):
    """cells: {(scenario, plant): {controller: metrics of a complete run}}. Computed bullet lines and
    the verdict on the paper's claim (ref best on every index)."""
    out = []
    every, sum_first, win_first, n = 0, 0, 0, 0
    for (sc, plant) in sorted(cells, key=lambda k: (k[0], plant_key(k[1]))):
        runs = cells[(sc, plant)]
        if not runs:
            continue
        n += 1
        counts, used = firsts(runs)
        rk, rw = ranking(runs), ranking(runs, window=True)
        if rk and rk[0][0] == ref:
            sum_first += 1
        if rw and rw[0][0] == ref:
            win_first += 1
        if ref in counts and counts[ref] == used:
            every += 1
        rank_txt = ", ".join(f"{c} ({v:.4f})" for c, v in rk)
        win_txt = ", ".join(f"{c} ({v:.4f})" for c, v in rw) if rw else "no window"
        first_txt = ", ".join(f"{c} {counts[c]}" for c in sorted(counts, key=lambda c: (-counts[c], order_key(c))))
        out.append(f"- {sc}, {plant}: ranked by whole-run RMSE x + y + theta: {rank_txt}; by window RMSE sum: "
                   f"{win_txt}. Ranks first (or tied) on, of {used} indices: {first_txt}.")
    if n:
        if every == n:
            verdict = (f"**The paper's claim that {ref} beats the baselines on every index is reproduced**: it is first "
                       f"(or tied) on every index in all {n} scenario-plant cells.")
        else:
            verdict = (f"**The paper's claim that {ref} beats the baselines on every index is not reproduced here**: it "
                       f"is first on every index in {every} of {n} scenario-plant cells, has the lowest whole-run RMSE "
                       f"sum in {sum_first} of {n} and the lowest window RMSE sum in {win_first} of {n}.")
    else:
        verdict = "No complete runs to compare."
    return out, verdict


def transient_share(metrics_list):
    """Share of the position ISE (x + y) accrued before the window start, over runs with a window:
    (min, max) or None."""
    shares = []
    for m in metrics_list:
        w = window_axes(m)
        if not w:
            continue
        whole = m["axes"]["x"]["ise"] + m["axes"]["y"]["ise"]
        win = w["x"]["ise"] + w["y"]["ise"]
        if whole > 0:
            shares.append(1 - win / whole)
    return (min(shares), max(shares)) if shares else None


def transient_statement(share):
    if share is None:
        return "No run has a window, so the start-up transient's share of the indices is not measured."
    lo, hi = share
    s = (f"Before the disturbance onset the runs accrue {100 * lo:.0f}-{100 * hi:.0f} % of their whole-run position "
         f"ISE (x + y)")
    if lo > DOMINATED:
        return s + f": more than {pct(DOMINATED)} in every run, so the whole-run indices are dominated by the start-up transient."
    if hi <= DOMINATED:
        return s + f": at most {pct(DOMINATED)} in every run, so the whole-run indices are not dominated by the start-up transient."
    return s + f": the whole-run indices are dominated by the start-up transient (> {pct(DOMINATED)}) in some runs only."


def paper_statements(ours_axes, paper_rmse):
    """Per axis: ours against the paper's published RMSE."""
    return ", ".join(f"{a} {ours_axes[a]['rmse']:.3g} ({paper_factor(ours_axes[a]['rmse'], p)} {p})"
                     for a, p in zip(AXES, paper_rmse))


# ---------------------------------------------------------------- sweeps

FAILURE_CLASSES = ("divergence", "engine", "other")


def classify_failure(text):
    t = (text or "").lower()
    if "mujoco" in t:
        return "engine"
    if re.search(r"not finite|position error|speed|yaw rate|exceeds limits", t):
        return "divergence"
    return "other"


def line_sum(line):
    return rmse_sum(line["axes"]) if line.get("complete") else None


def sweep_groups(lines):
    """{(controller, plant): {draw: line}}; a doubled (draw, controller, plant) is an error."""
    g = {}
    for ln in lines:
        k = (ln["controller"], ln["plant"])
        d = g.setdefault(k, {})
        if ln["draw"] in d:
            raise ValueError(f"sweep: draw {ln['draw']} of {k[0]} on {k[1]} appears twice")
        d[ln["draw"]] = ln
    return g


def sweep_key(k):
    return (plant_key(k[1]), order_key(k[0]))


def sweep_summary(lines):
    """Per (controller, plant): draws, failures by class, and statistics of the per-draw RMSE sum
    and of each axis over complete runs; p95_all counts a failure as worse than any complete run."""
    out = {}
    for k, draws in sweep_groups(lines).items():
        ok = [draws[d] for d in sorted(draws) if draws[d]["complete"]]
        failed = [draws[d] for d in sorted(draws) if not draws[d]["complete"]]
        classes = {c: 0 for c in FAILURE_CLASSES}
        for f in failed:
            classes[classify_failure(f.get("failure"))] += 1
        sums = [line_sum(x) for x in ok]
        allv = sums + [math.inf] * len(failed)
        axes = {}
        for a in AXES:
            v = [x["axes"][a]["rmse"] for x in ok]
            axes[a] = (median(v), nearest_rank(v, P95), max(v) if v else None)
        st = [x["axes"]["theta"]["settling_time"] for x in ok]
        st = [math.inf if s is None else s for s in st]
        out[k] = {"draws": len(draws), "complete": len(ok), "failed": len(failed), "classes": classes,
                  "examples": [f"draw {f['draw']}: {f.get('failure')}" for f in failed[:2]],
                  "sum_median": median(sums), "sum_p95": nearest_rank(sums, P95), "sum_worst": max(sums) if sums else None,
                  "sum_p95_all": nearest_rank(allv, P95), "sum_median_all": median(allv) if allv else None,
                  "axes": axes, "settling_theta": (median(st), nearest_rank(st, P95))}
    return out


def bootstrap_median_ci(d, seed=BOOT_SEED, n_boot=BOOT_N):
    import numpy as np
    d = np.asarray(d, dtype=float)
    rng = np.random.default_rng(seed)
    meds = np.median(d[rng.integers(0, len(d), size=(n_boot, len(d)))], axis=1)
    lo, hi = np.percentile(meds, [2.5, 97.5])
    return float(lo), float(hi)


def wilcoxon_p(d):
    from scipy.stats import wilcoxon
    if len(d) == 0:
        return None
    if all(x == 0 for x in d):
        return 1.0
    return float(wilcoxon(d).pvalue)


def paired_differences(lines, ref=REFERENCE):
    """Per (controller, plant), controller != ref: per-draw RMSE sum of controller minus ref's over the
    draws where both completed. A draw where either failed is excluded from the paired statistics
    and counted (it is in the failure counts)."""
    g = sweep_groups(lines)
    out = {}
    for (c, p), draws in g.items():
        if c == ref or (ref, p) not in g:
            continue
        rd = g[(ref, p)]
        common = sorted(set(draws) & set(rd))
        both, only_c, only_r, neither = [], 0, 0, 0
        for d in common:
            a, b = draws[d]["complete"], rd[d]["complete"]
            if a and b:
                both.append(line_sum(draws[d]) - line_sum(rd[d]))
            elif not a and not b:
                neither += 1
            elif not a:
                only_c += 1
            else:
                only_r += 1
        res = {"pairs": len(both), "unpaired": len(set(draws) ^ set(rd)), "excl_c": only_c, "excl_ref": only_r,
               "excl_both": neither, "median": median(both), "ci": None, "p": wilcoxon_p(both)}
        if both:
            res["ci"] = bootstrap_median_ci(both)
        out[(c, p)] = res
    return out


def paired_verdict(c, ref, r):
    """Differ only if the Wilcoxon p < ALPHA and the bootstrap CI of the median excludes 0."""
    if not r["pairs"]:
        return f"{c}: no draw where both {c} and {ref} completed"
    lo, hi = r["ci"]
    sig, excl = r["p"] is not None and r["p"] < ALPHA, hi < 0 or lo > 0
    if sig and excl:
        side = "lower" if r["median"] < 0 else "higher"
        return f"{c}'s RMSE sum is {side} than {ref}'s (Wilcoxon p {r['p']:.2g} < {ALPHA}, CI excludes 0)"
    if not sig and not excl:
        return f"no difference between {c} and {ref} at the {ALPHA} level (p {r['p']:.2g}, CI contains 0)"
    return (f"{c} against {ref}: the tests disagree (Wilcoxon p {r['p']:.2g}, CI of the median "
            f"{'excludes' if excl else 'contains'} 0), no conclusion")


def sweep_rank_statements(summary):
    out = []
    for p in sorted({k[1] for k in summary}, key=plant_key):
        ks = [k for k in summary if k[1] == p]
        by_med = sorted(ks, key=lambda k: (summary[k]["sum_median_all"], order_key(k[0])))
        by_p95 = sorted(ks, key=lambda k: (summary[k]["sum_p95_all"], order_key(k[0])))
        fails = ", ".join(f"{k[0]} {summary[k]['failed']}/{summary[k]['draws']}" for k in sorted(ks, key=sweep_key))
        out.append(f"- {p}: ranked by the median of the per-draw RMSE x + y + theta (failures ranked worst): "
                   + ", ".join(f"{k[0]} ({fmt(summary[k]['sum_median_all'], 3)})" for k in by_med)
                   + "; by its p95: " + ", ".join(f"{k[0]} ({fmt(summary[k]['sum_p95_all'], 3)})" for k in by_p95)
                   + f"; failed draws {fails}.")
    return out


# ---------------------------------------------------------------- compare directories

def load_compare(d):
    """{(scenario, plant, controller): {"metrics": dict or None, "scn": dict or None}} from a
    `wmr compare` directory's layout."""
    runs = {}
    for sc in sorted(os.listdir(d)):
        sd = os.path.join(d, sc)
        if not os.path.isdir(sd) or sc.startswith("."):
            continue
        for p in sorted(os.listdir(sd)):
            pd = os.path.join(sd, p)
            if not os.path.isdir(pd):
                continue
            for c in sorted(os.listdir(pd)):
                cd = os.path.join(pd, c)
                if not os.path.isdir(cd):
                    continue
                mp, yp = os.path.join(cd, "metrics.json"), os.path.join(cd, "scenario.yaml")
                m = json.load(open(mp)) if os.path.exists(mp) else None
                s = load_yaml(yp) if os.path.exists(yp) else None
                runs[(sc, p, c)] = {"metrics": m, "scn": s, "dir": cd}
    return runs


# ---------------------------------------------------------------- factorial

FACTORIAL_RE = re.compile(r"^(paper-(?:line|sine))-(paper|extended)-(ftdo|noftdo)$")


def factorial_cell(name):
    m = FACTORIAL_RE.match(name)
    if not m:
        return None
    return m.group(1), m.group(2), m.group(3) == "ftdo"


def check_factorial_config(scn, controller, structure, ftdo):
    """Problems (empty if the run's resolved configuration matches its cell's name). A key neither
    `wmr list` nor the run gives the controller is not checked: its cells differ only in the rest."""
    probs = []
    want = structure == "extended"
    for key, name_says in (("use_observer", ftdo), ("second_layer.heading_aligned", want)):
        v = get(scn, f"controllers.{controller}.{key}", None)
        if (has_key(controller, key) or v is not None) and v is not name_says:
            probs.append(f"controllers.{controller}.{key} is {v!r}, the name says {name_says}")
    lg = get(scn, "guidance.lateral_gain", None)
    if not isinstance(lg, (int, float)) or (lg > 0) != want:
        probs.append(f"guidance.lateral_gain is {lg!r}, the name says {'> 0' if want else '0'}")
    return probs


def factorial_cells(runs):
    """runs from load_compare. {(base, plant, structure, ftdo, controller): run}; raises ValueError
    naming every mismatch between a cell's name and its configuration."""
    cells, probs = {}, []
    for (sc, p, c), r in runs.items():
        cell = factorial_cell(sc)
        if cell is None:
            probs.append(f"{sc}: not a factorial scenario name (paper-line|paper-sine)-(paper|extended)-(ftdo|noftdo)")
            continue
        base, struct, ftdo = cell
        if r["scn"] is None:
            probs.append(f"{sc}/{p}/{c}: no scenario.yaml")
            continue
        for e in check_factorial_config(r["scn"], c, struct, ftdo):
            probs.append(f"{sc}/{p}/{c}: {e}")
        cells[(base, p, struct, ftdo, c)] = r
    if probs:
        raise ValueError("factorial: configuration does not match the cell names:\n  " + "\n  ".join(probs))
    return cells


def _ok(r):
    return r is not None and r["metrics"] is not None and r["metrics"].get("complete")


def factorial_tables(cells):
    """Markdown lines: one table per (base scenario, plant)."""
    out = []
    keys = sorted({(b, p) for b, p, _, _, _ in cells}, key=lambda k: (k[0], plant_key(k[1])))
    for b, p in keys:
        sub = {k: v for k, v in cells.items() if k[0] == b and k[1] == p}
        out.append(f"### {b}, {p}")
        out.append("")
        out.append("| controller | structure | FTDO | switching | RMSE x / y / theta | sum | window RMSE x / y / theta | window sum | status |")
        out.append("|---|---|---|---|---|---|---|---|---|")
        for k in sorted(sub, key=lambda k: (order_key(k[4]), k[2] != "paper", not k[3])):
            r = sub[k]
            m = r["metrics"]
            sw = switching(r["scn"], k[4])
            if m is None:
                out.append(f"| {k[4]} | {k[2]} | {'on' if k[3] else 'off'} | {sw} | not run | | | | not run |")
                continue
            w = window_axes(m)
            status = "ok" if m.get("complete") else f"failed: {m.get('failure')}"
            out.append(f"| {k[4]} | {k[2]} | {'on' if k[3] else 'off'} | {sw} | "
                       f"{' / '.join(fmt(m['axes'][a]['rmse']) for a in AXES)} | {fmt(rmse_sum(m['axes']))} | "
                       f"{' / '.join(fmt(w[a]['rmse']) for a in AXES) if w else 'n/a'} | {fmt(rmse_sum(w)) if w else 'n/a'} | {status} |")
        out.append("")
    return out


def factorial_effects(cells):
    """{controller: {"ftdo": (whole ratios, window ratios), "structure": (...)}}: per-cell ratios of
    the RMSE sum, FTDO on / off and extended / paper, over complete pairs."""
    eff = {}
    for (b, p, s, f, c), r in cells.items():
        e = eff.setdefault(c, {"ftdo": ([], []), "structure": ([], [])})
        if f and s in ("paper", "extended"):
            off = cells.get((b, p, s, False, c))
            if _ok(r) and _ok(off):
                e["ftdo"][0].append(ratio(rmse_sum(r["metrics"]["axes"]), rmse_sum(off["metrics"]["axes"])))
                e["ftdo"][1].append(ratio(rmse_sum(window_axes(r["metrics"])), rmse_sum(window_axes(off["metrics"]))))
        if s == "extended":
            pap = cells.get((b, p, "paper", f, c))
            if _ok(r) and _ok(pap):
                e["structure"][0].append(ratio(rmse_sum(r["metrics"]["axes"]), rmse_sum(pap["metrics"]["axes"])))
                e["structure"][1].append(ratio(rmse_sum(window_axes(r["metrics"])), rmse_sum(window_axes(pap["metrics"]))))
    return eff


def factorial_statements(cells):
    out = []
    eff = factorial_effects(cells)
    for c in sorted(eff, key=order_key):
        e = eff[c]
        out.append(f"- {c}, FTDO on / off, whole-run RMSE sum: {ratio_summary(e['ftdo'][0])}; window sum: "
                   f"{ratio_summary(e['ftdo'][1])}.")
        out.append(f"- {c}, extended / paper structure, whole-run RMSE sum: {ratio_summary(e['structure'][0])}; "
                   f"window sum: {ratio_summary(e['structure'][1])}.")
    wins, wwins, n = {}, {}, 0
    groups = sorted({k[:4] for k in cells}, key=lambda k: (k[0], plant_key(k[1]), k[2] != "paper", not k[3]))
    lines = []
    for g in groups:
        runs = {k[4]: r["metrics"] for k, r in cells.items() if k[:4] == g and _ok(r)}
        rk, rw = ranking(runs), ranking(runs, window=True)
        if not rk:
            continue
        n += 1
        wins[rk[0][0]] = wins.get(rk[0][0], 0) + 1
        if rw:
            wwins[rw[0][0]] = wwins.get(rw[0][0], 0) + 1
        lines.append(f"  - {g[0]}, {g[1]}, {g[2]}, FTDO {'on' if g[3] else 'off'}: first {rk[0][0]} "
                     f"({rk[0][1]:.4f}); by window sum {rw[0][0] + f' ({rw[0][1]:.4f})' if rw else 'n/a'}")
    if n:
        out.append("- First by whole-run RMSE sum in " + ", ".join(
            f"{c} {wins[c]}" for c in sorted(wins, key=lambda c: (-wins[c], order_key(c)))) + f" of {n} cells; by window "
                   "sum " + ", ".join(f"{c} {wwins[c]}" for c in sorted(wwins, key=lambda c: (-wwins[c], order_key(c))))
                   + f" of {n}. Per cell:")
        out.extend(lines)
    out.extend(plant_sensitivity(cells))
    return out


def plant_sensitivity(cells):
    """Per controller and FTDO setting: median |MuJoCo - analytic| of the whole-run RMSE sum."""
    acc = {}
    for (b, p, s, f, c), r in cells.items():
        if p != "mujoco":
            continue
        a = cells.get((b, "analytic", s, f, c))
        if _ok(r) and _ok(a):
            acc.setdefault((c, f), []).append(abs(rmse_sum(r["metrics"]["axes"]) - rmse_sum(a["metrics"]["axes"])))
    out = []
    for c in sorted({k[0] for k in acc}, key=order_key):
        on, off = acc.get((c, True)), acc.get((c, False))
        if on and off:
            mo, mf = median(on), median(off)
            out.append(f"- {c}: median |MuJoCo - analytic| of the whole-run RMSE sum {mo:.3g} with the FTDO, "
                       f"{mf:.3g} without; the FTDO {change_phrase(ratio(mo, mf), 'the plant gap')}.")
    return out


# ---------------------------------------------------------------- sign ablation

def sign_rows(base_runs, sign_runs):
    """Pairs (scenario, plant, controller) present in both compare directories, for the controllers
    with a switching section (the others have no sign/tanh choice). Raises ValueError if such a
    sign run does not use sign."""
    rows, probs = [], []
    for k in sorted(set(base_runs) & set(sign_runs), key=lambda k: (order_key(k[2]), k[0], plant_key(k[1]))):
        sc, p, c = k
        b, s = base_runs[k], sign_runs[k]
        if s["scn"] is None or b["scn"] is None:
            probs.append(f"{sc}/{p}/{c}: no scenario.yaml")
            continue
        t = get(s["scn"], f"controllers.{c}.switching.type", None)
        if t is None:
            continue
        if t != "sign":
            probs.append(f"{sc}/{p}/{c}: the sign run has switching.type {t!r}")
        rows.append((k, b, s))
    if probs:
        raise ValueError("sign ablation:\n  " + "\n  ".join(probs))
    return rows


def sign_table(rows):
    out = ["| controller | scenario | plant | switching: base / ablation | RMSE sum | chattering [N m/s] | saturation fraction | status |",
           "|---|---|---|---|---|---|---|---|"]
    for (sc, p, c), b, s in rows:
        bm, sm = b["metrics"], s["metrics"]
        cell = lambda f: f"{f(bm)} / {f(sm)}"
        st = "ok" if _ok(b) and _ok(s) else "; ".join(
            f"{n} failed: {r['metrics'].get('failure') if r['metrics'] else 'not run'}" for n, r in (("base", b), ("sign", s)) if not _ok(r))
        out.append(f"| {c} | {sc} | {p} | {switching(b['scn'], c)} / {switching(s['scn'], c)} | "
                   f"{cell(lambda m: fmt(rmse_sum(m['axes'])) if m else 'n/a')} | "
                   f"{cell(lambda m: fmt(m['chattering'], 3) if m else 'n/a')} | "
                   f"{cell(lambda m: fmt(m['saturation_fraction'], 3) if m else 'n/a')} | {st} |")
    return out


def sign_statements(rows):
    per = {}
    for (sc, p, c), b, s in rows:
        if _ok(b) and _ok(s):
            e = per.setdefault(c, ([], [], []))
            e[0].append(ratio(rmse_sum(s["metrics"]["axes"]), rmse_sum(b["metrics"]["axes"])))
            e[1].append(ratio(s["metrics"]["chattering"], b["metrics"]["chattering"]))
            e[2].append((b["metrics"]["saturation_fraction"], s["metrics"]["saturation_fraction"]))
    out = []
    for c in sorted(per, key=order_key):
        e = per[c]
        sat = e[2]
        out.append(f"- {c}, ablation / base: RMSE sum {ratio_summary(e[0])}; chattering {ratio_summary(e[1])}; "
                   f"saturation fraction {min(x for x, _ in sat):.3g}-{max(x for x, _ in sat):.3g} base, "
                   f"{min(y for _, y in sat):.3g}-{max(y for _, y in sat):.3g} ablation.")
    return out


def write_atomic(path, text):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
