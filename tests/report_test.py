#!/usr/bin/python3
"""Tests of the report scripts' computed statements on contrived data (no wmr binary).
    /usr/bin/python3 tests/report_test.py      exit 1 on any failure; last line "N passed, M failed"
"""
import copy
import json
import os
import random
import re
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "tools"))
import report_lib as L  # noqa: E402
import report as R  # noqa: E402
import report_ahftsmc as RA  # noqa: E402
import sweep_plots as SP  # noqa: E402


def axes(x, y, th, ise=None, settle=0.0):
    return {a: {"rmse": v, "ise": (ise if ise is not None else v * v * 20), "iae": v, "max_abs": v,
                "settling_time": settle} for a, v in zip(L.AXES, (x, y, th))}


def metrics(x, y, th, win=None, complete=True, chattering=1.0, sat=0.0, failure=None):
    m = {"axes": axes(x, y, th), "complete": complete, "failure": failure, "chattering": chattering,
         "saturation_fraction": sat}
    m["window"] = None if win is None else {"axes": axes(*win), "start": 5.0}
    return m


SCN_TEXT = """# Fully resolved scenario written by wmr; `wmr run` accepts it back.
name: "paper-line"
description: "a # inside quotes"
uncertainty:
  mass_scale: 1.3  # plant mass / nominal
disturbances:
  - axis: x
    start: 5.0  # s
    end: .inf  # s
    type: constant
    value: 1.2
  - axis: y
    start: 5.0
    end: 10.0
    type: sines
    terms:
      - amplitude: 0.5
        function: sin
      - amplitude: -1.2
        function: cos
reference:
  vx: 0.25
  vy: 0.25
guidance:
  lateral_gain: {lg}  # 1/m
controllers:
  ahftsmc:
    second_layer:
      eta1: {eta}
      eta2: 1.0
      heading_aligned: {ha}
    switching:
      type: {sw}
      boundary: 0.05  # width
    use_observer: {obs}
    adaptation:
      enabled: true
      rate: 1.69
  hfsmac:
    second_layer:
      eta1: 1.0
      eta2: 1.0
      heading_aligned: {ha}
    phi_s1: 0.1  # fuzzy
    phi_s2: 0.2
    use_observer: {obs}
"""


def scn(sw="tanh", obs="true", ha="false", lg="0.0", eta="1.0"):
    return L.parse_yaml(SCN_TEXT.format(sw=sw, obs=obs, ha=ha, lg=lg, eta=eta))


class Yaml(unittest.TestCase):
    def test_parse(self):
        s = scn()
        self.assertEqual(s["description"], "a # inside quotes")
        self.assertEqual(s["disturbances"][0]["end"], float("inf"))
        self.assertEqual(s["disturbances"][1]["terms"][1]["amplitude"], -1.2)
        self.assertIs(s["controllers"]["ahftsmc"]["use_observer"], True)
        self.assertEqual(L.get(s, "disturbances.1.terms.0.function"), "sin")

    def test_switching_disclosed(self):
        self.assertEqual(L.switching(scn(), "ahftsmc"), "tanh(s/0.05)")
        self.assertEqual(L.switching(scn(sw="sign"), "ahftsmc"), "sign")
        self.assertEqual(L.switching(scn(), "hfsmac"), "fuzzy (phi_s1 0.1, phi_s2 0.2)")
        note = L.switching_note([("ahftsmc", scn()), ("ahftsmc", scn(sw="sign"))])
        self.assertIn("sign or tanh(s/0.05)", note)


