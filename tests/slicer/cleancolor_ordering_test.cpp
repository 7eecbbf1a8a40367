// Clean Color stages without navigation: ordering (thesis 1.4.3), rampart (1.3), azimuth (1.2),
// refill (1.4.5) and seams (1.6).
#include <gtest/gtest.h>

#include <cmath>

#include "slicer/cleancolor/azimuth.h"
#include "slicer/cleancolor/inclusion_tree.h"
#include "slicer/cleancolor/rampart.h"
#include "slicer/cleancolor/refill.h"
#include "slicer/cleancolor/seams.h"

using namespace fab;
using namespace fab::cleancolor;

namespace {

Stroke ring(Vec2 a, Vec2 b, int extruder = 0) {
    Stroke s;
    s.points = rectangle(a, b);
    s.closed = true;
    s.extruder = extruder;
    return s;
}

// Open zigzag of `rows` horizontal lines between x0 and x1 starting at y0, 1 mm apart.
Stroke zigzag(double x0, double x1, double y0, int rows) {
    Stroke s;
    s.closed = false;
    s.role = Role::Infill;
    for (int r = 0; r < rows; ++r) {
        double y = y0 + r;
        if (r % 2 == 0)
            s.points.insert(s.points.end(), {{x0, y}, {x1, y}});
        else
            s.points.insert(s.points.end(), {{x1, y}, {x0, y}});
    }
    return s;
}

}  // namespace

// Thesis Figure 1.10: A encloses zone Z1 holding B, C, F0, F1; B encloses D which encloses F2.
// Children are printed by decreasing length, the tree in post-order: F0,F1,F2,D,B,C,A.
TEST(CleanColorOrdering, ThesisFigure110Example) {
    std::vector<Stroke> s(7);
    s[0] = ring({0, 0}, {40, 40});    // A (160 mm)
    s[1] = ring({2, 2}, {22, 22});    // B (80 mm)
    s[2] = ring({25, 30}, {30, 35});  // C (20 mm)
    s[3] = ring({5, 5}, {19, 19});    // D (56 mm)
    s[4] = zigzag(24, 38, 2, 9);      // F0 (9 x 14 + 8 = 134 mm)
    s[5] = zigzag(24, 38, 12, 7);     // F1 (7 x 14 + 6 = 104 mm)
    s[6] = zigzag(8, 16, 8, 3);       // F2, inside D
    InclusionTree t = inclusion_tree(s);
    const std::vector<int> expected = {4, 5, 6, 3, 1, 2, 0};
    EXPECT_EQ(t.order, expected);
    // The root zone has exactly one child: A.
    ASSERT_EQ(t.nodes[0].children.size(), 1u);
    EXPECT_EQ(t.nodes[t.nodes[0].children[0]].stroke, 0);
}

TEST(CleanColorOrdering, ShorterInfillGoesAfterLongerPaths) {
    // Same layout with F0 made short: B's branch now comes first among Z1's children.
    std::vector<Stroke> s = {ring({0, 0}, {40, 40}), ring({2, 2}, {22, 22}), zigzag(26, 30, 26, 1)};
    InclusionTree t = inclusion_tree(s);
    EXPECT_EQ(t.order, (std::vector<int>{1, 2, 0}));
}

TEST(CleanColorOrdering, SideBySidePartsAreSiblingsOfTheRoot) {
    std::vector<Stroke> s = {ring({0, 0}, {5, 5}), ring({10, 0}, {30, 5}), ring({1, 1}, {4, 4})};
    InclusionTree t = inclusion_tree(s);
    EXPECT_EQ(t.nodes[0].children.size(), 2u);
    EXPECT_EQ(t.order, (std::vector<int>{1, 2, 0}));  // longer part first, inner before outer
}

