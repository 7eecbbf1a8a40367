// Navigation (thesis 1.4.4) and ooze metrics (Case 1 / Case 2) on constructed layers and G-code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "slicer/cleancolor/feature_transform.h"
#include "slicer/cleancolor/inclusion_tree.h"
#include "slicer/cleancolor/ooze_analysis.h"
#include "slicer/cleancolor/printed_penalty.h"
#include "slicer/cleancolor/raster_util.h"
#include "slicer/cleancolor/travel_planner.h"

using namespace fab;
using namespace fab::cleancolor;

namespace {

Stroke ring(Vec2 a, Vec2 b, int extruder, Role role = Role::ExternalPerimeter) {
    Stroke s;
    s.points = rectangle(a, b);
    s.closed = true;
    s.extruder = extruder;
    s.role = role;
    return s;
}

// An open path from a to b.
Stroke line(Vec2 a, Vec2 b, int extruder, Role role) {
    Stroke s;
    s.points = {a, b};
    s.closed = false;
    s.extruder = extruder;
    s.role = role;
    return s;
}

// Solid fill of a rectangle by open lines 0.45 mm apart, in colour `extruder`.
std::vector<Stroke> fill(Vec2 a, Vec2 b, int extruder) {
    std::vector<Stroke> out;
    for (double y = a.y + 0.45; y < b.y - 0.3; y += 0.45)
        out.push_back(line({a.x + 0.45, y}, {b.x - 0.45, y}, extruder, Role::SolidInfill));
    return out;
}

// Colour 1 square in the middle printed first, then two colour 0 squares left and right of it:
// going from the left square to the right one in a straight line crosses the middle square.
NavigationInput three_squares() {
    NavigationInput in;
    in.offsets = {{0, 0}, {0, 18}};
    in.regions = {{rectangle({0, 0}, {10, 10}), rectangle({30, 0}, {40, 10})},
                  {rectangle({15, 0}, {25, 10})}};
    for (const Stroke& s : fill({15, 0}, {25, 10}, 1)) in.strokes.push_back(s);
    in.strokes.push_back(ring({15, 0}, {25, 10}, 1));
    in.strokes.push_back(ring({0, 0}, {10, 10}, 0));
    in.strokes.push_back(ring({30, 0}, {40, 10}, 0));
    return in;
}

OozeReport measure(const std::vector<Move>& moves, const std::vector<Vec2>& offsets) {
    LayerPlan plan;
    plan.z = 0.2, plan.height = 0.2;
    plan.moves = moves;
    OozeParams p;
    p.offsets = offsets;
    p.resolution = 0.05;
    return analyze_ooze(program_from_plans({plan}, offsets), p);
}

}  // namespace

TEST(CleanColorPlanner, TravelGoesAroundADifferentColour) {
    NavigationInput in = three_squares();
    PlannerParams params;
    params.refill = false;
    PlannerStats stats;
    std::vector<Move> moves = plan_travel(in, {20, -5}, params, nullptr, &stats);
    EXPECT_EQ(stats.fallbacks, 0);
    EXPECT_GT(stats.nodes, 1000);
    // Every stroke printed once, in order.
    int prints = 0;
    for (const Move& m : moves) prints += !m.travel;
    EXPECT_EQ(prints, int(in.strokes.size()));
    OozeReport r = measure(moves, in.offsets);
    EXPECT_EQ(r.ooze_travel_mm, 0.0);

    // The same order with straight travels crosses the middle square: the metric sees it.
    std::vector<Move> straight;
    for (const Move& m : moves)
        if (!m.travel) {
            if (!straight.empty()) {
                Move t;
                t.travel = true;
                Vec2 from = straight.back().closed ? straight.back().points.front()
                                                   : straight.back().points.back();
                t.points = {from - in.offsets[straight.back().extruder],
                            m.points.front() - in.offsets[m.extruder]};
                straight.push_back(t);
            }
            straight.push_back(m);
        }
    OozeReport s = measure(straight, in.offsets);
    EXPECT_GT(s.ooze_travel_mm, 9.0);  // the whole 10 mm of the middle square, minus its border
}

