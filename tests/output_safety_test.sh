#!/usr/bin/env bash
# The output contract: no command ever deletes or writes outside its output directory. A tree
# of decoy files surrounds the working directory; every destructive variant of --out (., ..,
# X/.., /, trailing slashes, symlinks, the home directory, a directory wmr did not write, a
# file) is tried with --force on run, compare, sweep and merge; every decoy must survive.
set -u
wmr="$1"; src="$(cd "$2" && pwd)"
tmp="$(mktemp -d)"
# bind mounts made below are undone first, and the clean-up itself never crosses a mount
cleanup() {
  for m in $(awk -v t="$tmp" 'index($5, t) == 1 { print $5 }' /proc/self/mountinfo | sort -r); do umount -l "$m"; done
  chmod -R u+w "$tmp"; rm -rf --one-file-system "$tmp"
}
trap cleanup EXIT
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
line="$src/configs/paper/line.yaml"
short=(--set time.duration=0.2)

root="$tmp/root"
mkdir -p "$root/home" "$root/s/precious" "$root/s/work/sub" "$root/s/mine" "$root/target"
for d in "$root" "$root/home" "$root/s" "$root/s/precious" "$root/s/work" "$root/s/work/sub" "$root/s/mine" "$root/target"; do
  echo "decoy in $d" > "$d/decoy.txt"
done
echo "a user file" > "$root/s/work/notes.txt"
ln -s ../precious "$root/s/work/link"
ln -s "$root/target" "$root/s/work/abslink"
# every decoy, its content, the listings of the directories around the working one, the links
snapshot() {
  (cd "$root" && find . \( -name decoy.txt -o -name notes.txt \) | sort && cat $(find . \( -name decoy.txt -o -name notes.txt \) | sort) &&
   ls -A . home s s/precious s/mine target && readlink s/work/link s/work/abslink) | md5sum
}
before="$(snapshot)"
export HOME="$root/home"
cd "$root/s/work"

refused() {  # NAME EXPECTED-MESSAGE COMMAND...
  local name="$1" msg="$2"; shift 2
  "$@" > "$tmp/o" 2> "$tmp/e"; local rc=$?
  ok "$name: exit 2 (got $rc)" "[ $rc -eq 2 ]"
  ok "$name: says '$msg'" "grep -q -- \"$msg\" $tmp/e || { cat $tmp/e; false; }"
  ok "$name: every decoy intact" "[ \"\$(snapshot)\" = \"$before\" ]"
}

for out in . ./ .. ../ ../.. sub/.. "$root/s/work/" / //; do
  refused "run --out '$out' --force" "current directory or one of its parents\|filesystem root" \
    "$wmr" run "$line" "${short[@]}" --out "$out" --force
  refused "compare --out '$out' --force" "current directory or one of its parents\|filesystem root" \
    "$wmr" compare "$line" --controllers hsmc --plants analytic "${short[@]}" --out "$out" --force
done
refused "run --out HOME --force" "home directory" "$wmr" run "$line" "${short[@]}" --out "$HOME" --force
refused "run --out HOME/.. --force" "home directory\|parents" "$wmr" run "$line" "${short[@]}" --out "$HOME/.." --force
for out in link link/ abslink abslink/; do
  refused "run --out '$out' (a symlink) --force" "symbolic link" "$wmr" run "$line" "${short[@]}" --out "$out" --force
done
refused "run --out ../precious (not written by wmr) --force" "not written by wmr" \
  "$wmr" run "$line" "${short[@]}" --out ../precious --force
refused "compare --out ../precious --force" "not written by wmr" \
  "$wmr" compare "$line" --controllers hsmc --plants analytic "${short[@]}" --out ../precious --force
refused "run --out notes.txt (a file) --force" "not a directory" "$wmr" run "$line" "${short[@]}" --out notes.txt --force
refused "sweep --out ../precious" "not a sweep directory" \
  "$wmr" sweep "$src/configs/sweeps/paper-robustness.yaml" --draws 1 --controllers hsmc --plants analytic --out ../precious
