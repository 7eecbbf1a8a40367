// Overhang perimeters (PrusaSlicer 2.5 PerimeterGenerator, `overhangs`): the parts of a
// perimeter whose centre line lies farther than half a nozzle outside the layer below are
// printed as ;TYPE:Overhang perimeter, with the bridge flow (a round thread of the nozzle
// diameter) at bridge_speed. Runs after ordering, so a loop's pieces keep its seam and order.
#pragma once
#include <vector>

#include "core/polygon.h"
#include "slicer/settings.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct PolylinePiece {
    Path points;
    bool outside = false;
};
// `line` cut where it crosses the boundary of `region`, in order along the line; each piece is
// wholly inside or outside.
std::vector<PolylinePiece> split_along(const Path& line, const Paths& region);

// Replaces, on every layer but the first, each perimeter that leaves the layer below (grown by
// half the nozzle diameter) by its consecutive supported and overhang pieces.
void split_overhangs(std::vector<Layer>& layers, const PrintSettings& s);

}  // namespace fab::slicer
