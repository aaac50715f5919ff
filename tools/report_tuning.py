#!/usr/bin/python3
"""The tuning's part of the report, computed from configs/tuning/record.json (tools/tune.py):

    import report_tuning as RT
    lines = RT.section(record, "figures")        # markdown: the convergence figure, seed spread, check
    RT.draw(record, "results/figures", lst)      # tuning-convergence.{pdf,png}
    RT.draw(record, "results/figures", lst, "one")  # tuning-convergence-1col: 3.5 in wide

`draw` plots, per benchmark entry, the best-so-far objective against the evaluations for every
tuning seed (a widened box marked where its search began again). Deterministic: the same record
gives the same lines and the same figure bytes.

    /usr/bin/python3 tools/report_tuning.py [--record configs/tuning/record.json] [--out DIR]
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_style as PS  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STEM = "tuning-convergence"
SEED_DASHES = ["-", (0, (5, 1.5)), (0, (1.2, 1.2)), (0, (4, 1.2, 1, 1.2)), (0, (3, 3))]


def pct(x):
    return f"{100 * x:.2f} %"


def num(x):
    return f"{x:.4g}"


def benchmark_runs(record):
    """{controller: {seed: study}} of the benchmark entries, in the record's order."""
    cells = record["procedure"]["benchmark"]
    out = {c: {} for c in cells}
    for r in record["studies"]:
        if cells.get(r["controller"]) == r["cell"]:
            out[r["controller"]][r["seed"]] = r
    return out


def seed_table(record):
    seeds = record["procedure"]["seeds"]
    runs = benchmark_runs(record)
    L = ["| controller | " + " | ".join(f"seed {s}" for s in seeds) + " | committed | seed spread | "
         "improvement over the last 20 % (worst seed) | box widened (all seeds) | on an edge at the end |",
         "|---|" + "---|" * len(seeds) + "---|---|---|---|---|"]
    for c, by_seed in runs.items():
        vals = [by_seed[s]["best"] for s in seeds if s in by_seed]
        com = record["committed"]["benchmark"][c]
        spread = (max(vals) - min(vals)) / min(vals) if vals and min(vals) > 0 else 0.0
        last = max((r["improvement_last_20pct"] for r in by_seed.values()), default=0.0)
        widened = sum(r["widenings"] for r in by_seed.values())
        edges = sorted({f"{k} {side}" for r in by_seed.values() for k, side in r["edge_final"]})
        L.append(f"| {c} | " + " | ".join(num(by_seed[s]["best"]) if s in by_seed else "" for s in seeds) +
                 f" | {num(com['objective'])} (seed {com['seed']}) | {pct(spread)} | {pct(last)} | "
                 f"{widened} time{'s' if widened != 1 else ''} | {', '.join(edges) or 'no'} |")
    return L


def seed_verdict(record):
    """The best benchmark entry by the tuning objective for every seed, and whether they agree."""
    seeds = record["procedure"]["seeds"]
    runs = benchmark_runs(record)
    firsts = {}
    for s in seeds:
        vals = {c: by[s]["best"] for c, by in runs.items() if s in by}
        if vals:
            firsts[s] = min(vals, key=lambda c: (vals[c], c))
    same = len(set(firsts.values())) == 1
    text = ", ".join(f"seed {s}: {c}" for s, c in firsts.items())
    return f"Best on the tuning objective, per tuning seed: {text}; " + \
        ("the same for every seed." if same else "**it differs between seeds**."), same


def check_lines(record):
    ch = record["check"]
    steps = ch.get("steps")
    how = f"every gain alone stepped up and down by {', '.join(f'x{f:g}' for f in steps)}, then " if steps else ""
    L = [f"Convergence check (`tools/tune.py --check`), around every committed gain set: {how}{ch['samples']} "
         f"samples, each gain times {ch['factor']:g}^u with u uniform in [-1, 1], the same objective; the largest "
         f"improvement per controller, unfloored (target: at most {pct(ch['target'])}):", "",
         "| controller | largest improvement | in | found by |", "|---|---|---|---|"]
    found = {(r["cell"], r["controller"]): r.get("found_by", "-") for r in ch.get("rows", [])}
    L += [f"| {c} | {pct(v['improvement'])} | {v['cell'] if v['improvement'] > 0 else '-'} | "
          f"{found.get((v['cell'], c), '-') if v['improvement'] > 0 else '-'} |" for c, v in ch["largest"].items()]
    L += ["", "The tuning is " + ("converged by this target." if ch["converged"] else
                                  "**not converged** by this target.")]
    return L


