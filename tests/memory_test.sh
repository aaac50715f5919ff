#!/usr/bin/env bash
# A run's memory is bounded by its log chunk, not its length (and a sweep's or a merge's does not
# grow with its draws, below): the peak resident set of a
# 2000 s run of the sine scenario on the analytic plant is within 20 % of the 20 s paper run's
# (the time series streams to disk in chunks of 512 rows; the CSV buffer is flushed at 256 KiB,
# both reached by a 20 s run's 2001 rows). Peak RSS from GNU time.
set -u
wmr="$1"; src="$(cd "$2" && pwd)"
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
# A sweep's memory does not grow with its draws: they are validated, then resolved as they run,
# one at a time (a bit per run is kept). 1000 draws against 100, on runs of a few steps.
printf 'name: mem\nbase: %s\ncontrollers: [hsmc]\nplants: [analytic]\nsets: [time.duration=0.05]\nvary:\n%s\n' \
  "$src/configs/paper/sine.yaml" "  - {key: uncertainty.mass_scale, uniform: [0.7, 1.3]}" > "$tmp/mem.yaml"
sweep_peak() {  # DRAWS -> peak RSS in kB (nothing if the sweep failed)
  /usr/bin/time -f '%M' -o "$tmp/rss" "$wmr" sweep "$tmp/mem.yaml" --draws "$1" --jobs 1 --out "$tmp/sweep-$1" > /dev/null &&
    tail -1 "$tmp/rss"
}
few=$(sweep_peak 100); many=$(sweep_peak 1000)
echo "peak RSS: sweep of 100 draws ${few:-(failed)} kB, of 1000 draws ${many:-(failed)} kB"
/usr/bin/python3 -c "import sys; sys.exit(0 if '$few' and '$many' and $many <= 1.2 * $few else 1)" 2> /dev/null || {
  echo "FAIL a sweep's memory grows with its draws (or a sweep failed)"; fail=$((fail + 1)); }
# A merge's memory does not grow with its runs: each line is checked as it is read and read again
# as the merged file is written, a compact entry a run held, never the lines (about 1 KB each
# here). Shards of 2000 draws against 8000, the same sweep of a few steps a run.
merge_peak() {  # DRAWS -> peak RSS in kB of merging its two shards (nothing if a step failed)
  for k in 0 1; do
    "$wmr" sweep "$tmp/mem.yaml" --draws "$1" --jobs 2 --shard "$k/2" --out "$tmp/merge-$1-$k" --quiet || return
  done
  /usr/bin/time -f '%M' -o "$tmp/rss" "$wmr" merge "$tmp/merge-$1-0" "$tmp/merge-$1-1" --out "$tmp/merged-$1" --quiet &&
    [ "$(wc -l < "$tmp/merged-$1/results.jsonl")" -eq "$1" ] && tail -1 "$tmp/rss"
}
few=$(merge_peak 2000); many=$(merge_peak 8000)
echo "peak RSS: merge of 2000 runs ${few:-(failed)} kB, of 8000 runs ${many:-(failed)} kB"
/usr/bin/python3 -c "import sys; sys.exit(0 if '$few' and '$many' and $many <= 1.2 * $few else 1)" 2> /dev/null || {
  echo "FAIL a merge's memory grows with its runs (or a step failed)"; fail=$((fail + 1)); }
echo "memory: $((4 - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
