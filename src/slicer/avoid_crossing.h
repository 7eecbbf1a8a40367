// Travels that stay inside the part (PrusaSlicer's avoid_crossing_perimeters): a travel whose
// straight line would leave the island it starts and ends in is replaced by a path along the
// island's boundary (offset inwards), between the points where the straight line leaves and
// re-enters it, shortened by pulling the string (a point is skipped while the shortcut stays
// inside). A travel between two islands, or from/to the skirt, brim or support, leaves the
// part anyway and stays straight.
#pragma once
#include <vector>

#include "core/polygon.h"
#include "slicer/settings.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

// True when the segment a-b does not cross the boundary of `region` and its middle is inside.
bool segment_inside(const PolygonWithHoles& region, Vec2 a, Vec2 b);

// The points to travel through from a to b (b last, a not included) inside `region`, which
// must contain both; {b} when the straight line stays inside or no route is found.
Path route_inside(const PolygonWithHoles& region, Vec2 a, Vec2 b);

struct AvoidCrossingFigures {
    long routed = 0;    // travels replaced by a route inside their island
    long straight = 0;  // travels that leave the part (between islands) or found no route
};

// Inserts travel paths (ExtrusionPath::travel) before the paths of every ordered layer whose
// straight approach would leave its island; a planned travel (Clean Color's) that leaves the
// island it starts and ends in is replaced by the route inside. The islands are the layer's slices
// offset inwards by `inset` (PrusaSlicer keeps travels inside the external perimeter's centre
// line).
AvoidCrossingFigures avoid_crossing_perimeters(std::vector<Layer>& layers, double inset);

}  // namespace fab::slicer
