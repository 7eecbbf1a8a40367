// Many load cases reduced to a few with the same summed compliance (load_reduction.h): the
// optimiser must take exactly the same path with the reduced cases as with all of them.
#include "topopt/load_reduction.h"

#include <gtest/gtest.h>

#include <cmath>

#include "topopt/topopt.h"

using namespace fab::topopt;

namespace {

// A 40x20 plate pinned at its bottom corners, loaded at three node groups by forces that turn
// with the frame (like joint reactions over a mechanism's period): T cases of rank 6.
struct Case {
    Problem problem;
    SparseLoads loads;
};

Case rotating_loads(int frames) {
    Case c;
    Problem& p = c.problem;
    p.nelx = 40;
    p.nely = 20;
    p.volfrac = 0.3;
    p.filter = Filter::Density;
    p.max_iter = 12;
    fix_nodes(p, {p.node(0, 0), p.node(p.nelx, 0)}, true, true);
    const std::vector<std::vector<int>> groups{{p.node(10, 20), p.node(11, 20)},
                                               {p.node(30, 15), p.node(30, 16), p.node(31, 15)},
                                               {p.node(20, 10)}};
    for (const auto& g : groups)
        for (int n : g) c.loads.dofs.insert(c.loads.dofs.end(), {2 * n, 2 * n + 1});
    for (int t = 0; t < frames; ++t) {
        double a = 0.1 + 6.0 * t / frames;
        std::vector<double> f;
        for (size_t k = 0; k < groups.size(); ++k) {
            // Each group turns at its own frequency: the cases span exactly 2 directions per group.
            double fx = std::cos((k + 1) * a + 0.3 * k),
                   fy = (1 + 0.5 * k) * std::sin((k + 1) * a + 0.7 + k);
            for (size_t n = 0; n < groups[k].size(); ++n)
                f.insert(f.end(), {fx / groups[k].size(), fy / groups[k].size()});
        }
        c.loads.cases.push_back(f);
    }
    return c;
}

}  // namespace

TEST(LoadReduction, RankIsTwicePerTurningGroup) {
    Case c = rotating_loads(240);
    LoadReduction r = reduce_load_cases(c.loads);
    EXPECT_EQ(r.original_cases, 240);
    EXPECT_EQ(r.reduced.cases.size(), 6u);  // 3 groups × (x, y)
    EXPECT_LT(r.dropped_fraction, 1e-9);
}

TEST(LoadReduction, SameOptimisationAsAllCases) {
    Case c = rotating_loads(240);
    Problem all = c.problem, reduced = c.problem;
    all.loads = dense_loads(c.loads, all.dofs());
    reduced.loads = dense_loads(reduce_load_cases(c.loads).reduced, reduced.dofs());
    ASSERT_EQ(all.loads.size(), 240u);
    Result ra = optimize(all), rr = optimize(reduced);
    ASSERT_EQ(ra.compliance_history.size(), rr.compliance_history.size());
    for (size_t k = 0; k < ra.compliance_history.size(); ++k)
        EXPECT_NEAR(rr.compliance_history[k], ra.compliance_history[k],
                    1e-9 * ra.compliance_history[k]);
    double worst = 0;
    for (size_t e = 0; e < ra.densities.size(); ++e)
        worst = std::max(worst, std::abs(ra.densities[e] - rr.densities[e]));
    EXPECT_LT(worst, 1e-8);
    // And the summed compliance of any design is the same (here: uniform densities).
    std::vector<double> flat(all.elements(), 0.5);
    double sa = 0, sr = 0;
    for (double v : evaluate_compliance(all, flat)) sa += v;
    for (double v : evaluate_compliance(reduced, flat)) sr += v;
    EXPECT_NEAR(sr, sa, 1e-10 * sa);
}

TEST(LoadReduction, FewerCasesThanDofsKeepTheirRank) {
    Case c = rotating_loads(3);
    LoadReduction r = reduce_load_cases(c.loads);
    EXPECT_EQ(r.reduced.cases.size(), 3u);
    c.loads.cases.push_back(c.loads.cases[0]);  // a repeated frame adds no direction
    EXPECT_EQ(reduce_load_cases(c.loads).reduced.cases.size(), 3u);
}
