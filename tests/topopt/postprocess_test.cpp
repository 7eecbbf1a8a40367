// Post-processing: smoothing + contour at 0.25, connectivity of supports and loads, drawings.
#include <gtest/gtest.h>

#include <cmath>

#include "topopt/topopt.h"

using namespace fab;
using namespace fab::topopt;

namespace {
Problem grid(int nx, int ny, double h) {
    Problem p;
    p.nelx = nx;
    p.nely = ny;
    p.h = h;
    p.origin = {10, -5};
    return p;
}
// A horizontal bar of solid rows [j0, j1) across the whole width.
std::vector<double> bar(const Problem& p, int j0, int j1) {
    std::vector<double> x(p.elements(), 0.0);
    for (int j = j0; j < j1; ++j)
        for (int i = 0; i < p.nelx; ++i) x[p.element(i, j)] = 1.0;
    return x;
}
}  // namespace

TEST(Outline, BarContourHasTheExpectedArea) {
    Problem p = grid(40, 20, 2.0);
    std::vector<double> x = bar(p, 8, 12);  // 4 rows of 2 mm: 8 mm thick bar, 80 mm long
    Paths raw = outline(p, x, {false, 0.25f});
    ASSERT_EQ(raw.size(), 1u);
    // Marching squares between element centres: the 0.25 level lies 0.75 h beyond the last
    // solid centre (rows y = 11..19 mm solid, centres 12..18: level at 10.5 and 19.5); the ends
    // are cut at the domain's edges x = 10 and 90.
    Bounds2 b = bounds(raw);
    EXPECT_NEAR(b.min.y, 10.5, 1e-6);
    EXPECT_NEAR(b.max.y, 19.5, 1e-6);
    EXPECT_NEAR(b.min.x, 10.0, 1e-6);
    EXPECT_NEAR(b.max.x, 90.0, 1e-6);
    // 9 x 80 mm less the four corner chamfers of marching squares (0.5 mm² each inside the domain).
    EXPECT_NEAR(area(raw), 9.0 * 80.0 - 4 * 0.5, 1e-6);
    Paths smooth = outline(p, x);  // box smoothing widens the 0.25 level a little
    ASSERT_EQ(smooth.size(), 1u);
    EXPECT_GT(area(smooth), area(raw));
}

TEST(Connectivity, BarJoinsItsEndsButNotADetachedPoint) {
    Problem p = grid(40, 20, 1.0);
    std::vector<double> x = bar(p, 8, 12);
    Vec2 left{10, -5 + 10}, right{50, -5 + 10}, far{30, -5 + 19};
    Connectivity c = check_connectivity(p, x, {left, right});
    EXPECT_TRUE(c.connected);
    EXPECT_EQ(c.components, 1);
    c = check_connectivity(p, x, {left, right, far});
    EXPECT_FALSE(c.connected);
    ASSERT_EQ(c.missing.size(), 1u);
    EXPECT_EQ(c.missing[0], 2);
    // Cut the bar in the middle: two components, the ends no longer joined.
    for (int j = 0; j < p.nely; ++j)
        for (int i = 18; i < 23; ++i) x[p.element(i, j)] = 0;
    c = check_connectivity(p, x, {left, right});
    EXPECT_FALSE(c.connected);
    EXPECT_EQ(c.components, 2);
    // A group (e.g. a support edge) counts as connected when any of its points touches.
    Connectivity g = check_group_connectivity(p, x, {{left}, {left, right}});
    EXPECT_TRUE(g.connected);
}

TEST(Drawings, SvgAndDxfCarryTheOutline) {
    Problem p = grid(30, 10, 1.0);
    std::vector<double> x = bar(p, 3, 7);
    for (int j = 4; j < 6; ++j)  // a hole in the bar
        for (int i = 10; i < 14; ++i) x[p.element(i, j)] = 0;
    Paths shape = outline(p, x, {false, 0.25f});
    ASSERT_EQ(shape.size(), 2u);
    std::string svg = outline_svg(p, shape);
    EXPECT_NE(svg.find("width=\"30mm\" height=\"10mm\" viewBox=\"0 0 30 10\""), std::string::npos);
    EXPECT_NE(svg.find("fill=\"none\" stroke=\"#FF0000\""), std::string::npos);
    std::string dxf = outline_dxf(p, shape);
    EXPECT_NE(dxf.find("AC1009"), std::string::npos);
    EXPECT_NE(dxf.find("$INSUNITS\n70\n4\n"), std::string::npos);
    auto count = [&](const std::string& s) {
        size_t n = 0;
        for (size_t k = dxf.find(s); k != std::string::npos; k = dxf.find(s, k + 1)) ++n;
        return n;
    };
    EXPECT_EQ(count("\nPOLYLINE\n"), 2u);
    EXPECT_EQ(count("\nSEQEND\n"), 2u);
    EXPECT_EQ(count("\nVERTEX\n"), shape[0].size() + shape[1].size());
    EXPECT_NE(dxf.find("POLYLINE\n8\ncut_outer\n"), std::string::npos);
    EXPECT_NE(dxf.find("POLYLINE\n8\ncut_inner\n"), std::string::npos);
    EXPECT_EQ(dxf.find("SPLINE"), std::string::npos);
    EXPECT_EQ(dxf.substr(dxf.size() - 6), "0\nEOF\n");
}

TEST(Drawings, DensityImageIsUpright) {
    Problem p = grid(4, 2, 1.0);
    std::vector<double> x(8, 0.0);
    x[p.element(0, 1)] = 1.0;  // top-left element solid
    Image img = density_image(p, x, 3);
    ASSERT_EQ(img.width, 12);
    ASSERT_EQ(img.height, 6);
    EXPECT_EQ(img.at(1, 1).r, 0);    // picture top-left: black
    EXPECT_EQ(img.at(1, 4).r, 255);  // bottom-left: white
}
