"""Shared, pure code of the report scripts: a reader for wmr's resolved scenario.yaml, the
switching-function disclosure, computed statements (each with its threshold here), sweep
statistics, and the factorial and sign-ablation tables. No I/O except the small loaders."""
import csv
import json
import math
import os
import re

import yaml

import report_stats as St  # noqa: E402  (it imports this module back: used at call time only)
import wmr_list  # noqa: E402

AXES = ("x", "y", "theta")
PLANTS = ["analytic", "mujoco"]
# The paper's proposed controller, by design the one the paired tests and its published indices are about.
REFERENCE = "ahftsmc"
CONTROLLERS = None             # `wmr list --json`'s controller entries, in display order: set_controllers

# Thresholds of the computed statements.
NEGLIGIBLE = 0.05              # a ratio within 1 +- 5 % is "no change"
CLOSE_FACTOR = 2.0             # "within a factor N of the paper's" only if N <= 2
DOMINATED = 0.5                # "dominated by the start-up transient": > 50 % of ISE before onset
ALPHA = 0.05                   # significance of the paired tests, after Holm's correction per family
EXACT_PAIRS = 16               # Wilcoxon p exact (all 2^n sign flips) up to this many pairs, normal approximation beyond
P95 = 0.95
# Ties, declared once: two values of one index tie when they differ by at most TIE_REL of the
# larger or by at most their unit's floor TIE_ABS. 2 %: the tuning's convergence target
# (configs/TUNING.md: no local step or sample around a converged gain set improves its objective
# by more), so a smaller difference is within what more tuning could move. The floors, 0.1 mm and
# 0.1 mrad: below a wheel odometer's resolution and a tenth of the analytic model's RMS gap to
# contact physics on the paper's scenarios, so two errors below them are both zero in practice
# (3.1e-15 against 1.3e-10 rad is a tie, not a win). A failed run ranks below every complete
# run; failures tie with each other.
# The second protocol's verdict floors the primary index at its runs' own metrics.tie_floor, which
# their condition set declares (tools/report_protocol.py); 1e-4 m is the first protocol's.
TIE_REL = 0.02
TIE_ABS = {"m": 1e-4, "rad": 1e-4}
# The benchmark's indices come from `wmr list --json` (its "indices": the registry of
# src/core/indices.h), never from a list here: INDICES (key, label, unit) are the report's rankings
# in the registry's order, the primary (metrics.json "primary", declared in the C++ metrics with
# its reason, docs/benchmark.md) first under the key "primary", then the secondary ones shown
# beside it (SECONDARY) under their registry names; their values: index().
INDEX_ENTRIES = None           # `wmr list --json`'s index entries: set_indices, else the list this process loaded


# ---------------------------------------------------------------- scenario.yaml

class Yaml12Loader(yaml.SafeLoader):
    """YAML 1.2's core schema, as yaml-cpp (and so wmr) reads a scenario: 1e-06 is a number,
    010 is ten, and yes, on and 2026-12-24 are strings (YAML 1.1, PyYAML's default, differs)."""


def _yaml12_int(loader, node):
    v = loader.construct_scalar(node)
    sign, body = (-1, v[1:]) if v[0] == "-" else (1, v[1:] if v[0] == "+" else v)
    return sign * (int(body, 0) if body[:2] in ("0o", "0x") else int(body, 10))


Yaml12Loader.yaml_implicit_resolvers = {}
for _tag, _re, _first in (
        ("null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
        ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", list("tTfF")),
        ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", list("-+0123456789")),
        ("float", r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)"
                  r"|\.(?:nan|NaN|NAN))$", list("-+0123456789."))):
    Yaml12Loader.add_implicit_resolver("tag:yaml.org,2002:" + _tag, re.compile(_re), _first)
Yaml12Loader.add_constructor("tag:yaml.org,2002:int", _yaml12_int)


