#!/usr/bin/env bash
# Quick start 2: install what is needed, build with warnings as errors, run
# every test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release -DILLUM_BUILD_TESTS=ON >/dev/null
cmake --build --preset release
ctest --preset release -j "$(nproc)"