def section(record, fig_rel):
    """Markdown lines: how the gains were tuned, the convergence figure, the seed spread, the check."""
    p = record["procedure"]
    cost = record["cost"]
    verdict, _ = seed_verdict(record)
    L = ["## Tuning", "",
         f"Every controller's gains were tuned by one procedure on the tuning suite ({len(p['suite'])} scenarios, "
         f"{p['plant']} plant; [configs/TUNING.md](../configs/TUNING.md)): the objective is the primary index "
         "averaged over the suite, a failed run scoring "
         f"{p['failed_run_score_m']:g} m; TPE in a log box around the defaults, Nelder-Mead and a polish, the box "
         "widened where an optimum touched it; the budget grows with the number of searched gains. "
         f"{cost['evaluations']} evaluations in all. The test suite, on which the verdict is computed, was never "
         "evaluated by the tuning.", "",
         f"![Best-so-far tuning objective against evaluations, per benchmark entry and tuning seed]({fig_rel}/{STEM}.png)",
         "", "Benchmark entries (objective in m, each seed's best; committed: the best over the seeds):", ""]
    L += seed_table(record) + ["", verdict, ""] + check_lines(record) + [""]
    return L


def _panel(ax, c, by_seed, colour):
    ymin = math.inf
    for i, (seed, r) in enumerate(sorted(by_seed.items())):
        xs = [x for x, _ in r["curve"]] + [r["evaluations"]]
        ys = [y for _, y in r["curve"]] + [r["curve"][-1][1]]
        ax.step(xs, ys, where="post", color=colour, ls=SEED_DASHES[i % len(SEED_DASHES)], lw=1.2,
                label=f"seed {seed}")
        for b in r["boxes"][:-1]:
            ax.axvline(b["after_evaluations"], color=colour, lw=0.6, ls=":", alpha=0.7)
        ymin = min(ymin, min(ys))
    ax.set_yscale("log")
    ax.set_title(c)
    ax.set_xlabel("evaluations")
    return ymin


def draw(record, out_dir, lst=None, width="two"):
    """tuning-convergence.{pdf,png} in out_dir, up to 3 panels a row at 7.0 in; width "one": 2 a
    row at 3.5 in, tuning-convergence-1col; returns the PNG's path."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    runs = benchmark_runs(record)
    # one ink for every panel (each is titled with its controller): the legend's seed swatches
    # are then drawn exactly as the curves are
    colours = {}
    n = len(runs)
    cols = min(n, 3 if width == "two" else 2)
    rows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(7.0, 2.3 * rows + 0.6) if width == "two" else
                             (PS.ONE_COLUMN, 1.9 * rows + 0.8), squeeze=False)
    for ax, (c, by_seed) in zip(axes.flat, runs.items()):
        _panel(ax, c, by_seed, colours.get(c, "0.2"))
    for ax in axes[:, 0]:
        ax.set_ylabel("objective [m]")
    for ax in list(axes.flat)[n:]:
        fig.delaxes(ax)
    seeds = record["procedure"]["seeds"]
    handles = [Line2D([], [], color="0.2", ls=SEED_DASHES[i % len(SEED_DASHES)], lw=1.2) for i in range(len(seeds))]
    labels = [f"seed {s}" for s in seeds]
    widened = any(len(r["boxes"]) > 1 for by_seed in runs.values() for r in by_seed.values())
    PS.finish(fig, handles, labels, "Tuning: best-so-far objective (primary index over the tuning suite)" +
              ("; dotted: box widened, search again" if widened else ""))
    os.makedirs(out_dir, exist_ok=True)
    return PS.save(fig, out_dir, STEM + ("-1col" if width == "one" else ""))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--record", default=os.path.join(ROOT, "configs", "tuning", "record.json"))
    ap.add_argument("--out", help="also draw the figure into this folder of figures (an existing one needs --force)")
    ap.add_argument("--force", action="store_true", help="write into an existing folder of figures")
    ap.add_argument("--wmr", default=os.path.join(ROOT, "build", "wmr"), help="for the controllers' colours")
    a = ap.parse_args()
    with open(a.record) as f:
        record = json.load(f)
    print("\n".join(section(record, "figures")))
    if a.out:
        import tool_output
        import wmr_list
        out = tool_output.output_folder("report_tuning", a.out, a.force, a.wmr)
        for width in ("two", "one"):
            draw(record, out, wmr_list.load(a.wmr), width)
        PS.exit_on_defects("report_tuning")


if __name__ == "__main__":
    main()
