#!/usr/bin/env python3
"""Writes the JSON examples of this folder (kept beside them so they can be regenerated/tweaked).
Coordinates in mm, angles in degrees; see docs/readme/mechanism.md for the format."""
import json, math, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from linkage_geometry import circle_intersection

def r4(p): return [round(p[0], 4), round(p[1], 4)]

def save(name, scene):
    json.dump(scene, open(name + ".json", "w"), indent=1)

def fourbar(prefix, o1, o2, crank, coupler, rocker, speed=180, up=True):
    a = r4([o1[0], o1[1] + crank])
    b = r4(circle_intersection(a, coupler, o2, rocker, up))
    parts = [
        {"name": prefix + "crank", "bar": [o1, a], "width": 10, "collide": 0},
        {"name": prefix + "coupler", "bar": [a, b], "width": 8, "collide": 0},
        {"name": prefix + "rocker", "bar": [o2, b], "width": 8, "collide": 0}]
    joints = [
        {"type": "hinge", "a": prefix + "crank", "b": "background", "anchor": o1, "motor": {"speed": speed}},
        {"type": "hinge", "a": prefix + "crank", "b": prefix + "coupler", "anchor": a},
        {"type": "hinge", "a": prefix + "coupler", "b": prefix + "rocker", "anchor": b},
        {"type": "hinge", "a": prefix + "rocker", "b": "background", "anchor": o2}]
    return parts, joints

# Four-bar crank-rocker on a static base.
p, j = fourbar("", [0, 0], [100, 0], 30, 100, 80)
p.append({"name": "base", "box": [130, 10], "center": [50, -45], "static": True, "collide": 0})
save("fourbar", {"name": "fourbar", "simulation": {"max_time": 8}, "parts": p, "joints": j})

# Crank-slider: the slider runs between two static guides (contacts).
a = [0, 25]; sx = math.sqrt(80 ** 2 - 25 ** 2)
save("crank_slider", {"name": "crank_slider", "simulation": {"max_time": 8}, "parts": [
    {"name": "crank", "bar": [[0, 0], a], "width": 10, "collide": 0},
    {"name": "rod", "bar": [a, [sx, 0]], "width": 8, "collide": 0},
    {"name": "slider", "box": [24, 12], "center": [sx, 0], "collide": 1},
    {"name": "guide_top", "box": [110, 6], "center": [sx, 9.2], "static": True, "collide": 1},
    {"name": "guide_bottom", "box": [110, 6], "center": [sx, -9.2], "static": True, "collide": 1}],
    "joints": [
    {"type": "hinge", "a": "crank", "b": "background", "anchor": [0, 0], "motor": {"speed": 180}},
    {"type": "hinge", "a": "crank", "b": "rod", "anchor": a},
    {"type": "hinge", "a": "rod", "b": "slider", "anchor": [sx, 0]}]})

# Gear train with a cyclic interaction: the driver X meshes G1 and G2, which overlap each other
# (other collision groups) and each sweep across the other's axle: G1 and G2 must be layered,
# and X spans both layers (thesis 2.1.5, "Gear Train": layering between the two central gears).
m, z = 2.5, 20
d = m * z  # centre distance of two meshing gears
g1, g2 = [0, 0], [20, 0]
x = [10, round(math.sqrt(d * d - 10 * 10), 4)]
parts = [{"name": "G1", "gear": z, "module": m, "center": g1, "collide": 1},
         {"name": "G2", "gear": z, "module": m, "center": g2, "angle": 9.0, "collide": 2},
         {"name": "X", "gear": z, "module": m, "center": x, "collide": 3},
         {"name": "base", "box": [40, 8], "center": [10, -45], "static": True, "collide": 0}]
joints = [{"type": "hinge", "a": "X", "b": "background", "anchor": x, "motor": {"speed": 90}},
          {"type": "hinge", "a": "G1", "b": "background", "anchor": g1},
          {"type": "hinge", "a": "G2", "b": "background", "anchor": g2}]
save("gear_train", {"name": "gear_train", "simulation": {"max_time": 4.5}, "parts": parts, "joints": joints})

