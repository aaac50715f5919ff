#!/usr/bin/env bash
# Set up (the main job's and the test-only packages, build), then run every test through ctest.
#   tools/test.sh              the Release build in build/; the Slurm recipe's test starts a
#                              throw-away Slurm (munged, slurmctld, slurmd) and needs root
#   tools/test.sh --no-slurm   the same without Slurm: not installed, not started (ctest -LE slurm)
#   tools/test.sh --sanitize   the suite again under AddressSanitizer + UBSan (build-sanitize/, clang,
#                              the fuzzers built there too), less the Slurm recipe, the Python-only
#                              checks and the timing and memory measurements (label not_sanitized)
#                              and the zoo's every-controller runs
#   tools/test.sh --fuzz [S]   the scenario and sweep fuzzers for S seconds each (default 60), in the
#                              same build-sanitize/ (built there if --sanitize has not)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
mode="${1:-}"
case "$mode" in
  "")
    tools/setup.sh --tests
    ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"
    ;;
  --no-slurm)
    tools/setup.sh --tests --no-slurm
    ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)" -LE slurm
    ;;
  --sanitize)
    # MuJoCo, Mesa and the other system libraries are not instrumented; leaks they keep for
    # the process lifetime are suppressed in tests/lsan.supp, errors in our code are not.
    # one clang build for both passes: the fuzzers' instrumentation (WMR_FUZZ) beside the sanitizers
    BUILD_DIR=build-sanitize BUILD_TYPE=RelWithDebInfo CMAKE_ARGS="$(tools/fuzz.sh --cmake-args)" tools/setup.sh --tests
    export ASAN_OPTIONS="abort_on_error=0:halt_on_error=1:detect_leaks=1"
    export LSAN_OPTIONS="suppressions=$here/tests/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
    # less the zoo's every-controller runs on each robot (Robots/Zoo.*, a few minutes under ASan):
    # each robot's model is loaded and run under the sanitizers by the OwnRobot and WheelContact tests
    ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -LE "slurm|not_sanitized" -E '^Robots/Zoo\.'

    ;;
  --fuzz)
    tools/fuzz.sh "${2:-60}"
    ;;
  *)
    echo "usage: tools/test.sh [--no-slurm | --sanitize | --fuzz [SECONDS]]" >&2
    exit 2
    ;;
esac
