#!/usr/bin/env bash
# Clean Color (thesis ch. 1): the small two-colour rose with every stage on, its report, a layer
# picture with rampart, travels, refills and seams, and the ooze metrics of the G-code.
set -euo pipefail
bin=$1; out=$2
d="$out/clean_color"
mkdir -p "$d"
"$bin" slice examples/slice/cc_rose_a.stl:1 examples/slice/cc_rose_b.stl:2 -o "$d/rose.gcode" \
  --set extruder_offset=0x0,33x0 --layer-height 0.2 --first-layer-height 0.2 --clean-color \
  --report "$d/rose.json" --preview "$d/preview" --preview-layers 5,20,40 \
  --date "2024-01-01 at 00:00:00 UTC"
"$bin" slice --analyze "$d/rose.gcode" --set extruder_offset=0x0,33x0 > "$d/rose_ooze.json"
