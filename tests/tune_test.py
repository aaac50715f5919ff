#!/usr/bin/python3
"""The tuning's machinery on contrived objectives (tools/tune_search.py, tools/tune.py,
tools/report_tuning.py): an optimum on the box's edge is found and the box widened, the budget
grows with the number of gains, --check's arithmetic, the record's curves, the suites' separation.

    /usr/bin/python3 tests/tune_test.py          (WMR_CLI: the wmr binary, default build/wmr)
"""
import glob
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import report_tuning as RT  # noqa: E402
import tune as T  # noqa: E402
import tune_search as S  # noqa: E402

CLI = os.environ.get("WMR_CLI", os.path.join(ROOT, "build", "wmr"))


def bowl(target, floor=0.1):
    """A smooth objective in the logarithms of the gains, minimum `floor` at `target`."""
    return lambda g: floor + sum(math.log(g[k] / target[k]) ** 2 for k in g)


class EvaluationLogResume(unittest.TestCase):
    def test_a_search_stopped_part_way_resumes_to_the_uninterrupted_result(self):
        # the real objective on one short tuning scenario under the realistic conditions (one
        # noise seed); a stop after 60 evaluations, then the same search again with the log
        os.environ.setdefault("WMR_PYTHON", os.path.join(os.path.dirname(os.path.abspath(CLI)), "python"))
        suite = [sorted(glob.glob(os.path.join(ROOT, "configs", "suites", "tuning", "*.yaml")))[0]]
        cond = [os.path.join(ROOT, "configs", "conditions", "realistic.yaml")]
        g0 = T.space(T.wmr_list.load(CLI))["pid"]
        make = lambda log=None: T.SuiteObjective("pid", {"time.duration": 7}, overlays=cond, suite=suite,
                                                 noise_seeds=[1], log=log)
        scale = S.TPE_PER_KEY, S.NM_PER_KEY, S.POLISH_PER_KEY
        S.scale_budget(0.1)
        try:
            whole = S.tune(make(), g0, 1, procedure=2)
            with tempfile.TemporaryDirectory() as tmp:
                path = os.path.join(tmp, "j.evaluations")

                class Stop(Exception):
                    pass
                first, calls = make(T.EvaluationLog(path, "search")), [0]

                def stopping(g):
                    calls[0] += 1
                    if calls[0] > 60:
                        raise Stop
                    return first(g)
                with self.assertRaises(Stop):
                    S.tune(stopping, g0, 1, procedure=2)
                log = T.EvaluationLog(path, "search")
                again = S.tune(make(log), g0, 1, procedure=2)
                self.assertGreaterEqual(log.hits, 59)  # the stopped session's evaluations read back
                self.assertEqual((again["gains"], again["best"]), (whole["gains"], whole["best"]))
                self.assertEqual(T.EvaluationLog(path, "another search").done, {})  # keyed by its search
        finally:
            S.TPE_PER_KEY, S.NM_PER_KEY, S.POLISH_PER_KEY = scale
            os.environ.pop("TUNE_BUDGET_SCALE", None)


class WorkerProcesses(unittest.TestCase):
    def test_an_evaluation_on_worker_processes_equals_the_one_in_process(self):
        # TUNE_PROCESSES: the runs of one evaluation loaded and run in other processes (mpc's
        # solver locks a process); the mean must be the same to the bit, gains applied the same
        os.environ.setdefault("WMR_PYTHON", os.path.join(os.path.dirname(os.path.abspath(CLI)), "python"))
        suite = sorted(glob.glob(os.path.join(ROOT, "configs", "suites", "tuning", "*.yaml")))[:2]
        cond = [os.path.join(ROOT, "configs", "conditions", "realistic.yaml")]
        gains = {"lookahead": 0.4}
        values = []
        for n in ("1", "2"):
            os.environ["TUNE_PROCESSES"] = n
            try:
                obj = T.SuiteObjective("pid", {"time.duration": 7}, overlays=cond, suite=suite, noise_seeds=[1, 2])
                values.append((obj({}), obj(gains)))
            finally:
                os.environ.pop("TUNE_PROCESSES")
        self.assertEqual(values[0], values[1])
        self.assertNotEqual(values[0][0], values[0][1])  # the gain reached the runs


