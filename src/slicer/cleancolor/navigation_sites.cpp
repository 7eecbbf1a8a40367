// Thesis 1.4.4 "Navigation", the sites: print nodes (the carriage cells while printing, with
// the seam weight Z of each) and ghost nodes (the print paths in the other extruders' frames),
// then the nearest site of every cell (the distance field of the pathways).
#include <algorithm>
#include <cmath>

#include "slicer/cleancolor/navigation_build.h"
#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

namespace {

// The print node of stroke s at world point q, with seam weight v (the lowest when the cell
// has one already).
void add_print(GraphBuild& b, int s, Vec2 q, double v) {
    const Stroke& st = b.in.strokes[s];
    const GridFrame& f = b.g.frame;
    const int e = b.ext(st);
    NavigationGraph& g = b.g;
    int i = f.col(q.x - b.off[e].x), j = f.row(q.y - b.off[e].y);
    if (!f.inside(i, j)) return;
    const int before = g.size();
    int n = b.bl.add(b.cell_of(i, j), s, NodeKind::Print);
    // A node of stroke s was made here (bl.add returns its own stroke's node), so a node
    // not fresh is in stroke_nodes[s] already.
    const bool fresh = n >= before;
    if (fresh) g.stroke_nodes[s].push_back(n);
    if (b.p.seam == SeamMode::Occlusion && b.in.ao && st.closed && st.role != Role::Rampart)
        v = b.in.ao(q);
    g.visibility[n] = fresh ? float(v) : std::min(g.visibility[n], float(v));
}

// A cyclic path rasterised, each node with its seam weight.
void add_cycle(GraphBuild& b, int s) {
    const Stroke& st = b.in.strokes[s];
    const NavigationParams& p = b.p;
    const bool seams = st.role != Role::Rampart && p.seam == SeamMode::Hidden;
    std::vector<double> vis;
    if (seams)
        vis = seam_costs(st.points, material_on_left(st.points, b.in.regions[b.ext(st)]),
                         p.seam_params);
    const size_t n = st.points.size();
    // Seam costs spread from each vertex over `window` mm, rising to 1, so that the
    // pathways reaching the path near a corner can take it.
    const double spread = std::max(p.seam_params.window, 2 * b.res);
    auto seam_cost_at = [&](size_t k, double along, double len) {
        double v = 1.0;
        if (along <= spread) v = std::min(v, vis[k] + (1 - vis[k]) * along / spread);
        const size_t k2 = (k + 1) % n;
        if (len - along <= spread)
            v = std::min(v, vis[k2] + (1 - vis[k2]) * (len - along) / spread);
        return v;
    };
    for (size_t k = 0; k < n; ++k) {
        Vec2 a = st.points[k], c = st.points[(k + 1) % n];
        double len = distance(a, c);
        int steps = std::max(1, int(std::ceil(len / (b.res * 0.7))));
        for (int t = 0; t < steps; ++t) {
            double u = double(t) / steps;
            Vec2 q = a + (c - a) * u;
            double v = 1.0;
            if (seams)
                v = seam_cost_at(k, u * len, len);
            else {
                v = st.role == Role::ExternalPerimeter ? 1.0 : 0.3;
                if (p.seam == SeamMode::Nearest) v = 0;
            }
            add_print(b, s, q, v);
        }
    }
}

void add_ghosts(GraphBuild& b, const Stroke& st) {
    const GridFrame& f = b.g.frame;
    for (int i = 0; i < b.ne; ++i) {
        if (i == b.ext(st)) continue;
        for_each_path_pixel(f, translate(Paths{st.points}, b.off[i] * -1.0)[0], true,
                            [&](int a, int c) {
                                if (f.inside(a, c)) b.bl.add(b.cell_of(a, c), -1, NodeKind::Ghost);
                            });
    }
}

}  // namespace

void add_sites(GraphBuild& b) {
    for (int s = 0; s < int(b.in.strokes.size()); ++s) {
        const Stroke& st = b.in.strokes[s];
        if (st.points.empty()) continue;
        if (st.role == Role::Rampart) {  // fixed start: a ring's first point, an arc's ends
            add_print(b, s, st.points.front(), 0);
            if (!st.closed) add_print(b, s, st.points.back(), 0);
            continue;
        }
        if (!st.closed) {
            add_print(b, s, st.points.front(), 0);
            add_print(b, s, st.points.back(), 0);
            continue;
        }
        add_cycle(b, s);
        add_ghosts(b, st);
    }
    b.sites_end = b.g.size();
    // End points of open paths are sites (pathways go around them) but no medial pathways are
    // drawn between them: the Voronoi network of infill ends would be most of the graph.
    b.open_node.assign(size_t(b.sites_end), 0);
    for (int n = 0; n < b.sites_end; ++n)
        b.open_node[n] = b.g.stroke[n] >= 0 && !b.in.strokes[b.g.stroke[n]].closed;
    // Nearest print/ghost node of every cell (all nodes so far are sites).
    nearest_sites(
        b.w, b.h, [&](size_t k) { return b.bl.head[k] >= 0; }, b.sc.near);
}

}  // namespace fab::cleancolor
