#!/usr/bin/env bash
# Side-by-side with PrusaSlicer 2.5 (issue 3, "Done when"): slices every mesh of
# ../shared/data/meshes with both tools at the same settings and prints, per mesh, the IoU of the
# regions enclosed by the external perimeters layer by layer (rasterised at 0.1 mm; mean and min),
# the filament ratio, the wall-time ratio and both peak memories (/usr/bin/time), plus whether
# every move of our G-code is inside the bed and Z increases.
# usage: bench/compare_prusaslicer.sh [build/fabsynth] [extra settings, e.g. "perimeters=3"]
set -euo pipefail
bin=${1:-build/fabsynth}
here=$(cd "$(dirname "$0")/.." && pwd)
meshes=${MESHES:-$here/../shared/data/meshes}
if ! command -v prusa-slicer >/dev/null; then
  apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends prusa-slicer >/dev/null
fi
if [ ! -x /usr/bin/time ]; then
  apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends time >/dev/null
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
settings=(perimeters=2 fill_density=20% layer_height=0.2 ${2:-})
ps_args=()
fs_args=()
for kv in "${settings[@]}"; do
  k=${kv%%=*}; v=${kv#*=}
  ps_args+=("--${k//_/-}" "$v")
  fs_args+=(--set "$k=$v")
done
printf '%-28s %6s %6s %7s %7s %8s %8s %6s %9s %9s %4s %4s\n' mesh layers ps_lay iou_mean iou_min filament time_fs time_ps t_ratio mem_fs_MB mem_ps_MB bed z_up
for m in "$meshes"/*.stl "$meshes"/*.obj "$meshes"/*.3mf; do
  [ -f "$m" ] || continue
  name=$(basename "$m")
  /usr/bin/time -f '%e %M' -o "$tmp/t_fs" "$bin" slice "$m" -o "$tmp/fs.gcode" "${fs_args[@]}" --quiet 2>"$tmp/err_fs" || { echo "$name: fabsynth failed: $(tail -1 "$tmp/err_fs")"; continue; }
  /usr/bin/time -f '%e %M' -o "$tmp/t_ps" prusa-slicer --export-gcode "${ps_args[@]}" --center 100,100 -o "$tmp/ps.gcode" "$m" >/dev/null 2>"$tmp/err_ps" || { echo "$name: prusa-slicer failed"; continue; }
  "$bin" slice --compare-gcode "$tmp/fs.gcode" "$tmp/ps.gcode" > "$tmp/cmp.json"
  read -r tfs mfs < <(tail -1 "$tmp/t_fs")
  read -r tps mps < <(tail -1 "$tmp/t_ps")
  python3 - "$tmp/cmp.json" "$name" "$tfs" "$mfs" "$tps" "$mps" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
name, tfs, mfs, tps, mps = sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
fa, fb = j["filament_mm"]
bed = j["xy_min"][0] >= 0 and j["xy_min"][1] >= 0 and j["xy_max"][0] <= 200 and j["xy_max"][1] <= 200
print("%-28s %6d %6d %7.4f %7.4f %8.3f %8.2f %6.2f %9.2f %9.1f %9.1f %4s %4s" % (
    name, j["layers"][0], j["layers"][1], j["iou_mean"], j["iou_min"], fa / fb if fb else 0,
    tfs, tps, tfs / tps if tps else 0, mfs / 1024, mps / 1024, "ok" if bed else "NO",
    "ok" if j["z_increasing"][0] else "NO"))
PY
done
