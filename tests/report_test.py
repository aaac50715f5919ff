#!/usr/bin/python3
"""Tests of the report scripts' computed statements on contrived data (no wmr binary: the
controller list comes from a file through tools/wmr_list.py's test hook, WMR_LIST_JSON).
    /usr/bin/python3 tests/report_test.py      exit 1 on any failure; last line "N passed, M failed"
"""
import atexit
import json
import math
import os
import random
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "tools"))
import report_lib as L  # noqa: E402
import report as R  # noqa: E402
import report_ahftsmc as RA  # noqa: E402
import report_noise as RN  # noqa: E402
import report_stats as St  # noqa: E402
import report_suite as RS  # noqa: E402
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


def index(name, label, phrase, unit, path, report=True, report_table=False, unset="n/a", described=False,
          column=None):
    """A `wmr list --json` index entry (src/core/indices.h): the fields the tools read."""
    return {"name": name, "label": label, "phrase": phrase, "unit": unit, "path": path, "described": described,
            "table_column": column, "report": report, "report_table": report_table, "unset": unset}


# The indices the report reads, as `wmr list --json` gives them (test_contrived_indices_match_wmr
# checks them against the binary when it is built).
INDEX_LIST = [
    index("position_rmse_settled", "position RMSE from 5 s", "primary index", "m", ["primary"], report_table=True,
          described=True, column="primary"),
    index("position_rmse", "position RMSE", "whole-run position RMSE", "m", ["position", "rmse"], report_table=True,
          column="rmse_position"),
] + [index(f"{a}_{k}", f"{k.upper()} {a}", f"whole-run {k.upper()} {a}", u if k == "rmse" else f"{u}^2 s",
             ["axes", a, k], report=False, column=f"{k}_{a}")
       for k in ("rmse", "ise") for a, u in (("x", "m"), ("y", "m"), ("theta", "rad"))] + [
    index("heading_rmse", "heading RMSE", "whole-run heading RMSE", "rad", ["heading", "rmse"], report_table=True),
    index("position_settling_time", "position settling", "position settling time", "s", ["position", "settling_time"],
          unset="never"),
    index("control_effort", "control effort", "control effort", "N^2 m^2 s", ["control_effort"]),
    index("chattering", "chattering", "chattering", "N m/s", ["chattering"]),
    index("saturation_fraction", "saturation fraction", "saturation fraction", "", ["saturation_fraction"]),
]
LIST = {"controllers": TODAY, "plants": [], "references": [], "scenario": [], "indices": INDEX_LIST}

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


def metrics(x, y, th, win=None, complete=True, chattering=1.0, sat=0.0, failure=None, primary=None, effort=1.0):
    """A metrics.json; the primary index defaults to the Euclidean position RMSE of the window
    (or of the whole run)."""
    m = {"axes": axes(x, y, th), "complete": complete, "failure": failure, "chattering": chattering,
         "saturation_fraction": sat, "control_effort": effort, "simulated_time": 20.0}
    m["window"] = None if win is None else {"axes": axes(*win), "start": 5.0}
    src = win or (x, y, th)
    m["primary"] = {"name": "position RMS after settling", "unit": "m", "from": 5.0,
                    "value": primary if primary is not None else (src[0] ** 2 + src[1] ** 2) ** 0.5}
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


