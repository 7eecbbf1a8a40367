// Synthesis (Algorithm 10) on every bundled example: stable, no collision, every item held, less
// wood than the naive shelf; and the pieces it relies on (snapping, stability, JSON round trip).
#include "shelf/synthesis.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "shelf/export.h"
#include "shelf/feasibility.h"
#include "shelf/floor_props.h"
#include "shelf/shelf_json.h"
#include "shelf/snapping.h"
#include "shelf/spec.h"

using namespace fab::shelf;

namespace {

const char* kExamples[] = {"books_three_levels", "tv_speakers", "window_wall", "pillar_room",
                           "random20"};

Spec example(const std::string& name) {
    return read_spec(std::string(FABSYNTH_SOURCE_DIR) + "/examples/shelf/" + name + ".json");
}

Spec two_items_one_level() {
    return parse_spec(fab::Json::parse(R"({"items": [
        {"name": "a", "min": [0, 0, 400], "max": [300, 200, 600]},
        {"name": "b", "min": [500, 0, 400], "max": [800, 200, 600]}]})"),
                      "inline");
}

}  // namespace

class Examples : public ::testing::TestWithParam<const char*> {};

TEST_P(Examples, StableCollisionFreeSupportedAndLeanerThanNaive) {
    Spec spec = example(GetParam());
    SynthesisStats stats;
    Shelf s = synthesize(spec, {}, nullptr, &stats);
    Assessment a = assess(s);
    EXPECT_TRUE(a.stable) << "margin " << a.margin;
    EXPECT_GE(a.margin, 20.0);
    EXPECT_EQ(a.collisions, 0);
    EXPECT_EQ(a.supported, int(spec.items.size()));
    EXPECT_TRUE(a.connected);
    EXPECT_TRUE(a.feasible) << a.first_problem;
    EXPECT_TRUE(free_edges(s).empty());
    Shelf naive = naive_shelf(spec);
    EXPECT_LT(wood_length(s), 0.95 * wood_length(naive));
    EXPECT_LE(s.planks.size(), naive.planks.size());
    for (const Plank& p : s.planks) EXPECT_LE(p.length, spec.stock.length + 1e-6);
}

TEST_P(Examples, VariationsAreValidToo) {
    Spec spec = example(GetParam());
    std::mt19937_64 rng(3);
    for (int k = 0; k < 3; ++k) {
        Shelf s = synthesize_variation(spec, rng);
        Assessment a = assess(s);
        EXPECT_EQ(a.collisions, 0);
        EXPECT_EQ(a.supported, int(spec.items.size()));
        EXPECT_TRUE(a.connected);
    }
}

TEST_P(Examples, JsonRoundTripIsExact) {
    Shelf s = synthesize(example(GetParam()));
    fab::Json j = shelf_to_json(s);
    Shelf back = shelf_from_json(j, "mem");
    EXPECT_EQ(shelf_to_json(back).dump(), j.dump());
    EXPECT_TRUE(assess(back).feasible);
}

INSTANTIATE_TEST_SUITE_P(Shelf, Examples, ::testing::ValuesIn(kExamples));

TEST(Synthesis, TwoItemsAtOneLevelShareOnePlankOnTwoPillars) {
    Shelf s = synthesize(two_items_one_level());
    // Planks [-18, 318] and [482, 818] (18 mm end margins); merging them (cost 164) beats two
    // pillars; then two pillars of 382 mm under the merged plank.
    ASSERT_EQ(s.planks.size(), 3u);
    EXPECT_DOUBLE_EQ(s.planks[0].length, 836.0);
    EXPECT_DOUBLE_EQ(wood_length(s), 836.0 + 2 * 382.0);
    EXPECT_EQ(s.item_plank[0], 0);
    EXPECT_EQ(s.item_plank[1], 0);
    EXPECT_DOUBLE_EQ(wood_length(naive_shelf(two_items_one_level())), 600.0 + 4 * 382.0);
}