refused "sweep --out ." "current directory" \
  "$wmr" sweep "$src/configs/sweeps/paper-robustness.yaml" --draws 1 --controllers hsmc --plants analytic --out .
refused "bench --json into a directory" "not a regular file" "$wmr" bench --quick --json sub
refused "run --video onto a directory" "not a regular file" \
  "$wmr" run "$line" "${short[@]}" --plant mujoco --video sub --out out-v
refused "run --video onto an existing file" "exists (use --force" \
  "$wmr" run "$line" "${short[@]}" --plant mujoco --video notes.txt --out out-v
ok "refused video run wrote no output directory" "[ ! -e out-v ]"
refused "compare with a controller named twice" "named twice" \
  "$wmr" compare "$line" --controllers hsmc,hsmc --plants analytic "${short[@]}" --out out-c
refused "compare --jobs 100000" "not in range\|100000" \
  "$wmr" compare "$line" --controllers hsmc --plants analytic --jobs 100000 "${short[@]}" --out out-c
ok "no staging folder left by the refusals" "[ -z \"\$(find $root -name '*partial*')\" ]"

# what is allowed: a new directory with a trailing slash; --force onto wmr's own output
"$wmr" run "$line" "${short[@]}" --out out/ --quiet; rc=$?
ok "run --out out/ (trailing slash) writes out (exit $rc)" "[ $rc -eq 0 ] && [ -s out/metrics.json ] && [ -f out/.wmr-output ]"
echo keep > out/extra.txt
"$wmr" run "$line" "${short[@]}" --out out/ --quiet 2> "$tmp/e"; rc=$?
ok "existing output without --force: exit 2" "[ $rc -eq 2 ] && grep -q 'exists (use --force' $tmp/e && [ -f out/extra.txt ]"
"$wmr" run "$line" "${short[@]}" --out out/ --force --quiet; rc=$?
ok "--force replaces wmr's own output (exit $rc)" "[ $rc -eq 0 ] && [ -s out/metrics.json ] && [ ! -e out/extra.txt ]"
mkdir empty
"$wmr" run "$line" "${short[@]}" --out empty --force --quiet; rc=$?
ok "--force onto an empty directory (exit $rc)" "[ $rc -eq 0 ] && [ -s empty/metrics.json ]"
ok "decoys intact after the allowed runs" "[ \"\$(snapshot)\" = \"$before\" ]"

# a staging folder of a dead process (killed mid-run) is cleaned on the next run beside it; one
# without the marker (not ours) is left alone, and so is a finished directory of the user's named
# like a staging folder, with a marker and notes (its name carries no token of ours)
host="$(hostname | cut -c1-64 | tr '/-' '__')"
"$wmr" run "$line" --plant mujoco --set time.duration=60 --out out --force --quiet 2> /dev/null &
pid=$!
for _ in $(seq 1 400); do ls .out.partial-*/.wmr-staging > /dev/null 2>&1 && break; sleep 0.05; done
kill -KILL $pid; wait $pid 2> /dev/null
stale="$(ls -d .out.partial-* 2> /dev/null | head -1)"
mkdir -p ".out.partial-$host-999999998-0"
touch ".out.partial-$host-999999998-0/keep"
"$wmr" run "$line" "${short[@]}" --out ".out.partial-$host-1-0" --quiet
echo "my notes" > ".out.partial-$host-1-0/notes.txt"
"$wmr" run "$line" "${short[@]}" --out out --force --quiet 2> "$tmp/e"
ok "stale staging folder removed and reported" "[ -n '$stale' ] && [ ! -e '$stale' ] && grep -q 'staging folder of process $pid' $tmp/e"
ok "a folder without the marker is not touched" "[ -f .out.partial-$host-999999998-0/keep ]"
ok "a user's directory named like a staging folder is not touched" \
  "[ \"\$(cat .out.partial-$host-1-0/notes.txt)\" = 'my notes' ] && [ -s .out.partial-$host-1-0/metrics.json ]"
"$wmr" run "$line" "${short[@]}" --out out --force --quiet 2> "$tmp/e"
ok "nor by a second run beside it" "[ -f .out.partial-$host-1-0/notes.txt ] && [ ! -s $tmp/e ]"
rm -rf ".out.partial-$host-999999998-0" ".out.partial-$host-1-0"