// An infill line in the middle of a 20 mm square loop, printed before the loop: no pathway
// reaches it (pathways ring the loops and the line's ends, medial ones never join open ends),
// so without the straight links from its ends to the loop the planner falls back to straight
// jumps, and with them the whole layer is routed through the graph.
TEST(CleanColorPlanner, InfillEndsFarFromEveryPathwayLinkStraightToTheLoop) {
    NavigationInput in;
    in.offsets = {{0, 0}};
    in.regions = {{rectangle({0, 0}, {20, 20})}};
    in.strokes = {line({8, 10}, {12, 10}, 0, Role::Infill), ring({0, 0}, {20, 20}, 0)};
    PlannerParams params;
    params.refill = false;
    params.nav.loop_link_radius = 0;
    PlannerStats unlinked;
    plan_travel(in, {-5, 10}, params, nullptr, &unlinked);
    EXPECT_EQ(unlinked.fallbacks, 2);
    params.nav.loop_link_radius = 30;
    PlannerStats linked;
    const std::vector<Move> moves = plan_travel(in, {-5, 10}, params, nullptr, &linked);
    EXPECT_EQ(linked.fallbacks, 0);
    // The loop is entered on the side nearest to the line's last end (12, 10): x = 20.
    const Move& loop = moves.back();
    ASSERT_TRUE(loop.closed);
    EXPECT_NEAR(loop.points.front().x, 20, 0.1);
}

// Six colour-0 squares in a row, 12 mm apart, sizes decreasing in the order 0, 36, 12, 48, 24,
// 60 mm (x of their left side), each with a smaller square inside; nozzle 1 sits 18 mm to the
// right. The tree order (1.4.3, children by decreasing length) zigzags along the row, so the
// idle nozzle keeps crossing squares already printed; the free order goes from neighbour to
// neighbour and keeps every inner square before its outer one.
TEST(CleanColorPlanner, FreeOrderTravelsLessOverPrintedPlasticThanTheTreeOrder) {
    const double xs[] = {0, 36, 12, 48, 24, 60};
    std::vector<Stroke> strokes;
    Paths region;
    for (int k = 0; k < 6; ++k) {
        const double s = 8 - 0.2 * k, x = xs[k];
        strokes.push_back(ring({x, 0}, {x + s, s}, 0, Role::ExternalPerimeter));
        strokes.push_back(ring({x + 2, 2}, {x + s - 2, s - 2}, 0, Role::Perimeter));
        region.push_back(rectangle({x, 0}, {x + s, s}));
    }
    const InclusionTree tree = inclusion_tree(strokes);
    ASSERT_EQ(tree.order.size(), 12u);
    NavigationInput in;
    in.offsets = {{0, 0}, {18, 0}};
    in.regions = {region, {}};
    for (int k : tree.order) in.strokes.push_back(strokes[k]);
    FreeOrder fo;
    fo.parent.assign(in.strokes.size(), -1);
    for (size_t q = 0; q < in.strokes.size(); ++q)
        if (in.strokes[q].role == Role::Perimeter)  // the inner square precedes its outer one
            for (size_t r = 0; r < in.strokes.size(); ++r)
                if (in.strokes[r].role == Role::ExternalPerimeter &&
                    point_in_polygon(in.strokes[q].points[0], in.strokes[r].points))
                    fo.parent[q] = int(r);
    const Vec2 start{-10, 4}, finish{-10, 4};
    PlannerParams params;
    const std::vector<Move> tree_moves =
        plan_travel(in, start, params, nullptr, nullptr, &finish, 0, nullptr);
    const std::vector<Move> free_moves =
        plan_travel(in, start, params, nullptr, nullptr, &finish, 0, nullptr, &fo);
    std::vector<int> printed;
    for (const Move& m : free_moves)
        if (!m.travel) printed.push_back(m.source);
    ASSERT_EQ(printed.size(), 12u);
    for (size_t q = 0; q < printed.size(); ++q) {
        const int parent = fo.parent[printed[q]];
        if (parent < 0) continue;
        const auto at = std::find(printed.begin(), printed.end(), parent) - printed.begin();
        EXPECT_GT(size_t(at), q) << "stroke " << printed[q] << " after its parent";
    }
    // Left to right: x of the squares in print order increases.
    for (size_t q = 2; q < printed.size(); q += 2)
        EXPECT_GT(in.strokes[printed[q]].points[0].x, in.strokes[printed[q - 2]].points[0].x);
    const OozeReport tree_ooze = measure(tree_moves, in.offsets);
    const OozeReport free_ooze = measure(free_moves, in.offsets);
    double tree_travel = 0, free_travel = 0;
    for (const Move& m : tree_moves)
        if (m.travel)
            for (size_t k = 1; k < m.points.size(); ++k)
                tree_travel += distance(m.points[k - 1], m.points[k]);
    for (const Move& m : free_moves)
        if (m.travel)
            for (size_t k = 1; k < m.points.size(); ++k)
                free_travel += distance(m.points[k - 1], m.points[k]);
    EXPECT_GT(tree_ooze.ooze_travel_mm, 2.0);
    EXPECT_LE(free_ooze.ooze_travel_mm, 0.35 * tree_ooze.ooze_travel_mm);
    EXPECT_LT(free_travel, 0.8 * tree_travel);
    // (measured: tree 2.45 mm of ooze over 280 mm of travel, free 0.25 mm over 179 mm; priced on
    // the regions, printed_only = false: tree 17.3 mm over 285 mm, free 4.2 mm over 204 mm)
}

