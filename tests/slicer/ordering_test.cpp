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

double loop_distance(const Path& p, Vec2 q) {
    double d = std::numeric_limits<double>::max();
    for (const Vec2& v : p) d = std::min(d, distance(v, q));
    return d;
}

// 200 squares scattered at random, two loops each: every island printed is the nearest of
// those left to where the previous one ended, and its loops go inner first.
TEST(OrderLayer, ManyIslandsNearestFirst) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 190);
    Layer layer;
    std::vector<Vec2> centres;
    for (int k = 0; k < 200; ++k) {
        centres.push_back({u(rng), u(rng)});
        layer.paths.push_back(square_loop(centres.back(), 1.0, k, 0));
        layer.paths.push_back(square_loop(centres.back(), 0.6, k, 1));
    }
    PrintSettings s;
    OrderState st;
    order_layer(layer, s, st);
    ASSERT_EQ(layer.paths.size(), 400u);
    std::vector<char> done(200, 0);
    Vec2 pos{0, 0};
    for (size_t k = 0; k < 400; k += 2) {
        EXPECT_EQ(layer.paths[k].depth, 1);
        const ExtrusionPath& outer = layer.paths[k + 1];
        ASSERT_EQ(outer.depth, 0);
        int isl = outer.island;
        double mine = loop_distance(outer.polyline, pos);
        for (int j = 0; j < 200; ++j) {
            if (done[j] || j == isl) continue;
            EXPECT_LE(mine, loop_distance(square_loop(centres[j], 1.0, j, 0).polyline, pos));
        }
        done[isl] = 1;
        pos = outer.polyline.front();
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
