#!/usr/bin/env bash
# Quick start 2: install what is needed, then build and run every test three
# times: optimized with warnings as errors, under AddressSanitizer +
# UndefinedBehaviorSanitizer with ILLUM_ASSERT's checks on (the asan preset
# compiles without NDEBUG, so it also does what a debug build's run did, in
# one build less), and under ThreadSanitizer; then the fuzz
# targets: their regression inputs, then a fixed number of mutations each.
# The sanitizer presets keep line tables only (-g1: file and line in every
# report, a third less compile time than -g) and leave out what adds no
# checked code: the benchmarks, which no test runs, and the library's second
# build with tests/added_light's light type, which proves a build-time
# property the release run already proves.
# (The tsan test preset sets LP_NUM_THREADS=0: the tests' GL oracle, Mesa's
# llvmpipe, then rasterizes on the calling thread. Its own worker threads
# race in Mesa's teardown, a mutex destroyed while a worker holds it, which
# ThreadSanitizer reported once in CI; illum's threads are all still there.
# It also sets MESA_SHADER_CACHE_DISABLE: the shader cache's writer thread,
# which OSMesa starts with each context, raced in the same teardown in a
# later CI run, TextureConformance.MatchesMesa. A third report, in session
# 13, again wholly inside Mesa, is suppressed: tests/sanitizers/tsan.supp.)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc)
for preset in release asan tsan; do
  echo "== $preset build and tests"
  # The release build must build the Python module (tests/python/); the
  # sanitizer presets leave it out (python is not built with their runtimes).
  extra=()
  [ "$preset" = release ] && extra=(-DILLUM_BUILD_PYTHON=ON)
  cmake --preset "$preset" -DILLUM_BUILD_TESTS=ON "${extra[@]}" >/dev/null
  cmake --build --preset "$preset"
  ctest --preset "$preset" -j "$jobs"
done
echo "== the web page in headless Chromium (WebAssembly build, about 3 minutes on 2 cores)"
scripts/web_test.sh
echo "== fuzzing"
scripts/fuzz.sh
