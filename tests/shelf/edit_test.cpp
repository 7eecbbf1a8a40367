// Editing with topology kept (3.2.2): least-norm solve, Algorithm 9, and the property that random
// drags never leave an infeasible or disconnected shelf.
#include "shelf/edit.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "shelf/feasibility.h"
#include "shelf/linear_constraints.h"
#include "shelf/shelf_json.h"
#include "shelf/spec.h"
#include "shelf/synthesis.h"

using namespace fab::shelf;

TEST(LeastNorm, ExactOnASmallKnownSystem) {
    // min ||u - 0|| with u0 + u1 = 2 (stated twice: rank deficient) and u2 - u3 = 4: (1, 1, 2, -2).
    std::vector<LinearConstraint> rows = {
        {{{0, 1}, {1, 1}}, 2, ""}, {{{0, 2}, {1, 2}}, 4, ""}, {{{2, 1}, {3, -1}}, 4, ""}};
    LeastNormResult r = solve_least_norm(rows, {0, 0, 0, 0, 7});
    ASSERT_TRUE(r.consistent);
    EXPECT_NEAR(r.u[0], 1.0, 1e-12);
    EXPECT_NEAR(r.u[1], 1.0, 1e-12);
    EXPECT_NEAR(r.u[2], 2.0, 1e-12);
    EXPECT_NEAR(r.u[3], -2.0, 1e-12);
    EXPECT_EQ(r.u[4], 7.0);  // in no row: does not move
    EXPECT_EQ(r.rank, 2);
}

TEST(LeastNorm, MinimisesTheChangeFromTheStart) {
    // From u0 = (3, 1): closest point of u0 + u1 = 2 is (2, 0).
    LeastNormResult r = solve_least_norm({{{{0, 1}, {1, 1}}, 2, ""}}, {3, 1});
    ASSERT_TRUE(r.consistent);
    EXPECT_NEAR(r.u[0], 2.0, 1e-12);
    EXPECT_NEAR(r.u[1], 0.0, 1e-12);
}

TEST(LeastNorm, DetectsContradictions) {
    LeastNormResult r = solve_least_norm({{{{0, 1}}, 1, ""}, {{{0, 1}}, 2, ""}}, {0});
    EXPECT_FALSE(r.consistent);
}

namespace {
Spec example(const std::string& name) {
    return read_spec(std::string(FABSYNTH_SOURCE_DIR) + "/examples/shelf/" + name + ".json");
}
}  // namespace

TEST(Edit, LengtheningAPlankMovesItsVerticalsAlong) {
    Shelf s = synthesize(example("books_three_levels"));
    // Plank 0 is the bottom shelf (books on the first level); grow it by 100 mm.
    EditResult r = edit_shelf(s, {{0, 3, 100.0}});
    EXPECT_TRUE(r.feasible);
    EXPECT_TRUE(r.reached);
    EXPECT_NEAR(r.shelf.planks[0].length, s.planks[0].length + 100.0, 1e-6);
    EXPECT_TRUE(connected(r.shelf));
}

TEST(Edit, APlankCannotBeDraggedThroughAnItem) {
    Shelf s = synthesize(example("books_three_levels"));
    // Plank 0 holds the first-level books at a fixed height: a drag down is refused outright.
    EditResult down = edit_shelf(s, {{0, 2, -100.0}});
    EXPECT_FALSE(down.reached);
    EXPECT_NEAR(down.shelf.planks[0].center.z, s.planks[0].center.z, 1e-9);
    // A long sideways drag is stopped or redirected but never leaves the books unsupported.
    EditResult side = edit_shelf(s, {{0, 0, 900.0}});
    EXPECT_TRUE(side.feasible);
    EXPECT_GT(side.dynamic_constraints, 0);
    EXPECT_EQ(supported_items(side.shelf), int(s.items.size()));
}

