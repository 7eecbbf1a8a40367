#!/usr/bin/env python3
"""Writes the two-colour Clean Color examples (binary STL, one file per extruder):
  cc_heart_{a,b}.stl  a body larger than the extruder spacing (thesis: dragon-heart): a tube of
                      60 mm with a core and an outer band in the second colour;
  cc_slabs_{a,b}.stl  thin interleaved colour slabs (thesis: crystal), 1.6 mm thick;
  cc_rose_{a,b}.stl   a small model inside the spacing (thesis: rose): a 14 mm star on a disc;
  cc_dome_{a,b}.stl   a layer-by-layer changing body larger than the spacing (the heart is a prism):
                      a 56 mm half-ellipsoid dome in colour a around a 24 mm core in colour b;
  cc_bars_{a,b}.stl   two 60 x 8 mm bars side by side, one per colour (thesis Fig. 1.4/1.5: a
                      part longer than the spacing): at 0° each bar lies under the idle nozzle's
                      ghost of itself, turned about Z it does not, so the azimuth matters;
  cc_tower_{a,b}.stl  a tall one (64 mm, 320 layers of 0.2 mm) whose layers all differ: a wavy
                      4 mm vase wall in colour a around a core in colour b.
Every volume is a set of closed prisms that touch the other colour only along faces.
Usage: make_clean_color_examples.py [OUTDIR]"""
import math
import os
import struct
import sys


def ring(r, n, phase=0.0):
    return [(r * math.cos(2 * math.pi * k / n + phase), r * math.sin(2 * math.pi * k / n + phase))
            for k in range(n)]


def prism(poly, z0, z1):
    """Triangles of a prism over a star-shaped counter-clockwise polygon (fan from its centroid)."""
    n = len(poly)
    cx = sum(p[0] for p in poly) / n
    cy = sum(p[1] for p in poly) / n
    t = []
    for k in range(n):
        a, b = poly[k], poly[(k + 1) % n]
        t.append(((cx, cy, z0), (b[0], b[1], z0), (a[0], a[1], z0)))  # bottom, facing down
        t.append(((cx, cy, z1), (a[0], a[1], z1), (b[0], b[1], z1)))  # top
        t.append(((a[0], a[1], z0), (b[0], b[1], z0), (b[0], b[1], z1)))
        t.append(((a[0], a[1], z0), (b[0], b[1], z1), (a[0], a[1], z1)))
    return t


def tube(r_out, r_in, n, z0, z1):
    """A closed annulus prism (outer ring CCW, inner ring CW as seen from outside)."""
    o, i = ring(r_out, n), ring(r_in, n)
    t = []
    for k in range(n):
        a, b = o[k], o[(k + 1) % n]
        c, d = i[k], i[(k + 1) % n]
        t.append(((a[0], a[1], z0), (b[0], b[1], z0), (b[0], b[1], z1)))  # outer wall
        t.append(((a[0], a[1], z0), (b[0], b[1], z1), (a[0], a[1], z1)))
        t.append(((c[0], c[1], z0), (d[0], d[1], z1), (d[0], d[1], z0)))  # inner wall, inwards
        t.append(((c[0], c[1], z0), (c[0], c[1], z1), (d[0], d[1], z1)))
        t.append(((a[0], a[1], z1), (b[0], b[1], z1), (d[0], d[1], z1)))  # top
        t.append(((a[0], a[1], z1), (d[0], d[1], z1), (c[0], c[1], z1)))
        t.append(((a[0], a[1], z0), (d[0], d[1], z0), (b[0], b[1], z0)))  # bottom
        t.append(((a[0], a[1], z0), (c[0], c[1], z0), (d[0], d[1], z0)))
    return t


def revolve(profile, n):
    """A closed solid of revolution about Z from a closed counter-clockwise (r, z) profile, r >= 0
    (the triangles an edge on the axis would make have no area and are left out)."""
    t = []
    m = len(profile)
    for k in range(n):
        a0, a1 = 2 * math.pi * k / n, 2 * math.pi * ((k + 1) % n) / n
        for j in range(m):
            (r0, z0), (r1, z1) = profile[j], profile[(j + 1) % m]
            p00 = (r0 * math.cos(a0), r0 * math.sin(a0), z0)
            p01 = (r0 * math.cos(a1), r0 * math.sin(a1), z0)
            p10 = (r1 * math.cos(a0), r1 * math.sin(a0), z1)
            p11 = (r1 * math.cos(a1), r1 * math.sin(a1), z1)
            t.extend(tri for tri in ((p00, p11, p10), (p00, p01, p11))
                     if len({tri[0], tri[1], tri[2]}) == 3)
    return t


