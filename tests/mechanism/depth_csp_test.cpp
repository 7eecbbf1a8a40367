// The depth CSP against brute force on small random rule sets, and each rule's meaning.
#include "mechanism/depth_csp.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <set>

#include "core/progress.h"

using namespace fab::mechanism;

namespace {

bool satisfied(const LayoutGraph& g, const std::vector<int>& l, const std::vector<int>& h) {
    for (const Inclusion& i : g.inclusions)
        if (!(l[i.outer] < l[i.inner] && h[i.outer] > h[i.inner])) return false;
    for (const Layering& y : g.layerings) {
        int a = y.a, b = y.b;
        bool ok = y.kind == EdgeKind::H ? (l[a] == h[b] + 1 || l[b] == h[a] + 1)
                                        : (l[a] > h[b] + 1 || l[b] > h[a] + 1);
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
                if (r == 0)
                    g.inclusions.push_back({a, b, EdgeKind::O});
                else if (r == 1)
                    g.inclusions.push_back({b, a, EdgeKind::H});
                else if (r == 2)
                    g.layerings.push_back({a, b, EdgeKind::O});
                else if (r == 3)
                    g.layerings.push_back({a, b, EdgeKind::H});
                else if (r == 4)
                    g.interactions.push_back({a, b});
            }
        std::vector<std::string> names{"a", "b", "c", "d"};
        DepthLayout d = solve_depths(g, names);
        int expect = brute_force(g);
        ASSERT_FALSE(d.timed_out);
        ASSERT_EQ(d.keeps_rules, expect >= 0) << "trial " << trial;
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
    ASSERT_TRUE(d.keeps_rules);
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
    ASSERT_TRUE(free.keeps_rules);
    CspParams p;
    p.axle_holds = {{2, {1, 3}}};
    DepthLayout held = solve_depths(g, names, p);
    EXPECT_FALSE(held.keeps_rules);
    bool named = false;
    for (const std::string& r : held.conflict_rules)
        named |= r.find("B needs a chassis layer") == 0;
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
    ASSERT_TRUE(b.keeps_rules);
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

namespace {

// Every rule of g, and the chassis around every part.
bool keeps_everything(const LayoutGraph& g, const DepthLayout& d) {
    if (static_cast<int>(d.l.size()) != g.nodes || !satisfied(g, d.l, d.h)) return false;
    for (int v = 0; v < g.nodes; ++v) {
        if (d.l[v] > d.h[v] || d.l[v] < 0) return false;
        if (g.chassis >= 0 && v != g.chassis &&
            !(d.l[g.chassis] < d.l[v] && d.h[g.chassis] > d.h[v]))
            return false;
    }
    int total = 0;
    for (int v = 0; v < g.nodes; ++v) total += d.h[v] - d.l[v] + 1;
    return total == d.total;
}

// Random rules among nodes [first, first + n).
void random_rules(LayoutGraph& g, int first, int n, std::mt19937& rng) {
    for (int a = first; a < first + n; ++a)
        for (int b = a + 1; b < first + n; ++b) {
            const int r = static_cast<int>(rng() % 7);
            if (r == 0)
                g.inclusions.push_back({a, b, EdgeKind::O});
            else if (r == 1)
                g.inclusions.push_back({b, a, EdgeKind::H});
            else if (r == 2)
                g.layerings.push_back({a, b, EdgeKind::O});
            else if (r == 3)
                g.layerings.push_back({a, b, EdgeKind::H});
            else if (r == 4)
                g.interactions.push_back({a, b});
        }
}

// Rules read off a random layout of n parts (chassis node 0 around them): every pair whose
// intervals nest, touch, share an end or lie apart gets the rule that layout keeps, at random.
LayoutGraph planted(int n, std::mt19937& rng, DepthLayout& layout) {
    LayoutGraph g;
    g.nodes = n + 1;
    g.chassis = 0;
    std::vector<int> l(n + 1), h(n + 1);
    const int depth = n / 2 + 3;
    for (int v = 1; v <= n; ++v) {
        l[v] = 1 + static_cast<int>(rng() % depth);
        h[v] = l[v] + (rng() % 3 == 0 ? 2 : 0);
    }
    l[0] = 0, h[0] = depth + 3;  // the chassis
    layout.l = l, layout.h = h, layout.total = 0;
    for (int v = 0; v <= n; ++v) layout.total += h[v] - l[v] + 1;
    for (int a = 1; a <= n; ++a)
        for (int b = 1; b <= n; ++b) {
            // Sparse, as mechanisms are (about 3 rules a part): several components.
            if (a >= b || static_cast<int>(rng() % static_cast<unsigned>(n)) >= 3) continue;
            if (l[a] < l[b] && h[a] > h[b])
                g.inclusions.push_back({a, b, EdgeKind::H});
            else if (l[b] < l[a] && h[b] > h[a])
                g.inclusions.push_back({b, a, EdgeKind::O});
            else if (l[a] == h[b] + 1 || l[b] == h[a] + 1)
                g.layerings.push_back({a, b, EdgeKind::H});
            else if (l[a] > h[b] + 1 || l[b] > h[a] + 1)
                g.layerings.push_back({a, b, EdgeKind::O});
            else if (l[a] == l[b] || l[a] == h[b] || h[a] == l[b] || h[a] == h[b])
                g.interactions.push_back({a, b});
        }
    return g;
}

}  // namespace

// Components share no rule, so solving them apart (the chassis placed around them, its height
// traded against theirs) gives the optimum of the whole model, on random multi-component rule
// sets with and without a chassis.
TEST(DepthCsp, ComponentsApartGiveTheWholesOptimum) {
    std::mt19937 rng(11);
    int compared = 0, split = 0;
    for (int trial = 0; trial < 40; ++trial) {
        LayoutGraph g;
        const bool chassis = trial % 2;
        const int comps = 2 + trial % 2, size = 3;
        g.nodes = comps * size + (chassis ? 1 : 0);
        g.chassis = chassis ? comps * size : -1;
        for (int c = 0; c < comps; ++c) random_rules(g, c * size, size, rng);
        std::vector<std::string> names;
        for (int v = 0; v < g.nodes; ++v) names.push_back(std::to_string(v));
        CspParams apart, whole;
        apart.explain_seconds = whole.explain_seconds = 0.01;
        whole.split_components = false;
        DepthLayout a = solve_depths(g, names, apart), b = solve_depths(g, names, whole);
        ASSERT_TRUE(a.feasible && b.feasible);
        EXPECT_EQ(b.components, 1);
        split += a.components > 1;
        if (!a.keeps_rules || !b.keeps_rules) {
            EXPECT_EQ(a.keeps_rules, b.keeps_rules) << "trial " << trial;
            continue;
        }
        EXPECT_TRUE(keeps_everything(g, a)) << "trial " << trial;
        EXPECT_TRUE(keeps_everything(g, b)) << "trial " << trial;
        ASSERT_TRUE(a.optimal && b.optimal) << "trial " << trial;
        EXPECT_EQ(a.total, b.total) << "trial " << trial << (chassis ? " (chassis)" : "");
        EXPECT_EQ(a.status(), "optimal");
        ++compared;
    }
    EXPECT_GT(compared, 10);
    EXPECT_GT(split, 20);
}

// Rule sets read off random 30-part layouts: the layout found keeps every rule, is no worse than
// the planted one when proven optimal, reports a lower bound below it, and is the same on a rerun;
// all within seconds.
TEST(DepthCsp, PlantedLayoutsAreFoundAndKept) {
    std::mt19937 rng(5);
    for (int trial = 0; trial < 4; ++trial) {
        DepthLayout p;
        LayoutGraph g = planted(30, rng, p);
        ASSERT_TRUE(keeps_everything(g, p));
        std::vector<std::string> names;
        for (int v = 0; v < g.nodes; ++v) names.push_back(std::to_string(v));
        fab::Stopwatch sw;
        DepthLayout d = solve_depths(g, names), again = solve_depths(g, names);
        EXPECT_LT(sw.seconds(), 10.0);
        ASSERT_TRUE(d.keeps_rules) << "trial " << trial;
        EXPECT_TRUE(keeps_everything(g, d)) << "trial " << trial;
        EXPECT_LE(d.lower_bound, d.total);
        if (d.optimal) {
            EXPECT_LE(d.total, p.total) << "trial " << trial;
        }
        EXPECT_GT(d.components, 1);
        if (!d.timed_out) {
            EXPECT_EQ(d.l, again.l);
            EXPECT_EQ(d.h, again.h);
        }
    }
}

namespace {

// The rules the orientation gave a 62-bar scissor lift rocked by its first hinge (generated
// scissor_lift seed 1000): each cell's bars nested at their middle pin, the bars pinned at the
// cell ends layered next to each other, and every other pair (all overlap as the lift folds)
// layered apart. No layout keeps them all: an end pin asks its bars to be neighbours while each
// sits inside or beside its cell partner.
LayoutGraph scissor_lift_rules(int cells, bool end_pins) {
    LayoutGraph g;
    g.nodes = 2 * cells;
    std::set<std::pair<int, int>> ruled;
    auto rule = [&](int a, int b) { return ruled.insert({std::min(a, b), std::max(a, b)}).second; };
    for (int c = 0; c < cells; ++c) {
        g.inclusions.push_back({2 * c, 2 * c + 1, EdgeKind::H});  // up ⊃ down
        rule(2 * c, 2 * c + 1);
        if (c > 0 && end_pins) {
            g.layerings.push_back({2 * c, 2 * c - 1, EdgeKind::H});      // up_c, down_{c−1}
            g.layerings.push_back({2 * c + 1, 2 * c - 2, EdgeKind::H});  // down_c, up_{c−1}
            rule(2 * c, 2 * c - 1), rule(2 * c + 1, 2 * c - 2);
        }
    }
    for (int a = 0; a < g.nodes; ++a)
        for (int b = a + 1; b < g.nodes; ++b)
            if (rule(a, b)) g.layerings.push_back({a, b, EdgeKind::O});
    return g;
}

}  // namespace

// 62 parts and 1891 rules: an answer within the time limit either way, keeping every rule when
// some layout does (end pins left out), one layer per part when none does.
TEST(DepthCsp, SixtyTwoPartsReturnWithinTheTimeLimit) {
    CspParams p;
    p.seconds = 3;
    for (bool end_pins : {false, true}) {
        LayoutGraph g = scissor_lift_rules(31, end_pins);
        std::vector<std::string> names;
        for (int v = 0; v < g.nodes; ++v) names.push_back(std::to_string(v));
        fab::Stopwatch sw;
        DepthLayout d = solve_depths(g, names, p);
        EXPECT_LT(sw.seconds(), p.seconds + p.explain_seconds + 2.0);
        ASSERT_TRUE(d.feasible);
        ASSERT_EQ(static_cast<int>(d.l.size()), g.nodes);
        EXPECT_LE(d.lower_bound, d.total);
        if (end_pins) {
            EXPECT_EQ(d.status(), "fallback");
            EXPECT_FALSE(d.conflict_rules.empty());
            for (int v = 0; v < g.nodes; ++v) EXPECT_EQ(d.l[v], d.h[v]);
        } else {
            EXPECT_TRUE(d.keeps_rules);
            EXPECT_TRUE(keeps_everything(g, d));
            // 31 nested pairs, each 3 + 1 layers: Σ|I| = 124 at best.
            EXPECT_GE(d.total, 124);
            EXPECT_EQ(d.lower_bound, 124);
        }
    }
}
