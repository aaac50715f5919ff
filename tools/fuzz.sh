#!/usr/bin/env bash
# Fuzz the scenario loader, then the sweep files' vary and sets, each for a fixed budget:
# tools/fuzz.sh [SECONDS] (default 60 each). The build is build-sanitize/, the sanitizer pass's
# (tools/test.sh --sanitize builds both there: one clang build, not two); --cmake-args prints its
# configuration.
# Seeds: every scenario in configs/, the bad-config corpus and the kept regressions; for sweeps,
# configs/sweeps/ and tests/bad_sweeps/. A crash leaves its input in build-sanitize/crashes/; copy it
# to tests/fuzz/regressions/ once fixed.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
cmake_args="-DWMR_SANITIZE=ON -DWMR_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++"
if [ "${1:-}" = "--cmake-args" ]; then echo "$cmake_args"; exit 0; fi
seconds="${1:-60}"
command -v clang++ >/dev/null || { echo "fuzz: clang++ is needed (apt-get install clang)" >&2; exit 2; }
BUILD_DIR=build-sanitize BUILD_TYPE=RelWithDebInfo CMAKE_ARGS="$cmake_args" \
  WMR_SETUP_TARGET=scenario_fuzz tools/setup.sh --tests --no-slurm
cmake --build build-sanitize --target sweep_fuzz -j"$(nproc)"
build=build-sanitize
corpus="$(mktemp -d)"; trap 'rm -rf "$corpus"' EXIT
mkdir "$corpus/scenarios" "$corpus/sweeps"
cp configs/paper/*.yaml configs/examples/*.yaml tests/bad_configs/*.yaml "$corpus/scenarios"/
cp tests/fuzz/regressions/* "$corpus/scenarios"/ 2>/dev/null || true
cp configs/sweeps/*.yaml tests/bad_sweeps/*.yaml "$corpus/sweeps"/
mkdir -p "$build/crashes"
for target in scenario sweep; do
  "$build/tests/fuzz/${target}_fuzz" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$build/crashes/" "$corpus/${target}s" 2>&1 | tail -n 12
  echo "fuzz: ${target} files, no crash in ${seconds} s"
done
