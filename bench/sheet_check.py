#!/usr/bin/python3
"""Independent check of `fabsynth nest` on sheets, from its output files only, with ezdxf and
Shapely (GEOS), sharing no code with the engine. Per sheet DXF: ezdxf audit without errors; the
closed CUT polylines nested by containment (even depth: a part's outer, odd: a hole, a ring
inside a hole: the outer of a part-in-part); every part inside the sheet's BOARD rectangle
(within the margin), no two parts overlapping, none closer than the spacing; the parts on all
sheets as many as expected and of the same total area as the input drawing's (when given).
usage: sheet_check.py SUMMARY.json [--parts N] [--area A] [--spacing S]  (one line; exit 1 on failure)
"""
import json, os, sys

import ezdxf
from shapely.geometry import Polygon

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from shapely_overlaps import overlap_problems

summary = json.load(open(sys.argv[1]))
arg = lambda k, d: float(sys.argv[sys.argv.index(k) + 1]) if k in sys.argv else d
want_parts, want_area = arg("--parts", -1), arg("--area", -1)
spacing = arg("--spacing", summary.get("spacing", 0.0))
margin = summary.get("margin", 0.0)
base = os.path.dirname(sys.argv[1])
errors, total_parts, total_area = [], 0, 0.0


def parts_of(rings):
    """Rings nested by containment into polygons with holes."""
    rings = sorted(rings, key=lambda r: -r.area)
    depth, parent = [0] * len(rings), [-1] * len(rings)
    for i, r in enumerate(rings):
        for j in range(i - 1, -1, -1):
            if rings[j].contains(r.representative_point()) and rings[j].area > r.area:
                parent[i], depth[i] = j, depth[j] + 1
                break
    polys = {}
    for i, r in enumerate(rings):
        if depth[i] % 2 == 0:
            polys[i] = [r.exterior.coords, []]
        else:
            polys[parent[i]][1].append(r.exterior.coords)
    return [Polygon(o, h) for o, h in polys.values()]


for s in summary["sheets"]:
    path = os.path.join(base, s["dxf"])
    doc = ezdxf.readfile(path)
    audit = doc.audit()
    if audit.has_errors:
        errors.append(f"{s['dxf']}: ezdxf audit: {len(audit.errors)} errors")
    rings, board = [], None
    for e in doc.modelspace().query("POLYLINE"):
        pts = [(v.dxf.location[0], v.dxf.location[1]) for v in e.vertices]
        if not e.is_closed:
            errors.append(f"{s['dxf']}: open polyline on {e.dxf.layer}")
        if e.dxf.layer == "BOARD":
            board = Polygon(pts)
        elif e.dxf.layer == "CUT":
            rings.append(Polygon(pts))
    if board is None:
        errors.append(f"{s['dxf']}: no BOARD outline")
        continue
    parts = parts_of(rings)
    if len(parts) != len(s["parts"]):
        errors.append(f"{s['dxf']}: {len(parts)} parts in the drawing, {len(s['parts'])} in the summary")
    inner = board.buffer(-margin + 1e-6, join_style=2)
    for k, p in enumerate(parts):
        if not p.is_valid:
            errors.append(f"{s['dxf']}: part {k} is not a valid polygon")
        if not inner.contains(p):
            errors.append(f"{s['dxf']}: part {k} leaves the sheet (margin {margin})")
    for a, b, ov, dist in overlap_problems(parts, spacing, 1e-3):
        if dist is None:
            errors.append(f"{s['dxf']}: parts {a} and {b} overlap by {ov:.3g} mm2")
        else:
            errors.append(f"{s['dxf']}: parts {a} and {b} {dist:.4f} mm apart (spacing {spacing})")
    total_parts += len(parts)
    total_area += sum(p.area for p in parts)
if want_parts >= 0 and total_parts != want_parts:
    errors.append(f"{total_parts} parts on the sheets, {int(want_parts)} expected")
if want_area > 0 and abs(total_area - want_area) > 1e-4 * want_area:
    errors.append(f"part area {total_area:.1f} mm2 on the sheets, {want_area:.1f} in the input")
print(f"{'ok' if not errors else 'FAIL'} sheets {len(summary['sheets'])} parts {total_parts} area {total_area:.1f} mm2"
      + "".join("\n  " + e for e in errors[:10]))
sys.exit(1 if errors else 0)