def parse_yaml(text, name="scenario.yaml"):
    """A scenario as wmr writes it (PyYAML, YAML 1.2's core schema); {} for an empty text.
    Raises InputError naming `name` and the line of a malformed one."""
    try:
        v = yaml.load(text, Loader=Yaml12Loader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"{name}:{mark.line + 1}" if mark else name
        raise InputError(f"{where}: not YAML ({getattr(e, 'problem', None) or e})")
    if v is not None and not isinstance(v, dict):
        raise InputError(f"{name}: not a scenario (a YAML mapping of keys)")
    return {} if v is None else v


def load_yaml(path):
    import tool_output
    try:
        with tool_output.open_regular(path) as f:
            return parse_yaml(f.read(), path)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot read it ({e})")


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

def flat_items(d, prefix=""):
    """(dotted key, value) of every leaf of a nested mapping: a scenario's keys as --set names them."""
    for k, v in d.items():
        if isinstance(v, dict):
            yield from flat_items(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}", v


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

def primary_info(m):
    """metrics.json's (or a sweep line's) primary index object; ValueError naming what is missing."""
    p = m.get("primary") if m else None
    if not isinstance(p, dict) or "value" not in p:
        raise ValueError("no \"primary\" index in the run's metrics (written by a wmr older than the benchmark's "
                         "primary index? rerun it)")
    return p


def set_indices(entries):
    """The index entries (wmr_list.indices); without this call, those of the list this process loaded."""
    global INDEX_ENTRIES
    INDEX_ENTRIES = list(entries)


def index_entries():
    if INDEX_ENTRIES is None:
        set_indices(wmr_list.indices(wmr_list.loaded()))
    return INDEX_ENTRIES


def index_entry(key):
    """The registry entry of index `key` ("primary": the primary index, whatever its name)."""
    es = index_entries()
    e = next((e for e in es if (e["described"] if key == "primary" else e["name"] == key)), None)
    if e is None:
        raise KeyError(f"wmr list: no index {key!r} (have {', '.join(e['name'] for e in es)})")
    return e


def _report_indices():
    return tuple(("primary" if e["described"] else e["name"], e["phrase"], e["unit"])
                 for e in index_entries() if e["report"])


def __getattr__(name):  # INDICES and SECONDARY follow the list, read when first asked for
    if name == "INDICES":
        return _report_indices()
    if name == "SECONDARY":
        return _report_indices()[1:]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _from_axes(m, name):
    """What a results.jsonl line (or an older metrics.json) lacks, from its axes: the Euclidean
    position RMSE is sqrt(rmse_x^2 + rmse_y^2), the heading is theta, the position settles at the
    later of x and y."""
    ax = m["axes"]
    if name == "position_rmse":
        return None if ax["x"]["rmse"] is None or ax["y"]["rmse"] is None else math.hypot(ax["x"]["rmse"], ax["y"]["rmse"])
    if name == "heading_rmse":
        return ax["theta"]["rmse"]
    if name == "position_settling_time":
        ts = [ax[a]["settling_time"] for a in ("x", "y")]
        return None if None in ts else max(ts)
    raise KeyError(f"index {name!r} is not in this file (an older wmr? rerun it)")


def index(m, key):
    """The value of index `key` (a registry name, or "primary") in metrics.json or a sweep line.
    A settling time of a run that never settles counts as settling at the run's end."""
    if key == "primary":
        return primary_info(m)["value"]
    e = index_entry(key)
    v = wmr_list.value(e, m)
    if v is wmr_list.MISSING:
        v = _from_axes(m, key)
    if v is None and e["unset"] == "never":
        return m.get("simulated_time")
    return v


def unit_of(key):
    return index_entry(key)["unit"]


def label_of(key):
    return index_entry(key)["phrase"]


def heading_of(key):
    """A table's or a panel's heading of index `key`: its short label and unit, "label [unit]"."""
    e = index_entry(key)
    return e["label"] + (f" [{e['unit']}]" if e["unit"] else "")


def window_axes(m):
    w = m.get("window") if m else None
    return w["axes"] if w else None


def ratio(a, b):
    if a is None or b is None or b == 0:
        return None
    return a / b


def change_phrase(r, what="it"):
    """r = new / old. 'cuts it by 8.3x', 'raises it by 2.1x' from a factor 2 on; 'lowers it by 12 %',
    'raises it by 30 %' below; 'changes it by +3 % (within 5 %: no change)'."""
    if r is None:
        return "n/a"
    if abs(r - 1) <= NEGLIGIBLE:
        return f"changes {what} by {100 * (r - 1):+.1f} % (within {pct(NEGLIGIBLE)}: no change)"
    if r <= 0.5:
        return f"cuts {what} by {xf(1 / r)}x"
    if r < 1:
        return f"lowers {what} by {100 * (1 - r):.0f} %"
    if r < 2:
        return f"raises {what} by {100 * (r - 1):.0f} %"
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
    """ratios: new / old per cell (a failure: 0 or inf). Counts of lower / higher / within
    NEGLIGIBLE, and the median and range; the median's direction is stated only when no cell
    points the other way."""
    rs = sorted(r for r in ratios if r is not None)
    if not rs:
        return "no cells"
    med = median(rs)
    lo = sum(1 for r in rs if r < 1 - NEGLIGIBLE)
    hi = sum(1 for r in rs if r > 1 + NEGLIGIBLE)
    counts = f"lower in {lo}, higher in {hi}, within +-{pct(NEGLIGIBLE)} in {len(rs) - lo - hi} of {len(rs)} cells"
    rng = f"median ratio {St.fmt_ratio(med)}, range {St.fmt_ratio(rs[0])}-{St.fmt_ratio(rs[-1])}"
    if lo and hi:
        return f"no consistent direction ({counts}; {rng})"
    return f"{counts} ({rng})"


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

# The paper's own indices (its Tables 3-4), per axis. ISE is left out of the count: for runs of one
# length it orders them exactly as the RMSE does (ISE = RMSE^2 T), so it would count twice.
INDEX_COLUMNS = ([("settling", a) for a in AXES] + [("rmse", a) for a in AXES] + [("window_rmse", a) for a in AXES])


def column_unit(kind, axis):
    return "s" if kind == "settling" else ("rad" if axis == "theta" else "m")


def index_value(m, kind, axis):
    """Lower is better; a run that never settles counts as settling at its end; a missing window as None."""
    if kind == "window_rmse":
        w = window_axes(m)
        return None if w is None else w[axis]["rmse"]
    v = m["axes"][axis]["settling_time" if kind == "settling" else kind]
    return m.get("simulated_time", math.inf) if v is None else v


def firsts(runs):
    """runs: {controller: metrics} (every run, failed ones too: they rank last). Per controller the
    number of the paper's index columns where it is best alone and where it shares the best place
    (ties within report_lib's tolerance), the columns that separate the controllers, and those
    where every controller ties (they credit nobody)."""
    alone, tied = {c: 0 for c in runs}, {c: 0 for c in runs}
    used, all_tie = 0, 0
    for kind, axis in INDEX_COLUMNS:
        vals = {c: (St.FAIL if not m.get("complete") else index_value(m, kind, axis)) for c, m in runs.items()}
        if any(v is None for v in vals.values()):
            continue
        unit = column_unit(kind, axis)
        best = St.best(vals, unit)
        if not best:
            continue
        if len(best) == len(vals):
            all_tie += 1
            continue
        used += 1
        for c in best:
            (alone if len(best) == 1 else tied)[c] += 1
    return {"alone": alone, "tied": tied, "used": used, "all_tie": all_tie}


def ranking(runs, key="primary"):
    """[(controller, value or None for a failure)] by index `key` (failures last, ties by list order)."""
    vals = {c: St.outcome(bool(m.get("complete")), index(m, key) if m.get("complete") else None) for c, m in runs.items()}
    return [(c, vals[c]) for g in St.groups(vals, unit_of(key)) for c in g]


def ranking_text(rk, unit):
    out, prev = [], None
    for c, v in rk:
        sep = "" if prev is None else (" = " if St.compare(prev, v, unit) == 0 else " < ")
        out.append(f"{sep}{c} ({'failed' if v is None else fmt(v, 3)})")
        prev = v
    return "".join(out)


def comparison_statements(cells, ref=REFERENCE):
    """cells: {(scenario, plant): {controller: metrics}} (failed runs included). Computed bullet lines
    and the verdict on the paper's claim (ref first on every index of its tables)."""
    out = []
    every, prim_first, n = 0, 0, 0
    for (sc, plant) in sorted(cells, key=lambda k: (k[0], plant_key(k[1]))):
        runs = cells[(sc, plant)]
        if not runs:
            continue
        n += 1
        f = firsts(runs)
        rk = ranking(runs)
        if ref in St.best(dict(rk), "m"):
            prim_first += 1
        if f["alone"].get(ref, 0) + f["tied"].get(ref, 0) == f["used"]:
            every += 1
        cnt = ", ".join(f"{c} {f['alone'][c]} + {f['tied'][c]} tied" for c in
                        sorted(runs, key=lambda c: (-f["alone"][c] - f["tied"][c], order_key(c))))
        out.append(f"- {sc}, {plant}: by the primary index {ranking_text(rk, 'm')} ('=': a tie within "
                   f"{pct(TIE_REL)} or {fmt(TIE_ABS['m'])} m). First on the paper's indices (settling, RMSE, window RMSE "
                   f"per axis), alone + tied, of the {f['used']} that separate the controllers (not counted: "
                   f"{f['all_tie']} where every controller ties): {cnt}.")
    if n:
        claim = f"**The paper's claim that {ref} beats the baselines on every index is "
        if every == n:
            verdict = claim + (f"reproduced** on its two scenarios: it is first (alone or tied) on every index that "
                               f"separates the controllers in all {n} scenario-plant cells.")
        else:
            verdict = claim + (f"not reproduced here**: on its two scenarios it is first (alone or tied) on every index "
                               f"that separates the controllers in {every} of {n} scenario-plant cells, and first by the "
                               f"primary index in {prim_first} of {n}.")
    else:
        verdict = "No runs to compare."
    return out, verdict


def transient_share(metrics_list):
    """Share of the position ISE (of the Euclidean error: ISE x + ISE y, both m^2 s) accrued before
    the window start, over runs with a window: (min, max) or None."""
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
         f"ISE (of the Euclidean position error)")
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

