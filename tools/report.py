#!/usr/bin/python3
"""Writes results/README.md, the benchmark report: the verdict first, from a `wmr compare`
directory of the held-out test suite (and the same suite with each tuning seed's gains), then
the paper's two scenarios from COMPARE_DIR (all controllers, both plants, plus two side-slip runs
it makes itself), the factorial, the sign ablation and the sweeps; and rewrites the one verdict
line of README.md between its markers. Every number and every conclusion is computed from those
runs (thresholds in tools/report_lib.py, statistics in tools/report_stats.py); the only typed-in
numbers are the paper's own.

    /usr/bin/python3 tools/report.py COMPARE_DIR --out REPORT.md [--wmr build/wmr] [--figures DIR]
        [--runs DIR] [--readme README.md] [--force] [--partial] [--sweep SWEEP_DIR]
        [--factorial FACTORIAL_DIR] [--sign SIGN_DIR] [--noise NOISE_SWEEP_DIR ...]
        [--suite SUITE_DIR] [--suite-seeds SUITE_DIR_seedN ...] [--suite-cells SUITE_DIR_CELL ...]
        [--robots ROBOTS_COMPARE_DIR]
The outputs follow the CLI's contract (tools/tool_output.py): an existing one needs --force.
Its summary figures (scorecard, scorecard-realistic, tradeoff, tuning-convergence, the noise heat
maps), each as .pdf and .png two journal columns wide (7.16 in), are also drawn one column wide
(3.5 in), <figure>-1col: the scorecards for the last plant (MuJoCo) alone with the scenarios down
the page, the trade-off's panels one above the other, the tuning curves and the heat maps two
panels a row.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_lib as L  # noqa: E402
import report_stats as St  # noqa: E402
import plot_style  # noqa: E402
import report_noise  # noqa: E402
import report_robots  # noqa: E402
import report_protocol  # noqa: E402
import report_suite  # noqa: E402
import leaderboard  # noqa: E402
import tool_output as O  # noqa: E402
import wmr_list  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TUNING_RECORD = os.path.join(ROOT, "configs", "tuning", "record.json")
SEEDS_DIR = os.path.join(ROOT, "configs", "tuning", "seeds")
AXES = L.AXES
# The paper's proposed controller: the published row, the side-slip runs and the paired tests are about it.
PROPOSED = L.REFERENCE
SCEN = {"paper-line": "Scenario 1: straight line (section 3.1, Table 3)",
        "paper-sine": "Scenario 2: sine path (section 3.2, Table 4)"}
# The proposed controller's published indices (the paper's Tables 3-4); the baselines' did not survive.
PAPER = {"paper-line": {"rmse": (0.151, 0.095, 0.059), "ise": (0.456, 0.180, 0.109)},
         "paper-sine": {"rmse": (0.266, 0.189, 0.124), "ise": (0.471, 0.265, 0.214)}}
FIGS = (("trajectory", "2D path and distance to the reference (Fig. 4b / 8b)"), ("states", "x, y, theta (Fig. 5a / 9a)"),
        ("errors", "tracking errors (Fig. 5b / 9b)"), ("inputs", "wheel torques, both plants (Fig. 6a / 10a)"),
        ("observer", "FTDO estimate against the disturbance, both plants (Fig. 6b / 10b)"),
        ("indices", "the primary index, RMSE and ISE per axis (Fig. 7 / 11)"), ("plant-gap", "MuJoCo minus analytic tracking error"))


# ---------------------------------------------------------------- pure sections

def config_line(runs_sc):
    """What the runs of one scenario were configured with, read from their scenario.yaml."""
    pairs = [(c, r["scn"]) for (_, _, c), r in sorted(runs_sc.items()) if r["scn"]]
    if not pairs:
        return []
    scn = pairs[0][1]
    eta = {}
    for c, s in pairs:
        sl = L.get(s, f"controllers.{c}.second_layer", None)
        if not isinstance(sl, dict):  # a controller without a second layer has no weights to state
            continue
        eta.setdefault(c, set()).add(f"({L.fmt(sl.get('eta1'))}, {L.fmt(sl.get('eta2'))})"
                                     + (", heading-aligned" if sl.get("heading_aligned") else ""))
    gains = sorted({L.fmt(L.get(s, "guidance.lateral_gain", None)) for _, s in pairs})
    obs = L.observer_users(pairs)
    return [f"Configuration (from the runs' scenario.yaml): {scn.get('description', '')}; mass scale "
            f"{L.fmt(L.get(scn, 'uncertainty.mass_scale', None))}, inertia scale "
            f"{L.fmt(L.get(scn, 'uncertainty.inertia_scale', None))}; second-layer weights (eta1, eta2): "
            + ", ".join(f"{c} {' or '.join(sorted(v))}" for c, v in sorted(eta.items(), key=lambda kv: L.order_key(kv[0])))
            + f"; guidance.lateral_gain {' or '.join(gains)}; FTDO used by: {', '.join(obs) if obs else 'none'}. "
            + L.switching_note(pairs), ""]


def table_indices():
    """The per-scenario tables' own columns before the axes: `wmr list --json`'s report_table
    indices in its order, the primary (key "primary") first."""
    return ["primary" if e["described"] else e["name"] for e in L.index_entries() if e["report_table"]]


def index_heading(k):
    """A column's heading: the primary by its role, any other index by its label, with the unit."""
    return f"primary [{L.unit_of(k)}]" if k == "primary" else L.heading_of(k)


