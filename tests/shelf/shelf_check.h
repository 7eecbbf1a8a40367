// An independent check of a shelf, written from the geometry alone (no call into the synthesis,
// the snapping or the library's stability code): every item sits on the top face of a horizontal
// plank that covers its footprint; no plank cuts into an item, an avoid zone, another plank, the
// room's walls or the floor; the planks that touch form groups that stand on the floor with the
// centre of mass (loaded and unloaded) strictly inside the convex hull of their floor contacts.
// Shared by tests/shelf and bench/shelf_sweep_bench.cpp.
#pragma once
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "shelf/plank.h"

namespace shelf_check {

using fab::shelf::Box;

inline double overlap1(const Box& a, const Box& b, int k) {
    return std::min(a.max[k], b.max[k]) - std::max(a.min[k], b.min[k]);
}
inline bool cuts(const Box& a, const Box& b) {
    for (int k = 0; k < 3; ++k)
        if (overlap1(a, b, k) <= 0.01) return false;
    return true;
}
// Face contact: overlapping on two axes, touching on the third.
inline bool touch(const Box& a, const Box& b) {
    int touching = 0, overlapping = 0;
    for (int k = 0; k < 3; ++k) {
        double o = overlap1(a, b, k);
        if (std::abs(o) <= 1e-3) ++touching;
        if (o > 1e-3) ++overlapping;
    }
    return touching == 1 && overlapping == 2;
}

struct P2 {
    double x, y;
};
inline double cross(P2 o, P2 a, P2 b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
inline std::vector<P2> hull(std::vector<P2> p) {
    std::sort(p.begin(), p.end(),
              [](P2 a, P2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    std::vector<P2> h;
    for (int pass = 0; pass < 2; ++pass) {
        size_t start = h.size();
        for (const P2& q : p) {
            while (h.size() >= start + 2 && cross(h[h.size() - 2], h.back(), q) <= 0) h.pop_back();
            h.push_back(q);
        }
        h.pop_back();
        std::reverse(p.begin(), p.end());
    }
    return h;
}
// Smallest distance from q to the edges of the CCW hull, negative when outside.
inline double inside_by(const std::vector<P2>& h, P2 q) {
    if (h.size() < 3) return -1;
    double m = 1e300;
    for (size_t i = 0; i < h.size(); ++i) {
        P2 a = h[i], b = h[(i + 1) % h.size()];
        double len = std::hypot(b.x - a.x, b.y - a.y);
        m = std::min(m, cross(a, b, q) / len);
    }
    return m;
}

// "" when the shelf passes; otherwise what is wrong.
inline std::string check(const fab::shelf::Shelf& s) {
    std::vector<Box> b;
    for (const auto& p : s.planks) b.push_back(fab::shelf::plank_box(p, s.plank));
    const size_t n = b.size();
    std::vector<int> item_on(s.items.size(), -1);
    for (size_t k = 0; k < s.items.size(); ++k) {
        const Box& it = s.items[k].box;
        for (size_t i = 0; i < n && item_on[k] < 0; ++i)
            if (s.planks[i].horizontal() && std::abs(b[i].max.z - it.min.z) <= 1e-3 &&
                b[i].min.x <= it.min.x + 1e-3 && b[i].max.x >= it.max.x - 1e-3 &&
                b[i].min.y <= it.min.y + 1e-3 && b[i].max.y >= it.max.y - 1e-3)
                item_on[k] = int(i);
        if (item_on[k] < 0) return "item '" + s.items[k].name + "' not on a plank";
    }
    for (size_t i = 0; i < n; ++i) {
        if (b[i].min.z < -1e-3) return "plank below the floor";
        if (s.has_room)
            for (int k = 0; k < 3; ++k)
                if (b[i].min[k] < s.room.min[k] - 1e-3 || b[i].max[k] > s.room.max[k] + 1e-3)
                    return "plank " + std::to_string(i) + " through a wall";
        for (const auto& it : s.items)
            if (cuts(b[i], it.box)) return "plank " + std::to_string(i) + " through " + it.name;
        for (const auto& z : s.avoid)
            if (cuts(b[i], z.box)) return "plank " + std::to_string(i) + " through " + z.name;
        for (size_t j = i + 1; j < n; ++j)
            if (cuts(b[i], b[j])) return "planks " + std::to_string(i) + ", " + std::to_string(j);
        if (s.planks[i].length > s.stock.length + 1e-6) return "plank longer than stock";
    }
    std::vector<int> g(n);
    std::iota(g.begin(), g.end(), 0);
    auto root = [&](int i) {
        while (g[i] != i) i = g[i];
        return i;
    };
    for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j)
            if (touch(b[i], b[j])) g[root(int(i))] = root(int(j));
    for (size_t r = 0; r < n; ++r) {
        if (root(int(r)) != int(r)) continue;
        std::vector<P2> feet;
        double m0 = 0, mx = 0, my = 0, m1 = 0, lx = 0, ly = 0;
        for (size_t i = 0; i < n; ++i) {
            if (root(int(i)) != int(r)) continue;
            double m = b[i].volume() * s.wood_density * 1e-6;
            m0 += m, mx += m * b[i].center().x, my += m * b[i].center().y;
            if (b[i].min.z <= 1e-3)
                for (int c = 0; c < 4; ++c)
                    feet.push_back(
                        {c & 1 ? b[i].max.x : b[i].min.x, c & 2 ? b[i].max.y : b[i].min.y});
        }
        m1 = m0, lx = mx, ly = my;
        for (size_t k = 0; k < s.items.size(); ++k)
            if (root(item_on[k]) == int(r)) {
                double m = s.items[k].mass_kg;
                m1 += m, lx += m * s.items[k].box.center().x, ly += m * s.items[k].box.center().y;
            }
        std::vector<P2> h = hull(feet);
        if (inside_by(h, {mx / m0, my / m0}) <= 0 || inside_by(h, {lx / m1, ly / m1}) <= 0)
            return "the group of plank " + std::to_string(r) + " does not stand";
    }
    return "";
}

}  // namespace shelf_check