TEST(Synthesis, SeededVariationsRepeat) {
    Spec spec = example("random20");
    std::mt19937_64 a(11), b(11);
    EXPECT_EQ(shelf_to_json(synthesize_variation(spec, a)).dump(),
              shelf_to_json(synthesize_variation(spec, b)).dump());
}

TEST(Snapping, PillarCostIsItsHeightAndEmitsFloorConstraint) {
    Shelf s = initial_shelf(two_items_one_level());
    SnapOp op = snap_to_ground(s, {0, -1});
    ASSERT_TRUE(op.valid());
    EXPECT_DOUBLE_EQ(op.cost, 382.0);
    apply_snap(s, op);
    ASSERT_EQ(s.planks.size(), 3u);
    fab::shelf::Box v = plank_box(s.planks[2], s.plank);
    EXPECT_DOUBLE_EQ(v.min.z, 0.0);
    EXPECT_DOUBLE_EQ(v.max.z, 382.0);
    EXPECT_DOUBLE_EQ(v.min.x, -18.0);  // flush with the plank end, beside the item
    EXPECT_DOUBLE_EQ(v.max.x, 0.0);
    s.constraints = shelf_constraints(s);
    std::vector<double> u = state_vector(s);
    for (const LinearConstraint& c : s.constraints) {
        double r = -c.rhs;
        for (auto [i, k] : c.terms) r += k * u[i];
        EXPECT_NEAR(r, 0.0, 1e-9) << c.kind;
    }
}

TEST(Snapping, VerticalIntoAnItemIsRefusedOrMovedPastIt) {
    // The upper plank ends above the lower plank's item: a vertical there would cut into it, so
    // the upper plank grows until the vertical stands past the item (Fig. 3.7).
    Spec spec = parse_spec(fab::Json::parse(R"({"items": [
        {"name": "low", "min": [0, 0, 400], "max": [800, 200, 700]},
        {"name": "high", "min": [0, 0, 900], "max": [600, 200, 1000]}]})"),
                           "inline");
    Shelf s = initial_shelf(spec);
    SnapOp op = snap_to_plank(s, {1, +1}, 0);
    ASSERT_TRUE(op.valid());
    EXPECT_EQ(op.kind, SnapKind::Vertical);
    fab::shelf::Box v = plank_box(op.vertical, s.plank);
    EXPECT_DOUBLE_EQ(v.min.x, 800.0);  // just past the item, on the lower plank's end margin
    EXPECT_DOUBLE_EQ(op.cost, 200.0 + (891 - 391 - 18));  // upper plank 618 -> 818, vertical 482
    EXPECT_TRUE(op.flush);
}

TEST(Stability, MarginOfASymmetricTableIsHalfTheDepth) {
    Shelf s = synthesize(two_items_one_level());
    StabilityReport r = check_stability(s);
    ASSERT_EQ(r.components.size(), 1u);
    EXPECT_TRUE(r.stable);
    EXPECT_NEAR(r.margin, 125.0, 1e-9);  // symmetric along x; 250 mm deep pillars
}

TEST(Stability, OnePillarDoesNotStand) {
    Shelf s = initial_shelf(two_items_one_level());
    apply_snap(s, snap_to_ground(s, {0, -1}));
    StabilityReport r = check_stability(s);
    EXPECT_FALSE(r.stable);
    EXPECT_LT(r.margin, 0.0);
}