class CoordinatePolish(unittest.TestCase):
    def test_after_it_no_single_step_of_the_check_improves(self):
        f = S.Counted(bowl({"a": 2.0, "b": 0.5, "c": 3.0}))
        start = {"a": 2.0 * 1.5, "b": 0.5, "c": 3.0 / 1.9}
        g, v, rounds = S.coordinate_polish(f, start, f(start))
        self.assertLess(v, f(start))
        self.assertGreater(rounds, 1)
        r = S.check(f, g, "t", samples=0)
        self.assertLessEqual(r["improvement"], S.POLISH_STOP)  # the check's steps find nothing to take

    def test_the_first_protocol_search_has_no_polish(self):
        f = bowl({"a": 2.0, "b": 0.5})
        one = S.tune(f, {"a": 1.0, "b": 1.0}, 1, procedure=1)
        self.assertEqual((one["procedure"], one["coordinate_rounds"]), (1, 0))
        self.assertNotIn("coordinate_rounds", S.budget(2, 1))
        self.assertIn("coordinate_rounds", S.budget(2, 2))


class CheckPower(unittest.TestCase):
    def test_a_known_ten_percent_loss_is_found_as_at_least_five(self):
        # The committed benchmark gains of ahftsmc on the real objective (the tuning suite through
        # the module), one gain detuned until the objective is 1 / 0.9 of the committed one: a known
        # 10 % loss. The check must find at least 5 % of it.
        os.environ.setdefault("WMR_PYTHON", os.path.join(os.path.dirname(os.path.abspath(CLI)), "python"))
        bench = os.path.join(ROOT, "configs", "tuning", "benchmark.yaml")
        keys = T.space(T.wmr_list.load(CLI))["ahftsmc"]
        gains = T.read_gains(bench, "ahftsmc", keys)
        obj = T.SuiteObjective("ahftsmc", overlays=[bench])
        v0 = obj(gains)
        lo, hi, k = 0.0, math.log(8.0), "c1"  # log of the factor on c1: bisection to a loss of 10 %
        for _ in range(30):
            mid = (lo + hi) / 2
            v = obj({**gains, k: S.rounded(gains[k] * math.exp(mid))})
            if abs(1 - v0 / v - 0.10) < 0.01:
                break
            lo, hi = (mid, hi) if 1 - v0 / v < 0.10 else (lo, mid)
        detuned = {**gains, k: S.rounded(gains[k] * math.exp(mid))}
        self.assertLess(abs(1 - v0 / obj(detuned) - 0.10), 0.01)  # the loss is the known one
        r = S.check(obj, detuned, "power")
        self.assertGreaterEqual(r["improvement"], 0.05, r)


class BoxEdge(unittest.TestCase):
    def test_an_optimum_beyond_the_box_is_detected_and_the_box_widened(self):
        g0 = {"a": 1.0, "b": 2.0, "c": 0.5}
        target = {"a": 30.0, "b": 2.0, "c": 0.5 / 40}  # a above 10 g0, c below g0 / 10
        r = S.tune(bowl(target), g0, seed=3)
        self.assertEqual(sorted(map(tuple, r["boxes"][0]["edges"])), [("a", "hi"), ("c", "lo")])
        self.assertEqual(r["boxes"][1]["hi"]["a"], 1.0 * S.BOX0 * S.WIDEN)
        self.assertEqual(r["boxes"][1]["lo"]["c"], 0.5 / S.BOX0 / S.WIDEN)
        self.assertEqual(r["boxes"][1]["hi"]["b"], r["boxes"][0]["hi"]["b"])  # an inner gain's box stays
        self.assertEqual(r["widenings"], 1)
        self.assertEqual(r["edge_final"], [])
        for k in g0:
            self.assertLess(abs(math.log(r["gains"][k] / target[k])), 0.02, k)
        self.assertLess(r["boxes"][1]["best"], r["boxes"][0]["best"])

    def test_an_optimum_inside_the_box_widens_nothing(self):
        r = S.tune(bowl({"a": 3.0, "b": 0.4}), {"a": 1.0, "b": 1.0}, seed=1)
        self.assertEqual(r["widenings"], 0)
        self.assertEqual(len(r["boxes"]), 1)

    def test_an_edge_left_after_the_last_widening_is_recorded(self):
        r = S.tune(bowl({"a": 1e7}), {"a": 1.0}, seed=1)
        self.assertEqual(r["widenings"], S.MAX_WIDENINGS)
        self.assertEqual(r["edge_final"], [["a", "hi"]])

    def test_at_edges_margin(self):
        box = {"a": (0.1, 10.0)}  # log-width ln 100; 5 % of it is a factor 100^0.05 = 1.259
        self.assertEqual(S.at_edges({"a": 0.12}, box), [("a", "lo")])
        self.assertEqual(S.at_edges({"a": 0.13}, box), [])
        self.assertEqual(S.at_edges({"a": 8.0}, box), [("a", "hi")])
        self.assertEqual(S.at_edges({"a": 7.8}, box), [])


