#!/usr/bin/env bash
# The libFuzzer targets (fuzz/): build them with clang 14, ASan and UBSan;
# replay every input in fuzz/regressions/<target>/ (inputs that once failed);
# then fuzz each target from seed corpora taken from the tests and Debian's
# assimp-testmodels. Any crash, leak, sanitizer report or hang (a unit over
# 60 s) fails the script, and libFuzzer leaves the input in build/fuzz/findings/.
#
# By default each target runs a fixed number of mutations from a fixed seed, so
# that CI executes the same inputs every time: what passes here passes there.
# Slow units are not reported: speed is the benchmark's business, not a test's.
# FUZZ_SECONDS=N explores instead: N seconds per target from a random seed.
set -euo pipefail
cd "$(dirname "$0")/.."
models=/usr/share/assimp/models
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target fuzz_scene fuzz_obj fuzz_gltf fuzz_gltf_instancing fuzz_image fuzz_ply
bin=build/fuzz/fuzz
work=build/fuzz/corpus
findings=build/fuzz/findings
rm -rf "$work" "$findings"
mkdir -p "$findings"

# Seed corpus of each target: small files only, so that runs stay fast.
seed() {  # target, then files
  local target=$1
  shift
  mkdir -p "$work/$target"
  for f in "$@"; do
    [ -f "$f" ] && [ "$(stat -c %s "$f")" -le 65536 ] && cp "$f" "$work/$target/$(echo "$f" | md5sum | cut -c1-12)"
  done
  return 0
}
seed scene tests/conformance/*.json tests/conformance/*/*.json fuzz/seeds/scene/*
seed obj "$models"/OBJ/*.obj fuzz/seeds/obj/*
seed gltf $(find "$models/glTF2" -name '*.gltf' -o -name '*.glb') fuzz/seeds/gltf/*
# Programs that fuzz_gltf_instancing builds a glTF from (fuzz/make_instancing_seeds.py).
seed gltf_instancing fuzz/seeds/gltf_instancing/*
seed ply "$models"/PLY/* "$models"/STL/*.stl "$models"/STL/*.STL fuzz/seeds/ply/*
seed image fuzz/seeds/image/* tests/conformance/textures/*.png $(find "$models" -iname '*.png' -o -iname '*.jpg' | head -40)

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Mutations per target: about a minute each on this project's 2-core machines.
declare -A runs=([scene]=300000 [obj]=60000 [gltf]=12000 [gltf_instancing]=4000 [image]=40000 [ply]=50000)

fuzz_target() {  # target: its regression inputs, then its mutations
  local target=$1
  local regressions=(fuzz/regressions/$target/*)
  if [ -e "${regressions[0]}" ]; then
    echo "== fuzz_$target: ${#regressions[@]} regression inputs"
    "$bin/fuzz_$target" -rss_limit_mb=2048 -timeout=60 "${regressions[@]}" >"$logs/$target.replay" 2>&1 ||
      { tail -n 20 "$logs/$target.replay"; echo "fuzz_$target failed on a regression input" >&2; return 1; }
    tail -n 3 "$logs/$target.replay"
  fi
  local budget
  if [ -n "${FUZZ_SECONDS:-}" ]; then
    budget=(-max_total_time="$FUZZ_SECONDS")
  else
    budget=(-seed=1 -runs="${runs[$target]}")
  fi
  echo "== fuzz_$target: ${budget[*]} from $(ls "$work/$target" | wc -l) seeds"
  "$bin/fuzz_$target" "${budget[@]}" -timeout=60 -report_slow_units=100000 \
    -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$findings/$target-" "$work/$target" 2>&1 |
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|==|SUMMARY|.*ERROR)" || true
  # libFuzzer's exit status is lost in the pipe: a finding leaves a file.
  if ls "$findings/$target-"* >/dev/null 2>&1; then
    echo "fuzz_$target found a failing input: $(ls "$findings/$target-"*)" >&2
    return 1
  fi
}

# Each fuzzer runs on one thread: as many side by side as there are cores,
# the longest first, each into its own log, printed in order at the end.
logs=build/fuzz/logs
rm -rf "$logs"
mkdir -p "$logs"
targets=(obj scene gltf ply image gltf_instancing)
for target in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do wait -n || true; done
  (
    status=0
    fuzz_target "$target" >"$logs/$target.log" 2>&1 || status=$?
    echo "$status" >"$logs/$target.status"
  ) &
done
wait
failed=0
for target in "${targets[@]}"; do
  cat "$logs/$target.log"
  [ "$(cat "$logs/$target.status" 2>/dev/null)" = 0 ] || failed=1
done
exit "$failed"