class IndexList(unittest.TestCase):
    """The report's indices come from `wmr list --json`: one entry there is one more column of
    the per-scenario tables and one more row of the secondary rankings."""

    NEW = index("lateral_max_settled", "lateral peak from 5 s", "lateral error peak after settling", "m",
                ["lateral_max_settled"], report_table=True)

    def setUp(self):
        self.saved = L.INDEX_ENTRIES

    def tearDown(self):
        L.set_indices(self.saved)

    def test_indices_and_values_follow_the_list(self):
        self.assertEqual([k for k, _, _ in L.INDICES], ["primary", "position_rmse", "heading_rmse",
                                                        "position_settling_time", "control_effort", "chattering",
                                                        "saturation_fraction"])
        self.assertEqual(L.SECONDARY[0], ("position_rmse", "whole-run position RMSE", "m"))
        m = metrics(0.3, 0.4, 0.1, primary=0.2)
        self.assertEqual(L.index(m, "primary"), 0.2)
        self.assertAlmostEqual(L.index(m, "position_rmse"), 0.5)  # no position block: from the axes
        self.assertEqual(L.index(m, "heading_rmse"), 0.1)
        m["axes"]["y"]["settling_time"] = None
        self.assertEqual(L.index(m, "position_settling_time"), 20.0)  # y never settled: at the run's end
        self.assertEqual(L.index({k: v for k, v in m.items() if k != "simulated_time"}, "position_settling_time"),
                         None)  # a sweep line: no end to count from
        m["position"] = {"rmse": 0.7, "settling_time": None}
        self.assertEqual(L.index(m, "position_rmse"), 0.7)
        self.assertEqual(L.index(m, "position_settling_time"), 20.0)  # never settled: at the run's end
        self.assertEqual(L.heading_of("control_effort"), "control effort [N^2 m^2 s]")
        self.assertEqual(L.heading_of("saturation_fraction"), "saturation fraction")
        self.assertEqual(SP.panels(), [("primary", "primary index [m]"), ("position_rmse", "position RMSE [m]"),
                                       ("heading_rmse", "heading RMSE [rad]")])
        with self.assertRaises(KeyError):
            L.index(m, "no_such_index")

    def test_a_new_index_reaches_the_scenario_table_and_the_rankings(self):
        L.set_indices(INDEX_LIST + [self.NEW])
        self.assertIn(("lateral_max_settled", "lateral error peak after settling", "m"), L.SECONDARY)
        runs = {}
        for c, v in (("ahftsmc", 0.01), ("hsmc", 0.03)):
            m = metrics(0.1, 0.1, 0.1)
            m["lateral_max_settled"] = v
            runs[("paper-line", "analytic", c)] = {"metrics": m, "scn": scn()}
        rows = [{"plant": "analytic", "controller": c, "status": "ok"} for c in ("ahftsmc", "hsmc")]
        out = R.scenario_table("paper-line", rows, runs)
        self.assertIn("| heading RMSE [rad] | lateral peak from 5 s [m] | settling x / y / theta [s] |", out[0])
        self.assertEqual(out[1], "|---|---|---|" + "---|" * 9)
        row = next(r for r in out if r.startswith("| analytic | hsmc |"))
        self.assertIn("| 0.03 |", row)
        self.assertEqual(row.count("|"), out[0].count("|"))
        t = RS.tables(runs, "lateral_max_settled")
        self.assertEqual(t["analytic"]["paper-line"]["ahftsmc"], 0.01)

    def test_contrived_indices_match_wmr(self):
        wmr = os.path.join(os.path.dirname(HERE), "build", "wmr")
        if not os.access(wmr, os.X_OK):
            self.skipTest("build/wmr is not built")
        import subprocess
        real = {e["name"]: e for e in json.loads(subprocess.run([wmr, "list", "--json"], check=True,
                                                                 capture_output=True, text=True).stdout)["indices"]}
        for e in INDEX_LIST:
            self.assertIn(e["name"], real)
            self.assertEqual({k: real[e["name"]][k] for k in e}, e)
        order = [n for n in real if n in {e["name"] for e in INDEX_LIST}]
        self.assertEqual(order, [e["name"] for e in INDEX_LIST], "the registry's order")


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
        self.assertIn("by the primary index ahftsmc (0.0141) < hsmc (0.0283)", la[0])
        self.assertIn("by the primary index hsmc (0.0141) < ahftsmc", lb[0])
        self.assertIn("of the 6 that separate the controllers (not counted: 3 where every controller ties): ahftsmc 6 + 0 tied", la[0])
        self.assertIn("is reproduced", va)
        self.assertIn("not reproduced", vb)
        self.assertIn("in 0 of 1 scenario-plant cells, and first by the primary index in 0 of 1", vb)

    def test_ties_credit_nobody_and_numerical_zeros_tie(self):
        """hsmc's 3.1e-15 against ahftsmc's 1.3e-10 rad is no win, and an index where all tie is
        left out of the count."""
        a = metrics(.01, .01, .05, (.01, .01, 1.3e-10))
        h = metrics(.02, .02, .05, (.02, .02, 3.1e-15))
        lines, _ = L.comparison_statements({("paper-line", "analytic"): {"ahftsmc": a, "hsmc": h}})
        f = L.firsts({"ahftsmc": a, "hsmc": h})
        self.assertEqual(f["all_tie"], 5)  # settling x, y, theta, RMSE theta, window RMSE theta
        self.assertEqual((f["alone"]["hsmc"], f["tied"]["hsmc"]), (0, 0))
        self.assertEqual(f["alone"]["ahftsmc"], f["used"])
        self.assertIn("(not counted: 5 where every controller ties)", lines[0])

    def test_a_failed_run_ranks_last_in_the_paper_cells(self):
        a = metrics(.5, .5, .5, (.5, .5, .5))
        h = metrics(.01, .01, .01, (.01, .01, .01), complete=False, failure="x is not finite")
        lines, verdict = L.comparison_statements({("paper-line", "analytic"): {"ahftsmc": a, "hsmc": h}})
        self.assertIn("ahftsmc (0.707) < hsmc (failed)", lines[0])
        self.assertIn("is reproduced", verdict)

    def test_cuts_by_factor(self):
        self.assertEqual(L.change_phrase(0.1, "it"), "cuts it by 10x")
        self.assertEqual(L.change_phrase(0.5, "it"), "cuts it by 2x")
        self.assertIn("no change", L.change_phrase(1.02, "it"))
        self.assertEqual(L.change_phrase(3.0, "it"), "raises it by 3x")
        # below a factor 2 a change is said in per cent: 0.9 is no "cut by 1.1x"
        self.assertEqual(L.change_phrase(0.9, "it"), "lowers it by 10 %")
        self.assertEqual(L.change_phrase(1.3, "it"), "raises it by 30 %")

    def test_an_offset_below_the_floor_is_a_ratio_to_the_floor(self):
        """2.1e-07 m against 0.0598 m is no 'cut by 290818x': below 0.1 mm both are zero in practice."""
        scn = {"controllers": {"ahftsmc": {"second_layer": {"eta1": 1, "eta2": 1}}}}
        offsets = {("line", "paper"): (0.0598, 0.06), ("line", "guidance"): (2.1e-07, 3e-07),
                   ("sine", "paper"): (0.1, 0.1), ("sine", "guidance"): (0.02, 0.02)}
        text = RA.offset_discussion(scn, offsets)
        self.assertIn("2.1e-07 m with the guidance extension (cuts it by 598x, to below the 0.0001 m floor)", text)
        self.assertIn("0.02 m with the guidance extension (cuts it by 5x)", text)

    def test_ci_bound_from_failed_runs_reads_unbounded(self):
        self.assertEqual(St.fmt_ci((2.01, math.inf)), "[2.01, unbounded]")
        self.assertEqual(St.fmt_ci((math.inf, math.inf)), "[failed, failed]")
        self.assertEqual(St.fmt_ci((0.5, 2.0)), "[0.5, 2]")

    def test_cell_ratios_are_floored_at_the_tie_floor(self):
        """Two cell medians below 0.1 mm are both zero in practice: their ratio is 1, not 50."""
        self.assertEqual(St._median_ratio(5e-5, 1e-6), 1.0)
        self.assertAlmostEqual(St._median_ratio(1e-2, 1e-6), 100.0)  # against the floor, not against 1e-6
        self.assertEqual(St._median_ratio(math.inf, 1e-6), math.inf)

    def test_a_main_effect_says_where_it_is_beyond_the_tolerance(self):
        eff = [(0.0, 0.98), (0.02, 0.993), (0.05, 0.83), (0.08, 0.87)]
        text = RN.effect_text("noise", 0, 0.02, (0.9, eff), "delay", " s")
        self.assertIn("lowers the primary index by 10 % (no delay reverses it; beyond +-5 % at 2 of 4 delay levels:", text)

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


def sweep_lines(draws_by_ctrl, plant="analytic", fail=None):
    """draws_by_ctrl: {controller: [per-axis RMSE triples per draw]} (primary: the position RMSE);
    fail: {controller: {draw: text}}."""
    out = []
    for c, draws in draws_by_ctrl.items():
        for i, (x, y, th) in enumerate(draws):
            f = (fail or {}).get(c, {}).get(i)
            out.append({"controller": c, "plant": plant, "draw": i, "complete": f is None, "failure": f,
                        "axes": {a: {"rmse": v, "settling_time": 0.3} for a, v in zip(L.AXES, (x, y, th))},
                        "primary": {"name": "p", "unit": "m", "from": 5.0, "value": (x * x + y * y) ** 0.5}})
    return out


