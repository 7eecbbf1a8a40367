#include "furniture/raster_part.h"

#include <algorithm>
#include <cmath>

#include "core/bitmap.h"

namespace fab::furniture {

namespace {

// Minkowski sum of the outline with the axis-aligned square [-r, r]^2: the union of the outline
// and of the convex hull of each edge swept by the square.
Paths dilate_by_square(const Paths& outline, double r) {
    Paths pieces = outline;
    for (const Path& ring : outline) {
        for (size_t k = 0, n = ring.size(); k < n; ++k) {
            Vec2 a = ring[k], b = ring[(k + 1) % n];
            std::vector<Vec2> pts;
            for (Vec2 c : {a, b})
                for (Vec2 d : {Vec2{-r, -r}, Vec2{r, -r}, Vec2{r, r}, Vec2{-r, r}}) pts.push_back(c + d);
            // Convex hull (monotone chain) of the eight corners.
            std::sort(pts.begin(), pts.end(),
                      [](Vec2 p, Vec2 q) { return p.x < q.x || (p.x == q.x && p.y < q.y); });
            Path hull(16);
            int m = 0;
            for (int pass = 0; pass < 2; ++pass) {
                int start = m;
                for (int i = 0; i < 8; ++i) {
                    Vec2 p = pass == 0 ? pts[i] : pts[7 - i];
                    while (m >= start + 2 && cross(hull[m - 1] - hull[m - 2], p - hull[m - 2]) <= 0) --m;
                    hull[m++] = p;
                }
                --m;
            }
            hull.resize(m);
            pieces.push_back(hull);
        }
    }
    return unite(pieces);
}

}  // namespace

bool RasterPart::at(int x, int y) const {
    if (y < 0 || y >= h) return false;
    const auto& r = runs[y];
    for (size_t k = 0; k + 1 < r.size(); k += 2)
        if (x >= r[k] && x < r[k + 1]) return true;
    return false;
}

RasterPart rasterize_part(const Paths& outline, double pixel, double rotation_deg) {
    RasterPart part;
    part.rotation_deg = rotation_deg;
    Paths rotated = rotation_deg == 0 ? outline : rotate(outline, deg2rad(rotation_deg));
    if (std::fmod(rotation_deg, 90.0) == 0)  // exact quarter turns: no round-off
        for (Path& ring : rotated)
            for (Vec2& p : ring) p = {std::round(p.x * 1e9) / 1e9, std::round(p.y * 1e9) / 1e9};
    Bounds2 b = bounds(rotated);
    if (b.empty()) return part;
    Paths grown = dilate_by_square(rotated, pixel * (0.5 - 1e-6));
    GridFrame frame;
    frame.pixel = pixel;
    frame.origin = {std::floor(b.min.x / pixel) * pixel - pixel, std::floor(b.min.y / pixel) * pixel - pixel};
    frame.width = int(std::ceil((b.max.x - frame.origin.x) / pixel)) + 2;
    frame.height = int(std::ceil((b.max.y - frame.origin.y) / pixel)) + 2;
    Bitmap bm = rasterize(grown, frame);
    int x0 = frame.width, x1 = -1, y0 = frame.height, y1 = -1;
    for (int j = 0; j < frame.height; ++j)
        for (int i = 0; i < frame.width; ++i)
            if (bm.at(i, j)) {
                x0 = std::min(x0, i), x1 = std::max(x1, i);
                y0 = std::min(y0, j), y1 = std::max(y1, j);
            }
    if (x1 < 0) return part;
    part.w = x1 - x0 + 1;
    part.h = y1 - y0 + 1;
    part.offset = {frame.origin.x + x0 * pixel, frame.origin.y + y0 * pixel};
    part.runs.assign(part.h, {});
    part.left.assign(part.h, part.w);
    part.right.assign(part.h, 0);
    part.bottom.assign(part.w, part.h);
    part.top.assign(part.w, 0);
    for (int j = 0; j < part.h; ++j) {
        auto& run = part.runs[j];
        bool inside = false;
        for (int i = 0; i <= part.w; ++i) {
            bool v = i < part.w && bm.at(x0 + i, y0 + j);
            if (v != inside) run.push_back(i), inside = v;
            if (v) {
                ++part.pixels;
                part.left[j] = std::min(part.left[j], i);
                part.right[j] = i + 1;
                part.bottom[i] = std::min(part.bottom[i], j);
                part.top[i] = j + 1;
            }
        }
    }
    part.col_runs.assign(part.w, {});
    for (int i = 0; i < part.w; ++i) {
        bool inside = false;
        for (int j = 0; j <= part.h; ++j) {
            bool v = j < part.h && bm.at(x0 + i, y0 + j);
            if (v != inside) part.col_runs[i].push_back(j), inside = v;
        }
    }
    return part;
}

PartRasters rasterize_orientations(const Paths& outline, double pixel,
                                   const std::vector<double>& rotations_deg) {
    PartRasters r;
    r.area = std::abs(area(outline));
    for (double deg : rotations_deg) r.orientations.push_back(rasterize_part(outline, pixel, deg));
    return r;
}

Vec2 placement_translation(const RasterPart& r, double pixel, int x, int y) {
    return Vec2{x * pixel, y * pixel} - r.offset;
}

}  // namespace fab::furniture
