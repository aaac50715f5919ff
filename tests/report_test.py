#!/usr/bin/python3
"""Tests of the report scripts' computed statements on contrived data (no wmr binary: the
controller list comes from a file through tools/wmr_list.py's test hook, WMR_LIST_JSON).
    /usr/bin/python3 tests/report_test.py      exit 1 on any failure; last line "N passed, M failed"
"""
import atexit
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
import report_noise as RN  # noqa: E402
import sweep_plots as SP  # noqa: E402
import tune as T  # noqa: E402
import wmr_list  # noqa: E402


def key(k, default, typ="number", **extra):
    return {"key": k, "type": typ, "default": default, "unit": "", "note": "", "range": "", **extra}


def controller(name, colour, tuned, defaults, use_observer, second_layer=True):
    """A `wmr list --json` controller entry: the tuned keys with their defaults, a key that is not
    tuned, and the structure keys."""
    keys = [key(k, v) for k, v in defaults.items()] + [key("phi_untuned", 0.02)]
    if second_layer:
        keys.append(key("second_layer.heading_aligned", False, "bool"))
    if use_observer is not None:
        keys.append(key("use_observer", use_observer, "bool"))
    keys.append(key("switching.type", "tanh", "enum", choices=["sign", "tanh"]))
    return {"name": name, "label": name.upper(), "color": colour, "summary": "", "tuned": tuned, "keys": keys}


# Four of the controllers as `wmr list --json` gives them (only the fields the tools read). Defaults
# written as JSON integers where C++ may print them so: a "number" must still come out a float.
TODAY = [
    controller("ahftsmc", "#d62728", ["c1", "c4", "kx", "ky", "second_layer.k1_s1", "second_layer.k2_s1", "c7", "c9",
                                      "k1_s2", "k_theta", "adaptation.rate"],
               {"c1": 2, "c4": 2.0, "kx": 0.5, "ky": 0.5, "second_layer.k1_s1": 2.0, "second_layer.k2_s1": 0.5, "c7": 4,
                "c9": 1.2, "k1_s2": 4.0, "k_theta": 0.5, "adaptation.rate": 0.5}, True),
    controller("hfsmac", "#1f77b4", ["lp_x", "li_x", "lp_y", "li_y", "second_layer.k1_s1", "second_layer.k2_s1", "lp_t",
                                     "li_t", "k1_s2", "k2_s2", "gamma", "leak"],
               {"lp_x": 2.0, "li_x": 1.0, "lp_y": 2.0, "li_y": 1.0, "second_layer.k1_s1": 2.0, "second_layer.k2_s1": 0.5,
                "lp_t": 4.0, "li_t": 4.0, "k1_s2": 4.0, "k2_s2": 0.5, "gamma": 2.0, "leak": 0.01}, False),
    controller("abhsmc", "#2ca02c", ["c1", "c4", "second_layer.k1_s1", "second_layer.k2_s1", "cb1", "cb2", "ks", "gamma",
                                     "gamma_b"],
               {"c1": 2.0, "c4": 2.0, "second_layer.k1_s1": 2.0, "second_layer.k2_s1": 0.5, "cb1": 3.0, "cb2": 3.0,
                "ks": 0.5, "gamma": 5.0, "gamma_b": 0.5}, False),
    controller("hsmc", "#9467bd", ["c1", "c4", "second_layer.k1_s1", "second_layer.k2_s1", "c7", "k1_s2", "k_theta"],
               {"c1": 2.0, "c4": 2.0, "second_layer.k1_s1": 2.0, "second_layer.k2_s1": 0.5, "c7": 4.0, "k1_s2": 4.0,
                "k_theta": 0.5}, False),
]
# The coming fifth controller: no second layer.
KANAYAMA = controller("kanayama", "#ff7f0e", ["kx"], {"kx": 1.0}, False, second_layer=False)
LIST = {"controllers": TODAY, "plants": [], "references": [], "scenario": []}

# The test hook of tools/wmr_list.py: every script's list comes from this file, no binary needed.
_LIST_FILE = tempfile.NamedTemporaryFile("w", suffix=".json", delete=False)
json.dump(LIST, _LIST_FILE)
_LIST_FILE.close()
atexit.register(os.remove, _LIST_FILE.name)
os.environ[wmr_list.ENV] = _LIST_FILE.name
L.set_controllers(wmr_list.controllers(wmr_list.load()))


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
        self.assertEqual(SP.failure_text(keys, fails), "failed (x, not in the boxes): hfsmac 4 of 10")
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



