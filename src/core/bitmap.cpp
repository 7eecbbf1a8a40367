#include "core/bitmap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <unordered_map>

#include "core/error.h"

namespace fab {

bool raster_size_ok(double cols, double rows) {
    constexpr double kMaxSide = 1 << 30;
    return cols >= 0 && rows >= 0 && cols < kMaxSide && rows < kMaxSide &&
           cols * rows <= double(1u << 31);
}

GridFrame GridFrame::covering(const Bounds2& b, double pixel, int margin) {
    GridFrame f;
    f.pixel = pixel;
    if (b.empty()) {
        f.width = f.height = 2 * margin;
        return f;
    }
    f.origin = {b.min.x - margin * pixel, b.min.y - margin * pixel};
    const double w = std::ceil((b.max.x - b.min.x) / pixel) + 2.0 * margin;
    const double h = std::ceil((b.max.y - b.min.y) / pixel) + 2.0 * margin;
    if (!raster_size_ok(w, h)) {
        char what[160];
        std::snprintf(what, sizeof what,
                      "a raster of %.3g x %.3g mm at %g mm per pixel is too large (%.3g pixels)",
                      b.max.x - b.min.x, b.max.y - b.min.y, pixel, w * h);
        throw GeometryRangeError(what);
    }
    f.width = int(w);
    f.height = int(h);
    return f;
}

RasterRuns raster_runs(const GridFrame& f, const Paths& shape, FillRule fill) {
    RasterRuns runs(size_t(std::max(f.height, 0)));
    struct Edge {
        double x0, y0, x1, y1;
        int dir;
    };
    std::vector<Edge> edges;
    double ymin = 1e300, ymax = -1e300;
    for (const Path& p : shape) {
        for (size_t k = 0, n = p.size(); k < n; ++k) {
            Vec2 a = p[k], b = p[(k + 1) % n];
            if (a.y == b.y) continue;
            int dir = b.y > a.y ? 1 : -1;
            if (a.y > b.y) std::swap(a, b);
            edges.push_back({a.x, a.y, b.x, b.y, dir});
            ymin = std::min(ymin, a.y);
            ymax = std::max(ymax, b.y);
        }
    }
    if (edges.empty()) return runs;
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.y0 < b.y0; });
    int j0 = std::max(0, int(std::floor((ymin - f.origin.y) / f.pixel - 0.5)));
    int j1 = std::min(f.height - 1, int(std::ceil((ymax - f.origin.y) / f.pixel - 0.5)));
    std::vector<std::pair<double, int>> xs;
    std::vector<const Edge*> active;
    size_t next = 0;
    for (int j = j0; j <= j1; ++j) {
        double y = f.origin.y + (j + 0.5) * f.pixel;
        while (next < edges.size() && edges[next].y0 <= y) active.push_back(&edges[next++]);
        xs.clear();
        size_t w = 0;
        for (const Edge* e : active) {
            if (e->y1 <= y) continue;  // half-open [y0, y1): each crossing counted once
            active[w++] = e;
            double t = (y - e->y0) / (e->y1 - e->y0);
            xs.push_back({e->x0 + t * (e->x1 - e->x0), e->dir});
        }
        active.resize(w);
        std::sort(xs.begin(), xs.end());
        int winding = 0;
        for (size_t k = 0; k + 1 < xs.size() || k < xs.size(); ++k) {
            winding += fill == FillRule::EvenOdd ? 1 : xs[k].second;
            bool in = fill == FillRule::EvenOdd   ? (winding & 1) != 0
                      : fill == FillRule::NonZero ? winding != 0
                                                  : winding > 0;
            if (!in || k + 1 >= xs.size()) continue;
            // Pixel centres with xa <= cx < xb.
            int ia = std::max(0, int(std::ceil((xs[k].first - f.origin.x) / f.pixel - 0.5)));
            int ib = std::min(f.width - 1,
                              int(std::ceil((xs[k + 1].first - f.origin.x) / f.pixel - 0.5)) - 1);
            if (ia <= ib) runs[size_t(j)].push_back({ia, ib});
        }
    }
    return runs;
}