class Sweep(unittest.TestCase):
    def test_failures_counted_by_class_ranked_worst_and_never_dropped(self):
        draws = [(1, 1, 1)] * 10
        fail = {"hfsmac": {2: "position error 20.1 m exceeds limits.max_position_error 20",
                           3: "MuJoCo warning at t = 3 s: bad qacc (NaN/Inf/huge)", 4: "interrupted by signal 2",
                           5: "x is not finite"}}
        lines = sweep_lines({"ahftsmc": draws, "hfsmac": [(0.5, 0.5, 1)] * 10}, fail=fail)
        s = L.sweep_summary(lines)[("hfsmac", "analytic")]
        self.assertEqual(s["failed"], 4)
        # lines without failure_reason (older sweeps): classified by their text
        self.assertEqual({c: n for c, n in s["classes"].items() if n}, {"lost_track": 1, "divergence": 1, "engine": 1,
                                                                         "signal": 1})
        self.assertEqual(s["indices"]["primary"]["p95_all"], float("inf"))  # 4 of 10 failed: the p95 is a failure
        self.assertAlmostEqual(s["indices"]["primary"]["median"], 0.5 ** 0.5)  # complete runs only, said so
        p = L.paired_differences(lines)[("hfsmac", "analytic")]
        # every draw counts: 6 wins (half the error) and 4 losses (its failures)
        self.assertEqual((p["n"], p["wins"], p["losses"], p["ties"], p["a_failed"]), (10, 6, 4, 0, 4))
        keys, data, fails = SP.box_data(lines)
        self.assertEqual(fails[("hfsmac", "analytic")], (4, 10))
        self.assertEqual(SP.failure_text(keys, fails), "failed (x, not in the boxes): hfsmac 4 of 10")
        man = {"sweep": "t", "base": "b.yaml", "draws": 10, "seed": 1, "controllers": ["ahftsmc", "hfsmac"],
               "plants": ["analytic"], "sets": [], "vary": [{"keys": ["initial.x"], "uniform": [0, 1], "mode": "offset"}]}
        text = "\n".join(R.sweep_section(man, scn(), lines, None))
        # the columns: the classes that occur (lost_track / divergence / engine / other)
        self.assertIn("| hfsmac | analytic | fuzzy (phi_s1 0.1, phi_s2 0.2) | 10 | 4: 1 / 1 / 1 / 1 | 0.707 / failed |", text)
        self.assertIn("| 10 | 6 / 0 / 4 | 4 / 0 |", text)
        self.assertNotIn(" + ", text.split("## Robustness")[1].split("Paired")[0])  # no sum of axes
        # the verdict's line: best by the median with failures ranked worst, the failures named
        self.assertEqual(L.sweep_headline(man, L.sweep_summary(lines)),
                         "Robustness sweep `t` (10 draws around `b.yaml`): best by the median primary index hfsmac on "
                         "analytic; failed draws: hfsmac 4/10 on analytic.")
        # the verdict's best leads the line where it fails draws; a best without failures is not named
        self.assertEqual(L.sweep_headline(man, L.sweep_summary(lines), {"analytic": "hfsmac"}),
                         "Robustness sweep `t` (10 draws around `b.yaml`): the verdict's best, with the gains of "
                         "`b.yaml`: hfsmac fails 4 of 10 draws on analytic; best by the median primary index hfsmac "
                         "on analytic; failed draws: hfsmac 4/10 on analytic.")
        self.assertNotIn("verdict's best", L.sweep_headline(man, L.sweep_summary(lines), {"analytic": "ahftsmc"}))
        # a sweep run with overlays names theirs as the gains
        with_ov = dict(man, overlays=["configs/tuning/benchmark.yaml"])
        self.assertIn("with the gains of `benchmark.yaml`: hfsmac fails",
                      L.sweep_headline(with_ov, L.sweep_summary(lines), {"analytic": "hfsmac"}))


    def test_failures_counted_by_their_reason_and_old_lost_ground_contact_as_airborne(self):
        self.assertEqual(L.classify_failure("the robot lost ground contact: no driven wheel touched the floor"), "airborne")
        self.assertEqual(L.classify_failure("the robot lost ground contact", "tip_over"), "tip_over")
        self.assertEqual(L.classify_failure("the right wheel slipped faster than limits.max_wheel_slip", "wheel_slip"),
                         "wheel_slip")
        self.assertEqual(L.classify_failure("anything", "not-a-reason"), "divergence")  # failure.cc's rules
        self.assertEqual(L.classify_failure("controller output u1 is not finite"), "controller")

    def test_a_failure_ranks_worst_even_against_a_large_error(self):
        """A controller that fails on 30 % of the draws is not better than one that is 10x worse on
        every draw it completes: its failures are losses."""
        lines = sweep_lines({"ahftsmc": [(1, 1, 1)] * 10, "hsmc": [(0.1, 0.1, 1)] * 10},
                            fail={"hsmc": {0: "x is not finite", 1: "x is not finite", 2: "x is not finite"}})
        p = L.paired_differences(lines)[("hsmc", "analytic")]
        self.assertEqual((p["wins"], p["losses"]), (7, 3))
        self.assertEqual(p["ci"][1], float("inf"))  # the upper end of the ratio's CI is a failure
        self.assertNotIn(St.verdict(p), ("lower",))

    def test_paired_effect_none_and_holm(self):
        rnd = random.Random(1)
        base = [(0.1 + 0.05 * rnd.random(), 0.1, 0.1) for _ in range(40)]
        better = [(x - 0.02 - 0.005 * rnd.random(), y, t) for x, y, t in base]
        # no effect: +-10 % alternating
        same = [(x * (1.1 if i % 2 else 1 / 1.1), y, t) for i, (x, y, t) in enumerate(base)]
        p = L.paired_differences(sweep_lines({"ahftsmc": base, "hsmc": better, "abhsmc": same}))
        eff, none = p[("hsmc", "analytic")], p[("abhsmc", "analytic")]
        self.assertLess(eff["p_holm"], 0.05)
        self.assertLess(eff["ci"][1], 1)
        self.assertEqual(eff["family"], 2)
        self.assertIn("lower than ahftsmc", L.paired_verdict("hsmc", "ahftsmc", eff))
        self.assertGreater(none["p_holm"], 0.05)
        self.assertIn("no difference", L.paired_verdict("abhsmc", "ahftsmc", none))