// prop_weak_groups: under a plank on one pillar, a prop to the floor in a clear column makes it
// stand; with an avoid zone filling the space under it but beside the pillar, props can only go
// in the 30 mm next to the pillar, which does not make it stand, and none cuts into the zone.
TEST(Stability, PropsUnderAGroupOnOneColumn) {
    Shelf s = initial_shelf(two_items_one_level());
    apply_snap(s, snap_to_ground(s, {0, -1}));
    const size_t before = s.planks.size();
    long spent = 0;
    EXPECT_GE(prop_weak_groups(s, {}, 1'000'000, &spent), 1);
    EXPECT_TRUE(check_stability(s).stable);
    EXPECT_GT(spent, 0);
    for (size_t i = before; i < s.planks.size(); ++i) {
        EXPECT_FALSE(s.planks[i].horizontal());
        EXPECT_NEAR(plank_box(s.planks[i], s.plank).min.z, 0, 1e-9);
    }
    EXPECT_EQ(assess(s).collisions, 0);

    Spec blocked = two_items_one_level();
    blocked.avoid.push_back({"block", {{30, 0, 0}, {900, 200, 380}}});
    Shelf b = initial_shelf(blocked);
    apply_snap(b, snap_to_ground(b, {0, -1}));
    prop_weak_groups(b, {}, 1'000'000, &spent);
    EXPECT_FALSE(check_stability(b).stable);
    EXPECT_EQ(assess(b).collisions, 0);
    // No budget, no props.
    Shelf c = initial_shelf(two_items_one_level());
    apply_snap(c, snap_to_ground(c, {0, -1}));
    EXPECT_EQ(prop_weak_groups(c, {}, 0, &spent), 0);
}

TEST(Export, ObjHasEightVerticesAndTwelveFacesPerPlank) {
    Shelf s = synthesize(two_items_one_level());
    std::string obj = shelf_obj(s);
    size_t v = 0, f = 0;
    for (size_t i = 0; i + 1 < obj.size(); ++i)
        if (obj[i] == '\n') {
            if (obj[i + 1] == 'v') ++v;
            if (obj[i + 1] == 'f') ++f;
        }
    EXPECT_EQ(v, 8 * s.planks.size());
    EXPECT_EQ(f, 12 * s.planks.size());
}

TEST(Synthesis, RobustFallbackHoldsALayoutTheGreedyCannot) {
    Spec spec = read_spec(std::string(FABSYNTH_SOURCE_DIR) + "/tests/shelf/data/greedy_stuck.json");
    bool greedy_stands = false;
    try {
        greedy_stands = check_stability(synthesize(spec)).stable;
    } catch (const fab::InputError&) {
    }
    EXPECT_FALSE(greedy_stands);
    bool fallback = false;
    Shelf s = synthesize_robust(spec, {}, 30, &fallback);
    EXPECT_TRUE(fallback);
    Assessment a = assess(s);
    EXPECT_TRUE(a.feasible) << a.first_problem;
    EXPECT_EQ(a.supported, int(spec.items.size()));
    EXPECT_LT(wood_length(s), wood_length(naive_shelf(spec)));
}

// Metamorphic: moving the whole room (items, zones, walls) moves the shelf, nothing else.
TEST_P(Examples, TranslatedRoomGivesTheSameShelf) {
    Spec spec = example(GetParam());
    Spec moved = spec;
    const fab::Vec3 d{1024, 512, 0};  // exact in binary: no rounding differences
    for (Item& it : moved.items) it.box = {it.box.min + d, it.box.max + d};
    for (Zone& z : moved.avoid) z.box = {z.box.min + d, z.box.max + d};
    moved.room = {spec.room.min + d, spec.room.max + d};
    Shelf a = synthesize(spec), b = synthesize(moved);
    ASSERT_EQ(a.planks.size(), b.planks.size());
    EXPECT_NEAR(wood_length(a), wood_length(b), 1e-6);
    for (size_t i = 0; i < a.planks.size(); ++i) {
        EXPECT_NEAR(a.planks[i].center.x + d.x, b.planks[i].center.x, 1e-6);
        EXPECT_NEAR(a.planks[i].center.y + d.y, b.planks[i].center.y, 1e-6);
        EXPECT_NEAR(a.planks[i].center.z, b.planks[i].center.z, 1e-6);
    }
}