# a directory that appears at --out while compare runs is not replaced without --force (the run is
# long enough, 40 s simulated, that the directory appears before it ends even on a loaded machine)
"$wmr" compare "$line" --controllers hsmc --plants mujoco --set time.duration=40 --out late > /dev/null 2> "$tmp/e" &
pid=$!
for _ in $(seq 1 100); do [ -n "$(ls -A . | grep '^\.late\.partial')" ] && break; sleep 0.05; done
mkdir late && echo mine > late/mine.txt
wait $pid; rc=$?
ok "compare refuses a directory that appeared meanwhile (exit $rc)" "[ $rc -eq 2 ] && grep -q 'appeared while' $tmp/e"
ok "the directory that appeared is intact" "[ \"\$(cat late/mine.txt)\" = mine ] && [ \$(ls -A late | wc -l) -eq 1 ]"
ok "the new output is kept beside it" "ls -d late.wmr-kept-* > /dev/null 2>&1 && [ -s \$(ls -d late.wmr-kept-* | head -1)/table.md ]"

# a run with video whose directory cannot be committed (one appeared meanwhile) writes no video
"$wmr" run "$line" --plant mujoco --set time.duration=20 --video late2.mp4 --out late2 --quiet 2> "$tmp/e" &
pid=$!
for _ in $(seq 1 100); do [ -n "$(ls -A . | grep '^\.late2\.partial')" ] && break; sleep 0.05; done
mkdir late2 && echo mine > late2/mine.txt
wait $pid; rc=$?
ok "video run refused at commit (exit $rc)" "[ $rc -eq 2 ] && [ \"\$(cat late2/mine.txt)\" = mine ]"
ok "and wrote no video, nor left a temporary one" "[ ! -e late2.mp4 ] && [ -z \"\$(ls -A | grep '^\\.late2\\.mp4')\" ]"

# merge: never into one of its inputs, never over something without --force
sw="$src/configs/sweeps/paper-robustness.yaml"
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --shard 0/2 --out sh0 > /dev/null
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --shard 1/2 --out sh1 > /dev/null
cp sh0/results.jsonl "$tmp/sh0.before"
"$wmr" merge sh0 sh1 --out sh0 2> "$tmp/e"; rc=$?
ok "merge into an input refused (exit $rc)" "[ $rc -eq 2 ] && grep -q overlaps $tmp/e && cmp -s sh0/results.jsonl $tmp/sh0.before"
"$wmr" merge sh0 sh1 --out merged > /dev/null; rc=$?
ok "merge writes (exit $rc)" "[ $rc -eq 0 ] && [ \$(wc -l < merged/results.jsonl) -eq 2 ]"
"$wmr" merge sh0 sh1 --out merged 2> "$tmp/e"; rc=$?
ok "merge over an existing directory without --force refused (exit $rc)" "[ $rc -eq 2 ] && grep -q exists $tmp/e"
"$wmr" merge sh0 sh1 --out merged --force > /dev/null; rc=$?
ok "merge --force replaces its own output (exit $rc)" "[ $rc -eq 0 ]"
/usr/bin/python3 -c "import json; m=json.load(open('sh1/sweep.json')); m['shards']=0; json.dump(m, open('sh1/sweep.json','w'))"
"$wmr" merge sh0 sh1 --out m0 2> "$tmp/e"; rc=$?
ok "merge of a manifest with shards 0 fails cleanly (exit $rc)" "[ $rc -eq 1 ] && grep -q 'out of range' $tmp/e"

# two sweeps on one directory at once: the second is refused
"$wmr" sweep "$sw" --draws 20 --controllers ahftsmc --plants mujoco --jobs 1 --out busy > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do [ -s busy/sweep.json ] && break; sleep 0.05; done
"$wmr" sweep "$sw" --draws 20 --controllers ahftsmc --plants mujoco --jobs 1 --out busy > /dev/null 2> "$tmp/e"; rc=$?
kill -INT $pid 2>/dev/null; wait $pid
ok "a second concurrent sweep is refused (exit $rc)" "[ $rc -eq 2 ] && grep -q 'another wmr sweep' $tmp/e"
ok "no line doubled" "[ \$(sort busy/results.jsonl | uniq -d | wc -l) -eq 0 ]"

