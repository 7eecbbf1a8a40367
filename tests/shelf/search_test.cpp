// The complete search on seeded random walls (shelf/random_wall.h): every wall gives a shelf that
// passes the independent check of shelf_check.h, or a stated impossibility naming the stuck item
// and the constraint; never a crash. Plus the pieces: the generator repeats, bridges, impossibility
// reasons on walls built to be impossible.
#include "shelf/search.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "shelf/feasibility.h"
#include "shelf/random_wall.h"
#include "shelf/shelf_check.h"
#include "shelf/shelf_json.h"
#include "shelf/snapping.h"
#include "shelf/support_proof.h"
#include "shelf/synthesis.h"

using namespace fab::shelf;

namespace {

Spec inline_spec(const char* text) {
    return parse_spec(fab::Json::parse(text), "inline");
}

}  // namespace

class RandomWalls : public ::testing::TestWithParam<int> {};

// Walls decided (a shelf or a proven impossibility) per shard of 25 seeds: all of them since the
// eighth pass (bench/results-shelf.md). The search's bound is a count of work, so these are the
// same on every run.
constexpr int kDecidedPerShard[8] = {25, 25, 25, 25, 25, 25, 25, 25};  // 200 of 200

// 200 walls in 8 shards of 25 (seeds 1-200), so that ctest can run them side by side. Every
// shelf found passes the independent check; every impossibility is proven by the exact model and
// names the end's items and a constraint, and on those walls the search without the proof finds
// no shelf either (the proof is never contradicted); every undecided wall says why; and at least
// kDecidedPerShard of each shard are decided.
TEST_P(RandomWalls, ShelfOrProvenImpossibilityOrStatedUndecided) {
    int decided = 0;
    std::string undecided;
    for (int seed = GetParam() * 25 + 1; seed <= GetParam() * 25 + 25; ++seed) {
        Spec spec = random_wall(std::uint64_t(seed));
        ASSERT_EQ(spec.items.size(), 20u);
        SearchResult r = synthesize_complete(spec);
        decided += r.outcome != Outcome::Undecided;
        if (r.outcome == Outcome::Undecided) undecided += " " + std::to_string(seed);
        if (r.found()) {
            EXPECT_EQ(shelf_check::check(r.shelf), "") << "seed " << seed;
            EXPECT_TRUE(assess(r.shelf).feasible) << "seed " << seed;
        } else if (r.outcome == Outcome::Impossible) {
            EXPECT_TRUE(r.proven) << "seed " << seed;
            EXPECT_FALSE(r.constraint.empty()) << "seed " << seed;
            EXPECT_NE(r.reason.find("no shelf exists"), std::string::npos) << "seed " << seed;
            EXPECT_NE(r.reason.find("'i"), std::string::npos)
                << "seed " << seed << ": " << r.reason;
            SearchParams unproven;
            unproven.prove = false;
            unproven.explain = false;
            EXPECT_FALSE(synthesize_complete(spec, unproven).found()) << "seed " << seed;
        } else {
            EXPECT_FALSE(r.reason.empty()) << "seed " << seed;
            if (r.exhausted && r.constraint != "stability") {
                EXPECT_NE(r.reason.find("'i"), std::string::npos)
                    << "seed " << seed << ": " << r.reason;
            }
        }
    }
    EXPECT_GE(decided, kDecidedPerShard[GetParam()]) << "undecided:" << undecided;
}

// The bound is work, not time: a wall that uses the whole budget stops at the same point on
// every run and gives the same result, shelf included, byte for byte. No wall of seeds 1-200
// needs more than 400 000 of the default 900 000 any more (bench/results-shelf.md, eighth pass),
// so the budget here is 150 000: seeds 93 and 26 need 255 000 and 191 000.
TEST(Search, SameWallSameOutcomeAtTheBudget) {
    SearchParams q;
    q.work_limit = 150'000;
    for (int seed : {93, 26}) {
        Spec spec = random_wall(std::uint64_t(seed));
        SearchResult a = synthesize_complete(spec, q), b = synthesize_complete(spec, q);
        EXPECT_EQ(a.outcome, b.outcome) << "seed " << seed;
        EXPECT_EQ(a.work, b.work) << "seed " << seed;
        EXPECT_EQ(a.nodes, b.nodes) << "seed " << seed;
        EXPECT_EQ(a.reason, b.reason) << "seed " << seed;
        EXPECT_EQ(shelf_to_json(a.shelf).dump(), shelf_to_json(b.shelf).dump()) << "seed " << seed;
        EXPECT_GE(a.work, q.work_limit / 2) << "seed " << seed;
    }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomWalls, ::testing::Range(0, 8));

