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
echo "bench quick: $rows CSV rows, report ok"
