// Curves as polylines within a chord tolerance (the DXF and SVG readers of part_import.h).
#pragma once
#include "core/polygon.h"

namespace fab::furniture {

// Segments for an arc of `radius` sweeping |sweep| radians with chord error <= tolerance.
int arc_segments(double radius, double sweep, double tolerance);

// Points of the circular arc from angle a0 sweeping `sweep` (signed, radians) about c, the start
// included, the end included when `with_end`.
void append_arc(Path& out, Vec2 c, double radius, double a0, double sweep, double tolerance,
                bool with_end = true);

// The elliptical arc with semi-axes rx, ry, the x axis turned by `phi`, parameter t0 sweeping
// `sweep` (signed, radians).
void append_ellipse(Path& out, Vec2 c, double rx, double ry, double phi, double t0, double sweep,
                    double tolerance, bool with_end = true);

// A cubic Bézier curve from p0 (not appended) to p3, subdivided until flat within tolerance.
void append_cubic(Path& out, Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3, double tolerance);

// The bulge arc of DXF polylines from a to b (a not appended, b appended): bulge = tan(θ/4),
// positive counter-clockwise.
void append_bulge(Path& out, Vec2 a, Vec2 b, double bulge, double tolerance);

}  // namespace fab::furniture