class Budget(unittest.TestCase):
    def test_the_budget_grows_with_the_number_of_gains(self):
        for n in range(1, 13):
            b, b2 = S.budget(n), S.budget(2 * n)
            for k in ("tpe", "nelder_mead", "polish_per_round", "at_most"):
                self.assertEqual(b2[k], 2 * b[k], k)
        self.assertEqual(S.budget(6)["at_most"], 6 * (S.TPE_PER_KEY + S.NM_PER_KEY + S.POLISH_PER_KEY * S.POLISH_ROUNDS))

    def test_a_search_spends_what_its_budget_says(self):
        calls = []
        f = S.Counted(lambda g: calls.append(1) or bowl({"a": 2.0, "b": 3.0, "c": 1.0})(g))
        box = {k: (0.1, 10.0) for k in "abc"}
        S.search(f, box, 1, [{"a": 1.0, "b": 1.0, "c": 1.0}])
        b = S.budget(3)
        self.assertGreaterEqual(len(f.values), b["tpe"] + b["polish_per_round"])
        self.assertLessEqual(len(f.values), b["at_most"])
        self.assertLessEqual(len(calls), len(f.values))  # repeats come from the cache

    def test_the_plan_gives_each_controller_its_budget(self):
        lst = {"controllers": [
            {"name": "six", "tuned": list("abcdef"), "keys": [{"key": k, "type": "number", "default": 1.0} for k in "abcdef"]},
            {"name": "twelve", "tuned": list("abcdefghijkl"),
             "keys": [{"key": k, "type": "number", "default": 1.0} for k in "abcdefghijkl"]}]}
        p = T.plan(lst)
        self.assertEqual(p["budget"]["twelve"]["at_most"], 2 * p["budget"]["six"]["at_most"])

    def test_scaling_the_budget(self):
        try:
            S.scale_budget(0.5)
            self.assertEqual(S.budget(4)["tpe"], 4 * round(S._BASE[0] * 0.5))
        finally:
            S.scale_budget(1.0)
            os.environ.pop("TUNE_BUDGET_SCALE", None)
        self.assertEqual(S.TPE_PER_KEY, S._BASE[0])


class Files(unittest.TestCase):
    def test_a_controller_listed_after_the_tuning_keeps_its_cell_keys(self):
        # "new" has no study in the record: the files still put it in the cell they name (its
        # use_observer), with the code's default gains, and say so; the tuned one keeps its gains
        keys = [{"key": "g", "type": "number", "default": 1.0}, {"key": "use_observer", "type": "bool", "default": False}]
        lst = {"controllers": [{"name": "old", "tuned": ["g"], "keys": keys}, {"name": "new", "tuned": ["g"], "keys": keys}]}
        studies = [{"cell": T.cell_name(st, ob), "controller": "old", "seed": 1, "best": 0.1, "gains": {"g": 2.0}}
                   for st, ob in T.CELLS]
        cells, bench, _ = T.committed(studies, lst, [1])
        self.assertEqual(set(cells), set(T.CELLS))
        block = T.controllers_block(cells, {c: ("paper", "ftdo") for c in ("old", "new")}, lst)
        self.assertEqual(block, ["controllers:", "  old: {g: 2.0, use_observer: true}",
                                 "  new: {use_observer: true}" + T.UNTUNED])
        self.assertEqual(set(bench), {"old"})


