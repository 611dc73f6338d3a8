#!/usr/bin/env bash
# Regenerates the README's pictures with the tool itself: the studio window (under a virtual display)
# and an off-screen snapshot. Needs a build (scripts/build.sh).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe=${HS_BUILD_DIR:-$here/build}/app/handover-studio
out=$here/docs/images
mkdir -p "$out"
"$exe" snapshot --scenario config/scenarios/task02_random_take.yaml --time 3.2 --camera operator --size 1280x720 \
  --out "$out/snapshot_task02.png"
xvfb-run -a -s "-screen 0 1600x900x24" "$exe" gui --scenario config/scenarios/task02_random_take.yaml \
  --width 1600 --height 900 --no-vsync --frames 45 --screenshot "$out/studio.png"
"$exe" sim --scenario config/scenarios/task02_random_take.yaml --duration 3.5 --depth-png "$out/sim_depth_task02.png" >/dev/null
echo "pictures in $out"
