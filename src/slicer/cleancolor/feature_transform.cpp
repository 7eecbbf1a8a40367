#include "slicer/cleancolor/feature_transform.h"

#include <cstddef>

namespace fab::cleancolor {

std::vector<int> nearest_site_transform(int w, int h, const std::vector<int>& sites) {
    std::vector<int> near(std::size_t(w) * h, -1);
    for (int s : sites) near[s] = s;
    auto d2 = [&](int i, int j, int s) {
        long di = i - s % w, dj = j - s / w;
        return di * di + dj * dj;
    };
    auto try_from = [&](int i, int j, int a, int c, long& best, int& site) {
        if (a < 0 || c < 0 || a >= w || c >= h) return;
        int s = near[std::size_t(c) * w + a];
        if (s < 0) return;
        long d = d2(i, j, s);
        if (d < best) best = d, site = s;
    };
    auto relax = [&](int i, int j, const int (*nb)[2], int count) {
        std::size_t k = std::size_t(j) * w + i;
        int site = near[k];
        long best = site >= 0 ? d2(i, j, site) : (1L << 62);
        for (int n = 0; n < count; ++n) try_from(i, j, i + nb[n][0], j + nb[n][1], best, site);
        near[k] = site;
    };
    const int down[4][2] = {{-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
    const int right[1][2] = {{1, 0}};
    const int up[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
    const int left[1][2] = {{-1, 0}};
    for (int j = 0; j < h; ++j) {
        for (int i = 0; i < w; ++i) relax(i, j, down, 4);
        for (int i = w - 1; i >= 0; --i) relax(i, j, right, 1);
    }
    for (int j = h - 1; j >= 0; --j) {
        for (int i = w - 1; i >= 0; --i) relax(i, j, up, 4);
        for (int i = 0; i < w; ++i) relax(i, j, left, 1);
    }
    return near;
}

}  // namespace fab::cleancolor
