#!/usr/bin/env bash
# The main job: installs the Debian packages, builds, and runs ridgeline on data that ships with
# the project. Outputs go to ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
build/apps/ridgeline bench paper --out out/paper
build/apps/ridgeline plan --map data/maps/pass.yaml --start 2,2 --goal 78,48 --prune --robot-radius 0.75 \
  --json out/plan.json --image out/plan.png
echo "demo: figures and tables in out/ (out/plan.png, out/paper/)"
