// Gap fill (PrusaSlicer's gap_fill): the strips left between perimeter loops, or inside the
// innermost loop where infill does not fit, too narrow for another loop, printed as single
// beads along their middle whose width follows the local thickness (a medial axis by the
// middle of the two sides, widths from the distance to the boundary), so that the bead's
// cross-section fills the gap: spacing w - h (1 - pi/4) = local thickness.
#pragma once
#include <vector>

#include "core/polygon.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct GapFillParams {
    double min_width = 0.054;  // thinner gaps are left (PrusaSlicer: 0.2 w (1 - 0.4))
    double max_width = 0.81;   // wider parts are not gaps (PrusaSlicer: 2 perimeter spacings)
    double height = 0.2;       // layer height
    int extruder = 0;
};

// Keeps the parts of `gaps` between min_width and max_width (PrusaSlicer's filter: an opening
// by min/2 minus an opening by max/2).
Paths gap_regions(const Paths& gaps, const GapFillParams& p);

// Variable-width beads along the middle of each gap region (Role::GapFill, open paths; one
// ExtrusionPath per stretch of similar width).
std::vector<ExtrusionPath> gap_fill(const Paths& gaps, const GapFillParams& p);

// Shared with the thin walls: length of an open polyline, and the middle line of an elongated
// ring (its two ends the farthest pair of vertices, its two sides walked at the same fraction
// of their lengths and averaged).
double polyline_length(const Path& p);
Path strip_midline(const Path& ring);

}  // namespace fab::slicer
