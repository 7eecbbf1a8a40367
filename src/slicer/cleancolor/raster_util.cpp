#include "slicer/cleancolor/raster_util.h"

#include <algorithm>
#include <cmath>

namespace fab::cleancolor {

void stamp_segment(Bitmap& image, Vec2 a, Vec2 b, double width, std::uint8_t value) {
    const GridFrame& f = image.frame;
    const double r = width / 2, r2 = r * r;
    int i0 = std::max(0, f.col(std::min(a.x, b.x) - r)), i1 = std::min(f.width - 1, f.col(std::max(a.x, b.x) + r));
    int j0 = std::max(0, f.row(std::min(a.y, b.y) - r)), j1 = std::min(f.height - 1, f.row(std::max(a.y, b.y) + r));
    Vec2 ab = b - a;
    double len2 = dot(ab, ab);
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            Vec2 c = f.center(i, j);
            double t = len2 > 0 ? std::clamp(dot(c - a, ab) / len2, 0.0, 1.0) : 0.0;
            Vec2 d = c - (a + ab * t);
            if (dot(d, d) <= r2) image.at(i, j) = value;
        }
}

}  // namespace fab::cleancolor