TEST(RandomWall, SameSeedSameBytesAndItemsApart) {
    EXPECT_EQ(random_wall_json(7).dump(), random_wall_json(7).dump());
    EXPECT_NE(random_wall_json(7).dump(), random_wall_json(8).dump());
    int windows = 0, masses = 0;
    for (int seed = 1; seed <= 20; ++seed) {
        fab::Json j = random_wall_json(std::uint64_t(seed));
        Spec s = random_wall(std::uint64_t(seed));  // validated: no overlap, none in a zone
        for (const Zone& z : s.avoid) windows += z.name == "window";
        for (const auto& it : j["items"]) masses += it.contains("mass_kg");
        for (const Item& it : s.items) {
            fab::Vec3 d = it.box.size();
            EXPECT_GE(d.x, 150);
            EXPECT_LE(d.x, 450);
            EXPECT_GE(d.z, 150);
            EXPECT_LE(d.z, 450);
            EXPECT_GT(it.mass_kg, 0);
        }
    }
    EXPECT_GT(windows, 3);
    EXPECT_EQ(masses, 20 * 10);  // every other item falls back to the density per litre
}

// The exact model on built walls: a box just above a wider one, both against the room's walls,
// cannot be held (the lower box is named: a plank laid on it has nowhere to stand either); with
// free columns beside a narrower lower box, pillars hold the upper plank.
TEST(SupportProof, ProvesAndOnlyProvesWhatCannotBeHeld) {
    const char* closed = R"({"items": [
        {"name": "low", "min": [0, 0, 300], "max": [1000, 200, 600]},
        {"name": "high", "min": [300, 0, 660], "max": [700, 200, 900]}],
        "room": {"min": [0, 0, 0], "max": [1000, 600, 2400]}})";
    Shelf start = initial_shelf(inline_spec(closed));
    SupportProof p = prove_unsupportable(start);
    ASSERT_TRUE(p.applies);
    ASSERT_TRUE(p.proven);
    EXPECT_EQ(p.items, "'high'");
    EXPECT_NE(p.reason.find("item 'low'"), std::string::npos) << p.reason;
    EXPECT_EQ(p.constraint, "items");
    SearchResult r = synthesize_complete(inline_spec(closed));
    EXPECT_EQ(r.outcome, Outcome::Impossible);
    EXPECT_TRUE(r.proven);
    const char* column = R"({"items": [
        {"name": "low", "min": [200, 0, 300], "max": [800, 200, 600]},
        {"name": "high", "min": [300, 0, 660], "max": [700, 200, 900]}],
        "room": {"min": [0, 0, 0], "max": [1000, 600, 2400]}})";
    EXPECT_FALSE(prove_unsupportable(initial_shelf(inline_spec(column))).proven);
    EXPECT_TRUE(synthesize_complete(inline_spec(column)).found());
}

// A narrow box against the room's wall over a block that fills the rest of the wall up to the box's
// plank: each end alone has a column to the floor (the 33 mm between wall and block), but the two
// verticals the plank's ends need cannot stand side by side there. With 60 mm, two fit: no claim.
std::string narrow_wall(int gap) {
    return R"({"items": [
        {"name": "top", "min": [0, 0, 1000], "max": [120, 200, 1200]},
        {"name": "block", "min": [)" +
           std::to_string(gap) + R"(, 0, 100], "max": [2000, 200, 982]}],
        "room": {"min": [0, 0, 0], "max": [2000, 600, 2400]}})";
}