class Check(unittest.TestCase):
    def test_check_arithmetic(self):
        f = bowl({"a": 2.0, "b": 0.5})
        at = {"a": 2.0 * 1.5, "b": 0.5}
        r = S.check(f, at, "t")
        # by hand: every gain alone up and down by each step, then the same stream's 100 samples
        steps = [f({**at, k: S.rounded(at[k] * m)}) for k in at for s in S.CHECK_STEPS for m in (s, 1 / s)]
        rng = random.Random("check:t")
        vals = [f({k: S.rounded(g * 2.0 ** rng.uniform(-1, 1)) for k, g in at.items()}) for _ in range(S.CHECK_SAMPLES)]
        self.assertEqual(r["objective"], f(at))
        self.assertEqual(r["best_sample"], min(steps + vals + [f(at)]))
        self.assertAlmostEqual(r["improvement"], (f(at) - min(steps + vals)) / f(at), places=15)
        self.assertEqual(r["found_by"], "step a x0.6667")  # 1.5x off in one gain: the step back undoes it
        self.assertGreater(r["improvement"], 0.5)
        self.assertEqual(r["evaluations"], 1 + 2 * len(S.CHECK_STEPS) * 2 + S.CHECK_SAMPLES)
        self.assertEqual(S.check(f, at, "t"), r)  # deterministic

    def test_at_the_optimum_the_check_finds_nothing(self):
        f = bowl({"a": 2.0, "b": 0.5})
        r = S.check(f, {"a": 2.0, "b": 0.5}, "t")
        self.assertEqual(r["improvement"], 0.0)
        self.assertEqual(r["best_sample"], r["objective"])

    def test_the_summary_takes_the_largest_per_controller_and_the_target(self):
        rows = [{"cell": "a", "controller": "x", "objective": 1.0, "best_sample": 0.99, "improvement": 0.01},
                {"cell": "b", "controller": "x", "objective": 1.0, "best_sample": 0.97, "improvement": 0.03},
                {"cell": "a", "controller": "y", "objective": 1.0, "best_sample": 1.0, "improvement": 0.0}]
        s = T.check_summary(rows)
        self.assertEqual({c: v["cell"] for c, v in s["largest"].items()}, {"x": "b", "y": "a"})
        self.assertAlmostEqual(s["largest"]["x"]["improvement"], 0.03, places=12)
        self.assertEqual(s["largest"]["y"]["improvement"], 0.0)
        self.assertFalse(s["converged"])
        self.assertTrue(T.check_summary(rows[:1] + rows[2:])["converged"])

    def test_the_target_applies_below_the_tie_floor_too(self):
        # 24 % of an objective below the index's 0.1 mm floor: not converged (the check has no
        # floor); floored, both values are the floor, a tie, reported beside it
        rows = [{"cell": "a", "controller": "x", "objective": 5e-5, "best_sample": 3.8e-5, "improvement": 0.24},
                {"cell": "b", "controller": "x", "objective": 2e-4, "best_sample": 1e-4 / 2, "improvement": 0.75}]
        s = T.check_summary(rows[:1])
        self.assertEqual(s["largest"]["x"]["improvement"], 0.24)
        self.assertEqual(s["largest_floored"]["x"]["improvement"], 0.0)
        self.assertFalse(s["converged"])
        # across the floor only the part above it counts when floored: 2e-4 -> 1e-4 is half
        s = T.check_summary(rows)
        self.assertAlmostEqual(s["largest_floored"]["x"]["improvement"], 0.5)
        self.assertEqual(s["largest"]["x"]["cell"], "b")
        self.assertFalse(s["converged"])


class Journal(unittest.TestCase):
    def test_a_torn_line_is_run_again_and_a_changed_overlay_is_another_task(self):
        with tempfile.TemporaryDirectory() as t:
            path = os.path.join(t, "j.jsonl")
            with open(path, "w") as f:
                f.write(json.dumps({"key": "a", "result": 1.5}) + "\n" + '{"key": "b", "res')
            self.assertEqual(T.read_journal(path), {"a": (1.5, 1)})
            # set aside, the journal cut back: the next append starts its own line
            with open(path + ".torn") as f:
                self.assertEqual(f.read(), '{"key": "b", "res')
            T.append_journal(path, "c", {"best": 2.0})
            self.assertEqual(T.read_journal(path), {"a": (1.5, 1), "c": ({"best": 2.0}, 2)})
            # a second torn line goes beside the first, never over it
            with open(path, "a") as f:
                f.write('{"key": "d"')
            T.read_journal(path)
            with open(path + ".torn") as f, open(path + ".torn2") as g:
                self.assertEqual((f.read(), g.read()), ('{"key": "b", "res', '{"key": "d"'))
            ov = os.path.join(t, "o.yaml")
            with open(ov, "w") as f:
                f.write("controllers: {hsmc: {c1: 2.0}}\n")
            k1 = T.task_key(T.run_objective, {"overlay": ov, "controller": "hsmc"})
            with open(ov, "w") as f:
                f.write("controllers: {hsmc: {c1: 3.0}}\n")
            self.assertNotEqual(T.task_key(T.run_objective, {"overlay": ov, "controller": "hsmc"}), k1)


