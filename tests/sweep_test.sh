#!/usr/bin/env bash
# wmr sweep / merge: sharded-then-merged equals unsharded bit for bit; a resumed sweep
# completes without repeating finished runs; a draw reproduced alone with `wmr run` equals its
# line; bad sweep files and bad draws are configuration errors; controllers.*.KEY expands to
# every controller with KEY, and resume and merge refuse a sweep expanded over another list.
set -u
wmr="$1"; src="$(cd "$2" && pwd)"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
sw="$src/configs/sweeps/paper-robustness.yaml"
small=(--draws 6 --controllers ahftsmc,hsmc --plants analytic)

"$wmr" sweep "$sw" "${small[@]}" --out "$tmp/all" > /dev/null
ok "unsharded sweep wrote 12 lines" "[ \$(wc -l < $tmp/all/results.jsonl) -eq 12 ]"
for k in 0 1 2; do "$wmr" sweep "$sw" "${small[@]}" --shard $k/3 --out "$tmp/s$k" > /dev/null; done
"$wmr" merge "$tmp/s0" "$tmp/s1" "$tmp/s2" --out "$tmp/merged" > /dev/null
ok "merge exits 0" "[ $? -eq 0 ]"
ok "sharded then merged equals unsharded, line for line" "cmp -s <(sort $tmp/all/results.jsonl) <(sort $tmp/merged/results.jsonl)"
ok "merged table equals unsharded table" "cmp -s $tmp/all/table.csv $tmp/merged/table.csv"
"$wmr" merge "$tmp/s0" "$tmp/s1" --out "$tmp/m2" 2> "$tmp/err"
ok "merge with a shard missing fails" "[ $? -eq 1 ] && grep -q missing $tmp/err && [ ! -e $tmp/m2/results.jsonl ]"
"$wmr" merge "$tmp/s0" "$tmp/s0" "$tmp/s1" "$tmp/s2" --out "$tmp/m3" 2> "$tmp/err"
ok "merge with a shard twice fails" "[ $? -eq 1 ] && grep -q twice $tmp/err"
cp -r "$tmp/s1" "$tmp/s1dup"; head -1 "$tmp/s1/results.jsonl" >> "$tmp/s1dup/results.jsonl"
"$wmr" merge "$tmp/s0" "$tmp/s1dup" "$tmp/s2" --out "$tmp/m4" 2> "$tmp/err"
ok "merge with a doubled line fails" "[ $? -eq 1 ] && grep -q doubled $tmp/err"

# a draw alone
line="$(sed -n 3p "$tmp/all/results.jsonl")"
args="$(/usr/bin/python3 -c "import json,sys; j=json.loads(sys.argv[1]); print(' '.join(['--controller', j['controller'], '--plant', j['plant']] + [x for s in j['sets'] for x in ('--set', s)]))" "$line")"
"$wmr" run "$src/configs/paper/sine.yaml" $args --out "$tmp/alone" --quiet
ok "a draw reproduced alone equals its line" "/usr/bin/python3 -c \"
import json,sys
line = json.loads(sys.argv[1]); m = json.load(open('$tmp/alone/metrics.json'))
sys.exit(any(line['axes'][a][k] != m['axes'][a][k] for a in ('x','y','theta') for k in ('rmse','ise','max_abs','settling_time')))\" '$line'"

