// Thesis 1.3 "Rampart": geometry from the hole-free silhouette, two offsets, start points.
#include "slicer/cleancolor/rampart.h"

#include <algorithm>
#include <cmath>

namespace fab::cleancolor {

namespace {

Paths outers_only(const Paths& p) {
    Paths out;
    for (const PolygonWithHoles& poly : to_polygons(p)) out.push_back(poly.outer);
    return out;
}

// Balanced pairwise union keeps Clipper's inputs small.
Paths unite_all(std::vector<Paths> sets) {
    if (sets.empty()) return {};
    while (sets.size() > 1) {
        std::vector<Paths> next;
        for (size_t k = 0; k + 1 < sets.size(); k += 2) next.push_back(unite(sets[k], sets[k + 1]));
        if (sets.size() % 2) next.push_back(std::move(sets.back()));
        sets = std::move(next);
    }
    return normalize(sets[0]);
}

}  // namespace

Paths silhouette(const std::vector<ColorLayer>& layers) {
    std::vector<Paths> sets;
    for (const ColorLayer& l : layers) {
        Paths all;
        for (const Paths& r : l.regions) all.insert(all.end(), r.begin(), r.end());
        // Holes of a layer are covered from above by other layers or removed below anyway.
        if (!all.empty()) sets.push_back(outers_only(normalize(all)));
    }
    return outers_only(unite_all(std::move(sets)));
}

Rampart rampart_from_silhouette(const Paths& sil, const RampartParams& params) {
    Rampart r;
    r.silhouette = sil;
    const double arc = 0.005;
    auto ring_at = [&](double distance) {
        Paths rings = outers_only(offset(sil, distance, JoinType::Round, 3.0, arc));
        if (params.resolution > 0)
            for (Path& ring : rings) ring = douglas_peucker(ring, params.resolution, true);
        return rings;
    };
    r.inner_wall = ring_at(params.gap);
    r.outer_wall = ring_at(params.gap + params.spacing);
    r.channel = ring_at(params.gap + params.spacing / 2);
    return r;
}

Rampart rampart(const std::vector<ColorLayer>& layers, const RampartParams& params) {
    return rampart_from_silhouette(silhouette(layers), params);
}

int extreme_vertex(const Path& ring, Vec2 direction) {
    int best = 0;
    for (int k = 1; k < int(ring.size()); ++k)
        if (dot(ring[k], direction) > dot(ring[best], direction)) best = k;
    return best;
}

namespace {

// The ring's vertices and points between them at most `step` apart.
Path densify(const Path& ring, double step) {
    Path out;
    for (size_t k = 0; k < ring.size(); ++k) {
        const Vec2 a = ring[k], b = ring[(k + 1) % ring.size()];
        const int parts = std::max(1, int(std::ceil(distance(a, b) / step)));
        for (int t = 0; t < parts; ++t) out.push_back(a + (b - a) * (double(t) / parts));
    }
    return out;
}

Vec2 vertex_mean(const Path& ring) {
    Vec2 c;
    for (Vec2 q : ring) c += q;
    return c * (1.0 / double(ring.size()));
}

// Per point: the only extruder whose idle nozzles' ghosts (q + offsets[i] - offsets[e]) land on
// the silhouette the fewest times, or -1 where several tie.
std::vector<int> forced_extruders(const Path& q, const Paths& sil,
                                  const std::vector<Vec2>& offsets) {
    const int n = int(offsets.size());
    std::vector<int> forced(q.size(), -1);
    for (size_t k = 0; k < q.size(); ++k) {
        int best_hits = 1 << 30, ties = 0;
        for (int e = 0; e < n; ++e) {
            int hits = 0;
            for (int i = 0; i < n; ++i)
                if (i != e) hits += point_in_paths(q[k] + offsets[i] - offsets[e], sil);
            if (hits < best_hits)
                best_hits = hits, ties = 1, forced[k] = e;
            else if (hits == best_hits)
                ++ties;
        }
        if (ties > 1) forced[k] = -1;
    }
    return forced;
}

// The extruder printing each point of the ring. Where one extruder keeps its idle nozzles off
// the part, that one; a free stretch between two of them is cut in its middle, as far from the
// part as their ghosts get. With no such point (a part smaller than the offsets), the extruder
// whose idle nozzles are farthest out from the ring's centre: on a convex ring that is the
// half on their side, where the ghosts all lie outside the part.
std::vector<int> wall_extruders(const Path& q, const Paths& sil, const std::vector<Vec2>& offsets) {
    const int m = int(q.size()), n = int(offsets.size());
    std::vector<int> who = forced_extruders(q, sil, offsets);
    int k0 = 0;  // a forced point
    while (k0 < m && who[k0] < 0) ++k0;
    if (k0 == m) {
        const Vec2 c = vertex_mean(q);
        for (int k = 0; k < m; ++k) {
            double best_away = -1e300;
            for (int e = 0; e < n; ++e) {
                double away = 0;
                for (int i = 0; i < n; ++i)
                    if (i != e) away += dot(q[k] - c, offsets[i] - offsets[e]);
                if (away > best_away) best_away = away, who[k] = e;
            }
        }
        return who;
    }
    for (int a = 1; a <= m; ++a) {  // free runs after the forced point k0 + a - 1
        const int before = who[(k0 + a - 1) % m];
        if (who[(k0 + a) % m] >= 0) continue;
        int b = a;
        while (who[(k0 + b) % m] < 0) ++b;
        const int after = who[(k0 + b) % m];
        for (int k = a; k < b; ++k) who[(k0 + k) % m] = k < (a + b) / 2 ? before : after;
        a = b;
    }
    return who;
}

Stroke wall_stroke(Path points, bool closed, int e, const RampartParams& params) {
    Stroke s;
    s.points = std::move(points);
    s.closed = closed;
    s.extruder = e;
    s.role = Role::Rampart;
    s.width = params.width;
    return s;
}

// One ring cut into arcs, one per run of points with the same extruder (each arc ends on the
// next one's first point); none when one extruder takes the whole ring (`whole` is set to it).
std::vector<Stroke> ring_arcs(const Path& ring, const Paths& sil, const std::vector<Vec2>& offsets,
                              const RampartParams& params, int& whole) {
    const Path q = densify(ring, params.width);
    const int m = int(q.size());
    const std::vector<int> who = wall_extruders(q, sil, offsets);
    int k0 = 0;
    while (k0 < m && who[k0] == who[(k0 + m - 1) % m]) ++k0;
    std::vector<Stroke> out;
    whole = who[0];
    if (k0 == m) return out;
    for (int a = 0; a < m;) {
        int b = a + 1;
        while (b < m && who[(k0 + b) % m] == who[(k0 + a) % m]) ++b;
        Path arc;
        for (int k = a; k <= b; ++k) arc.push_back(q[(k0 + k) % m]);
        if (params.resolution > 0) arc = douglas_peucker(arc, params.resolution, false);
        out.push_back(wall_stroke(std::move(arc), false, who[(k0 + a) % m], params));
        a = b;
    }
    return out;
}

// A ring printed whole by e, from the point farthest along where its idle nozzles are.
Stroke closed_wall(const Path& ring, int e, const std::vector<Vec2>& offsets,
                   const RampartParams& params) {
    Vec2 dir;
    for (int i = 0; i < int(offsets.size()); ++i)
        if (i != e) dir += offsets[i] - offsets[e];
    const int k0 = norm(dir) > 0 ? extreme_vertex(ring, dir) : 0;
    Path pts(ring.begin() + k0, ring.end());
    pts.insert(pts.end(), ring.begin(), ring.begin() + k0);
    return wall_stroke(std::move(pts), true, e, params);
}

}  // namespace

std::vector<Stroke> rampart_strokes(const Rampart& r, const std::vector<Vec2>& offsets,
                                    const RampartParams& params) {
    const int n = std::max<int>(1, int(offsets.size()));
    const Paths* walls[2] = {&r.inner_wall, &r.outer_wall};
    // pieces[w][e]: extruder e's pieces of wall w.
    std::vector<std::vector<Stroke>> pieces[2];
    for (int w = 0; w < 2; ++w) {
        pieces[w].resize(n);
        for (const Path& ring : *walls[w]) {
            if (ring.size() < 3) continue;
            std::vector<Stroke> arcs;
            int whole = 0;
            if (n > 1) arcs = ring_arcs(ring, r.silhouette, offsets, params, whole);
            if (arcs.empty()) arcs.push_back(closed_wall(ring, whole, offsets, params));
            for (Stroke& s : arcs) pieces[w][s.extruder].push_back(std::move(s));
        }
    }
    // Extruder by extruder from 0, each its inner pieces then its outer ones: the rampart ends
    // on the outer wall, as the thesis's (1.3) does.
    std::vector<Stroke> out;
    for (int e = 0; e < n; ++e)
        for (int w = 0; w < 2; ++w)
            for (Stroke& s : pieces[w][e]) out.push_back(std::move(s));
    return out;
}

const char* role_name(Role r) {
    switch (r) {
        case Role::ExternalPerimeter:
            return "External perimeter";
        case Role::Perimeter:
            return "Perimeter";
        case Role::Infill:
            return "Internal infill";
        case Role::SolidInfill:
            return "Solid infill";
        case Role::Rampart:
            return "Rampart";
        case Role::Refill:
            return "Refill";
        case Role::Other:
            return "Other";
    }
    return "Other";
}

}  // namespace fab::cleancolor
