"""The report's verdict, from `wmr compare` runs of the held-out test suite (configs/suites/test/
with the benchmark gains, configs/tuning/benchmark.yaml): per plant the best controller by the
primary index, its ratio to each other controller with a CI and a Holm-corrected p, in how many
scenarios it is best; the secondary indices beside it and whether they rank otherwise; the
scorecard and trade-off figures (two columns wide, and one as <stem>-1col); and the same verdict
for each tuning seed's gains. Called by tools/report.py; pure except for the figures it draws.
Statistics: tools/report_stats.py."""
import math
import os
import re

import report_lib as L
import report_stats as St

SEED_RE = re.compile(r"seed(\d+)$")


def tables(runs, key):
    """runs: report_lib.load_compare of a suite. {plant: {scenario: {controller: outcome}}} of
    index `key`; a run that failed or left no metrics is a failure (ranked last, never dropped)."""
    out = {}
    for (sc, p, c), r in runs.items():
        m = r["metrics"]
        ok = bool(m and m.get("complete"))
        try:
            out.setdefault(p, {}).setdefault(sc, {})[c] = St.outcome(ok, L.index(m, key) if ok else None)
        except ValueError as e:
            raise ValueError(f"{sc}/{p}/{c}: {L.label_of(key)}: {e} (does the run end before the index starts?)")
    return complete_scenarios(out)


def complete_scenarios(by_plant):
    """A scenario lacking a controller's run (a partial report's missing run) would rank it as
    failed there: such scenarios are left out of that plant's table, and said (L.DROPPED)."""
    every = {c for table in by_plant.values() for v in table.values() for c in v}  # a controller missing on a whole plant too
    for p, table in by_plant.items():
        for sc in sorted(table):
            lack = sorted(every - set(table[sc]), key=L.order_key)
            if lack:
                del table[sc]
                if (p, sc, lack) not in L.DROPPED:
                    L.DROPPED.append((p, sc, lack))
    for p in [p for p, table in by_plant.items() if not table]:  # nothing left to judge there
        del by_plant[p]
    return by_plant


def plant_verdict(table, unit):
    """table: {scenario: {controller: outcome}} of one plant. The best controller (lowest mean
    rank), every mean rank, in how many scenarios it is best alone / tied, and its paired
    comparisons (other against best, per scenario)."""
    mr = St.mean_ranks(table, unit)
    top = min(mr, key=lambda c: (mr[c], L.order_key(c)))
    alone, tied, n = St.firsts(table, unit)
    col = lambda c: {sc: v.get(c, St.FAIL) for sc, v in table.items()}
    tests = {c: St.paired(col(c), col(top), unit) for c in sorted(mr, key=L.order_key) if c != top}
    shared = [c for c in sorted(mr, key=L.order_key) if c != top and abs(mr[c] - mr[top]) < 1e-9]
    return {"best": top, "shared": shared, "ranks": mr, "alone": alone.get(top, 0), "tied": tied.get(top, 0), "with_best": n,
            "scenarios": len(table), "tests": tests}


def all_pairs(table, unit):
    """{(a, b): a against b} for every pair of controllers (a before b in the list's order)."""
    names = sorted({c for v in table.values() for c in v}, key=L.order_key)
    col = lambda c: {sc: v.get(c, St.FAIL) for sc, v in table.items()}
    return {(a, b): St.paired(col(a), col(b), unit) for i, a in enumerate(names) for b in names[i + 1:]}


def verdicts(by_plant, unit):
    """{plant: plant_verdict}, each with "pairs" (every pair of controllers). The best is chosen
    from the data, so its comparisons are corrected as part of the family of every pair on every
    plant (Holm): the correction then holds whichever pair the selection picks."""
    out = {p: plant_verdict(t, unit) for p, t in sorted(by_plant.items(), key=lambda kv: L.plant_key(kv[0]))}
    for p, v in out.items():
        v["pairs"] = all_pairs(by_plant[p], unit)
    St.add_holm({(p, k): r for p, v in out.items() for k, r in v["pairs"].items()})
    for v in out.values():
        for c, r in v["tests"].items():
            twin = v["pairs"].get((c, v["best"])) or v["pairs"][(v["best"], c)]
            r["p_holm"], r["family"] = twin["p_holm"], twin["family"]
    return out


