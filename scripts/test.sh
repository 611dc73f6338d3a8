#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (packages), builds with warnings as errors, and runs the whole
# test suite. This is the README's test command and what CI runs.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${HS_BUILD_DIR:-$here/build}

"$here/scripts/setup.sh" --no-build
"$here/scripts/build.sh" -DHS_WERROR=ON
echo "test: running the suite"
start=$(date +%s)
ctest --test-dir "$build" -j "${HS_JOBS:-$(nproc)}" --output-on-failure --timeout 600 "$@"
echo "test: all passed in $(( $(date +%s) - start )) s"
