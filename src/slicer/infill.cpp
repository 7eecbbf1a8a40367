#include "slicer/infill.h"

#include <algorithm>
#include <cmath>

#include "slicer/infill_connect.h"

namespace fab::slicer {

namespace {

// Parallel lines (in a frame rotated by `angle`) every `spacing`, shifted by `shift`, across b.
Paths parallel_lines(const Bounds2& b, double spacing, double shift) {
    Paths lines;
    long k0 = long(std::ceil((b.min.x - shift) / spacing));
    long k1 = long(std::floor((b.max.x - shift) / spacing));
    for (long k = k0; k <= k1; ++k) {
        double x = shift + double(k) * spacing;
        lines.push_back({{x, b.min.y - 1}, {x, b.max.y + 1}});
    }
    return lines;
}

// Honeycomb walls of hexagons with side a: zig-zag rows every 1.5 a joined by vertical edges.
Paths honeycomb_lines(const Bounds2& b, double a) {
    Paths lines;
    const double w = std::sqrt(3.0) * a;  // hexagon width
    const double row = 1.5 * a;
    long r0 = long(std::floor((b.min.y - a) / row)), r1 = long(std::ceil((b.max.y + a) / row));
    long c0 = long(std::floor(b.min.x / (w / 2))) - 2, c1 = long(std::ceil(b.max.x / (w / 2))) + 2;
    for (long r = r0; r <= r1; ++r) {
        double y = double(r) * row;
        Path zig;
        for (long c = c0; c <= c1; ++c) {
            bool up = ((c + r) % 2 + 2) % 2 == 1;
            zig.push_back({double(c) * w / 2, y + (up ? a / 2 : 0)});
            if (up) lines.push_back({{double(c) * w / 2, y + a / 2}, {double(c) * w / 2, y + row}});
        }
        lines.push_back(std::move(zig));
    }
    return lines;
}

double total_length(const Paths& lines) {
    double l = 0;
    for (const Path& p : lines)
        for (size_t k = 1; k < p.size(); ++k) l += distance(p[k - 1], p[k]);
    return l;
}

}  // namespace

std::vector<ExtrusionPath> fill_area(const Paths& area, const InfillParams& p) {
    std::vector<ExtrusionPath> out;
    if (area.empty() || p.density <= 0) return out;
    const double s = p.flow.spacing() / std::min(1.0, p.density);
    struct Set {
        double angle;  // degrees
        double spacing, shift;
    };
    std::vector<Set> sets;
    double base = p.angle_deg;
    bool honeycomb = false;
    switch (p.pattern) {
        case FillPattern::Grid:
            sets = {{base, 2 * s, 0}, {base + 90, 2 * s, 0}};
            break;
        case FillPattern::Triangles:
            sets = {{base, 3 * s, 0}, {base + 60, 3 * s, 0}, {base + 120, 3 * s, 0}};
            break;
        case FillPattern::Stars:
            sets = {{base, 3 * s, 0}, {base + 60, 3 * s, 0}, {base + 120, 3 * s, 1.5 * s}};
            break;
        case FillPattern::Honeycomb:
            honeycomb = true;
            break;
        default:  // rectilinear, line, monotonic, concentric (as rectilinear)
            sets = {
                {base + (p.pattern != FillPattern::Line && p.layer_index % 2 ? 90.0 : 0.0), s, 0}};
            break;
    }
    Paths pieces;
    if (honeycomb) {
        // wall density: 2 s / (sqrt 3 a) of the area is covered by walls of spacing s
        double a = 2 * p.flow.spacing() / (std::sqrt(3.0) * std::min(1.0, p.density));
        double rad = deg2rad(base - 90);
        Paths local = rotate(area, -rad);
        Paths lines = honeycomb_lines(bounds(local), a);
        pieces = rotate(clip_polylines(lines, local), rad);
    } else {
        for (const Set& set : sets) {
            double rad = deg2rad(set.angle - 90);
            Paths local = rotate(area, -rad);
            Paths lines = parallel_lines(bounds(local), set.spacing, set.shift);
            Paths clipped = rotate(clip_polylines(lines, local), rad);
            pieces.insert(pieces.end(), clipped.begin(), clipped.end());
        }
    }
    // Lines joined along the boundary (PrusaSlicer's infill anchors; solid areas as zig-zags):
    // fewer travels, and in solid areas no hop between neighbouring lines over fresh plastic.
    // A solid line's neighbour ends ~spacing / sin(angle to the boundary) away along it.
    const bool solid = p.role == Role::SolidInfill || p.role == Role::TopSolidInfill ||
                       p.role == Role::BridgeInfill;
    if ((p.role == Role::InternalInfill || solid) && pieces.size() > 1)
        pieces = connect_along_boundary(pieces, area, (solid ? 6 : 3) * s);
    const double min_len = p.flow.width * 0.5;
    for (Path& piece : pieces) {
        if (piece.size() < 2 || total_length({piece}) < min_len) continue;
        ExtrusionPath e;
        e.polyline = std::move(piece);
        e.role = p.role;
        e.extruder = p.extruder;
        e.width = p.flow.width;
        e.height = p.flow.height;
        out.push_back(std::move(e));
    }
    return out;
}

double bridge_angle(const Paths& area, const Paths& below) {
    // The direction in which the most line length ends on both sides on material below.
    Paths anchors = intersection(offset(area, 0.5), below);
    if (anchors.empty()) return 0;
    double best_angle = 0, best_score = -1;
    Bounds2 b = bounds(area);
    double step = std::max(0.5, std::max(b.size().x, b.size().y) / 40);
    for (int deg = 0; deg < 180; deg += 15) {
        double rad = deg2rad(deg);
        Paths local = rotate(area, -rad);
        Paths loc_anchor = rotate(anchors, -rad);
        Paths lines = clip_polylines(parallel_lines(bounds(local), step, 0), local);
        double score = 0;
        for (const Path& l : lines) {
            bool a = point_in_paths(l.front() - Vec2{0, 0.25}, loc_anchor) ||
                     point_in_paths(l.front(), loc_anchor);
            bool c = point_in_paths(l.back() + Vec2{0, 0.25}, loc_anchor) ||
                     point_in_paths(l.back(), loc_anchor);
            if (a && c) score += total_length({l});
        }
        // prefer short spans for equal anchoring
        score -= 1e-3 * total_length(lines);
        if (score > best_score + 1e-9) best_score = score, best_angle = deg;
    }
    return best_angle + 90;  // lines run along y in the rotated frame
}

SurfaceClasses classify_fill(const Paths& fill, const Paths& top_surface,
                             const Paths& bottom_surface, const Paths& shell, double density,
                             double solid_below_area, bool first_layer, double area_inset) {
    SurfaceClasses c;
    if (fill.empty()) return c;
    c.top = intersection(fill, top_surface);
    Paths rest = difference(fill, c.top);
    if (!first_layer) {
        c.bridge = intersection(rest, bottom_surface);
        rest = difference(rest, c.bridge);
    }
    if (first_layer || density >= 0.9999) {
        c.solid = rest;
        return c;
    }
    c.solid = intersection(rest, shell);
    Paths sparse = difference(rest, c.solid);
    Paths small;
    for (const PolygonWithHoles& part : to_polygons(sparse)) {
        Paths one = to_paths({part});
        double a = area_inset > 0 ? area(offset(one, -area_inset)) : area(one);
        if (a <= solid_below_area && density > 0)
            small.insert(small.end(), one.begin(), one.end());
        else
            c.sparse.insert(c.sparse.end(), one.begin(), one.end());
    }
    if (!small.empty()) c.solid = unite(c.solid, small);
    return c;
}

}  // namespace fab::slicer