def unresolved_words(r):
    """Why a pair is not resolved: which of the two tests fails (the CI is per comparison, the p
    Holm-corrected)."""
    sig = r["p_holm"] is not None and r["p_holm"] < L.ALPHA
    if not sig:
        return "not resolved (the CI excludes 1, the Holm p does not reach 0.05)"
    return "not resolved (the Holm p is below 0.05, the CI does not exclude 1)"


def outcome_words(best, r):
    v = St.verdict(r)
    if v == "higher":
        return f"{best} better"
    if v == "lower":
        return f"{best} worse"
    return "no difference shown" if v == "same" else unresolved_words(r)


def pair_words(a, b, r):
    v = St.verdict(r)
    if v in ("lower", "higher"):
        return f"{a if v == 'lower' else b} better"
    return "no difference shown" if v == "same" else unresolved_words(r)


def comparison_text(best, c, r):
    fails = (f"; {r['a_failed']} of its runs failed" if r["a_failed"] else "") + \
            (f"; {r['b_failed']} of {best}'s failed" if r["b_failed"] else "")
    return (f"{c} x{St.fmt_ratio(r['ratio'])} {St.fmt_ci(r['ci'])}, p {L.fnum(r['p_holm'], 2)}"
            f"{fails}: {outcome_words(best, r)}")


def primary_label(runs):
    """'NAME [m] from T s', from the runs' metrics (the C++ metrics declare it)."""
    infos = {(p["name"], p.get("unit", "m"), p.get("from")) for r in runs.values() if r["metrics"]
             for p in [L.primary_info(r["metrics"])]}
    if len(infos) != 1:
        raise ValueError(f"the runs disagree on the primary index: {sorted(map(str, infos))}")
    name, unit, start = infos.pop()
    return f"{name} [{unit}]" + (f" from t = {L.fmt(start)} s" if start is not None else "")


def summary_lines(v, label, n_comp, seeds_line, paper_line, fig_rel, extra=()):
    """At most 15 lines, the report's opening: the verdict per plant, seeds, the paper's scenarios,
    then `extra` (one line each: what the rest of the report adds)."""
    n = max(x["scenarios"] for x in v.values())
    out = ["## Verdict", "",
           f"On the held-out test suite ({n} scenarios the tuning never saw, both plants, each controller with its "
           f"benchmark gains), ranked by the primary index, {label}; a failed run ranks last. Best: the lowest mean "
           f"rank (tied values share the mean of their ranks; values within {L.pct(L.TIE_REL)} or {L.fmt(L.TIE_ABS['m'])} m tie). Against it: each other controller's "
           f"index as a multiple of the best's (both floored at {L.fmt(L.TIE_ABS['m'])} m), the median over the scenarios "
           f"[95 % CI, per comparison, not corrected for multiplicity], and a Wilcoxon p "
           f"Holm-corrected over all {n_comp} pairs of controllers on both plants (the best is chosen from the data).", ""]
    for p, x in v.items():
        b = x["best"]
        share = f", shared with {', '.join(x['shared'])}" if x["shared"] else ""
        out.append(f"- **{S_PLANT.get(p, p)}: {b}** (mean rank {x['ranks'][b]:.2g} among {len(x['ranks'])} controllers{share}; best in {x['alone']} and tied "
                   f"for best in {x['tied']} of {x['scenarios']} scenarios). "
                   + "; ".join(comparison_text(b, c, r) for c, r in x["tests"].items()) + ".")
    out += [f"- {seeds_line}", f"- {paper_line}"] + [f"- {x}" for x in extra] + ["", f"![Scorecard: primary index relative to the best, per test "
            f"scenario and plant]({fig_rel})", ""]
    return out


