// Polygons in millimetres over Clipper 6.4.2's integer engine (scale kClipperScale per mm).
// A Path is a closed ring; a Paths is a set of rings where outers are counter-clockwise and
// holes clockwise (Clipper's convention, which every result here follows).
#pragma once
#include <vector>

#include "core/vec.h"

namespace fab {

using Path = std::vector<Vec2>;
using Paths = std::vector<Path>;

constexpr double kClipperScale = 1e6;  // integer units per mm
// Largest |coordinate| the booleans accept (GeometryRangeError beyond): 1000 km, far inside
// Clipper's 4.6e12 mm range so that offsets and products of coordinates cannot overflow.
constexpr double kMaxCoordinateMm = 1e9;

enum class FillRule { EvenOdd, NonZero, Positive };
enum class JoinType { Miter, Round, Square };

struct Bounds2 {
    Vec2 min{1e300, 1e300}, max{-1e300, -1e300};
    bool empty() const { return min.x > max.x; }
    void add(Vec2 p);
    void add(const Bounds2& b);
    Vec2 size() const { return empty() ? Vec2{} : max - min; }
    Vec2 center() const { return (min + max) * 0.5; }
};

struct PolygonWithHoles {
    Path outer;   // counter-clockwise
    Paths holes;  // clockwise
};

// Booleans. Inputs may be in any orientation; `fill` says how input rings are interpreted.
Paths unite(const Paths& a, const Paths& b = {}, FillRule fill = FillRule::NonZero);
Paths difference(const Paths& a, const Paths& b, FillRule fill = FillRule::NonZero);
Paths intersection(const Paths& a, const Paths& b, FillRule fill = FillRule::NonZero);
Paths symmetric_difference(const Paths& a, const Paths& b, FillRule fill = FillRule::NonZero);
Paths normalize(const Paths& a, FillRule fill = FillRule::NonZero);  // union with itself

// Offset by delta mm (negative shrinks). arc_tolerance in mm for round joins.
Paths offset(const Paths& a, double delta, JoinType join = JoinType::Miter,
             double miter_limit = 3.0, double arc_tolerance = 0.005);
// Offset of open polylines into closed outlines (a stroke of half-width delta).
Paths offset_polylines(const Paths& lines, double delta, JoinType join = JoinType::Round,
                       double arc_tolerance = 0.005);
// Clip open polylines against closed regions: the parts inside (or outside when !inside).
Paths clip_polylines(const Paths& lines, const Paths& regions, bool inside = true);

double signed_area(const Path& p);  // positive for counter-clockwise
double area(const Paths& p);        // sum of signed areas: outers minus holes
bool is_ccw(const Path& p);
double perimeter(const Path& p);

// The first edge k (from p[k] to p[k+1]) that is degenerate or touches a non-adjacent edge of
// the ring, or -1 when the ring is simple. A sweep over x: near-linear on real outlines.
long self_crossing_edge(const Path& p);

// 1 inside, 0 outside, -1 on the boundary.
int point_in_polygon(Vec2 pt, const Path& p);
bool point_in_paths(Vec2 pt, const Paths& p, FillRule fill = FillRule::NonZero);

Paths simplify(const Paths& p, FillRule fill = FillRule::NonZero);  // removes self-intersections
Path douglas_peucker(const Path& p, double tolerance, bool closed = true);
Paths clean(const Paths& p, double distance = 0.001);  // drops near-duplicate vertices

Bounds2 bounds(const Path& p);
Bounds2 bounds(const Paths& p);

Paths translate(const Paths& p, Vec2 d);
Paths rotate(const Paths& p, double radians, Vec2 center = {});
Path reversed(const Path& p);

// Groups a normalised set of rings into outers with their holes (Clipper PolyTree).
std::vector<PolygonWithHoles> to_polygons(const Paths& p, FillRule fill = FillRule::NonZero);
Paths to_paths(const std::vector<PolygonWithHoles>& p);

// Axis-aligned rectangle and regular polygon approximating a circle (counter-clockwise).
Path rectangle(Vec2 min, Vec2 max);
Path circle(Vec2 center, double radius, int segments = 64);

}  // namespace fab