def exit_code(fn, *args):
    """The exit code fn(*args) ends the tool with (its message on stderr, kept out of the test's
    output); None if it returns."""
    with open(os.devnull, "w") as null:
        stderr, sys.stderr = sys.stderr, null
        try:
            fn(*args)
        except SystemExit as e:
            return e.code
        finally:
            sys.stderr = stderr
    return None


class JournalRefusals(unittest.TestCase):
    """A malformed or tampered journal entry is refused naming its line (exit 2), never a traceback."""

    def refused(self, text, want):
        with tempfile.TemporaryDirectory() as t:
            path = os.path.join(t, "j.jsonl")
            with open(path, "w") as f:
                f.write(text)
            self.assertEqual(exit_code(T.read_journal, path), 2, want)

    def test_a_file_that_is_not_a_journal_is_left_as_it_was(self):
        for text in ("my thesis, one line", "notes\nmore notes"):  # no newline at the end: not cut back
            with tempfile.TemporaryDirectory() as t:
                path = os.path.join(t, "thesis.txt")
                with open(path, "w") as f:
                    f.write(text)
                self.assertEqual(exit_code(T.read_journal, path), 2, text)
                with open(path) as f:
                    self.assertEqual(f.read(), text)
                self.assertEqual(os.listdir(t), ["thesis.txt"])

    def test_garbage_no_result_a_string_result(self):
        self.refused("garbage\n", "not JSON")
        self.refused(json.dumps({"key": "a"}) + "\n", "no result")
        self.refused(json.dumps({"key": "a", "result": "x"}) + "\n", "a string result")
        self.refused(json.dumps([1, 2]) + "\n", "not an object")

    def test_a_directory_or_a_fifo_as_journal(self):
        with tempfile.TemporaryDirectory() as t:
            fifo = os.path.join(t, "fifo")
            os.mkfifo(fifo)
            for path in (t, fifo):
                self.assertEqual(exit_code(T.read_journal, path), 2, path)

    def test_a_tampered_study_is_refused(self):
        task = {"cell": "paper-ftdo", "controller": "kanayama", "seed": 1, "g0": {"kx": 1.0}, "fixed": {}}
        honest = {"cell": "paper-ftdo", "controller": "kanayama", "seed": 1, "gains": {"kx": 2.0}, "best": 0.25}
        objective = T.SuiteObjective
        T.SuiteObjective = lambda c, fixed, **kw: (lambda g: (g["kx"] - 1.5) ** 2)  # a contrived, deterministic objective
        try:
            self.assertIsNone(exit_code(T.check_study_entry, task, honest, "j:1"))  # its gains score its best
            for bad in ({**honest, "best": 1e-9}, {**honest, "gains": {"kx": 999.0}}, {**honest, "seed": 2},
                        {**honest, "gains": {"ky": 2.0}}, {**honest, "gains": {"kx": math.nan}}):
                self.assertEqual(exit_code(T.check_study_entry, task, bad, "j:1"), 2, bad)
        finally:
            T.SuiteObjective = objective


class Curves(unittest.TestCase):
    def test_best_so_far_and_the_last_fifth(self):
        vals = [5, 4, 6, 4, 3, 7, 3, 3, 2.7, 3]
        self.assertEqual(S.best_so_far(vals), [[1, 5], [2, 4], [5, 3], [9, 2.7]])
        self.assertAlmostEqual(S.improvement_last(vals), (3 - 2.7) / 3)  # the best of the first 8 is 3
        self.assertEqual(S.improvement_last([1, 2, 3, 4, 5]), 0.0)

    def test_the_same_seed_gives_the_same_tuning(self):
        f, g0 = bowl({"a": 0.3, "b": 5.0}), {"a": 1.0, "b": 1.0}
        self.assertEqual(S.tune(f, g0, 5), S.tune(f, g0, 5))