def readme_sentence(v, link):
    """The main README's one computed sentence."""
    parts = []
    for p, x in v.items():
        res = [c for c, r in x["tests"].items() if St.verdict(r) == "higher"]
        rest = [c for c in x["tests"] if c not in res]
        why = ([f"resolved better than {', '.join(res)}"] if res else []) + \
              ([f"not resolved against {', '.join(rest)}"] if rest else [])
        parts.append(f"{x['best']} on the {S_PLANT.get(p, p)} ({'; '.join(why)})")
    n = max(x["scenarios"] for x in v.values())
    return (f"On the held-out test suite ({n} scenarios nobody tuned for), the best controller by the primary index "
            f"is {' and '.join(parts)} (\"resolved\": a Holm-corrected p < {L.ALPHA} and a 95 % CI of the ratio "
            f"on the same side of 1; [the verdict]({link})).")


S_PLANT = {"analytic": "analytic plant", "mujoco": "MuJoCo plant"}


def seed_verdicts(seed_dirs, unit):
    """{seed: {plant: best}} for each seed's suite directory (named ...seed<N>)."""
    out = {}
    for d in seed_dirs:
        m = SEED_RE.search(os.path.basename(os.path.normpath(d)))
        if not m:
            raise ValueError(f"{d}: a tuning seed's suite directory ends in seed<N>")
        v = {p: plant_verdict(t, unit) for p, t in tables(L.load_compare(d), "primary").items()}
        out[int(m.group(1))] = {p: x["best"] for p, x in v.items()}
    return dict(sorted(out.items()))


def seeds_sentence(main, seeds, missing_reason):
    """Whether the best controller per plant is the same for every tuning seed's gains."""
    if not seeds:
        return f"Tuning seeds: not checked ({missing_reason})."
    want = {p: x["best"] for p, x in main.items()}
    differ = {s: {p: b for p, b in v.items() if want.get(p) != b} for s, v in seeds.items()}
    differ = {s: d for s, d in differ.items() if d}
    names = ", ".join(str(s) for s in seeds)
    if not differ:
        return (f"Tuning seeds: with each of the {len(seeds)} tuning seeds' own gains (seeds {names}) the best "
                f"controller per plant is the same (the pairwise comparisons are not repeated per seed).")
    return (f"Tuning seeds: the verdict depends on the tuning seed: of seeds {names}, "
            + "; ".join(f"seed {s} makes " + ", ".join(f"{b} best on {p}" for p, b in d.items()) for s, d in differ.items())
            + ".")


# ---------------------------------------------------------------- the section's tables

def primary_table(table, unit, runs_label):
    """One plant: rows scenarios, columns controllers, the primary index; best (and tied) bold."""
    names = sorted({c for v in table.values() for c in v}, key=L.order_key)
    out = [f"| scenario | {' | '.join(names)} |", "|---|" + "---|" * len(names)]
    for sc in sorted(table):
        b = set(St.best(table[sc], unit))
        cell = lambda c: ("failed" if table[sc].get(c, St.FAIL) is St.FAIL else
                          (f"**{L.fmt(table[sc][c], 3)}**" if c in b else L.fmt(table[sc][c], 3)))
        out.append(f"| {sc} | " + " | ".join(cell(c) for c in names) + " |")
    mr = St.mean_ranks(table, unit)
    out.append("| mean rank | " + " | ".join(f"{mr[c]:.2f}" for c in names) + " |")
    return out + ["", f"{runs_label}; bold: best or tied for best in the scenario.", ""]


