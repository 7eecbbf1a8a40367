#include "furniture/raster_part.h"

#include <algorithm>
#include <cmath>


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

namespace {

// Pixel runs of `shape` along rows (or columns when `transpose`): pixel (i, j) is set when its
// centre origin + (i + 0.5, j + 0.5) * pixel lies inside (non-zero winding).
std::vector<std::vector<int>> scan_runs(const Paths& shape, Vec2 origin, double pixel, int n_lines,
                                        bool transpose) {
    std::vector<std::vector<int>> runs(n_lines);
    struct Edge {
        double y0, y1, x0, slope;
        int dir;
    };
    std::vector<Edge> edges;
    for (const Path& ring : shape)
        for (size_t k = 0, n = ring.size(); k < n; ++k) {
            Vec2 a = ring[k], b = ring[(k + 1) % n];
            if (transpose) std::swap(a.x, a.y), std::swap(b.x, b.y);
            Vec2 o = transpose ? Vec2{origin.y, origin.x} : origin;
            a = (a - o) / pixel, b = (b - o) / pixel;
            if (a.y == b.y) continue;
            int dir = b.y > a.y ? 1 : -1;
            if (a.y > b.y) std::swap(a, b);
            edges.push_back({a.y, b.y, a.x, (b.x - a.x) / (b.y - a.y), dir});
        }
    std::vector<std::pair<double, int>> xs;
    for (int j = 0; j < n_lines; ++j) {
        double y = j + 0.5;
        xs.clear();
        for (const Edge& e : edges)
            if (y >= e.y0 && y < e.y1) xs.push_back({e.x0 + (y - e.y0) * e.slope, e.dir});
        std::sort(xs.begin(), xs.end());
        int winding = 0;
        for (size_t k = 0; k < xs.size(); ++k) {
            int before = winding;
            winding += xs[k].second;
            if (before == 0 && winding != 0) {
                runs[j].push_back(int(std::ceil(xs[k].first - 0.5)));
            } else if (before != 0 && winding == 0) {
                int end = int(std::ceil(xs[k].first - 0.5));
                if (end <= runs[j].back()) runs[j].pop_back();
                else runs[j].push_back(end);
            }
        }
        // Merge touching runs.
        std::vector<int> merged;
        for (size_t k = 0; k + 1 < runs[j].size(); k += 2) {
            if (!merged.empty() && runs[j][k] <= merged.back()) merged.back() = std::max(merged.back(), runs[j][k + 1]);
            else merged.push_back(runs[j][k]), merged.push_back(runs[j][k + 1]);
        }
        runs[j] = merged;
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
    Paths grown = dilate_by_square(rotated, pixel * (0.5 - 1e-6));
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
