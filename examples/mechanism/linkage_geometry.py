"""Geometry shared by the scripts that write mechanism scenes (examples/mechanism/make_examples.py,
tests/mechanism/scenes/make_scenes.py)."""
import math


def circle_intersection(p0, r0, p1, r1, upper=True):
    """The point at distance r0 from p0 and r1 from p1, on the left of p0 -> p1 when upper (the
    closest point when the circles do not meet)."""
    dx, dy = p1[0] - p0[0], p1[1] - p0[1]
    d = math.hypot(dx, dy)
    a = (r0 * r0 - r1 * r1 + d * d) / (2 * d)
    h = math.sqrt(max(r0 * r0 - a * a, 0))
    mx, my = p0[0] + a * dx / d, p0[1] + a * dy / d
    s = 1 if upper else -1
    return (mx - s * h * dy / d, my + s * h * dx / d)
