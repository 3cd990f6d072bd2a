#!/usr/bin/env bash
# The main job: installs the Debian packages, builds, and runs `ridgeline demo` (generated mountain
# terrain, three moving obstacles, chase-camera replay). Results in ./out/demo: open report.html.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build/apps/ridgeline demo --out out/demo
echo "demo: results in out/demo (report.html, summary.png, frames/chase/, grid/, run.json)"
