// The overlap-minimisation search of `nest` (separator, strip shrinking) and the rectangle
// search, on the shared instances (ESICUP set via jagua-rs/sparrow; Hopper's rectangles via
// OR-Datasets) and on seeded guillotine cuts whose optimum is known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "furniture/nest.h"
#include "furniture/random.h"
#include "furniture/rect_pack.h"
#include "furniture/separator.h"
#include "furniture/strip_model.h"
#include "furniture/strip_search.h"

using namespace fab;
using namespace fab::furniture;

namespace {
std::string instance(const std::string& name) {
    return std::string(FABSYNTH_SHARED_DATA) + "/nesting/" + name + ".json";
}

NestParams repeatable(long dockings, long moves) {
    NestParams p;
    p.max_dockings = dockings;
    p.max_moves = moves;
    p.chains = 2;
    p.seed = 3;
    return p;
}

// A w x h rectangle cut `cuts` times at random whole positions, each time a random piece
// across its longer side: rectangles that tile it exactly.
NestInstance guillotine(Rng& rng, int w, int h, int cuts) {
    std::vector<std::pair<int, int>> pieces{{w, h}};
    for (int c = 0; c < cuts; ++c) {
        const int k = rng.below(int(pieces.size()));
        auto [a, b] = pieces[k];
        const bool along_x = a >= b;
        const int side = along_x ? a : b;
        if (side < 2) continue;
        const int cut = 1 + rng.below(side - 1);
        pieces[k] = along_x ? std::pair{cut, b} : std::pair{a, cut};
        pieces.push_back(along_x ? std::pair{a - cut, b} : std::pair{a, b - cut});
    }
    NestInstance inst;
    inst.strip_height = h;
    int id = 0;
    for (auto [a, b] : pieces)
        inst.items.push_back({id++, 1, {0, 90}, rectangle({0, 0}, {double(a), double(b)})});
    return inst;
}
// A w x h rectangle tiled at random by filling the lowest stretch of a skyline with a random
// rectangle against its lower end (full height or less, any width up to the strip's end): the
// tilings are perfect packings, most of them not guillotine cuts.
NestInstance skyline_tiling(Rng& rng, int w, int h, int max_side) {
    struct Stretch {
        int y0, len, x;
    };
    std::vector<Stretch> sky{{0, h, 0}};
    NestInstance inst;
    inst.strip_height = h;
    int id = 0;
    for (;;) {
        size_t k = 0;
        for (size_t i = 1; i < sky.size(); ++i)
            if (sky[i].x < sky[k].x) k = i;
        const Stretch s = sky[k];
        if (s.x >= w) break;
        const int ph = rng.below(3) == 0 ? s.len : 1 + rng.below(std::min(s.len, max_side));
        const int pw = 1 + rng.below(std::min(w - s.x, max_side));
        inst.items.push_back({id++, 1, {0, 90}, rectangle({0, 0}, {double(pw), double(ph)})});
        sky[k] = {s.y0 + ph, s.len - ph, s.x};
        sky.insert(sky.begin() + long(k), Stretch{s.y0, ph, s.x + pw});
        std::vector<Stretch> merged;
        for (const Stretch& t : sky)
            if (t.len > 0 && !merged.empty() && merged.back().x == t.x)
                merged.back().len += t.len;
            else if (t.len > 0)
                merged.push_back(t);
        sky = std::move(merged);
    }
    return inst;
}
}  // namespace

TEST(OverlapSearch, ShortensTheDockingAndRepeatsItself) {
    const NestInstance inst = read_nest_instance(instance("jakobs1"));
    NestParams docking_only = repeatable(40, -1);
    const NestResult docked = nest(inst, docking_only);
    const NestResult r = nest(inst, repeatable(40, 8000));
    EXPECT_TRUE(validate_nest(inst, r).ok());
    EXPECT_LT(r.length, docked.length);
    EXPECT_EQ(nest_to_json(nest(inst, repeatable(40, 8000))).dump(), nest_to_json(r).dump());
}

TEST(OverlapSearch, KeepsTheSpacing) {
    const NestInstance inst = read_nest_instance(instance("shapes0"));
    NestParams p = repeatable(5, 3000);
    p.spacing = 0.4;
    const NestResult r = nest(inst, p);
    EXPECT_TRUE(validate_nest(inst, r, 1e-6, 0.4).ok());
    // The same layout is too tight for a larger spacing somewhere (parts do touch the margin).
    EXPECT_FALSE(validate_nest(inst, r, 1e-6, 0.8).ok());
}

