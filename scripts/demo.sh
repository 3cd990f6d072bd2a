#!/usr/bin/env bash
# The main job: installs the Debian packages, builds, and runs ridgeline on data that ships with
# the project. Outputs go to ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
build/apps/ridgeline bench paper --out out/paper
