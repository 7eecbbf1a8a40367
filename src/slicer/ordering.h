// Ordering of the paths of a layer (thesis 1.4.3): per extruder (the active one first, fewer
// tool changes), skirt/brim, support, then island by island in PrusaSlicer 2.5's order (a
// nearest-neighbour chain over the islands' highest points from the highest island, the same
// whatever the nozzle's place, so the print goes round the same way each layer). Inside an island
// the loops are visited in reverse order of inclusion, from the inner-most shell to the
// external perimeter (children of the same depth by decreasing length), with the infill after
// them (before them with infill_first, as PrusaSlicer). Open paths are chained nearest
// neighbour, reversed when that is shorter; loops start at the seam (seam_position).
#pragma once
#include <vector>

#include "slicer/settings.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct OrderState {
    Vec2 position{0, 0};
    int extruder = 0;
    std::vector<Vec2> previous_seams;  // seams of the layer below (aligned seams)
};

// Reorders layer.paths in place (closed loops rotated to their seam).
void order_layer(Layer& layer, const PrintSettings& s, OrderState& state);

}  // namespace fab::slicer
