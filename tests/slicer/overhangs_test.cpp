// Overhang perimeters (PrusaSlicer 2.5's `overhangs`): perimeter pieces farther than half a nozzle
// outside the layer below are ;TYPE:Overhang perimeter, a round thread of the nozzle diameter at
// bridge_speed; the pieces follow one another along the loop.
#include "slicer/overhangs.h"

#include <gtest/gtest.h>

#include "core/mesh_io.h"
#include "slicer/gcode_program.h"
#include "slicer/slice_pipeline.h"

namespace fab::slicer {
namespace {

TEST(Overhangs, SplitAlongKeepsOrderAndLength) {
    const Paths square{rectangle({2, -1}, {5, 1})};
    const std::vector<PolylinePiece> p = split_along({{0, 0}, {10, 0}, {10, 3}}, square);
    ASSERT_EQ(p.size(), 3u);
    EXPECT_TRUE(p[0].outside);
    EXPECT_FALSE(p[1].outside);
    EXPECT_TRUE(p[2].outside);
    EXPECT_NEAR(p[0].points.back().x, 2, 1e-9);
    EXPECT_NEAR(p[1].points.front().x, 2, 1e-9);
    EXPECT_NEAR(p[1].points.back().x, 5, 1e-9);
    ASSERT_EQ(p[2].points.size(), 3u);  // 5,0 -> 10,0 -> 10,3
    EXPECT_NEAR(p[2].points.back().y, 3, 1e-9);
}

// PrusaSlicer's bridge_overhang.stl: two 10 mm pillars 20 mm apart under a 3 mm plate. Only the
// first layer of the plate hangs over air: its loops over the gap are overhang perimeters.
TEST(Overhangs, BridgePlateLoopsOverTheGap) {
    SettingsLoader l;
    l.set("layer_height", "0.2");
    l.set("perimeters", "2");
    SliceOptions o;
    o.support_points = false;
    const std::string mesh =
        std::string(FABSYNTH_SOURCE_DIR) + "/tests/slicer/data/prusa_bridge_overhang.stl";
    SliceResult r = slice(read_model(mesh), l.settings, o);
    GcodeProgram g = parse_gcode(r.gcode);
    double overhang = 0;
    for (const GcodeSegment& s : g.segments) {
        if (!s.extrude || s.type != "Overhang perimeter") continue;
        overhang += distance(s.from, s.to);
        EXPECT_NEAR(s.z, 17.15, 1e-6);  // the plate's first layer: 0.35 + 84 x 0.2, cut at 17.05
        EXPECT_NEAR(s.feedrate, 60, 1e-6);  // bridge_speed
        EXPECT_NEAR(s.width, 0.4, 1e-6);    // the nozzle: thick bridges
        EXPECT_GT(s.from.x, 90 - 0.3);      // over the gap (x 90..110 once centred) only
        EXPECT_LT(s.from.x, 110 + 0.3);
    }
    // both loops along both 20 mm sides of the gap, less what lies on the pillars
    EXPECT_GT(overhang, 4 * 19.0);
    EXPECT_LT(overhang, 4 * 21.0);
    l.set("overhangs", "0");
    SliceResult off = slice(read_model(mesh), l.settings, o);
    EXPECT_EQ(off.gcode.find(";TYPE:Overhang perimeter"), std::string::npos);
    EXPECT_LT(off.figures.filament_mm[0], r.figures.filament_mm[0]);  // thinner beads
}

}  // namespace
}  // namespace fab::slicer
