"""Statistics of the report that count everything: a failed run ranks worst and is never dropped,
two values within the declared tolerance tie, the paired tests of one family are Holm-corrected,
and a two-factor design is judged per cell and through a model with the interaction, with no
main-effect statement where the interaction reverses the effect. Pure; every threshold is in
tools/report_lib.py.

An outcome is a run's index value (a float, lower is better) or FAIL (None): the run failed."""
import math

import report_lib as L

FAIL = None


def outcome(complete, value):
    """A complete run's value, or FAIL. A complete run without a value is a broken input."""
    if not complete:
        return FAIL
    if value is None or not math.isfinite(value):
        raise ValueError(f"a complete run has no finite value ({value!r})")
    return float(value)


def tolerance(a, b, unit):
    """The largest difference between a and b that is a tie (report_lib.TIE_REL, TIE_ABS)."""
    return max(L.TIE_ABS.get(unit, 0.0), L.TIE_REL * max(abs(a), abs(b)))


def compare(a, b, unit):
    """-1 if a is better, 1 if b is, 0 for a tie (within tolerance, or both failed)."""
    if a is FAIL or b is FAIL:
        return 0 if a is b else (1 if a is FAIL else -1)
    if abs(a - b) <= tolerance(a, b, unit):
        return 0
    return -1 if a < b else 1


def _order(v):
    return (1, 0.0) if v is FAIL else (0, v)


def groups(values, unit):
    """values: {name: outcome}. Tie groups, best first: sorted by value (failures last), a group
    holding every value tied with its first (best) member; the failures are one group."""
    out = []
    for name in sorted(values, key=lambda n: (_order(values[n]), L.order_key(n))):
        if out and compare(values[out[-1][0]], values[name], unit) == 0:
            out[-1].append(name)
        else:
            out.append([name])
    return out


def ranks(values, unit):
    """{name: rank}, 1 = best; a tie group shares the mean of its positions (a failure ranks
    below every complete run, and all failures share the last places)."""
    out, pos = {}, 0
    for g in groups(values, unit):
        r = pos + (len(g) + 1) / 2
        for n in g:
            out[n] = r
        pos += len(g)
    return out


def best(values, unit):
    """The names tied for best (empty when every run failed)."""
    gs = groups(values, unit)
    return [] if not gs or values[gs[0][0]] is FAIL else gs[0]


def firsts(table, unit):
    """table: {unit of comparison (scenario): {name: outcome}}. Per name: (alone, tied): the
    units where it is best alone, and where it shares the best place; and the number of units
    with a best at all."""
    alone, tied, n = {}, {}, 0
    for vals in table.values():
        b = best(vals, unit)
        if not b:
            continue
        n += 1
        for name in b:
            d = alone if len(b) == 1 else tied
            d[name] = d.get(name, 0) + 1
    return alone, tied, n


def mean_ranks(table, unit):
    """{name: mean rank over the units}, every unit holding every name (a missing run is a
    failure: nothing is dropped)."""
    names = sorted({n for vals in table.values() for n in vals}, key=L.order_key)
    tot = {n: 0.0 for n in names}
    for vals in table.values():
        rk = ranks({n: vals.get(n, FAIL) for n in names}, unit)
        for n in names:
            tot[n] += rk[n]
    return {n: tot[n] / len(table) for n in names} if table else {}


def _floored(v, unit):
    return max(v, L.TIE_ABS.get(unit, 0.0)) if unit in L.TIE_ABS else v


def ratio_of(a, b, unit):
    """a / b with both floored at the tie floor; a failure is worse than any ratio (inf for a
    failed a, 0 for a failed b, 1 when both failed)."""
    if a is FAIL or b is FAIL:
        return 1.0 if a is b else (math.inf if a is FAIL else 0.0)
    fa, fb = _floored(a, unit), _floored(b, unit)
    if fb == 0:
        return 1.0 if fa == 0 else math.inf
    return fa / fb


