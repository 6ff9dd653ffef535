#!/usr/bin/env bash
# Builds visbuf and runs every test:
#  1. the glTF loader under libFuzzer with ASan and UBSan (scripts/fuzz.sh, 60 s);
#  2. the CPU tests (scene model, loader, oracle, memory accounting) built with
#     AddressSanitizer and UndefinedBehaviorSanitizer;
#  3. everything (unit and GPU; GPU tests run on the default Vulkan device
#     under the Khronos validation layer, plus a synchronization-validation run).
# Extra arguments go to the last ctest run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
build_visbuf

bash scripts/fuzz.sh

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVB_SANITIZE=ON >/dev/null
cmake --build build-asan --target visbuf_unit_tests -j"$(nproc)"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest -L unit --output-on-failure -j2)

cd "$BUILD_DIR"
ctest --output-on-failure -j2 --timeout 900 "$@"
