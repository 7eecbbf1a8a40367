#include "slicer/skirt_brim.h"

#include <algorithm>
#include <cmath>

namespace fab::slicer {

Path convex_hull(std::vector<Vec2> pts) {
    std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    Path h(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
        h[k++] = pts[i];
    }
    h.resize(k - 1);
    return h;  // counter-clockwise
}

std::vector<ExtrusionPath> make_skirt(const Paths& footprint, const PrintSettings& s, const Flow& f,
                                      int extruder) {
    std::vector<ExtrusionPath> out;
    if (s.skirts <= 0 || footprint.empty()) return out;
    std::vector<Vec2> pts;
    for (const Path& p : footprint) pts.insert(pts.end(), p.begin(), p.end());
    Path hull = convex_hull(pts);
    if (hull.size() < 3) return out;
    double len = 0;
    double dist = s.skirt_distance + f.spacing();  // PrusaSlicer's first loop distance
    for (int i = 0; i < s.skirts || (s.min_skirt_length > 0 &&
                                     len * f.mm3_per_mm() * filament_per_mm3(s, extruder) <
                                         s.min_skirt_length);
         ++i) {
        Paths ring = offset({hull}, dist + i * f.spacing(), JoinType::Round, 3, 0.02);
        for (Path& r : ring) {
            ExtrusionPath e;
            len += perimeter(r);
            e.polyline = std::move(r);
            e.role = Role::SkirtBrim;
            e.extruder = extruder;
            e.width = f.width;
            e.height = f.height;
            e.closed = true;
            out.push_back(std::move(e));
        }
        if (i > 1000) break;
    }
    std::reverse(out.begin(), out.end());  // PrusaSlicer prints the outermost skirt loop first
    return out;
}

std::vector<ExtrusionPath> make_brim(const Paths& first_layer, const PrintSettings& s, const Flow& f,
                                     int extruder) {
    std::vector<ExtrusionPath> out;
    if (s.brim_width <= 0 || first_layer.empty()) return out;
    Paths outers;
    for (const PolygonWithHoles& p : to_polygons(first_layer)) outers.push_back(p.outer);
    int loops = int(std::floor(s.brim_width / f.spacing() + 0.5));
    for (int i = 0; i < loops; ++i) {
        Paths ring = offset(outers, f.width / 2 + i * f.spacing(), JoinType::Round, 3, 0.02);
        for (Path& r : ring) {
            if (!is_ccw(r)) continue;
            ExtrusionPath e;
            e.polyline = std::move(r);
            e.role = Role::SkirtBrim;
            e.extruder = extruder;
            e.width = f.width;
            e.height = f.height;
            e.closed = true;
            e.depth = -1 - i;
            out.push_back(std::move(e));
        }
    }
    return out;
}

}  // namespace fab::slicer
