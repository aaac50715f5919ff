#!/usr/bin/python3
"""Your controller's verdict in one command: tuned by the benchmark's procedure and budget on the
tuning suite, run on the held-out suite on both plants under the benchmark's conditions beside the
committed entries, its robustness sweep, and a report and leaderboard page of its own in --out.

    /usr/bin/python3 tools/evaluate.py CONTROLLER --out DIR [--gains FILE] [--robot OVERLAY]
        [--scale F] [--jobs N] [--field a,b] [--scenarios N] [--draws N] [--resume | --force] [--publish]

CONTROLLER is a name `wmr list` shows (a built-in, or a C++ controller added as
docs/ADDING_A_CONTROLLER.md says), or a Python class MODULE:CLASS (a module on the path or a .py
file) subclassing wmr.Controller, whose searched gains are its class attribute `tuned`
({name: code default > 0}) and are set as its attributes. The protocol is the one in force: the
second (the generated suite under configs/conditions/realistic.yaml) once its retune is complete,
else the first (configs/suites/test/, the ideal conditions); the tuning repeats that protocol's
(its seeds, noise seeds and search procedure, tools/tune.py). --gains skips the tuning (the page
says the gains were given). --scale, --field, --scenarios and --draws make a smaller trial (the
page names each). Nothing outside --out is written (the committed results and the README are not
touched) unless --publish: a full evaluation is then copied into results/entrants/NAME/ and
listed in results/entrants/README.md (docs/benchmark.md). --out follows the CLI's output rules: a new folder, or --force (replaced) or --resume
(an interrupted evaluation continued: its tuning resumes from its log).
"""
import argparse
import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_lib as L  # noqa: E402
import tool_output as O  # noqa: E402
import wmr_list  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = sys.executable or "/usr/bin/python3"
KIND = "evaluation"
ENTRY = "entry.json"  # the evaluation's standing, read by --publish and the leaderboard's entrants
ENTRANTS = os.path.join(ROOT, "results", "entrants")
ENTRANTS_HEAD = "# Published entrants"  # the first line of ENTRANTS/README.md (leaderboard.entrants_markdown)
PUBLISHED = ("README.md", "index.html", ENTRY, "gains.yaml", "figures", os.path.join("tuning", "record.json"))
SWEEP = os.path.join(ROOT, "configs", "sweeps", "paper-robustness.yaml")


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("controller", help="a listed controller's name, or a Python class MODULE:CLASS")
    ap.add_argument("--out", required=True, help="the evaluation's folder (its report, page, runs and gains)")
    wmr_list.add_argument(ap)
    ap.add_argument("--gains", help="given gains instead of the tuning: a YAML overlay (a listed controller) or a "
                                    "YAML map {gain: value} (a Python one)")
    ap.add_argument("--robot", help="an overlay with your robot (its model and name map): the held-out runs of the "
                                    "entrant and of the field run on it")
    ap.add_argument("--scale", type=float, default=1.0, help="the tuning budget times this (default 1: the benchmark's)")
    ap.add_argument("--jobs", type=int, default=0, help="parallel runs (default: one per core)")
    ap.add_argument("--field", help="the committed entries to judge beside it (default: every listed controller)")
    ap.add_argument("--scenarios", type=int, help="only the first N scenarios of the held-out suite (a trial)")
    ap.add_argument("--draws", type=int, help="draws of the robustness sweep (default: the sweep file's)")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--force", action="store_true", help="replace an existing evaluation folder")
    g.add_argument("--resume", action="store_true", help="continue an interrupted evaluation in its folder")
    ap.add_argument("--publish", action="store_true",
                    help="also copy the report, page, figures and gains into results/entrants/NAME/ and list it in "
                         "results/entrants/README.md (the leaderboard page lists it on tools/run.sh's next run); "
                         "a trial is not published; an entrant already published is replaced with --force only")
    a = ap.parse_args()
    if not a.scale > 0 or a.scale > 100:
        ap.error("--scale: a factor in (0, 100]")
    if a.scenarios is not None and a.scenarios < 2:
        ap.error("--scenarios: at least 2 (a pair's test needs two scenarios)")
    if a.draws is not None and a.draws < 1:
        ap.error("--draws: at least 1")
    if a.jobs < 0:
        ap.error("--jobs: 0 (one per core) or more")
    return a


