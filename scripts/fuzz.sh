#!/usr/bin/env bash
# Builds the glTF loader with clang, libFuzzer, ASan and UBSan and fuzzes it
# for FUZZ_SECONDS (default 60) from a corpus of valid and malformed files
# (Debian's assimp-testmodels glTF 2.0 folder plus tests/fuzz/corpus).
# A crash leaves its input in out/fuzz/ and fails the script: turn each one
# into a unit test (tests/unit/test_gltf.cpp).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${FUZZ_BUILD_DIR:-build-fuzz}
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVB_FUZZ=ON -DBUILD_TESTING=OFF >/dev/null
cmake --build "$build" --target visbuf_fuzz_gltf -j"$(nproc)"
corpus=out/fuzz/corpus
mkdir -p "$corpus" out/fuzz
models=/usr/share/assimp/models/glTF2
if [ -d "$models" ]; then
  find "$models" -type f \( -name '*.gltf' -o -name '*.glb' \) -size -200k -exec cp -n {} "$corpus"/ \; 2>/dev/null || true
fi
cp -n tests/fuzz/corpus/* "$corpus"/ 2>/dev/null || true
export ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
log=out/fuzz/fuzz.log
if ! "$build/tests/fuzz/visbuf_fuzz_gltf" -max_total_time="${FUZZ_SECONDS:-60}" -rss_limit_mb=4096 -timeout=10 \
     -artifact_prefix=out/fuzz/ -print_final_stats=1 "$corpus" > "$log" 2>&1; then
  tail -60 "$log"
  echo "fuzz: the glTF loader crashed; the input is in out/fuzz/ (make it a unit test)"
  exit 1
fi
echo "fuzz: $(grep -m1 -o 'Done [0-9]* runs in [0-9]* second' "$log"), no crash ($log)"
