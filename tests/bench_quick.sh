#!/usr/bin/env bash
# `visbuf bench --quick` under the validation layer, its JSON against the
# documented schema, and the plots and report made from it.
set -euo pipefail
exe=$1 src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$exe" bench --quick --validate --out "$out"
/usr/bin/python3 "$src/bench/validate.py" "$out/bench.json"
/usr/bin/python3 "$src/bench/report.py" "$out"
for f in bench.csv fig5_speedup.png fig6_phases.png memory.png contact_sheet.png report.md report.html; do
  test -s "$out/$f" || { echo "missing $f"; exit 1; }
done
rows=$(($(wc -l < "$out/bench.csv") - 1))
test "$rows" -gt 0 || { echo "bench.csv has no rows"; exit 1; }
grep -q "data:image/png;base64" "$out/report.html" || { echo "report.html has no inlined image"; exit 1; }
grep -q "Pictures checked" "$out/report.md" && grep -q "All passed" "$out/report.md" || { echo "report has no passed check"; exit 1; }

# A wrong picture is reported as failed, untimed, with status 3: the paper
# strategy draws corrupted IDs (a test hook), the other configurations pass.
bad=$(mktemp -d)
trap 'rm -rf "$out" "$bad"' EXIT
status=0
VISBUF_BENCH_CORRUPT_IDS=paper "$exe" bench --quick --scenes spheres --samples 1 --pipelines visibility,gbuffer \
  --shading pixel,paper --out "$bad" 2>"$bad/stderr" || status=$?
test "$status" -eq 3 || { echo "bench with a wrong picture exited $status, not 3"; cat "$bad/stderr"; exit 1; }
grep -q "visibility:paper: wrong picture" "$bad/stderr" || { echo "no error line for the wrong picture"; cat "$bad/stderr"; exit 1; }
/usr/bin/python3 "$src/bench/validate.py" "$bad/bench.json"
/usr/bin/python3 - "$bad/bench.json" <<'PY'
import json, sys
run = json.load(open(sys.argv[1]))["scenes"][0]["runs"][0]
by = {p["pipeline"]: p for p in run["pipelines"]}
assert "failed" in by["visibility:paper"] and "frame_median_ms" not in by["visibility:paper"], by["visibility:paper"]
assert not by["visibility:paper"]["check"]["reference"]["ok"]
for name in ("visibility", "gbuffer"):
    assert "failed" not in by[name] and by[name]["check"]["ok"] and by[name]["frame_median_ms"] > 0, name
PY
/usr/bin/python3 "$src/bench/report.py" "$bad" >/dev/null
grep -q "visibility:paper" "$bad/report.md" && grep -q "not timed" "$bad/report.md" || { echo "report does not list the failure"; exit 1; }
echo "bench quick: $rows CSV rows, report ok; a wrong picture reported as failed"
