#!/usr/bin/env bash
# Builds visbuf and runs every test:
#  1. the glTF loader under libFuzzer with ASan and UBSan (scripts/fuzz.sh, 60 s);
#  2. the CPU tests (scene model, loader, oracle, reference renderer, memory
#     accounting) and a GPU subset (scene upload, readback, a frame of every
#     pipeline) built with AddressSanitizer and UndefinedBehaviorSanitizer;
#  3. everything (unit and GPU; GPU tests run on the default Vulkan device
#     under the Khronos validation layer, plus a synchronization-validation run).
# GPU tests of sample counts the device lacks are skipped and counted;
# --all-samples makes them fail instead (for runs on a GPU with 1, 2, 4 and 8).
# Other arguments go to the last ctest run.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--all-samples" ]; then
  export VISBUF_ALL_SAMPLES=1
  shift
fi
source scripts/env.sh
build_visbuf

# The fuzzer runs beside the sanitizer build: it fuzzes on one core, the
# build's links leave one idle.
mkdir -p out
bash scripts/fuzz.sh > out/fuzz.out 2>&1 &
fuzz=$!
trap 'kill "$fuzz" 2>/dev/null || true' EXIT

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVB_SANITIZE=ON \
  -DVB_PREBUILT_SHADERS="$(cd "$BUILD_DIR" && pwd)/shaders" >/dev/null
cmake --build build-asan --target visbuf_unit_tests visbuf_gpu_tests -j"$(nproc)"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest -L unit --output-on-failure -j2)
# The host side of the GPU path under the sanitizers. Leak checking is off:
# the Vulkan loader and driver keep allocations for the process's lifetime.
ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  build-asan/tests/visbuf_gpu_tests --gtest_brief=1 \
  --gtest_filter='FrameGraphTest.*:Scenes/WorklistTest.MatchesCpuRecomputation/spheres_4spp:GltfRenderTest.SingleSidedBoxFromOutsideMatchesTwoSided'

if ! wait "$fuzz"; then cat out/fuzz.out; exit 1; fi
cat out/fuzz.out

cd "$BUILD_DIR"
# Two tests at a time on two cores: one lavapipe rasterizer thread each is what
# the cores hold (5% less time than two each; GPU drivers ignore it).
LP_NUM_THREADS=${LP_NUM_THREADS:-1} ctest --output-on-failure -j2 --timeout 900 "$@" 2>&1 | tee ctest.log
skipped=$(grep -c '(Skipped)$' ctest.log || true)
echo "test.sh: all tests passed; ${skipped} skipped (listed above: sample counts or tools this machine lacks)"