TEST(Edit, ParsesMoves) {
    Move m = parse_move("3.length=-25.5");
    EXPECT_EQ(m.plank, 3);
    EXPECT_EQ(m.axis, 3);
    EXPECT_DOUBLE_EQ(m.delta, -25.5);
    EXPECT_THROW(parse_move("3.w=1"), fab::InputError);
    EXPECT_THROW(parse_move("x=1"), fab::InputError);
    EXPECT_THROW(parse_move("1.x=abc"), fab::InputError);
    EXPECT_THROW(edit_shelf(synthesize(example("tv_speakers")), {{999, 0, 1.0}}), fab::InputError);
}

TEST(Edit, JsonCallForTheWebPage) {
    Shelf s = synthesize(example("tv_speakers"));
    fab::Json out = edit_shelf_json(shelf_to_json(s), {{0, 3, 40.0}});
    EXPECT_TRUE(out["feasible"].get<bool>());
    Shelf back = shelf_from_json(out["shelf"], "mem");
    EXPECT_EQ(back.planks.size(), s.planks.size());
    EXPECT_THROW(edit_shelf_json(fab::Json::parse(R"({"planks": 3})"), {}), fab::InputError);
}

class Drags : public ::testing::TestWithParam<const char*> {};

// Property: 1000 random drags in a row never leave the shelf infeasible or disconnected.
TEST_P(Drags, ThousandRandomDragsStayFeasibleAndConnected) {
    Shelf s = synthesize(example(GetParam()));
    std::mt19937_64 rng(42);
    int reached = 0, held = 0;
    for (int k = 0; k < 1000; ++k) {
        Move m;
        m.plank = int(rng() % s.planks.size());
        m.axis = int(rng() % 4);
        m.delta = (uniform01(rng) - 0.5) * 400;
        EditResult r = edit_shelf(s, {m});
        Assessment a = assess(r.shelf);
        ASSERT_TRUE(a.feasible) << "drag " << k << ": " << a.first_problem;
        ASSERT_TRUE(a.connected) << "drag " << k;
        ASSERT_EQ(a.collisions, 0) << "drag " << k;
        ASSERT_TRUE(a.ends_held) << "drag " << k;
        reached += r.reached;
        held += r.dynamic_constraints > 0;
        s = r.shelf;
    }
    EXPECT_GT(reached, 50);  // the drags do move things
    EXPECT_GT(held, 20);     // and Algorithm 9 had to hold some of them back
}

INSTANTIATE_TEST_SUITE_P(Shelf, Drags,
                         ::testing::Values("books_three_levels", "tv_speakers", "window_wall",
                                           "pillar_room", "random20"));

// An edited shelf's sag is checked (the report of check_sag on the result); with prop_sag the
// span past its limit gets a prop (a 1.3 m plank under 40 kg of pine sags ~10 mm, 3.6 allowed).
TEST(Edit, EditsCheckSagAndPropWhenAsked) {
    Spec spec = parse_spec(fab::Json::parse(R"({"items": [
        {"name": "records", "min": [0, 0, 600], "max": [1300, 200, 900], "mass_kg": 40}]})"),
                           "inline");
    Shelf s = synthesize(spec);
    EditResult r = edit_shelf(s, {{0, 0, 1.0}});
    ASSERT_FALSE(r.sag.spans.empty());
    EXPECT_EQ(r.sag.spans.size(), check_sag(r.shelf, r.shelf.material).spans.size());
    EXPECT_FALSE(r.sag.ok);
    EXPECT_EQ(r.sag_pillars, 0);
    EditResult propped = edit_shelf(s, {{0, 0, 1.0}}, {}, true);
    EXPECT_GT(propped.sag_pillars, 0);
    EXPECT_TRUE(propped.sag.ok) << propped.sag.worst_ratio;
    EXPECT_TRUE(propped.feasible);
    EXPECT_EQ(propped.shelf.planks.size(), s.planks.size() + size_t(propped.sag_pillars));
    fab::Json j = edit_shelf_json(shelf_to_json(s), {{0, 0, 1.0}});
    EXPECT_FALSE(j["sag"]["ok"].get<bool>());
}
