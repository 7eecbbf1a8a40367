#!/usr/bin/env bash
# Clean Color benchmark (thesis ch. 1): for each two-colour example, fabsynth with and without
# --clean-color and PrusaSlicer 2.5 with ooze prevention (standby -40 °C) and with a wipe tower,
# same extruder offset and layer height; every G-code measured by the same reader
# (fabsynth slice --analyze): ooze_travel_mm, ooze_print_mm, filament per extruder, print time
# (each slicer's own estimate) and slicing wall time.
# usage: bench/clean_color.sh [BUILD_DIR] [OUT_DIR]
#   env: OFFSETS="33x0 18x0" EXAMPLES="heart dome slabs rose bars tower" CC_SET="planner_resolution=0.05"
#   (extra --set for the --clean-color runs)
# A second table gives, per example, the azimuth chosen and the overhead of Clean Color over our
# plain slicing: filament (total, and what the rampart and the refills take) and print time.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
out="${2:-$here/build/bench_clean_color}"
bin="$build/fabsynth"
mkdir -p "$out"
offsets="${OFFSETS:-33x0 18x0}"
examples="${EXAMPLES:-heart dome slabs rose bars tower}"
lh=0.2
have_prusa=1
command -v prusa-slicer >/dev/null || have_prusa=0
common_prusa=(--nozzle-diameter 0.4,0.4 --filament-diameter 1.75,1.75 --temperature 210,210
  --layer-height $lh --first-layer-height $lh --perimeters 3 --fill-density 20%)

row() {  # name gcode seconds offset
  local m
  m=$("$bin" slice --analyze "$2" --set "extruder_offset=0x0,$4" --report "$2.ooze.json")
  python3 - "$1" "$3" "$m" <<'PY'
import json, sys
name, secs, m = sys.argv[1], float(sys.argv[2]), json.loads(sys.argv[3])
fil = "/".join(f"{x / 1000:.2f}" for x in m["filament_mm"][:2])
t = m["print_time_s"]
print(f"| {name} | {m['ooze_travel_mm']:.0f} | {m['ooze_print_mm']:.0f} | {fil} | "
      f"{int(t // 3600)}h{int(t % 3600 // 60):02d}m | {m['travel_mm'] / 1000:.1f} | {secs:.1f} |")
PY
}

timed() {  # seconds of a command, its output discarded
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  python3 -c "print($t1 - $t0)"
}

echo "| run | ooze_travel_mm | ooze_print_mm | filament m (T0/T1) | print time | travel m | slicing s |"
echo "|---|---|---|---|---|---|---|"
for off in $offsets; do
  for ex in $examples; do
    a="$here/examples/slice/cc_${ex}_a.stl" b="$here/examples/slice/cc_${ex}_b.stl"
    tag="${ex}@${off}"
    s=$(timed "$bin" slice "$a:1" "$b:2" -o "$out/$tag.plain.gcode" --set "extruder_offset=0x0,$off" \
        --layer-height $lh --first-layer-height $lh --date "2024-01-01 at 00:00:00 UTC")
    echo "$s" > "$out/$tag.plain.seconds"
    row "$tag fabsynth" "$out/$tag.plain.gcode" "$s" "$off"
    s=$(timed "$bin" slice "$a:1" "$b:2" -o "$out/$tag.cc.gcode" --set "extruder_offset=0x0,$off" \
        --layer-height $lh --first-layer-height $lh --clean-color --report "$out/$tag.cc.json" \
        ${CC_SET:+--set "$CC_SET"} --date "2024-01-01 at 00:00:00 UTC")
    echo "$s" > "$out/$tag.cc.seconds"
    row "$tag fabsynth --clean-color" "$out/$tag.cc.gcode" "$s" "$off"
    if [ $have_prusa = 1 ]; then
      python3 "$here/bench/stl2amf.py" "$out/$ex.amf" "$a" "$b"
      s=$(timed prusa-slicer "${common_prusa[@]}" --extruder-offset "0x0,$off" --ooze-prevention \
          --standby-temperature-delta -40 --export-gcode -o "$out/$tag.prusa_ooze.gcode" "$out/$ex.amf")
      row "$tag PrusaSlicer ooze prevention" "$out/$tag.prusa_ooze.gcode" "$s" "$off"
      s=$(timed prusa-slicer "${common_prusa[@]}" --extruder-offset "0x0,$off" --wipe-tower \
          --use-relative-e-distances --layer-gcode "G92 E0" --export-gcode -o "$out/$tag.prusa_tower.gcode" "$out/$ex.amf")
      row "$tag PrusaSlicer wipe tower" "$out/$tag.prusa_tower.gcode" "$s" "$off"
    fi
  done
done

echo
echo "| example | azimuth ° | interference mm³ at 0° / chosen | filament m plain → cc (×) | rampart m | refill m | print time plain → cc (×) | slicing s plain → cc (×) |"
echo "|---|---|---|---|---|---|---|---|"
for off in $offsets; do
  for ex in $examples; do
    tag="${ex}@${off}"
    python3 - "$tag" "$out/$tag.plain.gcode.ooze.json" "$out/$tag.cc.gcode.ooze.json" "$out/$tag.cc.json" \
      "$out/$tag.plain.seconds" "$out/$tag.cc.seconds" <<'PY'
import json, sys
tag, plain, cc, rep = sys.argv[1], *(json.load(open(f)) for f in sys.argv[2:5])
sp, sc = (float(open(f).read()) for f in sys.argv[5:7])
fp, fc = sum(plain["filament_mm"]) / 1000, sum(cc["filament_mm"]) / 1000
tp, tc = plain["print_time_s"], cc["print_time_s"]
hm = lambda t: f"{int(t // 3600)}h{int(t % 3600 // 60):02d}m"
print(f"| {tag} | {rep['azimuth_deg']:.0f} | {rep['interference_mm3_at_0']:.0f} / "
      f"{rep['interference_mm3_at_azimuth']:.0f} | {fp:.2f} → {fc:.2f} (×{fc / fp:.2f}) | "
      f"{sum(rep['rampart_filament_mm']) / 1000:.2f} | {sum(rep['refill_filament_mm']) / 1000:.2f} | "
      f"{hm(tp)} → {hm(tc)} (×{tc / tp:.2f}) | {sp:.2f} → {sc:.2f} (×{sc / sp:.1f}) |")
PY
  done
done
