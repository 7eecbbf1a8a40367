// Path ordering: the grid's nearest points against a scan of all points (seeded sets with
// clusters, duplicates, lines and removals), and order_layer's choices on layers of many
// islands and paths (nearest island next, nearest path next, seams aligned with the layer below).
#include "slicer/ordering.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "slicer/point_grid.h"

namespace fab::slicer {
namespace {

std::vector<Vec2> random_points(std::mt19937& rng, int kind, size_t n) {
    std::uniform_real_distribution<double> u(-50, 50);
    std::vector<Vec2> pts;
    for (size_t k = 0; k < n; ++k) {
        if (kind == 0) pts.push_back({u(rng), u(rng)});
        if (kind == 1) pts.push_back({u(rng) * 0.01 + (k % 3) * 40, u(rng) * 0.01});  // clusters
        if (kind == 2) pts.push_back({u(rng), 7.0});                                  // a line
        if (kind == 3) pts.push_back({std::round(u(rng) / 10), std::round(u(rng) / 10)});  // equals
    }
    return pts;
}

TEST(PointGrid, NearestIsTheScansNearestUnderRemovals) {
    std::mt19937 rng(7);
    for (int c = 0; c < 300; ++c) {
        size_t n = 1 + rng() % 400;
        std::vector<Vec2> pts = random_points(rng, c % 4, n);
        PointGrid grid(pts);
        std::vector<char> alive(n, 1);
        std::uniform_real_distribution<double> q(-80, 80);
        std::vector<size_t> cand;
        for (size_t step = 0; step < n; ++step) {
            Vec2 p{q(rng), q(rng)};
            double best = std::numeric_limits<double>::max();
            for (size_t k = 0; k < n; ++k)
                if (alive[k]) best = std::min(best, distance(p, pts[k]));
            grid.nearest_candidates(p, cand);
            ASSERT_FALSE(cand.empty());
            for (size_t k : cand) ASSERT_TRUE(alive[k]);
            for (size_t k : cand) EXPECT_NEAR(distance(p, pts[k]), best, 1e-9 * (1 + best));
            // every point at the least distance is offered
            size_t equal = 0;
            for (size_t k = 0; k < n; ++k) equal += alive[k] && distance(p, pts[k]) == best;
            ASSERT_GE(cand.size(), equal) << "case " << c;
            size_t gone = cand[rng() % cand.size()];
            grid.remove(gone);
            alive[gone] = 0;
        }
        EXPECT_TRUE(grid.empty());
        grid.nearest_candidates({0, 0}, cand);
        EXPECT_TRUE(cand.empty());
    }
}

ExtrusionPath square_loop(Vec2 c, double half, int island, int depth) {
    ExtrusionPath e;
    e.polyline = {{c.x - half, c.y - half},
                  {c.x + half, c.y - half},
                  {c.x + half, c.y + half},
                  {c.x - half, c.y + half}};
    e.closed = true;
    e.island = island;
    e.depth = depth;
    e.role = depth == 0 ? Role::ExternalPerimeter : Role::Perimeter;
    return e;
}

Vec2 highest(const Path& p) {
    Vec2 t = p.front();
    for (const Vec2& v : p)
        if (v.y > t.y || (v.y == t.y && v.x < t.x)) t = v;
    return t;
}

// 200 squares scattered at random, two loops each, in PrusaSlicer 2.5's island order: the
// highest island first, then each time the island whose highest point is nearest to the last
// one's; loops inner first; the same order wherever the nozzle starts.
TEST(OrderLayer, ManyIslandsChainedFromTheHighest) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 190);
    Layer layer;
    std::vector<Vec2> tops;
    for (int k = 0; k < 200; ++k) {
        Vec2 c{u(rng), u(rng)};
        layer.paths.push_back(square_loop(c, 1.0, k, 0));
        layer.paths.push_back(square_loop(c, 0.6, k, 1));
        tops.push_back(highest(layer.paths[layer.paths.size() - 2].polyline));
    }
    Layer again = layer;
    PrintSettings s;
    OrderState st, elsewhere;
    elsewhere.position = {150, 20};
    order_layer(layer, s, st);
    order_layer(again, s, elsewhere);
    ASSERT_EQ(layer.paths.size(), 400u);
    std::vector<char> done(200, 0);
    for (size_t k = 0; k < 400; k += 2) {
        EXPECT_EQ(layer.paths[k].depth, 1);
        ASSERT_EQ(layer.paths[k + 1].depth, 0);
        int isl = layer.paths[k + 1].island;
        EXPECT_EQ(again.paths[k + 1].island, isl);
        for (int j = 0; j < 200; ++j) {
            if (done[j] || j == isl) continue;
            if (k == 0)
                EXPECT_GE(tops[isl].y, tops[j].y);
            else
                EXPECT_LE(distance(tops[isl], tops[layer.paths[k - 1].island]),
                          distance(tops[j], tops[layer.paths[k - 1].island]));
        }
        done[isl] = 1;
    }
}

