// What to buy besides the planks and in which order to put them together (issue 26): hardware
// per joint and an assembly order from the floor up.
//  - rest (a plank on a vertical's top) and stand (a vertical on a plank): 2 wood screws
//    4 x 50 mm through the horizontal plank into the vertical's end grain, plus 2 dowels 8 x 40 mm
//    to keep it square;
//  - butt (a plank end against another plank's side): 2 wood screws 4 x 50 mm through the side;
//  - a pillar on the floor: 2 felt pads.
// The shelf stands on its own (stability.h) under its own and its items' weight; a wall anchor is
// still counted for each group taller than four times the smaller side of its floor contacts, as
// a precaution against tipping under loads not checked here (someone pulling or climbing).
#pragma once
#include <string>
#include <vector>

#include "core/json_io.h"
#include "shelf/plank.h"

namespace fab::shelf {

struct Hardware {
    int screws_4x50 = 0, dowels_8x40 = 0, felt_pads = 0, wall_anchors = 0;
};

struct AssemblyStep {
    int plank = 0;
    std::vector<int> onto;  // planks it is fixed to that are already in place (-1: the floor)
};

Hardware shelf_hardware(const Shelf& s);
// Every plank after the planks (or floor) it stands or rests on; ties from low to high.
std::vector<AssemblyStep> assembly_order(const Shelf& s);
Json assembly_json(const Shelf& s);

}  // namespace fab::shelf
