// Verification: the final 3D parts moved by every frame's transforms must not intersect (beyond
// touching). Parts are stacks of extruded slabs, so the 3D test is exact with 2D booleans on
// the sections of slabs that share a z range.
#pragma once
#include <string>
#include <vector>

#include "mechanism/part_geometry.h"
#include "mechanism/simulation.h"

namespace fab::mechanism {

struct VerificationParams {
    double area_tolerance = 0.01;  // mm², intersections smaller than this count as touching
    int frame_stride = 1;
};

struct Collision {
    std::string a, b;
    int frame = 0;
    double z = 0;
    double area = 0;  // mm²
};

struct Verification {
    int collisions = 0;              // pairs of parts that intersect in some frame
    std::vector<Collision> examples; // the worst intersection of each colliding pair
    int frames_checked = 0;
};

Verification verify(const std::vector<PartSolid>& solids, const Simulation& sim,
                    const VerificationParams& params = {});

}  // namespace fab::mechanism
