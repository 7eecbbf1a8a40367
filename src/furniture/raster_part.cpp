#include "furniture/raster_part.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/bitmap.h"
#include "core/error.h"

namespace fab::furniture {

bool RasterPart::at(int x, int y) const {
    if (y < 0 || y >= h) return false;
    auto r = runs[y];
    for (size_t k = 0; k + 1 < r.size(); k += 2)
        if (x >= r[k] && x < r[k + 1]) return true;
    return false;
}

namespace {

constexpr double kEps = 1e-9;

struct Edge {
    Vec2 a, b;  // a.y < b.y, pixel units
    int dir;
};

// The shape's non-horizontal edges in pixel units from `o` (swapped x/y when `transpose`), sorted
// by their lower end, and the heights of all its vertices, sorted.
struct PixelEdges {
    std::vector<Edge> edges;
    std::vector<double> vertex_y;
};
PixelEdges pixel_edges(const Paths& shape, Vec2 o, double pixel, bool transpose) {
    PixelEdges pe;
    for (const Path& ring : shape)
        for (size_t k = 0, n = ring.size(); k < n; ++k) {
            Vec2 a = ring[k], b = ring[(k + 1) % n];
            if (transpose) std::swap(a.x, a.y), std::swap(b.x, b.y);
            a = (a - o) / pixel, b = (b - o) / pixel;
            pe.vertex_y.push_back(a.y);
            if (a.y == b.y) continue;
            int dir = b.y > a.y ? 1 : -1;
            if (a.y > b.y) std::swap(a, b);
            pe.edges.push_back({a, b, dir});
        }
    std::sort(pe.vertex_y.begin(), pe.vertex_y.end());
    std::sort(pe.edges.begin(), pe.edges.end(),
              [](const Edge& p, const Edge& q) { return p.a.y < q.a.y; });
    return pe;
}

// Appends to `spans` the open intervals of the interior at height y (non-zero winding) crossed by
// the `active` edges; `xs` is scratch.
void add_section(const std::vector<const Edge*>& active, double y,
                 std::vector<std::pair<double, int>>& xs,
                 std::vector<std::pair<double, double>>& spans) {
    xs.clear();
    for (const Edge* e : active)
        if (y >= e->a.y && y < e->b.y)
            xs.push_back({e->a.x + (y - e->a.y) * (e->b.x - e->a.x) / (e->b.y - e->a.y), e->dir});
    std::sort(xs.begin(), xs.end());
    int winding = 0;
    double start = 0;
    for (auto [x, d] : xs) {
        int before = winding;
        winding += d;
        if (before == 0 && winding != 0)
            start = x;
        else if (before != 0 && winding == 0 && x > start)
            spans.push_back({start, x});
    }
}

// The x-extent of the shape within the strip y0..y0 + 1: its cross-sections at the strip's
// borders and next to every vertex height inside, plus the x-ranges of the edges crossing it.
void strip_spans(const std::vector<const Edge*>& active, const std::vector<double>& vertex_y,
                 double y0, std::vector<std::pair<double, int>>& xs,
                 std::vector<std::pair<double, double>>& spans) {
    const double y1 = y0 + 1;
    spans.clear();
    add_section(active, y0 + kEps, xs, spans);
    add_section(active, y1 - kEps, xs, spans);
    for (auto it = std::upper_bound(vertex_y.begin(), vertex_y.end(), y0);
         it != vertex_y.end() && *it < y1; ++it) {
        if (*it - kEps > y0) add_section(active, *it - kEps, xs, spans);
        if (*it + kEps < y1) add_section(active, *it + kEps, xs, spans);
    }
    for (const Edge* e : active) {
        double ta = std::max(y0, e->a.y), tb = std::min(y1, e->b.y);
        double xa = e->a.x + (ta - e->a.y) * (e->b.x - e->a.x) / (e->b.y - e->a.y);
        double xb = e->a.x + (tb - e->a.y) * (e->b.x - e->a.x) / (e->b.y - e->a.y);
        if (xa > xb) std::swap(xa, xb);
        if (xb > xa) spans.push_back({xa, xb});
    }
}

// The pixels the spans meet, as merged runs ending the current line of `runs`.
void add_line_runs(const std::vector<std::pair<double, double>>& spans,
                   std::vector<std::pair<int, int>>& px, RunLines& runs) {
    px.clear();
    for (auto [a, b] : spans) {
        int i0 = int(std::floor(a + kEps)), i1 = int(std::ceil(b - kEps));
        if (i1 > i0) px.push_back({i0, i1});
    }
    std::sort(px.begin(), px.end());
    const int line_start = runs.start.back();
    for (auto [i0, i1] : px) {
        if (int(runs.v.size()) > line_start && i0 <= runs.v.back())
            runs.v.back() = std::max(runs.v.back(), i1);
        else
            runs.v.push_back(i0), runs.v.push_back(i1);
    }
    runs.end_line();
}

// Conservative pixel runs of `shape` along rows (or columns when `transpose`): pixel i of line j is
// set when the open square (i, i + 1) x (j, j + 1) (pixel units from `origin`) meets the shape's
// interior. Within a line's strip the shape's x-extent is covered by its cross-sections at the
// strip's borders and at every vertex height inside, plus the x-ranges of the edges crossing the
// strip (between two such heights cross-sections move linearly along fixed edges). Edges are
// swept bottom to top so each line only looks at the edges crossing its strip.
RunLines scan_runs(const Paths& shape, Vec2 origin, double pixel, int n_lines, bool transpose) {
    const PixelEdges pe =
        pixel_edges(shape, transpose ? Vec2{origin.y, origin.x} : origin, pixel, transpose);
    std::vector<const Edge*> active;
    std::vector<std::pair<double, double>> spans;
    std::vector<std::pair<double, int>> xs;
    std::vector<std::pair<int, int>> px;
    RunLines runs;
    runs.start.reserve(n_lines + 1);
    size_t next = 0;
    for (int j = 0; j < n_lines; ++j) {
        const double y0 = j, y1 = j + 1;
        while (next < pe.edges.size() && pe.edges[next].a.y < y1)
            active.push_back(&pe.edges[next++]);
        std::erase_if(active, [&](const Edge* e) { return e->b.y <= y0; });
        if (active.empty()) {
            runs.end_line();
            continue;
        }
        strip_spans(active, pe.vertex_y, y0, xs, spans);
        add_line_runs(spans, px, runs);
    }
    return runs;
}

// A single axis-parallel rectangle: the pixel range [floor(lo + eps), ceil(hi - eps)) on each
// axis, which is what scan_runs gives for it.
bool axis_rectangle(const Paths& shape, Bounds2& box) {
    if (shape.size() != 1 || shape[0].size() != 4) return false;
    const Path& r = shape[0];
    for (size_t k = 0; k < 4; ++k) {
        const Vec2 &a = r[k], &b = r[(k + 1) % 4];
        if (a.x != b.x && a.y != b.y) return false;
    }
    box = bounds(shape);
    return box.size().x > 0 && box.size().y > 0;
}

// The constant stretches of `far`, leaving out empty lines (kFar).
std::vector<RasterPart::Run> profile_runs(const std::vector<int>& far) {
    std::vector<RasterPart::Run> runs;
    for (int k = 0, n = int(far.size()); k < n;) {
        int e = k + 1;
        while (e < n && far[e] == far[k]) ++e;
        if (far[k] != RasterPart::kFar) runs.push_back({k, e - k, far[k]});
        k = e;
    }
    return runs;
}

// Adjacent runs merged: the stretches of non-empty lines.
std::vector<RasterPart::Run> nonempty_spans(const std::vector<RasterPart::Run>& runs) {
    std::vector<RasterPart::Run> spans;
    for (const RasterPart::Run& r : runs)
        if (!spans.empty() && spans.back().k0 + spans.back().len == r.k0)
            spans.back().len += r.len;
        else
            spans.push_back({r.k0, r.len, 0});
    return spans;
}

RunLines crop(const RunLines& in, int first, int last, int shift) {
    RunLines out;
    out.start.reserve(last - first + 2);
    out.v.reserve(in.start[last + 1] - in.start[first]);
    for (int j = first; j <= last; ++j) {
        for (int v : in[j]) out.v.push_back(v - shift);
        out.end_line();
    }
    return out;
}

void fill_profiles(RasterPart& part) {
    part.left.assign(part.h, part.w);
    part.right.assign(part.h, 0);
    part.bottom.assign(part.w, part.h);
    part.top.assign(part.w, 0);
    part.pixels = 0;
    for (int j = 0; j < part.h; ++j) {
        auto r = part.runs[j];
        for (size_t k = 0; k + 1 < r.size(); k += 2) part.pixels += r[k + 1] - r[k];
        if (!r.empty()) part.left[j] = r.front(), part.right[j] = r.back();
    }
    for (int i = 0; i < part.w; ++i) {
        auto r = part.col_runs[i];
        if (!r.empty()) part.bottom[i] = r.front(), part.top[i] = r.back();
    }
    part.full = part.pixels == long(part.w) * part.h;
    part.left_far = part.left, part.right_far = part.right;
    part.bottom_far = part.bottom, part.top_far = part.top;
    for (int j = 0; j < part.h; ++j)
        if (part.runs[j].empty())
            part.left_far[j] = RasterPart::kFar, part.right_far[j] = -RasterPart::kFar;
    for (int i = 0; i < part.w; ++i)
        if (part.col_runs[i].empty())
            part.bottom_far[i] = RasterPart::kFar, part.top_far[i] = -RasterPart::kFar;
    part.left_runs = profile_runs(part.left_far);
    part.bottom_runs = profile_runs(part.bottom_far);
    part.row_spans = nonempty_spans(part.left_runs);
    part.col_spans = nonempty_spans(part.bottom_runs);
    part.right_sum = part.top_sum = 0;
    for (int j = 0; j < part.h; ++j)
        if (!part.runs[j].empty()) part.right_sum += part.right[j];
    for (int i = 0; i < part.w; ++i)
        if (!part.col_runs[i].empty()) part.top_sum += part.top[i];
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
    // A part of 1e300 mm (a typo in an expression) must not reach int pixel counts.
    const Vec2 extent = (b.max - b.min) / pixel;
    if (!raster_size_ok(extent.x, extent.y)) {
        char what[160];
        std::snprintf(what, sizeof what,
                      "a part of %g x %g at %g per pixel is too large to rasterise",
                      b.max.x - b.min.x, b.max.y - b.min.y, pixel);
        throw GeometryRangeError(what);
    }
    Vec2 origin{std::floor(b.min.x / pixel) * pixel - pixel,
                std::floor(b.min.y / pixel) * pixel - pixel};
    Bounds2 box;
    if (axis_rectangle(rotated, box)) {
        const Vec2 lo = (box.min - origin) / pixel, hi = (box.max - origin) / pixel;
        const int x0 = int(std::floor(lo.x + kEps)), x1 = int(std::ceil(hi.x - kEps));
        const int y0 = int(std::floor(lo.y + kEps)), y1 = int(std::ceil(hi.y - kEps));
        if (x1 > x0 && y1 > y0) {
            part.w = x1 - x0, part.h = y1 - y0;
            part.offset = {origin.x + x0 * pixel, origin.y + y0 * pixel};
            part.runs.v.reserve(2 * part.h);
            for (int j = 0; j < part.h; ++j)
                part.runs.v.push_back(0), part.runs.v.push_back(part.w), part.runs.end_line();
            for (int i = 0; i < part.w; ++i)
                part.col_runs.v.push_back(0), part.col_runs.v.push_back(part.h),
                    part.col_runs.end_line();
            fill_profiles(part);
            return part;
        }
    }
    int fw = int(std::ceil((b.max.x - origin.x) / pixel)) + 2;
    int fh = int(std::ceil((b.max.y - origin.y) / pixel)) + 2;
    RunLines rows = scan_runs(rotated, origin, pixel, fh, false);
    RunLines cols = scan_runs(rotated, origin, pixel, fw, true);
    int x0 = fw, x1 = -1, y0 = fh, y1 = -1;
    for (int j = 0; j < fh; ++j) {
        auto r = rows[j];
        if (r.empty()) continue;
        y0 = std::min(y0, j), y1 = std::max(y1, j);
        x0 = std::min(x0, r.front()), x1 = std::max(x1, r.back() - 1);
    }
    if (x1 < 0) return part;
    part.w = x1 - x0 + 1;
    part.h = y1 - y0 + 1;
    part.offset = {origin.x + x0 * pixel, origin.y + y0 * pixel};
    part.runs = crop(rows, y0, y1, x0);
    part.col_runs = crop(cols, x0, x1, y0);
    fill_profiles(part);
    return part;
}

PartRasters rasterize_orientations(const Paths& outline, double pixel,
                                   const std::vector<double>& rotations_deg) {
    PartRasters r;
    r.area = std::abs(area(outline));
    for (double deg : rotations_deg) {
        RasterPart p = rasterize_part(outline, pixel, deg);
        for (int k = 0; k < int(r.orientations.size()) && p.same_as < 0; ++k) {
            const RasterPart& q = r.orientations[k];
            if (q.same_as < 0 && q.w == p.w && q.h == p.h && q.runs.v == p.runs.v) p.same_as = k;
        }
        r.orientations.push_back(std::move(p));
    }
    return r;
}

Vec2 placement_translation(const RasterPart& r, double pixel, int x, int y) {
    return Vec2{x * pixel, y * pixel} - r.offset;
}

}  // namespace fab::furniture
