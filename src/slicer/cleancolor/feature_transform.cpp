#include "slicer/cleancolor/feature_transform.h"

#include <cstddef>

namespace fab::cleancolor {

std::vector<int> nearest_site_transform(int w, int h, const std::vector<int>& sites) {
    std::vector<char> mark(std::size_t(w) * h, 0);
    for (int s : sites) mark[s] = 1;
    std::vector<SiteXY> near;
    nearest_sites(
        w, h, [&](std::size_t k) { return mark[k] != 0; }, near);
    std::vector<int> out(std::size_t(w) * h, -1);
    for (std::size_t k = 0; k < out.size(); ++k)
        if (near[k].x >= 0) out[k] = near[k].y * w + near[k].x;
    return out;
}

}  // namespace fab::cleancolor
