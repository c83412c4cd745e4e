#!/usr/bin/env bash
# The lecture in the browser (issue 21): the library compiled with
# Emscripten (Debian's emscripten) into build/web/, beside the page.
#   scripts/web.sh                build build/wasm (emcmake, ILLUM_WEB) and
#                                 assemble build/web/
#   scripts/web.sh --serve PORT   serve build/web/ on 127.0.0.1:PORT with the
#                                 COOP/COEP headers that WebAssembly threads
#                                 (SharedArrayBuffer) need
# Two modules from one compile: with WebAssembly threads (for a cross-origin
# isolated page) and without (for one that is not); ILLUM_WEB_THREADS=OFF
# builds the second alone.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "${1:-}" = --serve ]; then
  port="${2:?usage: scripts/web.sh --serve PORT}"
  exec python3 scripts/web_server.py build/web "$port"
fi

# Debian's emscripten runs its JavaScript tools with Node.js modules from
# /usr/share/nodejs, where Debian's node does not look by itself.
export NODE_PATH="${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs"
command -v emcmake >/dev/null || { echo "web.sh: emcmake not found (apt install emscripten)" >&2; exit 1; }

jobs="${ILLUM_WEB_JOBS:-$(nproc)}"
emcmake cmake -S . -B build/wasm -G Ninja -DCMAKE_BUILD_TYPE=Release -DILLUM_WEB=ON \
  -DILLUM_WEB_THREADS="${ILLUM_WEB_THREADS:-ON}" -DILLUM_WERROR=ON -DILLUM_BUILD_TESTS=OFF \
  -DILLUM_BUILD_PYTHON=OFF >/dev/null
cmake --build build/wasm -j "$jobs"

out=build/web
rm -rf "$out"
mkdir -p "$out/scenes"
cp build/wasm/web/illum_single.js build/wasm/web/illum_single.wasm "$out/"
if [ "${ILLUM_WEB_THREADS:-ON}" = ON ]; then
  cp build/wasm/web/illum.js build/wasm/web/illum.wasm build/wasm/web/illum.worker.js "$out/"
fi
cp web/index.html web/page.js web/render_worker.js web/offline_worker.js web/equation.js web/presets.js web/style.css \
  "$out/"
mkdir -p "$out/textures"
cp bench/textures/bricks.png "$out/textures/"
# The lecture's scenes that need no file beside them: the conformance
# scenes (each a figure of the lecture's models) and the demo, all parsed
# by the module as the command line parses them.
for scene in tests/conformance/*.json tests/conformance/shadows/*.json; do
  name=$(basename "$scene")
  [ "$(basename "$(dirname "$scene")")" = shadows ] && name="shadows_$name"
  grep -q '"\(mesh\|texture\|bump\|normal_map\|map\)"' "$scene" || cp "$scene" "$out/scenes/$name"
done
scenes=$(cd "$out/scenes" && ls *.json)
echo "$scenes" | python3 -c 'import json,sys; print(json.dumps([l.strip() for l in sys.stdin]))' \
  > "$out/scenes/index.json"
echo "web.sh: built $out ($(du -sh "$out" | cut -f1))"
