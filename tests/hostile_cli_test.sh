#!/usr/bin/env bash
# Inputs a hostile user tried that were once accepted silently or answered with a misleading
# message: each is refused with a clear error (exit 2, or 1 for an output that cannot be
# written) before any run, and writes nothing.
set -u
wmr="$1"; src="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
line="$src/configs/paper/line.yaml"
short=(--set time.duration=0.2)

refused() {  # NAME EXIT EXPECTED-MESSAGE COMMAND...
  local name="$1" want="$2" msg="$3"; shift 3
  "$@" > o 2> e; local rc=$?
  ok "$name: exit $want (got $rc)" "[ $rc -eq $want ]"
  ok "$name: says '$msg'" "grep -qF -- \"$msg\" e || { cat e; false; }"
  ok "$name: no JSON library text" "! grep -q 'json.exception' e"
  ok "$name: wrote nothing" "[ -z \"\$(ls -A | grep -av '^[oe]$' | grep -av '^keep')\" ] || { ls -A; false; }"
}

# an option given with an empty value is not an option left out
refused "run --controller ''" 2 "--controller is empty" "$wmr" run "$line" "${short[@]}" --controller "" --out r
refused "run --plant ''" 2 "--plant is empty" "$wmr" run "$line" "${short[@]}" --plant "" --out r
refused "compare --controllers ''" 2 "unknown controller ''" "$wmr" compare "$line" "${short[@]}" --controllers "" --out c

# --video-for a controller that does not run, or without the mujoco plant: refused up front
refused "--video-for a controller not run" 2 "--video-for hsmc: that controller does not run here" \
  "$wmr" compare "$line" "${short[@]}" --controllers ahftsmc --video-for hsmc --out c
refused "--video-for without the mujoco plant" 2 "videos are of mujoco runs" \
  "$wmr" compare "$line" "${short[@]}" --plants analytic --video-for hsmc --out c

# a scenario named like a file compare writes is refused at validation, before any run
printf 'name: table.md\n' > keep-table.yaml
refused "validate a scenario named table.md" 2 "keep-table.yaml:1: name: must not be 'table.md'" "$wmr" validate keep-table.yaml
refused "compare a scenario named table.md" 2 "must not be 'table.md'" "$wmr" compare keep-table.yaml "${short[@]}" --out c

# three configs, one malformed: the name clash names the two that clash
printf 'name: same\n' > keep-a.yaml; printf 'name: [\n' > keep-b.yaml; printf 'name: same\n' > keep-c.yaml
refused "name clash among three configs, one malformed" 2 "keep-c.yaml: name: scenario name 'same' is also the name in keep-a.yaml" \
  "$wmr" compare keep-a.yaml keep-b.yaml keep-c.yaml "${short[@]}" --out c

# standard output that cannot be written is an error, not a success
"$wmr" validate "$line" --print > /dev/full 2> e; rc=$?
ok "validate --print > /dev/full: exit 1 (got $rc)" "[ $rc -eq 1 ] && grep -q 'cannot write the standard output' e"
"$wmr" list --json > /dev/full 2> e; rc=$?
ok "list --json > /dev/full: exit 1 (got $rc)" "[ $rc -eq 1 ]"

# bench --json into a folder that does not exist fails before the minutes of measuring
refused "bench --json into a missing folder" 2 "the folder of --json nofolder/b.json does not exist" \
  "$wmr" bench --json nofolder/b.json

# a folder whose name is not UTF-8: a project error, never the JSON library's
bad="keep-$(printf 'd\377')"
mkdir "$bad" && cp "$src/configs/paper/sine.yaml" "$bad/" &&
  sed "s|^base: .*|base: sine.yaml|" "$src/configs/sweeps/paper-robustness.yaml" > "$bad/sweep.yaml"
refused "a sweep in a non-UTF-8 folder" 2 "base: the path" \
  "$wmr" sweep "$bad/sweep.yaml" --draws 1 --controllers hsmc --plants analytic --out s
ok "... says why" "grep -q 'not valid UTF-8' e"
# a relative model in such a folder: the resolved scenario.yaml could not name it for a replay
cp "$src/models/wmr3.xml" "$src/models/scene.xml" "$bad/"
printf 'name: lat\nplant:\n  type: mujoco\n  model: wmr3.xml\n' > "$bad/lat.yaml"
refused "a model in a non-UTF-8 folder" 2 "plant.model: the path" "$wmr" run "$bad/lat.yaml" "${short[@]}" --out r
ok "... says why" "grep -q 'is not valid UTF-8 (the run.s scenario.yaml records it' e"
rm -rf "$bad"

# absurd magnitudes are refused at validation
refused "initial.theta=1e308" 2 "initial.theta: must be >= -1e+06 and <= 1e+06, got 1e308" \
  "$wmr" run "$line" --set initial.theta=1e308 --out r

# counts are decimal digits, as in a sweep file (CLI11 alone read 010 as 8, 0x10 as 16)
for d in 010 0x10 +5 1e3; do
  refused "sweep --draws $d" 2 "--draws: '$d' is not a whole number written in decimal digits" \
    "$wmr" sweep "$src/configs/sweeps/paper-robustness.yaml" --draws "$d" --out s
done
refused "compare -j 010" 2 "'010' is not a whole number" "$wmr" compare "$line" "${short[@]}" -j 010 --out c

refused "compare --controllers ," 2 "--controllers ',': an empty name" "$wmr" compare "$line" "${short[@]}" --controllers , --out c
refused "compare --controllers hsmc,,kanayama" 2 "an empty name" "$wmr" compare "$line" "${short[@]}" --controllers hsmc,,kanayama --out c
printf 'name: gap-offset.md\n' > keep-gap.yaml
refused "validate a scenario named gap-offset.md" 2 "name: must not be 'gap-offset.md'" "$wmr" validate keep-gap.yaml
# help and version that cannot be written are an I/O error, not a success
if [ -w /dev/full ]; then
  "$wmr" --version > /dev/full 2> e; ok "--version into /dev/full: exit 1" "[ $? -eq 1 ] && grep -q 'cannot write the standard output' e"
  "$wmr" run --help > /dev/full 2> e; ok "run --help into /dev/full: exit 1" "[ $? -eq 1 ]"
fi

echo "hostile_cli: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
