#!/usr/bin/env python3
"""A laser-cut project as one ASCII DXF (mm, $INSUNITS 4) for `fabsynth nest`: a finger-jointed
box (6 panels), a tray with cup holes and finger-jointed walls, spur gears with axle holes,
washers, knobs, feet, hooks and a spline-edged handle -- 40 parts in all, drawn with the entity
kinds CAD tools write (LWPOLYLINE with bulges, LINE+ARC chains, CIRCLE, SPLINE).
usage: laser_project.py OUT.dxf [--parts N]   (N < 40: the first N parts, for fast tests)
"""
import math
import sys

out = sys.argv[1]
limit = int(sys.argv[sys.argv.index("--parts") + 1]) if "--parts" in sys.argv else 40
T = 3.0  # material thickness: finger depth
entities = []


def g(code, value):
    entities.append(f"{code}\n{value}\n")


def lwpoly(points, bulges=None, layer="CUT"):
    g(0, "LWPOLYLINE"); g(100, "AcDbEntity"); g(8, layer); g(100, "AcDbPolyline"); g(90, len(points)); g(70, 1)
    for k, (x, y) in enumerate(points):
        g(10, f"{x:.6f}"); g(20, f"{y:.6f}")
        if bulges and bulges[k]:
            g(42, f"{bulges[k]:.6f}")


def circle(cx, cy, r, layer="CUT"):
    g(0, "CIRCLE"); g(100, "AcDbEntity"); g(8, layer); g(100, "AcDbCircle"); g(10, f"{cx:.6f}"); g(20, f"{cy:.6f}"); g(40, f"{r:.6f}")


def line(a, b, layer="CUT"):
    g(0, "LINE"); g(100, "AcDbEntity"); g(8, layer); g(100, "AcDbLine"); g(10, f"{a[0]:.6f}"); g(20, f"{a[1]:.6f}"); g(11, f"{b[0]:.6f}"); g(21, f"{b[1]:.6f}")


def arc(cx, cy, r, a0, a1, layer="CUT"):
    g(0, "ARC"); g(100, "AcDbEntity"); g(8, layer); g(100, "AcDbCircle"); g(10, f"{cx:.6f}"); g(20, f"{cy:.6f}")
    g(40, f"{r:.6f}"); g(100, "AcDbArc"); g(50, f"{a0:.6f}"); g(51, f"{a1:.6f}")


def spline(ctrl, layer="CUT"):
    """A clamped cubic B-spline through its end points (closed when they are equal)."""
    p, n = 3, len(ctrl)
    knots = [0.0] * (p + 1) + [i / (n - p) for i in range(1, n - p)] + [1.0] * (p + 1)
    g(0, "SPLINE"); g(100, "AcDbEntity"); g(8, layer); g(100, "AcDbSpline"); g(70, 8); g(71, p); g(72, len(knots)); g(73, n); g(74, 0)
    for k in knots:
        g(40, f"{k:.6f}")
    for x, y in ctrl:
        g(10, f"{x:.6f}"); g(20, f"{y:.6f}"); g(30, "0.0")


def finger_edge(a, b, fingers, out_dir, invert=False):
    """Points from a to b (a excluded) with `fingers` tabs of depth T toward out_dir."""
    pts = []
    n = 2 * fingers + 1
    for i in range(n):
        t0, t1 = i / n, (i + 1) / n
        up = (i % 2 == 1) != invert
        d = T if up else 0.0
        p0 = (a[0] + (b[0] - a[0]) * t0 + out_dir[0] * d, a[1] + (b[1] - a[1]) * t0 + out_dir[1] * d)
        p1 = (a[0] + (b[0] - a[0]) * t1 + out_dir[0] * d, a[1] + (b[1] - a[1]) * t1 + out_dir[1] * d)
        if i > 0 or up:
            pts.append(p0)
        pts.append(p1)
    return pts


def panel(x, y, w, h, fingers=(5, 3), invert=False):
    """A rectangle w x h at (x, y) with finger tabs on all four edges."""
    corners = [(x, y), (x + w, y), (x + w, y + h), (x, y + h)]
    dirs = [(0, -1), (1, 0), (0, 1), (-1, 0)]
    pts = []
    for k in range(4):
        pts += finger_edge(corners[k], corners[(k + 1) % 4], fingers[k % 2], dirs[k], invert)
    clean = []
    for p in pts:
        if not clean or math.dist(clean[-1], p) > 1e-9:
            clean.append(p)
    if math.dist(clean[0], clean[-1]) < 1e-9:
        clean.pop()
    lwpoly(clean)


