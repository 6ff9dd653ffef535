# Sourced by the launchers. llvmpipe allocates large per-frame buffers; with
# glibc's default thresholds they are mmapped and unmapped every frame, which
# made frame times bimodal (150 vs 415 ms) on lavapipe. Keeping them in the
# heap makes timings stable. Harmless on GPU drivers.
export GLIBC_TUNABLES=${GLIBC_TUNABLES:-glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=4294967295:glibc.malloc.arena_max=1}
BUILD_DIR=${BUILD_DIR:-build}
build_visbuf() {
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$BUILD_DIR" -j"$(nproc)"
}
# Debian's interpreter, with python3-matplotlib and python3-jsonschema.
PYTHON=${PYTHON:-/usr/bin/python3}
