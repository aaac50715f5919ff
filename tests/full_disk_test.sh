#!/usr/bin/env bash
# A full disk: every write error is reported with its cause, nothing half-written is left, and
# compare never counts a run whose directory could not be written as complete. Needs a small
# tmpfs (root); skipped, and says so, where mounting is not allowed.
set -u
wmr="$1"; src="$2"
tmp="$(mktemp -d)"; mnt="$tmp/disk"; mkdir "$mnt"
trap 'umount "$mnt" 2>/dev/null; rm -rf "$tmp"' EXIT
if ! mount -t tmpfs -o size=400k tmpfs "$mnt" 2>/dev/null; then
  echo "full_disk: skipped (cannot mount a tmpfs here)"; exit 0
fi
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
line="$src/configs/paper/line.yaml"

"$wmr" run "$line" --set time.duration=20 --set time.log_period=0.001 --out "$mnt/run" --quiet 2> "$tmp/e"; rc=$?
ok "run on a full disk: exit 1 (got $rc)" "[ $rc -eq 1 ]"
ok "run on a full disk: the cause is named" "grep -q 'No space left on device' $tmp/e"
ok "run on a full disk: no output directory, no staging folder" "[ -z \"\$(ls -A $mnt)\" ]"

"$wmr" compare "$line" --controllers hsmc,ahftsmc --plants analytic --set time.log_period=0.001 --out "$mnt/cmp" \
  > "$tmp/o" 2> "$tmp/e"; rc=$?
ok "compare on a full disk: not exit 0 (got $rc)" "[ $rc -ne 0 ]"
ok "compare on a full disk: no run claimed complete" "! grep -q '(2 complete' $tmp/o"
ok "compare on a full disk: the cause is named" "grep -q 'No space left on device' $tmp/e"
ok "compare on a full disk: no staging folder, no half-written run" \
  "[ -z \"\$(find $mnt -name '*partial*' -o -name timeseries.csv -o -name '*.tmp-*')\" ]"

echo "full_disk: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
