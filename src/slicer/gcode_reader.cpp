#include "slicer/gcode_reader.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace fab::slicer {

namespace {

double distance_to(const Path& p, Vec2 q) {
    double best = std::numeric_limits<double>::max();
    for (size_t k = 1; k < p.size(); ++k) {
        Vec2 a = p[k - 1], d = p[k] - a;
        double l2 = dot(d, d);
        double t = l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
        best = std::min(best, distance(q, a + d * t));
    }
    return best;
}

// An overhang-only loop that runs within a bead spacing of another loop all along is an inner
// perimeter that PrusaSlicer typed "Overhang perimeter", not an external one: drop it.
void drop_inner_overhang_loops(GcodeLayer& L) {
    std::vector<char> keep(L.external_loops.size(), 1);
    for (size_t i = 0; i < L.external_loops.size(); ++i) {
        if (!L.overhang_only[i]) continue;
        const Path& c = L.external_loops[i];
        double len = 0;
        for (size_t k = 1; k < c.size(); ++k) len += distance(c[k - 1], c[k]);
        if (len < 1.0) continue;
        for (size_t j = 0; j < L.external_loops.size() && keep[i]; ++j) {
            if (j == i || !keep[j]) continue;
            size_t near = 0;
            for (const Vec2& q : c) near += distance_to(L.external_loops[j], q) < 0.6;
            double area_i = std::abs(signed_area(c)),
                   area_j = std::abs(signed_area(L.external_loops[j]));
            if (near >= c.size() * 9 / 10 && area_i < area_j) keep[i] = 0;
        }
    }
    std::vector<Path> loops;
    std::vector<char> flags;
    for (size_t i = 0; i < keep.size(); ++i)
        if (keep[i])
            loops.push_back(std::move(L.external_loops[i])), flags.push_back(L.overhang_only[i]);
    L.external_loops = std::move(loops);
    L.overhang_only = std::move(flags);
}

}  // namespace

GcodeInfo summarize_gcode(const GcodeProgram& program) {
    GcodeInfo g;
    g.filament_mm = program.filament_mm;
    g.xy = program.visited;
    g.moves = program.moves;
    double last_layer_z = -1e9;
    std::map<long, size_t> by_z;  // z in 1/100 mm -> layer
    auto layer_at = [&](double zz) -> GcodeLayer& {
        long key = std::lround(zz * 100);
        auto it = by_z.find(key);
        if (it == by_z.end()) {
            it = by_z.emplace(key, g.layers.size()).first;
            g.layers.push_back({});
            g.layers.back().z = double(key) / 100;
        }
        return g.layers[it->second];
    };
    struct Chain {
        Path points;
        double z = 0;
        bool ext = false, over = false, peri = false;
    } chain;
    auto finish_chain = [&] {
        if (chain.points.size() >= 2 && (chain.ext || (chain.over && !chain.peri))) {
            GcodeLayer& L = layer_at(chain.z);
            L.external_loops.push_back(chain.points);
            L.overhang_only.push_back(!chain.ext);
        }
        chain = Chain{};
    };
    for (const GcodeSegment& s : program.segments) {
        if (!s.extrude) {
            finish_chain();
            continue;
        }
        if (s.z < last_layer_z - 1e-6) g.z_increasing = false;
        last_layer_z = std::max(last_layer_z, s.z);
        layer_at(s.z).extrusions.push_back(s);
        // A chain of contiguous perimeter moves is an external loop when it has External
        // perimeter moves, or only "Overhang perimeter" ones (PrusaSlicer's type for the
        // overhanging parts of any loop)
        const std::string& type = s.type;
        bool ext = type == "External perimeter", over = type == "Overhang perimeter";
        if (ext || over || type == "Perimeter") {
            if (!chain.points.empty() &&
                (distance(chain.points.back(), s.from) > 1e-6 || chain.z != s.z))
                finish_chain();
            if (chain.points.empty()) chain.points.push_back(s.from), chain.z = s.z;
            chain.points.push_back(s.to);
            chain.ext = chain.ext || ext;
            chain.over = chain.over || over;
            chain.peri = chain.peri || type == "Perimeter";
        } else {
            finish_chain();
        }
    }
    finish_chain();
    for (GcodeLayer& L : g.layers) drop_inner_overhang_loops(L);
    std::sort(g.layers.begin(), g.layers.end(),
              [](const GcodeLayer& a, const GcodeLayer& b) { return a.z < b.z; });
    return g;
}