def write_run(root, sc, plant, c, m, text):
    """A run folder, and its row in the compare's table.csv (the report reads the runs it lists)."""
    d = os.path.join(root, sc, plant, c)
    os.makedirs(d)
    with open(os.path.join(d, "metrics.json"), "w") as f:
        json.dump(m, f)
    with open(os.path.join(d, "scenario.yaml"), "w") as f:
        f.write(text)
    table = os.path.join(root, "table.csv")
    head = "" if os.path.exists(table) else ",".join(L.TABLE_COLUMNS) + "\n"
    ok = "true" if m.get("complete") else "false"
    with open(table, "a") as f:
        f.write(head + f'{sc},{plant},{c},{ok},"{"ok" if m.get("complete") else "failed"}",{sc}/{plant}/{c}\n')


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
        self.assertIn("ahftsmc, FTDO on / off, primary index: lower in 8, higher in 0, within +-5 % in 0 of 8 cells "
                      "(median ratio 0.1, range 0.1-0.1)", text)
        self.assertIn("hfsmac, FTDO on / off, primary index: lower in 0, higher in 0, within +-5 % in 8 of 8", text)
        self.assertIn("ahftsmc, extended / paper structure, primary index: lower in 8, higher in 0, within +-5 % in 0 "
                      "of 8 cells (median ratio 0.5", text)
        self.assertIn("paper-line, analytic, paper, FTDO on: ahftsmc (0.00283) < hfsmac (0.0255)", text)
        self.assertIn("paper-line, analytic, paper, FTDO off: hfsmac (0.0255) < ahftsmc (0.0283)", text)
        self.assertIn("| ahftsmc | extended | on | tanh(s/0.05) |", text)
        self.assertNotIn("sum", text.lower().replace("summar", ""))

    def test_no_direction_from_cells_that_split(self):
        """The FTDO's effect on the plant gap in cells that split 2 : 2 gets no 'raises' or 'cuts'."""
        with tempfile.TemporaryDirectory() as t:
            factorial_dir(t, obs_gain=1.0)
            runs = L.load_compare(t)
            # MuJoCo 20 % above the analytic plant without the FTDO; with it, 40 % on the line, 10 % on the sine
            for (sc, p, c), r in runs.items():
                if p == "mujoco" and c == "ahftsmc":
                    r["metrics"]["primary"]["value"] *= 1.2 if sc.endswith("noftdo") else (1.4 if "line" in sc else 1.1)
            text = "\n".join(L.plant_sensitivity(L.factorial_cells(runs)))
        self.assertIn("ahftsmc: plant gap |MuJoCo - analytic| of the primary index, FTDO on / off, cell by cell: no "
                      "consistent direction (lower in 2, higher in 2", text)
        self.assertNotIn("raises", text)
        self.assertNotIn("cuts", text)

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
            self.assertIn("chattering lower in 0, higher in 2, within +-5 % in 0 of 2 cells (median ratio 4, range 4-4)", text)
            self.assertIn("primary index lower in 0, higher in 0, within +-5 % in 2 of 2 cells", text)
            with self.assertRaises(ValueError):
                L.sign_rows(L.load_compare(os.path.join(t, "base")), L.load_compare(os.path.join(t, "base")))



class ControllerList(unittest.TestCase):
    """tools/wmr_list.py and what the scripts derive from it."""

    def setUp(self):
        self.saved = L.CONTROLLERS

    def tearDown(self):
        L.set_controllers(self.saved)

    def test_a_controller_the_list_does_not_know_gets_its_own_style(self):
        import plot_style
        styles = plot_style.controller_styles(wmr_list.load("/nonexistent/wmr"))
        listed = {k: dict(v) for k, v in styles.items()}
        a, b = plot_style.style_of(styles, "my_python_a"), plot_style.style_of(styles, "my_python_b")
        for k in ("color", "ls", "marker"):
            seen = [v[k] for v in listed.values()] + [a[k]]
            self.assertNotIn(b[k], seen, k)  # two Python controllers apart from each other and the list
        self.assertIs(plot_style.style_of(styles, "my_python_a"), a)  # asked again: the same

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
        self.assertIn("hsmc (0.0141) = ahftsmc (0.0141)", lines[0])  # a tie in the list's order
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
            self.assertEqual(len(written), 13)  # 8 two columns wide, 5 one
            runs, _, scns = P.load_scenario(os.path.join(t, "sc"))
            fx = {"runs": runs, "scns": scns, "main_plant": "analytic", "controllers": P.order({"hsmc", "abhsmc"},
                                                                                              wmr_list.names(lst))}
        self.assertEqual(fx["controllers"], ["abhsmc", "hsmc"])
        self.assertEqual(P.observer_controller(fx), "abhsmc")  # the one that compensates the estimate