def scenario_table(sc, rows, runs):
    """rows: table.csv rows of one scenario; runs: load_compare output."""
    keys = table_indices()
    out = ["| plant | controller | switching | " + "".join(f"{index_heading(k)} | " for k in keys)
           + "settling x / y / theta [s] | RMSE x / y / theta | window RMSE x / y / theta | ISE x / y / theta | status |",
           "|---|---|---|" + "---|" * (len(keys) + 5)]
    if sc in PAPER:
        p = PAPER[sc]
        out.append(f"| paper (MATLAB), published | {PROPOSED} | " + "not published | " * (1 + len(keys))
                   + f"not available | {' / '.join(map(str, p['rmse']))} | not published | "
                   f"{' / '.join(map(str, p['ise']))} | |")
    for r in sorted(rows, key=lambda r: (L.plant_key(r["plant"]), L.order_key(r["controller"]))):
        run = runs.get((sc, r["plant"], r["controller"]))
        m = run["metrics"] if run else None
        sw = L.switching(run["scn"], r["controller"]) if run and run["scn"] else "unknown"
        if m is None:
            status = "missing from these inputs (--partial)" if run is None else r["status"]
            out.append(f"| {r['plant']} | {r['controller']} | {sw} | " + "| " * (len(keys) + 4) + f"{status} |")
            continue
        ax, w = m["axes"], L.window_axes(m)
        out.append(f"| {r['plant']} | {r['controller']} | {sw} | "
                   + " | ".join(L.fmt(L.index(m, k)) for k in keys) + " | "
                   f"{' / '.join(L.fmt(ax[a]['settling_time']) for a in AXES)} | "
                   f"{' / '.join(L.fmt(ax[a]['rmse']) for a in AXES)} | "
                   f"{' / '.join(L.fmt(w[a]['rmse']) for a in AXES) if w else 'n/a'} | "
                   f"{' / '.join(L.fmt(ax[a]['ise']) for a in AXES)} | {r['status']} |")
    starts = sorted({m["window"]["start"] for (s, _, _), x in runs.items() if s == sc
                     for m in [x["metrics"]] if m and m.get("window")})
    out += ["", "Units: m and rad, ISE in m^2 s and rad^2 s. Position RMSE: of the Euclidean position error. Window: "
            "the indices from the disturbance onset, t >= " + (" or ".join(L.fmt(s) for s in starts) if starts else "(none)")
            + " s (metrics.json `window`).", ""]
    return out


def comparison_section(runs, ref=PROPOSED):
    cells = {}
    for (sc, p, c), r in runs.items():
        cells.setdefault((sc, p), {})
        if r["metrics"]:
            cells[(sc, p)][c] = r["metrics"]
    bullets, verdict = L.comparison_statements(cells, ref)
    out = ["## What the paper's scenarios show", ""] + bullets + [""]
    ms = [m for cs in cells.values() for m in cs.values() if m.get("complete")]
    out.append("- " + L.transient_statement(L.transient_share(ms)))
    for sc in sorted({k[0] for k in cells}):
        m = cells.get((sc, "analytic"), {}).get(ref)
        if m and sc in PAPER:
            out.append(f"- {sc}, {ref} on the analytic plant against the paper's published RMSE: "
                       + L.paper_statements(m["axes"], PAPER[sc]["rmse"]) + ".")
    out += ["", verdict + " The benchmark's verdict is the held-out test suite's (top of this report). Caveats that bear on this: the baselines are rebuilt from their published "
            "descriptions (their equations and gains are not available; docs/model.md, Controllers), and the robot "
            "parameters and initial poses are our choices.", ""]
    return out


def gap_section(gaps, runs):
    out = ["## Analytic model against contact physics", "",
           "| scenario | controller | switching | RMS gap x [m] | RMS gap y [m] | RMS gap theta [rad] | MuJoCo - analytic RMSE x / y / theta |",
           "|---|---|---|---|---|---|---|"]
    for g in gaps:
        run = runs.get((g["scenario"], "mujoco", g["controller"]))
        sw = L.switching(run["scn"], g["controller"]) if run and run["scn"] else "unknown"
        out.append(f"| {g['scenario']} | {g['controller']} | {sw} | {float(g['gap_x']):.4g} | {float(g['gap_y']):.4g} | "
                   f"{float(g['gap_theta']):.4g} | {float(g['d_rmse_x']):+.4g} / {float(g['d_rmse_y']):+.4g} / "
                   f"{float(g['d_rmse_theta']):+.4g} |")
    out.append("")
    # the RMS of the Euclidean gap: sqrt(gap_x^2 + gap_y^2), both in m
    pos = lambda g: math.hypot(float(g["gap_x"]), float(g["gap_y"]))
    worst, best = max(gaps, key=pos), min(gaps, key=pos)
    out.append(f"- The largest position gap (RMS of the Euclidean gap) is {worst['controller']} on {worst['scenario']} "
               f"({pos(worst):.3g} m), the smallest {best['controller']} on {best['scenario']} ({pos(best):.3g} m).")
    per = {}
    for g in gaps:
        per.setdefault(g["scenario"], []).append(g)
    smallest = {sc: min(gs, key=pos)["controller"] for sc, gs in sorted(per.items())}
    winners = sorted(set(smallest.values()), key=L.order_key)
    counts = ", ".join(f"{c} in {sum(1 for v in smallest.values() if v == c)} of {len(smallest)}" for c in winners)
    obs = L.observer_users([(c, r["scn"]) for (_, _, c), r in runs.items() if r["scn"]])
    out.append("- Smallest position gap per scenario: " + ", ".join(f"{sc}: {c}" for sc, c in smallest.items())
               + f" ({counts} scenarios). Controllers using the FTDO in these runs: {', '.join(obs) if obs else 'none'};"
               " whether the observer causes a smaller gap needs the same controller with it on and off "
               "(the factorial section, `--factorial`).")
    out.append("- What MuJoCo has and eq. (5) lacks (sizes in models/README.md): wheel spin inertia, the chassis' "
               "centre of mass ahead of the axle, which couples speed and yaw (m d v omega) and turns the lateral "
               "disturbance force into a yaw torque, soft-contact creep, and pitch.")
    return out


