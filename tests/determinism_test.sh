#!/usr/bin/env bash
# Determinism: the same resolved scenario gives bit-identical timeseries.csv and metrics.json
# (less its "timing" object, the wall clock), run twice, in series or in parallel, on either
# plant; a seeded random disturbance reproduces from the seed in scenario.yaml.
set -u
wmr="$1"; src="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
untimed() { /usr/bin/python3 -c "import json; j=json.load(open('$1')); j.pop('timing'); print(json.dumps(j, sort_keys=True))"; }
same() { cmp -s "$1/timeseries.csv" "$2/timeseries.csv" && [ "$(untimed "$1/metrics.json")" = "$(untimed "$2/metrics.json")" ]; }

wp="$src/configs/examples/waypoints.yaml"  # random_sines disturbances, seeds 7 and 8
for plant in analytic mujoco; do
  "$wmr" run "$wp" --plant $plant --controller ahftsmc --set time.duration=6 --out "$tmp/$plant-a" --quiet
  "$wmr" run "$tmp/$plant-a/scenario.yaml" --out "$tmp/$plant-b" --quiet
  ok "$plant: resolved scenario reproduces in series" "same $tmp/$plant-a $tmp/$plant-b"
  "$wmr" run "$tmp/$plant-a/scenario.yaml" --out "$tmp/$plant-c" --quiet &
  "$wmr" run "$tmp/$plant-a/scenario.yaml" --out "$tmp/$plant-d" --quiet &
  wait
  ok "$plant: two in parallel reproduce" "same $tmp/$plant-a $tmp/$plant-c && same $tmp/$plant-a $tmp/$plant-d"
done
ok "the seed is in the resolved scenario" "grep -q 'seed: 7' $tmp/analytic-a/scenario.yaml"
"$wmr" run "$tmp/analytic-a/scenario.yaml" --set disturbances.0.seed=9 --out "$tmp/seed9" --quiet
ok "another seed, another disturbance" "! cmp -s $tmp/analytic-a/timeseries.csv $tmp/seed9/timeseries.csv"
echo "determinism: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