def wmr_cmd(a, *args, check=True):
    """Runs the CLI; a failed run is a result (exit 1), bad input (exit 2) ends the evaluation."""
    r = subprocess.run([a.wmr, *args], capture_output=True, text=True)
    if r.returncode not in (0, 1) and check:
        O.fail("evaluate", f"wmr {args[0]} failed (exit {r.returncode}):\n{r.stderr.strip()}")
    return r


def inputs_outside(a, target):
    """An input inside the folder --force would replace (or --resume write into) is refused."""
    root = os.path.realpath(target)
    files = [(a.controller.rpartition(":")[0], "the controller's file")] if ":" in a.controller else []
    files += [(a.gains, "--gains"), (a.robot, "--robot")]
    for f, what in files:
        if f and os.path.exists(f) and os.path.commonpath([root, os.path.realpath(f)]) == root:
            O.fail("evaluate", f"{what} {f} lies inside --out {a.out}: move it out first (the folder is replaced or written)")


def prepare_out(a):
    """The evaluation folder, by the CLI's rules: new; --force: ours, replaced; --resume: ours, kept."""
    if a.resume:
        if not os.path.isdir(a.out):
            O.fail("evaluate", f"--resume: {a.out} is not an evaluation folder (there is nothing to resume)")
        target = O.output_folder("evaluate", a.out, True, a.wmr, kind=KIND, create=False)
        inputs_outside(a, target)
        return O.output_folder("evaluate", a.out, True, a.wmr, kind=KIND)  # an empty folder gets its marker
    target = O.output_folder("evaluate", a.out, a.force, a.wmr, kind=KIND, create=False)
    inputs_outside(a, target)
    if a.force and os.path.lexists(target):
        # the old evaluation is set aside whole, not removed, until the new one is done (main): the
        # new one is made in place, so the paths its runs record are its own
        import tempfile
        keep = tempfile.mkdtemp(prefix=f".{os.path.basename(target)}.old-", dir=os.path.dirname(target))
        os.rename(target, os.path.join(keep, "evaluation"))
        a.kept = keep
    return O.output_folder("evaluate", a.out, False, a.wmr, kind=KIND)


def protocol(a):
    """The protocol in force: its suite, conditions, the field's gains and the tuning's procedure."""
    pending = subprocess.run([PY, os.path.join(ROOT, "tools", "tune.py"), "--wmr", a.wmr, "--realistic-pending"],
                             capture_output=True, text=True)
    if pending.returncode not in (0, 3):
        O.fail("evaluate", f"tools/tune.py --realistic-pending failed: {pending.stderr.strip()}")
    realistic = [os.path.join(ROOT, "configs", "tuning", "realistic", f) for f in ("record.json", "benchmark.yaml")]
    if pending.returncode == 0 and not all(os.path.exists(f) for f in realistic):
        O.fail("evaluate", "the realistic retune's journal is complete but its gains and record are not written: run "
                           "its tools/tune.py command once more (configs/TUNING.md), which writes them from the journal")
    if pending.returncode == 0:
        with open(realistic[0]) as f:
            rec = json.load(f)["procedure"]
        return {"name": "second", "suite": sorted(glob.glob(os.path.join(ROOT, "configs", "suites", "generated", "*.yaml"))),
                "conditions": os.path.join(ROOT, rec["conditions"]), "noise_seeds": rec["noise_seeds"],
                "seeds": rec["seeds"], "field_gains": os.path.join(ROOT, "configs", "tuning", "realistic", "benchmark.yaml"),
                "words": "the second protocol: the generated suite under configs/conditions/realistic.yaml"}
    with open(os.path.join(ROOT, "configs", "tuning", "record.json")) as f:
        rec = json.load(f)["procedure"]
    return {"name": "first", "suite": sorted(glob.glob(os.path.join(ROOT, "configs", "suites", "test", "*.yaml"))),
            "conditions": None, "noise_seeds": None, "seeds": rec["seeds"],
            "field_gains": os.path.join(ROOT, "configs", "tuning", "benchmark.yaml"),
            "words": "the first protocol: the held-out test suite in the ideal world (the second's retune is not "
                     f"complete: {pending.stdout.strip() or 'pending'})"}


