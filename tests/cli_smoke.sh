#!/usr/bin/env bash
# CLI smoke test: every scenario in configs/ validates and runs for a short duration; bad input
# gives exit 2 with a message naming file, line and key, and creates no output directory.
set -u
wmr="$1"; src="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
check() {  # check NAME EXPECTED_EXIT COMMAND...
  local name="$1" want="$2"; shift 2
  n=$((n + 1))
  "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?
  if [ "$got" != "$want" ]; then
    echo "FAIL $name: exit $got, want $want"; cat "$tmp/out" "$tmp/err"; fail=$((fail + 1))
  fi
}
expect_err() {  # expect_err NAME PATTERN: stderr of the last check matches
  n=$((n + 1))
  grep -qE "$2" "$tmp/err" || { echo "FAIL $1: stderr lacks /$2/:"; cat "$tmp/err"; fail=$((fail + 1)); }
}

while IFS= read -r f; do
  base="$(basename "$f" .yaml)"
  check "validate $f" 0 "$wmr" validate "$f"
  check "run $f" 0 "$wmr" run "$f" --set time.duration=1 --out "$tmp/runs/$base" --quiet
  for file in timeseries.csv metrics.json scenario.yaml; do
    n=$((n + 1)); [ -s "$tmp/runs/$base/$file" ] || { echo "FAIL $f: no $file"; fail=$((fail + 1)); }
  done
  check "run $f on mujoco" 0 "$wmr" run "$f" --plant mujoco --set time.duration=1 --out "$tmp/runs/$base-mj" --quiet
  # the resolved scenario runs back to the same time series
  check "rerun $f" 0 "$wmr" run "$tmp/runs/$base/scenario.yaml" --out "$tmp/runs/$base-again" --quiet
  n=$((n + 1)); cmp -s "$tmp/runs/$base/timeseries.csv" "$tmp/runs/$base-again/timeseries.csv" || {
    echo "FAIL $f: resolved scenario did not reproduce the run"; fail=$((fail + 1)); }
done < <(find "$src/configs" -name '*.yaml' -not -path '*/sweeps/*' -not -path '*/tuning/*' -not -path '*/conditions/*' \
           -not -path '*/suites/generator.yaml' -not -path '*/generated/*' | sort)  # generate_suite_test.py loads those

# the tuning's overlays (cells, benchmark entries, seeds) over every suite and paper scenario,
# the model checked too (the generated suite's are checked by tests/generate_suite_test.py)
suites=$(find "$src/configs/suites" "$src/configs/paper" -name '*.yaml' -not -path '*/generated/*' \
           -not -path '*/suites/generator.yaml' | sort)
n=$((n + 1)); [ "$(find "$src/configs/suites/test" -name '*.yaml' | wc -l)" -ge 10 ] || { echo "FAIL fewer than 10 test-suite scenarios"; fail=$((fail + 1)); }
while IFS= read -r ov; do
  for f in $suites; do check "validate $f --overlay $ov" 0 "$wmr" validate "$f" --overlay "$ov" --set plant.type=mujoco; done
done < <(find "$src/configs/tuning" -name '*.yaml' 2>/dev/null | sort)

# the condition sets (overlays) over every suite and paper scenario; each runs on both plants,
# and ideal changes no byte of a scenario that turns nothing on
while IFS= read -r ov; do
  base="$(basename "$ov" .yaml)"
  for f in $suites; do check "validate $f --overlay $ov" 0 "$wmr" validate "$f" --overlay "$ov"; done
  for plant in analytic mujoco; do
    check "run sine --overlay $base on $plant" 0 "$wmr" run "$src/configs/paper/sine.yaml" --overlay "$ov" \
      --plant "$plant" --set time.duration=1 --out "$tmp/runs/cond-$base-$plant" --quiet
  done
done < <(find "$src/configs/conditions" -name '*.yaml' | sort)
check "run sine plain" 0 "$wmr" run "$src/configs/paper/sine.yaml" --set time.duration=1 --out "$tmp/runs/cond-none" --quiet
n=$((n + 1)); cmp -s "$tmp/runs/cond-none/timeseries.csv" "$tmp/runs/cond-ideal-analytic/timeseries.csv" &&
  cmp -s <(grep -vE 'wall_time|real_time_factor' "$tmp/runs/cond-none/metrics.json") <(grep -vE 'wall_time|real_time_factor' "$tmp/runs/cond-ideal-analytic/metrics.json") || {
  echo "FAIL conditions/ideal.yaml changed the paper's sine"; fail=$((fail + 1)); }
n=$((n + 1)); head -1 "$tmp/runs/cond-realistic-analytic/timeseries.csv" | grep -q "x_fix,y_fix,theta_fix,gyro_bias,tau_r_act,tau_l_act" || {
  echo "FAIL conditions/realistic.yaml: not the sensing and actuation columns"; fail=$((fail + 1)); }

line="$src/configs/paper/line.yaml"
check "validate --print" 0 "$wmr" validate "$line" --print
cp "$tmp/out" "$tmp/printed.yaml"
check "printed scenario runs back" 0 "$wmr" run "$tmp/printed.yaml" --set time.duration=1 --out "$tmp/runs/printed" --quiet
n=$((n + 1)); cmp -s "$tmp/runs/printed/timeseries.csv" "$tmp/runs/line/timeseries.csv" || {
  echo "FAIL validate --print does not reproduce the run"; fail=$((fail + 1)); }
