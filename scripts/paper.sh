#!/usr/bin/env bash
# The main job: renders the paper's three scenes at 1920x1080 with 1 and 4
# samples per pixel on the default device and writes a report with the
# images, per-pass GPU times and scene statistics to out/paper/report.md.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
build_visbuf
OUT=${OUT:-out/paper}
WIDTH=${WIDTH:-1920} HEIGHT=${HEIGHT:-1080} FRAMES=${FRAMES:-5}
mkdir -p "$OUT"
"$BUILD_DIR/visbuf" info > "$OUT/device.txt"
"$BUILD_DIR/visbuf" scenes > "$OUT/scenes.txt"
supported=$(grep -m1 "MSAA sample counts" "$OUT/device.txt" | sed 's/.*: //')
for scene in warehouse ecosystem spheres; do
  for spp in 1 4; do
    case ", $supported," in *", $spp,"*) ;; *) echo "skip $scene $spp spp (device supports $supported)"; continue;; esac
    "$BUILD_DIR/visbuf" render --scene "$scene" --samples "$spp" --width "$WIDTH" --height "$HEIGHT" \
      --warmup 1 --frames "$FRAMES" --out "$OUT/${scene}_${spp}spp.png" --stats "$OUT/${scene}_${spp}spp.json"
  done
done
python3 scripts/paper_report.py "$OUT"
echo "report: $OUT/report.md"