void rasterize_into(Bitmap& image, const Paths& shape, std::uint8_t value, FillRule fill) {
    const RasterRuns runs = raster_runs(image.frame, shape, fill);
    for (size_t j = 0; j < runs.size(); ++j) {
        std::uint8_t* row = &image.data[j * size_t(image.frame.width)];
        for (auto [ia, ib] : runs[j]) std::fill(row + ia, row + ib + 1, value);
    }
}

bool in_runs(const RasterRuns& runs, int i, int j) {
    if (j < 0 || size_t(j) >= runs.size()) return false;
    const auto& row = runs[size_t(j)];
    // first and last columns both grow along a row: the last run starting at or before i decides
    auto it = std::upper_bound(row.begin(), row.end(), i,
                               [](int c, const std::pair<int, int>& r) { return c < r.first; });
    return it != row.begin() && std::prev(it)->second >= i;
}

Bitmap rasterize(const Paths& shape, const GridFrame& frame, FillRule fill) {
    Bitmap b(frame, 0);
    rasterize_into(b, shape, 1, fill);
    return b;
}

long flood_fill(Bitmap& image, int i, int j, std::uint8_t new_value) {
    if (!image.frame.inside(i, j)) return 0;
    std::uint8_t old = image.at(i, j);
    if (old == new_value) return 0;
    long count = 0;
    std::vector<std::pair<int, int>> stack{{i, j}};
    const int w = image.width(), h = image.height();
    while (!stack.empty()) {
        auto [x, y] = stack.back();
        stack.pop_back();
        if (image.at(x, y) != old) continue;
        // Scanline span fill.
        int l = x, r = x;
        while (l > 0 && image.at(l - 1, y) == old) --l;
        while (r + 1 < w && image.at(r + 1, y) == old) ++r;
        for (int k = l; k <= r; ++k) {
            image.at(k, y) = new_value;
            ++count;
            if (y > 0 && image.at(k, y - 1) == old) stack.push_back({k, y - 1});
            if (y + 1 < h && image.at(k, y + 1) == old) stack.push_back({k, y + 1});
        }
    }
    return count;
}

Components connected_components(const Bitmap& image, bool eight) {
    Components c;
    c.labels = LabelGrid(image.frame, 0);
    const int w = image.width(), h = image.height();
    std::vector<std::pair<int, int>> stack;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            if (!image.at(i, j) || c.labels.at(i, j)) continue;
            int label = ++c.count;
            stack.push_back({i, j});
            c.labels.at(i, j) = label;
            while (!stack.empty()) {
                auto [x, y] = stack.back();
                stack.pop_back();
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        if ((dx == 0 && dy == 0) || (!eight && dx != 0 && dy != 0)) continue;
                        int nx = x + dx, ny = y + dy;
                        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                        if (!image.at(nx, ny) || c.labels.at(nx, ny)) continue;
                        c.labels.at(nx, ny) = label;
                        stack.push_back({nx, ny});
                    }
            }
        }
    return c;
}

