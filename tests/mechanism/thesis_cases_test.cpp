// The thesis's own small cases: erasing and detachment (Fig. 2.4), the unsolvable four bars
// (Fig. 2.6), and inclusion preferred over layering where both are possible.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "mechanism/analysis.h"
#include "mechanism/depth_csp.h"
#include "mechanism/layout_graph.h"
#include "mechanism/pipeline.h"

using namespace fab;
using namespace fab::mechanism;

namespace {

struct Case {
    Scene scene;
    Simulation sim;
    Analysis an;
    LayoutGraph graph;
};

Case analyse_json(const std::string& json) {
    Case r;
    r.scene = parse_scene_json(json, "case.json");
    anchor_static_parts(r.scene);
    r.sim = simulate(r.scene);
    r.an = analyse(r.scene, r.sim);
    r.graph = orient_graph(r.an);
    return r;
}

int node(const Analysis& an, const std::string& name) {
    auto it = std::find(an.names.begin(), an.names.end(), name);
    return it == an.names.end() ? -1 : static_cast<int>(it - an.names.begin());
}

bool erases(const Analysis& an, const std::string& a, const std::string& b) {
    for (const Erase& e : an.erasing)
        if (e.eraser == node(an, a) && e.erased == node(an, b)) return true;
    return false;
}

bool includes(const LayoutGraph& g, const Analysis& an, const std::string& a,
              const std::string& b) {
    for (const Inclusion& i : g.inclusions)
        if (i.outer == node(an, a) && i.inner == node(an, b)) return true;
    return false;
}

}  // namespace

// Fig. 2.4 left: bar A turns a full circle over the fixed bar B and covers it entirely.
TEST(ThesisCases, ErasingFig2_4Left) {
    Case r = analyse_json(R"({"simulation": {"max_time": 3}, "parts": [
        {"name": "A", "bar": [[0, 0], [100, 0]], "width": 10, "collide": 0},
        {"name": "B", "bar": [[40, 30], [70, 30]], "width": 6, "static": true, "collide": 0}],
        "joints": [{"a": "A", "b": "background", "anchor": [0, 0], "motor": {"speed": 180}}]})");
    EXPECT_TRUE(r.sim.periodic);
    EXPECT_EQ(r.sim.frames.size(), 120u);             // one turn at 180°/s, 60 Hz
    EXPECT_TRUE(erases(r.an, "A", "B"));              // A's sweep (the disk of radius 105) covers B
    EXPECT_FALSE(erases(r.an, "B", "A"));             // B never moves: it covers little of A
    EXPECT_FALSE(includes(r.graph, r.an, "B", "A"));  // B cannot include A
}

// Fig. 2.4 right: bar A sweeps across the hinge between B and C: A must include both.
TEST(ThesisCases, DetachmentFig2_4Right) {
    Case r = analyse_json(R"({"simulation": {"max_time": 3}, "parts": [
        {"name": "A", "bar": [[50, -25], [50, 10]], "width": 8, "collide": 0},
        {"name": "B", "bar": [[50, 0], [100, 0]], "width": 8, "collide": 0},
        {"name": "C", "bar": [[0, 0], [50, 0]], "width": 8, "collide": 0}],
        "joints": [{"a": "A", "b": "background", "anchor": [50, -25], "motor": {"speed": 180}},
                   {"a": "B", "b": "C", "anchor": [50, 0]},
                   {"type": "fixed", "a": "B", "b": "background", "anchor": [100, 0]},
                   {"a": "C", "b": "background", "anchor": [0, 0]}]})");
    EXPECT_FALSE(erases(r.an, "A", "B"));
    EXPECT_FALSE(erases(r.an, "A", "C"));
    bool found = false;
    for (const Detach& d : r.an.detaching)
        found |= d.detacher == node(r.an, "A") &&
                 std::min(d.a, d.b) == std::min(node(r.an, "B"), node(r.an, "C")) &&
                 std::max(d.a, d.b) == std::max(node(r.an, "B"), node(r.an, "C"));
    EXPECT_TRUE(found);
    EXPECT_TRUE(includes(r.graph, r.an, "A", "B"));
    EXPECT_TRUE(includes(r.graph, r.an, "A", "C"));
    EXPECT_TRUE(r.graph.layerings.empty());
}