# resume after an interrupt (MuJoCo runs are slow enough to stop mid-sweep)
res=(--draws 40 --controllers ahftsmc,hfsmac --plants mujoco --jobs 2 --out "$tmp/res")
"$wmr" sweep "$sw" "${res[@]}" > /dev/null 2>&1 &
pid=$!
# interrupt once some runs are done (poll: machines and sanitizer builds differ in speed)
for _ in $(seq 200); do [ -s "$tmp/res/results.jsonl" ] && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
ok "interrupted sweep exits 130 (got $rc)" "[ $rc -eq 130 ]"
before=$(wc -l < "$tmp/res/results.jsonl")
cp "$tmp/res/results.jsonl" "$tmp/before.jsonl"
ok "some but not all runs done before the resume ($before of 80)" "[ $before -gt 0 ] && [ $before -lt 80 ]"
"$wmr" sweep "$sw" "${res[@]}" > "$tmp/out"
ok "resumed sweep says what was done" "grep -q \"$before already done\" $tmp/out"
ok "resumed sweep is complete (80 lines)" "[ \$(wc -l < $tmp/res/results.jsonl) -eq 80 ]"
ok "finished lines kept as they were" "cmp -s $tmp/before.jsonl <(head -$before $tmp/res/results.jsonl)"
ok "no run repeated" "[ \$(/usr/bin/python3 -c \"import json; print(len({(j['draw'], j['controller'], j['plant']) for j in map(json.loads, open('$tmp/res/results.jsonl'))}))\") -eq 80 ]"
"$wmr" sweep "$sw" "${small[@]}" --out "$tmp/res" 2> "$tmp/err"
ok "another sweep into the same directory is refused" "[ $? -eq 2 ] && grep -q 'another sweep' $tmp/err"

# one definition: resume and merge refuse a doubled, forged or orphaned line, and an earlier wmr's sweep
cp -r "$tmp/all" "$tmp/dup"; head -1 "$tmp/all/results.jsonl" >> "$tmp/dup/results.jsonl"
"$wmr" sweep "$sw" "${small[@]}" --out "$tmp/dup" > /dev/null 2> "$tmp/err"; rc=$?
ok "resume refuses a doubled line (exit $rc)" "[ $rc -ne 0 ] && grep -q 'is there twice' $tmp/err && [ \$(wc -l < $tmp/dup/results.jsonl) -eq 13 ]"
# a forged copy of a line: other sets, rmse 99
forge() { /usr/bin/python3 -c "
import json, sys
lines = open(sys.argv[1]).read().splitlines()
j = json.loads(lines[2]); j['sets'][0] += '1'; j['axes']['x']['rmse'] = 99
lines[2] = json.dumps(j, separators=(',', ':'))
open(sys.argv[1], 'w').write('\\n'.join(lines) + '\\n')" "$1"; }
cp -r "$tmp/all" "$tmp/forged"; forge "$tmp/forged/results.jsonl"
"$wmr" sweep "$sw" "${small[@]}" --out "$tmp/forged" > /dev/null 2> "$tmp/err"; rc=$?
ok "resume refuses a line whose sets are not its draw's (exit $rc)" "[ $rc -ne 0 ] && grep -q 'results.jsonl:3: .*forged' $tmp/err"
cp -r "$tmp/s1" "$tmp/s1forged"; forge "$tmp/s1forged/results.jsonl"
"$wmr" merge "$tmp/s0" "$tmp/s1forged" "$tmp/s2" --out "$tmp/m5" 2> "$tmp/err"; rc=$?
ok "merge refuses a forged line (exit $rc)" "[ $rc -ne 0 ] && grep -q forged $tmp/err && [ ! -e $tmp/m5 ]"
cp -r "$tmp/all" "$tmp/orphan"; rm "$tmp/orphan/sweep.json"
"$wmr" sweep "$sw" --draws 3 --controllers ahftsmc --plants analytic --out "$tmp/orphan" > /dev/null 2> "$tmp/err"; rc=$?
ok "lines without a sweep.json are refused, not adopted (exit $rc)" "[ $rc -eq 2 ] && grep -q 'no sweep.json' $tmp/err && [ ! -e $tmp/orphan/sweep.json ]"
/usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1])); del m['models_fnv1a64']; json.dump(m, open(sys.argv[1], 'w'), indent=2)" "$tmp/s2/sweep.json"
"$wmr" sweep "$sw" "${small[@]}" --shard 2/3 --out "$tmp/s2" > /dev/null 2> "$tmp/err"; rc=$?
ok "resume refuses a sweep an earlier wmr wrote (exit $rc)" "[ $rc -eq 2 ] && grep -q 'earlier wmr' $tmp/err"
"$wmr" merge "$tmp/s0" "$tmp/s1" "$tmp/s2" --out "$tmp/m6" 2> "$tmp/err"; rc=$?
ok "merge refuses a shard an earlier wmr wrote (exit $rc)" "[ $rc -ne 0 ] && grep -q 'earlier wmr' $tmp/err && [ ! -e $tmp/m6 ]"
# a line that is not its controller's outcome (a run a signal stopped) is run again
cp -r "$tmp/all" "$tmp/stopped"
/usr/bin/python3 -c "
import json, sys
lines = open(sys.argv[1]).read().splitlines()
j = json.loads(lines[4]); j['complete'] = False; j['failure'] = 'interrupted by signal 2'
lines[4] = json.dumps(j, separators=(',', ':'))
open(sys.argv[1], 'w').write('\\n'.join(lines) + '\\n')" "$tmp/stopped/results.jsonl"
"$wmr" sweep "$sw" "${small[@]}" --out "$tmp/stopped" > "$tmp/out"; rc=$?
ok "resume runs a stopped run's line again (exit $rc)" "[ $rc -eq 0 ] && grep -q '11 already done, 1 run now' $tmp/out && cmp -s <(sort $tmp/all/results.jsonl) <(sort $tmp/stopped/results.jsonl)"
# a sweep's merge, bounded whatever sweep.json claims: 10^7 draws, every controller and plant, no line
mkdir "$tmp/huge" && cp "$tmp/s0/.wmr-output" "$tmp/huge/" && : > "$tmp/huge/results.jsonl"
/usr/bin/python3 -c "
import json, sys
m = json.load(open(sys.argv[1])); m.update(draws=10000000, controllers=sys.argv[3].split(','), plants=['analytic', 'mujoco'], vary=[], sets=[])
json.dump(m, open(sys.argv[2], 'w'))" "$tmp/s0/sweep.json" "$tmp/huge/sweep.json" "$("$wmr" list --json | /usr/bin/python3 -c "import json,sys; print(','.join(c['name'] for c in json.load(sys.stdin)['controllers']))")"
/usr/bin/time -f '%M' -o "$tmp/rss" "$wmr" merge "$tmp/huge" --out "$tmp/m7" 2> "$tmp/err"; rc=$?
ok "merge of a sweep.json claiming 10^7 draws: refused (exit $rc), missing runs counted, at most 10 listed, under 100 MB ($(tail -1 $tmp/rss) kB)" \
  "[ $rc -eq 1 ] && grep -q 'missing (shard 1 of 3, shard 2 of 3, 0/analytic/' $tmp/err && [ \$(grep -o ', ' $tmp/err | wc -l) -le 10 ] && [ \$(tail -1 $tmp/rss) -lt 100000 ]"