# The failure_reason of a run (src/core/failure.h, docs/cli.md) the report counts by, and "other".
FAILURE_CLASSES = ("wheel_slip", "tip_over", "airborne", "lost_track", "divergence", "engine", "controller",
                   "signal", "listener", "other")
FAILURE_LABELS = {"wheel_slip": "wheel slip", "tip_over": "tipped over", "airborne": "left the floor",
                  "lost_track": "lost the track", "divergence": "diverged", "engine": "MuJoCo warning or error",
                  "controller": "controller fault", "signal": "interrupted by a signal",
                  "listener": "stopped by its listener", "other": "other"}


def classify_failure(text, reason=None):
    """A failed run's class: its failure_reason, or for a run written before reasons were (no
    reason), what its message says, by the rules of ClassifyFailureText (src/core/failure.cc) in
    their order. Such a run's "lost ground contact" was every lift-off and roll-over alike, and
    counts as airborne."""
    if reason in FAILURE_CLASSES:
        return reason
    t = text or ""
    if t.startswith("interrupted by signal "):
        return "signal"
    if t == "stopped by its listener":
        return "listener"
    if "lost ground contact" in t:
        return "airborne"
    if "MuJoCo" in t:
        return "engine"
    if "max_position_error" in t or "lost_track_error" in t:
        return "lost_track"
    if "controller" in t:
        return "controller"
    return "divergence"


