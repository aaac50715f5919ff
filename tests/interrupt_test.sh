#!/usr/bin/env bash
# SIGINT / SIGTERM mid-run and mid-compare: no half-written file. The interrupted run is
# written complete-but-marked-incomplete (atomically), finished runs stay complete, exit 128+sig.
set -u
wmr="$1"; src="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
line="$src/configs/paper/line.yaml"; sine="$src/configs/paper/sine.yaml"
json() { /usr/bin/python3 -c "import json,sys; j=json.load(open('$1')); print(j$2)"; }
# waits (up to 40 s) until the command writing NAME has its staging folder: it is past loading
# and validation (a signal before that ends it at once, writing nothing)
started() { for _ in $(seq 1 800); do [ -n "$(ls -A "$tmp" | grep "^\.$1\.partial-")" ] && return; sleep 0.05; done; }

for sig in INT TERM; do
  want=$([ $sig = INT ] && echo 130 || echo 143)
  "$wmr" run "$line" --plant mujoco --set time.duration=3000 --out "$tmp/run-$sig" --quiet 2> "$tmp/err" &
  pid=$!; started "run-$sig"; sleep 1; kill -$sig $pid; wait $pid; rc=$?  # under way, long before the end
  ok "run SIG$sig exits $want (got $rc)" "[ $rc -eq $want ]"
  ok "run SIG$sig: metrics.json marks it incomplete" "[ \"\$(json $tmp/run-$sig/metrics.json \"['complete']\")\" = False ]"
  ok "run SIG$sig: failure says interrupted" "json $tmp/run-$sig/metrics.json \"['failure']\" | grep -q interrupted"
  rows=$(($(wc -l < "$tmp/run-$sig/timeseries.csv") - 1))
  ok "run SIG$sig: time series up to the stop ($rows rows)" "[ $rows -gt 10 ]"
  ok "run SIG$sig: all three files" "[ -s $tmp/run-$sig/scenario.yaml ]"
done
ok "no staging folders left" "[ -z \"\$(ls -A $tmp | grep partial)\" ]"

# compare: one short run per scenario finishes, the long ones are interrupted
"$wmr" compare "$line" "$sine" --controllers hsmc,ahftsmc --plants analytic,mujoco --jobs 2 \
  --set time.duration=2000 --out "$tmp/cmp" > /dev/null 2> "$tmp/err" &
pid=$!; started cmp; sleep 2; kill -INT $pid; wait $pid; rc=$?
ok "compare SIGINT exits 130 (got $rc)" "[ $rc -eq 130 ]"
ok "compare wrote its table" "[ -s $tmp/cmp/table.md ] && [ -s $tmp/cmp/table.csv ]"
ok "table says interrupted" "grep -q interrupted $tmp/cmp/table.csv"
for d in $(find "$tmp/cmp" -name metrics.json -printf '%h\n'); do
  ok "run dir $d complete with all files" "[ -s $d/timeseries.csv ] && [ -s $d/scenario.yaml ]"
done
ok "compare left no staging folders" "[ -z \"\$(find $tmp -name '*partial*')\" ]"

# compare with videos, interrupted: every run that started has its directory (marked
# incomplete when it was cut short), and no video of an interrupted run
"$wmr" compare "$sine" --controllers ahftsmc,hsmc --plants mujoco --video-for ahftsmc,hsmc --jobs 2 \
  --set time.duration=2000 --out "$tmp/vcmp" > /dev/null 2> "$tmp/err" &
pid=$!
# interrupt once both runs are under way (their time series appear in the staging folder)
for _ in $(seq 1 200); do
  [ "$(ls "$tmp"/.vcmp.partial-*/paper-sine/mujoco/*/timeseries.csv 2>/dev/null | wc -l)" -eq 2 ] && break; sleep 0.05
done
sleep 0.5; kill -INT $pid; wait $pid; rc=$?
ok "compare --video-for SIGINT exits 130 (got $rc)" "[ $rc -eq 130 ]"
for c in ahftsmc hsmc; do
  d="$tmp/vcmp/paper-sine/mujoco/$c"
  ok "interrupted video run $c has its directory" "[ -s $d/metrics.json ] && [ -s $d/timeseries.csv ] && [ -s $d/scenario.yaml ]"
  ok "interrupted video run $c is marked incomplete" "[ \"\$(json $d/metrics.json \"['complete']\")\" = False ]"
  ok "interrupted video run $c has no video" "[ -z \"\$(ls $d | grep mp4)\" ]"
done

# bench stops between measurements; no JSON then
"$wmr" bench --quick --json "$tmp/b.json" > /dev/null 2>&1 &
pid=$!; sleep 1; kill -INT $pid; wait $pid; rc=$?
ok "bench SIGINT exits 130 (got $rc)" "[ $rc -eq 130 ] && [ ! -e $tmp/b.json ]"

# a run with video, interrupted: no video file
"$wmr" run "$sine" --plant mujoco --video "$tmp/v.mp4" --set time.duration=3000 --out "$tmp/vrun" --quiet 2> "$tmp/err" &
pid=$!; started vrun; sleep 1.5; kill -INT $pid; wait $pid; rc=$?
ok "video run SIGINT exits 130 (got $rc)" "[ $rc -eq 130 ]"
ok "no video and no partial video" "[ ! -e $tmp/v.mp4 ] && [ -z \"\$(ls -A $tmp | grep partial)\" ]"
ok "video run still wrote its results" "[ -s $tmp/vrun/metrics.json ]"

# a second Ctrl-C ends the process at once: still no temporary video left behind
"$wmr" run "$sine" --plant mujoco --video "$tmp/v2.mp4" --set time.duration=3000 --out "$tmp/vrun2" --quiet 2> "$tmp/err" &
pid=$!
for _ in $(seq 1 200); do [ -n "$(ls -A "$tmp" | grep '^\.v2\.mp4\.partial')" ] && break; sleep 0.05; done
sleep 1; kill -INT $pid; kill -INT $pid; wait $pid; rc=$?
ok "video run, two SIGINTs: exit 130 (got $rc)" "[ $rc -eq 130 ]"
ok "video run, two SIGINTs: no temporary video" "[ -z \"\$(ls -A $tmp | grep '^\\.v2')\" ] && [ ! -e $tmp/v2.mp4 ]"

# a signal during the work before a run (here the validation of 30000 waypoints, a second or
# more of parsing) ends the process at once: nothing written, no run started. The signal is sent
# while the command has no staging folder yet (it is still loading); the old behaviour went on
# to run and wrote a directory.
/usr/bin/python3 -c "
print('name: many-waypoints\nreference:\n  type: waypoints\n  speed: 0.25\n  points:')
for i in range(30000): print('    - [%d, %d]' % (i, i % 2))" > "$tmp/many.yaml"
for sig in INT TERM; do
  want=$([ $sig = INT ] && echo 130 || echo 143)
  "$wmr" run "$tmp/many.yaml" --out "$tmp/many-$sig" --quiet 2> "$tmp/err" &
  pid=$!; sleep 0.3
  if [ -z "$(ls -A "$tmp" | grep "^\.many-$sig")" ]; then
    kill -$sig $pid; wait $pid; rc=$?
    ok "SIG$sig during validation exits $want (got $rc)" "[ $rc -eq $want ]"
    ok "SIG$sig during validation: nothing written, no run started" \
      "[ ! -e $tmp/many-$sig ] && [ -z \"\$(ls -A $tmp | grep '^\\.many-$sig')\" ]"
  else
    kill -$sig $pid; wait $pid
    echo "note: SIG$sig during validation not checked: the run had started within 0.3 s"
  fi
done

echo "interrupt: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