/usr/bin/python3 -c "
import json, sys
m = json.load(open(sys.argv[1])); m['controllers'] = ['c%d' % i for i in range(25)]; json.dump(m, open(sys.argv[1], 'w'))" "$tmp/huge/sweep.json"
"$wmr" merge "$tmp/huge" --out "$tmp/m8" 2> "$tmp/err"; rc=$?
ok "merge refuses a sweep.json naming unknown controllers (exit $rc)" "[ $rc -eq 1 ] && grep -q 'must name known controllers' $tmp/err"

# --draws has the file's bounds, said readably
for d in 0 10000001; do
  timeout 60 "$wmr" sweep "$sw" --draws $d --out "$tmp/x0" 2> "$tmp/err"; rc=$?
  ok "--draws $d is a usage error naming the bounds (exit $rc)" "[ $rc -eq 2 ] && grep -q 'not in range 1 to 10000000' $tmp/err && [ \$(wc -c < $tmp/err) -lt 200 ] && [ ! -e $tmp/x0 ]"
done
# Ctrl-C while a million draws are validated stops at once, with nothing written (the timeout is
# a safety net only: a sweep that ignored the signal would validate for an hour)
timeout 120 "$wmr" sweep "$sw" --draws 1000000 --out "$tmp/big" > "$tmp/out" 2>&1 &
pid=$!
sleep 1; kill -INT $pid; wait $pid; rc=$?
ok "Ctrl-C during the draws' validation: exit 130 (got $rc), nothing written" "[ $rc -eq 130 ] && [ ! -e $tmp/big ]"