TEST(OverlapSearch, SeparatorRemovesOverlapsOfAPileAtALooseLength) {
    // Every copy of shirts at the origin, strip 1.3 times the area bound: separated exactly.
    const NestInstance inst = read_nest_instance(instance("shirts"));
    const StripModel m = build_strip_model(inst);
    StripState s;
    for (int i = 0; i < m.copies(); ++i) {
        s.shape.push_back(m.shapes_of_kind[m.kind_of_copy[i]][0]);
        s.pos.push_back({0, 0});
    }
    const double bound = inst.item_area() / inst.strip_height;
    Stopwatch clock;
    SearchBudget budget{&clock, 1e300, 200000, 0};
    Rng rng(1);
    Separator sep(m, {});
    ASSERT_TRUE(sep.separate(s, std::int64_t(1.3 * bound * m.scale), rng, budget));
    const NestResult r = result_from_state(m, inst, s);
    EXPECT_TRUE(validate_nest(inst, r).ok());
    EXPECT_LE(r.length, 1.3 * bound + 1e-9);
}

// Sparrow's workers: two sweeps from the same state each round, the less overlapping kept. The
// pile of shirts separates exactly, in as many moves and to the same bytes on every run (the
// workers run in parallel, each counting its own moves), and differently from one worker.
TEST(OverlapSearch, SeparatorWorkersSeparateThePileAndRepeatThemselves) {
    const NestInstance inst = read_nest_instance(instance("shirts"));
    const StripModel m = build_strip_model(inst);
    StripState pile;
    for (int i = 0; i < m.copies(); ++i) {
        pile.shape.push_back(m.shapes_of_kind[m.kind_of_copy[i]][0]);
        pile.pos.push_back({0, 0});
    }
    const double bound = inst.item_area() / inst.strip_height;
    auto run = [&](int workers, long& moves) {
        StripState s = pile;
        Stopwatch clock;
        SearchBudget budget{&clock, 1e300, 200000, 0};
        Rng rng(1);
        SeparatorParams p;
        p.workers = workers;
        Separator sep(m, p);
        EXPECT_TRUE(sep.separate(s, std::int64_t(1.3 * bound * m.scale), rng, budget));
        moves = budget.moves;
        return result_from_state(m, inst, s);
    };
    long moves = 0, again = 0, single = 0;
    const NestResult r = run(2, moves);
    EXPECT_TRUE(validate_nest(inst, r).ok());
    EXPECT_LE(r.length, 1.3 * bound + 1e-9);
    EXPECT_EQ(nest_to_json(run(2, again)).dump(), nest_to_json(r).dump());
    EXPECT_EQ(again, moves);
    EXPECT_NE(nest_to_json(run(1, single)).dump(), nest_to_json(r).dump());
}

TEST(RectanglePacking, FindsThePerfectPackingsOfHoppersInstances) {
    // Within the default node budget at the area bound (no clock): length 200, no waste, the
    // same placements on a rerun, and the same length with every size in a finer unit.
    for (const char* name : {"hopper_n1a", "hopper_n3a", "hopper_t3a"}) {
        const NestInstance inst = read_nest_instance(instance(name));
        ASSERT_TRUE(all_rectangles(inst));
        RectPackParams p;
        p.longest = 1e-300;  // the area bound only
        const auto r = pack_rectangles(inst, p);
        ASSERT_TRUE(r) << name;
        EXPECT_DOUBLE_EQ(r->length, 200) << name;
        EXPECT_TRUE(validate_nest(inst, *r, 1e-12).ok()) << name;
        const auto again = pack_rectangles(inst, p);
        ASSERT_TRUE(again) << name;
        EXPECT_EQ(nest_to_json(*again).dump(), nest_to_json(*r).dump()) << name;
        // In micrometres the searches take the same steps (sides share the unit 1000).
        NestInstance fine = inst;
        fine.strip_height *= 1000;
        for (NestItem& it : fine.items)
            for (Vec2& v : it.shape) v = v * 1000.0;
        const auto f = pack_rectangles(fine, p);
        ASSERT_TRUE(f) << name;
        EXPECT_DOUBLE_EQ(f->length, 200000) << name;
        EXPECT_TRUE(validate_nest(fine, *f, 1e-12).ok()) << name;
    }
}

