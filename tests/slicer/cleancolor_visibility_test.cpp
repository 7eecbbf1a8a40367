// Ambient occlusion with Embree (thesis 1.4.1, Fig. 1.8): values in [0, 1], lower in concave
// corners than on open faces.
#include <gtest/gtest.h>

#include "slicer/cleancolor/visibility.h"

using namespace fab;
using namespace fab::cleancolor;

namespace {

void add_box(Mesh& m, Vec3 a, Vec3 b) {
    const int base = int(m.vertices.size());
    for (int k = 0; k < 8; ++k)
        m.vertices.push_back({k & 1 ? b.x : a.x, k & 2 ? b.y : a.y, k & 4 ? b.z : a.z});
    // Outward faces as quads of corner indices (counter-clockwise seen from outside).
    const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : q) {
        m.triangles.push_back({base + f[0], base + f[1], base + f[2]});
        m.triangles.push_back({base + f[0], base + f[2], base + f[3]});
    }
}

}  // namespace

TEST(CleanColorVisibility, ConcaveCornerIsDarkerThanOpenFaces) {
    Mesh m;
    add_box(m, {0, 0, 0}, {20, 20, 2});   // floor
    add_box(m, {0, 0, 2}, {2, 20, 12});   // a wall standing on it along x = 0..2
    ASSERT_GT(m.volume(), 0);
    VisibilityParams p;
    p.cell = 1.0;
    p.rays = 64;
    VisibilityGrid g = ambient_occlusion({&m}, p);
    ASSERT_FALSE(g.values.empty());
    for (const auto& [k, v] : g.values) {
        EXPECT_GE(v, 0.f);
        EXPECT_LE(v, 1.f);
    }
    const float corner = g.at({2.4, 10.5, 2.4}, 0);  // floor next to the wall's foot
    const float far = g.at({18.5, 10.5, 2.05}, 0);   // floor far from the wall
    const float top = g.at({1.0, 10.5, 12.05}, 0);   // top of the wall
    EXPECT_LT(corner, 0.75f);
    EXPECT_GT(far, 0.85f);
    EXPECT_GT(top, 0.95f);
    EXPECT_LT(corner, far - 0.2f);
    // Far from any surface there is no value: 0, as in the thesis.
    EXPECT_EQ(g.at({50, 50, 50}), 0.f);
}