TEST(CleanColorRampart, WallsOfASquarePart) {
    ColorLayer l;
    l.regions = {{rectangle({0, 0}, {20, 20})}, {}};
    Rampart r = rampart({l});
    ASSERT_EQ(r.inner_wall.size(), 1u);
    ASSERT_EQ(r.outer_wall.size(), 1u);
    // Offset of a 20 mm square by d with round corners: 400 + 80 d + π d².
    auto expected = [](double d) { return 400 + 80 * d + kPi * d * d; };
    // Round joins are polygons inside the arcs, the walls within the resolution of them: less
    // area than the exact offset by at most the resolution times the rounded length (2π d, and
    // what a chord takes of the straight sides: the resolution times the perimeter, safely).
    const double res = RampartParams{}.resolution;
    for (auto [rings, d] :
         {std::pair{&r.inner_wall, 2.0}, {&r.outer_wall, 6.0}, {&r.channel, 4.0}}) {
        EXPECT_LE(area(*rings), expected(d) + 1e-6) << d;
        EXPECT_GE(area(*rings), expected(d) - res * (80 + 2 * kPi * d)) << d;
        EXPECT_LE(perimeter((*rings)[0]), 80 + 2 * kPi * d + 1e-6) << d;
        EXPECT_GT(perimeter((*rings)[0]), 80 + 2 * kPi * d - 0.05) << d;  // measured 0.03-0.04
    }
}

// A silhouette of 3600 vertices (the union of a mesh's layer outlines has thousands) gives walls
// of a few dozen, every point within the resolution of the exact offset circle: each vertex is a
// G-code move at 120 mm/s.
TEST(CleanColorRampart, WallsAreNoFinerThanTheResolution) {
    Path fine;
    for (int k = 0; k < 3600; ++k)
        fine.push_back({10 * std::cos(k * kPi / 1800), 10 * std::sin(k * kPi / 1800)});
    const Rampart r = rampart_from_silhouette({fine});
    const double res = RampartParams{}.resolution;
    ASSERT_EQ(r.inner_wall.size(), 1u);
    const Path& ring = r.inner_wall[0];
    EXPECT_LT(ring.size(), 100u);  // the fewest within 0.02 mm of a 12 mm circle: 55
    EXPECT_GT(ring.size(), 40u);
    for (size_t k = 0; k < ring.size(); ++k) {
        const Vec2 a = ring[k], b = ring[(k + 1) % ring.size()];
        EXPECT_NEAR(norm(a), 12, 0.006);  // vertices on the (tessellated) arc
        EXPECT_GT(norm((a + b) * 0.5), 12 - res - 0.006);
    }
}

TEST(CleanColorRampart, HolesOfTheSilhouetteAreRemoved) {
    ColorLayer a, b;
    Path hole = reversed(rectangle({5, 5}, {15, 15}));
    a.regions = {{rectangle({0, 0}, {20, 20}), hole}, {}};
    b.regions = {{}, {rectangle({30, 0}, {31, 1})}};  // another layer, another colour, far away
    Paths sil = silhouette({a, b});
    EXPECT_EQ(sil.size(), 2u);
    EXPECT_NEAR(area(sil), 401, 1e-6);
}

namespace {

double path_length(const Path& p, bool closed) {
    double len = 0;
    for (size_t k = 1; k < p.size(); ++k) len += distance(p[k - 1], p[k]);
    if (closed && p.size() > 2) len += distance(p.back(), p.front());
    return len;
}

// Length of the idle nozzles' ghosts inside the silhouette while the strokes are printed.
double ghost_over_part(const std::vector<Stroke>& strokes, const std::vector<Vec2>& off,
                       const Paths& sil) {
    double over = 0;
    for (const Stroke& s : strokes) {
        Path pts = s.points;
        if (s.closed) pts.push_back(pts.front());
        for (size_t k = 1; k < pts.size(); ++k) {
            const int steps = std::max(1, int(std::ceil(distance(pts[k - 1], pts[k]) / 0.05)));
            for (int t = 0; t < steps; ++t) {
                Vec2 q = pts[k - 1] + (pts[k] - pts[k - 1]) * ((t + 0.5) / steps);
                for (int i = 0; i < int(off.size()); ++i)
                    if (i != s.extruder && point_in_paths(q + off[i] - off[s.extruder], sil))
                        over += distance(pts[k - 1], pts[k]) / steps;
            }
        }
    }
    return over;
}

// The thesis's rampart: the inner wall whole by extruder 0, the outer one by extruder 1.
std::vector<Stroke> whole_walls(const Rampart& r) {
    std::vector<Stroke> whole;
    for (int k = 0; k < 2; ++k) {
        Stroke st;
        st.points = (k ? r.outer_wall : r.inner_wall)[0];
        st.extruder = k;
        whole.push_back(st);
    }
    return whole;
}

}  // namespace