def sideslip_section(vals, disturbance):
    """vals: {variant: (max |v_lat|, max |e_x|, max |e_y|)}."""
    out = [f"- **Side-slip under the paper's lateral disturbance** (line scenario, {PROPOSED}; disturbance "
           f"{disturbance}, from scenario.yaml):", "",
           "  | plant | max lateral slip speed [m/s] | max abs e_x / e_y [m] |", "  |---|---|---|"]
    for k, label in (("as_printed", "analytic, eq. (5) as printed"), ("exact", "analytic, exact constraint (default)"),
                     ("mujoco", "MuJoCo contact")):
        v = vals[k]
        out.append(f"  | {label} | {v[0]:.3g} | {v[1]:.3g} / {v[2]:.3g} |")
    ap, mj, ex = vals["as_printed"][0], vals["mujoco"][0], vals["exact"][0]
    out += ["", f"  Under eq. (5) as printed the robot slides sideways at up to {ap:.2g} m/s (u1 acts along the "
            f"heading only); on MuJoCo's wheel contacts the slip peaks at {mj:.2g} m/s, "
            + (f"{L.xf(ap / mj)}x less" if mj > 0 else "none")
            + f", and the `exact` constraint gives {ex:.2g} m/s.", ""]
    return out


def describe_vary(vary):
    out = []
    for v in vary:
        dist = next(k for k in ("uniform", "normal", "choice", "levels", "draw_index") if k in v)
        keys = v["keys"]
        kt = keys[0] if len(keys) == 1 else f"{keys[0]} and {len(keys) - 1} more keys (one value)"
        out.append(f"`{kt}` {dist} {v[dist]}" + ("" if v.get("mode", "absolute") == "absolute" else f" ({v['mode']})"))
    return "; ".join(out)


def _q(s, key, q):
    v = s["indices"][key][q]
    return "failed" if v == math.inf else L.fnum(v)


def sweep_section(man, base_scn, lines, fig_rel, title=None):
    """man: sweep.json; base_scn: the resolved base scenario (hash checked by the caller); title:
    the section's heading (default: the sweep's name)."""
    summ = L.sweep_summary(lines)
    ref = PROPOSED
    paired = L.paired_differences(lines, ref)
    sw = lambda c: L.switching(base_scn, c)
    varied_ctrl = sorted({k for v in man["vary"] for k in v["keys"] if k.startswith("controllers.")})
    # the failure classes that occur anywhere in the sweep (at least one column)
    shown = [c for c in L.FAILURE_CLASSES if any(summ[k]["classes"][c] for k in summ)] or ["divergence"]
    conditions = [p for p in man.get("overlays", []) if "conditions" in os.path.normpath(p).split(os.sep)]
    out = [title or f"## Robustness: a Monte Carlo sweep (`{man['sweep']}`)", "",
           f"Base `{man['base']}`" + (f" with the overlays {', '.join(f'`{p}`' for p in man['overlays'])} (their gains"
                                      + (", and the sensing and actuation of " + ", ".join(f"`{p}`" for p in conditions)
                                         if conditions else "") + ")"
                                      if man.get("overlays") else " with its own gains") +
           f", {man['draws']} draws (seed {man['seed']}), controllers "
           f"{', '.join(man['controllers'])}, plants {', '.join(man['plants'])}, fixed sets {man['sets'] or 'none'}; "
           f"drawn (sweep.json): {describe_vary(man['vary'])}. " + L.switching_note([(c, base_scn) for c in man["controllers"]],
                                                                   "the sweep's resolved base scenario, its hash checked against sweep.json")
           + (f" Varied controller keys: {', '.join(varied_ctrl)}." if varied_ctrl else ""),
           "", "Per draw: the primary index, the position RMSE and the heading RMSE, never summed; their median and p95 "
           "(nearest rank) over every draw with a failed draw ranked worst ('failed' when it decides the quantile), and "
           "over the complete runs. Failed draws are counted by what happened (their failure_reason, docs/cli.md): "
           + ", ".join(f"{c} ({L.FAILURE_LABELS[c]})" for c in L.FAILURE_CLASSES) + "; the table names the classes "
           "that occur.", "",
           f"| controller | plant | switching | draws | failed: {' / '.join(shown)} | primary [m] median / p95, "
           "every draw | primary median / p95 / worst, complete runs | position RMSE [m] median / p95, every draw | "
           "heading RMSE [rad] median / p95, every draw |", "|---|---|---|---|---|---|---|---|---|"]
    keys = sorted(summ, key=L.sweep_key)
    for k in keys:
        s = summ[k]
        cl = s["classes"]
        out.append(f"| {k[0]} | {k[1]} | {sw(k[0])} | {s['draws']} | {s['failed']}: {' / '.join(str(cl[c]) for c in shown)} "
                   f"| {_q(s, 'primary', 'median_all')} / {_q(s, 'primary', 'p95_all')} | "
                   f"{_q(s, 'primary', 'median')} / {_q(s, 'primary', 'p95')} / {_q(s, 'primary', 'worst')} | "
                   f"{_q(s, 'position_rmse', 'median_all')} / {_q(s, 'position_rmse', 'p95_all')} | "
                   f"{_q(s, 'heading_rmse', 'median_all')} / {_q(s, 'heading_rmse', 'p95_all')} |")
    fails = [k for k in keys if summ[k]["failed"]]
    out.append("")
    if fails:
        out.append("Failures: " + "; ".join(f"{k[0]} on {k[1]}: " + ", ".join(
            f"{n} {c}" for c, n in summ[k]["classes"].items() if n) + " (e.g. " + "; ".join(summ[k]["examples"]) + ")"
            for k in fails) + ".")
    else:
        out.append("Failures: none.")
    out += [""] + L.sweep_rank_statements(summ) + [""]
    n_fam = len(paired)
    out += [f"**Paired against {ref}** (the paper's controller): every controller sees the same draws, so each draw "
            f"compares the controller's primary index with {ref}'s on the same plant. Nothing is dropped: a failed run "
            f"loses to a complete one, two failures tie, and values within {L.pct(L.TIE_REL)} or {L.fmt(L.TIE_ABS['m'])} m "
            f"tie. The ratio controller / {ref}: its median over the draws with a distribution-free 95 % CI (order "
            f"statistics); a two-sided Wilcoxon signed-rank p (failures as the largest losses, ties ranked and then neutral, Pratt), "
            f"Holm-corrected over the {n_fam} tests of this table; a difference is stated when the Holm p < {L.ALPHA} "
            f"and the CI excludes 1.", "",
            f"| controller | plant | switching | draws | wins / ties / losses | failed: it / {ref} | median ratio [95 % CI] | "
            f"Wilcoxon p | Holm p | verdict |", "|---|---|---|---|---|---|---|---|---|---|"]
    for k in sorted(paired, key=L.sweep_key):
        r = paired[k]
        out.append(f"| {k[0]} | {k[1]} | {sw(k[0])} | {r['n']} | {r['wins']} / {r['ties']} / {r['losses']} | "
                   f"{r['a_failed']} / {r['b_failed']} | {St.fmt_ratio(r['ratio'])} {St.fmt_ci(r['ci'])} | "
                   f"{L.fnum(r['p'], 2)} | {L.fnum(r['p_holm'], 2)} | {L.paired_verdict(k[0], ref, r)} |")
    out.append("")
    if fig_rel:
        out += [f"![Primary index, position and heading RMSE over the sweep, failures marked]({fig_rel})", ""]
    return out