namespace {

// A colour 0 square inside a colour 1 frame (x, y in -14..14 around the hole -5..5), a second
// colour 0 square to the right of the frame; T1 sits 30 mm up, clear of it all. Of the frame, only
// a solid block in its right side (x 7..12, |y| <= 3) is printed before T0 goes from the inner
// square to the outer one; the frame's perimeters come last. Every way out crosses 9 mm of the
// frame. Priced on the region (thesis) the crossings only differ by their length and the straight
// one, over the printed block, wins; priced on the plastic printed so far, the travel goes round
// the block and lands on nothing: the frame printed later buries its strings.
NavigationInput block_in_frame() {
    NavigationInput in;
    in.offsets = {{0, 0}, {0, 30}};
    Path hole = rectangle({-5, -5}, {5, 5});
    std::reverse(hole.begin(), hole.end());
    in.regions = {{rectangle({-4, -4}, {4, 4}), rectangle({24, -2}, {28, 2})},
                  {rectangle({-14, -14}, {14, 14}), hole}};
    in.strokes = fill({7, -3}, {12, 3}, 1);
    in.strokes.push_back(ring({7, -3}, {12, 3}, 1));
    in.strokes.push_back(ring({-3.8, -3.8}, {3.8, 3.8}, 0));
    in.strokes.push_back(ring({24.2, -1.8}, {27.8, 1.8}, 0));
    in.strokes.push_back(ring({-13.8, -13.8}, {13.8, 13.8}, 1));
    in.strokes.push_back(ring({-5.2, -5.2}, {5.2, 5.2}, 1));
    return in;
}

double travel_to(const std::vector<Move>& moves, size_t stroke) {  // one travel per stroke
    double mm = 0;
    const Path& t = moves.at(2 * stroke).points;
    for (size_t k = 1; k < t.size(); ++k) mm += distance(t[k - 1], t[k]);
    return mm;
}

}  // namespace

// On the thesis's 0.05 mm grid and on the default one (0.2 mm: the pathways bend at coarser
// cells, the travel is longer).
TEST(CleanColorPlanner, OnlyPlasticPrintedSoFarCountsAsOoze) {
    const NavigationInput in = block_in_frame();
    for (auto [resolution, longest] : {std::pair{0.05, 23.0}, std::pair{0.2, 28.0}}) {
        PlannerParams params;
        params.refill = false;
        params.nav.resolution = resolution;
        PlannerStats stats;
        const std::vector<Move> moves = plan_travel(in, {-20, 0}, params, nullptr, &stats);
        EXPECT_EQ(stats.fallbacks, 0);
        ASSERT_EQ(moves.size(), 2 * in.strokes.size());
        EXPECT_EQ(measure(moves, in.offsets).ooze_travel_mm, 0.0);
        // Round the block: 20.2 mm between the squares' corners in a line, measured 21.4 at
        // 0.05 mm and 26.8 at 0.2 mm.
        const double across = travel_to(moves, in.strokes.size() - 3);
        EXPECT_GT(across, 20.2);
        EXPECT_LT(across, longest) << resolution;
    }
}