TEST(SupportProof, TwoEndsNeedTwoVerticalsSideBySide) {
    Spec closed = inline_spec(narrow_wall(33).c_str());
    SupportProof p = prove_unsupportable(initial_shelf(closed));
    ASSERT_TRUE(p.proven);
    EXPECT_EQ(p.items, "'top'");
    EXPECT_NE(p.reason.find("side by side"), std::string::npos) << p.reason;
    EXPECT_NE(p.reason.find("item 'block'"), std::string::npos) << p.reason;
    SearchParams unproven;
    unproven.prove = false;
    unproven.explain = false;
    EXPECT_FALSE(synthesize_complete(closed, unproven).found());
    EXPECT_FALSE(prove_unsupportable(initial_shelf(inline_spec(narrow_wall(60).c_str()))).proven);
}

// The planks under the items are in the way of each other's growth: 'top' sits 12 mm over a window,
// so its -x end must grow past the window to reach a vertical; the plank under 'beside' (its
// bottom 10 mm above top's, the two slabs overlapping by 8 mm) stops it at 950, with the window
// under all of 950-1200. The item 'beside' itself is clear of top's slab, so only its plank closes
// the end in. With 'beside' 20 mm higher the slabs miss each other: no claim, and a shelf.
std::string planks_in_the_way(int beside_bottom) {
    return R"({"items": [
        {"name": "top", "min": [1000, 0, 1530], "max": [1400, 200, 1800]},
        {"name": "beside", "min": [300, 0, )" +
           std::to_string(beside_bottom) + R"(], "max": [950, 200, 1900]}],
        "avoid": [{"name": "window", "min": [800, 0, 200], "max": [1600, 400, 1500]}],
        "room": {"min": [0, 0, 0], "max": [2000, 600, 2400]}})";
}

TEST(SupportProof, ItemPlanksAreInEachOthersWay) {
    Spec closed = inline_spec(planks_in_the_way(1540).c_str());
    SupportProof p = prove_unsupportable(initial_shelf(closed));
    ASSERT_TRUE(p.proven);
    EXPECT_EQ(p.items, "'top'");
    EXPECT_EQ(p.side, -1);
    EXPECT_NE(p.reason.find("the plank of 'beside'"), std::string::npos) << p.reason;
    EXPECT_NE(p.reason.find("avoid zone 'window'"), std::string::npos) << p.reason;
    SearchParams unproven;
    unproven.prove = false;
    unproven.explain = false;
    EXPECT_FALSE(synthesize_complete(closed, unproven).found());
    Spec open = inline_spec(planks_in_the_way(1560).c_str());
    EXPECT_FALSE(prove_unsupportable(initial_shelf(open)).proven);
    SearchResult r = synthesize_complete(open);
    ASSERT_TRUE(r.found()) << r.reason;
    EXPECT_EQ(shelf_check::check(r.shelf), "");
}

// Soundness of the exact model on small random walls (5 boxes on 0.8 x 1.2 m): the search over
// every order of the operations, with no pruning and no proof, never finds a shelf (passing the
// independent check) where the model claims none exists. Both kinds occur among these seeds.
TEST(SupportProof, NeverContradictedByTheUnprunedSearchOnSmallWalls) {
    RandomWallParams wp;
    wp.items = 5;
    wp.wall_width = 800;
    wp.wall_height = 1200;
    int proven = 0, found = 0;
    for (int seed = 1; seed <= 40; ++seed) {
        Spec spec = random_wall(std::uint64_t(seed), wp);
        bool claimed = prove_unsupportable(initial_shelf(spec)).proven;
        SearchParams q;
        q.prove = false;
        q.all_branches = true;
        q.prune_dead_ends = false;
        q.explain = false;
        q.props = false;
        q.node_limit = 3000;
        q.work_limit = 0;  // the node limit alone, as before the work budget
        SearchResult r = synthesize_complete(spec, q);
        proven += claimed;
        found += r.found();
        if (r.found()) {
            EXPECT_EQ(shelf_check::check(r.shelf), "") << "seed " << seed;
            EXPECT_FALSE(claimed) << "seed " << seed << ": proven impossible, yet a shelf exists";
        }
    }
    EXPECT_GE(proven, 3);
    EXPECT_GE(found, 20);
}

