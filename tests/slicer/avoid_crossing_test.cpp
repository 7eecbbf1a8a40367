// avoid_crossing_perimeters: travels routed inside the island (a U shape), end to end too.
#include "slicer/avoid_crossing.h"

#include <gtest/gtest.h>

#include "slicer/slice_pipeline.h"
#include "test_util.h"

namespace fab::slicer {
namespace {

// A U: two 4 x 20 arms joined by a 20 x 4 bottom, open at the top (x 4..16 is outside).
Paths u_shape() {
    return unite(unite({rectangle({0, 0}, {4, 20})}, {rectangle({16, 0}, {20, 20})}),
                 {rectangle({0, 0}, {20, 4})});
}

// Every point of the travel from a through `route` is inside `region`, on a fine sampling.
bool stays_inside(const Paths& region, Vec2 a, const Path& route) {
    Vec2 at = a;
    for (const Vec2& p : route) {
        for (int k = 0; k <= 200; ++k)
            if (!point_in_paths(at + (p - at) * (k / 200.0), region)) return false;
        at = p;
    }
    return true;
}

TEST(AvoidCrossing, TravelBetweenTheArmsOfAUGoesRoundTheBottom) {
    Paths u = u_shape();
    PolygonWithHoles island = to_polygons(offset(u, -0.2))[0];
    Vec2 a{2, 18}, b{18, 18};  // the tops of the two arms
    EXPECT_FALSE(segment_inside(island, a, b));
    Path route = route_inside(island, a, b);
    ASSERT_GE(route.size(), 3u);  // down one arm, across the bottom, up the other
    EXPECT_EQ(route.back().x, b.x);
    EXPECT_EQ(route.back().y, b.y);
    EXPECT_TRUE(stays_inside(offset(u, -0.19), a, route));
    // the shortest way inside: round the two inner corners, (3.8, 3.8) and (16.2, 3.8)
    double len = 0;
    Vec2 at = a;
    for (const Vec2& p : route) len += distance(at, p), at = p;
    double shortest = distance(a, {3.8, 3.8}) + 12.4 + distance({16.2, 3.8}, b);
    EXPECT_NEAR(len, shortest, 0.05);
    // a travel that stays inside is left straight
    Path direct = route_inside(island, {2, 18}, {2, 2});
    ASSERT_EQ(direct.size(), 1u);
}

TEST(AvoidCrossing, RoutesAroundAHole) {
    Paths ring = difference({rectangle({0, 0}, {20, 20})}, {rectangle({5, 5}, {15, 15})});
    PolygonWithHoles island = to_polygons(offset(ring, -0.2))[0];
    Path route = route_inside(island, {2, 10}, {18, 10});
    ASSERT_GE(route.size(), 3u);
    EXPECT_TRUE(stays_inside(offset(ring, -0.19), {2, 10}, route));
}

TEST(AvoidCrossing, SlicedUHasNoTravelOutsideItsIslands) {
    // The bottom bar only has room for perimeters: the infill of the two arms is two pieces (an
    // infill along the whole U is one zig-zag, with no travel).
    Mesh m = test::box_mesh({0, 0, 0}, {4, 20, 2});
    Mesh right = test::box_mesh({16, 0, 0}, {20, 20, 2});
    Mesh bottom = test::box_mesh({3.9, 0, 0}, {16.1, 2.6, 2});  // overlapping the arms a little
    Model model;
    model.volumes.push_back({"left", 1, 0, m});
    model.volumes.push_back({"right", 1, 0, right});
    model.volumes.push_back({"bottom", 1, 0, bottom});
    PrintSettings s;
    s.avoid_crossing_perimeters = true;
    s.skirts = 0;
    SliceOptions o;
    o.support_points = false;
    o.write_gcode = false;
    SliceResult r = slice(model, s, o);
    EXPECT_GT(r.figures.routed_travels, 0);
    for (const Layer& l : r.layers) {
        Paths all;
        for (const LayerRegion& g : l.regions)
            all.insert(all.end(), g.slices.begin(), g.slices.end());
        Paths region = offset(normalize(all), 1e-3);
        for (size_t k = 1; k < l.paths.size(); ++k) {
            const ExtrusionPath& prev = l.paths[k - 1];
            const ExtrusionPath& e = l.paths[k];
            if (prev.travel || prev.role == Role::SkirtBrim) continue;
            Vec2 a = prev.closed ? prev.polyline.front() : prev.polyline.back();
            Path to = e.travel ? e.polyline : Path{e.polyline.front()};
            EXPECT_TRUE(stays_inside(region, a, to)) << "layer " << l.index << " path " << k;
            if (e.travel) ++k;  // the path after the travel starts where it ends
        }
    }
}

}  // namespace
}  // namespace fab::slicer
