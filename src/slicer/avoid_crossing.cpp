#include "slicer/avoid_crossing.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace fab::slicer {

namespace {

std::vector<const Path*> rings_of(const PolygonWithHoles& r) {
    std::vector<const Path*> out{&r.outer};
    for (const Path& h : r.holes) out.push_back(&h);
    return out;
}

bool inside(const PolygonWithHoles& r, Vec2 p) {
    if (point_in_polygon(p, r.outer) == 0) return false;
    for (const Path& h : r.holes)
        if (point_in_polygon(p, h) == 1) return false;  // strictly inside a hole
    return true;
}

double orient(Vec2 a, Vec2 b, Vec2 c) {
    return cross(b - a, c - a);
}

// Proper crossing of segments p-q and u-v (touching and collinear overlaps do not count).
bool crosses(Vec2 p, Vec2 q, Vec2 u, Vec2 v) {
    const double eps = 1e-9;
    double d1 = orient(u, v, p), d2 = orient(u, v, q), d3 = orient(p, q, u), d4 = orient(p, q, v);
    return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) &&
           ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

struct Hit {
    double t;     // along a-b
    size_t ring;  // index in rings_of
    size_t edge;  // edge from vertex `edge` to the next
    Vec2 p;
};

double path_length(const Path& p) {
    double l = 0;
    for (size_t k = 1; k < p.size(); ++k) l += distance(p[k - 1], p[k]);
    return l;
}

// Boundary walk on `ring` from h1 to h2 (both on it), the shorter way round.
Path walk(const Path& ring, const Hit& h1, const Hit& h2) {
    const size_t n = ring.size();
    Path fwd{h1.p}, bwd{h1.p};
    for (size_t k = (h1.edge + 1) % n;; k = (k + 1) % n) {  // h1.edge+1 ... h2.edge
        fwd.push_back(ring[k]);
        if (k == h2.edge) break;
    }
    for (size_t k = h1.edge;; k = (k + n - 1) % n) {  // h1.edge ... h2.edge+1
        if (k == h2.edge) break;
        bwd.push_back(ring[k]);
    }
    fwd.push_back(h2.p);
    bwd.push_back(h2.p);
    return path_length(fwd) <= path_length(bwd) ? fwd : bwd;
}

}  // namespace

bool segment_inside(const PolygonWithHoles& region, Vec2 a, Vec2 b) {
    for (const Path* r : rings_of(region)) {
        const size_t n = r->size();
        for (size_t k = 0; k < n; ++k)
            if (crosses(a, b, (*r)[k], (*r)[(k + 1) % n])) return false;
    }
    return inside(region, (a + b) * 0.5);
}

Path route_inside(const PolygonWithHoles& region, Vec2 a, Vec2 b) {
    if (segment_inside(region, a, b)) return {b};
    std::vector<const Path*> rings = rings_of(region);
    std::vector<Hit> hits;
    Vec2 d = b - a;
    for (size_t ri = 0; ri < rings.size(); ++ri) {
        const Path& r = *rings[ri];
        for (size_t k = 0; k < r.size(); ++k) {
            Vec2 u = r[k], e = r[(k + 1) % r.size()] - u;
            double den = cross(d, e);
            if (std::abs(den) < 1e-15) continue;
            double t = cross(u - a, e) / den, s = cross(u - a, d) / den;
            if (t > 0 && t < 1 && s >= 0 && s < 1) hits.push_back({t, ri, k, a + d * t});
        }
    }
    std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) { return x.t < y.t; });
    // a is inside: hits pair up as (leave, re-enter) through the same ring
    Path pts{a};
    for (size_t k = 0; k + 1 < hits.size(); k += 2) {
        if (hits[k].ring != hits[k + 1].ring) return {b};  // touching or degenerate: give up
        Path w = walk(*rings[hits[k].ring], hits[k], hits[k + 1]);
        pts.insert(pts.end(), w.begin(), w.end());
    }
    pts.push_back(b);
    // pull the string: from each kept point go as far along as the shortcut stays inside
    Path out;
    size_t i = 0;
    while (i + 1 < pts.size()) {
        size_t j = i + 1;
        while (j + 1 < pts.size() && segment_inside(region, pts[i], pts[j + 1])) ++j;
        if (!segment_inside(region, pts[i], pts[j]) && distance(pts[i], pts[j]) > 1e-6)
            return {b};  // the walk itself left the region (should not happen)
        out.push_back(pts[j]);
        i = j;
    }
    return out;
}

