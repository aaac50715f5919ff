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
        "video run (README's command), peak RSS", "video run peak RSS, 2x length / 1x", "progress update / one sweep run",
        "progress update / one rendered frame"]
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
if "MB for a run twice as long: " not in text:
    bad.append("perf_report text lacks the video run's memory at twice the length")
# the profiles' paragraphs, from contrived counts (per step: mj_step 70000, the loop 9000 of which the
# law 2500, the FTDO 800, the CSV 3000): every number derived from these, the conclusion only where it holds
n = 20000
prof = {"simulate": n * 79000, "mj_step": n * 70000, "controller": n * 2500, "observer": n * 800,
        "csv": n * 3000, "steps": n, "libm": {"pow": n * 1700},
        "own_libm": {"pow": n * 600, "tanh": n * 370, "cosh": n * 200, "cbrt": n * 390},
        "whole": {"steps": n,
                  "ours": {"total": 1650e6, "mj_step": 1380e6, "collision": 360e6, "simulate": 1550e6, "law": 50e6,
                           "observer": 16e6, "csv": 59e6, "compile": 49e6, "validate": 75e6, "plant": 14e6, "write": 7e6},
                  "theirs": {"total": 1310e6, "mj_step": 1260e6, "collision": 270e6, "compile": 45e6}}}
loop = next(f for f in j["figures"] if f["name"].startswith("MuJoCo full loop / bare"))
def with_loop(value, met):
    k = json.loads(json.dumps(j))
    for f in k["figures"]:
        if f["name"] == loop["name"]:
            f["value"], f["met"] = value, met
    return k
text = perf_report.report_text(with_loop(0.9, False), prof)
# room = round(70000 (1/0.95 - 1)) - (6000 - 3300) = 984; 3300 - 984 = 2316 too many; pow + cosh 800
for part in ["mj_step 70000 per step, the rest of the", "loop 9000 per step", "the rest of the loop as it is (2700 per step",
             "could take 984 per step", "they take 3300, 2316 too many: 1560 in their own calls", "and 1740 in their own arithmetic",
             "reaches `pow` and `cosh`, 800 per step", "1516 too many would remain", "`drem`: 760)",
             "instruction ratio 0.921, against", "  0.916; for 0.90 everything else", "would have to fit in 26 M, while the law and the FTDO alone take 66 M",
             "of which mj_step 1380 M (69000 per step)", "120 M (35 %) is mj_step doing more"]:
    if part not in text:
        bad.append(f"perf_report's profile paragraphs lack '{part}'")
if "too many would remain" in perf_report.report_text(with_loop(0.96, True), prof):
    bad.append("perf_report explains a missed loop target that was met")
# the libm callees of a caller, parsed from callgrind_annotate --tree=calling: glibc's suffixed names,
# and a caller's block ending at a blank line
tree = """  50,000 ( 3.0%)  *  ???:wmr::Ahftsmc::Compute(wmr::ControlContext const&) [/x/wmr]
  12,000 ( 0.7%)  >   ./math/./w_pow_template.c:pow@@GLIBC_2.29 (100x) [/lib/libm.so.6]
   7,000 ( 0.4%)  >   ./math/../sysdeps/ieee754/dbl-64/s_tanh.c:tanh (80x) [/lib/libm.so.6]
   2,000 ( 0.1%)  >   ./math/../sysdeps/ieee754/dbl-64/s_sincos.c:__sincos_fma (20x) [/lib/libm.so.6]
   1,000 ( 0.1%)  >   ./math/./w_cosh_compat.c:cosh (10x) [/lib/libm.so.6]
   1,000 ( 0.1%)  >   ???:wmr::Other() (1x) [/x/wmr]

   9,000 ( 0.5%)  >   ./math/../sysdeps/ieee754/dbl-64/s_cbrt.c:cbrt (60x) [/lib/libm.so.6]
"""
got = perf_report.libm_callees(tree, r"wmr::Ahftsmc::Compute\(")
if got != {"pow": 12000, "tanh": 7000, "sincos": 2000, "cosh": 1000}:
    bad.append(f"libm_callees parsed {got}")
for b in bad:
    print("FAIL", b)
print(f"bench_smoke: {len(figs) + len(need) - len(bad)} passed, {len(bad)} failed")
sys.exit(1 if bad else 0)
PY
