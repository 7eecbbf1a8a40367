// Thesis 1.4.4 "Navigation": the navigation graph, its steps in navigation_build.h (sites and
// frame here, pathways, penalty, edges in their own files), then edge costs and the CSR.
#include "slicer/cleancolor/navigation_graph.h"

#include <algorithm>
#include <cmath>

#include "slicer/cleancolor/navigation_build.h"
#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

namespace {

// The graph's CSR from the gathered edges. They come with repeats (the same pair from several
// rules): one of each, in increasing target order, costed once by edge_cost(from, to) ->
// (cost, later kind).
template <class EdgeCost>
void build_csr(NavigationGraph& g, const std::vector<std::pair<int, int>>& edges, int n_nodes,
               EdgeCost&& edge_cost) {
    g.first.assign(n_nodes + 1, 0);
    for (const auto& e : edges) ++g.first[e.first + 1];
    for (int n = 0; n < n_nodes; ++n) g.first[n + 1] += g.first[n];
    g.target.resize(edges.size());
    g.cost.resize(edges.size());
    if (!g.later.empty()) g.edge_later.resize(edges.size());
    std::vector<int> fill(g.first.begin(), g.first.end() - 1);
    for (const auto& e : edges) g.target[fill[e.first]++] = e.second;
    int kept = 0;
    for (int n = 0; n < n_nodes; ++n) {
        const int b0 = g.first[n], b1 = g.first[n + 1];
        std::sort(g.target.begin() + b0, g.target.begin() + b1);
        g.first[n] = kept;
        for (int k = b0; k < b1; ++k)
            if (k == b0 || g.target[k] != g.target[k - 1]) {
                g.target[kept] = g.target[k];
                const auto [cost, later_kind] = edge_cost(n, g.target[k]);
                g.cost[kept] = cost;
                if (!g.later.empty()) g.edge_later[kept] = later_kind;
                ++kept;
            }
    }
    g.first[n_nodes] = kept;
    g.target.resize(kept);
    g.cost.resize(kept);
    if (!g.later.empty()) g.edge_later.resize(kept);
}

}  // namespace

int GraphNodes::add(int cell, int stroke, NodeKind kind) {
    for (int n = head[cell]; n >= 0; n = next[n])
        if (g.stroke[n] == stroke) return n;  // one node per stroke (or -1) per cell
    int id = g.size();
    g.cell.push_back(cell);
    g.stroke.push_back(stroke);
    g.kind.push_back(kind);
    g.visibility.push_back(0);
    rampart.push_back(0);
    next.push_back(head[cell]);
    head[cell] = id;
    return id;
}

GraphBuild::GraphBuild(const NavigationInput& in_, const NavigationParams& p_,
                       NavigationScratch& sc_, NavigationGraph& g_)
    : in(in_), p(p_), sc(sc_), g(g_), bl{g_, sc_.head, {}, {}}, off(in_.offsets) {
    if (off.empty()) off.push_back({0, 0});
    ne = int(off.size());
    res = p.resolution;
    radius_px = p.go_around * p.nozzle / res;
}

int GraphBuild::ext(const Stroke& s) const {
    return std::clamp(s.extruder, 0, ne - 1);
}

long GraphBuild::dist2(int i, int j) const {
    const SiteXY s = sc.near[size_t(j) * w + i];
    if (s.x < 0) return kFarSite;
    const long di = i - s.x, dj = j - s.y;
    return di * di + dj * dj;
}

int GraphBuild::site_cell(int c) const {
    return sc.near[c].x < 0 ? -1 : sc.near[c].y * w + sc.near[c].x;
}

bool GraphBuild::open_end(int cell) const {
    for (int m = bl.head[cell]; m >= 0; m = bl.next[m])
        if (m < sites_end && open_node[m]) return true;
    return false;
}

bool graph_frame(GraphBuild& b) {
    Bounds2 box;
    for (const Stroke& s : b.in.strokes)
        for (Vec2 q : s.points)
            for (int i = 0; i < b.ne; ++i)
                if (i == b.ext(s) || s.closed) box.add(q - b.off[i]);
    for (const Path& ring : b.in.channel)
        for (Vec2 q : ring)
            for (int i = 0; i < b.ne; ++i) box.add(q - b.off[i]);
    if (box.empty()) return false;
    b.g.frame = GridFrame::covering(box, b.res, int(std::ceil(b.radius_px)) + 4);
    b.w = b.g.frame.width, b.h = b.g.frame.height;
    b.g.stroke_nodes.resize(b.in.strokes.size());
    if (b.sc.head.size() < size_t(b.w) * b.h) b.sc.head.resize(size_t(b.w) * b.h, -1);
    return true;
}

std::pair<float, std::uint8_t> edge_cost(GraphBuild& b, int a, int c) {
    const NavigationGraph& g = b.g;
    const NavigationParams& p = b.p;
    const int w = b.w;
    const int ai = g.cell[a] % w, aj = g.cell[a] / w, bi = g.cell[c] % w, bj = g.cell[c] / w;
    float m = 0;
    unsigned later = 0;
    if (b.dense) {  // one byte per cell; a cell without mismatch adds 0 to m and is skipped
        const std::uint8_t* code = b.sc.mismatches.data();
        for_each_edge_cell(ai, aj, bi, bj, [&](int i, int j, int weight) {
            const unsigned c = code[size_t(j) * w + i];
            if (c == 0) return;
            m += float(weight) * b.pen_of_count[c & ~unsigned(kLaterBit)];
            later |= c & kLaterBit;
        });
    } else
        for_each_edge_cell(ai, aj, bi, bj, [&](int i, int j, int weight) {
            m += float(weight) * b.pen_at(i, j);
            if (!g.later.empty()) later |= g.later[size_t(j) * w + i];
        });
    double len = std::sqrt(double((bi - ai) * (bi - ai) + (bj - aj) * (bj - aj))) * b.res;
    double z = 0;
    if (g.stroke[a] >= 0 && g.stroke[c] < 0) z = g.visibility[a];
    if (g.stroke[c] >= 0 && g.stroke[a] < 0) z = g.visibility[c];
    const bool ring = b.bl.rampart[a] && b.bl.rampart[c];
    const std::uint8_t later_kind = !later ? 0 : ring ? 2 : 1;
    const double travel = p.wd * len / (ring ? p.rampart_discount : 1.0);
    double cost = travel + (m * b.res + p.seam_weight * z) /
                               (ring && p.discount_penalty ? p.rampart_discount : 1.0);
    return {float(cost), later_kind};
}

NavigationGraph navigation_graph(const NavigationInput& in, const NavigationParams& p,
                                 NavigationScratch* scratch) {
    NavigationGraph g;
    NavigationScratch own;
    GraphBuild b(in, p, scratch ? *scratch : own, g);
    if (!graph_frame(b)) return g;
    add_sites(b);
    add_pathways(b);
    penalty_grid(b);
    std::vector<std::pair<int, int>>& edges = b.sc.edges;  // capacity kept per thread
    edges.clear();
    gather_edges(b, edges);
    relative_seams(b);
    build_csr(g, edges, g.size(), [&](int a, int c) { return edge_cost(b, a, c); });
    for (int c : g.cell) b.sc.head[c] = -1;  // the buffer stays all -1 for the next layer
    return g;
}

}  // namespace fab::cleancolor
