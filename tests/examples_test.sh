#!/usr/bin/env bash
# Every example scenario works with every controller on both plants: each full-length run completes
# and ends within BOUND of the reference point. BOUND = 0.02 m: the worst final distance measured
# over these 30 runs was 7.3 mm (hfsmac on the circle, analytic plant); with the paper's constant
# second-layer weights and no guidance the circle ended 0.15 m (ahftsmc) and 1.4 m (hfsmac) off.
# as_printed.yaml is left out: it shows eq. (5)'s side-slip, a drift no controller can stop.
set -u
wmr="$1"; src="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
ex="$src/configs/examples"
"$wmr" compare "$ex/circle.yaml" "$ex/lemniscate.yaml" "$ex/waypoints.yaml" --plants analytic,mujoco \
  --out "$tmp/cmp" >"$tmp/out" 2>&1 || { echo "FAIL compare of the examples"; cat "$tmp/out"; exit 1; }
/usr/bin/python3 - "$tmp/cmp" "$("$wmr" list --json)" <<'PY'
import csv, json, math, os, sys
BOUND = 0.02
root, lst = sys.argv[1], json.loads(sys.argv[2])
names = [c["name"] for c in lst["controllers"]]
fail = n = 0
for sc in ("circle", "lemniscate", "waypoints"):
    for plant in ("analytic", "mujoco"):
        for c in names:
            d = os.path.join(root, sc, plant, c)
            n += 1
            with open(os.path.join(d, "metrics.json")) as f:
                m = json.load(f)
            with open(os.path.join(d, "timeseries.csv")) as f:
                last = list(csv.DictReader(f))[-1]
            e = math.hypot(float(last["ex"]), float(last["ey"]))
            ok = m["complete"] and e < BOUND
            fail += not ok
            print(f"{'ok  ' if ok else 'FAIL'} {sc} {plant} {c}: complete {m['complete']}, final distance {e:.4f} m")
print(f"examples: {n - fail} passed, {fail} failed (bound {BOUND} m)")
sys.exit(1 if fail or n == 0 else 0)
PY