def pairs_table(v):
    out = ["| plant | a against b | scenarios | a wins / ties / b wins | failures a / b | median ratio a / b [95 % CI] | "
           "Holm p | outcome |", "|---|---|---|---|---|---|---|---|"]
    for p, x in v.items():
        for (a, b), r in x["pairs"].items():
            out.append(f"| {p} | {a} against {b} | {r['n']} | {r['wins']} / {r['ties']} / {r['losses']} | "
                       f"{r['a_failed']} / {r['b_failed']} | {St.fmt_ratio(r['ratio'])} {St.fmt_ci(r['ci'])} | "
                       f"{L.fnum(r['p_holm'], 2)} | {pair_words(a, b, r)} |")
    return out + [""]


def tests_table(v):
    out = ["| plant | controller against the best | scenarios | wins / ties / losses | its failures / the best's | "
           "median ratio [95 % CI] | Wilcoxon p | Holm p | outcome |", "|---|---|---|---|---|---|---|---|---|"]
    for p, x in v.items():
        for c, r in x["tests"].items():
            out.append(f"| {p} | {c} against {x['best']} | {r['n']} | {r['wins']} / {r['ties']} / {r['losses']} | "
                       f"{r['a_failed']} / {r['b_failed']} | {St.fmt_ratio(r['ratio'])} {St.fmt_ci(r['ci'])} | "
                       f"{L.fnum(r['p'], 2)} | {L.fnum(r['p_holm'], 2)} | {outcome_words(x['best'], r)} |")
    return out + [""]


def ranking(table, unit):
    """(controllers by mean rank, the mean ranks, the set sharing the first place)."""
    mr = St.mean_ranks(table, unit)
    order = sorted(mr, key=lambda c: (mr[c], L.order_key(c)))
    return order, mr, {c for c in order if abs(mr[c] - mr[order[0]]) < 1e-9}


def secondary_rankings(runs):
    """[(label, unit, plant, order, mean ranks, first set, primary's order, primary's first set)] per
    secondary index and plant."""
    out = []
    primary = tables(runs, "primary")
    for key, label, unit in L.SECONDARY:
        for p, t in sorted(tables(runs, key).items(), key=lambda kv: L.plant_key(kv[0])):
            order, mr, first = ranking(t, unit)
            prim, _, pfirst = ranking(primary[p], "m")
            out.append((label, unit, p, order, mr, first, prim, pfirst))
    return out


def _names(cs):
    return " = ".join(sorted(cs, key=L.order_key))


def _plant(p):
    """'analytic', 'MuJoCo': the plant as the verdict's bullets name it."""
    return S_PLANT.get(p, p).replace(" plant", "")


def secondary_lines(runs, v):
    """Per secondary index and plant: the ranking by mean rank, and whether it differs from the
    primary's (first place and order)."""
    out = ["| index | unit | plant | ranking (mean rank over the scenarios) | against the primary index's ranking |",
           "|---|---|---|---|---|"]
    changes = []
    for label, unit, p, order, mr, first, prim, pfirst in secondary_rankings(runs):
        what = ("same order" if order == prim else
                ("same first, order changes" if first == pfirst else f"first {_names(first)} instead of {_names(pfirst)}"))
        if first != pfirst:
            changes.append(f"{label} on {p} ({_names(first)} first)")
        out.append(f"| {label} | {unit or '-'} | {p} | " + ", ".join(f"{c} {mr[c]:.2f}" for c in order) + f" | {what} |")
    out += ["", ("- The best controller changes under " + "; ".join(changes) + "." if changes else
                 "- No secondary index changes the best controller on either plant."), ""]
    return out


