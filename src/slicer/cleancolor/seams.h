// Seam (zipper) placement (thesis 1.6, later improvement): the start of a cyclic perimeter is put
// on a high-curvature vertex, concave corners first (they are the least visible), instead of
// using ambient occlusion (which stays available as SeamMode::Occlusion, thesis 1.4.4).
#pragma once
#include <vector>

#include "slicer/cleancolor/types.h"

namespace fab::cleancolor {

enum class SeamMode { Hidden, Occlusion, Nearest };

struct SeamParams {
    double window = 0.6;          // mm of path on each side summed into a corner's turn
    double min_turn_deg = 25;     // below this a vertex is not a corner
    double concave_weight = 2.0;  // priority of concave over convex corners
};

// Signed turning angle (radians) at every vertex of a closed ring, summed over +-window mm,
// positive where the ring turns towards its material side's outside (convex corner) when the
// material lies on the left of the direction of travel.
std::vector<double> turning_angles(const Path& ring, double window);

// Visibility-like seam cost in [0, 1] for every vertex: 0 on the best concave corners, 1 where a
// seam would show. `material_left` says which side of the ring is solid.
std::vector<double> seam_costs(const Path& ring, bool material_left, const SeamParams& params = {});

// Vertex where the seam should go (lowest cost, first on ties).
int seam_vertex(const Path& ring, bool material_left, const SeamParams& params = {});

// Whether the solid lies on the left of the ring, tested against the layer's regions.
bool material_on_left(const Path& ring, const Paths& solid);

}  // namespace fab::cleancolor
