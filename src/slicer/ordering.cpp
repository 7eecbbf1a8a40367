#include "slicer/ordering.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>

namespace fab::slicer {

namespace {

size_t nearest_vertex(const Path& p, Vec2 q) {
    size_t best = 0;
    double bd = std::numeric_limits<double>::max();
    for (size_t k = 0; k < p.size(); ++k) {
        double d = (p[k].x - q.x) * (p[k].x - q.x) + (p[k].y - q.y) * (p[k].y - q.y);
        if (d < bd) bd = d, best = k;
    }
    return best;
}

size_t rear_vertex(const Path& p) {
    size_t best = 0;
    for (size_t k = 1; k < p.size(); ++k)
        if (p[k].y > p[best].y + 1e-9 ||
            (std::abs(p[k].y - p[best].y) <= 1e-9 && p[k].x < p[best].x))
            best = k;
    return best;
}

std::uint64_t mix(std::uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ULL;
    return x ^ (x >> 33);
}

size_t seam_vertex(const ExtrusionPath& loop, const PrintSettings& s, const OrderState& st,
                   int layer_index, size_t loop_index) {
    const Path& p = loop.polyline;
    switch (s.seam_position) {
        case SeamPosition::Nearest:
            return nearest_vertex(p, st.position);
        case SeamPosition::Rear:
            return rear_vertex(p);
        case SeamPosition::Random:
            return size_t(mix(std::uint64_t(layer_index) * 1000003ULL + loop_index) % p.size());
        case SeamPosition::Aligned:
        default: {
            if (st.previous_seams.empty()) return rear_vertex(p);
            // the previous seam closest to this loop, then the loop vertex closest to it
            Vec2 r = p[rear_vertex(p)];
            double bd = std::numeric_limits<double>::max();
            Vec2 target = r;
            for (const Vec2& q : st.previous_seams) {
                double d = distance(p[nearest_vertex(p, q)], q);
                if (d < bd) bd = d, target = q;
            }
            return bd < 2.0 ? nearest_vertex(p, target) : rear_vertex(p);
        }
    }
}

void rotate_to(ExtrusionPath& loop, size_t k) {
    std::rotate(loop.polyline.begin(), loop.polyline.begin() + long(k), loop.polyline.end());
}

Vec2 end_point(const ExtrusionPath& e) {
    return e.closed ? e.polyline.front() : e.polyline.back();
}

// Nearest-neighbour chaining of open paths (reversed when entered from the end).
void chain_open(std::vector<ExtrusionPath>& paths, Vec2& pos, std::vector<ExtrusionPath>& out) {
    std::vector<char> used(paths.size(), 0);
    for (size_t n = 0; n < paths.size(); ++n) {
        size_t best = 0;
        bool rev = false;
        double bd = std::numeric_limits<double>::max();
        for (size_t k = 0; k < paths.size(); ++k) {
            if (used[k]) continue;
            double a = distance(pos, paths[k].polyline.front());
            double b = paths[k].closed ? a : distance(pos, paths[k].polyline.back());
            if (a < bd) bd = a, best = k, rev = false;
            if (b < bd) bd = b, best = k, rev = true;
        }
        used[best] = 1;
        ExtrusionPath e = std::move(paths[best]);
        if (rev) std::reverse(e.polyline.begin(), e.polyline.end());
        pos = end_point(e);
        out.push_back(std::move(e));
    }
}

}  // namespace

void order_layer(Layer& layer, const PrintSettings& s, OrderState& st) {
    std::map<int, std::vector<ExtrusionPath>> by_extruder;
    for (ExtrusionPath& e : layer.paths)
        if (e.polyline.size() >= 2) by_extruder[e.extruder].push_back(std::move(e));
    std::vector<int> extruders;
    if (by_extruder.count(st.extruder)) extruders.push_back(st.extruder);
    for (auto& [e, v] : by_extruder)
        if (e != st.extruder) extruders.push_back(e);
    std::vector<ExtrusionPath> out;
    std::vector<Vec2> seams;
    size_t loop_counter = 0;
    for (int ex : extruders) {
        std::vector<ExtrusionPath>& paths = by_extruder[ex];
        std::vector<ExtrusionPath> skirt, support;
        std::map<int, std::vector<ExtrusionPath>> islands;
        for (ExtrusionPath& e : paths) {
            if (e.role == Role::SkirtBrim)
                skirt.push_back(std::move(e));
            else if (e.role == Role::SupportMaterial || e.role == Role::SupportMaterialInterface)
                support.push_back(std::move(e));
            else
                islands[e.island].push_back(std::move(e));
        }
        // skirt/brim in the order made (outer skirt first, brim inside out), from the nearest point
        for (ExtrusionPath& e : skirt) {
            rotate_to(e, nearest_vertex(e.polyline, st.position));
            st.position = end_point(e);
            out.push_back(std::move(e));
        }
        chain_open(support, st.position, out);
        std::vector<char> done(islands.size(), 0);
        std::vector<std::vector<ExtrusionPath>*> isl;
        for (auto& [id, v] : islands) isl.push_back(&v);
        for (size_t n = 0; n < isl.size(); ++n) {
            size_t best = 0;
            double bd = std::numeric_limits<double>::max();
            for (size_t k = 0; k < isl.size(); ++k) {
                if (done[k]) continue;
                for (const ExtrusionPath& e : *isl[k]) {
                    if (e.depth != 0 || !e.closed) continue;
                    double d =
                        distance(e.polyline[nearest_vertex(e.polyline, st.position)], st.position);
                    if (d < bd) bd = d, best = k;
                }
                if (bd == std::numeric_limits<double>::max()) best = k;
            }
            done[best] = 1;
            std::vector<ExtrusionPath> loops, fills;
            for (ExtrusionPath& e : *isl[best]) (e.closed ? loops : fills).push_back(std::move(e));
            std::stable_sort(
                loops.begin(), loops.end(), [&](const ExtrusionPath& a, const ExtrusionPath& b) {
                    if (a.depth != b.depth)
                        return s.external_perimeters_first ? a.depth < b.depth : a.depth > b.depth;
                    return perimeter(a.polyline) > perimeter(b.polyline);
                });
            auto emit_loops = [&] {
                for (ExtrusionPath& e : loops) {
                    rotate_to(e, seam_vertex(e, s, st, layer.index, loop_counter++));
                    seams.push_back(e.polyline.front());
                    st.position = e.polyline.front();
                    out.push_back(std::move(e));
                }
            };
            if (s.infill_first) {
                chain_open(fills, st.position, out);
                emit_loops();
            } else {
                emit_loops();
                chain_open(fills, st.position, out);
            }
        }
        st.extruder = ex;
    }
    layer.paths = std::move(out);
    st.previous_seams = std::move(seams);
}

}  // namespace fab::slicer