# bad input
printf 'name: bad\nbase: ../nope.yaml\n' > "$tmp/nobase.yaml"
"$wmr" sweep "$tmp/nobase.yaml" --out "$tmp/x1" 2> "$tmp/err"
ok "missing base is a configuration error" "[ $? -eq 2 ] && grep -q 'nope.yaml' $tmp/err"
printf 'base: %s\nvary:\n  - {key: robot.mass, uniform: [1, 2], spread: 3}\n' "$src/configs/paper/sine.yaml" > "$tmp/badkey.yaml"
"$wmr" sweep "$tmp/badkey.yaml" --out "$tmp/x2" 2> "$tmp/err"
ok "unknown key in a vary item names file, line and key" "[ $? -eq 2 ] && grep -q 'badkey.yaml:3: vary\[0\].spread: unknown key' $tmp/err"
printf 'base: %s\nvary:\n  - {key: robot.mass, uniform: [-2, -1]}\n' "$src/configs/paper/sine.yaml" > "$tmp/baddraw.yaml"
"$wmr" sweep "$tmp/baddraw.yaml" --out "$tmp/x3" 2> "$tmp/err"
ok "a draw that does not validate names the draw and key" "[ $? -eq 2 ] && grep -q 'baddraw.yaml:3: robot.mass: draw 0 (robot.mass=-[0-9.]*): must be > 0' $tmp/err && [ ! -e $tmp/x3 ]"
"$wmr" sweep "$sw" --shard 3/2 --out "$tmp/x4" 2> "$tmp/err"
ok "bad --shard is a usage error" "[ $? -eq 2 ]"

# controllers.*.KEY: every controller that has KEY, in the list's order (as `wmr list --json` says)
read -r -a sign_sets <<< "$(/usr/bin/python3 "$src/tools/wmr_list.py" --wmr "$wmr" --set-for switching.type=sign)"
want="$(printf '%s\n' "${sign_sets[@]}" | sed -n 's/=sign$//p' | paste -sd, -)"
nd=(--draws 32 --controllers hsmc --plants analytic)
"$wmr" sweep "$src/configs/sweeps/noise-delay.yaml" "${nd[@]}" --out "$tmp/nd" > /dev/null
ok "controllers.*.switching.type expands to $want" "[ \"\$(/usr/bin/python3 -c \"import json; print(','.join(json.load(open('$tmp/nd/sweep.json'))['vary'][2]['keys']))\")\" = '$want' ]"
ok "every line sets each expanded key" "/usr/bin/python3 -c \"
import json,sys
want = '$want'.split(',')
sys.exit(not all([s.split('=')[0] for s in json.loads(l)['sets'] if s.split('=')[0] in want] == want for l in open('$tmp/nd/results.jsonl')))\""
# sweep.json stores the expansion: the same sweep spelt out resumes; a changed list is refused
{ printf 'name: glob\nbase: %s\ndraws: 2\ncontrollers: [hsmc]\nplants: [analytic]\nvary:\n' "$src/configs/paper/sine.yaml"
  printf '  - {key: controllers.*.switching.type, choice: [tanh, sign]}\n'; } > "$tmp/glob.yaml"
