"""The tuning's optimiser, independent of wmr (tools/tune.py feeds it the benchmark objective,
tests/tune_test.py contrived ones). For one controller in one cell and one seed:

1. a global search in a log box around the code defaults g0, [g0 / 10, 10 g0] per gain, by
   optuna's TPE sampler (multivariate), the defaults enqueued first;
2. a local refinement from its best: Nelder-Mead in the logarithms of the gains (scipy), then a
   polish by random steps of up to x/2 around the incumbent (the neighbourhood `--check`
   samples), in rounds, until a round at x/2 improves by less than POLISH_STOP;
3. if a gain of the result lies within EDGE_MARGIN of the box's log-width from a bound, that side
   of the box is widened by WIDEN and the whole search runs again from the result (at most
   MAX_WIDENINGS times; the record says which bound, when, and if an edge remains);
4. a coordinate polish (procedure 2 on): every gain alone stepped up and down by each of
   CHECK_STEPS, the best step taken, in rounds until no step improves by POLISH_STOP (at most
   COORD_ROUNDS rounds): what `--check`'s steps probe, so a loss in one gain is not left behind.

The budget grows with the number n of searched gains (`budget(n)`). Every value requested counts
as an evaluation (a repeat is answered from a cache). Gains are rounded to SIG significant digits
before they are evaluated, so the committed gains are exactly the evaluated ones. Deterministic:
the same objective, defaults and seed give the same gains.
"""
import math
import os
import random
import warnings

import optuna
import scipy.optimize

BOX0 = 10.0          # the first box: [g0 / BOX0, g0 * BOX0]
EDGE_MARGIN = 0.05   # "on the edge": within this fraction of the box's log-width from a bound
WIDEN = 10.0         # a bound an optimum touched moves out by this factor
MAX_WIDENINGS = 4
SIG = 5              # significant digits of every evaluated gain
TPE_PER_KEY = 25
NM_PER_KEY = 20
POLISH_PER_KEY = 17  # samples per polish round and gain: 6 gains (the fewest) give the 100 of `--check`
POLISH_ROUNDS = 8    # at most; rounds alternate steps of x/2 and x/1.25
POLISH_STOP = 0.002  # a round at x/2 that improves less than 0.2 % ends the polish
CHECK_SAMPLES = 100
CHECK_FACTOR = 2.0
CHECK_STEPS = (1.1, 1.25, 1.5, 2.0)  # --check's coordinate steps, each up and down on every gain
COORD_ROUNDS = 10    # the coordinate polish's rounds, at most
# The search's version: 1 the first protocol's (steps 1-3), 2 with the coordinate polish (step 4).
# It is in every task's journal key (tools/tune.py), so a result of one is never taken for the other.
PROCEDURE = 2
_BASE = (TPE_PER_KEY, NM_PER_KEY, POLISH_PER_KEY)


def scale_budget(factor):
    """Every per-gain budget times `factor` (at least 1 each); tools/tune.py --scale. Workers of a
    process pool read the module anew: the scale travels in the TUNE_BUDGET_SCALE variable."""
    global TPE_PER_KEY, NM_PER_KEY, POLISH_PER_KEY
    os.environ["TUNE_BUDGET_SCALE"] = repr(factor)
    TPE_PER_KEY, NM_PER_KEY, POLISH_PER_KEY = (max(1, round(n * factor)) for n in _BASE)


def budget(n_keys, procedure=None):
    """Evaluations per search (one box) for n_keys searched gains; from procedure 2 on, the
    coordinate polish's at the end besides (once per search, not per box)."""
    b = {"tpe": TPE_PER_KEY * n_keys, "nelder_mead": NM_PER_KEY * n_keys,
         "polish_per_round": POLISH_PER_KEY * n_keys, "polish_rounds": POLISH_ROUNDS,
         "at_most": (TPE_PER_KEY + NM_PER_KEY + POLISH_PER_KEY * POLISH_ROUNDS) * n_keys}
    if (PROCEDURE if procedure is None else procedure) >= 2:
        b.update(coordinate_per_round=2 * len(CHECK_STEPS) * n_keys, coordinate_rounds=COORD_ROUNDS)
    return b


if os.environ.get("TUNE_BUDGET_SCALE"):
    TPE_PER_KEY, NM_PER_KEY, POLISH_PER_KEY = (max(1, round(n * float(os.environ["TUNE_BUDGET_SCALE"]))) for n in _BASE)