# Scissor linkage: no chassis; driven by a hidden anchor and a hidden crank (simulated only).
w = 40
bars = {"b1": [[0, 0], [w, w]], "b2": [[w, 0], [0, w]], "b3": [[0, w], [w, 2 * w]], "b4": [[w, w], [0, 2 * w]]}
parts = [{"name": n, "bar": e, "width": 6, "collide": 0} for n, e in bars.items()]
parts.append({"name": "hidden_anchor", "circle": 3, "center": [0, 0], "static": True, "hidden": True, "collide": 0})
parts.append({"name": "hidden_crank", "bar": [[w, -8], [w, 0]], "width": 4, "hidden": True, "collide": 0})
joints = [
    {"type": "hinge", "a": "b1", "b": "b2", "anchor": [w / 2, w / 2]},
    {"type": "hinge", "a": "b3", "b": "b4", "anchor": [w / 2, 1.5 * w]},
    {"type": "hinge", "a": "b1", "b": "b4", "anchor": [w, w]},
    {"type": "hinge", "a": "b2", "b": "b3", "anchor": [0, w]},
    {"type": "hinge", "a": "b1", "b": "hidden_anchor", "anchor": [0, 0]},
    {"type": "hinge", "a": "hidden_crank", "b": "background", "anchor": [w, -8], "motor": {"speed": 120}},
    {"type": "hinge", "a": "b2", "b": "hidden_crank", "anchor": [w, 0]}]
save("scissor", {"name": "scissor", "simulation": {"max_time": 4}, "parts": parts, "joints": joints})

# A wheel with an arm passing over its axle: the wheel is carved for the arm (thesis Fig. 2.2).
pin = [20, 0]; rocker_g = [100, -60]; q = [100, 0]
save("wheel_arm", {"name": "wheel_arm", "simulation": {"max_time": 4}, "parts": [
    {"name": "wheel", "circle": 32, "center": [0, 0], "collide": 0},
    {"name": "arm", "bar": [pin, q], "width": 8, "collide": 0},
    {"name": "rocker", "bar": [rocker_g, q], "width": 8, "collide": 0},
    {"name": "base", "box": [40, 8], "center": [40, -75], "static": True, "collide": 0}], "joints": [
    {"type": "hinge", "a": "wheel", "b": "background", "anchor": [0, 0], "motor": {"speed": 180}},
    {"type": "hinge", "a": "wheel", "b": "arm", "anchor": pin},
    {"type": "hinge", "a": "arm", "b": "rocker", "anchor": q},
    {"type": "hinge", "a": "rocker", "b": "background", "anchor": rocker_g}]})

# Three-leg crankshaft (thesis Fig. 2.3): three couplers on one crank sweep across each other's
# crank pins, so they are layered and the crank includes them all.
rp, leg, rk = 7.0, 70.0, 40.0
parts = [{"name": "crank", "circle": 13, "center": [0, 0], "collide": 0}]
joints = [{"type": "hinge", "a": "crank", "b": "background", "anchor": [0, 0], "motor": {"speed": 180}}]
for k in range(3):
    ang = math.radians(90 + 120 * k)
    d = [math.cos(ang), math.sin(ang)]; pr = [-d[1], d[0]]
    pa = r4([rp * d[0], rp * d[1]])
    qa = r4([pa[0] + leg * d[0], pa[1] + leg * d[1]])
    g = r4([qa[0] + rk * pr[0], qa[1] + rk * pr[1]])
    parts.append({"name": "leg%d" % k, "bar": [pa, qa], "width": 8, "collide": 0})
    parts.append({"name": "rocker%d" % k, "bar": [g, qa], "width": 8, "collide": 0})
    joints += [{"type": "hinge", "a": "leg%d" % k, "b": "crank", "anchor": pa},
               {"type": "hinge", "a": "leg%d" % k, "b": "rocker%d" % k, "anchor": qa},
               {"type": "hinge", "a": "rocker%d" % k, "b": "background", "anchor": g}]
save("three_leg", {"name": "three_leg", "simulation": {"max_time": 4}, "parts": parts, "joints": joints})

# Mixer: three beaters on the corners of a triangle, each sweeping over the other two axles. They
# are layered; the middle one's axle is crossed above and below, so no plate can reach it: the
# chassis becomes a crankshaft, holding it from the free layer next to it (thesis 2.1.4).
parts, joints = [], []
for k in range(3):
    ang = math.radians(90 + 120 * k)
    o = r4([17.32 * math.cos(ang), 17.32 * math.sin(ang)])
    tip = r4([o[0] + 40 * math.cos(ang + 2.0), o[1] + 40 * math.sin(ang + 2.0)])
    parts.append({"name": "beater%d" % k, "bar": [o, tip], "width": 8, "collide": 0})
    joints.append({"type": "hinge", "a": "beater%d" % k, "b": "background", "anchor": o, "motor": {"speed": 180}})
parts.append({"name": "base", "box": [60, 8], "center": [0, -75], "static": True, "collide": 0})
save("mixer", {"name": "mixer", "simulation": {"max_time": 4}, "parts": parts, "joints": joints})

