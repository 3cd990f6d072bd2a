#!/usr/bin/env bash
# The main job: installs the Debian packages, builds, and runs every stage of ridgeline on data
# that ships with the project. Outputs go to ./out (see README.md, "What the main job does").
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
rl=build/apps/ridgeline
mkdir -p out
$rl bench paper --out out/paper
$rl plan --map data/maps/pass.yaml --start 2,2 --goal 78,48 --prune --robot-radius 0.75 \
  --json out/plan.json --image out/plan.png
$rl grid --input data/terrain/mountain_80m.las --cell 0.5 --vehicle data/terrain/vehicle.yaml --out out/terrain
$rl simulate data/scenes/fig7_dynamic.yaml --out out/run
$rl render out/run --camera chase --every 5 --out out/run/frames
echo "demo: results in out/ (paper/, plan.png, terrain/, run/, run/frames/)"
