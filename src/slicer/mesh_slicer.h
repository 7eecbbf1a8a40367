// Mesh slicing (thesis §2, Figure 5): the intersection of horizontal planes with a triangle
// mesh, chained into closed loops by shared mesh edges. A vertex on the plane counts as above
// it (symbolic perturbation), so every crossing lies on an edge and neighbouring triangles
// produce the same point. Open chains (holes in the mesh) are joined end to start when their
// ends are close and dropped otherwise; gaps below 2 * closing_radius are closed
// morphologically, as PrusaSlicer's slice_closing_radius does. Parallel over planes (TBB).
#pragma once
#include <vector>

#include "core/mesh.h"
#include "core/polygon.h"

namespace fab::slicer {

struct MeshSliceParams {
    double closing_radius = 0.049;  // mm (slice_closing_radius)
    double max_join_gap = 2.0;      // mm: open chain ends closer than this are joined
};

struct SlicedMesh {
    std::vector<Paths> layers;  // one normalised region per plane (CCW outers, CW holes)
    long joined_gaps = 0;       // open chains joined (the mesh has holes)
    long dropped_chains = 0;    // open chains that could not be closed
};

// Slices `mesh` at each height of `zs` (any order). Vertices are merged first.
SlicedMesh slice_mesh(const Mesh& mesh, const std::vector<double>& zs,
                      const MeshSliceParams& params = {});

}  // namespace fab::slicer
