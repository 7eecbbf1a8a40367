#!/usr/bin/env bash
# Prints `fabsynth info` beside `prusa-slicer --info` for every mesh in ../shared/data/meshes
# (or the files given): per object, facet counts, volumes and parts, and whether they agree (facets
# and parts equal, volumes within 1e-5 relative: PrusaSlicer computes in single precision).
# Ends with a verdict and the wall time each tool took over all files.
# usage: bench/compare_info.sh [BUILD_DIR | FABSYNTH_BINARY] [MESH...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build}
shift || true
[ -d "$bin" ] && bin=$bin/fabsynth
[ -x "$bin" ] || { echo "compare_info: build $bin first" >&2; exit 1; }
if ! command -v prusa-slicer >/dev/null; then
    apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends prusa-slicer >/dev/null
fi
if [ $# -eq 0 ]; then
    mapfile -t meshes < <(find "$root/../shared/data/meshes" -type f \( -name '*.stl' -o -name '*.obj' \
        -o -name '*.3mf' -o -name '*.amf' \) | sort)
else
    meshes=("$@")
fi

# One line per object: "facets volume parts".
summarise() { awk '/^number_of_facets/ {f=$3} /^number_of_parts/ {p=$3} /^volume/ {print f, $3, p}'; }

printf '%-28s %3s  %8s %8s  %14s %14s %9s  %5s %5s  %s\n' file obj "facets" "" volume "" "rel.diff" parts "" ""
printf '%-28s %3s  %8s %8s  %14s %14s %9s  %5s %5s  %s\n' "" "" prusa ours prusa ours "" prusa ours status
bad=0
ours_s=0
prusa_s=0
now() { date +%s.%N; }
for m in "${meshes[@]}"; do
    name=$(basename "$m")
    t0=$(now)
    ours=$("$bin" info "$m" 2>&1 | summarise) || true
    t1=$(now)
    prusa=$(prusa-slicer --info "$m" 2>/dev/null | summarise) || true
    t2=$(now)
    ours_s=$(awk -v a="$ours_s" -v b="$t0" -v c="$t1" 'BEGIN {print a + c - b}')
    prusa_s=$(awk -v a="$prusa_s" -v b="$t1" -v c="$t2" 'BEGIN {print a + c - b}')
    if [ -z "$prusa" ]; then
        printf '%-28s %s\n' "$name" "prusa-slicer cannot load it; ours: $(echo "$ours" | head -1)"
        continue
    fi
    paste -d' ' <(echo "$prusa") <(echo "$ours") | awk -v n="$name" '
        { rel = ($2 != 0) ? ($5 - $2) / $2 : $5; if (rel < 0) rel = -rel
          ok = ($1 == $4 && rel < 1e-5 && $3 == $6) ? "ok" : "DIFF"
          printf "%-28s %3d  %8s %8s  %14s %14s %9.1e  %5s %5s  %s\n", n, NR, $1, $4, $2, $5, rel, $3, $6, ok
          if (ok != "ok") bad++ }
        END { exit bad > 0 }' || bad=$((bad + 1))
    [ "$(echo "$prusa" | wc -l)" = "$(echo "$ours" | wc -l)" ] || { echo "$name: object counts differ"; bad=$((bad + 1)); }
done
printf 'wall time for all files: fabsynth info %.2f s, prusa-slicer --info %.2f s\n' "$ours_s" "$prusa_s"
if [ "$bad" -eq 0 ]; then echo "all files agree"; else echo "$bad file(s) differ"; fi