TEST(RectanglePacking, RebuildsSeededGuillotineCuts) {
    // 60 random cuts of a 40 x 30 rectangle into up to 9 pieces: the search finds a packing of
    // length 40 (no waste) within its node budget, and it validates exactly; so do restarts
    // in random orders.
    for (const bool with_restarts : {false, true}) {
        Rng rng(2024);
        int perfect = 0;
        for (int trial = 0; trial < 60; ++trial) {
            const NestInstance inst = guillotine(rng, 40, 30, 2 + rng.below(7));
            RectPackParams p;
            p.longest = 1e-300;
            p.nodes_per_length = 20000;
            p.restart_nodes = with_restarts ? 500 : 0;
            const auto r = pack_rectangles(inst, p);
            if (!r) continue;
            ++perfect;
            EXPECT_NEAR(r->length, 40, 1e-12) << trial;
            EXPECT_TRUE(validate_nest(inst, *r, 1e-12).ok()) << trial;
        }
        EXPECT_EQ(perfect, 60) << with_restarts;
    }
    const NestInstance l_shape{
        "", 10, {{0, 1, {0}, {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}}}};
    EXPECT_FALSE(all_rectangles(l_shape));
}

TEST(RectanglePacking, SkylineSearchPacksPerfectTilingsTightlyAndRepeatsItself) {
    // Seeded guillotine cuts and skyline tilings of a 60 x 40 rectangle (optimum length 60 by
    // construction), the skyline local search alone (no depth-first search of lengths) for a
    // budget in decodings: every packing validates exactly, none is longer than 10 % over the
    // optimum, most are perfect, and a rerun gives the same placements.
    Rng rng(77);
    int perfect = 0, cases = 0;
    double worst = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const NestInstance inst = trial % 2 ? skyline_tiling(rng, 60, 40, 25)
                                            : guillotine(rng, 60, 40, 8 + rng.below(12));
        RectPackParams p;
        p.longest = 1e-300;
        p.nodes_per_length = 0;
        p.skyline_evaluations = 3000;
        p.chains = 2;
        p.seed = 5;
        const auto r = pack_rectangles(inst, p);
        ASSERT_TRUE(r) << trial;
        ++cases;
        EXPECT_TRUE(validate_nest(inst, *r, 1e-12).ok()) << trial;
        worst = std::max(worst, r->length / 60);
        perfect += r->length <= 60 + 1e-9;
        if (trial < 6) {
            const auto again = pack_rectangles(inst, p);
            ASSERT_TRUE(again);
            EXPECT_EQ(nest_to_json(*again).dump(), nest_to_json(*r).dump()) << trial;
        }
    }
    EXPECT_EQ(cases, 40);
    EXPECT_LE(worst, 1.1);
    EXPECT_GE(perfect, 36);
}

TEST(StripModel, PlacementsSurviveTheGridRoundTrip) {
    const NestInstance inst = read_nest_instance(instance("albano"));
    const NestResult r = nest(inst, repeatable(3, -1));
    const StripModel m = build_strip_model(inst);
    StripState s;
    ASSERT_TRUE(state_from_result(m, inst, r, s));
    const NestResult back = result_from_state(m, inst, s);
    ASSERT_EQ(back.placements.size(), r.placements.size());
    EXPECT_NEAR(back.length, r.length, 2 / m.scale);
}

TEST(StripSearch, ShortenedMovesOnlyTheCopiesRightOfTheSplit) {
    const NestInstance inst = read_nest_instance(instance("jakobs1"));
    const StripModel m = build_strip_model(inst);
    StripState s;
    ASSERT_TRUE(state_from_result(m, inst, nest(inst, repeatable(3, -1)), s));
    const std::int64_t length = used_length(m, s), split = length / 3;
    const StripState t = shortened(m, s, length - 1000, split);
    int moved = 0;
    for (int i = 0; i < m.copies(); ++i) {
        const IBox& b = m.shapes[s.shape[i]].box;
        const bool right = s.pos[i].x + (b.x0 + b.x1) / 2 > split;
        EXPECT_EQ(t.pos[i].x, s.pos[i].x - (right ? 1000 : 0)) << i;
        EXPECT_EQ(t.pos[i].y, s.pos[i].y) << i;
        moved += right;
    }
    EXPECT_GT(moved, 0);
    EXPECT_LT(moved, m.copies());
    EXPECT_EQ(used_length(m, t), length - 1000);
}