class Statements(unittest.TestCase):
    def test_ranking_follows_the_numbers(self):
        a = {("paper-line", "analytic"): {"ahftsmc": metrics(.01, .01, .01, (.01, .01, .01)),
                                          "hsmc": metrics(.02, .02, .02, (.02, .02, .02))}}
        b = {("paper-line", "analytic"): {"ahftsmc": metrics(.02, .02, .02, (.02, .02, .02)),
                                          "hsmc": metrics(.01, .01, .01, (.01, .01, .01))}}
        la, va = L.comparison_statements(a)
        lb, vb = L.comparison_statements(b)
        self.assertIn("ranked by whole-run RMSE x + y + theta: ahftsmc", la[0])
        self.assertIn("ranked by whole-run RMSE x + y + theta: hsmc", lb[0])
        self.assertIn("ahftsmc 12", la[0])
        self.assertIn("is reproduced", va)
        self.assertIn("not reproduced", vb)
        self.assertIn("first on every index in 0 of 1", vb)

    def test_cuts_by_factor(self):
        self.assertEqual(L.change_phrase(0.1, "it"), "cuts it by 10x")
        self.assertEqual(L.change_phrase(0.5, "it"), "cuts it by 2x")
        self.assertIn("no change", L.change_phrase(1.02, "it"))
        self.assertEqual(L.change_phrase(3.0, "it"), "raises it by 3x")

    def test_ftdo_window_factor_in_report(self):
        abl = {}
        for sc in ("line", "sine"):
            for st in ("paper", "guidance"):
                for obs in (True, False):
                    for ad in (True, False):
                        w = 0.001 if obs else 0.01
                        abl[(sc, st, obs, ad)] = {"m": metrics(.02, .02, .02, (w, w, w)), "scn": scn()}
        s = RA.ftdo_discussion(abl, 0.001, 1.3, 1.3, 9.0)
        self.assertIn("sine/guidance: x cuts it by 10x", s)
        self.assertIn("within 5 % of the mass ratio", s)
        s2 = RA.ftdo_discussion(abl, 0.001, 1.0, 1.3, 9.0)
        self.assertIn("23 % below the mass ratio", s2)

    def test_paper_factor(self):
        self.assertEqual(L.paper_factor(0.0197, 0.151), "7.7x smaller than the paper's")
        self.assertEqual(L.paper_factor(0.07, 0.059), "within a factor 1.2 of the paper's")

    def test_adaptation_at_most(self):
        abl, rates = {}, {}
        for sc in ("line", "sine"):
            for st in ("paper", "guidance"):
                for obs in (True, False):
                    for ad in (True, False):
                        v = 0.02 * (1.08 if ad and obs else 1.0)
                        abl[(sc, st, obs, ad)] = {"m": metrics(v, v, v, (v, v, v)), "scn": scn()}
        rates[(5, "model")] = {"m": metrics(.01, .01, .01, (.001, .001, .001))}
        s = RA.adaptation_discussion(abl, rates, 1.69)
        self.assertIn("at most 8 % (beyond the 5 % threshold)", s)
        self.assertIn("omega = 5 (model Jacobian)", s)

    def test_transient(self):
        m = metrics(.1, .1, .1, (.01, .01, .01))
        self.assertIn("dominated by the start-up transient", L.transient_statement(L.transient_share([m])))
        m2 = metrics(.1, .1, .1, (.1, .1, .1))
        self.assertIn("not dominated", L.transient_statement(L.transient_share([m2])))

    def test_eta_read_not_typed(self):
        t = RA.structure_text(scn(eta="0.5"), scn(ha="true", lg="3.0"))
        self.assertIn("eta1 = 0.5", t)
        self.assertIn("lateral_gain = 3 /m", t)


def sweep_lines(sums_by_ctrl, plant="analytic", fail=None):
    """sums_by_ctrl: {controller: [per-axis triples per draw]}; fail: {controller: {draw: text}}."""
    out = []
    for c, draws in sums_by_ctrl.items():
        for i, (x, y, th) in enumerate(draws):
            f = (fail or {}).get(c, {}).get(i)
            out.append({"controller": c, "plant": plant, "draw": i, "complete": f is None, "failure": f,
                        "axes": {a: {"rmse": v, "settling_time": 0.3} for a, v in zip(L.AXES, (x, y, th))}})
    return out


