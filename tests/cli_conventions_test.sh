#!/usr/bin/env bash
# The CLI's conventions, verb by verb (docs/cli.md): -o/--out, -j/--jobs, -q/--quiet and
# -v/--verbose; lists comma- or space-separated (a list ends at an option or a scenario file);
# every unknown name listed with the valid ones; one exit-code rule (a failed run is exit 1 in
# run, compare and sweep, a usage error 2); `wmr list` names every plant key; a run that fails
# at t = 0 prints no indices.
set -u
wmr="$(realpath "$1")"; src="$(cd "$2" && pwd)"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
run() { "$wmr" "$@" > out 2> err; echo $? > rc; }  # run ARGS...: out, err, rc
rc() { cat rc; }
line="$src/configs/paper/line.yaml"; sine="$src/configs/paper/sine.yaml"
short=(--set time.duration=1)

# -q and -v on every verb, in its --help; -o and -j where the verb has --out and --jobs
for verb in run validate compare sweep merge bench list view; do
  run "$verb" --help
  ok "$verb --help offers -q,--quiet and -v,--verbose" "grep -q -- '-q,--quiet' out && grep -q -- '-v,--verbose' out"
done
for verb in run compare sweep merge; do
  run "$verb" --help
  ok "$verb --help offers -o,--out" "grep -q -- '-o,--out' out"
done
for verb in compare sweep bench; do
  run "$verb" --help
  ok "$verb --help offers -j,--jobs" "grep -q -- '-j,--jobs' out"
done
run run "$line" "${short[@]}" -o r1 -q
ok "run -o -q: exit 0, the directory written, nothing printed" "[ \$(rc) = 0 ] && [ -s r1/metrics.json ] && [ ! -s out ] && [ ! -s err ]"
run run "$line" "${short[@]}" -o r2 -v
ok "run -v prints every index" "[ \$(rc) = 0 ] && grep -q 'iae' out && grep -q 'chattering' out"
run run "$line" "${short[@]}" -o r3 -q -v
ok "-q with -v is a usage error" "[ \$(rc) = 2 ] && grep -q 'excludes' err && [ ! -e r3 ]"
run validate "$line" -q
ok "validate -q: exit 0, nothing printed" "[ \$(rc) = 0 ] && [ ! -s out ]"
run validate "$line" -q --print
ok "validate -q --print still prints the scenario" "[ \$(rc) = 0 ] && grep -q '^name: .paper-line.' out"

# lists: comma- or space-separated, ending at an option or a scenario file
run compare "$line" --controllers hsmc kanayama "$sine" --plants analytic -o c1 -j 2 "${short[@]}"
ok "compare --controllers hsmc kanayama CONFIG: two controllers, two scenarios" \
  "[ \$(rc) = 0 ] && [ -d c1/paper-line/analytic/kanayama ] && [ -d c1/paper-sine/analytic/hsmc ] && [ \$(ls c1/paper-line/analytic | wc -l) = 2 ]"
run compare "$line" --plants analytic --controllers hsmc,kanayama abhsmc -o c2 -q "${short[@]}"
ok "commas and spaces mixed; -q prints no table" \
  "[ \$(rc) = 0 ] && [ \$(ls c2/paper-line/analytic | wc -l) = 3 ] && [ ! -s out ] && [ ! -s err ]"
run compare --controllers=hsmc kanayama "$line" --plants analytic -o c3 "${short[@]}"
ok "--controllers=NAME NAME CONFIG" "[ \$(rc) = 0 ] && [ \$(ls c3/paper-line/analytic | wc -l) = 2 ]"
run compare "$line" --controllers hsmc nope "$sine" -o c4
ok "an unknown name in a space-separated list is named with the valid ones" \
  "[ \$(rc) = 2 ] && grep -q \"unknown controller 'nope' (valid: ahftsmc, \" err && [ ! -e c4 ]"
run sweep "$src/configs/sweeps/paper-robustness.yaml" --draws 1 --controllers hsmc kanayama --plants analytic -o s1 -q
ok "sweep --controllers hsmc kanayama" "[ \$(rc) = 0 ] && [ \$(wc -l < s1/results.jsonl) = 2 ]"