# a sweep resumed after its definition changed is refused, naming what differs
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --out def > /dev/null
sed 's/uniform: \[0.7, 1.3\]/uniform: [0.5, 1.5]/' "$sw" > "$tmp/edited.yaml"
sed -i "s|^base: .*|base: $src/configs/paper/sine.yaml|" "$tmp/edited.yaml"
"$wmr" sweep "$tmp/edited.yaml" --draws 2 --controllers hsmc --plants analytic --out def 2> "$tmp/e"; rc=$?
ok "resume after an edit of vary refused (exit $rc)" "[ $rc -eq 2 ] && grep -q 'differs in.*vary' $tmp/e"

# a directory of the user's that merely holds a file named sweep.json is not a sweep of ours:
# refused, nothing written into it, and so never replaceable by a later --force
mkdir notes && echo '{"my": 1}' > notes/sweep.json && echo draft > notes/thesis.txt
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --out notes > /dev/null 2> "$tmp/e"; rc=$?
ok "sweep into a user directory with a sweep.json refused (exit $rc)" "[ $rc -eq 2 ] && grep -q 'not a sweep directory' $tmp/e"
ok "nothing written into it" "[ \$(ls -A notes | wc -l) -eq 2 ]"
"$wmr" run "$line" "${short[@]}" --out notes --force --quiet 2> /dev/null; rc=$?
ok "and --force still refuses it (exit $rc)" "[ $rc -eq 2 ] && [ -f notes/thesis.txt ]"

# links planted inside a sweep directory are never written through
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --out planted > /dev/null
echo precious > "$root/target/results.txt"
rm planted/results.jsonl && ln -s "$root/target/results.txt" planted/results.jsonl
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --out planted > /dev/null 2> "$tmp/e"; rc=$?
ok "a results.jsonl that is a link is refused (exit $rc)" "[ $rc -ne 0 ] && [ \"\$(cat $root/target/results.txt)\" = precious ]"
rm -f "$root/target/results.txt"

# a stray line (a draw the sweep does not have) is never counted
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --shard 0/2 --out st0 > /dev/null
"$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --shard 1/2 --out st1 > /dev/null
sed 's/"draw":0/"draw":99/' st0/results.jsonl >> st0/results.jsonl
"$wmr" merge st0 st1 --out stm 2> "$tmp/e"; rc=$?
ok "merge refuses a line of a draw the sweep does not have (exit $rc)" "[ $rc -eq 1 ] && grep -q 'not a line of this sweep' $tmp/e && [ ! -e stm ]"

# a video inside the directory the run replaces; a video whose folder does not exist
"$wmr" run "$line" "${short[@]}" --plant mujoco --out vin --quiet
"$wmr" run "$line" "${short[@]}" --plant mujoco --out vin --force --video vin/clip.mp4 2> "$tmp/e"; rc=$?
ok "--video inside --out refused (exit $rc)" "[ $rc -eq 2 ] && grep -q 'inside --out' $tmp/e && [ -s vin/metrics.json ]"
"$wmr" run "$line" "${short[@]}" --plant mujoco --out vnf --video nofolder/clip.mp4 2> "$tmp/e"; rc=$?
ok "--video in a missing folder refused before the run (exit $rc)" "[ $rc -eq 2 ] && [ ! -e vnf ]"
echo mine > clip.partial.mp4
"$wmr" run "$line" "${short[@]}" --plant mujoco --out vok --video clip.mp4 --quiet; rc=$?
ok "a video run leaves a user's clip.partial.mp4 alone (exit $rc)" "[ $rc -eq 0 ] && [ -s clip.mp4 ] && [ \"\$(cat clip.partial.mp4)\" = mine ]"
ok "and leaves no temporary video" "[ -z \"\$(ls -A | grep '^\\.clip')\" ]"

