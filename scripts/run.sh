#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (packages + build) and runs handover-studio on the built-in
# simulator. Arguments go to the run, e.g. scripts/run.sh --scenario config/scenarios/task08_early_take.yaml
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh"
exe=${HS_BUILD_DIR:-$here/build}/app/handover-studio
exec "$exe" sim --scenario config/scenarios/task01_random_give.yaml "$@"