SWEEP_INDICES = ("primary", "position_rmse", "heading_rmse")  # a sweep's summary: the primary and the whole-run RMSEs


def line_value(line, key="primary"):
    """A sweep line's outcome of index `key` (report_stats: a failure is FAIL)."""
    return St.outcome(bool(line.get("complete")), index(line, key) if line.get("complete") else None)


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


def _worst_first(vals):
    return [math.inf if v is St.FAIL else v for v in vals]


def sweep_summary(lines):
    """Per (controller, plant): draws, failures by class, and per index (SWEEP_INDICES) the median
    and p95 over every draw with a failure ranked worst (inf), and median / p95 / worst over the
    complete runs."""
    out = {}
    for k, draws in sweep_groups(lines).items():
        failed = [draws[d] for d in sorted(draws) if not draws[d]["complete"]]
        classes = {c: 0 for c in FAILURE_CLASSES}
        for f in failed:
            classes[classify_failure(f.get("failure"), f.get("failure_reason"))] += 1
        idx = {}
        for key in SWEEP_INDICES:
            vals = [line_value(draws[d], key) for d in sorted(draws)]
            ok = [v for v in vals if v is not St.FAIL]
            allv = _worst_first(vals)
            idx[key] = {"median_all": median(allv), "p95_all": nearest_rank(allv, P95), "median": median(ok),
                        "p95": nearest_rank(ok, P95), "worst": max(ok) if ok else None}
        out[k] = {"draws": len(draws), "complete": len(draws) - len(failed), "failed": len(failed), "classes": classes,
                  "examples": [f"draw {f['draw']}: {f.get('failure')}" for f in failed[:2]], "indices": idx}
    return out