# every unknown name lists the valid ones
run compare "$line" --controllers nope -o c5
ok "compare --controllers nope" "[ \$(rc) = 2 ] && grep -q \"unknown controller 'nope' (valid: .*hsmc\" err"
run compare "$line" --video-for nope -o c5
ok "compare --video-for nope" "[ \$(rc) = 2 ] && grep -q \"unknown controller 'nope' (valid: .*hsmc\" err"
run sweep "$src/configs/sweeps/paper-robustness.yaml" --plants nope -o s2
ok "sweep --plants nope" "[ \$(rc) = 2 ] && grep -q \"unknown or unavailable plant 'nope' (valid: analytic, mujoco)\" err"
printf 'name: t\nbase: %s\ndraws: 1\ncontrollers: [nope]\n' "$line" > badc.yaml
run sweep badc.yaml -o s3
ok "a sweep file's unknown controller" "[ \$(rc) = 2 ] && grep -q \"badc.yaml:4: controllers: unknown controller 'nope' (valid: .*hsmc\" err"
run view "$line" --controller nope
ok "view --controller nope" "[ \$(rc) = 2 ] && grep -q \"unknown controller 'nope' (valid: .*hsmc\" err"
run nope
ok "an unknown verb lists the verbs" "[ \$(rc) = 2 ] && grep -q \"unknown verb 'nope' (valid: run, validate, compare, bench, sweep, merge, list, view)\" err"

# one exit-code rule: a failed run is exit 1 in run, compare and sweep
run run "$line" --set initial.x=40 -o f1
ok "run failed at t = 0: exit 1, no indices printed" \
  "[ \$(rc) = 1 ] && grep -q 'no indices' out && ! grep -q 'rmse' out && grep -q 'stopped at t = 0 s' err"
run compare "$line" --controllers hsmc --plants analytic --set initial.x=40 -o f2
ok "compare with a failed run: exit 1" "[ \$(rc) = 1 ] && grep -q 'stopped at t = 0' err"
printf 'name: fails\nbase: %s\ndraws: 4\nseed: 1\nplants: [analytic]\ncontrollers: [hsmc]\n' "$line" > failing.yaml
printf 'sets: [limits.max_position_error=0.15, time.duration=1]\nvary:\n  - {key: initial.x, uniform: [0, 0.3], mode: offset}\n' >> failing.yaml
run sweep failing.yaml -o f3
failed=$(grep -c '"complete":false' f3/results.jsonl)
ok "sweep with failed runs: exit 1, the count said ($failed of 4 failed)" \
  "[ \$(rc) = 1 ] && [ $failed -gt 0 ] && [ $failed -lt 4 ] && grep -q \"$failed of 4 runs failed\" err"
run sweep failing.yaml -o f3
ok "the same sweep resumed (nothing left to run): still exit 1" "[ \$(rc) = 1 ] && grep -q '4 already done' out"
run merge f3 -o f4
ok "merge of a sweep with failed runs: exit 0 (merge runs nothing)" "[ \$(rc) = 0 ] && [ -s f4/results.jsonl ]"
run compare "$line" --controllers hsmc --plants analytic --set time.duration=abc -o f5
ok "a usage error: exit 2, nothing written" "[ \$(rc) = 2 ] && [ ! -e f5 ]"

# wmr list: every plant.* key of a scenario belongs to a plant
run list --json
ok "every plant key is listed by a plant (mujoco has wheel_friction and caster_rolling)" "/usr/bin/python3 -c \"
import json, sys
j = json.load(open('out'))
listed = {k for p in j['plants'] for k in p['keys']}
keys = [k['key'] for k in j['scenario'] if k['key'].startswith('plant.')]
mujoco = next(p['keys'] for p in j['plants'] if p['name'] == 'mujoco')
sys.exit(not (keys and set(keys) <= listed and {'plant.wheel_friction', 'plant.caster_rolling'} <= set(mujoco)))\""
run list
ok "wmr list names them too" "grep -q 'plant.wheel_friction, plant.caster_rolling' out"

echo "cli_conventions: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
