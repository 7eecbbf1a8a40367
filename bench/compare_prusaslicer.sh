#!/usr/bin/env bash
# Side-by-side with PrusaSlicer 2.5 (issue 3, "Done when"): slices every mesh of
# ../shared/data/meshes with both tools at the same settings and prints, per mesh, the IoU of the
# regions enclosed by the external perimeters layer by layer (rasterised at 0.1 mm; mean, min, and
# min over the layers whose regions cover at least 1 mm^2 = 100 pixels),
# the rule "no layer below 0.90" (column rule: below = layers under 0.90, ok = all of those are
# regions under 1 mm^2 whose boundaries lie on average within half a pixel, 0.05 mm, of
# PrusaSlicer's: there a 0.015 mm shift costs 0.1 of IoU; max_dev = the largest such deviation),
# the filament ratio, the ratio of the printing-time estimates, the wall-time ratio and both peak memories (/usr/bin/time), plus whether
# every move of our G-code is inside the bed and Z increases.
# Per ;TYPE: group (bench/gcode_roles.py) it prints the filament ratio of perimeters (external,
# inner and overhang), solid, top solid and bridge infill (issue 22; "-" = neither has it,
# "+N" = only we have N mm).
# Meshes: ../shared/data/meshes plus PrusaSlicer's test meshes in tests/slicer/data (MESHES=dir
# for another set). RECORD=file.json writes PrusaSlicer's figures there (the reference of
# tests/slicer/prusaslicer_reference_test.cpp; the "explained" member of an existing file is kept).
# usage: bench/compare_prusaslicer.sh [build/fabsynth] [extra settings, e.g. "perimeters=3"]
set -euo pipefail
bin=${1:-build/fabsynth}
here=$(cd "$(dirname "$0")/.." && pwd)
mesh_dirs=(${MESHES:-$here/../shared/data/meshes $here/tests/slicer/data})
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
printf '%-28s %6s %6s %8s %7s %7s %9s %8s %8s %8s %7s %7s %7s %9s %9s %4s %4s %6s %6s %6s %6s\n' mesh layers ps_lay iou_mean iou_min min_1mm2 rule max_dev filament est_time time_fs time_ps t_ratio mem_fs_MB mem_ps_MB bed z_up perim solid top bridge
records=()
for m in $(for d in "${mesh_dirs[@]}"; do ls "$d"/*.stl "$d"/*.obj "$d"/*.3mf 2>/dev/null; done); do
  [ -f "$m" ] || continue
  name=$(basename "$m")
  # single meshes are centred on the bed by both; a 3MF's objects keep their places in both
  place_fs=(); place_ps=(--center 100,100)
  case "$m" in *.3mf|*.amf) place_fs=(--no-center); place_ps=(--dont-arrange) ;; esac
  /usr/bin/time -f '%e %M' -o "$tmp/t_fs" "$bin" slice "$m" -o "$tmp/fs.gcode" "${fs_args[@]}" "${place_fs[@]}" --quiet 2>"$tmp/err_fs" || { echo "$name: fabsynth failed: $(tail -1 "$tmp/err_fs")"; continue; }
  /usr/bin/time -f '%e %M' -o "$tmp/t_ps" prusa-slicer --export-gcode "${ps_args[@]}" "${place_ps[@]}" -o "$tmp/ps.gcode" "$m" >/dev/null 2>"$tmp/err_ps" || { echo "$name: prusa-slicer failed"; continue; }
  "$bin" slice --compare-gcode "$tmp/fs.gcode" "$tmp/ps.gcode" > "$tmp/cmp.json"
  read -r tfs mfs < <(tail -1 "$tmp/t_fs")
  read -r tps mps < <(tail -1 "$tmp/t_ps")
  if [ -n "${RECORD:-}" ]; then
    python3 "$here/bench/gcode_roles.py" --record "$tmp/ps.gcode" "$name" "${m#$here/}" >"$tmp/rec_$name.json"
    records+=("$tmp/rec_$name.json")
  fi
  python3 - "$tmp/cmp.json" "$name" "$tfs" "$mfs" "$tps" "$mps" "$tmp/fs.gcode" "$tmp/ps.gcode" "$here/bench/gcode_roles.py" <<'PY'
import importlib.util, json, re, sys
j = json.load(open(sys.argv[1]))
def est(path):  # "; estimated printing time (normal mode) = 1h 2m 3s" in seconds
    with open(path, errors="replace") as f:
        for line in f:
            if line.startswith("; estimated printing time (normal mode)"):
                units = {"d": 86400, "h": 3600, "m": 60, "s": 1}
                return sum(int(n) * units[u] for n, u in re.findall(r"(\d+)([dhms])", line.split("=")[1]))
    return 0
ea, eb = est(sys.argv[7]), est(sys.argv[8])
name, tfs, mfs, tps, mps = sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
fa, fb = j["filament_mm"]
bed = j["xy_min"][0] >= 0 and j["xy_min"][1] >= 0 and j["xy_max"][0] <= 200 and j["xy_max"][1] <= 200
rule = "%d/%s" % (j["layers_below_0.90"], "ok" if j["rule_pass"] else "FAIL")
spec = importlib.util.spec_from_file_location("gcode_roles", sys.argv[9])
gr = importlib.util.module_from_spec(spec)
spec.loader.exec_module(gr)
ra, rb = gr.grouped(gr.roles(sys.argv[7])), gr.grouped(gr.roles(sys.argv[8]))
def ratio(g):
    return ("%.3f" % (ra[g] / rb[g])) if rb[g] > 0 else ("-" if ra[g] == 0 else "+%.0f" % ra[g])
print("%-28s %6d %6d %8.4f %7.4f %7.4f %9s %8.3f %8.3f %8.3f %7.2f %7.2f %7.2f %9.1f %9.1f %4s %4s %6s %6s %6s %6s" % (
    name, j["layers"][0], j["layers"][1], j["iou_mean"], j["iou_min"], j["iou_min_1mm2"], rule,
    j["small_layers_max_deviation_mm"], fa / fb if fb else 0, ea / eb if eb else 0,
    tfs, tps, tfs / tps if tps else 0, mfs / 1024, mps / 1024, "ok" if bed else "NO",
    "ok" if j["z_increasing"][0] else "NO", ratio("perimeter"), ratio("solid"), ratio("top"),
    ratio("bridge")))
PY
done
if [ -n "${RECORD:-}" ]; then
  python3 - "$RECORD" "$(prusa-slicer --help 2>/dev/null | head -1)" "${settings[*]}" "${records[@]}" <<'PY'
import json, os, sys
out, version, settings, parts = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
old = json.load(open(out)) if os.path.exists(out) else {}
meshes = {}
for p in parts:
    meshes.update(json.load(open(p)))
doc = {"prusaslicer": version.strip(), "settings": settings.split(), "meshes": meshes,
       "explained": old.get("explained", {})}
with open(out, "w") as f:
    json.dump(doc, f, indent=1, sort_keys=True)
    f.write("\n")
PY
fi
