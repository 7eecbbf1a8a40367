// A stack of extruded slabs (part_geometry.h) → one closed, manifold triangle mesh. Walls are
// split wherever a cap vertex lies on them and caps wherever a wall vertex does, so every edge
// is shared by exactly two triangles (vertices are matched on Clipper's integer grid).
#pragma once
#include "core/mesh.h"
#include "mechanism/part_geometry.h"

namespace fab::mechanism {

Mesh layered_mesh(const std::vector<Slab>& slabs);

}  // namespace fab::mechanism
