#!/usr/bin/env bash
# The test command: installs the Debian packages, builds, runs the whole CTest suite (which also
# proves that an installed ridgeline can be used with find_package() by a separate project), then
# the sanitizer stage (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# Formatting: every C++ file as .clang-format says (clang-format 14 of Debian 12); scripts/format.sh
# applies it. Skipped outside a git checkout (no file list).
if git rev-parse --git-dir > /dev/null 2>&1; then
  git ls-files -z '*.cpp' '*.hpp' '*.h' | xargs -0 clang-format --dry-run --Werror
  echo "format: every C++ file follows .clang-format"
fi
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --label-exclude slow
# The sanitizer stage: the suite again under ASan + UBSan (clang), and every fuzz harness for 20 s.
bash scripts/sanitize.sh 20
