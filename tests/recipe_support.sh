# Shared by tests/parallel_test.sh and tests/slurm_test.sh: the sweep recipes of docs/sweeps.md, run as
# written, must give the unsharded sweep's table and JSON lines byte for byte.
# Sourced with $wmr (the binary), $src (the source tree) and $tmp (a scratch folder) set.

# The recipe's command lines: the indented block of docs/sweeps.md that starts with the comment
# line "# NAME:", without comments and the line that sets $sweep and $n (the test sets them).
recipe() {
  awk -v head="    # $1:" '
    index($0, head) == 1 { on = 1; next }
    on && /^$/ { exit }
    on { sub(/^    /, ""); if ($0 !~ /^#/ && $0 !~ /^sweep=/) print }' "$src/docs/sweeps.md"
}

# A workspace laid out like a clone (build/wmr, tools/) with a small sweep file in it, and the
# unsharded sweep of that file in $tmp/ws/all.
setup_workspace() {
  mkdir -p "$tmp/ws/build"
  ln -s "$wmr" "$tmp/ws/build/wmr"
  ln -s "$src/tools" "$tmp/ws/tools"
  ln -s "$src/configs" "$tmp/ws/configs"  # tools/tune.py's tuning suite
  cat > "$tmp/ws/small.yaml" <<YAML
name: small
base: $src/configs/paper/sine.yaml
plants: [analytic]
controllers: [ahftsmc, hsmc]
draws: 8
seed: 17
sets: [time.duration=4]
vary:
  - {key: uncertainty.mass_scale, uniform: [0.7, 1.3]}
  - {key: initial.x, uniform: [-0.1, 0.1], mode: offset}
YAML
  # one job: lines in draw, plant, controller order, the order merge writes
  "$wmr" sweep "$tmp/ws/small.yaml" --jobs 1 --out "$tmp/ws/all" > /dev/null
}

# Byte comparison of a merged sweep with the unsharded one; prints FAIL lines, returns 1 on any.
same_as_unsharded() {
  local merged="$1" bad=0
  [ "$(wc -l < "$tmp/ws/all/results.jsonl")" -eq 16 ] || { echo "FAIL unsharded sweep has not 16 lines"; bad=1; }
  for f in results.jsonl table.csv table.md; do
    cmp -s "$tmp/ws/all/$f" "$merged/$f" || { echo "FAIL merged $f differs from the unsharded sweep's"; bad=1; }
  done
  return $bad
}
