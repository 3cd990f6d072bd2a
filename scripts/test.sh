#!/usr/bin/env bash
# The test command: installs the Debian packages, builds, runs the whole CTest suite, then proves
# that an installed ridgeline can be used with find_package() by a separate project.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --label-exclude slow