TEST(CleanColorRampart, SmallPartEachNozzlePrintsTheHalfOnTheSideOfTheOtherOne) {
    ColorLayer l;
    l.regions = {{rectangle({0, 0}, {20, 20})}, {}};
    Rampart r = rampart({l});
    const std::vector<Vec2> off{{0, 0}, {33, 0}};
    std::vector<Stroke> s = rampart_strokes(r, off);
    // Extruder 0 (the other nozzle idles at +33) the right halves of both walls, extruder 1 the
    // left halves, extruder 0 first.
    ASSERT_EQ(s.size(), 4u);
    for (size_t k = 0; k < s.size(); ++k) {
        EXPECT_EQ(s[k].extruder, k < 2 ? 0 : 1);
        EXPECT_FALSE(s[k].closed);
        EXPECT_EQ(s[k].role, Role::Rampart);
        for (Vec2 q : s[k].points) EXPECT_TRUE(k < 2 ? q.x >= 9.5 : q.x <= 10.5) << q.x;
    }
    // The pieces cover both walls exactly.
    const double walls = path_length(r.inner_wall[0], true) + path_length(r.outer_wall[0], true);
    double pieces = 0;
    for (const Stroke& st : s) pieces += path_length(st.points, false);
    EXPECT_NEAR(pieces, walls, 0.05);
    EXPECT_EQ(ghost_over_part(s, off, r.silhouette), 0);
}

// Convex parts larger than the offset, any offset direction (seeded): no idle nozzle over the
// part while the rampart is printed, where printing each wall whole with one extruder (the
// thesis's rule) passes over it.
TEST(CleanColorRampart, OnConvexPartsNoGhostOfTheRampartCrossesThePart) {
    unsigned seed = 12345;
    auto rnd = [&] { return (seed = seed * 1103515245u + 12345u) / double(1u << 31) / 2; };
    for (int c = 0; c < 40; ++c) {
        const double w = 10 + 60 * rnd(), h = 10 + 60 * rnd(), turn = kPi * rnd();
        Path part = rectangle({-w / 2, -h / 2}, {w / 2, h / 2});
        if (c % 2) part = douglas_peucker(offset({part}, 5, JoinType::Round)[0], 0.01);
        for (Vec2& q : part)
            q = {q.x * std::cos(turn) - q.y * std::sin(turn),
                 q.x * std::sin(turn) + q.y * std::cos(turn)};
        const double a = 2 * kPi * rnd(), d = 15 + 25 * rnd();
        const std::vector<Vec2> off{{0, 0}, {d * std::cos(a), d * std::sin(a)}};
        ColorLayer l;
        l.regions = {{part}, {}};
        Rampart r = rampart({l});
        const std::vector<Stroke> s = rampart_strokes(r, off);
        EXPECT_LT(ghost_over_part(s, off, r.silhouette), 0.5) << "case " << c;
        if (std::min(w, h) > d + 2) {
            EXPECT_GT(ghost_over_part(whole_walls(r), off, r.silhouette), 1) << "case " << c;
        }
    }
}

// An L whose notch faces the other nozzle: less of the ghosts over it than with whole walls.
TEST(CleanColorRampart, OnANonConvexPartTheGhostsCrossLessThanWithWholeWalls) {
    ColorLayer l;
    l.regions = {{unite({rectangle({0, 0}, {60, 15})}, {rectangle({0, 0}, {15, 60})})[0]}, {}};
    Rampart r = rampart({l});
    const std::vector<Vec2> off{{0, 0}, {33, 0}};
    const double split = ghost_over_part(rampart_strokes(r, off), off, r.silhouette);
    const double plain = ghost_over_part(whole_walls(r), off, r.silhouette);
    EXPECT_LT(split, 0.5 * plain) << split << " vs " << plain;
}