def secondary_summary(runs, v):
    """The verdict's line on the secondary indices: under which the best changes, and the
    verdict's best's rank by whole-run heading RMSE (the primary index ignores heading)."""
    rows = secondary_rankings(runs)
    changed = {}
    for label, _, p, _, _, first, _, pfirst in rows:
        if first != pfirst:
            changed.setdefault(label, []).append(f"{_names(first)} on {_plant(p)}")
    head = ("Secondary indices (the same suite, never summed with the primary): the best changes under "
            + "; ".join(f"{lab} ({', '.join(w)})" for lab, w in changed.items()) if changed else
            "Secondary indices (the same suite, never summed with the primary): none changes the best")
    ranks = [f"{v[p]['best']} {order.index(v[p]['best']) + 1} of {len(order)} on {_plant(p)}"
             for label, unit, p, order, *_ in rows if unit == "rad" and p in v and v[p]["best"] in order]
    tail = "; by whole-run heading RMSE the verdict's best ranks " + ", ".join(ranks) if ranks else ""
    return head + tail + "."


# ---------------------------------------------------------------- figures

SCORE_CAP = 10.0  # the scorecard's colour scale ends at 10x the best (a larger ratio is drawn as 10x, labelled)
# more scenarios than this: a cell of a 7.16 in row is too narrow for its label, so the scenarios
# run down the page at two columns too (the plants side by side)
WIDE_SCENARIOS = 16
FAILED_MARK = "\u00d7"  # a one-column cell is too narrow for "failed"


def score_matrix(table, unit):
    """(controllers, scenarios, ratios[c][s], tied-best flags): each run's primary index over the
    scenario's best (floored at the tie floor); a failure is None."""
    names = sorted({c for v in table.values() for c in v}, key=L.order_key)
    scs = sorted(table)
    ratios, best = [], []
    for c in names:
        row, brow = [], []
        for sc in scs:
            vals = table[sc]
            b = St.best(vals, unit)
            v = vals.get(c, St.FAIL)
            row.append(None if v is St.FAIL or not b else St.ratio_of(v, vals[b[0]], unit))
            brow.append(c in b)
        ratios.append(row)
        best.append(brow)
    return names, scs, ratios, best


def _score_grid(ratios):
    import numpy as np
    return np.array([[np.nan if r is None else min(max(r, 1.0), SCORE_CAP) for r in row] for row in ratios])


def _score_label(r):
    return f"{r:.3g}" if r < 2 else (f"{r:.2g}" if r < SCORE_CAP else f">{SCORE_CAP:g}")


def _score_cells(ax, ratios, best, at, failed):
    """Each cell's ratio (or "best", or `failed` on dark grey) and the best framed; at(i, j): the
    cell's (x, y) for controller i and scenario j."""
    from matplotlib.patches import Rectangle
    for i, row in enumerate(ratios):
        for j, r in enumerate(row):
            x, y = at(i, j)
            if r is None:
                ax.add_patch(Rectangle((x - 0.5, y - 0.5), 1, 1, color="0.25", lw=0))
                ax.text(x, y, failed, ha="center", va="center", fontsize=7, color="white")
                continue
            ax.text(x, y, "best" if best[i][j] else _score_label(r),
                    ha="center", va="center", fontsize=7, color="white" if r > 4 else "black")
            if best[i][j]:
                ax.add_patch(Rectangle((x - 0.45, y - 0.45), 0.9, 0.9, fill=False, ec="k", lw=1.2))


def _score_colorbar(fig, im, axes, **kw):
    cb = fig.colorbar(im, ax=axes, **kw)
    cb.set_ticks([1, 2, 4, SCORE_CAP], labels=["1", "2", "4", f">={SCORE_CAP:g}"])
    cb.minorticks_off()
    cb.set_label("primary index / best in the scenario", fontsize=7)
    cb.ax.tick_params(labelsize=7)


