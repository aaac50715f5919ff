#!/usr/bin/env bash
# A model file that is briefly away (moved and back, truncated and rewritten as an editor or
# `git checkout` does) is the environment's doing, never a controller's failure: a 400-run sweep
# records only the controllers' own outcomes (it holds the model it validated), and a compare
# retries the cell. A model gone for good stops the compare with exit 1 naming the file, and
# nothing is written.
set -u
wmr="$1"; src="$(cd "$2" && pwd)"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
cp "$src/models/scene.xml" "$src/models/wmr3.xml" "$tmp/"
model="$tmp/scene.xml"
# waits (polling) until a file or folder matching the pattern exists
await() { for _ in $(seq 1200); do compgen -G "$1" > /dev/null && return 0; sleep 0.02; done; return 1; }
# away for a second, then truncated and rewritten
flicker() {
  mv "$model" "$tmp/away.xml"; sleep 1; mv "$tmp/away.xml" "$model"
  cp "$tmp/wmr3.xml" "$tmp/wmr3.bak"; : > "$tmp/wmr3.xml"; sleep 0.5; cat "$tmp/wmr3.bak" > "$tmp/wmr3.xml"
}

cat > "$tmp/flaky.yaml" <<EOF
name: flaky
base: $src/configs/paper/sine.yaml
controllers: [ahftsmc, hsmc]
plants: [mujoco]
draws: 200
seed: 3
sets: [time.duration=4, plant.model=$model]
vary:
  - {key: uncertainty.mass_scale, uniform: [0.9, 1.1]}
EOF
"$wmr" sweep "$tmp/flaky.yaml" --out "$tmp/sw" --jobs 2 > "$tmp/out" 2> "$tmp/err" &
pid=$!
await "$tmp/sw/results.jsonl"
flicker
during=$(wc -l < "$tmp/sw/results.jsonl")
kill -0 $pid 2> /dev/null; running=$?
wait $pid; rc=$?
ok "the sweep was still running when the model was back ($during of 400 lines then)" "[ $running -eq 0 ] && [ $during -lt 400 ]"
ok "sweep exits 0 (got $rc)" "[ $rc -eq 0 ]"
ok "sweep: 400 lines" "[ \$(wc -l < $tmp/sw/results.jsonl) -eq 400 ]"
ok "sweep: no run recorded as failed" "! grep -q '\"complete\":false' $tmp/sw/results.jsonl && grep -q '(0 failed)' $tmp/out"
ok "sweep: the tables count no failure" "[ \$(grep -c '| 200 | 0 % |' $tmp/sw/table.md) -eq 2 ]"

# a sweep holds the model it validated: moved away for good once the sweep runs, every run still
# runs on it (the lines are those of the undisturbed sweep: draw i depends on (seed, i) alone)
sed 's/^draws: 200/draws: 20/' "$tmp/flaky.yaml" > "$tmp/held.yaml"
"$wmr" sweep "$tmp/held.yaml" --out "$tmp/held" --jobs 1 > "$tmp/out" 2> "$tmp/err" &
pid=$!
await "$tmp/held/results.jsonl"
mv "$model" "$tmp/away.xml"
wait $pid; rc=$?
ok "a sweep whose model is moved away for good completes on the model it validated (exit $rc)" \
  "[ $rc -eq 0 ] && [ \$(wc -l < $tmp/held/results.jsonl) -eq 40 ] && cmp -s <(sort $tmp/held/results.jsonl) <(grep -E '\"draw\":1?[0-9],' $tmp/sw/results.jsonl | sort)"
"$wmr" sweep "$tmp/held.yaml" --out "$tmp/held" > /dev/null 2> "$tmp/err"; rc=$?
ok "its resume with the model gone is a configuration error (exit $rc)" "[ $rc -eq 2 ] && grep -qF '$model' $tmp/err"
mv "$tmp/away.xml" "$model"
sed -i 's/<\/mujoco>/<!-- edited --><\/mujoco>/' "$tmp/wmr3.xml"
"$wmr" sweep "$tmp/held.yaml" --out "$tmp/held" > /dev/null 2> "$tmp/err"; rc=$?
ok "its resume after the model was edited is refused (exit $rc)" "[ $rc -eq 2 ] && grep -q 'differs in models_fnv1a64' $tmp/err"
cp "$tmp/wmr3.bak" "$tmp/wmr3.xml"
# shards run before and after the model was edited do not merge
sed 's/^draws: 200/draws: 2/' "$tmp/flaky.yaml" > "$tmp/two.yaml"
"$wmr" sweep "$tmp/two.yaml" --shard 0/2 --out "$tmp/two0" > /dev/null
sed -i 's/<\/mujoco>/<!-- edited --><\/mujoco>/' "$tmp/wmr3.xml"
"$wmr" sweep "$tmp/two.yaml" --shard 1/2 --out "$tmp/two1" > /dev/null
"$wmr" merge "$tmp/two0" "$tmp/two1" --out "$tmp/two" 2> "$tmp/err"; rc=$?
ok "merge refuses shards run before and after the model was edited (exit $rc)" \
  "[ $rc -ne 0 ] && grep -q 'differs in models_fnv1a64' $tmp/err && [ ! -e $tmp/two ]"
cp "$tmp/wmr3.bak" "$tmp/wmr3.xml"

# compare, one cell at a time: the model away while a cell is about to load it
cmp=(--controllers hsmc,ahftsmc,hfsmac --plants mujoco --jobs 1 --set time.duration=5 --set "plant.model=$model")
"$wmr" compare "$src/configs/paper/sine.yaml" "${cmp[@]}" --out "$tmp/c1" > "$tmp/out" 2> "$tmp/err" &
pid=$!
await "$tmp/.c1.partial-*/*/mujoco/hsmc"
flicker
wait $pid; rc=$?
ok "compare with the model away for a second: exit 0 (got $rc)" "[ $rc -eq 0 ]"
ok "compare: every run complete" "grep -q '(3 complete, 0 failed)' $tmp/out && ! grep -q 'not run' $tmp/c1/table.md"

"$wmr" compare "$src/configs/paper/sine.yaml" "${cmp[@]}" --out "$tmp/c2" > "$tmp/out" 2> "$tmp/err" &
pid=$!
await "$tmp/.c2.partial-*/*/mujoco/hsmc"
mv "$model" "$tmp/away.xml"
wait $pid; rc=$?
mv "$tmp/away.xml" "$model"
ok "compare with the model gone: exit 1 (got $rc)" "[ $rc -eq 1 ]"
ok "compare with the model gone: the cause and the file are named" "grep -q 'cannot open the model' $tmp/err && grep -qF '$model' $tmp/err && grep -q 'trying again' $tmp/err"
ok "compare with the model gone: nothing written, no staging folder left" "[ ! -e $tmp/c2 ] && [ -z \"\$(compgen -G '$tmp/.c2.*')\" ]"
echo "model_away: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