def entrant(a, lst):
    """(run name, kind, tool name): a listed controller, or a Python class ("python:MODULE:CLASS")."""
    import tune as T
    if ":" in a.controller:
        spec = T.PY_PREFIX + a.controller
        try:
            cls = T.python_class(spec)
        except ValueError as e:
            O.fail("evaluate", str(e))
        try:
            name = getattr(cls(), "name", None) or cls.__name__  # as the runner reads it: from an instance
        except Exception as e:  # the user's constructor: its message, not a traceback
            O.fail("evaluate", f"{a.controller}: the class cannot be made without arguments ({type(e).__name__}: {e})")
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,63}", name):
            O.fail("evaluate", f"{a.controller}: its name {name!r} is not 1 to 64 letters, digits and _ . + - starting "
                               "with a letter or digit (a run folder's name)")
        if name in wmr_list.names(lst):
            O.fail("evaluate", f"{a.controller}: its name {name!r} is a listed controller's (set the class's `name`)")
        return name, "python", spec
    if a.controller not in wmr_list.names(lst):
        O.fail("evaluate", f"{a.controller!r}: not a listed controller ({', '.join(wmr_list.names(lst))}) nor "
                           "MODULE:CLASS")
    return a.controller, "listed", a.controller


def tune_entrant(a, out, prot, kind, spec, lst):
    """The entrant's gains file (DIR/gains.yaml) by the protocol's tuning, or the given one; and
    how they came about, for the page."""
    gains = os.path.join(out, "gains.yaml")
    if a.gains:
        O.write_text(gains, a.gains_text)
        return gains, f"given ({os.path.basename(a.gains)}), not tuned by the benchmark's procedure"
    tuning = os.path.join(out, "tuning")
    os.makedirs(tuning, exist_ok=True)
    how = (f"tuned by the benchmark's procedure (tools/tune.py, seeds {','.join(map(str, prot['seeds']))}"
           + (f", noise seeds {','.join(map(str, prot['noise_seeds']))} under {os.path.relpath(prot['conditions'], ROOT)}"
              if prot["conditions"] else "") + (f", budget x{a.scale:g}" if a.scale != 1 else ", the full budget") + ")")
    if kind == "listed":
        cmd = [PY, os.path.join(ROOT, "tools", "tune.py"), "--wmr", a.wmr, "--controllers", spec, "--seeds",
               ",".join(map(str, prot["seeds"])), "--out", gains, "--record", os.path.join(tuning, "record.json"),
               "--journal", os.path.join(tuning, "journal.jsonl"), "--jobs", "1", "--scale", repr(a.scale), "--force"]
        if prot["conditions"]:
            cmd += ["--conditions", prot["conditions"], "--noise-seeds", ",".join(map(str, prot["noise_seeds"]))]
        env = dict(os.environ, TUNE_PROCESSES=os.environ.get("TUNE_PROCESSES", str(a.jobs or os.cpu_count() or 1)))
        r = subprocess.run(cmd, env=env)
        if r.returncode != 0:
            O.fail("evaluate", f"the tuning (tools/tune.py) failed, exit {r.returncode}; --resume continues it")
        return gains, how
    return tune_python(a, gains, tuning, prot, spec), how