namespace {

// A bar along X in colour 0 and a small far square in colour 1, `layers` layers of 0.2 mm.
std::vector<ColorLayer> bar_layers(Vec2 shift, int layers = 5) {
    std::vector<ColorLayer> out;
    for (int k = 0; k < layers; ++k) {
        ColorLayer l;
        l.z = 0.2 * (k + 1);
        l.height = 0.2;
        l.regions = {translate({rectangle({0, 0}, {30, 2})}, shift),
                     translate({rectangle({0, 40}, {1, 41})}, shift)};
        out.push_back(l);
    }
    return out;
}

}  // namespace

TEST(CleanColorAzimuth, PicksTheAngleThatMinimisesInterference) {
    std::vector<Vec2> off = {{0, 0}, {10, 0}};
    AzimuthResult r = optimize_azimuth(bar_layers({0, 0}), off);
    ASSERT_EQ(r.volumes.size(), 36u);
    // At 0° the idle nozzle's ghost of the bar overlaps 20 x 2 mm of it, on 5 layers of 0.2 mm.
    EXPECT_NEAR(r.volume_at_zero, 20 * 2 * 0.2 * 5, 0.5);
    // Turned by θ the ghost is the bar shifted (10 cos θ, -10 sin θ) in its own frame: overlap
    // (30 - 10 cos θ)(2 - 10 sin θ) while 10 sin θ < 2, i.e. up to 11.5°. At 10°: 5.2 mm² a layer.
    const double s10 = 10 * std::sin(deg2rad(10)), c10 = 10 * std::cos(deg2rad(10));
    EXPECT_NEAR(r.volumes[1], (30 - c10) * (2 - s10) * 0.2 * 5, 0.4);
    // From 20° on the ghost misses the bar: the first angle without interference is chosen.
    EXPECT_EQ(r.best_deg, 20);
    EXPECT_NEAR(r.volume_best, 0, 1e-9);
    EXPECT_NEAR(r.volumes[9], 0, 1e-9);                  // 90°
    EXPECT_NEAR(r.volumes[18], r.volume_at_zero, 1e-9);  // 180°: the same picture mirrored
}

TEST(CleanColorAzimuth, InterferenceIsInvariantUnderTranslation) {
    std::vector<Vec2> off = {{0, 0}, {10, 0}};
    for (double a : {0.0, 30.0, 130.0}) {
        double v0 = interference_volume(bar_layers({0, 0}), off, a);
        double v1 = interference_volume(bar_layers({123.4, -56.7}), off, a);
        EXPECT_NEAR(v0, v1, 1e-6 + 1e-6 * v0) << a;
    }
}

TEST(CleanColorAzimuth, ThreeColoursCountAGhostOnceOverEveryOtherColour) {
    // Strips y in [0, 1]: colour 0 on x in [0, 2], 1 on [2, 3], 2 on [3, 5]; nozzle 2 one mm to
    // the right of nozzle 0, nozzle 1 three mm away in Y (its ghosts miss every strip).
    ColorLayer l;
    l.z = l.height = 0.2;
    l.regions = {
        {rectangle({0, 0}, {2, 1})}, {rectangle({2, 0}, {3, 1})}, {rectangle({3, 0}, {5, 1})}};
    const std::vector<Vec2> off = {{0, 0}, {0, 3}, {1, 0}};
    // While 0 prints, idle nozzle 2 is over [1, 3]: colours 0 and 1 there, neither its own,
    // 2 mm² counted once; while 2 prints, idle nozzle 0 is over [2, 4]: colours 1 and 2, 2 mm².
    // Pixel centres (0.2 mm, 0.1 off the integers) fall clear of every edge: exact counts.
    EXPECT_NEAR(interference_volume({l}, off, 0), (2 + 2) * 0.2, 1e-9);
    // Nozzle 1 beside nozzle 2 instead: while 1 prints, nozzle 2 over [3, 4] is over its own
    // colour only (nothing), and while 2 prints, nozzle 1 over [2, 4] is over colour 2 on [3, 4].
    const std::vector<Vec2> near = {{0, 3}, {0, 0}, {1, 0}};
    EXPECT_NEAR(interference_volume({l}, near, 0), 1 * 0.2, 1e-9);
}

