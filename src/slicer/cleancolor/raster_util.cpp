#include "slicer/cleancolor/raster_util.h"

#include <algorithm>
#include <cmath>

namespace fab::cleancolor {

void stamp_segment(Bitmap& image, Vec2 a, Vec2 b, double width, std::uint8_t value) {
    const GridFrame& f = image.frame;
    const double r = width / 2, r2 = r * r;
    int i0 = std::max(0, f.col(std::min(a.x, b.x) - r)),
        i1 = std::min(f.width - 1, f.col(std::max(a.x, b.x) + r));
    int j0 = std::max(0, f.row(std::min(a.y, b.y) - r)),
        j1 = std::min(f.height - 1, f.row(std::max(a.y, b.y) + r));
    Vec2 ab = b - a;
    double len2 = dot(ab, ab);
    // Per row, only the columns near the segment's line are tested (a pixel farther than
    // r + one pixel from the line is farther than r from the segment): a long diagonal infill
    // line tests a band, not its bounding box. The test itself is unchanged.
    const double ablen = std::sqrt(len2), reach = (r + f.pixel) * ablen;
    const bool band = std::abs(ab.y) > 1e-9 * (ablen + 1);
    for (int j = j0; j <= j1; ++j) {
        int lo = i0, hi = i1;
        if (band) {
            // |(x - a.x)·ab.y − (y − a.y)·ab.x| ≤ reach, solved for x at this row's centre.
            const double y = f.center(0, j).y, k = (y - a.y) * ab.x;
            double x1 = a.x + (k - reach) / ab.y, x2 = a.x + (k + reach) / ab.y;
            if (x1 > x2) std::swap(x1, x2);
            x1 = std::max(x1, std::min(a.x, b.x) - r - f.pixel);  // keeps col() in range
            x2 = std::min(x2, std::max(a.x, b.x) + r + f.pixel);
            if (x1 > x2) continue;
            lo = std::max(lo, f.col(x1) - 1);
            hi = std::min(hi, f.col(x2) + 1);
        }
        for (int i = lo; i <= hi; ++i) {
            Vec2 c = f.center(i, j);
            double t = len2 > 0 ? std::clamp(dot(c - a, ab) / len2, 0.0, 1.0) : 0.0;
            Vec2 d = c - (a + ab * t);
            if (dot(d, d) <= r2) image.at(i, j) = value;
        }
    }
}

}  // namespace fab::cleancolor