def median_ci(values, level=0.95):
    """The median and a distribution-free CI for it: the order statistics [x_(k), x_(n+1-k)]
    with the largest k whose coverage under Binomial(n, 1/2) is at least `level` (the sign
    test's dual; no resampling, exact, and infinite values keep their order). (median, None)
    when n is too small for any such interval."""
    from scipy.stats import binom
    x = sorted(values)
    n = len(x)
    if n == 0:
        return None, None
    med = x[n // 2] if n % 2 else _mid(x[n // 2 - 1], x[n // 2])
    k = 0
    while k + 1 <= n // 2 and 1 - 2 * binom.cdf(k, n, 0.5) >= level:
        k += 1
    return med, ((x[k - 1], x[n - k]) if k else None)


def median_ratio_of(rs):
    """The median of ratios (inf: a failed side), the two middle ones averaged when even."""
    rs = sorted(rs)
    n = len(rs)
    return rs[n // 2] if n % 2 else _mid(rs[n // 2 - 1], rs[n // 2])


def _mid(a, b):
    if math.isinf(a) or math.isinf(b):
        return a if a == b else (math.inf if math.inf in (a, b) else -math.inf)
    return 0.5 * (a + b)


def signed_scores(pairs, unit):
    """pairs: [(a, b)]. The Wilcoxon scores: log(a / b) (floored), 0 for a tie, and a failure
    as a loss larger than any measured one (rank-based, so any larger magnitude is the same)."""
    d = []
    for a, b in pairs:
        c = compare(a, b, unit)
        if c == 0:
            d.append(0.0)
        elif a is FAIL or b is FAIL:
            d.append(math.inf if a is FAIL else -math.inf)
        else:
            d.append(math.log(_floored(a, unit) / _floored(b, unit)))
    big = 1 + 2 * max((abs(v) for v in d if math.isfinite(v)), default=0.0)
    return [big if v == math.inf else -big if v == -math.inf else v for v in d]


def wilcoxon_p(scores):
    """Two-sided Wilcoxon signed-rank p with Pratt's treatment of ties: a tie (zero) is ranked with
    the rest and then adds to neither side, so it neither wins nor vanishes. Exact (every sign
    flip, scipy's permutation_test) up to report_lib.EXACT_PAIRS pairs, the normal approximation
    with the tie correction beyond. 1 when every pair ties."""
    import numpy as np
    from scipy.stats import permutation_test, rankdata, wilcoxon
    d = np.asarray(scores, dtype=float)
    if d.size == 0 or not d.any():
        return 1.0
    if d.size > L.EXACT_PAIRS:
        return float(wilcoxon(d, zero_method="pratt", method="approx").pvalue)
    signed = np.sign(d) * rankdata(np.abs(d))
    res = permutation_test((signed,), lambda x, axis: np.sum(x, axis=axis), permutation_type="samples",
                           vectorized=True, n_resamples=np.inf, alternative="two-sided")
    return float(min(1.0, res.pvalue))


def paired(a_vals, b_vals, unit):
    """a_vals, b_vals: {unit of pairing: outcome}. A against b over the units both have: counts
    of wins, losses, ties and failures, the median ratio a / b with its CI, and the Wilcoxon p
    (failures included as losses)."""
    common = sorted(set(a_vals) & set(b_vals), key=str)
    pairs = [(a_vals[u], b_vals[u]) for u in common]
    cmp = [compare(a, b, unit) for a, b in pairs]
    med, ci = median_ci([ratio_of(a, b, unit) for a, b in pairs])
    return {"n": len(pairs), "wins": cmp.count(-1), "losses": cmp.count(1), "ties": cmp.count(0),
            "a_failed": sum(1 for a, _ in pairs if a is FAIL), "b_failed": sum(1 for _, b in pairs if b is FAIL),
            "unpaired": len(set(a_vals) ^ set(b_vals)), "ratio": med, "ci": ci,
            "p": wilcoxon_p(signed_scores(pairs, unit)) if pairs else None}


def holm(ps):
    """Holm-adjusted p values (statsmodels' multipletests), None kept where a test was not made."""
    from statsmodels.stats.multitest import multipletests
    idx = [i for i, p in enumerate(ps) if p is not None]
    out = [None] * len(ps)
    if idx:
        adj = multipletests([ps[i] for i in idx], alpha=L.ALPHA, method="holm")[1]
        for i, p in zip(idx, adj):
            out[i] = float(p)
    return out


def add_holm(results):
    """results: {key: paired(...)} of one family: each gets p_holm and the family's size."""
    keys = list(results)
    for k, p in zip(keys, holm([results[k]["p"] for k in keys])):
        results[k]["p_holm"] = p
        results[k]["family"] = len(keys)
    return results


def verdict(r):
    """'lower', 'higher', 'same' or 'unresolved' for a's index against b's: a difference needs
    the Holm-corrected p < ALPHA and a CI of the ratio that excludes 1; no difference needs
    neither; otherwise the two disagree."""
    if not r["n"] or r["p_holm"] is None:
        return "unresolved"
    sig = r["p_holm"] < L.ALPHA
    excl = r["ci"] is not None and (r["ci"][1] < 1 or r["ci"][0] > 1)
    if sig and excl:
        return "lower" if r["ratio"] < 1 else "higher"
    return "same" if not sig and not excl else "unresolved"


def fmt_ratio(r):
    """A ratio a / b; inf ('failed'): only a failed; 0: only b failed."""
    return "failed" if r is None or math.isinf(r) else f"{r:.3g}"


def fmt_ci(ci):
    """A bound from resamples with failed runs is infinite: 'unbounded' (both: 'failed')."""
    if ci is None:
        return "[no 95 % CI: too few]"
    if all(b is None or math.isinf(b) for b in ci):
        return "[failed, failed]"
    return f"[{fmt_ratio(ci[0])}, {'unbounded' if ci[1] is None or math.isinf(ci[1]) else fmt_ratio(ci[1])}]"


# ---------------------------------------------------------------- a two-factor design

def cell_summary(values):
    """values: the outcomes of one cell. n, failures, the median over every run (failures ranked
    worst: inf when half or more failed), and the geometric mean over the complete runs."""
    ok = [v for v in values if v is not FAIL]
    med, _ = median_ci([math.inf if v is FAIL else v for v in values])
    gm = math.exp(sum(math.log(max(v, 1e-300)) for v in ok) / len(ok)) if ok else None
    return {"n": len(values), "failed": len(values) - len(ok), "median": med, "gmean": gm}


def cells(rows):
    """rows: [(level a, level b, outcome)]. {(a, b): cell_summary}."""
    by = {}
    for a, b, v in rows:
        by.setdefault((a, b), []).append(v)
    return {k: cell_summary(v) for k, v in by.items()}


def level_order(values, order=None):
    """Levels in `order` (a design's listed order) where given, else sorted."""
    vs = set(values)
    if order:
        return [v for v in order if v in vs] + sorted(vs - set(order), key=str)
    return sorted(vs, key=lambda v: (isinstance(v, str), v))


def simple_effects(cell_map, factor, order=None, other_order=None):
    """The effect of `factor` (0: a, 1: b) from its first to its last level (sorted, or `order`)
    at each level of the other factor: [(other level, ratio of the cell medians, failures ranked
    worst)]."""
    levels = level_order({k[factor] for k in cell_map}, order)
    other = level_order({k[1 - factor] for k in cell_map}, other_order)
    lo, hi = levels[0], levels[-1]
    key = (lambda f, o: (f, o)) if factor == 0 else (lambda f, o: (o, f))
    out = []
    for o in other:
        c_lo, c_hi = cell_map.get(key(lo, o)), cell_map.get(key(hi, o))
        if c_lo and c_hi:
            out.append((o, _median_ratio(c_hi["median"], c_lo["median"])))
    return out


def _median_ratio(hi, lo, unit="m"):
    """Cell medians of the primary index (unit m), both floored at the tie floor as the verdict's
    ratios are: below it two errors are both zero in practice."""
    if math.isinf(hi) or math.isinf(lo):
        return 1.0 if hi == lo else (math.inf if math.isinf(hi) else 0.0)
    hi, lo = _floored(hi, unit), _floored(lo, unit)
    return hi / lo if lo > 0 else (1.0 if hi == 0 else math.inf)


def direction(r):
    """+1 raises, -1 cuts, 0 within report_lib.NEGLIGIBLE."""
    return 0 if abs(r - 1) <= L.NEGLIGIBLE else (1 if r > 1 else -1)


def reverses(effects):
    """Whether the simple effects point both ways (some raise beyond NEGLIGIBLE, some cut)."""
    dirs = {direction(r) for _, r in effects}
    return 1 in dirs and -1 in dirs


def interaction_model(rows):
    """OLS of log(value) on the two factors and their interaction over the complete runs
    (statsmodels; factors categorical), with a type-II ANOVA table: {term: (F, df, p)} for
    'a', 'b' and 'a:b', plus the runs used and left out (failed). None when the design has too
    few runs for the model (fewer complete runs than cells + 1)."""
    import numpy as np
    import pandas as pd
    import statsmodels.formula.api as smf
    from statsmodels.stats.anova import anova_lm
    ok = [(a, b, v) for a, b, v in rows if v is not FAIL]
    n_cells = len({(a, b) for a, b, _ in ok})
    if len(ok) <= n_cells or len({a for a, _, _ in ok}) < 2 or len({b for _, b, _ in ok}) < 2:
        return None
    df = pd.DataFrame({"a": [str(a) for a, _, _ in ok], "b": [str(b) for _, b, _ in ok],
                       "y": np.log([max(v, 1e-300) for _, _, v in ok])})
    fit = smf.ols("y ~ C(a) * C(b)", data=df).fit()
    tab = anova_lm(fit, typ=2)
    names = {"C(a)": "a", "C(b)": "b", "C(a):C(b)": "a:b"}
    out = {names[t]: (float(tab.loc[t, "F"]), int(tab.loc[t, "df"]), float(tab.loc[t, "PR(>F)"]))
           for t in names if t in tab.index}
    out["used"], out["failed"], out["df_resid"] = len(ok), len(rows) - len(ok), int(fit.df_resid)
    return out


def main_effect(cell_map, factor, order=None, other_order=None):
    """The factor's main effect from its lowest to its highest level: the median of its simple
    effects (cell medians, failures ranked worst) over the other factor's levels, or None where
    the simple effects reverse (then no main-effect statement is made). (ratio or None, effects)."""
    eff = simple_effects(cell_map, factor, order, other_order)
    if not eff or reverses(eff):
        return None, eff
    return median_ratio_of([r for _, r in eff]), eff
