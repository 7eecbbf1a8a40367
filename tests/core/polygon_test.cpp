#include "core/polygon.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

using namespace fab;

TEST(Polygon, AreaOfSquareAndHole) {
    Paths p = {rectangle({0, 0}, {10, 10}), reversed(rectangle({2, 2}, {4, 4}))};
    EXPECT_DOUBLE_EQ(area(p), 100.0 - 4.0);
}

TEST(Polygon, UnionOfOverlappingSquares) {
    Paths u = unite({rectangle({0, 0}, {10, 10})}, {rectangle({5, 0}, {15, 10})});
    ASSERT_EQ(u.size(), 1u);
    EXPECT_NEAR(area(u), 150.0, 1e-9);
}

TEST(Polygon, DifferenceMakesHole) {
    Paths d = difference({rectangle({0, 0}, {10, 10})}, {rectangle({2, 2}, {4, 4})});
    EXPECT_NEAR(area(d), 96.0, 1e-9);
    auto polys = to_polygons(d);
    ASSERT_EQ(polys.size(), 1u);
    EXPECT_EQ(polys[0].holes.size(), 1u);
}

TEST(Polygon, MiterOffsetOfSquare) {
    Paths o = offset({rectangle({0, 0}, {10, 10})}, 1.0, JoinType::Miter);
    EXPECT_NEAR(area(o), 144.0, 1e-6);
    Paths i = offset({rectangle({0, 0}, {10, 10})}, -1.0, JoinType::Miter);
    EXPECT_NEAR(area(i), 64.0, 1e-6);
}

TEST(Polygon, RoundOffsetOfSquareAddsQuarterCircles) {
    Paths o = offset({rectangle({0, 0}, {10, 10})}, 1.0, JoinType::Round);
    // Chords lose at most arc_tolerance x arc length = 0.005 x 2 pi.
    EXPECT_NEAR(area(o), 100.0 + 40.0 + kPi, 0.005 * 2 * kPi);
}

TEST(Polygon, PointInPolygon) {
    Path sq = rectangle({0, 0}, {10, 10});
    EXPECT_EQ(point_in_polygon({5, 5}, sq), 1);
    EXPECT_EQ(point_in_polygon({15, 5}, sq), 0);
    EXPECT_EQ(point_in_polygon({10, 5}, sq), -1);
    Paths holed = {sq, reversed(rectangle({2, 2}, {4, 4}))};
    EXPECT_FALSE(point_in_paths({3, 3}, holed));
    EXPECT_TRUE(point_in_paths({6, 6}, holed));
}

TEST(Polygon, TranslationKeepsArea) {
    Paths p = {circle({0, 0}, 5, 100)};
    EXPECT_NEAR(area(translate(p, {123.4, -56.7})), area(p), 1e-9);
    EXPECT_NEAR(area(rotate(p, 0.7)), area(p), 1e-6);
}

TEST(Polygon, ClipPolylineKeepsInsidePart) {
    Paths lines = {{{-5, 5}, {15, 5}}};
    Paths in = clip_polylines(lines, {rectangle({0, 0}, {10, 10})});
    ASSERT_EQ(in.size(), 1u);
    EXPECT_NEAR(distance(in[0].front(), in[0].back()), 10.0, 1e-6);
}

// Clipper's integers hold +/-4.6e12 mm; beyond kMaxCoordinateMm the booleans refuse the input
// (an InputError the CLI turns into exit 2) instead of Clipper's "Coordinate outside allowed
// range".
TEST(Polygon, CoordinatesBeyondTheKernelRangeAreAGeometryRangeError) {
    const Paths ok{rectangle({0, 0}, {kMaxCoordinateMm, 1})};
    EXPECT_NEAR(area(unite(ok, {})), kMaxCoordinateMm, 1e-3);
    for (double bad : {1e300, -2 * kMaxCoordinateMm, double(NAN), double(INFINITY)}) {
        const Paths p{{{0, 0}, {bad, 0}, {0, 1}}};
        EXPECT_THROW(unite(p, {}), GeometryRangeError) << bad;
        EXPECT_THROW(offset(p, 1.0), GeometryRangeError) << bad;
    }
}
