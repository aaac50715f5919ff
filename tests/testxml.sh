#!/usr/bin/env bash
# mujoco-testxml on every model: it must load without an error or warning (the tool itself
# exits 0 either way, so its output and MuJoCo's log file are checked).
set -u
src="$(cd "$1" && pwd)"; tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
cd "$tmp"
for f in "$src"/models/*.xml "$src"/models/robots/*.xml "$src"/tests/models/*.xml; do
  n=$((n + 1))
  out="$(mujoco-testxml "$f" 2>&1)"
  if ! grep -q "Comparison of original and saved model" <<<"$out" || grep -qiE "error|warning" <<<"$out" || [ -e MUJOCO_LOG.TXT ]; then
    echo "FAIL $f:"; echo "$out"; [ -e MUJOCO_LOG.TXT ] && cat MUJOCO_LOG.TXT; rm -f MUJOCO_LOG.TXT
    fail=$((fail + 1))
  fi
done
echo "testxml: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