def tune_python(a, gains, tuning, prot, spec):
    """A Python controller's search: tools/tune.py's run_study on the same task a listed one gets
    (the benchmark cell's fixed keys, the protocol's conditions and noise seeds), best over the seeds."""
    import tune as T
    import tune_search as S
    if a.scale != 1:
        S.scale_budget(a.scale)
    os.environ["TUNE_EVALUATIONS"] = os.path.join(tuning, "evaluations.jsonl")  # --resume reads it back
    os.environ.setdefault("TUNE_PROCESSES", str(a.jobs or os.cpu_count() or 1))  # a Python law holds its GIL
    g0 = dict(T.python_class(spec).tuned)
    extra = {"conditions": os.path.relpath(prot["conditions"], ROOT), "noise_seeds": prot["noise_seeds"]} \
        if prot["conditions"] else {}
    studies = []
    for seed in prot["seeds"]:
        task = {"cell": T.cell_name("extended", "noftdo"), "controller": spec, "seed": seed, "g0": g0,
                "fixed": {"guidance.lateral_gain": T.STRUCTURES["extended"]["lateral_gain"]}, "priority": 0, **extra}
        studies.append(T.run_study(task))
    best = min(studies, key=lambda r: r["best"])
    O.write_text(gains, "".join(f"{k}: {v!r}\n" for k, v in sorted(best["gains"].items())))
    O.write_text(os.path.join(tuning, "record.json"), json.dumps({"studies": studies}, indent=1, default=str) + "\n")
    return gains


def read_gains(a, kind, spec):
    """--gains' text, checked: YAML; for a Python controller a map of its `tuned` gains to numbers."""
    text = O.read_input("evaluate", a.gains, "--gains")
    try:
        g = L.parse_yaml(text, a.gains)
    except ValueError as e:
        O.fail("evaluate", f"{a.gains}: {e}")
    if kind == "listed":  # its own gains only: any other key would judge it under other conditions than the field
        if not isinstance(g, dict) or set(g) - {"controllers"} or not isinstance(g.get("controllers"), dict) \
                or spec not in g["controllers"]:
            O.fail("evaluate", f"{a.gains}: an overlay of {spec}'s gains alone (controllers: {{{spec}: {{...}}}}); "
                               f"other keys ({', '.join(sorted(set(g or {}) - {'controllers'})) or 'none'}) are the field's")
    if kind == "python":
        import tune as T
        tuned = T.python_class(spec).tuned
        if not isinstance(g, dict) or not all(k in tuned and isinstance(v, (int, float)) and not isinstance(v, bool)
                                             for k, v in g.items()):
            O.fail("evaluate", f"{a.gains}: a map of the class's tuned gains ({', '.join(tuned)}) to numbers")
    return text


def python_law(spec, gains_file):
    import tune as T
    g = L.load_yaml(gains_file) or {}
    return T.python_instance(spec, {k: float(v) for k, v in g.items()})


def held_out(a, out, prot, kind, spec, name, gains, field):
    """The compare directories of the entrant and of the field on the held-out suite, both plants."""
    suite = prot["suite"][:a.scenarios] if a.scenarios else prot["suite"]
    over = [o for o in (prot["conditions"], a.robot) if o]
    runs = os.path.join(out, "runs")
    os.makedirs(runs, exist_ok=True)
    ent, fld = os.path.join(runs, "held-out-entrant"), os.path.join(runs, "held-out-field")
    jobs = ["--jobs", str(a.jobs)] if a.jobs else []
    if kind == "listed":
        wmr_cmd(a, "compare", *suite, "--controllers", name, "--overlay", prot["field_gains"], "--overlay", gains,
                *sum((["--overlay", o] for o in over), []), "--plants", "analytic,mujoco", "--out", ent, "--force", "-q",
                *jobs)
    else:
        import tune as T
        wmr = T.wmr_module()
        scen = [wmr.load_scenario(f, overlays=[prot["field_gains"]] + over) for f in suite]  # the field's guidance
        wmr.compare(scen, controllers=[python_law(spec, gains)], plants=["analytic", "mujoco"], jobs=a.jobs, out=ent,
                    force=True)
    if field:
        wmr_cmd(a, "compare", *suite, "--controllers", ",".join(field), "--overlay", prot["field_gains"],
                *sum((["--overlay", o] for o in over), []), "--plants", "analytic,mujoco", "--out", fld, "--force", "-q",
                *jobs)
    return ent, (fld if field else None), suite


