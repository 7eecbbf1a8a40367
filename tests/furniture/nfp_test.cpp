// No-fit polygons and penetration depth against Clipper's intersection of the placed polygons:
// on hundreds of random placements of the shared instances' items (ESICUP set via
// jagua-rs/sparrow), a copy overlaps another with positive area exactly when its reference point
// is strictly inside their no-fit polygon.
#include "furniture/nfp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furniture/random.h"
#include "furniture/strip_model.h"

using namespace fab;
using namespace fab::furniture;

namespace {
std::string instance(const std::string& name) {
    return std::string(FABSYNTH_SHARED_DATA) + "/nesting/" + name + ".json";
}

Path placed(const StripModel& m, int shape, IPoint q) {
    Path p;
    for (IPoint v : m.shapes[shape].ring)
        p.push_back({double(v.x + q.x) / m.scale, double(v.y + q.y) / m.scale});
    return p;
}
}  // namespace

TEST(Nfp, PenetrationIsPositiveExactlyWhenThePolygonsOverlap) {
    for (const char* name : {"jakobs1", "shirts", "albano", "shapes0"}) {
        const NestInstance inst = read_nest_instance(instance(name));
        const StripModel m = build_strip_model(inst);
        Rng rng(11);
        int overlapping = 0, touching = 0;
        for (int trial = 0; trial < 1000; ++trial) {
            const int a = rng.below(int(m.shapes.size())), b = rng.below(int(m.shapes.size()));
            const IBox& ba = m.shapes[a].box;
            const IBox& bb = m.shapes[b].box;
            // b's reference somewhere its box meets a's box (overlaps are likely).
            const std::int64_t x0 = ba.x0 - bb.x1, x1 = ba.x1 - bb.x0;
            const std::int64_t y0 = ba.y0 - bb.y1, y1 = ba.y1 - bb.y0;
            IPoint q{x0 + std::int64_t(rng.uniform() * double(x1 - x0)),
                     y0 + std::int64_t(rng.uniform() * double(y1 - y0))};
            const Nfp& nfp = m.nfps->get(a, b);
            if (trial % 3 == 0) {  // on the no-fit polygon's boundary: touching, no overlap
                const IRing& r = nfp.rings[rng.below(int(nfp.rings.size()))];
                q = r[rng.below(int(r.size()))];
                ++touching;
            }
            const double d = penetration(nfp, q);
            const double ov =
                std::abs(area(intersection({placed(m, a, {0, 0})}, {placed(m, b, q)})));
            const double small = std::min(std::abs(signed_area(placed(m, a, {0, 0}))),
                                          std::abs(signed_area(placed(m, b, {0, 0}))));
            if (d > 0) {
                ++overlapping;
                EXPECT_GT(ov, 1e-9 * small) << name << " shapes " << a << ", " << b;
            } else {
                EXPECT_LT(ov, 1e-9 * small) << name << " shapes " << a << ", " << b << " at " << q.x
                                            << " " << q.y << " pen " << d;
            }
        }
        EXPECT_GT(overlapping, 50) << name;
        EXPECT_GT(touching, 50) << name;
    }
}

TEST(Nfp, PenetrationIsTheDistanceToSeparation) {
    // Two unit squares (grid 1000): B at (300, 0) relative to A overlaps by 0.7 along x.
    const IRing sq{{0, 0}, {1000, 0}, {1000, 1000}, {0, 1000}};
    const Nfp nfp = no_fit_polygon(sq, sq);
    EXPECT_DOUBLE_EQ(penetration(nfp, {300, 0}), 700);
    EXPECT_DOUBLE_EQ(penetration(nfp, {300, 900}), 100);
    EXPECT_EQ(penetration(nfp, {1000, 0}), 0);  // touching
    EXPECT_EQ(penetration(nfp, {1200, 0}), 0);
}