TEST(StripSearch, ExplorationRepeatsItselfForASeedAndDiffersForAnother) {
    // Shirts (99 copies): the separations fail now and then, so the pool of failed layouts
    // and the disruptions are part of the run; two chains in parallel.
    const NestInstance inst = read_nest_instance(instance("shirts"));
    const NestResult docked = nest(inst, repeatable(10, -1));
    const NestResult a = nest(inst, repeatable(10, 3000));
    EXPECT_TRUE(validate_nest(inst, a).ok());
    EXPECT_LT(a.length, docked.length);
    EXPECT_EQ(nest_to_json(nest(inst, repeatable(10, 3000))).dump(), nest_to_json(a).dump());
    NestParams other = repeatable(10, 3000);
    other.seed = 4;
    EXPECT_NE(nest_to_json(nest(inst, other)).dump(), nest_to_json(a).dump());
}

// A layout already as short as the widest part or the parts' area allows: a search on a move
// budget ends at once instead of trying lengths that no separation can reach (it used to spin
// for ever on one part, and on three that stack).
TEST(OverlapSearch, EndsOnMovesWhenNothingCanBeShortened) {
    for (int copies : {1, 3}) {
        NestInstance inst;
        inst.strip_height = 10;
        inst.items.push_back({0, copies, {0}, rectangle({0, 0}, {4, 3})});
        const NestResult r = nest(inst, repeatable(5, 2000));
        EXPECT_TRUE(validate_nest(inst, r).ok()) << copies;
        EXPECT_NEAR(r.length, 4, 1e-6) << copies;
    }
}

namespace {
// Two to four long star-shaped parts (each turned 0 or 90 degrees) on a strip about as high as
// they are long: in the layouts the search reaches, a part turned across the strip can be wider
// than the length being tried.
NestInstance few_long_parts(Rng& rng) {
    NestInstance inst;
    inst.strip_height = 10;
    const int parts = 2 + rng.below(3);
    for (int id = 0; id < parts; ++id) {
        const double length = 4 + 5 * rng.uniform(), width = 1 + 2 * rng.uniform();
        const int corners = 5 + rng.below(6);
        Path p;
        for (int k = 0; k < corners; ++k) {
            const double a = 6.283185307179586 * k / corners, r = 0.5 + 0.5 * rng.uniform();
            p.push_back({0.5 * length * r * std::cos(a), 0.5 * width * r * std::sin(a)});
        }
        inst.items.push_back({id, 1 + rng.below(2), {0, 90}, p});
    }
    return inst;
}
// A seeded strip of few long parts, docked (5 dockings) and separated within 2000 moves.
struct SeparatedStrip {
    NestInstance inst;
    StripModel m;
    StripState s;
    long moves = 0;  // the separation's
};

// nullopt when the separation does not succeed within its moves.
std::optional<SeparatedStrip> separated_few_parts(Rng& rng) {
    SeparatedStrip out;
    out.inst = few_long_parts(rng);
    out.m = build_strip_model(out.inst);
    if (!state_from_result(out.m, out.inst, nest(out.inst, repeatable(5, -1)), out.s)) {
        ADD_FAILURE() << "the docking gave no state";
        return std::nullopt;
    }
    const Stopwatch clock;
    SearchBudget budget{&clock, 1e300, 2000, 0};
    Separator first(out.m, {});
    if (!first.separate(out.s, used_length(out.m, out.s), rng, budget)) return std::nullopt;
    out.moves = budget.moves;
    return out;
}

}  // namespace

// The strip search returns the shortest feasible layout it saw: never longer than its start,
// never with a part beyond the length (on 60 seeded few-part strips).
TEST(StripSearch, NeverEndsLongerThanItsStartOnFewLongParts) {
    Rng rng(2024);
    int searched = 0;
    for (int t = 0; t < 60; ++t) {
        const std::optional<SeparatedStrip> sep = separated_few_parts(rng);
        if (!sep) continue;
        const auto& [inst, m, s, moves] = *sep;
        const std::int64_t start = used_length(m, s);
        const Stopwatch clock;
        SearchBudget budget{&clock, 1e300, moves + 2000, moves};
        const StripState r = shrink_strip(m, s, {}, rng, budget);
        EXPECT_LE(used_length(m, r), start) << t;
        const NestResult out = result_from_state(m, inst, r);
        EXPECT_TRUE(validate_nest(inst, out).ok()) << t;
        EXPECT_LE(out.length, double(start) / m.scale + 1e-9) << t;
        ++searched;
    }
    EXPECT_GT(searched, 40);
}