TEST(CleanColorRefill, SpeedFormulaOfTheThesis) {
    RefillParams p;  // v = 2 mm³, e = 2 mm/s, f = 1.75 mm
    // s = L e π f² / (4 v)
    EXPECT_NEAR(refill_speed(20, p), 20 * 2 * kPi * 1.75 * 1.75 / 8, 1e-9);
    EXPECT_NEAR(refill_speed(20, p), 48.106, 1e-3);
    EXPECT_NEAR(refill_speed(40, p), 96.211, 1e-3);
    EXPECT_EQ(refill_speed(100, p), 120);  // capped
    EXPECT_NEAR(refill_filament(p), 2 / (kPi * 1.75 * 1.75 / 4), 1e-12);
}

TEST(CleanColorRefill, TravelInsideTheChannelBecomesARefill) {
    GridFrame f{{-10, -10}, 0.1, 300, 200};
    Bitmap channel = rasterize({rectangle({0, 0}, {100, 1})}, f);  // a strip 0 <= x <= 100
    Path travel;
    for (int k = 0; k <= 30; ++k) travel.push_back({-5 + k * 0.5, 0.5});  // x from -5 to 10
    RefillParams p;
    std::vector<Move> m = split_refills(travel, 0, channel, {{0, 0}}, p);
    ASSERT_EQ(m.size(), 2u);
    EXPECT_TRUE(m[0].travel);
    EXPECT_FALSE(m[1].travel);
    EXPECT_EQ(m[1].role, Role::Refill);
    EXPECT_NEAR(m[1].points.front().x, 0, 0.51);
    const double len = m[1].points.back().x - m[1].points.front().x;
    EXPECT_NEAR(m[1].speed, refill_speed(len, p), 1e-9);
    // ~10 mm of channel: a little under v (the bead would be wider than max_width).
    EXPECT_NEAR(m[1].filament_mm, refill_volume(len, p) / (kPi * 1.75 * 1.75 / 4), 1e-9);
    EXPECT_GT(m[1].filament_mm, 0.9 * refill_filament(p));
}

TEST(CleanColorRefill, ShortPiecesPushLessThanAWideBead) {
    RefillParams p;  // max_width 1 mm at h = 0.2: 0.8 · 0.2 + π/4 · 0.04 = 0.1914 mm³/mm
    const double area = 0.8 * 0.2 + kPi / 4 * 0.04;
    EXPECT_NEAR(refill_volume(1, p), area, 1e-12);  // not 2 mm³ over 1 mm (10 mm wide)
    EXPECT_NEAR(refill_volume(5, p), 5 * area, 1e-12);
    EXPECT_EQ(refill_volume(20, p), 2.0);  // long pieces: the thesis's v
    // The speed follows from the volume pushed: same e, so the same bead, on every short piece.
    EXPECT_NEAR(refill_speed(1, p), refill_speed(5, p), 1e-9);
    EXPECT_NEAR(refill_speed(1, p), 2 * kPi * 1.75 * 1.75 / (4 * area), 1e-9);
}

TEST(CleanColorSeams, ConcaveCornerOfAnLShape) {
    // L shape, counter-clockwise: the only concave (reflex) corner is (10, 10).
    Path l = {{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};
    EXPECT_EQ(seam_vertex(l, true), 3);
    // Rotated start and reversed orientation (a hole-like ring with material on the right).
    Path r = reversed(l);
    EXPECT_EQ(r[seam_vertex(r, false)], (Vec2{10, 10}));
    // Material on the other side: the L's outer corners become concave; (10,10) is now convex.
    EXPECT_NE(l[seam_vertex(l, false)], (Vec2{10, 10}));
    EXPECT_TRUE(material_on_left(l, {l}));
    EXPECT_FALSE(material_on_left(r, {l}));
}

TEST(CleanColorSeams, ASquareHasNoConcaveCornerButConvexOnesBeatStraightSides) {
    Path sq = rectangle({0, 0}, {10, 10});
    std::vector<double> c = seam_costs(sq, true);
    for (double v : c) EXPECT_LT(v, 1.0);  // every vertex is a corner
    Path circle_ring = circle({0, 0}, 10, 360);
    for (double v : seam_costs(circle_ring, true)) EXPECT_EQ(v, 1.0);  // smooth: no corner
}