class Sweep(unittest.TestCase):
    def test_p95_of_sum_not_sum_of_p95(self):
        # the axes peak on different draws: sum of per-axis p95 = 3, p95 of the sum = 12
        draws = [(1, 1, 1)] * 17 + [(10, 1, 1), (1, 10, 1), (1, 1, 10)]
        s = L.sweep_summary(sweep_lines({"ahftsmc": draws}))[("ahftsmc", "analytic")]
        self.assertEqual(s["sum_p95"], 12)
        self.assertEqual(sum(s["axes"][a][1] for a in L.AXES), 3)
        text = "\n".join(L.sweep_rank_statements({("ahftsmc", "analytic"): s}))
        self.assertIn("by its p95: ahftsmc (12)", text)

    def test_failures_counted_by_class(self):
        draws = [(1, 1, 1)] * 10
        fail = {"hfsmac": {2: "position error 20.1 m exceeds limits.max_position_error 20",
                           3: "MuJoCo warning at t = 3 s: bad qacc (NaN/Inf/huge)", 4: "interrupted by signal 2",
                           5: "x is not finite"}}
        lines = sweep_lines({"ahftsmc": draws, "hfsmac": draws}, fail=fail)
        s = L.sweep_summary(lines)[("hfsmac", "analytic")]
        self.assertEqual(s["failed"], 4)
        self.assertEqual(s["classes"], {"divergence": 2, "engine": 1, "other": 1})
        self.assertEqual(s["sum_p95_all"], float("inf"))
        p = L.paired_differences(lines)[("hfsmac", "analytic")]
        self.assertEqual((p["pairs"], p["excl_c"], p["excl_ref"]), (6, 4, 0))
        keys, data, fails = SP.box_data(lines)
        self.assertEqual(fails[("hfsmac", "analytic")], (4, 10))
        self.assertIn("failed 40 %", SP.label(("hfsmac", "analytic"), fails))
        man = {"sweep": "t", "base": "b.yaml", "draws": 10, "seed": 1, "controllers": ["ahftsmc", "hfsmac"],
               "plants": ["analytic"], "sets": [], "vary": [{"keys": ["initial.x"], "uniform": [0, 1], "mode": "offset"}]}
        text = "\n".join(R.sweep_section(man, scn(), lines, None))
        self.assertIn("| hfsmac | analytic | fuzzy (phi_s1 0.1, phi_s2 0.2) | 10 | 4: 2 / 1 / 1 |", text)
        self.assertIn("| 6 | 4 / 0 / 0 |", text)

    def test_paired_effect_and_none(self):
        rnd = random.Random(1)
        base = [(0.1 + 0.05 * rnd.random(), 0.1, 0.1) for _ in range(40)]
        better = [(x - 0.02 - 0.005 * rnd.random(), y, t) for x, y, t in base]
        # no effect: differences +-0.01 alternating
        same = [(x + (0.01 if i % 2 else -0.01), y, t) for i, (x, y, t) in enumerate(base)]
        p = L.paired_differences(sweep_lines({"ahftsmc": base, "hsmc": better, "abhsmc": same}))
        eff, none = p[("hsmc", "analytic")], p[("abhsmc", "analytic")]
        self.assertLess(eff["p"], 0.05)
        self.assertLess(eff["ci"][1], 0)
        self.assertIn("lower than ahftsmc", L.paired_verdict("hsmc", "ahftsmc", eff))
        self.assertGreater(none["p"], 0.05)
        self.assertIn("no difference", L.paired_verdict("abhsmc", "ahftsmc", none))
        # deterministic
        self.assertEqual(L.paired_differences(sweep_lines({"ahftsmc": base, "hsmc": better}))[("hsmc", "analytic")]["ci"],
                         eff["ci"])


