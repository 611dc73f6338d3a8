#!/usr/bin/env bash
# Configures (once) and builds handover-studio in build/ with Ninja. Extra arguments go to CMake at
# configure time, e.g. scripts/build.sh -DHS_WERROR=ON.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${HS_BUILD_DIR:-$here/build}
jobs=${HS_JOBS:-$(nproc)}

if [[ ! -f $build/build.ninja || $# -gt 0 ]]; then
  echo "build: configuring $build"
  cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
fi
echo "build: compiling with $jobs jobs"
start=$(date +%s)
cmake --build "$build" -j "$jobs"
echo "build: done in $(( $(date +%s) - start )) s; executable: $build/app/handover-studio"
