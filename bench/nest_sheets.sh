#!/usr/bin/env bash
# `fabsynth nest` as makers use it: the 40-part laser-cut project of scripts/laser_project.py
# (finger-jointed box, tray with cup holes, gears, washers, knobs, hooks, spline handle) on
# 600 x 400 mm sheets with part-in-part, once as drawn and once with every part twice; each
# result checked independently from its files (bench/sheet_check.py: ezdxf audit + Shapely) and
# the first sheet converted by LibreCAD (dxf2pdf) when it is installed.
# usage: bench/nest_sheets.sh [path/to/fabsynth] [seconds]
set -euo pipefail
bin=${1:-build/fabsynth}
seconds=${2:-20}
out=${BENCH_OUT:-bench-out/nest_sheets}
py=/usr/bin/python3
mkdir -p "$out"
python3 "$(dirname "$0")/../scripts/laser_project.py" "$out/project.dxf" >/dev/null
printf '| run | parts | sheets | by area | usage %% | remnant mm | inside holes | seconds | independent check |\n|---|---|---|---|---|---|---|---|---|\n'
for copies in 1 2; do
    name=project_x$copies
    "$bin" nest "$out/project.dxf" --sheet 600x400 --spacing 2 --copies "$copies" --seconds "$seconds" --quiet -o "$out/$name" >/dev/null
    verdict=$("$py" "$(dirname "$0")/sheet_check.py" "$out/$name.json" --parts $((40 * copies)) --spacing 2 | head -1 | cut -d' ' -f1)
    python3 - "$out/$name.json" "$copies" "$verdict" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
parts = sum(len(s["parts"]) for s in r["sheets"])
inside = sum(1 for s in r["sheets"] for p in s["parts"] if p["inside"])
rem = r["remnant"]
print(f"| x{sys.argv[2]} | {parts} | {r['sheet_count']} | {r['sheets_by_area']} | {100 * r['usage']:.2f} | {rem['w']:.0f} x {rem['h']:.0f} | {inside} | {r['seconds']:.1f} | {sys.argv[3]} |")
PY
    if command -v librecad >/dev/null; then
        (cd "$out" && QT_QPA_PLATFORM=offscreen timeout 120 librecad dxf2pdf "${name}_1.dxf" >/dev/null 2>&1) || true
        [ -s "$out/${name}_1.pdf" ] && echo "LibreCAD dxf2pdf ${name}_1.dxf: OK" || echo "LibreCAD dxf2pdf ${name}_1.dxf: FAILED"
    fi
done