def _scorecard_rows(plants, mats, title):
    """Two columns wide: a panel per plant, a row per controller, a column per scenario."""
    import numpy as np
    import plot_style as S
    from matplotlib.colors import LogNorm
    n_c = max(len(m[0]) for m in mats)
    fig, axes = S.plt.subplots(len(plants), 1, figsize=(7.16, 1.5 + len(plants) * (0.3 * n_c + 0.35)), squeeze=False,
                               sharex=True, layout="constrained")
    cmap = S.plt.get_cmap("YlOrRd").copy()
    norm = LogNorm(1.0, SCORE_CAP)
    im = None
    for ax, p, (names, scs, ratios, best) in zip(axes[:, 0], plants, mats):
        im = ax.pcolormesh(np.arange(len(scs) + 1) - 0.5, np.arange(len(names) + 1) - 0.5,
                           np.ma.masked_invalid(_score_grid(ratios)), cmap=cmap, norm=norm)
        ax.set_xlim(-0.5, len(scs) - 0.5)
        ax.set_ylim(len(names) - 0.5, -0.5)  # first controller on top
        _score_cells(ax, ratios, best, lambda i, j: (j, i), "failed")
        ax.set_xticks(range(len(scs)))
        ax.set_xticklabels(scs, rotation=35, ha="right", rotation_mode="anchor", fontsize=7)
        ax.tick_params(axis="x", labelbottom=ax is axes[-1, 0])
        ax.set_yticks(range(len(names)))
        ax.set_yticklabels(names, fontsize=7)
        ax.grid(False)
        ax.set_title(S.PLANT_TITLE.get(p, p))
    _score_colorbar(fig, im, axes[:, 0].tolist(), fraction=0.03, pad=0.01)
    fig.suptitle(title + "; framed: best or tied within tolerance", fontsize=9)
    return fig


def _scorecard_columns(width, plants, mats, title):
    """A panel per plant side by side, a row per scenario, a column per controller (named above);
    the colour scale under them. One column wide: the cells too narrow for "failed" (a mark)."""
    import numpy as np
    import plot_style as S
    from matplotlib.colors import LogNorm
    n_s = max(len(m[1]) for m in mats)
    row = 0.2 if n_s <= WIDE_SCENARIOS else 0.15  # in: a 7 pt label with room above and below
    fig, axes = S.plt.subplots(1, len(plants), figsize=(S.WIDTHS[width], 1.6 + row * n_s), squeeze=False,
                               layout="constrained")
    failed = FAILED_MARK if width == "one" else "failed"
    same = all(m[1] == mats[0][1] for m in mats)  # one list of scenarios: named once, on the left
    norm = LogNorm(1.0, SCORE_CAP)
    im = None
    for k, (ax, p, (names, scs, ratios, best)) in enumerate(zip(axes[0], plants, mats)):
        im = ax.pcolormesh(np.arange(len(names) + 1) - 0.5, np.arange(len(scs) + 1) - 0.5,
                           np.ma.masked_invalid(_score_grid(ratios).T), cmap=S.plt.get_cmap("YlOrRd").copy(), norm=norm)
        ax.set_xlim(-0.5, len(names) - 0.5)
        ax.set_ylim(len(scs) - 0.5, -0.5)  # first scenario on top
        _score_cells(ax, ratios, best, lambda i, j: (i, j), failed)
        ax.xaxis.tick_top()
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=90, fontsize=7)
        ax.set_yticks(range(len(scs)))
        ax.set_yticklabels(scs if k == 0 or not same else [], fontsize=7)
        ax.tick_params(length=0)
        ax.grid(False)
        ax.set_title(S.PLANT_TITLE.get(p, p))
    _score_colorbar(fig, im, axes[0].tolist(), location="bottom", fraction=0.04, pad=0.01, aspect=30, shrink=0.7)
    marks = any(r is None for m in mats for row in m[2] for r in row) and failed == FAILED_MARK
    S.wrapped_title(fig, title + "; framed: best or tied within tolerance" + (f"; {FAILED_MARK}: failed" if marks else ""))
    return fig


