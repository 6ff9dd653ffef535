#!/usr/bin/env bash
# The full 1080p sweep on a machine with a real GPU (made for an NVIDIA
# H100/H200 lent for a few minutes): builds, checks the device, runs every
# supported sample count, writes the report, and copies the results to
# docs/results/<device>/ (and to $OUT_COPY, e.g. a folder that comes back).
# Budget: build ~1-2 min on 16 cores; the sweep ~1-2 min on a GPU.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
bash scripts/setup.sh
build_visbuf
"$BUILD_DIR/visbuf" info
out=out/bench-gpu
"$BUILD_DIR/visbuf" bench --out "$out" --warmup 3 --frames 21 "$@"
"$PYTHON" bench/report.py "$out"
device=$("$PYTHON" -c "import json,re;print(re.sub(r'[^A-Za-z0-9]+','-',json.load(open('$out/bench.json'))['device']['name']).strip('-'))")
dest=docs/results/$device
mkdir -p "$dest"
cp "$out"/bench.json "$out"/bench.csv "$out"/*.png "$out"/report.md "$out"/report.html "$dest"/
echo "results in $dest"
if [ -n "${OUT_COPY:-}" ]; then mkdir -p "$OUT_COPY" && cp -r "$dest" "$OUT_COPY"/; fi