def paired_differences(lines, ref=REFERENCE, key="primary"):
    """Per (controller, plant), controller != ref: the controller against ref draw by draw
    (report_stats.paired: a failure counts as a loss, a tie within tolerance as a tie, nothing is
    dropped), Holm-corrected over the family of every (controller, plant)."""
    g = sweep_groups(lines)
    out = {}
    for (c, p), draws in sorted(g.items(), key=lambda kv: sweep_key(kv[0])):
        if c == ref or (ref, p) not in g:
            continue
        val = lambda ds: {d: line_value(ln, key) for d, ln in ds.items()}
        out[(c, p)] = St.paired(val(draws), val(g[(ref, p)]), unit_of(key))
    return St.add_holm(out)


def paired_verdict(c, ref, r):
    """A difference needs the Holm-corrected p < ALPHA and a CI of the median ratio excluding 1."""
    v = St.verdict(r)
    if not r["n"]:
        return f"{c}: no draw both ran"
    if v in ("lower", "higher"):
        return (f"{c}'s primary index is {v} than {ref}'s (Holm p {r['p_holm']:.2g} < {ALPHA}, CI excludes 1)")
    if v == "same":
        return f"no difference between {c} and {ref} at the {ALPHA} level (Holm p {r['p_holm']:.2g}, CI contains 1)"
    return (f"{c} against {ref}: the test and the CI disagree (Holm p {r['p_holm']:.2g}), no conclusion")


def sweep_rank_statements(summary):
    out = []
    for p in sorted({k[1] for k in summary}, key=plant_key):
        ks = [k for k in summary if k[1] == p]
        ix = lambda k, q: summary[k]["indices"]["primary"][q]
        by_med = sorted(ks, key=lambda k: (ix(k, "median_all"), order_key(k[0])))
        by_p95 = sorted(ks, key=lambda k: (ix(k, "p95_all"), order_key(k[0])))
        fails = ", ".join(f"{k[0]} {summary[k]['failed']}/{summary[k]['draws']}" for k in sorted(ks, key=sweep_key))
        out.append(f"- {p}: ranked by the median of the per-draw primary index (failures ranked worst): "
                   + ", ".join(f"{k[0]} ({fmt(ix(k, 'median_all'), 3)})" for k in by_med)
                   + "; by its p95: " + ", ".join(f"{k[0]} ({fmt(ix(k, 'p95_all'), 3)})" for k in by_p95)
                   + f"; failed draws {fails}.")
    return out


def sweep_headline(man, summary, bests=None):
    """The verdict's line on a robustness sweep: the best by the median primary index per plant
    (failures ranked worst) and every controller with failed draws, first the verdict's best
    (bests: {plant: controller}) where it fails any."""
    parts, fails = [], []
    own = [f"{b} fails {summary[(b, p)]['failed']} of {summary[(b, p)]['draws']} draws on {p}"
           for p, b in (bests or {}).items() if (b, p) in summary and summary[(b, p)]["failed"]]
    for p in sorted({k[1] for k in summary}, key=plant_key):
        ks = sorted((k for k in summary if k[1] == p), key=sweep_key)
        top = min(ks, key=lambda k: (summary[k]["indices"]["primary"]["median_all"], order_key(k[0])))
        parts.append(f"{top[0]} on {p}")
        fails += [f"{k[0]} {summary[k]['failed']}/{summary[k]['draws']} on {p}" for k in ks if summary[k]["failed"]]
    gains = ", ".join(f"`{os.path.basename(p)}`" for p in man.get("overlays", [])) or f"`{os.path.basename(man['base'])}`"
    lead = f"the verdict's best, with the gains of {gains}: {'; '.join(own)}; " if own else ""
    return (f"Robustness sweep `{man['sweep']}` ({man['draws']} draws around `{os.path.basename(man['base'])}`): "
            f"{lead}best by the median primary index {', '.join(parts)}; failed draws: {', '.join(fails) or 'none'}.")


# ---------------------------------------------------------------- compare directories

class InputError(Exception):
    """A malformed, missing or inconsistent input of the report: the message names the folder and
    the runs (tools/report.py ends with it, exit 2)."""


# Runs a partial report goes on without (load_compare(..., partial=True)): [(compare dir, run, why)].
MISSING = []
# Scenarios the verdict left out for a missing run: [(plant, scenario, [controllers missing])].
DROPPED = []
_LOADED = {}
TABLE_COLUMNS = ("scenario", "plant", "controller", "complete", "status", "dir")


def _read_json(path):
    import tool_output
    with tool_output.open_regular(path) as f:
        return json.load(f)