def rounded(x):
    return float(f"{x:.{SIG}g}")


class Counted:
    """The objective as the search sees it: every request recorded in order, repeats cached."""

    def __init__(self, f):
        self.f, self.values, self._cache = f, [], {}

    def __call__(self, gains):
        key = tuple(sorted(gains.items()))
        if key not in self._cache:
            self._cache[key] = float(self.f(dict(gains)))
        v = self._cache[key]
        self.values.append(v)
        return v


def clip(x, lo, hi):
    return min(max(x, lo), hi)


def _tpe(f, box, seed, starts, n):
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    keys = list(box)
    sampler = optuna.samplers.TPESampler(seed=seed, multivariate=True, n_startup_trials=max(10, 2 * len(keys)))
    study = optuna.create_study(sampler=sampler)
    for s in starts:
        study.enqueue_trial({k: clip(s[k], *box[k]) for k in keys})
    best, best_v = None, math.inf
    for _ in range(n):
        trial = study.ask()
        gains = {k: clip(rounded(trial.suggest_float(k, box[k][0], box[k][1], log=True)), *box[k]) for k in keys}
        v = f(gains)
        study.tell(trial, v)
        if v < best_v:
            best, best_v = gains, v
    return best, best_v


def _nelder_mead(f, box, best, best_v, n):
    keys = list(box)
    lo = [math.log(box[k][0]) for k in keys]
    hi = [math.log(box[k][1]) for k in keys]
    x0 = [math.log(best[k]) for k in keys]
    found = {"g": best, "v": best_v}

    def fun(x):
        gains = {k: clip(rounded(math.exp(xi)), *box[k]) for k, xi in zip(keys, x)}
        v = f(gains)
        if v < found["v"]:
            found.update(g=gains, v=v)
        return v if math.isfinite(v) else 1e300

    step = math.log(1.3)
    simplex = [x0] + [[xj + (step if j == i else 0.0) for j, xj in enumerate(x0)] for i in range(len(keys))]
    simplex = [[clip(xj, lo[j], hi[j]) for j, xj in enumerate(x)] for x in simplex]
    scipy.optimize.minimize(fun, x0, method="Nelder-Mead", bounds=list(zip(lo, hi)),
                            options={"maxfev": n, "initial_simplex": simplex, "xatol": 1e-4, "fatol": 1e-9,
                                     "adaptive": True})
    return found["g"], found["v"]


def _polish(f, box, best, best_v, n_keys, seed):
    rng = random.Random(f"polish:{seed}")
    for r in range(POLISH_ROUNDS):
        factor = 2.0 if r % 2 == 0 else 1.25
        start = best_v
        for _ in range(POLISH_PER_KEY * n_keys):
            cand = {k: clip(rounded(g * factor ** rng.uniform(-1, 1)), *box[k]) for k, g in best.items()}
            v = f(cand)
            if v < best_v:
                best, best_v = cand, v
        if factor == 2.0 and not (start - best_v > POLISH_STOP * start):
            break
    return best, best_v


def search(f, box, seed, starts):
    """TPE, Nelder-Mead, polish in one box; f is a Counted. Returns (gains, value)."""
    b = budget(len(box))
    best, v = _tpe(f, box, seed, starts, b["tpe"])
    best, v = _nelder_mead(f, box, best, v, b["nelder_mead"])
    return _polish(f, box, best, v, len(box), seed)


def at_edges(gains, box):
    """[(key, "lo" | "hi")]: the gains within EDGE_MARGIN of the box's log-width from a bound."""
    out = []
    for k, g in gains.items():
        lo, hi = box[k]
        width = math.log(hi / lo)
        if math.log(g / lo) < EDGE_MARGIN * width:
            out.append((k, "lo"))
        elif math.log(hi / g) < EDGE_MARGIN * width:
            out.append((k, "hi"))
    return out


def best_so_far(values):
    """[[evaluation (1-based), best value so far]] at every improvement: the convergence curve."""
    out, best = [], math.inf
    for i, v in enumerate(values):
        if v < best:
            best = v
            out.append([i + 1, v])
    return out


