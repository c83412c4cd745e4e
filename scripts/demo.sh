#!/usr/bin/env bash
# Quick start 1: install what is needed, build, render the demo to demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release -DILLUM_BUILD_TESTS=OFF >/dev/null
cmake --build --preset release
./build/release/illum render -o demo.png
echo "wrote demo.png"
