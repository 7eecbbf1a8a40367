#include "furniture/raster_part.h"

#include <algorithm>
#include <cmath>


namespace fab::furniture {

namespace {

}  // namespace

bool RasterPart::at(int x, int y) const {
    if (y < 0 || y >= h) return false;
    const auto& r = runs[y];
    for (size_t k = 0; k + 1 < r.size(); k += 2)
        if (x >= r[k] && x < r[k + 1]) return true;
    return false;
}

namespace {

// Conservative pixel runs of `shape` along rows (or columns when `transpose`): pixel i of line j is
// set when the open square (i, i + 1) x (j, j + 1) (pixel units from `origin`) meets the shape's
// interior. Within a line's strip the shape's x-extent is covered by its cross-sections at the
// strip's borders and at every vertex height inside, plus the x-ranges of the edges crossing the
// strip (between two such heights cross-sections move linearly along fixed edges).
std::vector<std::vector<int>> scan_runs(const Paths& shape, Vec2 origin, double pixel, int n_lines,
                                        bool transpose) {
    std::vector<std::vector<int>> runs(n_lines);
    struct Edge {
        Vec2 a, b;  // a.y < b.y
        int dir;
    };
    std::vector<Edge> edges;
    std::vector<double> vertex_y;
    for (const Path& ring : shape)
        for (size_t k = 0, n = ring.size(); k < n; ++k) {
            Vec2 a = ring[k], b = ring[(k + 1) % n];
            if (transpose) std::swap(a.x, a.y), std::swap(b.x, b.y);
            Vec2 o = transpose ? Vec2{origin.y, origin.x} : origin;
            a = (a - o) / pixel, b = (b - o) / pixel;
            vertex_y.push_back(a.y);
            if (a.y == b.y) continue;
            int dir = b.y > a.y ? 1 : -1;
            if (a.y > b.y) std::swap(a, b);
            edges.push_back({a, b, dir});
        }
    std::sort(vertex_y.begin(), vertex_y.end());
    const double eps = 1e-9;
    std::vector<std::pair<double, double>> spans;
    std::vector<std::pair<double, int>> xs;
    auto section = [&](double y) {  // open intervals of the interior at height y
        xs.clear();
        for (const Edge& e : edges)
            if (y >= e.a.y && y < e.b.y) xs.push_back({e.a.x + (y - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y), e.dir});
        std::sort(xs.begin(), xs.end());
        int winding = 0;
        double start = 0;
        for (auto [x, d] : xs) {
            int before = winding;
            winding += d;
            if (before == 0 && winding != 0) start = x;
            else if (before != 0 && winding == 0 && x > start) spans.push_back({start, x});
        }
    };
    for (int j = 0; j < n_lines; ++j) {
        const double y0 = j, y1 = j + 1;
        spans.clear();
        section(y0 + eps);
        section(y1 - eps);
        for (auto it = std::upper_bound(vertex_y.begin(), vertex_y.end(), y0); it != vertex_y.end() && *it < y1; ++it) {
            if (*it - eps > y0) section(*it - eps);
            if (*it + eps < y1) section(*it + eps);
        }
        for (const Edge& e : edges) {
            if (e.b.y <= y0 || e.a.y >= y1) continue;
            double ta = std::max(y0, e.a.y), tb = std::min(y1, e.b.y);
            double xa = e.a.x + (ta - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y);
            double xb = e.a.x + (tb - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y);
            if (xa > xb) std::swap(xa, xb);
            if (xb > xa) spans.push_back({xa, xb});
        }
        std::vector<std::pair<int, int>> px;
        for (auto [a, b] : spans) {
            int i0 = int(std::floor(a + eps)), i1 = int(std::ceil(b - eps));
            if (i1 > i0) px.push_back({i0, i1});
        }
        std::sort(px.begin(), px.end());
        for (auto [i0, i1] : px) {
            if (!runs[j].empty() && i0 <= runs[j].back()) runs[j].back() = std::max(runs[j].back(), i1);
            else runs[j].push_back(i0), runs[j].push_back(i1);
        }
    }
    return runs;
}

}  // namespace

RasterPart rasterize_part(const Paths& outline, double pixel, double rotation_deg) {
    RasterPart part;
    part.rotation_deg = rotation_deg;
    Paths rotated = rotation_deg == 0 ? outline : rotate(outline, deg2rad(rotation_deg));
    if (std::fmod(rotation_deg, 90.0) == 0)  // exact quarter turns: no round-off
        for (Path& ring : rotated)
            for (Vec2& p : ring) p = {std::round(p.x * 1e9) / 1e9, std::round(p.y * 1e9) / 1e9};
    Bounds2 b = bounds(rotated);
    if (b.empty()) return part;
    const Paths& grown = rotated;
    Vec2 origin{std::floor(b.min.x / pixel) * pixel - pixel, std::floor(b.min.y / pixel) * pixel - pixel};
    int fw = int(std::ceil((b.max.x - origin.x) / pixel)) + 2;
    int fh = int(std::ceil((b.max.y - origin.y) / pixel)) + 2;
    auto rows = scan_runs(grown, origin, pixel, fh, false);
    auto cols = scan_runs(grown, origin, pixel, fw, true);
    int x0 = fw, x1 = -1, y0 = fh, y1 = -1;
    for (int j = 0; j < fh; ++j)
        if (!rows[j].empty()) {
            y0 = std::min(y0, j), y1 = std::max(y1, j);
            x0 = std::min(x0, rows[j].front()), x1 = std::max(x1, rows[j].back() - 1);
        }
    if (x1 < 0) return part;
    part.w = x1 - x0 + 1;
    part.h = y1 - y0 + 1;
    part.offset = {origin.x + x0 * pixel, origin.y + y0 * pixel};
    part.runs.assign(rows.begin() + y0, rows.begin() + y1 + 1);
    part.col_runs.assign(cols.begin() + x0, cols.begin() + x1 + 1);
    part.left.assign(part.h, part.w);
    part.right.assign(part.h, 0);
    part.bottom.assign(part.w, part.h);
    part.top.assign(part.w, 0);
    for (int j = 0; j < part.h; ++j) {
        for (int& v : part.runs[j]) v -= x0;
        const auto& r = part.runs[j];
        for (size_t k = 0; k + 1 < r.size(); k += 2) part.pixels += r[k + 1] - r[k];
        if (!r.empty()) part.left[j] = r.front(), part.right[j] = r.back();
    }
    part.full = part.pixels == long(part.w) * part.h;
    for (int i = 0; i < part.w; ++i) {
        for (int& v : part.col_runs[i]) v -= y0;
        const auto& r = part.col_runs[i];
        if (!r.empty()) part.bottom[i] = r.front(), part.top[i] = r.back();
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
