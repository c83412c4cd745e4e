#!/usr/bin/env bash
# The web page's tests in Debian's headless Chromium (tests/web/): builds
# build/web (scripts/web.sh), installs playwright-core from its lock file
# (no browser download: the tests drive /usr/bin/chromium), and runs them
# against the native build/release/illum, which must be built.
#   scripts/web_test.sh [--screenshot FILE]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/web.sh
(cd tests/web && npm ci --no-audit --no-fund --prefer-offline >/dev/null)
ILLUM_BIN="${ILLUM_BIN:-build/release/illum}" node tests/web/web_test.mjs "$@"