// Fig. 2.6: A and B are joined by a fixed joint; C turns on A and D on B; C and D overlap, both
// sweep across the fixed axle, and each across the other's hinge. Orientation must layer, and no
// assignment of layers works (the graph is given directly: these are the analysis's sets).
TEST(ThesisCases, UnsolvableFourBarsFig2_6) {
    Analysis an;
    an.part_of_node = {0, 1, 2, 3};
    an.names = {"A", "B", "C", "D"};
    an.edges = {{0, 1, EdgeKind::H, {0}},
                {0, 2, EdgeKind::H, {1}},
                {1, 3, EdgeKind::H, {2}},
                {2, 3, EdgeKind::O, {}}};
    an.detaching = {{2, 0, 1, 0}, {3, 0, 1, 0}, {3, 0, 2, 1}, {2, 1, 3, 2}};
    LayoutGraph g = orient_graph(an);
    EXPECT_GE(g.layerings.size(), 2u);
    DepthLayout d = solve_depths(g, an.names);
    EXPECT_FALSE(d.keeps_rules);
    EXPECT_TRUE(d.feasible);  // a layout still comes back: one layer per part
    EXPECT_EQ(d.status(), "fallback");
    EXPECT_FALSE(d.timed_out);  // infeasibility is proven, not a time-out
    ASSERT_FALSE(d.conflict.empty());
    EXPECT_FALSE(d.conflict_rules.empty());
    // The conflict names the fixed pair and a part hinged to it.
    EXPECT_TRUE(std::count(d.conflict.begin(), d.conflict.end(), 0) ||
                std::count(d.conflict.begin(), d.conflict.end(), 1));
}

// Two overlapping hinged bars could be layered or nested: inclusion is chosen (thesis 2.1.2).
TEST(ThesisCases, InclusionChosenOverLayering) {
    Case r = analyse_json(R"({"simulation": {"max_time": 3}, "parts": [
        {"name": "crank", "bar": [[0, 0], [30, 0]], "width": 10, "collide": 0},
        {"name": "arm", "bar": [[30, 0], [90, 20]], "width": 8, "collide": 0}],
        "joints": [{"a": "crank", "b": "background", "anchor": [0, 0], "motor": {"speed": 180}},
                   {"a": "crank", "b": "arm", "anchor": [30, 0]}]})");
    EXPECT_TRUE(r.graph.layerings.empty());
    EXPECT_TRUE(includes(r.graph, r.an, "crank", "arm") || includes(r.graph, r.an, "arm", "crank"));
    DepthLayout d = solve_depths(r.graph, r.an.names);
    ASSERT_TRUE(d.feasible);
    EXPECT_TRUE(d.optimal);
    // chassis ⊃ crank ⊃ arm (or arm ⊃ crank): sizes 5 + 3 + 1.
    EXPECT_EQ(d.total, 9);
}

// A contradiction on an edge turns it into a layering rule and restarts the orientation: the
// three-leg crankshaft (thesis Fig. 2.3) ends with the legs layered inside the crank.
TEST(ThesisCases, ThreeLegCrankshaft) {
    Scene s = read_scene(std::string(FABSYNTH_SOURCE_DIR) + "/examples/mechanism/three_leg.json");
    fit_scene(s);
    anchor_static_parts(s);
    Simulation sim = simulate(s);
    Analysis an = analyse(s, sim);
    LayoutGraph g = orient_graph(an);
    EXPECT_EQ(g.layerings.size(), 3u);
    EXPECT_EQ(g.restarts, 3);
    for (const char* leg : {"leg0", "leg1", "leg2"})
        EXPECT_TRUE(includes(g, an, "crank", leg)) << leg;
    DepthLayout d = solve_depths(g, an.names);
    ASSERT_TRUE(d.feasible);
    int crank = node(an, "crank");
    EXPECT_GE(d.h[crank] - d.l[crank], 8);  // a crankshaft: three legs with free layers between
}
