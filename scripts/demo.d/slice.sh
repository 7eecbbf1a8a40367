#!/usr/bin/env bash
# Slicing demo: a single-material model and a two-material model (extruders 1 and 2), with
# layer previews, reports and support points.
set -euo pipefail
bin=$1; out=$2
d="$out/slice"
mkdir -p "$d"
"$bin" slice examples/slice/dual_cyl_a.stl -o "$d/single.gcode" --report "$d/single.json" \
  --preview "$d/single_preview" --preview-layers 0,1,5,10,20 --quiet
"$bin" slice examples/slice/dual_checker_a.stl:1 examples/slice/dual_checker_b.stl:2 \
  --set extruder_offset=0x0,20x0 --set nozzle_diameter=0.4,0.4 --set temperature=200,215 \
  -o "$d/dual.gcode" --report "$d/dual.json" --preview "$d/dual_preview" --preview-layers 0,3,8 --quiet
"$bin" slice examples/slice/dual_cyl_a.stl --set support_material=1 --set fill_pattern=honeycomb \
  --set layer_height=0.2 -o "$d/support.gcode" --report "$d/support.json" --quiet
"$bin" supports examples/slice/dual_cyl_a.stl -o "$d/support_points.json" --quiet >/dev/null
echo "slice: $(ls "$d"/*.gcode | wc -l) G-code files, previews in $d/*_preview/"