# Scotch yoke: the yoke has no joint at all, it is held by contacts (guides, crank pin): fins.
yoke_outline = [[8, -40], [32, -40], [32, 40], [8, 40]]
save("yoke_fins", {"name": "yoke_fins", "simulation": {"max_time": 4}, "parts": [
    {"name": "crank", "bar": [[0, 0], [20, 0]], "width": 10, "collide": 0},
    {"name": "crank_pin", "circle": 4, "center": [20, 0], "collide": 1},
    {"name": "yoke", "polygon": yoke_outline, "holes": [{"box": [8.6, 52], "center": [20, 0]}], "collide": 1},
    {"name": "guide_top", "box": [120, 6], "center": [20, 43.2], "static": True, "collide": 1},
    {"name": "guide_bottom", "box": [120, 6], "center": [20, -43.2], "static": True, "collide": 1}], "joints": [
    {"type": "hinge", "a": "crank", "b": "background", "anchor": [0, 0], "motor": {"speed": 180}},
    {"type": "fixed", "a": "crank_pin", "b": "crank", "anchor": [20, 0]}]})

# A larger machine (≥ 15 parts): three four-bars driven by one shaft line, a crank-slider and a
# gear pair, like the thesis's Frogger in spirit.
parts, joints = [], []
for k, (x0, up) in enumerate([(0, True), (140, True), (280, False)]):
    p, j = fourbar("fb%d_" % k, [x0, 0], [x0 + 90, 0], 25, 90, 70, 180, up)
    parts += p; joints += j
a = [0, -90 + 20]; sx = math.sqrt(70 ** 2 - 20 ** 2)
parts += [{"name": "sl_crank", "bar": [[0, -90], a], "width": 10, "collide": 0},
          {"name": "sl_rod", "bar": [a, [sx, -90]], "width": 8, "collide": 0},
          {"name": "sl_slider", "box": [22, 12], "center": [sx, -90], "collide": 1},
          {"name": "sl_guide_top", "box": [90, 6], "center": [sx, -90 + 9.2], "static": True, "collide": 1},
          {"name": "sl_guide_bottom", "box": [90, 6], "center": [sx, -90 - 9.2], "static": True, "collide": 1}]
joints += [{"type": "hinge", "a": "sl_crank", "b": "background", "anchor": [0, -90], "motor": {"speed": 180}},
           {"type": "hinge", "a": "sl_crank", "b": "sl_rod", "anchor": a},
           {"type": "hinge", "a": "sl_rod", "b": "sl_slider", "anchor": [sx, -90]}]
m, z = 4.0, 16
for k, c in enumerate([[220, -90], [220 + m * z, -90]]):
    parts.append({"name": "gear%d" % k, "gear": z, "module": m, "center": c, "angle": 0 if k == 0 else 180.0 / z,
                  "collide": 2})
    joints.append({"type": "hinge", "a": "gear%d" % k, "b": "background", "anchor": c})
joints[-2]["motor"] = {"speed": 180}
parts.append({"name": "base", "box": [120, 8], "center": [180, -150], "static": True, "collide": 0})
save("machine", {"name": "machine", "simulation": {"max_time": 4}, "parts": parts, "joints": joints})

# ---- Algodoo scenes (.phn), written in Algodoo's format (metres, radians) --------------------
def phn_geom(kind, gid, body, pos, angle, collide, glued, shape):
    s = "Scene.add%s {\n    geomID := %d;\n    body := %d;\n    pos := [%.6f, %.6f];\n    angle := %.6f;\n" % (
        kind, gid, body, pos[0], pos[1], angle)
    s += "    collideSet := %d;\n    glued := %s;\n    density := 2.0;\n    friction := 0.5;\n" % (
        collide, "true" if glued else "false")
    s += "    restitution := 0.5;\n    zDepth := 1.0;\n    onCollide := (e)=>{};\n" + shape + "\n};\n"
    return s

def phn_box(gid, body, a, b, width, collide=0, glued=False):
    c = [(a[0] + b[0]) / 2000, (a[1] + b[1]) / 2000]
    length = math.hypot(b[0] - a[0], b[1] - a[1]) / 1000
    ang = math.atan2(b[1] - a[1], b[0] - a[0])
    return phn_geom("Box", gid, body, c, ang, collide, glued, "    size := [%.6f, %.6f]" % (length + width / 1000, width / 1000))

