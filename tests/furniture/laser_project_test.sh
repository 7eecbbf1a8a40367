#!/usr/bin/env bash
# The 40-part laser-cut project (scripts/laser_project.py) nested on 600 x 400 mm sheets with
# part-in-part, a fast repeatable run: every part placed, the sheets at most one more than the
# area bound, the command's own exact check passed; with ezdxf and Shapely present (bench
# machines), bench/sheet_check.py re-checks the sheet DXFs independently. Then bad inputs: one
# line naming the file, exit 2, nothing written.
# usage: laser_project_test.sh FABSYNTH SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 "$src/scripts/laser_project.py" "$dir/project.dxf" >/dev/null
"$bin" nest "$dir/project.dxf" --sheet 600x400 --spacing 2 --orders 2 --quiet -o "$dir/out" >/dev/null
python3 - "$dir/out.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
parts = sum(len(s["parts"]) for s in r["sheets"])
inside = sum(1 for s in r["sheets"] for p in s["parts"] if p["inside"])
assert parts == 40, parts
assert r["validated"] and r["sheet_count"] <= r["sheets_by_area"] + 1, r
assert inside > 0, "no part inside a hole"
print(f"40 parts on {r['sheet_count']} sheets ({r['sheets_by_area']} by area), {inside} inside holes")
PY
for k in $(seq 1 "$(python3 -c "import json;print(json.load(open('$dir/out.json'))['sheet_count'])")"); do
    test -s "$dir/out_$k.dxf" && test -s "$dir/out_$k.svg"
done
if /usr/bin/python3 -c "import ezdxf, shapely" 2>/dev/null; then
    /usr/bin/python3 "$src/bench/sheet_check.py" "$dir/out.json" --parts 40 --spacing 2
else
    echo "ezdxf/shapely absent: independent check skipped"
fi
# Bad inputs.
printf '0\nSECTION\n2\nENTITIES\n0\nLINE\n8\n0\n10\n0\n20\n0\n11\n10\n21\n0\n0\nENDSEC\n0\nEOF\n' >"$dir/open.dxf"
printf 'not a drawing\n' >"$dir/junk.dxf"
printf '0\nSECTION\n2\nENTITIES\n0\nCIRCLE\n8\n0\n10\n0\n20\n0\n40\n500\n0\nENDSEC\n0\nEOF\n' >"$dir/big.dxf"
for bad in open junk big; do
    set +e
    err=$("$bin" nest "$dir/$bad.dxf" --sheet 600x400 --orders 1 --quiet -o "$dir/bad_$bad" 2>&1 >/dev/null)
    rc=$?
    set -e
    [ "$rc" = 2 ] || { echo "$bad.dxf: exit $rc, expected 2 ($err)"; exit 1; }
    [ "$(printf '%s\n' "$err" | wc -l)" = 1 ] || { echo "$bad.dxf: more than one line: $err"; exit 1; }
    case "$err" in "fabsynth: error: $dir/$bad.dxf: "*) ;; *) echo "$bad.dxf: message does not name the file: $err"; exit 1 ;; esac
    if ls "$dir"/bad_"$bad"* >/dev/null 2>&1; then echo "$bad.dxf: output written"; exit 1; fi
    echo "$err"
done