// The region pricing (the thesis's) on its grid: every crossing of the frame costs the same per
// mm, and the straight one over the block is the shortest.
TEST(CleanColorPlanner, PricedOnTheWholeRegionTheTravelCrossesThePrintedBlock) {
    const NavigationInput in = block_in_frame();
    PlannerParams params;
    params.refill = false;
    params.nav.printed_only = false;
    params.nav.resolution = 0.05;
    const std::vector<Move> moves = plan_travel(in, {-20, 0}, params);
    EXPECT_GT(measure(moves, in.offsets).ooze_travel_mm, 4.0);  // measured 6.1 (the block: 5)
}

// A printed bead adds M_i × cell to the edges priced on its cells, once per cell and nozzle
// (printing it again adds nothing), the part of M_i left after future_weight; clear() forgets it.
TEST(CleanColorPlanner, PrintedPenaltyPricesEachBeadCellOncePerNozzle) {
    const NavigationInput in = block_in_frame();
    for (double future : {0.0, 0.25}) {
        NavigationParams np;
        np.future_weight = future;
        const NavigationGraph g = navigation_graph(in, np);
        PrintedPenalty pen(g, in, np);
        auto total = [&](int* neighbour_edges) {
            double sum = 0;
            for (int n = 0; n < g.size(); ++n)
                for (int e = g.first[n]; e < g.first[n + 1]; ++e) {
                    const float x = pen.extra(n, e);
                    sum += x;
                    const int a = g.cell[n], b = g.cell[g.target[e]], w = g.frame.width;
                    if (x > 0 && std::abs(a % w - b % w) <= 1 && std::abs(a / w - b / w) <= 1) {
                        EXPECT_FLOAT_EQ(x, float(20 * (1 - future) * np.resolution));
                        if (neighbour_edges) ++*neighbour_edges;
                    }
                }
            return sum;
        };
        EXPECT_FALSE(pen.active());
        pen.add(in.strokes[0]);  // the block's first line (colour 1): nozzle 0 over it
        ASSERT_TRUE(pen.active());
        int neighbours = 0;
        const double once = total(&neighbours);
        EXPECT_GT(neighbours, 10);  // measured 14 (86 on a 0.05 mm grid)
        pen.add(in.strokes[0]);
        EXPECT_EQ(total(nullptr), once);
        pen.clear();
        EXPECT_FALSE(pen.active());
        EXPECT_EQ(total(nullptr), 0.0);
    }
}

// A round loop has no corner: with seam_relative every entry costs the same nothing (not the
// full seam weight, which an infill end touching the loop used to dodge); an L keeps its
// concave corner as the only free entry.
TEST(CleanColorPlanner, SeamCostIsRelativeToTheLoopsBest) {
    NavigationInput in;
    in.offsets = {{0, 0}};
    Stroke round;
    round.points = circle({0, 0}, 10, 128);
    round.role = Role::ExternalPerimeter;
    Stroke l;
    l.points = {{30, 0}, {50, 0}, {50, 10}, {40, 10}, {40, 20}, {30, 20}};
    l.role = Role::ExternalPerimeter;
    in.regions = {{round.points, l.points}};
    in.strokes = {round, l};
    for (bool relative : {false, true}) {
        NavigationParams np;
        np.seam_relative = relative;
        const NavigationGraph g = navigation_graph(in, np);
        float lo[2] = {2, 2}, hi[2] = {-1, -1};
        for (int s = 0; s < 2; ++s)
            for (int n : g.stroke_nodes[s]) {
                lo[s] = std::min(lo[s], g.visibility[n]);
                hi[s] = std::max(hi[s], g.visibility[n]);
            }
        EXPECT_EQ(lo[0], relative ? 0.0f : 1.0f);  // the circle: 1 everywhere, less its least
        EXPECT_EQ(hi[0], relative ? 0.0f : 1.0f);
        EXPECT_EQ(lo[1], 0.0f);  // the L's concave corner
        EXPECT_EQ(hi[1], 1.0f);  // its straight sides
    }
}

