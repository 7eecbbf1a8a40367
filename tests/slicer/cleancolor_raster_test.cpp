// The raster shortcuts of the navigation graph give exactly what the plain cell-by-cell code
// gives: the nearest-site transform (feature_transform.h: a row's candidates four cells at a
// time, sites carried along the row) the sites of the 8SSEDT passes, ties included; the pathway
// scan (pathway_scan.h) every cell that can get a node; the bead pixels (raster_util.h, inner
// pixels without a test) the pixels within half the width; an edge's priced cells the rounded line.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "slicer/cleancolor/feature_transform.h"
#include "slicer/cleancolor/pathway_scan.h"
#include "slicer/cleancolor/raster_util.h"

using namespace fab::cleancolor;

namespace {

// Cell by cell: forward (left, down-left, down, down-right, then from the right), backward
// (the cell's own, right, up-right, up, up-left, then from the left); strictly nearer wins.
std::vector<SiteXY> cell_by_cell(int w, int h, const std::vector<char>& site) {
    std::vector<SiteXY> near(std::size_t(w) * h);
    auto d2 = [](int i, int j, SiteXY s) {
        return s.x < 0 ? INT64_MAX
                       : std::int64_t(i - s.x) * (i - s.x) + std::int64_t(j - s.y) * (j - s.y);
    };
    auto at = [&](int i, int j) -> SiteXY& { return near[std::size_t(j) * w + i]; };
    auto relax = [&](int i, int j, int a, int c) {
        if (a < 0 || a >= w || c < 0 || c >= h) return;
        if (d2(i, j, at(a, c)) < d2(i, j, at(i, j))) at(i, j) = at(a, c);
    };
    for (int j = 0; j < h; ++j) {
        for (int i = 0; i < w; ++i) {
            at(i, j) = SiteXY{};
            if (site[std::size_t(j) * w + i]) {
                at(i, j) = {std::int16_t(i), std::int16_t(j)};
                continue;
            }
            relax(i, j, i - 1, j);
            relax(i, j, i - 1, j - 1);
            relax(i, j, i, j - 1);
            relax(i, j, i + 1, j - 1);
        }
        for (int i = w - 2; i >= 0; --i) relax(i, j, i + 1, j);
    }
    for (int j = h - 1; j >= 0; --j) {
        for (int i = w - 1; i >= 0; --i) {
            relax(i, j, i + 1, j);
            relax(i, j, i + 1, j + 1);
            relax(i, j, i, j + 1);
            relax(i, j, i - 1, j + 1);
        }
        for (int i = 1; i < w; ++i) relax(i, j, i - 1, j);
    }
    return near;
}

}  // namespace

TEST(CleanColorRaster, NearestSitesEqualTheCellByCellPasses) {
    unsigned x = 2024;
    auto next = [&] { return x = x * 1103515245u + 12345u, x >> 8; };
    int grids = 0;
    for (int w = 1; w <= 13; ++w)  // every width around the four-cell blocks
        for (int h : {1, 2, 7, 40})
            for (unsigned every : {3u, 40u, 400u, 100000u}) {
                std::vector<char> site(std::size_t(w) * h, 0);
                for (char& s : site) s = next() % every == 0;
                std::vector<SiteXY> near;
                nearest_sites(
                    w, h, [&](std::size_t k) { return site[k] != 0; }, near);
                const std::vector<SiteXY> want = cell_by_cell(w, h, site);
                for (std::size_t k = 0; k < want.size(); ++k) {
                    ASSERT_EQ(near[k].x, want[k].x) << w << "x" << h << " cell " << k;
                    ASSERT_EQ(near[k].y, want[k].y) << w << "x" << h << " cell " << k;
                }
                ++grids;
            }
    // A larger grid with rings of sites (ties between equidistant sites all over) and a few
    // lone ones, reused: the transform overwrites what the last call left.
    const int w = 301, h = 173;
    std::vector<char> site(std::size_t(w) * h, 0);
    for (int r : {9, 30, 55})
        for (int i = 0; i < w; ++i)
            for (int j = 0; j < h; ++j) {
                const int d = (i - 150) * (i - 150) + (j - 80) * (j - 80);
                if (d >= r * r && d < (r + 1) * (r + 1)) site[std::size_t(j) * w + i] = 1;
            }
    for (int k = 0; k < 25; ++k) site[next() % site.size()] = 1;
    std::vector<SiteXY> near(std::size_t(w) * h, SiteXY{3, 4});
    nearest_sites(
        w, h, [&](std::size_t k) { return site[k] != 0; }, near);
    const std::vector<SiteXY> want = cell_by_cell(w, h, site);
    int differ = 0;
    for (std::size_t k = 0; k < want.size(); ++k)
        differ += near[k].x != want[k].x || near[k].y != want[k].y;
    EXPECT_EQ(differ, 0);
    EXPECT_EQ(grids, 13 * 4 * 4);
}

