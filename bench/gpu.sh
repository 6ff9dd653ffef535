#!/usr/bin/env bash
# The full 1080p sweep on a machine with a real GPU, then the report, copied
# to docs/results/<device>/ (and to $OUT_COPY, e.g. a folder that comes back
# from a lent machine). Aimed at well under 8 minutes on an NVIDIA H100/H200:
# the sweep itself takes about a minute there; the build, when one is needed,
# a minute or two on 16 cores.
#
# A lent machine reaches no package registry: build here first and bring the
# build folder (and, where the machine lacks it, the Vulkan loader: see the
# device notes of this workplace), or use a machine with the packages of
# scripts/setup.sh installed.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
if [ -d .gl ]; then for f in .gl/*.deb; do dpkg -x "$f" /; done; ldconfig; fi
icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$icd" ]; then export VK_DRIVER_FILES=$icd; fi
[ -x "$BUILD_DIR/visbuf" ] || build_visbuf
"$BUILD_DIR/visbuf" info
out=out/bench-gpu
mkdir -p "$out"
# First the GPU tests that compare every pipeline with the CPU reference, each
# other and the worklist recomputation at every sample count (1, 2, 4, 8: a
# count the device lacks fails rather than skips). Their result is filed with
# the sweep's; a failure does not stop the sweep.
tests=0
if [ -x "$BUILD_DIR/tests/visbuf_gpu_tests" ]; then
  VISBUF_ALL_SAMPLES=1 timeout 300 "$BUILD_DIR/tests/visbuf_gpu_tests" --gtest_brief=1 \
    --gtest_filter='Reference*:Scenes/WorklistTest.*:Scenes/SamePicturesTest.*:FrameGraphTest.*:*Tessellat*:*PatchDecode*' > "$out/gpu_tests.log" 2>&1 || tests=$?
  tail -3 "$out/gpu_tests.log"
  echo "GPU tests: exit status $tests (log: gpu_tests.log)"
fi
# Status 3: a configuration drew a wrong picture; it is in bench.json, untimed, and the results are kept.
checks=0
"$BUILD_DIR/visbuf" bench --out "$out" --warmup 3 --frames 21 "$@" || { checks=$?; [ "$checks" -eq 3 ] || exit "$checks"; }
# Patches (paper §5.1): the tessellation-level sweep, beside the spheres' plain triangles.
"$BUILD_DIR/visbuf" bench --out "$out/tessellation" --scenes tessellated,spheres --tess-levels 1,4,16,64 --tess-edge 4 \
  --warmup 3 --frames 9 || { checks=$?; [ "$checks" -eq 3 ] || exit "$checks"; }
device=$(sed -n 's/.*"name": "\(.*\)",/\1/p' "$out/bench.json" | head -1 | tr -c 'A-Za-z0-9\n' '-' | sed 's/-\+/-/g; s/^-//; s/-$//')
dest=docs/results/$device
mkdir -p "$dest"
cp "$out"/bench.json "$out"/bench.csv "$dest"/
mkdir -p "$dest/tessellation" && cp "$out"/tessellation/bench.json "$out"/tessellation/bench.csv "$dest"/tessellation/
[ -f "$out/gpu_tests.log" ] && cp "$out/gpu_tests.log" "$dest"/
if "$PYTHON" -c "import matplotlib" 2>/dev/null; then
  "$PYTHON" bench/report.py "$out" && cp "$out"/*.png "$out"/report.md "$out"/report.html "$dest"/
  "$PYTHON" bench/report.py "$out/tessellation" &&
    cp "$out"/tessellation/*.png "$out"/tessellation/report.md "$out"/tessellation/report.html "$dest"/tessellation/
else
  echo "no matplotlib here: make the report elsewhere with bench/report.py $dest"
fi
echo "results in $dest"
if [ -n "${OUT_COPY:-}" ]; then mkdir -p "$OUT_COPY" && cp -r "$dest" "$OUT_COPY"/; fi
[ "$checks" -eq 0 ] || echo "bench: a configuration drew a wrong picture (see the report's 'Pictures checked')"
exit "$checks"
