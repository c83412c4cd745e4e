#!/usr/bin/env bash
# Issue 7's scaling target: how much faster 2 threads are than 1 on the
# 1M-triangle scenes. The two counts alternate, ROUNDS times, so that the
# machine's slow and fast minutes fall on both; per scene it prints the
# ratio of the medians of the runs' medians, of their minimums, and each
# round's ratio. Builds the release preset first if needed.
#
#   bench/scaling.sh [--rounds N] [--frames N] [SCENE...]
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=5 frames=5 scenes=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    -*) echo "bench/scaling.sh: unknown option $1" >&2; exit 2 ;;
    *) scenes+=("$1"); shift ;;
  esac
done
[[ ${#scenes[@]} -gt 0 ]] || scenes=(bench/gouraud.json bench/phong.json bench/shadow.json bench/textured.json)

[[ -x build/release/illum ]] || { cmake --preset release >/dev/null && cmake --build build/release --target illum_cli; }

printf '| scene | 1 thread ms | 2 threads ms | median ratio | minimum ratio | per round |\n|---|---|---|---|---|---|\n'
for scene in "${scenes[@]}"; do
  results=()
  for _ in $(seq "$rounds"); do
    for threads in 1 2; do
      out=$(build/release/illum bench "$scene" --frames "$frames" --threads "$threads")
      results+=("$threads $(awk '/^median/{m=$2} /^minimum/{n=$2} END{print m, n}' <<<"$out")")
    done
  done
  printf '%s\n' "${results[@]}" | python3 -c '
import statistics, sys
runs = {1: [], 2: []}
for line in sys.stdin:
    threads, median, minimum = line.split()
    runs[int(threads)].append((float(median), float(minimum)))
m1 = statistics.median(m for m, _ in runs[1]); m2 = statistics.median(m for m, _ in runs[2])
n1 = min(n for _, n in runs[1]); n2 = min(n for _, n in runs[2])
rounds = " ".join(f"{a[0] / b[0]:.2f}" for a, b in zip(runs[1], runs[2]))
print(f"| {sys.argv[1]} | {m1:.1f} | {m2:.1f} | {m1 / m2:.2f} | {n1 / n2:.2f} | {rounds} |")
' "$(basename "$scene" .json)"
done
