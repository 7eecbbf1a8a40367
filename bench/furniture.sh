#!/usr/bin/env bash
# MinWastage figures: usage before/after on every bundled example (default settings: G = 3,
# K = 4, 0.5 mm/pixel), and the run time for generated designs of 4, 8, 16 and 32 parts.
# usage: [FURNITURE_FLAGS="--resolution 1"] bench/furniture.sh [path/to/fabsynth] [examples|scaling|all]
set -euo pipefail
bin=${1:-build/fabsynth}
what=${2:-all}
out=${BENCH_OUT:-bench-out/furniture}
mkdir -p "$out"
if [ "$what" = examples ] || [ "$what" = all ]; then
    # before: the thesis's baseline (initial design docked in the identity order, Algorithm 2
    # line 1); before, same effort: the initial design given the packing effort of one
    # suggestion's lineage. All usages are of the parts as cut (with --joints, default finger).
    # after: the usage of the plan written (cut_1.*: exact areas over bounding areas, each board
    # packed by the raster or, where it uses less, the exact engine); after (raster): the raster
    # layout MinWastage found for that design; exact boards: boards (of all suggestions) whose
    # exact repacking was kept.
    printf '| example | parts | before (identity order) | before (same effort) | after | after (raster) | gain | gain over same effort | exact boards | constraints | stop | wall s | cpu s |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n'
    rm -f "$out/gains.txt"
    for f in examples/furniture/*.json; do
        name=$(basename "$f" .json)
        /usr/bin/time -f "%e %U %S" -o "$out/$name.time" "$bin" furniture "$f" -o "$out/$name" ${FURNITURE_FLAGS:-} --quiet >/dev/null
        python3 - "$out/$name/report.json" "$name" "$out/$name.time" "$out/gains.txt" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); wall, user, sys_ = map(float, open(sys.argv[3]).read().split())
ok = all(d['feasible'] for d in r['designs'])
fmt = lambda v, f: 'no fit' if v is None else format(v, f)
print(f"| {sys.argv[2]} | {r['parts']} | {fmt(r['usage_before'], '.3f')} | {r['usage_before_same_effort']:.3f} | {r['usage_after']:.4f} | {r['usage_after_raster']:.4f} | {fmt(r['gain'], '+.3f')} | {r['gain_over_same_effort']:+.3f} | {r['boards_repacked_exactly']} | {'all satisfied' if ok else 'VIOLATED'} ({len(r['designs'])} designs) | {'time limit' if r['time_limit_hit'] else 'finished'} | {wall:.0f} | {user+sys_:.0f} |")
open(sys.argv[4], 'a').write(f"{r['gain'] if r['gain'] is not None else 'nan'} {r['gain_over_same_effort']} {1 - r['usage_before_same_effort']}\n")
PY
    done
    python3 - "$out/gains.txt" <<'PY'
import sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
n = len(rows)
fit = [r[0] for r in rows if r[0] == r[0]]  # examples whose identity order fits the boards
print(f"\naverage gain {sum(fit) / len(fit):+.3f} (over the identity-order baseline; {len(fit)} of {n} examples fit in identity order), "
      f"{sum(r[1] for r in rows) / n:+.3f} (over the same-effort baseline); "
      f"head-room 1 - same-effort before averages {sum(r[2] for r in rows) / n:.3f}")
PY
fi
if [ "$what" = scaling ] || [ "$what" = all ]; then
    printf '\n| parts | K | before (identity order) | before (same effort) | after | wall s | cpu s |\n|---|---|---|---|---|---|---|\n'
    for n in 4 8 16 32; do
        python3 - "$n" "$out/scaling_$n.json" <<'PY'
import json, sys
n = int(sys.argv[1]); shelves = n - 2
params = [{"name": "H", "value": 1800, "min": 1500, "max": 2000}, {"name": "D", "value": 300, "min": 250, "max": 350}]
parts = [{"name": "side_l", "rect": {"w": "D", "h": "H"}}, {"name": "side_r", "rect": {"w": "D", "h": "H"}}]
for i in range(shelves):
    params.append({"name": f"w{i}", "value": 500 + 37 * (i % 7), "min": 400, "max": 800})
    parts.append({"name": f"shelf{i}", "rect": {"w": f"w{i}", "h": f"D - {10 * (i % 3)}"}})
boards = [[1220, 2440]] * max(1, (n + 11) // 12)
json.dump({"name": f"scaling_{n}", "thickness": 18, "boards": boards, "parameters": params, "parts": parts,
           "constraints": ["H >= 4*D"]}, open(sys.argv[2], "w"), indent=1)
PY
        /usr/bin/time -f "%e %U %S" -o "$out/scaling_$n.time" "$bin" furniture "$out/scaling_$n.json" -o "$out/scaling_$n" --suggestions 4 ${FURNITURE_FLAGS:-} --quiet >/dev/null
        python3 - "$out/scaling_$n/report.json" "$n" "$out/scaling_$n.time" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); wall, user, sys_ = map(float, open(sys.argv[3]).read().split())
print(f"| {sys.argv[2]} | 4 | {r['usage_before'] or 0:.3f} | {r['usage_before_same_effort']:.3f} | {r['usage_after']:.3f} | {wall:.1f} | {user+sys_:.1f} |")
PY
    done
fi
