// Time sweeps of a part seen from another part's frame: ∪t (M_i^t)^-1 M_j^t P_j (thesis 2.1.2.1),
// with in-between poses interpolated so that no point jumps more than max_step between copies.
// The sweep is never built as one huge union (copies of a gear overlap massively): the tests
// and the carving below work copy by copy against the (small) target, with bounding-box culling.
#pragma once
#include <vector>

#include "mechanism/simulation.h"

namespace fab::mechanism {

// Pose of part j in the frame of part i at every frame; i = kBackground gives world poses.
std::vector<Pose> relative_track(const Simulation& sim, int i, int j);
// The track's poses plus interpolated ones, so that a shape of the given radius (about its
// frame origin) moves at most max_step between consecutive poses; near-duplicates are dropped.
std::vector<Pose> densify(const std::vector<Pose>& track, double radius, double max_step);
double shape_radius(const Paths& shape);
// The poses without those within `tolerance` (as densify measures a move) of an earlier one,
// angles taken modulo a turn: a gear turning several times relative to its neighbour, or a
// periodic motion sampled twice, repeats its copies, which a sweep does not need twice.
std::vector<Pose> distinct_poses(const std::vector<Pose>& poses, double radius, double tolerance);

// target \ ∪ copies of shape at the poses.
Paths subtract_sweep(Paths target, const Paths& shape, const std::vector<Pose>& poses);
// Whether some copy of shape overlaps target by more than min_area.
bool sweep_overlaps(const Paths& target, const Paths& shape, const std::vector<Pose>& poses,
                    double min_area);
// The sweep as one region (unions in a balanced tree); only for small pose sets. With a clip
// box, only the sweep within it (each copy is cut to the box before the unions: a gear's copies
// round its neighbour's frame are mostly far from the neighbour).
Paths sweep_union(const Paths& shape, const std::vector<Pose>& poses,
                  const Bounds2* clip = nullptr);

}  // namespace fab::mechanism