def sweep(a, out, prot, kind, spec, name, gains):
    """The robustness sweep of the entrant under the protocol's conditions: `wmr sweep` for a listed
    controller, wmr.sweep (the same draws and lines) for a Python one."""
    d = os.path.join(out, "runs", "sweep")
    over = [o for o in (prot["conditions"], a.robot) if o]
    if kind != "listed":  # the field's overlay first: its guidance and structure, as the held-out runs
        import tune as T
        T.wmr_module().sweep(SWEEP, [python_law(spec, gains)], draws=a.draws or 0, overlays=[prot["field_gains"]] + over,
                             out=d, force=True)
        return d
    args = ["sweep", SWEEP, "--controllers", name, "--overlay", prot["field_gains"], "--overlay", gains,
            *sum((["--overlay", o] for o in over), []),
            "--out", d, "-q"]
    if a.draws:
        args += ["--draws", str(a.draws)]
    if a.jobs:
        args += ["--jobs", str(a.jobs)]
    wmr_cmd(a, *args)
    return d


def standing(name, v, sums):
    """{plant: where the entrant ranks, its median and worst, failures, and its pairs by outcome}."""
    import report_stats as St
    out = {}
    for p, x in v.items():
        order = sorted(x["ranks"], key=lambda c: (x["ranks"][c], L.order_key(c)))
        s = sums[p].get(name, {})
        res = {"better": [], "worse": [], "same": [], "open": []}
        for (c1, c2), r in x["pairs"].items():
            if name not in (c1, c2):
                continue
            other, verdict = (c2, St.verdict(r)) if c1 == name else (c1, St.verdict(r))
            # the pair's ratio is c1 over c2: "higher" says c1's index is higher (worse)
            mine_worse = (verdict == "higher") == (c1 == name)
            res["open" if verdict not in ("higher", "lower", "same") else "same" if verdict == "same" else
                "worse" if mine_worse else "better"].append(other)
        out[p] = {"rank": order.index(name) + 1, "of": len(order), "mean_rank": x["ranks"][name], "best": x["best"],
                  "median": s.get("median"), "worst": s.get("worst"), "worst_scenario": s.get("worst_scenario"),
                  "failures": dict(s.get("failures") or {}), "saturation": s.get("saturation"), **res}
    return out


def entrant_lines(name, st):
    """Where the entrant ranks per plant, its pairs against each, its failures."""
    import report_protocol as RP
    return [f"- **{p}**: {name} ranks {x['rank']} of {x['of']} (mean rank {x['mean_rank']:.3g}; best: {x['best']}); "
            f"median {L.fmt(x['median'], 3)} m, worst {L.fmt(x['worst'], 3)} m ({x['worst_scenario']}); failed runs: "
            + (RP.failure_words(x["failures"]) if x["failures"] else "none") + ". Resolved better than: "
            + (", ".join(x["better"]) or "none") + "; resolved worse than: " + (", ".join(x["worse"]) or "none")
            + "; no difference shown: " + (", ".join(x["same"]) or "none") + "; not resolved: "
            + (", ".join(x["open"]) or "none") + "." for p, x in st.items()]


def sweep_lines(d, prot):
    man, lines = L.load_sweep(d)
    out = [f"Robustness sweep (`{os.path.relpath(SWEEP, ROOT)}`, {man.get('draws', '?')} draws, the entrant's "
           "gains" + (f", under `{os.path.relpath(prot['conditions'], ROOT)}`" if prot["conditions"] else "")
           + "): primary index over the draws, a failed draw ranked worst.", "",
           "| plant | draws | failed (by reason) | median [m] | p95 [m] |", "|---|---|---|---|---|"]
    for (c, p), x in sorted(L.sweep_summary(lines).items(), key=lambda kv: L.plant_key(kv[0][1])):
        reasons = ", ".join(f"{n} {L.FAILURE_LABELS.get(k, k)}" for k, n in x["classes"].items() if n)
        i = x["indices"]["primary"]
        out.append(f"| {p} | {x['draws']} | {x['failed']}{' (' + reasons + ')' if reasons else ''} | "
                   f"{L.fnum(i['median_all'], 3)} | {L.fnum(i['p95_all'], 3)} |")
    return out + [""]


