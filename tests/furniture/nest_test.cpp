// `nest` on the shared strip-packing instances (ESICUP set via jagua-rs/sparrow; Hopper's
// rectangle instances via OR-Datasets): exact validation, rotation semantics, metamorphic check.
#include "furniture/nest.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furniture/compaction.h"
#include "furniture/docking.h"
#include "furniture/exact_slide.h"
#include "furniture/occupancy.h"
#include "furniture/random.h"

using namespace fab;
using namespace fab::furniture;

namespace {
std::string instance(const std::string& name) {
    return std::string(FABSYNTH_SHARED_DATA) + "/nesting/" + name + ".json";
}

NestParams quick(long dockings) {
    NestParams p;
    p.max_dockings = dockings;
    p.chains = 2;
    p.seed = 5;
    return p;
}
}  // namespace

TEST(Nest, RotationIsCounterClockwiseAboutTheOriginThenTranslation) {
    NestInstance inst;
    inst.strip_height = 10;
    inst.items.push_back({7, 1, {0, 90}, rectangle({0, 0}, {4, 2})});
    Path p = placed_shape(inst, {7, 90, {3, 1}});
    Bounds2 b = bounds(p);
    EXPECT_DOUBLE_EQ(b.min.x, 1);  // x in [-2, 0] after the turn, then + 3
    EXPECT_DOUBLE_EQ(b.max.x, 3);
    EXPECT_DOUBLE_EQ(b.min.y, 1);
    EXPECT_DOUBLE_EQ(b.max.y, 5);
}

TEST(Nest, HopperRectanglesValidateExactly) {
    NestInstance inst = read_nest_instance(instance("hopper_n1a"));
    NestResult r = nest(inst, quick(150));
    NestCheck c = validate_nest(inst, r);
    EXPECT_EQ(c.overlapping_pairs, 0);
    EXPECT_EQ(c.outside, 0);
    EXPECT_EQ(c.bad_orientation, 0);
    EXPECT_EQ(c.wrong_count, 0);
    EXPECT_EQ(r.placements.size(), 17u);
    EXPECT_GT(r.density, 0.8);
    EXPECT_LE(r.density, 1.0);
    // Same seed and budget: the same packing.
    NestResult again = nest(inst, quick(150));
    EXPECT_EQ(nest_to_json(again).dump(), nest_to_json(r).dump());
}

TEST(Nest, ValidatorCatchesOverlapsAndBadOrientations) {
    NestInstance inst = read_nest_instance(instance("shirts"));
    NestResult r = nest(inst, quick(4));
    ASSERT_TRUE(validate_nest(inst, r).ok());
    NestResult bad = r;
    bad.placements[1].translation = bad.placements[0].translation;
    bad.placements[1].item = bad.placements[0].item;
    bad.placements[1].rotation = bad.placements[0].rotation;
    EXPECT_GT(validate_nest(inst, bad).overlapping_pairs, 0);
    bad = r;
    bad.placements[0].rotation = 90;  // shirts allow 0/180 only
    EXPECT_GT(validate_nest(inst, bad).bad_orientation, 0);
}

TEST(Nest, RotatedInstancePacksAlike) {
    // Metamorphic: every item turned by 180 degrees (allowed orientations 0/180 unchanged as a
    // set) packs to a valid layout of nearly the same length.
    NestInstance inst = read_nest_instance(instance("albano"));
    NestInstance turned = inst;
    for (NestItem& it : turned.items)
        for (Vec2& v : it.shape) v = {-v.x + 5000, -v.y + 3000};
    NestResult a = nest(inst, quick(60)), b = nest(turned, quick(60));
    EXPECT_TRUE(validate_nest(turned, b).ok());
    EXPECT_NEAR(b.length / a.length, 1.0, 0.04);
    EXPECT_NEAR(b.density, a.density, 0.04);
}

TEST(Nest, JsonRoundTripsAndRejectsGarbage) {
    NestInstance inst = read_nest_instance(instance("hopper_n1a"));
    NestResult r = nest(inst, quick(3));
    NestResult back = nest_from_json(nest_to_json(r), inst, "r.json");
    EXPECT_TRUE(validate_nest(inst, back).ok());
    EXPECT_THROW(parse_nest_instance(Json::parse(R"({"strip_height": -1, "items": []})"), "x.json"),
                 std::exception);
    EXPECT_THROW(
        parse_nest_instance(
            Json::parse(
                R"({"strip_height": 5, "items": [{"id": 0, "shape": {"data": [[0,0],[1,1]]}}]})"),
            "x.json"),
        std::exception);
}