class Stats(unittest.TestCase):
    """tools/report_stats.py on contrived numbers."""

    def test_holm_against_a_hand_computation(self):
        # sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1: 0.02, 0.03, 0.06, 0.04 -> monotone 0.02, 0.03, 0.06, 0.06
        self.assertEqual([round(p, 12) for p in St.holm([0.01, 0.04, 0.03, 0.005])], [0.03, 0.06, 0.06, 0.02])
        self.assertEqual(St.holm([0.2, None, 0.9]), [0.4, None, 0.9])  # a test not made is not in the family
        fam = St.add_holm({"a": {"p": 0.01}, "b": {"p": 0.02}})
        self.assertEqual((fam["a"]["p_holm"], fam["b"]["p_holm"], fam["a"]["family"]), (0.02, 0.02, 2))

    def test_ties_within_the_declared_tolerance(self):
        self.assertEqual(St.compare(0.100, 0.1019, "m"), 0)     # 1.9 % apart: a tie
        self.assertEqual(St.compare(0.100, 0.1021, "m"), -1)    # 2.1 %: a win
        self.assertEqual(St.compare(3.1e-15, 1.3e-10, "rad"), 0)  # both below the 0.1 mrad floor
        self.assertEqual(St.compare(None, None, "m"), 0)        # two failures tie
        vals = {"ahftsmc": 0.100, "hfsmac": 0.1015, "abhsmc": 0.2, "hsmc": None}
        self.assertEqual(St.groups(vals, "m"), [["ahftsmc", "hfsmac"], ["abhsmc"], ["hsmc"]])
        self.assertEqual(St.ranks(vals, "m"), {"ahftsmc": 1.5, "hfsmac": 1.5, "abhsmc": 3, "hsmc": 4})
        self.assertEqual(St.best(vals, "m"), ["ahftsmc", "hfsmac"])
        alone, tied, n = St.firsts({"s1": vals, "s2": {"ahftsmc": 1.0, "hfsmac": 2.0}}, "m")
        self.assertEqual((alone, tied, n), ({"ahftsmc": 1}, {"ahftsmc": 1, "hfsmac": 1}, 2))

    def test_a_failure_ranks_worst_and_is_counted(self):
        """However large a complete run's error, a failure ranks below it; the failure stays in n."""
        table = {f"s{i}": {"ahftsmc": 50.0, "hsmc": (None if i < 3 else 0.01)} for i in range(10)}
        mr = St.mean_ranks(table, "m")
        self.assertEqual(mr, {"ahftsmc": 1.7, "hsmc": 1.3})
        r = St.paired({k: v["hsmc"] for k, v in table.items()}, {k: v["ahftsmc"] for k, v in table.items()}, "m")
        self.assertEqual((r["n"], r["wins"], r["losses"], r["a_failed"]), (10, 7, 3, 3))
        self.assertEqual(St.ratio_of(None, 50.0, "m"), float("inf"))
        self.assertEqual(St.ratio_of(50.0, None, "m"), 0.0)
        self.assertEqual(St.cell_summary([0.1, None, None, 0.2])["median"], float("inf"))  # half failed
        self.assertEqual(St.cell_summary([0.1, 0.3, None])["median"], 0.3)  # the failure is the worst of three
        scores = St.signed_scores([(None, 1.0), (2.0, 1.0), (1.0, 1.0)], "m")
        self.assertGreater(scores[0], scores[1])
        self.assertEqual(scores[2], 0.0)

    def test_median_ci_is_the_sign_tests_order_statistics(self):
        # n = 12: P(Bin(12, 1/2) <= 2) = 0.0193, so [x_(3), x_(10)] covers 96 %
        med, ci = St.median_ci(list(range(1, 13)))
        self.assertEqual((med, ci), (6.5, (3, 10)))
        self.assertEqual(St.median_ci([1, 2, 3, 4, 5]), (3, None))  # too few for 95 %
        self.assertEqual(St.median_ci([1.0] * 6 + [float("inf")] * 6)[0], float("inf"))

    def test_wilcoxon_exact_and_ties_neutral(self):
        # 10 wins of 10 with distinct magnitudes: exact p = 2 / 2^10
        self.assertAlmostEqual(St.wilcoxon_p([float(i) for i in range(1, 11)]), 2 / 1024)
        self.assertEqual(St.wilcoxon_p([0.0, 0.0]), 1.0)
        # a tie counts for neither side: ten wins and five ties weigh as ten wins
        self.assertAlmostEqual(St.wilcoxon_p([float(i) for i in range(1, 11)] + [0.0] * 5), 2 / 1024)
        # 1.5 % better in 8 scenarios is 8 ties, not 8 wins; 30 % worse in 4 is 4 losses
        a = {i: (0.985 if i < 8 else 1.3) for i in range(12)}
        r = St.paired(a, {i: 1.0 for i in range(12)}, "m")
        self.assertEqual((r["wins"], r["ties"], r["losses"]), (0, 8, 4))
        self.assertAlmostEqual(r["p"], 2 / 16)

    def test_an_interaction_that_flips_a_main_effect_gets_no_main_effect_sentence(self):
        """Noise raises the index at three delays and cuts it at the fourth, by far: the pooled
        'main effect' would say 'cuts'; the report must not."""
        rows = []
        for d, (lo, hi) in {0: (0.18, 0.21), 0.02: (0.18, 0.21), 0.05: (0.18, 0.20), 0.08: (2.0, 0.5)}.items():
            for i in range(20):
                j = 1 + 0.01 * (i - 10)
                rows += [(0.0, d, lo * j), (0.02, d, hi * j)]
        cm = St.cells(rows)
        pooled = (sum(v for a, _, v in rows if a == 0.02) / sum(v for a, _, v in rows if a == 0.0))
        self.assertLess(pooled, 1)  # what a main effect over the interaction would have said
        ratio, eff = St.main_effect(cm, 0)
        self.assertIsNone(ratio)
        self.assertEqual([St.direction(r) for _, r in eff], [1, 1, 1, -1])
        mod = St.interaction_model(rows)
        self.assertLess(mod["a:b"][2], 1e-6)
        self.assertEqual((mod["a:b"][1], mod["used"], mod["failed"]), (3, 160, 0))
        # where every delay agrees, the sentence is written
        ratio, _ = St.main_effect(St.cells([(a, d, v * (1.2 if a else 1.0)) for a, d, v in rows if a == 0.0]
                                           + [(0.02, d, v * 1.2) for a, d, v in rows if a == 0.0]), 0)
        self.assertAlmostEqual(ratio, 1.2)