class ControllerList(unittest.TestCase):
    """tools/wmr_list.py and what the scripts derive from it."""

    def setUp(self):
        self.saved = L.CONTROLLERS

    def tearDown(self):
        L.set_controllers(self.saved)

    def test_hook_and_cache(self):
        lst = wmr_list.load("/nonexistent/wmr")  # the hook: no binary is run
        self.assertEqual(wmr_list.names(lst), ["ahftsmc", "hfsmac", "abhsmc", "hsmc"])
        self.assertEqual(wmr_list.colours(lst)["hsmc"], "#9467bd")
        self.assertIs(wmr_list.load("/other/wmr"), lst)
        self.assertIsInstance(wmr_list.default(wmr_list.entry(lst, "ahftsmc"), "c1"), float)

    def test_runs_wmr_list_json(self):
        with tempfile.TemporaryDirectory() as t:
            fake = os.path.join(t, "wmr")
            with open(fake, "w") as f:
                f.write("#!/bin/sh\n[ \"$1 $2\" = \"list --json\" ] || exit 3\n"
                        f"echo '{json.dumps({'controllers': [KANAYAMA]})}'\n")
            os.chmod(fake, 0o755)
            failing = os.path.join(t, "old-wmr")
            with open(failing, "w") as f:
                f.write("#!/bin/sh\necho 'unknown subcommand list' >&2\nexit 2\n")
            os.chmod(failing, 0o755)
            env = os.environ.pop(wmr_list.ENV)
            try:
                self.assertEqual(wmr_list.names(wmr_list.load(fake)), ["kanayama"])
                with self.assertRaises(SystemExit) as e:
                    wmr_list.load(failing)
                self.assertIn("unknown subcommand list", str(e.exception))
            finally:
                os.environ[wmr_list.ENV] = env

    def test_tune_derives_todays_tables(self):
        """What tools/tune.py had typed in before `wmr list`: the same, centred on the defaults."""
        space = {"hsmc": {"c1": 2.0, "c4": 2.0, "second_layer.k1_s1": 2.0, "second_layer.k2_s1": 0.5,
                          "c7": 4.0, "k1_s2": 4.0, "k_theta": 0.5},
                 "ahftsmc": {"c1": 2.0, "c4": 2.0, "kx": 0.5, "ky": 0.5, "second_layer.k1_s1": 2.0,
                             "second_layer.k2_s1": 0.5, "c7": 4.0, "c9": 1.2, "k1_s2": 4.0, "k_theta": 0.5,
                             "adaptation.rate": 0.5},
                 "hfsmac": {"lp_x": 2.0, "li_x": 1.0, "lp_y": 2.0, "li_y": 1.0, "second_layer.k1_s1": 2.0,
                            "second_layer.k2_s1": 0.5, "lp_t": 4.0, "li_t": 4.0, "k1_s2": 4.0, "k2_s2": 0.5,
                            "gamma": 2.0, "leak": 0.01},
                 "abhsmc": {"c1": 2.0, "c4": 2.0, "second_layer.k1_s1": 2.0, "second_layer.k2_s1": 0.5,
                            "cb1": 3.0, "cb2": 3.0, "ks": 0.5, "gamma": 5.0, "gamma_b": 0.5}}
        published = {"ahftsmc": ("paper", "ftdo"), "hsmc": ("paper", "noftdo"),
                     "hfsmac": ("paper", "noftdo"), "abhsmc": ("paper", "noftdo")}
        plan = T.plan(wmr_list.load())
        self.assertEqual(plan["space"], space)
        for c, gains in space.items():  # the key order is the order of the random draws
            self.assertEqual(list(plan["space"][c]), list(gains))
            self.assertTrue(all(type(v) is float for v in plan["space"][c].values()))
        self.assertEqual(plan["published"], published)
        for st, ob in T.CELLS:
            for c in space:
                want = {f"controllers.{c}.use_observer": ob == "ftdo",
                        f"controllers.{c}.second_layer.heading_aligned": st == "extended",
                        "guidance.lateral_gain": 2.0 if st == "extended" else 0.0}
                self.assertEqual(list(plan["cell_sets"][f"{st}/{ob}"][c].items()), list(want.items()))

    def test_tune_sets_only_keys_a_controller_has(self):
        self.assertEqual(T.cell_sets(KANAYAMA, "extended", "ftdo"),
                         {"controllers.kanayama.use_observer": True, "guidance.lateral_gain": 2.0})
        no_observer = dict(KANAYAMA, keys=[k for k in KANAYAMA["keys"] if k["key"] != "use_observer"])
        self.assertEqual(T.cell_sets(no_observer, "extended", "noftdo"), {"guidance.lateral_gain": 2.0})
        lst = {"controllers": [KANAYAMA]}
        self.assertEqual(T.published(lst), {"kanayama": ("paper", "noftdo")})
        block = T.controllers_block({("extended", "ftdo"): {"kanayama": {"gains": {"kx": 1.5}}}},
                                    {"kanayama": ("extended", "ftdo")}, lst)
        self.assertEqual(block, ["controllers:", "  kanayama: {kx: 1.5, use_observer: true}"])
        block = T.controllers_block({("paper", "noftdo"): {"hsmc": {"gains": {"c1": 3.0, "second_layer.k1_s1": 1.0}}}},
                                    {"hsmc": ("paper", "noftdo")}, wmr_list.load())
        self.assertEqual(block[1], "  hsmc: {c1: 3.0, second_layer: {k1_s1: 1.0, heading_aligned: false}, use_observer: false}")

    def test_order_follows_the_list_and_absent_controllers_are_skipped(self):
        L.set_controllers([KANAYAMA] + list(reversed(TODAY)))
        cells = {("paper-line", "analytic"): {"ahftsmc": metrics(.01, .01, .01), "hsmc": metrics(.01, .01, .01)}}
        lines, _ = L.comparison_statements(cells)
        self.assertIn("hsmc (0.0300), ahftsmc (0.0300)", lines[0])
        with tempfile.TemporaryDirectory() as t:
            factorial_dir(t)
            cells = L.factorial_cells(L.load_compare(t))
            text = "\n".join(R.factorial_section(cells))
        self.assertNotIn("kanayama", text)
        self.assertLess(text.index("| hfsmac | paper |"), text.index("| ahftsmc | paper |"))

    def test_factorial_check_skips_keys_a_controller_lacks(self):
        L.set_controllers(TODAY + [KANAYAMA])
        s = L.parse_yaml("guidance:\n  lateral_gain: 2.0\ncontrollers:\n  kanayama:\n    kx: 1.0\n"
                         "    use_observer: true\n")
        self.assertEqual(L.check_factorial_config(s, "kanayama", "extended", True), [])
        self.assertEqual(L.check_factorial_config(s, "kanayama", "extended", False),
                         ["controllers.kanayama.use_observer is True, the name says False"])
        self.assertIn("controllers.hsmc.second_layer.heading_aligned is None, the name says True",
                      L.check_factorial_config(s, "hsmc", "extended", True))

    def test_plots_any_number_of_controllers(self):
        import plots as P
        L.set_controllers(TODAY + [KANAYAMA])
        lst = {"controllers": [KANAYAMA] + TODAY}
        cols = ["t", "x", "y", "theta", "xd", "yd", "thetad", "ex", "ey", "etheta", "tau_r", "tau_l", "dx", "dy",
                "dtheta", "dx_eff", "dy_eff", "dhat_x", "dhat_y", "dhat_theta"]
        with tempfile.TemporaryDirectory() as t:
            for plant in ("analytic", "mujoco"):
                for c, obs in (("hsmc", "false"), ("abhsmc", "true")):
                    d = os.path.join(t, "sc", plant, c)
                    os.makedirs(d)
                    with open(os.path.join(d, "timeseries.csv"), "w") as f:
                        f.write(",".join(cols) + "\n" + "\n".join(",".join(str(0.1 * i) for _ in cols) for i in range(3)))
                    with open(os.path.join(d, "metrics.json"), "w") as f:
                        json.dump(metrics(.01, .02, .03), f)
                    with open(os.path.join(d, "scenario.yaml"), "w") as f:
                        f.write(f"controllers:\n  {c}:\n    use_observer: {obs}\n")
            out = os.path.join(t, "figures")
            os.makedirs(out)
            written = P.scenario_figures(os.path.join(t, "sc"), "sc", out, lst)
            self.assertEqual(len(written), 7)
            runs, _, scns = P.load_scenario(os.path.join(t, "sc"))
            fx = {"runs": runs, "scns": scns, "main_plant": "analytic", "controllers": P.order({"hsmc", "abhsmc"},
                                                                                              wmr_list.names(lst))}
        self.assertEqual(fx["controllers"], ["abhsmc", "hsmc"])
        self.assertEqual(P.observer_controller(fx), "abhsmc")  # the one that compensates the estimate


