// Nearest-site transform of a grid: for every cell, the index of (approximately) the closest
// site cell, by two raster passes propagating site coordinates (Danielsson's 8SSEDT). The
// navigation graph needs the site itself, not only the distance (G(d(e)) in thesis 1.4.4).
#pragma once
#include <vector>

namespace fab::cleancolor {

// sites: cell indices (j * width + i). Returns per cell the nearest site's cell index, or -1.
std::vector<int> nearest_site_transform(int width, int height, const std::vector<int>& sites);

}  // namespace fab::cleancolor