namespace {
// Loops printed in several pieces (a seam gap, a type change mid-loop, an interrupted loop) are
// stitched end to start when the ends are within `gap`, so each loop closes on itself.
Paths stitch_loops(const std::vector<Path>& chains, double gap) {
    std::vector<Path> open(chains.begin(), chains.end());
    std::vector<char> alive(open.size(), 1);
    Paths out;
    for (size_t i = 0; i < open.size(); ++i) {
        while (alive[i]) {
            double best = gap;
            int best_j = -1;
            for (size_t j = 0; j < open.size(); ++j) {
                if (!alive[j] || open[j].empty()) continue;
                double d = distance(open[i].back(), open[j].front());
                if (j == i && open[i].size() >= 3)
                    d = std::min(d, gap * 0.999);  // close itself last
                if (d < best || (j == i && best_j < 0 && d <= best)) best = d, best_j = int(j);
            }
            if (best_j < 0 || size_t(best_j) == i) {
                alive[i] = 0;
                if (open[i].size() >= 3) out.push_back(open[i]);
            } else {
                open[i].insert(open[i].end(), open[size_t(best_j)].begin(),
                               open[size_t(best_j)].end());
                alive[size_t(best_j)] = 0;
            }
        }
    }
    return out;
}
}  // namespace

Bitmap external_region(const GcodeLayer& layer, const GridFrame& frame) {
    return rasterize(stitch_loops(layer.external_loops, 1.0), frame, FillRule::EvenOdd);
}

std::vector<LayerIoU> compare_external_regions(const GcodeInfo& a, const GcodeInfo& b,
                                               double pixel) {
    std::map<long, std::pair<const GcodeLayer*, const GcodeLayer*>> pairs;
    for (const GcodeLayer& l : a.layers)
        if (!l.external_loops.empty()) pairs[std::lround(l.z * 100)].first = &l;
    for (const GcodeLayer& l : b.layers)
        if (!l.external_loops.empty()) pairs[std::lround(l.z * 100)].second = &l;
    std::vector<std::pair<long, std::pair<const GcodeLayer*, const GcodeLayer*>>> list(
        pairs.begin(), pairs.end());
    std::vector<LayerIoU> out(list.size());
    tbb::parallel_for(size_t(0), list.size(), [&](size_t k) {
        auto [la, lb] = list[k].second;
        out[k].z = double(list[k].first) / 100;
        if (!la || !lb) return;
        Bounds2 bb;
        for (const GcodeLayer* l : {la, lb})
            for (const Path& p : l->external_loops)
                for (const Vec2& q : p) bb.add(q);
        GridFrame f = GridFrame::covering(bb, pixel, 2);
        Paths pa = stitch_loops(la->external_loops, 1.0),
              pb = stitch_loops(lb->external_loops, 1.0);
        Bitmap ra = rasterize(pa, f, FillRule::EvenOdd), rb = rasterize(pb, f, FillRule::EvenOdd);
        long inter = 0, uni = 0;
        for (size_t i = 0; i < ra.data.size(); ++i) {
            inter += ra.data[i] && rb.data[i];
            uni += ra.data[i] || rb.data[i];
        }
        out[k].iou = uni ? double(inter) / double(uni) : 1.0;
        out[k].union_mm2 = double(uni) * pixel * pixel;
        double length = 0;
        for (const Paths* ps : {&pa, &pb})
            for (const Path& r : *ps) length += perimeter(r);
        out[k].deviation_mm =
            length > 0 ? double(uni - inter) * pixel * pixel / (0.5 * length) : 0.0;
    });
    return out;
}

}  // namespace fab::slicer
