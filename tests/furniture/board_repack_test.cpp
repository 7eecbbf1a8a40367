// The exact repacking of a plan's boards and the plan check: the check finds every overlap and
// every part off its board on seeded layouts; repacking only ever keeps a smaller, checked,
// rigidly moved layout, the same for the same seed; MinWastage's written plans pass the check,
// never use less than the raster plans, and a time limit ends the run with a reason.
#include "furniture/board_repack.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/progress.h"
#include "furniture/design.h"
#include "furniture/furniture_output.h"
#include "furniture/min_wastage.h"
#include "furniture/random.h"

using namespace fab;
using namespace fab::furniture;

namespace {

std::string example(const std::string& name) {
    return std::string(FABSYNTH_SOURCE_DIR) + "/examples/furniture/" + name + ".json";
}

Path rect(double x, double y, double w, double h) {
    return {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}};
}

// A rectangle with finger tabs along its top edge (what furniture parts look like).
Path tabbed(double x, double y, double w, double h, int tabs, double depth) {
    Path p{{x, y}, {x + w, y}};
    const double step = w / (2 * tabs + 1);
    for (int j = 0; j <= 2 * tabs; ++j) {  // from the right, every other segment raised
        const double top = y + h + (j % 2 ? depth : 0);
        p.push_back({x + w - j * step, top});
        p.push_back({x + w - (j + 1) * step, top});
    }
    return p;
}

// `n` parts side by side on one board with random gaps: a feasible, loose layout.
std::vector<PlacedPart> loose_row(Rng& rng, int n, double& length) {
    std::vector<PlacedPart> parts;
    double x = 0;
    for (int i = 0; i < n; ++i) {
        const double w = 40 + rng.below(60), h = 60 + rng.below(40);
        PlacedPart p;
        p.name = "p";  // not "p" + string: GCC 12 -Wrestrict false positive
        p.name += std::to_string(i);
        p.board = 0;
        p.outline = {i % 2 ? tabbed(x, 0, w, h, 2, 6) : rect(x, 0, w, h)};
        p.marks = {rect(x + 5, 5, 2, 2)};
        parts.push_back(p);
        x += w + 10 + rng.below(20);
    }
    length = x;
    return parts;
}

std::vector<PlacedPart> translate_all(std::vector<PlacedPart> p, Vec2 d) {
    for (PlacedPart& q : p) q.outline = translate(q.outline, d);
    return p;
}

double box_area(const std::vector<PlacedPart>& p) {
    return board_box_areas(p, 1)[0];
}

}  // namespace

TEST(PlanCheck, FindsEveryOverlapAndEveryPartOffItsBoard) {
    Rng rng(5);
    for (int t = 0; t < 100; ++t) {
        double length = 0;
        std::vector<PlacedPart> parts = loose_row(rng, 2 + rng.below(5), length);
        const std::vector<BoardMm> boards{{length + 1, 200}};
        ASSERT_TRUE(check_plan(parts, boards, 0).ok()) << t;
        // A kerf wider than every gap (at most 29 mm) makes all neighbours' cut paths cross.
        const std::vector<BoardMm> wide{{length + 100, 300}};
        EXPECT_EQ(check_plan(translate_all(parts, {40, 40}), wide, 30).overlapping_pairs,
                  int(parts.size()) - 1)
            << t;
        std::vector<PlacedPart> moved = parts;
        const int a = rng.below(int(parts.size()));
        const int b = (a + 1) % int(parts.size());
        const Vec2 to = bounds(parts[size_t(b)].outline).min - bounds(parts[size_t(a)].outline).min;
        moved[size_t(a)].outline = translate(moved[size_t(a)].outline, to + Vec2{1, 1});
        EXPECT_GE(check_plan(moved, boards, 0).overlapping_pairs, 1) << t;
        moved = parts;
        moved[size_t(a)].outline = translate(moved[size_t(a)].outline, {0, 150});
        EXPECT_EQ(check_plan(moved, boards, 0).outside, 1) << t;
        moved = parts;
        moved[size_t(a)].board = 1;  // no such board
        EXPECT_EQ(check_plan(moved, boards, 0).outside, 1) << t;
    }
}