class NoiseDelay(unittest.TestCase):
    MAN = {"sweep": "nd", "base": "b.yaml", "draws": 0, "seed": 1, "plants": ["analytic"], "sets": [],
           "vary": [{"keys": ["sensors.position_std", "sensors.heading_std"], "levels": ["0", "0.01"]},
                    {"keys": ["actuation.delay"], "levels": ["0", "0.02"]},
                    {"keys": ["controllers.ahftsmc.switching.type"], "levels": ["tanh", "sign"]},
                    {"keys": ["sensors.seed"], "draw_index": 1}]}

    @staticmethod
    def line(c, noise, delay, sw, prim, complete=True, draw=0):
        sets = [f"sensors.position_std={noise}", f"sensors.heading_std={noise}", f"actuation.delay={delay}",
                f"controllers.ahftsmc.switching.type={sw}", f"sensors.seed={draw + 1}"]
        return {"controller": c, "plant": "analytic", "draw": draw, "sets": sets, "complete": complete,
                "axes": axes(prim, 0, 0), "chattering": 1.0, "failure": None if complete else "x is not finite",
                "primary": {"name": "p", "unit": "m", "from": 5.0, "value": prim}}

    def lines(self, value, fail=()):
        out, k = [], 0
        for n in (0, 0.01):
            for d in (0, 0.02):
                for sw in ("tanh", "sign"):
                    for i in range(20):
                        out.append(self.line("ahftsmc", n, d, sw, value(n, d, sw) * (1 + 0.01 * i),
                                             complete=(n, d, sw, i) not in fail, draw=k))
                        k += 1
        return out

    def test_the_interaction_suppresses_the_main_effect_sentence(self):
        # noise raises the index without delay and cuts it with: no "noise cuts/raises" sentence
        lines = self.lines(lambda n, d, sw: (1.2 if n else 1.0) if d == 0 else (0.5 if n else 1.0))
        text = "\n".join(RN.sweep_lines(self.MAN, scn(), lines, None, None))
        self.assertIn("ahftsmc (tanh), 20 runs per cell: noise std (each channel in its unit) 0 to 0.01: no main-effect "
                      "statement, the effect reverses with the delay (x1.2 at delay 0 s, x0.5 at delay 0.02 s)", text)
        self.assertNotIn("0 to 0.01: cuts", text)
        self.assertNotIn("0 to 0.01: raises", text)
        self.assertIn(": noise std F(1, ", text)  # the model's term named short
        self.assertIn("| ahftsmc | tanh | 0.01 | 1.31 (n 20) | 0.548 (n 20) |", text)

    def test_no_change_only_where_every_cell_agrees(self):
        # noise: x1 without delay, x0.92 with: the median (x0.96) is within 5 %, one cell is not
        lines = self.lines(lambda n, d, sw: 0.92 if n and d else 1.0)
        text = "\n".join(RN.statements(RN.design(lines, self.MAN, scn()), "noise std", False))
        self.assertIn("noise std 0 to 0.01: a median change of -4.0 %, yet beyond +-5 % at some delay (x1 at delay 0 s, "
                      "x0.92 at delay 0.02 s)", text)
        self.assertNotIn("no change", text)
        lines = self.lines(lambda n, d, sw: 1.03 if n else 1.0)
        text = "\n".join(RN.statements(RN.design(lines, self.MAN, scn()), "noise std", False))
        self.assertIn("noise std 0 to 0.01: within +-5 % at every delay, no change of practical size", text)

    def test_median_of_an_even_number_of_ratios(self):
        self.assertEqual(St.median_ratio_of([10, 1, 3, 2]), 2.5)
        self.assertEqual(St.median_ratio_of([1, 2, 3]), 2)
        self.assertEqual(St.median_ratio_of([1, math.inf]), math.inf)
        lines = self.lines(lambda n, d, sw: (2.0 if n else 4.0) if sw == "sign" else 1.0)
        text = "\n".join(RN.sign_statements(RN.design(lines, self.MAN, scn())))
        self.assertIn("(the median of the 4 cell ratios x3)", text)

    def test_failures_stay_in_the_cells(self):
        fail = {(0, 0.02, "sign", i) for i in range(12)}  # 12 of 20 failed: the cell's median is a failure
        lines = self.lines(lambda n, d, sw: 1.0, fail)
        des = RN.design(lines, self.MAN, scn())
        cm = St.cells(des[("ahftsmc", "sign")])
        self.assertEqual((cm[(0.0, 0.02)]["n"], cm[(0.0, 0.02)]["failed"]), (20, 12))
        text = "\n".join(RN.cell_table(des, self.MAN, "noise std", "m"))
        self.assertIn("| ahftsmc | sign | 0 | 1.1 (n 20) | failed (12/20) |", text)
        # the model leaves the failures out and says how many
        self.assertIn("over the 68 complete runs (12 failed, in the table, not in the model)",
                      "\n".join(RN.statements(des, "noise std", False)))

    def test_sign_against_tanh_cell_by_cell(self):
        lines = self.lines(lambda n, d, sw: 3.0 if sw == "sign" else 1.0)
        text = "\n".join(RN.sign_statements(RN.design(lines, self.MAN, scn())))
        self.assertIn("ahftsmc, sign against tanh, primary index cell by cell (4 cells): higher in 4, lower in 0", text)
        # hfsmac has no switching.type: its switching is the base's, whatever the draw sets
        self.assertTrue(RN.switching_of(self.line("hfsmac", 0, 0, "sign", 1), scn()).startswith("fuzzy"))

    def test_a_sweep_without_both_factors_is_refused(self):
        man = dict(self.MAN, vary=self.MAN["vary"][:1])
        with self.assertRaises(ValueError):
            RN.factors(man)
        abl = dict(self.MAN, vary=[{"keys": ["observer.input"], "levels": ["commanded", "applied"]},
                                   {"keys": ["actuation.delay"], "levels": ["0", "0.08"]}])
        self.assertTrue(RN.is_ablation(abl))


def suite_dir(root, values, plants=("analytic", "mujoco")):
    """values: {scenario: {controller: primary or None (failed)}}, the same on every plant."""
    for sc, vs in values.items():
        for p in plants:
            for c, v in vs.items():
                m = metrics(.01, .01, .01, primary=v if v is not None else 1.0, complete=v is not None,
                            failure=None if v is not None else "x is not finite")
                write_run(root, sc, p, c, m, f'name: "{sc}"\ndescription: "test scenario {sc}"\n')