def improvement_last(values, fraction=0.2):
    """Relative improvement of the best value over the last `fraction` of the evaluations."""
    if not values:
        return 0.0
    cut = int(math.floor((1 - fraction) * len(values)))
    before = min(values[:cut]) if cut > 0 else math.inf
    final = min(values)
    if not math.isfinite(before):
        return 1.0 if math.isfinite(final) else 0.0
    return (before - final) / before if before > 0 else 0.0


def coordinate_polish(f, best, best_v):
    """Step 4: rounds of every gain alone times and over each CHECK_STEPS factor, the best step
    taken, until none improves by POLISH_STOP. Returns (gains, value, rounds)."""
    for r in range(COORD_ROUNDS):
        cand_best, cand_v = None, best_v
        for k in best:
            for step in CHECK_STEPS:
                for m in (step, 1.0 / step):
                    cand = dict(best)
                    cand[k] = rounded(best[k] * m)
                    v = f(cand)
                    if v < cand_v:
                        cand_best, cand_v = cand, v
        if cand_best is None or not (best_v - cand_v > POLISH_STOP * best_v):
            if cand_best is not None:  # a step below the stop still improves: take it, and end
                best, best_v = cand_best, cand_v
            return best, best_v, r + 1
        best, best_v = cand_best, cand_v
    return best, best_v, COORD_ROUNDS


def tune(objective, g0, seed, procedure=None):
    """The whole procedure for one controller, cell and seed; objective(gains) -> value (lower is
    better; a failure a large finite value). procedure 1: steps 1-3 (the first protocol's), 2:
    with the coordinate polish."""
    procedure = PROCEDURE if procedure is None else procedure
    f = Counted(objective)
    box = {k: (g / BOX0, g * BOX0) for k, g in g0.items()}
    default = f({k: rounded(g) for k, g in g0.items()})
    starts, boxes = [dict(g0)], []
    for attempt in range(MAX_WIDENINGS + 1):
        gains, v = search(f, box, seed + 7919 * attempt, starts)
        edges = at_edges(gains, box)
        boxes.append({"lo": {k: box[k][0] for k in box}, "hi": {k: box[k][1] for k in box}, "best": v,
                      "after_evaluations": len(f.values), "edges": [list(e) for e in edges]})
        if not edges or attempt == MAX_WIDENINGS:
            break
        for k, side in edges:
            lo, hi = box[k]
            box[k] = (lo / WIDEN, hi) if side == "lo" else (lo, hi * WIDEN)
        starts = [gains]
    rounds = 0
    if procedure >= 2:
        gains, v, rounds = coordinate_polish(f, gains, v)
    return {"gains": gains, "best": v, "default": default, "evaluations": len(f.values), "procedure": procedure,
            "coordinate_rounds": rounds,
            "curve": best_so_far(f.values), "improvement_last_20pct": improvement_last(f.values),
            "boxes": boxes, "widenings": len(boxes) - 1, "edge_final": boxes[-1]["edges"]}


def check(objective, gains, tag, samples=CHECK_SAMPLES, factor=CHECK_FACTOR, steps=CHECK_STEPS):
    """`--check` for one committed gain set: first every gain alone stepped up and down by each
    factor of `steps` (a loss in one gain is found by the step that undoes it), then `samples`
    points, each gain times factor**u with u uniform in [-1, 1], independently (x/2 .. x2 for
    factor 2), from random.Random(tag). Returns the committed value, the best point and the
    relative improvement (0 when none is better)."""
    v0 = float(objective(dict(gains)))
    best, best_gains, found_by = v0, dict(gains), "-"
    for k in gains:
        for f in steps:
            for m in (f, 1.0 / f):
                cand = dict(gains)
                cand[k] = rounded(gains[k] * m)
                v = float(objective(cand))
                if v < best:
                    best, best_gains, found_by = v, cand, f"step {k} x{m:.4g}"
    rng = random.Random(f"check:{tag}")
    for _ in range(samples):
        cand = {k: rounded(g * factor ** rng.uniform(-1, 1)) for k, g in gains.items()}
        v = float(objective(cand))
        if v < best:
            best, best_gains, found_by = v, cand, "random sample"
    return {"objective": v0, "best_sample": best, "improvement": (v0 - best) / v0 if v0 > 0 else 0.0,
            "best_gains": best_gains, "found_by": found_by, "evaluations": 1 + 2 * len(steps) * len(gains) + samples}
