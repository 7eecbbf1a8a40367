// Time sweeps of a part seen from another part's frame: ∪t (M_i^t)^-1 M_j^t P_j (thesis 2.1.2.1),
// with in-between poses interpolated so that no point jumps more than max_step between copies.
#pragma once
#include <vector>

#include "mechanism/simulation.h"

namespace fab::mechanism {

// Pose of part j in the frame of part i at every frame; i = kBackground gives world poses.
std::vector<Pose> relative_track(const Simulation& sim, int i, int j);
// The union of `shape` placed at every pose of `track` (and in between, by interpolation).
Paths sweep(const Paths& shape, const std::vector<Pose>& track, double max_step_mm = 1.0);
// Whether the shape's bounding circle comes within `margin` of the other's along the track.
bool may_meet(const Paths& fixed, const Paths& moving, const std::vector<Pose>& track, double margin);
// Balanced union of many path sets (much faster than one huge union when copies overlap).
Paths unite_all(std::vector<Paths> sets);

}  // namespace fab::mechanism