class CountsOnlyWhatHappened(unittest.TestCase):
    """A run is failed only where its metrics.json says so: a listed run that is missing is an input
    error (or, --partial, left out and said), never a failure that moves the verdict."""

    VALUES = {f"test-{i:02d}": {"kanayama": 0.01, "ahftsmc": 0.02} for i in range(6)}

    def setUp(self):
        L.set_controllers(TODAY + [KANAYAMA])
        L.MISSING.clear()
        L.DROPPED.clear()
        L._LOADED.clear()

    def copy_without(self, t, runs):
        d = os.path.join(t, "suite")
        suite_dir(d, self.VALUES)
        for r in runs:
            shutil.rmtree(os.path.join(d, r))
        return d

    def test_a_missing_run_is_an_input_error_naming_it(self):
        with tempfile.TemporaryDirectory() as t:
            d = self.copy_without(t, ["test-01/analytic/kanayama", "test-03/analytic/kanayama"])
            with self.assertRaises(L.InputError) as e:
                L.load_compare(d)
        self.assertIn("2 listed run(s) missing", str(e.exception))
        self.assertIn("test-01/analytic/kanayama (no run folder)", str(e.exception))

    def test_partial_leaves_out_and_says_so_and_the_verdict_stands(self):
        with tempfile.TemporaryDirectory() as t:
            # without the four kanayama runs on analytic a loose reading counted them failed and
            # named ahftsmc best
            d = self.copy_without(t, [f"test-0{i}/analytic/kanayama" for i in range(4)])
            runs = L.load_compare(d, partial=True)
            v = RS.verdicts(RS.tables(runs, "primary"), "m")
        self.assertEqual(len(L.MISSING), 4)
        self.assertEqual(v["analytic"]["best"], "kanayama")
        self.assertEqual(v["analytic"]["scenarios"], 2)
        self.assertEqual([sc for p, sc, _ in L.DROPPED], [f"test-0{i}" for i in range(4)])
        text = "\n".join(R.missing_part())
        self.assertIn("4 run(s) listed by their compare's table.csv are missing", text)
        self.assertIn("analytic test-00 (no kanayama)", text)

    def test_a_row_deleted_from_the_table_or_a_tampered_status_is_refused(self):
        with tempfile.TemporaryDirectory() as t:
            d = self.copy_without(t, [])
            table = os.path.join(d, "table.csv")
            with open(table) as f:
                rows = f.read().splitlines()
            with open(table, "w") as f:
                f.write("\n".join(r for r in rows if "test-02,mujoco,ahftsmc" not in r) + "\n")
            with self.assertRaises(L.InputError) as e:
                L.load_compare(d)
            self.assertIn("table.csv does not list", str(e.exception))
            self.assertIn("test-02/mujoco/ahftsmc", str(e.exception))
            with open(table, "w") as f:
                f.write("\n".join(r.replace("test-04,analytic,kanayama,true", "test-04,analytic,kanayama,false")
                                  for r in rows) + "\n")
            L._LOADED.clear()
            with self.assertRaises(L.InputError) as e:
                L.load_compare(d)
            self.assertIn("metrics.json says complete=True, table.csv says false", str(e.exception))

    def test_a_torn_table_a_not_run_row_and_a_controller_missing_on_a_whole_plant(self):
        with tempfile.TemporaryDirectory() as t:
            d = self.copy_without(t, [])
            table = os.path.join(d, "table.csv")
            with open(table) as f:
                text = f.read()
            with open(table, "w") as f:
                f.write(text[:text.rstrip().rfind(",")])  # the last row cut before its last field
            with self.assertRaises(L.InputError) as e:
                L.load_compare(d)
            self.assertIn("a torn or edited table.csv", str(e.exception))
            with open(table, "w") as f:  # the compare could not run one: said so, never counted failed
                f.write(text.replace("test-05,mujoco,kanayama,true,\"ok\"", "test-05,mujoco,kanayama,false,\"not run: x\""))
            shutil.rmtree(os.path.join(d, "test-05", "mujoco", "kanayama"))
            with self.assertRaises(L.InputError) as e:
                L.load_compare(d)
            self.assertIn("the compare did not run it: not run: x", str(e.exception))
        # every kanayama run of one plant missing: that plant's scenarios all go, and are said
        by = {"analytic": {"s1": {"kanayama": 1, "ahftsmc": 2}, "s2": {"kanayama": 1, "ahftsmc": 2}},
              "mujoco": {"s1": {"ahftsmc": 2}, "s2": {"ahftsmc": 2}}}
        out = RS.complete_scenarios(by)
        self.assertEqual(sorted(out), ["analytic"])
        self.assertEqual([(p, sc) for p, sc, _ in L.DROPPED], [("mujoco", "s1"), ("mujoco", "s2")])

    def test_a_scenario_yaml_that_is_not_a_mapping(self):
        with self.assertRaises(L.InputError):
            L.parse_yaml("- a\n- b\n")
        self.assertEqual(L.parse_yaml(""), {})

    def test_not_a_compare_directory(self):
        with tempfile.TemporaryDirectory() as t:
            with self.assertRaises(L.InputError) as e:
                L.load_compare(t)
            self.assertIn("not a `wmr compare` directory", str(e.exception))
            os.mkfifo(os.path.join(t, "table.csv"))  # never blocks
            with self.assertRaises(L.InputError) as e:
                L.load_compare(t)
            self.assertIn("not a regular file", str(e.exception))