def _table_rows(d):
    """table.csv's rows, the compare's own list of its runs."""
    import tool_output
    path = os.path.join(d, "table.csv")
    try:
        with tool_output.open_regular(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, ValueError, csv.Error) as e:
        raise InputError(f"{d}: not a `wmr compare` directory: cannot read its table.csv ({e})")
    if not rows or any(c not in rows[0] for c in TABLE_COLUMNS):
        raise InputError(f"{path}: no runs, or not a `wmr compare` table (columns {', '.join(TABLE_COLUMNS)})")
    for n, r in enumerate(rows, 2):
        if None in r or any(r.get(c) is None for c in TABLE_COLUMNS):
            raise InputError(f"{path}:{n}: a row with {len([v for v in r.values() if v is not None])} of its "
                             f"{len(rows[0])} fields (a torn or edited table.csv)")
    return rows


def _run_dirs(d):
    """Every scenario/plant/controller folder on disk."""
    out = set()
    for sc in sorted(os.listdir(d)):
        sd = os.path.join(d, sc)
        if sc.startswith(".") or not os.path.isdir(sd):
            continue
        for p in sorted(os.listdir(sd)):
            pd = os.path.join(sd, p)
            if os.path.isdir(pd):
                out.update((sc, p, c) for c in sorted(os.listdir(pd)) if os.path.isdir(os.path.join(pd, c)))
    return out


def _load_run(d, row):
    """(key, run or None, why it is missing)."""
    parts = tuple(row["dir"].split("/"))
    if len(parts) != 3:
        raise InputError(f"{d}/table.csv: run {row['scenario']}/{row['plant']}/{row['controller']}: dir "
                         f"{row['dir']!r} is not scenario/plant/controller")
    if row["status"].startswith("not run"):  # the compare could not run it (never the controller's failure)
        return parts, None, "the compare did not run it: " + row["status"]
    cd = os.path.join(d, *parts)
    try:
        m = _read_json(os.path.join(cd, "metrics.json"))
    except FileNotFoundError:
        return parts, None, "no metrics.json" if os.path.isdir(cd) else "no run folder"
    except (OSError, ValueError) as e:
        return parts, None, f"metrics.json unreadable ({e})"
    if not isinstance(m, dict) or not isinstance(m.get("complete"), bool) or not isinstance(m.get("axes"), dict):
        return parts, None, "metrics.json is not a run's (no 'complete' or 'axes')"
    if m["complete"] != (row["complete"] == "true"):
        raise InputError(f"{cd}: metrics.json says complete={m['complete']}, table.csv says {row['complete']}: "
                         "the copy is inconsistent")
    yp = os.path.join(cd, "scenario.yaml")
    s = load_yaml(yp) if os.path.exists(yp) else None
    return parts, {"metrics": m, "scn": s, "dir": cd}, ""


def load_compare(d, partial=None):
    """{(scenario, plant, controller): {"metrics": dict, "scn": dict or None, "dir"}} of a `wmr
    compare` directory: the runs its table.csv lists, each with its metrics.json. A listed run
    without a readable metrics.json, or a run folder table.csv does not list, is an InputError
    naming them; with partial (default: PARTIAL) a missing run is left out and recorded in
    MISSING, never counted as failed. A run failed only where its metrics.json says so."""
    partial = PARTIAL if partial is None else partial
    key = (os.path.abspath(d), partial)
    if CACHE and key in _LOADED:
        return _LOADED[key]
    if not os.path.isdir(d):
        raise InputError(f"{d}: not a directory (a `wmr compare --out` directory)")
    runs, missing = {}, []
    for row in _table_rows(d):
        parts, run, why = _load_run(d, row)
        if run is None:
            missing.append(("/".join(parts), why))
        else:
            runs[parts] = run
    unlisted = sorted(_run_dirs(d) - set(runs) - {tuple(m.split("/")) for m, _ in missing})
    if unlisted:
        raise InputError(f"{d}: run folders table.csv does not list (an edited table?): "
                         + ", ".join("/".join(u) for u in unlisted))
    if missing and not partial:
        raise InputError(f"{d}: {len(missing)} listed run(s) missing or unreadable: "
                         + "; ".join(f"{r} ({why})" for r, why in missing)
                         + " (an incomplete copy? `--partial` reports without them, and says so)")
    if CACHE:  # each input read once: what was checked is what the report uses
        _LOADED[key] = runs
        MISSING.extend((d, r, why) for r, why in missing)
    elif missing:
        MISSING.extend(x for x in ((d, r, why) for r, why in missing) if x not in MISSING)
    return runs