# bench --json onto an existing file needs --force
"$wmr" bench --quick --json notes.txt 2> "$tmp/e"; rc=$?
ok "bench --json onto an existing file refused (exit $rc)" "[ $rc -eq 2 ] && [ \"\$(cat notes.txt)\" = 'a user file' ]"

# a live sweep's directory is not replaced by --force
"$wmr" sweep "$sw" --draws 40 --controllers ahftsmc --plants mujoco --jobs 1 --out live > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do [ -s live/sweep.json ] && break; sleep 0.05; done
"$wmr" run "$line" "${short[@]}" --out live --force --quiet 2> "$tmp/e"; rc=$?
kill -INT $pid 2>/dev/null; wait $pid
ok "run --force onto a running sweep refused (exit $rc)" "[ $rc -eq 2 ] && grep -q 'being written by a running wmr' $tmp/e && [ -s live/sweep.json ]"
# --force never reaches into a mount inside the target: a decoy directory bind-mounted into a run,
# a compare and a merged output survives run, compare and merge --force, and each is refused
echo "decoy in mounted" > "$root/target/mounted.txt"
if mkdir -p mnt-probe/in && mount --bind "$root/target" mnt-probe/in 2> "$tmp/e"; then
  umount mnt-probe/in
  "$wmr" run "$line" "${short[@]}" --out mr --quiet
  "$wmr" compare "$line" --controllers hsmc --plants analytic "${short[@]}" --out mc > /dev/null
  "$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --shard 0/2 --out ms0 > /dev/null
  "$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --shard 1/2 --out ms1 > /dev/null
  "$wmr" merge ms0 ms1 --out mm > /dev/null
  for d in mr mc mm mc/line; do mkdir -p "$d/data" && mount --bind "$root/target" "$d/data"; done
  before="$(snapshot)"  # the decoys seen through the mounts count too
  refused "run --force onto a run with a mount inside" "mr/data (a mount point" \
    "$wmr" run "$line" "${short[@]}" --out mr --force
  refused "compare --force onto a compare with mounts inside" "mc/.*data (a mount point" \
    "$wmr" compare "$line" --controllers hsmc --plants analytic "${short[@]}" --out mc --force
  refused "merge --force onto a merge with a mount inside" "mm/data (a mount point" "$wmr" merge ms0 ms1 --out mm --force
  ok "the outputs around the mounts are intact" "[ -s mr/metrics.json ] && [ -s mc/table.md ] && [ -s mm/results.jsonl ]"
  for d in mr mc mm mc/line; do umount "$d/data"; done
  before="$(snapshot)"
else
  echo "SKIP the bind-mount cases: mount --bind is not permitted here ($(head -1 "$tmp/e"))"
fi
rm -rf mnt-probe

# --force replaces only an output of the same kind
refused "run --force onto a sweep directory" "holds a wmr sweep output: --force here replaces only a run output" \
  "$wmr" run "$line" "${short[@]}" --out sh0 --force
refused "merge --force onto a run directory" "holds a wmr run output: --force here replaces only a merge output" \
  "$wmr" merge sh0 sh1 --out out --force
refused "compare --force onto a run directory" "holds a wmr run output" \
  "$wmr" compare "$line" --controllers hsmc --plants analytic "${short[@]}" --out out --force
ok "the sweep and the run are intact" "cmp -s sh0/results.jsonl $tmp/sh0.before && [ -s out/metrics.json ]"

# overlaps are judged component by component: '..s0' is a name inside T, not T's parent
mkdir T && cp -a sh0 "T/..s0" && cp -a sh1 "T/..s1" && touch T/.wmr-output
refused "merge T/..s0 --out T --force (an input inside --out)" "overlaps the input directory" \
  "$wmr" merge "T/..s0" "T/..s1" --out T --force
ok "the input shards inside T survive" "cmp -s T/..s0/results.jsonl $tmp/sh0.before"
refused "merge o1 --out o1/..merged (--out inside an input)" "overlaps the input directory" \
  "$wmr" merge sh0 sh1 --out "sh0/..merged"
