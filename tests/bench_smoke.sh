#!/usr/bin/env bash
# wmr bench --quick: every figure is produced and finite (never that it is fast), its progress
# shows, and tools/perf_report.py writes a paragraph for every target from them.
set -u
wmr="$1"; tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
"$wmr" bench --quick --json "$tmp/b.json" > "$tmp/out" 2> "$tmp/err" ||
  { echo "FAIL: wmr bench --quick exited $?"; cat "$tmp/out" "$tmp/err"; exit 1; }
# its progress on stderr (not a terminal here: a line at the start and one at the end)
grep -qx 'bench: 0/10 parts (0 %)' "$tmp/err" && grep -q '^bench: 10/10 parts in ' "$tmp/err" ||
  { echo "FAIL: wmr bench printed no progress lines:"; cat "$tmp/err"; exit 1; }
"$wmr" list --json > "$tmp/list.json" || { echo "FAIL: wmr list --json"; exit 1; }
/usr/bin/python3 - "$tmp/b.json" "$tmp/list.json" "$(dirname "$0")/../tools" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1]))
figs = j["figures"]
names = [f["name"] for f in figs]
need = [f"controller {c['name']}" for c in json.load(open(sys.argv[2]))["controllers"]] + ["FTDO update",
        "analytic loop, logging every 10 ms", "analytic loop, no logging", "MuJoCo full loop / bare mj_step",
        "rendering, ours (encoded) / record sample (raw)", "compare speed-up",
        "whole process, mujoco-testspeed / wmr run", "whole process, wmr run sine analytic", "peak RSS, 10x run length / 1x",
        "sweep throughput", "sweep run / its closed loop", "sweep run, closed loop of the same draws", "video run (README's command), whole process",
        "video run (README's command), peak RSS", "progress update / one sweep run", "progress update / one rendered frame"]
bad = [n for n in need if not any(x.startswith(n) for x in names)]
bad += [f["name"] + " is not finite" for f in figs if f["value"] is None or not math.isfinite(f["value"]) or f["value"] <= 0]
# tools/perf_report.py writes every target of these figures into its text
sys.path.insert(0, sys.argv[3])
import perf_report
text = perf_report.report_text(j, None)
for part in ["MuJoCo closed loop / bare mj_step", "Rendering, ours / MuJoCo's record sample", "x264 presets",
             "Whole process, mujoco-testspeed / `wmr run`", "Peak memory, 10x the run length", "Sweep throughput",
             "A sweep run / its closed loop", "The README's video command",
             "compare speed-up", "Progress lines"]:
    if part not in text:
        bad.append(f"perf_report text lacks '{part}'")
for b in bad:
    print("FAIL", b)
print(f"bench_smoke: {len(figs) + len(need) - len(bad)} passed, {len(bad)} failed")
sys.exit(1 if bad else 0)
PY
