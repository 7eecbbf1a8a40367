// Thesis 1.4.4: straight edges of the navigation graph where the pathways leave none.
#include "slicer/cleancolor/straight_links.h"

#include <algorithm>
#include <cmath>

namespace fab::cleancolor {

namespace {

bool is_open(const Stroke& s) {
    return !s.closed && s.role != Role::Rampart;
}
bool is_loop(const Stroke& s) {
    return s.closed && s.role != Role::Rampart;
}

void link(int a, int b, std::vector<std::pair<int, int>>& edges) {
    edges.push_back({a, b});
    edges.push_back({b, a});
}

}  // namespace

void link_open_ends(const NavigationGraph& g, const NavigationInput& in, double radius,
                    std::vector<std::pair<int, int>>& edges) {
    const int w = g.frame.width;
    std::vector<int> ends;
    for (int s = 0; s < int(in.strokes.size()); ++s)
        if (is_open(in.strokes[s]))
            ends.insert(ends.end(), g.stroke_nodes[s].begin(), g.stroke_nodes[s].end());
    std::sort(ends.begin(), ends.end(), [&](int a, int c) { return g.cell[a] < g.cell[c]; });
    const long r_px = long(std::ceil(radius / g.frame.pixel)), rr = r_px * r_px;
    for (int n : ends) {
        const long ni = g.cell[n] % w, nj = g.cell[n] / w;
        std::pair<long, int> best[4];
        for (auto& b4 : best) b4 = {rr + 1, -1};
        // ends are sorted by row: scan the rows within the radius only
        auto lo = std::lower_bound(ends.begin(), ends.end(), int(std::max(0L, nj - r_px) * w),
                                   [&](int a, int cell) { return g.cell[a] < cell; });
        for (auto it = lo; it != ends.end() && g.cell[*it] / w <= nj + r_px; ++it) {
            const int m = *it;
            if (g.stroke[m] == g.stroke[n]) continue;
            const long di = g.cell[m] % w - ni, dj = g.cell[m] / w - nj;
            std::pair<long, int> cand{di * di + dj * dj, m};
            if (cand.first > rr) continue;
            for (auto& b4 : best)  // insertion into the sorted four
                if (cand < b4) std::swap(b4, cand);
        }
        for (const auto& b4 : best)
            if (b4.second >= 0) link(n, b4.second, edges);
    }
}

void link_open_ends_to_loops(const NavigationGraph& g, const NavigationInput& in, double radius,
                             int sample_every, std::vector<std::pair<int, int>>& edges) {
    const double rr = radius * radius;
    const size_t step = size_t(std::max(1, sample_every));
    std::vector<Bounds2> box(in.strokes.size());  // per loop, of its nodes: far loops are skipped
    for (int t = 0; t < int(in.strokes.size()); ++t)
        if (is_loop(in.strokes[t]))
            for (int m : g.stroke_nodes[t]) box[t].add(g.position(m));
    for (int s = 0; s < int(in.strokes.size()); ++s) {
        if (!is_open(in.strokes[s])) continue;
        for (int n : g.stroke_nodes[s]) {
            const Vec2 q = g.position(n);
            for (int t = 0; t < int(in.strokes.size()); ++t) {
                if (!is_loop(in.strokes[t]) || box[t].empty()) continue;
                const double bx = std::max({box[t].min.x - q.x, 0.0, q.x - box[t].max.x}),
                             by = std::max({box[t].min.y - q.y, 0.0, q.y - box[t].max.y});
                if (bx * bx + by * by >= rr) continue;
                const std::vector<int>& loop = g.stroke_nodes[t];
                int best[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
                double best_d[8] = {rr, rr, rr, rr, rr, rr, rr, rr};
                double dmin = rr;
                for (size_t k = 0; k < loop.size(); k += step) {
                    const Vec2 v = g.position(loop[k]) - q;
                    const double d = v.x * v.x + v.y * v.y;
                    const int sector =
                        int(std::floor((std::atan2(v.y, v.x) + kPi) / (kPi / 4))) & 7;
                    dmin = std::min(dmin, d);
                    if (d < best_d[sector]) best_d[sector] = d, best[sector] = loop[k];
                }
                for (int sector = 0; sector < 8; ++sector)
                    if (best[sector] >= 0 && best_d[sector] <= 4 * dmin)
                        link(n, best[sector], edges);
            }
        }
    }
}

}  // namespace fab::cleancolor