TEST(Compaction, FillsAHoleBehindThePartsAndKeepsThemApart) {
    // A U-shaped part opening upward is hidden behind a tall bar; a small square docked last at
    // the far right fits in the U. Compaction must move it there and shorten the strip.
    Paths u{{{0, 0}, {10, 0}, {10, 10}, {7, 10}, {7, 3}, {3, 3}, {3, 10}, {0, 10}}};
    std::vector<PartRasters> parts{rasterize_orientations(u, 1.0, {0}),
                                   rasterize_orientations({rectangle({0, 0}, {3, 10})}, 1.0, {0}),
                                   rasterize_orientations({rectangle({0, 0}, {4, 4})}, 1.0, {0})};
    Layout l;
    l.ok = true;
    l.parts = {{0, 0, 0, 0}, {0, 0, 10, 0}, {0, 0, 13, 0}};
    l.used = {{17, 10}};
    Board board{40, 10};
    EXPECT_GT(compact_strip(l, parts, board), 0);
    EXPECT_EQ(l.used[0].w, 13);
    EXPECT_EQ(l.parts[2].x, 3);  // inside the U: x in [3, 7), y from 3
    EXPECT_EQ(l.parts[2].y, 3);
    Occupancy occ(40, 10);
    for (int i = 0; i < 3; ++i) {
        const RasterPart& r = parts[i].orientations[l.parts[i].orientation];
        EXPECT_FALSE(occ.collides(r, l.parts[i].x, l.parts[i].y)) << i;
        occ.add(r, l.parts[i].x, l.parts[i].y);
    }
}

TEST(Nest, IntegerInstancesSnapThePixelToAUnitFraction) {
    NestInstance inst = read_nest_instance(instance("jakobs1"));
    NestResult r = nest(inst, quick(50));
    const double k = 1.0 / r.pixel;
    EXPECT_NEAR(k, std::round(k), 1e-9);  // 40.004 high: 1/6 unit per pixel, not 40.004 / 240
    EXPECT_TRUE(validate_nest(inst, r).ok());
}

TEST(Nest, IncrementalDockingGivesTheLayoutsOfFullDocking) {
    // Random moves on the shirts pieces, without settling, settling every drop or the chosen
    // one: re-docking from the first
    // changed position must give exactly the layout docking the whole order gives.
    NestInstance inst = read_nest_instance(instance("shirts"));
    std::vector<PartRasters> parts;
    for (const NestItem& it : inst.items)
        for (int d = 0; d < 3; ++d)
            parts.push_back(rasterize_orientations({it.shape}, 0.25, it.orientations));
    const std::vector<Board> boards{{400, 160}};
    for (int settle : {0, 1, 2}) {
        DockingParams dp;
        dp.fixed_height = true, dp.prefer_left = true, dp.stride = 1;
        dp.settle = settle == 1, dp.settle_chosen = settle == 2 ? 2 : 0;
        IncrementalDocking inc(parts, boards[0], dp);
        std::vector<int> ref(parts.size());
        for (size_t i = 0; i < ref.size(); ++i) ref[i] = int(i);
        inc.dock(ref, 0);
        inc.accept();
        Rng rng(7);
        for (int it = 0; it < 40; ++it) {
            std::vector<int> order = ref;
            int a = rng.below(int(order.size())), b = rng.below(int(order.size()));
            std::swap(order[a], order[b]);
            Layout got = inc.dock(order, std::min(a, b)), want = dock(parts, order, boards, dp);
            ASSERT_EQ(got.ok, want.ok);
            EXPECT_EQ(got.used[0].w, want.used[0].w);
            EXPECT_EQ(got.profile_area, want.profile_area);
            EXPECT_EQ(got.part_pixels, want.part_pixels);
            for (size_t k = 0; k < parts.size(); ++k) {
                EXPECT_EQ(got.parts[k].x, want.parts[k].x) << settle << " " << it << " " << k;
                EXPECT_EQ(got.parts[k].y, want.parts[k].y);
                EXPECT_EQ(got.parts[k].orientation, want.parts[k].orientation);
            }
            if (it % 3 == 0) inc.accept(), ref = order;  // sometimes the move becomes the reference
        }
    }
}

TEST(Nest, ExactSlideClosesTheGapAlongASlantedEdge) {
    // Two trapezoids meeting along a slanted edge, 0.5 apart (as a conservative raster leaves
    // them): the right one slides left until the polygons touch, and the strip gets 0.5 shorter.
    NestInstance inst;
    inst.strip_height = 10;
    inst.items.push_back({1, 1, {0}, {{0, 0}, {4, 0}, {6, 10}, {0, 10}}});
    inst.items.push_back({2, 1, {0}, {{4, 0}, {10, 0}, {10, 10}, {6, 10}}});
    NestResult r;
    r.pixel = 1;
    r.placements = {{1, 0, {0, 0}}, {2, 0, {0.5, 0}}};
    r.length = 10.5;
    ASSERT_TRUE(validate_nest(inst, r).ok());
    EXPECT_NEAR(slide_exact(inst, r), 0.5, 1e-5);
    EXPECT_NEAR(r.length, 10, 1e-5);
    EXPECT_NEAR(r.density, 1.0, 1e-5);
    EXPECT_DOUBLE_EQ(r.placements[0].translation.x, 0);
    NestCheck c = validate_nest(inst, r, 1e-12);
    EXPECT_TRUE(c.ok());
    EXPECT_LT(c.max_overlap_area, 1e-9);
}