def report(a, out, prot, name, kind, how, ent, fld, suite, sw, field):
    """DIR/README.md and DIR/index.html: the entrant beside the field, judged as the benchmark judges."""
    import leaderboard as LB
    import plot_style
    import report_protocol as RP
    import report_suite as RS
    L.set_controllers(wmr_list.controllers(wmr_list.load(a.wmr)))
    runs = dict(L.load_compare(fld)) if fld else {}
    runs.update(L.load_compare(ent))
    fd = LB.field(f"{name} beside the field", "held-out", runs)
    v, sums = fd["v"], RP.summaries(runs)
    n, fam = fd["scenarios"], fd["pairs"]
    k = RP.wins_needed(n, fam)
    sd = RP.spread(v)
    r_min = RP.smallest_resolved_ratio(n, fam, sd) if sd and fam and k else None
    trial = [w for w in (f"the first {a.scenarios} scenarios of the suite only" if a.scenarios else None,
                         f"a field of {', '.join(field)}" if a.field else None,
                         f"the tuning budget x{a.scale:g}" if a.scale != 1 and not a.gains else None,
                         f"{a.draws} sweep draws" if a.draws else None) if w]
    head = [f"# {name}: its verdict", "",
            f"Judged by {prot['words']}: {n} scenarios, both plants, beside the committed entries "
            f"({', '.join(field) or 'none'}) with their gains (`{os.path.relpath(prot['field_gains'], ROOT)}`)"
            + (f", on the robot of `{a.robot}`" if a.robot else "") + ". Its gains: " + how + ".", ""]
    if trial:
        head += ["**A trial, not the benchmark's verdict**: " + "; ".join(trial) + ".", ""]
    st = standing(name, v, sums)
    head += ["## Where it ranks", ""] + entrant_lines(name, st) + [""]
    head += [f"What this verdict depends on: the field (Holm's correction runs over the {fam} pairs of these "
             f"{len(fd['controllers'])} controllers on {len(v)} plants; another field gives other corrected p), the "
             f"conditions ({fd['conditions'] or fd['conditions_words']}) and the tie floor ({L.fmt(fd['floor'])} m, "
             f"{fd['floor_from']}). Power: with {n} scenarios and {fam} pairs, "
             + (f"a pair resolves only when one side wins at least {k} of {n} (the rest tied)" if k else
                "no pair can resolve, whatever its wins: too few scenarios for so many pairs")
             + (f"; with the runs' spread of log ratios ({sd:.2g}) a median ratio of x{r_min:.2f} resolves in "
                f"{RP.POWER * 100:.0f} % of such suites." if r_min else "."), ""]
    head += sweep_lines(sw, prot)
    head += ["## Every controller", ""] + RP.controller_table(sums, v) + ["### Every pair", ""] + RS.pairs_table(v)
    figs = os.path.join(out, "figures")
    O.output_folder("evaluate", figs, True, a.wmr)
    with RP.floor(fd["floor"]):
        for width in ("two", "one"):  # scorecard.png and, one column wide, scorecard-1col.png
            RS.scorecard(RS.tables(runs, "primary"), "m", os.path.join(figs, "scorecard.png"),
                         f"{name} beside the field: primary index / the scenario's best", width)
    head += ["", "![Scorecard](figures/scorecard.png)", ""]
    O.write_text(os.path.join(out, "README.md"), "\n".join(head) + "\n")
    banner = ["**A trial, not the benchmark's verdict**: " + "; ".join(trial) + "."] if trial else []
    page = LB.page([fd], banner + [f"**{name}**, {how}; judged by {prot['words']}."] + [x[2:] for x in entrant_lines(name, st)], out, out, "figures", plot_style.controller_styles(wmr_list.load(a.wmr)),
        "README.md", figures=[("scorecard.png", "primary index over the scenario's best")])
    O.write_text(os.path.join(out, "index.html"), page)
    plot_style.exit_on_defects("evaluate")
    fin = lambda v: v if v is not None and math.isfinite(v) else None  # a failure decides it: JSON has no inf
    sweep_sum = {p: {"draws": x["draws"], "failed": x["failed"], "median": fin(x["indices"]["primary"]["median_all"]),
                     "p95": fin(x["indices"]["primary"]["p95_all"])}
                 for (c, p), x in L.sweep_summary(L.load_sweep(sw)[1]).items()}
    entry = {"name": name, "controller": a.controller, "kind": kind, "protocol": prot["name"], "judged_by": prot["words"],
             "gains": how, "given_gains": bool(a.gains), "robot": a.robot, "trial": trial, "scenarios": n,
             "field": field, "pairs": fam, "floor": fd["floor"], "conditions": fd["conditions"] or fd["conditions_words"],
             "standing": st, "sweep": sweep_sum, "commit": commit()}
    O.write_text(os.path.join(out, ENTRY), json.dumps(entry, indent=1, sort_keys=True, default=str, allow_nan=False) + "\n")


