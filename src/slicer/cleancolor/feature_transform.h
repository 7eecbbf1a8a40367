// Nearest-site transform of a grid: for every cell, (approximately) the closest site cell, by two
// raster passes propagating site coordinates (Danielsson's 8SSEDT). The navigation graph needs the
// site itself, not only the distance (G(d(e)) in thesis 1.4.4).
#pragma once
#include <cstdint>
#include <vector>

namespace fab::cleancolor {

// The nearest site of a cell as grid coordinates; x < 0: no site at all.
struct SiteXY {
    std::int16_t x = -1, y = -1;
};

// is_site(k) says whether cell k (j * width + i) is a site. Fills `near` (resized to the grid,
// reused between calls without reallocation) with every cell's nearest site. Grids up to 32767
// cells a side.
template <class IsSite>
void nearest_sites(int w, int h, IsSite&& is_site, std::vector<SiteXY>& near);

// sites: cell indices (j * width + i). Returns per cell the nearest site's cell index, or -1.
std::vector<int> nearest_site_transform(int width, int height, const std::vector<int>& sites);

template <class IsSite>
void nearest_sites(int w, int h, IsSite&& is_site, std::vector<SiteXY>& near) {
    if (near.size() < std::size_t(w) * h) near.resize(std::size_t(w) * h);
    // Squared distances fit an int: coordinates are below 32768.
    auto d2 = [](int i, int j, SiteXY s) {
        const int di = i - s.x, dj = j - s.y;
        return di * di + dj * dj;
    };
    // Relaxes cell (i, j) from its neighbour (a, c); the caller keeps (a, c) inside the grid.
    auto relax = [&](SiteXY& here, int& best, int i, int j, const SiteXY& from) {
        if (from.x < 0) return;
        const int d = d2(i, j, from);
        if (d < best) best = d, here = from;
    };
    constexpr int kNone = 0x7fffffff;
    // best[i]: the squared distance of the current row's cell i to its site (kNone: none), kept
    // from one in-row sweep to the next instead of recomputed.
    std::vector<int> best_row(std::size_t(w), kNone);
    int* bst = best_row.data();
    for (int j = 0; j < h; ++j) {  // forward: from below and the left
        SiteXY* row = near.data() + std::size_t(j) * w;
        const SiteXY* down = j > 0 ? row - w : nullptr;
        for (int i = 0; i < w; ++i) {
            SiteXY& s = row[i];
            int best = kNone;
            if (is_site(std::size_t(j) * w + i)) {
                s = {std::int16_t(i), std::int16_t(j)};
                best = 0;
            } else {
                s = SiteXY{};
                if (i > 0) relax(s, best, i, j, row[i - 1]);
                if (down) {
                    if (i > 0) relax(s, best, i, j, down[i - 1]);
                    relax(s, best, i, j, down[i]);
                    if (i + 1 < w) relax(s, best, i, j, down[i + 1]);
                }
            }
            bst[i] = best;
        }
        for (int i = w - 2; i >= 0; --i) relax(row[i], bst[i], i, j, row[i + 1]);
    }
    for (int j = h - 1; j >= 0; --j) {  // backward: from above and the right
        SiteXY* row = near.data() + std::size_t(j) * w;
        const SiteXY* up = j + 1 < h ? row + w : nullptr;
        for (int i = w - 1; i >= 0; --i) {
            SiteXY& s = row[i];
            int best = s.x >= 0 ? d2(i, j, s) : kNone;
            if (i + 1 < w) relax(s, best, i, j, row[i + 1]);
            if (up) {
                if (i + 1 < w) relax(s, best, i, j, up[i + 1]);
                relax(s, best, i, j, up[i]);
                if (i > 0) relax(s, best, i, j, up[i - 1]);
            }
            bst[i] = best;
        }
        for (int i = 1; i < w; ++i) relax(row[i], bst[i], i, j, row[i - 1]);
    }
}

}  // namespace fab::cleancolor
