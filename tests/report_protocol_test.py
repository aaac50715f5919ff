#!/usr/bin/python3
"""The second protocol's verdict arithmetic (tools/report_protocol.py): the power statement, the
tie floor taken from the runs, the condition set recognised from the runs' resolved scenarios,
the per-controller summary with failures by reason.
    /usr/bin/python3 tests/report_protocol_test.py
"""
import copy
import os
import sys
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import report_lib as L  # noqa: E402
import report_protocol as P  # noqa: E402


def run(scn, complete=True, value=0.01, reason=None, sat=0.1):
    m = {"complete": complete, "axes": {}, "primary": {"name": "position_rmse_settled", "unit": "m", "from": 5.0,
                                                         "value": value if complete else None},
         "failure": None if complete else "stopped", "failure_reason": reason, "saturation_fraction_settled": sat}
    return {"metrics": m, "scn": scn, "dir": "-"}


def realistic_scn():
    with open(os.path.join(ROOT, "configs", "conditions", "realistic.yaml")) as f:
        s = yaml.safe_load(f)
    s["name"] = "x"
    return s


class Power(unittest.TestCase):
    def test_wins_needed_matches_the_first_protocols_audit(self):
        # 12 scenarios, Holm over 20 pairs: a pair resolved only when one side won 10 of 12 (the audit)
        self.assertEqual(P.wins_needed(12, 20), 10)
        self.assertLessEqual(P.wins_needed(48, 1), P.wins_needed(48, 56))  # more pairs, more wins needed
        self.assertIsNone(P.wins_needed(5, 6))  # too few scenarios: nothing can resolve

    def test_the_smallest_resolved_ratio_shrinks_with_the_suite(self):
        # (beyond report_lib.EXACT_PAIRS scenarios, where the test's p is the normal approximation: quick)
        small, large = P.smallest_resolved_ratio(24, 20, 0.5), P.smallest_resolved_ratio(48, 20, 0.5)
        self.assertIsNotNone(large)
        self.assertIsNotNone(small)
        self.assertLess(large, small)
        self.assertEqual(P.smallest_resolved_ratio(48, 20, 0.5), large)  # seeded: reproducible


class FloorAndConditions(unittest.TestCase):
    def test_the_floor_is_the_runs_own(self):
        scn = realistic_scn()
        runs = {("a", "analytic", "pid"): run(scn), ("b", "analytic", "pid"): run(scn)}
        self.assertEqual(P.tie_floor_of(runs), 0.001)
        other = copy.deepcopy(scn)
        other["metrics"]["tie_floor"] = 0.0001
        with self.assertRaises(L.InputError):
            P.tie_floor_of({**runs, ("c", "analytic", "pid"): run(other)})
        with self.assertRaises(L.InputError):
            P.tie_floor_of({("c", "analytic", "pid"): run({"name": "old"})})
        with P.floor(0.001):
            self.assertEqual(L.TIE_ABS["m"], 0.001)
        self.assertEqual(L.TIE_ABS["m"], 1e-4)  # restored

    def test_the_condition_set_is_recognised_by_its_values(self):
        scn = realistic_scn()
        self.assertEqual(P.conditions_of({("a", "mujoco", "pid"): run(scn)}), "configs/conditions/realistic.yaml")
        off = copy.deepcopy(scn)
        off["actuation"]["delay"] = 0.002
        self.assertIsNone(P.conditions_of({("a", "mujoco", "pid"): run(off)}))
        self.assertIn("16 ms command delay", P.conditions_words({("a", "mujoco", "pid"): run(scn)}))


class Summary(unittest.TestCase):
    def test_median_worst_and_failures_by_reason(self):
        scn = realistic_scn()
        runs = {("a", "analytic", "pid"): run(scn, value=0.01), ("b", "analytic", "pid"): run(scn, value=0.03),
                ("c", "analytic", "pid"): run(scn, complete=False, reason="lost_track"),
                ("d", "analytic", "pid"): run(scn, value=0.02, sat=0.5)}
        s = P.summaries(runs)["analytic"]["pid"]
        self.assertEqual((s["median"], s["worst"], s["worst_scenario"]), (0.02, 0.03, "b"))
        self.assertEqual(s["failures"], {"lost_track": 1})
        self.assertEqual(s["saturation"], 0.1)


if __name__ == "__main__":
    unittest.main()