def phn_hinge(g0, g0pos, g1, g1pos, motor=False, speed=0.0, ccw=True, kind="Hinge"):
    s = "Scene.add%s {\n    geom0 := %d;\n    geom0pos := [%.6f, %.6f];\n    geom1 := %d;\n    geom1pos := [%.6f, %.6f];\n" % (
        kind, g0, g0pos[0], g0pos[1], g1, g1pos[0], g1pos[1])
    if kind == "Hinge":
        s += "    motor := %s;\n    motorSpeed := %.6f;\n    motorTorque := 100.0;\n    ccw := %s;\n" % (
            "true" if motor else "false", speed, "true" if ccw else "false")
    s += "    size := 0.02;\n    distanceLimit := +inf;\n    impulseLimit := +inf\n};\n"
    return s

def local(a, b, p):  # point p (mm) in the frame of the box from a to b (metres)
    c = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2]
    ang = math.atan2(b[1] - a[1], b[0] - a[0])
    d = [p[0] - c[0], p[1] - c[1]]
    return [(math.cos(-ang) * d[0] - math.sin(-ang) * d[1]) / 1000, (math.sin(-ang) * d[0] + math.cos(-ang) * d[1]) / 1000]

head = "\ufeff// FileVersion 21\n// %s: written by hand for fabsynth (not exported from Algodoo)\n\nSim -> {\n    frequency = 60.0\n};\n"

# Four-bar with a glued base (boxes and hinges only).
o1, o2, a = [0, 0], [100, 0], [0, 30]
b = r4(circle_intersection(a, 100, o2, 80))
bars = {1: (o1, a, 10), 2: (a, b, 8), 3: (o2, b, 8)}
s = head % "four-bar linkage"
for g, (p, q, w) in bars.items(): s += phn_box(g, g, p, q, w)
s += phn_box(4, 0, [-15, -45], [115, -45], 10, glued=True)
s += phn_hinge(1, local(o1, a, o1), 0, [0, 0], True, math.pi, True)
s += phn_hinge(1, local(o1, a, a), 2, local(a, b, a))
s += phn_hinge(2, local(a, b, b), 3, local(o2, b, b))
s += phn_hinge(3, local(o2, b, o2), 0, [o2[0] / 1000, o2[1] / 1000])
open("fourbar.phn", "w").write(s)

# Crank-slider: the slider box collides with two glued guides.
a = [0, 25]; sx = math.sqrt(80 ** 2 - 25 ** 2); sl = [sx, 0]
s = head % "crank-slider"
s += phn_box(1, 1, [0, 0], a, 10) + phn_box(2, 2, a, sl, 8)
s += phn_box(3, 3, [sx - 12, 0], [sx + 12, 0], 12, collide=1)
s += phn_box(4, 0, [sx - 55, 9.2], [sx + 55, 9.2], 6, collide=1, glued=True)
s += phn_box(5, 0, [sx - 55, -9.2], [sx + 55, -9.2], 6, collide=1, glued=True)
s += phn_hinge(1, local([0, 0], a, [0, 0]), 0, [0, 0], True, math.pi, True)
s += phn_hinge(1, local([0, 0], a, a), 2, local(a, sl, a))
s += phn_hinge(2, local(a, sl, sl), 3, [0, 0])
open("crank_slider.phn", "w").write(s)

# Scotch yoke: a polygon with a hole (the yoke), a circle pin fixed to the crank.
s = head % "Scotch yoke held by contacts"
s += phn_box(1, 1, [0, 0], [20, 0], 10)
s += phn_geom("Circle", 2, 2, [0.020, 0], 0, 1, False, "    radius := 0.004")
outer = [[-0.012, -0.040], [0.012, -0.040], [0.012, 0.040], [-0.012, 0.040]]
hole = [[-0.0043, 0.026], [0.0043, 0.026], [0.0043, -0.026], [-0.0043, -0.026]]
surf = "    surfaces := [%s]" % ", ".join("[" + ", ".join("[%.6f, %.6f]" % tuple(p) for p in ring) + "]" for ring in (outer, hole))
s += phn_geom("Polygon", 3, 3, [0.020, 0], 0, 1, False, surf)
s += phn_box(4, 0, [-40, 43.2], [80, 43.2], 6, collide=1, glued=True)
s += phn_box(5, 0, [-40, -43.2], [80, -43.2], 6, collide=1, glued=True)
s += phn_hinge(1, local([0, 0], [20, 0], [0, 0]), 0, [0, 0], True, math.pi, True)
s += phn_hinge(2, [0, 0], 1, local([0, 0], [20, 0], [20, 0]), kind="Fixjoint")
open("yoke.phn", "w").write(s)