def commit():
    """The repository's commit the evaluation ran at ("+changes" when the work tree differs), if known."""
    try:
        head = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True, text=True, check=True)
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return head.stdout.strip() + ("+changes" if dirty.stdout.strip() else "")


def trial_cuts(a):
    """The options that make a trial rather than the benchmark's verdict (the page names each)."""
    return [w for w, on in (("--scale", a.scale != 1 and not a.gains), ("--field", a.field), ("--scenarios", a.scenarios is not None),
                            ("--draws", a.draws is not None), ("--robot", a.robot)) if on]


def check_publish(a, name, entrants=None):
    """--publish's refusals, before anything runs: a trial, or an entrant of that name already there."""
    entrants = entrants or ENTRANTS
    cuts = trial_cuts(a)
    if cuts:
        O.fail("evaluate", f"--publish: {', '.join(cuts)} make a trial, which is not published (the leaderboard "
                           "holds full evaluations on the benchmark's robot)")
    if os.path.lexists(entrants) and not os.path.isdir(entrants):
        O.fail("evaluate", f"--publish: {entrants} exists and is not a folder: not touched")
    listing = os.path.join(entrants, "README.md")
    if os.path.lexists(listing):
        try:
            with O.open_regular(listing) as f:
                ours = f.readline().rstrip("\n") == ENTRANTS_HEAD
        except (OSError, ValueError):
            ours = False
        if not ours:
            O.fail("evaluate", f"--publish: {listing} is not the entrants' list this tool writes: not touched")
    root = os.path.realpath(entrants)
    if os.path.commonpath([root, os.path.realpath(a.out)]) == root:
        O.fail("evaluate", f"--publish: --out {a.out} lies inside {entrants}, where the evaluation is published: "
                           "evaluate elsewhere")
    target = os.path.join(entrants, name)
    if os.path.lexists(target):
        if os.path.islink(target) or not os.path.isfile(os.path.join(target, ENTRY)):
            O.fail("evaluate", f"--publish: {target} exists and is not a published entrant (no {ENTRY}): not touched")
        if not a.force:
            O.fail("evaluate", f"--publish: {name} is published already ({target}); --force replaces it")


def publish(out, name, force, entrants=None):
    """DIR's report, page, figures and gains into ENTRANTS/NAME (staged beside it, then swapped in:
    a reader never sees half an entrant) and ENTRANTS/README.md rewritten from every entrant. The
    refusals are checked again now: the evaluation took its time."""
    import leaderboard as LB
    import tempfile
    entrants = entrants or ENTRANTS
    with open(os.path.join(out, ENTRY)) as f:
        e = json.load(f)
        if e.get("trial") or e.get("robot"):
            O.fail("evaluate", f"--publish: {out} is a trial, which is not published")
    check_publish(argparse.Namespace(scale=1, gains=None, field=None, scenarios=None, draws=None, robot=None,
                                     force=force, out=out), name, entrants)
    os.makedirs(entrants, exist_ok=True)
    stage = tempfile.mkdtemp(prefix=f".{name}.", dir=entrants)
    os.chmod(stage, 0o777 & ~O._umask())  # a published folder reads like its neighbours, not 0700
    try:
        for item in PUBLISHED:
            src = os.path.join(out, item)
            if os.path.isdir(src):
                shutil.copytree(src, os.path.join(stage, item))
            elif os.path.isfile(src):
                os.makedirs(os.path.dirname(os.path.join(stage, item)), exist_ok=True)
                shutil.copy2(src, os.path.join(stage, item))
        target = os.path.join(entrants, name)
        old = None
        if os.path.lexists(target):
            old = tempfile.mkdtemp(prefix=f".{name}.old.", dir=entrants)
            os.rename(target, os.path.join(old, name))
        os.rename(stage, target)
        stage = None
        if old:
            shutil.rmtree(old)
    finally:
        if stage:
            shutil.rmtree(stage, ignore_errors=True)
    O.write_text(os.path.join(entrants, "README.md"), LB.entrants_markdown(entrants))
    return target