TEST(CleanColorPlanner, CyclicPathsStartAtTheirConcaveCorner) {
    NavigationInput in;
    in.offsets = {{0, 0}};
    Path l = {{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};
    in.regions = {{l}};
    Stroke s;
    s.points = l;
    s.closed = true;
    s.role = Role::ExternalPerimeter;
    in.strokes = {s};
    PlannerParams params;
    params.refill = false;
    for (Vec2 start : {Vec2{-5, -5}, Vec2{25, -3}, Vec2{-3, 25}}) {
        std::vector<Move> moves = plan_travel(in, start, params);
        ASSERT_EQ(moves.size(), 2u);
        EXPECT_NEAR(distance(moves[1].points.front(), {10, 10}), 0, 0.1)
            << start.x << "," << start.y;
    }
    params.nav.seam = SeamMode::Nearest;  // without seam costs: the nearest point
    std::vector<Move> moves = plan_travel(in, {25, -3}, params);
    EXPECT_NEAR(distance(moves[1].points.front(), {20, 0}), 0, 0.2);
}

TEST(CleanColorPlanner, OpenPathsArePrintedFromTheNearerEnd) {
    NavigationInput in;
    in.offsets = {{0, 0}};
    in.regions = {{rectangle({0, 0}, {10, 10})}};
    in.strokes = {line({1, 5}, {9, 5}, 0, Role::Infill)};
    std::vector<Move> moves = plan_travel(in, {12, 5}, PlannerParams{});
    ASSERT_EQ(moves.size(), 2u);
    EXPECT_NEAR(moves[1].points.front().x, 9, 1e-9);
}

// Hand-written G-code: T1 sits 10 mm right of T0.
TEST(CleanColorOoze, HandWrittenGcodeWithKnownAnswer) {
    const std::string g =
        "M82\nG92 E0\nG1 Z0.2 F600\nT0\n"
        ";TYPE:External perimeter\n;WIDTH:0.4\n"
        "G1 X0 Y0 F1200\nG1 X20 Y0 E1\n"            // T0 line y = 0, x 0..20
        "G1 X20 Y-20\nG1 X-10 Y-20\nG1 X-10 Y-1\n"  // travels clear of everything
        "T1\n;TYPE:Skirt/Brim\n"
        "G1 X10 Y-1 E1.5\n"                     // T1 skirt y = -1, x 0..20: auxiliary
        "G1 X-20 Y-1\nG1 X-20 Y5\nG1 X10 Y5\n"  // travels clear of everything
        ";TYPE:Perimeter\n"
        "G1 X-10 Y5 E2\n"         // T1 line y = 5, x 20..0
        "G1 X-10 Y8\nG1 X5 Y8\n"  // travels clear of everything
        "G1 X5 Y-5\n"  // T0 at x 5 crosses y = 5 (colour 1), T1 at x 15 crosses y = 0 (colour 0)
        "T0\n;TYPE:Perimeter\n"
        "G1 X5 Y-2\nG1 X5 Y2 E2.5\n";  // T0 prints; idle T1 crosses y = 0
    GcodeProgram p = parse_gcode(g);
    EXPECT_EQ(p.layers, 1);
    EXPECT_EQ(p.tool_changes, 2);
    ASSERT_EQ(p.filament_mm.size(), 2u);
    EXPECT_NEAR(p.filament_mm[0], 1.5, 1e-12);  // 1 + (2.5 - 2)
    EXPECT_NEAR(p.filament_mm[1], 1.0, 1e-12);  // (1.5 - 1) + (2 - 1.5)
    OozeParams op;
    op.offsets = {{0, 0}, {10, 0}};
    op.resolution = 0.05;
    OozeReport r = analyze_ooze(p, op);
    EXPECT_NEAR(r.ooze_travel_mm, 0.8, 0.06);  // two crossings of 0.4 mm wide lines
    EXPECT_NEAR(r.travel_by_tool[0], 0.4, 0.03);
    EXPECT_NEAR(r.travel_by_tool[1], 0.4, 0.03);
    EXPECT_NEAR(r.ooze_print_mm, 0.4, 0.03);
    EXPECT_NEAR(r.print_by_tool[1], 0.4, 0.03);
    // Counted as a colour the skirt would have added T0 crossing y = -1 during the travel.
}

// A refill is a travel along the rampart (thesis 1.4.5): the other nozzle's path over another
// colour meanwhile is travel ooze, as during the travel it replaced.
TEST(CleanColorOoze, RefillIsTravelForTheOtherNozzle) {
    const std::string g =
        "M82\nG92 E0\nG1 Z0.2 F600\nT1\n"
        ";TYPE:Perimeter\n;WIDTH:0.4\n"
        "G1 X-10 Y5 F1200\nG1 X-20 Y5 E1\n"  // T1 line y = 5, x 0..-10
        "G1 X-20 Y2\nG1 X-5 Y2\n"            // travels clear of it
        ";TYPE:Refill\n"
        "G1 X-5 Y8 E1.2\n";  // T1 refills at x = 5; idle T0 at x = -5 crosses y = 5
    OozeParams op;
    op.offsets = {{0, 0}, {10, 0}};
    op.resolution = 0.05;
    OozeReport r = analyze_ooze(parse_gcode(g), op);
    EXPECT_NEAR(r.ooze_travel_mm, 0.4, 0.03);
    EXPECT_NEAR(r.travel_by_tool[0], 0.4, 0.03);
    EXPECT_EQ(r.ooze_print_mm, 0);
    ASSERT_EQ(r.travels.size(), 1u);
    EXPECT_EQ(r.travels[0].nozzle, 0);
}

// Each layer image stamps a bead once with the index of the segment that printed it: a nozzle
// crossing another colour's bead before it is printed on this layer is over it only through the
// layer below, after it is printed always; on 10 layers (past the blocks of 8 measured in
// parallel, whose first layer redraws the one below).
TEST(CleanColorOoze, ABeadCountsFromItsSegmentOnAndOnTheLayerAbove) {
    std::string g = "M83\nG92 E0\nG1 X-5 Y52 F1200\n;WIDTH:0.4\n";
    for (int k = 0; k < 10; ++k) {
        g += "G1 Z" + std::to_string(0.2 * (k + 1)) + " F600\nT0\n;TYPE:Perimeter\n";
        g += "G1 X0 Y20 F1200\nG1 X20 Y20 E1\n";     // T0 line y = 20 (T1's nozzle at y = 70)
        g += "G1 X25 Y20\nG1 X25 Y52\nG1 X5 Y52\n";  // travels clear of everything
        g += "G1 X5 Y58\n";                          // T0 crosses y = 55 before T1 prints it
        g += "G1 X-5 Y58\nG1 X-5 Y5\nT1\nG1 X0 Y5\n";
        g += "G1 X20 Y5 E1\n";  // T1 (50 mm up in Y) prints y = 55, x 0..20
        g += "G1 X25 Y5\nG1 X25 Y58\nG1 X15 Y58\n";
        g += "G1 X15 Y52\n";  // T0 crosses y = 55 after it is printed
        g += "G1 X-5 Y52\n";
    }
    OozeParams op;
    op.offsets = {{0, 0}, {0, 50}};
    op.resolution = 0.05;
    OozeReport r = analyze_ooze(parse_gcode(g), op);
    ASSERT_EQ(r.layers, 10);
    EXPECT_NEAR(r.travel_by_layer[0], 0.4, 0.05);  // the crossing after T1's line only
    for (int k = 1; k < 10; ++k) EXPECT_NEAR(r.travel_by_layer[k], 0.8, 0.1) << k;
    EXPECT_NEAR(r.travel_by_tool[0], 0.4 + 9 * 0.8, 0.5);
    EXPECT_EQ(r.travel_by_tool[1], 0);
    EXPECT_EQ(r.ooze_print_mm, 0);
}

// parse_gcode reads plain decimals with std::from_chars and anything else with strtod: every
// spelling reads as strtod reads it (correctly rounded both), malformed ones still throw.
TEST(CleanColorOoze, NumbersReadAsStrtodReadsThem) {
    // (An E in a number is also read as the E word after it, as before: "1e3" pushes 3 mm.)
    const std::string long_ones[] = {"123456.789012345678901", "0.30000000000000004"};
    std::vector<std::string> words = {"1.5",  "-.5",   "5.",   "0.1",    "1e3",    "1E-3",
                                      "2e+2", "+1.25", " 7.5", "1e-400", "4.0E5Z1"};
    words.insert(words.end(), std::begin(long_ones), std::end(long_ones));
    for (const std::string& w : words) {
        const GcodeProgram p = parse_gcode("G1 X0 Y1\nG1 X" + w + "\n");
        const double want = std::strtod(w.c_str(), nullptr);
        ASSERT_EQ(p.segments.size(), want != 0 ? 2u : 1u) << w;
        EXPECT_EQ(p.segments.back().to.x, want) << w;  // bit for bit
    }
    for (std::string w : {"1e400", "-1e999", "inf", "nan", "-", ".", "x"})
        EXPECT_THROW(parse_gcode("G1 X" + w + "\n"), InputError) << w;
}

TEST(CleanColorOoze, MalformedGcodeNamesTheLine) {
    EXPECT_THROW(parse_gcode("G1 X0\nG1 Xabc\n", "bad.gcode"), InputError);
    try {
        parse_gcode("G1 X0\nG1 Xabc\n", "bad.gcode");
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos);
    }
    EXPECT_NEAR(parse_duration("1h 2m 3s"), 3723, 1e-9);
    EXPECT_NEAR(parse_duration("1d 0h 0m 5s"), 86405, 1e-9);
    EXPECT_LT(parse_duration("soon"), 0);
}

