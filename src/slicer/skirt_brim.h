// Skirt (loops around the convex hull of the first layers, at skirt_distance) and brim (loops
// around the first layer's outer contours, brim_width wide), as PrusaSlicer prints them.
#pragma once
#include <vector>

#include "core/polygon.h"
#include "slicer/flow.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

Path convex_hull(std::vector<Vec2> points);

// Skirt loops (outermost last) around `footprint` (union of the first skirt_height layers).
std::vector<ExtrusionPath> make_skirt(const Paths& footprint, const PrintSettings& s, const Flow& f,
                                      int extruder);
// Brim loops (innermost first) around the outer contours of the first layer.
std::vector<ExtrusionPath> make_brim(const Paths& first_layer, const PrintSettings& s, const Flow& f,
                                     int extruder);

}  // namespace fab::slicer