def scorecard(by_plant, unit, out, title, width="two"):
    """Controllers x test scenarios, one panel per plant, coloured by the primary index relative to
    the scenario's best (log scale, 1 to SCORE_CAP), the ratio written in each cell, the best (and
    tied) framed, failures marked. Two columns wide (out); width "one": 3.5 in, the last plant
    (MuJoCo) alone with the scenarios down the page (<stem>-1col beside out). More than
    WIDE_SCENARIOS scenarios run down the page at two columns too."""
    import plot_style as S
    plants = sorted(by_plant, key=L.plant_key)
    if width == "one":
        plants = plants[-1:]
        title += f", {S.PLANT_TITLE.get(plants[0], plants[0])} alone"
    mats = [score_matrix(by_plant[p], unit) for p in plants]
    if width == "two" and max(len(m[1]) for m in mats) <= WIDE_SCENARIOS:
        fig = _scorecard_rows(plants, mats, title)
    else:
        fig = _scorecard_columns(width, plants, mats, title)
    stem = os.path.splitext(os.path.basename(out))[0] + ("-1col" if width == "one" else "")
    S.save(fig, os.path.dirname(out) or ".", stem)


def _gmean(v):
    v = [x for x in v if x is not None and x > 0]
    return math.exp(sum(math.log(x) for x in v) / len(v)) if v else None


def tradeoff(runs, out, styles, title, width="two"):
    """Primary index against control effort and against chattering: every run of the suite (small,
    filled on the analytic plant, open on MuJoCo) and each controller's geometric mean over the
    scenarios (large); failed runs are left out of the points and counted in the legend. Side by
    side, two columns wide (out); width "one": one above the other, 3.5 in (<stem>-1col)."""
    import plot_style as S
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FuncFormatter, NullFormatter
    panels = [(k, L.heading_of(k)) for k in ("control_effort", "chattering")]
    fig, axes = S.plt.subplots(1, 2, figsize=(7.16, 3.5)) if width == "two" else S.figure("one", 6.2, 2, 1)
    names = sorted({c for _, _, c in runs}, key=L.order_key)
    plants = sorted({p for _, p, _ in runs}, key=L.plant_key)
    ok = lambda r: bool(r["metrics"] and r["metrics"].get("complete"))
    for ax, (key, xlabel) in zip(axes, panels):
        for c in names:
            kw = S.style_of(styles, c)
            for p in plants:
                pts = [(L.index(r["metrics"], key), L.index(r["metrics"], "primary")) for (_, pp, cc), r in runs.items()
                       if cc == c and pp == p and ok(r)]
                face = kw["color"] if p == "analytic" else "white"
                ax.scatter([x for x, _ in pts], [y for _, y in pts], s=9, marker=kw["marker"], facecolor=face,
                           edgecolor=kw["color"], lw=0.6, alpha=0.55, zorder=3)
                gx, gy = _gmean([x for x, _ in pts]), _gmean([y for _, y in pts])
                if gx and gy:  # a line's marker: the legend's swatch is drawn the same way
                    ax.plot([gx], [gy], ls="", marker=kw["marker"], markersize=7.5, markerfacecolor=face,
                            color=kw["color"], mew=1.4, zorder=5)
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):  # 0.6, 1, 2 rather than 6 x 10^-1
            axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        lo, hi = ax.get_xlim()
        # 2 and 5 labelled too where they fit: over three decades they run into each other
        ax.xaxis.set_minor_formatter(FuncFormatter(lambda v, _: f"{v:g}" if f"{v:g}".lstrip("0.")[:1] in "25" else "")
                                     if hi / lo < 1e3 else NullFormatter())
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(f"{xlabel}, log scale")
        ax.set_ylabel("primary index [m], log scale")
    handles, labels = [], []
    for c in names:
        kw = S.style_of(styles, c)
        fails = sum(1 for (_, _, cc), r in runs.items() if cc == c and not ok(r))
        handles.append(Line2D([], [], ls="", marker=kw["marker"], color=kw["color"], markersize=6))
        labels.append(c + (f" ({fails} failed)" if fails else ""))
    filled = "; filled: analytic, open: MuJoCo" if len(plants) > 1 else ""
    S.finish(fig, handles, labels, title + f" (large: geometric mean{filled})", ncol=min(len(labels), 5))
    S.save(fig, os.path.dirname(out) or ".", os.path.splitext(os.path.basename(out))[0] + ("-1col" if width == "one" else ""))


