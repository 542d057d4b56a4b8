#!/usr/bin/env bash
# Fuzzes the glTF loader (fuzz/scene_loader_fuzzer.cpp) with libFuzzer, AddressSanitizer
# and UndefinedBehaviorSanitizer for a bounded time, and fails on the first crash, hang,
# leak, sanitizer report, uncaught exception other than InputError, or broken promise.
#   scripts/fuzz.sh [SECONDS]      (default 60; scripts/test.sh runs it)
# The seed corpus: the scenes in scenes/ and assimp-testmodels' glTF files (up to 128 KiB) and
# every .gltf/.glb the loader's tests (scene_loader_test, texture_loading_test) write (malformed and valid;
# tests/support/temp_dir.cpp copies them when CLSHADE_SAVE_SCENES_TO is set). New inputs
# accumulate in build-fuzz/corpus between runs;
# a failing input is saved in build-fuzz/crashes/ (replay: build-fuzz/fuzz/scene_loader_fuzzer FILE).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
out=build-fuzz

if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not found; scripts/setup.sh installs it" >&2
  exit 1
fi
CC=clang CXX=clang++ cmake -S . -B "$out" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLSHADE_FUZZ=ON \
  -DCLSHADE_SANITIZE=address,undefined >/dev/null
cmake --build "$out" -j"$(nproc)" --target scene_loader_fuzzer

seeds="$out/seeds"
rm -rf "$seeds"
mkdir -p "$seeds" "$out/corpus" "$out/crashes"
find scenes -name '*.gltf' -size -128k -exec cp {} "$seeds/" \;
# Real files too: the glTF models of assimp-testmodels (Khronos samples, assimp's broken ones).
samples=/usr/share/assimp/models/glTF2
[ -d "$samples" ] && find "$samples" \( -name '*.gltf' -o -name '*.glb' \) -size -128k |
  while read -r f; do cp "$f" "$seeds/khronos_$(echo "${f#$samples/}" | tr '/' '_')"; done
if [ -f build/CMakeCache.txt ]; then
  cmake --build build -j"$(nproc)" --target scene_loader_test texture_loading_test >/dev/null
  CLSHADE_SAVE_SCENES_TO="$PWD/$seeds" build/tests/scene_loader_test >/dev/null
  CLSHADE_SAVE_SCENES_TO="$PWD/$seeds" build/tests/texture_loading_test >/dev/null
fi
echo "fuzz: $(ls "$seeds" | wc -l) seed files; fuzzing the loader for ${seconds} s"

# -timeout: one input may take 10 s at most (a hang is a defect); -rss_limit_mb: memory.
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" \
  "$out/fuzz/scene_loader_fuzzer" "$out/corpus" "$seeds" -max_total_time="$seconds" -max_len=131072 \
  -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$out/crashes/" -print_final_stats=1 2> "$out/fuzz.log" || {
    tail -n 60 "$out/fuzz.log" >&2
    echo "fuzz: FAILED; the input is in $out/crashes/ (log: $out/fuzz.log)" >&2
    exit 1
  }
grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|DONE" "$out/fuzz.log" | tail -n 3
echo "fuzz: no defect found in ${seconds} s"