// 100 open lines in one island: each is entered at the end nearest to the previous one's end.
TEST(OrderLayer, ManyOpenPathsNearestEndFirst) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 100);
    Layer layer;
    for (int k = 0; k < 100; ++k) {
        ExtrusionPath e;
        e.polyline = {{u(rng), u(rng)}, {u(rng), u(rng)}};
        e.role = Role::InternalInfill;
        layer.paths.push_back(e);
    }
    std::vector<ExtrusionPath> all = layer.paths;
    PrintSettings s;
    OrderState st;
    order_layer(layer, s, st);
    ASSERT_EQ(layer.paths.size(), 100u);
    Vec2 pos{0, 0};
    std::vector<char> used(100, 0);
    for (const ExtrusionPath& e : layer.paths) {
        double mine = distance(pos, e.polyline.front());
        size_t which = 100;
        for (size_t j = 0; j < 100; ++j) {
            const Path& p = all[j].polyline;
            if ((p.front() == e.polyline.front() && p.back() == e.polyline.back()) ||
                (p.front() == e.polyline.back() && p.back() == e.polyline.front()))
                which = j;
        }
        ASSERT_LT(which, 100u);
        used[which] = 1;
        for (size_t j = 0; j < 100; ++j)
            if (!used[j]) {
                EXPECT_LE(mine, distance(pos, all[j].polyline.front()));
                EXPECT_LE(mine, distance(pos, all[j].polyline.back()));
            }
        pos = e.polyline.back();
    }
}

// Aligned seams: the same 300 islands (circles of 12 vertices, each rotated differently) on two
// layers; each loop of the second starts at the vertex nearest to its seam on the first.
TEST(OrderLayer, AlignedSeamsFollowTheLayerBelowOnManyLoops) {
    auto make = [] {
        Layer layer;
        for (int k = 0; k < 300; ++k) {
            ExtrusionPath e;
            Vec2 c{double(k % 20) * 9, double(k / 20) * 9};
            for (int v = 0; v < 12; ++v) {
                double a = 2 * M_PI * v / 12 + 0.1 * k;
                e.polyline.push_back({c.x + 3 * std::cos(a), c.y + 3 * std::sin(a)});
            }
            e.closed = true;
            e.island = k;
            layer.paths.push_back(e);
        }
        return layer;
    };
    PrintSettings s;
    s.seam_position = SeamPosition::Aligned;
    OrderState st;
    Layer a = make(), b = make();
    order_layer(a, s, st);
    std::vector<Vec2> first = st.previous_seams;
    b.index = 1;
    order_layer(b, s, st);
    std::map<int, Vec2> seam_of;
    for (const ExtrusionPath& e : a.paths) seam_of[e.island] = e.polyline.front();
    for (const ExtrusionPath& e : b.paths) EXPECT_EQ(e.polyline.front(), seam_of[e.island]);
    EXPECT_EQ(first.size(), 300u);
}

}  // namespace
}  // namespace fab::slicer