def load_sweep(d):
    """(sweep.json, results.jsonl's lines) of a `wmr sweep` directory; InputError naming the
    file and line of anything that is not one (a torn last line included)."""
    import tool_output

    def text(name):
        path = os.path.join(d, name)
        try:
            with tool_output.open_regular(path) as f:
                return path, f.read()
        except (OSError, ValueError) as e:
            raise InputError(f"{path}: cannot read it ({e}): not a `wmr sweep --out` directory?")
    path, t = text("sweep.json")
    try:
        man = json.loads(t)
    except ValueError as e:
        raise InputError(f"{path}: not JSON ({e})")
    path, t = text("results.jsonl")
    lines = []
    for n, x in enumerate(t.splitlines(), 1):
        if x.strip():
            try:
                lines.append(json.loads(x))
            except ValueError as e:
                raise InputError(f"{path}:{n}: not a JSON line ({e}): a torn or edited results.jsonl")
    if not isinstance(man, dict) or not all(isinstance(x, dict) and "controller" in x and "plant" in x for x in lines):
        raise InputError(f"{d}: sweep.json or a results.jsonl line is not a sweep's (an object with its controller "
                         "and plant)")
    return man, lines


PARTIAL = False  # tools/report.py --partial
CACHE = False  # tools/report.py: every compare directory read once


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


def _idx(m, key):
    return fmt(index(m, key)) if m else "n/a"


def factorial_tables(cells):
    """Markdown lines: one table per (base scenario, plant)."""
    out = []
    keys = sorted({(b, p) for b, p, _, _, _ in cells}, key=lambda k: (k[0], plant_key(k[1])))
    for b, p in keys:
        sub = {k: v for k, v in cells.items() if k[0] == b and k[1] == p}
        out += [f"### {b}, {p}", "",
                "| controller | structure | FTDO | switching | primary [m] | position RMSE [m] | heading RMSE [rad] | "
                "window RMSE x / y [m] | window RMSE theta [rad] | status |", "|---|---|---|---|---|---|---|---|---|---|"]
        for k in sorted(sub, key=lambda k: (order_key(k[4]), k[2] != "paper", not k[3])):
            r = sub[k]
            m = r["metrics"]
            sw = switching(r["scn"], k[4])
            if m is None:
                out.append(f"| {k[4]} | {k[2]} | {'on' if k[3] else 'off'} | {sw} | not run | | | | | not run |")
                continue
            w = window_axes(m)
            status = "ok" if m.get("complete") else f"failed: {m.get('failure')}"
            out.append(f"| {k[4]} | {k[2]} | {'on' if k[3] else 'off'} | {sw} | {_idx(m, 'primary')} | {_idx(m, 'position_rmse')} | "
                       f"{_idx(m, 'heading_rmse')} | {' / '.join(fmt(w[a]['rmse']) for a in ('x', 'y')) if w else 'n/a'} | "
                       f"{fmt(w['theta']['rmse']) if w else 'n/a'} | {status} |")
        out.append("")
    return out


def _cell_ratio(on, off, key):
    """on / off of index `key` for two factorial runs, failures as in report_stats.ratio_of."""
    if on is None or off is None or on["metrics"] is None or off["metrics"] is None:
        return None
    val = lambda r: St.outcome(bool(r["metrics"].get("complete")), index(r["metrics"], key) if r["metrics"].get("complete") else None)
    return St.ratio_of(val(on), val(off), unit_of(key))


def factorial_effects(cells, key="primary"):
    """{controller: {"ftdo": [ratios on/off], "structure": [extended/paper]}}: per cell, of index
    `key`; a failed side gives 0 or inf (never dropped)."""
    eff = {}
    for (b, p, s, f, c), r in cells.items():
        e = eff.setdefault(c, {"ftdo": [], "structure": []})
        if f:
            rr = _cell_ratio(r, cells.get((b, p, s, False, c)), key)
            if rr is not None:
                e["ftdo"].append(rr)
        if s == "extended":
            rr = _cell_ratio(r, cells.get((b, p, "paper", f, c)), key)
            if rr is not None:
                e["structure"].append(rr)
    return eff