ok "nothing written into the input" "[ ! -e sh0/..merged ] && cmp -s sh0/results.jsonl $tmp/sh0.before"
rm -rf T

# a '..' after a name that does not exist names nothing: refused as such, not as the root
refused "run --out 'dir/nonexistent/..'" "nonexistent does not exist, so the '..' after it names nothing" \
  "$wmr" run "$line" "${short[@]}" --out "sub/nonexistent/.."

# a FIFO where wmr's marker or lock file is expected never blocks: refused at once
"$wmr" run "$line" "${short[@]}" --out ff --quiet
mkfifo ff/.wmr-lock
refused "--force onto a run holding a FIFO .wmr-lock" "ff/.wmr-lock (a FIFO)" \
  timeout 20 "$wmr" run "$line" "${short[@]}" --out ff --force
rm ff/.wmr-lock ff/.wmr-output && mkfifo ff/.wmr-output
refused "--force onto a run whose .wmr-output is a FIFO" "not written by wmr" \
  timeout 20 "$wmr" run "$line" "${short[@]}" --out ff --force
rm -rf ff

# a FIFO named sweep.json or results.jsonl never blocks a resumed sweep or a merge
for f in sweep.json results.jsonl; do
  rm -rf "fifo-$f" && cp -a ms0 "fifo-$f" 2> /dev/null || "$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --shard 0/2 --out "fifo-$f" > /dev/null
  rm "fifo-$f/$f" && mkfifo "fifo-$f/$f"
  timeout 20 "$wmr" sweep "$sw" --draws 2 --controllers hsmc --plants analytic --shard 0/2 --out "fifo-$f" > /dev/null 2> "$tmp/e"; rc=$?
  ok "sweep resume onto a FIFO $f fails at once (exit $rc)" "[ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -q '$f: not a regular file (a FIFO)' $tmp/e"
  timeout 20 "$wmr" merge "fifo-$f" sh1 --out "merged-$f" > /dev/null 2> "$tmp/e"; rc=$?
  ok "merge of a shard whose $f is a FIFO fails at once (exit $rc)" "[ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -q '$f: not a regular file (a FIFO)' $tmp/e && [ ! -e merged-$f ]"
  rm -rf "fifo-$f"
done

# an interrupted --force rerun leaves the complete result it was to replace
"$wmr" run "$line" "${short[@]}" --out intr --quiet
cp intr/metrics.json "$tmp/intr.before"
"$wmr" run "$line" --plant mujoco --set time.duration=60 --out intr --force --quiet 2> "$tmp/e" &
pid=$!
for _ in $(seq 1 400); do [ -s "$(ls -d .intr.partial-* 2> /dev/null | head -1)/timeseries.csv" ] && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
ok "interrupted --force rerun exits 130 (got $rc) and says the old output is kept" \
  "[ $rc -eq 130 ] && grep -q 'intr is left as it was' $tmp/e"
ok "the complete result is in place, and no staging folder is left" \
  "cmp -s intr/metrics.json $tmp/intr.before && [ -z \"\$(ls -A | grep '^\\.intr')\" ]"

# a 200-byte name beside a 64-byte host name fits the staging name (NAME_MAX)
long="$(printf 'n%.0s' $(seq 1 200))"
if unshare --uts true 2> /dev/null; then
  unshare --uts sh -c "hostname $(printf 'h%.0s' $(seq 1 64)) && \"$wmr\" run \"$line\" ${short[*]} --out $long --quiet" 2> "$tmp/e"; rc=$?
  ok "a 200-byte --out on a 64-byte host name (exit $rc)" "[ $rc -eq 0 ] && [ -s $long/metrics.json ] || { cat $tmp/e; false; }"
else
  "$wmr" run "$line" "${short[@]}" --out "$long" --quiet 2> "$tmp/e"; rc=$?
  ok "a 200-byte --out (exit $rc; no UTS namespace for a long host name here)" "[ $rc -eq 0 ] && [ -s $long/metrics.json ]"
fi
rm -rf "$long"

ok "decoys intact at the end" "[ \"\$(snapshot)\" = \"$before\" ]"

echo "output_safety: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
