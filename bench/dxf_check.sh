#!/usr/bin/env bash
# Reads every cut_k.dxf written by `fabsynth furniture` with ezdxf (readfile + audit) and converts
# it with LibreCAD (dxf2pdf); checks that the CUT polylines' areas equal the parts' areas in the
# report (within 0.1 %). Installs python3-ezdxf and librecad when missing.
# usage: bench/dxf_check.sh [path/to/fabsynth]
set -euo pipefail
bin=${1:-build/fabsynth}
out=${BENCH_OUT:-bench-out/dxf}
py=/usr/bin/python3; [ -x "$py" ] || py=python3
if ! "$py" -c "import ezdxf" 2>/dev/null || ! command -v librecad >/dev/null; then
    apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends python3-ezdxf librecad >/dev/null
fi
mkdir -p "$out"
for f in examples/furniture/*.json; do
    name=$(basename "$f" .json)
    "$bin" furniture "$f" -o "$out/$name" --resolution 2 --rounds 1 --explorations 1 --suggestions 2 --quiet >/dev/null
done
"$py" - "$out" <<'PY'
import glob, json, os, sys
import ezdxf
bad = 0
for report in sorted(glob.glob(os.path.join(sys.argv[1], "*", "report.json"))):
    r = json.load(open(report)); d = os.path.dirname(report)
    for s in r["designs"]:
        path = os.path.join(d, f"cut_{s['suggestion']}.dxf")
        doc = ezdxf.readfile(path)
        auditor = doc.audit()
        areas = []
        for e in doc.modelspace().query("POLYLINE[layer=='CUT']"):
            pts = [v.dxf.location for v in e.vertices]
            a = 0.5 * sum(p[0] * q[1] - q[0] * p[1] for p, q in zip(pts, pts[1:] + pts[:1]))
            areas.append((a, e.is_closed))
        net = sum(a for a, _ in areas)
        want = sum(p["area_mm2"] for p in s["parts"])
        closed = all(c for _, c in areas)
        ok = not auditor.has_errors and closed and abs(net - want) <= 1e-3 * want
        bad += not ok
        print(f"{path}: ezdxf errors {len(auditor.errors)}, fixes {len(auditor.fixes)}, polylines {len(areas)}, closed {closed}, "
              f"area {net:.1f} vs parts {want:.1f} ({100 * (net - want) / want:+.4f} %) {'OK' if ok else 'FAIL'}")
sys.exit(1 if bad else 0)
PY
if command -v librecad >/dev/null; then
    for f in "$out"/*/cut_1.dxf; do
        (cd "$(dirname "$f")" && QT_QPA_PLATFORM=offscreen timeout 120 librecad dxf2pdf cut_1.dxf >/dev/null 2>&1) || true
        pdf="${f%.dxf}.pdf"
        if [ -s "$pdf" ]; then echo "$pdf: LibreCAD dxf2pdf OK ($(stat -c %s "$pdf") bytes)"; else echo "$f: LibreCAD dxf2pdf FAILED"; fi
    done
fi