namespace {

// True when the polyline from a through `path` stays inside `region`.
bool path_inside(const PolygonWithHoles& region, Vec2 a, const Path& path) {
    for (const Vec2& b : path) {
        if (distance(a, b) > 1e-6 && !segment_inside(region, a, b)) return false;
        a = b;
    }
    return true;
}

}  // namespace

AvoidCrossingFigures avoid_crossing_perimeters(std::vector<Layer>& layers, double inset) {
    std::atomic<long> routed{0}, straight{0};
    tbb::parallel_for(size_t(0), layers.size(), [&](size_t l) {
        Layer& layer = layers[l];
        Paths all;
        for (const LayerRegion& r : layer.regions)
            all.insert(all.end(), r.slices.begin(), r.slices.end());
        std::vector<PolygonWithHoles> islands;
        for (PolygonWithHoles& p : to_polygons(offset(normalize(all), -inset))) {
            p.outer = douglas_peucker(p.outer, 0.02);
            for (Path& h : p.holes) h = douglas_peucker(h, 0.02);
            if (p.outer.size() >= 3) islands.push_back(std::move(p));
        }
        auto island_of = [&](Vec2 q) -> int {
            for (size_t k = 0; k < islands.size(); ++k)
                if (inside(islands[k], q)) return int(k);
            return -1;
        };
        std::vector<ExtrusionPath> out;
        out.reserve(layer.paths.size());
        bool have_prev = false;  // the previous path: an extrusion, where it ends, its tool
        Vec2 a;
        int prev_extruder = -1;
        for (size_t k = 0; k < layer.paths.size(); ++k) {
            ExtrusionPath& e = layer.paths[k];
            if (have_prev && e.travel && e.extruder == prev_extruder &&
                k + 1 < layer.paths.size()) {
                // A planned travel (Clean Color) that leaves the island it starts and ends in.
                const ExtrusionPath& next = layer.paths[k + 1];
                int ia = island_of(a);
                if (ia >= 0 && !next.travel && !next.polyline.empty() &&
                    next.extruder == e.extruder && island_of(next.polyline.front()) == ia &&
                    !path_inside(islands[size_t(ia)], a, e.polyline)) {
                    Path route = route_inside(islands[size_t(ia)], a, next.polyline.front());
                    if (path_inside(islands[size_t(ia)], a, route)) {
                        e.polyline = std::move(route);
                        ++routed;
                    } else {
                        ++straight;
                    }
                }
            }
            if (have_prev && !e.travel && !e.polyline.empty() && e.extruder == prev_extruder) {
                Vec2 b = e.polyline.front();
                int ia = island_of(a);
                if (ia >= 0 && distance(a, b) > 1e-3 &&
                    !segment_inside(islands[size_t(ia)], a, b)) {
                    Path route =
                        island_of(b) == ia ? route_inside(islands[size_t(ia)], a, b) : Path{};
                    if (route.size() > 1) {
                        ExtrusionPath t;
                        t.travel = true;
                        t.extruder = e.extruder;
                        t.role = e.role;
                        t.polyline = std::move(route);
                        out.push_back(std::move(t));
                        ++routed;
                    } else {
                        ++straight;
                    }
                }
            }
            have_prev = !e.travel && !e.polyline.empty();
            if (have_prev) a = e.closed ? e.polyline.front() : e.polyline.back();
            prev_extruder = e.extruder;
            out.push_back(std::move(e));
        }
        layer.paths = std::move(out);
    });
    return {routed.load(), straight.load()};
}

}  // namespace fab::slicer
