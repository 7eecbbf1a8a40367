// Visibility of the part's surface by ambient occlusion (thesis 1.4.1, Fig. 1.8): for surface
// samples, the fraction of rays in the normal's hemisphere that escape the model (Embree ray
// casting), stored on a sparse 3D grid; 1 is fully visible, 0 fully hidden. Queries with no value
// in their cell look in the cells around (nozzle-width neighbourhood) and return 0 otherwise.
#pragma once
#include <unordered_map>
#include <vector>

#include "core/mesh.h"

namespace fab::cleancolor {

struct VisibilityParams {
    double cell = 1.0;         // mm, sparse grid cell
    int rays = 32;             // per sample
    double max_distance = 30;  // mm, rays longer than this escape
    int max_subdivision = 64;  // a triangle is sampled on an m x m barycentric grid, m <= this
};

struct VisibilityGrid {
    double cell = 1.0;
    std::unordered_map<long long, float> values;  // key of (i, j, k) -> mean visibility
    // Visibility in [0, 1] at a point; `search` cells around when the point's cell is empty.
    float at(Vec3 p, int search = 1) const;
    static long long key(int i, int j, int k);
};

// Ambient occlusion of all volumes' surfaces together.
VisibilityGrid ambient_occlusion(const std::vector<const Mesh*>& meshes,
                                 const VisibilityParams& params = {});

}  // namespace fab::cleancolor