def ellipse_arc(a, b, z_from, z_to, steps):
    """(r, z) points of r = a * sqrt(1 - (z / b)^2) from z_from to z_to, both included."""
    pts = []
    for k in range(steps + 1):
        z = z_from + (z_to - z_from) * k / steps
        pts.append((a * math.sqrt(max(0.0, 1 - (z / b) ** 2)), z))
    return pts


def box(x0, y0, z0, x1, y1, z1):
    return prism([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], z0, z1)


def star(r_out, r_in, points):
    p = []
    for k in range(2 * points):
        r = r_out if k % 2 == 0 else r_in
        a = math.pi * k / points + math.pi / 2
        p.append((r * math.cos(a), r * math.sin(a)))
    return p


def write_stl(path, tris, name):
    with open(path, "wb") as f:
        f.write(name.encode().ljust(80, b" ")[:80])
        f.write(struct.pack("<I", len(tris)))
        for a, b, c in tris:
            u = [b[i] - a[i] for i in range(3)]
            v = [c[i] - a[i] for i in range(3)]
            nrm = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
            ln = math.sqrt(sum(x * x for x in nrm)) or 1.0
            f.write(struct.pack("<3f", *[x / ln for x in nrm]))
            for p in (a, b, c):
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    n = 120
    # Heart: colour a is the 60 mm tube (split around a band), colour b the core and the band.
    a = revolve([(9, 0), (30, 0), (30, 15), (24, 15), (24, 25), (30, 25), (30, 40), (9, 40)], n)
    b = prism(ring(9, n), 0, 40) + tube(30, 24, n, 15, 25)
    write_stl(os.path.join(out, "cc_heart_a.stl"), a, "cc_heart_a")
    write_stl(os.path.join(out, "cc_heart_b.stl"), b, "cc_heart_b")
    # Slabs: 8 slabs of 1.6 mm in X, 20 mm in Y, 25 mm tall, alternating colours.
    a, b = [], []
    for k in range(8):
        (a if k % 2 == 0 else b).extend(box(-6.4 + 1.6 * k, -10, 0, -6.4 + 1.6 * (k + 1), 10, 25))
    write_stl(os.path.join(out, "cc_slabs_a.stl"), a, "cc_slabs_a")
    write_stl(os.path.join(out, "cc_slabs_b.stl"), b, "cc_slabs_b")
    # Rose: a disc and a cap in colour a, a six-pointed star between them in colour b.
    a = prism(ring(7, 72), 0, 3) + prism(ring(2, 36), 10, 12)
    b = prism(star(7, 3.5, 6), 3, 10)
    write_stl(os.path.join(out, "cc_rose_a.stl"), a, "cc_rose_a")
    write_stl(os.path.join(out, "cc_rose_b.stl"), b, "cc_rose_b")
    # Dome: colour a the shell between a 28 x 30 mm half-ellipsoid and a 12 x 20 mm one, colour b
    # the inner one; every layer's radii differ.
    core = ellipse_arc(12, 20, 0, 20, 16)
    a = revolve([(12, 0), (28, 0)] + ellipse_arc(28, 30, 0, 30, 24)[1:] + core[::-1][:-1], 72)
    b = revolve([(0, 0)] + core, 72)
    write_stl(os.path.join(out, "cc_dome_a.stl"), a, "cc_dome_a")
    write_stl(os.path.join(out, "cc_dome_b.stl"), b, "cc_dome_b")
    # Bars: 60 mm along X, 8 mm wide, 5 mm tall, touching along y = 0.
    write_stl(os.path.join(out, "cc_bars_a.stl"), box(-30, -8, 0, 30, 0, 5), "cc_bars_a")
    write_stl(os.path.join(out, "cc_bars_b.stl"), box(-30, 0, 0, 30, 8, 5), "cc_bars_b")
    # Tower: the wall's outer radius 14 + 4 sin(2 pi z / 32), 4 mm thick, 64 mm tall.
    h, steps = 64.0, 64
    zs = [h * k / steps for k in range(steps + 1)]
    r_out = [14 + 4 * math.sin(2 * math.pi * z / 32) for z in zs]
    inner = [(r - 4, z) for r, z in zip(r_out, zs)]
    a = revolve([inner[0]] + list(zip(r_out, zs)) + inner[::-1][:-1], 60)
    b = revolve([(0, 0)] + inner + [(0, h)], 60)
    write_stl(os.path.join(out, "cc_tower_a.stl"), a, "cc_tower_a")
    write_stl(os.path.join(out, "cc_tower_b.stl"), b, "cc_tower_b")


if __name__ == "__main__":
    main()