class NoiseDelay(unittest.TestCase):
    MAN = {"sweep": "nd", "base": "b.yaml", "draws": 0, "seed": 1, "plants": ["analytic"], "sets": [],
           "vary": [{"keys": ["sensors.position_std", "sensors.heading_std"], "choice": ["0", "0.01"]},
                    {"keys": ["actuation.delay"], "choice": ["0", "0.02"]},
                    {"keys": ["controllers.ahftsmc.switching.type"], "choice": ["tanh", "sign"]}]}

    @staticmethod
    def line(c, noise, delay, sw, rmse, chat, complete=True):
        sets = [f"sensors.position_std={noise}", f"sensors.heading_std={noise}", f"actuation.delay={delay}",
                f"controllers.ahftsmc.switching.type={sw}"]
        return {"controller": c, "plant": "analytic", "draw": 0, "sets": sets, "complete": complete,
                "axes": axes(rmse, 0, 0), "chattering": chat}

    def test_main_effect_weighs_each_level_of_the_other_factor_equally(self):
        # delay 0.02 doubles the RMSE; the draws favour it at noise 0 (3 of 4), not at noise 0.01 (1 of 4):
        # a plain mean would make noise look helpful, the balanced one shows no noise effect
        lines = ([self.line("ahftsmc", 0, 0, "tanh", 1.0, 10)] + [self.line("ahftsmc", 0, 0.02, "tanh", 2.0, 10)] * 3
                 + [self.line("ahftsmc", 0.01, 0, "tanh", 1.0, 100)] * 3 + [self.line("ahftsmc", 0.01, 0.02, "tanh", 2.0, 100)])
        cur = RN.curves(lines, self.MAN, scn())
        noise = dict(cur[("ahftsmc", "tanh", "noise")])
        self.assertAlmostEqual(noise[0.0]["rmse"], 1.5)
        self.assertAlmostEqual(noise[0.01]["rmse"], 1.5)
        self.assertAlmostEqual(noise[0.01]["chattering"], 100)
        delay = dict(cur[("ahftsmc", "tanh", "delay")])
        self.assertAlmostEqual(delay[0.02]["rmse"] / delay[0.0]["rmse"], 2.0)
        text = "\n".join(RN.growth_statements(cur, "noise", "noise std"))
        self.assertIn("RMSE sum by +0.0 %", text)
        self.assertIn("raises the chattering by 10x (CIs apart)", text)

    def test_sign_beside_tanh_and_failures_apart(self):
        lines = [self.line("ahftsmc", n, d, sw, 1.0, 50 if sw == "sign" else 5) for n in (0, 0.01) for d in (0, 0.02)
                 for sw in ("tanh", "sign")]
        lines.append(self.line("ahftsmc", 0, 0, "sign", 1e9, 1e9, complete=False))
        cur = RN.curves(lines, self.MAN, scn())
        self.assertEqual(dict(cur[("ahftsmc", "sign", "noise")])[0.0]["failed"], 1)
        self.assertEqual(dict(cur[("ahftsmc", "sign", "noise")])[0.0]["rmse"], 1.0)  # the failed run is not averaged
        self.assertIn("chattering x 10 at 0, 10 at 0.01", "\n".join(RN.sign_statements(cur)))
        # hfsmac has no switching.type: its switching is the base's, whatever the draw sets
        self.assertTrue(RN.switching_of(self.line("hfsmac", 0, 0, "sign", 1, 1), scn()).startswith("fuzzy"))

    def test_a_sweep_without_both_factors_is_refused(self):
        man = dict(self.MAN, vary=self.MAN["vary"][:1])
        with self.assertRaises(ValueError):
            RN.factors(man)


if __name__ == "__main__":
    suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
    res = unittest.TextTestRunner(verbosity=2).run(suite)
    failed = len(res.failures) + len(res.errors)
    print(f"{res.testsRun - failed} passed, {failed} failed")
    sys.exit(1 if failed or not res.wasSuccessful() else 0)
