#!/usr/bin/env bash
# Renders a fixed set of images and prints each one's SHA-256: the check that
# a change meant to keep the pictures leaves every one of them byte for byte
# as it was. Run it before and after, and diff the two listings:
#   scripts/render_checksums.sh build/release/illum > before.txt
# Covers every conformance scene under each shading model, the benchmark
# scenes at 480x270, 4 and 16 samples, glTF and OBJ models from Debian's
# assimp-testmodels, the demo and the gallery's plates. Images are kept in
# $OUT (default build/checksums) to look at.
set -euo pipefail
cd "$(dirname "$0")/.."
illum=${1:-build/release/illum}
out=${OUT:-build/checksums}
models=/usr/share/assimp/models
rm -rf "$out"
mkdir -p "$out"
render() {  # name, then illum render's arguments
  local name=$1
  shift
  "$illum" render "$@" --threads 2 -o "$out/$name.png" >/dev/null
}
for scene in tests/conformance/*.json tests/conformance/*/*.json; do
  base=$(echo "${scene#tests/conformance/}" | tr / _)
  for shading in flat gouraud phong; do
    render "${base%.json}-$shading" "$scene" --shading "$shading"
  done
done
for scene in gouraud phong shadow fill textured; do
  render "bench-$scene" "bench/$scene.json" --width 480 --height 270
done
render phong-4x bench/phong.json --width 480 --height 270 --samples 4
render shadow-16x tests/conformance/shadows/spot.json --samples 16
render demo
render morphcube "$models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf" --width 320 --height 240
# The Khronos sample models beside the project, where they are.
samples=../shared/realworld/gltf-sample-models
if [ -d "$samples" ]; then
  for model in DamagedHelmet NormalTangentMirrorTest Avocado BoxVertexColors; do
    render "$model" "$(ls "$samples/$model"/glTF*/*.gl[tb]* | grep -v Draco | head -1)" --width 320 --height 240
  done
fi
render boxtextured "$models/glTF2/BoxTextured-glTF/BoxTextured.gltf" --width 320 --height 240
render spider "$models/OBJ/spider.obj" --width 320 --height 240
render box-obj "$models/OBJ/box.obj" --width 320 --height 240 --shading flat
"$illum" gallery -o "$out/gallery" --threads 2 >/dev/null
(cd "$out" && find . -name '*.png' | sort | xargs sha256sum)