// The pathway scan's quick test passes every cell that the full go-around and medial tests of
// the navigation graph accept, in increasing order (it may pass others: the caller decides).
TEST(CleanColorRaster, PathwayScanVisitsEveryCellThatCanGetANode) {
    const int w = 157, h = 93;
    unsigned x = 77;
    auto next = [&] { return x = x * 1103515245u + 12345u, x >> 8; };
    std::vector<char> site(std::size_t(w) * h, 0);
    for (int k = 0; k < 60; ++k) site[next() % site.size()] = 1;
    for (int i = 20; i < 130; ++i) site[std::size_t(40) * w + i] = 1;  // a row of sites
    std::vector<SiteXY> near;
    nearest_sites(
        w, h, [&](std::size_t k) { return site[k] != 0; }, near);
    auto dist = [&](int i, int j) -> std::int32_t {
        if (i < 0 || i >= w || j < 0 || j >= h) return kNoSiteDistance;
        const SiteXY s = near[std::size_t(j) * w + i];
        return s.x < 0 ? kNoSiteDistance : (i - s.x) * (i - s.x) + (j - s.y) * (j - s.y);
    };
    const std::int32_t r2 = 100, m2 = 9;
    std::vector<std::int32_t> rows[3];
    for (auto& r : rows) r.assign(std::size_t(w) + 2, kNoSiteDistance);
    int wanted = 0, passed = 0;
    for (int j = 0; j < h; ++j) {
        for (int k = 0; k < 3; ++k)
            for (int i = -1; i <= w; ++i) rows[k][std::size_t(i + 1)] = dist(i, j - 1 + k);
        std::vector<char> visited(std::size_t(w), 0);
        int last = -1;
        const SiteXY* row = near.data() + std::size_t(j) * w;
        for_each_pathway_cell(rows[0].data() + 1, rows[1].data() + 1, rows[2].data() + 1, row,
                              j + 1 < h ? row + w : nullptr, w, r2, m2, [&](int i) {
                                  EXPECT_GT(i, last);
                                  last = i;
                                  visited[std::size_t(i)] = 1;
                              });
        for (int i = 0; i < w; ++i) {
            const std::int32_t d = dist(i, j);
            if (d == kNoSiteDistance) continue;
            bool want = d >= r2 && (dist(i - 1, j) < r2 || dist(i + 1, j) < r2 ||
                                    dist(i, j - 1) < r2 || dist(i, j + 1) < r2);
            for (int dir = 0; dir < 2 && d >= m2; ++dir) {
                const int a = i + (dir == 0), b = j + (dir == 1);
                if (a >= w || b >= h) continue;
                const SiteXY s1 = row[i], s2 = near[std::size_t(b) * w + a];
                const std::int32_t dm = std::min(d, dist(a, b));
                const int sep = (s1.x - s2.x) * (s1.x - s2.x) + (s1.y - s2.y) * (s1.y - s2.y);
                if (s2.x >= 0 && dm >= m2 && sep > std::max(16, dm)) want = true;
            }
            wanted += want;
            passed += visited[std::size_t(i)];
            EXPECT_TRUE(!want || visited[std::size_t(i)]) << i << "," << j;
        }
    }
    EXPECT_GT(wanted, 300);        // both kinds of pathway occur on this grid
    EXPECT_LT(passed, w * h / 4);  // and the quick test leaves most cells out
}