def factorial_section(cells):
    out = ["## Controller x FTDO x structure x plant, on the paper's scenarios", "",
           "Each scenario with the FTDO on and off and the second layer as published (`paper`) or with the "
           "heading-aligned weights and lateral guidance (`extended`); every cell's configuration is checked against "
           "its name (use_observer, second_layer.heading_aligned, guidance.lateral_gain in its scenario.yaml). "
           "Window: from the disturbance onset. "
           + L.switching_note([(k[4], r["scn"]) for k, r in sorted(cells.items())]), ""]
    out += L.factorial_tables(cells)
    out += [f"Effects, cell by cell (ratio of the primary index, both values floored at {L.fmt(L.TIE_ABS['m'])} m, "
            f"below which two errors are both zero in practice; within 1 +- {L.pct(L.NEGLIGIBLE)} counts as no change, "
            "a failed side as 0 or infinite; a direction is given only where no cell points the other way):", ""]
    out += L.factorial_statements(cells) + [""]
    return out


def sign_section(rows):
    out = ["## Switching function ablation: base against sign", "",
           "The same scenarios with the paper's sign switching (the `--sign` directory) against the base runs; each "
           "side's switching function is read from its scenario.yaml.", ""]
    out += L.sign_table(rows) + [""] + L.sign_statements(rows) + [""]
    return out


# ---------------------------------------------------------------- I/O

def read_csv(path):
    """A table wmr wrote; InputError naming the file (and row) when it is not one."""
    try:
        with O.open_regular(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, ValueError, csv.Error) as e:
        raise L.InputError(f"{path}: cannot read it ({e})")
    for n, r in enumerate(rows, 2):
        if None in r or None in r.values():
            raise L.InputError(f"{path}:{n}: a row with missing fields (a torn or edited file)")
    return rows


def column(path, name):
    return [float(r[name]) for r in read_csv(path)]


SIDESLIP = ("as_printed", "exact", "mujoco")  # the side-slip runs, in --runs/report-sideslip/
FORCE = [False]  # report.py --force: the side-slip runs may replace earlier ones


def check_sideslip_runs(a):
    """The side-slip runs are outputs too: checked before any work, replaced only with --force."""
    for k in SIDESLIP:
        O.output_folder("report", os.path.join(a.runs, "report-sideslip", k), a.force, a.wmr, kind="run",
                        what="--runs", create=False)


def run(wmr, args):
    res = subprocess.run([wmr, "run"] + args + (["--force"] if FORCE[0] else []) + ["--quiet"], capture_output=True,
                         text=True)
    if res.returncode == 2:
        sys.exit(f"report: wmr run {' '.join(args)} failed:\n{res.stderr}")
    return res.returncode


def sideslip(wmr, runs_dir):
    tmp = os.path.join(runs_dir, "report-sideslip")
    line = os.path.join(ROOT, "configs", "paper", "line.yaml")
    common = ["--controller", PROPOSED, "--set", "limits.max_position_error=1000"]
    run(wmr, [line, "--plant", "analytic", "--set", "plant.constraint=as_printed", "--out", os.path.join(tmp, "as_printed")] + common)
    run(wmr, [line, "--plant", "analytic", "--out", os.path.join(tmp, "exact")] + common)
    run(wmr, [line, "--plant", "mujoco", "--out", os.path.join(tmp, "mujoco")] + common)
    vals = {}
    for k in ("as_printed", "exact", "mujoco"):
        d = os.path.join(tmp, k)
        with open(os.path.join(d, "metrics.json")) as f:
            m = json.load(f)
        vals[k] = (max(abs(v) for v in column(os.path.join(d, "timeseries.csv"), "v_lat")),
                   m["axes"]["x"]["max_abs"], m["axes"]["y"]["max_abs"])
    scn = L.load_yaml(os.path.join(tmp, "exact", "scenario.yaml"))
    dist = ", ".join(f"d_{x['axis']} = {L.fmt(x.get('value'))} on [{L.fmt(x['start'])}, {L.fmt(x['end'])}) s"
                     for x in scn.get("disturbances") or [] if x.get("type") == "constant")
    return vals, dist or "none constant"