sed "s/key: controllers.\*.switching.type/keys: [$want]/" "$tmp/glob.yaml" > "$tmp/spelt.yaml"
"$wmr" sweep "$tmp/glob.yaml" --out "$tmp/glob" > /dev/null
"$wmr" sweep "$tmp/spelt.yaml" --out "$tmp/glob" > "$tmp/out"
ok "the expansion spelt out resumes the pattern's sweep" "[ $? -eq 0 ] && grep -q '2 already done, 0 run now' $tmp/out"
/usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1])); m['vary'][0]['keys'].pop(); json.dump(m, open(sys.argv[1], 'w'), indent=2)" "$tmp/glob/sweep.json"
"$wmr" sweep "$tmp/glob.yaml" --out "$tmp/glob" 2> "$tmp/err"
ok "resume refuses a sweep expanded over another controller list" "[ $? -eq 2 ] && grep -q 'differs in vary' $tmp/err"
for k in 0 1; do "$wmr" sweep "$tmp/glob.yaml" --shard $k/2 --out "$tmp/g$k" > /dev/null; done
/usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1])); m['vary'][0]['keys'].pop(); json.dump(m, open(sys.argv[1], 'w'), indent=2)" "$tmp/g1/sweep.json"
"$wmr" merge "$tmp/g0" "$tmp/g1" --out "$tmp/gm" 2> "$tmp/err"
ok "merge refuses shards expanded over different controller lists" "[ $? -ne 0 ] && grep -q 'differs in vary' $tmp/err && [ ! -e $tmp/gm ]"
# levels: a full factorial, every cell the same number of replicates, no generator draw taken
# (the uniform item draws as it would alone); draw_index: a distinct integer per draw
{ printf 'name: lv\nbase: %s\ndraws: 12\ncontrollers: [kanayama]\nplants: [analytic]\nsets: [time.duration=0.5]\nvary:\n' "$src/configs/paper/sine.yaml"
  printf '  - {key: actuation.delay, levels: [0, 0.002]}\n  - {key: sensors.seed, draw_index: 5}\n'
  printf '  - {key: sensors.position_std, levels: [0, 0.001, 0.002]}\n  - {key: initial.x, uniform: [0, 0.1]}\n'; } > "$tmp/lv.yaml"
sed -e '/levels/d' -e '/draw_index/d' "$tmp/lv.yaml" > "$tmp/lv-alone.yaml"
"$wmr" sweep "$tmp/lv.yaml" --out "$tmp/lv" > /dev/null
"$wmr" sweep "$tmp/lv-alone.yaml" --out "$tmp/lv-alone" > /dev/null
ok "levels: each of the 6 cells twice, the first item slowest; draw_index 5 + i" "/usr/bin/python3 -c \"
import json,sys
ls = sorted((json.loads(l) for l in open('$tmp/lv/results.jsonl')), key=lambda j: j['draw'])
sets = [dict(s.split('=', 1) for s in j['sets']) for j in ls]
want = [(d, p) for d in ('0', '0.002') for p in ('0', '0.001', '0.002')] * 2
sys.exit([(s['actuation.delay'], s['sensors.position_std']) for s in sets] != want
         or [s['sensors.seed'] for s in sets] != [str(5 + i) for i in range(12)])\""