// Random segments, many with ends on pixel centres and edges (where rounding decides), through
// for_each_pixel_near_segment against the test of every pixel of the grid.
TEST(CleanColorRaster, BeadPixelsAreExactlyThoseWithinHalfTheWidth) {
    fab::GridFrame f;
    f.origin = {-0.5, -0.75};
    f.pixel = 0.05;
    f.width = 160;
    f.height = 120;
    unsigned x = 99;
    auto uniform = [&] { return (x = x * 1103515245u + 12345u, (x >> 8) % 100000) / 100000.0; };
    auto coordinate = [&](double lo, double span) {
        const double v = lo + span * uniform();
        const int kind = int(uniform() * 3);  // free, on a pixel centre, on a pixel edge
        if (kind == 0) return v;
        const double k = std::round((v - lo) / f.pixel);
        return lo + k * f.pixel + (kind == 1 ? f.pixel / 2 : 0);
    };
    long set_pixels = 0;
    for (int n = 0; n < 300; ++n) {
        const fab::Vec2 a{coordinate(f.origin.x, 8), coordinate(f.origin.y, 6)};
        fab::Vec2 b{coordinate(f.origin.x, 8), coordinate(f.origin.y, 6)};
        if (n % 10 == 0) b = a;      // a dot
        if (n % 10 == 1) b.y = a.y;  // horizontal
        if (n % 10 == 2) b.x = a.x;  // vertical
        double width = n % 3 == 0 ? 0.45 : n % 3 == 1 ? 0.4 : 0.1 + 2 * uniform();
        if (n % 20 == 5) width = 0;  // only centres on the segment itself, if any
        if (n % 20 == 15) width = 0.003;
        std::vector<char> hit(std::size_t(f.width) * f.height, 0);
        int last = -1;
        fab::cleancolor::for_each_pixel_near_segment(f, a, b, width, [&](int i, int j) {
            EXPECT_GT(j * f.width + i, last);  // row by row, left to right, once each
            last = j * f.width + i;
            hit[std::size_t(j) * f.width + i] = 1;
        });
        const fab::Vec2 ab = b - a;
        const double len2 = dot(ab, ab), r2 = width * width / 4;
        for (int j = 0; j < f.height; ++j)
            for (int i = 0; i < f.width; ++i) {
                const fab::Vec2 c = f.center(i, j);
                const double t = len2 > 0 ? std::clamp(dot(c - a, ab) / len2, 0.0, 1.0) : 0;
                const fab::Vec2 d = c - (a + ab * t);
                ASSERT_EQ(hit[std::size_t(j) * f.width + i], dot(d, d) <= r2 ? 1 : 0)
                    << "segment " << n << " pixel " << i << "," << j;
                set_pixels += hit[std::size_t(j) * f.width + i];
            }
    }
    EXPECT_GT(set_pixels, 100000);
}

// An edge's priced cells are a + round(d · t / steps) (halves away from zero, std::lround) for t =
// stride, 2 stride, ..., steps, stride 2 past 16 steps; a neighbour step prices its end cell.
TEST(CleanColorRaster, EdgeCellsAreTheRoundedLine) {
    std::uint32_t seed = 7;
    auto next = [&](int n) {
        seed = seed * 1664525u + 1013904223u;
        return int((seed >> 8) % std::uint32_t(n));
    };
    for (int k = 0; k < 3000; ++k) {
        const int reach = k % 3 == 0 ? 3 : k % 3 == 1 ? 20 : 700;
        const int ai = next(2000), aj = next(2000);
        const int bi = ai + next(2 * reach + 1) - reach, bj = aj + next(2 * reach + 1) - reach;
        std::vector<std::array<int, 3>> want, got;
        const int steps = std::max(std::abs(bi - ai), std::abs(bj - aj));
        if (steps <= 1)
            want.push_back({bi, bj, 1});
        else {
            const int stride = steps > 16 ? 2 : 1;
            for (int t = stride; t <= steps; t += stride)
                want.push_back({ai + int(std::lround(double(bi - ai) * t / steps)),
                                aj + int(std::lround(double(bj - aj) * t / steps)), stride});
        }
        for_each_edge_cell(ai, aj, bi, bj, [&](int i, int j, int weight) {
            got.push_back({i, j, weight});
        });
        ASSERT_EQ(got, want) << "edge (" << ai << ", " << aj << ") -> (" << bi << ", " << bj << ")";
    }
}
