// The depth CSP against brute force on small random rule sets, and each rule's meaning.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "mechanism/depth_csp.h"

using namespace fab::mechanism;

namespace {

bool satisfied(const LayoutGraph& g, const std::vector<int>& l, const std::vector<int>& h) {
    for (const Inclusion& i : g.inclusions)
        if (!(l[i.outer] < l[i.inner] && h[i.outer] > h[i.inner])) return false;
    for (const Layering& y : g.layerings) {
        int a = y.a, b = y.b;
        bool ok = y.kind == EdgeKind::H ? (l[a] == h[b] + 1 || l[b] == h[a] + 1) : (l[a] > h[b] + 1 || l[b] > h[a] + 1);
        if (!ok) return false;
    }
    for (auto [a, b] : g.interactions)
        if (!(l[a] == l[b] || l[a] == h[b] || h[a] == l[b] || h[a] == h[b])) return false;
    return true;
}

// Minimum Σ|I| over every assignment in [0, 2N] (−1 when infeasible).
int brute_force(const LayoutGraph& g) {
    const int n = g.nodes, d = 2 * n;
    std::vector<int> l(n), h(n);
    int best = -1;
    std::function<void(int, int)> rec = [&](int v, int sum) {
        if (best >= 0 && sum >= best) return;
        if (v == n) {
            if (satisfied(g, l, h)) best = sum;
            return;
        }
        for (l[v] = 0; l[v] <= d; ++l[v])
            for (h[v] = l[v]; h[v] <= d; ++h[v]) rec(v + 1, sum + h[v] - l[v] + 1);
    };
    rec(0, 0);
    return best;
}

}  // namespace

TEST(DepthCsp, MatchesBruteForceOnRandomRules) {
    std::mt19937 rng(7);
    int feasible = 0, infeasible = 0;
    for (int trial = 0; trial < 40; ++trial) {
        LayoutGraph g;
        g.nodes = 4;
        for (int a = 0; a < 4; ++a)
            for (int b = a + 1; b < 4; ++b) {
                int r = static_cast<int>(rng() % 6);
                if (r == 0) g.inclusions.push_back({a, b, EdgeKind::O});
                else if (r == 1) g.inclusions.push_back({b, a, EdgeKind::H});
                else if (r == 2) g.layerings.push_back({a, b, EdgeKind::O});
                else if (r == 3) g.layerings.push_back({a, b, EdgeKind::H});
                else if (r == 4) g.interactions.push_back({a, b});
            }
        std::vector<std::string> names{"a", "b", "c", "d"};
        DepthLayout d = solve_depths(g, names);
        int expect = brute_force(g);
        ASSERT_FALSE(d.timed_out);
        ASSERT_EQ(d.feasible, expect >= 0) << "trial " << trial;
        if (expect >= 0) {
            ++feasible;
            EXPECT_TRUE(d.optimal);
            EXPECT_EQ(d.total, expect) << "trial " << trial;
            EXPECT_TRUE(satisfied(g, d.l, d.h));
        } else {
            ++infeasible;
            EXPECT_FALSE(d.conflict.empty());
        }
    }
    EXPECT_GT(feasible, 5);
    EXPECT_GT(infeasible, 2);
}

TEST(DepthCsp, RulesMeanWhatTheThesisSays) {
    LayoutGraph g;
    g.nodes = 3;
    g.inclusions = {{0, 1, EdgeKind::H}};
    g.layerings = {{1, 2, EdgeKind::H}};
    std::vector<std::string> names{"a", "b", "c"};
    DepthLayout d = solve_depths(g, names);
    ASSERT_TRUE(d.feasible);
    EXPECT_LT(d.l[0], d.l[1]);
    EXPECT_GT(d.h[0], d.h[1]);
    EXPECT_TRUE(d.l[2] == d.h[1] + 1 || d.l[1] == d.h[2] + 1);
    EXPECT_EQ(d.total, 3 + 1 + 1);
    EXPECT_EQ(*std::min_element(d.l.begin(), d.l.end()), 0);
}

// The axle rule (crankshaft.h): a part held by the chassis needs a neighbouring layer free of the
// parts crossing its axle. B adjacent (by hinge) to A and to C, A and C apart: B's neighbours are
// always A and C, so no chassis layer can reach B's axle.
TEST(DepthCsp, AxleRuleNamesAnUnreachableAxle) {
    LayoutGraph g;
    g.nodes = 4;
    g.chassis = 0;
    g.layerings = {{1, 2, EdgeKind::H}, {2, 3, EdgeKind::H}, {1, 3, EdgeKind::O}};
    const std::vector<std::string> names{"chassis", "A", "B", "C"};
    DepthLayout free = solve_depths(g, names);
    ASSERT_TRUE(free.feasible);
    CspParams p;
    p.axle_holds = {{2, {1, 3}}};
    DepthLayout held = solve_depths(g, names, p);
    EXPECT_FALSE(held.feasible);
    bool named = false;
    for (const std::string& r : held.conflict_rules) named |= r.find("B needs a chassis layer") == 0;
    EXPECT_TRUE(named);
}

// Three parts layered by overlap have free layers between them: every axle is reachable at the
// same optimum, and the solution leaves a coverer-free layer next to each part.
TEST(DepthCsp, AxleRuleKeepsTheOptimumWhenLayersAreFree) {
    LayoutGraph g;
    g.nodes = 4;
    g.chassis = 0;
    g.layerings = {{1, 2, EdgeKind::O}, {2, 3, EdgeKind::O}, {1, 3, EdgeKind::O}};
    const std::vector<std::string> names{"chassis", "A", "B", "C"};
    CspParams p;
    p.axle_holds = {{1, {2, 3}}, {2, {1, 3}}, {3, {1, 2}}};
    DepthLayout a = solve_depths(g, names), b = solve_depths(g, names, p);
    ASSERT_TRUE(b.feasible);
    EXPECT_TRUE(b.optimal);
    EXPECT_EQ(b.total, a.total);
    for (const AxleRule& r : p.axle_holds) {
        auto occupied = [&](int layer) {
            for (int v : r.coverers)
                if (b.l[v] <= layer && layer <= b.h[v]) return true;
            return false;
        };
        EXPECT_TRUE(!occupied(b.l[r.node] - 1) || !occupied(b.h[r.node] + 1)) << names[r.node];
    }
}