ENTRIES = (("ahftsmc", "extended-ftdo"), ("hsmc", "extended-noftdo"), ("kanayama", "extended-noftdo"),
           ("abhsmc", "extended-noftdo"))  # four panels on a grid of three columns: two left empty


def fake_record():
    studies = []
    for c, cell in ENTRIES:
        for seed in (1, 2):
            v = 0.001 * (1 if c == "ahftsmc" else 2) * (1 + 0.1 * seed)
            studies.append({"cell": cell, "controller": c, "seed": seed, "keys": 2, "budget": S.budget(2),
                            "evaluations": 40, "default": 0.01, "best": v, "gains": {"k": 1.0},
                            "improvement_last_20pct": 0.001, "curve": [[1, 0.01], [10, 2 * v], [30, v]],
                            "boxes": [{"after_evaluations": 20, "edges": [["k", "hi"]]}, {"after_evaluations": 40, "edges": []}],
                            "widenings": 1, "edge_final": [], "failed_evaluations": 0})
    return {"procedure": {"suite": ["a.yaml", "b.yaml"], "plant": "analytic", "failed_run_score_m": 20.0,
                          "seeds": [1, 2], "benchmark": dict(ENTRIES)},
            "studies": studies,
            "committed": {"benchmark": {c: {"seed": 1, "objective": 0.0011 if c == "ahftsmc" else 0.0022}
                                        for c, _ in ENTRIES}},
            "check": {"samples": 100, "factor": 2.0, "target": 0.02, "converged": True,
                      "largest": {c: {"improvement": 0.011 if c == "hsmc" else 0.004,
                                      "cell": "extended-noftdo" if c == "hsmc" else "benchmark"} for c, _ in ENTRIES}},
            "cost": {"evaluations": 160}}


class Report(unittest.TestCase):
    def test_section_is_computed_from_the_record(self):
        rec = fake_record()
        text = "\n".join(RT.section(rec, "figures"))
        self.assertIn("![Best-so-far", text)
        self.assertIn("(figures/tuning-convergence.png)", text)
        self.assertIn("| ahftsmc | 0.0011 | 0.0012 | 0.0011 (seed 1) | 9.09 % |", text)
        self.assertIn("seed 1: ahftsmc, seed 2: ahftsmc; the same for every seed.", text)
        self.assertIn("| hsmc | 1.10 % | extended-noftdo |", text)
        self.assertIn("converged by this target", text)
        self.assertEqual(RT.section(rec, "figures"), RT.section(json.loads(json.dumps(rec)), "figures"))
        rec["studies"][3]["best"] = 0.0001  # hsmc seed 2 now the best entry of seed 2
        self.assertIn("it differs between seeds", "\n".join(RT.section(rec, "figures")))

    def test_the_figure_is_the_same_bytes_twice(self):
        with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
            RT.draw(fake_record(), a)
            RT.draw(fake_record(), b)
            for ext in ("png", "pdf"):
                with open(os.path.join(a, f"{RT.STEM}.{ext}"), "rb") as fa, open(os.path.join(b, f"{RT.STEM}.{ext}"), "rb") as fb:
                    self.assertEqual(fa.read(), fb.read(), ext)
        self.assertEqual(RT.PS.DEFECTS, [])


def resolved(path):
    out = subprocess.run([CLI, "validate", path, "--print"], capture_output=True, text=True, check=True).stdout
    return "\n".join(l for l in out.splitlines() if not l.startswith(("name:", "description:")))


class Suites(unittest.TestCase):
    def test_the_test_suite_is_held_out(self):
        tuning = sorted(glob.glob(os.path.join(ROOT, "configs", "suites", "tuning", "*.yaml")))
        test = sorted(glob.glob(os.path.join(ROOT, "configs", "suites", "test", "*.yaml")))
        self.assertGreaterEqual(len(test), 10)
        self.assertEqual(T.SUITE, tuning)
        seen = {resolved(f): f for f in tuning}
        for f in test:  # no test scenario is a tuning scenario under another name
            self.assertNotIn(resolved(f), seen, f)
        for f in tuning + test:  # each says what it tests, and sets no structure, observer or gains
            with open(f) as fh:
                text = fh.read()
            self.assertTrue(text.startswith("# "), f)
            for key in ("controllers:", "guidance:", "controller:"):
                self.assertNotIn("\n" + key, text, f)


if __name__ == "__main__":
    unittest.main()
