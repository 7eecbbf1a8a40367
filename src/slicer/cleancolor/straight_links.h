// Straight edges of the navigation graph (thesis 1.4.4) where its pathways leave none: the
// pathways ring the loops and the ends of open paths, and medial pathways never join open ends,
// so an infill end far from every loop was reached only the long way round, or not at all.
// Each function appends both directions of its edges to `edges`; they are costed with the rest.
#pragma once
#include <utility>
#include <vector>

#include "slicer/cleancolor/navigation_graph.h"

namespace fab::cleancolor {

// Every open-path end to the ends of other open paths within `radius` mm (the four nearest):
// nested perimeters and their ghosts leave no pathway between two infills a few millimetres
// apart (e.g. a core and the part around it), and the way round them costs far more than the
// straight crossing.
void link_open_ends(const NavigationGraph& g, const NavigationInput& in, double radius,
                    std::vector<std::pair<int, int>>& edges);

// Every open-path end to each loop within `radius` mm: to its closest node (one in every
// `sample_every` of the loop's nodes) in each 45° sector around the end, up to twice as far as
// the closest. A straight crossing of the infill is often cheaper than the way round, and the
// sectors give the search a choice of where to cross (heart@18: the crossing out of the part
// 3.7 -> 2.3 mm of ooze).
void link_open_ends_to_loops(const NavigationGraph& g, const NavigationInput& in, double radius,
                             int sample_every, std::vector<std::pair<int, int>>& edges);

}  // namespace fab::cleancolor