def write_run(root, sc, plant, c, m, text):
    d = os.path.join(root, sc, plant, c)
    os.makedirs(d)
    with open(os.path.join(d, "metrics.json"), "w") as f:
        json.dump(m, f)
    with open(os.path.join(d, "scenario.yaml"), "w") as f:
        f.write(text)


def factorial_dir(root, obs_gain=0.1, break_cell=None):
    for base in ("paper-line", "paper-sine"):
        for st in ("paper", "extended"):
            for ftdo in (True, False):
                name = f"{base}-{st}-{'ftdo' if ftdo else 'noftdo'}"
                for p in ("analytic", "mujoco"):
                    for c in ("ahftsmc", "hfsmac"):
                        v = 0.02 * (obs_gain if ftdo and c == "ahftsmc" else 1.0) * (0.5 if st == "extended" else 1.0)
                        v *= 1.0 if c == "ahftsmc" else 0.9
                        obs = "true" if ftdo else "false"
                        if break_cell == (name, p, c):
                            obs = "false" if ftdo else "true"
                        text = SCN_TEXT.format(sw="tanh", obs=obs, ha="true" if st == "extended" else "false",
                                               lg="2.0" if st == "extended" else "0.0", eta="1.0")
                        write_run(root, name, p, c, metrics(v, v, v, (v, v, v)), text)


class Factorial(unittest.TestCase):
    def test_effects_and_winner(self):
        with tempfile.TemporaryDirectory() as t:
            factorial_dir(t, obs_gain=0.1)
            cells = L.factorial_cells(L.load_compare(t))
            text = "\n".join(R.factorial_section(cells))
        self.assertIn("ahftsmc, FTDO on / off, whole-run RMSE sum: median ratio 0.1 (range 0.1-0.1 over 8 cells; lower in 8", text)
        self.assertIn("hfsmac, FTDO on / off, whole-run RMSE sum: median ratio 1 ", text)
        self.assertIn("extended / paper structure, whole-run RMSE sum: median ratio 0.5", text)
        self.assertIn("paper-line, analytic, paper, FTDO on: first ahftsmc", text)
        self.assertIn("paper-line, analytic, paper, FTDO off: first hfsmac", text)
        self.assertIn("| ahftsmc | extended | on | tanh(s/0.05) |", text)

    def test_mismatch_fails_loudly(self):
        with tempfile.TemporaryDirectory() as t:
            factorial_dir(t, break_cell=("paper-sine-paper-ftdo", "mujoco", "hfsmac"))
            with self.assertRaises(ValueError) as e:
                L.factorial_cells(L.load_compare(t))
        self.assertIn("paper-sine-paper-ftdo/mujoco/hfsmac: controllers.hfsmac.use_observer is False", str(e.exception))

    def test_sign_ablation(self):
        with tempfile.TemporaryDirectory() as t:
            for tag, sw, ch in (("base", "tanh", 1.0), ("sign", "sign", 4.0)):
                for sc in ("paper-line", "paper-sine"):
                    write_run(os.path.join(t, tag), sc, "analytic", "ahftsmc", metrics(.02, .02, .02, chattering=ch, sat=0.1),
                              SCN_TEXT.format(sw=sw, obs="true", ha="false", lg="0.0", eta="1.0"))
            rows = L.sign_rows(L.load_compare(os.path.join(t, "base")), L.load_compare(os.path.join(t, "sign")))
            text = "\n".join(R.sign_section(rows))
            self.assertIn("| ahftsmc | paper-line | analytic | tanh(s/0.05) / sign |", text)
            self.assertIn("chattering median ratio 4 ", text)
            with self.assertRaises(ValueError):
                L.sign_rows(L.load_compare(os.path.join(t, "base")), L.load_compare(os.path.join(t, "base")))



if __name__ == "__main__":
    suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
    res = unittest.TextTestRunner(verbosity=2).run(suite)
    failed = len(res.failures) + len(res.errors)
    print(f"{res.testsRun - failed} passed, {failed} failed")
    sys.exit(1 if failed or not res.wasSuccessful() else 0)
