#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (packages + build) and opens the studio window on the built-in
# simulator; without a display it runs the simulator headless instead. Arguments go to the window,
# e.g. scripts/run.sh --scenario config/scenarios/task08_early_take.yaml
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh"
exe=${HS_BUILD_DIR:-$here/build}/app/handover-studio
exec "$exe" gui "$@"