ok "levels and draw_index leave the other items' draws as they were" "/usr/bin/python3 -c \"
import json,sys
x = lambda d: sorted((j['draw'], [s for s in j['sets'] if s.startswith('initial.x=')]) for j in map(json.loads, open(d + '/results.jsonl')))
sys.exit(x('$tmp/lv') != x('$tmp/lv-alone'))\""
ok "sweep.json records levels and draw_index" "/usr/bin/python3 -c \"
import json,sys
v = json.load(open('$tmp/lv/sweep.json'))['vary']
sys.exit(v[0].get('levels') != ['0', '0.002'] or v[1].get('draw_index') != 5)\""
"$wmr" sweep "$tmp/lv.yaml" --draws 7 --out "$tmp/lv7" 2> "$tmp/err"
ok "--draws that leaves cells unequal is a usage error" "[ $? -eq 2 ] && grep -q 'whole multiple of the 6 cells' $tmp/err && [ ! -e $tmp/lv7 ]"
# bad wildcards (tests/bad_sweeps/, each with its "# expect:" message): exit 2, nothing written
for f in "$src"/tests/bad_sweeps/*.yaml; do
  expect="$(sed -n 's/^# expect: //p' "$f" | head -1)"
  b="$(basename "$f")"
  "$wmr" sweep "$f" --out "$tmp/bad-$b" 2> "$tmp/err"; rc=$?
  ok "$b: exit 2 (got $rc), '$expect'" "[ $rc -eq 2 ] && grep -qF -- '$f' $tmp/err && grep -qF -- \"\$expect\" $tmp/err && [ ! -e $tmp/bad-$b ]"
done
# an overlay over the base: every draw runs with it, a draw alone with the same overlay equals its
# line, and resuming with another overlay is another sweep (refused)
printf 'time: {duration: 6.0}\ncontrollers:\n  hsmc: {c1: 4.5}\n' > "$tmp/ov.yaml"
printf 'time: {duration: 7.0}\n' > "$tmp/ov2.yaml"
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --overlay "$tmp/ov.yaml" --out "$tmp/ov" > /dev/null
line="$(sed -n 2p "$tmp/ov/results.jsonl")"
args="$(/usr/bin/python3 -c "import json,sys; j=json.loads(sys.argv[1]); print(' '.join(x for s in j['sets'] for x in ('--set', s)))" "$line")"
"$wmr" run "$src/configs/paper/sine.yaml" --controller hsmc --plant analytic --overlay "$tmp/ov.yaml" $args --out "$tmp/ov-alone" --quiet
ok "a draw of an overlaid sweep reproduced alone equals its line" "/usr/bin/python3 -c \"
import json,sys
line = json.loads(sys.argv[1]); m = json.load(open('$tmp/ov-alone/metrics.json'))
sys.exit(abs(m['simulated_time'] - 6.0) > 1e-6 or line['primary'] != m['primary'] or any(line['axes'][a]['rmse'] != m['axes'][a]['rmse'] for a in ('x','y','theta')))\" '$line'"
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --overlay "$tmp/ov2.yaml" --out "$tmp/ov" > /dev/null 2> "$tmp/err"
ok "resume with another overlay refused" "[ $? -eq 2 ]"
# a relative plant.model a sweep file chooses is taken against the sweep file's folder, as its
# base is, not the current folder: run from a folder holding another scene.xml (its robot file
# edited), the sweep still uses the one beside the sweep file (sweep.json's model identities)
mkdir -p "$tmp/rel/sw" "$tmp/rel/cwd"
for d in sw cwd; do cp "$src/models/scene.xml" "$src/models/wmr3.xml" "$tmp/rel/$d/"; done
printf '<!-- another robot of the same name -->\n' >> "$tmp/rel/cwd/wmr3.xml"
printf 'name: rel\nbase: %s\ncontrollers: [hsmc]\nplants: [mujoco]\ndraws: 2\nsets: [time.duration=0.05]\nvary:\n  - {key: plant.model, choice: [scene.xml, ./scene.xml]}\n' \
  "$src/configs/paper/sine.yaml" > "$tmp/rel/sw/rel.yaml"
cp "$tmp/rel/sw/rel.yaml" "$tmp/rel/cwd/rel.yaml"
models() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['models_fnv1a64'])" "$1/sweep.json"; }
(cd "$tmp/rel/cwd" && "$wmr" sweep ../sw/rel.yaml --out "$tmp/rel/from-cwd" --quiet)
(cd "$tmp/rel/sw" && "$wmr" sweep rel.yaml --out "$tmp/rel/from-sw" --quiet)
(cd "$tmp/rel/cwd" && "$wmr" sweep rel.yaml --out "$tmp/rel/cwd-own" --quiet)
ok "a relative plant.model choice follows the sweep file, not the current folder" \
  "[ -s $tmp/rel/from-cwd/sweep.json ] && [ \"\$(models $tmp/rel/from-cwd)\" = \"\$(models $tmp/rel/from-sw)\" ] &&
   [ \"\$(models $tmp/rel/from-cwd)\" != \"\$(models $tmp/rel/cwd-own)\" ] && grep -q 'plant.model=\.\./sw/' $tmp/rel/from-cwd/results.jsonl"
printf 'name: mixed\nbase: %s\nplants: [mujoco]\nvary:\n  - {keys: [plant.model, description], choice: [scene.xml]}\n' \
  "$src/configs/paper/sine.yaml" > "$tmp/rel/sw/mixed.yaml"
"$wmr" sweep "$tmp/rel/sw/mixed.yaml" --out "$tmp/rel/mixed" > /dev/null 2> "$tmp/err"
ok "one choice for plant.model and another key is refused" "[ $? -eq 2 ] && grep -q 'mixed.yaml:5: vary.0.: one value for a file path' $tmp/err"
echo "sweep: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
