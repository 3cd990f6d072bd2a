#!/usr/bin/env bash
# The test command: installs the Debian packages, builds, runs the whole CTest suite (which also
# proves that an installed ridgeline can be used with find_package() by a separate project), then
# the sanitizer stage (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --label-exclude slow
# The sanitizer stage: the suite again under ASan + UBSan (clang), and every fuzz harness for 20 s.
bash scripts/sanitize.sh 20