check "existing dir refused" 2 "$wmr" run "$line" --set time.duration=1 --out "$tmp/runs/line"
expect_err "existing dir refused" "exists.*--force"
check "existing dir forced" 0 "$wmr" run "$line" --set time.duration=1 --out "$tmp/runs/line" --force --quiet

printf 'robot:\n  mass: -1\n  colour: red\n' >"$tmp/bad.yaml"
check "bad config" 2 "$wmr" run "$tmp/bad.yaml" --out "$tmp/runs/bad"
expect_err "bad config names line and key" "bad.yaml:2: robot.mass: must be > 0"
expect_err "bad config reports every problem" "bad.yaml:3: robot.colour: unknown key"
n=$((n + 1)); [ ! -e "$tmp/runs/bad" ] || { echo "FAIL bad config created its output directory"; fail=$((fail + 1)); }
check "validate bad" 2 "$wmr" validate "$tmp/bad.yaml"
check "unknown controller" 2 "$wmr" run "$line" --controller fuzzy_logic --out "$tmp/runs/fuzzy_logic"
expect_err "unknown controller lists valid" "valid: .*hsmc"
check "unknown plant" 2 "$wmr" run "$line" --plant gazebo --out "$tmp/runs/gz"
expect_err "unknown plant lists valid" "valid: .*analytic"
check "missing file" 2 "$wmr" validate "$tmp/nope.yaml"
expect_err "missing file named" "nope.yaml: cannot open"
check "bad --set" 2 "$wmr" run "$line" --set time.duration=abc --out "$tmp/runs/set"
expect_err "bad --set named" "^--set time.duration=abc: time.duration: expected a number"
check "geometry mismatch" 2 "$wmr" run "$line" --plant mujoco --set robot.half_track=0.2 --out "$tmp/runs/geo"
expect_err "geometry mismatch named" "robot.half_track = 0.2 m does not match"
check "missing model" 2 "$wmr" run "$line" --plant mujoco --set plant.model=/nope.xml --out "$tmp/runs/nomodel"
expect_err "missing model named" "/nope.xml"
check "no subcommand" 2 "$wmr"
check "unknown option" 2 "$wmr" run "$line" --bogus
check "help" 0 "$wmr" run --help
check "diverged run" 1 "$wmr" run "$line" --set limits.max_position_error=0.01 --out "$tmp/runs/div"
expect_err "diverged run says when and what" "stopped at t = [0-9.]+ s: position error"
n=$((n + 1)); grep -q '"complete": false' "$tmp/runs/div/metrics.json" || { echo "FAIL diverged run not marked incomplete"; fail=$((fail + 1)); }

check "compare" 0 "$wmr" compare "$line" "$src/configs/paper/sine.yaml" --set time.duration=1 --controllers hsmc,ahftsmc --out "$tmp/cmp"
for file in table.md table.csv gap.md gap.csv; do
  n=$((n + 1)); [ -s "$tmp/cmp/$file" ] || { echo "FAIL compare: no $file"; fail=$((fail + 1)); }
done
check "compare unknown controller" 2 "$wmr" compare "$line" --controllers hsmc,fuzzy_logic --out "$tmp/cmp2"
expect_err "compare lists valid controllers" "valid: .*abhsmc"
check "compare bad config" 2 "$wmr" compare "$line" "$tmp/bad.yaml" --out "$tmp/cmp3"
n=$((n + 1)); [ ! -e "$tmp/cmp3" ] || { echo "FAIL compare with a bad config wrote output"; fail=$((fail + 1)); }
check "compare with a failing run" 1 "$wmr" compare "$line" --set limits.max_position_error=0.01 --controllers hsmc --plants analytic --out "$tmp/cmp4"
expect_err "compare names the failed run" "paper-line/analytic/hsmc: stopped at t ="

# overlays: merged before --set, in order; the resolved scenario carries their values
printf 'time: {duration: 3.0}\ncontrollers:\n  hsmc: {c1: 4.5}\n' > "$tmp/ov1.yaml"
printf 'time: {duration: 2.0}\n' > "$tmp/ov2.yaml"
check "run --overlay" 0 "$wmr" run "$line" --controller hsmc --overlay "$tmp/ov1.yaml" --overlay "$tmp/ov2.yaml" --out "$tmp/runs/ov" --quiet
n=$((n + 1)); grep -q "duration: 2.0" "$tmp/runs/ov/scenario.yaml" && grep -q "c1: 4.5" "$tmp/runs/ov/scenario.yaml" || {
  echo "FAIL run --overlay: the resolved scenario lacks the overlays' values"; fail=$((fail + 1)); }
check "validate --overlay then --set" 0 "$wmr" validate "$line" --overlay "$tmp/ov1.yaml" --set time.duration=4 --print
n=$((n + 1)); grep -q "duration: 4.0" "$tmp/out" || { echo "FAIL --set does not come after --overlay"; fail=$((fail + 1)); }
check "compare --overlay" 0 "$wmr" compare "$line" --overlay "$tmp/ov2.yaml" --controllers hsmc --plants analytic --out "$tmp/cmp-ov"
n=$((n + 1)); grep -q "duration: 2.0" "$tmp/cmp-ov/paper-line/analytic/hsmc/scenario.yaml" || {
  echo "FAIL compare --overlay not applied"; fail=$((fail + 1)); }

echo "cli_smoke: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
