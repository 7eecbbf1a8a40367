#include "furniture/strip_model.h"

#include <algorithm>
#include <cmath>
#include <polyclipping/clipper.hpp>

namespace fab::furniture {

namespace {

// A power of ten giving the strip at least 1e5 grid units across its larger side.
double grid_scale(const NestInstance& inst) {
    double extent = inst.strip_height;
    double area = 0;
    for (const NestItem& it : inst.items) {
        const Bounds2 b = bounds(it.shape);
        extent = std::max({extent, b.size().x, b.size().y});
        area += it.demand * std::abs(signed_area(it.shape));
    }
    extent = std::max(extent, area / inst.strip_height);
    return std::pow(10.0, std::ceil(std::log10(1e5 / extent)));
}

IRing grow(const IRing& r, double delta) {
    ClipperLib::Path p;
    for (IPoint v : r) p.push_back({v.x, v.y});
    ClipperLib::ClipperOffset co(2.0);
    co.AddPath(p, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    ClipperLib::Paths out;
    co.Execute(out, delta);
    const ClipperLib::Path* best = nullptr;
    for (const ClipperLib::Path& q : out)
        if (!best || std::abs(ClipperLib::Area(q)) > std::abs(ClipperLib::Area(*best))) best = &q;
    IRing g;
    if (!best) return r;
    for (const ClipperLib::IntPoint& v : *best) g.push_back({v.X, v.Y});
    if (ClipperLib::Area(*best) < 0) std::reverse(g.begin(), g.end());
    return g;
}

StripShape make_shape(const NestInstance& inst, int kind, double rotation, double scale,
                      double spacing) {
    const NestItem& it = inst.items[kind];
    const Path exact = placed_shape(inst, {it.id, rotation, {0, 0}});
    StripShape s;
    s.kind = kind;
    s.rotation = rotation;
    bool integral = true;
    for (Vec2 v : exact) {
        const double x = v.x * scale, y = v.y * scale;
        const IPoint q{std::int64_t(std::llround(x)), std::int64_t(std::llround(y))};
        integral = integral && double(q.x) == x && double(q.y) == y;
        if (s.ring.empty() || !(s.ring.back() == q)) s.ring.push_back(q);
    }
    if (s.ring.size() > 1 && s.ring.front() == s.ring.back()) s.ring.pop_back();
    // Rounding moves a vertex by at most 0.71 grid unit, the offset's own rounding 0.5 more.
    double delta = 0.5 * spacing * scale + (integral ? 0.0 : 2.0);
    if (spacing > 0) delta += 1.0;
    if (delta > 0) s.ring = grow(s.ring, delta);
    s.box = ring_box(s.ring);
    const Bounds2 b = bounds(exact);
    s.fit = {std::int64_t(std::ceil(-b.min.x * scale - 1e-9)),
             std::int64_t(std::ceil(-b.min.y * scale - 1e-9)),
             std::int64_t(std::ceil(b.max.x * scale - 1e-9)),
             std::int64_t(std::ceil(b.max.y * scale - 1e-9))};
    return s;
}

}  // namespace

StripModel build_strip_model(const NestInstance& inst, double spacing) {
    StripModel m;
    m.scale = grid_scale(inst);
    m.height = std::int64_t(std::floor(inst.strip_height * m.scale + 1e-9));
    m.shapes_of_kind.resize(inst.items.size());
    for (size_t k = 0; k < inst.items.size(); ++k) {
        const NestItem& it = inst.items[k];
        for (double o : it.orientations) {
            StripShape s = make_shape(inst, int(k), o, m.scale, spacing);
            if (s.fit.y1 + s.fit.y0 > m.height) continue;  // taller than the strip
            m.shapes_of_kind[k].push_back(int(m.shapes.size()));
            m.shapes.push_back(std::move(s));
        }
        for (int d = 0; d < it.demand; ++d) {
            m.kind_of_copy.push_back(int(k));
            m.copy_area.push_back(std::abs(signed_area(it.shape)));
        }
    }
    std::vector<IRing> rings;
    for (const StripShape& s : m.shapes) rings.push_back(s.ring);
    m.nfps = std::make_unique<NfpTable>(rings);
    return m;
}

std::int64_t used_length(const StripModel& m, const StripState& s) {
    std::int64_t l = 0;
    for (size_t i = 0; i < s.pos.size(); ++i)
        l = std::max(l, s.pos[i].x + m.shapes[s.shape[i]].fit.x1);
    return l;
}

bool state_from_result(const StripModel& m, const NestInstance& inst, const NestResult& r,
                       StripState& out) {
    const int n = m.copies();
    if (int(r.placements.size()) != n) return false;
    out.shape.assign(n, -1);
    out.pos.assign(n, {});
    std::vector<int> next_copy(inst.items.size(), 0);
    std::vector<int> first_copy(inst.items.size(), 0);
    for (size_t k = 1; k < inst.items.size(); ++k)
        first_copy[k] = first_copy[k - 1] + inst.items[k - 1].demand;
    for (const NestPlacement& p : r.placements) {
        int kind = -1;
        for (size_t k = 0; k < inst.items.size(); ++k)
            if (inst.items[k].id == p.item) kind = int(k);
        if (kind < 0 || next_copy[kind] >= inst.items[kind].demand) return false;
        const int copy = first_copy[kind] + next_copy[kind]++;
        for (int sh : m.shapes_of_kind[kind])
            if (std::abs(m.shapes[sh].rotation - p.rotation) < 1e-9) out.shape[copy] = sh;
        if (out.shape[copy] < 0) return false;
        out.pos[copy] = {std::int64_t(std::llround(p.translation.x * m.scale)),
                         std::int64_t(std::llround(p.translation.y * m.scale))};
    }
    return true;
}

NestResult result_from_state(const StripModel& m, const NestInstance& inst, const StripState& s) {
    NestResult r;
    double length = 0, area = 0;
    for (int i = 0; i < m.copies(); ++i) {
        const StripShape& sh = m.shapes[s.shape[i]];
        NestPlacement p{inst.items[sh.kind].id,
                        sh.rotation,
                        {double(s.pos[i].x) / m.scale, double(s.pos[i].y) / m.scale}};
        length = std::max(length, bounds(placed_shape(inst, p)).max.x);
        area += m.copy_area[i];
        r.placements.push_back(p);
    }
    r.length = length;
    r.density = area / (length * inst.strip_height);
    return r;
}

}  // namespace fab::furniture
