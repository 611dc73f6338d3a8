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
  libpaho-mqtt-dev libpaho-mqttpp-dev mosquitto mosquitto-clients
  nlohmann-json3-dev libcli11-dev libspdlog-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth
)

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

[[ ${1:-} == --no-build ]] && exit 0
"$here/scripts/build.sh"
