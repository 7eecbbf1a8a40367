// Thesis 1.3 "Rampart": geometry from the hole-free silhouette, two offsets, start points.
#include "slicer/cleancolor/rampart.h"

#include <algorithm>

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

std::vector<Stroke> rampart_strokes(const Rampart& r, const std::vector<Vec2>& offsets,
                                    const RampartParams& params) {
    std::vector<Stroke> out;
    const int n = std::max<int>(1, int(offsets.size()));
    const Paths* walls[2] = {&r.inner_wall, &r.outer_wall};
    for (int w = 0; w < 2; ++w) {
        const int e = w % n;
        Vec2 dir;  // where the idle nozzles are, seen from the printing one
        for (int i = 0; i < int(offsets.size()); ++i)
            if (i != e) dir += offsets[i] - offsets[e];
        for (const Path& ring : *walls[w]) {
            if (ring.size() < 3) continue;
            Stroke s;
            s.closed = true;
            s.extruder = e;
            s.role = Role::Rampart;
            s.width = params.width;
            int k0 = norm(dir) > 0 ? extreme_vertex(ring, dir) : 0;
            s.points.assign(ring.begin() + k0, ring.end());
            s.points.insert(s.points.end(), ring.begin(), ring.begin() + k0);
            out.push_back(std::move(s));
        }
    }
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
