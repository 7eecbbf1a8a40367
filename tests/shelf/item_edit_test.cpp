// Items moved and resized after synthesis (thesis 3.2.1): the shelf stays feasible and
// connected, a moved item rides on its plank, and seeded random walls never end infeasible.
#include "shelf/item_edit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "shelf/feasibility.h"
#include "shelf/random_wall.h"
#include "shelf/spec.h"
#include "shelf/synthesis.h"

using namespace fab::shelf;

namespace {

Shelf books() {
    return synthesize(
        read_spec(std::string(FABSYNTH_SOURCE_DIR) + "/examples/shelf/books_three_levels.json"));
}

// What every item edit must keep, whatever part of it was taken.
void expect_kept(const Shelf& before, const EditResult& r, const ItemEdit& e) {
    EXPECT_TRUE(r.feasible);
    EXPECT_TRUE(connected(r.shelf));
    EXPECT_EQ(supported_items(r.shelf), int(before.items.size()));
    const Box &a = before.items[size_t(e.item)].box, &b = r.shelf.items[size_t(e.item)].box;
    for (int k = 0; k < 3; ++k) {
        if (k == e.axis) continue;  // only the edited axis changes
        EXPECT_DOUBLE_EQ(a.min[k], b.min[k]);
        EXPECT_DOUBLE_EQ(a.max[k], b.max[k]);
    }
    // Never more than asked, never the other way.
    double got = e.resize ? b.max[e.axis] - a.max[e.axis] : b.min[e.axis] - a.min[e.axis];
    EXPECT_LE(std::abs(got), std::abs(e.delta) + 1e-6);
    EXPECT_GE(got * e.delta, -1e-9);
    if (r.reached) {
        EXPECT_NEAR(got, e.delta, 1e-6);
    }
}

}  // namespace

TEST(ItemEdit, AMovedItemRidesOnItsPlank) {
    Shelf s = books();
    ItemEdit e = parse_item_edit("novels.x=-40", s, false, "--move-item");
    EditResult r = edit_item(s, e);
    ASSERT_TRUE(r.reached);
    expect_kept(s, r, e);
    const int p = s.item_plank[0];
    EXPECT_NEAR(r.shelf.planks[size_t(p)].center.x - s.planks[size_t(p)].center.x, -40, 1e-6);
    EXPECT_NEAR(r.shelf.items[0].box.min.x, s.items[0].box.min.x - 40, 1e-6);
}

TEST(ItemEdit, AnItemGrownPastItsPlankLengthensIt) {
    Shelf s = books();
    const int k = 1, p = s.item_plank[k];  // comics, near the right end of its plank
    const double end = s.planks[size_t(p)].center.x + s.planks[size_t(p)].length / 2;
    const double grow = end - s.items[k].box.max.x + 30;
    ItemEdit e{k, 0, grow, true};
    EditResult r = edit_item(s, e);
    expect_kept(s, r, e);
    if (r.reached) {
        EXPECT_GE(r.shelf.planks[size_t(p)].center.x + r.shelf.planks[size_t(p)].length / 2,
                  r.shelf.items[k].box.max.x - 1e-6);
    }
}

TEST(ItemEdit, AnItemCannotBeMovedDownThroughItsShelf) {
    Shelf s = books();
    // Down 2 m: far below the floor. Whatever part is taken, the books stay on their plank.
    ItemEdit e{2, 2, -2000, false};
    EditResult r = edit_item(s, e);
    EXPECT_FALSE(r.reached);
    expect_kept(s, r, e);
    EXPECT_GE(r.shelf.items[2].box.min.z, 0);
}

TEST(ItemEdit, ParsesNamesAndIndices) {
    Shelf s = books();
    ItemEdit a = parse_item_edit("photo albums.z=12.5", s, true, "--resize-item");
    EXPECT_EQ(a.item, 3);
    EXPECT_EQ(a.axis, 2);
    EXPECT_DOUBLE_EQ(a.delta, 12.5);
    EXPECT_TRUE(a.resize);
    EXPECT_EQ(parse_item_edit("#1.y=-3", s, false, "--move-item").item, 1);
    for (const char* bad : {"nobody.x=1", "#9.x=1", "novels.w=1", "novels.x=", "novels.x=1e9",
                            "novels=3", "novels.x=nan"})
        EXPECT_THROW(parse_item_edit(bad, s, false, "--move-item"), fab::InputError) << bad;
    // Shrinking an item to nothing is refused.
    EXPECT_THROW(parse_item_edit("novels.x=-600", s, true, "--resize-item"), fab::InputError);
}

// Random moves and resizes of random items on seeded random walls: every result feasible,
// connected, every item held, and never more than asked.
TEST(ItemEdit, RandomEditsOnRandomWallsKeepTheShelfFeasible) {
    std::mt19937_64 rng(7);
    int walls = 0, edits = 0, reached = 0;
    for (std::uint64_t seed = 1; walls < 12 && seed < 60; ++seed) {
        RandomWallParams wp;
        wp.items = 6;
        Shelf s;
        try {
            s = synthesize(random_wall(seed, wp));
        } catch (const fab::InputError&) {
            continue;
        }
        if (!assess(s).feasible) continue;
        ++walls;
        for (int t = 0; t < 4; ++t) {
            ItemEdit e;
            e.item = int(rng() % s.items.size());
            e.axis = int(rng() % 3);
            e.delta = double(int(rng() % 161) - 80);
            e.resize = rng() % 2;
            if (e.resize && s.items[size_t(e.item)].box.size()[e.axis] + e.delta < 1) continue;
            EditResult r = edit_item(s, e);
            expect_kept(s, r, e);
            ++edits;
            reached += r.reached;
        }
    }
    EXPECT_GE(walls, 8);
    EXPECT_GE(edits, 30);
    EXPECT_GT(reached, 0);  // some edits go through in full
}
