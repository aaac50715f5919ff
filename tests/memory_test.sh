#!/usr/bin/env bash
# A run's memory is bounded by its log chunk, not its length: the peak resident set of a
# 2000 s run of the sine scenario on the analytic plant is within 20 % of the 20 s paper run's
# (the time series streams to disk in chunks of 512 rows; the CSV buffer is flushed at 256 KiB,
# both reached by a 20 s run's 2001 rows). Peak RSS from GNU time.
set -u
wmr="$1"; src="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
# under AddressSanitizer, freed memory waits in a quarantine (256 MB by default) before reuse:
# that would measure the sanitizer, not the run
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0:thread_local_quarantine_size_kb=0"
peak() {  # DURATION -> peak RSS in kB
  /usr/bin/time -f '%M' -o "$tmp/rss" "$wmr" run "$src/configs/paper/sine.yaml" --set time.duration="$1" \
    --out "$tmp/run-$1" --quiet || { echo "FAIL run of $1 s"; exit 1; }
  cat "$tmp/rss"
}
short=$(peak 20); long=$(peak 2000)
rows=$(($(wc -l < "$tmp/run-2000/timeseries.csv") - 1))
echo "peak RSS: 20 s run $short kB, 2000 s run $long kB ($rows rows logged)"
fail=0
[ "$rows" -eq 200001 ] || { echo "FAIL the 2000 s run logged $rows rows, want 200001"; fail=$((fail + 1)); }
/usr/bin/python3 -c "import sys; sys.exit(0 if $long <= 1.2 * $short else 1)" || {
  echo "FAIL peak memory grows with the run: $long kB > 1.2 x $short kB"; fail=$((fail + 1)); }
echo "memory: $((2 - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
