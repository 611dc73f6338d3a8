#!/usr/bin/env bash
# One setup path for a fresh Debian 12 machine: install the Debian packages handover-studio needs
# (idempotent, non-interactive), then configure and build. Usage: scripts/setup.sh [--no-build]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev liburdfdom-dev liborocos-kdl-dev libkdl-parser-dev libfcl-dev libompl-dev
  libpcl-dev libopencv-dev libopencv-contrib-dev libassimp-dev
  libimgui-dev libglfw3-dev libosmesa6-dev
  libpaho-mqtt-dev libpaho-mqttpp-dev mosquitto mosquitto-clients openssl
  nlohmann-json3-dev libcli11-dev libspdlog-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  librosbag-storage-dev libstd-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev libtrajectory-msgs-dev
  libtf2-msgs-dev libroscpp-dev ros-core
  python3-rosbag python3-rospy python3-sensor-msgs python3-geometry-msgs python3-trajectory-msgs python3-tf2-msgs
  xvfb xauth
  chromium
)
# Node.js and npm for the web client (mr_bridge/web_client); the machine's own when it has them
# (Debian's npm conflicts with a Node.js that bundles npm)
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

sudo_cmd=()
[[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)

if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} Debian packages already installed"
fi

# the web client's npm packages (three, mqtt; playwright-core for its test, driving Debian's
# chromium: no browser download) exactly as the lock file says; skipped when node_modules already
# matches the lock (npm writes node_modules/.package-lock.json on every install)
web="$here/mr_bridge/web_client"
node_major=$(node -p 'process.versions.node.split(".")[0]' 2>/dev/null || echo 0)
((node_major >= 20)) || echo "setup: warning: Node.js $(node --version 2>/dev/null || echo missing) is older than 20 (playwright-core needs 20)" >&2
if [[ -f $web/node_modules/.package-lock.json ]] &&
   node -e '
     const fs = require("fs"), [lock, installed] = process.argv.slice(1).map((f) => JSON.parse(fs.readFileSync(f, "utf8")).packages);
     const want = Object.entries(lock).filter(([k]) => k !== "");
     process.exit(want.every(([k, v]) => installed[k] && installed[k].version === v.version && installed[k].integrity === v.integrity) &&
                  Object.keys(installed).length === want.length ? 0 : 1);' \
     "$web/package-lock.json" "$web/node_modules/.package-lock.json"; then
  echo "setup: web client packages up to date"
else
  echo "setup: installing the web client's npm packages (npm ci in mr_bridge/web_client)"
  (cd "$web" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
fi

[[ ${1:-} == --no-build ]] && exit 0
"$here/scripts/build.sh"
