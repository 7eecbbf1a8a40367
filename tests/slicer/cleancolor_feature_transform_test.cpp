// The nearest-site transform (feature_transform.h) computes a row's candidates four cells at a
// time and carries sites along the row: it must give exactly the sites of the cell-by-cell
// 8SSEDT passes, ties included (the navigation graph is built on them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "slicer/cleancolor/feature_transform.h"
#include "slicer/cleancolor/pathway_scan.h"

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
