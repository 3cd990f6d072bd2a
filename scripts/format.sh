#!/usr/bin/env bash
# Formats every C++ file of the repository in place with .clang-format (scripts/test.sh checks it).
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files -z '*.cpp' '*.hpp' '*.h' | xargs -0 clang-format -i
