#!/usr/bin/python3
"""Tunes every controller by the same procedure and budget (configs/TUNING.md), in every cell of
the factorial comparison: controller x FTDO (on, off) x structure (paper: as published;
extended: heading-aligned second-layer weights and lateral guidance). Writes the scenario files
of the factorial (configs/factorial/, generated), the gains of the as-published cells into
configs/paper/line.yaml and sine.yaml between the tuned-gains markers (a controller whose code
default uses the FTDO with it, the others without), and the record into configs/TUNING.md.
Deterministic: the same seed gives the same gains. The controllers, their searched ("tuned") keys
and the defaults the search is centred on come from `wmr list --json` (tools/wmr_list.py).

    /usr/bin/python3 tools/tune.py [--wmr build/wmr] [--budget 150] [--seed 1] [--jobs 2] [--show]
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import resource
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wmr_list  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = {"line": os.path.join(ROOT, "configs", "paper", "line.yaml"),
             "sine": os.path.join(ROOT, "configs", "paper", "sine.yaml")}
WRITE_TO = list(SCENARIOS.values())
TUNE_ON = WRITE_TO  # both paper scenarios, analytic plant; the MuJoCo plant is held out
FACTORIAL_DIR = os.path.join(ROOT, "configs", "factorial")
BEGIN = "# --- tuned gains: tools/tune.py writes this block (configs/TUNING.md); do not edit by hand ---"
END = "# --- end of tuned gains ---"

# The structures of the factorial. Fixed, not searched: the extension's guidance gain is the one
# results/ahftsmc.md measures.
LATERAL_GAIN = 2.0
STRUCTURES = {"paper": {"heading_aligned": False, "lateral_gain": 0.0},
              "extended": {"heading_aligned": True, "lateral_gain": LATERAL_GAIN}}
OBSERVER = {"ftdo": True, "noftdo": False}
CELLS = [(st, ob) for st in STRUCTURES for ob in OBSERVER]
RANGE = 4.0  # each gain log-uniform in [g0 / RANGE, g0 * RANGE]


def space(lst):
    """{controller: {searched key: the code default its range is centred on}}, in `wmr list` order.
    The key order is the order of the random draws, so it is part of the result. What is not
    searched (ahftsmc's Table 2 values, structure, switching, observer use) is not in "tuned"."""
    return {c["name"]: {k: wmr_list.default(c, k) for k in c["tuned"]} for c in wmr_list.controllers(lst)}


def published(lst):
    """The cell each controller is published in: paper structure, with the FTDO if its code default
    uses it (the paper's AHFTSMC has its FTDO, the baselines none)."""
    def observer(c):
        uses = wmr_list.has_key(c, "use_observer") and wmr_list.default(c, "use_observer") is True
        return "ftdo" if uses else "noftdo"
    return {c["name"]: ("paper", observer(c)) for c in wmr_list.controllers(lst)}


def yaml_value(v):
    return ("true" if v else "false") if isinstance(v, bool) else repr(v)


def cell_keys(entry, structure, observer):
    """The controller's own keys a cell sets (relative to its section), only those it has: a
    controller without a second layer gets no heading_aligned."""
    out = {}
    if wmr_list.has_key(entry, "use_observer"):
        out["use_observer"] = OBSERVER[observer]
    if wmr_list.has_key(entry, "second_layer.heading_aligned"):
        out["second_layer.heading_aligned"] = STRUCTURES[structure]["heading_aligned"]
    return out


def cell_sets(entry, structure, observer):
    """The --set overrides that put a run in a factorial cell (everything but the gains)."""
    sets = {f"controllers.{entry['name']}.{k}": v for k, v in cell_keys(entry, structure, observer).items()}
    sets["guidance.lateral_gain"] = STRUCTURES[structure]["lateral_gain"]
    return sets


def evaluate(wmr, controller, gains, fixed, workdir, tag):
    """Objective: sum over the paper's two scenarios (analytic plant) of RMSE x + y + theta."""
    total = 0.0
    for i, config in enumerate(TUNE_ON):
        out = os.path.join(workdir, f"{controller}-{tag}-{i}")
        cmd = [wmr, "run", config, "--controller", controller, "--plant", "analytic", "--out", out,
               "--force", "--quiet"]
        for k, v in fixed.items():
            cmd += ["--set", f"{k}={yaml_value(v)}"]
        for k, v in gains.items():
            cmd += ["--set", f"controllers.{controller}.{k}={yaml_value(v)}"]
        res = subprocess.run(cmd, capture_output=True, text=True)
        path = os.path.join(out, "metrics.json")
        if res.returncode == 2 or not os.path.exists(path):
            sys.exit(f"tune: {' '.join(cmd)} failed:\n{res.stderr}")
        with open(path) as f:
            m = json.load(f)
        if not m["complete"]:
            return math.inf
        total += sum(m["axes"][a]["rmse"] for a in ("x", "y", "theta"))
    return total


def strip_tuned(text):
    return re.sub(re.escape(BEGIN) + r".*?" + re.escape(END) + r"\n?", "", text, flags=re.S).rstrip("\n") + "\n"


def nested(gains):
    tree = {}
    for k, v in gains.items():
        node = tree
        parts = k.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = v
    return tree


def flow(tree):
    return "{" + ", ".join(f"{k}: {flow(v) if isinstance(v, dict) else yaml_value(v)}" for k, v in tree.items()) + "}"


def tune_cell(pool, a, work, lst, structure, observer):
    """Every controller in one cell: the defaults plus a.budget samples, the best wins."""
    out = {}
    for controller, sp in space(lst).items():
        fixed = cell_sets(wmr_list.entry(lst, controller), structure, observer)
        rng = random.Random(a.seed)  # the same stream of draws for every controller and cell
        candidates = [dict(sp)]
        for _ in range(a.budget):
            candidates.append({k: float(f"{g0 * RANGE ** rng.uniform(-1, 1):.4g}") for k, g0 in sp.items()})
        tag = f"{structure}-{observer}"
        scores = list(pool.map(lambda ic: evaluate(a.wmr, controller, ic[1], fixed, work, f"{tag}-{ic[0]}"),
                               enumerate(candidates)))
        best = min(range(len(candidates)), key=lambda i: scores[i])
        out[controller] = {"default": scores[0], "best": scores[best], "gains": candidates[best],
                           "failed": sum(math.isinf(sc) for sc in scores)}
        print(f"tune: {structure}/{observer}: {controller}: objective {scores[0]:.4f} (default) -> "
              f"{scores[best]:.4f}", flush=True)
    return out


def controllers_block(cell_results, structure_of, lst):
    """The controllers: mapping with each controller's gains and its cell's structure keys."""
    lines = ["controllers:"]
    for controller, (structure, observer) in structure_of.items():
        r = cell_results[(structure, observer)][controller]
        tree = nested({**r["gains"], **cell_keys(wmr_list.entry(lst, controller), structure, observer)})
        lines.append(f"  {controller}: {flow(tree)}")
    return lines


def factorial_file(base_text, scenario_name, structure, observer, cell, lst):
    name = f"{scenario_name}-{structure}-{observer}"
    body = re.sub(r"^name: .*$", f"name: {name}", strip_tuned(base_text), count=1, flags=re.M)
    head = [f"# Generated by tools/tune.py: factorial cell structure = {structure}, FTDO "
            f"{'on' if OBSERVER[observer] else 'off'}, gains tuned for this cell (configs/TUNING.md).",
            "# Do not edit: edit configs/paper/ and rerun tools/tune.py. The paper scenario follows.", ""]
    block = [BEGIN, f"guidance: {{lateral_gain: {yaml_value(STRUCTURES[structure]['lateral_gain'])}}}"]
    block += controllers_block({(structure, observer): cell}, {c: (structure, observer) for c in cell}, lst)
    block.append(END)
    return "\n".join(head) + "\n" + body + "\n" + "\n".join(block) + "\n", name


def plan(lst):
    """What a tuning derives from `wmr list`: the search space, the published cells and every
    cell's --set overrides (--show prints it)."""
    return {"space": space(lst), "published": published(lst),
            "cell_sets": {f"{st}/{ob}": {c["name"]: cell_sets(c, st, ob) for c in wmr_list.controllers(lst)}
                          for st, ob in CELLS}}


def read_originals():
    """The paper scenario files, checked before minutes of tuning."""
    originals = {p: open(p).read() for p in WRITE_TO}
    for p, text in originals.items():
        if re.search(r"^guidance:", strip_tuned(text), flags=re.M):
            sys.exit(f"tune: {os.path.relpath(p, ROOT)} has its own guidance: section; the factorial sets it")
        if not re.search(r"^name: ", text, flags=re.M):
            sys.exit(f"tune: {os.path.relpath(p, ROOT)} has no name: line")
    return originals


def write_files(texts):
    for p, text in texts.items():
        with open(p, "w") as f:
            f.write(text)


def tune_all(a, lst, originals):
    """Every cell, against the files without their previous tuned block (restored on any error).
    Returns the results, the CPU seconds of the runs and the wall seconds."""
    write_files({p: strip_tuned(text) for p, text in originals.items()})
    results = {}
    wall0, cpu0 = time.monotonic(), resource.getrusage(resource.RUSAGE_CHILDREN)
    try:
        with tempfile.TemporaryDirectory() as work, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            for structure, observer in CELLS:
                results[(structure, observer)] = tune_cell(pool, a, work, lst, structure, observer)
    except BaseException:
        write_files(originals)
        raise
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
    return results, cpu, time.monotonic() - wall0


def output_texts(originals, results, lst):
    """{path: text}: the paper scenarios with their published cells' gains, and every factorial file."""
    block = [BEGIN] + controllers_block(results, published(lst), lst) + [END]
    outputs = {p: strip_tuned(originals[p]) + "\n" + "\n".join(block) + "\n" for p in WRITE_TO}
    for key, path in SCENARIOS.items():
        scenario_name = re.search(r"^name: (.*)$", originals[path], flags=re.M).group(1).strip()
        for structure, observer in CELLS:
            text, _ = factorial_file(originals[path], scenario_name, structure, observer,
                                     results[(structure, observer)], lst)
            outputs[os.path.join(FACTORIAL_DIR, f"{key}-{structure}-{observer}.yaml")] = text
    return outputs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    wmr_list.add_argument(ap)
    ap.add_argument("--budget", type=int, default=150, help="random samples per controller and cell (plus the default)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--show", action="store_true", help="print the search space and cells derived from `wmr list`, run nothing")
    a = ap.parse_args()
    lst = wmr_list.load(a.wmr)
    if a.show:
        print(json.dumps(plan(lst), indent=1))
        return
    originals = read_originals()
    results, cpu, wall = tune_all(a, lst, originals)
    outputs = output_texts(originals, results, lst)  # every text first, then the files
    os.makedirs(FACTORIAL_DIR, exist_ok=True)
    for old in os.listdir(FACTORIAL_DIR):
        if old.endswith(".yaml") and os.path.join(FACTORIAL_DIR, old) not in outputs:
            os.remove(os.path.join(FACTORIAL_DIR, old))
    write_files(outputs)
    write_record(a, results, cpu, wall)
    print("tune: wrote configs/TUNING.md, configs/factorial/*.yaml and the tuned blocks of "
          + ", ".join(os.path.relpath(p, ROOT) for p in WRITE_TO))


def write_record(a, results, cpu, wall):
    runs = sum(len(cell) for cell in results.values()) * (a.budget + 1) * len(TUNE_ON)
    L = ["# How the controllers' gains were tuned", "",
         "Generated by `/usr/bin/python3 tools/tune.py` (not part of `tools/run.sh`: the gains are",
         "committed in `configs/factorial/*.yaml` and `configs/paper/*.yaml`, between the tuned-gains",
         "markers, and the same command with the same seed reproduces them).", "",
         "## Procedure, the same for every controller and every cell", "",
         "- Cells: the factorial comparison is controller x FTDO (on: `use_observer: true`, the estimate",
         "  is compensated in the law; off) x structure (`paper`: the published constant second-layer",
         "  weights, no guidance; `extended`: `second_layer.heading_aligned: true` and",
         f"  `guidance.lateral_gain: {LATERAL_GAIN:g}`). Every cell is tuned on its own, so no controller",
         "  is compared with gains tuned for another structure. The as-published cells (ahftsmc with its",
         "  FTDO, the baselines without, paper structure) are also written into `configs/paper/*.yaml`.",
         "- Scenarios: `configs/paper/line.yaml` and `configs/paper/sine.yaml` as they are (the paper's",
         "  two scenarios with their disturbances and, for the sine, +30 % mass and inertia), analytic",
         "  plant, 20 s each. Tuning on the line alone over-fitted: the best line gains of hfsmac",
         "  diverged on the sine. The MuJoCo plant is held out: its results test the frozen gains.",
         "- Objective: the sum over both scenarios of whole-run RMSE x + RMSE y + RMSE theta (m + m + rad);",
         "  a sample with a failed run (divergence) counts as infinite.",
         f"- Search: the code defaults plus {a.budget} random samples, each searched gain drawn",
         f"  log-uniformly in [g0 / {RANGE:g}, g0 x {RANGE:g}] around its default g0, from",
         f"  `random.Random({a.seed})` (the same stream of draws for every controller and cell); the best",
         "  sample wins.",
         "- Searched: the gains listed below. Not searched, for anyone: structure (second-layer weights",
         "  eta, switching function and boundary layer, observer use, guidance gain) and ahftsmc's values",
         "  fixed by the paper's Table 2 (c2 = c3 = c5 = c6 = 2.5, c8 = 1.2, alpha_x = 2.1).",
         "- Frozen: the same gains are used for every scenario and both plants.",
         f"- Cost of this tuning: {runs} runs of 20 s simulated, {cpu:.0f} s of CPU time in the runs, "
         f"{wall:.0f} s wall with {a.jobs} parallel jobs.", "",
         "## Result", "",
         "| structure | FTDO | controller | searched gains | objective, defaults | objective, tuned | failed samples |",
         "|---|---|---|---|---|---|---|"]
    for (structure, observer), cell in results.items():
        for controller, r in cell.items():
            L.append(f"| {structure} | {'on' if OBSERVER[observer] else 'off'} | {controller} | {len(r['gains'])} | "
                     f"{r['default']:.4f} | {r['best']:.4f} | {r['failed']} |")
    L += ["", "Tuned gains (also in the configs):", ""]
    for (structure, observer), cell in results.items():
        for controller, r in cell.items():
            L.append(f"- {structure}, FTDO {'on' if OBSERVER[observer] else 'off'}, `{controller}`: "
                     + ", ".join(f"{k} = {v:g}" for k, v in r["gains"].items()))
    L.append("")
    with open(os.path.join(ROOT, "configs", "TUNING.md"), "w") as f:
        f.write("\n".join(L))


if __name__ == "__main__":
    main()