def fnv1a64(text):
    h = 0xcbf29ce484222325
    for c in text.encode():
        h = ((h ^ c) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def sweep_base(wmr, man):
    """The sweep's resolved base scenario, checked against sweep.json's hash."""
    base = man["base"]
    if not os.path.isabs(base) and not os.path.exists(base):
        base = os.path.join(ROOT, base)  # sweep.json's base is relative to where the sweep ran
    overlays = [p if os.path.isabs(p) or os.path.exists(p) else os.path.join(ROOT, p) for p in man.get("overlays", [])]
    cmd = [wmr, "validate", base, "--print"] + [a for s in man["sets"] for a in ("--set", s)] + \
        [a for p in overlays for a in ("--overlay", p)]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit(f"report: {' '.join(cmd)} failed:\n{res.stderr}")
    if fnv1a64(res.stdout) != man["base_scenario_fnv1a64"]:
        sys.exit(f"report: the sweep's base {base} no longer resolves to the scenario the sweep ran "
                 f"(fnv1a64 {fnv1a64(res.stdout)} != {man['base_scenario_fnv1a64']}); rerun the sweep")
    return L.parse_yaml(res.stdout)


def paper_verdict_line(runs):
    """The paper's two scenarios in one line of the verdict: best by the primary index per cell."""
    cells = {}
    for (sc, p, c), r in runs.items():
        if r["metrics"]:
            cells.setdefault((sc, p), {})[c] = r["metrics"]
    parts = []
    for (sc, p) in sorted(cells, key=lambda k: (k[0], L.plant_key(k[1]))):
        top = St.best(dict(L.ranking(cells[(sc, p)])), "m")
        parts.append(f"{sc} on {p}: {' = '.join(top) if top else 'every run failed'}")
    return ("The paper's two scenarios (reported below as the paper's, beside its published numbers), "
            "best by the primary index: " + "; ".join(parts) + ".")


def seeds_part(a):
    """(seed verdicts, reason when there are none)."""
    if a.suite_seeds:
        try:
            return report_suite.seed_verdicts(a.suite_seeds, "m"), None
        except (OSError, ValueError) as e:
            sys.exit(f"report: {e}")
    have = os.path.isdir(SEEDS_DIR) and any(f.startswith("benchmark-seed") for f in os.listdir(SEEDS_DIR))
    return {}, ("the test suite was not run with the tuning seeds' gains (--suite-seeds)" if have else
                f"no {os.path.relpath(SEEDS_DIR, ROOT)}/benchmark-seed<N>.yaml: tools/tune.py writes them")


def suite_parts(a, runs, rel_fig, styles, extra=()):
    """(verdict lines, the suite's section, the README's sentence or None); extra: the verdict's
    lines on the rest of the report (robustness sweep, robots)."""
    if not a.suite:
        return (["## Verdict", "", "No held-out test suite in this report (`tools/report.py --suite DIR`): without one "
                 "there is no verdict, only the paper's scenarios below.", ""], [], None)
    suite = L.load_compare(a.suite)
    if not suite:
        sys.exit(f"report: {a.suite} holds no runs")
    try:
        by = report_suite.tables(suite, "primary")
        label = report_suite.primary_label(suite)
    except ValueError as e:
        sys.exit(f"report: {a.suite}: {e}")
    v = report_suite.verdicts(by, "m")
    seeds, why = seeds_part(a)
    n_comp = sum(len(x["pairs"]) for x in v.values())
    for width in ("two", "one"):  # scorecard.png and, one column wide, scorecard-1col.png
        report_suite.scorecard(by, "m", os.path.join(a.figures, "scorecard.png"),
                               "Held-out test suite: primary index / the scenario's best", width)
    head = report_suite.summary_lines(v, label, n_comp, report_suite.seeds_sentence(v, seeds, why),
                                      paper_verdict_line(runs), f"{rel_fig}/scorecard.png",
                                      untuned_lines(suite) + [report_suite.secondary_summary(suite, v)]
                                      + [x(v) if callable(x) else x for x in extra])
    for width in ("two", "one"):
        report_suite.tradeoff(suite, os.path.join(a.figures, "tradeoff.png"), styles,
                              "Held-out test suite: primary index against effort and chattering", width)
    body = suite_section(a, suite, by, v, seeds, why, rel_fig)
    return head, body, report_suite.readme_sentence(v, "results/README.md#verdict")


def untuned_lines(suite):
    """The suite's controllers the tuning record has no search for: they ran with their code's
    default gains, which a verdict beside tuned ones must say."""
    if not os.path.exists(TUNING_RECORD):
        return []
    with open(TUNING_RECORD) as f:
        tuned = {s["controller"] for s in json.load(f).get("studies", [])}
    left = sorted({c for (_, _, c) in suite} - tuned, key=L.order_key)
    if not left:
        return []
    return [f"Untuned: {', '.join(left)} ran with their code's default gains: the tuning record "
            f"({os.path.relpath(TUNING_RECORD, ROOT)}) has no search for them (they came after this protocol's "
            "tuning; the second protocol's retune tunes every controller). Their places compare defaults with tuned gains."]


def suite_section(a, suite, by, v, seeds, why, rel_fig):
    scns = {sc: r["scn"] for (sc, _, _), r in suite.items() if r["scn"]}
    out = ["## The held-out test suite", "",
           f"`{os.path.relpath(os.path.abspath(a.suite), ROOT)}`: {len(scns)} scenarios, every controller on "
           f"{', '.join(sorted(by, key=L.plant_key))}, each with its benchmark gains (the overlay "
           "`configs/tuning/benchmark.yaml`: the extended structure, each controller with its published observer "
           "setting); none of the scenarios is in the tuning suite.", "",
           "| scenario | description (its scenario.yaml) |", "|---|---|"]
    out += [f"| {sc} | {scns[sc].get('description', '')} |" for sc in sorted(scns)] + [""]
    for p in sorted(by, key=L.plant_key):
        out += [f"### Primary index [m], {p} plant", ""]
        out += report_suite.primary_table(by[p], "m", f"{len(by[p])} scenarios")
    out += ["### Each controller against the best", ""] + report_suite.tests_table(v)
    out += ["### Every pair", "", "The family the Holm correction runs over: every pair of controllers on both plants.",
            ""] + report_suite.pairs_table(v)
    if a.suite_cells:
        try:
            out += report_suite.cell_lines(report_suite.cell_tables(a.suite_cells), "m")
        except (OSError, ValueError) as e:
            sys.exit(f"report: {e}")
    out += ["### Secondary indices", "",
            "Each ranked like the primary (mean rank over the scenarios, failures last, ties within "
            f"{L.pct(L.TIE_REL)} of the larger value or the unit's floor).", ""]
    out += report_suite.secondary_lines(suite, v)
    out += [f"![Primary index against control effort and chattering]({rel_fig}/tradeoff.png)",
            f"([PDF]({rel_fig}/tradeoff.pdf), [one column]({rel_fig}/tradeoff-1col.pdf))", "",
            "### The verdict for each tuning seed", ""]
    if seeds:
        plants = sorted({p for s in seeds.values() for p in s}, key=L.plant_key)
        out += ["| gains | " + " | ".join(f"best on {p}" for p in plants) + " |", "|---|" + "---|" * len(plants),
                "| benchmark (configs/tuning/benchmark.yaml) | " + " | ".join(v[p]["best"] for p in plants) + " |"]
        out += [f"| tuning seed {s} | " + " | ".join(b.get(p, "n/a") for p in plants) + " |" for s, b in seeds.items()]
        out.append("")
    else:
        out += [f"Not checked: {why}.", ""]
    return out


def tuning_part(a, rel_fig):
    """report_tuning's figure (draw) and section when the tuning record exists."""
    if not os.path.exists(TUNING_RECORD):
        return ["## Tuning", "", f"No tuning record ({os.path.relpath(TUNING_RECORD, ROOT)}): tools/tune.py writes it.", ""]
    try:
        import report_tuning
    except ImportError:
        return ["## Tuning", "", "No tools/report_tuning.py to summarise the tuning record.", ""]
    with open(TUNING_RECORD) as f:
        record = json.load(f)
    for width in ("two", "one"):
        report_tuning.draw(record, a.figures, wmr_list.load(a.wmr), width)
    return report_tuning.section(record, rel_fig)


def paper_parts(a, runs, table, rel_fig):
    """The paper's scenarios: factorial, tables and figures, comparison, gap, side-slip, sign."""
    out = ["# The paper's two scenarios", "",
           "The scenarios the paper reports (configs/paper/, each with its own tuned gains), kept as the paper's: beside "
           "its published numbers; the benchmark's verdict is the held-out suite's, above.", ""]
    if a.factorial:
        try:
            out += factorial_section(L.factorial_cells(L.load_compare(a.factorial)))
        except ValueError as e:
            sys.exit(f"report: {a.factorial}: {e}")
    for sc in sorted({r["scenario"] for r in table}, key=lambda s: (s not in SCEN, s)):
        rows = [r for r in table if r["scenario"] == sc]
        out += [f"## {SCEN.get(sc, sc)}", ""] + config_line({k: v for k, v in runs.items() if k[0] == sc})
        if a.factorial:
            out += ["As published (each controller with its own observer setting, `" + os.path.basename(
                os.path.normpath(a.compare_dir)) + "`):", ""]
        out += scenario_table(sc, rows, runs)
        for fig, caption in FIGS:
            if os.path.exists(os.path.join(a.figures, f"{sc}-{fig}.png")):
                one = os.path.exists(os.path.join(a.figures, f"{sc}-{fig}-1col.pdf"))
                out += [f"![{sc} {caption}]({rel_fig}/{sc}-{fig}.png)", f"([PDF]({rel_fig}/{sc}-{fig}.pdf)"
                        + (f", [one column]({rel_fig}/{sc}-{fig}-1col.pdf))" if one else ")"), ""]
    out += comparison_section(runs)
    gap_path = os.path.join(a.compare_dir, "gap.csv")
    if os.path.exists(gap_path):
        out += gap_section(read_csv(gap_path), runs)
        out += sideslip_section(*sideslip(a.wmr, a.runs))
    if a.sign:
        try:
            rows = L.sign_rows(runs, L.load_compare(a.sign))
        except ValueError as e:
            sys.exit(f"report: {a.sign}: {e}")
        if not rows:
            sys.exit(f"report: {a.sign} has no run matching {a.compare_dir}")
        out += sign_section(rows)
    return out


def missing_part():
    """A partial report (--partial) says first which runs it lacks and what the verdict left out."""
    if not L.MISSING:
        return []
    out = [f"**A partial report**: {len(L.MISSING)} run(s) listed by their compare's table.csv are missing from "
           "these inputs and are left out (not counted as failed):", ""]
    out += [f"- `{os.path.basename(os.path.normpath(d))}/{r}`: {why}" for d, r, why in L.MISSING]
    if L.DROPPED:
        out += ["", "The verdict leaves out the scenarios where a controller's run is missing: "
                + "; ".join(f"{p} {sc} (no {', '.join(cs)})" for p, sc, cs in L.DROPPED) + "."]
    return out + [""]


def build(a):
    """(results/README.md's text, the main README's verdict sentence or None)."""
    table = read_csv(os.path.join(a.compare_dir, "table.csv"))
    runs = L.load_compare(a.compare_dir)
    rel_fig = os.path.relpath(a.figures, os.path.dirname(os.path.abspath(a.out)))
    styles = plot_style.controller_styles(wmr_list.load(a.wmr))
    sweep = None
    if a.sweep:
        sweep = L.load_sweep(a.sweep)
    order = [c["name"] for c in L._entries()]
    # the sweep's line names the verdict's best, known once the suite is ranked: a function of it
    extra = ([lambda v: L.sweep_headline(sweep[0], L.sweep_summary(sweep[1]), {p: x["best"] for p, x in v.items()})]
             if sweep else []) + \
        [x for x in [report_robots.headline(a.robots, order) if a.robots else None] if x]
    head, suite_body, sentence = suite_parts(a, runs, rel_fig, styles, extra)
    first = []
    if a.verdict:  # the second protocol's verdict opens the report; the first protocol's follows
        real = L.load_compare(a.verdict)
        ideal = L.load_compare(a.verdict_ideal) if a.verdict_ideal else None
        head2, body2, sentence, byf = report_protocol.section(real, ideal, rel_fig)
        for width in ("two", "one"):
            report_protocol.scorecard(byf, os.path.join(a.figures, "scorecard-realistic.png"),
                                      "Generated suite, realistic conditions: primary index / the scenario's best", width)
        first = ["## The first protocol's verdict", "",
                 "The first protocol judged the 12 scenarios of `configs/suites/test/` under the ideal conditions with "
                 "gains tuned under them; its verdict, as it was computed:", ""] + head[2:]
        head = head2 + body2
    elif a.verdict_pending:
        head = head[:2] + [f"The second protocol's verdict (the generated suite of `configs/suites/generated/` under "
                           f"`configs/conditions/realistic.yaml`, docs/benchmark.md) waits for its retune: "
                           f"{a.verdict_pending.replace(',', ', ')} not tuned yet under those conditions "
                           "([configs/TUNING.md](../configs/TUNING.md)). Until then, the first protocol's verdict:", ""] + head[2:]
    if a.verdict_pending and sentence:
        sentence = ("The second protocol's verdict (realistic sensing and actuation, 48 generated scenarios) waits for "
                    "its retune ([configs/TUNING.md](configs/TUNING.md)); the first protocol's, in the ideal world: "
                    + sentence)
    out = ["# Benchmark report", ""] + missing_part() + head + first
    out += ["Generated by `tools/run.sh` (the main job): `wmr compare` of the held-out test suite and of the paper's two",
            "scenarios with every controller on both plants, the sweeps, then `tools/plots.py` and `tools/report.py`.",
            "Every number and every conclusion here is computed from those runs (the thresholds are in",
            "`tools/report_lib.py`, the primary index is declared in [docs/benchmark.md](../docs/benchmark.md)); only the",
            "paper's published values are typed in, labelled as such. Gains: the overlays under `configs/tuning/`, how",
            "they were tuned: [configs/TUNING.md](../configs/TUNING.md). The proposed",
            "controller in depth: [ahftsmc.md](ahftsmc.md). The robot model: [models/README.md](../models/README.md).", ""]
    out += suite_body + tuning_part(a, rel_fig) + paper_parts(a, runs, table, rel_fig)
    slips = ([("generated suite, realistic conditions (the verdict)", L.load_compare(a.verdict))] if a.verdict else []) + \
        ([("generated suite, ideal conditions", L.load_compare(a.verdict_ideal))] if a.verdict_ideal else []) + \
        ([("held-out test suite, ideal conditions (first protocol)", L.load_compare(a.suite))] if a.suite else [])
    if slips:
        out += report_protocol.slip_lines(slips)
    if a.robots:
        out += report_robots.section(a.robots, order)
    if sweep:
        man, lines = sweep
        fig = os.path.join(a.figures, "robustness-boxplots.png")
        out += sweep_section(man, sweep_base(a.wmr, man), lines,
                             f"{rel_fig}/robustness-boxplots.png" if os.path.exists(fig) else None)
    if a.sweep_realistic:
        man, lines = L.load_sweep(a.sweep_realistic)
        fig = os.path.join(a.figures, "robustness-boxplots-realistic.png")
        out += sweep_section(man, sweep_base(a.wmr, man), lines,
                             f"{rel_fig}/robustness-boxplots-realistic.png" if os.path.exists(fig) else None,
                             f"## Robustness under the realistic conditions (`{man['sweep']}`, the verdict's gains)")
    if a.noise:
        out += noise_section(a, rel_fig)
    return "\n".join(out).rstrip("\n") + "\n", sentence


def leaderboard_page(a, sentence):
    """The leaderboard page's HTML from the inputs build() read (tools/leaderboard.py)."""
    fields = []
    if a.verdict:
        fields.append(leaderboard.field("generated suite, realistic conditions (the verdict)", "generated, realistic",
                                        L.load_compare(a.verdict)))
        if a.verdict_ideal:
            fields.append(leaderboard.field("generated suite, ideal conditions", "generated, ideal", L.load_compare(a.verdict_ideal),
                                            "The paper's world, beside the verdict: the first protocol's gains."))
    if a.suite:
        suite = L.load_compare(a.suite)
        fields.append(leaderboard.field("held-out test suite, ideal conditions (first protocol)", "test suite, ideal (first)",
                                        suite, " ".join(["The first protocol's verdict: 12 scenarios, gains tuned without "
                                                         "noise or delay."] + untuned_lines(suite))))
    if not fields:
        raise L.InputError("--page needs the runs of a verdict (--suite or --verdict)")
    verdict = [sentence] if sentence else []
    for fd in fields:
        verdict.append(f"**{fd['label']}**: " + "; ".join(
            f"best on the {report_suite.S_PLANT.get(p, p)} **{x['best']}** (mean rank {x['ranks'][x['best']]:.3g} of {len(x['ranks'])}"
            + (f", shared with {', '.join(x['shared'])}" if x["shared"] else "") + ")" for p, x in fd["v"].items()) + ".")
    page_dir = os.path.dirname(os.path.abspath(a.page))
    paper = {"label": "the paper's two scenarios (configs/paper/, each with its own tuned gains)",
             "runs": L.load_compare(a.compare_dir)}
    figs = [("scorecard-realistic.png", "Generated suite, realistic conditions: primary index over the scenario's best"),
            ("scorecard.png", "Held-out test suite (first protocol): primary index over the scenario's best"),
            ("tradeoff.png", "Held-out test suite: primary index against effort and chattering"),
            ("robustness-boxplots-realistic.png", "Robustness sweep under the realistic conditions, the verdict's gains"),
            ("robustness-boxplots.png", "Robustness sweep (200 draws of the paper's sine scenario)")]
    return leaderboard.page(fields, verdict, ROOT, page_dir,  # the sentence links from the README
                            os.path.relpath(a.figures, page_dir).replace(os.sep, "/"),
                            plot_style.controller_styles(wmr_list.load(a.wmr)),
                            os.path.relpath(os.path.abspath(a.out), page_dir).replace(os.sep, "/"),
                            extra_fields=[paper], figures=figs,
                            entrants=leaderboard.entrants_html(os.path.join(page_dir, "entrants"), page_dir))


def noise_section(a, rel_fig):
    sweeps = []
    for d in a.noise:
        try:
            man, lines = report_noise.load(d)
        except (OSError, ValueError) as e:
            sys.exit(f"report: {d}: {e}")
        sweeps.append((man, sweep_base(a.wmr, man), lines))
    return report_noise.section(sweeps, a.figures, rel_fig)


VERDICT_RE = re.compile(r"(<!-- verdict: written by tools/report.py -->\n).*?(\n<!-- /verdict -->)", re.S)


def readme_text(path):
    """The README's text; exit 2 unless it holds the verdict's markers."""
    text = O.read_input("report", path, "README")
    if not VERDICT_RE.search(text):
        O.fail("report", f"{path} has no '<!-- verdict: written by tools/report.py -->' ... '<!-- /verdict -->' "
                         "lines for the verdict sentence")
    return text


def update_readme(path, sentence):
    """Rewrites the one line between the README's verdict markers."""
    text = readme_text(path)
    new = VERDICT_RE.sub(lambda m: m.group(1) + sentence + m.group(2), text, count=1)
    if new != text:
        L.write_atomic(path, new)


def compare_inputs(a):
    """Every `wmr compare` directory the report reads."""
    return [d for d in [a.compare_dir, a.suite, a.factorial, a.sign, a.robots, a.verdict, a.verdict_ideal]
            + (a.suite_seeds or [])
            + (a.suite_cells or []) if d]


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("compare_dir")
    wmr_list.add_argument(ap)
    ap.add_argument("--out", required=True, help="the report to write (Markdown), e.g. results/README.md")
    ap.add_argument("--figures", help="the folder of its figures (default: figures/ beside --out)")
    ap.add_argument("--runs", help="where the side-slip runs go (default: runs/ beside --out)")
    ap.add_argument("--sweep", help="a `wmr sweep` directory to summarise (robustness section)")
    ap.add_argument("--sweep-realistic", help="the robustness sweep with the realistic tuning's gains under the realistic "
                                              "conditions (its own section)")
    ap.add_argument("--factorial", help="a `wmr compare` directory of the controller x FTDO x structure factorial")
    ap.add_argument("--sign", help="a `wmr compare` directory of the paper's scenarios with sign switching")
    ap.add_argument("--noise", nargs="+", help="`wmr sweep` directories of configs/sweeps/noise-delay*.yaml")
    ap.add_argument("--suite", help="a `wmr compare` directory of the held-out test suite: the first protocol's verdict")
    ap.add_argument("--verdict", help="a `wmr compare` directory of the generated suite under the realistic conditions "
                                      "with their gains: the second protocol's verdict, the report's opening")
    ap.add_argument("--verdict-ideal", help="with --verdict: the same suite under the ideal conditions (beside it)")
    ap.add_argument("--verdict-pending", help="without --verdict: the controllers whose realistic tuning is not done "
                                              "(the report says its verdict waits for them)")
    ap.add_argument("--suite-seeds", nargs="+", help="the test suite run with each tuning seed's gains (DIR ending seed<N>)")
    ap.add_argument("--robots", help="a `wmr compare` directory of the zoo (configs/examples/robots/): the robots section")
    ap.add_argument("--suite-cells", nargs="+", help="the test suite run in each factorial cell (DIR ending <structure>-<ftdo|noftdo>)")
    ap.add_argument("--readme", help="also rewrite the verdict line of this README (between its markers)")
    ap.add_argument("--page", help="also write the leaderboard page (HTML, tools/leaderboard.py), e.g. results/index.html")
    ap.add_argument("--partial", action="store_true",
                    help="report although listed runs are missing (an incomplete copy): the page names them, "
                         "and the verdict leaves out the scenarios they belong to")
    O.add_force(ap)
    a = ap.parse_args()
    beside = os.path.dirname(os.path.abspath(a.out))
    a.figures = a.figures or os.path.join(beside, "figures")
    a.runs = a.runs or os.path.join(beside, "runs")
    return a


def main():
    a = parse_args()
    # every output checked before any work, as the CLI does; the inputs read and checked next
    out = O.output_file("report", a.out, a.force, a.wmr)
    O.output_folder("report", a.figures, a.force, a.wmr, what="--figures", create=False)
    check_sideslip_runs(a)
    FORCE[0] = a.force
    if a.page:
        O.output_file("report", a.page, a.force, a.wmr, what="--page")
    if a.readme:
        O.output_file("report", a.readme, a.force, a.wmr, what="--readme")
        readme_text(a.readme)
    L.PARTIAL, L.CACHE = a.partial, True
    try:
        for d in compare_inputs(a):
            L.load_compare(d)
        for d in ([a.sweep] if a.sweep else []) + ([a.sweep_realistic] if a.sweep_realistic else []) + (a.noise or []):
            L.load_sweep(d)
    except L.InputError as e:
        O.fail("report", str(e))
    a.figures = O.output_folder("report", a.figures, a.force, a.wmr, what="--figures")
    L.set_controllers(wmr_list.controllers(wmr_list.load(a.wmr)))
    try:
        text, sentence = build(a)
    except L.InputError as e:
        O.fail("report", str(e))
    except O.MALFORMED as e:
        O.malformed("report", e)
    try:
        html_page = leaderboard_page(a, sentence) if a.page else None
    except L.InputError as e:
        O.fail("report", str(e))
    except O.MALFORMED as e:
        O.malformed("report", e)
    L.write_atomic(out, text)
    print(f"report: wrote {a.out}")
    if html_page is not None:
        L.write_atomic(a.page, html_page)
        print(f"report: wrote {a.page}")
    if sentence and a.readme:
        update_readme(a.readme, sentence)
    plot_style.exit_on_defects("report")


if __name__ == "__main__":
    main()