def gear(cx, cy, teeth, module, hole):
    r = module * teeth / 2
    ra, rf = r + module, r - 1.25 * module
    pts = []
    for k in range(teeth):
        a = 2 * math.pi * k / teeth
        step = 2 * math.pi / teeth
        for f, rr in ((0.0, rf), (0.2, rf), (0.35, ra), (0.65, ra), (0.8, rf)):
            pts.append((cx + rr * math.cos(a + f * step), cy + rr * math.sin(a + f * step)))
    lwpoly(pts)
    circle(cx, cy, hole)


def rounded_rect(x, y, w, h, r):
    # Corners as bulged vertices: a quarter turn has bulge tan(pi/8).
    b = math.tan(math.pi / 8)
    pts = [(x + r, y), (x + w - r, y), (x + w, y + r), (x + w, y + h - r), (x + w - r, y + h), (x + r, y + h), (x, y + h - r), (x, y + r)]
    lwpoly(pts, [0, b, 0, b, 0, b, 0, b])


def hook(x, y):
    """A J-shaped hook from lines and arcs (a chain of open entities)."""
    line((x, y), (x + 10, y))
    line((x + 10, y), (x + 10, y + 60))
    arc(x + 25, y + 60, 15, 180, 360)
    line((x + 40, y + 60), (x + 40, y + 50))
    line((x + 40, y + 50), (x + 50, y + 50))
    line((x + 50, y + 50), (x + 50, y + 60))
    arc(x + 25, y + 60, 25, 0, 180)
    line((x, y + 60), (x, y))


parts = []
# The box: front/back, top/bottom, sides.
for k in range(2):
    parts.append(lambda x, y: panel(x, y, 220, 140, (7, 5)))
for k in range(2):
    parts.append(lambda x, y: panel(x, y, 220, 110, (7, 3), invert=True))
for k in range(2):
    parts.append(lambda x, y: panel(x, y, 140, 110, (5, 3), invert=True))
# The tray: base with six cup holes and a slot, two long and two short walls.
def tray(x, y):
    rounded_rect(x, y, 260, 180, 12)
    for i in range(3):
        for j in range(2):
            circle(x + 50 + 80 * i, y + 50 + 80 * j, 32)
parts.append(tray)
for k in range(2):
    parts.append(lambda x, y: panel(x, y, 260, 40, (8, 1)))
for k in range(2):
    parts.append(lambda x, y: panel(x, y, 180, 40, (6, 1)))
# Gears.
for k in range(3):
    parts.append(lambda x, y: gear(x + 45, y + 45, 40, 2, 6))
for k in range(4):
    parts.append(lambda x, y: gear(x + 22, y + 22, 20, 2, 4))
# Small parts that fit the cup holes: washers and knobs; feet; hooks; handle.
for k in range(8):
    parts.append(lambda x, y: (circle(x + 14, y + 14, 14), circle(x + 14, y + 14, 5)))
for k in range(6):
    parts.append(lambda x, y: circle(x + 12, y + 12, 12))
for k in range(5):
    parts.append(lambda x, y: rounded_rect(x, y, 40, 20, 4))
for k in range(2):
    parts.append(hook)
def handle(x, y):
    spline([(x, y), (x + 30, y - 10), (x + 90, y - 10), (x + 120, y), (x + 120, y + 30), (x + 90, y + 40), (x + 30, y + 40), (x, y + 30), (x, y)])
    rounded_rect(x + 25, y + 8, 70, 16, 8)
parts.append(handle)
assert len(parts) == 40, len(parts)

x = y = 0.0
for k, draw in enumerate(parts[:limit]):
    draw(x + 20, y + 20)  # spread on a grid, 300 mm apart
    x += 300
    if x > 2400:
        x, y = 0.0, y + 300

header = "0\nSECTION\n2\nHEADER\n9\n$ACADVER\n1\nAC1015\n9\n$INSUNITS\n70\n4\n0\nENDSEC\n"
with open(out, "w") as f:
    f.write(header + "0\nSECTION\n2\nENTITIES\n" + "".join(entities) + "0\nENDSEC\n0\nEOF\n")
print(f"{out}: {min(limit, 40)} parts")
