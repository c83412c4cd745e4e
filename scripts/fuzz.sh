#!/usr/bin/env bash
# The libFuzzer targets (fuzz/): build them with clang 14, ASan and UBSan;
# replay every input in fuzz/regressions/<target>/ (inputs that once failed);
# then fuzz each target for FUZZ_SECONDS (default 60) from seed corpora taken
# from the tests and Debian's assimp-testmodels. Any crash, leak, sanitizer
# report or timeout fails the script, and libFuzzer leaves the input in
# build/fuzz/findings/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
models=/usr/share/assimp/models
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target fuzz_scene fuzz_obj fuzz_gltf fuzz_image
bin=build/fuzz/fuzz
work=build/fuzz/corpus
findings=build/fuzz/findings
rm -rf "$work"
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
seed image fuzz/seeds/image/* tests/conformance/textures/*.png $(find "$models" -iname '*.png' -o -iname '*.jpg' | head -40)

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for target in scene obj gltf image; do
  regressions=(fuzz/regressions/$target/*)
  if [ -e "${regressions[0]}" ]; then
    echo "== fuzz_$target: ${#regressions[@]} regression inputs"
    "$bin/fuzz_$target" -rss_limit_mb=2048 -timeout=20 "${regressions[@]}" 2>&1 | tail -n 3
  fi
  echo "== fuzz_$target: ${seconds} s from $(ls "$work/$target" | wc -l) seeds"
  "$bin/fuzz_$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$findings/$target-" "$work/$target" 2>&1 |
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|==|SUMMARY|.*ERROR)" || true
  # libFuzzer's exit status is lost in the pipe: a finding leaves a file.
  if ls "$findings/$target-"* >/dev/null 2>&1; then
    echo "fuzz_$target found a failing input: $(ls "$findings/$target-"*)" >&2
    exit 1
  fi
done
