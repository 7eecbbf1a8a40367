#!/usr/bin/python3
"""Independent check of a `fabsynth nest` result with Shapely (GEOS), sharing no code with the
engine: every item placed `demand` times in an allowed orientation, inside [0, length] x [0, H],
no two parts overlapping and, with --spacing, none closer than the spacing less 1e-9 of H
(bench/shapely_overlaps.py).
usage: nest_check.py INSTANCE.json RESULT.json [--spacing S]   (prints one line; exit 1 on failure)
"""
import json, math, os, sys

from shapely.geometry import Polygon

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from shapely_overlaps import overlap_problems

inst = json.load(open(sys.argv[1]))
res = json.load(open(sys.argv[2]))
spacing = float(sys.argv[sys.argv.index("--spacing") + 1]) if "--spacing" in sys.argv else 0.0
H, L = float(inst["strip_height"]), float(res["length"])
items = {it["id"]: it for it in inst["items"]}
errors, parts, counts = [], [], {}
for k, p in enumerate(res["placements"]):
    it = items.get(p["item"])
    if it is None:
        errors.append(f"placement {k}: unknown item {p['item']}")
        continue
    counts[p["item"]] = counts.get(p["item"], 0) + 1
    rot = float(p["rotation"])
    if not any(abs(rot - float(o)) < 1e-9 for o in it.get("allowed_orientations", [0.0])):
        errors.append(f"placement {k}: rotation {rot} not allowed")
    a = math.radians(rot)
    c, s = math.cos(a), math.sin(a)
    if rot % 90 == 0:
        c, s = [(1, 0), (0, 1), (-1, 0), (0, -1)][int(rot // 90) % 4]
    tx, ty = p["translation"]
    pts = [(c * x - s * y + tx, s * x + c * y + ty) for x, y in it["shape"]["data"]]
    poly = Polygon(pts)
    if not poly.is_valid:
        errors.append(f"placement {k}: invalid polygon")
    parts.append(poly)
for iid, it in items.items():
    if counts.get(iid, 0) != it.get("demand", 1):
        errors.append(f"item {iid}: {counts.get(iid, 0)} copies, demand {it.get('demand', 1)}")
eps = 1e-9 * max(H, L)
for k, poly in enumerate(parts):
    x0, y0, x1, y1 = poly.bounds
    if x0 < -eps or y0 < -eps or x1 > L + eps or y1 > H + eps:
        errors.append(f"part {k} outside the strip: {poly.bounds}")
worst = 0.0
for a, b, ov, dist in overlap_problems(parts, spacing, 1e-9 * H):
    worst = max(worst, ov)
    if dist is None:
        errors.append(f"parts {a} and {b} overlap by {ov:.3g}")
    else:
        errors.append(f"parts {a} and {b} {dist:.6g} apart (spacing {spacing})")
area = sum(p.area for p in parts)
print(f"{'ok' if not errors else 'FAIL'} parts {len(parts)} density {100 * area / (H * L):.3f} % "
      f"largest overlap {worst:.3g}" + ("".join("\n  " + e for e in errors[:10])))
sys.exit(1 if errors else 0)
