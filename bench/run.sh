#!/usr/bin/env bash
# Issue 7's suite, each scene rendered by illum and by Mesa's llvmpipe in the
# same process (bench/versus_llvmpipe.cpp), at 2 threads and at 1, printed
# as a table. llvmpipe's time is that of the fastest of several programs
# timed in the same run (the "program" column). Issue 17's yardstick check:
# for gouraud, the chosen program must stay within 1.3x of the minimal
# unrolled GLSL program (bench/minimal_gouraud.h) timed alongside it, or the
# run fails. Builds the release preset first if needed.
#
#   bench/run.sh [--frames N] [--threads "2 1"] [--only REGEX] [--images DIR]
set -euo pipefail
cd "$(dirname "$0")/.."

frames=5 threads="2 1" only="" images=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --frames) frames="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --images) images="$2"; shift 2 ;;
    *) echo "bench/run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

[[ -x build/release/bench/versus_llvmpipe ]] || {
  cmake --preset release >/dev/null && cmake --build build/release --target versus_llvmpipe illum_cli
}

# The scaling rows: `phong` with other triangle counts and image sizes,
# written beside the build (the texture paths of the suite stay in bench/).
scaled=build/bench-scenes
mkdir -p "$scaled"
python3 - "$scaled" <<'PY'
import json, sys
out = sys.argv[1]
phong = json.load(open("bench/phong.json"))
for name, segments, rings in [("10k", 100, 50), ("100k", 316, 158), ("1M", 1000, 500), ("4M", 2000, 1000)]:
    scene = json.loads(json.dumps(phong))
    scene["objects"][0].update(segments=segments, rings=rings)
    json.dump(scene, open(f"{out}/phong_{name}.json", "w"), indent=1)
PY

rows=()
add() { rows+=("$1|$2|${3:-}"); }  # name|scene|size
for s in gouraud phong shadow fill textured; do add "$s" "bench/$s.json"; done
for n in 10k 100k 1M 4M; do add "phong_$n" "$scaled/phong_$n.json"; done
add "phong_640x480" bench/phong.json "640 480"
add "phong_3840x2160" bench/phong.json "3840 2160"

status=0 checks=()
printf '| scene | threads | illum ms | llvmpipe ms | program | ratio | PSNR dB |\n|---|---|---|---|---|---|---|\n'
for row in "${rows[@]}"; do
  IFS='|' read -r name scene size <<<"$row"
  [[ -n "$only" && ! "$name" =~ $only ]] && continue
  extra=()
  if [[ -n "$size" ]]; then read -r w h <<<"$size"; extra+=(--width "$w" --height "$h"); fi
  if [[ -n "$images" ]]; then mkdir -p "$images/$name"; extra+=(--images "$images/$name"); fi
  [[ "$name" == gouraud ]] && extra+=(--yardstick)
  for t in $threads; do
    out=$(${VERSUS:-build/release/bench/versus_llvmpipe} "$scene" --threads "$t" --frames "$frames" "${extra[@]}") ||
      status=1
    line=$(head -n 1 <<<"$out")
    while read -r check; do checks+=("$name, $t threads: $check"); done < <(grep '^yardstick' <<<"$out" || true)
    # "... illum A ms (min ..), llvmpipe B ms (min ..), ratio R, PSNR P dB ..."
    illum=$(sed -E 's/.*illum ([0-9.]+) ms.*/\1/' <<<"$line")
    gl=$(sed -E 's/.*llvmpipe ([0-9.]+) ms.*/\1/' <<<"$line")
    program=$(sed -E 's/.* by ([a-z-]+), ratio.*/\1/' <<<"$line")
    ratio=$(sed -E 's/.*ratio ([0-9.]+),.*/\1/' <<<"$line")
    psnr=$(sed -E 's/.*PSNR ([0-9.]+) dB.*/\1/' <<<"$line")
    agree=$(sed -E 's/.*: (agree|DISAGREE)$/\1/' <<<"$line")
    printf '| %s | %s | %s | %s | %s | %s | %s %s |\n' "$name" "$t" "$illum" "$gl" "$program" "$ratio" "$psnr" "$agree"
  done
done
for check in "${checks[@]}"; do echo "$check"; done
exit $status