TEST(RepackBoards, KeepsOnlySmallerCheckedRigidLayoutsAndRepeats) {
    Rng rng(11);
    int shrunk = 0;
    for (int t = 0; t < 2; ++t) {
        double length = 0;
        FinalPlan plan;
        plan.placed = loose_row(rng, 3 + rng.below(2), length);
        const std::vector<BoardMm> boards{{length + 1, 300}};
        RepackParams rp;
        rp.seed = 3 + t;
        const FinalPlan a = repack_boards(plan, boards, rp);
        const FinalPlan b = repack_boards(plan, boards, rp);
        ASSERT_EQ(a.placed.size(), plan.placed.size());
        EXPECT_TRUE(check_plan(a.placed, boards, 0).ok()) << t;
        EXPECT_LE(box_area(a.placed), box_area(plan.placed) * (1 + 1e-12)) << t;
        shrunk += a.exact_boards[0] && box_area(a.placed) < 0.95 * box_area(plan.placed);
        for (size_t i = 0; i < a.placed.size(); ++i) {
            EXPECT_EQ(a.placed[i].outline, b.placed[i].outline) << "same seed, same plan";
            EXPECT_NEAR(area(a.placed[i].outline), area(plan.placed[i].outline), 1e-6);
            // The drill mark travels with its part: same distance to the part's first vertex.
            const Vec2 d0 = plan.placed[i].marks[0][0] - plan.placed[i].outline[0][0];
            const Vec2 d1 = a.placed[i].marks[0][0] - a.placed[i].outline[0][0];
            EXPECT_NEAR(std::hypot(d0.x, d0.y), std::hypot(d1.x, d1.y), 1e-9);
        }
    }
    EXPECT_GT(shrunk, 0) << "the loose rows close up";
}

namespace {

MinWastageParams quick() {
    MinWastageParams p;
    p.rounds = 1;
    p.keep = 2;
    p.explorations = 2;
    p.exploration.pixel = 4;
    p.exploration.joints.kind = JointKind::Finger;
    p.seed = 4;
    return p;
}

std::vector<BoardMm> design_boards(const Design& d) {
    std::vector<BoardMm> boards;
    for (auto [w, h] : d.boards) boards.push_back({w, h});
    if (boards.empty()) boards.push_back({1220, 2440});
    return boards;
}

std::vector<BoardMm> raster_boards(const std::vector<BoardMm>& b, double pixel) {
    std::vector<BoardMm> out;
    for (const Board& px : to_pixels(b, pixel)) out.push_back({px.w * pixel, px.h * pixel});
    return out;
}

}  // namespace

TEST(MinWastage, WrittenPlansPassTheExactCheckAndUseNoLessThanTheRaster) {
    for (const char* name : {"stylised_chair", "cabinets_16"}) {
        Design d = read_design(example(name));
        MinWastageParams on = quick(), off = quick();
        off.repack.enabled = false;
        const std::vector<BoardMm> mm = design_boards(d);
        const std::vector<Board> px = to_pixels(mm, on.exploration.pixel);
        const MinWastageResult r_on = min_wastage(d, px, on), r_off = min_wastage(d, px, off);
        ASSERT_FALSE(r_on.suggestions.empty());
        EXPECT_GE(r_on.suggestions.front().plan.usage, r_off.suggestions.front().plan.usage - 1e-12)
            << name;
        for (const Suggestion& s : r_on.suggestions)
            EXPECT_TRUE(check_plan(s.plan.placed, raster_boards(mm, on.exploration.pixel), 0).ok())
                << name;
        EXPECT_FALSE(r_on.time_limit_hit);
        EXPECT_EQ(r_on.repacks, r_on.repacks_planned) << r_on.stop;
    }
}

TEST(MinWastage, TimeLimitEndsTheRunWithAReasonAndProgress) {
    Design d = read_design(example("cabinets_16"));
    MinWastageParams p = quick();
    p.rounds = 6;
    p.keep = 4;
    p.exploration.pixel = 2;
    p.seconds = 0.4;
    const std::vector<BoardMm> mm = design_boards(d);
    std::vector<std::string> stages;
    Stopwatch sw;
    const MinWastageResult r =
        min_wastage(d, to_pixels(mm, p.exploration.pixel), p, [&](const MinWastageStatus& st) {
            if (stages.empty() || stages.back() != st.stage) stages.push_back(st.stage);
            EXPECT_LE(st.done, st.planned);
        });
    const double elapsed = sw.seconds();
    // The checks fall between dockings; the finished plans of the kept designs follow.
    EXPECT_LT(elapsed, p.seconds + 2.0);
    EXPECT_TRUE(r.time_limit_hit);
    EXPECT_NE(r.stop.find("time limit"), std::string::npos) << r.stop;
    EXPECT_LT(r.tasks, r.tasks_planned);
    ASSERT_FALSE(r.suggestions.empty());
    for (const Suggestion& s : r.suggestions)
        EXPECT_TRUE(check_plan(s.plan.placed, raster_boards(mm, p.exploration.pixel), 0).ok());
    ASSERT_FALSE(stages.empty());
    EXPECT_EQ(stages.back(), "exact");
}
