#!/usr/bin/env bash
# Installs every Debian 12 package that ridgeline needs to build, test and render.
# Used by the README's two commands and by .ci/run; safe to run again (apt skips what is there).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev
  libpcl-dev
  liboctomap-dev
  libassimp-dev
  libosmesa6-dev libgl-dev
  libpng-dev
  libyaml-cpp-dev
  nlohmann-json3-dev
  libcli11-dev
  libgdal-dev gdal-bin
  libboost-graph-dev
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev
  clang libclang-rt-14-dev clang-format
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