# ---------------------------------------------------------------- the factorial cells on the suite

CELL_RE = re.compile(r"(paper|extended)-(ftdo|noftdo)$")
CELL_EFFECTS = (("FTDO on / off", "extended structure", ("extended", True), ("extended", False)),
                ("FTDO on / off", "paper structure", ("paper", True), ("paper", False)),
                ("extended / paper structure", "FTDO on", ("extended", True), ("paper", True)),
                ("extended / paper structure", "FTDO off", ("extended", False), ("paper", False)))


def cell_tables(cell_dirs):
    """{(structure, ftdo): {plant: {scenario: {controller: outcome}}}} of the suite run in each
    factorial cell (a directory named ...<paper|extended>-<ftdo|noftdo>)."""
    out = {}
    for d in cell_dirs:
        m = CELL_RE.search(os.path.basename(os.path.normpath(d)))
        if not m:
            raise ValueError(f"{d}: a factorial cell's suite directory ends in <paper|extended>-<ftdo|noftdo>")
        out[(m.group(1), m.group(2) == "ftdo")] = tables(L.load_compare(d), "primary")
    return out


def cell_effects(cells, unit):
    """{(controller, effect, within): a against b paired over every (plant, scenario)}, Holm over
    the family; effects whose two cells were not both run are left out."""
    out = {}
    names = sorted({c for t in cells.values() for sc in t.values() for v in sc.values() for c in v}, key=L.order_key)
    col = lambda cell, c: {(p, sc): v.get(c, St.FAIL) for p, t in cells[cell].items() for sc, v in t.items()}
    for c in names:
        for effect, within, a, b in CELL_EFFECTS:
            if a in cells and b in cells:
                out[(c, effect, within)] = St.paired(col(a, c), col(b, c), unit)
    return St.add_holm(out)


def cell_lines(cells, unit):
    """The factorial on the held-out suite: the controlled comparison (every controller with the
    FTDO) and each factor's effect per controller."""
    out = ["### The factorial on the held-out suite", "",
           "The test suite run in each factorial cell (`configs/tuning/cells/`: structure paper or extended x FTDO "
           "on or off, every controller with its gains for that cell). Each effect pairs a controller with itself "
           "scenario by scenario on both plants; a failure counts as the worse side (its ratio is 'failed', or 0 "
           "when only the other side failed); Holm over the "
           f"{len(cell_effects(cells, unit))} tests of the table.", ""]
    ctrl = ("extended", True)
    if ctrl in cells:
        v = verdicts(cells[ctrl], unit)
        out += ["The controlled comparison, every controller with the FTDO (the extended-ftdo cell): best by mean rank "
                + "; ".join(f"{S_PLANT.get(p, p)} {x['best']} (best in {x['alone']} and tied in {x['tied']} of "
                            f"{x['scenarios']} scenarios)" for p, x in v.items()) + ".", ""]
    out += ["| controller | effect | within | pairs | lower / ties / higher | failures a / b | median ratio [95 % CI] | "
            "Holm p | outcome |", "|---|---|---|---|---|---|---|---|---|"]
    for (c, effect, within), r in cell_effects(cells, unit).items():
        v = St.verdict(r)
        words = {"lower": "lowers the index", "higher": "raises the index", "same": "no difference shown"}.get(
            v) or unresolved_words(r)
        out.append(f"| {c} | {effect} | {within} | {r['n']} | {r['wins']} / {r['ties']} / {r['losses']} | "
                   f"{r['a_failed']} / {r['b_failed']} | {St.fmt_ratio(r['ratio'])} {St.fmt_ci(r['ci'])} | "
                   f"{L.fnum(r['p_holm'], 2)} | {words} |")
    return out + [""]
