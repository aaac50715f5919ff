#!/usr/bin/env python3
"""The cost of a controller written in Python (the Python module wmr), as a ratio.

The 20 s paper line scenario on the analytic plant (control every 1 ms: 20000 calls), run by
wmr.run with hsmc in C++ and with a trivial Python controller, interleaved (C++, Python, C++,
...), the median of each; the target is a ratio under 10. The trivial law returns a constant
(the limits are raised so the robot, left alone, still runs all 20 s). A second law reads
ctx.state and ctx.ref, as a real one does. Both ratios are checked against the target; exit 1
if one misses it. A benchmark figure, not a test.

The "extra per call vs hsmc" column is (wall time - hsmc's wall time) / calls: what a Python
law costs a step beyond hsmc's own law in C++ (taking the GIL, the call, reading (u1, u2), the
law's Python code, minus what hsmc's computation costs), not the cost of a call by itself; it
can be negative when the Python law does less than hsmc.

    /usr/bin/python3 tools/bench_python.py [--reps N] [--module-dir build/python] [--json FILE]

`wmr bench` runs it (with --json) when the module is built, so the figure is in its table.
"""
import argparse
import json
import pathlib
import statistics
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
if "--module-dir" in sys.argv[:-1]:  # before the import: the module defines the classes below
    sys.path.insert(0, sys.argv[sys.argv.index("--module-dir") + 1])
try:
    import wmr
except ImportError:
    sys.path.insert(0, str(ROOT / "build" / "python"))
    import wmr

TARGET = 10.0


class Constant(wmr.Controller):
    def compute(self, ctx):
        return 0.0, 0.0


class ReadsContext(wmr.Controller):
    def compute(self, ctx):
        s, r = ctx.state, ctx.ref
        return 0.01 * (r.x - s.x), 0.01 * (r.theta - s.theta)


def timed(scenario, controller):
    t0 = time.perf_counter()
    r = wmr.run(scenario, controller=controller)
    elapsed = time.perf_counter() - t0
    if not r.complete:
        sys.exit(f"bench_python: {r.controller} stopped early: {r.failure}")
    return elapsed


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=15, help="paired repetitions (median)")
    ap.add_argument("--module-dir", help="where the module wmr is (default: build/python)")
    ap.add_argument("--json", help="also write the two ratios to this file, as wmr bench figures")
    a = ap.parse_args()
    s = wmr.load_scenario(ROOT / "configs/paper/line.yaml",
                          sets={"plant.type": "analytic", "limits.max_position_error": 1e6, "limits.max_speed": 1e6})
    calls = round(s["time.duration"] / s["time.control_period"])
    laws = {"hsmc (C++)": "hsmc", "constant (Python)": Constant, "reads ctx (Python)": ReadsContext}
    times = {k: [] for k in laws}
    for law in laws.values():  # warm-up
        timed(s, law)
    for _ in range(a.reps):
        for k, law in laws.items():
            times[k].append(timed(s, law))
    med = {k: statistics.median(v) for k, v in times.items()}
    base = med["hsmc (C++)"]
    print(f"{s.name}, {s['time.duration']:g} s on the analytic plant, {calls} controller calls; "
          f"median of {a.reps} interleaved runs of wmr.run")
    print(f"{'controller':<20} {'wall [ms]':>10} {'ratio to hsmc':>14} {'extra per call vs hsmc [us]':>28}")
    for k in laws:
        extra = (med[k] - base) / calls * 1e6
        print(f"{k:<20} {med[k] * 1e3:>10.2f} {med[k] / base:>14.2f} {extra if k != 'hsmc (C++)' else 0:>28.2f}")
    if a.json:
        note = f"20 s paper line, analytic, {calls} calls, median of {a.reps}"
        figs = [{"name": f"Python controller, {k.split(' (')[0]} law / hsmc in C++", "value": med[k] / base,
                 "unit": "x", "target": TARGET, "note": note} for k in ("constant (Python)", "reads ctx (Python)")]
        with open(a.json, "w") as f:
            json.dump(figs, f)
    ok = True
    for k in ("constant (Python)", "reads ctx (Python)"):
        ratio = med[k] / base
        ok = ok and ratio < TARGET
        print(f"{k} / hsmc (C++): {ratio:.2f} (target < {TARGET:g}): {'ok' if ratio < TARGET else 'MISSED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
