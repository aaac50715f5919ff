#!/usr/bin/env bash
# Idempotent set-up: installs the Debian packages the project needs (when missing),
# then configures and builds in Release. Safe to run again; only rebuilds what changed.
#   tools/setup.sh            core + MuJoCo build
#   BUILD_DIR=... tools/setup.sh   choose the build folder (default: build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libmujoco-dev libmujoco-samples libqhull-dev libosmesa6-dev libglfw3-dev xvfb xauth
  libpng-dev ffmpeg python3 python3-matplotlib python3-numpy python3-scipy
  python3-dev pybind11-dev python3-pybind11 python3-pytest
  python3-optuna
  clang valgrind time
  slurm-wlm munge parallel
)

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
