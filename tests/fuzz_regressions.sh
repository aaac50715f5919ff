#!/usr/bin/env bash
# Inputs kept from fuzzing (tests/fuzz/regressions/): the loader must answer each with exit 0
# or 2, never a crash, a hang or another code.
set -u
wmr="$1"; dir="$2"; fail=0; n=0
for f in "$dir"/*; do
  n=$((n + 1))
  timeout 20 "$wmr" validate "$f" > /dev/null 2>&1; rc=$?
  if [ $rc -ne 0 ] && [ $rc -ne 2 ]; then echo "FAIL $f: exit $rc"; fail=$((fail + 1)); fi
done
echo "fuzz_regressions: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