def main():
    a = parse_args()
    # the module of the build the binary belongs to (a Python controller's runs), as tools/tune.py does
    if not os.environ.get("WMR_PYTHON"):
        binary = shutil.which(a.wmr) if os.sep not in a.wmr else a.wmr
        os.environ["WMR_PYTHON"] = os.path.join(os.path.dirname(os.path.realpath(binary or a.wmr)), "python")
    lst = wmr_list.load(a.wmr)
    name, kind, spec = entrant(a, lst)
    field = [c for c in (a.field.split(",") if a.field else wmr_list.names(lst)) if c and c != name]
    for c in field:
        if c not in wmr_list.names(lst):
            O.fail("evaluate", f"--field: {c!r} is not a listed controller")
    if a.robot:
        O.read_input("evaluate", a.robot, "--robot")
    a.gains_text = read_gains(a, kind, spec) if a.gains else None
    prot = protocol(a)
    # the overlays as the held-out runs take them, checked by the CLI on the suite's first scenario
    over = [prot["field_gains"]] + ([a.gains] if a.gains and kind == "listed" else []) + \
        [o for o in (prot["conditions"], a.robot) if o]
    r = wmr_cmd(a, "validate", prot["suite"][0], *sum((["--overlay", o] for o in over), []), "-q", check=False)
    if r.returncode != 0:
        O.fail("evaluate", f"the overlays do not make a valid scenario:\n{r.stderr.strip()}")
    if a.publish:
        check_publish(a, name)
    a.kept = None
    out = prepare_out(a)  # every input checked before the folder is made
    try:
        gains, how = tune_entrant(a, out, prot, kind, spec, lst)
        ent, fld, suite = held_out(a, out, prot, kind, spec, name, gains, field)
        sw = sweep(a, out, prot, kind, spec, name, gains)
        try:
            report(a, out, prot, name, kind, how, ent, fld, suite, sw, field)
        except L.InputError as e:
            O.fail("evaluate", str(e))
        except O.MALFORMED as e:
            O.malformed("evaluate", e)
    except BaseException:
        if a.kept:  # --force: the unfinished new one goes, the old one comes back whole
            shutil.rmtree(out, ignore_errors=True)
            os.rename(os.path.join(a.kept, "evaluation"), out)
            os.rmdir(a.kept)
        raise
    if a.kept:
        shutil.rmtree(a.kept)
    print(f"evaluate: wrote {os.path.join(a.out, 'README.md')} and {os.path.join(a.out, 'index.html')}")
    if a.publish:
        try:
            target = publish(out, name, a.force)
        except L.InputError as e:
            O.fail("evaluate", f"--publish: {e}")
        print(f"evaluate: published {os.path.relpath(target, ROOT)} (listed in results/entrants/README.md; the "
              "leaderboard page lists it on tools/run.sh's next run)")


if __name__ == "__main__":
    try:
        main()
    except KeyboardInterrupt:  # the folder is as main left it: an earlier one back (--force), or resumable
        print("evaluate: interrupted (with --force the earlier evaluation is back in place; otherwise --resume "
              "continues this one)", file=sys.stderr)
        sys.exit(130)
