// Static stability of the shelf as a rigid assembly standing on the floor (issue 8 checks): for
// each connected group of planks, the centre of mass (with all items loaded, and unloaded) must lie
// inside the convex support polygon of its floor contacts, at least `min_margin` mm from its edge.
#pragma once
#include <vector>

#include "core/vec.h"
#include "shelf/plank.h"

namespace fab::shelf {

struct StabilityParams {
    double min_margin = 20;  // mm
};

struct ComponentStability {
    std::vector<int> planks;
    bool grounded = false;
    double margin_loaded = 0, margin_unloaded = 0;  // mm, negative: outside the support polygon
    Vec2 com_loaded, com_unloaded;
    std::vector<Vec2> support;  // convex hull of the floor contacts (CCW)
};

struct StabilityReport {
    bool stable = false;
    double margin = 0;  // mm, the smallest over components and load cases
    std::vector<ComponentStability> components;
};

// Groups of planks connected by joints; returns the group index of every plank.
std::vector<int> connected_groups(const Shelf& s, int* count = nullptr);

StabilityReport check_stability(const Shelf& s, const StabilityParams& p = {});

// Convex hull (Andrew's monotone chain), counter-clockwise, without collinear points.
std::vector<Vec2> convex_hull(std::vector<Vec2> pts);
// Distance from q to the boundary of a CCW convex polygon: positive inside, negative outside.
double signed_margin(const std::vector<Vec2>& hull, Vec2 q);

}  // namespace fab::shelf
