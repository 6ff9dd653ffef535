#!/usr/bin/env bash
# The main job: builds visbuf and runs the paper's evaluation on the default
# device (lavapipe without a GPU): the three scenes and glass x visibility, G-buffer,
# forward and depth pipelines x every supported sample count at 1920x1080,
# pipelines interleaved frame by frame. Then plots (paper Figures 5 and 6,
# memory, a contact sheet) and out/bench/report.{md,html}.
# Extra arguments go to `visbuf bench` (e.g. --frames 9, --quick, --device 1).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
build_visbuf
OUT=${OUT:-out/bench}
# Status 3: a configuration drew a wrong picture; it is reported, untimed, and the run fails.
status=0
"$BUILD_DIR/visbuf" bench --out "$OUT" "$@" || status=$?
[ "$status" -eq 0 ] || [ "$status" -eq 3 ] || exit "$status"
"$PYTHON" bench/report.py "$OUT"
exit "$status"
