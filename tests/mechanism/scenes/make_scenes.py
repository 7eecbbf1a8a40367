#!/usr/bin/env python3
"""Writes the Algodoo scenes of this folder, shaped like the public scenes of issue #20 (none of
those is copied): a 22-part elliptic mechanism (gears driving coupler curves), 8- and 62-bar
scissors without a motor, and a see-saw beside a gear train with planes, springs, groups,
circles, polygons and many fixjoints (to planes and between shapes). Units: metres, as Algodoo."""
import math, os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../examples/mechanism"))
from linkage_geometry import circle_intersection

def fmt(v):
    if isinstance(v, bool): return "true" if v else "false"
    if isinstance(v, (int, float)): return "%.6f" % v if isinstance(v, float) else str(v)
    if isinstance(v, (list, tuple)): return "[" + ", ".join(fmt(x) for x in v) + "]"
    return v

class Scene:
    def __init__(self, title):
        self.out = ["\ufeff// FileVersion 21", "// written by tests/mechanism/scenes/make_scenes.py",
                    'FileInfo -> {\n    title = "%s";\n    version = 21\n};' % title,
                    "Sim -> {\n    gravitySwitch = true;\n    frequency = 60.000000\n};"]
        self.next_id = 100
    def add(self, kind, **fields):
        body = ";\n".join("    %s := %s" % (k, fmt(v)) for k, v in fields.items())
        self.out.append("Scene.add%s {\n%s\n};" % (kind, body))
    def geom(self, kind, pos, angle=0.0, glued=False, collide=1, body=None, **extra):
        self.next_id += 1
        gid = self.next_id
        self.add(kind, geomID=gid, body=0 if glued else (body or gid), pos=list(pos), angle=float(angle),
                 collideSet=collide, glued=glued, density=2.0, friction=0.5, restitution=0.5, zDepth=1.0,
                 onCollide="(e)=>{}", **extra)
        return gid
    def bar(self, a, b, width=0.06, collide=0, **kw):
        c = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
        length = math.dist(a, b) + width
        return self.geom("Box", c, math.atan2(b[1] - a[1], b[0] - a[0]), collide=collide, size=[length, width], **kw), c
    def local(self, c, angle, p):
        dx, dy = p[0] - c[0], p[1] - c[1]
        return [math.cos(-angle) * dx - math.sin(-angle) * dy, math.sin(-angle) * dx + math.cos(-angle) * dy]
    def joint(self, kind, g0, local0, g1, pos1, motor=False, speed=1.0):
        self.add(kind, geom0=g0, geom0pos=local0, geom1=g1, geom1pos=pos1, motor=motor, motorSpeed=speed,
                 motorTorque=100.0, ccw=True, size=0.04, distanceLimit="+inf", impulseLimit="+inf")
    def save(self, path):
        open(path, "w").write("\n".join(self.out) + "\n")

def gear_surface(teeth, module):
    pitch, tip, root = 0.5 * module * teeth, 0.5 * module * teeth + module, 0.5 * module * teeth - 1.25 * module
    step, pts = 2 * math.pi / teeth, []
    for k in range(teeth):
        a = k * step
        for r, f in ((root, -0.30), (tip, -0.13), (tip, 0.13), (root, 0.30)):
            pts.append([r * math.cos(a + f * step), r * math.sin(a + f * step)])
    return [pts]

# Bodies as geometries: each bar is its own body, hinged by world positions.
class Hinges:
    def __init__(self, scene): self.s, self.where = scene, {}
    def put(self, gid, centre, angle): self.where[gid] = (centre, angle)
    def hinge(self, ga, gb, p, motor=False, speed=1.0):
        ca, aa = self.where[ga]
        if gb == 0: self.s.joint("Hinge", ga, self.s.local(ca, aa, p), 0, list(p), motor, speed)
        else:
            cb, ab = self.where[gb]
            self.s.joint("Hinge", ga, self.s.local(ca, aa, p), gb, self.s.local(cb, ab, p), motor, speed)

def elliptic(path):
    """A sun gear (motor) meshing five gears; a pin on each drives a coupler and a rocker whose
    coupler points trace ellipses; six glued base plates: 22 parts."""
    s = Scene("elliptic mechanism"); h = Hinges(s)
    m, zs, zp = 0.05, 20, 14
    R = 0.5 * m * (zs + zp)
    sun = s.geom("Polygon", (0, 0), 0.0, collide=1, surfaces=gear_surface(zs, m)); h.put(sun, (0, 0), 0.0)
    h.hinge(sun, 0, (0, 0), motor=True, speed=1.0)
    for k in range(5):
        phi = 2 * math.pi * k / 5 + 0.3
        c = (R * math.cos(phi), R * math.sin(phi))
        phase = ((math.degrees(phi) % (360 / zs)) / (360 / zs))
        ang = math.radians(math.degrees(phi) + 180 - (0.5 - phase) * 360 / zp)
        g = s.geom("Polygon", c, ang, collide=1, surfaces=gear_surface(zp, m)); h.put(g, c, ang)
        h.hinge(g, 0, c)
        out = (math.cos(phi), math.sin(phi))
        pin = (c[0] + 0.12 * out[0], c[1] + 0.12 * out[1])
        o2 = (c[0] + 0.9 * out[0] - 0.3 * out[1], c[1] + 0.9 * out[1] + 0.3 * out[0])
        tip = circle_intersection(pin, 0.75, o2, 0.45)
        cg, cc = s.bar(pin, tip); h.put(cg, cc, math.atan2(tip[1] - pin[1], tip[0] - pin[0]))
        rg, rc = s.bar(o2, tip); h.put(rg, rc, math.atan2(tip[1] - o2[1], tip[0] - o2[0]))
        h.hinge(cg, g, pin); h.hinge(cg, rg, tip); h.hinge(rg, 0, o2)
    for k in range(6):
        s.geom("Box", (-1.6 + 0.64 * k, -1.9), 0.0, glued=True, collide=0, size=[0.5, 0.08])
    s.save(path)

