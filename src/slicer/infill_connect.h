// Joining infill lines along the boundary of their area (as PrusaSlicer connects sparse infill):
// two line ends that are neighbours along the same boundary ring, closer than `max_link` along
// it, are linked by the boundary between them, so the lines print as long zig-zags without
// travel. Links never form cycles; each end takes at most one link, shortest links first.
#pragma once
#include "core/polygon.h"

namespace fab::slicer {

Paths connect_along_boundary(const Paths& lines, const Paths& area, double max_link,
                             double on_boundary = 1e-3);

}  // namespace fab::slicer
