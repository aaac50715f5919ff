#!/usr/bin/env bash
# Set-up in two layers (tools/setup.sh): the main job's packages alone for tools/run.sh, the
# test-only ones added by --tests (tools/test.sh), Slurm left out by --no-slurm; and the build
# configures without the test-only packages (no GoogleTest, no Google Benchmark: no tests).
set -u
src="$(cd "$1" && pwd)"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
test_only=(libgtest-dev googletest libbenchmark-dev python3-pytest xvfb clang valgrind parallel chromium slurm-wlm munge)
"$src/tools/setup.sh" --list > "$tmp/main"
"$src/tools/setup.sh" --tests --list > "$tmp/tests"
"$src/tools/setup.sh" --tests --no-slurm --list > "$tmp/noslurm"
for p in "${test_only[@]}"; do
  ok "$p is not a main-job package" "! grep -qx '$p' '$tmp/main'"
  ok "--tests installs $p" "grep -qx '$p' '$tmp/tests'"
done
ok "the main job's packages are in the test layer too" "[ -z \"\$(comm -23 <(sort '$tmp/main') <(sort '$tmp/tests'))\" ]"
ok "--no-slurm leaves out slurm-wlm and munge only" \
  "[ \"\$(comm -23 <(sort '$tmp/tests') <(sort '$tmp/noslurm') | xargs)\" = 'munge slurm-wlm' ]"
ok "tools/run.sh sets up the main job only" "grep -qx 'tools/setup.sh' '$src/tools/run.sh' && ! grep -q 'setup.sh --tests' '$src/tools/run.sh'"
ok "tools/test.sh sets up the tests" "grep -q 'tools/setup.sh --tests' '$src/tools/test.sh'"
# configure as on a machine without GoogleTest and Google Benchmark
cmake -S "$src" -B "$tmp/b" -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON \
  > "$tmp/cmake.log" 2>&1
rc=$?
ok "the build configures without the test-only libraries" "[ $rc -eq 0 ] || { cat '$tmp/cmake.log'; false; }"
ok "... and then has no tests" "grep -q 'GoogleTest not found: no tests built' '$tmp/cmake.log' && [ ! -e '$tmp/b/tests' ]"
echo "setup_layers: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