// The shelf built from the grounding table (build_from_grounding) on generated walls: every one
// it builds holds every item, cuts into nothing and stands (the independent check); most also
// pass assess() after make_stable, and the search takes only those (one built with the +x ends
// first, seed 8, does not: the search then goes on and backtracks to a shelf). Deterministic: its
// budget is a count of tables, not time.
TEST(SupportProof, TheTableBuildsShelvesThatPassTheIndependentCheck) {
    int built = 0, feasible = 0;
    for (int seed = 3; seed <= 8; ++seed) {
        Spec spec = random_wall(std::uint64_t(seed));
        SynthesisParams flush;
        flush.end_margin = 0;
        Shelf start;
        try {
            start = initial_shelf(spec);
        } catch (const fab::InputError&) {
            start = initial_shelf(spec, flush);
        }
        Shelf s;
        if (!build_from_grounding(start, SnapParams{}, s)) continue;
        ++built;
        for (size_t i = 0; i < s.planks.size(); ++i) s.planks[i].id = int(i);
        make_stable(s);
        s.constraints = shelf_constraints(s);
        EXPECT_EQ(shelf_check::check(s), "") << "seed " << seed;
        Assessment a = assess(s);
        feasible += a.feasible;
        EXPECT_EQ(a.collisions, 0) << "seed " << seed;
    }
    EXPECT_GE(feasible, 4);
    EXPECT_GE(built, 5);
}

// A box over another with 5 mm between them: no plank fits under the upper one.
// Seed 52 (bench/results-shelf.md, eighth pass): the planks of i13 and i15 sit 38-46 mm over
// the window, so their verticals stand on a bridge just above it, whose own verticals stand
// beside the window on planks grown sideways under them. The builder finds it, and at least one
// vertical of the shelf stands on a plank past the end margin of the items on it.
TEST(SupportProof, TheBuilderGrowsAPlankToStandOn) {
    Spec spec = random_wall(52);
    SearchResult r = synthesize_complete(spec);
    ASSERT_EQ(r.outcome, Outcome::Built) << r.reason;
    EXPECT_EQ(shelf_check::check(r.shelf), "");
    const Shelf& s = r.shelf;
    int on_grown = 0;
    for (const Joint& j : s.joints) {
        if (j.kind != JointKind::Stand || j.lower < 0) continue;
        double lo = 1e300, hi = -1e300;
        for (size_t k = 0; k < s.items.size(); ++k)
            if (s.item_plank[k] == j.lower)
                lo = std::min(lo, s.items[k].box.min.x), hi = std::max(hi, s.items[k].box.max.x);
        const Box v = plank_box(s.planks[size_t(j.upper)], s.plank);
        on_grown += lo < hi && (v.min.x < lo - 18 - 1e-6 || v.max.x > hi + 18 + 1e-6);
    }
    EXPECT_GE(on_grown, 1);
}

// Seed 575 (bench/results-shelf.md, eighth pass): i17's plank sits 24 mm over a radiator, so both
// its verticals stand past the radiator's ends and it covers 653-1388 mm in every shelf; i11's
// plank, 5 mm above it, then has no way down for its +x end. Proven only with the planks grown to
// the verticals under their ends; neither the search without the proof nor the builder holds it.
// Seeds 116 and 165, where a 20 mm vertical stands on such a grown plank, are not claimed
// impossible.
TEST(SupportProof, APlankThatMustGrowClosesAnotherEndIn) {
    Spec spec = random_wall(575);
    SearchResult r = synthesize_complete(spec);
    ASSERT_EQ(r.outcome, Outcome::Impossible) << r.reason;
    EXPECT_TRUE(r.proven);
    EXPECT_NE(r.reason.find("'i11' cannot be held"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("the plank of 'i17' covers at least"), std::string::npos) << r.reason;
    SearchParams unproven;
    unproven.prove = false;
    unproven.explain = false;
    EXPECT_FALSE(synthesize_complete(spec, unproven).found());
    for (double margin : {18.0, 0.0}) {
        SynthesisParams sp;
        sp.end_margin = margin;
        Shelf built;
        EXPECT_FALSE(build_from_grounding(initial_shelf(spec, sp), sp.snap, built)) << margin;
    }
    for (int seed : {116, 165}) EXPECT_TRUE(synthesize_complete(random_wall(seed)).found()) << seed;
}

// A vertical of min_vertical to min_vertical + 18 mm onto another item's plank: the plank of "up"
// sits 25 mm over the plank of "low" and over a zone up to 5 mm under it; its +x end can only
// stand on low's plank grown left over the second zone (every other way down runs into a zone).
// The top-down chain used to start its sweep a box height below min_vertical and missed it.
TEST(SupportProof, AShortVerticalOntoAnotherItemsPlankCounts) {
    Spec spec = inline_spec(R"({"items": [
        {"name": "up", "min": [600, 0, 1043], "max": [900, 200, 1300]},
        {"name": "low", "min": [1000, 0, 1000], "max": [1300, 200, 1300]}],
        "avoid": [{"name": "left", "min": [500, 0, 0], "max": [950, 300, 1020]},
                  {"name": "under", "min": [950, 0, 0], "max": [1100, 300, 980]}],
        "room": {"min": [0, 0, 0], "max": [2000, 600, 2400]}})");
    EXPECT_FALSE(prove_unsupportable(initial_shelf(spec)).proven);
    SearchResult r = synthesize_complete(spec);
    ASSERT_TRUE(r.found()) << r.reason;
    EXPECT_EQ(shelf_check::check(r.shelf), "");
}

