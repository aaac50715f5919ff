#!/usr/bin/env bash
# Idempotent set-up: installs the Debian packages the project needs (when missing),
# then configures and builds in Release. Safe to run again; only rebuilds what changed.
#   tools/setup.sh                     the main job's packages (build, MuJoCo, rendering, Python
#                                      plotting and statistics), then the build: what tools/run.sh needs
#   tools/setup.sh --tests             also the test-only packages (tools/test.sh): GoogleTest,
#                                      Google Benchmark, pytest, Xvfb, clang, valgrind, GNU parallel,
#                                      Slurm and munge
#   tools/setup.sh --tests --no-slurm  the test-only packages but Slurm and munge
#   tools/setup.sh [--tests ...] --list   the packages, one a line; nothing installed or built
#   BUILD_DIR=... tools/setup.sh       choose the build folder (default: build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

tests=0 slurm=1 list=0
for arg in "$@"; do
  case "$arg" in
    --tests) tests=1 ;;
    --no-slurm) slurm=0 ;;
    --list) list=1 ;;  # print the packages this call would install, one a line, and stop
    *) echo "usage: tools/setup.sh [--tests [--no-slurm]] [--list]" >&2; exit 2 ;;
  esac
done

# the main job: build, MuJoCo, rendering (OSMesa, ffmpeg), the viewer (GLFW), Ipopt (the mpc
# controller's solver), the Python module
# and the report's plotting and statistics; `time` is GNU time, which `wmr bench` reads memory from
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libmujoco-dev libmujoco-samples libqhull-dev libtinyxml2-dev libosmesa6-dev libglfw3-dev
  coinor-libipopt-dev
  libpng-dev ffmpeg python3 python3-matplotlib python3-numpy python3-scipy python3-statsmodels python3-pandas
  python3-dev pybind11-dev python3-pybind11 python3-optuna python3-yaml
  time
)
# the tests only: GoogleTest and Google Benchmark, pytest, a display for the viewer's tests,
# the fuzzer's clang, valgrind, GNU parallel for the recipe test, the notebook's kernel, a
# second locale for the Python module's number formatting, a browser for the leaderboard page's
test_packages=(
  libgtest-dev libgmock-dev googletest libbenchmark-dev python3-pytest
  python3-nbclient python3-ipykernel locales
  xvfb xauth clang valgrind parallel chromium
)
# the Slurm recipe's test: a throw-away single-node Slurm
slurm_packages=(slurm-wlm munge)
if [ "$tests" = 1 ]; then
  packages+=("${test_packages[@]}")
  [ "$slurm" = 1 ] && packages+=("${slurm_packages[@]}")
fi
if [ "$list" = 1 ]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build="${BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"$(nproc)" ${WMR_SETUP_TARGET:+--target "$WMR_SETUP_TARGET"}