class Suite(unittest.TestCase):
    """The verdict from a contrived test suite."""

    def test_figures_pass_the_figure_check(self):
        import plot_style as PS
        before = len(PS.DEFECTS)
        with tempfile.TemporaryDirectory() as t:
            suite_dir(os.path.join(t, "s"), self.values())
            runs = L.load_compare(os.path.join(t, "s"))
            styles = PS.controller_styles(LIST)
            for width in ("two", "one"):
                RS.scorecard(RS.tables(runs, "primary"), "m", os.path.join(t, "scorecard.png"), "scorecard", width)
                RS.tradeoff(runs, os.path.join(t, "tradeoff.png"), styles, "trade-off", width)
            lines = NoiseDelay.lines(NoiseDelay(), lambda n, d, sw: 0.01 * (1 + 10 * d), {(0, 0.02, "sign", 1)})
            RN.sweep_lines(NoiseDelay.MAN, scn(), lines, os.path.join(t, "nd.png"), "nd.png")
            self.assertTrue(all(os.path.exists(os.path.join(t, f)) for f in
                                ("scorecard.png", "scorecard.pdf", "tradeoff.png", "nd.png", "nd.pdf",
                                 "scorecard-1col.pdf", "tradeoff-1col.pdf", "nd-1col.pdf")))
            # many scenarios (the generated suite's 48) run down the page at both widths
            many = RS.tables(runs, "primary")
            many = {p: {f"gen-{i:02d}": v for i, v in enumerate(list(tab.values()) * 4)} for p, tab in many.items()}
            for width in ("two", "one"):
                RS.scorecard(many, "m", os.path.join(t, "many.png"), "many", width)
        self.assertEqual(PS.DEFECTS[before:], [])

    def values(self, n=12):
        # kanayama best in every scenario but one (where hsmc fails and ahftsmc ties with it)
        out = {}
        for i in range(n):
            k = 0.010 * (1 + 0.1 * i)
            out[f"test-{i:02d}"] = {"ahftsmc": k * (1.01 if i == 0 else 1.5), "hsmc": None if i == 0 else k * 3,
                                    "kanayama": k}
        return out

    def test_verdict_summary_and_readme_sentence(self):
        with tempfile.TemporaryDirectory() as t:
            suite_dir(t, self.values())
            runs = L.load_compare(t)
        by = RS.tables(runs, "primary")
        v = RS.verdicts(by, "m")
        x = v["analytic"]
        self.assertEqual(x["best"], "kanayama")
        self.assertEqual((x["alone"], x["tied"], x["scenarios"]), (11, 1, 12))
        self.assertEqual(x["tests"]["hsmc"]["a_failed"], 1)
        self.assertEqual(x["tests"]["hsmc"]["family"], 6)  # every pair of 3 controllers on 2 plants: one family
        lines = RS.summary_lines(v, RS.primary_label(runs), 6, "seeds line", "paper line", "figures/scorecard.png")
        self.assertLessEqual(len(lines), 15)
        self.assertTrue(lines[0] == "## Verdict" and not any(ln.startswith("|") for ln in lines))
        text = "\n".join(lines)
        self.assertIn("**analytic plant: kanayama** (mean rank 1 among 3 controllers; best in 11 and tied for best in 1 of "
                      "12 scenarios)", text)
        # 12 losses: exact p 2/4096, and Holm over 6 pairs, the smallest four tied at it: 6 x 2/4096
        self.assertIn("hsmc x3 [3, 3], p 0.0029; 1 of its runs failed: kanayama better", text)
        self.assertIn("position RMS after settling [m] from t = 5 s", text)
        sentence = RS.readme_sentence(v, "results/README.md#verdict")
        self.assertIn("kanayama on the analytic plant (resolved better than ahftsmc, hsmc)", sentence)
        self.assertIn("12 scenarios", sentence)

    def test_the_factorial_cells_on_the_suite(self):
        with tempfile.TemporaryDirectory() as t:
            dirs = []
            for st in ("paper", "extended"):
                for ftdo in (True, False):
                    vals = self.values()
                    for sc in vals:
                        vals[sc]["ahftsmc"] *= (0.5 if ftdo else 1.0) * (0.1 if st == "extended" else 1.0)
                    if st == "paper" and not ftdo:
                        vals["test-03"]["ahftsmc"] = None  # a failure is the worse side, kept
                    d = os.path.join(t, f"suite-cell-{st}-{'ftdo' if ftdo else 'noftdo'}")
                    suite_dir(d, vals)
                    dirs.append(d)
            cells = RS.cell_tables(dirs)
            eff = RS.cell_effects(cells, "m")
            text = "\n".join(RS.cell_lines(cells, "m"))
        r = eff[("ahftsmc", "FTDO on / off", "paper structure")]
        self.assertEqual((r["n"], r["wins"], r["b_failed"], r["ratio"]), (24, 24, 2, 0.5))
        self.assertEqual(eff[("kanayama", "FTDO on / off", "extended structure")]["ties"], 24)
        self.assertIn("| ahftsmc | extended / paper structure | FTDO on | 24 | 24 / 0 / 0 | 0 / 0 | 0.1 [0.1, 0.1] |", text)
        self.assertIn("Holm over the 12 tests", text)
        with self.assertRaises(ValueError):
            RS.cell_tables([t + "/not-a-cell"])

    def test_readme_line_rewritten_between_markers_only(self):
        with tempfile.TemporaryDirectory() as t:
            p = os.path.join(t, "README.md")
            with open(p, "w") as f:
                f.write("# x\n\n<!-- verdict: written by tools/report.py -->\nold\n<!-- /verdict -->\n\nrest\n")
            R.update_readme(p, "new sentence.")
            with open(p) as f:
                self.assertEqual(f.read(), "# x\n\n<!-- verdict: written by tools/report.py -->\nnew sentence.\n"
                                           "<!-- /verdict -->\n\nrest\n")
            with open(p, "w") as f:
                f.write("# no markers\n")
            with self.assertRaises(SystemExit):
                R.update_readme(p, "x")

    def test_seeds_and_secondary_rankings(self):
        with tempfile.TemporaryDirectory() as t:
            suite = os.path.join(t, "suite")  # the seeds' suites beside it, as tools/run.sh writes them
            suite_dir(suite, self.values(6))
            for s, flip in ((1, False), (2, True)):
                vals = self.values(6)
                if flip:
                    for sc in vals:
                        vals[sc]["ahftsmc"] = vals[sc]["kanayama"] / 2
                suite_dir(os.path.join(t, f"x-seed{s}"), vals)
            main = RS.verdicts(RS.tables(L.load_compare(suite), "primary"), "m")
            seeds = RS.seed_verdicts([os.path.join(t, "x-seed1"), os.path.join(t, "x-seed2")], "m")
            runs = L.load_compare(suite)
        self.assertEqual(seeds, {1: {"analytic": "kanayama", "mujoco": "kanayama"},
                                 2: {"analytic": "ahftsmc", "mujoco": "ahftsmc"}})
        self.assertIn("depends on the tuning seed: of seeds 1, 2, seed 2 makes ahftsmc best on analytic",
                      RS.seeds_sentence(main, seeds, None))
        self.assertIn("not checked (no seeds)", RS.seeds_sentence(main, {}, "no seeds"))
        text = "\n".join(RS.secondary_lines(runs, main))
        clean = {k: r for k, r in runs.items() if not k[0].startswith("x-seed")}
        self.assertRegex(RS.secondary_summary(clean, RS.verdicts(RS.tables(clean, "primary"), "m")),
                         r"^Secondary indices \(the same suite, never summed with the primary\): .*; by whole-run "
                         r"heading RMSE the verdict's best ranks kanayama \d of 3 on analytic, kanayama \d of 3 on MuJoCo\.$")
        self.assertIn("| whole-run position RMSE | m | analytic |", text)
        self.assertNotIn("+", text)
        names, scs, ratios, best = RS.score_matrix(RS.tables(runs, "primary")["analytic"], "m")
        self.assertEqual(names, ["ahftsmc", "hsmc", "kanayama"])
        self.assertIsNone(ratios[1][0])  # hsmc failed in test-00: marked, not coloured
        self.assertTrue(best[0][0] and best[2][0])  # ahftsmc ties kanayama within 2 % there


if __name__ == "__main__":
    suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
    res = unittest.TextTestRunner(verbosity=2).run(suite)
    failed = len(res.failures) + len(res.errors)
    print(f"{res.testsRun - failed} passed, {failed} failed")
    sys.exit(1 if failed or not res.wasSuccessful() else 0)