def factorial_statements(cells):
    out = []
    eff = factorial_effects(cells)
    for c in sorted(eff, key=order_key):
        e = eff[c]
        out.append(f"- {c}, FTDO on / off, primary index: {ratio_summary(e['ftdo'])}.")
        out.append(f"- {c}, extended / paper structure, primary index: {ratio_summary(e['structure'])}.")
    wins, n = {}, 0
    groups = sorted({k[:4] for k in cells}, key=lambda k: (k[0], plant_key(k[1]), k[2] != "paper", not k[3]))
    lines = []
    for g in groups:
        runs = {k[4]: r["metrics"] for k, r in cells.items() if k[:4] == g and r["metrics"]}
        rk = ranking(runs)
        if not rk:
            continue
        n += 1
        top = St.best(dict(rk), "m")
        for c in top:
            wins[c] = wins.get(c, 0) + 1
        lines.append(f"  - {g[0]}, {g[1]}, {g[2]}, FTDO {'on' if g[3] else 'off'}: {ranking_text(rk, 'm')}")
    if n:
        out.append("- First (alone or tied) by the primary index in " + ", ".join(
            f"{c} {wins[c]}" for c in sorted(wins, key=lambda c: (-wins[c], order_key(c)))) + f" of {n} cells. Per cell "
                   f"('=': a tie within {pct(TIE_REL)} or {fmt(TIE_ABS['m'])} m):")
        out.extend(lines)
    out.extend(plant_sensitivity(cells))
    return out


def plant_sensitivity(cells):
    """Per controller: cell by cell, whether the FTDO makes the plant gap |MuJoCo - analytic| of the
    primary index larger or smaller; a direction is stated only when every cell agrees."""
    out = []
    per = {}
    for (b, p, s, f, c), r in cells.items():
        if p != "mujoco" or not f:
            continue
        gap = lambda obs: _gap(cells.get((b, "mujoco", s, obs, c)), cells.get((b, "analytic", s, obs, c)))
        on, off = gap(True), gap(False)
        if on is not None and off is not None:
            per.setdefault(c, []).append(St.ratio_of(on, off, "m"))
    for c in sorted(per, key=order_key):
        out.append(f"- {c}: plant gap |MuJoCo - analytic| of the primary index, FTDO on / off, cell by cell: "
                   f"{ratio_summary(per[c])}.")
    return out


def _gap(mj, an):
    ok = lambda r: r is not None and r["metrics"] is not None and r["metrics"].get("complete")
    if not ok(mj) or not ok(an):
        return None
    return abs(index(mj["metrics"], "primary") - index(an["metrics"], "primary"))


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
    out = ["| controller | scenario | plant | switching: base / ablation | primary [m] | position RMSE [m] | "
           "heading RMSE [rad] | chattering [N m/s] | saturation fraction | status |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for (sc, p, c), b, s in rows:
        bm, sm = b["metrics"], s["metrics"]
        cell = lambda f: f"{f(bm)} / {f(sm)}"
        st = "ok" if _ok(b) and _ok(s) else "; ".join(
            f"{n} failed: {r['metrics'].get('failure') if r['metrics'] else 'not run'}" for n, r in (("base", b), ("sign", s)) if not _ok(r))
        out.append(f"| {c} | {sc} | {p} | {switching(b['scn'], c)} / {switching(s['scn'], c)} | "
                   + " | ".join(cell(lambda m, k=k: _idx(m, k)) for k in ("primary", "position_rmse", "heading_rmse")) + " | "
                   f"{cell(lambda m: fmt(m['chattering'], 3) if m else 'n/a')} | "
                   f"{cell(lambda m: fmt(m['saturation_fraction'], 3) if m else 'n/a')} | {st} |")
    return out


def sign_statements(rows):
    per = {}
    for (sc, p, c), b, s in rows:
        e = per.setdefault(c, ([], [], []))
        e[0].append(_cell_ratio(s, b, "primary"))
        e[1].append(_cell_ratio(s, b, "chattering"))
        if _ok(b) and _ok(s):
            e[2].append((b["metrics"]["saturation_fraction"], s["metrics"]["saturation_fraction"]))
    out = []
    for c in sorted(per, key=order_key):
        e = per[c]
        sat = e[2]
        out.append(f"- {c}, ablation / base: primary index {ratio_summary(e[0])}; chattering {ratio_summary(e[1])}"
                   + (f"; saturation fraction {min(x for x, _ in sat):.3g}-{max(x for x, _ in sat):.3g} base, "
                      f"{min(y for _, y in sat):.3g}-{max(y for _, y in sat):.3g} ablation" if sat else "") + ".")
    return out


def write_atomic(path, text):
    import tool_output
    tool_output.write_text(path, text)
