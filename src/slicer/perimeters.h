// Perimeters and shells (thesis §2: "perimeters ... obtained by offsetting the polygons by half
// the diameter of the extruder; shells ... offsetting the perimeters inwards"), with
// PrusaSlicer's classic spacing: the external loop at w_ext / 2 inside the slice, the next at
// (s_ext + s) / 2 further in, then every s. Parts too thin for a loop are dropped by an
// opening (offset in, offset out) as PrusaSlicer does; they become thin walls when enabled.
#pragma once
#include <vector>

#include "core/polygon.h"
#include "slicer/flow.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct PerimeterParams {
    int count = 3;
    Flow external, perimeter;     // widths/spacings of the loops
    double solid_spacing = 0.41;  // spacing of solid infill (for the infill inset)
    FloatOrPercent infill_overlap{25, true};
    bool thin_walls = true;
    bool gap_fill = true;  // gap_fill_enabled
    double nozzle = 0.4;   // nozzle diameter: Arachne's min_bead_width (85 %) and min_feature_size
    int extruder = 0;
};

struct PerimeterResult {
    std::vector<ExtrusionPath> loops;  // closed loops; depth 0 = external (CCW outer, CW holes)
    std::vector<ExtrusionPath> thin_walls;  // open single beads in parts too thin for a loop
    std::vector<ExtrusionPath> gap_fill;    // variable-width beads in gaps between loops
    Paths infill_area;  // where infill goes (includes the overlap with the innermost loop)
};

// One island (or several) of a layer region.
PerimeterResult make_perimeters(const Paths& slices, const PerimeterParams& p);

// PrusaSlicer's extra_perimeters (PrintObject::make_perimeters): loops added to an island while
// more than 30 % of the length of the outlines of the layer above (`upper`, the same region)
// falls into the band 1.5 perimeter spacings wide just inside the island's perimeters, where
// the next layer would otherwise rest on infill (the top of a dome, a torus).
int extra_perimeters(const Paths& island, const Paths& upper, const PerimeterParams& p);

}  // namespace fab::slicer