// With the stall rule on (compression bursts, a falling least ratio) and the separations of
// disrupted layouts bounded, on 30 seeded few-part strips: never longer than the start, valid,
// the same state for the same seed, and every move spent counted by the statistics under one
// origin, none with more shorter layouts than tries.
TEST(StripSearch, StallRuleRepeatsItselfAndAccountsForEveryMove) {
    Rng rng(77);
    StripSearchParams p;
    p.explore_stall = 0.05;
    p.stall_compress = 0.05;
    p.stall_floor = 0.5;
    p.disrupted_moves = 300;
    int searched = 0;
    for (int t = 0; t < 30; ++t) {
        const std::optional<SeparatedStrip> sep = separated_few_parts(rng);
        if (!sep) continue;
        const auto& [inst, m, s, moves] = *sep;
        const std::int64_t start = used_length(m, s);
        const std::uint64_t seed = rng.next();
        const Stopwatch clock;
        auto run = [&](StripSearchStats& stats, long& spent) {
            SearchBudget b{&clock, 1e300, moves + 3000, moves};
            Rng own(seed);
            const StripState r = shrink_strip(m, s, p, own, b, {}, &stats);
            spent = b.moves - moves;
            return r;
        };
        StripSearchStats stats, again;
        long spent = 0, spent_again = 0;
        const StripState r = run(stats, spent);
        EXPECT_LE(used_length(m, r), start) << t;
        EXPECT_TRUE(validate_nest(inst, result_from_state(m, inst, r)).ok()) << t;
        long counted = 0;
        for (int o = 0; o < StripSearchStats::origins; ++o) {
            counted += stats.moves[o];
            EXPECT_LE(stats.successes[o], stats.tries[o]) << t;
        }
        EXPECT_EQ(counted, spent) << t;
        const StripState r2 = run(again, spent_again);
        EXPECT_EQ(r2.pos, r.pos) << t;
        EXPECT_EQ(r2.shape, r.shape) << t;
        EXPECT_EQ(spent_again, spent) << t;
        ++searched;
    }
    EXPECT_GT(searched, 20);
}

// The two phases of nest's chains (explore_strip, then compress_strip from the shortest
// explored layout, as `share_best` runs them), on 12 seeded few-part strips: the compression is
// never longer than the layout it starts from, every layout is valid, and the same seeds give
// the same state; `nest` with and without sharing both validate and repeat themselves.
TEST(StripSearch, ChainsShareTheShortestExplorationAndRepeatThemselves) {
    Rng rng(91);
    int searched = 0;
    for (int t = 0; t < 12; ++t) {
        const std::optional<SeparatedStrip> sep = separated_few_parts(rng);
        if (!sep) continue;
        const auto& [inst, m, s, moves] = *sep;
        const std::uint64_t seed = rng.next();
        const Stopwatch clock;
        auto run = [&] {
            StripState explored[2];
            Rng rngs[2] = {Rng(seed), Rng(seed + 1)};
            SearchBudget budgets[2] = {{&clock, 1e300, moves + 1500, moves},
                                       {&clock, 1e300, moves + 1500, moves}};
            for (int c = 0; c < 2; ++c) explored[c] = explore_strip(m, s, {}, rngs[c], budgets[c]);
            const int shortest = used_length(m, explored[1]) < used_length(m, explored[0]);
            const std::int64_t from = used_length(m, explored[shortest]);
            EXPECT_LE(from, used_length(m, s)) << t;
            StripState done[2];
            for (int c = 0; c < 2; ++c) {
                done[c] = compress_strip(m, explored[shortest], {}, rngs[c], budgets[c]);
                EXPECT_LE(used_length(m, done[c]), from) << t;
                EXPECT_TRUE(validate_nest(inst, result_from_state(m, inst, done[c])).ok()) << t;
            }
            return done[0].pos;
        };
        EXPECT_EQ(run(), run()) << t;
        ++searched;
    }
    EXPECT_GT(searched, 7);
    const NestInstance jakobs = read_nest_instance(instance("jakobs1"));
    for (bool share : {true, false}) {
        NestParams p = repeatable(10, 2000);
        p.share_best = share;
        const NestResult r = nest(jakobs, p);
        EXPECT_TRUE(validate_nest(jakobs, r).ok()) << share;
        EXPECT_EQ(nest_to_json(nest(jakobs, p)).dump(), nest_to_json(r).dump()) << share;
    }
}