def scissor(path, cells, title):
    s = Scene(title); h = Hinges(s)
    w, ht = 0.4, 0.3
    prev_l = prev_r = None
    for c in range(cells):
        y0, y1 = c * ht, (c + 1) * ht
        up, uc = s.bar((0, y0), (w, y1)); h.put(up, uc, math.atan2(ht, w))
        dn, dc = s.bar((w, y0), (0, y1)); h.put(dn, dc, math.atan2(ht, -w))
        h.hinge(up, dn, (w / 2, (y0 + y1) / 2))
        if prev_l: h.hinge(up, prev_l, (0, y0)); h.hinge(dn, prev_r, (w, y0))
        prev_l, prev_r = dn, up
    s.save(path)

def seesaw_gears(path):
    """A see-saw beside a gear train: 5 planes, boxes, circles, polygons, springs, groups and 61
    fixjoints (to planes, and between touching shapes)."""
    s = Scene("see-saw and gears"); h = Hinges(s)
    planes = []
    for pos, ang in (((0, -0.5), 0.0), ((-3, 0), -math.pi / 2), ((4, 0), math.pi / 2), ((0, 4), math.pi), ((6, -0.5), 0.0)):
        s.next_id += 1; planes.append(s.next_id)
        s.add("Plane", geomID=s.next_id, body=0, pos=list(pos), angle=ang, collideSet=1, glued=True, density=2.0)
    fix = lambda a, b, pa, pb: s.joint("Fixjoint", a, pa, b, pb)
    nfix = 0
    # The see-saw: a triangle fulcrum fixed to the ground plane, a lever hinged on it, two seats
    # fixed to the lever and a ball on each seat.
    fulcrum = s.geom("Polygon", (0, -0.3), 0.0, collide=2, surfaces=[[[-0.2, -0.2], [0.2, -0.2], [0.0, 0.2]]])
    h.put(fulcrum, (0, -0.3), 0.0)
    fix(fulcrum, planes[0], [0, -0.2], [0, -0.5]); nfix += 1
    lever, lc = s.bar((-1.2, -0.1), (1.2, -0.1), width=0.08, collide=0); h.put(lever, lc, 0.0)
    h.hinge(lever, fulcrum, (0, -0.1))
    for side in (-1, 1):
        seat = s.geom("Box", (side * 1.0, -0.01), 0.0, collide=0, size=[0.2, 0.12])
        fix(seat, lever, [0, -0.05], [side * 1.0, 0.04]); nfix += 1
        ball = s.geom("Circle", (side * 1.0, 0.13), 0.0, collide=0, radius=0.08)
        fix(ball, seat, [0, -0.07], [0, 0.07]); nfix += 1
        s.add("Spring", geom0=lever, geom0pos=[side * 1.1, 0], geom1=planes[0], geom1pos=[side * 1.1, -0.5], length=0.4,
              constant=10.0, dampingFactor=0.1)
    # The gear train on a plate fixed to the ground plane.
    plate = s.geom("Box", (2.6, -0.3), 0.0, collide=0, size=[2.4, 0.1])
    fix(plate, planes[0], [0, -0.05], [2.6, -0.5]); nfix += 1
    m, x, angle, teeth = 0.05, 1.8, 0.0, 16
    prev = None
    for k, z in enumerate((16, 24, 12)):
        if prev:
            x += 0.5 * m * (teeth + z)
            phase = ((0 - angle) % (360 / teeth)) / (360 / teeth)
            angle = 180 - (0.5 - phase) * 360 / z
        g = s.geom("Polygon", (x, 0.9), math.radians(angle), collide=1, surfaces=gear_surface(z, m))
        h.put(g, (x, 0.9), math.radians(angle))
        h.hinge(g, 0, (x, 0.9), motor=(k == 0), speed=1.0)
        prev, teeth = g, z
    # A fence of posts along the ground: each fixed to the ground plane and to the next.
    posts = []
    for k in range(28):
        posts.append(s.geom("Box", (-2.8 + 0.1 * k, -0.45), 0.0, collide=0, size=[0.1, 0.1]))
        fix(posts[-1], planes[0], [0, -0.05], [-2.8 + 0.1 * k, -0.5]); nfix += 1
        if k: fix(posts[-1], posts[-2], [-0.05, 0], [0.05, 0]); nfix += 1
    while nfix < 61:  # and a few fixed twice, as users do
        fix(posts[nfix % 28], planes[0], [0, -0.05], [-2.8 + 0.1 * (nfix % 28), -0.5]); nfix += 1
    s.add("Group", name='"see-saw"')
    s.add("Group", name='"gears"')
    s.add("Pen", geom=lever, relPoint=[1.2, 0], size=0.02)
    s.save(path)

if __name__ == "__main__":
    elliptic("elliptic22.phn")
    scissor("scissor8.phn", 4, "scissor, 8 bars")
    scissor("scissor62.phn", 31, "scissor lift, 62 bars")
    seesaw_gears("seesaw_gears.phn")