namespace {
// 1D squared distance transform of sampled function f (Felzenszwalb & Huttenlocher 2012).
void edt_1d(const float* f, int n, float* d, std::vector<int>& v, std::vector<float>& z) {
    const float inf = std::numeric_limits<float>::infinity();
    int k = 0;
    v[0] = 0;
    z[0] = -inf;
    z[1] = inf;
    for (int q = 1; q < n; ++q) {
        if (f[q] == inf) continue;
        if (f[v[k]] == inf) {  // no parabola yet
            v[k] = q;
            continue;
        }
        float s;
        while (true) {
            int p = v[k];
            s = ((f[q] + float(q) * q) - (f[p] + float(p) * p)) / (2.0f * (q - p));
            if (s <= z[k] && k > 0) {
                --k;
                continue;
            }
            break;
        }
        if (s <= z[k]) {  // k == 0 and new parabola dominates everywhere
            v[k] = q;
            continue;
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = inf;
    }
    if (f[v[0]] == inf) {
        for (int q = 0; q < n; ++q) d[q] = inf;
        return;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
        while (z[k + 1] < q) ++k;
        float dq = float(q - v[k]);
        d[q] = dq * dq + f[v[k]];
    }
}
}  // namespace

FloatGrid distance_transform(const Bitmap& mask) {
    const int w = mask.width(), h = mask.height();
    const float inf = std::numeric_limits<float>::infinity();
    FloatGrid g(mask.frame, inf);
    for (size_t k = 0; k < mask.data.size(); ++k)
        if (mask.data[k]) g.data[k] = 0;
    int n = std::max(w, h);
    std::vector<float> f(n), d(n);
    std::vector<int> v(n);
    std::vector<float> z(n + 1);
    for (int i = 0; i < w; ++i) {  // columns
        for (int j = 0; j < h; ++j) f[j] = g.at(i, j);
        edt_1d(f.data(), h, d.data(), v, z);
        for (int j = 0; j < h; ++j) g.at(i, j) = d[j];
    }
    for (int j = 0; j < h; ++j) {  // rows
        float* row = &g.data[size_t(j) * w];
        std::copy(row, row + w, f.begin());
        edt_1d(f.data(), w, d.data(), v, z);
        for (int i = 0; i < w; ++i) row[i] = d[i];
    }
    const float px = float(mask.frame.pixel);
    for (float& x : g.data) x = x == inf ? inf : std::sqrt(x) * px;
    return g;
}

FloatGrid signed_distance(const Bitmap& mask) {
    Bitmap inv = mask;
    for (auto& v : inv.data) v = v ? 0 : 1;
    FloatGrid out = distance_transform(mask);
    FloatGrid in = distance_transform(inv);
    for (size_t k = 0; k < out.data.size(); ++k)
        if (mask.data[k]) out.data[k] = -in.data[k];
    return out;
}

namespace {

// Marching squares. Edges of a cell: 0 bottom, 1 right, 2 top, 3 left; a segment runs from
// edge to edge with the inside on its left (CCW outers). kCellSegments[code] lists the
// segments of a cell whose corners a=(i,j) b=(i+1,j) c=(i+1,j+1) d=(i,j+1) are above the iso
// value by the bits 1, 2, 4, 8; the two saddles (5, 10) are decided by the cell's centre.
struct CellSegment {
    int from = -1, to = -1;
};
using CellSegments = std::array<CellSegment, 2>;
constexpr std::array<CellSegments, 16> kCellSegments = {{
    {},
    {{{0, 3}}},
    {{{1, 0}}},
    {{{1, 3}}},
    {{{2, 1}}},
    {},  // saddle
    {{{2, 0}}},
    {{{2, 3}}},
    {{{3, 2}}},
    {{{0, 2}}},
    {},  // saddle
    {{{1, 2}}},
    {{{3, 1}}},
    {{{0, 1}}},
    {{{3, 0}}},
    {},
}};

CellSegments saddle_segments(int code, bool joined) {
    if (code == 5) return joined ? CellSegments{{{0, 1}, {2, 3}}} : CellSegments{{{0, 3}, {2, 1}}};
    return joined ? CellSegments{{{1, 2}, {3, 0}}} : CellSegments{{{1, 0}, {3, 2}}};
}

// Follows the directed segments (edge key -> edge key) into closed rings.
Paths chain_rings(std::unordered_map<long long, long long>& next,
                  const std::function<Vec2(long long)>& point_on) {
    Paths out;
    while (!next.empty()) {
        long long start = next.begin()->first, cur = start;
        Path ring;
        while (true) {
            auto f = next.find(cur);
            if (f == next.end()) break;
            ring.push_back(point_on(cur));
            long long to = f->second;
            next.erase(f);
            cur = to;
            if (cur == start) break;
        }
        if (ring.size() >= 3) out.push_back(std::move(ring));
    }
    return out;
}

}  // namespace

Paths contour(const FloatGrid& g, float iso) {
    // Sample points are pixel centres; cells span between four centres. The grid is padded
    // with one ring of "below" samples so every ring closes.
    const int w = g.width(), h = g.height();
    auto val = [&](int i, int j) -> float {
        if (i < 0 || j < 0 || i >= w || j >= h) return -std::numeric_limits<float>::infinity();
        return g.at(i, j);
    };
    auto above = [&](int i, int j) { return val(i, j) >= iso; };
    // Edge keys: horizontal edge between (i,j)-(i+1,j) and vertical between (i,j)-(i,j+1).
    const long long W = w + 2;
    auto hkey = [&](int i, int j) { return ((long long)(j + 1) * W + (i + 1)) * 2; };
    auto vkey = [&](int i, int j) { return ((long long)(j + 1) * W + (i + 1)) * 2 + 1; };
    auto point_on = [&](long long key) -> Vec2 {
        long long cell = key / 2;
        int i = int(cell % W) - 1, j = int(cell / W) - 1;
        int i2 = i, j2 = j;
        if (key % 2 == 0)
            i2 = i + 1;
        else
            j2 = j + 1;
        float a = val(i, j), b = val(i2, j2);
        double t;
        if (std::isinf(a))
            t = 1.0;  // a lies outside the grid: the crossing sits on b
        else if (std::isinf(b))
            t = 0.0;
        else
            t = (iso - a) / (b - a);
        t = std::clamp(t, 0.0, 1.0);
        Vec2 pa = g.frame.center(i, j), pb = g.frame.center(i2, j2);
        return pa + (pb - pa) * t;
    };
    // With an "outside" of -inf the interpolation puts the crossing at the inside sample, which
    // keeps contours within the grid; for iso masks that is half a pixel inside the boundary.
    std::unordered_map<long long, long long> next;  // directed segment from edge to edge
    next.reserve(size_t(w + h) * 8);
    for (int j = -1; j < h; ++j)
        for (int i = -1; i < w; ++i) {
            bool a = above(i, j), b = above(i + 1, j), c = above(i + 1, j + 1), d = above(i, j + 1);
            int code = (a ? 1 : 0) | (b ? 2 : 0) | (c ? 4 : 0) | (d ? 8 : 0);
            if (code == 0 || code == 15) continue;
            const long long edge[4] = {hkey(i, j), vkey(i + 1, j), hkey(i, j + 1), vkey(i, j)};
            CellSegments segs = kCellSegments[size_t(code)];
            if (code == 5 || code == 10) {
                float centre = (val(i, j) + val(i + 1, j) + val(i + 1, j + 1) + val(i, j + 1)) / 4;
                segs = saddle_segments(code, std::isfinite(centre) && centre >= iso);
            }
            for (const CellSegment& sg : segs)
                if (sg.from >= 0) next[edge[sg.from]] = edge[sg.to];
        }
    return chain_rings(next, point_on);
}

Paths contour(const Bitmap& mask) {
    FloatGrid g(mask.frame, 0.f);
    for (size_t k = 0; k < mask.data.size(); ++k) g.data[k] = mask.data[k] ? 1.f : 0.f;
    return contour(g, 0.5f);
}

FloatGrid box_smooth(const FloatGrid& g) {
    FloatGrid out(g.frame, 0.f);
    const int w = g.width(), h = g.height();
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            float s = 0;
            int n = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    int x = std::clamp(i + dx, 0, w - 1), y = std::clamp(j + dy, 0, h - 1);
                    s += g.at(x, y);
                    ++n;
                }
            out.at(i, j) = s / n;
        }
    return out;
}

}  // namespace fab
