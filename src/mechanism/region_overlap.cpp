#include "mechanism/region_overlap.h"

#include <algorithm>
#include <cmath>

namespace fab::mechanism {

namespace {

struct Segment {
    Vec2 p, q;
    Bounds2 box;
};

bool boxes_meet(const Bounds2& a, const Bounds2& b, double eps) {
    return a.min.x <= b.max.x + eps && b.min.x <= a.max.x + eps && a.min.y <= b.max.y + eps &&
           b.min.y <= a.max.y + eps;
}

// The edges of p whose boxes meet `window`.
std::vector<Segment> edges_in(const Paths& p, const Bounds2& window, double eps) {
    std::vector<Segment> out;
    for (const Path& ring : p)
        for (size_t k = 0; k < ring.size(); ++k) {
            Segment s{ring[k], ring[(k + 1) % ring.size()], {}};
            s.box.add(s.p);
            s.box.add(s.q);
            if (boxes_meet(s.box, window, eps)) out.push_back(s);
        }
    return out;
}

// Whether the segments may cross or touch: only a clear separation (both ends of one strictly on
// one side of the other's line, beyond rounding) says no.
bool may_meet(const Segment& s, const Segment& t, double eps) {
    if (!boxes_meet(s.box, t.box, eps)) return false;
    auto side = [eps](Vec2 a, Vec2 b, Vec2 c) {
        const double l = distance(a, b);
        const double d = cross(b - a, c - a);
        return d > eps * l ? 1 : d < -eps * l ? -1 : 0;
    };
    const int d1 = side(s.p, s.q, t.p), d2 = side(s.p, s.q, t.q);
    if (d1 != 0 && d1 == d2) return false;
    const int d3 = side(t.p, t.q, s.p), d4 = side(t.p, t.q, s.q);
    return !(d3 != 0 && d3 == d4);
}

// Some edge of a meets some edge of b (edges bucketed on a grid over the window).
bool boundaries_meet(std::vector<Segment> ea, const std::vector<Segment>& eb, const Bounds2& window,
                     double eps) {
    const int g = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(ea.size()))), 1, 32);
    const Vec2 size = window.size();
    const double cx = std::max(size.x, 1e-9) / g, cy = std::max(size.y, 1e-9) / g;
    auto cell = [&](double v, double lo, double c) {
        return std::clamp(static_cast<int>(std::floor((v - lo) / c)), 0, g - 1);
    };
    std::vector<std::vector<int>> grid(static_cast<size_t>(g) * g);
    auto visit = [&](const Bounds2& b, auto&& f) {
        const int x0 = cell(b.min.x - eps, window.min.x, cx),
                  x1 = cell(b.max.x + eps, window.min.x, cx);
        const int y0 = cell(b.min.y - eps, window.min.y, cy),
                  y1 = cell(b.max.y + eps, window.min.y, cy);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x)
                if (f(grid[static_cast<size_t>(y) * g + x])) return true;
        return false;
    };
    for (size_t k = 0; k < ea.size(); ++k)
        visit(ea[k].box, [&](std::vector<int>& c) {
            c.push_back(static_cast<int>(k));
            return false;
        });
    for (const Segment& s : eb)
        if (visit(s.box, [&](std::vector<int>& c) {
                for (int k : c)
                    if (may_meet(ea[k], s, eps)) return true;
                return false;
            }))
            return true;
    return false;
}

// Whether a ring of `inner` has its first vertex inside `outer` (even–odd over all its rings,
// which is the fill of a boolean's result).
bool ring_inside(const Paths& inner, const Paths& outer, const Bounds2& outer_box) {
    for (const Path& ring : inner) {
        if (ring.empty()) continue;
        const Vec2 v = ring[0];
        if (v.x < outer_box.min.x || v.x > outer_box.max.x || v.y < outer_box.min.y ||
            v.y > outer_box.max.y)
            continue;
        bool in = false;
        for (const Path& r : outer)
            for (size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
                if ((r[i].y > v.y) != (r[j].y > v.y) &&
                    v.x < r[j].x + (r[i].x - r[j].x) * (v.y - r[j].y) / (r[i].y - r[j].y))
                    in = !in;
        if (in) return true;
    }
    return false;
}

}  // namespace

bool may_overlap(const Paths& a, const Paths& b) {
    const Bounds2 ba = bounds(a), bb = bounds(b);
    if (ba.empty() || bb.empty()) return false;
    const double eps = 1e-6;  // mm, far above rounding and far below the booleans' grid
    if (!boxes_meet(ba, bb, eps)) return false;
    Bounds2 window;
    window.min = {std::max(ba.min.x, bb.min.x) - eps, std::max(ba.min.y, bb.min.y) - eps};
    window.max = {std::min(ba.max.x, bb.max.x) + eps, std::min(ba.max.y, bb.max.y) + eps};
    const std::vector<Segment> ea = edges_in(a, window, eps), eb = edges_in(b, window, eps);
    if (!ea.empty() && !eb.empty() && boundaries_meet(ea, eb, window, eps)) return true;
    return ring_inside(b, a, ba) || ring_inside(a, b, bb);
}

}  // namespace fab::mechanism