TEST(Search, NoRoomForAPlankIsStated) {
    SearchResult r = synthesize_complete(inline_spec(R"({"items": [
        {"name": "low", "min": [0, 0, 300], "max": [400, 200, 600]},
        {"name": "high", "min": [0, 0, 605], "max": [400, 200, 900]}]})"));
    EXPECT_EQ(r.outcome, Outcome::Impossible);
    EXPECT_EQ(r.constraint, "items");
    EXPECT_NE(r.reason.find("'high'"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("'low'"), std::string::npos) << r.reason;
}

// A box on a wall whose floor is a zone to keep clear across the whole room, too close to the
// box for a bridge: every pillar runs into the zone; without the zone a shelf exists.
TEST(Search, AvoidZoneNamedAsTheCause) {
    SearchResult r = synthesize_complete(inline_spec(R"({"items": [
        {"name": "box", "min": [800, 0, 500], "max": [1100, 200, 700]}],
        "avoid": [{"name": "floor heating", "min": [0, 0, 0], "max": [2000, 600, 470]}],
        "room": {"min": [0, 0, 0], "max": [2000, 600, 2400]}})"));
    EXPECT_EQ(r.outcome, Outcome::Impossible);
    EXPECT_EQ(r.constraint, "avoid zones");
    EXPECT_NE(r.reason.find("'box'"), std::string::npos) << r.reason;
}

// The upper box's plank cannot reach the floor nor stand on the lower box's plank beside the
// lower box (both 700 mm away, past the 600 mm a plank may grow): a bridge over the lower box
// holds it.
TEST(Search, BridgeOverABoxWhenNothingElseHolds) {
    Spec spec = inline_spec(R"({"items": [
        {"name": "low", "min": [0, 0, 100], "max": [2000, 200, 400]},
        {"name": "high", "min": [700, 0, 700], "max": [1300, 200, 900]}]})");
    EXPECT_THROW(synthesize(spec), fab::InputError);
    SearchResult r = synthesize_complete(spec);
    ASSERT_EQ(r.outcome, Outcome::Backtracked) << r.reason;
    EXPECT_EQ(shelf_check::check(r.shelf), "");
    int empty_horizontals = 0;
    for (size_t i = 0; i < r.shelf.planks.size(); ++i) {
        bool holds = false;
        for (int q : r.shelf.item_plank) holds = holds || q == int(i);
        empty_horizontals += r.shelf.planks[i].horizontal() && !holds;
    }
    EXPECT_GE(empty_horizontals, 1);
}

// The exhaustive search (every order) agrees with the default on small built cases.
TEST(Search, EveryOrderAgreesOnSmallWalls) {
    RandomWallParams p;
    p.items = 6;
    for (int seed = 1; seed <= 12; ++seed) {
        Spec spec = random_wall(std::uint64_t(seed), p);
        SearchResult a = synthesize_complete(spec);
        SearchParams q;
        q.all_branches = true;
        q.explain = false;
        SearchResult b = synthesize_complete(spec, q);
        ASSERT_NE(a.outcome, Outcome::Undecided);
        if (b.outcome != Outcome::Undecided) {
            EXPECT_EQ(a.found(), b.found()) << "seed " << seed;
        }
    }
}
