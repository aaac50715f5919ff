#!/usr/bin/python3
"""Tunes every controller by the same procedure and budget (configs/TUNING.md), then writes the
gains into configs/paper/line.yaml and configs/paper/sine.yaml between the tuned-gains markers
and the record into configs/TUNING.md. Deterministic: the same seed gives the same gains.

    /usr/bin/python3 tools/tune.py [--wmr build/wmr] [--budget 150] [--seed 1] [--jobs 2]
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WRITE_TO = [os.path.join(ROOT, "configs", "paper", f) for f in ("line.yaml", "sine.yaml")]
TUNE_ON = WRITE_TO  # both paper scenarios, analytic plant; the MuJoCo plant is held out
BEGIN = "# --- tuned gains: tools/tune.py writes this block (configs/TUNING.md); do not edit by hand ---"
END = "# --- end of tuned gains ---"

# The gains searched per controller, with the code default each range is centred on. Fixed by
# the paper and not searched: ahftsmc's c2 = c3 = c5 = c6 = 2.5, c8 = 1.2 and the exponents
# (Table 2). Structure (weights eta, switching, observer use) is not searched for anyone.
SPACE = {
    "hsmc": {"c1": 2.0, "c4": 2.0, "second_layer.k1_s1": 2.0, "second_layer.k2_s1": 0.5,
             "c7": 4.0, "k1_s2": 4.0, "k_theta": 0.5},
    "ahftsmc": {"c1": 2.0, "c4": 2.0, "kx": 0.5, "ky": 0.5, "second_layer.k1_s1": 2.0,
                "second_layer.k2_s1": 0.5, "c7": 4.0, "c9": 1.2, "k1_s2": 4.0, "k_theta": 0.5,
                "adaptation.rate": 0.5},
    "hfsmac": {"lp_x": 2.0, "li_x": 1.0, "lp_y": 2.0, "li_y": 1.0, "second_layer.k1_s1": 2.0,
               "second_layer.k2_s1": 0.5, "lp_t": 4.0, "li_t": 4.0, "k1_s2": 4.0, "k2_s2": 0.5,
               "gamma": 2.0, "leak": 0.01},
    "abhsmc": {"c1": 2.0, "c4": 2.0, "second_layer.k1_s1": 2.0, "second_layer.k2_s1": 0.5,
               "cb1": 3.0, "cb2": 3.0, "ks": 0.5, "gamma": 5.0, "gamma_b": 0.5},
}
RANGE = 4.0  # each gain log-uniform in [g0 / RANGE, g0 * RANGE]


def evaluate(wmr, controller, gains, workdir, tag):
    """Objective: sum over the paper's two scenarios (analytic plant) of RMSE x + y + theta."""
    total = 0.0
    for i, config in enumerate(TUNE_ON):
        out = os.path.join(workdir, f"{controller}-{tag}-{i}")
        cmd = [wmr, "run", config, "--controller", controller, "--plant", "analytic", "--out", out,
               "--force", "--quiet"]
        for k, v in gains.items():
            cmd += ["--set", f"controllers.{controller}.{k}={v!r}"]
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
    return "{" + ", ".join(f"{k}: {flow(v) if isinstance(v, dict) else repr(v)}" for k, v in tree.items()) + "}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wmr", default=os.path.join(ROOT, "build", "wmr"))
    ap.add_argument("--budget", type=int, default=150, help="random samples per controller (plus the default)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()

    # tune against the files without their previous tuned block
    originals = {p: open(p).read() for p in WRITE_TO}
    for p in WRITE_TO:
        with open(p, "w") as f:
            f.write(strip_tuned(originals[p]))
    results = {}
    try:
        with tempfile.TemporaryDirectory() as work, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            for controller, space in SPACE.items():
                rng = random.Random(a.seed)  # the same stream of draws for every controller
                candidates = [dict(space)]
                for _ in range(a.budget):
                    candidates.append({k: float(f"{g0 * RANGE ** rng.uniform(-1, 1):.4g}") for k, g0 in space.items()})
                scores = list(pool.map(lambda ic: evaluate(a.wmr, controller, ic[1], work, ic[0]),
                                       enumerate(candidates)))
                best = min(range(len(candidates)), key=lambda i: scores[i])
                results[controller] = {"default": scores[0], "best": scores[best], "gains": candidates[best],
                                       "failed": sum(math.isinf(s) for s in scores)}
                print(f"tune: {controller}: objective {scores[0]:.4f} (default) -> {scores[best]:.4f}", flush=True)
    except BaseException:
        for p, text in originals.items():
            with open(p, "w") as f:
                f.write(text)
        raise

    block = [BEGIN, "controllers:"]
    for controller, r in results.items():
        block.append(f"  {controller}: {flow(nested(r['gains']))}")
    block.append(END)
    for p in WRITE_TO:
        with open(p, "w") as f:
            f.write(strip_tuned(originals[p]) + "\n" + "\n".join(block) + "\n")

    L = ["# How the controllers' gains were tuned", "",
         "Generated by `/usr/bin/python3 tools/tune.py` (not part of `tools/run.sh`: the gains are",
         "committed in `configs/paper/*.yaml`, between the tuned-gains markers, and the same command",
         "with the same seed reproduces them).", "",
         "## Procedure, the same for every controller", "",
         "- Scenarios: `configs/paper/line.yaml` and `configs/paper/sine.yaml` as they are (the paper's",
         "  two scenarios with their disturbances and, for the sine, +30 % mass and inertia), analytic",
         "  plant, 20 s each. Tuning on the line alone over-fitted: the best line gains of hfsmac",
         "  diverged on the sine. The MuJoCo plant is held out: its results test the frozen gains.",
         "- Objective: the sum over both scenarios of RMSE x + RMSE y + RMSE theta (m + m + rad); a",
         "  sample with a failed run (divergence) counts as infinite.",
         f"- Search: the code defaults plus {a.budget} random samples, each searched gain drawn",
         f"  log-uniformly in [g0 / {RANGE:g}, g0 x {RANGE:g}] around its default g0, from",
         f"  `random.Random({a.seed})` (the same stream of draws for every controller); the best sample wins.",
         "- Searched: the gains listed below. Not searched, for anyone: structure (second-layer weights",
         "  eta, switching function and boundary layer, observer use) and ahftsmc's values fixed by the",
         "  paper's Table 2 (c2 = c3 = c5 = c6 = 2.5, c8 = 1.2, alpha_x = 2.1).",
         "- Frozen: the same gains are used for every scenario and both plants.", "",
         "## Result", "",
         "| controller | searched gains | objective, defaults | objective, tuned | failed samples |",
         "|---|---|---|---|---|"]
    for controller, r in results.items():
        L.append(f"| {controller} | {len(SPACE[controller])} | {r['default']:.4f} | {r['best']:.4f} | {r['failed']} |")
    L += ["", "Tuned gains (also in the configs):", ""]
    for controller, r in results.items():
        L.append(f"- `{controller}`: " + ", ".join(f"{k} = {v:g}" for k, v in r["gains"].items()))
    L.append("")
    with open(os.path.join(ROOT, "configs", "TUNING.md"), "w") as f:
        f.write("\n".join(L))
    print("tune: wrote configs/TUNING.md and the tuned blocks of " + ", ".join(os.path.relpath(p, ROOT) for p in WRITE_TO))


if __name__ == "__main__":
    main()
