#!/usr/bin/env bash
# Strip-packing density of `fabsynth nest` on every instance of ../shared/data/nesting/ within a
# time budget (default 60 s), beside the best known densities listed in that folder's README
# (sparrow, Gardeyn & Wauters 2025). Every result is validated by the command itself (Clipper)
# before it is written, and again here by bench/nest_check.py (Shapely/GEOS, no shared code).
# usage: bench/nest.sh [path/to/fabsynth] [seconds] [extra nest options...]
set -euo pipefail
bin=${1:-build/fabsynth}
seconds=${2:-60}
shift $(( $# > 2 ? 2 : $# ))
data=${FABSYNTH_SHARED_DATA:-$(dirname "$0")/../../shared/data}/nesting
out=${BENCH_OUT:-bench-out/nest}
check="$(dirname "$0")/nest_check.py"
mkdir -p "$out"
declare -A best=([albano]=89.82 [jakobs1]=89.24 [shapes0]=69.98 [shirts]=90.92 [hopper_n1a]=100 [hopper_n3a]=100 [hopper_t3a]=100)
printf '| instance | copies | density %% | best known %% | gap (points) | seconds | independent check |\n|---|---|---|---|---|---|---|\n'
for f in "$data"/*.json; do
    name=$(basename "$f" .json)
    "$bin" nest "$f" -o "$out/$name.json" --svg "$out/$name.svg" --seconds "$seconds" --report "$out/$name.report.json" --quiet "$@" >/dev/null
    verdict=$(/usr/bin/python3 "$check" "$f" "$out/$name.json" 2>&1 | head -1 | cut -d' ' -f1 || true)
    python3 - "$out/$name.report.json" "$name" "${best[$name]:-0}" "$verdict" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); b = float(sys.argv[3])
print(f"| {sys.argv[2]} | {r['placements']} | {100*r['density']:.2f} | {b:.2f} | {b-100*r['density']:.2f} | {r['seconds']:.1f} | {sys.argv[4]} |")
PY
done
