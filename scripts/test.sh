#!/usr/bin/env bash
# Builds visbuf and runs every test (unit and GPU; GPU tests run on the
# default Vulkan device under the Khronos validation layer).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
build_visbuf
cd "$BUILD_DIR"
ctest --output-on-failure -j2 --timeout 900 "$@"