// stamp_segment tests only a band of columns around the segment's line: it must set exactly the
// pixels whose centre is within width/2 of the segment, as a test of every pixel does.
TEST(CleanColorRaster, StampSegmentSetsExactlyThePixelsWithinHalfTheWidth) {
    GridFrame f;
    f.origin = {-1.0, -2.0};
    f.pixel = 0.05;
    f.width = 400;
    f.height = 300;
    const std::vector<std::pair<Vec2, Vec2>> segs = {
        {{0.1, 0.2}, {17.3, 9.7}},    {{15.0, 1.0}, {0.5, 12.0}},  {{3.0, 3.0}, {3.0, 11.0}},
        {{1.0, 6.0}, {16.0, 6.0}},    {{2.0, 2.0}, {2.0004, 9.0}}, {{8.0, 8.0}, {8.0, 8.0}},
        {{-3.0, -3.0}, {30.0, 20.0}}, {{5.0, 0.0}, {5.03, 0.02}}};
    int set_pixels = 0;
    for (auto [a, b] : segs)
        for (double width : {0.4, 0.45, 1.3}) {
            Bitmap fast(f, 0);
            stamp_segment(fast, a, b, width);
            const Vec2 ab = b - a;
            const double len2 = dot(ab, ab), r2 = width * width / 4;
            for (int j = 0; j < f.height; ++j)
                for (int i = 0; i < f.width; ++i) {
                    const Vec2 c = f.center(i, j);
                    const double t = len2 > 0 ? std::clamp(dot(c - a, ab) / len2, 0.0, 1.0) : 0;
                    const Vec2 d = c - (a + ab * t);
                    ASSERT_EQ(fast.at(i, j), dot(d, d) <= r2 ? 1 : 0) << i << "," << j;
                    set_pixels += fast.at(i, j);
                }
        }
    EXPECT_GT(set_pixels, 50000);
}

// The nearest-site transform puts every cell within a pixel of its exact nearest site (8SSEDT is
// approximate) and sites on themselves.
TEST(CleanColorRaster, NearestSitesAreWithinAPixelOfTheExactOnes) {
    const int w = 97, h = 61;
    std::vector<int> sites;
    unsigned x = 12345;
    for (int k = 0; k < 40; ++k) {
        x = x * 1103515245u + 12345u;
        sites.push_back(int((x >> 8) % unsigned(w * h)));
    }
    const std::vector<int> near = nearest_site_transform(w, h, sites);
    for (int c = 0; c < w * h; ++c) {
        const int i = c % w, j = c / w;
        double exact = 1e300;
        for (int s : sites) exact = std::min(exact, std::hypot(s % w - i, s / w - j));
        ASSERT_GE(near[c], 0);
        EXPECT_LE(std::hypot(near[c] % w - i, near[c] / w - j), exact + 1.0) << c;
        if (exact == 0) {
            EXPECT_EQ(near[c], c);
        }
    }
}
